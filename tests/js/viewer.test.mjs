// The viewer in www/, end to end in headless Chromium with WebGL2 on SwiftShader: the page as
// `make demo` serves it, driven with the mouse and file inputs, pixels read back from the canvas.
import assert from "node:assert/strict";
import { mkdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { formatNumber, parseLineFile } from "../../www/io.js";
import { demoMounts, serve } from "../../www/serve.mjs";
import { fixture, launchChromium, top } from "./helpers.mjs";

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
async function openViewer(hash = "", { deviceScaleFactor = 1 } = {}) {
  const page = await browser.newPage({ viewport: { width: 1100, height: 720 }, deviceScaleFactor, acceptDownloads: true });
  const errors = [];
  page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url + (hash ? `#${hash}` : ""));
  await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 60000 });
  assert.equal(await page.evaluate(() => document.body.dataset.ready), "true", await page.textContent("#message"));
  await idle(page);
  return { page, errors };
}

const idle = (page) => page.evaluate(() => window.raglinesViewer.idle());
const viewer = (page) => page.evaluate(() => {
  const v = window.raglinesViewer;
  return { ...v, state: v.state };
});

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
    assert.equal(await page.textContent("#r-simd"), v.simd ? "yes" : "no");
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
    const options = await page.locator("#preset option:not([disabled])").evaluateAll((o) => o.map((x) => x.value));
    assert.deepEqual(options.sort(), Object.keys(expected).sort());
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
