// Debian's Chromium, headless, as the page tests open the report and dg-viz's live page: a profile
// of its own (removed by close()), WebGL through SwiftShader, and a count of what a canvas drew.
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { chromium } = require("playwright-core");
const { decodePng } = require("./png.cjs");

const CHROMIUM = "/usr/bin/chromium";

async function launch() {
  assert.ok(fs.existsSync(CHROMIUM), `${CHROMIUM} is missing: install Debian's chromium (deploy/dg setup does)`);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "dg-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1200, height: 900 },
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync",
      // WebGL without a GPU, for the 3-D replay: SwiftShader, which Chromium no longer picks by itself.
      "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  });
  return {
    context,
    close: async () => {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Pixels of a colour (not grey, white or black): axes, grids, text, obstacles and limits are grey
// or black, so these are what a plot drew of its data.
function colouredPixels(png) {
  let n = 0;
  for (let i = 0; i < png.px.length; i += 4) {
    const r = png.px[i], g = png.px[i + 1], b = png.px[i + 2];
    if (Math.max(r, g, b) - Math.min(r, g, b) >= 50) n++;
  }
  return n;
}

async function plotPixels(page, name) {
  const canvas = page.locator(`[data-plot="${name}"] canvas`).first();
  return colouredPixels(decodePng(await canvas.screenshot()));
}

module.exports = { launch, colouredPixels, plotPixels };
