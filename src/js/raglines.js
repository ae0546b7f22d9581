// The package's entry point: everything of the wasm-bindgen glue, plus an init() that picks
// the fastest of the three builds the engine runs: relaxed SIMD (wasm simd128 with fused
// multiply-adds), SIMD, or the baseline.
import initGlue, { initSync as initSyncGlue, relaxedSimdBuild, simdBuild } from "./raglines_glue.js";

export * from "./raglines_glue.js";

// The smallest modules that use a v128 instruction (i8x16.popcnt), or a relaxed-SIMD one
// (f32x4.relaxed_madd): each validates only where the engine runs it.
const probe = (body) =>
  new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0,
    10, body.length + 4, 1, body.length + 2, 0, ...body, 11]);
const SPLAT = [65, 0, 253, 15];

/** Whether this engine runs wasm SIMD, so that init() loads a SIMD build. */
export const simdSupported = WebAssembly.validate(probe([...SPLAT, 253, 98]));

/** Whether this engine also runs wasm relaxed SIMD, so that init() loads the relaxed build. */
export const relaxedSimdSupported = simdSupported &&
  WebAssembly.validate(probe([...SPLAT, ...SPLAT, ...SPLAT, 253, 133, 2]));

/**
 * The build init() loads by default: raglines_relaxed_bg.wasm, raglines_simd_bg.wasm or
 * raglines_bg.wasm.
 */
export const wasmUrl = new URL(
  relaxedSimdSupported ? "./raglines_relaxed_bg.wasm"
    : simdSupported ? "./raglines_simd_bg.wasm" : "./raglines_bg.wasm",
  import.meta.url,
);

/** Whether the running module is a SIMD build (relaxed or not); set by init() and initSync(). */
export let simd = false;

/** Whether the running module is the relaxed-SIMD build; set by init() and initSync(). */
export let relaxedSimd = false;

function loaded(exports) {
  simd = simdBuild();
  relaxedSimd = relaxedSimdBuild();
  return exports;
}

/**
 * Loads the wasm module. Without arguments it fetches `wasmUrl`; like wasm-bindgen's init it
 * also takes `{ module_or_path }` (a URL, a Response, bytes or a compiled WebAssembly.Module).
 */
export default async function init(options) {
  return loaded(await initGlue(options ?? { module_or_path: wasmUrl }));
}

/** Loads the wasm module synchronously from `{ module }` (bytes or a WebAssembly.Module). */
export function initSync(options) {
  return loaded(initSyncGlue(options));
}

/**
 * The triangles of a grid's `indices` whose three vertices `coverage` marks (as
 * `InputMesh.coverage` gives it): the part of the surface with data under it.
 */
export function coveredTriangles(indices, coverage) {
  const kept = new Uint32Array(indices.length);
  let n = 0;
  for (let t = 0; t < indices.length; t += 3) {
    const a = indices[t], b = indices[t + 1], c = indices[t + 2];
    if (coverage[a] && coverage[b] && coverage[c]) {
      kept[n++] = a;
      kept[n++] = b;
      kept[n++] = c;
    }
  }
  return kept.slice(0, n);
}
