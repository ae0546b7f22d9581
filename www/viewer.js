// The raglines viewer: state, controls, evaluation in workers (newest request wins), camera,
// import and export. Drawing is in render.js, line files in io.js, meshes and images in
// meshes.js (read in mesh-worker.js), the figures in presets.js, the real-data samples in samples.js.
import init, * as raglines from "/pkg/raglines.js";
import { SurfaceWorkers } from "/pkg/workers.js";
import { distanceToLines, fillMissingNormals, LineData, linesToJson, meshToObj, meshToStl, parseLineFile } from "./io.js";
import { fileKind, lineOptions, MeshInput, suggestedSigma } from "./meshes.js";
import { DEFAULT_PRESET, PRESETS } from "./presets.js";
import { SAMPLES, sampleOf } from "./samples.js";
import { MAP_DISTANCE, MAP_HEIGHT, MAP_LINES, mapColour, Renderer } from "./render.js";

const $ = (id) => document.getElementById(id);
const FOVY = (32 * Math.PI) / 180;
const RES_MIN = 16, RES_MAX = 512;
const COARSE_BUDGET_MS = 30; // a coarse grid while a slider moves should come back this fast
const REFINE_AFTER_MS = 250; // the hand has stopped when no input came for this long

// ---- state -------------------------------------------------------------------------------

const state = {
  preset: DEFAULT_PRESET, // a preset id, a sample id, or "import"
  data: null, // LineData
  input: null, // the mesh or image the lines come from (see openInput), or null for line files
  mode: "parametric", // "parametric" | "height"
  topology: "plane",
  sigma: 0.05, // uv units (parametric) or data units (height)
  stretch: 0.5,
  resolution: 128,
  colourBy: "material", // "material" | "height" | "distance"
  wireframe: false,
  lines: true,
  through: false,
  camera: { yaw: -58, pitch: 30, distance: 200, target: [0, 0, 0] },
};

const hook = {
  ready: false,
  evaluations: 0, // meshes drawn
  requested: 0,
  dropped: 0, // stale results not drawn
  frames: 0,
  drawnEvaluations: 0, // the evaluation count when the last frame was drawn
  vertexCount: 0,
  lineCount: 0,
  grid: null,
  coarse: false,
  lastMs: null,
  error: null,
  simd: false,
  relaxedSimd: false,
  fullShownAt: 0, // performance.now() when the last full (not coarse) grid was drawn
  progress: [], // every load stage shown: { name, stage, ms } since the load began
  loads: [], // per mesh or image load: { name, lineCount, readMs, parseMs, linesMs, firstSurfaceMs, fullMs }
  distance: null, // the vertex distance on screen: { sigma, stretch, rms, max, relativeRms, relativeMax, ... }
  parametrization: null, // what the lines on screen use ("auto" resolved)
  get state() {
    const { data, camera, input, ...rest } = state;
    const source = input && {
      name: input.name, kind: input.kind, parametrization: input.parametrization, edges: input.edges,
      angle: input.angle, fraction: input.fraction, scale: input.scale, summary: input.summary,
    };
    return { ...rest, camera: { ...camera, target: [...camera.target] }, lineCount: data?.count ?? 0, input: source };
  },
  /** Resolves when no evaluation is queued or running and the last mesh has been drawn. */
  /** Resolves when no file, sample or mesh option is being opened or re-derived, and the pump is idle. */
  idle: () => quiet(),
  loadPreset: (id) => loadPreset(id),
  loadSample: (id) => track(loadSample(id)),
};
window.raglinesViewer = hook;

let renderer = null;
let pool = null;
let meshes = null; // the MeshInput worker
let mesh = null; // the mesh on screen, with { topology, sigma, stretch, key }
let spare = null; // the mesh shown before it (no longer drawn): the next grid refills its arrays
let lastGood = null; // what the pool holds: { key, data, preset, mode, topology, sigma, stretch }
let poolSmoothness = null;
let datasetCounter = 0;
let autoFrame = false; // frame the first full mesh of a new data set (it may rise above its lines)

// ---- messages ------------------------------------------------------------------------------

let messageSource = null;
function showMessage(text, source = "error") {
  messageSource = source;
  hook.error = text;
  $("message-text").textContent = text;
  $("message").hidden = false;
}
function clearMessage(source) {
  if (source && messageSource !== source) return;
  messageSource = null;
  hook.error = null;
  $("message").hidden = true;
}

// ---- evaluation: one job at a time, the newest request wins -----------------------------

let pending = null; // { coarse } of the newest request not yet started
let running = false;
let idleWaiters = [];
let refineTimer = 0;
let costPerVertex = null; // ms per vertex of recent evaluations, for the coarse grid

const surfaceKey = () => `${state.data?.id}|${state.mode}|${state.topology}`;

function request({ coarse = false } = {}) {
  hook.requested++;
  pending = { coarse };
  if (!running) pump();
}

function coarseResolution(full) {
  if (costPerVertex === null) return Math.min(full, 48);
  return Math.max(RES_MIN, Math.min(full, Math.floor(Math.sqrt(COARSE_BUDGET_MS / costPerVertex))));
}

/**
 * The grid of a job: `resolution` samples along u, and as many along v; a depth map keeps its
 * image's aspect, so that at its own width the samples sit on its pixels (between them the
 * surface jumps at every discontinuity, which shows as a comb).
 */
function gridSize(job) {
  const n = job.resolution, s = job.input?.summary;
  if (s?.kind !== "depth" || !(s.width > 1 && s.height > 1)) return [n, n];
  return [n, Math.max(RES_MIN, Math.round(((n - 1) * (s.height - 1)) / (s.width - 1)) + 1)];
}

async function pump() {
  running = true;
  while (pending) {
    const { coarse } = pending;
    pending = null;
    const job = {
      key: surfaceKey(), data: state.data, input: state.input, preset: state.preset, mode: state.mode, topology: state.topology,
      sigma: state.sigma, stretch: state.stretch,
    };
    job.resolution = coarse ? coarseResolution(state.resolution) : state.resolution;
    job.coarse = job.resolution < state.resolution;
    if (mesh && mesh.key === job.key && mesh.sigma === job.sigma && mesh.stretch === job.stretch && mesh.nu === job.resolution) continue;
    // 1. the lines, if the data, form or topology changed
    if (!lastGood || lastGood.key !== job.key) {
      try {
        const options = { sigma: job.sigma, stretch: job.stretch };
        if (job.mode === "height") await pool.setHeightField({ p0: job.data.p0, p1: job.data.p1 }, options);
        else await pool.setSurface(job.data.arrays(), { ...options, topology: job.topology });
        lastGood = job;
        poolSmoothness = { sigma: job.sigma, stretch: job.stretch };
      } catch (error) {
        showMessage(`Could not build the surface: ${error.message}`, "surface");
        if (lastGood) restore(lastGood);
        continue;
      }
    }
    let reuse = null;
    try {
      // 2. the smoothness, if it changed
      if (poolSmoothness.sigma !== job.sigma || poolSmoothness.stretch !== job.stretch) {
        await pool.setSmoothness({ sigma: job.sigma, stretch: job.stretch });
        poolSmoothness = { sigma: job.sigma, stretch: job.stretch };
      }
      // 3. the grid
      const [n, nv] = gridSize(job);
      const t0 = performance.now();
      reuse = spare;
      spare = null;
      const result = job.mode === "height"
        ? await pool.evaluateMesh(...job.data.bounds, n, nv, reuse)
        : await pool.evaluateGrid(n, nv, reuse);
      const ms = performance.now() - t0;
      costPerVertex = costPerVertex === null ? ms / (n * nv) : 0.5 * costPerVertex + 0.5 * (ms / (n * nv));
      if (surfaceKey() !== job.key) {
        hook.dropped++; // a newer request changed the surface itself: this result is stale
        spare = result;
        continue;
      }
      show(result, job, ms, job.coarse);
      clearMessage("surface");
    } catch (error) {
      spare ??= reuse; // a failed grid leaves the arrays it was given as they were
      showMessage(`Evaluation failed: ${error.message}`, "surface");
      continue;
    }
    // 4. how close the surface comes to the input vertices, once the hand has stopped
    if (!job.coarse && !pending) await measureDistance(job);
  }
  running = false;
  settleIdle();
}

