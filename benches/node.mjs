// The browser bench's scenarios in Node (the same V8 as Chromium, without a browser): a quick
// check between changes. `node benches/node.mjs [name filter] [relaxed|simd|baseline] [runs]`
// (Node 20 runs the relaxed build with --experimental-wasm-relaxed-simd); reads
// target/bench/scenarios.json and the package in pkg/ (`make pkg`).
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { initSync, Surface, simdBuild } from "../pkg/raglines_glue.js";

const top = join(fileURLToPath(import.meta.url), "..", "..");
const [only = "", build = "simd", runs = "10"] = process.argv.slice(2);
const wasm = { simd: "raglines_simd_bg.wasm", relaxed: "raglines_relaxed_bg.wasm" }[build] ?? "raglines_bg.wasm";
initSync({ module: readFileSync(join(top, "pkg", wasm)) });
const scenarios = JSON.parse(readFileSync(join(top, "target", "bench", "scenarios.json"), "utf8"));
for (const s of scenarios.filter((s) => `${s.name}/${s.sigma}`.includes(only))) {
  const surface = new Surface({ p0: s.p0, p1: s.p1, uv0: s.uv0, uv1: s.uv1 }, { topology: s.topology, sigma: s.sigma });
  const first = surface.evaluateGrid(...s.grid);
  let mesh = first; // each grid into the last one's arrays, as in the browser bench
  // Untimed runs first, as in the browser bench: V8 tiers wasm up to optimized code meanwhile.
  for (const start = performance.now(); performance.now() - start < 500; ) mesh = surface.evaluateGrid(...s.grid, mesh);
  const times = [];
  for (let k = 0; k < Number(runs); k++) {
    const t0 = performance.now();
    mesh = surface.evaluateGrid(...s.grid, mesh);
    times.push(performance.now() - t0);
  }
  surface.free();
  times.sort((a, b) => a - b);
  const ms = times[Math.floor(times.length / 2)];
  console.log(`${s.name} sigma=${s.sigma.toPrecision(3)} simd=${simdBuild()}: median ${ms.toFixed(2)} ms, min ${times[0].toFixed(2)}, pairs ${first.pairs}`);
}
