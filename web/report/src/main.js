// The viewer of dg-report, bundled into every report.html: reads the page's inline data
// (report/view.hpp) and draws a run or a benchmark; nothing is fetched. dg-viz serves it too, as
// its live page, which opens dg-viz's WebSocket.
import uplotCss from "uplot/dist/uPlot.min.css";
import css from "./style.css";
import { renderBench } from "./bench.js";
import { renderLive } from "./live.js";
import { renderRun } from "./run.js";

const style = document.createElement("style");
style.textContent = uplotCss + css;
document.head.append(style);
const data = JSON.parse(document.getElementById("dg-data").textContent);
({ bench: renderBench, live: renderLive, run: renderRun })[data.kind](document.getElementById("app"), data);
