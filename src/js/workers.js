// SurfaceWorkers: evaluate raglines grids across Web Workers, split by rows.
//
//   import init, { SurfaceWorkers } from "raglines/workers.js";
//   const pool = await SurfaceWorkers.create({ workers: 2 });
//   await pool.setSurface({ p0, p1, uv0, uv1 }, { topology: "torus", sigma: 0.05 });
//   let mesh = await pool.evaluateGrid(256, 256);     // same Mesh as Surface.evaluateGrid
//   await pool.setSmoothness({ sigma: 0.02 });          // the lines are not sent again
//   mesh = await pool.evaluateGrid(256, 256, mesh);     // refills mesh's arrays
//   pool.terminate();
//
// The wasm module is compiled once and shared; each worker gets the lines once per set call;
// each worker's rows come back as transferred buffers (not copied) and are laid into one mesh.
// The buffers go back to their worker with its next rows request, to be filled again.
// Every method returns a promise; one that fails rejects with an Error naming the problem and
// leaves the pool working, with the last good state.
import { number, plain, readLines, reuse as reused } from "./guard.js";
import { Requests } from "./messages.js";
import { compile, compiled } from "./loading.js";
import init from "./raglines.js";

/** A sensible default: one worker per core, at most 8. */
function defaultWorkers() {
  const cores = globalThis.navigator?.hardwareConcurrency ?? 2;
  return Math.max(1, Math.min(8, cores));
}

/** Replies that mean a worker can no longer serve: its instance stopped, or it died. */
const STOPPED = /the wasm instance stopped|made by a wasm instance that has since been replaced|stopped: /;

/** Checks that each named value is a number: the workers would read a string as no rows. */
function numbers(values) {
  for (const [name, value] of Object.entries(values)) number(value, name);
}

export class SurfaceWorkers {
  #workers = [];
  #requests = new Requests();
  #topology = "plane";
  #indices = new Map();
  /** Per worker, the buffers of its last rows, to send back with its next request. */
  #bandBuffers = [];
  #tileRows = 8;
  #module = null;
  /** What every worker holds, to give a replaced worker: the lines message and smoothness. */
  #held = { lines: null, smoothness: null };
  #simd = false;
  #relaxedSimd = false;

  /**
   * Starts `workers` module workers and loads the wasm in each.
   * @param {{ workers?: number, wasm?: URL | string | WebAssembly.Module }} [options]
   *   `wasm`: the wasm file's URL (default: the module `init()` compiled, loaded now if not yet),
   *   or a compiled module.
   */
  static async create({ workers = defaultWorkers(), wasm } = {}) {
    if (!Number.isInteger(workers) || workers < 1 || workers > 64) {
      throw new Error(`workers: must be an integer from 1 to 64, got ${workers}`);
    }
    let module = wasm;
    if (wasm === undefined) {
      // The module init() compiled for this thread (loaded now if it was not yet).
      await init();
      module = compiled.module;
    } else if (!(wasm instanceof WebAssembly.Module)) {
      try {
        module = await compile(wasm);
      } catch (error) {
        const message = String(error?.message ?? error).replace(/^init: /, "");
        throw new Error(`SurfaceWorkers.create: wasm: ${message}`, { cause: error });
      }
    }
    const pool = new SurfaceWorkers();
    pool.#module = module;
    try {
      for (let k = 0; k < workers; k++) pool.#workers.push(pool.#start(k));
      const [ready] = await pool.#all(() => ({ type: "init", module }));
      pool.#tileRows = ready.tileRows;
      pool.#simd = ready.simd;
      pool.#relaxedSimd = ready.relaxedSimd;
    } catch (error) {
      pool.terminate(); // nothing keeps running after a failed start
      throw error;
    }
    return pool;
  }

  /** Number of workers. */
  get size() {
    return this.#workers.length;
  }

  /** Whether the workers run a SIMD build (relaxed or not). */
  get simd() {
    return this.#simd;
  }

  /** Whether the workers run the relaxed-SIMD build. */
  get relaxedSimd() {
    return this.#relaxedSimd;
  }

  /** Sends the lines of a parametric Surface (same arguments as `new Surface`) to every worker. */
  setSurface(lines, options) {
    return this.#setLines("surface", lines, options);
  }

