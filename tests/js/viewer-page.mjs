// The viewer's page as the viewer's tests open it: shared by viewer.test.mjs and
// viewer-timing.test.mjs.
import assert from "node:assert/strict";

/**
 * A fresh page of `browser` on the viewer served at `url`, at `hash`, ready and idle; collects
 * console errors.
 */
export async function openViewerOn(browser, url, hash = "", { deviceScaleFactor = 1 } = {}) {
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

/** Resolves once the viewer has no evaluation or load in flight. */
export const idle = (page) => page.evaluate(() => window.raglinesViewer.idle());

/** The viewer's test hook's readout, with its state. */
export const viewer = (page) => page.evaluate(() => {
  const v = window.raglinesViewer;
  return { ...v, state: v.state };
});
