// The top view (x right, y up, equal scale): the mission box with a 1 m grid, obstacles, the goal,
// and the flown paths. With a time t it is a snapshot: the paths so far and each drone at t drawn
// to scale; without, the whole flight with starts, ends and the events marked, over the last swarm
// map (faint: what the guidance saw of the obstacles).
import { agentColor, GOAL, OBSTACLE } from "./colors.js";
import { positionAt, samplesUntil } from "./tracks.js";

export function topView(parent, name, data, { t = null, width = null, caption = null } = {}) {
  const fig = document.createElement("figure");
  fig.className = t === null ? "topview" : "snapshot";
  fig.dataset.plot = name;
  const canvas = document.createElement("canvas");
  fig.append(canvas);
  if (caption) {
    const c = document.createElement("figcaption");
    c.textContent = caption;
    fig.append(c);
  }
  parent.append(fig);
  const { world } = data;
  const [x0, y0] = world.bounds.min, [x1, y1] = world.bounds.max;
  const cssW = width ?? Math.max(320, parent.clientWidth || 900);
  const margin = 28;
  const s = (cssW - 2 * margin) / (x1 - x0);
  const cssH = Math.round((y1 - y0) * s + 2 * margin);
  const dpr = window.devicePixelRatio || 1;
  canvas.width = cssW * dpr;
  canvas.height = cssH * dpr;
  canvas.style.width = `${cssW}px`;
  canvas.style.height = `${cssH}px`;
  const ctx = canvas.getContext("2d");
  ctx.scale(dpr, dpr);
  const X = (x) => margin + (x - x0) * s;
  const Y = (y) => cssH - margin - (y - y0) * s;

  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, cssW, cssH);
  ctx.strokeStyle = "#eee";
  ctx.lineWidth = 1;
  ctx.fillStyle = "#777";
  ctx.font = "10px sans-serif";
  for (let gx = Math.ceil(x0); gx <= x1; gx++) {
    ctx.beginPath();
    ctx.moveTo(X(gx), Y(y0));
    ctx.lineTo(X(gx), Y(y1));
    ctx.stroke();
    if (t === null || gx % 2 === 0) ctx.fillText(String(gx), X(gx) - 3, cssH - margin + 12);
  }
  for (let gy = Math.ceil(y0); gy <= y1; gy++) {
    ctx.beginPath();
    ctx.moveTo(X(x0), Y(gy));
    ctx.lineTo(X(x1), Y(gy));
    ctx.stroke();
    if (t === null || gy % 2 === 0) ctx.fillText(String(gy), margin - 18, Y(gy) + 3);
  }
  ctx.strokeStyle = "#888";
  ctx.strokeRect(X(x0), Y(y1), (x1 - x0) * s, (y1 - y0) * s);

  // The whole flight only: the last map would put later obstacles into a snapshot.
  if (t === null && data.map) {
    const h = data.map.resolution * s;
    ctx.fillStyle = OBSTACLE;
    ctx.globalAlpha = 0.35;
    for (const [cx, cy] of data.map.cells) ctx.fillRect(X(cx) - h / 2, Y(cy) - h / 2, h, h);
    ctx.globalAlpha = 1;
  }
  ctx.fillStyle = OBSTACLE;
  for (const b of world.boxes) ctx.fillRect(X(b.min[0]), Y(b.max[1]), (b.max[0] - b.min[0]) * s, (b.max[1] - b.min[1]) * s);
  for (const c of world.cylinders) {
    ctx.beginPath();
    ctx.arc(X(c.center[0]), Y(c.center[1]), c.radius * s, 0, 2 * Math.PI);
    ctx.fill();
  }

  const [gx, gy] = world.goal;
  ctx.strokeStyle = GOAL;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(X(gx), Y(gy), 0.5 * s, 0, 2 * Math.PI);  // metrics::kGoalTolerance
  ctx.moveTo(X(gx) - 5, Y(gy));
  ctx.lineTo(X(gx) + 5, Y(gy));
  ctx.moveTo(X(gx), Y(gy) - 5);
  ctx.lineTo(X(gx), Y(gy) + 5);
  ctx.stroke();

  const r = world.agent_radius;
  for (const a of data.agents) {
    const n = t === null ? a.t.length : samplesUntil(a, t);
    if (n === 0) continue;
    ctx.strokeStyle = agentColor(a.id);
    ctx.globalAlpha = t === null ? 1 : 0.45;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    for (let i = 0; i < n; i++) (i ? ctx.lineTo : ctx.moveTo).call(ctx, X(a.x[i]), Y(a.y[i]));
    ctx.stroke();
    ctx.globalAlpha = 1;
    if (t === null) {
      ctx.beginPath();
      ctx.arc(X(a.x[0]), Y(a.y[0]), 4, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.fillStyle = agentColor(a.id);
      ctx.beginPath();
      ctx.arc(X(a.x[n - 1]), Y(a.y[n - 1]), 4, 0, 2 * Math.PI);
      ctx.fill();
    } else {
      const p = positionAt(a, t);
      if (!p) continue;
      ctx.fillStyle = agentColor(a.id);
      ctx.beginPath();
      ctx.arc(X(p[0]), Y(p[1]), Math.max(3, r * s), 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillStyle = "#222";
      ctx.fillText(String(a.id), X(p[0]) + Math.max(3, r * s) + 1, Y(p[1]) - 2);
    }
  }

  if (t === null) {
    ctx.font = "11px sans-serif";
    for (const e of data.events) {
      if (e.t === 0) continue;  // the start: the hollow circles
      ctx.strokeStyle = "#000";
      ctx.fillStyle = "#000";
      e.agents.forEach((id, k) => {
        const track = data.agents.find((a) => a.id === id);
        const p = e.positions[k] ?? (track && positionAt(track, e.t));
        if (!p) return;
        ctx.beginPath();
        if (e.kind === "join") {
          ctx.moveTo(X(p[0]) - 6, Y(p[1]));
          ctx.lineTo(X(p[0]) + 6, Y(p[1]));
          ctx.moveTo(X(p[0]), Y(p[1]) - 6);
          ctx.lineTo(X(p[0]), Y(p[1]) + 6);
        } else {
          ctx.moveTo(X(p[0]) - 5, Y(p[1]) - 5);
          ctx.lineTo(X(p[0]) + 5, Y(p[1]) + 5);
          ctx.moveTo(X(p[0]) + 5, Y(p[1]) - 5);
          ctx.lineTo(X(p[0]) - 5, Y(p[1]) + 5);
        }
        ctx.stroke();
        ctx.fillText(`${e.kind} ${id} @ ${e.t.toFixed(1)} s`, X(p[0]) + 8, Y(p[1]) - 6);
      });
    }
  }
  return fig;
}
