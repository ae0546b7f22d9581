//! The benchmark scenarios of issue 3, built once here and shared by the native benches and
//! (through `target/bench/scenarios.json`) the browser benches.

#[path = "../tests/common/mod.rs"]
pub mod common;

use glam::{DVec2, DVec3};
use raglines::sphere_point;
use raglines::{Line, LineSet, Parametrization, Topology};
use serde::Serialize;

/// Makes the repository's root the working directory: cargo runs a bench in its package's
/// directory, and the benches read and write the root's `target/bench/`.
pub fn enter_repository_root() {
    std::env::set_current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).unwrap();
}

/// One scenario: lines, a grid and a sigma.
pub struct Scenario {
    pub name: String,
    pub lines: LineSet,
    pub grid: (usize, usize),
    pub sigma: f64,
}

/// The JSON form the browser bench reads.
#[derive(Serialize)]
pub struct ScenarioJson {
    pub name: String,
    pub topology: &'static str,
    pub n: usize,
    pub grid: (usize, usize),
    pub sigma: f64,
    pub p0: Vec<f32>,
    pub p1: Vec<f32>,
    pub uv0: Vec<f32>,
    pub uv1: Vec<f32>,
}

impl Scenario {
    pub fn to_json(&self) -> ScenarioJson {
        let l = self.lines.lines();
        let flat3 =
            |f: fn(&Line) -> DVec3| l.iter().flat_map(|x| f(x).as_vec3().to_array()).collect();
        let flat2 =
            |f: fn(&Line) -> DVec2| l.iter().flat_map(|x| f(x).as_vec2().to_array()).collect();
        ScenarioJson {
            name: self.name.clone(),
            topology: self.lines.topology().name(),
            n: l.len(),
            grid: self.grid,
            sigma: self.sigma,
            p0: flat3(|x| x.p0),
            p1: flat3(|x| x.p1),
            uv0: flat2(|x| x.uv0),
            uv1: flat2(|x| x.uv1),
        }
    }
}

/// SplitMix64, as in the tests.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` random lines in the unit square, parameter lengths up to 0.05, heights in [0, 1].
pub fn random_lines(n: usize, seed: u64) -> LineSet {
    let mut rng = Rng(seed);
    let lines = (0..n)
        .map(|_| {
            let uv0 = DVec2::new(rng.unit(), rng.unit());
            let uv1 =
                uv0 + DVec2::from_angle(rng.unit() * std::f64::consts::TAU) * 0.05 * rng.unit();
            let p = |uv: DVec2, z: f64| DVec3::new(uv.x, uv.y, z);
            Line {
                p0: p(uv0, rng.unit()),
                p1: p(uv1, rng.unit()),
                uv0,
                uv1,
            }
        })
        .collect();
    LineSet::new(lines, Topology::Plane).unwrap()
}

/// A `k x k` height grid triangulated (two triangles per cell) and taken as its edges: 29,601
/// lines for k = 100. Returns the lines and the median edge length in uv.
pub fn terrain(k: usize) -> (LineSet, f64) {
    let height = |x: f64, y: f64| {
        0.25 * (6.0 * x).sin() * (4.0 * y).cos() + 0.15 * (1.0 - (2.0 * (x - y)).abs()).max(0.0)
    };
    let vertex = |i: usize, j: usize| {
        let uv = DVec2::new(i as f64, j as f64) / (k - 1) as f64;
        (DVec3::new(uv.x, uv.y, height(uv.x, uv.y)), uv)
    };
    let mut lines = Vec::new();
    let mut edge = |a: (usize, usize), b: (usize, usize)| {
        let ((p0, uv0), (p1, uv1)) = (vertex(a.0, a.1), vertex(b.0, b.1));
        lines.push(Line { p0, p1, uv0, uv1 });
    };
    for j in 0..k {
        for i in 0..k {
            if i + 1 < k {
                edge((i, j), (i + 1, j));
            }
            if j + 1 < k {
                edge((i, j), (i, j + 1));
            }
            if i + 1 < k && j + 1 < k {
                edge((i, j), (i + 1, j + 1));
            }
        }
    }
    let mut lengths: Vec<f64> = lines.iter().map(|l| (l.uv1 - l.uv0).length()).collect();
    lengths.sort_by(f64::total_cmp);
    let median = lengths[lengths.len() / 2];
    (LineSet::new(lines, Topology::Plane).unwrap(), median)
}

