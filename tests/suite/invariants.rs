//! Properties the surface must have whatever the data: limits, symmetries, seams, derivatives.

use crate::common::*;
use glam::{DMat3, DVec2, DVec3};
use raglines::reference::{self, Images};
use raglines::{grid, HeightField, Line, LineSet, Smoothness, Surface, Topology};

fn surface(lines: &LineSet, sigma: f64) -> Surface {
    Surface::new(lines.clone(), Smoothness::new(sigma).unwrap()).unwrap()
}

/// The point RaG surface of the paper's eqs. (2)-(3), written out independently.
fn point_rag(points: &[(DVec2, DVec3)], sigma: f64, q: DVec2) -> DVec3 {
    let exponents: Vec<f64> = points
        .iter()
        .map(|(c, _)| (q - *c).length_squared() / (2.0 * sigma * sigma))
        .collect();
    let min = exponents.iter().cloned().fold(f64::INFINITY, f64::min);
    let (mut num, mut den) = (DVec3::ZERO, 0.0);
    for ((_, value), e) in points.iter().zip(exponents) {
        let w = (min - e).exp();
        num += *value * w;
        den += w;
    }
    num / den
}

tests! {
    fn a_single_line_gives_its_own_linear_extension_everywhere() {
        let line = Line {
            p0: DVec3::new(1.0, 2.0, 3.0),
            p1: DVec3::new(2.0, 0.0, 5.0),
            uv0: DVec2::new(0.2, 0.3),
            uv1: DVec2::new(0.7, 0.6),
        };
        let lines = LineSet::new(vec![line], Topology::Plane).unwrap();
        let dq = line.uv1 - line.uv0;
        let mut rng = Rng::new(10);
        for sigma in sigma_sweep(Topology::Plane, 1.0) {
            let s = surface(&lines, sigma);
            for q in sample_points(&mut rng, Topology::Plane, 5, 10) {
                // The linear function of the projection of q onto the line through uv0, uv1.
                let t = (q - line.uv0).dot(dq) / dq.length_squared();
                let expected = line.p0 + (line.p1 - line.p0) * t;
                let tolerance = 1e-12 * (1.0 + expected.length());
                let label = format!("sigma={sigma} q={q}");
                assert_close3(&label, s.evaluate(q).position, expected, tolerance);
                let exact = reference::evaluate(&lines, s.smoothness(), q).position;
                assert_close3(&label, exact, expected, tolerance);
            }
        }
    }

    fn lines_shrinking_to_points_converge_to_the_point_rag_surface() {
        let mut rng = Rng::new(11);
        let centres: Vec<(DVec2, DVec3)> = (0..8).map(|_| (rng.vec2(0.0, 1.0), rng.vec3(-1.0, 1.0))).collect();
        let directions: Vec<(DVec2, DVec3)> = (0..8).map(|_| (rng.vec2(-1.0, 1.0), rng.vec3(-1.0, 1.0))).collect();
        let queries: Vec<DVec2> = (0..40).map(|_| rng.vec2(-0.2, 1.2)).collect();
        let sigma = 0.15;
        let error_at = |eps: f64| {
            let lines: Vec<Line> = centres
                .iter()
                .zip(&directions)
                // The 3-D extent shrinks faster than the parameter length, so the slope of each
                // line's linear value vanishes too: a line of fixed slope would tend to a
                // weighted mean of linear functions, not of points.
                .map(|((c, p), (dc, dp))| Line {
                    p0: *p - *dp * eps * eps,
                    p1: *p + *dp * eps * eps,
                    uv0: *c - *dc * eps,
                    uv1: *c + *dc * eps,
                })
                .collect();
            let lines = LineSet::new(lines, Topology::Plane).unwrap();
            let s = surface(&lines, sigma);
            queries
                .iter()
                .map(|&q| (s.evaluate(q).position - point_rag(&centres, sigma, q)).length())
                .fold(0.0, f64::max)
        };
        // Exactly zero length: the point RaG surface itself (W = 1, value = the point).
        assert!(error_at(0.0) < 1e-12, "zero-length lines differ from point RaG by {:e}", error_at(0.0));
        let errors: Vec<f64> = [1e-2, 1e-3, 1e-4, 1e-5].iter().map(|&e| error_at(e)).collect();
        for pair in errors.windows(2) {
            // Each tenfold shrink cuts the difference at least fivefold (it is first order).
            assert!(pair[1] < pair[0] / 5.0, "no convergence: {errors:?}");
        }
        assert!(errors[3] < 3e-4, "still {:e} away at length 1e-5", errors[3]);
    }

    fn rigid_motions_of_the_data_move_the_surface_with_them() {
        let rotation = DMat3::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 0.7);
        let translation = DVec3::new(3.0, -1.0, 12.0);
        let mut rng = Rng::new(12);
        for name in FIXTURES {
            let f = fixture(name);
            let moved: Vec<Line> = f
                .lines
                .lines()
                .iter()
                .map(|l| Line { p0: rotation * l.p0 + translation, p1: rotation * l.p1 + translation, ..*l })
                .collect();
            let moved = LineSet::new(moved, f.lines.topology()).unwrap();
            for &sigma in &f.sigmas {
                let (a, b) = (surface(&f.lines, sigma), surface(&moved, sigma));
                for q in sample_points(&mut rng, f.lines.topology(), 6, 10) {
                    let (sa, sb) = (a.evaluate(q), b.evaluate(q));
                    let tolerance = 1e-9 * f.lines.diagonal();
                    let label = format!("{name} sigma={sigma} q={q}");
                    assert_close3(&label, sb.position, rotation * sa.position + translation, tolerance * 10.0);
                    // Where the surface is locally ruled (dF/du parallel to dF/dv) the normal is
                    // undefined; compare it elsewhere.
                    let diag = f.lines.diagonal();
                    if sa.du.cross(sa.dv).length() > 1e-6 * diag * diag {
                        assert_close3(&label, sb.normal(), rotation * sa.normal(), 1e-7);
                    }
                }
            }
        }
        // A height field moves with rotations about z and translations: f'(R q + t) = f(q) + tz.
        let f = fixture("table1");
        let FlatLines { p0, p1, .. } = fixture_arrays(&f.json);
        let turn = DMat3::from_rotation_z(0.9);
        let shift = DVec3::new(7.0, -4.0, 2.5);
        let moved = |flat: &[f64]| -> Vec<f64> {
            flat.chunks(3).flat_map(|c| (turn * DVec3::from_slice(c) + shift).to_array()).collect()
        };
        let smooth = Smoothness::new(5.0).unwrap();
        let a = HeightField::from_arrays(&p0, &p1, smooth).unwrap();
        let b = HeightField::from_arrays(&moved(&p0), &moved(&p1), smooth).unwrap();
        for _ in 0..30 {
            let q = rng.vec3(-60.0, 60.0);
            let mq = turn * DVec3::new(q.x, q.y, 0.0) + shift;
            assert_close("height field rigid", b.height(mq.x, mq.y), a.height(q.x, q.y) + shift.z, 1e-9);
        }
    }

    fn periodic_surfaces_agree_across_the_seam() {
        let mut rng = Rng::new(13);
        for name in ["table2", "table3", "table4"] {
            let f = fixture(name);
            let topology = f.lines.topology();
            for &sigma in f.sigmas.iter().chain(&[0.3, 1.0]) {
                let s = surface(&f.lines, sigma);
                let diag = f.lines.diagonal();
                for _ in 0..20 {
                    let q = rng.vec2(0.0, 1.0);
                    let base = s.evaluate(q);
                    let mut shifts = vec![DVec2::new(1.0, 0.0), DVec2::new(-3.0, 0.0)];
                    if topology.periodic_v() {
                        shifts.extend([DVec2::new(0.0, 1.0), DVec2::new(2.0, -1.0)]);
                    }
                    for shift in shifts {
                        let moved = s.evaluate(q + shift);
                        let label = format!("{name} sigma={sigma} q={q} shifted {shift}");
                        assert_close3(&label, moved.position, base.position, 1e-12 * diag);
                        assert_close3(&label, moved.du, base.du, 1e-9 * base.du.length().max(diag));
                    }
                }
                // Either side of the seam the surface is continuous: the step across is the
                // derivative times the gap.
                let v = 0.4;
                let h = 1e-7;
                let (left, right) = (s.evaluate(DVec2::new(1.0 - h, v)), s.evaluate(DVec2::new(h, v)));
                let step = (right.position - left.position).length();
                assert!(step <= 3.0 * h * left.du.length() + 1e-12 * diag, "{name} sigma={sigma}: seam step {step:e}");
            }
        }
    }

    fn periodic_images_matter_at_sigma_0_3() {
        let mut rng = Rng::new(14);
        for name in ["table2", "table4"] {
            let f = fixture(name);
            let smoothness = Smoothness::new(0.3).unwrap();
            let s = Surface::new(f.lines.clone(), smoothness).unwrap();
            let mut largest: f64 = 0.0;
            for q in sample_points(&mut rng, f.lines.topology(), 6, 10) {
                let all = reference::evaluate(&f.lines, smoothness, q).position;
                let nearest = reference::evaluate_with(&f.lines, smoothness, q, Images::NearestOnly).position;
                largest = largest.max((all - nearest).length());
                assert_close3(&format!("{name} at {q}"), s.evaluate(q).position, all, 1e-9 * f.lines.diagonal());
            }
            // Dropping the neighbouring images moves the surface by far more than the tolerance.
            assert!(largest > 1e-2 * f.lines.diagonal(), "{name}: images changed the surface by only {largest:e}");
        }
    }

    fn analytic_derivatives_match_finite_differences() {
        let mut rng = Rng::new(15);
        for name in FIXTURES {
            let f = fixture(name);
            for &sigma in &f.sigmas {
                let smoothness = Smoothness::new(sigma).unwrap();
                let s = Surface::new(f.lines.clone(), smoothness).unwrap();
                let exact = |q: DVec2| reference::evaluate(&f.lines, smoothness, q);
                for _ in 0..25 {
                    let q = rng.vec2(0.0, 1.0);
                    let h = 1e-4 * sigma;
                    let fd_u = (exact(q + DVec2::X * h).position - exact(q - DVec2::X * h).position) / (2.0 * h);
                    let fd_v = (exact(q + DVec2::Y * h).position - exact(q - DVec2::Y * h).position) / (2.0 * h);
                    let sample = exact(q);
                    let scale = 1e-5 * (fd_u.length() + fd_v.length() + f.lines.diagonal());
                    let label = format!("{name} sigma={sigma} q={q}");
                    assert_close3(&format!("{label} du"), sample.du, fd_u, scale);
                    assert_close3(&format!("{label} dv"), sample.dv, fd_v, scale);
                    let fast = s.evaluate(q);
                    assert_close3(&format!("{label} fast du"), fast.du, sample.du, 1e-9 * scale / 1e-5);
                    assert_close3(&format!("{label} fast dv"), fast.dv, sample.dv, 1e-9 * scale / 1e-5);
                }
            }
        }
    }

    fn at_small_sigma_the_surface_passes_close_to_the_lines() {
        // With a small stretch: sigma_along = sigma + stretch * L never falls below stretch * L,
        // so with the default 0.5 collinear neighbours (a cube's ring of edges) blend along
        // their common line at any sigma.
        let smoothness = Smoothness { sigma: 1e-3, stretch: 0.02 };
        for name in FIXTURES {
            let f = fixture(name);
            let s = Surface::new(f.lines.clone(), smoothness).unwrap();
            let topology = f.lines.topology();
            let mut checked = 0;
            for line in f.lines.lines() {
                for t in [0.3, 0.5, 0.7] {
                    let dq = topology.wrap_delta(line.uv1 - line.uv0);
                    let q = line.uv0 + dq * t;
                    // Skip points where another line runs within 0.02 in uv: there the lines mix.
                    let crowded = f.lines.lines().iter().filter(|o| *o != line).any(|o| {
                        let odq = topology.wrap_delta(o.uv1 - o.uv0);
                        let r = topology.wrap_delta(q - o.uv0);
                        let t = if odq.length_squared() > 0.0 { (r.dot(odq) / odq.length_squared()).clamp(0.0, 1.0) } else { 0.0 };
                        topology.wrap_delta(r - odq * t).length() < 0.02
                    });
                    if crowded {
                        continue;
                    }
                    let on_line = line.p0 + (line.p1 - line.p0) * t;
                    assert_close3(&format!("{name} t={t} on {line:?}"), s.evaluate(q).position, on_line, 1e-3 * f.lines.diagonal());
                    checked += 1;
                }
            }
            assert!(checked >= f.lines.len(), "{name}: only {checked} points checked");
        }
    }

    fn grids_follow_the_documented_layout_and_winding() {
        for name in FIXTURES {
            let f = fixture(name);
            let topology = f.lines.topology();
            let s = surface(&f.lines, f.sigmas[0]);
            let (nu, nv) = (24, 18);
            let mesh = s.evaluate_grid(nu, nv).unwrap();
            assert_eq!((mesh.nu, mesh.nv), (nu, nv));
            assert_eq!(mesh.positions.len(), 3 * nu * nv);
            assert_eq!(mesh.normals.len(), 3 * nu * nv);
            let quads_u = if topology.periodic_u() { nu } else { nu - 1 };
            let quads_v = if topology.periodic_v() { nv } else { nv - 1 };
            assert_eq!(mesh.indices.len(), 6 * quads_u * quads_v, "{name}");
            assert!(mesh.indices.iter().all(|&i| (i as usize) < nu * nv));
            // Vertex (i, j) is the sample at (axis_u[i], axis_v[j]).
            let us: Vec<f64> = grid::axis(nu, topology.periodic_u()).collect();
            let vs: Vec<f64> = grid::axis(nv, topology.periodic_v()).collect();
            for (i, j) in [(0, 0), (5, 3), (nu - 1, nv - 1)] {
                let p = s.evaluate(DVec2::new(us[i], vs[j])).position;
                let k = 3 * (j * nu + i);
                let got = glam::Vec3::from_slice(&mesh.positions[k..k + 3]).as_dvec3();
                assert_close3(&format!("{name} vertex ({i}, {j})"), got, p, 1e-5 * f.lines.diagonal());
            }
            if !topology.periodic_u() {
                assert_eq!(us[nu - 1], 1.0);
            } else {
                assert_eq!(us[nu - 1], (nu - 1) as f64 / nu as f64, "no duplicated seam vertex");
            }
            // Counter-clockwise seen from the normal's side: each triangle's geometric normal
            // agrees with the analytic normals at its corners (where they are defined).
            let vertex = |i: u32| glam::Vec3::from_slice(&mesh.positions[3 * i as usize..]);
            let normal = |i: u32| glam::Vec3::from_slice(&mesh.normals[3 * i as usize..]);
            let (mut agree, mut total) = (0, 0);
            for t in mesh.indices.chunks(3) {
                let geometric = (vertex(t[1]) - vertex(t[0])).cross(vertex(t[2]) - vertex(t[0]));
                let analytic = normal(t[0]) + normal(t[1]) + normal(t[2]);
                if geometric.length() > 1e-9 && analytic.length() > 0.5 {
                    total += 1;
                    agree += (geometric.dot(analytic) > 0.0) as usize;
                }
            }
            assert!(total > mesh.indices.len() / 6 && agree as f64 >= 0.98 * total as f64, "{name}: {agree} of {total} triangles wound with their normal");
        }
    }

    fn changing_sigma_is_the_same_as_building_anew() {
        let f = fixture("table4");
        let mut s = surface(&f.lines, 0.1);
        s.set_smoothness(Smoothness::new(0.05).unwrap().with_stretch(1.5).unwrap()).unwrap();
        let fresh = Surface::new(f.lines.clone(), Smoothness { sigma: 0.05, stretch: 1.5 }).unwrap();
        let q = DVec2::new(0.3, 0.6);
        assert_eq!(s.evaluate(q), fresh.evaluate(q));
        // A refused change leaves the surface as it was.
        assert!(s.set_smoothness(Smoothness { sigma: -1.0, stretch: 0.5 }).is_err());
        assert_eq!(s.smoothness(), Smoothness { sigma: 0.05, stretch: 1.5 });
        assert_eq!(s.evaluate(q), fresh.evaluate(q));
    }
}

