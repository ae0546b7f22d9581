// The installed package in the tools web developers build with, each with zero configuration
// for raglines: Vite (production build and dev server), webpack 5 (entry, output and mode
// only) and esbuild (the README's recipe), served to headless Chromium with WebGL2. Each app
// (apps/app.js) draws a surface with three.js, changes sigma, and evaluates on workers.
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { copyFileSync, mkdirSync, renameSync, rmSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { serve } from "../../www/serve.mjs";
import { installPackage, launchChromium, referencePlane, table1, top } from "./helpers.mjs";

const here = join(top, "tests", "js");
const apps = join(here, "apps");
// Inside tests/js, so that three, vite and webpack resolve from its node_modules, as they
// would from an app's own; raglines is the tarball, unpacked into each app.
const built = join(here, "built-apps");
let browser, tarball;
const servers = [];

/** A fresh app folder `name` with the app, the page and the unpacked package. */
function project(name) {
  const dir = join(built, name);
  rmSync(dir, { recursive: true, force: true });
  mkdirSync(join(dir, "node_modules"), { recursive: true });
  for (const file of ["app.js", "index.html", "webpack.config.js"]) copyFileSync(join(apps, file), join(dir, file));
  execFileSync("tar", ["-xzf", tarball, "-C", dir]);
  renameSync(join(dir, "package"), join(dir, "node_modules", "raglines"));
  return dir;
}

before(async () => {
  ({ tarball } = installPackage());
  browser = await launchChromium({ webgl: true });
});

after(async () => {
  await browser?.close();
  for (const server of servers) await server.close();
  rmSync(built, { recursive: true, force: true });
});

/** Opens `url` and checks what the app saw against the float64 reference. */
async function checkApp(url, name) {
  const page = await browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  await page.goto(url);
  await page.waitForFunction(() => window.result !== undefined, null, { timeout: 60000 });
  const r = await page.evaluate(() => window.result);
  await page.close();
  assert.equal(r.error, undefined, `${name}: ${r.error}`);
  assert.deepEqual(errors, [], name);
  // Chromium runs relaxed SIMD: the bundler copied the file init() chose, by its literal URL.
  assert.deepEqual([r.simd, r.relaxedSimd], [true, true], `${name}: the build loaded`);
  const t = table1();
  for (const [got, sigma] of [[r.centre, 0.05], [r.sharper, 0.02]]) {
    const want = referencePlane(t, sigma, 0.5, 0.5, 0.5);
    for (let c = 0; c < 3; c++) assert.ok(Math.abs(got[c] - want[c]) <= 1e-5 * t.diagonal, `${name}, sigma ${sigma}: ${got} vs ${want}`);
  }
  assert.equal(r.attributesEqual, true, `${name}: the geometry holds evaluateGrid's arrays`);
  assert.equal(r.refilled, true, `${name}: the geometry's arrays were filled again`);
  assert.equal(r.workersEqual, true, `${name}: SurfaceWorkers' grid equals the one-thread grid`);
  // 160 x 120 pixels; the surface covers a good part of the view, at both sigmas.
  assert.ok(r.before > 2000 && r.after > 2000, `${name}: ${r.before} and ${r.after} pixels drawn`);
}

async function served(dir) {
  const { server, url } = await serve({ "/": dir });
  servers.push({ close: () => new Promise((done) => server.close(done)) });
  return url;
}

test("Vite: a production build, served statically", async () => {
  const dir = project("vite-build");
  const { build } = await import("vite");
  await build({ root: dir, cacheDir: join(dir, ".vite"), logLevel: "warn", build: { outDir: join(dir, "dist") } });
  await checkApp(await served(join(dir, "dist")), "vite build");
});

test("Vite: the dev server", async () => {
  const dir = project("vite-dev");
  const { createServer } = await import("vite");
  // The cache in the app, as in a fresh app of one's own (it would be in tests/js otherwise).
  const server = await createServer({ root: dir, cacheDir: join(dir, ".vite"), logLevel: "warn", server: { host: "127.0.0.1", port: 0 } });
  await server.listen();
  servers.push(server);
  await checkApp(server.resolvedUrls.local[0], "vite dev");
});

test("webpack 5: entry, output and mode only", async () => {
  const dir = project("webpack");
  const { default: webpack } = await import("webpack");
  const { default: config } = await import(join(dir, "webpack.config.js"));
  const stats = await new Promise((done, fail) => webpack({ ...config, context: dir }, (error, s) => (error ? fail(error) : done(s))));
  const info = stats.toJson({ all: false, errors: true, warnings: true });
  assert.deepEqual(info.errors, [], "webpack errors");
  assert.deepEqual(info.warnings.filter((w) => !/performance|size limit/i.test(w.message)), [], "webpack warnings");
  writeFileSync(join(dir, "dist", "index.html"), `<!doctype html><meta charset="utf-8"><link rel="icon" href="data:,">
<canvas width="160" height="120"></canvas><script src="main.js"></script>`);
  await checkApp(await served(join(dir, "dist")), "webpack");
});

test("esbuild: the README's two-line recipe", async () => {
  const dir = project("esbuild");
  const esbuild = join(here, "node_modules", ".bin", "esbuild");
  execFileSync(esbuild, ["app.js", "node_modules/raglines/worker.js", "--bundle", "--format=esm", "--outdir=dist", "--entry-names=[name]", "--log-level=warning"], { cwd: dir });
  execFileSync("sh", ["-c", "cp node_modules/raglines/*.wasm dist/"], { cwd: dir });
  writeFileSync(join(dir, "dist", "index.html"), `<!doctype html><meta charset="utf-8"><link rel="icon" href="data:,">
<canvas width="160" height="120"></canvas><script type="module" src="app.js"></script>`);
  await checkApp(await served(join(dir, "dist")), "esbuild");
});
