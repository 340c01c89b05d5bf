// A mission flown by `dg-launch --viz`, watched live as a user would: three Foxglove clients
// (@foxglove/ws-protocol) subscribe to every channel and check each message against its schema,
// and the live page in headless Chromium shows the drones moving (its top view and 3-D view change
// between two screenshots a second apart) with no console error. The mission must still succeed.
// Run by ctest (tests/viz/CMakeLists.txt), which sets the environment below.
const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const { spawn } = require("node:child_process");
const { watch } = require("./clients.cjs");
const { launch, colouredPixels, plotPixels } = require("../report/browser.cjs");
const { decodePng } = require("../report/png.cjs");

const env = (name) => {
  assert.ok(process.env[name], `${name} is not set: run this through ctest`);
  return process.env[name];
};
const PORT = Number(env("DG_VIZ_PORT"));
const OUT = path.join(env("DG_TMP"), "live-run");
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function livePage(browser, firstDrones) {
  await firstDrones;
  const page = await browser.context.newPage();
  const problems = [];
  page.on("console", (m) => m.type() === "error" && problems.push(`console error: ${m.text()}`));
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  await page.goto(`http://127.0.0.1:${PORT}/`, { waitUntil: "load" });
  await page.locator('[data-plot="topview"] canvas').waitFor({ timeout: 10000 });
  await page.locator('[data-plot="dvs_alpha"]').waitFor({ timeout: 10000 });
  const topSection = page.locator("section", { has: page.locator('[data-plot="topview"]') });
  const shot = async () => ({
    top: await topSection.screenshot(),
    view: await page.locator('[data-plot="replay"] canvas').screenshot(),
  });
  const a = await shot();
  await sleep(1000);
  const b = await shot();
  const plots = await page.$$eval("[data-plot]", (els) => els.map((e) => e.dataset.plot));
  // The top view is drawn anew each second: its pixels from its section's screenshot.
  const pixels = { topview: colouredPixels(decodePng(b.top)) };
  for (const name of plots) if (name !== "topview") pixels[name] = await plotPixels(page, name);
  // Closed while the mission flies: once dg-viz ends, the page's reconnecting is logged as errors.
  await page.close();
  return { a, b, plots, pixels, problems: [...problems] };
}

test("three clients and the live page watch a mission, which still succeeds", async () => {
  fs.rmSync(OUT, { recursive: true, force: true });
  // At a third of real time, so the clients and the browser see some seconds of it on a busy machine.
  const launchProcess = spawn(env("DG_LAUNCH"), [env("DG_SCENARIO"), "--viz", String(PORT), "--out", OUT,
    "--time-scale", "0.3"], { stdio: ["ignore", "inherit", "inherit"] });
  const exited = new Promise((resolve) => launchProcess.once("exit", (code) => resolve(code)));
  let sawDrones;
  const firstDrones = new Promise((resolve) => (sawDrones = resolve));
  const url = `ws://127.0.0.1:${PORT}/`;
  const clients = [0, 1, 2].map((i) =>
    watch(url, { seconds: 120, onMessage: (topic) => topic === "/drones" && i === 0 && sawDrones() }));
  const browser = await launch();
  let page;
  try {
    page = await livePage(browser, firstDrones);
  } finally {
    await browser.close();
  }
  const watched = await Promise.all(clients);
  assert.equal(await exited, 0, "dg-launch: the mission succeeded");

  for (const [i, w] of watched.entries()) {
    console.log(`client ${i}: ${JSON.stringify(w.topics)}, /drones at ${w.droneRateHz.toFixed(1)} Hz`);
    assert.deepEqual(w.invalid, [], `client ${i}: every message matches its schema`);
    assert.equal(w.serverInfo.name, "dg-viz");
    assert.equal(w.topics["/world"], 1, `client ${i}: the world, once`);
    for (const topic of ["/drones", "/paths", "/dvs", "/safety", "/events"])
      assert.ok(w.topics[topic] > 0, `client ${i}: no ${topic}`);
    assert.deepEqual(w.drones, [0, 1, 2, 3], `client ${i}: the three drones and the one that joins`);
  }
  assert.deepEqual(page.problems, [], "no console or page error on the live page");
  for (const name of ["topview", "e_dist", "agent_distance", "obstacle_clearance", "dvs_r", "dvs_alpha", "replay"]) {
    assert.ok(page.plots.includes(name), `the live page has ${name}: ${page.plots.join(", ")}`);
    assert.ok(page.pixels[name] > 150, `${name} drew its data (${page.pixels[name]} coloured pixels)`);
  }
  assert.ok(!page.a.top.equals(page.b.top), "the top view moved between two screenshots a second apart");
  assert.ok(!page.a.view.equals(page.b.view), "the 3-D view moved between two screenshots a second apart");

  const stats = JSON.parse(fs.readFileSync(path.join(OUT, "logs", "dg-viz.stats.json"), "utf8"));
  assert.ok(stats.clients_total >= 4, `three clients and the page: ${stats.clients_total}`);
  assert.equal(stats.clients_closed_for_bad_input, 0);
});
