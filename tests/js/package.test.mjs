// The built npm package, installed from its tarball into an empty folder, used from Node.
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import { test } from "node:test";
import { installPackage, readmeBlocks, referencePlane, table1, top } from "./helpers.mjs";

const { app, files } = installPackage();
const run = (code, flags = []) => {
  const file = join(app, `script-${Math.random().toString(36).slice(2)}.mjs`);
  writeFileSync(file, code);
  return execFileSync("node", [...flags, file], { cwd: app, encoding: "utf8" });
};
const init = `import { readFileSync } from "node:fs";
import { initSync, Surface, HeightField } from "raglines";
initSync({ module: readFileSync(new URL(import.meta.resolve("raglines/raglines_bg.wasm"))) });
`;

// Node 20's V8 runs relaxed SIMD only behind a flag; newer ones have it on.
const relaxedFlag = execFileSync("node", ["--v8-options"], { encoding: "utf8" }).includes("--experimental-wasm-relaxed-simd")
  ? ["--experimental-wasm-relaxed-simd"]
  : [];

test("the three builds load in Node and say which they are", () => {
  const load = (file, flags = []) => JSON.parse(run(`import { readFileSync } from "node:fs";
import * as raglines from "raglines";
const before = [raglines.simd, raglines.relaxedSimd];
raglines.initSync({ module: readFileSync(new URL(import.meta.resolve("raglines/${file}"))) });
const s = new raglines.Surface({ p0: [0, 0, 0], p1: [1, 0, 1] }, { sigma: 0.1, bounds: [0, 1, -1, 1] });
console.log(JSON.stringify({ before, simd: raglines.simd, relaxed: raglines.relaxedSimd, at: [...s.evaluateAt([0.25], [0.5])],
  supported: [raglines.simdSupported, raglines.relaxedSimdSupported], url: String(raglines.wasmUrl()) }));`, flags));
  const builds = [["raglines_bg.wasm", false, false], ["raglines_simd_bg.wasm", true, false], ["raglines_relaxed_bg.wasm", true, true, relaxedFlag]];
  for (const [file, simd, relaxed, flags] of builds) {
    const r = load(file, flags);
    assert.deepEqual([r.before, r.simd, r.relaxed], [[false, false], simd, relaxed], file);
    assert.ok(Math.abs(r.at[0] - 0.25) < 1e-6 && Math.abs(r.at[2] - 0.25) < 1e-6, `${file}: ${r.at}`);
    assert.equal(r.supported[0], true);
    // init() would load the fastest build the engine validates.
    assert.match(r.url, r.supported[1] ? /raglines_relaxed_bg\.wasm$/ : /raglines_simd_bg\.wasm$/);
    // Where the flag exists, relaxed SIMD is off without it and on with it.
    if (relaxedFlag.length > 0) assert.equal(r.supported[1], Boolean(flags), `${file}: relaxed SIMD supported`);
  }
});

test("the package manifest is complete and matches Cargo.toml", () => {
  const manifest = JSON.parse(readFileSync(join(app, "node_modules", "raglines", "package.json"), "utf8"));
  const version = /^version = "(.*)"/m.exec(readFileSync(join(top, "Cargo.toml"), "utf8"))[1];
  assert.equal(manifest.name, "raglines");
  assert.equal(manifest.version, version);
  assert.equal(manifest.type, "module");
  assert.equal(manifest.exports["."].types, "./raglines.d.ts");
  assert.deepEqual(manifest.sideEffects, ["./element.js", "./node.js", "./raglines.cjs"], "the files that do something on import");
  assert.deepEqual([...files].sort(), [...manifest.files, "package.json"].sort());
  const entry = readFileSync(join(app, "node_modules", "raglines", "raglines.d.ts"), "utf8");
  assert.deepEqual(manifest.repository?.type, "git");
  for (const entry of ["./inline", "./workers.js", "./worker.js", "./gpu.js", "./package.json"]) assert.ok(manifest.exports[entry], entry);
  for (const piece of ["Surface,", "} from \"./raglines_glue.js\"", "export let simd: boolean", "export let relaxedSimd: boolean", "export default function init"]) {
    assert.ok(entry.includes(piece), `raglines.d.ts lacks ${piece}`);
  }
  const types = readFileSync(join(app, "node_modules", "raglines", "raglines_glue.d.ts"), "utf8");
  for (const piece of ["export class Surface", "export class HeightField", 'evaluateGrid(nu: number, nv: number, reuse?: Pick<Mesh, "positions" | "normals"> | null): Mesh', "export interface SurfaceOptions", "lineCount", "free(): void"]) {
    assert.ok(types.includes(piece), `raglines.d.ts lacks ${piece}`);
  }
});

