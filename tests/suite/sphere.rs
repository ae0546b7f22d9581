//! The sphere domain: the grid against the exact reference, closed with no seam and no pole,
//! and blind to how the parameter sphere is turned.

use crate::common::*;
use glam::{DMat3, DVec2, DVec3};
use raglines::{grid, reference, LineSet, Parametrization, Smoothness, Surface, Topology};
use raglines::{sphere_point, sphere_uv};

fn at(a: &[f32], vertex: usize) -> DVec3 {
    DVec3::new(
        a[3 * vertex] as f64,
        a[3 * vertex + 1] as f64,
        a[3 * vertex + 2] as f64,
    )
}

/// A rotation from three angles.
fn rotation(x: f64, y: f64, z: f64) -> DMat3 {
    DMat3::from_rotation_z(z) * DMat3::from_rotation_y(y) * DMat3::from_rotation_x(x)
}

tests! {
    fn sphere_grid_matches_reference() {
        let (_, lines) = bumpy_sphere(1, 0.1, 7);
        let diag = lines.diagonal();
        let (nu, nv) = (20, 11);
        let us: Vec<f64> = grid::axis(nu, true).collect();
        let vs: Vec<f64> = grid::axis(nv, false).collect();
        for sigma in [1e-3, 0.01, 0.03, 0.1, 0.3, 1.0] {
            let smoothness = Smoothness::new(sigma).unwrap();
            let surface = Surface::new(lines.clone(), smoothness).unwrap();
            let mesh = surface.evaluate_grid(nu, nv).unwrap();
            assert_eq!(mesh.indices.len(), nu * (nv - 1) * 6);
            let mut compared = 0;
            for (j, &v) in vs.iter().enumerate() {
                for (i, &u) in us.iter().enumerate() {
                    let exact = reference::evaluate(&lines, smoothness, DVec2::new(u, v));
                    let label = format!("sigma={sigma} grid ({i}, {j})");
                    let k = j * nu + i;
                    assert_close3(&label, at(&mesh.positions, k), exact.position, 1e-5 * diag);
                    if normal_is_defined(&exact, diag) {
                        let angle = angle_degrees(at(&mesh.normals, k), exact.normal());
                        assert!(angle <= 0.1, "{label}: normal off by {angle} degrees");
                        compared += 1;
                    }
                }
            }
            if sigma >= 0.01 {
                assert!(compared > nu * nv / 2, "sigma={sigma}: only {compared} normals compared");
            }
        }
    }

    fn culling_drops_work_on_the_sphere_but_not_accuracy() {
        let (_, lines) = bumpy_sphere(3, 0.05, 3);
        let smoothness = Smoothness::new(0.01).unwrap();
        let mut surface = Surface::new(lines.clone(), smoothness).unwrap();
        let (nu, nv) = (96, 49);
        let culled = surface.evaluate_grid(nu, nv).unwrap();
        surface.set_tolerance(0.0).unwrap();
        let exact = surface.evaluate_grid(nu, nv).unwrap();
        assert!(
            culled.pairs * 3 < exact.pairs,
            "culling kept {} of {} pairs",
            culled.pairs,
            exact.pairs
        );
        let diag = lines.diagonal();
        for k in 0..nu * nv {
            assert_close3(&format!("vertex {k}"), at(&culled.positions, k), at(&exact.positions, k), 1e-5 * diag);
        }
    }

    fn sphere_surface_is_closed_with_no_seam_and_no_pole() {
        let (_, lines) = bumpy_sphere(2, 0.1, 11);
        let diag = lines.diagonal();
        for sigma in [0.005, 0.02, 0.1] {
            let surface = Surface::new(lines.clone(), Smoothness::new(sigma).unwrap()).unwrap();
            let (nu, nv) = (24, 13);
            let mesh = surface.evaluate_grid(nu, nv).unwrap();
            // Each pole row is one point with one normal.
            for j in [0, nv - 1] {
                for i in 1..nu {
                    let label = format!("sigma={sigma} pole row {j}, vertex {i}");
                    assert_close3(&label, at(&mesh.positions, j * nu + i), at(&mesh.positions, j * nu), 1e-7 * diag);
                    let angle = angle_degrees(at(&mesh.normals, j * nu + i), at(&mesh.normals, j * nu));
                    assert!(angle < 0.01, "{label}: normal turns by {angle} degrees");
                }
            }
            // Near a pole and across the seam, the surface and its normal are continuous.
            for (a, b) in [
                (DVec2::new(0.0, 0.0), DVec2::new(0.3, 1e-7)),
                (DVec2::new(0.7, 1.0), DVec2::new(0.1, 1.0 - 1e-7)),
                (DVec2::new(1e-9, 0.4), DVec2::new(1.0 - 1e-9, 0.4)),
            ] {
                let (sa, sb) = (surface.evaluate(a), surface.evaluate(b));
                let label = format!("sigma={sigma} {a} vs {b}");
                assert_close3(&label, sa.position, sb.position, 1e-6 * diag);
                let angle = angle_degrees(sa.normal(), sb.normal());
                assert!(angle < 0.01, "{label}: normal turns by {angle} degrees");
            }
            // Normals point outwards all round (the grid's winding agrees with them).
            for k in 0..nu * nv {
                let (p, n) = (at(&mesh.positions, k), at(&mesh.normals, k));
                assert!(p.dot(n) > 0.0, "sigma={sigma}: vertex {k} normal {n} points inwards at {p}");
            }
        }
    }

    fn turning_the_parameter_sphere_turns_nothing() {
        let (_, lines) = bumpy_sphere(1, 0.2, 5);
        let turn = rotation(0.3, -1.1, 2.0);
        let turned = |q: DVec2| sphere_uv(turn * sphere_point(q));
        let turned_lines = LineSet::new(
            lines
                .lines()
                .iter()
                .map(|l| raglines::Line { uv0: turned(l.uv0), uv1: turned(l.uv1), ..*l })
                .collect(),
            Topology::Sphere,
        )
        .unwrap();
        let diag = lines.diagonal();
        let mut rng = Rng::new(9);
        for sigma in [0.01, 0.1, 1.0] {
            let smoothness = Smoothness::new(sigma).unwrap();
            let (a, b) = (
                Surface::new(lines.clone(), smoothness).unwrap(),
                Surface::new(turned_lines.clone(), smoothness).unwrap(),
            );
            for _ in 0..50 {
                let q = DVec2::new(rng.unit(), rng.unit());
                let label = format!("sigma={sigma} at {q}");
                let (sa, sb) = (a.evaluate(q), b.evaluate(turned(q)));
                assert_close3(&label, sb.position, sa.position, 1e-9 * diag);
                let angle = angle_degrees(sa.normal(), sb.normal());
                assert!(angle < 1e-4, "{label}: normal turns by {angle} degrees");
            }
        }
    }

    fn icosphere_edges_give_a_round_closed_surface() {
        // A unit icosphere's edges are chords at most 0.2% inside the sphere (its edges span
        // 0.16 rad at 3 subdivisions): at small sigma the surface passes through the vertices
        // and stays within 1% of the unit sphere everywhere.
        let (mesh, lines) = bumpy_sphere(3, 0.0, 1);
        let uv = Parametrization::Spherical(None).apply(&mesh).unwrap().uv;
        let surface = Surface::new(lines, Smoothness::new(0.005).unwrap()).unwrap();
        for (i, (&p, &q)) in mesh.positions.iter().zip(&uv).enumerate() {
            assert_close3(&format!("vertex {i}"), surface.evaluate(q).position, p, 0.003);
        }
        let grid = surface.evaluate_grid(64, 33).unwrap();
        for k in 0..64 * 33 {
            let radius = at(&grid.positions, k).length();
            assert!((radius - 1.0).abs() < 0.01, "vertex {k} at radius {radius}");
        }
    }
}
