// Before/after in one Node process: `node benches/compare.mjs <name filter> <rounds> a.wasm
// b.wasm ...` times the scenarios of target/bench/scenarios.json on each module in turn,
// round after round, and prints each one's median (Node 20 needs
// --experimental-wasm-relaxed-simd for relaxed builds). Alternating in one process is what
// makes a few percent visible on these shared machines. The modules must come from the same
// bindings as pkg/raglines_glue.js (the same exports; `cmp` the glue wasm-bindgen writes).
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { fileURLToPath } from "node:url";

const top = join(fileURLToPath(import.meta.url), "..", "..");
const [only = "", rounds = "5", ...files] = process.argv.slice(2);
const scenarios = JSON.parse(readFileSync(join(top, "target", "bench", "scenarios.json"), "utf8"))
  .filter((s) => `${s.name}/${s.sigma}`.includes(only));
// One instance of the glue per module: its initSync does nothing once it holds a module.
const builds = [];
for (const [k, file] of files.entries()) {
  const glue = await import(`../pkg/raglines_glue.js?build=${k}`);
  glue.initSync({ module: new WebAssembly.Module(readFileSync(file)) });
  builds.push(glue);
}
const times = builds.map(() => scenarios.map(() => []));
for (let round = 0; round < Number(rounds); round++) {
  builds.forEach((glue, b) => {
    scenarios.forEach((s, k) => {
      const surface = new glue.Surface({ p0: s.p0, p1: s.p1, uv0: s.uv0, uv1: s.uv1 }, { topology: s.topology, sigma: s.sigma });
      let mesh; // each grid into the last one's arrays, as in the browser bench
      for (let run = 0; run < 8; run++) {
        const t0 = performance.now();
        mesh = surface.evaluateGrid(...s.grid, mesh);
        // The first runs of a round are untimed: V8 tiers hot functions up meanwhile.
        if (run >= 3) times[b][k].push(performance.now() - t0);
      }
      surface.free();
    });
  });
}
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
scenarios.forEach((s, k) => {
  const cells = files.map((file, b) => `${file.split("/").pop()} ${median(times[b][k]).toFixed(2)} ms`);
  console.log(`${s.name} sigma=${s.sigma.toPrecision(3)}: ${cells.join(", ")}`);
});
