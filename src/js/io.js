// Line files in, meshes and lines out. Pure functions (no DOM), so Node can test them too.
//
// The package's JSON line format (the fixtures in tests/fixtures/ are examples):
//   { "lines": [ { "p0": [x, y, z], "p1": [x, y, z], "uv0": [u, v], "uv1": [u, v] }, ... ] }
//   { "points": [ { "p": [x, y, z], "uv": [u, v] }, ... ], "edges": [ [a, b], ... ] }   (1-based)
// with optional "topology" ("plane" | "cylinder" | "torus"), "sigmas"
// ({ "parametric": [uv units...], "height_field": [data units...] }), "stretch", "name",
// "description". uv is optional but then missing everywhere: u, v come from x, y.
// CSV: one line per row, x1,y1,z1,x2,y2,z2 or x1,y1,z1,x2,y2,z2,u1,v1,u2,v2; a header row,
// blank rows and rows starting with # are skipped.

const TOPOLOGIES = ["plane", "cylinder", "torus"];

/** A parsed line set: flat Float64Arrays, and what the file says about itself. */
export class LineData {
  constructor({ p0, p1, uv0 = null, uv1 = null, topology = "plane", sigmas = {}, stretch = null, name = "lines", description = "" }) {
    Object.assign(this, { p0, p1, uv0, uv1, topology, sigmas, stretch, name, description });
    this.count = p0.length / 3;
    [this.min, this.max] = boundingBox(p0, p1);
  }

  get hasUV() {
    return this.uv0 !== null;
  }

  /** What the package's constructors take. */
  arrays() {
    return this.hasUV ? { p0: this.p0, p1: this.p1, uv0: this.uv0, uv1: this.uv1 } : { p0: this.p0, p1: this.p1 };
  }

  /** [xmin, xmax, ymin, ymax] of the endpoints: the height field's domain. */
  get bounds() {
    return [this.min[0], this.max[0], this.min[1], this.max[1]];
  }

  /** The larger side of the xy bounding box: the height field's unit of sigma. */
  get size() {
    return Math.max(this.max[0] - this.min[0], this.max[1] - this.min[1]) || 1;
  }

  get diagonal() {
    return Math.hypot(...this.max.map((h, c) => h - this.min[c])) || 1;
  }
}

/** The [min, max] corners of the bounding box of the x, y, z triples in `arrays`. */
export function boundingBox(...arrays) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const p of arrays) {
    for (let k = 0; k < p.length; k++) {
      const c = k % 3;
      if (p[k] < lo[c]) lo[c] = p[k];
      if (p[k] > hi[c]) hi[c] = p[k];
    }
  }
  return [lo, hi];
}

function fail(message) {
  throw new Error(message);
}

function vector(value, n, where) {
  if (!Array.isArray(value) || value.length !== n) fail(`${where}: expected ${n} numbers, got ${JSON.stringify(value)?.slice(0, 60)}`);
  value.forEach((x, c) => {
    if (typeof x !== "number" || !Number.isFinite(x)) fail(`${where}[${c}]: not a finite number (${JSON.stringify(x)})`);
  });
  return value;
}

/** Parses a JSON or CSV line file; throws an Error naming the file and the problem. */
export function parseLineFile(text, fileName = "file") {
  const trimmed = text.replace(/^\uFEFF/, "").trim();
  if (!trimmed) fail(`${fileName}: the file is empty`);
  const isJson = /\.json$/i.test(fileName) || trimmed[0] === "{" || trimmed[0] === "[";
  try {
    return isJson ? parseJsonLines(trimmed, fileName) : parseCsvLines(trimmed, fileName);
  } catch (error) {
    const message = String(error?.message ?? error);
    throw new Error(message.startsWith(fileName) ? message : `${fileName}: ${message}`);
  }
}

