// <raglines-surface> in headless Chromium with WebGL2 (SwiftShader): it draws, attribute
// changes evaluate again, a bad src fires `error` and keeps the surface, two elements share
// one pool, and removal releases the renderer and, with the last element, the pool.
import assert from "node:assert/strict";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { serve } from "../../www/serve.mjs";
import { launchChromium, top } from "./helpers.mjs";

let browser, server, url;

before(async () => {
  ({ server, url } = await serve({ "/pkg/": join(top, "pkg"), "/fixtures/": join(top, "tests", "fixtures"), "/": join(top, "tests", "js", "apps") }));
  browser = await launchChromium({ webgl: true });
});

after(async () => {
  await browser?.close();
  server?.close();
});

// In the page: the elements, an event log, and helpers that read pixels and wait for events.
const PAGE = `<!doctype html><meta charset="utf-8"><link rel="icon" href="data:,">
<raglines-surface id="a" src="/fixtures/table1.json" sigma="0.05" resolution="32" style="width: 200px; height: 150px"></raglines-surface>
<raglines-surface id="b" src="/fixtures/table2.json" sigma="0.1" resolution="24" colour="#6699cc" style="width: 200px; height: 150px"></raglines-surface>
<script type="module">
import { RaglinesSurface } from "/pkg/element.js";
import init, { Surface } from "/pkg/raglines.js";
window.log = [];
for (const element of document.querySelectorAll("raglines-surface")) {
  for (const type of ["evaluated", "error"]) element.addEventListener(type, (e) => log.push({ id: element.id, type, sigma: e.detail.sigma, message: e.detail.error?.message }));
}
window.count = (id, type) => log.filter((e) => e.id === id && e.type === type).length;
// Pixels brighter than the background (whose brightest channel is below 90).
window.drawn = (id) => {
  const canvas = document.getElementById(id).shadowRoot.querySelector("canvas");
  const copy = document.createElement("canvas");
  [copy.width, copy.height] = [canvas.width, canvas.height];
  const context = copy.getContext("2d");
  context.drawImage(canvas, 0, 0);
  const { data } = context.getImageData(0, 0, copy.width, copy.height);
  let n = 0;
  for (let k = 0; k < data.length; k += 4) if (Math.max(data[k], data[k + 1], data[k + 2]) > 110) n++;
  return n;
};
// The one-thread grid of the same lines, to compare the element's with.
window.oneThread = async (id, sigma, n) => {
  await init();
  const s = new Surface(document.getElementById(id).lines, { sigma });
  const mesh = s.evaluateGrid(n, n);
  s.free();
  return Array.from(mesh.positions);
};
window.RaglinesSurface = RaglinesSurface;
window.ready = true;
</script>`;

