// The hostile-input suite (hostile.mjs) in Node and in headless Chromium, and the worker pool's
// faults: every bad input a clear Error, a thousand times over, and the module still right.
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import { after, before, test } from "node:test";
import { serve } from "../../www/serve.mjs";
import { launchChromium, top } from "./helpers.mjs";
import { LARGE_KINDS, probeGrid, restartCheck, runHostile } from "./hostile.mjs";

const REPEATS = 1000;
let browser, server, url;

before(async () => {
  ({ server, url } = await serve({ "/": join(top, "pkg"), "/tests/": join(top, "tests", "js") }));
  browser = await launchChromium();
});

after(async () => {
  await browser?.close();
  server?.close();
});

/** Asserts that every try of every kind threw the Error it should. */
function assertReport(report, where) {
  for (const { name, tries, expectedErrors, first } of report) {
    assert.equal(expectedErrors, tries, `${where}, ${name}: ${expectedErrors} of ${tries} threw the expected Error; first: ${first}`);
  }
}

test("Node: each hostile input, a thousand times, is a clear Error and the module keeps working", async () => {
  const r = await import(pathToFileURL(join(top, "pkg", "raglines.js")));
  // The baseline build here; Chromium below runs the relaxed one init() picks.
  const exports = r.initSync({ module: readFileSync(join(top, "pkg", "raglines_bg.wasm")) });
  const clean = probeGrid(r);
  const memory = exports.memory.buffer.byteLength;
  const { report, sigmaAfter } = runHostile(r, REPEATS);
  assertReport(report, "Node");
  assertReport(runHostile(r, 2, LARGE_KINDS).report, "Node");
  assert.equal(sigmaAfter, 0.1, "a refused sigma leaves the old one");
  assert.deepEqual(probeGrid(r), clean, "the same grid after the abuse");
  assert.equal(r.moduleStatus().restarts, 0, "no instance had to be replaced");
  const grown = exports.memory.buffer.byteLength - memory;
  assert.ok(grown <= 256 << 20, `wasm memory grew by ${grown} bytes over ${REPEATS} repeats`);
  const restart = restartCheck(r);
  assert.match(restart.refusal, /^Surface: made by a wasm instance that has since been replaced/);
  assert.equal(restart.restarts, 1);
  assert.deepEqual(restart.fresh, clean, "a fresh instance evaluates the same");
});

test("Node: objects left to the garbage collector, across a restart, are freed without a throw", () => {
  // Surfaces of the first instance are left unfreed, the instance is replaced, and the
  // collector runs: their finalizers must skip the new instance, and nothing may throw.
  const script = `import { execFileSync } from "node:child_process";
import { readFileSync } from "node:fs";
const r = await import(${JSON.stringify(String(pathToFileURL(join(top, "pkg", "raglines.js"))))});
const exports = r.initSync({ module: readFileSync(${JSON.stringify(join(top, "pkg", "raglines_bg.wasm"))}) });
const lines = { p0: [0, 0, 0, 1, 0, 1], p1: [1, 1, 0, 0, 1, 1] };
const tick = () => new Promise((done) => setTimeout(done, 20));
let kept = [];
for (let k = 0; k < 2000; k++) kept.push(new r.Surface(lines, { sigma: 0.1 }));
r.restartModule();
kept = null;
for (let k = 0; k < 10; k++) { globalThis.gc(); await tick(); }
for (let k = 0; k < 2000; k++) new r.Surface(lines, { sigma: 0.1 });
for (let k = 0; k < 10; k++) { globalThis.gc(); await tick(); }
const s = new r.Surface(lines, { sigma: 0.1 });
console.log(JSON.stringify({ finite: s.evaluateGrid(8, 8).positions.every(Number.isFinite), restarts: r.moduleStatus().restarts, memory: exports.memory.buffer.byteLength }));`;
  const out = execFileSync("node", ["--expose-gc", "--input-type=module", "-e", script], { encoding: "utf8" });
  const result = JSON.parse(out.trim().split("\n").at(-1));
  assert.deepEqual([result.finite, result.restarts], [true, 1]);
});

