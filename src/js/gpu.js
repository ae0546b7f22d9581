// GpuSurface: a Surface whose float32 tiles are summed by WebGPU compute kernels.
//
//   import init, { GpuSurface } from "raglines/gpu.js";
//   await init();
//   const gpu = await GpuSurface.create({ p0, p1, uv0, uv1 }, { topology: "torus", sigma: 0.05 });
//   let mesh = await gpu.evaluateGrid(256, 256);      // the Mesh of Surface.evaluateGrid
//   gpu.sigma = 0.02;
//   mesh = await gpu.evaluateGrid(256, 256, mesh);    // refills mesh's arrays
//   gpu.free();
//
// Where each tile is computed: the wasm engine culls the lines for every tile and builds the
// float32 terms of each tile its precision guard accepts, exactly as for the CPU kernel;
// those tiles' samples are summed on the GPU (src/js/gpu_kernels.js). The tiles the guard
// refuses (float32 not exact enough there), and any past the adapter's buffer limits, are
// evaluated in wasm, in float64 where the CPU kernel would. So a grid keeps SPEC.md's
// accuracy whatever sigma, and matches Surface.evaluateGrid within it.
//
// With `{ workers }` the wasm part runs in SurfaceWorkers, each worker a band of rows, and
// the GPU sums every band's tiles: the main thread only uploads and reads back.
//
// A lost device (or one destroyed) turns the object to the CPU: evaluateGrid goes on with
// the wasm Surface it holds (or the workers), `backend` says "cpu" and `fallbackReason` why.
import init, { Surface, gridIndices } from "./raglines.js";
import { number, plain, readLines, reuse as reused } from "./guard.js";
import { KERNELS, LAYOUT, WORKGROUP } from "./gpu_kernels.js";
import { SurfaceWorkers } from "./workers.js";

/** Storage buffers are made in multiples of this, grown by half again when they must grow. */
const GRAIN = 1 << 16;
/** Bands' records and parameters sit at multiples of this in the shared buffers (WebGPU's
 * default minStorageBufferOffsetAlignment and minUniformBufferOffsetAlignment). */
const ALIGN = 256;
const aligned = (bytes) => Math.ceil(bytes / ALIGN) * ALIGN;

const gpuOf = () => globalThis.navigator?.gpu;

/** Why an error happened, as text. */
const reason = (error) => String(error?.message ?? error);

/** Thrown inside an evaluation when this grid, not the device, cannot be done on the GPU. */
class CpuInstead extends Error {}

export class GpuSurface {
  #surface;
  #device;
  #ownsDevice;
  #pipelines;
  #layout;
  #buffers = {};
  #indices = null;
  #lost = null;
  #queue = Promise.resolve();
  #freed = false;
  #last = null;
  #adapterInfo;
  /** The workers that do the wasm part, if any; whether this object made them. */
  #pool = null;
  #ownsPool = false;
  /** The lines and options the pool was given, for a tolerance change (sent again). */
  #held = null;
  /** Settles when the pool holds this object's smoothness and tolerance. */
  #synced = Promise.resolve();
  #poolFailure = null;
  /** The smoothness whose table of lines the GPU holds ("" for none yet). */
  #tableFor = "";

  /** Whether this environment has WebGPU (`navigator.gpu`); an adapter may still be refused. */
  static supported() {
    return typeof gpuOf()?.requestAdapter === "function";
  }

  /**
   * A surface over `lines` with `options` as for `new Surface`, evaluated on `device` (a
   * GPUDevice; by default one of its own, on the default adapter). `workers`: the wasm part
   * in that many workers of its own, or in a SurfaceWorkers given (which this object then
   * sets to its surface); by default on this thread. Rejects with an Error naming the cause
   * when the lines or options are refused or there is no usable GPU.
   */
  static async create(lines, options, { device, workers } = {}) {
    await init();
    const surface = new Surface(lines, options);
    const gpu = new GpuSurface();
    gpu.#surface = surface;
    try {
      await gpu.#open(device);
      if (workers instanceof SurfaceWorkers) {
        gpu.#pool = workers;
      } else if (workers !== undefined && workers !== 0) {
        gpu.#pool = await SurfaceWorkers.create({ workers });
        gpu.#ownsPool = true;
      }
      if (gpu.#pool) {
        gpu.#held = { lines: readLines(lines, "lines"), options: plain(options, "options") };
        await gpu.#pool.setSurface(gpu.#held.lines, gpu.#held.options);
      }
      return gpu;
    } catch (error) {
      gpu.free();
      throw error;
    }
  }

