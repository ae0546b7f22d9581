// The viewer's sample files, made from formulas with a seeded generator so that they are the
// same on every run: `node www/samples/make-samples.mjs` writes them next to this script. The
// builders and writers are exported for the viewer tests, which make more files the same way.
import { writeFileSync } from "node:fs";
import { deflateSync } from "node:zlib";
import { fileURLToPath } from "node:url";

// ---- a seeded generator: mulberry32 for uniforms, Box-Muller for normals -----------------

export function random(seed) {
  let s = seed >>> 0;
  const uniform = () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const normal = () => Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());
  return { uniform, normal };
}

// ---- shapes: { positions: number[] (x, y, z per vertex), faces: number[][] (0-based) } --------

/**
 * A knee-like tube along z: radius 1 with a bulge at mid height (the condyles) that is wider
 * across x than across y, `around` vertices per ring, `rows` rings from z = 0 to `length`,
 * radial noise of `noise` (standard deviation, data units). Open at both ends; triangles.
 * Undirected edges: around * rows (rings) + 2 * around * (rows - 1) (along and diagonal).
 */
export function kneeTube({ around = 48, rows = 32, length = 4, noise = 0.02, seed = 7 } = {}) {
  const { normal } = random(seed);
  const positions = [], clean = [], faces = [];
  for (let j = 0; j < rows; j++) {
    const t = j / (rows - 1);
    const bulge = Math.exp(-(((t - 0.5) / 0.16) ** 2));
    for (let i = 0; i < around; i++) {
      const a = (2 * Math.PI * i) / around;
      const r = 1 + bulge * (0.3 + 0.12 * Math.cos(2 * a));
      const e = noise * normal();
      clean.push(r * Math.cos(a), r * Math.sin(a), t * length);
      positions.push((r + e) * Math.cos(a), (r + e) * Math.sin(a), t * length);
    }
  }
  for (let j = 0; j + 1 < rows; j++) {
    for (let i = 0; i < around; i++) {
      const a = j * around + i, b = j * around + ((i + 1) % around);
      faces.push([a, b, b + around], [a, b + around, a + around]);
    }
  }
  return { positions, clean, faces };
}

/**
 * Terrain heights on an n x n grid over [0, 1]^2, in [0, 1]: a slope, a sharp ridge (a crease,
 * not smoothed) that wanders in x along y, and noise of standard deviation `noise`.
 * Row-major with y outer, as InputMesh.fromHeights takes it.
 */
export function ridgeHeights({ n = 49, noise = 0.006, seed = 11 } = {}) {
  const { normal } = random(seed);
  const heights = new Float64Array(n * n);
  for (let j = 0; j < n; j++) {
    const y = j / (n - 1);
    const crest = 0.45 + 0.12 * Math.sin(1.5 * Math.PI * y);
    for (let i = 0; i < n; i++) {
      const x = i / (n - 1);
      const h = 0.12 + 0.15 * y + 0.55 * Math.max(0, 1 - 3.2 * Math.abs(x - crest)) + noise * normal();
      heights[j * n + i] = Math.min(1, Math.max(0, h));
    }
  }
  return { heights, width: n, height: n };
}

/** Undirected edges of a height grid split into two triangles per cell. */
export const gridEdgeCount = (nx, ny) => (nx - 1) * ny + nx * (ny - 1) + (nx - 1) * (ny - 1);

/**
 * A closed bumpy sphere: an icosahedron subdivided `levels` times (10 * 4^levels + 2 vertices,
 * 20 * 4^levels triangles, 30 * 4^levels edges), radius 1 + bumps around and along the axis.
 */
