export * from "./raglines_glue.js";
import type { InitInput, InitOutput, SyncInitInput } from "./raglines_glue.js";

/** Whether this engine runs wasm SIMD, so that init() loads a SIMD build. */
export const simdSupported: boolean;
/** Whether this engine also runs wasm relaxed SIMD, so that init() loads the relaxed build. */
export const relaxedSimdSupported: boolean;
/**
 * The build init() loads by default: raglines_relaxed_bg.wasm, raglines_simd_bg.wasm or
 * raglines_bg.wasm.
 */
export const wasmUrl: URL;
/** Whether the running module is a SIMD build (relaxed or not); set by init() and initSync(). */
export let simd: boolean;
/** Whether the running module is the relaxed-SIMD build; set by init() and initSync(). */
export let relaxedSimd: boolean;

/** Loads the wasm module: without arguments `wasmUrl`, else `{ module_or_path }`. */
export default function init(
  options?: { module_or_path: InitInput | Promise<InitInput> },
): Promise<InitOutput>;
/** Loads the wasm module synchronously from `{ module }`. */
export function initSync(options: { module: SyncInitInput }): InitOutput;
/**
 * The triangles of a grid's `indices` whose three vertices `coverage` marks (as
 * `InputMesh.coverage` gives it): the part of the surface with data under it.
 */
export function coveredTriangles(indices: Uint32Array, coverage: Uint8Array): Uint32Array;
/**
 * Replaces the wasm instance with a fresh one, with its initial memory (wasm memory never
 * shrinks). Every Surface, HeightField and InputMesh made before is released and refuses
 * further calls.
 */
export function restartModule(): void;
/**
 * The health of the wasm instance: how many times it was replaced (after an internal error
 * stopped it, or by restartModule) and why the last time.
 */
export function moduleStatus(): { restarts: number; lastRestart: string | null };
