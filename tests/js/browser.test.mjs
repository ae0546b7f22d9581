// The installed package in headless Chromium, loaded the way the README says: an import map
// and `await init()`, running the README's browser example as written.
import assert from "node:assert/strict";
import { readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { serve } from "../../www/serve.mjs";
import { fixture, installPackage, launchChromium, readmeBlocks, referencePlane, table1 } from "./helpers.mjs";

let browser, server, url;

before(async () => {
  const { app } = installPackage();
  const example = readmeBlocks("js").find((b) => b.includes("await init()"));
  assert.ok(example, "README has a browser example");
  writeFileSync(
    join(app, "index.html"),
    `<!doctype html><meta charset="utf-8"><title>raglines package test</title><link rel="icon" href="data:,">
<script type="importmap">{ "imports": { "raglines": "./node_modules/raglines/raglines.js", "raglines/": "./node_modules/raglines/" } }</script>
<script type="module">
${example}
window.done = true;
</script>`,
  );
  ({ server, url } = await serve({ "/": app }));
  browser = await launchChromium();
});

after(async () => {
  await browser?.close();
  server?.close();
});

test("the README's browser example runs in Chromium and gives the reference numbers", async () => {
  const page = await browser.newPage();
  const logs = [], errors = [];
  page.on("console", (m) => (m.type() === "error" ? errors : logs).push(m.text()));
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.done === true, null, { timeout: 30000 });
  assert.deepEqual(errors, []);
  assert.equal(logs[0], "4096 vertices, 7938 triangles");
  const centre = JSON.parse(logs[1].replace("centre: ", ""));
  const want = referencePlane(table1(), 0.02, 0.5, 0.5, 0.5);
  const t = table1();
  for (let c = 0; c < 3; c++) assert.ok(Math.abs(centre[c] - want[c]) <= 1e-5 * t.diagonal, `${centre} vs ${want}`);
  // Chromium runs relaxed SIMD, so init() loaded that build.
  const build = await page.evaluate(async () => {
    const r = await import("raglines");
    return { simd: r.simd, relaxed: r.relaxedSimd, supported: r.relaxedSimdSupported, url: String(r.wasmUrl()) };
  });
  assert.deepEqual([build.simd, build.relaxed, build.supported], [true, true, true]);
  assert.match(build.url, /raglines_relaxed_bg\.wasm$/);
  await page.close();
});

test("in the page, errors are Errors and the instance keeps working", async () => {
  const page = await browser.newPage();
  await page.goto(url);
  await page.waitForFunction(() => window.done === true);
  const result = await page.evaluate(async () => {
    const { Surface } = await import("raglines");
    const s = new Surface({ p0: [0, 0, 0], p1: [1, 0, 1] }, { sigma: 0.1, bounds: [0, 1, -1, 1] });
    const first = Array.from(s.evaluateAt([0.25], [0.5]));
    let message = null, isError = false;
    try { s.evaluateAt([0.1, 0.2], [0.3]); } catch (e) { message = e.message; isError = e instanceof Error; }
    const again = Array.from(s.evaluateAt([0.25], [0.5]));
    return { first, again, message, isError };
  });
  assert.equal(result.isError, true);
  assert.match(result.message, /different lengths/);
  assert.deepEqual(result.again, result.first);
  // One line: its linear extension, x = 0.25, z = 0.25.
  assert.ok(Math.abs(result.first[0] - 0.25) < 1e-6 && Math.abs(result.first[2] - 0.25) < 1e-6, String(result.first));
  await page.close();
});

