//! The float32 vector kernel: its `exp` against float64, and whole grids it evaluates against
//! the reference, on whichever build runs the tests (simd128 or baseline).

use crate::eval::flat::{self as tiles, Prepared};
use crate::eval::lanes::{F32x4, EXP2_FLUSH};
use crate::eval::normal_writer::{FourSamples, GridVisit};
use crate::eval::tiling::Kernel;
use crate::test_support::*;
use glam::{DVec2, DVec3};
use raglines::{grid, reference, Sample, Smoothness, Topology};

/// The float32 results as the package stores them (the mesh writer's way: four lanes at a
/// time where the float32 kernel finished them), given to a check of `(i, j, position,
/// normal)`.
struct Stored<'a>(&'a mut dyn FnMut(usize, usize, DVec3, DVec3));

impl GridVisit for Stored<'_> {
    fn sample(&mut self, i: usize, j: usize, s: Sample) {
        let stored = |x: DVec3| x.as_vec3().as_dvec3();
        (self.0)(i, j, stored(s.position), stored(s.normal()));
    }

    fn four(&mut self, at: &[(usize, usize)], samples: &FourSamples) {
        let wide = |x: [f32; 3]| DVec3::new(x[0].into(), x[1].into(), x[2].into());
        for (&(i, j), (p, n)) in at.iter().zip(samples.positions_normals()) {
            (self.0)(i, j, wide(p), wide(n));
        }
    }
}

