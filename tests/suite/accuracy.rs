//! The package's evaluator against the exact float64 reference, over SPEC.md's sigma sweep.

use crate::common::*;
use glam::{DVec2, DVec3};
use raglines::reference;
use raglines::{grid, HeightField, LineSet, PlanarDomain, Smoothness, Surface, Topology};

/// SPEC.md: positions within 1e-5 of the bounding-box diagonal.
const POSITION_TOLERANCE: f64 = 1e-5;
/// SPEC.md: normals within 0.1 degree where the cross product is not tiny.
const NORMAL_TOLERANCE_DEGREES: f64 = 0.1;

/// Compares `Surface::evaluate_at` (float32 out) with the reference at every point.
fn check_positions(label: &str, lines: &LineSet, sigma: f64, points: &[DVec2]) {
    let smoothness = Smoothness::new(sigma).unwrap();
    let surface = Surface::new(lines.clone(), smoothness).unwrap();
    let u: Vec<f64> = points.iter().map(|p| p.x).collect();
    let v: Vec<f64> = points.iter().map(|p| p.y).collect();
    let fast = surface.evaluate_at(&u, &v).unwrap();
    let tolerance = POSITION_TOLERANCE * lines.diagonal();
    for (k, q) in points.iter().enumerate() {
        let exact = reference::evaluate(lines, smoothness, *q).position;
        let got = DVec3::new(
            fast[3 * k] as f64,
            fast[3 * k + 1] as f64,
            fast[3 * k + 2] as f64,
        );
        assert_close3(
            &format!("{label} sigma={sigma:e} at {q}"),
            got,
            exact,
            tolerance,
        );
    }
}

fn sweep_random(topology: Topology, seed: u64) {
    let mut rng = Rng::new(seed);
    for (n, max_len) in [(1, 0.5), (5, 0.3), (40, 0.2)] {
        let lines = random_lines(&mut rng, n, topology, max_len);
        let points = sample_points(&mut rng, topology, 7, 20);
        for sigma in sigma_sweep(topology, 1.0) {
            check_positions(
                &format!("{} random N={n}", topology.name()),
                &lines,
                sigma,
                &points,
            );
        }
    }
}

tests! {
    fn random_plane_lines_match_reference_over_sigma_sweep() {
        sweep_random(Topology::Plane, 1);
    }

    fn random_cylinder_lines_match_reference_over_sigma_sweep() {
        sweep_random(Topology::Cylinder, 2);
    }

    fn random_torus_lines_match_reference_over_sigma_sweep() {
        sweep_random(Topology::Torus, 3);
    }

    fn paper_tables_match_reference_over_sigma_sweep() {
        let mut rng = Rng::new(4);
        for name in FIXTURES {
            let f = fixture(name);
            let points = sample_points(&mut rng, f.lines.topology(), 9, 30);
            for sigma in sigma_sweep(f.lines.topology(), 1.0) {
                check_positions(name, &f.lines, sigma, &points);
            }
        }
    }

    fn grid_positions_and_normals_match_reference() {
        for name in FIXTURES {
            let f = fixture(name);
            let topology = f.lines.topology();
            let diag = f.lines.diagonal();
            let mut sigmas = f.sigmas.clone();
            sigmas.extend([1e-3, 0.3]);
            for sigma in sigmas {
                let smoothness = Smoothness::new(sigma).unwrap();
                let surface = Surface::new(f.lines.clone(), smoothness).unwrap();
                let (nu, nv) = (21, 17);
                let mesh = surface.evaluate_grid(nu, nv).unwrap();
                let us: Vec<f64> = grid::axis(nu, topology.periodic_u()).collect();
                let vs: Vec<f64> = grid::axis(nv, topology.periodic_v()).collect();
                let mut compared = 0;
                for (j, &v) in vs.iter().enumerate() {
                    for (i, &u) in us.iter().enumerate() {
                        let k = 3 * (j * nu + i);
                        let exact = reference::evaluate(&f.lines, smoothness, DVec2::new(u, v));
                        let at = |a: &[f32]| DVec3::new(a[k] as f64, a[k + 1] as f64, a[k + 2] as f64);
                        let label = format!("{name} sigma={sigma} grid ({i}, {j})");
                        assert_close3(&label, at(&mesh.positions), exact.position, POSITION_TOLERANCE * diag);
                        if normal_is_defined(&exact, diag) {
                            let angle = angle_degrees(at(&mesh.normals), exact.normal());
                            assert!(angle <= NORMAL_TOLERANCE_DEGREES, "{label}: normal off by {angle} degrees");
                            compared += 1;
                        }
                    }
                }
                // At the figures' sigmas most of the grid has a normal to compare. (At tiny sigma
                // the surface away from the lines is one line's linear extension, a ruled strip
                // whose cross product vanishes: nothing to compare there.)
                if f.sigmas.contains(&sigma) {
                    assert!(compared > nu * nv / 4, "{name} sigma={sigma}: only {compared} normals compared");
                }
            }
        }
    }

    fn height_field_matches_reference_over_sigma_sweep() {
        let f = fixture("table1");
        let FlatLines { p0, p1, .. } = fixture_arrays(&f.json);
        // The height field's domain is the xy bounding box, 100 wide: sigma 0.01 to 1000.
        let mut rng = Rng::new(5);
        let points: Vec<DVec2> = (0..60).map(|_| rng.vec2(-60.0, 60.0)).chain([DVec2::new(400.0, -300.0)]).collect();
        for sigma in sigma_sweep(Topology::Plane, 100.0) {
            let smoothness = Smoothness::new(sigma).unwrap();
            let field = HeightField::from_arrays(&p0, &p1, smoothness).unwrap();
            let lines = field.surface().lines();
            let tolerance = POSITION_TOLERANCE * lines.diagonal();
            let x: Vec<f64> = points.iter().map(|p| p.x).collect();
            let y: Vec<f64> = points.iter().map(|p| p.y).collect();
            let heights = field.evaluate_at(&x, &y).unwrap();
            for (k, q) in points.iter().enumerate() {
                let exact = reference::evaluate(lines, smoothness, *q).position.z;
                assert_close(&format!("height sigma={sigma} at {q}"), heights[k] as f64, exact, tolerance);
            }
            // The grid samples the same function, y outer.
            let domain = PlanarDomain::new(-50.0, 50.0, -50.0, 50.0).unwrap();
            let grid = field.evaluate_grid(domain, 5, 3).unwrap();
            let exact = reference::evaluate(lines, smoothness, DVec2::new(25.0, 0.0)).position.z;
            assert_close(&format!("height grid sigma={sigma}"), grid[5 + 3] as f64, exact, tolerance);
        }
    }

    fn far_from_every_line_the_surface_is_finite_and_exact() {
        // Every Gaussian underflows (hundreds of thousands of sigma away), in f32 and in f64.
        let f = fixture("table1");
        let smoothness = Smoothness::new(1e-4).unwrap();
        let surface = Surface::new(f.lines.clone(), smoothness).unwrap();
        for q in [DVec2::new(30.0, -40.0), DVec2::new(0.5, 0.3), DVec2::new(-1e3, 1e3)] {
            let fast = surface.evaluate(q);
            let exact = reference::evaluate(&f.lines, smoothness, q);
            assert!(fast.position.is_finite() && fast.du.is_finite() && fast.dv.is_finite(), "{q}: {fast:?}");
            assert_close3(&format!("far {q}"), fast.position, exact.position, 1e-9 * exact.position.length().max(f.lines.diagonal()));
        }
    }
}
