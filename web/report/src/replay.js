// The 3-D replay (three.js, z up): obstacles, the mission box, the goal, every drone as a sphere of
// radius r_a with its trail, and a time slider with play at 1x, 2x or 4x. It renders on demand
// (slider, orbit, playback), so an idle page costs nothing. Live (dg-viz's page), there is no slider:
// the returned update() takes in the drones and samples that arrived and shows the latest time.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { agentColor, GOAL, OBSTACLE } from "./colors.js";
import { endTime, positionAt, samplesUntil } from "./tracks.js";

const HEIGHT = 480;

function webglAvailable() {
  try {
    return !!document.createElement("canvas").getContext("webgl2");
  } catch {
    return false;
  }
}

export function replay(parent, data, { live = false } = {}) {
  const wrap = document.createElement("div");
  wrap.className = "replay";
  parent.append(wrap);
  if (!webglAvailable()) {
    wrap.textContent = "The 3-D replay needs WebGL 2, which this browser does not offer.";
    return;
  }
  const view = document.createElement("div");
  view.dataset.plot = "replay";
  wrap.append(view);
  const { world } = data;
  const [x0, y0, z0] = world.bounds.min, [x1, y1, z1] = world.bounds.max;
  const center = new THREE.Vector3((x0 + x1) / 2, (y0 + y1) / 2, z0);

  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const width = () => Math.max(320, view.clientWidth || 900);
  renderer.setSize(width(), HEIGHT);
  view.append(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf7f7f9);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.set(x0 - 5, y0 - 8, z1 + 12);
  scene.add(sun);

  const size = Math.max(x1 - x0, y1 - y0);
  const grid = [];  // 1 m on the ground, within the mission box
  for (let x = Math.ceil(x0); x <= x1; x++) grid.push(x, y0, z0, x, y1, z0);
  for (let y = Math.ceil(y0); y <= y1; y++) grid.push(x0, y, z0, x1, y, z0);
  const gridGeometry = new THREE.BufferGeometry();
  gridGeometry.setAttribute("position", new THREE.Float32BufferAttribute(grid, 3));
  scene.add(new THREE.LineSegments(gridGeometry, new THREE.LineBasicMaterial({ color: 0xdddddd })));
  const box = new THREE.Box3(new THREE.Vector3(x0, y0, z0), new THREE.Vector3(x1, y1, z1));
  scene.add(new THREE.Box3Helper(box, 0x888888));

  const obstacle = new THREE.MeshStandardMaterial({ color: OBSTACLE, transparent: true, opacity: 0.85 });
  for (const b of world.boxes) {
    const m = new THREE.Mesh(new THREE.BoxGeometry(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]), obstacle);
    m.position.set((b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2, (b.min[2] + b.max[2]) / 2);
    scene.add(m);
  }
  for (const c of world.cylinders) {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(c.radius, c.radius, c.z[1] - c.z[0], 32), obstacle);
    m.rotation.x = Math.PI / 2;  // three's cylinders stand along y
    m.position.set(c.center[0], c.center[1], (c.z[0] + c.z[1]) / 2);
    scene.add(m);
  }
  const goal = new THREE.Mesh(
    new THREE.SphereGeometry(0.25, 24, 16),
    new THREE.MeshStandardMaterial({ color: GOAL, transparent: true, opacity: 0.5 }),
  );
  goal.position.set(...world.goal);
  scene.add(goal);

  const sphere = new THREE.SphereGeometry(world.agent_radius, 24, 16);
  const drones = new Map();  // id -> { track, body, trail, samples }
  const sync = () => {
    for (const a of data.agents) {
      let d = drones.get(a.id);
      if (!d) {
        const color = new THREE.Color(agentColor(a.id));
        d = { track: a, body: new THREE.Mesh(sphere, new THREE.MeshStandardMaterial({ color })), samples: -1 };
        d.trail = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color }));
        scene.add(d.body, d.trail);
        drones.set(a.id, d);
      }
      if (d.samples === a.t.length) continue;
      const points = new Float32Array(a.t.length * 3);
      a.t.forEach((_, i) => points.set([a.x[i], a.y[i], a.z[i]], 3 * i));
      d.trail.geometry.setAttribute("position", new THREE.BufferAttribute(points, 3));
      d.trail.geometry.computeBoundingSphere();
      d.samples = a.t.length;
    }
  };
  sync();

  const camera = new THREE.PerspectiveCamera(45, width() / HEIGHT, 0.1, 500);
  camera.up.set(0, 0, 1);
  camera.position.set(center.x - 0.1 * size, center.y - 0.8 * size, z1 + 0.45 * size);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();

  let t = endTime(data);
  const render = () => {
    for (const d of drones.values()) {
      const p = positionAt(d.track, t);
      d.body.visible = !!p;
      if (p) d.body.position.set(...p);
      d.trail.geometry.setDrawRange(0, samplesUntil(d.track, t));
    }
    renderer.render(scene, camera);
  };
  controls.addEventListener("change", render);
  const resize = () => {
    camera.aspect = width() / HEIGHT;
    camera.updateProjectionMatrix();
    renderer.setSize(width(), HEIGHT);
    render();
  };
  new ResizeObserver(resize).observe(view);
  if (live) {
    render();
    return {
      update() {
        sync();
        t = endTime(data);
        render();
      },
    };
  }

  const tEnd = t;

  const bar = document.createElement("div");
  bar.className = "controls";
  const play = document.createElement("button");
  play.textContent = "▶ play";
  const slider = document.createElement("input");
  Object.assign(slider, { type: "range", min: "0", max: String(tEnd), step: "0.05", value: String(t) });
  const speed = document.createElement("select");
  for (const v of [1, 2, 4]) speed.append(new Option(`${v}x`, String(v)));
  const label = document.createElement("span");
  const show = () => {
    label.textContent = `t = ${t.toFixed(2)} s / ${tEnd.toFixed(1)} s`;
    slider.value = String(t);
    render();
  };
  slider.addEventListener("input", () => {
    t = Number(slider.value);
    show();
  });
  let playing = false, last = 0;
  const step = (now) => {
    if (!playing) return;
    t = Math.min(tEnd, t + ((now - last) / 1000) * Number(speed.value));
    last = now;
    show();
    if (t >= tEnd) toggle();
    else requestAnimationFrame(step);
  };
  const toggle = () => {
    playing = !playing;
    play.textContent = playing ? "❚❚ pause" : "▶ play";
    if (playing) {
      if (t >= tEnd) t = 0;
      last = performance.now();
      requestAnimationFrame(step);
    }
  };
  play.addEventListener("click", toggle);
  bar.append(play, slider, speed, label);
  wrap.append(bar);
  show();
  return null;
}