export function bumpySphere({ levels = 3, noise = 0, seed = 5 } = {}) {
  const { normal } = random(seed);
  const g = (1 + Math.sqrt(5)) / 2;
  let vertices = [[-1, g, 0], [1, g, 0], [-1, -g, 0], [1, -g, 0], [0, -1, g], [0, 1, g], [0, -1, -g], [0, 1, -g], [g, 0, -1], [g, 0, 1], [-g, 0, -1], [-g, 0, 1]];
  let faces = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
    [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]];
  const unit = (p) => { const l = Math.hypot(...p); return p.map((x) => x / l); };
  vertices = vertices.map(unit);
  for (let level = 0; level < levels; level++) {
    const middle = new Map();
    const mid = (a, b) => {
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      if (!middle.has(key)) {
        middle.set(key, vertices.length);
        vertices.push(unit(vertices[a].map((x, c) => x + vertices[b][c])));
      }
      return middle.get(key);
    };
    faces = faces.flatMap(([a, b, c]) => {
      const ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      return [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]];
    });
  }
  const positions = [];
  for (const [x, y, z] of vertices) {
    const r = 1 + 0.1 * Math.cos(5 * Math.atan2(y, x)) * (1 - z * z) + 0.08 * z * z * z + noise * normal();
    positions.push(r * x, r * y, r * z);
  }
  return { positions, faces };
}

/**
 * A synthetic depth map of boxes (width x height pixels, depth in [0, 1], larger is farther):
 * a floor receding towards the top of the image, a box standing on it seen from the front
 * with one side face visible (a crease), and a smaller box in front (depth discontinuities).
 */
export function boxesDepth({ width = 128, height = 96 } = {}) {
  const depth = new Float64Array(width * height);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      let d = 0.95 - 0.45 * (y / (height - 1)); // the floor: nearer at the bottom row
      // the big box: front face at depth 0.45, its right side receding from 0.45 to 0.6
      if (y >= 14 && y < 62 && x >= 18 && x < 66) d = 0.45;
      else if (y >= 14 && y < 62 && x >= 66 && x < 80) d = 0.45 + (0.15 * (x - 66)) / 14;
      // the small box, nearer still
      if (y >= 44 && y < 80 && x >= 84 && x < 116) d = 0.3;
      depth[y * width + x] = d;
    }
  }
  return { depth, width, height };
}

/** Every undirected edge of a face list once, as "a,b" keys with a < b. */
export function edgeKeys(faces) {
  const keys = new Set();
  for (const face of faces) {
    for (let k = 0; k < face.length; k++) {
      const a = face[k], b = face[(k + 1) % face.length];
      keys.add(a < b ? `${a},${b}` : `${b},${a}`);
    }
  }
  return keys;
}

// ---- writers ----------------------------------------------------------------------------

const num = (x) => String(Number(x.toFixed(5)));

/** Wavefront OBJ: v lines, then 1-based f lines. */
export function toObj({ positions, faces }, comment = "raglines sample") {
  const out = [`# ${comment}`];
  for (let v = 0; v < positions.length; v += 3) out.push(`v ${num(positions[v])} ${num(positions[v + 1])} ${num(positions[v + 2])}`);
  for (const f of faces) out.push(`f ${f.map((k) => k + 1).join(" ")}`);
  return Buffer.from(out.join("\n") + "\n");
}

/** OFF: a header, the vertices, then faces as "n a b c". */
export function toOff({ positions, faces }) {
  const out = ["OFF", `${positions.length / 3} ${faces.length} 0`];
  for (let v = 0; v < positions.length; v += 3) out.push(`${num(positions[v])} ${num(positions[v + 1])} ${num(positions[v + 2])}`);
  for (const f of faces) out.push(`${f.length} ${f.join(" ")}`);
  return Buffer.from(out.join("\n") + "\n");
}

