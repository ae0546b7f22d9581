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
import { Requests } from "./messages.js";
import { wasmUrl } from "./raglines.js";

/** A sensible default: one worker per core, at most 8. */
function defaultWorkers() {
  const cores = globalThis.navigator?.hardwareConcurrency ?? 2;
  return Math.max(1, Math.min(8, cores));
}

export class SurfaceWorkers {
  #workers = [];
  #requests = new Requests();
  #topology = "plane";
  #indices = new Map();
  /** Per worker, the buffers of its last rows, to send back with its next request. */
  #bandBuffers = [];
  #tileRows = 8;
  #simd = false;
  #relaxedSimd = false;

  /**
   * Starts `workers` module workers and loads the wasm in each.
   * @param {{ workers?: number, wasm?: URL | string | WebAssembly.Module }} [options]
   *   `wasm`: the wasm file's URL (default: the build `init()` picks, the fastest supported),
   *   or a compiled module.
   */
  static async create({ workers = defaultWorkers(), wasm } = {}) {
    if (!Number.isInteger(workers) || workers < 1 || workers > 64) {
      throw new Error(`workers: must be an integer from 1 to 64, got ${workers}`);
    }
    const module = wasm instanceof WebAssembly.Module
      ? wasm
      : await WebAssembly.compileStreaming(fetch(wasm ?? wasmUrl));
    const pool = new SurfaceWorkers();
    for (let k = 0; k < workers; k++) {
      const worker = new Worker(new URL("./worker.js", import.meta.url), { type: "module" });
      worker.onmessage = ({ data }) => pool.#requests.settle(data);
      worker.onerror = (event) => pool.#requests.fail(new Error(`worker ${k}: ${event.message ?? "failed to start"}`));
      pool.#workers.push(worker);
    }
    const [ready] = await pool.#all(() => ({ type: "init", module }));
    pool.#tileRows = ready.tileRows;
    pool.#simd = ready.simd;
    pool.#relaxedSimd = ready.relaxedSimd;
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
  async setSurface(lines, options) {
    const [first] = await this.#all(() => ({ type: "lines", kind: "surface", lines, options }));
    this.#topology = options?.topology ?? "plane";
    return first.lineCount;
  }

  /** Sends the lines of a HeightField (same arguments as `new HeightField`) to every worker. */
  async setHeightField(lines, options) {
    const [first] = await this.#all(() => ({ type: "lines", kind: "heightField", lines, options }));
    this.#topology = "plane";
    return first.lineCount;
  }

  /** Changes sigma and/or stretch in every worker; cheap, the lines stay where they are. */
  async setSmoothness({ sigma, stretch } = {}) {
    await this.#all(() => ({ type: "smoothness", sigma, stretch }));
  }

  /**
   * The Surface's grid, as `Surface.evaluateGrid(nu, nv, reuse)` returns it: into `reuse`'s
   * arrays (an earlier mesh) where their lengths fit, once every worker's rows are in (so a
   * failed call leaves them as they were).
   */
  evaluateGrid(nu, nv, reuse) {
    return this.#grid({ nu, nv }, reuse);
  }

  /** The HeightField's mesh, as `HeightField.evaluateMesh(...)` returns it; `reuse` as above. */
  evaluateMesh(xmin, xmax, ymin, ymax, nx, ny, reuse) {
    return this.#grid({ nu: nx, nv: ny, bounds: [xmin, xmax, ymin, ymax] }, reuse);
  }

  /**
   * How far the surface is from data points (a mesh's vertexPositions and vertexUv), as
   * `Surface.distanceToPoints` reports it; one worker computes it, on the surface it holds.
   */
  distanceToPoints(positions, uv) {
    return this.#call(0, { type: "distance", positions, uv });
  }

  /** Stops the workers; pending promises reject. */
  terminate() {
    for (const w of this.#workers) w.terminate();
    this.#workers = [];
    this.#requests.fail(new Error("SurfaceWorkers: terminated"));
  }

  async #grid(grid, reuse) {
    const { nu, nv } = grid;
    for (const key of reuse == null ? [] : ["positions", "normals"]) {
      if (!(reuse[key] instanceof Float32Array)) {
        throw new Error(`reuse.${key}: not a Float32Array; expected a mesh an evaluation returned`);
      }
    }
    const n = this.#workers.length;
    // Contiguous bands of rows, one per worker, cut at whole culling tiles so the result is
    // exactly that of one Surface. Every worker validates the grid, so a bad resolution
    // rejects even when its band is empty.
    const rows = Number.isInteger(nv) && nv > 0 ? nv : 0;
    const tiles = Math.ceil(rows / this.#tileRows);
    const cut = (k) => Math.min(rows, Math.floor((k * tiles) / n) * this.#tileRows);
    const bands = this.#workers.map((_, k) => [k, cut(k), cut(k + 1)]);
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

  #call(k, message, transfer = []) {
    if (!this.#workers[k]) return Promise.reject(new Error("SurfaceWorkers: terminated"));
    return this.#requests.send(this.#workers[k], message, transfer);
  }

  #all(message) {
    return Promise.all(this.#workers.map((_, k) => this.#call(k, message())));
  }
}
