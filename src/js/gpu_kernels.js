// The WGSL kernels of GpuSurface: they sum the float32 terms the wasm engine built for each
// tile, one thread a sample, with the arithmetic of the CPU's float32 kernel (the crate's
// src/eval/tile_sums.rs, tile.rs). The records' layouts are those of src/eval/tile_export.rs,
// word for word; src/eval/tests/export.rs runs the same sums in Rust against the float64
// reference, and tests/js/gpu.test.mjs runs these on a GPU.

/** Words per record, as in src/eval/tile_export.rs. */
export const LAYOUT = {
  patch: 12,
  flat: { slot: 6, term: 8, line: 16 },
  sphere: { slot: 14, term: 8, line: 8 },
};

/** Threads per workgroup: one a sample. */
export const WORKGROUP = 64;

export const KERNELS = /* wgsl */ `
struct Params {
  slots: u32,
  // Workgroups along x of the dispatch (the rest go along y: at most 65535 a dimension).
  groups_x: u32,
  // Added to the slots' vertices: the first vertex of the band of rows they were made for.
  vertex_offset: u32,
  pad: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> patches: array<u32>;
@group(0) @binding(2) var<storage, read> slots: array<u32>;
// Terms hold an integer (the line), so they are read as words and the floats bitcast.
@group(0) @binding(3) var<storage, read> terms: array<vec4u>;
@group(0) @binding(4) var<storage, read_write> positions: array<f32>;
@group(0) @binding(5) var<storage, read_write> normals: array<f32>;
// The table of lines: what is the same on every tile, once per line and smoothness.
@group(0) @binding(6) var<storage, read> lines: array<vec4f>;

// Float32 sums of one sample: weights, weighted values, and what the analytic derivatives
// need, exponents in units of ln 2 (tile_sums.rs, Partial).
struct Sums {
  w: f32,
  v: vec3f,
  g: vec2f,
  du: vec3f,
  dv: vec3f,
}

fn zero() -> Sums {
  return Sums(0.0, vec3f(0.0), vec2f(0.0), vec3f(0.0), vec3f(0.0));
}

fn plus(a: Sums, b: Sums) -> Sums {
  return Sums(a.w + b.w, a.v + b.v, a.g + b.g, a.du + b.du, a.dv + b.dv);
}

// Adds one term: weight w, the exponent's derivatives e, the value, and the value's
// derivatives, along u wu * su (along v the same with wv, sv).
fn add(s: ptr<function, Sums>, w: f32, e: vec2f, value: vec3f, wu: f32, su: vec3f, wv: f32, sv: vec3f) {
  let we = w * e;
  (*s).w += w;
  (*s).g += we;
  (*s).v += w * value;
  (*s).du += wu * su - value * we.x;
  (*s).dv += wv * sv - value * we.y;
}

// Sums kept in three float32 levels: 32 terms, then 32 of those, then the rest. Each level
// sums at most 32 parts, so rounding stays near the CPU kernel's, which flushes every 32
// terms to float64 (WGSL has no float64), and no compensated sum is needed that a compiler
// could reassociate away.
struct Levels {
  l1: Sums,
  l2: Sums,
  l3: Sums,
  n1: u32,
  n2: u32,
}

fn levels() -> Levels {
  return Levels(zero(), zero(), zero(), 0u, 0u);
}

// After terms were added to l1: the first level goes to the second when it holds 32, the
// second to the third when it holds 32 of those.
fn flush(s: ptr<function, Levels>) {
  if ((*s).n1 == 32u) {
    (*s).l2 = plus((*s).l2, (*s).l1);
    (*s).l1 = zero();
    (*s).n1 = 0u;
    (*s).n2 += 1u;
    if ((*s).n2 == 32u) {
      (*s).l3 = plus((*s).l3, (*s).l2);
      (*s).l2 = zero();
      (*s).n2 = 0u;
    }
  }
}

fn total(s: Levels) -> Sums {
  return plus(plus(s.l3, s.l2), s.l1);
}

fn slot_f(i: u32) -> f32 {
  return bitcast<f32>(slots[i]);
}

fn slot_v3(i: u32) -> vec3f {
  return vec3f(slot_f(i), slot_f(i + 1u), slot_f(i + 2u));
}

// One flat term (tile_export.rs) and its line, at offset d from its centre (tile.rs,
// add_terms).
fn flat_term(s: ptr<function, Sums>, t: u32, d: vec2f) {
  let b = t * ${LAYOUT.flat.term / 4}u;
  let x0 = bitcast<vec4f>(terms[b]); // a0, g, value0.x
  let r1 = terms[b + 1u];            // value0.yz, line, 0
  let x1 = bitcast<vec4f>(r1);
  let l = r1.z * ${LAYOUT.flat.line / 4}u;
  let y0 = lines[l];      // quu, quv, qvv, dir.u
  let y1 = lines[l + 1u]; // dir.v, slope
  let y2 = lines[l + 2u]; // value_u, value_v.x
  let y3 = lines[l + 3u]; // value_v.yz, 0, 0
  let a0 = x0.x;
  let g = x0.yz;
  let value0 = vec3f(x0.w, x1.xy);
  let slope = y1.yzw;
  let value_u = y2.xyz;
  let value_v = vec3f(y2.w, y3.xy);
  // The exponent's gradient at the sample, and the exponent from it:
  // a0 + g.d + d^T Q d / 2 = a0 + (d . (g + Q d) + d . g) / 2.
  let eu = y0.x * d.x + (y0.y * d.y + g.x);
  let ev = y0.y * d.x + (y0.z * d.y + g.y);
  let e = 0.5 * (d.x * (eu + g.x) + d.y * (ev + g.y)) + a0;
  let w = exp2(-e);
  let along = y0.w * d.x + y1.x * d.y;
  add(s, w, vec2f(eu, ev), slope * along + value0, w, value_u, w, value_v);
}

// The flat terms start..end at offset d, in runs that end where the first level is full.
fn flat_terms(s: ptr<function, Levels>, start: u32, end: u32, d: vec2f) {
  var t = start;
  while (t < end) {
    let stop = min(end, t + (32u - (*s).n1));
    (*s).n1 += stop - t;
    for (; t < stop; t++) {
      flat_term(&(*s).l1, t, d);
    }
    flush(s);
  }
}

// One sphere term and its line, at a point with the slot's offset and tangents
// (sphere/tile.rs, sum).
fn sphere_term(s: ptr<function, Sums>, t: u32, x: vec3f, east: vec3f, north: vec3f, round: vec3f) {
  let b = t * ${LAYOUT.sphere.term / 4}u;
  let x0 = bitcast<vec4f>(terms[b]); // e0, grad
  let r1 = terms[b + 1u];            // value0, line
  let l = r1.w * ${LAYOUT.sphere.line / 4}u;
  let y0 = lines[l];      // dir, bend
  let y1 = lines[l + 1u]; // slope, 0
  let grad = x0.yzw;
  let value0 = bitcast<vec4f>(r1).xyz;
  let dir = y0.xyz;
  let slope = y1.xyz;
  let along = dot(dir, x);
  let bent = y0.w * along;
  let e = bent * along + (dot(grad, x) + (x0.x + round.x));
  let w = exp2(-e);
  let dir_east = dot(dir, east);
  let dir_north = dot(dir, north);
  let eu = 2.0 * bent * dir_east + (dot(grad, east) + round.y);
  let ev = 2.0 * bent * dir_north + (dot(grad, north) + round.z);
  let wl = w * 1.4426950408889634;
  add(s, w, vec2f(eu, ev), slope * along + value0, wl * dir_east, slope, wl * dir_north, slope);
}

// Positions and unit normals from the sums, as the CPU's float32 lanes form them
// (tile_sums.rs, Partial::finish; normal_writer.rs, positions_normals).
fn finish(vertex: u32, patch_index: u32, s: Sums) {
  let inverse = 1.0 / s.w;
  let p = s.v * inverse;
  let scale = inverse * 0.6931471805599453;
  let du = (s.du + p * s.g.x) * scale;
  let dv = (s.dv + p * s.g.y) * scale;
  // Each derivative scaled to a largest component of 1, which turns no normal.
  let a = du / max(max(abs(du.x), max(abs(du.y), abs(du.z))), 1.17549435e-38);
  let b = dv / max(max(abs(dv.x), max(abs(dv.y), abs(dv.z))), 1.17549435e-38);
  let n = vec3f(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
  let length = sqrt(dot(n, n));
  let threshold = (dot(a, a) + dot(b, b)) * 1e-6;
  // 0 where the cross product vanishes, or is not finite (the comparison fails for NaN).
  var normal = vec3f(0.0);
  if (threshold < length) {
    normal = n / length;
  }
  let pb = patch_index * ${LAYOUT.patch}u;
  let high = vec3f(bitcast<f32>(patches[pb + 4u]), bitcast<f32>(patches[pb + 5u]), bitcast<f32>(patches[pb + 6u]));
  let low = vec3f(bitcast<f32>(patches[pb + 7u]), bitcast<f32>(patches[pb + 8u]), bitcast<f32>(patches[pb + 9u]));
  // The reference in two parts, the small one first.
  let position = (p + low) + high;
  let k = 3u * (vertex + params.vertex_offset);
  positions[k] = position.x;
  positions[k + 1u] = position.y;
  positions[k + 2u] = position.z;
  normals[k] = normal.x;
  normals[k + 1u] = normal.y;
  normals[k + 2u] = normal.z;
}

fn slot_index(group: vec3u, local: u32) -> u32 {
  return (group.y * params.groups_x + group.x) * ${WORKGROUP}u + local;
}

@compute @workgroup_size(${WORKGROUP})
fn flat(@builtin(workgroup_id) group: vec3u, @builtin(local_invocation_index) local: u32) {
  let slot = slot_index(group, local);
  if (slot >= params.slots) {
    return;
  }
  let sb = slot * ${LAYOUT.flat.slot}u;
  let vertex = slots[sb];
  // (patch is a reserved word in WGSL.)
  let patch_index = slots[sb + 1u];
  let d = vec2f(slot_f(sb + 2u), slot_f(sb + 3u));
  let q = vec2f(slot_f(sb + 4u), slot_f(sb + 5u));
  let pb = patch_index * ${LAYOUT.patch}u;
  var sums = levels();
  flat_terms(&sums, patches[pb], patches[pb] + patches[pb + 1u], d);
  flat_terms(&sums, patches[pb + 2u], patches[pb + 2u] + patches[pb + 3u], q);
  finish(vertex, patch_index, total(sums));
}

@compute @workgroup_size(${WORKGROUP})
fn sphere(@builtin(workgroup_id) group: vec3u, @builtin(local_invocation_index) local: u32) {
  let slot = slot_index(group, local);
  if (slot >= params.slots) {
    return;
  }
  let sb = slot * ${LAYOUT.sphere.slot}u;
  let vertex = slots[sb];
  // (patch is a reserved word in WGSL.)
  let patch_index = slots[sb + 1u];
  let x = slot_v3(sb + 2u);
  let east = slot_v3(sb + 5u);
  let north = slot_v3(sb + 8u);
  let round = slot_v3(sb + 11u);
  let pb = patch_index * ${LAYOUT.patch}u;
  var sums = levels();
  var t = patches[pb];
  let end = t + patches[pb + 1u];
  while (t < end) {
    let stop = min(end, t + (32u - sums.n1));
    sums.n1 += stop - t;
    for (; t < stop; t++) {
      sphere_term(&sums.l1, t, x, east, north, round);
    }
    flush(&sums);
  }
  finish(vertex, patch_index, total(sums));
}
`;
