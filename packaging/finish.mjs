// The last step of `make pkg`, run from the repository's top: package.json from pkg.json and
// Cargo.toml's version; the glue without the parts that are not the package's (wasm-bindgen's
// default URL, which names a file the package does not ship and which bundlers would try to
// resolve; the loader's declarations, whose types need the DOM library); and the entry with
// the SIMD build inside, for tools that cannot copy assets.
import { readFileSync, writeFileSync } from "node:fs";

const read = (file) => readFileSync(file, "utf8");

/** `text` with `from` replaced by `to`, failing when wasm-bindgen's output no longer has it. */
function replaced(text, from, to, file) {
  if (!text.includes(from)) throw new Error(`${file}: expected to find ${JSON.stringify(from)}`);
  return text.replace(from, to);
}

const version = /^version = "(.*)"/m.exec(read("Cargo.toml"))[1];
const { name, ...rest } = JSON.parse(read("pkg.json"));
writeFileSync("pkg/package.json", JSON.stringify({ name, version, ...rest }, null, 2) + "\n");

const glue = "pkg/raglines_glue.js";
writeFileSync(glue, replaced(read(glue),
  "module_or_path = new URL('raglines_glue_bg.wasm', import.meta.url);",
  "throw new Error('raglines: init() passes the module');", glue));

// The classes and types stay; `[Symbol.dispose]` needs the ESNext.Disposable library, and
// the loader's declarations (InitInput onwards) the DOM's. raglines.d.ts declares the loader.
const types = "pkg/raglines_glue.d.ts";
let declarations = read(types);
declarations = declarations.replace(/^ *\[Symbol\.dispose\]\(\): void;\n/gm, "");
declarations = replaced(declarations, "export function __wbg_reset_state(): void;\n", "", types);
const loader = declarations.indexOf("export type InitInput");
if (loader < 0) throw new Error(`${types}: expected to find "export type InitInput"`);
declarations = declarations.slice(0, loader).trimEnd() + "\n";
writeFileSync(types, declarations);

const simd = readFileSync("pkg/raglines_simd_bg.wasm").toString("base64");
writeFileSync("pkg/inline.js", `// raglines with the SIMD build inside, as base64: for tools that cannot copy the package's
// .wasm files (esbuild, some test runners). init() with no argument loads it; every engine
// with wasm SIMD runs it (Chrome 91, Firefox 89, Safari 16.4, Node 16.4 and later).
import load, { simdSupported } from "./raglines.js";

export * from "./raglines.js";

const WASM = "${simd}";
let bytes = null;

/** Loads the embedded build (decoded once); with \`{ module_or_path }\`, that instead. Call it
 * before anything that loads the module itself (SurfaceWorkers, <raglines-surface>). */
export default function init(options) {
  if (options !== undefined) return load(options);
  if (!simdSupported) {
    return Promise.reject(new Error("raglines/inline: this engine has no wasm SIMD; import \\"raglines\\" instead, which loads the baseline build"));
  }
  bytes ??= Uint8Array.from(atob(WASM), (c) => c.charCodeAt(0));
  return load({ module_or_path: bytes });
}
`);
