// GpuSurface in headless Chromium on WebGPU (SwiftShader, a CPU emulation of a GPU): its
// grids hold SPEC.md's contract against the float64 evaluation over the sigma sweep on every
// topology, random and paper data, with the tiles the float32 guard refuses computed in wasm;
// they equal Surface.evaluateGrid within it; bad input and a destroyed device give Errors and
// the CPU; free() leaves no buffer.
import assert from "node:assert/strict";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { serve } from "../../www/serve.mjs";
import { fixture, launchChromium, top } from "./helpers.mjs";

let browser, server, page;

before(async () => {
  let url;
  ({ server, url } = await serve({ "/pkg/": join(top, "pkg"), "/": join(top, "tests", "js", "apps") }));
  browser = await launchChromium({ webgpu: true });
  page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(new URL("gpu.html", url).href);
  await page.waitForFunction(() => window.ready === true || undefined, null, { timeout: 60000 }).catch((error) => {
    throw new Error(`the page did not load: ${errors.join("; ") || error.message}`);
  });
});

after(async () => {
  await browser?.close();
  server?.close();
});

/** Asserts SPEC.md's contract on each row `compareGrids` gave. */
function assertContract(label, rows) {
  for (const row of rows) {
    const at = `${label} sigma=${row.sigma}`;
    assert.equal(row.backend, "gpu", at);
    assert.ok(row.finite, `${at}: a NaN or infinite value`);
    assert.ok(row.indices, `${at}: the indices differ from Surface.evaluateGrid's`);
    assert.ok(row.position <= 1e-5, `${at}: position off by ${row.position} of the diagonal`);
    assert.ok(row.normal <= 0.1, `${at}: normal off by ${row.normal} degrees`);
    // The same float32 terms as the CPU kernel: only the order of the sums differs.
    assert.ok(row.positionCpu <= 2e-6, `${at}: ${row.positionCpu} of the diagonal from Surface.evaluateGrid`);
    assert.ok(row.normalCpu <= 0.1, `${at}: normal ${row.normalCpu} degrees from Surface.evaluateGrid`);
  }
  // Normals are left out where they are ill-conditioned (at small sigma the surface is ruled
  // between the lines), but most are checked.
  const checked = rows.reduce((a, r) => a + r.vertices - r.undefinedNormals, 0);
  const all = rows.reduce((a, r) => a + r.vertices, 0);
  assert.ok(checked >= 0.3 * all, `${label}: only ${checked} of ${all} normals well-conditioned`);
}

const SWEEP = [1e-4, 1e-3, 1e-2, 0.03, 0.1, 1];

for (const topology of ["plane", "cylinder", "torus", "sphere"]) {
  test(`${topology}: GPU grids hold the contract over the sigma sweep`, async () => {
    const sigmas = topology === "plane" ? [...SWEEP, 10] : SWEEP;
    const rows = await page.evaluate(
      ({ topology, sigmas }) => compareGrids(randomLines(7, 80, topology), topology, sigmas, 37, 29),
      { topology, sigmas },
    );
    assertContract(topology, rows);
    // The GPU sums most sigmas' tiles; at small sigma the guard hands some back to wasm.
    assert.ok(rows.filter((r) => r.tilesGpu > 0).length >= sigmas.length - 1, JSON.stringify(rows));
    assert.ok(rows.some((r) => r.tilesFloat64 > 0 && r.tilesGpu > 0), `no sigma mixed GPU and float64 tiles: ${JSON.stringify(rows)}`);
    assert.ok(rows.every((r) => r.tilesCpuFloat32 === 0), "tiles left to wasm's float32 kernel with buffers to spare");
  });
}

test("the paper's Table 1 lines on the GPU hold the contract", async () => {
  const t = fixture("table1");
  const p0 = t.lines.flatMap((l) => l.p0), p1 = t.lines.flatMap((l) => l.p1);
  const uv = (p) => p.flatMap((x, i) => (i % 3 === 2 ? [] : [(x + 50) / 100]));
  const lines = { p0, p1, uv0: uv(p0), uv1: uv(p1) };
  const rows = await page.evaluate((lines) => compareGrids(lines, "plane", [0.005, 0.02, 0.1], 64, 64), lines);
  assertContract("table 1", rows);
});

