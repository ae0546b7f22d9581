//! The paper's data sets (Tables 1-4): the transcription, and the symmetries of the data that
//! the surfaces must keep.

use crate::common::*;
use glam::{DVec2, DVec3};
use raglines::{HeightField, Smoothness, Surface, Topology};

fn surfaces(f: &Fixture) -> Vec<Surface> {
    f.sigmas
        .iter()
        .map(|&s| Surface::new(f.lines.clone(), Smoothness::new(s).unwrap()).unwrap())
        .collect()
}

tests! {
    fn the_tables_are_transcribed_with_their_topologies() {
        let expected = [("table1", 7, Topology::Plane), ("table2", 12, Topology::Cylinder), ("table3", 20, Topology::Cylinder), ("table4", 16, Topology::Torus)];
        for (name, n, topology) in expected {
            let f = fixture(name);
            assert_eq!((f.lines.len(), f.lines.topology()), (n, topology), "{name}");
            assert!(!f.sigmas.is_empty(), "{name} names the sigmas of its figures");
        }
        // Table 1's u, v come from the bounding box [-50, 50]^2 (eqs. 20-25).
        let t1 = fixture("table1");
        let line5 = t1.lines.lines()[4];
        assert_eq!((line5.uv0, line5.uv1), (DVec2::new(0.51, 0.51), DVec2::new(1.0, 1.0)));
        // Table 4: the closing edge (4, 1) of each square runs from u = 0.75 the short way,
        // to 1.0, as SPEC.md says.
        let t4 = fixture("table4");
        for square in 0..4 {
            let g = t4.lines.geometry()[4 * square + 3];
            assert_close(&format!("square {square} closing edge length"), g.length, 0.25, 1e-15);
            assert_close(&format!("square {square} closing edge midpoint"), g.mid.x, 0.875, 1e-15);
            assert_eq!(g.dir, DVec2::X);
        }
    }

    fn table1_surfaces_are_mirror_symmetric_in_x() {
        // Mirroring x maps lines 5 <-> 6 and 2 <-> 4 and reverses 1, 3 and 7: the surface
        // must mirror too, F(1 - u, v) = (-Fx, Fy, Fz)(u, v).
        let f = fixture("table1");
        let mut rng = Rng::new(20);
        let mirror = DVec3::new(-1.0, 1.0, 1.0);
        for s in surfaces(&f) {
            for _ in 0..40 {
                let q = rng.vec2(0.0, 1.0);
                let a = s.evaluate(q).position;
                let b = s.evaluate(DVec2::new(1.0 - q.x, q.y)).position;
                assert_close3(&format!("sigma={} q={q}", s.smoothness().sigma), b, a * mirror, 1e-9 * f.lines.diagonal());
            }
        }
        let FlatLines { p0, p1, .. } = fixture_arrays(&f.json);
        let field = HeightField::from_arrays(&p0, &p1, Smoothness::new(f.height_field_sigmas[0]).unwrap()).unwrap();
        for _ in 0..40 {
            let q = rng.vec2(-50.0, 50.0);
            assert_close("height field mirror", field.height(-q.x, q.y), field.height(q.x, q.y), 1e-9);
        }
        // The ridges: above the centre the field is high, at the frame it is low (Fig. 2b).
        assert!(field.height(0.0, 5.0) > 30.0 && field.height(-49.0, 0.0).abs() < 5.0);
    }

    fn the_cube_surfaces_turn_with_the_cube() {
        // A quarter turn of the cube about its vertical axis is a quarter period in u.
        let turn = |p: DVec3| DVec3::new(p.y, 1.0 - p.x, p.z);
        let mut rng = Rng::new(21);
        for name in ["table2", "table3"] {
            let f = fixture(name);
            for s in surfaces(&f) {
                for _ in 0..30 {
                    let q = rng.vec2(0.0, 1.0);
                    let a = s.evaluate(q).position;
                    let b = s.evaluate(q + DVec2::new(0.25, 0.0)).position;
                    assert_close3(&format!("{name} sigma={} q={q}", s.smoothness().sigma), b, turn(a), 1e-9);
                }
            }
        }
    }

    fn the_torus_turns_with_its_squares() {
        // A quarter turn about z maps each square onto the next: a quarter period in v.
        let turn = |p: DVec3| DVec3::new(p.y, -p.x, p.z);
        let f = fixture("table4");
        let mut rng = Rng::new(22);
        for s in surfaces(&f) {
            for _ in 0..30 {
                let q = rng.vec2(0.0, 1.0);
                let a = s.evaluate(q).position;
                let b = s.evaluate(q + DVec2::new(0.0, 0.25)).position;
                assert_close3(&format!("sigma={} q={q}", s.smoothness().sigma), b, turn(a), 1e-9);
            }
        }
    }
}
