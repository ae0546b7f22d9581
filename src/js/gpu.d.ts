import type { LineArrays, SurfaceOptions, Mesh, Surface } from "./raglines.js";
import type { SurfaceWorkers } from "./workers.js";

/** What the last evaluation of a GpuSurface did. */
export interface GpuEvaluation {
  /** Where the grid was summed: "gpu", or "cpu" (the device lost, or this grid past the
   * adapter's limits). */
  readonly backend: "gpu" | "cpu";
  /** On the CPU path, why. */
  readonly reason?: string | null;
  /** Tiles whose samples the GPU summed. */
  readonly tilesGpu: number;
  /** Tiles wasm summed in float32 because the GPU buffers were full (null on the CPU path). */
  readonly tilesCpuFloat32: number | null;
  /** Tiles wasm summed in float64: where the float32 guard refuses them (null on the CPU path). */
  readonly tilesFloat64: number | null;
  /** (sample, line) pairs the GPU summed. */
  readonly pairsGpu: number;
  /** (sample, line) pairs wasm summed. */
  readonly pairsCpu: number;
}

/** A grid left on the GPU: positions and normals as GPU buffers of 3 float32 per vertex. */
export interface GpuMesh {
  /** STORAGE | VERTEX | COPY_SRC; owned by the GpuSurface, valid until its next evaluation. */
  readonly positions: GpuBuffer;
  readonly normals: GpuBuffer;
  readonly indices: Uint32Array;
  readonly nu: number;
  readonly nv: number;
  readonly pairs: number;
}

/** The WebGPU types where the project declares them (@webgpu/types), else stand-ins. */
type Global<Name extends string, Else> =
  typeof globalThis extends Record<Name, { prototype: infer T }> ? T : Else;
export type GpuDevice = Global<"GPUDevice", { readonly queue: object; destroy(): void }>;
export type GpuBuffer = Global<"GPUBuffer", { readonly size: number; destroy(): void }>;
export type GpuAdapterInfo = Global<"GPUAdapterInfo", { readonly vendor: string; readonly architecture: string; readonly device: string; readonly description: string }>;

/**
 * A Surface whose float32 tiles are summed by WebGPU compute kernels; the tiles float32
 * cannot take, in wasm. Grids match Surface.evaluateGrid within SPEC.md's accuracy.
 */
export class GpuSurface {
  /** Whether this environment has WebGPU (an adapter may still be refused). */
  static supported(): boolean;
  /**
   * The surface over `lines`, options as for `new Surface`, on `gpu.device` (default: a
   * device of its own on the default adapter). `gpu.workers`: the wasm part (culling, the
   * terms, the float64 tiles) in that many workers of its own, a band of rows each, or in a
   * SurfaceWorkers given, which it sets to this surface; default: on this thread. Calls
   * init() if needed. Rejects with an Error naming the cause: refused lines or options, no
   * WebGPU, no adapter, no device.
   */
  static create(lines: LineArrays, options?: SurfaceOptions, gpu?: { device?: GpuDevice; workers?: number | SurfaceWorkers }): Promise<GpuSurface>;
  /** "gpu", or "cpu" once the device is lost or destroyed (evaluation then goes on in wasm). */
  readonly backend: "gpu" | "cpu";
  /** Why evaluation went to the CPU; null while the GPU serves. */
  readonly fallbackReason: string | null;
  readonly adapterInfo: GpuAdapterInfo | undefined;
  readonly device: GpuDevice;
  /** The wasm Surface it evaluates with (freed with this object). */
  readonly surface: Surface;
  /** The workers doing the wasm part; null where this thread does it. */
  readonly workers: SurfaceWorkers | null;
  readonly topology: string;
  readonly lineCount: number;
  sigma: number;
  stretch: number;
  tolerance: number;
  /** As Surface.setSmoothness (a refused pair throws); resolves once the workers hold it. */
  setSmoothness(smoothness: { sigma?: number; stretch?: number }): Promise<void>;
  /** What the last evaluation did; null before the first. */
  readonly lastEvaluation: GpuEvaluation | null;
  /** The Mesh of Surface.evaluateGrid(nu, nv); into `reuse`'s arrays where their lengths fit. */
  evaluateGrid(nu: number, nv: number, reuse?: Pick<Mesh, "positions" | "normals"> | null): Promise<Mesh>;
  /** The same grid left in GPU buffers, for a WebGPU renderer (no read-back). */
  evaluateGridBuffers(nu: number, nv: number): Promise<GpuMesh>;
  /** GPU buffers held (0 after free()). */
  readonly bufferCount: number;
  /** Releases the buffers, the wasm Surface and a device it made. Idempotent. */
  free(): void;
}
