// The viewer's one timed test: a large mesh loads while the page keeps answering. Alone in
// its file, which make runs after every other test, so that the timing is the page's and the
// machine's, not the other tests'. Its browser composites on SwiftShader, as a browser with a
// GPU composites (see launchChromium).
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { edgeKeys, kneeTube, toObj } from "../../www/samples/make-samples.mjs";
import { demoMounts, serve } from "../../www/serve.mjs";
import { launchChromium } from "./helpers.mjs";
import { idle, openViewerOn, viewer } from "./viewer-page.mjs";

let browser, server, url;

before(async () => {
  ({ server, url } = await serve(demoMounts));
  browser = await launchChromium({ webgl: true, gpuCompositing: true });
});

after(async () => {
  await browser?.close();
  server?.close();
});

test("a 50,000-edge mesh loads in stages with a progress indication while the page keeps answering", async (t) => {
  // a tube of 125 x 134 vertices: 125 * 134 rings + 2 * 125 * 133 along and diagonal = 50,000 edges;
  // noise 0.02, two thirds of the ring spacing, as in the sample: the axis is found from the
  // vertices where the noisy face normals cannot find it
  const noise = 0.02;
  const tube = kneeTube({ around: 125, rows: 134, noise, seed: 3 });
  const bytes = toObj(tube);
  assert.equal(edgeKeys(tube.faces).size, 50000);
  const { page, errors } = await openViewerOn(browser, url, "preset=table1&res=64");
  try {
    await page.evaluate(() => {
      // what a person would see: every progress text shown, frames and a click handled meanwhile
      const seen = (window.progressSeen = []);
      const el = document.getElementById("progress");
      new MutationObserver(() => {
        if (!el.hidden && seen.at(-1) !== el.textContent) seen.push(el.textContent);
      }).observe(el, { attributes: true, childList: true, subtree: true, characterData: true });
      // frames drawn, and how late a 20 ms timer fires: the main thread's longest stall.
      // Counted from the file's change event: before it, in the same task, Playwright decodes
      // the 2 MB file it hands the page (about 180 ms here), which is the harness's work, not
      // the viewer's.
      document.getElementById("file").addEventListener("change", () => (window.changedAt = performance.now()), { capture: true, once: true });
      window.frames = [];
      const tick = (t) => {
        window.frames.push(t);
        requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
      window.lateness = [];
      let due = performance.now() + 20;
      const probe = () => {
        const now = performance.now();
        window.lateness.push([now, now - due]);
        due = now + 20;
        setTimeout(probe, 20);
      };
      setTimeout(probe, 20);
      window.clicks = [];
      document.getElementById("wireframe").addEventListener("click", () => window.clicks.push(performance.now()));
    });
    const start = await page.evaluate(() => performance.now());
    await page.setInputFiles("#file", { name: "big-tube.obj", mimeType: "model/obj", buffer: bytes });
    // input while the surface is still being made: the wireframe key, which clicks the
    // checkbox (one input event; page.click waits for the controls to stop moving as the
    // mesh's rows appear, which on a loaded machine outlasts the load)
    await page.waitForFunction(() => window.progressSeen.length > 0);
    await page.keyboard.press("w");
    await page.waitForFunction(() => window.raglinesViewer.loads.length > 0 || window.raglinesViewer.error, null, { timeout: 60000 });
    await idle(page);
    const v = await viewer(page);
    assert.equal(v.error, null);
    assert.equal(v.lineCount, 50000);
    assert.equal(v.parametrization, "cylindrical");
    assert.equal(v.state.lines, false, "50,000 edges would hide the surface: they open hidden");
    const seen = await page.evaluate(() => window.progressSeen);
    for (const stage of ["parsing", "lines", "first surface"]) {
      assert.ok(seen.includes(`big-tube.obj: ${stage}…`), `the progress showed ${stage}: ${JSON.stringify(seen)}`);
    }
    assert.equal(await page.locator("#progress").isHidden(), true, "the progress is gone once the surface is there");
    const [load] = v.loads;
    const probe = await page.evaluate((start) => {
      const within = (t) => t >= start && t <= start + window.raglinesViewer.loads[0].fullMs;
      return {
        frames: window.frames.filter(within).length,
        probes: window.lateness.filter(([t, late]) => within(t) && t - late >= window.changedAt).map(([, late]) => late),
        clicks: window.clicks.map((c) => c - start),
      };
    }, start);
    probe.stall = Math.max(...probe.probes);
    t.diagnostic(`50k edges: read ${load.readMs.toFixed(0)} ms, parse ${load.parseMs.toFixed(0)} ms, lines ${load.linesMs.toFixed(0)} ms, ` +
      `first (coarse) surface at ${load.firstSurfaceMs.toFixed(0)} ms, full grid at ${load.fullMs.toFixed(0)} ms, vertex distance ${load.distanceMs?.toFixed(0)} ms ` +
      `(${v.distance.count} of ${v.distance.vertexCount} vertices, RMS ${v.distance.rms.toFixed(4)}); ${probe.frames} frames, longest main-thread stall ${probe.stall.toFixed(0)} ms, click handled at ${probe.clicks[0]?.toFixed(0)} ms`);
    assert.equal(probe.clicks.length, 1, "the click was handled");
    assert.ok(probe.clicks[0] < load.firstSurfaceMs, "the click was handled before the first surface was there");
    assert.equal(v.state.wireframe, true, "the click took effect");
    assert.ok(load.parseMs > 0 && load.linesMs > 0 && load.firstSurfaceMs < load.fullMs, "a coarse grid first, then the full one");
    assert.ok(probe.frames >= 10, `${probe.frames} frames during the load`);
    // The load's work is in workers; on the main thread it would stall for seconds. The
    // bound leaves room for a 2-core machine busy with another build, whose scheduler alone
    // delays a timer by 300 ms at times.
    assert.ok(probe.probes.length >= 10, `${probe.probes.length} timer probes during the load`);
    assert.ok(probe.stall < 600, `the main thread stalled for ${probe.stall.toFixed(0)} ms`);
    // the surface follows the tube: the sampled vertices are within a few noise deviations
    assert.ok(v.distance.rms < 3 * noise, `vertex distance RMS ${v.distance.rms}`);
    // a large mesh's distance is measured on an even sample of its vertices, and says so
    assert.ok(v.distance.sampled && v.distance.count >= 256 && v.distance.vertexCount === 125 * 134);
    assert.match(await page.textContent("#r-distance"), new RegExp(`^RMS ≈ [\\d.]+% · max ≥ [\\d.]+% of diagonal \\(${v.distance.count} of 16750 vertices\\)$`));
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});
