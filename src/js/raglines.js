// The package's entry point: the wasm-bindgen glue behind the checks of guard.js, plus an
// init() that picks the fastest of the three builds the engine runs: relaxed SIMD (wasm
// simd128 with fused multiply-adds), SIMD, or the baseline.
import initGlue, * as glue from "./raglines_glue.js";
import { boundary } from "./guard.js";
import { compile, compiled } from "./loading.js";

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

export const Surface = guard.guardClass(glue.Surface, "Surface");
export const HeightField = guard.guardClass(glue.HeightField, "HeightField");
export const InputMesh = guard.guardClass(glue.InputMesh, "InputMesh");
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
export const simdSupported = typeof WebAssembly === "object" && WebAssembly.validate(probe([...SPLAT, 253, 98]));

/** Whether this engine also runs wasm relaxed SIMD, so that init() loads the relaxed build. */
export const relaxedSimdSupported = simdSupported &&
  WebAssembly.validate(probe([...SPLAT, ...SPLAT, ...SPLAT, 253, 133, 2]));

/**
 * The build init() loads by default, beside this file: raglines_relaxed_bg.wasm,
 * raglines_simd_bg.wasm or raglines_bg.wasm. Each is a literal `new URL(file,
 * import.meta.url)`, which bundlers (Vite, webpack, Rollup, Parcel) see and copy; it is formed
 * on call, never at import, as a bundler's base URL may not be known yet.
 */
export function wasmUrl() {
  if (relaxedSimdSupported) return new URL("./raglines_relaxed_bg.wasm", import.meta.url);
  if (simdSupported) return new URL("./raglines_simd_bg.wasm", import.meta.url);
  return new URL("./raglines_bg.wasm", import.meta.url);
}

/** Whether the running module is a SIMD build (relaxed or not); set by init() and initSync(). */
export let simd = false;

/** Whether the running module is the relaxed-SIMD build; set by init() and initSync(). */
export let relaxedSimd = false;

function loaded(module, exports) {
  compiled.module = module;
  initialized = true;
  stackMark = glue.stackMark();
  simd = glue.simdBuild();
  relaxedSimd = glue.relaxedSimdBuild();
  return exports;
}

/**
 * The compiled WebAssembly.Module of the running instance (null before init()): what to post
 * to workers of your own, which then call `init({ module_or_path: module })` and fetch nothing.
 */
export function wasmModule() {
  return compiled.module;
}

/** The load under way, so that calls of init() made meanwhile share it. */
let loading = null;

/**
 * Loads the wasm module and resolves to its exports (`memory` is the one to watch). Without
 * arguments it loads `wasmUrl()` (in Node, through the package's "node" entry, from the
 * file); `{ module_or_path }` gives it instead: a URL, a string, a Response, bytes or a
 * compiled WebAssembly.Module. Errors name the URL and what came back. Once loaded, a second
 * call loads nothing; if the instance had stopped, it starts a fresh one.
 */
export default async function init(options) {
  if (initialized) return healthy();
  if (options !== undefined && (options === null || typeof options !== "object" || !("module_or_path" in options))) {
    throw new Error("init: expected no argument or { module_or_path }");
  }
  // An explicit source waits for a default load under way (the element's, say), and loads
  // its own if that one failed.
  if (loading && options !== undefined) {
    await loading.catch(() => {});
    if (initialized) return healthy();
  }
  loading ??= (async () => {
    const module = await compile(options === undefined ? wasmUrl() : options.module_or_path);
    return loaded(module, await initGlue({ module_or_path: module }));
  })();
  try {
    return await loading;
  } finally {
    loading = null;
  }
}

/** Loads the wasm module synchronously from `{ module }` (bytes or a WebAssembly.Module). */
export function initSync(options) {
  if (initialized) return healthy();
  if (loading) throw new Error("initSync: init() is loading the module; await it instead");
  const source = options?.module;
  if (!(source instanceof WebAssembly.Module || source instanceof ArrayBuffer || ArrayBuffer.isView(source))) {
    throw new Error("initSync: expected { module }, the wasm file's bytes or a WebAssembly.Module");
  }
  const module = source instanceof WebAssembly.Module ? source : new WebAssembly.Module(source);
  return loaded(module, glue.initSync({ module }));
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