/** Puts the controls back to what the pool holds (after a failed change). */
function restore(good) {
  Object.assign(state, { data: good.data, input: good.input, preset: good.preset, mode: good.mode, topology: good.topology, sigma: good.sigma, stretch: good.stretch });
  syncControls();
  writeHash();
}

function show(result, job, ms, coarse) {
  fillMissingNormals(result);
  if (renderer.linesData !== job.data) {
    const d = job.data, z0 = new Float32Array(d.count), z1 = new Float32Array(d.count);
    for (let i = 0; i < d.count; i++) { z0[i] = d.p0[3 * i + 2]; z1[i] = d.p1[3 * i + 2]; }
    renderer.setLines(d.p0, d.p1, z0, z1);
    renderer.linesData = d;
  }
  spare = mesh;
  mesh = Object.assign(result, { key: job.key, sigma: job.sigma, stretch: job.stretch, topology: job.mode === "height" ? "plane" : job.topology, data: job.data, coarse, distance: null });
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let k = 0; k < mesh.positions.length; k++) {
    const x = mesh.positions[k], c = k % 3;
    if (x < lo[c]) lo[c] = x;
    if (x > hi[c]) hi[c] = x;
  }
  Object.assign(mesh, { min: lo, max: hi });
  if (autoFrame && !coarse) {
    autoFrame = false;
    state.camera = defaultCamera();
    writeHash();
  }
  renderer.setMesh(mesh, colourValues(), mesh.topology);
  renderer.setInward(mesh.topology !== "plane" && pointsInward(mesh));
  hook.evaluations++;
  hook.vertexCount = mesh.nu * mesh.nv;
  hook.grid = [mesh.nu, mesh.nv];
  hook.lineCount = job.data.count;
  hook.coarse = coarse;
  hook.lastMs = ms;
  if (!coarse) hook.fullShownAt = performance.now();
  updateReadout();
  invalidate();
}

// The vertex distance is computed on one worker, in pieces so that a newer request waits for
// at most one piece. Its cost grows with vertices x lines; past DISTANCE_WORK it is measured on
// an even sample of the vertices (the readout says so), so a huge mesh gets an estimate soon.
const DISTANCE_WORK = 5e7, PIECE_WORK = 1e7;
let distanceProgress = null; // { key, done } while a measurement runs

/**
 * The distance from the input mesh's vertices to the surface at their u, v (RMS and max,
 * relative to the vertices' bounding-box diagonal), for a mesh input in the parametric form.
 */
async function measureDistance(job) {
  const points = job.data.points;
  if (!points || job.mode !== "parametric") {
    if (hook.distance !== null) { hook.distance = null; updateReadout(); }
    return;
  }
  const key = `${job.key}|${job.sigma}|${job.stretch}`;
  if (hook.distance?.key === key) return;
  const sample = distanceSample(points, job.data.count);
  const piece = Math.max(64, Math.floor(PIECE_WORK / job.data.count));
  const t0 = performance.now();
  let sumSquares = 0, count = 0, max = 0, maxVertex = -1;
  try {
    for (let a = 0; a < sample.count; a += piece) {
      if (pending || surfaceKey() !== job.key) return; // a newer request: measured again after it
      distanceProgress = { key, done: a / sample.count };
      updateReadout();
      const b = Math.min(sample.count, a + piece);
      const r = await pool.distanceToPoints(sample.positions.subarray(3 * a, 3 * b), sample.uv.subarray(2 * a, 2 * b));
      sumSquares += r.rms * r.rms * r.count;
      count += r.count;
      if (r.max >= max) { max = r.max; maxVertex = sample.index(a + r.maxVertex); }
    }
  } catch (error) {
    showMessage(`Vertex distance failed: ${error.message}`, "surface");
    hook.distance = null;
    return;
  } finally {
    distanceProgress = null;
    updateReadout();
  }
  if (surfaceKey() !== job.key) return;
  const rms = Math.sqrt(sumSquares / count), diagonal = points.diagonal;
  hook.distance = {
    key, sigma: job.sigma, stretch: job.stretch, ms: performance.now() - t0,
    rms, max, maxVertex, diagonal, count, vertexCount: sample.total, sampled: count < sample.total,
    relativeRms: rms / diagonal, relativeMax: max / diagonal,
  };
  updateReadout();
}

/** All the vertices, or an even sample of them when vertices x lines is past DISTANCE_WORK. */
function distanceSample(points, lineCount) {
  const total = points.positions.length / 3;
  const count = Math.min(total, Math.max(256, Math.floor(DISTANCE_WORK / lineCount)));
  if (count === total) return { positions: points.positions, uv: points.uv, count, total, index: (k) => k };
  const step = total / count, pick = (k) => Math.floor(k * step);
  const positions = new Float64Array(3 * count), uv = new Float64Array(2 * count);
  for (let k = 0; k < count; k++) {
    const v = pick(k);
    positions.set(points.positions.subarray(3 * v, 3 * v + 3), 3 * k);
    uv.set(points.uv.subarray(2 * v, 2 * v + 2), 2 * k);
  }
  return { positions, uv, count, total, index: pick };
}

/** Whether most normals point towards the mesh's centroid (so its outside is the back side). */
function pointsInward({ positions: P, normals: N }) {
  const n = P.length / 3, c = [0, 0, 0];
  for (let v = 0; v < n; v++) for (let k = 0; k < 3; k++) c[k] += P[3 * v + k] / n;
  let sum = 0;
  for (let v = 0; v < n; v++) {
    for (let k = 0; k < 3; k++) sum += N[3 * v + k] * (P[3 * v + k] - c[k]);
  }
  return sum < 0;
}

function settleIdle() {
  if (running || pending) return;
  const waiters = idleWaiters;
  idleWaiters = [];
  requestAnimationFrame(() => requestAnimationFrame(() => waiters.forEach((w) => w())));
}

function idle() {
  return new Promise((resolve) => {
    idleWaiters.push(resolve);
    settleIdle();
  });
}

// Input work (opening a file or sample, re-deriving a mesh's lines) runs before it requests a
// surface; the test hook's idle waits for it too.
let inputWork = Promise.resolve();
function track(promise) {
  inputWork = Promise.allSettled([inputWork, promise]);
  return promise;
}
async function quiet() {
  for (;;) {
    const work = inputWork;
    await work;
    await idle();
    if (work === inputWork && !running && !pending) return;
  }
}

