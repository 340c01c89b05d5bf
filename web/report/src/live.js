// dg-viz's live page: the mission as it flies, from dg-viz's own WebSocket (Foxglove protocol,
// @foxglove/ws-protocol's client). It gathers the drones, the DVS, the safety series and the events
// into the shape of a report's data and draws the report's top view, plots and 3-D view from it:
// the 3-D view ten times a second, the rest each second. A lost connection is retried.
import { FoxgloveClient } from "@foxglove/ws-protocol";
import { el, fmt, section } from "./dom.js";
import { linePlot } from "./plots.js";
import { replay } from "./replay.js";
import { topView } from "./topview.js";
import { endTime } from "./tracks.js";

const CHANNELS = ["/drones", "/dvs", "/safety", "/events"];
const RETRY_MS = 1000;

function seconds(ns) {
  return Number(ns) / 1e9;
}

// The messages, into data (the report's layout: agents[{id, t, x, y, z}], dvs, safety, events).
function gather(data, topic, t, m) {
  if (topic === "/drones") {
    for (const e of m.entities) {
      const id = Number(e.id.split("/")[1]);
      let a = data.agents.find((x) => x.id === id);
      if (!a) data.agents.push((a = { id, t: [], x: [], y: [], z: [] }));
      const p = e.spheres[0].pose.position;
      a.t.push(t), a.x.push(p.x), a.y.push(p.y), a.z.push(p.z);
    }
    data.agents.sort((a, b) => a.id - b.id);
  } else if (topic === "/dvs") {
    data.dvs.t.push(m.t), data.dvs.r.push(m.r), data.dvs.alpha.push(m.alpha);
  } else if (topic === "/safety") {
    for (const k of ["e_dist", "min_agent_distance", "min_obstacle_clearance"]) data.safety[k].push(m[k]);
    data.safety.t.push(m.t);
  } else if (topic === "/events") {
    data.events.push({ ...m, positions: m.positions.map((p) => [p.x, p.y, p.z]) });
  }
}

function plots(parent, data) {
  parent.replaceChildren();
  const th = data.thresholds;
  const marks = data.events.filter((e) => e.t > 0).map((e) => ({ x: e.t, label: `${e.kind} ${e.agents.join(",")}` }));
  const s = data.safety;
  linePlot(parent, "e_dist", s.t, [{ label: "e_dist", values: s.e_dist, color: "#1f77b4" }], { yLabel: "e_dist", yFrom0: true, marks });
  linePlot(parent, "agent_distance", s.t, [{ label: "min agent distance [m]", values: s.min_agent_distance, color: "#ff7f0e" }],
    { yLabel: "m", yFrom0: true, marks, limits: [{ value: th.agent_distance, label: `collision below ${th.agent_distance} m (2 r_a)` }] });
  linePlot(parent, "dvs_r", data.dvs.t, [{ label: "r", values: data.dvs.r, color: "#9467bd" }], { yLabel: "r", yFrom0: true, marks });
}

export function renderLive(app, page) {
  const data = {
    ...page,
    agents: [],
    dvs: { t: [], r: [], alpha: [] },
    safety: { t: [], e_dist: [], min_agent_distance: [], min_obstacle_clearance: [] },
    events: [],
  };
  const status = el("span", { class: "note" }, "connecting…");
  app.append(el("h1", {}, `Live: ${page.title} `), el("p", {}, status));
  const top = section(app, "Top view", "The drones to scale (radius r_a) and their paths so far, obstacles in grey, the goal (+).");
  const series = section(app, "Formation and safety", "e_dist, the closest pair against 2 r_a, the DVS scale r, growing as the mission flies.");
  const view = replay(section(app, "3-D view", "Drag to orbit, scroll to zoom."), data, { live: true });

  let changed = false;
  const redraw = () => {
    if (!changed) return;
    changed = false;
    top.replaceChildren();
    topView(top, "topview", data, { t: endTime(data) });
    plots(series, data);
    const n = data.agents.filter((a) => a.t.length && a.t[a.t.length - 1] >= endTime(data) - 0.2).length;
    status.textContent = `t = ${fmt(endTime(data), 1)} s, ${n} drones flying, ${data.events.length} events`;
  };
  setInterval(redraw, 1000);
  if (view) setInterval(() => changed && view.update(), 100);

  const connect = () => {
    const url = `ws://${location.host}/`;
    const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
    const topics = new Map();  // subscription id -> topic
    client.on("advertise", (channels) => {
      for (const c of channels) if (CHANNELS.includes(c.topic)) topics.set(client.subscribe(c.id), c.topic);
      status.textContent = `connected to ${url}, waiting for the mission`;
    });
    const decoder = new TextDecoder();
    client.on("message", ({ subscriptionId, timestamp, data: bytes }) => {
      const topic = topics.get(subscriptionId);
      if (!topic) return;
      gather(data, topic, seconds(timestamp), JSON.parse(decoder.decode(bytes)));
      changed = true;
    });
    client.on("close", () => {
      status.textContent = `disconnected from ${url}; retrying`;
      setTimeout(connect, RETRY_MS);
    });
  };
  connect();
}