/** PLY, ASCII or binary little-endian: float x, y, z; faces as uchar count, int indices. */
export function toPly({ positions, faces }, { binary = false } = {}) {
  const n = positions.length / 3;
  const header = [
    "ply", `format ${binary ? "binary_little_endian" : "ascii"} 1.0`, "comment raglines sample",
    `element vertex ${n}`, "property float x", "property float y", "property float z",
    `element face ${faces.length}`, "property list uchar int vertex_indices", "end_header", "",
  ].join("\n");
  if (!binary) {
    const rows = [];
    for (let v = 0; v < positions.length; v += 3) rows.push(`${num(positions[v])} ${num(positions[v + 1])} ${num(positions[v + 2])}`);
    for (const f of faces) rows.push(`${f.length} ${f.join(" ")}`);
    return Buffer.from(header + rows.join("\n") + "\n");
  }
  const size = 12 * n + faces.reduce((s, f) => s + 1 + 4 * f.length, 0);
  const body = Buffer.alloc(size);
  let o = 0;
  for (const x of positions) o = body.writeFloatLE(x, o);
  for (const f of faces) {
    o = body.writeUInt8(f.length, o);
    for (const k of f) o = body.writeInt32LE(k, o);
  }
  return Buffer.concat([Buffer.from(header), body]);
}

/** Binary STL: every triangle with its own three corners (readers weld equal positions). */
export function toStl({ positions, faces }, header = "raglines sample") {
  const triangles = faces.flatMap((f) => f.slice(1, -1).map((_, k) => [f[0], f[k + 1], f[k + 2]]));
  const out = Buffer.alloc(84 + 50 * triangles.length);
  out.write(header.slice(0, 80), 0, "latin1");
  out.writeUInt32LE(triangles.length, 80);
  let o = 84;
  const p = (k, c) => positions[3 * k + c];
  for (const [a, b, c] of triangles) {
    const u = [0, 1, 2].map((i) => p(b, i) - p(a, i)), v = [0, 1, 2].map((i) => p(c, i) - p(a, i));
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    const l = Math.hypot(...n) || 1;
    for (const x of n) o = out.writeFloatLE(x / l, o);
    for (const k of [a, b, c]) for (let i = 0; i < 3; i++) o = out.writeFloatLE(p(k, i), o);
    o = out.writeUInt16LE(0, o);
  }
  return out;
}

const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}
function chunk(type, data) {
  const head = Buffer.alloc(8);
  head.writeUInt32BE(data.length, 0);
  head.write(type, 4, "latin1");
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(Buffer.concat([head.subarray(4), data])), 0);
  return Buffer.concat([head, data, crc]);
}

/** A grayscale PNG of `values` in [0, 1] (row-major, top row first), 16 or 8 bits a sample. */
export function toPng(values, width, height, { bits = 16 } = {}) {
  const top = bits === 16 ? 65535 : 255, bytes = bits / 8;
  const raw = Buffer.alloc(height * (1 + width * bytes));
  for (let y = 0; y < height; y++) {
    const row = y * (1 + width * bytes); // filter byte 0 (none), then the samples, big-endian
    for (let x = 0; x < width; x++) {
      const s = Math.round(Math.min(1, Math.max(0, values[y * width + x])) * top);
      if (bits === 16) raw.writeUInt16BE(s, row + 1 + 2 * x);
      else raw[row + 1 + x] = s;
    }
  }
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0);
  ihdr.writeUInt32BE(height, 4);
  ihdr[8] = bits; // bit depth; colour type 0 (grayscale), deflate, adaptive filters, no interlace
  return Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
    chunk("IHDR", ihdr), chunk("IDAT", deflateSync(raw, { level: 9 })), chunk("IEND", Buffer.alloc(0)),
  ]);
}

// ---- the committed samples ----------------------------------------------------------------

/** File name -> bytes of every sample the viewer lists (www/samples.js describes them). */
export function samples() {
  const ridge = ridgeHeights();
  const boxes = boxesDepth();
  return {
    "knee-tube.obj": toObj(kneeTube(), "a knee-like noisy tube: 48 x 32 vertices, radial noise 0.02"),
    "ridge.png": toPng(ridge.heights, ridge.width, ridge.height),
    "bumpy-sphere.stl": toStl(bumpySphere(), "raglines sample: a closed bumpy sphere, 642 vertices"),
    "boxes-depth.png": toPng(boxes.depth, boxes.width, boxes.height),
  };
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  for (const [name, bytes] of Object.entries(samples())) {
    writeFileSync(new URL(name, import.meta.url), bytes);
    console.log(`${name}: ${bytes.length} bytes`);
  }
}