export function parseJsonLines(text, fileName = "lines.json") {
  let doc;
  try {
    doc = JSON.parse(text);
  } catch (error) {
    fail(`not valid JSON (${error.message})`);
  }
  if (Array.isArray(doc)) doc = { lines: doc };
  if (!doc || typeof doc !== "object") fail("expected an object with \"lines\" or \"points\" and \"edges\"");
  const p0 = [], p1 = [], uv0 = [], uv1 = [];
  let withUV = null;
  const addUV = (a, b, where) => {
    const has = a !== undefined || b !== undefined;
    if (withUV === null) withUV = has;
    if (has !== withUV) fail(`${where}: uv given for some lines and not for others (give it for all or none)`);
    if (has) {
      uv0.push(...vector(a, 2, `${where}.uv0`));
      uv1.push(...vector(b, 2, `${where}.uv1`));
    }
  };
  if (Array.isArray(doc.lines)) {
    doc.lines.forEach((line, i) => {
      const where = `lines[${i}]`;
      if (!line || typeof line !== "object") fail(`${where}: expected { "p0": [x, y, z], "p1": [x, y, z] }`);
      p0.push(...vector(line.p0, 3, `${where}.p0`));
      p1.push(...vector(line.p1, 3, `${where}.p1`));
      addUV(line.uv0, line.uv1, where);
    });
  } else if (Array.isArray(doc.points) && Array.isArray(doc.edges)) {
    doc.points.forEach((point, i) => {
      if (!point || typeof point !== "object") fail(`points[${i}]: expected { "p": [x, y, z], "uv": [u, v] }`);
      vector(point.p, 3, `points[${i}].p`);
      if (point.uv !== undefined) vector(point.uv, 2, `points[${i}].uv`);
    });
    doc.edges.forEach((edge, i) => {
      const where = `edges[${i}]`;
      if (!Array.isArray(edge) || edge.length !== 2) fail(`${where}: expected [a, b], two 1-based point numbers`);
      const [a, b] = edge.map((k) => {
        if (!Number.isInteger(k) || k < 1 || k > doc.points.length) fail(`${where}: point ${JSON.stringify(k)} is not from 1 to ${doc.points.length} (edges are 1-based)`);
        return doc.points[k - 1];
      });
      p0.push(...a.p);
      p1.push(...b.p);
      addUV(a.uv, b.uv, where);
    });
  } else if (Array.isArray(doc.p0) && Array.isArray(doc.p1)) {
    // Flat arrays, as the package's constructors take them.
    for (const key of ["p0", "p1", "uv0", "uv1"]) {
      if (doc[key] === undefined) continue;
      doc[key].forEach((x, k) => {
        if (typeof x !== "number" || !Number.isFinite(x)) fail(`${key}[${k}]: not a finite number`);
      });
    }
    p0.push(...doc.p0);
    p1.push(...doc.p1);
    if (doc.uv0 !== undefined || doc.uv1 !== undefined) {
      withUV = true;
      uv0.push(...(doc.uv0 ?? []));
      uv1.push(...(doc.uv1 ?? []));
    }
  } else {
    fail("expected \"lines\": [{ \"p0\", \"p1\", \"uv0\"?, \"uv1\"? }], or \"points\" and \"edges\"");
  }
  if (p0.length === 0) fail("no lines");
  const topology = doc.topology ?? "plane";
  if (!TOPOLOGIES.includes(topology)) fail(`topology: "${topology}" is not one of ${TOPOLOGIES.join(", ")}`);
  const sigmas = {};
  if (doc.sigmas !== undefined) {
    for (const [key, list] of Object.entries(doc.sigmas)) {
      if (!Array.isArray(list) || !list.every((s) => typeof s === "number" && s > 0 && Number.isFinite(s))) {
        fail(`sigmas.${key}: expected a list of positive numbers`);
      }
      sigmas[key] = list;
    }
  }
  const stretch = typeof doc.stretch === "number" && doc.stretch >= 0 ? doc.stretch : null;
  return new LineData({
    p0: Float64Array.from(p0), p1: Float64Array.from(p1),
    uv0: withUV ? Float64Array.from(uv0) : null, uv1: withUV ? Float64Array.from(uv1) : null,
    topology, sigmas, stretch,
    name: typeof doc.name === "string" ? doc.name : fileName.replace(/\.[^.]*$/, ""),
    description: typeof doc.description === "string" ? doc.description : "",
  });
}

