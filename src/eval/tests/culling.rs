//! Culling keeps SPEC.md's accuracy: its bounds hold, and culled grids match the reference
//! for every tolerance over the sigma sweep, far field included.

use crate::eval::culling::{CullLine, Rect};
use crate::eval::flat::{self as tiles, Prepared};
use crate::eval::gaussian::{nearest_offset, Exponent};
use crate::eval::tiling::Kernel;
use crate::test_support::*;
use glam::{DVec2, DVec3};
use raglines::{grid, reference, LineSet, Sample, Smoothness, Surface, Topology};

/// Checks the grids of both kernels at each of `tolerances` against one float64 reference.
fn check_grid(label: &str, lines: &LineSet, sigma: f64, tolerances: &[f64], nu: usize, nv: usize) {
    let exact = reference_grid(lines, sigma, (nu, nv));
    for kernel in [Kernel::Auto, Kernel::Float64] {
        for &tolerance in tolerances {
            let label = format!("{label} {kernel:?}");
            compare_grid(&label, lines, sigma, tolerance, (nu, nv), kernel, &exact);
        }
    }
}

fn check_grid_with(
    label: &str,
    lines: &LineSet,
    sigma: f64,
    tolerance: f64,
    grid: (usize, usize),
    kernel: Kernel,
) {
    let exact = reference_grid(lines, sigma, grid);
    compare_grid(label, lines, sigma, tolerance, grid, kernel, &exact);
}

/// The float64 reference at the grid's samples, row by row: the costly part of a check,
/// computed once for the grids compared with it.
fn reference_grid(lines: &LineSet, sigma: f64, (nu, nv): (usize, usize)) -> Vec<Sample> {
    let smoothness = Smoothness::new(sigma).unwrap();
    let topology = lines.topology();
    let us: Vec<f64> = grid::axis(nu, topology.periodic_u()).collect();
    let vs: Vec<f64> = grid::axis(nv, topology.periodic_v()).collect();
    vs.iter()
        .flat_map(|&v| us.iter().map(move |&u| DVec2::new(u, v)))
        .map(|uv| reference::evaluate(lines, smoothness, uv))
        .collect()
}

fn compare_grid(
    label: &str,
    lines: &LineSet,
    sigma: f64,
    tolerance: f64,
    (nu, nv): (usize, usize),
    kernel: Kernel,
    exact: &[Sample],
) {
    let smoothness = Smoothness::new(sigma).unwrap();
    let mut surface = Surface::new(lines.clone(), smoothness).unwrap();
    surface.set_tolerance(tolerance).unwrap();
    surface.set_kernel(kernel);
    let mesh = surface.evaluate_grid(nu, nv).unwrap();
    let diag = lines.diagonal();
    for (k, exact) in exact.iter().enumerate() {
        let (i, j) = (k % nu, k / nu);
        let at = |a: &[f32]| DVec3::new(a[3 * k] as f64, a[3 * k + 1] as f64, a[3 * k + 2] as f64);
        let label = format!("{label} sigma={sigma:e} tolerance={tolerance:e} ({i}, {j})");
        assert_close3(&label, at(&mesh.positions), exact.position, 1e-5 * diag);
        if normal_is_defined(exact, diag) {
            let angle = angle_degrees(at(&mesh.normals), exact.normal());
            assert!(angle <= 0.1, "{label}: normal off by {angle} degrees");
        }
    }
}

/// Random lines on `topology` over the sigma sweep, at two tolerances (one test a topology,
/// so that the test threads share them).
fn check_random_sweep(topology: Topology) {
    let mut rng = Rng::new(31 + topology as u64);
    let lines = random_lines(&mut rng, 60, topology, 0.15);
    for sigma in sigma_sweep(topology, 1.0) {
        // 21 x 19 with tiles of 8: partial tiles on both axes.
        let tolerances = [raglines::DEFAULT_TOLERANCE, 1e-6];
        check_grid(topology.name(), &lines, sigma, &tolerances, 21, 19);
    }
}