/** A slider moved: a coarse grid now, the full one when the hand stops. */
function moving() {
  request({ coarse: true });
  clearTimeout(refineTimer);
  refineTimer = setTimeout(() => request(), REFINE_AFTER_MS);
}
function settled() {
  clearTimeout(refineTimer);
  writeHash();
  request();
}

// ---- colour values -------------------------------------------------------------------------

function colourValues() {
  const n = mesh.positions.length / 3;
  const values = new Float32Array(n);
  if (state.colourBy === "distance") {
    mesh.distance ??= distanceToLines(mesh.positions, mesh.data);
    values.set(mesh.distance.distance);
  } else {
    for (let v = 0; v < n; v++) values[v] = mesh.positions[3 * v + 2];
  }
  return values;
}

function valueRange() {
  const data = mesh?.data ?? state.data;
  if (!data) return [0, 1];
  const lo = data.min[2], hi = data.max[2];
  return hi > lo ? [lo, hi] : [lo - 0.5, hi + 0.5];
}

/** The surface's height colours span the lines' values and the surface's own heights. */
function heightRange() {
  const [lo, hi] = valueRange();
  return mesh?.min ? [Math.min(lo, mesh.min[2]), Math.max(hi, mesh.max[2])] : [lo, hi];
}

// ---- drawing -------------------------------------------------------------------------------

let frameQueued = false;
function invalidate() {
  if (frameQueued) return;
  frameQueued = true;
  requestAnimationFrame(frame);
}

function cameraView() {
  const c = state.camera;
  const yaw = (c.yaw * Math.PI) / 180, pitch = (c.pitch * Math.PI) / 180;
  const eye = [
    c.target[0] + c.distance * Math.cos(pitch) * Math.cos(yaw),
    c.target[1] + c.distance * Math.cos(pitch) * Math.sin(yaw),
    c.target[2] + c.distance * Math.sin(pitch),
  ];
  const radius = state.data ? state.data.diagonal / 2 : 1;
  const near = Math.max(c.distance - 3 * radius, c.distance * 0.02, 1e-6);
  return { eye, target: c.target, up: [0, 0, 1], fovy: FOVY, near, far: c.distance + 4 * radius };
}

function frame() {
  frameQueued = false;
  if (!renderer) return;
  resize();
  renderer.draw(cameraView(), {
    colourBy: { material: 0, height: 1, distance: 2 }[state.colourBy],
    range: state.colourBy === "distance" ? [0, mesh?.distance?.max || 1] : heightRange(),
    lineRange: valueRange(),
    lineBias: 0.006 * (mesh?.data ?? state.data ?? { diagonal: 1 }).diagonal,
    // a mesh's thousands of edges as hairlines, so the surface between them shows
    lineHalfWidth: (mesh?.data ?? state.data)?.count > 400 ? 1.0 : 2.1,
    wireframe: state.wireframe,
    lines: state.lines,
    through: state.through,
    dpr: window.devicePixelRatio || 1,
  });
  hook.frames++;
  hook.drawnEvaluations = hook.evaluations;
  updateLegend();
}

let deviceSize = null; // [w, h] in device pixels from the ResizeObserver, when it knows them
function resize() {
  const canvas = $("view");
  const dpr = window.devicePixelRatio || 1;
  let [w, h] = [Math.round(canvas.clientWidth * dpr), Math.round(canvas.clientHeight * dpr)];
  // the observer's exact device pixels, unless they disagree with devicePixelRatio (emulation)
  if (deviceSize && Math.abs(deviceSize[0] - w) <= 2 && Math.abs(deviceSize[1] - h) <= 2) [w, h] = deviceSize;
  if (w > 0 && h > 0 && (canvas.width !== w || canvas.height !== h)) {
    canvas.width = w;
    canvas.height = h;
  }
}

// ---- camera --------------------------------------------------------------------------------

function presetOf(id) {
  return PRESETS.find((p) => p.id === id);
}

/** The camera that frames the data from (yaw, pitch). */
function framing(yaw, pitch, zoom = 1) {
  // the lines' bounding box, and the surface's when it belongs to them
  const data = state.data, both = mesh?.data === data;
  const lo = data.min.map((x, c) => (both ? Math.min(x, mesh.min[c]) : x));
  const hi = data.max.map((x, c) => (both ? Math.max(x, mesh.max[c]) : x));
  const target = lo.map((x, c) => (x + hi[c]) / 2);
  const radius = Math.hypot(...hi.map((x, c) => x - lo[c])) / 2 || 1;
  const canvas = $("view");
  const aspect = canvas.clientWidth / Math.max(1, canvas.clientHeight) || 1.5;
  const half = Math.min(FOVY / 2, Math.atan(Math.tan(FOVY / 2) * aspect));
  return { yaw, pitch, distance: (zoom * radius) / Math.sin(half), target };
}

function defaultCamera() {
  const c = presetOf(state.preset)?.camera ?? sampleOf(state.preset)?.camera ?? { yaw: -58, pitch: 30, zoom: 0.95 };
  return framing(c.yaw, c.pitch, c.zoom);
}

function setView(which) {
  const base = defaultCamera();
  if (which === "front") state.camera = base;
  else if (which === "back") state.camera = { ...base, yaw: base.yaw + 180, pitch: -base.pitch };
  else if (which === "top") state.camera = { ...base, yaw: -90, pitch: 89.9 };
  else state.camera = base;
  invalidate();
  writeHash();
}

function installOrbit(canvas) {
  const pointers = new Map();
  let mode = null;
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointerdown", (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, [e.clientX, e.clientY]);
    autoFrame = false;
    mode = e.button === 2 || e.button === 1 || e.shiftKey || pointers.size > 1 ? "pan" : "rotate";
    canvas.classList.add("dragging");
  });
  canvas.addEventListener("pointermove", (e) => {
    const last = pointers.get(e.pointerId);
    if (!last) return;
    const dx = e.clientX - last[0], dy = e.clientY - last[1];
    pointers.set(e.pointerId, [e.clientX, e.clientY]);
    const c = state.camera;
    if (mode === "rotate") {
      c.yaw -= dx * 0.35;
      c.pitch = Math.max(-89.9, Math.min(89.9, c.pitch + dy * 0.35));
    } else {
      // move the target in the view plane, one pixel per pixel at the target's depth
      const scale = (2 * c.distance * Math.tan(FOVY / 2)) / Math.max(1, canvas.clientHeight) / Math.max(1, pointers.size);
      const yaw = (c.yaw * Math.PI) / 180, pitch = (c.pitch * Math.PI) / 180;
      const right = [-Math.sin(yaw), Math.cos(yaw), 0];
      const up = [-Math.sin(pitch) * Math.cos(yaw), -Math.sin(pitch) * Math.sin(yaw), Math.cos(pitch)];
      for (let k = 0; k < 3; k++) c.target[k] += (-dx * right[k] + dy * up[k]) * scale;
    }
    invalidate();
    writeHashSoon();
  });
  const end = (e) => {
    pointers.delete(e.pointerId);
    if (pointers.size === 0) {
      mode = null;
      canvas.classList.remove("dragging");
    }
  };
  canvas.addEventListener("pointerup", end);
  canvas.addEventListener("pointercancel", end);
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    autoFrame = false;
    const delta = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaMode === 2 ? e.deltaY * 400 : e.deltaY;
    state.camera.distance *= Math.exp(Math.max(-100, Math.min(100, delta)) * 0.0015);
    invalidate();
    writeHashSoon();
  }, { passive: false });
  canvas.addEventListener("dblclick", () => setView("reset"));
}