  async #open(device) {
    this.#ownsDevice = device === undefined;
    if (device === undefined) {
      if (!GpuSurface.supported()) {
        throw new Error("GpuSurface.create: WebGPU is not available here (no navigator.gpu); use Surface or SurfaceWorkers");
      }
      let adapter;
      try {
        adapter = await gpuOf().requestAdapter();
      } catch (error) {
        throw new Error(`GpuSurface.create: requesting a WebGPU adapter failed: ${reason(error)}`, { cause: error });
      }
      if (!adapter) throw new Error("GpuSurface.create: no WebGPU adapter is available; use Surface or SurfaceWorkers");
      const limits = adapter.limits;
      try {
        device = await adapter.requestDevice({
          requiredLimits: {
            maxStorageBufferBindingSize: limits.maxStorageBufferBindingSize,
            maxBufferSize: limits.maxBufferSize,
          },
        });
      } catch (error) {
        throw new Error(`GpuSurface.create: the adapter refused a device: ${reason(error)}`, { cause: error });
      }
      this.#adapterInfo = adapter.info;
    } else if (typeof device?.createComputePipelineAsync !== "function") {
      throw new Error("GpuSurface.create: device: expected a GPUDevice");
    } else {
      this.#adapterInfo = device.adapterInfo;
    }
    this.#device = device;
    device.lost.then((info) => {
      this.#lost ??= `the GPU device was lost (${info.reason}: ${info.message || "no message"})`;
    });
    const module = device.createShaderModule({ code: KERNELS });
    const entries = [{ binding: 0, visibility: GPUShaderStage.COMPUTE, buffer: { type: "uniform" } }];
    for (let b = 1; b <= 3; b++) entries.push({ binding: b, visibility: GPUShaderStage.COMPUTE, buffer: { type: "read-only-storage" } });
    for (let b = 4; b <= 5; b++) entries.push({ binding: b, visibility: GPUShaderStage.COMPUTE, buffer: { type: "storage" } });
    entries.push({ binding: 6, visibility: GPUShaderStage.COMPUTE, buffer: { type: "read-only-storage" } });
    this.#layout = device.createBindGroupLayout({ entries });
    const layout = device.createPipelineLayout({ bindGroupLayouts: [this.#layout] });
    try {
      const [flat, sphere] = await Promise.all(["flat", "sphere"].map((entryPoint) =>
        device.createComputePipelineAsync({ layout, compute: { module, entryPoint } })));
      this.#pipelines = { flat, sphere };
    } catch (error) {
      const info = await module.getCompilationInfo?.().catch(() => null);
      const errors = (info?.messages ?? []).filter((m) => m.type === "error")
        .map((m) => `line ${m.lineNum}: ${m.message}`).join("; ");
      if (this.#ownsDevice) device.destroy();
      throw new Error(`GpuSurface.create: the GPU kernels did not compile: ${errors || reason(error)}`, { cause: error });
    }
  }

  #check(label) {
    if (this.#freed) throw new Error(`GpuSurface: used after free() (${label})`);
  }

  /** "gpu", or "cpu" once the device is lost (see `fallbackReason`). */
  get backend() {
    return this.#lost === null ? "gpu" : "cpu";
  }

  /** Why evaluation went to the CPU, or null while the GPU serves. */
  get fallbackReason() {
    return this.#lost;
  }

  /** The adapter's GPUAdapterInfo (vendor, architecture, device, description), if known. */
  get adapterInfo() {
    return this.#adapterInfo;
  }

  /** The GPUDevice the kernels run on. */
  get device() {
    return this.#device;
  }

  /** The wasm Surface this one evaluates with: lines, smoothness, the CPU tiles. */
  get surface() {
    this.#check("surface");
    return this.#surface;
  }

  /** The SurfaceWorkers doing the wasm part, or null where this thread does it. */
  get workers() {
    return this.#pool;
  }

  get topology() { return this.surface.topology; }
  get lineCount() { return this.surface.lineCount; }
  get sigma() { return this.surface.sigma; }
  // A setter cannot return the workers' promise: a failure there goes to the next grid.
  set sigma(value) { this.setSmoothness({ sigma: value }).catch(() => {}); }
  get stretch() { return this.surface.stretch; }
  set stretch(value) { this.setSmoothness({ stretch: value }).catch(() => {}); }
  get tolerance() { return this.surface.tolerance; }
  set tolerance(value) {
    this.surface.tolerance = value; // checked here first: a refused value changes nothing
    if (this.#pool) {
      const { sigma, stretch } = this.#surface;
      this.#held.options = { ...this.#held.options, sigma, stretch, tolerance: value };
      this.#follow(() => this.#pool.setSurface(this.#held.lines, this.#held.options)).catch(() => {});
    }
  }

  /**
   * Sets sigma and stretch at once, as Surface.setSmoothness (a refused pair throws and
   * changes nothing); resolves once the workers, if any, hold it too (evaluations wait).
   */
  setSmoothness(smoothness) {
    this.surface.setSmoothness(smoothness);
    if (!this.#pool) return Promise.resolve();
    const { sigma, stretch } = this.#surface;
    this.#held.options = { ...this.#held.options, sigma, stretch };
    return this.#follow(() => this.#pool.setSmoothness({ sigma, stretch }));
  }

  /**
   * Runs `change` on the pool after the changes before it; evaluations wait for it, and the
   * next one rejects with its error if it failed.
   */
  #follow(change) {
    const done = this.#synced.then(change);
    this.#synced = done.catch((error) => {
      this.#poolFailure = error;
    });
    return done;
  }

  /**
   * Waits for the pool to hold this object's state. If a change failed there (a worker
   * replaced meanwhile, say), the whole state is sent again, as the workers' bands must be
   * at this thread's smoothness; if that fails too, the error is thrown.
   */
  async #poolReady() {
    await this.#synced;
    if (!this.#poolFailure) return;
    const failure = this.#poolFailure;
    this.#poolFailure = null;
    try {
      await this.#pool.setSurface(this.#held.lines, this.#held.options);
    } catch (error) {
      this.#poolFailure = failure;
      throw new Error(`GpuSurface: the workers did not take a change: ${reason(failure)}`, { cause: error });
    }
  }

  /**
   * What the last evaluation did: `{ backend, tilesGpu, tilesCpuFloat32, tilesFloat64,
   * pairsGpu, pairsCpu }` (tiles the GPU summed, tiles wasm summed in float32 because the
   * buffers were full, tiles wasm summed in float64, and the (sample, line) pairs of each),
   * with `reason` where the grid went to the CPU.
   */
  get lastEvaluation() {
    return this.#last;
  }

  /**
   * The surface on an nu x nv grid, as Surface.evaluateGrid gives it (positions, analytic
   * normals, triangle indices); into `reuse`'s arrays (an earlier mesh) where their lengths
   * fit. Calls are served one after another.
   */
  evaluateGrid(nu, nv, reuse) {
    return this.#serve("evaluateGrid", nu, nv, reuse, false);
  }

  /**
   * The grid left on the GPU, for a WebGPU renderer: `{ positions, normals, indices, nu, nv,
   * pairs }`, positions and normals GPUBuffers (STORAGE | VERTEX | COPY_SRC) of 3 float32 per
   * vertex, owned by this object and valid until its next evaluation (which refills or replaces
   * them), indices a Uint32Array.
   * After the device is lost it rejects: there is no GPU to leave the grid on.
   */
  evaluateGridBuffers(nu, nv) {
    return this.#serve("evaluateGridBuffers", nu, nv, undefined, true);
  }

  #serve(label, nu, nv, reuse, keep) {
    const run = async () => {
      this.#check(label);
      number(nu, "nu");
      number(nv, "nv");
      const arrays = reused(reuse, "reuse");
      if (this.#lost !== null) {
        if (keep) throw new Error(`GpuSurface.${label}: ${this.#lost}`);
        return this.#cpu(nu, nv, arrays);
      }
      try {
        return await this.#gpu(nu, nv, arrays, keep);
      } catch (error) {
        this.#check(label); // freed meanwhile
        if (error instanceof CpuInstead) {
          // This grid is past what the adapter takes: the CPU evaluates it, the GPU stays.
          if (keep) throw new Error(`GpuSurface.${label}: ${error.message}`, { cause: error });
          return this.#cpu(nu, nv, arrays, error.message);
        }
        // A device lost meanwhile: this grid from the CPU too, the next ones as well.
        if (this.#lost === null && !this.#deviceGone(error)) throw error;
        this.#lost ??= `the GPU device stopped: ${reason(error)}`;
        if (keep) throw new Error(`GpuSurface.${label}: ${this.#lost}`, { cause: error });
        return this.#cpu(nu, nv, arrays);
      }
    };
    const done = this.#queue.then(run, run);
    this.#queue = done.catch(() => {});
    return done;
  }

  #deviceGone(error) {
    return error?.name === "OperationError" || error?.name === "AbortError" || /lost|destroyed/i.test(reason(error));
  }

