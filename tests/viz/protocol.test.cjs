// dg-viz's protocol as a client sees it, with no mission flying: the handshake (serverInfo, one
// advertise, a subscription answered), the page over plain HTTP, and every kind of bad client
// message closing that client with a reason while the server goes on. Run by ctest
// (tests/viz/CMakeLists.txt), which sets the environment below.
const { test, before, after } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const { spawn } = require("node:child_process");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { open, connect } = require("./clients.cjs");

const env = (name) => {
  assert.ok(process.env[name], `${name} is not set: run this through ctest`);
  return process.env[name];
};
const PORT = Number(env("DG_VIZ_PORT"));
const URL = `ws://127.0.0.1:${PORT}/`;
const STATS = path.join(env("DG_TMP"), "protocol-stats.json");
const TOPICS = ["/world", "/drones", "/paths", "/dvs", "/safety", "/events", "/map"];

let viz, exited;
before(async () => {
  fs.rmSync(STATS, { force: true });
  viz = spawn(env("DG_VIZ"), ["--scenario", env("DG_SCENARIO"), "--port", String(PORT), "--stats", STATS], {
    stdio: ["ignore", "inherit", "inherit"],
    env: { ...process.env, DG_DOMAIN: env("DG_VIZ_DOMAIN") },
  });
  exited = new Promise((resolve) => viz.once("exit", (code, signal) => resolve({ code, signal })));
  (await connect(URL)).close();
});
after(async () => {
  if (viz.exitCode === null) viz.kill("SIGTERM");
  await exited;
});

// A client with the text messages and binary frames it got, and a wait for enough of them.
async function session() {
  const texts = [], frames = [];
  let closed;
  const ws = await open(URL, {
    attach: (w) => {
      w.on("message", (data, binary) => (binary ? frames : texts).push(binary ? Buffer.from(data) : JSON.parse(data)));
      closed = new Promise((resolve) => w.once("close", (code, reason) => resolve({ code, reason: String(reason) })));
    },
  });
  const wait = async (ok, ms = 5000) => {
    const until = Date.now() + ms;
    while (!ok() && Date.now() < until) await new Promise((r) => setTimeout(r, 20));
    assert.ok(ok(), "timed out waiting for the server");
  };
  return { ws, texts, frames, closed, wait };
}

test("handshake: serverInfo, one advertise of every channel, a subscription answered with its data", async () => {
  const s = await session();
  const { ws } = s;
  assert.equal(ws.protocol, FoxgloveClient.SUPPORTED_SUBPROTOCOL);
  await s.wait(() => s.texts.length >= 2);
  const [info, advertise] = s.texts;
  assert.equal(info.op, "serverInfo");
  assert.equal(info.name, "dg-viz");
  assert.ok(info.capabilities.includes("time"));
  assert.equal(advertise.op, "advertise");
  assert.deepEqual(advertise.channels.map((c) => c.topic), TOPICS);
  for (const c of advertise.channels) {
    assert.equal(c.encoding, "json");
    assert.equal(c.schemaEncoding, "jsonschema");
    assert.equal(typeof JSON.parse(c.schema), "object", `${c.topic}'s schema`);
  }
  const world = advertise.channels.find((c) => c.topic === "/world");
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 42, channelId: world.id }] }));
  await s.wait(() => s.frames.length >= 1);
  const f = s.frames[0];
  assert.equal(f[0], 1, "opcode Message Data");
  assert.equal(f.readUInt32LE(1), 42, "the subscription id");
  const scene = JSON.parse(f.subarray(13).toString());
  assert.deepEqual(scene.entities.map((e) => e.id), ["obstacles", "bounds", "goal"]);
  // Unknown channel and a reused id: an error status, and the client stays connected.
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 99 }, { id: 42, channelId: world.id }] }));
  await s.wait(() => s.texts.filter((t) => t.op === "status").length >= 2);
  const statuses = s.texts.filter((t) => t.op === "status");
  assert.ok(statuses.every((t) => t.level === 2));
  assert.match(statuses[0].message, /no channel 99/);
  assert.match(statuses[1].message, /42 is in use/);
  ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [42] }));
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 42, channelId: world.id }] }));
  await s.wait(() => s.frames.length >= 2);
  ws.close();
});

test("the live page over plain HTTP, nothing else", async () => {
  const page = await fetch(`http://127.0.0.1:${PORT}/`);
  assert.equal(page.status, 200);
  const html = await page.text();
  assert.match(html, /"kind":"live"/);
  assert.match(html, /connect-src 'self'/);
  assert.equal((await fetch(`http://127.0.0.1:${PORT}/elsewhere`)).status, 404);
  await assert.rejects(open(URL, { protocols: [] }), (e) => e.status === 400, "a WebSocket without foxglove.websocket.v1");
});

test("each bad client message closes that client with the reason; the server goes on", async () => {
  const bad = [
    ["not json", /must be JSON/],
    [JSON.stringify([1, 2]), /string 'op'/],
    [JSON.stringify({ op: 5 }), /string 'op'/],
    [JSON.stringify({ op: "subscribe", subscriptions: "all" }), /'subscriptions' must be an array/],
    [JSON.stringify({ op: "subscribe", subscriptions: [{ id: -1, channelId: 0 }] }), /'id' must be an integer/],
    [Buffer.from([1, 0, 0, 0, 0]), /binary client messages/],
  ];
  for (const [message, reason] of bad) {
    const s = await session();
    await s.wait(() => s.texts.length >= 2);
    s.ws.send(message);
    const { code, reason: why } = await s.closed;
    assert.equal(code, 1008, `policy violation for ${message}`);
    assert.match(why, reason);
  }
  // An unknown op is no violation: a status, and the client stays.
  const s = await session();
  const { ws } = s;
  ws.send(JSON.stringify({ op: "getParameters", parameterNames: [] }));
  await s.wait(() => s.texts.some((t) => t.op === "status"));
  assert.match(s.texts.find((t) => t.op === "status").message, /unsupported op 'getParameters'/);
  ws.close();
  assert.equal(viz.exitCode, null, "dg-viz still runs");
  viz.kill("SIGTERM");
  const { code } = await exited;
  assert.equal(code, 0);
  const stats = JSON.parse(fs.readFileSync(STATS, "utf8"));
  assert.equal(stats.clients_closed_for_bad_input, bad.length);
});
