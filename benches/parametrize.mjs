// The parametrizations computed from the mesh, timed in wasm (Node, one thread): reads the
// OBJ files `cargo bench -p raglines-benches --bench profile -- parametrize` writes to target/bench/ and times
// `mesh.lines()` on each. `node benches/parametrize.mjs [relaxed|simd|baseline] [mesh]`: with a
// mesh's name, that one alone (the resident memory is then that mesh's).
// Node 20 runs the relaxed build with `--experimental-wasm-relaxed-simd`.
import { readdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { initSync, InputMesh } from "../pkg/raglines_glue.js";

const top = join(fileURLToPath(import.meta.url), "..", "..");
const build = process.argv[2] ?? "simd";
const wasm = { simd: "raglines_simd_bg.wasm", relaxed: "raglines_relaxed_bg.wasm" }[build] ?? "raglines_bg.wasm";
initSync({ module: readFileSync(join(top, "pkg", wasm)) });
const written = join(top, "target", "bench");
const only = process.argv[3];
const names = readdirSync(written).filter((f) => f.endsWith(".obj")).map((f) => f.slice(0, -4)).sort();
for (const name of names.filter((n) => only === undefined || n === only)) {
  const mesh = InputMesh.read(readFileSync(join(written, `${name}.obj`)), `${name}.obj`);
  const start = performance.now();
  try {
    const lines = mesh.lines();
    const seconds = (performance.now() - start) / 1000;
    const q = lines.quality;
    const memory = (process.memoryUsage().rss / 2 ** 20).toFixed(0);
    console.log(`${name}: ${mesh.vertexCount} vertices, ${lines.parametrization} in ${seconds.toFixed(2)} s (${build}); ${q.foldedFaces} folded, area ratio ${q.areaRatio[0].toFixed(2)}-${q.areaRatio[1].toFixed(2)}; rss ${memory} MB`);
  } catch (error) {
    console.log(`${name}: ${error.message}`);
  }
  mesh.free();
}