// ---- URL hash ------------------------------------------------------------------------------

const fmt = (x, digits = 4) => String(Number(x.toPrecision(digits)));

function writeHash() {
  clearTimeout(hashTimer);
  const c = state.camera;
  const params = new URLSearchParams({
    preset: state.preset,
    mode: state.mode,
    topology: state.topology,
    sigma: fmt(state.sigma),
    stretch: fmt(state.stretch, 3),
    res: String(state.resolution),
    colour: state.colourBy,
    view: [c.yaw, c.pitch, c.distance, ...c.target].map((x) => fmt(x, 5)).join(","),
  });
  if (state.wireframe) params.set("wire", "1");
  if (!state.lines) params.set("lines", "0");
  if (state.through) params.set("through", "1");
  if (state.input?.summary.kind === "mesh") {
    if (state.input.parametrization !== "auto") params.set("param", state.input.parametrization);
    if (state.input.edges !== "all") params.set("edges", `${state.input.edges}:${state.input.edges === "creases" ? state.input.angle : state.input.fraction}`);
  }
  const hash = "#" + params.toString().replace(/%2C/g, ",").replace(/%3A/g, ":");
  if (location.hash !== hash) {
    writtenHash = hash;
    history.replaceState(null, "", hash);
  }
}
let hashTimer = 0, writtenHash = null;
function writeHashSoon() {
  clearTimeout(hashTimer);
  hashTimer = setTimeout(writeHash, 250);
}

function readHash() {
  const params = new URLSearchParams(location.hash.slice(1));
  const number = (key, ok = () => true) => {
    const x = Number(params.get(key));
    return params.has(key) && Number.isFinite(x) && ok(x) ? x : undefined;
  };
  const view = params.get("view")?.split(",").map(Number);
  return {
    preset: params.get("preset") ?? undefined,
    mode: ["parametric", "height"].includes(params.get("mode")) ? params.get("mode") : undefined,
    topology: ["plane", "cylinder", "torus", "sphere"].includes(params.get("topology")) ? params.get("topology") : undefined,
    parametrization: ["planar", "best-fit", "cylindrical", "spherical", "toroidal", "texcoords"].includes(params.get("param")) ? params.get("param") : undefined,
    ...edgesParam(params.get("edges")),
    sigma: number("sigma", (x) => x > 0),
    stretch: number("stretch", (x) => x >= 0),
    resolution: number("res", (x) => Number.isInteger(x) && x >= RES_MIN && x <= RES_MAX),
    colourBy: ["material", "height", "distance"].includes(params.get("colour")) ? params.get("colour") : undefined,
    wireframe: params.has("wire") ? params.get("wire") === "1" : undefined,
    lines: params.has("lines") ? params.get("lines") !== "0" : undefined,
    through: params.has("through") ? params.get("through") === "1" : undefined,
    camera: view?.length === 6 && view.every(Number.isFinite) && view[2] > 0
      ? { yaw: view[0], pitch: Math.max(-89.9, Math.min(89.9, view[1])), distance: view[2], target: view.slice(3) }
      : undefined,
  };
}

/** `edges=creases:30` or `edges=fraction:0.5` from a link. */
function edgesParam(text) {
  const [edges, value] = (text ?? "").split(":"), x = Number(value);
  if (edges === "creases" && x >= 0 && x <= 180) return { edges, angle: x };
  if (edges === "fraction" && x > 0 && x <= 1) return { edges, fraction: x };
  return {};
}

async function applyHash() {
  const h = readHash();
  if (sampleOf(h.preset) && (await loadSample(h.preset, h))) return;
  const id = presetOf(h.preset) ? h.preset : DEFAULT_PRESET;
  if (h.preset && h.preset !== id) {
    showMessage(h.preset === "import" ? "The link was to an imported file, which links cannot carry: showing Table 1." : `No preset "${h.preset}": showing Table 1.`, "info");
  }
  await loadPreset(id, h);
}

// ---- data sets -----------------------------------------------------------------------------

const fixtures = new Map();
async function fixture(file) {
  if (!fixtures.has(file)) {
    const response = await fetch(`/fixtures/${file}`);
    if (!response.ok) throw new Error(`/fixtures/${file}: ${response.status} ${response.statusText}`);
    fixtures.set(file, parseLineFile(await response.text(), file));
  }
  return fixtures.get(file);
}

function withId(data) {
  const copy = Object.create(Object.getPrototypeOf(data));
  return Object.assign(copy, data, { id: ++datasetCounter });
}

/** Shows a preset; `overrides` (from a link) replace its defaults. */
async function loadPreset(id, overrides = {}) {
  const preset = presetOf(id);
  if (!preset) throw new Error(`no preset ${id}`);
  let data;
  try {
    data = withId(await fixture(preset.file));
  } catch (error) {
    showMessage(`Could not load ${preset.file}: ${error.message}`);
    return;
  }
  const mode = overrides.mode ?? preset.mode;
  const list = data.sigmas[mode === "height" ? "height_field" : "parametric"] ?? [];
  if (state.input) meshes.release(state.input.id);
  Object.assign(state, {
    preset: id,
    data,
    input: null,
    mode,
    topology: mode === "height" ? "plane" : overrides.topology ?? data.topology,
    sigma: overrides.sigma ?? list[0] ?? (mode === "height" ? 0.05 * data.size : 0.05),
    stretch: overrides.stretch ?? data.stretch ?? 0.5,
    resolution: overrides.resolution ?? state.resolution,
    lines: overrides.lines ?? true,
    through: overrides.through ?? preset.through ?? false,
  });
  for (const key of ["colourBy", "wireframe"]) if (overrides[key] !== undefined) state[key] = overrides[key];
  state.camera = overrides.camera ?? defaultCamera();
  autoFrame = !overrides.camera;
  if (!overrides.preset) clearMessage();
  syncControls();
  writeHash();
  request();
  await idle();
}

