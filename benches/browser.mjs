// The benchmark scenarios in headless Chromium, the package's real target: each build
// (relaxed SIMD, the one init() picks here; SIMD; baseline; and the exact global sum) on
// one thread, and the 1,000-line case on 1 and 2 workers. Reads target/bench/scenarios.json
// (written by the native bench), writes target/bench/browser.json. Run by `make bench`;
// timings are measured, never asserted.
import { readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { launchChromium, top } from "../tests/js/helpers.mjs";
import { serve } from "../www/serve.mjs";

const RUNS = 10;
// Untimed runs first, for this long (at least one run): V8 compiles wasm with its baseline
// tier first and optimizes hot functions in the background, so the first grids of a fresh
// page measure the compiler, not the code (Table 1 measured 20 ms cold, under 4 warm). Half
// a second was not always enough: Table 1, the first scenario of each page, measured 3.1 to
// 5.5 ms after 0.5 s and 2.3 to 2.6 ms after 2 s (BENCH_WARMUP_MS sets it).
const WARMUP_MS = Number(process.env.BENCH_WARMUP_MS ?? 2000);
// Above this many pairs the exact sum is timed on a coarser grid (as natively) and reported
// per pair.
const EXACT_PAIRS_LIMIT = 3e8;

// BENCH_ONLY=name runs only the scenarios whose name contains it (for quick comparisons).
const only = process.env.BENCH_ONLY ?? "";
const scenarios = JSON.parse(readFileSync(join(top, "target", "bench", "scenarios.json"), "utf8")).filter((s) => s.name.includes(only));
const { server, url } = await serve({ "/pkg/": join(top, "pkg"), "/": join(top, "benches", "page") });
const browser = await launchChromium();
const results = [];

async function page(wasm) {
  const p = await browser.newPage();
  await p.goto(url);
  await p.evaluate(async (wasm) => {
    const raglines = await import("/pkg/raglines.js");
    await raglines.default({ module_or_path: `/pkg/${wasm}` });
    window.raglines = raglines;
  }, wasm);
  return p;
}

// Each run of a grid faster than this is a batch of grids lasting about this long, timed
// together: a page's performance.now() counts in steps of 0.1 ms (it is coarsened where a
// page is not cross-origin isolated), which is 3% of Table 1.
const BATCH_MS = 20;

// One scenario on one build: median of RUNS runs (each the mean of its batch). Each grid is
// evaluated into the last one's arrays, as a page following a slider does, unless `fresh`:
// then into new arrays every time.
async function time(p, s, tolerance, fresh = false) {
  let [nu, nv] = s.grid;
  if (tolerance === 0) while (nu * nv * s.n > EXACT_PAIRS_LIMIT) [nu, nv] = [nu / 2, nv / 2];
  return p.evaluate(async ({ s, nu, nv, tolerance, fresh, runs, warmup, batchMs }) => {
    const { Surface } = window.raglines;
    const surface = new Surface({ p0: s.p0, p1: s.p1, uv0: s.uv0, uv1: s.uv1 }, { topology: s.topology, sigma: s.sigma, tolerance });
    const first = surface.evaluateGrid(nu, nv);
    let mesh = first;
    const grid = () => (mesh = surface.evaluateGrid(nu, nv, fresh ? undefined : mesh));
    const warm = performance.now();
    let warmRuns = 0;
    for (; performance.now() - warm < warmup; warmRuns++) grid();
    const batch = Math.max(1, Math.ceil((batchMs * warmRuns) / (performance.now() - warm)));
    const times = [];
    for (let k = 0; k < runs; k++) {
      const t0 = performance.now();
      for (let b = 0; b < batch; b++) grid();
      times.push((performance.now() - t0) / batch);
    }
    surface.free();
    times.sort((a, b) => a - b);
    return { ms: times[Math.floor(runs / 2)], batch, pairs: first.pairs, grid: [nu, nv], simd: window.raglines.simd, relaxed: window.raglines.relaxedSimd };
  }, { s, nu, nv, tolerance, fresh, runs: RUNS, warmup: WARMUP_MS, batchMs: BATCH_MS });
}

// One row of the table, and a line of progress.
function record(s, build, r) {
  results.push({ scenario: s.name, n: s.n, sigma: s.sigma, build, threads: 1, ...r });
  console.error(`${build} ${s.name} sigma=${s.sigma.toPrecision(3)}: ${r.ms.toFixed(2)} ms (${r.grid.join("x")}, batches of ${r.batch}, simd=${r.simd}, relaxed=${r.relaxed})`);
}

const RELAXED = "raglines_relaxed_bg.wasm";
const builds = [["relaxed", RELAXED, 1e-9], ["simd", "raglines_simd_bg.wasm", 1e-9], ["baseline", "raglines_bg.wasm", 1e-9], ["exact", RELAXED, 0]];
// BENCH_BUILDS=relaxed,exact runs only those builds.
const wanted = (process.env.BENCH_BUILDS ?? "relaxed,simd,baseline,exact").split(",");
for (const [build, wasm, tolerance] of builds.filter(([b]) => wanted.includes(b))) {
  const p = await page(wasm);
  for (const s of scenarios) {
    record(s, build, await time(p, s, tolerance));
  }
  await p.close();
}

// The fastest grids on the relaxed build once more, in a page of their own: again (how much
// one page differs from another: V8 optimizes each page's code anew, and these machines are
// shared), and into new output arrays every time (what they cost, where it shows).
const small = scenarios.filter((s) => s.name === "table1" || (s.name === "random-1000" && s.sigma === 0.005));
if (small.length > 0 && wanted.includes("relaxed")) {
  const p = await page(RELAXED);
  for (const s of small) {
    for (const [build, fresh] of [["relaxed, page 2", false], ["relaxed, new arrays", true]]) {
      record(s, build, await time(p, s, 1e-9, fresh));
    }
  }
  await p.close();
}

// Workers: the 1,000-line case, dense (sigma 0.1), on 1 and 2 workers of the relaxed build.
const dense = scenarios.find((s) => s.name === "random-1000" && s.sigma === 0.1);
for (const workers of dense ? [1, 2] : []) {
  const p = await page(RELAXED);
  const r = await p.evaluate(async ({ s, workers, runs, warmup, wasm }) => {
    const { SurfaceWorkers } = await import("/pkg/workers.js");
    const pool = await SurfaceWorkers.create({ workers, wasm: `/pkg/${wasm}` });
    await pool.setSurface({ p0: s.p0, p1: s.p1, uv0: s.uv0, uv1: s.uv1 }, { topology: s.topology, sigma: s.sigma });
    const first = await pool.evaluateGrid(...s.grid);
    const warm = performance.now();
    while (performance.now() - warm < warmup) await pool.evaluateGrid(...s.grid);
    const times = [];
    for (let k = 0; k < runs; k++) {
      const t0 = performance.now();
      await pool.evaluateGrid(...s.grid);
      times.push(performance.now() - t0);
    }
    pool.terminate();
    times.sort((a, b) => a - b);
    return { ms: times[Math.floor(runs / 2)], pairs: first.pairs, grid: s.grid, simd: pool.simd, relaxed: pool.relaxedSimd };
  }, { s: dense, workers, runs: RUNS, warmup: WARMUP_MS, wasm: RELAXED });
  results.push({ scenario: dense.name, n: dense.n, sigma: dense.sigma, build: "relaxed", threads: workers, workers: true, ...r });
  console.error(`relaxed ${workers} worker(s): ${r.ms.toFixed(2)} ms`);
  await p.close();
}

const version = browser.version();
await browser.close();
server.close();
writeFileSync(join(top, "target", "bench", "browser.json"), JSON.stringify({ browser: version, warmupMs: WARMUP_MS, results }, null, 1));
