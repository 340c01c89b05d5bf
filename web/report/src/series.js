// The formation, safety and DVS plots of a run: the report draws them once, the live page each
// second as the series grow.
import { el } from "./dom.js";
import { linePlot } from "./plots.js";

const hasData = (values) => values.some((v) => v !== null && Number.isFinite(v));

// The events after the start, as marks on every plot over time.
export function eventMarks(data) {
  return data.events.filter((e) => e.t > 0).map((e) => ({ x: e.t, label: `${e.kind} ${e.agents.join(",")}` }));
}

// e_dist, the closest pair against 2 r_a and the obstacle clearance against r_a. marks: the
// events' marks, an array the live page keeps up to date.
export function safetyPlots(parent, data, marks = eventMarks(data)) {
  const th = data.thresholds;
  const s = data.safety;
  linePlot(parent, "e_dist", s.t, [{ label: "e_dist", values: s.e_dist, color: "#1f77b4" }], { yLabel: "e_dist", yFrom0: true, marks });
  linePlot(parent, "agent_distance", s.t, [{ label: "min agent distance [m]", values: s.min_agent_distance, color: "#ff7f0e" }],
    { yLabel: "m", yFrom0: true, marks, limits: [{ value: th.agent_distance, label: `collision below ${th.agent_distance} m (2 r_a)` }] });
  if (hasData(s.min_obstacle_clearance))
    linePlot(parent, "obstacle_clearance", s.t, [{ label: "min obstacle clearance [m]", values: s.min_obstacle_clearance, color: "#2ca02c" }],
      { yLabel: "m", yFrom0: true, marks, limits: [{ value: th.obstacle_clearance, label: `collision below ${th.obstacle_clearance} m (r_a)` }] });
  else parent.append(el("p", { class: "note" }, "No obstacle clearance: the world has no obstacles."));
}

// The DVS's scale r(t) and stretch α(t).
export function dvsPlots(parent, data, marks = eventMarks(data)) {
  linePlot(parent, "dvs_r", data.dvs.t, [{ label: "r", values: data.dvs.r, color: "#9467bd" }], { yLabel: "r", yFrom0: true, marks });
  linePlot(parent, "dvs_alpha", data.dvs.t, [{ label: "α", values: data.dvs.alpha, color: "#d62728" }], { yLabel: "α", marks });
}
