//! The periodic images of a line's Gaussian: every image that matters is summed, once.

use crate::eval::gaussian::{for_each_image, least_image_exponent, nearest_offset, Exponent};
use crate::test_support::*;
use glam::DVec2;
use raglines::{Smoothness, Topology};

tests! {
    fn image_enumeration_keeps_every_image_that_matters() {
        // Against brute force over a wide window of shifts: every image within the slack of
        // the nearest one is visited, and none is visited twice.
        let mut rng = Rng::new(16);
        for topology in [Topology::Cylinder, Topology::Torus] {
            for _ in 0..200 {
                let lines = random_lines(&mut rng, 1, topology, 0.7);
                let g = lines.geometry()[0];
                let sigma = [1e-3, 0.05, 0.3, 1.0][rng.next_u64() as usize % 4];
                let stretch = rng.range(0.0, 3.0);
                let smoothness = Smoothness::new(sigma).unwrap().with_stretch(stretch).unwrap();
                let form = Exponent::new(&g, smoothness);
                let q = rng.vec2(-2.0, 3.0);
                let r0 = nearest_offset(topology, q, g.mid);
                let slack = 40.0;
                let mut visited = Vec::new();
                for_each_image(topology, &form, r0, form.at(r0) + slack, |r| {
                    let k = (r - r0).round();
                    assert!((r - r0 - k).length() < 1e-9, "shift {} is not whole", r - r0);
                    visited.push((k.x as i64, k.y as i64));
                });
                visited.sort();
                let budget = form.at(r0) + slack;
                let kv_range = if topology.periodic_v() { -60..=60 } else { 0..=0 };
                for ku in -60..=60 {
                    for kv in kv_range.clone() {
                        let k = DVec2::new(ku as f64, kv as f64);
                        let count = visited.partition_point(|s| *s <= (ku, kv))
                            - visited.partition_point(|s| *s < (ku, kv));
                        if form.at(r0 + k) <= budget {
                            assert_eq!(count, 1, "{topology:?} sigma={sigma} image {k} (E={} <= {budget}) visited {count} times", form.at(r0 + k));
                        } else {
                            assert!(count <= 1, "image {k} visited {count} times");
                        }
                    }
                }
            }
        }
    }

    fn the_least_image_exponent_is_the_least_over_every_image() {
        // Against brute force over a wide window, at sigmas where a far, stretched line's
        // heaviest image lies many periods from its nearest one.
        let mut rng = Rng::new(17);
        for topology in [Topology::Plane, Topology::Cylinder, Topology::Torus] {
            for _ in 0..300 {
                let lines = random_lines(&mut rng, 1, topology, 0.7);
                let g = lines.geometry()[0];
                let sigma = [1e-4, 1e-3, 0.05, 1.0][rng.next_u64() as usize % 4];
                let stretch = rng.range(0.0, 3.0);
                let smoothness = Smoothness::new(sigma).unwrap().with_stretch(stretch).unwrap();
                let form = Exponent::new(&g, smoothness);
                let r0 = nearest_offset(topology, rng.vec2(0.0, 1.0), g.mid);
                let least = least_image_exponent(topology, &form, r0);
                let span = |periodic: bool| if periodic { -400..=400 } else { 0..=0 };
                let mut brute = f64::INFINITY;
                for ku in span(topology.periodic_u()) {
                    for kv in span(topology.periodic_v()) {
                        brute = brute.min(form.at(r0 + DVec2::new(ku as f64, kv as f64)));
                    }
                }
                assert!(least <= form.at(r0));
                assert!((least - brute).abs() <= 1e-9 * brute.max(1.0), "{topology:?} sigma={sigma}: {least} against {brute}");
            }
        }
    }
}
