// dg-viz's live page: the mission as it flies, from dg-viz's own WebSocket (Foxglove protocol,
// @foxglove/ws-protocol's client). It gathers the drones, the DVS, the safety series and the events
// into the shape of a report's data and draws the report's top view, plots and 3-D view from it:
// the 3-D view ten times a second, the rest each second (the plots are made once, when the series
// have data, and redrawn as their arrays grow). A lost connection is retried.
import { FoxgloveClient } from "@foxglove/ws-protocol";
import { el, fmt, section } from "./dom.js";
import { replay } from "./replay.js";
import { dvsPlots, eventMarks, safetyPlots } from "./series.js";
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
  const top = el("div");
  section(app, "Top view", "The drones to scale (radius r_a) and their paths so far, obstacles in grey, the goal (+).").append(top);
  const series = section(app, "Formation, safety and the DVS", "The report's series, growing as the mission flies: each point the worst of its five 100 Hz samples; dashed black: collision limits; grey: events.");
  const view = replay(section(app, "3-D view", "Drag to orbit, scroll to zoom."), data, { live: true });

  let changed = false, plotted = false;
  const marks = [];
  const redraw = () => {
    if (!changed) return;
    changed = false;
    top.replaceChildren();
    topView(top, "topview", data, { t: endTime(data) });
    marks.splice(0, marks.length, ...eventMarks(data));
    if (!plotted && data.safety.t.length > 1 && data.dvs.t.length > 1) {
      plotted = true;
      safetyPlots(series, data, marks);
      dvsPlots(series, data, marks);
    }
    for (const plot of series.querySelectorAll("[data-plot]")) plot.uplot.setData(plot.uplot.data);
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
