// dg-report --mcap read back by @mcap/core, the library Foxglove reads MCAP with: the indexed
// reader opens it through its summary, the stream reader walks every record with the CRCs checked,
// every channel carries what the run folder holds (counts and values), and every message
// validates against its channel's JSON schema, Foxglove's own for the scene.
// Run by ctest (tests/report/CMakeLists.txt), which sets the environment below.
const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const { spawnSync } = require("node:child_process");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const foxglove = require("@foxglove/schemas/jsonschema");

function env(name) {
  assert.ok(process.env[name], `${name} is not set: run this through ctest`);
  return process.env[name];
}

const dir = env("DG_RUN_DIR");
const file = path.join(dir, "run.mcap");
fs.rmSync(file, { force: true });
const made = spawnSync(env("DG_REPORT"), ["--mcap", dir], { encoding: "utf8" });
assert.equal(made.status, 0, made.stderr);
const bytes = fs.readFileSync(file);

function csv(name) {
  const [header, ...rows] = fs.readFileSync(path.join(dir, name), "utf8").trim().split("\n");
  const keys = header.split(",");
  return rows.map((r) => Object.fromEntries(r.split(",").map((v, i) => [keys[i], v === "" ? null : Number(v)])));
}
const states = csv("states.csv"), dvs = csv("dvs.csv"), safety = csv("safety.csv");
const events = fs.readFileSync(path.join(dir, "events.jsonl"), "utf8").trim().split("\n");
const world = JSON.parse(fs.readFileSync(path.join(dir, "world.json"), "utf8"));
const maps = fs.readFileSync(path.join(dir, "map.jsonl"), "utf8").trim().split("\n").map((l) => JSON.parse(l));

// What a JSON schema of these files asks: types, required keys, no unknown keys (a misspelt field
// would be silently ignored by Foxglove), enums, consts and bounds.
function validate(schema, value, where, errors) {
  if (schema.oneOf) {
    if (!schema.oneOf.some((s) => ("const" in s ? s.const === value : check(s, value).length === 0)))
      errors.push(`${where}: ${JSON.stringify(value)} matches none of ${schema.title ?? "oneOf"}`);
    return;
  }
  const is = { integer: Number.isInteger, number: (v) => typeof v === "number", string: (v) => typeof v === "string",
    boolean: (v) => typeof v === "boolean", array: Array.isArray, null: (v) => v === null,
    object: (v) => v !== null && typeof v === "object" && !Array.isArray(v) };
  const types = [].concat(schema.type ?? []);
  if (types.length && !types.some((t) => is[t](value))) return errors.push(`${where}: expected ${types.join("|")}, got ${JSON.stringify(value)}`);
  if (schema.enum && !schema.enum.includes(value)) errors.push(`${where}: ${value} not in ${schema.enum}`);
  if (schema.minimum !== undefined && value < schema.minimum) errors.push(`${where}: below ${schema.minimum}`);
  if (schema.maximum !== undefined && value > schema.maximum) errors.push(`${where}: above ${schema.maximum}`);
  if (is.object(value) && schema.properties) {
    for (const k of schema.required ?? []) if (!(k in value)) errors.push(`${where}: '${k}' is missing`);
    for (const [k, v] of Object.entries(value)) {
      if (!(k in schema.properties)) errors.push(`${where}: unknown key '${k}'`);
      else validate(schema.properties[k], v, `${where}.${k}`, errors);
    }
  }
  if (Array.isArray(value) && schema.items) value.forEach((v, i) => validate(schema.items, v, `${where}[${i}]`, errors));
  return errors;
}
const check = (schema, value) => validate(schema, value, "", []);

async function indexed() {
  const reader = await McapIndexedReader.Initialize({
    readable: { size: async () => BigInt(bytes.length), read: async (at, n) => bytes.subarray(Number(at), Number(at + n)) },
  });
  const messages = [];
  for await (const m of reader.readMessages()) messages.push(m);
  return { reader, messages };
}

test("the indexed reader finds every channel with its schema", async () => {
  const { reader } = await indexed();
  const channels = [...reader.channelsById.values()];
  assert.deepEqual(channels.map((c) => c.topic).sort(), ["/drones", "/dvs", "/events", "/map", "/paths", "/safety", "/world"]);
  for (const c of channels) {
    assert.equal(c.messageEncoding, "json", c.topic);
    const schema = reader.schemasById.get(c.schemaId);
    assert.equal(schema.encoding, "jsonschema", c.topic);
    if (["/world", "/drones", "/paths"].includes(c.topic)) {
      assert.equal(schema.name, "foxglove.SceneUpdate", c.topic);
      assert.deepEqual(JSON.parse(new TextDecoder().decode(schema.data)), foxglove.SceneUpdate, "Foxglove's schema, whole");
    }
    if (c.topic === "/map") {
      assert.equal(schema.name, "foxglove.PointCloud");
      assert.deepEqual(JSON.parse(new TextDecoder().decode(schema.data)), foxglove.PointCloud, "Foxglove's schema, whole");
    }
  }
});