async function importFile(file) {
  clearMessage("import"); // the last file's complaint is about that file, not this one
  const kind = fileKind(file.name);
  if (kind === "mesh" || kind === "image") {
    const started = performance.now();
    progress(file.name, "reading", started);
    let bytes;
    try {
      bytes = await file.arrayBuffer();
    } catch (error) {
      endProgress();
      showMessage(`${file.name}: could not be read (${error.message}). The surface was not changed.`, "import");
      return;
    }
    // a PNG is a height grid (a terrain) unless its name says it is a depth map
    const as = kind === "mesh" ? "mesh" : /depth/i.test(file.name) ? "depth" : "height";
    await openInput({ name: file.name, bytes, kind: as, started, readMs: performance.now() - started });
    return;
  }
  if (kind === null) {
    showMessage(`${file.name}: not a file the viewer reads (lines: .json, .csv; meshes: .obj, .ply, .off, .stl; images: .png). The surface was not changed.`, "import");
    return;
  }
  let data;
  try {
    const text = await file.text();
    data = withId(parseLineFile(text, file.name));
  } catch (error) {
    showMessage(`${error.message}. The surface was not changed.`, "import");
    return;
  }
  clearMessage();
  const camera = state.camera;
  const hasHeight = !data.hasUV && data.topology === "plane";
  Object.assign(state, {
    preset: "import",
    data,
    input: null,
    mode: "parametric",
    topology: data.topology,
    sigma: data.sigmas.parametric?.[0] ?? 0.05,
    stretch: data.stretch ?? state.stretch,
  });
  if (!hasHeight && state.mode === "height") state.mode = "parametric";
  state.camera = framing(-58, 30, 0.95);
  autoFrame = true;
  syncControls();
  writeHash();
  request();
  await idle();
  if (state.data !== data) {
    // the package refused the lines: pump() restored the previous surface and said why
    state.camera = camera;
    autoFrame = false;
    invalidate();
    writeHash();
    showMessage(`${file.name}: ${hook.error?.replace(/^Could not build the surface: /, "") ?? "not accepted"}. The surface was not changed.`, "import");
  }
}

// ---- meshes and images: read in the input worker, in stages with a progress indication ---

const STAGES = ["reading", "parsing", "lines", "first surface", "refining"];
let progressStart = 0, progressName = "";
function progress(name, stage, started) {
  if (started !== undefined) progressStart = started;
  progressName = name;
  const k = STAGES.indexOf(stage);
  $("progress-text").textContent = `${name}: ${stage}…`;
  $("progress-bar").value = k;
  $("progress").hidden = false;
  hook.progress.push({ name, stage, ms: performance.now() - progressStart });
}
function endProgress() {
  $("progress").hidden = true;
}

let loadCounter = 0; // a newer load wins over one still running
const LINES_SHOWN_UP_TO = 20000; // more edges than this hide the surface: they open hidden (L shows them)

/** LineData for lines from the input worker, with the mesh's vertices for the distance. */
function lineDataOf(lines, input) {
  const data = new LineData({
    p0: lines.p0, p1: lines.p1, uv0: lines.uv0, uv1: lines.uv1, topology: lines.topology,
    name: input.name.replace(/\.[^.]*$/, ""), description: describeInput(input, lines),
  });
  data.id = ++datasetCounter;
  data.parametrization = lines.parametrization;
  data.points = lines.vertexPositions && lines.vertexUv
    ? { positions: lines.vertexPositions, uv: lines.vertexUv, diagonal: boxDiagonal(lines.vertexPositions) }
    : null;
  return data;
}

/** About half a pixel keeps a depth map's jumps sharp (and a stretch of 0.1 its lines short). */
const depthSigma = ({ width }) => Number((0.5 / (width - 1)).toPrecision(2));

/** The diagonal of the bounding box of x, y, z triples. */
function boxDiagonal(positions) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let k = 0; k < positions.length; k++) {
    const c = k % 3;
    if (positions[k] < lo[c]) lo[c] = positions[k];
    if (positions[k] > hi[c]) hi[c] = positions[k];
  }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

function describeInput(input, lines) {
  const s = input.summary;
  if (s.kind === "depth") return `${input.name}: a ${s.width} × ${s.height} depth map, ${lines.lineCount} lines along its edges and creases, u, v from the pixels.`;
  const what = s.format === "heights" ? `a ${s.width} × ${s.height} height grid (z ${fmt(s.zScale, 3)} per sample value)` : `${s.format}, ${s.vertexCount} vertices, ${s.faceCount} faces`;
  return `${input.name}: ${what}, ${s.edgeCount} edges${s.closed ? ", closed" : ""}${s.hasTexcoords ? ", with texture coordinates" : ""}.`;
}

/**
 * Opens a mesh or image: parse (in the input worker), lines, a coarse first surface, then the
 * full grid. `spec`: { name, bytes, kind: "mesh" | "height" | "depth", scale?, sample?, sigma?,
 * parametrization?, edges?, started?, readMs?, overrides? }. Resolves to whether it is on screen;
 * on failure the previous surface stays and a message says why.
 */
async function openInput(spec) {
  const load = ++loadCounter;
  const started = spec.started ?? performance.now();
  const times = { name: spec.name, readMs: spec.readMs ?? 0 };
  const failed = (error) => {
    if (load === loadCounter) endProgress();
    showMessage(`${spec.name}: ${error.message}. The surface was not changed.`, "import");
    return false;
  };
  progress(spec.name, "parsing", started);
  const keep = spec.kind === "mesh" ? null : spec.bytes.slice(0); // a PNG can be re-read as the other kind
  let opened;
  try {
    opened = await meshes.open(spec.bytes, spec.name, { kind: spec.kind, scale: spec.scale });
  } catch (error) {
    return failed(error);
  }
  times.parseMs = opened.parseMs;
  const input = {
    id: opened.mesh, name: spec.name, kind: spec.kind, bytes: keep, summary: opened.summary,
    scale: spec.scale ?? null, sample: spec.sample ?? null,
    parametrization: spec.parametrization ?? "auto", edges: spec.edges ?? "all", angle: spec.angle ?? 15, fraction: spec.fraction ?? 0.5,
  };
  let lines = opened.lines;
  if (!lines) {
    if (load !== loadCounter) return meshes.release(input.id), false;
    progress(spec.name, "lines");
    try {
      const result = await meshes.lines(input.id, lineOptions(input));
      lines = result.lines;
      times.linesMs = result.linesMs;
    } catch (error) {
      meshes.release(input.id);
      return failed(error);
    }
  } else {
    times.linesMs = opened.linesMs;
  }
  if (load !== loadCounter) return meshes.release(input.id), false;
  const data = lineDataOf(lines, input);
  progress(spec.name, "first surface");
  const previous = { input: state.input, camera: state.camera };
  const o = spec.overrides ?? {};
  Object.assign(state, {
    preset: spec.sample ?? "import",
    data,
    input,
    mode: o.mode === "height" && data.topology === "plane" ? "height" : "parametric",
    topology: data.topology,
    sigma: o.sigma ?? spec.sigma ?? (spec.kind === "depth" ? depthSigma(opened.summary) : suggestedSigma(lines)),
    stretch: o.stretch ?? spec.stretch ?? (spec.kind === "depth" ? 0.1 : state.stretch),
    resolution: o.resolution ?? state.resolution,
    lines: o.lines ?? data.count <= LINES_SHOWN_UP_TO,
    through: o.through ?? false,
  });
  for (const key of ["colourBy", "wireframe"]) if (o[key] !== undefined) state[key] = o[key];
  hook.distance = null;
  costPerVertex = null; // a new data set: its first grid is the coarse default
  state.camera = o.camera ?? defaultCamera();
  autoFrame = !o.camera;
  clearMessage();
  syncControls();
  writeHash();
  request({ coarse: true });
  await idle();
  if (state.data !== data) {
    if (state.input !== input) meshes.release(input.id);
    if (state.input === previous.input) {
      // the package refused the lines: pump() restored the previous surface and said why
      state.camera = previous.camera;
      autoFrame = false;
      invalidate();
      writeHash();
      return failed(new Error(hook.error?.replace(/^Could not build the surface: /, "") ?? "not accepted"));
    }
    return false; // something newer is on screen
  }
  if (previous.input && previous.input.id !== input.id) meshes.release(previous.input.id);
  times.firstSurfaceMs = performance.now() - started;
  times.lineCount = data.count;
  progress(spec.name, "refining");
  request();
  await idle();
  times.fullMs = hook.fullShownAt - started;
  times.distanceMs = hook.distance?.ms ?? null;
  hook.loads.push(times);
  if (load === loadCounter) endProgress();
  return true;
}