tests! {
    fn exp2_neg_has_relative_error_below_2e_7_and_no_denormals() {
        let mut worst: f64 = 0.0;
        // A fine sweep of [-1, 1] (every reduction r, both roundings of n), then a coarser one
        // down to the flush and past it.
        let mut xs: Vec<f32> = (-(1 << 20)..=(1 << 20)).map(|k| k as f32 / (1 << 20) as f32).collect();
        let mut x = -30.0f32;
        while x < 130.0 {
            xs.extend([x, x + 0.0013, x + 0.0057, x + 0.0091]);
            x += 0.0173;
        }
        xs.extend([EXP2_FLUSH, f32::from_bits(EXP2_FLUSH.to_bits() - 1), 0.5, -0.5, 123.5, -29.5]);
        for lanes in xs.chunks_exact(4) {
            let got = F32x4::from_array([lanes[0], lanes[1], lanes[2], lanes[3]]).exp2_neg().to_array();
            for (k, &xk) in lanes.iter().enumerate() {
                let exact = (-(xk as f64)).exp2();
                if xk >= EXP2_FLUSH {
                    assert_eq!(got[k], 0.0, "2^-{xk} is flushed to 0");
                } else {
                    assert!(got[k].is_normal(), "2^-{xk} = {} is not a normal float", got[k]);
                    let error = ((got[k] as f64) - exact).abs() / exact;
                    assert!(error < 2e-7, "2^-{xk}: relative error {error:e}");
                    worst = worst.max(error);
                }
            }
        }
        assert!(worst > 0.0 && worst < 2e-7, "worst relative error {worst:e}");
        let special = F32x4::from_array([f32::NAN, f32::INFINITY, 1e30, 0.0]).exp2_neg().to_array();
        assert_eq!(special[..3], [0.0, 0.0, 0.0]);
        assert!((special[3] - 1.0).abs() <= 2e-7, "2^0 = {}", special[3]);
    }

    fn the_float32_kernel_matches_the_reference_where_it_runs() {
        let mut rng = Rng::new(40);
        // Grids fine enough that tiles (8 x 8 samples, or 4 x 4 at sigma 0.008) are at most
        // two sigma wide.
        for (topology, sigma) in [(Topology::Plane, 0.008), (Topology::Plane, 0.05), (Topology::Plane, 0.3), (Topology::Cylinder, 0.08), (Topology::Torus, 0.1)] {
            let lines = random_lines(&mut rng, 150, topology, 0.1);
            let smoothness = Smoothness::new(sigma).unwrap();
            let prepared = Prepared::new(&lines, smoothness).unwrap();
            let (nu, nv) = (160, 150);
            let us: Vec<f64> = grid::axis(nu, topology.periodic_u()).collect();
            let vs: Vec<f64> = grid::axis(nv, topology.periodic_v()).collect();
            let diag = lines.diagonal();
            let mut worst = (0.0f64, 0.0f64);
            let mut check = |i: usize, j: usize, p: DVec3, n: DVec3| {
                let exact = reference::evaluate(&lines, smoothness, DVec2::new(us[i], vs[j]));
                let label = format!("{topology:?} sigma={sigma} ({i}, {j})");
                assert_close3(&label, p, exact.position, 1e-5 * diag);
                worst.0 = worst.0.max((p - exact.position).length() / diag);
                if normal_is_defined(&exact, diag) {
                    let angle = angle_degrees(n, exact.normal());
                    assert!(angle < 0.1, "{label}: normal off by {angle} degrees");
                    worst.1 = worst.1.max(angle);
                }
            };
            let stats = tiles::for_each_sample(&prepared, &us, &vs, raglines::DEFAULT_TOLERANCE, Kernel::Auto, Stored(&mut check));
            eprintln!("{topology:?} sigma={sigma}: worst position {:e} of the diagonal, normal {:e} degrees", worst.0, worst.1);
            let tiles = stats.tiles_f32 + stats.tiles_f64;
            assert!(stats.tiles_f32 * 10 >= tiles * 9, "{topology:?} sigma={sigma}: only {} of {tiles} tiles in float32", stats.tiles_f32);
            assert!(worst.0 < 1e-5 && worst.1 < 0.1, "{worst:?}");
        }
    }

    fn tiles_too_wide_for_float32_fall_back_to_float64() {
        // At sigma 1e-3 a tile of a 64 x 64 grid is 100 sigma wide: float32 would misweight
        // competing lines, so every tile takes the float64 kernel.
        let f = fixture("table1");
        let prepared = Prepared::new(&f.lines, Smoothness::new(1e-3).unwrap()).unwrap();
        let axis: Vec<f64> = grid::axis(64, false).collect();
        let stats = tiles::for_each_sample(&prepared, &axis, &axis, 1e-9, Kernel::Auto, |_, _, s: raglines::Sample| assert!(s.position.is_finite()));
        assert_eq!(stats.tiles_f32, 0);
        // Each 8 x 8 tile was split twice, down to 2 x 2, before giving up on float32.
        assert_eq!(stats.tiles_f64, 32 * 32);
        let _ = DVec3::ZERO;
    }

    fn lane_normals_match_float64_normals_of_the_same_derivatives() {
        // Random derivatives over 60 orders of magnitude, where float32 products of the raw
        // components would overflow or underflow, against the float64 normal of the same
        // (float32) numbers; then the degenerate cases.
        let mut rng = Rng::new(17);
        let component = |rng: &mut Rng| ((rng.unit() - 0.5) * 2.0) as f32;
        let mut worst: f64 = 0.0;
        for round in 0..2000 {
            let scale = |rng: &mut Rng| 10f32.powf((rng.unit() as f32 - 0.5) * 60.0);
            let (su, sv) = (scale(&mut rng), scale(&mut rng));
            let lanes = |s: f32, rng: &mut Rng| {
                [0, 1, 2].map(|_| F32x4::from_array([0, 1, 2, 3].map(|_| s * component(rng))))
            };
            let (du, dv) = (lanes(su, &mut rng), lanes(sv, &mut rng));
            let position = lanes(1.0, &mut rng);
            let reference = DVec3::new(3.0, -2.0, 0.5) * round as f64;
            let four = FourSamples::Lanes { reference, position, du, dv };
            for (k, (p, n)) in four.positions_normals().into_iter().enumerate() {
                let sample = four.sample(k);
                assert_eq!(p, sample.position.as_vec3().to_array(), "the position is the float64 sum's");
                let exact = sample.normal();
                let n = DVec3::new(n[0].into(), n[1].into(), n[2].into());
                let sine = sample.du.normalize().cross(sample.dv.normalize()).length();
                // (The float64 rule also drops normals of derivatives whose lengths differ by
                // more than about 1e10, relative to the larger; the lanes scale each first.)
                if sine > 1e-3 && exact != DVec3::ZERO {
                    let angle = angle_degrees(n, exact);
                    assert!(angle < 1e-3 && (n.length() - 1.0).abs() < 1e-6, "du {} dv {}: {angle} degrees", sample.du, sample.dv);
                    worst = worst.max(angle);
                }
            }
        }
        eprintln!("worst lane normal: {worst:e} degrees");
        // Nearly parallel: a sine of 1e-4 keeps its normal, 1e-8 is float32 noise and has none.
        for (sine, defined) in [(1e-4f32, true), (1e-8, false)] {
            let (du, dv) = ([1.0f32, 0.0, 0.0], [1.0f32, sine, 0.0]);
            let v = |x: [f32; 3]| x.map(F32x4::splat);
            let four = FourSamples::Lanes { reference: DVec3::ZERO, position: v([0.0; 3]), du: v(du), dv: v(dv) };
            let [(_, n), ..] = four.positions_normals();
            let want = if defined { 1.0 } else { 0.0 };
            assert!(n[0] == 0.0 && n[1] == 0.0 && (n[2] - want).abs() < 1e-6, "sine {sine}: {n:?}");
        }
        // Non-finite derivatives: no normal, never a NaN.
        for bad in [f32::INFINITY, f32::NAN] {
            let v = |x: [f32; 3]| x.map(F32x4::splat);
            let four = FourSamples::Lanes { reference: DVec3::ZERO, position: v([0.0; 3]), du: v([bad, 1.0, 0.0]), dv: v([0.0, 1.0, 2.0]) };
            for (_, n) in four.positions_normals() {
                assert_eq!(n, [0.0; 3], "du with {bad}");
            }
        }
        // A zero derivative, and derivatives exactly parallel: no normal, as in float64.
        let v = |x: [f32; 3]| x.map(F32x4::splat);
        for (du, dv) in [([0.0; 3], [1.0, 2.0, 3.0]), ([1.0, 2.0, 3.0], [-2.0, -4.0, -6.0]), ([0.0; 3], [0.0; 3])] {
            let four = FourSamples::Lanes { reference: DVec3::ZERO, position: v([0.0; 3]), du: v(du), dv: v(dv) };
            assert_eq!(four.sample(0).normal(), DVec3::ZERO);
            for (_, n) in four.positions_normals() {
                assert_eq!(n, [0.0; 3], "du {du:?} dv {dv:?}");
            }
        }
    }
}
