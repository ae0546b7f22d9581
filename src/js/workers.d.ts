import type { LineArrays, SurfaceOptions, HeightFieldOptions, Mesh, DistanceReport, Coordinates, WasmModule, WebUrl } from "./raglines.js";

/** A band of rows of a grid as GpuSurface's kernels take it (records of 32-bit words). */
export interface TileBand {
  readonly start: number;
  readonly end: number;
  readonly kind: "flat" | "sphere";
  /** The band's vertices; those of exported tiles are to be written by the GPU. */
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly patches: Uint32Array;
  readonly slots: Uint32Array;
  readonly terms: Uint32Array;
  readonly tilesExported: number;
  readonly tilesF32: number;
  readonly tilesF64: number;
  readonly pairs: number;
  readonly pairsExported: number;
}

/** Evaluates raglines grids across Web Workers, split by rows. */
export class SurfaceWorkers {
  /** Starts `workers` module workers (default: one per core, at most 8) and loads the wasm in
   * each; `wasm` is the wasm file's URL or a compiled module (default: the module init()
   * compiled, loaded now if it was not). */
  static create(options?: { workers?: number; wasm?: WebUrl | string | WasmModule }): Promise<SurfaceWorkers>;
  /** Number of workers. */
  readonly size: number;
  /** Whether the workers run a SIMD build (relaxed or not). */
  readonly simd: boolean;
  /** Whether the workers run the relaxed-SIMD build. */
  readonly relaxedSimd: boolean;
  /** Sends a parametric surface's lines to every worker; resolves to the line count. */
  setSurface(lines: LineArrays, options: SurfaceOptions): Promise<number>;
  /** Sends a height field's lines to every worker; resolves to the line count. */
  setHeightField(lines: { p0: LineArrays["p0"]; p1: LineArrays["p1"] }, options: HeightFieldOptions): Promise<number>;
  /** Changes sigma and/or stretch everywhere; the lines are not sent again. */
  setSmoothness(smoothness: { sigma?: number; stretch?: number }): Promise<void>;
  /**
   * The surface's grid, equal to Surface.evaluateGrid(nu, nv); into `reuse`'s arrays (an
   * earlier mesh) where their lengths fit, once every worker's rows are in.
   */
  evaluateGrid(nu: number, nv: number, reuse?: Pick<Mesh, "positions" | "normals"> | null): Promise<Mesh>;
  /** The height field's mesh, equal to HeightField.evaluateMesh(...); `reuse` as above. */
  evaluateMesh(xmin: number, xmax: number, ymin: number, ymax: number, nx: number, ny: number, reuse?: Pick<Mesh, "positions" | "normals"> | null): Promise<Mesh>;
  /**
   * For GpuSurface: each worker's band of rows of the surface's nu x nv grid, with its
   * float32 tiles as records for the GPU kernels (within `limitBytes` an array; layouts in
   * gpu_kernels.js) and its other tiles evaluated.
   */
  exportGridTiles(nu: number, nv: number, limitBytes: number): Promise<TileBand[]>;
  /** Surface.distanceToPoints(positions, uv) on the workers' surface (one worker computes it). */
  distanceToPoints(positions: Coordinates, uv: Coordinates): Promise<DistanceReport>;
  /** Stops the workers; pending promises reject. */
  terminate(): void;
}
