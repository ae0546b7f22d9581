//! Helpers shared by the test files, native and wasm alike: the paper's fixtures, random line
//! sets, sample points, and approximate comparisons that print the difference.
#![allow(dead_code)]

#[cfg(target_arch = "wasm32")]
pub mod js;
pub mod shapes;

use glam::{DVec2, DVec3};
use raglines::{Line, LineArrays, LineSet, Topology};
use serde_json::Value;

/// Declares test functions that run natively (`cargo test`) and in the browser
/// (`wasm-bindgen-test`): the same bodies on both targets.
#[macro_export]
macro_rules! tests {
    ($($(#[$meta:meta])* fn $name:ident() $body:block)*) => {
        $(
            $(#[$meta])*
            #[cfg_attr(not(target_arch = "wasm32"), test)]
            #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test::wasm_bindgen_test)]
            fn $name() $body
        )*
    };
}

/// A small deterministic generator (SplitMix64): the tests need no `rand`.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    pub fn vec2(&mut self, lo: f64, hi: f64) -> DVec2 {
        DVec2::new(self.range(lo, hi), self.range(lo, hi))
    }

    pub fn vec3(&mut self, lo: f64, hi: f64) -> DVec3 {
        DVec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
}

/// One of the paper's data sets, as transcribed in `tests/fixtures/`.
pub struct Fixture {
    pub name: &'static str,
    pub lines: LineSet,
    /// The sigmas of the figures, parametric (uv units).
    pub sigmas: Vec<f64>,
    /// The sigmas of the single-valued figures (data units), if any.
    pub height_field_sigmas: Vec<f64>,
    /// The raw JSON, for checks of the transcription.
    pub json: Value,
}

pub const FIXTURES: [&str; 4] = ["table1", "table2", "table3", "table4"];

fn fixture_text(name: &str) -> &'static str {
    match name {
        "table1" => include_str!("../fixtures/table1.json"),
        "table2" => include_str!("../fixtures/table2.json"),
        "table3" => include_str!("../fixtures/table3.json"),
        "table4" => include_str!("../fixtures/table4.json"),
        other => panic!("no fixture {other}"),
    }
}

fn vec3(v: &Value) -> DVec3 {
    DVec3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

fn vec2(v: &Value) -> DVec2 {
    DVec2::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().map(|x| x.as_f64().unwrap()).collect())
        .unwrap_or_default()
}

/// A fixture's lines as the flat arrays of the JS API.
pub struct FlatLines {
    pub p0: Vec<f64>,
    pub p1: Vec<f64>,
    /// `uv0, uv1`, when the fixture gives parameters.
    pub uv: Option<(Vec<f64>, Vec<f64>)>,
}

/// Flat arrays of a fixture's lines: from its `lines`, or from its `points` and `edges`
/// (numbered from 1, as in the paper's Table 4).
pub fn fixture_arrays(json: &Value) -> FlatLines {
    let mut flat = FlatLines {
        p0: Vec::new(),
        p1: Vec::new(),
        uv: None,
    };
    let mut uv0 = Vec::new();
    let mut uv1 = Vec::new();
    let mut push = |p0: &Value, p1: &Value, uv: Option<(&Value, &Value)>| {
        flat.p0.extend(vec3(p0).to_array());
        flat.p1.extend(vec3(p1).to_array());
        if let Some((a, b)) = uv {
            uv0.extend(vec2(a).to_array());
            uv1.extend(vec2(b).to_array());
        }
    };
    if let Some(lines) = json["lines"].as_array() {
        for l in lines {
            push(&l["p0"], &l["p1"], l.get("uv0").map(|uv0| (uv0, &l["uv1"])));
        }
    } else {
        let points = json["points"].as_array().unwrap();
        for e in json["edges"].as_array().unwrap() {
            let a = &points[e[0].as_u64().unwrap() as usize - 1];
            let b = &points[e[1].as_u64().unwrap() as usize - 1];
            push(&a["p"], &b["p"], Some((&a["uv"], &b["uv"])));
        }
    }
    if !uv0.is_empty() {
        flat.uv = Some((uv0, uv1));
    }
    flat
}

pub fn fixture(name: &'static str) -> Fixture {
    let json: Value = serde_json::from_str(fixture_text(name)).unwrap();
    let topology: Topology = json["topology"].as_str().unwrap().parse().unwrap();
    let flat = fixture_arrays(&json);
    let arrays = LineArrays {
        p0: &flat.p0,
        p1: &flat.p1,
        uv0: flat.uv.as_ref().map(|(a, _)| a.as_slice()),
        uv1: flat.uv.as_ref().map(|(_, b)| b.as_slice()),
    };
    let lines = LineSet::from_arrays(&arrays, topology, None).unwrap();
    Fixture {
        name,
        lines,
        sigmas: floats(&json["sigmas"]["parametric"]),
        height_field_sigmas: floats(&json["sigmas"]["height_field"]),
        json,
    }
}

/// `n` random lines: parameters in the unit square with lengths up to `max_len`, 3-D
/// endpoints in a unit box; some of them points.
pub fn random_lines(rng: &mut Rng, n: usize, topology: Topology, max_len: f64) -> LineSet {
    let lines = (0..n)
        .map(|i| {
            let uv0 = rng.vec2(0.0, 1.0);
            let uv1 = if i % 7 == 3 {
                uv0
            } else {
                let angle = rng.range(0.0, std::f64::consts::TAU);
                uv0 + DVec2::from_angle(angle) * rng.range(0.0, max_len)
            };
            let p0 = rng.vec3(-1.0, 1.0);
            Line {
                p0,
                p1: if uv0 == uv1 {
                    p0
                } else {
                    p0 + rng.vec3(-0.5, 0.5)
                },
                uv0,
                uv1,
            }
        })
        .collect();
    LineSet::new(lines, topology).unwrap()
}

/// Parameter points to test at: a regular grid over the unit square (with both borders),
/// random points, and points far outside the domain on every open axis.
pub fn sample_points(
    rng: &mut Rng,
    topology: Topology,
    per_axis: usize,
    random: usize,
) -> Vec<DVec2> {
    let mut points = Vec::new();
    for j in 0..per_axis {
        for i in 0..per_axis {
            let t = |k: usize| k as f64 / (per_axis - 1) as f64;
            points.push(DVec2::new(t(i), t(j)));
        }
    }
    for _ in 0..random {
        points.push(rng.vec2(0.0, 1.0));
    }
    let far_u = if topology.periodic_u() { 0.37 } else { 4.0 };
    let far_v = if topology.periodic_v() { 0.81 } else { -3.0 };
    points.extend([
        DVec2::new(far_u, far_v),
        DVec2::new(-2.5, 9.0),
        DVec2::new(7.25, -0.5),
    ]);
    points
}

/// The standard sigma sweep of SPEC.md: 1e-4 to 10 times the domain, at most 1 on a periodic axis.
pub fn sigma_sweep(topology: Topology, scale: f64) -> Vec<f64> {
    let max = if topology == Topology::Plane {
        10.0
    } else {
        1.0
    };
    [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0, 10.0]
        .into_iter()
        .filter(|&s| s <= max)
        .map(|s| s * scale)
        .collect()
}

/// Asserts `|actual - expected| <= tolerance`, printing both and the difference.
#[track_caller]
pub fn assert_close3(label: &str, actual: DVec3, expected: DVec3, tolerance: f64) {
    let diff = (actual - expected).length();
    assert!(
        diff <= tolerance && actual.is_finite(),
        "{label}: |{actual} - {expected}| = {diff:e} exceeds {tolerance:e}"
    );
}

/// Asserts `|actual - expected| <= tolerance` for scalars.
#[track_caller]
pub fn assert_close(label: &str, actual: f64, expected: f64, tolerance: f64) {
    let diff = (actual - expected).abs();
    assert!(
        diff <= tolerance && actual.is_finite(),
        "{label}: |{actual} - {expected}| = {diff:e} exceeds {tolerance:e}"
    );
}

/// Whether a sample's normal is well defined, SPEC.md's "|dF/du x dF/dv| not tiny": the cross
/// product is not small against the data's scale (1e-6 of the squared diagonal) nor against
/// the derivatives' own (1e-3 of |dF/du|^2 + |dF/dv|^2). Below that the derivatives are nearly
/// parallel or one nearly vanishes (a pole of the parametrization, a ruled strip), and the
/// normal turns by the derivatives' relative error over that ratio: no float32 kernel holds it
/// to 0.1 degree there.
pub fn normal_is_defined(s: &raglines::Sample, diagonal: f64) -> bool {
    let cross = s.du.cross(s.dv).length();
    cross > 1e-6 * diagonal * diagonal
        && cross > 1e-3 * (s.du.length_squared() + s.dv.length_squared())
}

/// The angle between two vectors, in degrees.
pub fn angle_degrees(a: DVec3, b: DVec3) -> f64 {
    a.angle_between(b).to_degrees()
}

/// A unit icosphere: the icosahedron with each triangle split `subdivisions` times into four,
/// vertices pushed onto the sphere. 10 * 4^k + 2 vertices, 20 * 4^k triangles.
pub fn icosphere(subdivisions: u32) -> raglines::PolygonMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut positions: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut middles = std::collections::HashMap::new();
        let mut middle = |a: u32, b: u32, positions: &mut Vec<DVec3>| {
            *middles.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let p = (positions[a as usize] + positions[b as usize]).normalize();
                positions.push(p);
                positions.len() as u32 - 1
            })
        };
        faces = faces
            .iter()
            .flat_map(|&[a, b, c]| {
                let ab = middle(a, b, &mut positions);
                let bc = middle(b, c, &mut positions);
                let ca = middle(c, a, &mut positions);
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    let offsets = (0..=faces.len() as u32).map(|f| 3 * f).collect();
    let vertices = faces.into_iter().flatten().collect();
    raglines::PolygonMesh::new(positions, offsets, vertices, None).unwrap()
}

/// Each undirected edge of a mesh's faces once, `[a, b]` with `a < b`.
pub fn face_edges(mesh: &raglines::PolygonMesh) -> Vec<[u32; 2]> {
    let mut edges: Vec<[u32; 2]> = mesh
        .faces()
        .flat_map(|f| {
            (0..f.len()).map(move |k| {
                let (a, b) = (f[k], f[(k + 1) % f.len()]);
                [a.min(b), a.max(b)]
            })
        })
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// Lines along `edges` of a mesh, with the vertices' parameters `uv`.
pub fn edge_lines(
    mesh: &raglines::PolygonMesh,
    edges: &[[u32; 2]],
    uv: &[DVec2],
    topology: Topology,
) -> LineSet {
    let lines = edges
        .iter()
        .map(|&[a, b]| Line {
            p0: mesh.positions[a as usize],
            p1: mesh.positions[b as usize],
            uv0: uv[a as usize],
            uv1: uv[b as usize],
        })
        .collect();
    LineSet::new(lines, topology).unwrap()
}

/// Encodes a PNG with the `png` crate: `data` holds the rows as the format packs them.
pub fn encode_png(
    width: u32,
    height: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    trns: Option<Vec<u8>>,
    data: &[u8],
) -> Vec<u8> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(color);
    encoder.set_depth(depth);
    if let Some(t) = trns {
        encoder.set_trns(t);
    }
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(data).unwrap();
    writer.finish().unwrap();
    bytes
}

/// A 16-bit grayscale PNG of `values`, row by row.
pub fn gray16(width: u32, height: u32, values: &[u16]) -> Vec<u8> {
    let data: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
    encode_png(
        width,
        height,
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        None,
        &data,
    )
}

/// How [`grid_mesh`] fills each cell.
#[derive(Clone, Copy, PartialEq)]
pub enum Faces {
    Quads,
    /// Two triangles, split from `(i, j)` to `(i + 1, j + 1)`.
    Triangles,
}

/// A mesh of `rows x cols` vertices at `point(i, j)` (vertex `j * cols + i`), one quad or two
/// triangles per cell, counter-clockwise in (i, j); `wrap` closes each row into a ring.
pub fn grid_mesh(
    rows: usize,
    cols: usize,
    wrap: bool,
    faces: Faces,
    point: impl Fn(usize, usize) -> DVec3,
) -> raglines::PolygonMesh {
    let positions = (0..rows)
        .flat_map(|j| (0..cols).map(move |i| (i, j)))
        .map(|(i, j)| point(i, j))
        .collect();
    let v = |i: usize, j: usize| (j * cols + i % cols) as u32;
    let (mut vertices, mut offsets) = (Vec::new(), vec![0]);
    for j in 0..rows - 1 {
        for i in 0..if wrap { cols } else { cols - 1 } {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            let cell: &[&[u32]] = match faces {
                Faces::Quads => &[&[a, b, c, d]],
                Faces::Triangles => &[&[a, b, c], &[a, c, d]],
            };
            for face in cell {
                vertices.extend_from_slice(face);
                offsets.push(vertices.len() as u32);
            }
        }
    }
    raglines::PolygonMesh::new(positions, offsets, vertices, None).unwrap()
}

/// A bumpy closed object: an icosphere whose vertices move radially by a seeded amount,
/// parametrized on the sphere; its edges as lines.
pub fn bumpy_sphere(subdivisions: u32, bump: f64, seed: u64) -> (raglines::PolygonMesh, LineSet) {
    let mut mesh = icosphere(subdivisions);
    let mut rng = Rng::new(seed);
    for p in &mut mesh.positions {
        *p *= 1.0 + rng.range(-bump, bump);
    }
    let uv = raglines::Parametrization::Spherical(None)
        .apply(&mesh)
        .unwrap();
    assert_eq!(uv.topology, Topology::Sphere);
    let lines = edge_lines(&mesh, &face_edges(&mesh), &uv.uv, Topology::Sphere);
    (mesh, lines)
}
