// The page of one run: summary, top view, snapshots at each event, the safety and formation series
// against their limits, the DVS, compute time per component, and the 3-D replay.
import { agentColor } from "./colors.js";
import { el, fmt, section, table } from "./dom.js";
import { barChart } from "./plots.js";
import { replay } from "./replay.js";
import { dvsPlots, safetyPlots } from "./series.js";
import { topView } from "./topview.js";
import { endTime } from "./tracks.js";

const SNAPSHOT_AFTER = 3;  // s after an event that never recovered (the paper's recovery budget)

function summary(parent, data) {
  const m = data.metrics;
  const th = data.thresholds;
  const ok = (good) => el("span", { class: good ? "ok" : "bad" }, good ? "ok" : "VIOLATED");
  const rows = [
    ["success", el("span", { class: m.success ? "ok" : "bad" }, m.success ? "yes" : "NO")],
    ...(m.failures && m.failures.length ? [["why it failed", el("span", { class: "bad" }, m.failures.join("; "))]] : []),
    ["collisions (obstacle / agent)", `${m.collisions.obstacle} / ${m.collisions.agent}`],
    ...(m.outside_bounds === undefined ? [] : [["times a drone left the mission box", String(m.outside_bounds)]]),
    ["flight time t_f", m.t_f === null ? "not formed at the goal" : `${fmt(m.t_f, 2)} s`],
    ["final formation error e_dist", fmt(m.e_dist_final, 4)],
    [`min obstacle clearance (limit ${th.obstacle_clearance} m)`,
      el("span", {}, `${fmt(m.min_obstacle_clearance)} m `, m.min_obstacle_clearance === null ? "" : ok(m.min_obstacle_clearance >= th.obstacle_clearance))],
    [`min agent distance (limit ${th.agent_distance} m)`,
      el("span", {}, `${fmt(m.min_agent_distance)} m `, m.min_agent_distance === null ? "" : ok(m.min_agent_distance >= th.agent_distance))],
    ...(m.safety_filter ? [["last-line filter: control steps changed / all, largest change",
      `${m.safety_filter.activations} / ${m.safety_filter.calls}, ${fmt(m.safety_filter.max_correction, 2)} m/s²`]] : []),
    ["drones", String(data.agents.length)],
    ["simulated / wall time", `${fmt(m.sim_seconds, 1)} s / ${fmt(m.wall_seconds, 1)} s`],
  ];
  parent.append(table(["", ""], rows));
  if (m.recovery.length)
    parent.append(
      el("h3", {}, "Recovery after each event"),
      table(["t [s]", "event", "drones", "recovered after [s]"],
        m.recovery.map((r) => [fmt(r.t, 2), r.kind, `${r.n_before} → ${r.n_after}`, r.seconds === null ? "never" : fmt(r.seconds, 2)])),
    );
}

function legend(data) {
  return el("p", { class: "legend" }, ...data.agents.map((a) => el("span", { style: `color:${agentColor(a.id)}` }, `● ${a.id} `)));
}

// The time an event's formation had settled: its recovery, else a few seconds on.
function settled(data, e) {
  const r = data.metrics.recovery.find((x) => Math.abs(x.t - e.t) < 1e-6 && x.kind === e.kind);
  const tEnd = endTime(data);
  if (r && r.seconds !== null) return { t: Math.min(tEnd, e.t + r.seconds), what: `recovered, +${r.seconds.toFixed(2)} s` };
  return { t: Math.min(tEnd, e.t + SNAPSHOT_AFTER), what: `+${SNAPSHOT_AFTER} s` };
}

function snapshots(parent, data) {
  const width = Math.max(300, Math.floor(((parent.clientWidth || 1000) - 40) / 2));  // two a row
  data.events.forEach((e, i) => {
    const row = el("div", { class: "snapshots" });
    parent.append(el("h3", {}, `${e.t === 0 ? "start" : e.kind} of ${e.agents.join(", ")} at ${e.t.toFixed(2)} s`), row);
    topView(row, `snapshot-${i}-at`, data, { t: e.t, width, caption: `t = ${e.t.toFixed(2)} s` });
    const after = settled(data, e);
    topView(row, `snapshot-${i}-after`, data, { t: after.t, width, caption: `t = ${after.t.toFixed(2)} s (${after.what})` });
  });
  const tEnd = endTime(data);
  const row = el("div", { class: "snapshots" });
  parent.append(el("h3", {}, "end"), row);
  topView(row, "snapshot-end", data, { t: tEnd, width, caption: `t = ${tEnd.toFixed(2)} s` });
}

export function renderRun(app, data) {
  const m = data.metrics;
  app.append(el("h1", {}, `Run ${data.title} `, el("span", { class: m.success ? "ok" : "bad" }, m.success ? "success" : "FAILED")));

  summary(section(app, "Summary", "metrics.json of the run (design.md §7)"), data);

  const top = section(app, "Top view", "Flown paths (hollow circle: start, dot: end), obstacles in grey, the goal (+) with its 0.5 m tolerance; + joins, × leaves.");
  top.append(legend(data));
  topView(top, "topview", data);

  snapshots(section(app, "Snapshots at each event", "Positions to scale (radius r_a) at the event and once the formation recovered; the paths so far are faded."), data);

  safetyPlots(section(app, "Formation and safety over time", "Each sample bucket keeps its worst value: max e_dist, min distances. Dashed black: collision limits; grey: events."), data);
  dvsPlots(section(app, "Distributed virtual structure", "Scale r(t) and affine deformation α(t) of the DVS that guidance plans."), data);

  const names = Object.keys(m.compute);
  const compute = section(app, "Compute time per component", "Wall time per cycle on this machine.");
  if (names.length) {
    barChart(compute, "compute", names, [
      { label: "mean", color: "#1f77b4", values: names.map((n) => m.compute[n].mean_ms) },
      { label: "p99", color: "#ff7f0e", values: names.map((n) => m.compute[n].p99_ms) },
      { label: "max", color: "#d62728", values: names.map((n) => m.compute[n].max_ms) },
    ], "ms");
    compute.append(table(["component", "mean ms", "median ms", "p99 ms", "max ms"],
      names.map((n) => [n, fmt(m.compute[n].mean_ms), fmt(m.compute[n].median_ms), fmt(m.compute[n].p99_ms), fmt(m.compute[n].max_ms)])));
  } else compute.append(el("p", { class: "note" }, "No compute times in this run (dg-record does not have them)."));

  replay(section(app, "3-D replay", "Drag to orbit, scroll to zoom; the slider sets the time."), data);

  const params = section(app, "Parameters", "params.yaml of the run: what every planner flew (docs/design.md §6.4).");
  if (data.params) params.append(el("details", {}, el("summary", {}, "params.yaml"), el("pre", {}, data.params)));
  else params.append(el("p", { class: "note" }, "This run folder has no params.yaml."));
}
