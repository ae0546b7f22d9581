// The viewer in www/, end to end in headless Chromium with WebGL2 on SwiftShader: the page as
// `make demo` serves it, driven with the mouse and file inputs, pixels read back from the canvas.
// The one test that times the page is viewer-timing.test.mjs, which make runs alone.
import assert from "node:assert/strict";
import { mkdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { coveredTriangles, depthLines, initSync as initPackage, InputMesh, readDepthImage, Surface } from "../../pkg/raglines.js";
import { formatNumber, parseLineFile } from "../../src/js/io.js";
import { bumpySphere, edgeKeys, gridEdgeCount, kneeTube, ridgeHeights, samples, toObj, toOff, toPly, toStl } from "../../www/samples/make-samples.mjs";
import { demoMounts, serve } from "../../www/serve.mjs";
import { fixture, launchChromium, top } from "./helpers.mjs";
import { idle, openViewerOn, viewer } from "./viewer-page.mjs";

let browser, server, url;

before(async () => {
  mkdirSync(join(top, "target"), { recursive: true });
  ({ server, url } = await serve(demoMounts));
  browser = await launchChromium({ webgl: true });
});

after(async () => {
  await browser?.close();
  server?.close();
});

/** A fresh page on the viewer at `hash`, ready and idle; collects console errors. */
const openViewer = (hash = "", options = {}) => openViewerOn(browser, url, hash, options);

/**
 * The canvas read back through its WebGL2 context (it keeps its drawing buffer): how many
 * distinct colours, the share of pixels unlike the background, and a 48 x 48 signature of
 * block means to compare frames.
 */
function pixels(page) {
  return page.evaluate(() => {
    const canvas = document.getElementById("view");
    const gl = canvas.getContext("webgl2");
    const w = canvas.width, h = canvas.height, data = new Uint8Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, data);
    const colours = new Set();
    let unlike = 0;
    // the background is a vertical gradient: compare each pixel with the left column's
    for (let y = 0; y < h; y++) {
      const b = 4 * y * w;
      for (let x = 0; x < w; x += 2) {
        const k = 4 * (y * w + x);
        colours.add((data[k] >> 3) << 10 | (data[k + 1] >> 3) << 5 | (data[k + 2] >> 3));
        if (Math.abs(data[k] - data[b]) + Math.abs(data[k + 1] - data[b + 1]) + Math.abs(data[k + 2] - data[b + 2]) > 24) unlike++;
      }
    }
    // block means, so thin lines count too
    const signature = new Array(48 * 48 * 3).fill(0), counts = new Array(48 * 48).fill(0);
    for (let y = 0; y < h; y++) {
      const j = Math.floor((y * 48) / h);
      for (let x = 0; x < w; x++) {
        const b = j * 48 + Math.floor((x * 48) / w), k = 4 * (y * w + x);
        signature[3 * b] += data[k]; signature[3 * b + 1] += data[k + 1]; signature[3 * b + 2] += data[k + 2];
        counts[b]++;
      }
    }
    for (let b = 0; b < counts.length; b++) for (let c = 0; c < 3; c++) signature[3 * b + c] /= counts[b] || 1;
    return { width: w, height: h, colours: colours.size, covered: unlike / (w * h / 2), signature };
  });
}

function difference(a, b) {
  let d = 0;
  for (let k = 0; k < a.signature.length; k++) d += Math.abs(a.signature[k] - b.signature[k]);
  return d / a.signature.length;
}

function assertSurface(p, what) {
  assert.ok(p.colours > 200, `${what}: only ${p.colours} colours`);
  assert.ok(p.covered > 0.08 && p.covered < 0.95, `${what}: the surface covers ${(100 * p.covered).toFixed(1)}% of the canvas`);
}

