// Shared by the package tests: pack and install the built package into an empty folder, read
// the README's examples, and an independent float64 evaluation of SPEC.md (plane topology).
import { execFileSync } from "node:child_process";
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";

export const top = fileURLToPath(new URL("../..", import.meta.url));

/** `npm pack` of pkg/, installed into a fresh empty project; returns its folder. */
export function installPackage() {
  const dir = mkdtempSync(join(tmpdir(), "raglines-pkg-"));
  const out = execFileSync("npm", ["pack", join(top, "pkg"), "--pack-destination", dir, "--json"], { encoding: "utf8" });
  const [{ filename, files }] = JSON.parse(out);
  const app = join(dir, "app");
  mkdirSync(app);
  writeFileSync(join(app, "package.json"), JSON.stringify({ name: "app", private: true, type: "module" }));
  execFileSync("npm", ["install", "--no-audit", "--no-fund", join(dir, filename)], { cwd: app, stdio: "pipe" });
  return { app, tarball: join(dir, filename), files: files.map((f) => f.path) };
}

/** The fenced code blocks of the README in a language, in order. */
export function readmeBlocks(lang) {
  const text = readFileSync(join(top, "README.md"), "utf8");
  return [...text.matchAll(new RegExp("```" + lang + "\\n([\\s\\S]*?)```", "g"))].map((m) => m[1]);
}

export function fixture(name) {
  return JSON.parse(readFileSync(join(top, "tests", "fixtures", `${name}.json`), "utf8"));
}

/** Table 1 as flat arrays, with u, v from the bounding box [-50, 50]^2. */
export function table1() {
  const t = fixture("table1");
  const p0 = t.lines.flatMap((l) => l.p0);
  const p1 = t.lines.flatMap((l) => l.p1);
  const uv = (p) => p.flatMap((x, i) => (i % 3 === 2 ? [] : [(x + 50) / 100]));
  return { p0, p1, uv0: uv(p0), uv1: uv(p1), diagonal: Math.hypot(100, 100, 50) };
}

/** SPEC.md's F(u, v) on the plane, in float64, written out from the formulas. */
export function referencePlane({ p0, p1, uv0, uv1 }, sigma, stretch, u, v) {
  const n = p0.length / 3;
  const terms = [];
  for (let i = 0; i < n; i++) {
    const P1 = p0.slice(3 * i, 3 * i + 3), P2 = p1.slice(3 * i, 3 * i + 3);
    const [du, dv] = [uv1[2 * i] - uv0[2 * i], uv1[2 * i + 1] - uv0[2 * i + 1]];
    const L = Math.hypot(du, dv);
    const [dx, dy] = L > 0 ? [du / L, dv / L] : [1, 0];
    const [mu, mv] = [uv0[2 * i] + du / 2, uv0[2 * i + 1] + dv / 2];
    const W = 1 + Math.hypot(P2[0] - P1[0], P2[1] - P1[1], P2[2] - P1[2]);
    const sa = sigma + stretch * L;
    const [ru, rv] = [u - mu, v - mv];
    const a = ru * dx + rv * dy, b = ru * dy - rv * dx;
    const e = (a * a) / (2 * sa * sa) + (b * b) / (2 * sigma * sigma) - Math.log(W);
    const value = [0, 1, 2].map((c) => (P1[c] + P2[c]) / 2 + (L > 0 ? (a / (L / 2)) * ((P2[c] - P1[c]) / 2) : 0));
    terms.push({ e, value });
  }
  const shift = Math.min(...terms.map((t) => t.e));
  let total = 0;
  const sum = [0, 0, 0];
  for (const t of terms) {
    const w = Math.exp(shift - t.e);
    total += w;
    for (let c = 0; c < 3; c++) sum[c] += w * t.value[c];
  }
  return sum.map((s) => s / total);
}

/**
 * Launches Debian's Chromium headless through playwright-core (no browser download). With
 * `webgl: true` it renders WebGL2 on SwiftShader (CPU) instead of disabling the GPU; with
 * `webgpu: true` it also runs WebGPU there (Vulkan on SwiftShader; pages from http://127.0.0.1,
 * a secure context, get `navigator.gpu`). The pages are composited in software, as compositing
 * each frame on SwiftShader cost a page about a core-second more (BENCHMARKS.md, "make test");
 * `gpuCompositing: true` composites on SwiftShader, as a browser with a GPU composites. That
 * is for timing a page: composited in software, Chromium copies a WebGL canvas back to the
 * page's main thread, which then waits while SwiftShader compiles a pipeline at its first draw.
 */
export async function launchChromium({ webgl = false, webgpu = false, gpuCompositing = false } = {}) {
  const { chromium } = await import("playwright-core");
  const swiftshader = ["--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--enable-webgl", "--ignore-gpu-blocklist",
    ...(gpuCompositing ? [] : ["--disable-gpu-compositing"])];
  const gpu = webgpu
    ? [...swiftshader, "--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader", "--use-webgpu-adapter=swiftshader"]
    : webgl ? swiftshader : ["--disable-gpu"];
  return chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    args: ["--no-sandbox", ...gpu, "--disable-background-networking", "--disable-component-update", "--no-first-run", "--disable-sync"],
  });
}