/** New lines from the open mesh after a parametrization or edge-subset change. */
async function rederive(previous) {
  const input = state.input;
  progress(input.name, "lines", performance.now());
  let lines;
  try {
    lines = (await meshes.lines(input.id, lineOptions(input))).lines;
  } catch (error) {
    Object.assign(input, previous);
    endProgress();
    syncControls();
    showMessage(`${input.name}: ${error.message}. The lines were not changed.`, "input");
    return;
  }
  clearMessage("input");
  const data = lineDataOf(lines, input);
  state.data = data;
  state.topology = data.topology;
  if (state.topology !== "plane") state.mode = "parametric";
  syncControls();
  writeHash();
  progress(input.name, "first surface");
  request();
  await idle();
  endProgress();
}

/** Re-reads the open PNG (as the other kind, or with another z scale). */
async function reopenImage(changes) {
  const input = state.input, sample = sampleOf(input.sample);
  const sameKind = (changes.kind ?? input.kind) === input.kind;
  // the other kind is another data set: its own sigma and view; a new z scale keeps them
  await openInput({
    name: input.name, bytes: input.bytes.slice(0), kind: input.kind, scale: input.scale,
    sample: sample?.kind === (changes.kind ?? input.kind) ? input.sample : null,
    ...changes,
    overrides: sameKind ? { sigma: state.sigma, stretch: state.stretch, camera: state.camera, resolution: state.resolution } : { resolution: state.resolution },
  });
}

const sampleBytes = new Map();
/** Opens a sample like a dropped file; `overrides` (from a link) replace its defaults. */
async function loadSample(id, overrides = {}) {
  const sample = sampleOf(id);
  const started = performance.now();
  progress(sample.file, "reading", started);
  try {
    if (!sampleBytes.has(id)) {
      const response = await fetch(`samples/${sample.file}`);
      if (!response.ok) throw new Error(`${response.status} ${response.statusText}`);
      sampleBytes.set(id, await response.arrayBuffer());
    }
  } catch (error) {
    endProgress();
    showMessage(`Could not load samples/${sample.file}: ${error.message}`);
    return false;
  }
  return openInput({
    name: sample.file, bytes: sampleBytes.get(id).slice(0), kind: sample.kind, scale: sample.scale ?? undefined,
    sample: id, sigma: sample.sigma, stretch: sample.stretch, parametrization: overrides.parametrization, edges: overrides.edges,
    angle: overrides.angle, fraction: overrides.fraction, started, readMs: performance.now() - started, overrides,
  });
}

// ---- controls ------------------------------------------------------------------------------

function sigmaRange() {
  // log10 of sigma: uv units from 1e-3 to 2; data units the same relative to the domain
  const shift = state.mode === "height" ? Math.log10(state.data?.size ?? 1) : 0;
  return [-3 + shift, Math.log10(2) + shift];
}

function syncControls() {
  const preset = presetOf(state.preset);
  const sample = sampleOf(state.preset);
  $("preset").value = state.preset;
  $("preset-import").hidden = state.preset !== "import";
  $("preset-import").textContent = state.preset === "import" ? `Imported: ${state.data?.name ?? ""}` : "";
  $("note").textContent = preset ? preset.note : sample ? sample.note : state.data?.description || `${state.data?.count} lines from ${state.data?.name}${state.data?.hasUV ? ", with u, v" : ", u, v from x, y"}.`;
  syncInputControls();
  // figure chips
  const chips = $("figures");
  chips.replaceChildren();
  if (preset) {
    const list = state.data.sigmas[preset.sigmas] ?? [];
    for (const f of preset.figures) {
      const sigma = list[f.sigma];
      if (sigma === undefined) continue;
      const b = document.createElement("button");
      b.type = "button";
      b.className = "chip";
      b.innerHTML = `Fig. ${f.label} <span>σ ${fmt(sigma, 3)}</span>`;
      b.title = f.title ? `Fig. ${f.label}: ${f.title}` : `Fig. ${f.label}`;
      b.addEventListener("click", () => {
        state.sigma = sigma;
        state.lines = f.lines ?? true;
        if (f.through !== undefined) state.through = f.through;
        syncControls();
        setView(f.view ?? "front");
        settled();
      });
      chips.append(b);
    }
  }
  // form and topology
  const canHeight = state.topology === "plane";
  for (const input of document.querySelectorAll("input[name=mode]")) {
    input.checked = input.value === state.mode;
    input.disabled = input.value === "height" && !canHeight;
  }
  $("mode-height-label").classList.toggle("disabled", !canHeight);
  $("topology").value = state.topology;
  // a mesh's topology follows its parametrization
  $("topology").disabled = state.mode === "height" || Boolean(state.input);
  // sigma
  const [lo, hi] = sigmaRange();
  const slider = $("sigma");
  slider.min = lo;
  slider.max = hi;
  slider.step = (hi - lo) / 1000;
  slider.value = Math.log10(state.sigma);
  $("sigma-value").value = fmt(state.sigma, 3);
  $("sigma-unit").textContent = state.mode === "height" ? "data units" : "uv units";
  $("stretch").value = state.stretch;
  $("stretch-value").value = fmt(state.stretch, 3);
  $("resolution").value = state.resolution;
  $("resolution-value").value = state.resolution;
  $("colour").value = state.colourBy;
  $("wireframe").checked = state.wireframe;
  $("lines").checked = state.lines;
  $("through").checked = state.through;
  $("through").disabled = !state.lines;
  updateReadout();
}

/** The Input section: what the mesh or image is, and how its lines are made. */
function syncInputControls() {
  const input = state.input;
  $("input-section").hidden = !input;
  if (!input) return;
  const s = input.summary;
  $("input-summary").textContent = sampleOf(state.preset) ? describeInput(input, { lineCount: state.data.count }) : "";
  const isImage = input.kind !== "mesh";
  $("png-row").hidden = !isImage;
  for (const radio of document.querySelectorAll("input[name=png-as]")) radio.checked = radio.value === input.kind;
  if (isImage && document.activeElement !== $("zscale")) {
    const used = input.kind === "height" ? s.zScale : s.scale;
    $("zscale").value = input.scale === null ? "" : fmt(input.scale, 4);
    $("zscale").placeholder = used ? `auto (${fmt(used, 3)})` : "auto";
  }
  $("mesh-row").hidden = s.kind !== "mesh";
  if (s.kind !== "mesh") {
    $("param-used").textContent = ""; // no parametrization to report for an image's lines
    return;
  }
  $("parametrization").value = input.parametrization;
  $("parametrization").querySelector("option[value=texcoords]").disabled = !s.hasTexcoords;
  const used = state.data.parametrization;
  $("param-used").textContent = input.parametrization === "auto" ? `auto: ${used} (${topologyName(state.data.topology)})` : topologyName(state.data.topology);
  $("edges").value = input.edges;
  const box = $("edges-value");
  box.hidden = input.edges === "all";
  if (input.edges === "creases") Object.assign(box.dataset, { rule: "an angle from 0 to 180 degrees" });
  if (input.edges === "fraction") Object.assign(box.dataset, { rule: "a fraction above 0, at most 1" });
  // Not while the box is being typed in, unless it still shows the other subset's value.
  if (document.activeElement !== box || box.dataset.edges !== input.edges) {
    box.value = input.edges === "creases" ? fmt(input.angle, 4) : input.edges === "fraction" ? fmt(input.fraction, 4) : "";
    box.dataset.edges = input.edges;
  }
}