export function parseCsvLines(text, fileName = "lines.csv") {
  const p0 = [], p1 = [], uv0 = [], uv1 = [];
  let columns = null;
  const rows = text.split(/\r?\n/);
  rows.forEach((row, r) => {
    const line = row.trim();
    if (!line || line.startsWith("#")) return;
    const cells = line.split(/\s*[,;\t]\s*|\s+/).filter((c) => c !== "");
    const numbers = cells.map(Number);
    if (numbers.some((x) => !Number.isFinite(x))) {
      // A header row (first content row, words only) is allowed; anything else is an error.
      if (columns === null && p0.length === 0 && cells.every((c) => !/^[-+.\d]/.test(c))) return;
      const bad = cells.find((c) => !Number.isFinite(Number(c)));
      fail(`row ${r + 1}: "${bad}" is not a number`);
    }
    if (numbers.length !== 6 && numbers.length !== 10) {
      fail(`row ${r + 1}: expected 6 numbers (x1,y1,z1,x2,y2,z2) or 10 (with u1,v1,u2,v2), got ${numbers.length}`);
    }
    if (columns === null) columns = numbers.length;
    if (numbers.length !== columns) fail(`row ${r + 1}: ${numbers.length} numbers, but the rows above have ${columns}`);
    p0.push(...numbers.slice(0, 3));
    p1.push(...numbers.slice(3, 6));
    if (columns === 10) {
      uv0.push(...numbers.slice(6, 8));
      uv1.push(...numbers.slice(8, 10));
    }
  });
  if (p0.length === 0) fail("no lines (expected rows of x1,y1,z1,x2,y2,z2)");
  return new LineData({
    p0: Float64Array.from(p0), p1: Float64Array.from(p1),
    uv0: columns === 10 ? Float64Array.from(uv0) : null, uv1: columns === 10 ? Float64Array.from(uv1) : null,
    name: fileName.replace(/\.[^.]*$/, ""),
  });
}

/** The lines in the JSON line format ("lines" form). */
export function linesToJson(data, extra = {}) {
  const round = (x) => Math.round(x * 1e9) / 1e9;
  const pick = (a, i, n) => Array.from(a.subarray(n * i, n * i + n), round);
  const lines = [];
  for (let i = 0; i < data.count; i++) {
    const line = { p0: pick(data.p0, i, 3), p1: pick(data.p1, i, 3) };
    if (data.hasUV) Object.assign(line, { uv0: pick(data.uv0, i, 2), uv1: pick(data.uv1, i, 2) });
    lines.push(line);
  }
  const doc = { name: data.name, description: data.description || undefined, topology: data.topology, ...extra };
  const body = lines.map((l) => "  " + JSON.stringify(l)).join(",\n");
  const head = JSON.stringify(doc, null, 1).slice(0, -2);
  return `${head},\n "lines": [\n${body}\n ]\n}\n`;
}

/**
 * Replaces the (0, 0, 0) normals of a mesh (where the surface has no analytic normal) by the
 * mean of the adjacent triangles' normals; returns how many it filled. Modifies the mesh.
 */
export function fillMissingNormals(mesh) {
  const { positions: P, normals: N, indices: I } = mesh;
  const n = P.length / 3;
  const missing = new Uint8Array(n);
  let count = 0;
  for (let v = 0; v < n; v++) {
    if (N[3 * v] === 0 && N[3 * v + 1] === 0 && N[3 * v + 2] === 0) {
      missing[v] = 1;
      count++;
    }
  }
  if (count === 0) return 0;
  const sum = new Float64Array(3 * n);
  for (let t = 0; t < I.length; t += 3) {
    const a = I[t], b = I[t + 1], c = I[t + 2];
    if (!(missing[a] | missing[b] | missing[c])) continue;
    const [nx, ny, nz] = faceNormal(P, a, b, c);
    for (const v of [a, b, c]) {
      if (!missing[v]) continue;
      sum[3 * v] += nx; sum[3 * v + 1] += ny; sum[3 * v + 2] += nz;
    }
  }
  for (let v = 0; v < n; v++) {
    if (!missing[v]) continue;
    const l = Math.hypot(sum[3 * v], sum[3 * v + 1], sum[3 * v + 2]);
    if (l > 0) for (let c = 0; c < 3; c++) N[3 * v + c] = sum[3 * v + c] / l;
  }
  return count;
}

/** The (area-weighted) normal of triangle a, b, c: (b - a) x (c - a). */
function faceNormal(P, a, b, c) {
  const ux = P[3 * b] - P[3 * a], uy = P[3 * b + 1] - P[3 * a + 1], uz = P[3 * b + 2] - P[3 * a + 2];
  const vx = P[3 * c] - P[3 * a], vy = P[3 * c + 1] - P[3 * a + 1], vz = P[3 * c + 2] - P[3 * a + 2];
  return [uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx];
}

