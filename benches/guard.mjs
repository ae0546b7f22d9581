// The cost of guard.js: the same calls through the package's entry (every argument read and
// checked in JavaScript first) and through the bare wasm-bindgen glue, each in a Node process
// of its own (a glue module holds one instance). Medians of many calls, baseline build.
//   node benches/guard.mjs
import { execFileSync } from "node:child_process";
import { fileURLToPath } from "node:url";

const pkg = fileURLToPath(new URL("../pkg/", import.meta.url));

const script = (entry) => `import { readFileSync } from "node:fs";
const r = await import(${JSON.stringify(pkg + entry)});
r.initSync({ module: readFileSync(${JSON.stringify(pkg + "raglines_bg.wasm")}) });
const n = 2000;
const p0 = [], p1 = [], uv0 = [], uv1 = [];
for (let i = 0; i < n; i++) {
  const u = (i % 50) / 50, v = Math.floor(i / 50) / 40;
  p0.push(u, v, Math.sin(7 * u)); p1.push(u + 0.01, v, Math.sin(7 * u + 0.07));
  uv0.push(u, v); uv1.push(u + 0.01, v);
}
const lines = { p0: new Float64Array(p0), p1: new Float64Array(p1), uv0: new Float64Array(uv0), uv1: new Float64Array(uv1) };
const median = (f, k) => { const t = []; for (let i = 0; i < k; i++) { const s = performance.now(); f(); t.push(performance.now() - s); } t.sort((a, b) => a - b); return t[k >> 1]; };
const s = new r.Surface(lines, { sigma: 0.02 });
let small = s.evaluateGrid(8, 8), big = s.evaluateGrid(256, 256);
const out = {
  construct: median(() => new r.Surface(lines, { sigma: 0.02 }).free(), 50),
  grid8: median(() => { small = s.evaluateGrid(8, 8, small); }, 2000),
  grid256: median(() => { big = s.evaluateGrid(256, 256, big); }, 30),
  setSigma: median(() => { s.sigma = 0.02; }, 200),
  lineCount: median(() => s.lineCount, 20000),
};
console.log(JSON.stringify(out));`;

const run = (entry) => JSON.parse(execFileSync("node", ["--input-type=module", "-e", script(entry)], { encoding: "utf8" }));
const bare = run("raglines_glue.js"), guarded = run("raglines.js");
console.log("| call | bare glue (ms) | through guard.js (ms) | ratio |\n|---|---|---|---|");
for (const key of Object.keys(bare)) {
  console.log(`| ${key} | ${bare[key].toPrecision(3)} | ${guarded[key].toPrecision(3)} | ${(guarded[key] / bare[key]).toFixed(2)} |`);
}