const topologyName = (t) => ({ plane: "plane", cylinder: "cylinder: u wraps", torus: "torus: u and v wrap", sphere: "sphere: closed" })[t] ?? t;

function updateReadout() {
  const d = state.data;
  const cells = {
    "r-lines": d ? String(d.count) : "–",
    "r-grid": mesh ? `${mesh.nu} × ${mesh.nv}${mesh.coarse ? " (coarse)" : ""}` : "–",
    "r-ms": hook.lastMs === null ? "–" : `${hook.lastMs < 10 ? hook.lastMs.toFixed(1) : Math.round(hook.lastMs)} ms`,
    "r-simd": hook.relaxedSimd ? "relaxed" : hook.simd ? "yes" : "no",
    "r-workers": pool ? String(pool.size) : "–",
  };
  for (const [id, text] of Object.entries(cells)) $(id).textContent = text;
  // the vertex distance: RMS and max over the input mesh's vertices, relative to its diagonal
  const points = state.data?.points, dist = hook.distance;
  $("r-distance-row").hidden = !points;
  $("r-distance-label").textContent = state.input?.kind === "depth" ? "pixel distance" : "vertex distance";
  if (points) {
    const current = dist && dist.sigma === state.sigma && dist.stretch === state.stretch && state.mode === "parametric";
    $("r-distance-row").classList.toggle("stale", !current);
    const pct = (x) => `${(100 * x).toPrecision(2)}%`;
    const measuring = distanceProgress ? ` · measuring ${Math.round(100 * distanceProgress.done)}%` : "";
    $("r-distance").textContent = state.mode !== "parametric" ? "parametric form only"
      : !dist ? `…${measuring}`
      : dist.sampled ? `RMS ≈ ${pct(dist.relativeRms)} · max ≥ ${pct(dist.relativeMax)} of diagonal (${dist.count} of ${dist.vertexCount} vertices)${measuring}`
      : `RMS ${pct(dist.relativeRms)} · max ${pct(dist.relativeMax)} of diagonal${measuring}`;
  }
  hook.parametrization = state.data?.parametrization ?? null;
  $("r-form").textContent = state.mode === "height" ? "z = f(x, y)" : `F(u, v) · ${state.topology}`;
}

function updateLegend() {
  const legend = $("legend");
  const stops = (row) => Array.from({ length: 9 }, (_, k) => `rgb(${mapColour(row, k / 8).join(",")})`).join(",");
  const rows = [];
  const [lo, hi] = valueRange();
  if (state.lines) rows.push(["lines: data value z", stops(MAP_LINES), lo, hi]);
  if (state.colourBy === "height") rows.push(["surface: height z", stops(MAP_HEIGHT), ...heightRange()]);
  if (state.colourBy === "distance" && mesh?.distance) rows.push(["surface: distance to the nearest line", stops(MAP_DISTANCE), 0, mesh.distance.max]);
  const html = rows.map(([label, gradient, a, b]) =>
    `<div class="legend-row"><div class="legend-label">${label}</div><div class="legend-bar" style="background:linear-gradient(90deg,${gradient})"></div>` +
    `<div class="legend-ends"><span>${fmt(a, 3)}</span><span>${fmt(b, 3)}</span></div></div>`).join("");
  if (legend.innerHTML !== html) legend.innerHTML = html;
  legend.hidden = rows.length === 0;
}

function bindNumber(slider, box, { parse, apply, live }) {
  // the slider: live while dragging; the box: typed values, applied on Enter or leaving it
  slider.addEventListener("input", () => {
    apply(parse(Number(slider.value), "slider"));
    live ? moving() : request();
  });
  slider.addEventListener("change", () => settled());
  box.addEventListener("change", () => {
    const x = Number(box.value.trim());
    const value = box.value.trim() === "" || !Number.isFinite(x) ? null : parse(x, "box");
    if (value === null) {
      showMessage(`${box.dataset.name}: "${box.value}" is not a valid value (${box.dataset.rule}).`, "input");
      syncControls();
      return;
    }
    clearMessage("input");
    apply(value);
    settled();
  });
}