/// A closed bumpy object: an icosphere subdivided `subdivisions` times, its vertices moved
/// radially by a smooth bump, parametrized on the sphere; its edges as lines, and their
/// median chord length on the parameter sphere.
pub fn bumpy_sphere(subdivisions: u32) -> (LineSet, f64) {
    let mut mesh = common::icosphere(subdivisions);
    for p in &mut mesh.positions {
        *p *= 1.0 + 0.1 * (5.0 * p.x).sin() * (4.0 * p.y).sin() * (3.0 * p.z).cos();
    }
    let uv = Parametrization::Spherical(None).apply(&mesh).unwrap();
    let lines = common::edge_lines(&mesh, &common::face_edges(&mesh), &uv.uv, uv.topology);
    let mut lengths: Vec<f64> = lines
        .lines()
        .iter()
        .map(|l| (sphere_point(l.uv1) - sphere_point(l.uv0)).length())
        .collect();
    lengths.sort_by(f64::total_cmp);
    let median = lengths[lengths.len() / 2];
    (lines, median)
}

fn fixture(text: &str) -> LineSet {
    let json: serde_json::Value = serde_json::from_str(text).unwrap();
    let topology: Topology = json["topology"].as_str().unwrap().parse().unwrap();
    let v = |x: &serde_json::Value, n: usize| {
        (0..n).map(|i| x[i].as_f64().unwrap()).collect::<Vec<f64>>()
    };
    let lines = match json["lines"].as_array() {
        Some(lines) => lines
            .iter()
            .map(|l| {
                let (p0, p1) = (v(&l["p0"], 3), v(&l["p1"], 3));
                // Table 1 has no uv: the bounding box [-50, 50]^2.
                let uv = |p: &[f64], key: &str| match l.get(key) {
                    Some(uv) => DVec2::from_slice(&v(uv, 2)),
                    None => DVec2::new(p[0] + 50.0, p[1] + 50.0) / 100.0,
                };
                Line {
                    p0: DVec3::from_slice(&p0),
                    p1: DVec3::from_slice(&p1),
                    uv0: uv(&p0, "uv0"),
                    uv1: uv(&p1, "uv1"),
                }
            })
            .collect(),
        None => {
            let points = json["points"].as_array().unwrap();
            let point = |e: &serde_json::Value| &points[e.as_u64().unwrap() as usize - 1];
            json["edges"]
                .as_array()
                .unwrap()
                .iter()
                .map(|e| {
                    let (a, b) = (point(&e[0]), point(&e[1]));
                    Line {
                        p0: DVec3::from_slice(&v(&a["p"], 3)),
                        p1: DVec3::from_slice(&v(&b["p"], 3)),
                        uv0: DVec2::from_slice(&v(&a["uv"], 2)),
                        uv1: DVec2::from_slice(&v(&b["uv"], 2)),
                    }
                })
                .collect()
        }
    };
    LineSet::new(lines, topology).unwrap()
}

/// Every scenario of issue 3, at 256 x 256.
pub fn all() -> Vec<Scenario> {
    let grid = (256, 256);
    let scenario = |name: &str, lines: &LineSet, sigma: f64| Scenario {
        name: name.to_string(),
        lines: lines.clone(),
        grid,
        sigma,
    };
    let table1 = fixture(include_str!("../tests/fixtures/table1.json"));
    let table2 = fixture(include_str!("../tests/fixtures/table2.json"));
    let table4 = fixture(include_str!("../tests/fixtures/table4.json"));
    let random = random_lines(1000, 7);
    let (terrain, median) = terrain(100);
    let (sphere, chord) = bumpy_sphere(5);
    vec![
        scenario("table1", &table1, 0.05),
        scenario("random-1000", &random, 0.005),
        scenario("random-1000", &random, 0.02),
        scenario("random-1000", &random, 0.1),
        scenario("terrain-30k", &terrain, 0.5 * median),
        scenario("terrain-30k", &terrain, 2.0 * median),
        scenario("table2-cylinder", &table2, 0.05),
        scenario("table4-torus", &table4, 0.05),
        scenario("sphere-30k", &sphere, 0.5 * chord),
        scenario("sphere-30k", &sphere, 2.0 * chord),
    ]
}