test("Node: await init() with no argument loads the build this Node runs", () => {
  const out = JSON.parse(run(`import init, { Surface, simd, wasmModule, wasmUrl } from "raglines";
const exports = await init();
const again = await init();
const s = new Surface({ p0: [0, 0, 0], p1: [1, 0, 1] }, { sigma: 0.1, bounds: [0, 1, -1, 1] });
console.log(JSON.stringify({ simd, at: [...s.evaluateAt([0.25], [0.5])], memory: exports.memory.buffer.byteLength > 0,
  same: again.memory === exports.memory, module: wasmModule() instanceof WebAssembly.Module, url: String(wasmUrl()) }));`));
  assert.deepEqual([out.simd, out.memory, out.same, out.module], [true, true, true, true]);
  assert.ok(Math.abs(out.at[0] - 0.25) < 1e-6 && Math.abs(out.at[2] - 0.25) < 1e-6, `${out.at}`);
  assert.match(out.url, /^file:.*raglines_(relaxed|simd)_bg\.wasm$/);
});

test("Node: require() gives the package where Node can, or says what to write", () => {
  const script = join(app, "required.cjs");
  writeFileSync(script, `try {
  const { default: init, Surface } = require("raglines");
  init().then(() => console.log(JSON.stringify({ loaded: new Surface({ p0: [0, 0, 0], p1: [1, 1, 1] }, { sigma: 0.1 }).lineCount })));
} catch (error) { console.log(JSON.stringify({ message: error.message })); }`);
  const out = JSON.parse(execFileSync("node", [script], { cwd: app, encoding: "utf8" }));
  if (out.message !== undefined) assert.match(out.message, /ES module.*await import\("raglines"\)/s);
  else assert.equal(out.loaded, 1);
  // Where require(esm) is off, the message; Node 20.19 and later have it on, unless told not to.
  if (process.allowedNodeEnvironmentFlags.has("--no-experimental-require-module")) {
    const off = JSON.parse(execFileSync("node", ["--no-experimental-require-module", script], { cwd: app, encoding: "utf8" }));
    assert.match(off.message, /ES module.*await import\("raglines"\)/s);
  }
});

test("Node: a missing or wrong wasm file is an Error naming the URL", () => {
  const out = JSON.parse(run(`import init from "raglines";
const messages = [];
for (const source of [new URL("file:///nonexistent/raglines.wasm"), new TextEncoder().encode("<!DOCTYPE html>"), 42]) {
  try { await init({ module_or_path: source }); messages.push(null); } catch (e) { messages.push(e.message); }
}
console.log(JSON.stringify(messages));`));
  assert.match(out[0], /nonexistent\/raglines\.wasm/);
  assert.match(out[1], /not a wasm file \(it starts with "<!DOCTYPE html>"\)/);
  assert.match(out[2], /module_or_path: expected a URL/);
});

test("Table 1 evaluates in Node to the float64 reference", () => {
  const t = table1();
  const out = run(`${init}
const t = ${JSON.stringify(t)};
const s = new Surface({ p0: new Float32Array(t.p0), p1: t.p1 }, { sigma: 0.05 });
const mesh = s.evaluateGrid(9, 7);
const at = s.evaluateAt([0.5, 0.1, 0.77], [0.5, 0.9, 0.3]);
s.sigma = 0.02;
const sharper = s.evaluateAt([0.5], [0.5]);
console.log(JSON.stringify({ n: s.lineCount, positions: [...mesh.positions], normals: mesh.normals.length, indices: mesh.indices.length, nu: mesh.nu, nv: mesh.nv, at: [...at], sharper: [...sharper] }));
s.free();`);
  const r = JSON.parse(out);
  assert.equal(r.n, 7);
  assert.deepEqual([r.nu, r.nv, r.normals, r.indices], [9, 7, 3 * 63, 6 * 8 * 6]);
  const tol = 1e-5 * t.diagonal;
  const check = (got, u, v, sigma) => {
    const want = referencePlane(t, sigma, 0.5, u, v);
    for (let c = 0; c < 3; c++) assert.ok(Math.abs(got[c] - want[c]) <= tol, `(${u}, ${v}) sigma ${sigma}: ${got} vs ${want}`);
  };
  for (let j = 0; j < 7; j++) for (let i = 0; i < 9; i++) check(r.positions.slice(3 * (j * 9 + i)), i / 8, j / 6, 0.05);
  [[0.5, 0.5], [0.1, 0.9], [0.77, 0.3]].forEach(([u, v], k) => check(r.at.slice(3 * k), u, v, 0.05));
  check(r.sharper, 0.5, 0.5, 0.02);
});

