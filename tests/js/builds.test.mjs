// The three wasm builds of the package, each against the float64 reference: the wasm test
// suite runs in full on the relaxed build (cargo test in `make test`); here the SIMD and
// baseline builds, whose code differs only in the kernels' lanes, are held to SPEC.md's
// accuracy too, on the plane against referencePlane and on every topology against each other.
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { test } from "node:test";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import { referencePlane, top } from "./helpers.mjs";

const relaxedFlag = execFileSync("node", ["--v8-options"], { encoding: "utf8" }).includes("--experimental-wasm-relaxed-simd")
  ? ["--experimental-wasm-relaxed-simd"]
  : [];

const SIGMAS = [1e-4, 1e-3, 0.01, 0.1, 1, 10];
const N = 17;
const LINES = 60;

/** Lines of a seeded generator in the unit square, lengths up to 0.3, heights in [0, 1]. */
function randomLines(n, seed) {
  let s = seed >>> 0;
  const next = () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32);
  const p0 = [], p1 = [], uv0 = [], uv1 = [];
  for (let i = 0; i < n; i++) {
    const [u, v] = [next(), next()];
    const [du, dv] = [0.3 * (next() - 0.5), 0.3 * (next() - 0.5)];
    const [u1, v1] = [Math.min(1, Math.max(0, u + du)), Math.min(1, Math.max(0, v + dv))];
    uv0.push(u, v);
    uv1.push(u1, v1);
    p0.push(u, v, next());
    p1.push(u1, v1, next());
  }
  return { p0, p1, uv0, uv1 };
}

/** Every build's grids, from a Node process of its own (a module holds one instance). */
function grids(file, flags) {
  const script = `import { readFileSync } from "node:fs";
import * as r from ${JSON.stringify(String(pathToFileURL(join(top, "pkg", "raglines.js"))))};
r.initSync({ module: readFileSync(${JSON.stringify(join(top, "pkg", file))}) });
const { lines, sigmas, n } = JSON.parse(process.argv[1]);
const out = {};
for (const topology of ["plane", "cylinder", "torus", "sphere"]) {
  for (const sigma of sigmas) {
    if (topology !== "plane" && topology !== "sphere" && sigma > 1) continue;
    const s = new r.Surface(lines, { sigma, topology });
    const m = s.evaluateGrid(n, n);
    out[topology + " " + sigma] = { positions: Array.from(m.positions), normals: Array.from(m.normals) };
    s.free();
  }
}
console.log(JSON.stringify({ simd: r.simd, relaxed: r.relaxedSimd, out }));`;
  const input = JSON.stringify({ lines: randomLines(LINES, 7), sigmas: SIGMAS, n: N });
  return JSON.parse(execFileSync("node", [...flags, "--input-type=module", "-e", script, input], { encoding: "utf8", maxBuffer: 1 << 30 }));
}

const angle = (a, b) => {
  const dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return (Math.acos(Math.max(-1, Math.min(1, dot))) * 180) / Math.PI;
};

test("each wasm build is within SPEC.md's accuracy of the float64 reference and of the others", () => {
  const lines = randomLines(LINES, 7);
  // The endpoints' box: [0, 1]^3 at most.
  const diag = Math.sqrt(3);
  const builds = [["raglines_bg.wasm", []], ["raglines_simd_bg.wasm", []], ["raglines_relaxed_bg.wasm", relaxedFlag]].map(([file, flags]) => ({ file, ...grids(file, flags) }));
  assert.deepEqual(builds.map((b) => [b.simd, b.relaxed]), [[false, false], [true, false], [true, true]]);
  let worstReference = 0, worstPosition = 0, worstNormal = 0;
  for (const sigma of SIGMAS) {
    // The plane against the reference at every sample.
    for (const build of builds) {
      const { positions } = build.out["plane " + sigma];
      for (let j = 0; j < N; j++) {
        for (let i = 0; i < N; i++) {
          const want = referencePlane(lines, sigma, 0.5, i / (N - 1), j / (N - 1));
          const k = 3 * (j * N + i);
          const error = Math.hypot(positions[k] - want[0], positions[k + 1] - want[1], positions[k + 2] - want[2]);
          worstReference = Math.max(worstReference, error / diag);
          assert.ok(error <= 1e-5 * diag, `${build.file}, sigma ${sigma}, sample (${i}, ${j}): ${error / diag} of the diagonal from the reference`);
        }
      }
    }
  }
  // Every topology: the builds agree within twice the bound each keeps to the reference.
  for (const key of Object.keys(builds[2].out)) {
    const base = builds[2].out[key];
    for (const build of builds.slice(0, 2)) {
      const other = build.out[key];
      for (let k = 0; k < base.positions.length; k += 3) {
        const d = Math.hypot(other.positions[k] - base.positions[k], other.positions[k + 1] - base.positions[k + 1], other.positions[k + 2] - base.positions[k + 2]);
        worstPosition = Math.max(worstPosition, d / diag);
        assert.ok(d <= 2e-5 * diag, `${build.file} against the relaxed build, ${key}: positions ${d / diag} of the diagonal apart`);
        const n0 = base.normals.slice(k, k + 3), n1 = other.normals.slice(k, k + 3);
        // Where sigma is large the surface flattens to the lines' mean and the cross product
        // of its derivatives is tiny: SPEC.md holds normals only where it is not.
        if (Number(key.split(" ")[1]) <= 0.1 && Math.hypot(...n0) > 0.5 && Math.hypot(...n1) > 0.5) {
          const a = angle(n0, n1);
          worstNormal = Math.max(worstNormal, a);
          assert.ok(a <= 0.2, `${build.file} against the relaxed build, ${key}: normals ${a} degrees apart`);
        }
      }
    }
  }
  console.log(`# worst: ${worstReference.toExponential(2)} of the diagonal from the reference (plane); builds apart by ${worstPosition.toExponential(2)} (positions) and ${worstNormal.toFixed(4)} degrees (normals)`);
});
