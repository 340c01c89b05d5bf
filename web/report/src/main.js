// The viewer of dg-report, bundled into every report.html: reads the page's inline data
// (report/view.hpp) and draws a run or a benchmark. Nothing is fetched.
import uplotCss from "uplot/dist/uPlot.min.css";
import css from "./style.css";
import { renderBench } from "./bench.js";
import { renderRun } from "./run.js";

const style = document.createElement("style");
style.textContent = uplotCss + css;
document.head.append(style);
const data = JSON.parse(document.getElementById("dg-data").textContent);
(data.kind === "bench" ? renderBench : renderRun)(document.getElementById("app"), data);