test("with workers doing the wasm part by bands, the grids are those of one thread, bit for bit", async () => {
  const result = await page.evaluate(async () => {
    const out = [];
    for (const topology of ["torus", "sphere"]) {
      const lines = randomLines(11, 120, topology);
      const one = await GpuSurface.create(lines, { topology, sigma: 0.02 });
      const pooled = await GpuSurface.create(lines, { topology, sigma: 0.02 }, { workers: 2 });
      for (const change of [{}, { sigma: 0.005 }, { stretch: 0.3 }, { tolerance: 1e-6 }]) {
        if (change.tolerance) one.tolerance = pooled.tolerance = change.tolerance;
        else {
          one.setSmoothness(change);
          await pooled.setSmoothness(change);
        }
        const a = await one.evaluateGrid(45, 43), b = await pooled.evaluateGrid(45, 43);
        const same = a.positions.every((x, k) => Object.is(x, b.positions[k])) && a.normals.every((x, k) => Object.is(x, b.normals[k]));
        out.push({ topology, change: JSON.stringify(change), same, gpu: pooled.lastEvaluation.tilesGpu, workers: pooled.workers?.size });
      }
      one.free();
      pooled.free();
    }
    return out;
  });
  for (const r of result) {
    assert.ok(r.same, `${r.topology} after ${r.change}: the bands differ from one thread`);
    assert.equal(r.workers, 2);
    assert.ok(r.gpu > 0, `${r.topology} after ${r.change}: no tile on the GPU`);
  }
});

test("bad input gives Errors naming the argument, and the object keeps working", async () => {
  const result = await page.evaluate(async () => {
    const messages = [];
    const lines = randomLines(3, 20, "plane");
    const fails = async (f) => {
      try {
        await f();
        messages.push("no error");
      } catch (error) {
        messages.push(`${error instanceof Error}: ${error.message}`);
      }
    };
    await fails(() => GpuSurface.create({ p0: [0, 0, 0], p1: [1, 1] }, { sigma: 0.1 }));
    await fails(() => GpuSurface.create(lines, { sigma: -1 }));
    await fails(() => GpuSurface.create(lines, { sigma: 0.1 }, { device: {} }));
    const gpu = await GpuSurface.create(lines, { sigma: 0.05 });
    await fails(() => gpu.evaluateGrid("64", 64));
    await fails(() => gpu.evaluateGrid(1, 64));
    await fails(() => gpu.evaluateGrid(64, 5000));
    await fails(() => gpu.evaluateGrid(16, 16, { positions: [], normals: [] }));
    await fails(() => { gpu.sigma = Number.NaN; });
    const mesh = await gpu.evaluateGrid(16, 16);
    const cpu = new Surface(lines, { sigma: 0.05 }).evaluateGrid(16, 16);
    const close = mesh.positions.every((x, k) => Math.abs(x - cpu.positions[k]) < 1e-5);
    gpu.free();
    return { messages, close, backend: gpu.backend };
  });
  const m = result.messages;
  assert.match(m[0], /^true: .*p1/);
  assert.match(m[1], /^true: .*sigma/);
  assert.match(m[2], /^true: .*device: expected a GPUDevice/);
  assert.match(m[3], /^true: nu: .*expected a number/);
  assert.match(m[4], /^true: nu/);
  assert.match(m[5], /^true: nv/);
  assert.match(m[6], /^true: reuse\.positions/);
  assert.match(m[7], /^true: .*sigma/);
  assert.ok(result.close, "the grid after the errors differs from Surface.evaluateGrid");
});

test("a destroyed device turns the surface to the CPU, with the same grid", async () => {
  const result = await page.evaluate(async () => {
    const adapter = await navigator.gpu.requestAdapter();
    const device = await adapter.requestDevice();
    const lines = randomLines(5, 50, "torus");
    const gpu = await GpuSurface.create(lines, { topology: "torus", sigma: 0.04 }, { device });
    const before = await gpu.evaluateGrid(24, 24);
    const backendBefore = gpu.lastEvaluation.backend;
    device.destroy();
    const afterDestroy = await gpu.evaluateGrid(24, 24);
    const cpu = new Surface(lines, { topology: "torus", sigma: 0.04 }).evaluateGrid(24, 24);
    let buffersError = "";
    try {
      await gpu.evaluateGridBuffers(24, 24);
    } catch (error) {
      buffersError = error.message;
    }
    const same = afterDestroy.positions.every((x, k) => x === cpu.positions[k]);
    const closeBefore = before.positions.every((x, k) => Math.abs(x - cpu.positions[k]) < 1e-5);
    const result = { backendBefore, backend: gpu.backend, reason: gpu.fallbackReason, last: gpu.lastEvaluation.backend, same, closeBefore, buffersError };
    gpu.free();
    return result;
  });
  assert.equal(result.backendBefore, "gpu");
  assert.equal(result.backend, "cpu");
  assert.equal(result.last, "cpu");
  assert.match(result.reason, /lost|destroyed|stopped/);
  assert.ok(result.closeBefore && result.same);
  assert.match(result.buffersError, /^GpuSurface\.evaluateGridBuffers: /);
});