function installControls() {
  const select = $("preset");
  const figures = Object.assign(document.createElement("optgroup"), { label: "The paper's figures" });
  for (const p of PRESETS) figures.append(new Option(`${p.label} (${p.figure})`, p.id));
  const samples = Object.assign(document.createElement("optgroup"), { label: "Samples" });
  for (const p of SAMPLES) samples.append(new Option(p.label, p.id));
  select.append(figures, samples);
  select.append(Object.assign(new Option("Imported file", "import"), { disabled: true, id: "preset-import" }));
  select.addEventListener("change", () => (sampleOf(select.value) ? track(loadSample(select.value)) : loadPreset(select.value)));

  // the input: how a PNG is read, and how a mesh's lines are made
  for (const radio of document.querySelectorAll("input[name=png-as]")) {
    radio.addEventListener("change", () => {
      if (radio.checked && state.input && radio.value !== state.input.kind) track(reopenImage({ kind: radio.value, scale: undefined }));
    });
  }
  $("zscale").addEventListener("change", () => {
    const text = $("zscale").value.trim(), x = Number(text);
    if (text !== "" && !(Number.isFinite(x) && x > 0)) {
      showMessage(`z scale: "${text}" is not a valid value (${$("zscale").dataset.rule}).`, "input");
      $("zscale").value = state.input.scale === null ? "" : fmt(state.input.scale, 4);
      return;
    }
    clearMessage("input");
    track(reopenImage({ scale: text === "" ? undefined : x }));
  });
  $("parametrization").addEventListener("change", () => {
    const input = state.input, previous = { parametrization: input.parametrization };
    input.parametrization = $("parametrization").value;
    syncControls();
    track(rederive(previous));
  });
  $("edges").addEventListener("change", () => {
    const input = state.input, previous = { edges: input.edges };
    input.edges = $("edges").value;
    syncControls();
    track(rederive(previous));
  });
  $("edges-value").addEventListener("change", () => {
    const input = state.input, box = $("edges-value"), x = Number(box.value.trim());
    const key = input.edges === "creases" ? "angle" : "fraction";
    const ok = box.value.trim() !== "" && Number.isFinite(x) && (key === "angle" ? x >= 0 && x <= 180 : x > 0 && x <= 1);
    if (!ok) {
      showMessage(`${key === "angle" ? "crease angle" : "edge fraction"}: "${box.value}" is not a valid value (${box.dataset.rule}).`, "input");
      box.value = fmt(input[key], 4); // the value in use, even while the box keeps the focus
      return;
    }
    clearMessage("input");
    const previous = { [key]: input[key] };
    input[key] = x;
    syncControls();
    track(rederive(previous));
  });

  bindNumber($("sigma"), $("sigma-value"), {
    parse: (x, from) => (from === "slider" ? Number((10 ** x).toPrecision(4)) : x > 0 ? x : null),
    apply: (x) => { state.sigma = x; syncControls(); writeHashSoon(); },
    live: true,
  });
  bindNumber($("stretch"), $("stretch-value"), {
    parse: (x) => (x >= 0 ? x : null),
    apply: (x) => { state.stretch = x; syncControls(); writeHashSoon(); },
    live: true,
  });
  bindNumber($("resolution"), $("resolution-value"), {
    parse: (x) => (Number.isInteger(x) && x >= RES_MIN && x <= RES_MAX ? x : null),
    apply: (x) => { state.resolution = x; syncControls(); writeHashSoon(); },
    live: false,
  });

  for (const input of document.querySelectorAll("input[name=mode]")) {
    input.addEventListener("change", () => {
      if (!input.checked || input.value === state.mode) return;
      // keep the same smoothness: uv units are data units over the domain's larger side
      const size = state.data.size;
      state.sigma = Number((input.value === "height" ? state.sigma * size : state.sigma / size).toPrecision(4));
      state.mode = input.value;
      if (state.mode === "height") state.topology = "plane";
      syncControls();
      writeHash();
      settled();
    });
  }
  $("topology").addEventListener("change", () => {
    state.topology = $("topology").value;
    syncControls();
    writeHash();
    settled();
  });
  $("colour").addEventListener("change", () => {
    state.colourBy = $("colour").value;
    if (mesh) renderer.setValues(colourValues());
    writeHash();
    invalidate();
  });
  for (const id of ["wireframe", "lines", "through"]) {
    $(id).addEventListener("change", () => {
      state[id] = $(id).checked;
      syncControls();
      writeHash();
      invalidate();
    });
  }
  $("view-reset").addEventListener("click", () => setView("reset"));
  $("view-front").addEventListener("click", () => setView("front"));
  $("view-back").addEventListener("click", () => setView("back"));
  $("view-top").addEventListener("click", () => setView("top"));
  $("message-close").addEventListener("click", () => clearMessage());

  // import
  $("open").addEventListener("click", () => $("file").click());
  $("file").addEventListener("change", async () => {
    const file = $("file").files[0];
    $("file").value = "";
    if (file) await track(importFile(file));
  });
  const stage = $("stage");
  let depth = 0;
  stage.addEventListener("dragenter", (e) => { e.preventDefault(); depth++; stage.classList.add("dropping"); });
  stage.addEventListener("dragover", (e) => { e.preventDefault(); e.dataTransfer.dropEffect = "copy"; });
  stage.addEventListener("dragleave", () => { if (--depth <= 0) { depth = 0; stage.classList.remove("dropping"); } });
  stage.addEventListener("drop", (e) => {
    e.preventDefault();
    depth = 0;
    stage.classList.remove("dropping");
    const file = e.dataTransfer.files[0];
    if (file) track(importFile(file));
    else showMessage("Drop a line file (.json, .csv), a mesh (.obj, .ply, .off, .stl) or a grayscale .png.", "import");
  });

  // export
  const base = () => `raglines-${state.preset === "import" ? state.data.name : state.preset}-sigma${fmt(state.sigma, 3)}`;
  const describe = () => `raglines ${state.mode === "height" ? "height field" : `surface (${state.topology})`}, ${state.data.count} lines from ${state.data.name}, sigma ${state.sigma}, stretch ${state.stretch}, grid ${mesh.nu} x ${mesh.nv}`;
  const needMesh = () => {
    if (!mesh) showMessage("Nothing to export yet.", "export");
    return Boolean(mesh);
  };
  $("export-obj").addEventListener("click", async () => {
    await idle(); // the full grid, not a coarse one
    if (needMesh()) download(new Blob([meshToObj(mesh, describe())], { type: "model/obj" }), `${base()}.obj`);
  });
  $("export-stl").addEventListener("click", async () => {
    await idle();
    if (needMesh()) download(new Blob([meshToStl(mesh, describe())], { type: "model/stl" }), `${base()}.stl`);
  });
  $("export-json").addEventListener("click", () => {
    const sigmas = state.mode === "height" ? { height_field: [state.sigma] } : { parametric: [state.sigma] };
    const text = linesToJson(state.data, { topology: state.topology, sigmas, stretch: state.stretch });
    download(new Blob([text], { type: "application/json" }), `${base()}-lines.json`);
  });
  $("export-png").addEventListener("click", () => {
    frame();
    $("view").toBlob((blob) => download(blob, `${base()}.png`), "image/png");
  });

  window.addEventListener("keydown", (e) => {
    if (e.target.closest?.("input, select, textarea") || e.ctrlKey || e.metaKey || e.altKey) return;
    const actions = {
      r: () => setView("reset"), f: () => setView("front"), b: () => setView("back"), t: () => setView("top"),
      w: () => $("wireframe").click(), l: () => $("lines").click(), s: () => $("through").click(),
    };
    actions[e.key]?.();
  });
  window.addEventListener("hashchange", () => {
    if (location.hash !== writtenHash) applyHash();
  });
}

function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = Object.assign(document.createElement("a"), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

// ---- start -------------------------------------------------------------------------------

async function start() {
  const canvas = $("view");
  try {
    renderer = new Renderer(canvas);
  } catch (error) {
    showMessage(`${error.message}: the viewer needs WebGL2.`);
    document.body.dataset.ready = "error";
    return;
  }
  // exact device pixels where the browser reports them (and then a zoom or a move to another
  // screen resizes too); otherwise CSS pixels times devicePixelRatio, re-read when it changes
  const observer = new ResizeObserver(([entry]) => {
    const box = entry.devicePixelContentBoxSize?.[0];
    deviceSize = box ? [box.inlineSize, box.blockSize] : null;
    invalidate();
  });
  try {
    observer.observe(canvas, { box: "device-pixel-content-box" });
  } catch {
    observer.observe(canvas);
  }
  const watchRatio = () => {
    matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`).addEventListener("change", () => {
      invalidate();
      watchRatio();
    }, { once: true });
  };
  watchRatio();
  installOrbit(canvas);
  installControls();
  try {
    // The build init() would pick (SIMD where the browser has it), compiled once for the page
    // and its workers.
    const module = await WebAssembly.compileStreaming(fetch(raglines.wasmUrl));
    await init({ module_or_path: module });
    const workers = Math.max(1, Math.min(4, navigator.hardwareConcurrency || 2));
    pool = await SurfaceWorkers.create({ workers, wasm: module });
    hook.simd = pool.simd;
    hook.relaxedSimd = pool.relaxedSimd;
    meshes = await MeshInput.create(module);
  } catch (error) {
    showMessage(`Could not start the package: ${error.message}`);
    document.body.dataset.ready = "error";
    return;
  }
  await applyHash();
  hook.ready = true;
  document.body.dataset.ready = "true";
}

start();
