// Line plots (uPlot) and a bar chart (canvas) with what every plot of the report has: a
// data-plot name and a data-points count on its element (the tests look for both), dashed
// limit lines and event marks.
import uPlot from "uplot";
import { LIMIT } from "./colors.js";

const HEIGHT = 240;

function finiteCount(arrays) {
  let n = 0;
  for (const a of arrays) for (const v of a) if (v !== null && Number.isFinite(v)) n++;
  return n;
}

function holder(parent, name, count) {
  const div = document.createElement("div");
  div.className = "plot";
  div.dataset.plot = name;
  div.dataset.points = String(count);
  parent.append(div);
  return div;
}

// Dashed horizontal limits [{value, label}] and vertical marks [{x, label}] over the plot area.
function overlay(limits, marks) {
  return (u) => {
    const { ctx, bbox } = u;
    const dpr = uPlot.pxRatio;
    ctx.save();
    ctx.font = `${11 * dpr}px sans-serif`;
    ctx.lineWidth = dpr;
    ctx.setLineDash([6 * dpr, 4 * dpr]);
    for (const m of marks) {
      const x = u.valToPos(m.x, "x", true);
      if (x < bbox.left || x > bbox.left + bbox.width) continue;
      ctx.strokeStyle = "#888";
      ctx.beginPath();
      ctx.moveTo(x, bbox.top);
      ctx.lineTo(x, bbox.top + bbox.height);
      ctx.stroke();
      ctx.fillStyle = "#555";
      ctx.fillText(m.label, x + 3 * dpr, bbox.top + 12 * dpr);
    }
    for (const l of limits) {
      const y = u.valToPos(l.value, "y", true);
      ctx.strokeStyle = LIMIT;
      ctx.beginPath();
      ctx.moveTo(bbox.left, y);
      ctx.lineTo(bbox.left + bbox.width, y);
      ctx.stroke();
      ctx.fillStyle = LIMIT;
      ctx.fillText(l.label, bbox.left + 4 * dpr, y - 4 * dpr);
    }
    ctx.restore();
  };
}

// series: [{label, values, color}] over the shared ascending x. Options: xLabel, yLabel, limits,
// marks, xLog, yLog, yFrom0 (the y axis starts at 0 and always shows the limits).
export function linePlot(parent, name, x, series, opts = {}) {
  const div = holder(parent, name, finiteCount(series.map((s) => s.values)));
  const limits = opts.limits ?? [];
  // A dot per sample while there are few (a live plot grows out of it).
  const few = (self) => self.data[0].length < 40;
  // yFrom0: from 0 unless the data goes below (a negative clearance is a collision, to be seen).
  const yRange = (u, min, max) => {
    let lo = opts.yFrom0 ? Math.min(0, min ?? 0) : min ?? 0;
    let hi = Math.max(max ?? 1, ...limits.map((l) => l.value * 1.15));
    if (!(hi > lo)) hi = lo + 1;
    const pad = (hi - lo) * 0.06;
    return [lo === 0 ? 0 : lo - pad, hi + pad];
  };
  // Log y: a factor 1.5 beyond the data and the limits, which must show too.
  const yLogRange = (u, min, max) => {
    const values = [min, max, ...limits.map((l) => l.value)].filter((v) => v > 0);
    return values.length ? [Math.min(...values) / 1.5, Math.max(...values) * 1.5] : [0.1, 10];
  };
  const u = new uPlot(
    {
      width: Math.max(320, div.clientWidth || 900),
      height: HEIGHT,
      scales: { x: { time: false, distr: opts.xLog ? 3 : 1 }, y: opts.yLog ? { distr: 3, range: yLogRange } : { range: yRange } },
      axes: [{ label: opts.xLabel ?? "t [s]" }, { label: opts.yLabel ?? "", size: 60 }],
      series: [
        { label: opts.xLabel ?? "t [s]" },
        ...series.map((s) => ({ label: s.label, stroke: s.color, width: 1.5, points: { show: few, size: 6, fill: s.color } })),
      ],
      hooks: { draw: [overlay(limits, opts.marks ?? [])] },
    },
    [x, ...series.map((s) => s.values)],
    div,
  );
  new ResizeObserver(() => u.setSize({ width: Math.max(320, div.clientWidth), height: HEIGHT })).observe(div);
  div.uplot = u;  // the live page redraws it as its arrays grow
  return div;
}

// Horizontal bars: one row per category, one bar per group [{label, color, values}], value labels.
export function barChart(parent, name, categories, groups, unit) {
  const div = holder(parent, name, finiteCount(groups.map((g) => g.values)));
  const canvas = document.createElement("canvas");
  div.append(canvas);
  const draw = () => {
    const dpr = window.devicePixelRatio || 1;
    const width = Math.max(320, div.clientWidth || 900);
    const rowH = 14 * groups.length + 12;
    const height = 30 + rowH * categories.length;
    canvas.style.width = `${width}px`;
    canvas.style.height = `${height}px`;
    canvas.width = width * dpr;
    canvas.height = height * dpr;
    const ctx = canvas.getContext("2d");
    ctx.scale(dpr, dpr);
    ctx.font = "12px sans-serif";
    const left = 110, right = 90;
    const max = Math.max(1e-9, ...groups.flatMap((g) => g.values.filter(Number.isFinite)));
    const scale = (width - left - right) / max;
    groups.forEach((g, k) => {
      ctx.fillStyle = g.color;
      ctx.fillRect(left + k * 110, 6, 10, 10);
      ctx.fillStyle = "#222";
      ctx.fillText(g.label, left + k * 110 + 14, 15);
    });
    categories.forEach((c, i) => {
      const y0 = 30 + i * rowH;
      ctx.fillStyle = "#222";
      ctx.fillText(c, 4, y0 + rowH / 2 + 2);
      groups.forEach((g, k) => {
        const v = g.values[i];
        if (!Number.isFinite(v)) return;
        const y = y0 + 4 + k * 14;
        ctx.fillStyle = g.color;
        ctx.fillRect(left, y, Math.max(1, v * scale), 11);
        ctx.fillStyle = "#222";
        ctx.fillText(`${v.toFixed(2)} ${unit}`, left + v * scale + 4, y + 10);
      });
    });
  };
  draw();
  new ResizeObserver(draw).observe(div);
  return div;
}
