// Hostile inputs against the package, the same in Node and in Chromium: each kind is tried
// `repeats` times and must throw an Error whose message names the argument and the cause;
// afterwards the module must still evaluate correctly, with no instance replaced.

const lines = () => ({ p0: [0, 0, 0, 1, 0, 0, 0, 1, 1], p1: [1, 0, 0, 1, 1, 0, 1, 1, 1], uv0: [0, 0, 1, 0, 0, 1], uv1: [1, 0, 1, 1, 1, 1] });

function detached() {
  const array = new Float64Array(9);
  structuredClone(array.buffer, { transfer: [array.buffer] });
  return array;
}

/** A PNG of only a signature and a header claiming `width` x `height` 16-bit gray pixels. */
function pngHeader(width, height) {
  const bytes = new Uint8Array(33);
  bytes.set([137, 80, 78, 71, 13, 10, 26, 10, 0, 0, 0, 13, 73, 72, 68, 82]);
  const view = new DataView(bytes.buffer);
  view.setUint32(16, width);
  view.setUint32(20, height);
  bytes[24] = 16;
  return bytes;
}

/** A binary STL of one triangle whose coordinates are `value`. */
function stl(value) {
  const bytes = new Uint8Array(84 + 50);
  const view = new DataView(bytes.buffer);
  view.setUint32(80, 1, true);
  for (let k = 0; k < 9; k++) view.setFloat32(84 + 12 + 4 * k, k % 4 === 0 ? value : value / 2, true);
  return bytes;
}

/**
 * The kinds: `[name, run, expected message]`. `run(r, made)` gets the package and objects made
 * once (a surface, a height field, a freed surface).
 */