test("the viewer opens on Table 1 with no console error and draws the surface and its lines", async () => {
  const { page, errors } = await openViewer();
  try {
    const v = await viewer(page);
    assert.deepEqual(errors, []);
    assert.equal(v.state.preset, "table1");
    assert.equal(v.state.mode, "parametric");
    assert.equal(v.state.sigma, fixture("table1").sigmas.parametric[0]);
    assert.equal(v.lineCount, 7);
    assert.equal(v.vertexCount, v.state.resolution ** 2);
    assert.ok(v.evaluations >= 1 && v.frames >= 1);
    assert.equal(await page.textContent("#r-lines"), "7");
    assert.equal(await page.textContent("#r-grid"), `${v.state.resolution} × ${v.state.resolution}`);
    assert.match(await page.textContent("#r-ms"), /^\d+(\.\d)? ms$/);
    // Chromium runs relaxed SIMD: the workers load that build.
    assert.deepEqual([v.simd, v.relaxedSimd], [true, true]);
    assert.equal(await page.textContent("#r-simd"), "relaxed");
    assert.equal(await page.locator("#message").isHidden(), true);
    assert.match(new URL(page.url()).hash, /preset=table1&.*sigma=0\.05/);
    const p = await pixels(page);
    const dpr = await page.evaluate(() => devicePixelRatio);
    const box = await page.locator("#view").boundingBox();
    assert.equal(p.width, Math.round(box.width * dpr), "the canvas has the element's size in device pixels");
    assert.equal(p.height, Math.round(box.height * dpr));
    assertSurface(p, "table1");
    // the lines are drawn: hiding them changes the picture
    await page.locator("#lines").uncheck();
    await page.evaluate(() => new Promise(requestAnimationFrame));
    assert.ok(difference(p, await pixels(page)) > 0.05, "the lines show");
    await page.locator("#lines").check();
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("every preset of the paper's figures loads with its lines, topology and sigma", async () => {
  const { page, errors } = await openViewer("preset=table1&res=96");
  const expected = {
    "table1-height": { lines: 7, mode: "height", topology: "plane", sigma: fixture("table1").sigmas.height_field[0] },
    table1: { lines: 7, mode: "parametric", topology: "plane", sigma: fixture("table1").sigmas.parametric[0] },
    table2: { lines: 12, mode: "parametric", topology: "cylinder", sigma: fixture("table2").sigmas.parametric[0] },
    table3: { lines: 20, mode: "parametric", topology: "cylinder", sigma: fixture("table3").sigmas.parametric[0] },
    table4: { lines: 16, mode: "parametric", topology: "torus", sigma: fixture("table4").sigmas.parametric[0] },
  };
  try {
    const options = await page.locator("#preset optgroup:first-of-type option").evaluateAll((o) => o.map((x) => x.value));
    assert.deepEqual(options.sort(), Object.keys(expected).sort());
    const samples = await page.locator("#preset optgroup[label=Samples] option").evaluateAll((o) => o.map((x) => x.value));
    assert.deepEqual(samples, ["sample-knee", "sample-ridge", "sample-sphere", "sample-boxes"]);
    let previous = null;
    for (const [id, want] of Object.entries(expected)) {
      await page.selectOption("#preset", id);
      await page.waitForFunction((id) => window.raglinesViewer.state.preset === id, id);
      await idle(page);
      const v = await viewer(page);
      assert.equal(v.lineCount, want.lines, id);
      assert.equal(await page.textContent("#r-lines"), String(want.lines), id);
      assert.equal(v.state.mode, want.mode, id);
      assert.equal(v.state.topology, want.topology, id);
      assert.equal(v.state.sigma, want.sigma, id);
      assert.equal(Number(await page.inputValue("#sigma-value")), want.sigma, id);
      assert.equal(v.vertexCount, 96 * 96, id);
      assert.match(new URL(page.url()).hash, new RegExp(`preset=${id}&`));
      const p = await pixels(page);
      assertSurface(p, id);
      if (previous) assert.ok(difference(previous, p) > 2, `${id} looks different from the preset before`);
      previous = p;
      await page.screenshot({ path: join(top, "target", `viewer-${id}.png`) });
    }
    // the figure buttons: Fig. 6c is the smaller sigma
    await page.getByRole("button", { name: /Fig\. 6c/ }).click();
    await idle(page);
    assert.equal((await viewer(page)).state.sigma, fixture("table4").sigmas.parametric[1]);
    // the back view shows the other side
    const front = await pixels(page);
    await page.click("#view-back");
    await idle(page);
    assert.ok(difference(front, await pixels(page)) > 2, "the back view differs");
    await page.click("#view-reset");
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("dragging the sigma slider re-evaluates and redraws while the button is still held", async () => {
  const { page, errors } = await openViewer("preset=table1&res=64");
  try {
    await page.evaluate(() => {
      window.sigmaChanges = 0;
      document.getElementById("sigma").addEventListener("change", () => window.sigmaChanges++);
    });
    const slider = page.locator("#sigma");
    const box = await slider.boundingBox();
    const { min, max, value } = await slider.evaluate((s) => ({ min: Number(s.min), max: Number(s.max), value: Number(s.value) }));
    const thumb = 8; // half the thumb's width: where the track's ends are
    let x = box.x + thumb + ((value - min) / (max - min)) * (box.width - 2 * thumb);
    const y = box.y + box.height / 2;
    await page.mouse.move(x, y);
    await page.mouse.down();
    let before = await viewer(page), image = await pixels(page);
    const sigmas = [before.state.sigma];
    for (let step = 0; step < 3; step++) {
      x += 28;
      await page.mouse.move(x, y, { steps: 2 });
      // a new evaluation, drawn, with the button still down
      await page.waitForFunction((n) => {
        const v = window.raglinesViewer;
        return v.evaluations > n && v.drawnEvaluations === v.evaluations;
      }, before.evaluations, { timeout: 20000 });
      const now = await viewer(page), next = await pixels(page);
      assert.equal(await page.evaluate(() => window.sigmaChanges), 0, "the button is still down: no change event yet");
      assert.ok(now.state.sigma > sigmas.at(-1), `sigma grows while dragging right: ${sigmas} then ${now.state.sigma}`);
      assert.ok(now.evaluations > before.evaluations, "a new evaluation while dragging");
      assert.ok(difference(image, next) > 0.3, `the picture changes while dragging (step ${step})`);
      assert.equal(await page.inputValue("#sigma-value"), String(Number(now.state.sigma.toPrecision(3))));
      sigmas.push(now.state.sigma);
      before = now;
      image = next;
    }
    await page.mouse.up();
    await idle(page);
    const done = await viewer(page);
    assert.equal(await page.evaluate(() => window.sigmaChanges), 1);
    assert.equal(done.vertexCount, 64 * 64, "refined to the full grid when the hand stops");
    assert.equal(done.coarse, false);
    assert.match(new URL(page.url()).hash, new RegExp(`sigma=${String(Number(done.state.sigma.toPrecision(4))).replace(".", "\\.")}`));
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("the resolution slider and its box change the grid's vertex count", async () => {
  const { page, errors } = await openViewer("preset=table2&res=32");
  try {
    assert.equal((await viewer(page)).vertexCount, 32 * 32);
    const box = await page.locator("#resolution").boundingBox();
    await page.mouse.click(box.x + box.width * 0.3, box.y + box.height / 2);
    await page.waitForFunction(() => window.raglinesViewer.state.resolution !== 32);
    await idle(page);
    const v = await viewer(page);
    assert.ok(v.state.resolution > 100 && v.state.resolution < 250, `resolution ${v.state.resolution}`);
    assert.equal(v.vertexCount, v.state.resolution ** 2);
    assert.deepEqual(v.grid, [v.state.resolution, v.state.resolution]);
    assert.equal(await page.textContent("#r-grid"), `${v.state.resolution} × ${v.state.resolution}`);
    await page.fill("#resolution-value", "40");
    await page.press("#resolution-value", "Enter");
    await page.waitForFunction(() => window.raglinesViewer.vertexCount === 1600);
    // out of range: a message, and the grid stays
    await page.fill("#resolution-value", "5000");
    await page.press("#resolution-value", "Enter");
    await page.waitForFunction(() => window.raglinesViewer.error !== null);
    assert.match(await page.textContent("#message"), /resolution.*16 to 512/);
    assert.equal(await page.inputValue("#resolution-value"), "40");
    await idle(page);
    assert.equal((await viewer(page)).vertexCount, 1600);
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("importing a CSV shows its lines; a malformed file shows a message and keeps the surface", async () => {
  const { page, errors } = await openViewer("preset=table1&res=48");
  try {
    // a saddle-like set: two low edges, two high edges, a diagonal; no uv, so u, v come from x, y
    const csv = "x1,y1,z1,x2,y2,z2\n0,0,0,10,0,5\n10,0,5,10,10,0\n10,10,0,0,10,5\n0,10,5,0,0,0\n2,2,1,8,8,1\n";
    await page.setInputFiles("#file", { name: "saddle.csv", mimeType: "text/csv", buffer: Buffer.from(csv) });
    await page.waitForFunction(() => window.raglinesViewer.state.preset === "import" && window.raglinesViewer.lineCount === 5);
    await idle(page);
    let v = await viewer(page);
    assert.equal(v.error, null);
    assert.equal(v.state.topology, "plane");
    assert.equal(v.vertexCount, 48 * 48);
    assert.equal(await page.textContent("#r-lines"), "5");
    const good = await pixels(page);
    assertSurface(good, "saddle.csv");

    // malformed: a word where a number goes
    await page.setInputFiles("#file", { name: "broken.csv", mimeType: "text/csv", buffer: Buffer.from("0,0,0,1,1,1\n0,0,zero,1,1,1\n") });
    await page.waitForFunction(() => window.raglinesViewer.error !== null);
    assert.equal(await page.locator("#message").isVisible(), true);
    const message = await page.textContent("#message-text");
    assert.match(message, /broken\.csv: row 2: "zero" is not a number/);
    assert.match(message, /not changed/);
    await idle(page);
    v = await viewer(page);
    assert.equal(v.lineCount, 5, "the previous lines stay");
    assert.equal(v.vertexCount, 48 * 48);
    assert.ok(difference(good, await pixels(page)) < 0.5, "the previous surface stays on screen");

    // malformed JSON, with the same outcome
    await page.click("#message-close");
    await page.setInputFiles("#file", { name: "bad.json", mimeType: "application/json", buffer: Buffer.from('{"lines": [{"p0": [0, 0], "p1": [1, 1, 1]}]}') });
    await page.waitForFunction(() => window.raglinesViewer.error !== null);
    assert.match(await page.textContent("#message-text"), /bad\.json: lines\[0\]\.p0: expected 3 numbers/);
    assert.equal((await viewer(page)).lineCount, 5);

    // a CSV with u, v on a cylinder's worth of data, dropped on the view
    const ring = [];
    for (let k = 0; k < 8; k++) {
      const a = (2 * Math.PI * k) / 8;
      ring.push([Math.cos(a), Math.sin(a), 0, Math.cos(a), Math.sin(a), 1, k / 8, 0, k / 8, 1].join(","));
    }
    const dataTransfer = await page.evaluateHandle((text) => {
      const dt = new DataTransfer();
      dt.items.add(new File([text], "ring.csv", { type: "text/csv" }));
      return dt;
    }, ring.join("\n"));
    await page.dispatchEvent("#stage", "drop", { dataTransfer });
    await page.waitForFunction(() => window.raglinesViewer.lineCount === 8);
    await page.selectOption("#topology", "cylinder");
    await idle(page);
    v = await viewer(page);
    assert.equal(v.error, null);
    assert.equal(v.state.topology, "cylinder");
    assertSurface(await pixels(page), "ring.csv on a cylinder");
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("exports: OBJ parses back to the grid, STL and lines JSON have the right sizes, PNG is a PNG", async () => {
  const { page, errors } = await openViewer("preset=table4&res=40");
  try {
    const save = async (button) => {
      const [download] = await Promise.all([page.waitForEvent("download"), page.click(button)]);
      return { name: download.suggestedFilename(), bytes: readFileSync(await download.path()) };
    };
    const v = await viewer(page);
    const obj = await save("#export-obj");
    assert.match(obj.name, /\.obj$/);
    const rows = obj.bytes.toString("utf8").split("\n");
    const vertices = rows.filter((r) => r.startsWith("v ")), normals = rows.filter((r) => r.startsWith("vn ")), faces = rows.filter((r) => r.startsWith("f "));
    assert.equal(vertices.length, v.vertexCount);
    assert.equal(vertices.length, 40 * 40);
    assert.equal(normals.length, vertices.length);
    assert.equal(faces.length, 2 * 40 * 40, "a torus grid wraps both ways: two triangles per vertex");
    for (const r of vertices.slice(0, 50)) assert.ok(r.split(" ").slice(1).map(Number).every(Number.isFinite), r);
    for (const r of normals) {
      const n = r.split(" ").slice(1).map(Number);
      assert.ok(Math.abs(Math.hypot(...n) - 1) < 1e-3, `unit normal: ${r}`);
    }
    for (const r of faces) {
      for (const corner of r.split(" ").slice(1)) {
        const [a, , b] = corner.split("/").map(Number);
        assert.ok(a === b && a >= 1 && a <= vertices.length, r);
      }
    }
    const stl = await save("#export-stl");
    assert.equal(stl.bytes.length, 84 + 50 * faces.length);
    assert.equal(stl.bytes.readUInt32LE(80), faces.length);
    const json = await save("#export-json");
    const lines = parseLineFile(json.bytes.toString("utf8"), json.name);
    assert.equal(lines.count, 16);
    assert.equal(lines.topology, "torus");
    assert.ok(lines.hasUV);
    assert.deepEqual(lines.sigmas, { parametric: [v.state.sigma] });
    const png = await save("#export-png");
    assert.deepEqual([...png.bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
    assert.ok(png.bytes.length > 10000);
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("a link reproduces the state; orbit, zoom and pan move the camera and the hash", async () => {
  const { page, errors } = await openViewer("preset=table3&sigma=0.08&stretch=1.25&res=36&colour=height&view=30,20,4,0.5,0.5,0.5&wire=1");
  try {
    let v = await viewer(page);
    assert.equal(v.state.preset, "table3");
    assert.equal(v.state.sigma, 0.08);
    assert.equal(v.state.stretch, 1.25);
    assert.equal(v.state.resolution, 36);
    assert.equal(v.state.colourBy, "height");
    assert.equal(v.state.wireframe, true);
    assert.deepEqual(v.state.camera, { yaw: 30, pitch: 20, distance: 4, target: [0.5, 0.5, 0.5] });
    assert.equal(v.vertexCount, 36 * 36);
    assert.equal(await page.inputValue("#stretch-value"), "1.25");
    const start = await pixels(page);
    const box = await page.locator("#view").boundingBox();
    const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + 80, cy + 30, { steps: 4 });
    await page.mouse.up();
    await page.mouse.wheel(0, 200);
    await page.mouse.move(cx, cy);
    await page.mouse.down({ button: "right" });
    await page.mouse.move(cx + 30, cy, { steps: 3 });
    await page.mouse.up({ button: "right" });
    await page.evaluate(() => new Promise(requestAnimationFrame));
    v = await viewer(page);
    assert.ok(v.state.camera.yaw < 30 && v.state.camera.pitch > 20, JSON.stringify(v.state.camera));
    assert.ok(v.state.camera.distance > 4, "the wheel zooms out");
    assert.notDeepEqual(v.state.camera.target, [0.5, 0.5, 0.5], "right-drag pans");
    assert.ok(difference(start, await pixels(page)) > 2);
    await page.waitForFunction((d) => new URLSearchParams(location.hash.slice(1)).get("view").split(",")[2] !== "4", null);
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
  // an unknown preset in a link falls back to Table 1 with a message
  const other = await openViewer("preset=nope&res=24");
  try {
    assert.equal((await viewer(other.page)).state.preset, "table1");
    assert.match(await other.page.textContent("#message-text"), /No preset "nope"/);
    assert.deepEqual(other.errors, []);
  } finally {
    await other.page.close();
  }
});

test("the canvas follows the window's size on a high-DPI screen", async () => {
  const { page, errors } = await openViewer("preset=table2&res=24", { deviceScaleFactor: 2 });
  try {
    const size = () => page.evaluate(() => {
      const c = document.getElementById("view");
      return [c.width, c.height, c.clientWidth, c.clientHeight];
    });
    let [w, h, cw, ch] = await size();
    assert.deepEqual([w, h], [2 * cw, 2 * ch]);
    await page.setViewportSize({ width: 900, height: 600 });
    await page.waitForFunction(([w0]) => document.getElementById("view").width !== w0, [w]);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    [w, h, cw, ch] = await size();
    assert.deepEqual([w, h], [2 * cw, 2 * ch]);
    assert.equal(ch, 600);
    assertSurface(await pixels(page), "after resizing");
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("the README's line-file examples are what the viewer reads", () => {
  const text = readFileSync(join(top, "README.md"), "utf8");
  const viewer = text.slice(text.indexOf("## Viewer"));
  const blocks = [...viewer.matchAll(/```(json|csv)\n([\s\S]*?)```/g)];
  assert.equal(blocks.length, 3);
  const [lines, points, csv] = blocks.map(([, lang, body]) => parseLineFile(body, `example.${lang}`));
  assert.equal(lines.count, 1);
  assert.equal(lines.topology, "cylinder");
  assert.deepEqual(lines.sigmas, { parametric: [0.1, 0.05] });
  assert.equal(points.count, 1);
  assert.deepEqual([...points.p1], [5.5, 0, 0.5]);
  assert.equal(csv.count, 2);
  assert.equal(csv.hasUV, false);
  // every fixture is a valid line file, in both of its forms
  for (const t of ["table1", "table2", "table3", "table4"]) {
    const data = parseLineFile(readFileSync(join(top, "tests", "fixtures", `${t}.json`), "utf8"), `${t}.json`);
    assert.equal(data.count, { table1: 7, table2: 12, table3: 20, table4: 16 }[t]);
  }
});

test("OBJ numbers round-trip, tiny and large ones included", () => {
  for (const x of [0, -1, 0.5, -0.9601, 2.7948957e-10, -2.5e-10, 1.25e21, 123456.7, 1 / 3]) {
    const text = formatNumber(x);
    assert.ok(Math.abs(Number(text) - x) <= 1e-6 * Math.abs(x), `${x} written as ${text}`);
  }
  assert.equal(formatNumber(-2.5e-10), "-2.5e-10");
});

// ---- real data: meshes, height grids and depth maps ---------------------------------------

let packageLoaded = false;
/** The package in Node, for reference numbers computed apart from the viewer. */
function nodePackage() {
  if (!packageLoaded) initPackage({ module: readFileSync(join(top, "pkg", "raglines_bg.wasm")) });
  packageLoaded = true;
}

const sampleFile = (name) => readFileSync(join(top, "www", "samples", name));

/** Opens a file through the file button; resolves, idle, once it is on screen or refused. */
async function openFile(page, name, buffer) {
  if (await page.locator("#message").isVisible()) await page.click("#message-close");
  const loads = await page.evaluate(() => window.raglinesViewer.loads.length);
  await page.setInputFiles("#file", { name, mimeType: "application/octet-stream", buffer });
  await page.waitForFunction((n) => window.raglinesViewer.loads.length > n || window.raglinesViewer.error !== null, loads, { timeout: 30000 });
  await idle(page);
  return viewer(page);
}

/** Types sigma into its box; resolves once the surface and its vertex distance are updated. */
async function setSigma(page, sigma) {
  await page.fill("#sigma-value", String(sigma));
  await page.press("#sigma-value", "Enter");
  await page.waitForFunction((s) => window.raglinesViewer.distance?.sigma === s, sigma, { timeout: 30000 });
  await idle(page);
  return viewer(page);
}

/** The distance readout's two percentages, as numbers. */
async function distanceReadout(page) {
  const text = await page.textContent("#r-distance");
  const m = /^RMS ([\d.e+-]+)% · max ([\d.e+-]+)% of diagonal$/.exec(text);
  assert.ok(m, `the distance readout: "${text}"`);
  return { rms: Number(m[1]) / 100, max: Number(m[2]) / 100 };
}

/** The distance the package computes in Node for the same file, lines and smoothness. */
function referenceDistance(bytes, name, { sigma, stretch }, open = () => InputMesh.read(bytes, name)) {
  nodePackage();
  const mesh = open();
  const lines = mesh.lines();
  const surface = new Surface(lines, { topology: lines.topology, sigma, stretch });
  const report = surface.distanceToPoints(lines.vertexPositions, lines.vertexUv);
  surface.free();
  mesh.free();
  return report;
}

/** The ridge terrain as a mesh: vertex (i, j) at (i, j, 16 h), two triangles per cell. */
function ridgeMesh() {
  const { heights, width: n } = ridgeHeights();
  const positions = [], faces = [];
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) positions.push(i, j, 16 * heights[j * n + i]);
  for (let j = 0; j + 1 < n; j++) {
    for (let i = 0; i + 1 < n; i++) {
      const a = j * n + i;
      faces.push([a, a + 1, a + n + 1], [a, a + n + 1, a + n]);
    }
  }
  return { positions, faces };
}

test("the committed samples are what make-samples.mjs makes, and small", () => {
  let total = 0;
  for (const [name, bytes] of Object.entries(samples())) {
    assert.ok(sampleFile(name).equals(bytes), `www/samples/${name} is stale: run node www/samples/make-samples.mjs`);
    total += bytes.length;
  }
  assert.ok(total < 1e6, `${total} bytes of samples`);
  // the edge counts the tests below expect, from the shapes' construction
  assert.equal(edgeKeys(kneeTube().faces).size, 48 * 32 + 2 * 48 * 31);
  assert.equal(edgeKeys(bumpySphere().faces).size, 30 * 4 ** 3);
  assert.equal(edgeKeys(ridgeMesh().faces).size, gridEdgeCount(49, 49));
});

test("meshes in OBJ, PLY, OFF and STL: one line per edge, the parametrization auto picks, the vertex distance", async () => {
  const { page, errors } = await openViewer("preset=table1&res=48");
  try {
    const sphere = bumpySphere();
    const cases = [
      { name: "knee-tube.obj", bytes: sampleFile("knee-tube.obj"), format: "OBJ", edges: 48 * 32 + 2 * 48 * 31, param: "cylindrical", topology: "cylinder" },
      { name: "sphere.ply", bytes: toPly(sphere, { binary: true }), format: "PLY", edges: 30 * 4 ** 3, param: "spherical", topology: "sphere" },
      { name: "terrain.off", bytes: toOff(ridgeMesh()), format: "OFF", edges: gridEdgeCount(49, 49), param: "planar", topology: "plane" },
      { name: "bumpy-sphere.stl", bytes: sampleFile("bumpy-sphere.stl"), format: "STL", edges: 30 * 4 ** 3, param: "spherical", topology: "sphere" },
    ];
    let previous = null;
    for (const c of cases) {
      const v = await openFile(page, c.name, c.bytes);
      assert.equal(v.error, null, c.name);
      assert.equal(v.lineCount, c.edges, `${c.name}: a line per undirected edge`);
      assert.equal(await page.textContent("#r-lines"), String(c.edges));
      assert.equal(v.state.input.summary.format, c.format);
      assert.equal(v.state.input.summary.edgeCount, c.edges);
      assert.equal(v.state.preset, "import");
      assert.equal(v.parametrization, c.param, c.name);
      assert.equal(await page.textContent("#param-used"), `auto: ${c.param} (${{ cylinder: "cylinder: u wraps", sphere: "sphere: closed", plane: "plane" }[c.topology]})`);
      assert.equal(v.state.topology, c.topology);
      assert.equal(await page.inputValue("#topology"), c.topology);
      assert.deepEqual(v.grid, [48, 48]);
      assert.equal(v.coarse, false);
      // the readout: finite, what the package computes for this file and sigma, shown as percentages
      const d = v.distance;
      assert.ok(d && d.sigma === v.state.sigma, `${c.name}: a distance for the sigma on screen`);
      for (const k of ["rms", "max", "relativeRms", "relativeMax"]) assert.ok(Number.isFinite(d[k]) && d[k] > 0, `${c.name}: ${k} = ${d[k]}`);
      assert.ok(d.max >= d.rms);
      const want = referenceDistance(c.bytes, c.name, v.state);
      assert.equal(d.count, want.count);
      assert.ok(Math.abs(d.relativeRms - want.relativeRms) <= 1e-5 * want.relativeRms, `${c.name}: ${d.relativeRms} vs ${want.relativeRms}`);
      assert.ok(Math.abs(d.relativeMax - want.relativeMax) <= 1e-5 * want.relativeMax);
      const shown = await distanceReadout(page);
      assert.equal(shown.rms, Number((d.relativeRms * 100).toPrecision(2)) / 100);
      assert.equal(shown.max, Number((d.relativeMax * 100).toPrecision(2)) / 100);
      const p = await pixels(page);
      assertSurface(p, c.name);
      if (previous) assert.ok(difference(previous, p) > 2, `${c.name} looks different from the file before`);
      previous = p;
    }
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("a PNG opens as a height grid, or as a depth map by its name or by the switch", async () => {
  nodePackage();
  const ridge = sampleFile("ridge.png"), boxes = sampleFile("boxes-depth.png");
  const { page, errors } = await openViewer("preset=table1&res=48");
  try {
    // a height grid: two triangles per pixel cell, planar; z scale automatic (a quarter of the side)
    let v = await openFile(page, "ridge.png", ridge);
    assert.equal(v.error, null);
    assert.equal(v.state.input.kind, "height");
    assert.equal(await page.locator("input[name=png-as][value=height]").isChecked(), true);
    assert.equal(v.lineCount, gridEdgeCount(49, 49));
    assert.equal(v.parametrization, "planar");
    assert.equal(v.state.topology, "plane");
    const { depth } = readDepthImage(ridge);
    const samples = [...depth].filter(Number.isFinite);
    const autoScale = (0.25 * 48) / (Math.max(...samples) - Math.min(...samples));
    assert.ok(Math.abs(v.state.input.summary.zScale - autoScale) <= 1e-12 * autoScale);
    const want = referenceDistance(null, null, v.state, () => InputMesh.fromHeightImage(ridge, { zScale: v.state.input.summary.zScale }));
    assert.ok(Math.abs(v.distance.relativeRms - want.relativeRms) <= 1e-5 * want.relativeRms, `${v.distance.relativeRms} vs ${want.relativeRms}`);
    assertSurface(await pixels(page), "ridge.png");
    // a z scale typed in: the heights follow it
    await page.fill("#zscale", String(16 / 65535));
    await page.press("#zscale", "Enter");
    await page.waitForFunction((z) => window.raglinesViewer.state.input.summary.zScale === z, 16 / 65535);
    await idle(page);
    v = await viewer(page);
    assert.ok(Math.abs(v.state.input.summary.zScale - 16 / 65535) < 1e-15);
    // the same file as a depth map, by the switch: depthLines' lines, pixel distance
    await page.check("input[name=png-as][value=depth]");
    await page.waitForFunction(() => window.raglinesViewer.state.input?.kind === "depth");
    await idle(page);
    v = await viewer(page);
    const ridgeDepth = readDepthImage(ridge, { scale: v.state.input.summary.scale });
    assert.equal(v.lineCount, depthLines(ridgeDepth.depth, 49, 49).lineCount);
    assert.equal(await page.textContent("#r-distance-label"), "pixel distance");
    assert.equal(await page.textContent("#param-used"), "", "a depth map's lines have no parametrization to report");
    // a depth map by its name: the boxes, at half a pixel's sigma and stretch 0.1
    v = await openFile(page, "boxes-depth.png", boxes);
    assert.equal(v.error, null);
    assert.equal(v.state.input.kind, "depth");
    assert.equal(await page.locator("input[name=png-as][value=depth]").isChecked(), true);
    const map = readDepthImage(boxes, { scale: v.state.input.summary.scale });
    assert.deepEqual([map.width, map.height], [128, 96]);
    const lines = depthLines(map.depth, 128, 96);
    assert.equal(v.lineCount, lines.lineCount);
    assert.equal(v.state.sigma, Number((0.5 / 127).toPrecision(2)));
    assert.equal(v.state.stretch, 0.1);
    assert.equal(v.state.topology, "plane");
    // every pixel is a data point: the readout is the package's distance over all of them
    assert.equal(v.distance.count, 128 * 96);
    const surface = new Surface(lines, { topology: "plane", sigma: v.state.sigma, stretch: 0.1 });
    const positions = [], uv = [];
    for (let row = 0; row < 96; row++) {
      for (let column = 0; column < 128; column++) {
        positions.push(column, 95 - row, map.depth[row * 128 + column]);
        uv.push(column / 127, (95 - row) / 95);
      }
    }
    const truth = surface.distanceToPoints(positions, uv);
    surface.free();
    assert.ok(Math.abs(v.distance.relativeRms - truth.relativeRms) <= 1e-5 * truth.relativeRms, `${v.distance.relativeRms} vs ${truth.relativeRms}`);
    assertSurface(await pixels(page), "boxes-depth.png");
    // a PNG that is not one
    v = await openFile(page, "broken.png", Buffer.from("not a png at all"));
    assert.match(await page.textContent("#message-text"), /^broken\.png: .*PNG.*The surface was not changed\.$/);
    assert.equal(v.lineCount, lines.lineCount);
    // the samples of both kinds from the menu, at their own sigma, in the link
    for (const [id, count, sigma] of [["sample-ridge", gridEdgeCount(49, 49), 0.02], ["sample-boxes", lines.lineCount, 0.004]]) {
      await page.selectOption("#preset", id);
      await page.waitForFunction((id) => window.raglinesViewer.state.preset === id && window.raglinesViewer.loads.at(-1)?.name.startsWith(id.slice(7)), id);
      await idle(page);
      v = await viewer(page);
      assert.equal(v.lineCount, count, id);
      assert.equal(v.state.sigma, sigma, id);
      assert.match(new URL(page.url()).hash, new RegExp(`^#preset=${id}&`));
    }
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("the tube's vertex distance falls as sigma shrinks; a truncated OBJ, PLY or STL names the position and keeps the tube", async () => {
  const noise = 0.02; // kneeTube's radial noise, data units
  const { page, errors } = await openViewer("preset=sample-knee&res=40");
  try {
    let v = await viewer(page);
    assert.equal(v.state.preset, "sample-knee");
    assert.equal(v.parametrization, "cylindrical");
    const rms = [];
    for (const sigma of [0.04, 0.01, 0.003]) {
      v = await setSigma(page, sigma);
      const d = v.distance;
      rms.push(d.rms);
      assert.deepEqual(await distanceReadout(page), { rms: Number((d.relativeRms * 100).toPrecision(2)) / 100, max: Number((d.relativeMax * 100).toPrecision(2)) / 100 });
      assert.equal(await page.locator("#r-distance-row.stale").count(), 0, "the readout is for the sigma on screen");
    }
    assert.ok(rms[0] > rms[1] && rms[1] > rms[2], `RMS distance at sigma 0.04, 0.01, 0.003: ${rms}`);
    // at 0.04 the surface runs through the noise (the vertices are about one noise deviation off);
    // at 0.003 it follows every vertex
    assert.ok(rms[0] > 0.8 * noise, `sigma 0.04 smooths the noise: RMS ${rms[0]}`);
    assert.ok(rms[2] < 0.25 * noise, `sigma 0.003 follows the vertices: RMS ${rms[2]}`);
    // while sigma moves, the readout is marked stale until it is measured again
    await page.evaluate(() => {
      const row = document.getElementById("r-distance-row");
      window.staleSeen = [];
      new MutationObserver(() => window.staleSeen.push([row.classList.contains("stale"), window.raglinesViewer.distance?.sigma]))
        .observe(row, { attributes: true, attributeFilter: ["class"] });
    });
    await page.fill("#sigma-value", "0.02");
    await page.press("#sigma-value", "Enter");
    await page.waitForFunction(() => window.raglinesViewer.distance?.sigma === 0.02);
    await idle(page);
    const seen = await page.evaluate(() => window.staleSeen);
    assert.deepEqual(seen[0], [true, 0.003], `marked stale while the old distance shows: ${JSON.stringify(seen)}`);
    assert.deepEqual(seen.at(-1), [false, 0.02]);
    assert.equal(await page.locator("#r-distance-row.stale").count(), 0);

    // truncated files: the reader's message names the position, and the tube stays
    v = await viewer(page);
    assert.equal(v.lineCount, 4512);
    const good = await pixels(page);
    const sphere = bumpySphere();
    const ply = toPly(sphere, { binary: true }), stl = toStl(sphere), obj = toObj(kneeTube());
    const objCut = Math.floor(0.8 * obj.length), plyCut = Math.floor(0.7 * ply.length), stlCut = Math.floor(0.6 * stl.length);
    const headerEnd = ply.indexOf("end_header\n") + "end_header\n".length;
    const cases = [
      // the reader stops on the line that the cut leaves incomplete
      { name: "cut.obj", bytes: obj.subarray(0, objCut), message: `cut.obj: OBJ file, line ${obj.subarray(0, objCut).toString().split("\n").length}:` },
      // faces are 13 bytes (a count and three ints) after 12 bytes per vertex
      { name: "cut.ply", bytes: ply.subarray(0, plyCut), message: `cut.ply: PLY file, end of file: the data ends inside face ${Math.floor((plyCut - headerEnd - 12 * 642) / 13)} (1280 declared)` },
      { name: "cut.stl", bytes: stl.subarray(0, stlCut), message: `cut.stl: STL file, byte 80: binary STL declares 1280 triangles, which take ${stl.length} bytes, but the file has ${stlCut}` },
    ];
    for (const c of cases) {
      v = await openFile(page, c.name, c.bytes);
      const message = await page.textContent("#message-text");
      assert.ok(message.startsWith(c.message), `${c.name}: "${message}"`);
      assert.match(message, /The surface was not changed\.$/);
      assert.equal(v.lineCount, 4512, `${c.name}: the previous lines stay`);
      assert.equal(v.state.input.name, "knee-tube.obj");
      assert.equal(v.state.preset, "sample-knee");
      assert.equal(await page.textContent("#r-lines"), "4512");
      assert.equal(await page.locator("#progress").isHidden(), true);
      assert.ok(difference(good, await pixels(page)) < 0.5, `${c.name}: the previous surface stays on screen`);
    }
    // and the previous mesh still answers its controls
    await page.selectOption("#edges", "fraction");
    await page.waitForFunction(() => window.raglinesViewer.lineCount < 4512 && window.raglinesViewer.lineCount > 2000);
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("the parametrization and edge controls re-derive the lines", async () => {
  const { page, errors } = await openViewer("preset=sample-sphere&res=32");
  try {
    let v = await viewer(page);
    assert.equal(v.parametrization, "spherical");
    assert.equal(v.lineCount, 1920);
    // creases only: fewer lines, all from the same mesh
    await page.selectOption("#edges", "creases");
    await page.waitForFunction(() => window.raglinesViewer.state.input.edges === "creases");
    await idle(page);
    assert.equal(await page.inputValue("#edges-value"), "15", "creases from 15 degrees by default");
    await page.waitForFunction(() => window.raglinesViewer.lineCount < 1920);
    await page.fill("#edges-value", "8");
    await page.press("#edges-value", "Enter");
    await page.waitForFunction(() => window.raglinesViewer.state.input.angle === 8);
    await idle(page);
    v = await viewer(page);
    nodePackage();
    const mesh = InputMesh.read(sampleFile("bumpy-sphere.stl"), "bumpy-sphere.stl");
    assert.equal(v.lineCount, mesh.lines({ edges: { minDihedral: 8 } }).lineCount);
    assert.ok(v.lineCount > 0);
    assert.match(new URL(page.url()).hash, /edges=creases:8/);
    // an angle out of range: a message naming the rule, the box back at the angle in use
    // (it keeps the focus after Enter), the lines unchanged
    await page.fill("#edges-value", "500");
    await page.press("#edges-value", "Enter");
    assert.match(await page.textContent("#message-text"), /^crease angle: "500" is not a valid value \(an angle from 0 to 180 degrees\)/);
    assert.equal(await page.inputValue("#edges-value"), "8");
    assert.equal((await viewer(page)).lineCount, v.lineCount);
    // a random half
    await page.selectOption("#edges", "fraction");
    await page.waitForFunction(() => window.raglinesViewer.state.input.edges === "fraction");
    await idle(page);
    v = await viewer(page);
    assert.equal(v.lineCount, mesh.lines({ edges: { fraction: 0.5, seed: 1 } }).lineCount);
    assert.ok(Math.abs(v.lineCount - 960) <= 1, `${v.lineCount} of 1920 edges`);
    assert.equal(await page.inputValue("#edges-value"), "0.5", "the box shows the fraction, not the old angle");
    await page.selectOption("#edges", "all");
    await page.waitForFunction(() => window.raglinesViewer.lineCount === 1920);
    // by hand: cylindrical on the closed sphere
    await page.selectOption("#parametrization", "cylindrical");
    await page.waitForFunction(() => window.raglinesViewer.parametrization === "cylindrical");
    await idle(page);
    v = await viewer(page);
    assert.equal(v.state.topology, "cylinder");
    assert.equal(await page.textContent("#param-used"), "cylinder: u wraps");
    assert.ok(Number.isFinite(v.distance.relativeRms));
    // texture coordinates: the STL has none, so the choice is off
    assert.equal(await page.locator("#parametrization option[value=texcoords]").isDisabled(), true);
    mesh.free();
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

// ---- a mesh's own map, its quality, and the surface trimmed to the data --------------------

/**
 * A cap of the unit sphere from the pole (+z) to `degrees` from it: a pole vertex and `rings`
 * rings of `around` vertices. Past 90 degrees it overhangs, so it is a height field over no
 * plane: one boundary loop, which auto maps as a disk.
 */
function sphericalCap({ degrees = 120, rings = 12, around = 32 } = {}) {
  const positions = [0, 0, 1], faces = [];
  for (let k = 1; k <= rings; k++) {
    const polar = (k / rings) * (degrees * Math.PI) / 180;
    for (let i = 0; i < around; i++) {
      const a = (2 * Math.PI * i) / around;
      positions.push(Math.sin(polar) * Math.cos(a), Math.sin(polar) * Math.sin(a), Math.cos(polar));
    }
  }
  const ring = (k, i) => 1 + (k - 1) * around + (i % around); // vertex i of ring k (1-based)
  for (let i = 0; i < around; i++) faces.push([0, ring(1, i), ring(1, i + 1)]);
  for (let k = 1; k < rings; k++) {
    for (let i = 0; i < around; i++) {
      faces.push([ring(k, i), ring(k + 1, i), ring(k + 1, i + 1)], [ring(k, i), ring(k + 1, i + 1), ring(k, i + 1)]);
    }
  }
  return { positions, faces };
}

/**
 * A round tube of radius 0.3 bent through `degrees` of a circle of radius 1 in the xy plane,
 * open at both ends: an annulus that no axis sees round, which auto maps to the cylinder.
 */
function bentTube({ degrees = 200, rings = 40, around = 16 } = {}) {
  const positions = [], faces = [];
  for (let k = 0; k <= rings; k++) {
    const phi = (k / rings) * (degrees * Math.PI) / 180;
    for (let i = 0; i < around; i++) {
      const a = (2 * Math.PI * i) / around, r = 1 + 0.3 * Math.cos(a);
      positions.push(r * Math.cos(phi), r * Math.sin(phi), 0.3 * Math.sin(a));
    }
  }
  const at = (k, i) => k * around + (i % around);
  for (let k = 0; k < rings; k++) {
    for (let i = 0; i < around; i++) {
      faces.push([at(k, i), at(k + 1, i), at(k + 1, i + 1)], [at(k, i), at(k + 1, i + 1), at(k, i + 1)]);
    }
  }
  return { positions, faces };
}

test("an annulus opens on the cylinder with its own map", async (t) => {
  const tube = bentTube();
  const { page, errors } = await openViewer("preset=table1&res=48");
  try {
    const v = await openFile(page, "tube.obj", toObj(tube));
    assert.equal(v.error, null);
    assert.equal(v.parametrization, "cylinder-map");
    assert.equal(v.state.topology, "cylinder");
    assert.equal(v.quality.foldedFaces, 0);
    assert.equal(v.quality.faces, tube.faces.length);
    const [p5, p95] = v.quality.areaRatio;
    assert.ok(p5 > 0.5 && p95 < 2, `area ratio ${p5}-${p95}`);
    assert.equal(await page.textContent("#r-map-row dd"), `cylinder-map · 0 folded · area ratio ${p5.toFixed(2)}-${p95.toFixed(2)}`);
    assertSurface(await pixels(page), "tube.obj");
    await page.screenshot({ path: join(top, "target", "viewer-annulus.png") });
    t.diagnostic(`tube.obj: "${await page.textContent("#r-map-row dd")}"`);
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

/** Clicks the "trim to data" checkbox; resolves once the frame after it is drawn. */
async function toggleTrim(page) {
  await page.click("#trim");
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  return viewer(page);
}

test("a disk-like mesh: the readout names its map and quality, and the surface is trimmed to the data", async (t) => {
  const cap = sphericalCap();
  const bytes = toObj(cap);
  const { page, errors } = await openViewer("preset=table1&res=48");
  try {
    assert.equal(await page.locator("#trim").isDisabled(), true, "line files have no data to trim to");
    assert.equal(await page.locator("#r-map-row").isHidden(), true, "nor a mesh's map");
    let v = await openFile(page, "cap.obj", bytes);
    assert.equal(v.error, null);
    assert.equal(v.parametrization, "disk");
    assert.equal(v.state.topology, "plane");
    assert.equal(v.quality.foldedFaces, 0);
    assert.equal(v.quality.faces, cap.faces.length);
    const [p5, p95] = v.quality.areaRatio;
    assert.ok(p5 > 0 && p5 <= p95, `area ratio ${p5}-${p95}`);
    // the readout: the map, its folds (none, so not in the warning colour) and its area ratios
    assert.equal(await page.locator("#r-map-row").isVisible(), true);
    assert.equal(await page.textContent("#r-map-row dd"), `disk · 0 folded · area ratio ${p5.toFixed(2)}-${p95.toFixed(2)}`);
    assert.equal(await page.locator("#r-map-folded.warn").count(), 0);

    // trimmed by default: the covered triangles, as the package counts them in Node
    assert.equal(v.state.trim, true);
    assert.equal(await page.locator("#trim").isChecked(), true);
    assert.equal(await page.locator("#trim").isDisabled(), false);
    assert.equal(v.gridTriangles, 2 * 47 * 47);
    nodePackage();
    const mesh = InputMesh.read(bytes, "cap.obj");
    const lines = mesh.lines();
    const surface = new Surface(lines, { topology: lines.topology, sigma: v.state.sigma, stretch: v.state.stretch });
    const want = coveredTriangles(surface.evaluateGrid(48, 48).indices, mesh.coverage(lines, 48, 48)).length / 3;
    surface.free();
    mesh.free();
    assert.equal(v.trianglesDrawn, want);
    // the disk's image is a round region of the unit square: its corners are off the data
    assert.ok(v.trianglesDrawn > 0.5 * v.gridTriangles && v.trianglesDrawn < 0.95 * v.gridTriangles, `${v.trianglesDrawn} of ${v.gridTriangles} triangles drawn`);
    const trimmed = await pixels(page);
    assertSurface(trimmed, "cap.obj, trimmed");
    t.diagnostic(`cap.obj: "${await page.textContent("#r-map-row dd")}"; 48 x 48: ${v.trianglesDrawn} of ${v.gridTriangles} triangles drawn trimmed`);

    // off: the whole grid, and the link says so
    const on = v.trianglesDrawn;
    v = await toggleTrim(page);
    assert.equal(v.state.trim, false);
    assert.equal(v.trianglesDrawn, v.gridTriangles);
    assert.match(new URL(page.url()).hash, /&trim=0/);
    const whole = await pixels(page);
    assert.ok(whole.covered > trimmed.covered, `the extrapolated rim shows: ${whole.covered} vs ${trimmed.covered} of the canvas`);
    // on again, by its key (which the checkbox, focused by the click, would not take)
    await page.evaluate(() => document.activeElement.blur());
    await page.keyboard.press("d");
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    v = await viewer(page);
    assert.equal(v.state.trim, true);
    assert.equal(v.trianglesDrawn, on);
    assert.doesNotMatch(new URL(page.url()).hash, /trim=/);
    assert.ok(difference(trimmed, await pixels(page)) < 0.5, "the trimmed surface again");
    // a new resolution: its own coverage
    await page.fill("#resolution-value", "64");
    await page.press("#resolution-value", "Enter");
    await page.waitForFunction(() => window.raglinesViewer.vertexCount === 64 * 64);
    await idle(page);
    v = await viewer(page);
    assert.equal(v.gridTriangles, 2 * 63 * 63);
    assert.ok(v.trianglesDrawn < 0.95 * v.gridTriangles && v.trianglesDrawn > on, `${v.trianglesDrawn} of ${v.gridTriangles} at 64 x 64`);
    t.diagnostic(`64 x 64: ${v.trianglesDrawn} of ${v.gridTriangles} triangles drawn trimmed`);

    // a map the mesh does not fit: the package's message, and the disk stays
    await page.selectOption("#parametrization", "sphere-map");
    await page.waitForFunction(() => window.raglinesViewer.error !== null);
    await idle(page);
    assert.match(await page.textContent("#message-text"), /^cap\.obj: parametrization: "sphere-map" needs a closed surface of genus 0; the mesh is .*The lines were not changed\.$/);
    const after = await viewer(page);
    assert.equal(after.parametrization, "disk");
    assert.equal(after.lineCount, v.lineCount);
    assert.equal(after.trianglesDrawn, v.trianglesDrawn);
    assert.equal(await page.inputValue("#parametrization"), "auto");
    assert.equal(await page.textContent("#r-map-row dd"), `disk · 0 folded · area ratio ${p5.toFixed(2)}-${p95.toFixed(2)}`);
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test("trim=0 in a link opens the surface untrimmed; a closed mesh has nothing to trim", async (t) => {
  const { page, errors } = await openViewer("preset=sample-knee&res=32&trim=0");
  try {
    let v = await viewer(page);
    assert.equal(v.state.trim, false);
    assert.equal(await page.locator("#trim").isChecked(), false);
    assert.equal(v.trianglesDrawn, v.gridTriangles);
    assert.match(await page.textContent("#r-map-row dd"), /^cylindrical · \d+ folded · area ratio [\d.]+-[\d.]+$/);
    t.diagnostic(`knee-tube.obj: "${await page.textContent("#r-map-row dd")}"`);
    await page.selectOption("#preset", "sample-sphere");
    await page.waitForFunction(() => window.raglinesViewer.state.preset === "sample-sphere");
    await idle(page);
    v = await viewer(page);
    assert.equal(v.state.topology, "sphere");
    assert.equal(await page.locator("#trim").isDisabled(), true);
    assert.equal(v.trianglesDrawn, v.gridTriangles);
    assert.match(await page.textContent("#r-map-row dd"), /^spherical · /);
    t.diagnostic(`bumpy-sphere.stl: "${await page.textContent("#r-map-row dd")}"`);
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});