tests! {
    fn grids_split_by_rows_join_into_the_whole_grid() {
        let f = fixture("table4");
        let s = surface(&f.lines, 0.07);
        let (nu, nv) = (13, 20);
        let whole = s.evaluate_grid(nu, nv).unwrap();
        let join = |bands: &[std::ops::Range<usize>]| {
            let (mut positions, mut normals) = (Vec::new(), Vec::new());
            for rows in bands {
                let part = s.evaluate_rows(nu, nv, rows.clone()).unwrap();
                positions.extend(part.positions);
                normals.extend(part.normals);
            }
            (positions, normals)
        };
        // Bands cut at whole tiles: exactly the whole grid.
        let tile = raglines::grid::BAND_ROWS;
        assert_eq!(join(&[0..tile, tile..tile, tile..nv]), (whole.positions.clone(), whole.normals.clone()));
        // Anywhere else: the same surface within SPEC.md's tolerance (the tiles differ).
        let (positions, normals) = join(&[0..3, 3..3, 3..7, 7..nv]);
        let tolerance = 1e-5 * f.lines.diagonal() as f32;
        assert!(positions.iter().zip(&whole.positions).all(|(a, b)| (a - b).abs() <= tolerance));
        assert!(normals.iter().zip(&whole.normals).all(|(a, b)| (a - b).abs() <= 1e-3));
        assert!(s.evaluate_rows(nu, nv, 4..21).is_err());
    }

    fn bands_at_whole_tiles_are_exact_where_small_tiles_cull_while_building() {
        // Sigma 0.008 on a 64-row grid: 2 x 2 tiles (see tests/culling.rs).
        let mut rng = Rng::new(34);
        let lines = random_lines(&mut rng, 300, Topology::Plane, 0.05);
        let s = surface(&lines, 0.008);
        let (nu, nv) = (64, 64);
        let whole = s.evaluate_grid(nu, nv).unwrap();
        let tile = raglines::grid::BAND_ROWS;
        let (mut positions, mut normals, mut pairs) = (Vec::new(), Vec::new(), 0);
        for rows in [0..tile, tile..3 * tile, 3 * tile..nv] {
            let part = s.evaluate_rows(nu, nv, rows).unwrap();
            positions.extend(part.positions);
            normals.extend(part.normals);
            pairs += part.pairs;
        }
        assert_eq!((positions, normals, pairs), (whole.positions, whole.normals, whole.pairs));
    }

    fn height_field_meshes_carry_heights_and_upward_analytic_normals() {
        let f = fixture("table1");
        let FlatLines { p0, p1, .. } = fixture_arrays(&f.json);
        let field = HeightField::from_arrays(&p0, &p1, Smoothness::new(5.0).unwrap()).unwrap();
        let domain = raglines::PlanarDomain::new(-50.0, 50.0, -40.0, 40.0).unwrap();
        let mesh = field.evaluate_mesh(domain, 11, 9).unwrap();
        let heights = field.evaluate_grid(domain, 11, 9).unwrap();
        assert_eq!(mesh.indices, grid::triangles(11, 9, Topology::Plane));
        for j in 0..9 {
            for i in 0..11 {
                let k = j * 11 + i;
                let (x, y) = (-50.0 + 10.0 * i as f64, -40.0 + 10.0 * j as f64);
                let p = &mesh.positions[3 * k..3 * k + 3];
                assert_eq!(p, &[x as f32, y as f32, heights[k]]);
                // Normal from central differences of the height: (-fx, -fy, 1), normalized.
                let h = 1e-4;
                let fx = (field.height(x + h, y) - field.height(x - h, y)) / (2.0 * h);
                let fy = (field.height(x, y + h) - field.height(x, y - h)) / (2.0 * h);
                let expected = DVec3::new(-fx, -fy, 1.0).normalize();
                let n = DVec3::new(mesh.normals[3 * k] as f64, mesh.normals[3 * k + 1] as f64, mesh.normals[3 * k + 2] as f64);
                assert!(angle_degrees(n, expected) < 0.01, "({x}, {y}): {n} vs {expected}");
            }
        }
    }
}
