//! Exported tiles hold what the float32 kernel sums: their records, summed the way the WGSL
//! kernels of `src/js/gpu_kernels.js` sum them (transcribed here in scalar float32), give the
//! grid within SPEC.md's contract of the float64 reference and close to the CPU kernel's,
//! on every topology over the sigma sweep; and the vertices not exported are the CPU's own.

use crate::api::grid_mesh::GridRows;
use crate::eval::tile_export::*;
use crate::test_support::*;
use glam::{DVec2, DVec3, Vec2, Vec3};
use raglines::{grid, reference, LineSet, Smoothness, Surface, Topology};

/// One sample's float32 sums, as the kernels' `Sums`.
#[derive(Clone, Copy, Default)]
struct Sums {
    w: f32,
    v: Vec3,
    g: Vec2,
    du: Vec3,
    dv: Vec3,
}

impl Sums {
    fn plus(self, b: Sums) -> Sums {
        Sums {
            w: self.w + b.w,
            v: self.v + b.v,
            g: self.g + b.g,
            du: self.du + b.du,
            dv: self.dv + b.dv,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn add(&mut self, w: f32, e: Vec2, value: Vec3, wu: f32, su: Vec3, wv: f32, sv: Vec3) {
        let we = w * e;
        self.w += w;
        self.g += we;
        self.v += w * value;
        self.du += wu * su - value * we.x;
        self.dv += wv * sv - value * we.y;
    }
}

/// The kernels' three levels of sums: 32 terms, 32 of those, the rest.
#[derive(Default)]
struct Levels {
    l1: Sums,
    l2: Sums,
    l3: Sums,
    n1: u32,
    n2: u32,
}

impl Levels {
    fn counted(&mut self) {
        self.n1 += 1;
        if self.n1 == 32 {
            self.l2 = self.l2.plus(self.l1);
            (self.l1, self.n1) = (Sums::default(), 0);
            self.n2 += 1;
            if self.n2 == 32 {
                self.l3 = self.l3.plus(self.l2);
                (self.l2, self.n2) = (Sums::default(), 0);
            }
        }
    }

    fn total(&self) -> Sums {
        self.l3.plus(self.l2).plus(self.l1)
    }
}

fn f(words: &[u32], i: usize) -> f32 {
    f32::from_bits(words[i])
}

fn v3(words: &[u32], i: usize) -> Vec3 {
    Vec3::new(f(words, i), f(words, i + 1), f(words, i + 2))
}

fn flat_term(s: &mut Sums, (terms, lines): (&[u32], &[u32]), t: usize, d: Vec2) {
    let b = t * FLAT_TERM_WORDS;
    let (a0, g, value0) = (
        f(terms, b),
        Vec2::new(f(terms, b + 1), f(terms, b + 2)),
        v3(terms, b + 3),
    );
    let l = terms[b + 6] as usize * FLAT_LINE_WORDS;
    let (quu, quv, qvv) = (f(lines, l), f(lines, l + 1), f(lines, l + 2));
    let dir = Vec2::new(f(lines, l + 3), f(lines, l + 4));
    let (slope, value_u, value_v) = (v3(lines, l + 5), v3(lines, l + 8), v3(lines, l + 11));
    let eu = quu * d.x + (quv * d.y + g.x);
    let ev = quv * d.x + (qvv * d.y + g.y);
    let e = 0.5 * (d.x * (eu + g.x) + d.y * (ev + g.y)) + a0;
    let w = (-e).exp2();
    let along = dir.x * d.x + dir.y * d.y;
    s.add(
        w,
        Vec2::new(eu, ev),
        slope * along + value0,
        w,
        value_u,
        w,
        value_v,
    );
}

fn sphere_term(
    s: &mut Sums,
    (terms, lines): (&[u32], &[u32]),
    t: usize,
    x: Vec3,
    [east, north, round]: [Vec3; 3],
) {
    let b = t * SPHERE_TERM_WORDS;
    let (e0, grad, value0) = (f(terms, b), v3(terms, b + 1), v3(terms, b + 4));
    let l = terms[b + 7] as usize * SPHERE_LINE_WORDS;
    let (dir, bend, slope) = (v3(lines, l), f(lines, l + 3), v3(lines, l + 4));
    let along = dir.dot(x);
    let bent = bend * along;
    let e = bent * along + (grad.dot(x) + (e0 + round.x));
    let w = (-e).exp2();
    let (dir_east, dir_north) = (dir.dot(east), dir.dot(north));
    let eu = 2.0 * bent * dir_east + (grad.dot(east) + round.y);
    let ev = 2.0 * bent * dir_north + (grad.dot(north) + round.z);
    let wl = w * core::f32::consts::LOG2_E;
    s.add(
        w,
        Vec2::new(eu, ev),
        slope * along + value0,
        wl * dir_east,
        slope,
        wl * dir_north,
        slope,
    );
}

/// The kernels' `finish`: position and unit normal.
fn finish(patches: &[u32], patch: usize, s: Sums) -> (Vec3, Vec3) {
    let inverse = 1.0 / s.w;
    let p = s.v * inverse;
    let scale = inverse * core::f32::consts::LN_2;
    let du = (s.du + p * s.g.x) * scale;
    let dv = (s.dv + p * s.g.y) * scale;
    let a = du / du.abs().max_element().max(f32::MIN_POSITIVE);
    let b = dv / dv.abs().max_element().max(f32::MIN_POSITIVE);
    let n = Vec3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    );
    let length = n.dot(n).sqrt();
    let threshold = (a.dot(a) + b.dot(b)) * 1e-6;
    let normal = if threshold < length {
        n / length
    } else {
        Vec3::ZERO
    };
    let pb = patch * PATCH_WORDS;
    (p + v3(patches, pb + 7) + v3(patches, pb + 4), normal)
}

/// Writes every exported slot into `out` as the GPU kernels would, with the table of lines
/// `lines`; returns the vertices.
fn run_kernels(export: &TileExport, lines: &[u32], sphere: bool, out: &mut GridRows) -> Vec<usize> {
    let (patches, slots, terms) = (export.patches(), export.slots(), export.terms());
    let tables = (terms, lines);
    let stride = if sphere {
        SPHERE_SLOT_WORDS
    } else {
        FLAT_SLOT_WORDS
    };
    let mut vertices = Vec::new();
    for slot in slots.chunks_exact(stride) {
        let (vertex, patch) = (slot[0] as usize, slot[1] as usize);
        let pb = patch * PATCH_WORDS;
        let range =
            |k: usize| patches[pb + k] as usize..(patches[pb + k] + patches[pb + k + 1]) as usize;
        let mut sums = Levels::default();
        if sphere {
            let [x, east, north, round] = [2, 5, 8, 11].map(|i| v3(slot, i));
            for t in range(0) {
                sphere_term(&mut sums.l1, tables, t, x, [east, north, round]);
                sums.counted();
            }
        } else {
            let d = Vec2::new(f(slot, 2), f(slot, 3));
            let q = Vec2::new(f(slot, 4), f(slot, 5));
            for t in range(0) {
                flat_term(&mut sums.l1, tables, t, d);
                sums.counted();
            }
            for t in range(2) {
                flat_term(&mut sums.l1, tables, t, q);
                sums.counted();
            }
        }
        let (position, normal) = finish(patches, patch, sums.total());
        out.set_f32(vertex, position.to_array(), normal.to_array());
        vertices.push(vertex);
    }
    vertices
}

/// The exported grid, finished by the transcribed kernels, against the CPU's grid and the
/// reference; returns how many tiles were exported and how many patches had extra terms.
fn check_export(
    label: &str,
    lines: &LineSet,
    sigma: f64,
    (nu, nv): (usize, usize),
) -> (u64, usize) {
    let topology = lines.topology();
    let surface = Surface::new(lines.clone(), Smoothness::new(sigma).unwrap()).unwrap();
    let cpu = surface.evaluate_grid(nu, nv).unwrap();
    let (mut out, mut export) = (GridRows::default(), TileExport::default());
    let stats = surface
        .export_rows((nu, nv, 0..nv), &mut out, &mut export, 1 << 28)
        .unwrap();
    let mut table = Vec::new();
    surface.export_line_table(&mut table).unwrap();
    let exported = run_kernels(&export, &table, topology == Topology::Sphere, &mut out);
    // Each vertex once: exported, or evaluated here exactly as evaluate_grid does.
    let mut seen = vec![false; nu * nv];
    for &k in &exported {
        assert!(!seen[k], "{label}: vertex {k} exported twice");
        seen[k] = true;
    }
    let us: Vec<f64> = grid::axis(nu, topology.periodic_u()).collect();
    let vs: Vec<f64> = grid::axis(nv, topology.periodic_v()).collect();
    let diag = lines.diagonal();
    let smoothness = Smoothness::new(sigma).unwrap();
    let at =
        |a: &[f32], k: usize| DVec3::new(a[3 * k] as f64, a[3 * k + 1] as f64, a[3 * k + 2] as f64);
    for k in 0..nu * nv {
        let label = format!("{label} sigma={sigma:e} vertex {k}");
        if !seen[k] {
            assert_eq!(
                &out.positions[3 * k..3 * k + 3],
                &cpu.positions[3 * k..3 * k + 3],
                "{label}"
            );
            assert_eq!(
                &out.normals[3 * k..3 * k + 3],
                &cpu.normals[3 * k..3 * k + 3],
                "{label}"
            );
            continue;
        }
        let exact = reference::evaluate(lines, smoothness, DVec2::new(us[k % nu], vs[k / nu]));
        let position = at(&out.positions, k);
        assert_close3(&label, position, exact.position, 1e-5 * diag);
        // The same float32 terms as the CPU's lanes: only the order of the sums differs.
        assert_close3(
            &format!("{label} (CPU)"),
            position,
            at(&cpu.positions, k),
            1e-6 * diag,
        );
        if normal_is_defined(&exact, diag) {
            let angle = angle_degrees(at(&out.normals, k), exact.normal());
            assert!(angle <= 0.1, "{label}: normal off by {angle} degrees");
        }
    }
    assert_eq!(stats.pairs + export.pairs, out.pairs, "{label}");
    let extra = export
        .patches()
        .chunks_exact(PATCH_WORDS)
        .filter(|p| p[3] > 0)
        .count();
    (stats.tiles_exported, extra)
}

fn check_sweep(topology: Topology) {
    let mut rng = Rng::new(41 + topology as u64);
    let lines = match topology {
        Topology::Sphere => bumpy_sphere(2, 0.1, 12).1,
        _ => random_lines(&mut rng, 60, topology, 0.15),
    };
    let (mut exported, mut extra) = (0, 0);
    let sweep = sigma_sweep(topology, 1.0);
    for &sigma in &sweep {
        // 21 x 19 with tiles of 8: partial tiles on both axes.
        let (tiles, quartered) = check_export(topology.name(), &lines, sigma, (21, 19));
        exported += u64::from(tiles > 0);
        extra += quartered;
    }
    // The float32 kernel takes tiles at most sigmas (at the smallest, float64 may take all).
    assert!(
        exported as usize + 2 >= sweep.len(),
        "{topology:?}: tiles exported at {exported} of {} sigmas",
        sweep.len()
    );
    if topology == Topology::Plane {
        assert!(extra > 0, "no 4 x 4 tile with quarter terms was exported");
    }
}

tests! {
    fn exported_plane_tiles_summed_as_the_gpu_does_match_the_reference() {
        check_sweep(Topology::Plane);
    }

    fn exported_cylinder_tiles_summed_as_the_gpu_does_match_the_reference() {
        check_sweep(Topology::Cylinder);
    }

    fn exported_torus_tiles_summed_as_the_gpu_does_match_the_reference() {
        check_sweep(Topology::Torus);
    }

    fn exported_sphere_tiles_summed_as_the_gpu_does_match_the_reference() {
        check_sweep(Topology::Sphere);
    }

    fn bands_of_rows_export_what_the_whole_grid_does() {
        let mut rng = Rng::new(46);
        for topology in [Topology::Torus, Topology::Sphere] {
            let lines = random_lines(&mut rng, 50, topology, 0.2);
            let surface = Surface::new(lines, Smoothness::new(0.03).unwrap()).unwrap();
            let sphere = topology == Topology::Sphere;
            let (nu, nv) = (27, 21);
            let (mut whole, mut export) = (GridRows::default(), TileExport::default());
            surface.export_rows((nu, nv, 0..nv), &mut whole, &mut export, 1 << 28).unwrap();
            let mut lines = Vec::new();
            surface.export_line_table(&mut lines).unwrap();
            run_kernels(&export, &lines, sphere, &mut whole);
            for rows in [0..8, 8..16, 16..21, 8..21] {
                let mut band = GridRows::default();
                surface.export_rows((nu, nv, rows.clone()), &mut band, &mut export, 1 << 28).unwrap();
                assert!(!export.slots().is_empty(), "{topology:?} {rows:?}: nothing exported");
                run_kernels(&export, &lines, sphere, &mut band);
                let range = 3 * nu * rows.start..3 * nu * rows.end;
                assert_eq!(band.positions, whole.positions[range.clone()], "{topology:?} {rows:?}");
                assert_eq!(band.normals, whole.normals[range], "{topology:?} {rows:?}");
            }
        }
    }

    fn an_export_with_no_room_leaves_every_tile_to_the_cpu() {
        let mut rng = Rng::new(45);
        for topology in [Topology::Plane, Topology::Sphere] {
            let lines = random_lines(&mut rng, 40, topology, 0.2);
            let surface = Surface::new(lines, Smoothness::new(0.05).unwrap()).unwrap();
            let cpu = surface.evaluate_grid(30, 17).unwrap();
            let (mut out, mut export) = (GridRows::default(), TileExport::default());
            // Room for a few tiles' records, not all.
            for limit in [0, 4096] {
                let stats = surface.export_rows((30, 17, 0..17), &mut out, &mut export, limit).unwrap();
                assert!(export.slots().len() * 4 <= limit && export.terms().len() * 4 <= limit);
                assert!(stats.tiles_f32 > stats.tiles_exported, "{topology:?}, limit {limit}");
                assert_eq!(limit == 0, stats.tiles_exported == 0, "{topology:?}, limit {limit}");
                let mut lines = Vec::new();
                surface.export_line_table(&mut lines).unwrap();
                let exported = run_kernels(&export, &lines, topology == Topology::Sphere, &mut out);
                if limit == 0 {
                    assert!(exported.is_empty());
                    assert_eq!((&out.positions, &out.normals), (&cpu.positions, &cpu.normals));
                }
            }
        }
    }
}