test("Chromium: each hostile input, a thousand times, is a clear Error and the module keeps working", async () => {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url + "tests/hostile.test.html");
  const result = await page.evaluate(async (repeats) => {
    const r = await import("/raglines.js");
    const h = await import("/tests/hostile.mjs");
    await r.default();
    const clean = h.probeGrid(r);
    const { report, sigmaAfter } = h.runHostile(r, repeats);
    const after = h.probeGrid(r);
    return { relaxed: r.relaxedSimd, report, sigmaAfter, same: JSON.stringify(after) === JSON.stringify(clean), restarts: r.moduleStatus().restarts };
  }, REPEATS);
  assert.equal(result.relaxed, true);
  assertReport(result.report, "Chromium");
  assert.equal(result.sigmaAfter, 0.1);
  assert.ok(result.same, "the same grid after the abuse");
  assert.equal(result.restarts, 0);
  assert.deepEqual(errors, []);
  await page.close();
});

test("Chromium: the worker pool checks what it is given, reads the lines once, and cleans up", async () => {
  const page = await browser.newPage();
  await page.goto(url + "tests/hostile.test.html");
  const result = await page.evaluate(async () => {
    const r = await import("/raglines.js");
    const { SurfaceWorkers } = await import("/workers.js");
    await r.default();
    const outcome = async (f) => {
      try {
        await f();
        return "resolved";
      } catch (error) {
        return error instanceof Error ? error.message : `not an Error: ${error}`;
      }
    };
    const pool = await SurfaceWorkers.create({ workers: 2 });
    const base = { p0: [0, 0, 0, 1, 0, 0, 0, 1, 1], p1: [1, 0, 0, 1, 1, 0, 1, 1, 1], uv0: [0, 0, 1, 0, 0, 1], uv1: [1, 0, 1, 1, 1, 1] };
    const out = {};
    out.beforeLines = await outcome(() => pool.evaluateGrid(16, 16));
    // A getter that gives other lines on its second read: the pool reads it once.
    let reads = 0;
    const shifty = { ...base, get p0() { reads++; return reads === 1 ? base.p0 : base.p0.map((x) => x + 1); } };
    await pool.setSurface(shifty, { sigma: 0.1 });
    out.reads = reads;
    const one = new r.Surface(base, { sigma: 0.1 });
    const want = Array.from(one.evaluateGrid(64, 64).positions);
    out.sameGrid = JSON.stringify(Array.from((await pool.evaluateGrid(64, 64)).positions)) === JSON.stringify(want);
    out.stringResolution = await outcome(() => pool.evaluateGrid("64", "64"));
    out.nullSmoothness = await outcome(() => pool.setSmoothness(null));
    out.badSigma = await outcome(() => pool.setSmoothness({ sigma: -1 }));
    out.wrongKind = await outcome(() => pool.evaluateMesh(0, 1, 0, 1, 8, 8));
    out.throwingLines = await outcome(() => pool.setSurface({ get p0() { throw new Error("no"); } }, { sigma: 0.1 }));
    out.stillSame = JSON.stringify(Array.from((await pool.evaluateGrid(64, 64)).positions)) === JSON.stringify(want);
    pool.terminate();
    out.afterTerminate = await outcome(() => pool.evaluateGrid(16, 16));
    out.badModule = await outcome(() => SurfaceWorkers.create({ workers: 2, wasm: "/no-such.wasm" }));
    return out;
  });
  assert.match(result.beforeLines, /^evaluateGrid: no lines yet/);
  assert.equal(result.reads, 1, "the lines were read once for every worker");
  assert.ok(result.sameGrid, "the pool's grid is the one-thread grid");
  assert.match(result.stringResolution, /^nu: a string; expected a number/);
  assert.match(result.nullSmoothness, /^smoothness: expected an object/);
  assert.match(result.badSigma, /sigma: must be a finite number > 0, got -1/);
  assert.match(result.wrongKind, /^evaluateMesh: the workers hold a Surface; use evaluateGrid/);
  assert.match(result.throwingLines, /^p0: reading it threw: no/);
  assert.ok(result.stillSame, "refused calls left the pool's surface as it was");
  assert.match(result.afterTerminate, /terminated/);
  assert.match(result.badModule, /^SurfaceWorkers\.create: wasm: fetching http:\/\/.*\/no-such\.wasm gave HTTP 404/);
  await page.close();
});