tests! {
    fn plane_culling_two_lines_at_a_time_and_four_rectangles_at_once_keep_what_one_at_a_time_does() {
        let mut rng = Rng::new(31);
        for count in [0, 1, 2, 7, 40, 41] {
            let lines: Vec<CullLine> = (0..count)
                .map(|_| {
                    let dir = DVec2::from_angle(rng.range(0.0, 6.3));
                    let sigma = rng.range(0.005, 0.05);
                    CullLine::new(rng.vec2(0.0, 1.0), dir, sigma * rng.range(1.0, 8.0), sigma, rng.range(-1.0, 1.0))
                })
                .collect();
            // Every other line, as a tile's candidates are a subset in order.
            let candidates: Vec<u32> = (0..count as u32).filter(|i| i % 3 != 1).collect();
            let rects: Vec<Rect> = (0..4)
                .map(|_| {
                    let lo = rng.vec2(0.0, 0.9);
                    Rect::spanning(lo, lo + rng.vec2(0.0, 0.05))
                })
                .collect();
            let slack = rng.range(5.0, 30.0);
            // One line at a time, with the scalar bounds.
            let expected = |rect: &Rect| {
                let (mut best, mut best_line) = (f64::INFINITY, 0);
                for &i in &candidates {
                    let upper = rect.plane_bounds(&lines[i as usize]).1;
                    if upper < best {
                        (best, best_line) = (upper, i);
                    }
                }
                let kept: Vec<u32> = candidates
                    .iter()
                    .copied()
                    .filter(|&i| rect.plane_bounds(&lines[i as usize]).0 <= best + slack)
                    .collect();
                ((best, best_line), kept)
            };
            let (mut bounds, mut kept) = (Vec::new(), Vec::new());
            for rect in &rects {
                let best = crate::eval::culling::cull(Topology::Plane, &lines, &candidates, rect, slack, &mut bounds, &mut kept);
                assert_eq!((best, kept.clone()), expected(rect), "{count} lines");
            }
            for n in 1..=4 {
                let (mut scratch, mut lists) = (Vec::new(), Default::default());
                let bests = crate::eval::culling::cull_plane_many(&lines, &candidates, &rects[..n], slack, &mut scratch, &mut lists);
                for k in 0..n {
                    assert_eq!((bests[k], lists[k].clone()), expected(&rects[k]), "{count} lines, {n} rectangles, #{k}");
                }
            }
        }
    }

    fn the_bounds_hold_at_every_point_of_the_rectangle_and_every_image() {
        let mut rng = Rng::new(30);
        for topology in [Topology::Plane, Topology::Cylinder, Topology::Torus] {
            for _ in 0..300 {
                let lines = random_lines(&mut rng, 1, topology, 0.6);
                let g = lines.geometry()[0];
                let sigma = [1e-3, 0.02, 0.1, 0.5, 1.0][rng.next_u64() as usize % 5];
                let smoothness = Smoothness::new(sigma).unwrap().with_stretch(rng.range(0.0, 2.0)).unwrap();
                let sa = g.sigma_along(smoothness);
                let cull = CullLine::new(g.mid, g.dir, sa, sigma, g.weight.ln());
                let form = Exponent::new(&g, smoothness);
                let lo = rng.vec2(0.0, 0.9);
                let rect = Rect::spanning(lo, lo + rng.vec2(0.0, 0.1));
                let (lower, upper) = rect.bounds(topology, &cull);
                if topology == Topology::Plane {
                    // The plane's own loop computes the same numbers.
                    assert_eq!(rect.plane_bounds(&cull), (lower, upper));
                }
                let r_center = nearest_offset(topology, rect.center, g.mid);
                for _ in 0..20 {
                    let q = rect.center + (rng.vec2(-1.0, 1.0) * rect.half);
                    // The nearest image of the centre stays below the upper bound.
                    let e0 = form.at(r_center + (q - rect.center)) - g.weight.ln();
                    assert!(e0 <= upper * (1.0 + 1e-12) + 1e-9, "{topology:?}: E={e0} above upper {upper}");
                    // No image goes below the lower bound.
                    let span = if topology == Topology::Plane { 0 } else { 6 };
                    let v_span = if topology.periodic_v() { span } else { 0 };
                    for ku in -span..=span {
                        for kv in -v_span..=v_span {
                            let r = nearest_offset(topology, q, g.mid) + DVec2::new(ku as f64, kv as f64);
                            let e = form.at(r) - g.weight.ln();
                            assert!(e >= lower - 1e-9 * lower.abs().max(1.0), "{topology:?} sigma={sigma}: image ({ku}, {kv}) E={e} below lower {lower}");
                        }
                    }
                }
            }
        }
    }

    fn culled_plane_grids_match_the_reference_over_the_sigma_sweep() {
        check_random_sweep(Topology::Plane);
    }

    fn culled_cylinder_grids_match_the_reference_over_the_sigma_sweep() {
        check_random_sweep(Topology::Cylinder);
    }

    fn culled_torus_grids_match_the_reference_over_the_sigma_sweep() {
        check_random_sweep(Topology::Torus);
    }

    fn culled_grids_of_the_paper_data_match_the_reference_over_the_sigma_sweep() {
        for name in FIXTURES {
            let f = fixture(name);
            for sigma in sigma_sweep(f.lines.topology(), 1.0) {
                check_grid(name, &f.lines, sigma, &[raglines::DEFAULT_TOLERANCE], 17, 13);
            }
        }
    }

    fn tiles_that_cull_while_building_match_the_reference() {
        // At sigma 0.008 on a 64 x 64 grid (spacing 1/63), 4 x 4 tiles are too wide for
        // float32 (half-diagonal 0.034 > 2 sigma) and 2 x 2 ones are not (0.011): the 2 x 2
        // tiles cull their parent's lines inside the tile build.
        let mut rng = Rng::new(33);
        let lines = random_lines(&mut rng, 300, Topology::Plane, 0.05);
        let sigma = 0.008;
        let prepared = Prepared::new(&lines, Smoothness::new(sigma).unwrap()).unwrap();
        let axis: Vec<f64> = grid::axis(64, false).collect();
        let stats = tiles::for_each_sample(&prepared, &axis, &axis, 1e-9, Kernel::Auto, |_, _, _| {});
        let (four, two) = (16 * 16, 32 * 32);
        assert!(stats.tiles_f32 > four as u64 && stats.tiles_f32 <= two as u64, "{stats:?}");
        let exact = reference_grid(&lines, sigma, (64, 64));
        for tolerance in [raglines::DEFAULT_TOLERANCE, 1e-6] {
            let label = "plane, 2 x 2 tiles";
            compare_grid(label, &lines, sigma, tolerance, (64, 64), Kernel::Auto, &exact);
        }
    }

    fn tiles_with_quarter_terms_match_the_reference() {
        // At sigma 1.1 to 1.6 grid spacings, 4 x 4 tiles (half-diagonal 2.1 spacings) are
        // narrow enough for float32 but most have a few lines too steep for it across the
        // whole tile: those are built again at each 2 x 2 quarter.
        let mut rng = Rng::new(34);
        let n = 96;
        for topology in [Topology::Plane, Topology::Cylinder, Topology::Torus] {
            let lines = random_lines(&mut rng, 300, topology, 0.05);
            for spacings in [1.1, 1.3, 1.6] {
                let sigma = spacings / (n - 1) as f64;
                let prepared = Prepared::new(&lines, Smoothness::new(sigma).unwrap()).unwrap();
                let us: Vec<f64> = grid::axis(n, topology.periodic_u()).collect();
                let vs: Vec<f64> = grid::axis(n, topology.periodic_v()).collect();
                let stats = tiles::for_each_sample(&prepared, &us, &vs, 1e-9, Kernel::Auto, |_, _, _| {});
                let fours = (n / 4) * (n / 4);
                assert!(stats.tiles_quartered * 4 > fours as u64, "{topology:?} sigma={sigma}: {stats:?}");
                let label = format!("{topology:?}, quartered 4 x 4 tiles");
                check_grid_with(&label, &lines, sigma, raglines::DEFAULT_TOLERANCE, (n, n), Kernel::Auto);
            }
        }
    }

    fn culling_skips_most_pairs_at_small_sigma_and_finds_lines_far_away() {
        let mut rng = Rng::new(32);
        let lines = random_lines(&mut rng, 400, Topology::Plane, 0.05);
        let prepared = Prepared::new(&lines, Smoothness::new(0.005).unwrap()).unwrap();
        let axis: Vec<f64> = grid::axis(192, false).collect();
        let mut count = 0;
        let pairs = tiles::for_each_sample(&prepared, &axis, &axis, 1e-9, Kernel::Auto, |_, _, s: raglines::Sample| {
            assert!(s.position.is_finite());
            count += 1;
        })
        .pairs;
        assert_eq!(count, 192 * 192);
        let all = (192 * 192 * 400) as f64;
        assert!((pairs as f64) < 0.05 * all, "culling kept {pairs} of {all} pairs");
        // Tolerance 0 is the exact global sum.
        assert_eq!(tiles::for_each_sample(&prepared, &axis, &axis, 0.0, Kernel::Auto, |_, _, _| {}).pairs, all as u64);
        // Two lines in one part of the square, samples all over it at sigma 1e-4: the tiles
        // far away still find them. (Not much farther: there the lines' extrapolated values
        // outgrow what float32 positions hold to 1e-5 of the data's diagonal.)
        let line = |uv0: [f64; 2], uv1: [f64; 2], p0: [f64; 3], p1: [f64; 3]| raglines::Line {
            uv0: DVec2::from(uv0),
            uv1: DVec2::from(uv1),
            p0: DVec3::from(p0),
            p1: DVec3::from(p1),
        };
        let moved = vec![
            line([0.05, 0.05], [0.15, 0.05], [0.0, 0.0, 0.0], [1.0, 0.0, 0.5]),
            line([0.05, 0.1], [0.05, 0.2], [0.0, 1.0, 0.0], [0.0, 2.0, 1.0]),
        ];
        check_grid("far corner", &LineSet::new(moved, Topology::Plane).unwrap(), 1e-4, &[1e-9], 9, 9);
    }
}
