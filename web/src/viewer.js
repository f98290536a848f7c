// The replay viewer: three.js scene of the world, value voxels, trajectory, tour, frontiers,
// target and detections at a time chosen with the slider; keyframe images; VLM timeline.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { readReplayBytes, latestAt, countAt, valuesAt, duration } from './replay.js';

const COLOURS = { trajectory: 0xff00ff, tour: 0xffffff, target: 0xff2828, detection: 0xffa500, frontier: 0x00c8ff };
const VALUE_STOPS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
const MAX_VOXELS = 200000;

// State the browser test reads.
const status = { ready: false, error: null, records: 0, time: 0, voxels: 0, world: false };
window.__airhunt = status;

const $ = (id) => document.getElementById(id);

function showError(message) {
  status.error = message;
  const box = $('error');
  box.textContent = message;
  box.hidden = false;
  // A message for people in the console too, but not console.error: the page handled it.
  console.warn(message);
}

function valueColour(v) {
  const x = Math.min(1, Math.max(0, v)) * (VALUE_STOPS.length - 1);
  const i = Math.min(Math.floor(x), VALUE_STOPS.length - 2);
  const f = x - i;
  const c = VALUE_STOPS[i].map((a, k) => ((1 - f) * a + f * VALUE_STOPS[i + 1][k]) / 255);
  return new THREE.Color(c[0], c[1], c[2]);
}

const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
$('scene').appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1c1c1c);
const camera = new THREE.PerspectiveCamera(50, 1, 0.5, 5000);
camera.up.set(0, 0, 1);  // the world frame is z-up
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.0);
sun.position.set(200, -100, 300);
scene.add(sun);

function resize() {
  const el = $('scene');
  const w = Math.max(1, el.clientWidth), h = Math.max(1, el.clientHeight);
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', () => { resize(); render(); });

function base64Bytes(b64) {
  const s = atob(b64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
  return out;
}

function buildWorld(w) {
  const geo = new THREE.PlaneGeometry(w.nx * w.cell_m, w.ny * w.cell_m, w.nx - 1, w.ny - 1);
  const pos = geo.attributes.position;
  const rgb = base64Bytes(w.rgb);
  const colours = new Float32Array(pos.count * 3);
  // PlaneGeometry vertices run row by row from +y down to -y; raster row 0 is at min y.
  for (let i = 0; i < pos.count; ++i) {
    const ix = i % w.nx, row = Math.floor(i / w.nx), iy = w.ny - 1 - row;
    const cell = iy * w.nx + ix;
    pos.setXYZ(i, w.min_xy[0] + (ix + 0.5) * w.cell_m, w.min_xy[1] + (iy + 0.5) * w.cell_m, w.height_dm[cell] / 10);
    colours[3 * i] = rgb[3 * cell] / 255;
    colours[3 * i + 1] = rgb[3 * cell + 1] / 255;
    colours[3 * i + 2] = rgb[3 * cell + 2] / 255;
  }
  geo.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  geo.computeVertexNormals();
  const mesh = new THREE.Mesh(geo, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide }));
  scene.add(mesh);
  status.world = true;
}

