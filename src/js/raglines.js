// The package's entry point: everything of the wasm-bindgen glue, plus an init() that picks
// the SIMD build where the engine supports wasm SIMD and the baseline build elsewhere.
import initGlue, { initSync as initSyncGlue, simdBuild } from "./raglines_glue.js";

export * from "./raglines_glue.js";

// The smallest module that uses a v128 instruction: it validates only where wasm SIMD works.
const SIMD_PROBE = new Uint8Array([
  0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11,
]);

/** Whether this engine runs wasm SIMD, so that init() loads the SIMD build. */
export const simdSupported = WebAssembly.validate(SIMD_PROBE);

/** The build init() loads by default: raglines_simd_bg.wasm or raglines_bg.wasm. */
export const wasmUrl = new URL(simdSupported ? "./raglines_simd_bg.wasm" : "./raglines_bg.wasm", import.meta.url);

/** Whether the running module is the SIMD build; set by init() and initSync(). */
export let simd = false;

/**
 * Loads the wasm module. Without arguments it fetches `wasmUrl`; like wasm-bindgen's init it
 * also takes `{ module_or_path }` (a URL, a Response, bytes or a compiled WebAssembly.Module).
 */
export default async function init(options) {
  const exports = await initGlue(options ?? { module_or_path: wasmUrl });
  simd = simdBuild();
  return exports;
}

/** Loads the wasm module synchronously from `{ module }` (bytes or a WebAssembly.Module). */
export function initSync(options) {
  const exports = initSyncGlue(options);
  simd = simdBuild();
  return exports;
}