test("every message is there, in time order, and valid against its schema", async () => {
  const { reader, messages } = await indexed();
  const topic = (m) => reader.channelsById.get(m.channelId).topic;
  const count = (t) => messages.filter((m) => topic(m) === t).length;
  assert.equal(count("/world"), 1);
  assert.equal(count("/drones"), new Set(states.map((s) => s.t)).size, "one scene per recorded state time");
  assert.equal(count("/dvs"), dvs.length);
  assert.equal(count("/safety"), safety.length);
  assert.equal(count("/events"), events.length);
  assert.equal(count("/map"), maps.length, "one point cloud per map.jsonl line");
  assert.ok(count("/paths") >= Math.floor(Math.max(...states.map((s) => s.t))), "a path message per second");
  assert.equal(reader.statistics.messageCount, BigInt(messages.length));
  for (const [id, n] of reader.statistics.channelMessageCounts) assert.equal(n, BigInt(messages.filter((m) => m.channelId === id).length));
  for (let i = 1; i < messages.length; i++) assert.ok(messages[i].logTime >= messages[i - 1].logTime, "log time order");

  const schemas = new Map([...reader.channelsById.values()].map((c) => [c.id, JSON.parse(new TextDecoder().decode(reader.schemasById.get(c.schemaId).data))]));
  for (const m of messages) {
    const errors = check(schemas.get(m.channelId), JSON.parse(new TextDecoder().decode(m.data)));
    assert.deepEqual(errors.slice(0, 5), [], `${topic(m)} at ${m.logTime} ns`);
  }
});

test("the messages carry the run folder's values", async () => {
  const { reader, messages } = await indexed();
  const on = (t) => messages.filter((m) => reader.channelsById.get(m.channelId).topic === t).map((m) => ({ t: m.logTime, ...JSON.parse(new TextDecoder().decode(m.data)) }));
  const scene = on("/world")[0];
  const obstacles = scene.entities.find((e) => e.id === "obstacles");
  assert.equal(obstacles.cylinders.length, world.cylinders.length);
  assert.equal(obstacles.cubes.length, world.boxes.length);

  const last = on("/drones").at(-1);
  const tLast = Math.max(...states.map((s) => s.t));
  assert.equal(last.t, BigInt(Math.round(tLast * 1e9)));
  for (const s of states.filter((s) => s.t === tLast)) {
    const drone = last.entities.find((e) => e.id === `drone/${s.agent}`);
    assert.ok(drone, `drone ${s.agent} at the end`);
    assert.deepEqual(drone.spheres[0].pose.position, { x: s.x, y: s.y, z: s.z });
    assert.equal(drone.spheres[0].size.x, 2 * world.agent_radius);
  }
  // The path strips of a drone hold each of its states once, plus the joint with the previous strip.
  const agents = [...new Set(states.map((s) => s.agent))];
  for (const a of agents) {
    const strips = on("/paths").flatMap((p) => p.entities.filter((e) => e.id.startsWith(`path/${a}/`)));
    const points = strips.reduce((n, e) => n + e.lines[0].points.length, 0);
    assert.equal(points - (strips.length - 1), states.filter((s) => s.agent === a).length, `path of drone ${a}`);
  }
  const d = on("/dvs");
  assert.deepEqual([d[5].position.x, d[5].r, d[5].alpha], [dvs[5].x, dvs[5].r, dvs[5].alpha]);
  assert.equal(on("/safety")[0].agent_distance_limit, 2 * world.agent_radius);
  assert.deepEqual(on("/events").map((e) => e.kind), events.map((l) => JSON.parse(l).kind));
});

test("the map's point clouds hold map.jsonl's voxels", async () => {
  assert.ok(world.cylinders.length > 0 && maps.at(-1).points.length > 0, "triangle3-join's cylinders are mapped");
  const { reader, messages } = await indexed();
  const clouds = messages.filter((m) => reader.channelsById.get(m.channelId).topic === "/map");
  clouds.forEach((m, i) => {
    const cloud = JSON.parse(new TextDecoder().decode(m.data));
    assert.equal(m.logTime, BigInt(Math.round(maps[i].t * 1e9)));
    assert.equal(cloud.frame_id, "world", "the scene's frame");
    assert.deepEqual(cloud.fields.map((f) => [f.name, f.offset, f.type]), [["x", 0, 7], ["y", 4, 7], ["z", 8, 7]]);
    assert.equal(cloud.point_stride, 12);
    const data = Buffer.from(cloud.data, "base64");
    assert.equal(data.length, 12 * maps[i].points.length, `map ${i}: a point per voxel`);
    maps[i].points.forEach((p, k) =>
      p.forEach((v, a) => assert.ok(Math.abs(data.readFloatLE(12 * k + 4 * a) - v) < 1e-5, `map ${i} point ${k}`)));
  });
  // The cylinders' voxels are there: some point within a voxel of each cylinder's surface.
  const last = maps.at(-1);
  for (const c of world.cylinders)
    assert.ok(last.points.some(([x, y]) => Math.abs(Math.hypot(x - c.center[0], y - c.center[1]) - c.radius) < 1.5 * last.resolution),
      `cylinder at ${c.center}`);
});

test("the stream reader walks every record with its CRCs checked", () => {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const seen = {};
  for (let r; (r = reader.nextRecord());) seen[r.type] = (seen[r.type] ?? 0) + 1;
  assert.ok(reader.done(), "the file ends with the footer and magic");
  assert.equal(seen.Header, 1);
  assert.equal(seen.Footer, 1);
  assert.equal(seen.DataEnd, 1);
  assert.ok(seen.Message > 0);
});