test("SurfaceWorkers split a grid across workers and give the single-threaded mesh", async () => {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.done === true);
  const t4 = fixture("table4");
  const points = t4.points;
  const lines = {
    p0: t4.edges.flatMap(([a]) => points[a - 1].p), p1: t4.edges.flatMap(([, b]) => points[b - 1].p),
    uv0: t4.edges.flatMap(([a]) => points[a - 1].uv), uv1: t4.edges.flatMap(([, b]) => points[b - 1].uv),
  };
  const r = await page.evaluate(async (lines) => {
    const { Surface, HeightField } = await import("raglines");
    const { SurfaceWorkers } = await import("raglines/workers.js");
    const same = (a, b) => a.length === b.length && a.every((x, i) => Object.is(x, b[i]));
    const sameMesh = (a, b) => ["positions", "normals", "indices"].every((k) => same(a[k], b[k])) && a.nu === b.nu && a.nv === b.nv && a.pairs === b.pairs && a.pairs > 0;
    const pool = await SurfaceWorkers.create({ workers: 2 });
    const options = { topology: "torus", sigma: 0.1 };
    const count = await pool.setSurface(lines, options);
    const local = new Surface(lines, options);
    const first = sameMesh(await pool.evaluateGrid(33, 20), local.evaluateGrid(33, 20));
    await pool.setSmoothness({ sigma: 0.04, stretch: 1 });
    local.sigma = 0.04; local.stretch = 1;
    const second = sameMesh(await pool.evaluateGrid(17, 9), local.evaluateGrid(17, 9));
    // Into an earlier mesh, twice (the second time the workers refill their own last rows):
    // the same arrays back, holding the new surface.
    let kept = await pool.evaluateGrid(17, 9);
    const arrays = [kept.positions, kept.normals], before = [...kept.positions];
    const refills = [];
    let moved = false;
    for (const sigma of [0.06, 0.04]) {
      await pool.setSmoothness({ sigma });
      local.sigma = sigma;
      kept = await pool.evaluateGrid(17, 9, kept);
      refills.push(kept.positions === arrays[0] && kept.normals === arrays[1] && sameMesh(kept, local.evaluateGrid(17, 9)));
      moved ||= !same(before, kept.positions);
    }
    const failures = [];
    const notMesh = { positions: [0, 0, 0], normals: new Float32Array(3) };
    for (const attempt of [() => pool.setSmoothness({ sigma: -1 }), () => pool.evaluateGrid(2, 9), () => pool.setSurface({ p0: [1], p1: [] }, { sigma: 1 }), () => pool.evaluateGrid(17, 9, notMesh)]) {
      try { await attempt(); failures.push(null); } catch (e) { failures.push([e instanceof Error, e.message]); }
    }
    // After the errors the pool still holds the last good surface and smoothness.
    const after = sameMesh(await pool.evaluateGrid(17, 9), local.evaluateGrid(17, 9));
    const p0 = [-50, -50, 0, 50, -50, 0, 0, 0, 30], p1 = [50, -50, 0, 50, 50, 0, 10, 10, 30];
    await pool.setHeightField({ p0, p1 }, { sigma: 5 });
    const field = new HeightField({ p0, p1 }, { sigma: 5 });
    const height = sameMesh(await pool.evaluateMesh(-50, 50, -50, 50, 21, 13), field.evaluateMesh(-50, 50, -50, 50, 21, 13));
    pool.terminate();
    return { count, first, second, refills, moved, failures, after, height, size: pool.size, builds: [pool.simd, pool.relaxedSimd] };
  }, lines);
  assert.deepEqual(errors, []);
  assert.equal(r.count, 16);
  assert.deepEqual(r.builds, [true, true], "the workers run the relaxed-SIMD build init() picks");
  assert.ok(r.first && r.second, "pooled grids equal the single-threaded ones");
  assert.ok(r.after, "the pool keeps its last good state after errors");
  assert.deepEqual(r.refills, [true, true], "grids into an earlier mesh refill its arrays with the new surface");
  assert.ok(r.moved, "sigma 0.06 moved the surface");
  assert.ok(r.height, "pooled height-field mesh equals the single-threaded one");
  const words = [["sigma", "-1"], ["nu", "from 3"], ["p0", "multiple of 3"], ["reuse.positions", "Float32Array"]];
  r.failures.forEach((f, k) => {
    assert.ok(f && f[0], `failure ${k} rejects with an Error`);
    for (const w of words[k]) assert.ok(f[1].includes(w), `${f[1]} lacks ${w}`);
  });
  await page.close();
});

test("A mesh file through InputMesh and the workers: sphere grids and distances equal one thread's", async () => {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.done === true);
  const stl = [...readFileSync(new URL("../fixtures/meshes/cube_binary.stl", import.meta.url))];
  const r = await page.evaluate(async (bytes) => {
    const { InputMesh, Surface } = await import("raglines");
    const { SurfaceWorkers } = await import("raglines/workers.js");
    const same = (a, b) => a.length === b.length && a.every((x, i) => Object.is(x, b[i]));
    const mesh = InputMesh.read(new Uint8Array(bytes), "cube.stl");
    const lines = mesh.lines();
    const options = { topology: lines.topology, sigma: 0.03 };
    const pool = await SurfaceWorkers.create({ workers: 2 });
    await pool.setSurface(lines, options);
    const local = new Surface(lines, options);
    const pooled = await pool.evaluateGrid(40, 21), single = local.evaluateGrid(40, 21);
    const grid = ["positions", "normals", "indices"].every((k) => same(pooled[k], single[k]));
    const far = await pool.distanceToPoints(lines.vertexPositions, lines.vertexUv);
    const near = local.distanceToPoints(lines.vertexPositions, lines.vertexUv);
    let rejected = null;
    try { await pool.distanceToPoints([0, 0], [0, 0]); } catch (e) { rejected = e.message; }
    const summary = { format: mesh.format, edges: mesh.edgeCount, lineCount: lines.lineCount, topology: lines.topology, grid, far, near, rejected };
    pool.terminate(); local.free(); mesh.free();
    return summary;
  }, stl);
  assert.deepEqual(errors, []);
  assert.equal(r.format, "STL");
  assert.equal(r.edges, 18);
  assert.equal(r.lineCount, 18);
  assert.equal(r.topology, "sphere");
  assert.ok(r.grid, "pooled sphere grid equals the single-threaded one");
  assert.deepEqual(r.far, r.near);
  assert.ok(r.near.rms > 0 && r.near.rms < r.near.diagonal, JSON.stringify(r.near));
  assert.match(r.rejected, /positions.*multiple of 3/);
  await page.close();
});
