//! The distance report: exact on a surface known in closed form, and checked inputs.

use crate::common::*;
use glam::{DVec2, DVec3};
use raglines::{Line, LineSet, Smoothness, Surface, Topology};

tests! {
    fn distances_to_a_single_lines_extension_are_exact() {
        // One line: the surface is its linear extension F(u, v) = (2u, 0, 0) everywhere, so a
        // point (2u, 0, h) at (u, v) is |h| away.
        let line = Line { p0: DVec3::ZERO, p1: DVec3::new(2.0, 0.0, 0.0), uv0: DVec2::new(0.0, 0.5), uv1: DVec2::new(1.0, 0.5) };
        let set = LineSet::new(vec![line], Topology::Plane).unwrap();
        let surface = Surface::new(set, Smoothness::new(0.05).unwrap()).unwrap();
        let mut rng = Rng::new(2);
        let uv: Vec<DVec2> = (0..500).map(|_| rng.vec2(-0.5, 1.5)).collect();
        let heights: Vec<f64> = (0..500).map(|k| if k == 321 { 0.75 } else { rng.range(-0.5, 0.5) }).collect();
        let points: Vec<DVec3> = uv.iter().zip(&heights).map(|(q, &h)| DVec3::new(2.0 * q.x, 0.0, h)).collect();
        let report = surface.distance_to_points(&points, &uv).unwrap();
        let rms = (heights.iter().map(|h| h * h).sum::<f64>() / 500.0).sqrt();
        assert_close("rms", report.rms, rms, 1e-12);
        assert_close("max", report.max, 0.75, 1e-12);
        assert_eq!((report.max_vertex, report.count), (321, 500));
        let (lo, hi) = points.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        assert_close("diagonal", report.diagonal, (hi - lo).length(), 1e-12);
        assert_close("relative rms", report.relative_rms(), rms / report.diagonal, 1e-15);
    }

    fn distances_match_the_exact_sum_on_every_topology() {
        let mut rng = Rng::new(8);
        for topology in [Topology::Plane, Topology::Cylinder, Topology::Torus, Topology::Sphere] {
            let lines = random_lines(&mut rng, 300, topology, 0.05);
            let uv: Vec<DVec2> = (0..400).map(|_| rng.vec2(0.0, 1.0)).collect();
            let points: Vec<DVec3> = (0..400).map(|_| rng.vec3(-1.0, 1.0)).collect();
            for sigma in [0.003, 0.03, 0.3] {
                let mut surface = Surface::new(lines.clone(), Smoothness::new(sigma).unwrap()).unwrap();
                let culled = surface.distance_to_points(&points, &uv).unwrap();
                surface.set_tolerance(0.0).unwrap();
                let exact = surface.distance_to_points(&points, &uv).unwrap();
                let label = format!("{} sigma={sigma}", topology.name());
                assert_close(&label, culled.rms, exact.rms, 1e-9 * exact.diagonal);
                assert_close(&label, culled.max, exact.max, 1e-9 * exact.diagonal);
            }
        }
    }

    fn distance_inputs_are_checked() {
        let line = Line { p0: DVec3::ZERO, p1: DVec3::X, uv0: DVec2::ZERO, uv1: DVec2::X };
        let surface = Surface::new(LineSet::new(vec![line], Topology::Plane).unwrap(), Smoothness::new(0.1).unwrap()).unwrap();
        let err = surface.distance_to_points(&[DVec3::ZERO], &[]).unwrap_err().to_string();
        assert!(err.contains("different lengths (1 and 0)"), "{err}");
        let err = surface.distance_to_points(&[], &[]).unwrap_err().to_string();
        assert!(err.contains("points: no points"), "{err}");
        let err = surface.distance_to_points(&[DVec3::new(0.0, f64::NAN, 0.0)], &[DVec2::ZERO]).unwrap_err().to_string();
        assert!(err.contains("points[1]"), "{err}");
    }
}