test("bad input throws an Error naming the argument, and the module keeps working", () => {
  const out = run(`${init}
const p0 = [0, 0, 0, 1, 0, 1], p1 = [1, 1, 0, 0, 1, 1];
const messages = [];
const attempt = (f) => { try { f(); messages.push(null); } catch (e) { messages.push([e instanceof Error, e.message]); } };
attempt(() => new Surface({ p0, p1: [1, 2, 3] }, { sigma: 0.1 }));
attempt(() => new Surface({ p0: [], p1: [] }, { sigma: 0.1 }));
attempt(() => new Surface({ p0: [0, NaN, 0, 1, 0, 1], p1 }, { sigma: 0.1 }));
attempt(() => new Surface({ p0, p1 }, { sigma: 0 }));
attempt(() => new Surface({ p0, p1 }, { sigma: 0.1, topology: "cone" }));
const s = new Surface({ p0, p1 }, { sigma: 0.1 });
const before = [...s.evaluateAt([0.3], [0.6])];
attempt(() => s.evaluateGrid(1, 10));
attempt(() => s.evaluateGrid(10, 99999));
attempt(() => { s.sigma = -1; });
attempt(() => new HeightField({ p0, p1 }, {}));
console.log(JSON.stringify({ messages, same: JSON.stringify(before) === JSON.stringify([...s.evaluateAt([0.3], [0.6])]), sigma: s.sigma }));`);
  const r = JSON.parse(out);
  const expected = [["p1", "does not match p0"], ["N = 0"], ["p0[1]", "NaN"], ["sigma", "> 0"], ["topology", "cone", "sphere"], ["nu", "from 2 to 4096"], ["nv", "99999"], ["sigma", "-1"], ["options.sigma", "required"]];
  assert.equal(r.messages.length, expected.length);
  r.messages.forEach((m, k) => {
    assert.ok(m, `case ${k} did not throw`);
    assert.equal(m[0], true, `case ${k} threw a non-Error`);
    for (const word of expected[k]) assert.ok(m[1].includes(word), `case ${k}: ${m[1]} lacks ${word}`);
  });
  assert.equal(r.same, true);
  assert.equal(r.sigma, 0.1);
});

test("the README's Node example works as written", () => {
  const node = readmeBlocks("js").find((b) => b.includes("new HeightField"));
  assert.ok(node, "README has a Node example");
  assert.match(run(node), /Float32Array\(1\) \[ 2\.5 \]/);
});

test("the README's mesh example works as written", () => {
  const example = readmeBlocks("js").find((b) => b.includes("InputMesh.read"));
  assert.ok(example, "README has a mesh example");
  const out = run(example);
  const match = /^planar 7 lines; rms (\S+)$/m.exec(out);
  assert.ok(match, out);
  // The tent's vertices are its lines' endpoints: at sigma 0.05 the surface passes near them.
  const rms = Number(match[1]);
  assert.ok(rms >= 0 && rms < 0.05, out);
});