// The replay's own world (format 2): the ground raster as a texture on z = 0, structures as
// instanced boxes, trees as trunk cylinders and crown cones, objects as boxes.
function buildWorldRecord(w) {
  const g = w.ground;
  const group = new THREE.Group();
  const palette = new Map(w.palette.map(([label, rgb]) => [label, rgb]));
  const pixels = new Uint8Array(g.nx * g.ny * 4);
  let k = 0;
  for (let i = 0; i < g.rle.length; i += 2) {
    const rgb = palette.get(g.rle[i]) ?? 0x5a5a5a;
    for (let n = 0; n < g.rle[i + 1]; ++n, ++k) {
      pixels[4 * k] = (rgb >> 16) & 255; pixels[4 * k + 1] = (rgb >> 8) & 255; pixels[4 * k + 2] = rgb & 255; pixels[4 * k + 3] = 255;
    }
  }
  const tex = new THREE.DataTexture(pixels, g.nx, g.ny, THREE.RGBAFormat);
  tex.magFilter = THREE.NearestFilter;
  tex.colorSpace = THREE.SRGBColorSpace;
  tex.needsUpdate = true;
  // Row 0 of the raster is at min y, which is the texture's v = 0: no flip.
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(g.nx * g.cell_m, g.ny * g.cell_m),
    new THREE.MeshLambertMaterial({ map: tex }));
  ground.position.set(g.min_xy[0] + 0.5 * g.nx * g.cell_m, g.min_xy[1] + 0.5 * g.ny * g.cell_m, -0.02);
  group.add(ground);

  const boxes = w.prims.filter((p) => p[0] !== 1);
  const trees = w.prims.filter((p) => p[0] === 1);
  const colour = (rgb) => new THREE.Color().setRGB(((rgb >> 16) & 255) / 255, ((rgb >> 8) & 255) / 255, (rgb & 255) / 255, THREE.SRGBColorSpace);
  const m = new THREE.Matrix4(), q = new THREE.Quaternion(), z = new THREE.Vector3(0, 0, 1);
  if (boxes.length) {
    const geo = new THREE.BoxGeometry(1, 1, 1);
    geo.translate(0, 0, 0.5);  // base at the origin
    const mesh = new THREE.InstancedMesh(geo, new THREE.MeshLambertMaterial({ color: 0xffffff }), boxes.length);
    boxes.forEach((p, i) => {
      q.setFromAxisAngle(z, p[7]);
      m.compose(new THREE.Vector3(p[1], p[2], p[3]), q, new THREE.Vector3(Math.max(p[4], 0.05), Math.max(p[5], 0.05), Math.max(p[6], 0.05)));
      mesh.setMatrixAt(i, m);
      mesh.setColorAt(i, colour(p[0] === 0 ? p[9] : p[8]));
    });
    group.add(mesh);
  }
  if (trees.length) {
    const trunkGeo = new THREE.CylinderGeometry(0.1, 0.1, 1, 6);
    trunkGeo.rotateX(Math.PI / 2); trunkGeo.translate(0, 0, 0.5);
    const crownGeo = new THREE.ConeGeometry(0.5, 1, 8);
    crownGeo.rotateX(Math.PI / 2); crownGeo.translate(0, 0, 0.5);
    const trunks = new THREE.InstancedMesh(trunkGeo, new THREE.MeshLambertMaterial({ color: 0xffffff }), trees.length);
    const crowns = new THREE.InstancedMesh(crownGeo, new THREE.MeshLambertMaterial({ color: 0xffffff }), trees.length);
    trees.forEach((p, i) => {
      const d = Math.max(p[4], 0.5), h = Math.max(p[6], 0.5);
      m.compose(new THREE.Vector3(p[1], p[2], p[3]), q.identity(), new THREE.Vector3(d, d, 0.45 * h));
      trunks.setMatrixAt(i, m); trunks.setColorAt(i, colour(p[8]));
      m.compose(new THREE.Vector3(p[1], p[2], p[3] + 0.3 * h), q.identity(), new THREE.Vector3(d, d, 0.7 * h));
      crowns.setMatrixAt(i, m); crowns.setColorAt(i, colour(p[9]));
    });
    group.add(trunks, crowns);
  }
  scene.add(group);
  status.world = true;
  status.worldPrimitives = w.prims.length;
}

let log = null;
let total = 0;
const layers = {};

function lineFrom(points, colour, width = 1) {
  const geo = new THREE.BufferGeometry().setFromPoints(points);
  const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: colour, linewidth: width }));
  scene.add(line);
  return line;
}

