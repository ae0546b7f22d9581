export * from "./raglines_glue.js";
import type { InitInput, InitOutput, SyncInitInput } from "./raglines_glue.js";

/** Whether this engine runs wasm SIMD, so that init() loads the SIMD build. */
export const simdSupported: boolean;
/** The build init() loads by default: raglines_simd_bg.wasm or raglines_bg.wasm. */
export const wasmUrl: URL;
/** Whether the running module is the SIMD build; set by init() and initSync(). */
export let simd: boolean;

/** Loads the wasm module: without arguments `wasmUrl`, else `{ module_or_path }`. */
export default function init(
  options?: { module_or_path: InitInput | Promise<InitInput> },
): Promise<InitOutput>;
/** Loads the wasm module synchronously from `{ module }`. */
export function initSync(options: { module: SyncInitInput }): InitOutput;