  /** Sends the lines of a HeightField (same arguments as `new HeightField`) to every worker. */
  setHeightField(lines, options) {
    return this.#setLines("heightField", lines, options);
  }

  /** Changes sigma and/or stretch in every worker; cheap, the lines stay where they are. */
  async setSmoothness(smoothness = {}) {
    if (smoothness === null || typeof smoothness !== "object") {
      throw new Error("smoothness: expected an object { sigma?, stretch? }");
    }
    const change = plain(smoothness, "smoothness");
    await this.#all(() => ({ type: "smoothness", smoothness: change }));
    const given = Object.entries(change).filter(([, value]) => value !== undefined);
    this.#held.smoothness = { ...this.#held.smoothness, ...Object.fromEntries(given) };
  }

  /**
   * The Surface's grid, as `Surface.evaluateGrid(nu, nv, reuse)` returns it: into `reuse`'s
   * arrays (an earlier mesh) where their lengths fit, once every worker's rows are in (so a
   * failed call leaves them as they were).
   */
  evaluateGrid(nu, nv, reuse) {
    return this.#grid("surface", "evaluateGrid", { nu, nv }, reuse);
  }

  /** The HeightField's mesh, as `HeightField.evaluateMesh(...)` returns it; `reuse` as above. */
  evaluateMesh(xmin, xmax, ymin, ymax, nx, ny, reuse) {
    numbers({ xmin, xmax, ymin, ymax });
    return this.#grid("heightField", "evaluateMesh", { nu: nx, nv: ny, bounds: [xmin, xmax, ymin, ymax] }, reuse);
  }

