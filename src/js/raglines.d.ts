// The package's types. The classes and the argument types come from the bindings (their doc
// comments are the Rust side's); the loader is declared here. Nothing needs the DOM library:
// where a type is the environment's (URL, Response, WebAssembly.Module), it is taken from
// the libraries the project has, and is a structural stand-in where they have none.
export {
  Surface,
  HeightField,
  InputMesh,
  depthLines,
  gridIndices,
  gridTileRows,
  readDepthImage,
  simdBuild,
  relaxedSimdBuild,
} from "./raglines_glue.js";
export type {
  Coordinates,
  LineArrays,
  SurfaceOptions,
  HeightFieldOptions,
  Mesh,
  GridRows,
  MeshLineOptions,
  MeshLines,
  MeshTopologyReport,
  HeightGridOptions,
  DepthLineOptions,
  DepthLines,
  DistanceReport,
} from "./raglines_glue.js";

/** The instances of a global class where the project's libraries declare it, else `Else`. */
type Instance<Name extends string, Else> =
  typeof globalThis extends Record<Name, { prototype: infer T }> ? T : Else;

/** A URL (the global `URL` where declared: DOM, WebWorker or @types/node). */
export type WebUrl = Instance<"URL", { readonly href: string }>;
/** A compiled wasm module (`WebAssembly.Module` where declared). */
export type WasmModule = typeof globalThis extends { WebAssembly: { Module: { prototype: infer M } } } ? M : object;
/** What init() loads from: a URL or a string resolved against the page, a Response, the
 * file's bytes or a compiled module. */
export type ModuleSource =
  | string
  | WebUrl
  | Instance<"Request", never>
  | Instance<"Response", never>
  | ArrayBuffer
  | ArrayBufferView
  | WasmModule;
/** The running instance's exports that are of use outside: its memory. */
export interface InstanceExports {
  readonly memory: typeof globalThis extends { WebAssembly: { Memory: { prototype: infer M } } }
    ? M
    : { readonly buffer: ArrayBuffer };
}

/** Whether this engine runs wasm SIMD, so that init() loads a SIMD build. */
export const simdSupported: boolean;
/** Whether this engine also runs wasm relaxed SIMD, so that init() loads the relaxed build. */
export const relaxedSimdSupported: boolean;
/**
 * The build init() loads by default, beside raglines.js: raglines_relaxed_bg.wasm,
 * raglines_simd_bg.wasm or raglines_bg.wasm.
 */
export function wasmUrl(): WebUrl;
/** The compiled module of the running instance (null before init()), for your own workers. */
export function wasmModule(): WasmModule | null;
/** Whether the running module is a SIMD build (relaxed or not); set by init() and initSync(). */
export let simd: boolean;
/** Whether the running module is the relaxed-SIMD build; set by init() and initSync(). */
export let relaxedSimd: boolean;

/**
 * Loads the wasm module: without arguments `wasmUrl()` (in Node, from the file), else
 * `{ module_or_path }`. Errors name the URL and what came back.
 */
export default function init(
  options?: { module_or_path: ModuleSource | Promise<ModuleSource> },
): Promise<InstanceExports>;
/** Loads the wasm module synchronously from `{ module }`: the file's bytes or a compiled module. */
export function initSync(options: { module: ArrayBuffer | ArrayBufferView | WasmModule }): InstanceExports;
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