function setupLayers() {
  const pts = log.poses.map((p) => new THREE.Vector3(p.p[0], p.p[1], p.p[2]));
  layers.trajectory = lineFrom(pts.length ? pts : [new THREE.Vector3()], COLOURS.trajectory, 3);
  // A thick trail of small boxes along the path so that it reads at any zoom (WebGL lines are 1 px).
  const trailGeo = new THREE.BoxGeometry(1.2, 1.2, 1.2);
  layers.trail = new THREE.InstancedMesh(trailGeo, new THREE.MeshBasicMaterial({ color: COLOURS.trajectory }), Math.max(1, pts.length));
  const m = new THREE.Matrix4();
  pts.forEach((p, i) => { m.makeTranslation(p.x, p.y, p.z); layers.trail.setMatrixAt(i, m); });
  scene.add(layers.trail);
  layers.tour = lineFrom([new THREE.Vector3(), new THREE.Vector3()], COLOURS.tour);
  layers.drone = new THREE.Mesh(new THREE.ConeGeometry(1.5, 4, 12), new THREE.MeshLambertMaterial({ color: 0xffffff }));
  scene.add(layers.drone);
  const res = log.values.length ? log.values[0].res : (log.header.value_resolution_m || 0.4);
  layers.res = res;
  layers.voxels = new THREE.InstancedMesh(new THREE.BoxGeometry(res, res, res), new THREE.MeshLambertMaterial({ color: 0xffffff }), MAX_VOXELS);
  layers.voxels.count = 0;
  scene.add(layers.voxels);
  layers.frontiers = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ size: 6, sizeAttenuation: false, vertexColors: true }));
  scene.add(layers.frontiers);
  layers.detections = new THREE.Group();
  scene.add(layers.detections);
  const b = log.header.target && log.header.target.box;
  if (b) {
    const size = new THREE.Vector3(b[3] - b[0], b[4] - b[1], b[5] - b[2]);
    const box = new THREE.Mesh(new THREE.BoxGeometry(Math.max(size.x, 0.5), Math.max(size.y, 0.5), Math.max(size.z, 0.5)),
      new THREE.MeshBasicMaterial({ color: COLOURS.target, wireframe: true }));
    box.position.set((b[0] + b[3]) / 2, (b[1] + b[4]) / 2, (b[2] + b[5]) / 2);
    scene.add(box);
    const ring = new THREE.Mesh(new THREE.RingGeometry(4, 5.5, 32), new THREE.MeshBasicMaterial({ color: COLOURS.target, side: THREE.DoubleSide }));
    ring.position.set(box.position.x, box.position.y, b[5] + 0.3);
    scene.add(ring);
  }
  const s = log.header.start;
  const start = new THREE.Mesh(new THREE.SphereGeometry(1.5, 12, 8), new THREE.MeshBasicMaterial({ color: 0x00c8ff }));
  start.position.set(s[0], s[1], s[2]);
  scene.add(start);
  // Frame the episode from above and to the south.
  const bbox = new THREE.Box3().setFromPoints([...pts, start.position]);
  const centre = bbox.getCenter(new THREE.Vector3());
  const span = Math.max(30, bbox.getSize(new THREE.Vector3()).length());
  controls.target.copy(centre);
  camera.position.set(centre.x, centre.y - 0.8 * span, centre.z + 0.9 * span);
  controls.update();
}

function updateVoxels(t) {
  const live = valuesAt(log, t);
  const mesh = layers.voxels;
  const m = new THREE.Matrix4();
  let n = 0;
  const r = layers.res;
  for (const [x, y, z, vq] of live.values()) {
    if (n >= MAX_VOXELS) break;
    m.makeTranslation((x + 0.5) * r, (y + 0.5) * r, (z + 0.5) * r);
    mesh.setMatrixAt(n, m);
    mesh.setColorAt(n, valueColour(vq / 255));
    n += 1;
  }
  mesh.count = n;
  mesh.instanceMatrix.needsUpdate = true;
  if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
  status.voxels = n;
}

