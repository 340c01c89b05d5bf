// Foxglove WebSocket clients of dg-viz, as a person would run them: each connects (retrying while
// the server starts), subscribes to every channel, checks every message against its channel's
// schema (ajv) and counts what it got, until the server goes away or the time is up.
//   NODE_PATH=build/web/report/node_modules node tests/viz/clients.cjs ws://127.0.0.1:8765/ [CLIENTS] [SECONDS]
// prints one JSON line per client: messages per topic, invalid messages, the drones seen and the
// /drones rate.
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const Ajv = require("ajv");

const CONNECT_FOR_MS = 30000;

// attach(ws) runs before the connection opens: the server's first messages can come with its
// handshake answer, before a listener added after open would hear them.
function open(url, { protocols = [FoxgloveClient.SUPPORTED_SUBPROTOCOL], attach = () => {} } = {}) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, protocols);
    attach(ws);
    ws.once("open", () => resolve(ws));
    ws.once("error", reject);
    ws.once("unexpected-response", (_, res) => reject(Object.assign(new Error(`HTTP ${res.statusCode}`), { status: res.statusCode })));
  });
}

async function connect(url, attach) {
  const until = Date.now() + CONNECT_FOR_MS;
  for (;;) {
    try {
      return await open(url, { attach });
    } catch (e) {
      if (Date.now() > until) throw e;
      await new Promise((r) => setTimeout(r, 100));
    }
  }
}

// Resolves when the server closes the connection or after `seconds`, with what was received.
async function watch(url, { seconds = 60, onMessage = () => {} } = {}) {
  const ajv = new Ajv({ strict: false, allErrors: false });
  const decoder = new TextDecoder();
  let client, subs, got;
  const ws = await connect(url, (attempt) => {
    client = new FoxgloveClient({ ws: attempt });
    listen();
  });
  function listen() {
  subs = new Map();  // subscription id -> { topic, validate }
  got = { serverInfo: null, channels: [], topics: {}, invalid: [], drones: new Set(), droneTimes: [] };
  client.on("serverInfo", (info) => (got.serverInfo = info));
  client.on("advertise", (channels) => {
    for (const c of channels) {
      got.channels.push(c);
      const validate = ajv.compile(JSON.parse(c.schema));
      subs.set(client.subscribe(c.id), { topic: c.topic, validate });
    }
  });
  client.on("message", ({ subscriptionId, data }) => {
    const s = subs.get(subscriptionId);
    if (!s) return got.invalid.push(`unknown subscription ${subscriptionId}`);
    let m;
    try {
      m = JSON.parse(decoder.decode(data));
    } catch (e) {
      return got.invalid.push(`${s.topic}: not JSON`);
    }
    if (!s.validate(m)) got.invalid.push(`${s.topic}: ${ajv.errorsText(s.validate.errors)}`);
    got.topics[s.topic] = (got.topics[s.topic] ?? 0) + 1;
    if (s.topic === "/drones") {
      got.droneTimes.push(Date.now());
      for (const e of m.entities) got.drones.add(Number(e.id.split("/")[1]));
    }
    onMessage(s.topic, m);
  });
  }
  await new Promise((resolve) => {
    const timer = setTimeout(resolve, seconds * 1000);
    ws.once("close", () => (clearTimeout(timer), resolve()));
  });
  client.close();
  const t = got.droneTimes;
  got.droneRateHz = t.length > 1 ? (t.length - 1) / ((t[t.length - 1] - t[0]) / 1000) : 0;
  got.drones = [...got.drones].sort((a, b) => a - b);
  delete got.droneTimes;
  return got;
}

module.exports = { open, connect, watch };

if (require.main === module) {
  const [url, clients = "3", seconds = "60"] = process.argv.slice(2);
  if (!url) {
    console.error("usage: clients.cjs ws://HOST:PORT/ [CLIENTS] [SECONDS]");
    process.exit(2);
  }
  Promise.all(Array.from({ length: Number(clients) }, () => watch(url, { seconds: Number(seconds) }))).then((all) => {
    for (const g of all)
      console.log(JSON.stringify({ topics: g.topics, invalid: g.invalid.length, drones: g.drones, drone_rate_hz: Number(g.droneRateHz.toFixed(2)) }));
  }, (e) => {
    console.error(e.message);
    process.exit(1);
  });
}