  /**
   * For GpuSurface: each worker's band of rows of the nu x nv grid, with its float32 tiles
   * as records for the GPU kernels (within `limitBytes` an array) and the rest evaluated;
   * resolves to `[{ start, end, kind, positions, normals, patches, slots, terms, ... }]`.
   */
  async exportGridTiles(nu, nv, limitBytes) {
    this.#holds("surface", "exportGridTiles");
    numbers({ nu, nv, limitBytes });
    const bands = this.#bands(nv);
    const limit = Math.floor(limitBytes / bands.length / 4) * 4;
    const parts = await Promise.all(bands.map(([k, start, end]) =>
      this.#call(k, { type: "tiles", grid: { nu, nv }, start, end, limit })));
    return parts.map((part, b) => ({ start: bands[b][1], end: bands[b][2], ...part }));
  }

  /**
   * How far the surface is from data points (a mesh's vertexPositions and vertexUv), as
   * `Surface.distanceToPoints` reports it; one worker computes it, on the surface it holds.
   */
  async distanceToPoints(positions, uv) {
    this.#holds("surface", "distanceToPoints");
    return this.#call(0, { type: "distance", positions: plain(positions, "positions"), uv: plain(uv, "uv") });
  }

  /** Stops the workers; pending promises reject. */
  terminate() {
    for (const w of this.#workers) w.terminate();
    this.#workers = [];
    this.#requests.fail(new Error("SurfaceWorkers: terminated"));
  }

  async #setLines(kind, lines, options) {
    // One copy, read once and sent to every worker: they all get the same lines.
    const message = { type: "lines", kind, lines: readLines(lines, "lines"), options: plain(options, "options") };
    const [first] = await this.#all(() => message);
    this.#held = { lines: message, smoothness: null };
    this.#topology = kind === "surface" ? (message.options?.topology ?? "plane") : "plane";
    return first.lineCount;
  }

  #holds(kind, method) {
    const held = this.#held.lines?.kind;
    if (held === undefined) throw new Error(`${method}: no lines yet; call setSurface or setHeightField first`);
    if (held !== kind) {
      throw new Error(`${method}: the workers hold a ${held === "surface" ? "Surface" : "HeightField"}; use ${held === "surface" ? "evaluateGrid" : "evaluateMesh"}`);
    }
  }

  async #grid(kind, method, grid, reuse) {
    this.#holds(kind, method);
    numbers(kind === "surface" ? { nu: grid.nu, nv: grid.nv } : { nx: grid.nu, ny: grid.nv });
    const { nu, nv } = grid;
    reuse = reused(reuse, "reuse"); // its arrays, checked as the one-thread API checks them
    const bands = this.#bands(nv);
    const key = `${nu}x${nv}:${this.#topology}`;
    const indices = this.#indices.get(key) ?? this.#call(0, { type: "indices", nu, nv, topology: this.#topology })
      .then((r) => r.indices);
    this.#indices.set(key, indices);
    indices.catch(() => this.#indices.delete(key));
    const replies = Promise.all(bands.map(([k, start, end]) => {
      // Taken: a call made meanwhile sends none, and its worker allocates.
      const buffers = this.#bandBuffers[k];
      this.#bandBuffers[k] = undefined;
      const transfer = buffers ? [buffers.positions.buffer, buffers.normals.buffer] : [];
      return this.#call(k, { type: "rows", grid, start, end, reuse: buffers }, transfer);
    }));
    // Everything in before `reuse` is written: a failed call leaves it as it was.
    const [parts, triangles] = await Promise.all([replies, indices]);
    const length = 3 * nu * nv;
    const output = (array) => (array?.length === length ? array : new Float32Array(length));
    const positions = output(reuse?.positions), normals = output(reuse?.normals);
    parts.forEach((part, b) => {
      positions.set(part.positions, 3 * nu * bands[b][1]);
      normals.set(part.normals, 3 * nu * bands[b][1]);
      this.#bandBuffers[bands[b][0]] = { positions: part.positions, normals: part.normals };
    });
    const pairs = parts.reduce((sum, part) => sum + part.pairs, 0);
    return { positions, normals, indices: triangles, nu, nv, pairs };
  }

  /**
   * Contiguous bands of rows `[worker, start, end]`, one per worker, cut at whole culling
   * tiles so the result is exactly that of one Surface. Every worker validates the grid, so
   * a bad resolution rejects even when its band is empty.
   */
  #bands(nv) {
    const n = this.#workers.length;
    const rows = Number.isInteger(nv) && nv > 0 ? nv : 0;
    const tiles = Math.ceil(rows / this.#tileRows);
    const cut = (k) => Math.min(rows, Math.floor((k * tiles) / n) * this.#tileRows);
    return this.#workers.map((_, k) => [k, cut(k), cut(k + 1)]);
  }

  #call(k, message, transfer = []) {
    if (!this.#workers[k]) return Promise.reject(new Error("SurfaceWorkers: terminated"));
    return this.#requests.send(this.#workers[k], message, transfer).catch((error) => {
      if (!STOPPED.test(error.message)) throw error;
      // Its wasm instance stopped, or the worker died: a new one gets what the others hold.
      this.#replace(k);
      throw new Error(`worker ${k}: ${error.message}; the worker was replaced, call again`, { cause: error });
    });
  }

  #start(k) {
    // Written out in the call, as bundlers (Vite, webpack) recognize a worker by this form.
    const worker = new Worker(new URL("./worker.js", import.meta.url), { type: "module" });
    worker.onmessage = ({ data }) => this.#requests.settle(data);
    worker.onerror = (event) => {
      event.preventDefault?.();
      this.#requests.failWorker(worker, new Error(`worker ${k} (raglines/worker.js): stopped: ${event.message ?? "failed to start"}`));
    };
    return worker;
  }

  #replace(k) {
    if (!this.#workers[k]) return;
    this.#workers[k].terminate();
    this.#requests.failWorker(this.#workers[k], new Error(`worker ${k}: replaced`));
    const worker = this.#start(k);
    this.#workers[k] = worker;
    this.#bandBuffers[k] = undefined;
    const { lines, smoothness } = this.#held;
    const quiet = () => {};
    this.#requests.send(worker, { type: "init", module: this.#module }).catch(quiet);
    if (lines) this.#requests.send(worker, lines).catch(quiet);
    if (smoothness) this.#requests.send(worker, { type: "smoothness", smoothness }).catch(quiet);
  }

  #all(message) {
    if (this.#workers.length === 0) return Promise.reject(new Error("SurfaceWorkers: terminated"));
    return Promise.all(this.#workers.map((_, k) => this.#call(k, message())));
  }
}
