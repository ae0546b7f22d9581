// The package's TypeScript declarations, installed from the tarball: a file that uses every
// public name compiles under --strict with lib ES2022 alone (no DOM, no Node types) and with
// the DOM, misuse is an error (the types are not `any`), and every JavaScript snippet of the
// README and docs/ type-checks against them.
import assert from "node:assert/strict";
import { readdirSync, readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { test } from "node:test";
import ts from "typescript";
import { installPackage, top } from "./helpers.mjs";

const { app } = installPackage();
const typeRoots = [join(top, "tests", "js", "node_modules", "@types")];

// The checks below are tsc's own program, diagnostics and messages, run in this process: the
// declaration files that every check reads (TypeScript's libs, the DOM's, Node's and three's
// types, the package's) are parsed once for all of them rather than by seven tsc processes.
// What is checked is the test's files and the package's declarations (skipLibCheck false for
// them); the other libraries' declarations are read, and checking them is their own business.
const parsed = new Map();
const formatHost = { getCanonicalFileName: (f) => f, getCurrentDirectory: () => app, getNewLine: () => "\n" };

/** tsc -p on a config of `files` in the app with these options; its diagnostics ("" if none). */
function check(name, files, options) {
  const config = join(app, `tsconfig.${name}.json`);
  writeFileSync(config, JSON.stringify({
    compilerOptions: { strict: true, noEmit: true, target: "ES2022", skipLibCheck: false, typeRoots, ...options },
    files,
  }));
  const parseHost = { ...ts.sys, onUnRecoverableConfigFileDiagnostic: (d) => assert.fail(ts.formatDiagnostic(d, formatHost)) };
  const command = ts.getParsedCommandLineOfConfigFile(config, {}, parseHost);
  const host = ts.createCompilerHost(command.options);
  const read = host.getSourceFile;
  // A file's parse depends on its language version and module format: both are in the key.
  // The app's own files are written anew by each test, so they are read each time.
  host.getSourceFile = (file, version, ...rest) => {
    if (file.startsWith(app) && !file.includes("node_modules")) return read.call(host, file, version, ...rest);
    const key = `${file}\0${JSON.stringify(version)}`;
    if (!parsed.has(key)) parsed.set(key, read.call(host, file, version, ...rest));
    return parsed.get(key);
  };
  const program = ts.createProgram({ rootNames: command.fileNames, options: command.options, host });
  const ours = program.getSourceFiles().filter((f) => !f.fileName.includes("/node_modules/") || f.fileName.includes("/node_modules/raglines/"));
  assert.ok(ours.some((f) => f.fileName.endsWith(".d.ts")), "the package's declarations are among the checked files");
  const diagnostics = [
    ...command.errors, ...program.getOptionsDiagnostics(), ...program.getGlobalDiagnostics(),
    ...ours.flatMap((f) => [...program.getSyntacticDiagnostics(f), ...program.getSemanticDiagnostics(f)]),
  ];
  return ts.formatDiagnostics(diagnostics, formatHost);
}

// Every public name, used as the docs say, with the optional arguments left out; the lines
// marked @ts-expect-error must fail to compile (they would not with `any`).
const everyName = `import init, {
  initSync, Surface, HeightField, InputMesh, depthLines, gridIndices, gridTileRows, readDepthImage,
  simdBuild, relaxedSimdBuild, simdSupported, relaxedSimdSupported, wasmUrl, wasmModule, simd,
  relaxedSimd, coveredTriangles, restartModule, moduleStatus,
} from "raglines";
import type {
  Coordinates, LineArrays, SurfaceOptions, HeightFieldOptions, Mesh, GridRows, MeshLineOptions,
  MeshLines, MeshTopologyReport, HeightGridOptions, DepthLineOptions, DepthLines, DistanceReport,
  ModuleSource, WasmModule, WebUrl, InstanceExports,
} from "raglines";
import initInline from "raglines/inline";
import { SurfaceWorkers } from "raglines/workers.js";
import { GpuSurface, type GpuEvaluation, type GpuMesh } from "raglines/gpu.js";

export async function all(bytes: Uint8Array, png: Uint8Array): Promise<number> {
  const exports: InstanceExports = await init();
  const buffer: ArrayBuffer = exports.memory.buffer;
  await initInline();
  initSync({ module: bytes });
  const source: ModuleSource = bytes;
  await init({ module_or_path: source });
  const url: WebUrl = wasmUrl();
  const module: WasmModule | null = wasmModule();
  const flags: boolean[] = [simd, relaxedSimd, simdSupported, relaxedSimdSupported, simdBuild(), relaxedSimdBuild()];
  const p0: Coordinates = new Float64Array([0, 0, 0]);
  const lines: LineArrays = { p0, p1: [1, 0, 1] };
  const options: SurfaceOptions = { sigma: 0.1, topology: "torus" };
  const surface = new Surface(lines, options);
  surface.sigma = 0.05;
  surface.setSmoothness({ stretch: 0.2 });
  let mesh: Mesh = surface.evaluateGrid(16, 16);
  mesh = surface.evaluateGrid(16, 16, mesh);
  const rows: GridRows = surface.evaluateGridRows(16, 16, 0, gridTileRows());
  const at: Float32Array = surface.evaluateAt([0.5], [0.5]);
  const fieldOptions: HeightFieldOptions = { sigma: 2 };
  const field = new HeightField({ p0: [0, 0, 0], p1: [10, 0, 5] }, fieldOptions);
  const heights: Float32Array = field.evaluateGrid(0, 1, 0, 1, 4, 4);
  const read = InputMesh.read(bytes);
  const named = InputMesh.read(bytes.buffer as ArrayBuffer, "scan.ply");
  const grid: HeightGridOptions = { dx: 2 };
  const terrain = InputMesh.fromHeights([0, 1, 2, 3], 2, 2);
  const image = InputMesh.fromHeightImage(png);
  const edges: MeshLineOptions = { edges: { minDihedral: 30 }, parametrization: "sphere-map" };
  const meshLines: MeshLines = read.lines();
  const sharp: MeshLines = named.lines(edges);
  const topology: MeshTopologyReport = read.topology;
  const distance: DistanceReport = surface.distanceToPoints(meshLines.vertexPositions, meshLines.vertexUv);
  const kept: Uint32Array = coveredTriangles(gridIndices(16, 16, "plane"), read.coverage(meshLines, 16, 16));
  const depth = readDepthImage(png);
  const detector: DepthLineOptions = { creaseAngle: 15 };
  const found: DepthLines = depthLines(depth.depth, depth.width, depth.height);
  const more: DepthLines = depthLines(depth.depth, depth.width, depth.height, detector);
  const status: { restarts: number; lastRestart: string | null } = moduleStatus();
  const pool = await SurfaceWorkers.create({ workers: 2 });
  await pool.setSurface(lines, options);
  const pooled: Mesh = await pool.evaluateGrid(16, 16, mesh);
  pool.terminate();
  let onGpu = 0;
  if (GpuSurface.supported()) {
    const gpu = await GpuSurface.create(lines, options);
    gpu.sigma = 0.04;
    gpu.setSmoothness({ stretch: 0.1 });
    const drawn: Mesh = await gpu.evaluateGrid(16, 16, mesh);
    const buffers: GpuMesh = await gpu.evaluateGridBuffers(16, 16);
    const last: GpuEvaluation | null = gpu.lastEvaluation;
    const backend: "gpu" | "cpu" = gpu.backend;
    onGpu = drawn.nu + buffers.positions.size + (last?.pairsGpu ?? 0) + backend.length;
    gpu.free();
  }
  // @ts-expect-error: sigma is required
  new Surface(lines, {});
  // @ts-expect-error: not a topology
  new Surface(lines, { sigma: 1, topology: "cone" });
  // @ts-expect-error: evaluateGrid returns a Mesh, not a number
  const wrong: number = surface.evaluateGrid(4, 4);
  // @ts-expect-error: lineCount is read-only
  surface.lineCount = 3;
  for (const object of [surface, field, read, named, terrain, image]) object.free();
  restartModule();
  return buffer.byteLength + String(url).length + (module ? 1 : 0) + flags.length + rows.nu + at.length +
    heights.length + grid.dx! + sharp.lineCount + topology.components.length + distance.rms + kept.length +
    found.lineCount + more.lineCount + status.restarts + pooled.nu + wrong + onGpu;
}
`;

test("every public name compiles under --strict, with lib ES2022 alone and with the DOM", () => {
  writeFileSync(join(app, "all.ts"), everyName);
  const runs = {
    "ES2022, bundler resolution": { lib: ["ES2022"], types: [], module: "ESNext", moduleResolution: "bundler" },
    "ES2022, Node resolution": { lib: ["ES2022"], types: [], module: "NodeNext", moduleResolution: "NodeNext" },
    "ES2022 + DOM": { lib: ["ES2022", "DOM"], types: [], module: "ESNext", moduleResolution: "bundler" },
    "ES2022 + Node types": { lib: ["ES2022"], types: ["node"], module: "NodeNext", moduleResolution: "NodeNext" },
  };
  for (const [name, options] of Object.entries(runs)) {
    assert.equal(check(name.replace(/\W+/g, "-"), ["all.ts"], options), "", name);
  }
});

test("the element's and the three.js helper's types compile with the DOM (and three's types)", () => {
  writeFileSync(join(app, "element.ts"), `import { RaglinesSurface, type EvaluatedDetail } from "raglines/element.js";
import { meshGeometry, surfaceGeometry } from "raglines/three.js";
import { BufferGeometry } from "three";
import init, { Surface } from "raglines";

export async function use(): Promise<number> {
  const element: RaglinesSurface = document.createElement("raglines-surface");
  element.setAttribute("sigma", "0.05");
  element.lines = { p0: [0, 0, 0], p1: [1, 1, 1] };
  element.addEventListener("evaluated", (event) => {
    const detail: EvaluatedDetail = event.detail;
    console.log(detail.mesh.nu, detail.milliseconds);
  });
  document.body.append(element);
  await init();
  const surface = new Surface({ p0: [0, 0, 0], p1: [1, 1, 1] }, { sigma: 0.1 });
  const geometry: BufferGeometry = surfaceGeometry(surface, 8, 8);
  meshGeometry(surface.evaluateGrid(8, 8), geometry);
  return (element.surface?.nu ?? 0) + (RaglinesSurface.pool === null ? 0 : 1);
}
`);
  const out = check("element", ["element.ts"], { lib: ["ES2022", "DOM"], types: [], module: "ESNext", moduleResolution: "bundler" });
  assert.equal(out, "");
});

test("misuse fails to compile: the checks above can fail", () => {
  writeFileSync(join(app, "misuse.ts"), everyName.replace("// @ts-expect-error: sigma is required\n", ""));
  const out = check("misuse", ["misuse.ts"], { lib: ["ES2022"], types: [], module: "ESNext", moduleResolution: "bundler" });
  assert.match(out, /misuse\.ts\(\d+,\d+\): error TS2345: .*sigma/s);
});

test("the declarations have no `any` in the user-facing API", () => {
  const dir = join(app, "node_modules", "raglines");
  for (const file of readdirSync(dir).filter((f) => f.endsWith(".d.ts"))) {
    const text = readFileSync(join(dir, file), "utf8").replace(/\/\*[\s\S]*?\*\/|\/\/.*$/gm, "");
    assert.doesNotMatch(text, /\bany\b/, file);
  }
});

/** The fenced JavaScript blocks of a Markdown file that import the package. */
function snippets(file) {
  const text = readFileSync(join(top, file), "utf8");
  return [...text.matchAll(/```js\n([\s\S]*?)```/g)].map((m) => m[1]).filter((code) => /from "raglines/.test(code));
}

test("every JavaScript snippet in the README and docs/ type-checks", () => {
  const files = ["README.md", ...readdirSync(join(top, "docs")).filter((f) => f.endsWith(".md")).map((f) => `docs/${f}`)];
  const written = [];
  for (const file of files) {
    snippets(file).forEach((code, k) => {
      const name = `snippet-${file.replace(/\W+/g, "-")}-${k}.mjs`;
      // Each is a module of its own, as it would be in a page or a script.
      writeFileSync(join(app, name), code.includes("export") ? code : `${code}\nexport {};\n`);
      written.push(name);
    });
  }
  assert.ok(written.length >= 4, `found ${written.length} snippets`);
  const out = check("snippets", written, {
    lib: ["ES2022", "DOM"], types: ["node"], module: "NodeNext", moduleResolution: "NodeNext", allowJs: true, checkJs: true,
  });
  assert.equal(out, "", "the snippets as tsc sees them");
});
