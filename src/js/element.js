// <raglines-surface>: a surface over lines in a page, drawn with WebGL2 (render.js, the
// viewer's renderer) and evaluated on workers. Importing this file defines the element.
//
//   <script type="module">import "raglines/element.js";</script>
//   <raglines-surface src="lines.json" sigma="0.05" controls style="height: 320px"></raglines-surface>
//
// Every element on the page shares one SurfaceWorkers pool: the first to connect makes it,
// and the last to leave ends it. The pool holds one element's lines at a time, so a request
// from another element sends its lines first; requests run one at a time, in order.
import init, { InputMesh } from "./raglines.js";
import { LineData, parseLineFile } from "./io.js";
import { cameraView, FOVY, Renderer } from "./render.js";
import { SurfaceWorkers } from "./workers.js";

const MESH_FILE = /\.(obj|ply|off|stl)(\?|#|$)/i;
const DEFAULTS = { sigma: 0.05, stretch: 0.5, resolution: 96 };

/** The pool the elements share, and which element's lines it holds. */
const shared = { pool: null, users: 0, queue: Promise.resolve(), holder: null };

function sharedPool() {
  if (!shared.pool) {
    const pool = SurfaceWorkers.create({ workers: Math.max(1, Math.min(4, globalThis.navigator?.hardwareConcurrency ?? 2)) });
    shared.pool = pool;
    // A failed start is not kept: the next request tries again.
    pool.catch(() => shared.pool === pool && (shared.pool = null));
  }
  return shared.pool;
}

/** Runs `job(pool)` for `element` after the jobs queued before it; none once it has left. */
function queued(element, job) {
  const run = shared.queue.then(async () => {
    if (!element.isConnected || shared.users === 0) throw new Error("<raglines-surface>: removed from the page");
    return job(await sharedPool());
  });
  shared.queue = run.catch(() => {});
  return run;
}

/** Ends the pool once no element uses it; a move in the page (out and back in the same
 * task) keeps it. */
function release() {
  setTimeout(() => {
    if (shared.users > 0 || !shared.pool) return;
    const pool = shared.pool;
    shared.pool = null;
    shared.holder = null;
    pool.then((p) => p.terminate(), () => {});
  });
}

/** `text` ("#rrggbb", "#rgb" or "height") as the renderer's options: a linear colour or the map. */
function colourOption(text) {
  if (text === "height") return { colourBy: 1 };
  const hex = /^#([0-9a-f]{3}|[0-9a-f]{6})$/i.exec(text?.trim() ?? "");
  if (!hex) return { colourBy: 0 };
  const digits = hex[1].length === 3 ? [...hex[1]].map((c) => c + c) : hex[1].match(/../g);
  const linear = (c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
  return { colourBy: 0, front: digits.map((d) => linear(parseInt(d, 16) / 255)) };
}

/** A finite number attribute within [lo, hi], or the default. */
function numberAttribute(element, name, lo, hi) {
  const text = element.getAttribute(name);
  if (text === null) return DEFAULTS[name];
  const value = Number(text);
  if (!Number.isFinite(value) || value < lo || value > hi) throw new Error(`${name}: expected a number from ${lo} to ${hi}, got "${text}"`);
  return value;
}

// Server-side rendering imports this file with no DOM: the class is still defined, on a
// stand-in base, and nothing is registered.
const Base = globalThis.HTMLElement ?? class {};

const STYLE = `
:host { display: block; position: relative; width: 320px; height: 240px; outline: none; contain: content; }
:host([hidden]) { display: none; }
canvas { width: 100%; height: 100%; display: block; touch-action: none; cursor: grab; }
[part=message] { position: absolute; left: 8px; right: 8px; top: 8px; font: 12px/1.4 system-ui, sans-serif;
  color: #fde0a6; background: rgba(20, 22, 26, 0.85); padding: 4px 8px; border-radius: 4px; }
[part=message]:empty { display: none; }
[part=controls] { position: absolute; left: 8px; bottom: 8px; display: flex; gap: 12px; font: 12px system-ui, sans-serif;
  color: #dde; background: rgba(20, 22, 26, 0.6); padding: 4px 8px; border-radius: 4px; }
[part=controls][hidden] { display: none; }
label { display: flex; gap: 4px; align-items: center; }
input { width: 90px; }`;

export class RaglinesSurface extends Base {
  static observedAttributes = ["src", "sigma", "stretch", "resolution", "topology", "colour", "controls", "camera"];

  /** The SurfaceWorkers pool the elements share (a promise), or null when none is connected. */
  static get pool() {
    return shared.pool;
  }

  #data = null; // { lines, topology, info: LineData } of the lines drawn
  #version = 0; // changes with the lines or the topology, which the pool must be sent again
  #mesh = null; // the last good Mesh
  #renderer = null;
  #canvas;
  #message;
  #controls;
  #orbit = { yaw: -60, pitch: 32, zoom: 1 };
  #busy = false;
  #again = false;
  #resize = null;
  #loads = 0;
  #connected = false;

  constructor() {
    super();
    const root = this.attachShadow({ mode: "open" });
    root.innerHTML = `<style>${STYLE}</style><canvas part="canvas"></canvas><div part="message" role="status"></div>
<div part="controls" hidden><label>&sigma; <input name="sigma" type="range" min="-3" max="0" step="0.01"></label>
<label>grid <input name="resolution" type="range" min="8" max="256" step="8"></label></div>`;
    this.#canvas = root.querySelector("canvas");
    this.#message = root.querySelector("[part=message]");
    this.#controls = root.querySelector("[part=controls]");
    const [sigma, resolution] = this.#controls.querySelectorAll("input");
    sigma.addEventListener("input", () => this.setAttribute("sigma", (10 ** Number(sigma.value)).toPrecision(3)));
    resolution.addEventListener("input", () => this.setAttribute("resolution", resolution.value));
    this.addEventListener("keydown", (e) => this.#key(e));
    // Lines set before this file defined the element sit on the instance, hiding the setter.
    if (Object.hasOwn(this, "lines")) {
      const lines = this.lines;
      delete this.lines;
      this.lines = lines;
    }
  }

  /** The lines drawn: { p0, p1, uv0?, uv1? }, as `new Surface` takes them. Setting them
   * replaces `src`'s. */
  get lines() {
    return this.#data?.lines ?? null;
  }

  set lines(lines) {
    this.#loads++; // a file still loading no longer replaces these
    try {
      const info = new LineData({ p0: Float64Array.from(lines.p0), p1: Float64Array.from(lines.p1),
        uv0: lines.uv0 ? Float64Array.from(lines.uv0) : null, uv1: lines.uv1 ? Float64Array.from(lines.uv1) : null });
      this.#show(info, null);
    } catch (error) {
      this.#fail(new Error(`lines: ${error.message}`, { cause: error }));
    }
  }

  /** The last surface evaluated (a Mesh: positions, normals, indices, nu, nv), or null. */
  get surface() {
    return this.#mesh;
  }

  connectedCallback() {
    this.#connected = true;
    shared.users++;
    if (!this.hasAttribute("tabindex")) this.tabIndex = 0;
    try {
      this.#renderer ??= new Renderer(this.#canvas);
      if (this.#data) this.#uploadLines();
    } catch (error) {
      this.#fail(new Error(`${error.message}: <raglines-surface> needs WebGL2`));
      return;
    }
    this.#resize = new ResizeObserver(() => this.#draw());
    this.#resize.observe(this);
    this.#installOrbit();
    this.#syncControls();
    if (this.#data) this.#evaluate();
  }

  disconnectedCallback() {
    this.#connected = false;
    this.#resize?.disconnect();
    this.#renderer?.dispose();
    this.#renderer = null;
    // The old canvas's context is lost for good: a fresh one, should the element come back.
    const fresh = document.createElement("canvas");
    fresh.setAttribute("part", "canvas");
    this.#canvas.replaceWith(fresh);
    this.#canvas = fresh;
    if (shared.holder?.element === this) shared.holder = null;
    if (--shared.users === 0) release();
  }

  attributeChangedCallback(name, old, value) {
    if (old === value) return;
    if (name === "src") this.#load(value);
    else if (name === "controls") this.#syncControls();
    else if (name === "camera") this.#setCamera(value);
    else if (name === "colour") this.#draw();
    else {
      if (name === "topology") this.#version++;
      this.#syncControls();
      this.#evaluate();
    }
  }

  async #load(src) {
    const load = ++this.#loads;
    if (!src) return;
    try {
      const response = await fetch(new URL(src, document.baseURI));
      if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText}`.trim());
      const name = new URL(src, document.baseURI).pathname.split("/").pop() || "lines";
      let info, topology = null;
      if (MESH_FILE.test(src)) {
        await init();
        // A mesh's parametrization decides its topology; the attribute cannot change it.
        const mesh = InputMesh.read(new Uint8Array(await response.arrayBuffer()), name);
        try {
          const lines = mesh.lines();
          info = new LineData(lines);
          topology = lines.topology;
        } finally {
          mesh.free();
        }
      } else {
        info = parseLineFile(await response.text(), name);
      }
      if (load === this.#loads) this.#show(info, topology);
    } catch (error) {
      if (load === this.#loads) this.#fail(new Error(`src ${src}: ${error.message}`, { cause: error }));
    }
  }

  /** `topology`: the mesh's, which the attribute does not override; null for line files. */
  #show(info, topology) {
    this.#data = { lines: info.arrays(), topology, info };
    this.#version++;
    if (this.#renderer) this.#uploadLines();
    this.#evaluate();
  }

  #uploadLines() {
    const { p0, p1 } = this.#data.info;
    this.#renderer.setLines(p0, p1, p0.filter((_, k) => k % 3 === 2), p1.filter((_, k) => k % 3 === 2));
  }

  /** Evaluates on the shared pool; a request made meanwhile runs once this one is done. */
  async #evaluate() {
    if (!this.#data || !this.#connected) return;
    if (this.#busy) {
      this.#again = true;
      return;
    }
    this.#busy = true;
    try {
      const sigma = numberAttribute(this, "sigma", 1e-9, 1e9);
      const stretch = numberAttribute(this, "stretch", 0, 1e9);
      const n = Math.round(numberAttribute(this, "resolution", 3, 1024));
      const data = this.#data, version = this.#version;
      const topology = data.topology ?? this.getAttribute("topology") ?? data.info.topology;
      const started = performance.now();
      const mesh = await queued(this, async (pool) => {
        const key = { element: this, version };
        if (shared.holder?.element !== this || shared.holder.version !== version) {
          shared.holder = null;
          await pool.setSurface(data.lines, { topology, sigma, stretch });
          shared.holder = key;
        } else {
          await pool.setSmoothness({ sigma, stretch });
        }
        return pool.evaluateGrid(n, n);
      });
      if (!this.#connected) return;
      this.#mesh = { ...mesh, topology };
      this.#renderer?.setMesh(mesh, mesh.positions.filter((_, k) => k % 3 === 2), topology);
      this.#message.textContent = "";
      this.#draw();
      this.dispatchEvent(new CustomEvent("evaluated", {
        detail: { mesh: this.#mesh, sigma, stretch, lineCount: data.info.count, milliseconds: performance.now() - started },
      }));
    } catch (error) {
      if (this.#connected) this.#fail(error);
    } finally {
      this.#busy = false;
      if (this.#again) {
        this.#again = false;
        this.#evaluate();
      }
    }
  }

  /** Shows `error` over the view and fires `error`; the last surface stays drawn. */
  #fail(error) {
    this.#message.textContent = error.message;
    this.dispatchEvent(new CustomEvent("error", { detail: { error } }));
  }

  #syncControls() {
    this.#controls.hidden = !this.hasAttribute("controls");
    const [sigma, resolution] = this.#controls.querySelectorAll("input");
    const value = (name) => Number(this.getAttribute(name) ?? DEFAULTS[name]);
    sigma.value = String(Math.log10(value("sigma")));
    resolution.value = String(value("resolution"));
  }

  /** `camera`: "yaw pitch zoom" (degrees; zoom 1 frames the lines), read when it changes. */
  #setCamera(text) {
    const [yaw, pitch, zoom] = (text ?? "").trim().split(/\s+/).map(Number);
    if (Number.isFinite(yaw) && Number.isFinite(pitch)) {
      Object.assign(this.#orbit, { yaw, pitch, zoom: Number.isFinite(zoom) && zoom > 0 ? zoom : 1 });
    }
    this.#draw();
  }

  /** The orbit framed on the lines' bounding box, as the viewer frames its data. */
  #view() {
    const info = this.#data.info;
    const target = info.min.map((lo, c) => (lo + info.max[c]) / 2);
    const distance = (info.diagonal / 2 / Math.sin(FOVY / 2)) * 1.1 / this.#orbit.zoom;
    return cameraView({ ...this.#orbit, target, distance }, info);
  }

  #draw() {
    if (!this.#renderer || !this.#data) return;
    const dpr = globalThis.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(this.clientWidth * dpr)), height = Math.max(1, Math.round(this.clientHeight * dpr));
    if (this.#canvas.width !== width || this.#canvas.height !== height) [this.#canvas.width, this.#canvas.height] = [width, height];
    const info = this.#data.info;
    const range = [info.min[2], info.max[2] > info.min[2] ? info.max[2] : info.min[2] + 1];
    this.#renderer.draw(this.#view(), {
      ...colourOption(this.getAttribute("colour")), range, lineRange: range, lines: true, through: true, dpr, wireframe: false,
    });
  }

  #turn(dyaw, dpitch) {
    this.#orbit.yaw += dyaw;
    this.#orbit.pitch = Math.max(-89, Math.min(89, this.#orbit.pitch + dpitch));
    this.#draw();
  }

  #zoom(factor) {
    this.#orbit.zoom = Math.max(0.2, Math.min(20, this.#orbit.zoom * factor));
    this.#draw();
  }

  #key(e) {
    const turns = { ArrowLeft: [5, 0], ArrowRight: [-5, 0], ArrowUp: [0, 5], ArrowDown: [0, -5] };
    if (turns[e.key]) this.#turn(...turns[e.key]);
    else if (e.key === "+" || e.key === "=") this.#zoom(1.1);
    else if (e.key === "-") this.#zoom(1 / 1.1);
    else return;
    e.preventDefault();
  }

  /** The pointer's orbit and zoom, on the current canvas (a fresh one after each removal). */
  #installOrbit() {
    const canvas = this.#canvas;
    if (canvas.dataset.orbit) return;
    canvas.dataset.orbit = "on";
    let last = null;
    canvas.addEventListener("pointerdown", (e) => {
      last = [e.clientX, e.clientY];
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener("pointermove", (e) => {
      if (!last) return;
      this.#turn(-(e.clientX - last[0]) * 0.4, (e.clientY - last[1]) * 0.4);
      last = [e.clientX, e.clientY];
    });
    canvas.addEventListener("pointerup", () => (last = null));
    canvas.addEventListener("wheel", (e) => {
      e.preventDefault();
      this.#zoom(Math.exp(-e.deltaY * 0.001));
    }, { passive: false });
    canvas.addEventListener("webglcontextlost", () => {
      this.#message.textContent = "The browser took this view's WebGL context back (too many on the page).";
    });
  }
}

if (globalThis.customElements && !customElements.get("raglines-surface")) customElements.define("raglines-surface", RaglinesSurface);
