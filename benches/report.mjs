// Prints one table of the native (criterion) and browser benchmark results, and writes it to
// target/bench/table.md for BENCHMARKS.md. Run by `make bench` after both benches.
import { existsSync, readFileSync, readdirSync, writeFileSync } from "node:fs";
import { cpus } from "node:os";
import { join } from "node:path";
import { top } from "../tests/js/helpers.mjs";

const bench = join(top, "target", "bench");
const rows = [];

// Native: criterion's median per benchmark id, with the pair counts the bench wrote.
const pairs = new Map(
  readFileSync(join(bench, "native-pairs.tsv"), "utf8").trim().split("\n").map((line) => {
    const [id, scenario, n, grid, count] = line.split("\t");
    return [id, { scenario, n: Number(n), grid: grid.split("x").map(Number), pairs: Number(count) }];
  }),
);
const criterion = join(top, "target", "criterion", "grid");
for (const dir of existsSync(criterion) ? readdirSync(criterion) : []) {
  const file = join(criterion, dir, "new", "benchmark.json");
  if (!existsSync(file)) continue;
  const id = JSON.parse(readFileSync(file, "utf8")).function_id;
  const meta = pairs.get(id);
  if (!meta) continue;
  const [, sigma, build] = id.split("/");
  const median = JSON.parse(readFileSync(join(criterion, dir, "new", "estimates.json"), "utf8")).median.point_estimate;
  rows.push({ ...meta, sigma: Number(sigma), build: `native ${build}`, threads: 1, ms: median / 1e6 });
}

// Browser.
const browser = JSON.parse(readFileSync(join(bench, "browser.json"), "utf8"));
for (const r of browser.results) rows.push({ ...r, build: r.workers ? `${r.build}, ${r.threads} worker${r.threads > 1 ? "s" : ""}` : r.build });

// Per scenario: time on the full grid (the exact sum may have run on a coarser one).
const full = (r) => (r.ms * (256 * 256)) / (r.grid[0] * r.grid[1]);
const key = (r) => `${r.scenario}/${r.sigma}`;
const find = (r, build) => rows.find((o) => key(o) === key(r) && o.build === build);
const order = ["relaxed", "relaxed, page 2", "relaxed, new arrays", "simd", "baseline", "exact", "native culled", "native exact"];
rows.sort((a, b) => key(a).localeCompare(key(b)) || order.indexOf(a.build) - order.indexOf(b.build));

const fmt = (x, digits = 1) => (x >= 100 ? x.toFixed(0) : x.toFixed(digits));
const lines = [
  `Machine: ${cpus()[0]?.model ?? "unknown"}, ${cpus().length} cores; ${browser.browser ?? "Chromium"} headless; ${new Date().toISOString().slice(0, 10)}.`,
  `Median of 10 runs per row after ${(browser.warmupMs ?? 500) / 1000} s of untimed runs (in the browser), 256 x 256 grids with analytic normals; one thread unless the build says workers.`,
  "`*`: the exact sum of this case was timed on a coarser grid and scaled to 256 x 256 by the sample count.",
  "",
  "| scenario | N | sigma | build | median ms | pairs | ns/pair | x baseline | x exact |",
  "|---|---:|---:|---|---:|---:|---:|---:|---:|",
];
for (const r of rows) {
  const native = r.build.startsWith("native");
  const baseline = find(r, native ? "native culled" : "baseline");
  const exact = find(r, native ? "native exact" : "exact");
  const scaled = r.grid[0] !== 256 ? "*" : "";
  const ratio = (o) => (o ? fmt(full(o) / full(r), 2) : "");
  lines.push(`| ${r.scenario} | ${r.n} | ${r.sigma.toPrecision(3)} | ${r.build} | ${fmt(full(r))}${scaled} | ${r.pairs.toExponential(2)} | ${fmt((r.ms * 1e6) / r.pairs, 2)} | ${ratio(baseline)} | ${ratio(exact)} |`);
}
const table = lines.join("\n") + "\n";
writeFileSync(join(bench, "table.md"), table);
process.stdout.write(table);
