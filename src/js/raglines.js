// The package's entry point: the wasm-bindgen glue behind the checks of guard.js, plus an
// init() that picks the fastest of the three builds the engine runs: relaxed SIMD (wasm
// simd128 with fused multiply-adds), SIMD, or the baseline.
import initGlue, * as glue from "./raglines_glue.js";
import { boundary } from "./guard.js";

let initialized = false;
/** Where the shadow stack stands between calls in a working instance (see `stackMark`). */
let stackMark;
const guard = boundary({
  ready: () => initialized,
  restart: () => glue.__wbg_reset_state(),
  alive: () => {
    try {
      return glue.stackMark() === stackMark;
    } catch {
      return false;
    }
  },
});

export const Surface = guard.guardClass(glue.Surface);
export const HeightField = guard.guardClass(glue.HeightField);
export const InputMesh = guard.guardClass(glue.InputMesh);
export const depthLines = guard.guardFunction(glue.depthLines, "depthLines");
export const gridIndices = guard.guardFunction(glue.gridIndices, "gridIndices");
export const readDepthImage = guard.guardFunction(glue.readDepthImage, "readDepthImage");
export const gridTileRows = guard.guardFunction(glue.gridTileRows, "gridTileRows");
export const simdBuild = guard.guardFunction(glue.simdBuild, "simdBuild");
export const relaxedSimdBuild = guard.guardFunction(glue.relaxedSimdBuild, "relaxedSimdBuild");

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
  initialized = true;
  stackMark = glue.stackMark();
  simd = glue.simdBuild();
  relaxedSimd = glue.relaxedSimdBuild();
  return exports;
}

/**
 * Loads the wasm module. Without arguments it fetches `wasmUrl`; like wasm-bindgen's init it
 * also takes `{ module_or_path }` (a URL, a Response, bytes or a compiled WebAssembly.Module).
 * Once loaded, a second call loads nothing; if the instance had stopped, it starts a fresh one.
 */
export default async function init(options) {
  if (initialized) return healthy();
  return loaded(await initGlue(options ?? { module_or_path: wasmUrl }));
}

/** Loads the wasm module synchronously from `{ module }` (bytes or a WebAssembly.Module). */
export function initSync(options) {
  if (initialized) return healthy();
  return loaded(glue.initSync(options));
}

function healthy() {
  if (!guard.alive()) guard.replace("init: the instance had stopped");
  return glue.initSync(); // the running instance's exports; nothing is loaded again
}

/**
 * Replaces the wasm instance with a fresh one, with its initial memory: wasm memory never
 * shrinks, so this is how the memory of a large grid is given back. Every Surface,
 * HeightField and InputMesh made before is released and refuses further calls.
 */
export function restartModule() {
  if (!initialized) throw new Error("restartModule: call init() first");
  guard.replace("restartModule()");
}

/**
 * The health of the wasm instance: how many times it was replaced (after an internal error
 * stopped it, or by restartModule) and why the last time.
 */
export function moduleStatus() {
  return { restarts: guard.state.restarts, lastRestart: guard.state.lastFailure };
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