test("an open mesh's grid is trimmed to the triangles on its data", () => {
  // A triangular sheet of z = x^2 - y^2: its "disk" map lays it flat, an obtuse triangle
  // (sides about 1.48, 1.48 and 2.45 in 3-D) with its long side along u, so it covers about
  // a sixth of the unit square and most of the grid is off the data.
  const out = JSON.parse(run(`${init}import { InputMesh, coveredTriangles } from "raglines";
const n = 12, v = [], f = [];
const id = (i, j) => j * (n + 1) + i + 1;
for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) { const x = i / n, y = j / n; v.push(\`v \${x} \${y} \${x * x - y * y}\`); }
for (let j = 0; j < n; j++) for (let i = 0; i + j < n; i++) {
  f.push(\`f \${id(i, j)} \${id(i + 1, j)} \${id(i, j + 1)}\`);
  if (i + j + 1 < n) f.push(\`f \${id(i + 1, j)} \${id(i + 1, j + 1)} \${id(i, j + 1)}\`);
}
const mesh = InputMesh.read(new TextEncoder().encode(v.concat(f).join("\\n")), "sheet.obj");
const lines = mesh.lines({ parametrization: "disk" });
const surface = new Surface(lines, { topology: lines.topology, sigma: 0.02 });
const grid = surface.evaluateGrid(40, 40);
const coverage = mesh.coverage(lines, 40, 40);
const kept = coveredTriangles(grid.indices, coverage);
const covered = coverage.reduce((a, b) => a + b, 0);
console.log(JSON.stringify({ name: lines.parametrization, folded: lines.quality.foldedFaces, topology: mesh.topology.description,
  all: grid.indices.length / 3, kept: kept.length / 3, covered, corners: [0, 39, 1560, 1599].map((k) => coverage[k]),
  small: [...coveredTriangles(new Uint32Array([0, 1, 2, 1, 2, 3]), new Uint8Array([1, 1, 1, 0]))] }));`));
  assert.equal(out.name, "disk");
  assert.equal(out.folded, 0);
  assert.match(out.topology, /disk/);
  assert.ok(out.corners.includes(0), `corners ${out.corners}`);
  // A sixth of the square, plus a grid step along the triangle's rim.
  assert.ok(out.covered > 0.15 * 1600 && out.covered < 0.45 * 1600, `${out.covered} of 1600 samples covered`);
  assert.ok(out.kept > 0.1 * out.all && out.kept < 0.45 * out.all, `${out.kept} of ${out.all} triangles kept`);
  assert.deepEqual(out.small, [0, 1, 2]);
});

test("Node: raglines/inline loads the SIMD build it carries, with no file beside it", () => {
  const out = JSON.parse(run(`import init, { Surface, simd, relaxedSimd, wasmModule } from "raglines/inline";
await init();
const s = new Surface({ p0: [0, 0, 0], p1: [1, 1, 1] }, { sigma: 0.1 });
console.log(JSON.stringify({ simd, relaxedSimd, n: s.lineCount, module: wasmModule() instanceof WebAssembly.Module }));`));
  assert.deepEqual(out, { simd: true, relaxedSimd: false, n: 1, module: true });
});

test("the guard's argument table covers every method and function of the bindings, with their arity", async () => {
  const dir = join(app, "node_modules", "raglines");
  const { ARGUMENTS } = await import(pathToFileURL(join(dir, "guard.js")));
  const glue = await import(pathToFileURL(join(dir, "raglines_glue.js")));
  const missing = [];
  const compare = (label, fn, spec) => {
    if (!spec) missing.push(`${label}: no entry`);
    else if (typeof spec === "string") return; // not constructible; the entry says what to call
    else if (spec.length !== fn.length) missing.push(`${label}: ${spec.length} arguments in the table, ${fn.length} in the glue`);
  };
  for (const name of ["Surface", "HeightField", "InputMesh"]) {
    const Class = glue[name];
    const table = ARGUMENTS[name];
    for (const key of Object.getOwnPropertyNames(Class.prototype)) {
      const { value } = Object.getOwnPropertyDescriptor(Class.prototype, key);
      if (typeof value !== "function" || key === "free" || key.startsWith("__")) continue;
      compare(`${name}.${key}`, value, Object.hasOwn(table, key) ? table[key] : undefined);
    }
    for (const key of Object.getOwnPropertyNames(Class)) {
      if (typeof Class[key] !== "function" || key.startsWith("__")) continue;
      compare(`${name}.${key}`, Class[key], table[key]);
    }
  }
  for (const [key, fn] of Object.entries(glue)) {
    if (typeof fn !== "function" || /^[A-Z]/.test(key) || key.startsWith("__") || key === "default" || key === "initSync" || fn.length === 0) continue;
    compare(key, fn, ARGUMENTS[key]);
  }
  assert.deepEqual(missing, []);
  const refused = JSON.parse(run(`${init}import { InputMesh } from "raglines";
try { new InputMesh(); console.log("null"); } catch (e) { console.log(JSON.stringify([e.constructor.name, e.message])); }`));
  assert.deepEqual(refused, ["TypeError", "new InputMesh: an InputMesh is made by InputMesh.read, InputMesh.fromHeights or InputMesh.fromHeightImage"]);
});