  async #cpu(nu, nv, arrays, why = this.#lost) {
    let mesh;
    if (this.#pool) {
      await this.#poolReady();
      mesh = await this.#pool.evaluateGrid(nu, nv, arrays);
    } else {
      mesh = this.#surface.evaluateGrid(nu, nv, arrays);
    }
    this.#last = { backend: "cpu", reason: why, tilesGpu: 0, tilesCpuFloat32: null, tilesFloat64: null, pairsGpu: 0, pairsCpu: mesh.pairs };
    return mesh;
  }

  async #gpu(nu, nv, arrays, keep) {
    const device = this.#device;
    const limit = Math.min(device.limits.maxStorageBufferBindingSize, device.limits.maxBufferSize);
    const vertexBytes = 12 * nu * nv;
    // Mapped ranges start at multiples of 8.
    const normalsAt = Math.ceil(vertexBytes / 8) * 8;
    if (vertexBytes > limit || (!keep && normalsAt + vertexBytes > device.limits.maxBufferSize)) {
      throw new CpuInstead(`${nu} x ${nv} vertices need ${vertexBytes} bytes a buffer (twice that to read back); this adapter takes ${limit} (${device.limits.maxBufferSize} to read back)`);
    }
    await this.#poolReady();
    this.#check("evaluateGrid");
    // The table of lines at this smoothness, which the terms refer to: this thread's
    // Surface has the smoothness the workers have. (A view of wasm memory, copied at once.)
    const smoothness = `${this.#surface.sigma} ${this.#surface.stretch}`;
    if (this.#tableFor !== smoothness) {
      const table = this.#surface.exportLineTable();
      if (table.byteLength > limit) throw new CpuInstead(`the table of lines needs ${table.byteLength} bytes; this adapter binds at most ${limit}`);
      this.#fit("lines", table.byteLength, GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST);
      device.queue.writeBuffer(this.#buffers.lines, 0, table);
      this.#tableFor = smoothness;
    }
    // The bands of rows and their records: from the workers, or (views of wasm memory,
    // copied to the GPU before anything else runs here) from this thread.
    // Validation and memory errors of this grid's GPU work (a binding past a limit, say)
    // are caught here, not left to give a grid of zeros.
    device.pushErrorScope("out-of-memory");
    device.pushErrorScope("validation");
    const scopes = () => Promise.all([device.popErrorScope(), device.popErrorScope()]);
    try {
      const bands = this.#pool
        ? await this.#pool.exportGridTiles(nu, nv, limit - ALIGN * this.#pool.size) // room to align
        : [{ start: 0, end: nv, ...this.#surface.exportGridTiles(nu, nv, 0, nv, limit - ALIGN) }];
      this.#check("evaluateGrid");
      // Where each band's records go in the shared buffers.
      const at = { patches: 0, slots: 0, terms: 0 };
      const places = bands.map((band) => {
        const place = { ...at };
        for (const key of Object.keys(at)) at[key] += aligned(band[key].byteLength);
        return place;
      });
      const b = this.#buffers;
      const out = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST | GPUBufferUsage.COPY_SRC | GPUBufferUsage.VERTEX;
      const input = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST;
      this.#fit("positions", vertexBytes, out);
      this.#fit("normals", vertexBytes, out);
      for (const key of Object.keys(at)) this.#fit(key, at[key], input);
      this.#fit("params", ALIGN * bands.length, GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST);
      const queue = device.queue;
      const encoder = device.createCommandEncoder();
      const last = { backend: "gpu", tilesGpu: 0, tilesCpuFloat32: 0, tilesFloat64: 0, pairsGpu: 0, pairsCpu: 0 };
      const perDimension = device.limits.maxComputeWorkgroupsPerDimension;
      bands.forEach((band, k) => {
        const first = 3 * nu * band.start;
        queue.writeBuffer(b.positions, 4 * first, band.positions);
        queue.writeBuffer(b.normals, 4 * first, band.normals);
        last.tilesGpu += band.tilesExported;
        last.tilesCpuFloat32 += band.tilesF32;
        last.tilesFloat64 += band.tilesF64;
        last.pairsGpu += band.pairsExported;
        last.pairsCpu += band.pairs;
        const slotCount = band.slots.length / LAYOUT[band.kind].slot;
        if (slotCount === 0) return;
        const place = places[k];
        for (const key of Object.keys(at)) queue.writeBuffer(b[key], place[key], band[key]);
        const groups = Math.ceil(slotCount / WORKGROUP);
        const groupsX = Math.min(groups, perDimension);
        const groupsY = Math.ceil(groups / groupsX);
        if (groupsY > perDimension) throw new Error(`GpuSurface: ${slotCount} samples exceed this adapter's dispatch limits`);
        queue.writeBuffer(b.params, ALIGN * k, new Uint32Array([slotCount, groupsX, nu * band.start, 0]));
        const range = (buffer, offset, size) => ({ buffer, offset, size });
        const resources = [
          range(b.params, ALIGN * k, 16),
          range(b.patches, place.patches, band.patches.byteLength),
          range(b.slots, place.slots, band.slots.byteLength),
          range(b.terms, place.terms, band.terms.byteLength),
          { buffer: b.positions }, { buffer: b.normals }, { buffer: b.lines },
        ];
        const bindGroup = device.createBindGroup({
          layout: this.#layout,
          entries: resources.map((resource, binding) => ({ binding, resource })),
        });
        const pass = encoder.beginComputePass();
        pass.setPipeline(this.#pipelines[band.kind]);
        pass.setBindGroup(0, bindGroup);
        pass.dispatchWorkgroups(groupsX, groupsY);
        pass.end();
      });
      this.#last = last;
      if (!keep) {
        this.#fit("readback", normalsAt + vertexBytes, GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST);
        encoder.copyBufferToBuffer(b.positions, 0, b.readback, 0, vertexBytes);
        encoder.copyBufferToBuffer(b.normals, 0, b.readback, normalsAt, vertexBytes);
      }
      queue.submit([encoder.finish()]);
    } catch (error) {
      await scopes();
      throw error;
    }
    const pairs = this.#last.pairsGpu + this.#last.pairsCpu;
    const indices = this.#gridIndices(nu, nv);
    const b = this.#buffers;
    const failed = (await scopes()).find((e) => e !== null);
    if (failed) throw new CpuInstead(`the GPU refused this grid's work: ${failed.message}`);
    if (keep) {
      await device.queue.onSubmittedWorkDone();
      this.#check("evaluateGridBuffers");
      return { positions: b.positions, normals: b.normals, indices, nu, nv, pairs };
    }
    await b.readback.mapAsync(GPUMapMode.READ, 0, normalsAt + vertexBytes);
    this.#check("evaluateGrid");
    const length = vertexBytes / 4;
    const fill = (array, offset) => {
      const from = new Float32Array(b.readback.getMappedRange(offset, vertexBytes));
      const to = array && array.length === length ? array : new Float32Array(length);
      to.set(from);
      return to;
    };
    try {
      const positions = fill(arrays?.positions, 0);
      const normals = fill(arrays?.normals, normalsAt);
      return { positions, normals, indices, nu, nv, pairs };
    } finally {
      b.readback.unmap();
    }
  }

  #gridIndices(nu, nv) {
    const cached = this.#indices;
    if (cached && cached.nu === nu && cached.nv === nv && cached.indices.length > 0) return cached.indices;
    const indices = gridIndices(nu, nv, this.#surface.topology);
    this.#indices = { nu, nv, indices };
    return indices;
  }

  /** Makes buffer `name` hold at least `bytes` (a multiple of 4), with `usage`. */
  #fit(name, bytes, usage) {
    const have = this.#buffers[name];
    if (have && have.size >= bytes) return;
    const size = Math.max(GRAIN, Math.ceil(Math.max(bytes, (have?.size ?? 0) * 1.5) / GRAIN) * GRAIN);
    const limit = name === "readback" ? this.#device.limits.maxBufferSize
      : Math.min(this.#device.limits.maxStorageBufferBindingSize, this.#device.limits.maxBufferSize);
    have?.destroy();
    // Growth stops at the limit, never below what is asked (past the limit, the error scope
    // of the grid catches it).
    this.#buffers[name] = this.#device.createBuffer({ size: Math.max(bytes, Math.min(size, limit)), usage });
  }

  /** Releases the GPU buffers, the wasm Surface and (if it made it) the device. Idempotent. */
  free() {
    if (this.#freed) return;
    this.#freed = true;
    for (const buffer of Object.values(this.#buffers)) buffer.destroy();
    this.#buffers = {};
    this.#surface?.free();
    if (this.#ownsDevice) this.#device?.destroy();
    if (this.#ownsPool) this.#pool?.terminate();
  }

  /** The number of GPU buffers this object holds (0 after free()). */
  get bufferCount() {
    return this.#freed ? 0 : Object.keys(this.#buffers).length;
  }
}
