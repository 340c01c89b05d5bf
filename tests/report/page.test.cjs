// dg-report's pages opened in headless Chromium (Debian's), as a person opens them: a short run's
// report.html and the pages of the three benchmark JSONs load with no console or page error and
// fetch nothing but themselves, and every plot is there and drew its data (its canvas has enough
// coloured pixels: axes, grids, text, obstacles and the collision limits are grey or black).
// Run by ctest (tests/report/CMakeLists.txt), which sets the environment below.
const { test, before, after } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const { spawnSync } = require("node:child_process");
const { pathToFileURL } = require("node:url");
const { launch, plotPixels } = require("./browser.cjs");

const MIN_COLOURED = 150;  // pixels; a plot with its data has thousands, one without has none

function env(name) {
  assert.ok(process.env[name], `${name} is not set: run this through ctest`);
  return process.env[name];
}

function dgReport(args) {
  const r = spawnSync(env("DG_REPORT"), args, { encoding: "utf8" });
  assert.equal(r.status, 0, `dg-report ${args.join(" ")}: ${r.stderr}`);
}

let browser;
before(async () => {
  browser = await launch();
});
after(async () => {
  if (browser) await browser.close();
});

async function open(file) {
  const page = await browser.context.newPage();
  const problems = [], requests = [];
  page.on("console", (m) => m.type() === "error" && problems.push(`console error: ${m.text()}`));
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("request", (r) => requests.push(r.url()));
  const url = pathToFileURL(file).href;
  await page.goto(url, { waitUntil: "load" });
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  return { page, problems, requests, url };
}

// Every expected plot exists, and every plot on the page drew data.
async function checkPlots(page, expected) {
  const names = await page.$$eval("[data-plot]", (els) => els.map((e) => e.dataset.plot));
  for (const name of expected) assert.ok(names.includes(name), `plot '${name}' is missing; the page has ${names.join(", ")}`);
  for (const name of names) {
    const points = await page.locator(`[data-plot="${name}"]`).getAttribute("data-points");
    if (points !== null) assert.ok(Number(points) > 0, `plot '${name}' has no data points`);
    const n = await plotPixels(page, name);
    assert.ok(n >= MIN_COLOURED, `plot '${name}' looks empty: ${n} coloured pixels`);
  }
  return names;
}

function checkClean({ problems, requests, url }) {
  assert.deepEqual(problems, [], "no console or page errors");
  assert.deepEqual([...new Set(requests)], [url], "nothing is fetched but the page itself");
}

const lines = (file) => fs.readFileSync(file, "utf8").split("\n").filter((l) => l.trim() !== "");

test("a run's report shows every plot with its data", async () => {
  const dir = env("DG_RUN_DIR");
  const html = path.join(dir, "report.html");
  fs.rmSync(html, { force: true });
  dgReport([dir]);
  const opened = await open(html);
  const events = lines(path.join(dir, "events.jsonl")).length;
  const snapshots = [...Array(events).keys()].flatMap((i) => [`snapshot-${i}-at`, `snapshot-${i}-after`]);
  const expected = ["topview", ...snapshots, "snapshot-end", "e_dist", "agent_distance", "obstacle_clearance", "dvs_r",
    "dvs_alpha", "compute", "replay"];
  const names = await checkPlots(opened.page, expected);
  assert.equal(names.length, expected.length, `exactly the expected plots: ${names.join(", ")}`);
  const metrics = JSON.parse(fs.readFileSync(path.join(dir, "metrics.json"), "utf8"));
  assert.match(await opened.page.locator("h1").innerText(), metrics.success ? /success/ : /FAILED/);
  // The run flew the default level's second-order vehicles: what their filters did is in the summary.
  assert.ok(metrics.safety_filter, "the fixture run flies the last-line filter");
  const filter = `${metrics.safety_filter.activations} / ${metrics.safety_filter.calls}`;
  assert.ok((await opened.page.locator("table").first().innerText()).includes(filter), `the summary shows ${filter}`);
  // The parameters the run flew are on the page, as the run folder has them.
  const params = fs.readFileSync(path.join(dir, "params.yaml"), "utf8");
  assert.equal(await opened.page.locator("details pre").textContent(), params);

  // The slider moves the replay: at t = 0 the drones are elsewhere and the trails not yet flown.
  const atEnd = await plotPixels(opened.page, "replay");
  await opened.page.locator(".replay input[type=range]").fill("0");
  const atStart = await plotPixels(opened.page, "replay");
  assert.ok(atStart < atEnd, `replay at t = 0 (${atStart} coloured pixels) shows less than at the end (${atEnd})`);
  checkClean(opened);
});

for (const [file, plots] of [
  ["bench-gap.json", ["gap_success", "gap_t_f", "gap_clearance"]],
  ["bench-paas.json", ["paas_max_ms", "paas_mean_ms"]],
  ["bench-scale.json", ["scale_ms_free", "scale_ms_forest", "scale_wall"]],
  ["latency.json", ["latency"]],
]) {
  test(`the page of ${file} shows its table and plots`, async () => {
    const html = path.join(env("DG_TMP"), file.replace(".json", ".html"));
    fs.rmSync(html, { force: true });
    dgReport(["--bench", path.join(env("DG_TEST_DATA"), file), "-o", html]);
    const opened = await open(html);
    const names = await checkPlots(opened.page, plots);
    assert.deepEqual(names, plots);
    const records = JSON.parse(fs.readFileSync(path.join(env("DG_TEST_DATA"), file), "utf8")).length;
    assert.equal(await opened.page.locator("table.data tbody tr").count(), records, "one table row per record");
    checkClean(opened);
  });
}
