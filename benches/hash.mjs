// A fingerprint of every scenario's grid in each wasm build (positions and normals, bit for
// bit), to show that a change leaves the outputs as they were: `node benches/hash.mjs`, after
// `make pkg` and `cargo bench -p raglines-benches --bench profile -- json`. `cargo bench -p raglines-benches --bench profile -- hash`
// prints the same for the native build.
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { initSync, Surface } from "../pkg/raglines_glue.js";

const top = join(fileURLToPath(import.meta.url), "..", "..");
const build = process.argv[2] ?? "simd";
const wasm = { simd: "raglines_simd_bg.wasm", relaxed: "raglines_relaxed_bg.wasm" }[build] ?? "raglines_bg.wasm";
initSync({ module: readFileSync(join(top, "pkg", wasm)) });
const scenarios = JSON.parse(readFileSync(join(top, "target", "bench", "scenarios.json"), "utf8"));

/** FNV-1a over the 32-bit patterns of the floats, as the native hash. */
function fnv(arrays) {
  let h = 0xcbf29ce484222325n;
  const mask = (1n << 64n) - 1n;
  for (const a of arrays) {
    const bits = new Uint32Array(a.buffer, a.byteOffset, a.length);
    for (const b of bits) h = ((h ^ BigInt(b)) * 0x100000001b3n) & mask;
  }
  return h.toString(16).padStart(16, "0");
}

for (const s of scenarios) {
  const surface = new Surface({ p0: s.p0, p1: s.p1, uv0: s.uv0, uv1: s.uv1 }, { topology: s.topology, sigma: s.sigma });
  const mesh = surface.evaluateGrid(...s.grid);
  surface.free();
  console.log(`${build} ${s.name} sigma=${s.sigma} ${fnv([mesh.positions, mesh.normals])}`);
}