function setTime(t) {
  t = Math.min(Math.max(0, t), total);
  status.time = t;
  $('time').value = String(t);
  $('clock').textContent = `${t.toFixed(1)} s / ${total.toFixed(1)} s`;
  const np = countAt(log.poses, t);
  layers.trajectory.geometry.setDrawRange(0, Math.max(1, np));
  layers.trail.count = np;
  const pose = latestAt(log.poses, t) || log.poses[0];
  if (pose) {
    layers.drone.position.set(pose.p[0], pose.p[1], pose.p[2] + 1);
    layers.drone.rotation.set(0, 0, pose.p[3] - Math.PI / 2);
    layers.drone.rotateX(-Math.PI / 2);
  }
  const tour = latestAt(log.tours, t);
  layers.tour.visible = !!tour;
  if (tour) layers.tour.geometry.setFromPoints(tour.wp.map((w) => new THREE.Vector3(w[0], w[1], w[2])));
  const cl = latestAt(log.clusters, t);
  const fpos = [], fcol = [];
  if (cl) for (const c of cl.c) { fpos.push(c.c[0], c.c[1], c.c[2]); const k = valueColour(c.v); fcol.push(k.r, k.g, k.b); }
  layers.frontiers.geometry.setAttribute('position', new THREE.Float32BufferAttribute(fpos, 3));
  layers.frontiers.geometry.setAttribute('color', new THREE.Float32BufferAttribute(fcol, 3));
  layers.detections.clear();
  for (const d of log.detections.slice(0, countAt(log.detections, t))) {
    const s = new THREE.Mesh(new THREE.SphereGeometry(0.8, 8, 6), new THREE.MeshBasicMaterial({ color: COLOURS.detection }));
    s.position.set(d.p[0], d.p[1], d.p[2]);
    layers.detections.add(s);
  }
  updateVoxels(t);
  // The latest VLM batch: every frame record sharing the latest frame's time (its send time).
  const last = countAt(log.frames, t);
  const batch = [];
  for (let i = last - 1; i >= 0 && log.frames[i].t === log.frames[last - 1].t; --i) batch.unshift(log.frames[i]);
  const img = $('frame');
  const srcOf = (f) => `data:image/${f.format === 'png' ? 'png' : 'jpeg'};base64,${f.data}`;
  if (batch.length) {
    const frame = batch[0];
    const src = srcOf(frame);
    if (img.src !== src) img.src = src;
    img.hidden = false;
    const taken = typeof frame.taken_t === 'number' ? `, taken at ${frame.taken_t.toFixed(1)} s` : '';
    $('frame-note').textContent = `${frame.camera} camera at ${frame.t.toFixed(1)} s${taken} ${frame.note || ''}` +
      (batch.length > 1 ? ` (+${batch.length - 1} more image(s) of this batch below)` : '');
  }
  const strip = $('frame-strip');
  if (strip) {
    const key = batch.slice(1).map((f) => `${f.t}/${f.taken_t}/${f.camera}`).join(';');
    if (strip.dataset.key !== key) {
      strip.dataset.key = key;
      strip.replaceChildren(...batch.slice(1).map((f) => {
        const el = document.createElement('img');
        el.src = srcOf(f);
        el.title = f.note || f.camera;
        return el;
      }));
    }
  }
  const tr = latestAt(log.transitions, t);
  const inFlight = log.vlm.filter((q) => q.send_t <= t && q.recv_t > t).length;
  $('state').textContent = `state: ${tr ? tr.to : '—'} · VLM queries in flight: ${inFlight}`;
  drawTimeline(t);
  render();
}