/** Wavefront OBJ with vertex normals, 1-based faces. */
export function meshToObj(mesh, comment = "raglines surface") {
  const { positions: P, normals: N, indices: I } = mesh;
  const n = P.length / 3;
  const f = formatNumber;
  const out = [`# ${comment.replace(/\n/g, " ")}`, `# ${n} vertices, ${I.length / 3} triangles, grid ${mesh.nu} x ${mesh.nv}`];
  for (let v = 0; v < n; v++) out.push(`v ${f(P[3 * v])} ${f(P[3 * v + 1])} ${f(P[3 * v + 2])}`);
  for (let v = 0; v < n; v++) out.push(`vn ${f(N[3 * v])} ${f(N[3 * v + 1])} ${f(N[3 * v + 2])}`);
  for (let t = 0; t < I.length; t += 3) {
    const a = I[t] + 1, b = I[t + 1] + 1, c = I[t + 2] + 1;
    out.push(`f ${a}//${a} ${b}//${b} ${c}//${c}`);
  }
  return out.join("\n") + "\n";
}

/** A number in 7 significant digits, trailing zeros of the mantissa dropped (never the
 * exponent's: 2.5e-10 stays 2.5e-10). */
export function formatNumber(x) {
  if (Number.isInteger(x)) return String(x);
  const [mantissa, exponent] = x.toPrecision(7).split("e");
  const short = mantissa.includes(".") ? mantissa.replace(/\.?0+$/, "") : mantissa;
  return exponent ? `${short}e${exponent}` : short;
}

/** Binary STL: 80-byte header, triangle count, then normal, 3 vertices and 0 per triangle. */
export function meshToStl(mesh, header = "raglines surface") {
  const { positions: P, indices: I } = mesh;
  const triangles = I.length / 3;
  const buffer = new ArrayBuffer(84 + 50 * triangles);
  const view = new DataView(buffer);
  const text = new TextEncoder().encode(header.slice(0, 80));
  new Uint8Array(buffer, 0, 80).set(text);
  view.setUint32(80, triangles, true);
  let o = 84;
  for (let t = 0; t < I.length; t += 3) {
    const [nx, ny, nz] = faceNormal(P, I[t], I[t + 1], I[t + 2]);
    const l = Math.hypot(nx, ny, nz) || 1;
    view.setFloat32(o, nx / l, true); view.setFloat32(o + 4, ny / l, true); view.setFloat32(o + 8, nz / l, true);
    o += 12;
    for (let k = 0; k < 3; k++) {
      const v = I[t + k];
      view.setFloat32(o, P[3 * v], true); view.setFloat32(o + 4, P[3 * v + 1], true); view.setFloat32(o + 8, P[3 * v + 2], true);
      o += 12;
    }
    view.setUint16(o, 0, true);
    o += 2;
  }
  return buffer;
}

/** Distance from every vertex to the nearest line segment (3-D), and the largest of them. */
export function distanceToLines(positions, data) {
  const n = positions.length / 3, m = data.count;
  const out = new Float32Array(n);
  const seg = new Float64Array(7 * m);
  for (let i = 0; i < m; i++) {
    const ax = data.p0[3 * i], ay = data.p0[3 * i + 1], az = data.p0[3 * i + 2];
    const dx = data.p1[3 * i] - ax, dy = data.p1[3 * i + 1] - ay, dz = data.p1[3 * i + 2] - az;
    const ll = dx * dx + dy * dy + dz * dz;
    seg.set([ax, ay, az, dx, dy, dz, ll > 0 ? 1 / ll : 0], 7 * i);
  }
  let max = 0;
  for (let v = 0; v < n; v++) {
    const px = positions[3 * v], py = positions[3 * v + 1], pz = positions[3 * v + 2];
    let best = Infinity;
    for (let k = 0; k < 7 * m; k += 7) {
      const rx = px - seg[k], ry = py - seg[k + 1], rz = pz - seg[k + 2];
      let t = (rx * seg[k + 3] + ry * seg[k + 4] + rz * seg[k + 5]) * seg[k + 6];
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      const ex = rx - t * seg[k + 3], ey = ry - t * seg[k + 4], ez = rz - t * seg[k + 5];
      const d = ex * ex + ey * ey + ez * ez;
      if (d < best) best = d;
    }
    out[v] = Math.sqrt(best);
    if (out[v] > max) max = out[v];
  }
  return { distance: out, max };
}