test("evaluateGridBuffers leaves the grid on the GPU, and free() releases every buffer", async () => {
  const result = await page.evaluate(async () => {
    const adapter = await navigator.gpu.requestAdapter();
    const device = await adapter.requestDevice();
    const lines = randomLines(9, 40, "sphere");
    const gpu = await GpuSurface.create(lines, { topology: "sphere", sigma: 0.05 }, { device });
    const mesh = await gpu.evaluateGrid(20, 12);
    const onGpu = await gpu.evaluateGridBuffers(20, 12);
    // Read the buffers back by hand: they hold the mesh evaluateGrid gave.
    const bytes = 4 * mesh.positions.length;
    const read = device.createBuffer({ size: bytes, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
    const encoder = device.createCommandEncoder();
    encoder.copyBufferToBuffer(onGpu.positions, 0, read, 0, bytes);
    device.queue.submit([encoder.finish()]);
    await read.mapAsync(GPUMapMode.READ);
    const back = new Float32Array(read.getMappedRange().slice(0));
    read.unmap();
    read.destroy();
    const same = back.every((x, k) => x === mesh.positions[k]);
    const held = gpu.bufferCount;
    gpu.free();
    gpu.free();
    // A destroyed buffer refuses a write: a validation error.
    device.pushErrorScope("validation");
    device.queue.writeBuffer(onGpu.positions, 0, new Float32Array(4));
    const error = await device.popErrorScope();
    let afterFree = "";
    try {
      await gpu.evaluateGrid(20, 12);
    } catch (e) {
      afterFree = e.message;
    }
    device.destroy();
    return { same, held, count: gpu.bufferCount, destroyed: error !== null, afterFree, nu: onGpu.nu, indices: onGpu.indices.length };
  });
  assert.ok(result.same, "the GPU buffers differ from the mesh read back");
  assert.ok(result.held >= 6, `${result.held} buffers`);
  assert.equal(result.count, 0);
  assert.ok(result.destroyed, "a buffer outlived free()");
  assert.match(result.afterFree, /GpuSurface: used after free\(\)/);
  assert.equal(result.nu, 20);
  assert.equal(result.indices, 20 * 11 * 6);
});

test("the viewer sums its parametric grids on the GPU and says so", async () => {
  const { demoMounts } = await import("../../www/serve.mjs");
  const { server: viewerServer, url: viewerUrl } = await serve(demoMounts);
  const viewerPage = await browser.newPage({ viewport: { width: 900, height: 600 } });
  const errors = [];
  viewerPage.on("pageerror", (e) => errors.push(String(e)));
  viewerPage.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  try {
    // SwiftShader is a software adapter, which the viewer uses only when asked.
    await viewerPage.goto(`${viewerUrl}?gpu=software`);
    await viewerPage.waitForFunction(() => document.body.dataset.ready, null, { timeout: 60000 });
    await viewerPage.evaluate(() => window.raglinesViewer.idle());
    const device = await viewerPage.textContent("#r-device");
    assert.match(device, /^GPU · /);
    // A height field goes to the workers, and says why.
    await viewerPage.check('input[name="mode"][value="height"]');
    await viewerPage.evaluate(() => window.raglinesViewer.idle());
    assert.match(await viewerPage.textContent("#r-device"), /^CPU workers · height field/);
    await viewerPage.check('input[name="mode"][value="parametric"]');
    await viewerPage.evaluate(() => window.raglinesViewer.idle());
    assert.match(await viewerPage.textContent("#r-device"), /^GPU · /);
    // Without ?gpu=software, the workers.
    await viewerPage.goto(viewerUrl);
    await viewerPage.waitForFunction(() => document.body.dataset.ready, null, { timeout: 60000 });
    await viewerPage.evaluate(() => window.raglinesViewer.idle());
    assert.equal(await viewerPage.textContent("#r-device"), "CPU workers · the WebGPU adapter is a software one");
    assert.deepEqual(errors, []);
  } finally {
    await viewerPage.close();
    viewerServer.close();
  }
});
