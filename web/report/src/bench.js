// The page of a benchmark's JSON: dg-bench gap (success and flight time per gap width and method),
// dg-bench paas (PAAS time per shape and agent count), dg-bench scale (cost per swarm size) or
// dg-latency (end-to-end latency per cloud size). A table with every record, and plots of the
// numbers the benchmark is about.
import { PALETTE } from "./colors.js";
import { el, fmt, section, table } from "./dom.js";
import { linePlot } from "./plots.js";

const GAP_RADIUS = 0.2;  // m: r_a of every gap trial (services/bench/gap.hpp)

// One series per group over the sorted union of x, null where a group has no record.
function bySeries(rows, xKey, groupKey, yKey) {
  const x = [...new Set(rows.map((r) => r[xKey]))].sort((a, b) => a - b);
  const groups = [...new Set(rows.map((r) => r[groupKey]))];
  return {
    x,
    series: groups.map((g, i) => ({
      label: String(g),
      color: PALETTE[i % PALETTE.length],
      values: x.map((v) => rows.find((r) => r[groupKey] === g && r[xKey] === v)?.[yKey] ?? null),
    })),
  };
}

function plotBy(parent, name, rows, xKey, groupKey, yKey, opts) {
  const { x, series } = bySeries(rows, xKey, groupKey, yKey);
  linePlot(parent, name, x, series, opts);
}

function gap(app, rows) {
  const s = section(app, "Narrow gaps (dg-bench gap)", `${rows[0].formation}, ${rows[0].trials} trials per width and method.`);
  plotBy(s, "gap_success", rows, "width", "method", "success_rate", { xLabel: "gap width [m]", yLabel: "success rate", yFrom0: true });
  plotBy(s, "gap_t_f", rows, "width", "method", "t_f_mean", { xLabel: "gap width [m]", yLabel: "t_f mean [s]" });
  plotBy(s, "gap_clearance", rows, "width", "method", "min_clearance", { xLabel: "gap width [m]", yLabel: "worst clearance [m]", yFrom0: true,
    limits: [{ value: GAP_RADIUS, label: `collision below ${GAP_RADIUS} m (r_a)` }] });
  s.append(table(["method", "width m", "trials", "success %", "t_f s (mean ± std)", "min clearance m", "min agent distance m"],
    rows.map((r) => [r.method, fmt(r.width, 2), r.trials, fmt(100 * r.success_rate, 0), r.t_f_mean === null ? "–" : `${fmt(r.t_f_mean, 2)} ± ${fmt(r.t_f_std, 2)}`, fmt(r.min_clearance), fmt(r.min_agent_distance)])));
}

function paas(app, rows) {
  const s = section(app, "PAAS (dg-bench paas)", "Partition + scale + assign per shape and agent count.");
  plotBy(s, "paas_max_ms", rows, "n", "shape", "max_ms", { xLabel: "agents", yLabel: "max ms", xLog: true, yFrom0: true });
  plotBy(s, "paas_mean_ms", rows, "n", "shape", "mean_ms", { xLabel: "agents", yLabel: "mean ms", xLog: true, yFrom0: true });
  s.append(table(["shape", "n", "mean ms", "max ms", "min spacing m", "l_s m", "r m", "inside", "energy vs converged"],
    rows.map((r) => [r.shape, r.n, fmt(r.mean_ms, 2), fmt(r.max_ms, 2), fmt(r.min_spacing, 4), fmt(r.l_s), fmt(r.r, 2), r.inside ? "yes" : "NO", `${fmt(100 * (r.energy / r.energy_converged - 1), 3)} %`])));
}

const REAL_TIME_SHARE = 0.1;  // of real time the largest swarm must keep up with (issue 34)

function scale(app, rows) {
  const s = section(app, "Scale (dg-bench scale)", `${rows[0].sim_s} mission seconds per size, in the in-process runner.`);
  const sorted = [...rows].sort((a, b) => a.agents - b.agents);
  for (const world of [...new Set(sorted.map((r) => r.world))]) {
    const of = sorted.filter((r) => r.world === world);
    const keys = [["replan_median_ms", "agent replan median"], ["replan_p99_ms", "agent replan p99"],
      ["guidance_ms", "guidance cycle median"], ["paas_ms_per_event", "PAAS per event"]];
    linePlot(s, `scale_ms_${world}`, of.map((r) => r.agents),
      keys.map(([k, label], i) => ({ label, color: PALETTE[i], values: of.map((r) => r[k]) })),
      { xLabel: `drones (${world})`, yLabel: "ms", xLog: true, yLog: true });
  }
  plotBy(s, "scale_wall", sorted, "agents", "world", "wall_per_sim_s", { xLabel: "drones", yLabel: "wall s per mission s",
    xLog: true, yLog: true, limits: [{ value: 1 / REAL_TIME_SHARE, label: `${REAL_TIME_SHARE} x real time` }] });
  s.append(table(["drones", "world", "wall / mission s", "replan md ms", "replan p99 ms", "guidance ms", "PAAS / event ms",
    "swarm evals / replan", "RSS MB", "collisions agent / obstacle"],
    sorted.map((r) => [r.agents, r.world, fmt(r.wall_per_sim_s, 2), fmt(r.replan_median_ms, 2), fmt(r.replan_p99_ms, 2),
      fmt(r.guidance_ms, 2), fmt(r.paas_ms_per_event, 2), fmt(r.swarm_evaluations_per_replan, 0), fmt(r.max_rss_mb, 0),
      `${r.collisions.agent} / ${r.collisions.obstacle}`])));
}

function latency(app, rows) {
  const s = section(app, "Latency (dg-latency)", "End to end, per point cloud size.");
  const sorted = [...rows].sort((a, b) => a.points - b.points);
  const x = sorted.map((r) => r.points);
  const keys = ["avg_ms", "p50_ms", "p99_ms", "max_ms"];
  linePlot(s, "latency", x, keys.map((k, i) => ({ label: k, color: PALETTE[i], values: sorted.map((r) => r[k]) })),
    { xLabel: "points per cloud", yLabel: "ms", xLog: true, yFrom0: true });
  s.append(table(["points", "samples", "avg ms", "min ms", "p50 ms", "p99 ms", "max ms"],
    sorted.map((r) => [r.points, r.samples, fmt(r.avg_ms, 2), fmt(r.min_ms, 2), fmt(r.p50_ms, 2), fmt(r.p99_ms, 2), fmt(r.max_ms, 2)])));
}

export function renderBench(app, data) {
  app.append(el("h1", {}, `Benchmark ${data.title}`));
  ({ gap, paas, scale, latency })[data.bench](app, data.rows);
}