function drawTimeline(t) {
  const c = $('timeline');
  const g = c.getContext('2d');
  const W = c.width, H = c.height;
  g.clearRect(0, 0, W, H);
  const sx = (x) => (total > 0 ? (x / total) * (W - 10) + 5 : 5);
  const tasks = ['task0', 'task1', 'task2'];
  tasks.forEach((task, row) => {
    g.fillStyle = '#888';
    g.fillText(task, 2, 14 + row * 28);
    for (const q of log.vlm.filter((v) => v.task === task)) {
      g.fillStyle = q.status === 'ok' ? '#3fa7ff' : '#ff5555';
      g.fillRect(sx(q.send_t), 18 + row * 28 - 14, Math.max(2, sx(q.recv_t) - sx(q.send_t)), 10);
    }
  });
  // Drone speed: flight goes on while queries are in flight (the asynchronous architecture).
  const speeds = [];
  for (let i = 1; i < log.poses.length; ++i) {
    const a = log.poses[i - 1], b = log.poses[i];
    const dt = b.t - a.t;
    if (dt > 0) speeds.push([b.t, Math.hypot(b.p[0] - a.p[0], b.p[1] - a.p[1], b.p[2] - a.p[2]) / dt]);
  }
  const vmax = Math.max(0.1, ...speeds.map((s) => s[1]));
  g.strokeStyle = '#ff00ff';
  g.beginPath();
  speeds.forEach(([st, v], i) => { const y = H - 5 - (v / vmax) * 50; if (i === 0) g.moveTo(sx(st), y); else g.lineTo(sx(st), y); });
  g.stroke();
  g.strokeStyle = '#fff';
  g.beginPath(); g.moveTo(sx(t), 0); g.lineTo(sx(t), H); g.stroke();
}

function render() { renderer.render(scene, camera); }
controls.addEventListener('change', render);

let playing = false;
let lastTick = 0;
function tick(now) {
  if (!playing) return;
  const dt = lastTick ? (now - lastTick) / 1000 : 0;
  lastTick = now;
  const speed = Math.max(1, total / 60);  // a whole episode plays in about a minute
  if (status.time >= total) { playing = false; $('play').textContent = '▶ play'; return; }
  setTime(status.time + dt * speed);
  requestAnimationFrame(tick);
}
$('play').addEventListener('click', () => {
  if (!log) return;
  playing = !playing;
  $('play').textContent = playing ? '❚❚ pause' : '▶ play';
  if (playing) { if (status.time >= total) setTime(0); lastTick = 0; requestAnimationFrame(tick); }
});
$('time').addEventListener('input', (e) => setTime(parseFloat(e.target.value)));
status.setTime = (t) => setTime(t);

async function loadLog(buffer, source) {
  try {
    log = await readReplayBytes(buffer, source);
  } catch (e) {
    log = null;
    showError(`Cannot show this replay: ${e.message}`);
    $('info').textContent = '';
    return false;
  }
  status.error = null;
  $('error').hidden = true;
  status.records = log.records;
  total = duration(log);
  $('time').max = String(total);
  const h = log.header;
  const w = h.world || {};
  $('info').innerHTML = '';
  const lines = [
    `instruction: “${h.instruction}”`,
    `method: ${h.method} · world: ${w.family || 'none'} seed ${w.seed ?? '—'}`,
    `target: ${h.target ? h.target.description : '—'}`,
    `outcome: ${log.end ? log.end.outcome : '—'} · ${log.records} records · ${log.vlm.length} VLM queries`,
  ];
  for (const l of lines) { const d = document.createElement('div'); d.textContent = l; $('info').appendChild(d); }
  if (log.world) buildWorldRecord(log.world);
  setupLayers();
  setTime(total);
  return true;
}

async function main() {
  resize();
  $('file').addEventListener('change', async (e) => {
    const f = e.target.files[0];
    if (!f) return;
    // Start from a clean scene for the new replay.
    while (scene.children.length > 3) scene.remove(scene.children[scene.children.length - 1]);
    status.ready = false;
    await loadLog(await f.arrayBuffer(), f.name);
    status.ready = true;
  });
  try {
    const info = await (await fetch('api/info')).json();
    if (info.world) {
      const res = await fetch('api/world');
      if (res.ok) buildWorld(await res.json());
    }
    const res = await fetch('api/replay');
    if (!res.ok) throw new Error(`GET api/replay: HTTP ${res.status}`);
    await loadLog(await res.arrayBuffer(), info.path || 'replay');
  } catch (e) {
    showError(`Cannot load the replay from the server: ${e.message}`);
  }
  status.ready = true;
}
main();
