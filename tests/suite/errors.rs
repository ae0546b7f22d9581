//! Bad input gets a typed error whose message names the argument and the problem.

use crate::common::Rng;
use raglines::{
    Error, HeightField, LineArrays, LineSet, PlanarDomain, Smoothness, Surface, Topology,
};

fn build(p0: &[f64], p1: &[f64], uv: Option<(&[f64], &[f64])>) -> Result<LineSet, Error> {
    let arrays = LineArrays {
        p0,
        p1,
        uv0: uv.map(|u| u.0),
        uv1: uv.map(|u| u.1),
    };
    LineSet::from_arrays(&arrays, Topology::Plane, None)
}

#[track_caller]
fn assert_message(result: Result<impl std::fmt::Debug, Error>, words: &[&str]) {
    let message = result.expect_err("expected an error").to_string();
    for word in words {
        assert!(message.contains(word), "message {message:?} lacks {word:?}");
    }
}

const P0: [f64; 6] = [0.0, 0.0, 0.0, 1.0, 0.0, 1.0];
const P1: [f64; 6] = [1.0, 1.0, 0.0, 0.0, 1.0, 1.0];
const UV: [f64; 4] = [0.0, 0.0, 1.0, 0.0];

tests! {
    fn a_stretch_that_overflows_the_gaussian_along_a_line_is_refused() {
        // A fuzz input: one line of parameter length 2.3e18 at sigma 2.3e17 and stretch
        // 2.2e306, whose sigma along the line was infinite and the surface NaN.
        let (p0, p1) = ([1.08e16, 2.2e-307, -6.9e-258], [5.46e16, 2.7e-283, 1.08e16]);
        let (uv0, uv1) = ([-3e-206, -3e-301], [-1e-262, 2.25e18]);
        let arrays = LineArrays { p0: &p0, p1: &p1, uv0: Some(&uv0), uv1: Some(&uv1) };
        let lines = LineSet::from_arrays(&arrays, Topology::Plane, None).unwrap();
        let at = |stretch: f64| Surface::new(lines.clone(), Smoothness { sigma: 2.3e17, stretch });
        assert_message(at(2.2e306), &["stretch", "2.2e306", "longest line"]);
        // At the bound, sigma along the line 1e6 times the extent: finite.
        let mesh = at(4e5).unwrap().evaluate_grid(5, 5).unwrap();
        assert!(mesh.positions.iter().chain(&mesh.normals).all(|x| x.is_finite()));
        // The setter refuses it too and keeps the surface.
        let mut surface = at(1.0).unwrap();
        assert_message(surface.set_smoothness(Smoothness { sigma: 2.3e17, stretch: 2.2e306 }), &["stretch"]);
        assert_eq!(surface.smoothness().stretch, 1.0);
    }

    fn a_line_whose_extension_overflows_is_refused_and_one_just_short_of_it_is_finite() {
        // A fuzz input on the sphere: a line 1e16 long in 3-D whose u, near 1e16, wraps to
        // 7.5e-68 from its other end (on the plane, unwrapped, it is an ordinary long line).
        // Its slope, 1e83, gave infinite positions.
        let (p0, p1) = ([1.07e16, 2.2e-311, 1.08e16], [1.08e16, 1.09e16, 1.09e16]);
        let (uv0, uv1) = ([5.6e-309, 0.0], [1.08e16, 7.5e-68]);
        let arrays = LineArrays { p0: &p0, p1: &p1, uv0: Some(&uv0), uv1: Some(&uv1) };
        for topology in [Topology::Sphere, Topology::Cylinder, Topology::Torus] {
            let lines = LineSet::from_arrays(&arrays, topology, None);
            assert_message(lines, &["uv1", "line 0", "linear extension", "1e30"]);
        }
        // The same 3-D line over parameters 1e-9 apart, beside an ordinary one: a slope near
        // 1e25, whose extension stays inside the range everywhere it is evaluated.
        let p0 = [p0, [0.0; 3]].concat();
        let p1 = [p1, [1.0; 3]].concat();
        let (uv0, uv1) = ([0.0, 0.5, 0.0, 0.0], [1e-9, 0.5, 1.0, 1.0]);
        let arrays = LineArrays { p0: &p0, p1: &p1, uv0: Some(&uv0), uv1: Some(&uv1) };
        for topology in [Topology::Sphere, Topology::Plane, Topology::Torus] {
            let lines = LineSet::from_arrays(&arrays, topology, None).unwrap();
            for sigma in [1e-3, 0.3] {
                let surface = Surface::new(lines.clone(), Smoothness::new(sigma).unwrap());
                let mesh = surface.unwrap().evaluate_grid(5, 5).unwrap();
                let finite = mesh.positions.iter().chain(&mesh.normals).all(|x| x.is_finite());
                assert!(finite, "{topology:?} sigma {sigma}: {:?}", mesh.positions);
            }
        }
    }

    fn length_problems_name_the_array() {
        assert_message(build(&P0[..5], &P1, None), &["p0", "length 5", "multiple of 3"]);
        assert_message(build(&P0, &P1[..3], None), &["p1", "length 3", "does not match p0", "expected 6"]);
        assert_message(build(&P0, &P1, Some((&UV, &UV[..2]))), &["uv1", "length 2", "expected 4"]);
        assert_message(build(&P0, &P1, Some((&UV[..3], &UV))), &["uv0", "multiple of 2"]);
        assert_message(build(&[], &[], None), &["p0", "no lines", "N = 0"]);
        let arrays = LineArrays { p0: &P0, p1: &P1, uv0: Some(&UV), uv1: None };
        assert_message(LineSet::from_arrays(&arrays, Topology::Plane, None), &["uv1", "missing", "uv0"]);
    }

    fn non_finite_coordinates_are_refused_with_their_index() {
        let mut p1 = P1;
        p1[4] = f64::NAN;
        assert_message(build(&P0, &p1, None), &["p1[4]", "NaN", "finite"]);
        let mut uv = UV;
        uv[1] = f64::INFINITY;
        assert_message(build(&P0, &P1, Some((&UV, &uv))), &["uv1[1]", "inf"]);
    }

    fn parameters_out_of_range_are_refused() {
        for sigma in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_message(Smoothness::new(sigma), &["sigma", "> 0"]);
        }
        assert_message(Smoothness::new(0.1).unwrap().with_stretch(-0.5), &["stretch", ">= 0", "-0.5"]);
        assert_message("spheer".parse::<Topology>(), &["topology", "\"spheer\"", "plane", "cylinder", "torus", "sphere"]);
        let lines = build(&P0, &P1, None).unwrap();
        assert_message(Surface::new(lines, Smoothness { sigma: -2.0, stretch: 0.5 }), &["sigma", "-2"]);
    }

    fn resolutions_and_samples_are_checked() {
        let lines = build(&P0, &P1, None).unwrap();
        let s = Surface::new(lines, Smoothness::new(0.1).unwrap()).unwrap();
        assert_message(s.evaluate_grid(1, 10), &["nu", "from 2 to 4096", "got 1"]);
        assert_message(s.evaluate_grid(10, 5000), &["nv", "got 5000"]);
        assert_message(s.evaluate_at(&[0.5, 0.5], &[0.5]), &["different lengths", "2 and 1"]);
        assert_message(s.evaluate_at(&[0.5], &[f64::NAN]), &["v[0]", "NaN"]);
    }

    fn degenerate_domains_are_refused() {
        // All lines in the plane x = 1: no extent in x for the planar parametrization.
        let p0 = [1.0, 0.0, 0.0];
        let p1 = [1.0, 2.0, 0.0];
        assert_message(build(&p0, &p1, None), &["p0, p1", "no extent in x", "from 1 to 1"]);
        assert_message(PlanarDomain::new(0.0, 1.0, 3.0, 2.0), &["in y", "from 3 to 2"]);
        let field = HeightField::from_arrays(&P0, &P1, Smoothness::new(1.0).unwrap()).unwrap();
        assert_message(field.evaluate_grid(PlanarDomain { x_min: 0.0, x_max: f64::NAN, y_min: 0.0, y_max: 1.0 }, 4, 4), &["bounds", "NaN"]);
    }

    fn hostile_numbers_give_an_error_or_a_finite_surface() {
        // Values from every corner of float64, in random lines: each set of lines, sigma and
        // stretch must be refused with an error or give a grid with no NaN or infinity.
        const VALUES: [f64; 16] = [
            0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, -1e-300, 1e-30, 1e29, -1e29, 1e30, 1e31,
            f64::MAX, f64::MIN_POSITIVE, f64::NAN, f64::INFINITY,
        ];
        let mut rng = Rng::new(13);
        let pick = |rng: &mut Rng| {
            if rng.unit() < 0.5 { rng.range(-2.0, 2.0) } else { VALUES[(rng.next_u64() % 16) as usize] }
        };
        let (mut surfaces, mut refused) = (0, 0);
        for case in 0..600 {
            let n = 1 + (rng.next_u64() % 4) as usize;
            let p0: Vec<f64> = (0..3 * n).map(|_| pick(&mut rng)).collect();
            let p1: Vec<f64> = (0..3 * n).map(|_| pick(&mut rng)).collect();
            let uv0: Vec<f64> = (0..2 * n).map(|_| pick(&mut rng)).collect();
            let uv1: Vec<f64> = (0..2 * n).map(|_| pick(&mut rng)).collect();
            let topology = [Topology::Plane, Topology::Cylinder, Topology::Torus, Topology::Sphere][case % 4];
            let with_uv = case % 3 != 0;
            let arrays = LineArrays { p0: &p0, p1: &p1, uv0: with_uv.then_some(&uv0[..]), uv1: with_uv.then_some(&uv1[..]) };
            let smoothness = Smoothness { sigma: pick(&mut rng).abs(), stretch: pick(&mut rng).abs() };
            let result = LineSet::from_arrays(&arrays, topology, None).and_then(|lines| Surface::new(lines, smoothness));
            let Ok(surface) = result else {
                refused += 1;
                continue;
            };
            let mesh = surface.evaluate_grid(5, 5).unwrap();
            assert!(mesh.positions.iter().chain(&mesh.normals).all(|x| x.is_finite()), "case {case}: {p0:?} {p1:?} {smoothness:?}");
            surfaces += 1;
        }
        // Both outcomes occur, so the test exercises both (most sets hold a value that is
        // refused, or a line whose linear extension would overflow).
        assert!(surfaces >= 10 && refused >= 10, "{surfaces} surfaces, {refused} refused");
    }
}
