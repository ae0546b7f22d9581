//! The sphere engine's float32 tiles against the reference, and bands of rows cut at its
//! tiles.

use crate::eval::sphere::{Prepared as SphereKernel, Scratch as SphereScratch, SPHERE_TILE};
use crate::eval::tiling::Kernel;
use crate::test_support::*;
use glam::DVec2;
use raglines::{grid, reference, Smoothness, Surface};

tests! {
    fn the_float32_sphere_kernel_matches_the_reference_where_it_runs() {
        let (_, lines) = bumpy_sphere(2, 0.1, 11);
        let diag = lines.diagonal();
        // At sigma 0.005 tiles of 4 x 4 samples are too wide for float32 and their 2 x 2
        // quads take it; from sigma 0.01 the tiles take it whole.
        let (nu, nv) = (160, 81);
        let us: Vec<f64> = grid::axis(nu, true).collect();
        let vs: Vec<f64> = grid::axis(nv, false).collect();
        for sigma in [0.005, 0.01, 0.03, 0.1] {
            let smoothness = Smoothness::new(sigma).unwrap();
            let sphere = SphereKernel::new(&lines, smoothness).unwrap();
            let grid = |kernel| {
                let mut samples = vec![None; nu * nv];
                let stats = sphere.for_each_sample(&mut SphereScratch::default(), &us, &vs, raglines::DEFAULT_TOLERANCE, kernel, |i, j, s| samples[j * nu + i] = Some(s), None);
                (samples.into_iter().map(Option::unwrap).collect::<Vec<_>>(), stats)
            };
            let ((fast, stats), (slow, _)) = (grid(Kernel::Auto), grid(Kernel::Float64));
            let tiles = stats.tiles_f32 + stats.tiles_f64;
            assert!(stats.tiles_f32 * 10 >= tiles * 9, "sigma={sigma}: only {} of {tiles} tiles in float32", stats.tiles_f32);
            let mut worst = (0.0f64, 0.0f64);
            for (k, (f, s)) in fast.iter().zip(&slow).enumerate() {
                let label = format!("sigma={sigma} sample {k}");
                // Every sample against the float64 kernel (culled alike, but quads cull with
                // the bounds of the float32 build), every 13th also against the exact global
                // sum; positions as the package stores them.
                let p = f.position.as_vec3().as_dvec3();
                let mut exact = vec![*s];
                if k % 13 == 0 {
                    exact.push(reference::evaluate(&lines, smoothness, DVec2::new(us[k % nu], vs[k / nu])));
                }
                for e in exact {
                    assert_close3(&label, p, e.position, 1e-5 * diag);
                    worst.0 = worst.0.max((p - e.position).length() / diag);
                    if normal_is_defined(&e, diag) {
                        let angle = angle_degrees(f.normal(), e.normal());
                        assert!(angle < 0.1, "{label}: normal off by {angle} degrees");
                        worst.1 = worst.1.max(angle);
                    }
                }
            }
            assert!(worst.0 > 0.0, "sigma={sigma}: float32 gave exactly the float64 results");
        }
    }
}

tests! {
    fn sphere_bands_cut_at_tile_rows_give_the_whole_grid() {
        let (_, lines) = bumpy_sphere(3, 0.05, 21);
        let (nu, nv) = (70, 37);
        // Quads in float32 and float64 at sigma 0.01, whole tiles in float32 at 0.03.
        for (sigma, whole_tiles) in [(0.01, false), (0.03, true)] {
            let smoothness = Smoothness::new(sigma).unwrap();
            let surface = Surface::new(lines.clone(), smoothness).unwrap();
            let whole = surface.evaluate_grid(nu, nv).unwrap();
            let us: Vec<f64> = grid::axis(nu, true).collect();
            let vs: Vec<f64> = grid::axis(nv, false).collect();
            let stats = SphereKernel::new(&lines, smoothness).unwrap().for_each_sample(&mut SphereScratch::default(), &us, &vs, raglines::DEFAULT_TOLERANCE, Kernel::Auto, |_, _, _| {}, None);
            let tiles = (nu.div_ceil(4) * nv.div_ceil(4)) as u64;
            assert_eq!(stats.tiles_f32 == tiles, whole_tiles, "sigma={sigma}: {stats:?} of {tiles} tiles");
            assert!(stats.tiles_f32 > 0, "sigma={sigma}: {stats:?}");
            let tile = SPHERE_TILE;
            let mut pairs = 0;
            for band in [0..tile, tile..4 * tile, 4 * tile..nv] {
                let part = surface.evaluate_rows(nu, nv, band.clone()).unwrap();
                let range = 3 * nu * band.start..3 * nu * band.end;
                assert_eq!(part.positions, whole.positions[range.clone()], "sigma={sigma} band {band:?}");
                assert_eq!(part.normals, whole.normals[range], "sigma={sigma} band {band:?}");
                pairs += part.pairs;
            }
            assert_eq!(pairs, whole.pairs);
        }
    }
}