test("<raglines-surface>: draws, re-evaluates, keeps its surface on a bad src, shares and frees the pool", async () => {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.route(`${url}element.html`, (route) => route.fulfill({ contentType: "text/html", body: PAGE }));
  await page.goto(`${url}element.html`);
  await page.waitForFunction(() => window.ready && count("a", "evaluated") >= 1 && count("b", "evaluated") >= 1, null, { timeout: 60000 });

  // Both drew a surface over their lines, sized by CSS.
  const first = await page.evaluate(() => ({ a: drawn("a"), b: drawn("b"), size: [document.getElementById("a").shadowRoot.querySelector("canvas").width] }));
  assert.ok(first.a > 1500 && first.b > 1500, `pixels drawn: ${JSON.stringify(first)}`);
  assert.equal(first.size[0], 200);
  // The element's grid is the one-thread grid (the pool evaluates what Surface does).
  const same = await page.evaluate(async () => {
    const grid = Array.from(document.getElementById("a").surface.positions);
    const want = await oneThread("a", 0.05, 32);
    return grid.length === want.length && grid.every((x, k) => x === want[k]);
  });
  assert.equal(same, true, "element a's grid equals Surface.evaluateGrid's");

  // An attribute change evaluates again, with the new sigma; b's lines were in the pool last,
  // so a's are sent again: the pool serves both.
  await page.evaluate(() => document.getElementById("a").setAttribute("sigma", "0.02"));
  await page.waitForFunction(() => log.some((e) => e.id === "a" && e.type === "evaluated" && e.sigma === 0.02));
  const sharper = await page.evaluate(async () => {
    const grid = Array.from(document.getElementById("a").surface.positions);
    const want = await oneThread("a", 0.02, 32);
    return grid.every((x, k) => x === want[k]);
  });
  assert.equal(sharper, true, "after sigma = 0.02, the grid of sigma 0.02");

  // A bad src: an error event and a message; the surface and the picture stay.
  const kept = await page.evaluate(async () => {
    const a = document.getElementById("a");
    const before = a.surface;
    const failed = new Promise((done) => a.addEventListener("error", done, { once: true }));
    a.setAttribute("src", "/fixtures/missing.json");
    await failed;
    return { same: a.surface === before, message: a.shadowRoot.querySelector("[part=message]").textContent, pixels: drawn("a") };
  });
  assert.equal(kept.same, true);
  assert.match(kept.message, /missing\.json.*404/);
  assert.ok(kept.pixels > 1500, `${kept.pixels} pixels after the bad src`);
  const badSigma = await page.evaluate(async () => {
    const b = document.getElementById("b");
    const before = b.surface;
    const failed = new Promise((done) => b.addEventListener("error", done, { once: true }));
    b.setAttribute("sigma", "-1");
    await failed;
    return { same: b.surface === before, message: log.at(-1).message };
  });
  assert.equal(badSigma.same, true);
  assert.match(badSigma.message, /sigma: expected a number/);

  // Removal: each element's context goes; the pool ends with the last one.
  const removed = await page.evaluate(async () => {
    const a = document.getElementById("a"), b = document.getElementById("b");
    const pool = await RaglinesSurface.pool;
    const contextA = a.shadowRoot.querySelector("canvas").getContext("webgl2");
    a.remove();
    const afterOne = { lost: contextA.isContextLost(), pool: RaglinesSurface.pool !== null };
    b.remove();
    await new Promise((done) => setTimeout(done, 50)); // the pool ends once the task is over
    let terminated = false;
    try { await pool.evaluateGrid(8, 8); } catch (e) { terminated = /terminated/.test(e.message); }
    return { afterOne, pool: RaglinesSurface.pool, terminated, size: pool.size };
  });
  assert.deepEqual(removed.afterOne, { lost: true, pool: true });
  assert.equal(removed.pool, null);
  assert.equal(removed.terminated, true);
  assert.deepEqual(errors, []);
  await page.close();
});

test("<raglines-surface>: a move keeps the pool, a removal mid-evaluation ends it quietly", async () => {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.route(`${url}element.html`, (route) => route.fulfill({ contentType: "text/html", body: PAGE }));
  await page.goto(`${url}element.html`);
  await page.waitForFunction(() => window.ready && count("a", "evaluated") >= 1 && count("b", "evaluated") >= 1, null, { timeout: 60000 });
  const r = await page.evaluate(async () => {
    const tick = (ms = 50) => new Promise((done) => setTimeout(done, ms));
    const a = document.getElementById("a"), b = document.getElementById("b");
    const pool = RaglinesSurface.pool;
    // Moved: out of the page and back in one task.
    document.body.append(a);
    await tick();
    const kept = RaglinesSurface.pool === pool;
    const evaluations = count("a", "evaluated");
    a.setAttribute("sigma", "0.03");
    await new Promise((done) => a.addEventListener("evaluated", done, { once: true }));
    const movedWorks = count("a", "evaluated") === evaluations + 1;
    // Lines set on a new element that leaves at once; then everything leaves mid-evaluation.
    const c = document.createElement("raglines-surface");
    c.lines = { p0: [0, 0, 0, 1, 0, 1], p1: [1, 1, 0, 0, 1, 1] };
    document.body.append(c);
    c.remove();
    const errorsBefore = log.filter((e) => e.type === "error").length;
    a.setAttribute("sigma", "0.04");
    a.remove();
    b.remove();
    await tick(300);
    return { kept, movedWorks, pool: RaglinesSurface.pool, quiet: log.filter((e) => e.type === "error").length === errorsBefore };
  });
  assert.deepEqual(r, { kept: true, movedWorks: true, pool: null, quiet: true });
  assert.deepEqual(errors, []);
  await page.close();
});
