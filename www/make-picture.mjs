// The README's picture of a mesh smoothed at two sigmas, taken from the viewer in headless
// Chromium: `node www/make-picture.mjs` (after `make pkg` and `make js-deps`) writes
// www/mesh-two-sigmas.png, the knee-like tube sample at a small and a large sigma side by side,
// each with its vertex-distance readout.
import { writeFileSync } from "node:fs";
import { launchChromium } from "../tests/js/helpers.mjs";
import { demoMounts, serve } from "./serve.mjs";

const SIGMAS = [0.007, 0.04];
const VIEW = "view=-60,12,10.5,0,0,1.95";

const { server, url } = await serve(demoMounts);
const browser = await launchChromium({ webgl: true });
try {
  const shots = [];
  for (const sigma of SIGMAS) {
    const page = await browser.newPage({ viewport: { width: 1000, height: 640 }, deviceScaleFactor: 1 });
    await page.goto(`${url}#preset=sample-knee&sigma=${sigma}&res=200&${VIEW}`);
    await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 60000 });
    await page.evaluate(() => window.raglinesViewer.idle());
    const state = await page.evaluate(() => ({ error: window.raglinesViewer.error, distance: window.raglinesViewer.distance }));
    if (state.error || !state.distance) throw new Error(`sigma ${sigma}: ${state.error ?? "no distance"}`);
    shots.push({ sigma, png: await page.locator("#stage").screenshot(), distance: state.distance });
    await page.close();
  }
  // side by side, each under a caption
  const page = await browser.newPage({ viewport: { width: 1600, height: 700 } });
  await page.setContent(`<body style="margin:0;background:#15191e;display:inline-flex;gap:4px;font:15px system-ui,sans-serif;color:#e9edf2">
    ${shots.map((s) => `<figure style="margin:0;position:relative"><img src="data:image/png;base64,${s.png.toString("base64")}" style="display:block">
      <figcaption style="position:absolute;left:12px;bottom:10px;background:rgba(14,17,21,.7);padding:4px 10px;border-radius:6px">σ = ${s.sigma}: ${s.sigma < 0.01 ? "follows every vertex, noise and all" : "smooths the noise, keeps the bulge"}</figcaption></figure>`).join("")}
  </body>`);
  await page.waitForFunction(() => [...document.images].every((i) => i.complete));
  const picture = await page.locator("body").screenshot();
  writeFileSync(new URL("mesh-two-sigmas.png", import.meta.url), picture);
  for (const s of shots) console.log(`sigma ${s.sigma}: vertex distance RMS ${(100 * s.distance.relativeRms).toPrecision(2)}%, max ${(100 * s.distance.relativeMax).toPrecision(2)}% of the diagonal`);
  console.log(`www/mesh-two-sigmas.png: ${picture.length} bytes`);
} finally {
  await browser.close();
  server.close();
}