export const KINDS = [
  ["detached typed array", (r) => new r.Surface({ ...lines(), p0: detached() }, { sigma: 0.1 }), /^p0: the array's buffer is detached/],
  ["BigInt64Array", (r) => new r.Surface({ ...lines(), p0: new BigInt64Array(9) }, { sigma: 0.1 }), /^p0: BigInt64Array is not supported; use Float64Array/],
  ["BigInt element", (r) => new r.Surface({ ...lines(), p0: [0n, 0, 0, 1, 0, 0, 0, 1, 1] }, { sigma: 0.1 }), /^p0\[0\]: a BigInt; expected a number/],
  ["element getter that throws", (r) => {
    const p0 = lines().p0;
    Object.defineProperty(p0, 3, { get() { throw new Error("boom"); } });
    return new r.Surface({ ...lines(), p0 }, { sigma: 0.1 });
  }, /^p0: reading element 3 threw: boom/],
  ["Proxy that throws", (r) => new r.Surface({ ...lines(), p0: new Proxy([], { get() { throw new Error("trap"); } }) }, { sigma: 0.1 }), /^p0\.length: reading it threw: trap/],
  ["revoked Proxy", (r) => {
    const { proxy, revoke } = Proxy.revocable([], {});
    revoke();
    return new r.Surface({ ...lines(), p0: proxy }, { sigma: 0.1 });
  }, /^p0: .*revoked/],
  ["lines getter that throws", (r) => new r.Surface({ get p0() { throw new Error("no"); }, p1: lines().p1 }, { sigma: 0.1 }), /^p0: reading it threw: no/],
  ["options getter that throws", (r) => new r.Surface(lines(), { get sigma() { throw new Error("no"); } }), /^options\.sigma: reading it threw: no/],
  ["options Proxy without keys", (r) => new r.Surface(lines(), new Proxy({}, { ownKeys() { throw new Error("keys"); } })), /^options: listing its keys threw: keys/],
  ["symbol as coordinates", (r) => new r.Surface({ ...lines(), p0: Symbol("p") }, { sigma: 0.1 }), /^p0: a symbol is not accepted/],
  ["sparse array of length 2^32 - 1", (r) => new r.Surface({ p0: new Array(2 ** 32 - 1), p1: [] }, { sigma: 0.1 }), /^p0: 4294967295 elements; at most 16777216/],
  ["reuse whose set throws", (r, made) => {
    const mesh = made.surface.evaluateGrid(8, 8);
    mesh.positions.set = () => { throw new Error("set"); };
    return made.surface.evaluateGrid(8, 8, mesh);
  }, /^reuse\.positions: not a plain Float32Array/],
  ["reuse as a Proxy", (r, made) => made.surface.evaluateGrid(8, 8, { positions: new Proxy(new Float32Array(192), {}), normals: new Float32Array(192) }), /^reuse\.positions: not a plain Float32Array/],
  ["resolution as a string", (r, made) => made.surface.evaluateGrid("64", "64"), /^nu: a string; expected a number/],
  ["gridIndices with a number as topology", (r) => r.gridIndices(8, 8, 5), /^topology: a number; expected a string/],
  ["gridIndices with a huge fake string", (r) => r.gridIndices(8, 8, { length: 2 ** 30 }), /^topology: an object; expected a string/],
  ["free called on another object", (r) => r.Surface.prototype.free.call({}), /^Surface\.free: called on an object that is not a Surface/],
  ["a Surface method on a HeightField", (r, made) => r.Surface.prototype.evaluateGrid.call(made.heightField, 8, 8), /^Surface\.evaluateGrid: called on an object that is not a Surface/],
  ["use after free", (r, made) => made.freed.evaluateGrid(8, 8), /^Surface: used after free\(\)/],
  ["a getter after free", (r, made) => made.freed.sigma, /^Surface: used after free\(\)/],
  ["sigma that underflows", (r) => new r.Surface(lines(), { sigma: 1e-160 }), /^sigma: 1e-160 is outside the range these lines take, 1e-6 to/],
  ["sigma setter that underflows", (r, made) => { made.surface.sigma = 1e-160; }, /^sigma: 1e-160 is outside/],
  ["sigma too large on a torus", (r) => new r.Surface(lines(), { sigma: 1e6, topology: "torus" }), /^sigma: 1000000 is outside .* at most 10/],
  ["coordinates that overflow", (r) => new r.Surface({ ...lines(), p0: lines().p0.map((x) => x * 1e150) }, { sigma: 0.1 }), /^p0\[3\]: coordinate is 1e150, beyond the \+-1e30/],
  ["height field extents that overflow", (r) => new r.HeightField({ p0: [0, 0, 0, 1e200, 0, 0], p1: [1, 1, 1, 1e200, 1, 1] }, { sigma: 1 }), /^p0\[3\]: coordinate is 1e200, beyond/],
  ["binary STL with floats near 1e38", (r) => r.InputMesh.read(stl(1e38), "big.stl"), /coordinate is .*e37|coordinate is .*e38/],
  ["lines with no extent", (r) => new r.Surface({ p0: [0, 0, 0, 0, 0, 1], p1: [0, 0, 1, 0, 0, 2] }, { sigma: 0.1 }), /^p0, p1: the points have no extent in x/],
  ["a depth PNG of 8192 x 8192", (r) => r.readDepthImage(pngHeader(8192, 8192)), /8192 x 8192 pixels is more than the 4194304 accepted/],
  ["a height PNG over the grid limit", (r) => r.InputMesh.fromHeightImage(pngHeader(2048, 2048)), /2048 x 2048 pixels is more than the 1048576 accepted/],
  ["a depth map of 8192 x 8192", (r) => r.depthLines(new Float32Array(4), 8192, 8192), /^width: 8192 x 8192 pixels; depth maps of at most 4194304 pixels/],
  ["a file on a detached buffer", (r) => r.InputMesh.read(detached(), "x.stl"), /^bytes: the array's buffer is detached/],
  ["too many arguments", (r, made) => made.surface.evaluateAt([0], [0], [0]), /^Surface\.evaluateAt: 3 arguments; it takes at most 2/],
];

/** Kinds too large to repeat a thousand times. */
export const LARGE_KINDS = [
  ["more lines than the limit", (r) => new r.Surface({ p0: new Float64Array(3 * 4200000), p1: new Float64Array(3 * 4200000) }, { sigma: 0.1 }), /^p0: 4200000 lines; at most 4194304/],
];

/**
 * Runs every kind `repeats` times on the package `r` (already initialized); returns, per kind,
 * the number of tries, how many threw the expected Error, and the first message seen.
 */
export function runHostile(r, repeats, kinds = KINDS) {
  const made = {
    surface: new r.Surface(lines(), { sigma: 0.1 }),
    heightField: new r.HeightField({ p0: lines().p0, p1: lines().p1 }, { sigma: 0.5 }),
    freed: new r.Surface(lines(), { sigma: 0.1 }),
  };
  made.freed.free();
  const report = [];
  for (const [name, run, expected] of kinds) {
    let expectedErrors = 0;
    let first = null;
    for (let k = 0; k < repeats; k++) {
      try {
        run(r, made);
        first ??= "returned without an error";
      } catch (error) {
        const message = error instanceof Error ? error.message : `not an Error: ${String(error)}`;
        first ??= message;
        if (error instanceof Error && expected.test(message)) expectedErrors++;
      }
    }
    report.push({ name, tries: repeats, expectedErrors, first });
  }
  const sigma = made.surface.sigma;
  made.surface.free();
  made.surface.free(); // idempotent
  made.heightField[Symbol.dispose]?.();
  made.heightField.free();
  return { report, sigmaAfter: sigma };
}

/** A grid after the abuse, to compare with one from a fresh module. */
export function probeGrid(r) {
  const s = new r.Surface(lines(), { sigma: 0.1, topology: "plane" });
  const mesh = s.evaluateGrid(16, 16);
  s.free();
  return Array.from(mesh.positions);
}

/** restartModule(): old objects refuse, new ones work, and the status counts it. */
export function restartCheck(r) {
  const old = new r.Surface(lines(), { sigma: 0.1 });
  const before = r.moduleStatus().restarts;
  r.restartModule();
  let refusal = null;
  try {
    old.evaluateGrid(8, 8);
  } catch (error) {
    refusal = error.message;
  }
  old.free(); // frees nothing of the new instance, and does not throw
  const fresh = probeGrid(r);
  return { refusal, restarts: r.moduleStatus().restarts - before, fresh };
}
