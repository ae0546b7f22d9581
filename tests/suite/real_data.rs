//! Meshes the tests make, through edges, parametrization and fit: the surface follows the
//! data at small sigma and smooths the noise away at larger sigma.

use crate::common::*;
use core::f64::consts::TAU;
use glam::{DVec2, DVec3};
use raglines::{EdgeSelection, MeshLines, Parametrization, PolygonMesh, Smoothness, Surface};

/// A knee-like tube: radius varying slowly with height and angle, and the same tube with
/// seeded radial noise of RMS `noise`.
fn noisy_tube(noise: f64) -> (PolygonMesh, PolygonMesh) {
    let (cols, rows) = (48, 25);
    let clean_point = |i: usize, j: usize| {
        let angle = TAU * i as f64 / cols as f64;
        let h = 3.0 * j as f64 / (rows - 1) as f64;
        let radius = 1.0 + 0.2 * (TAU * h / 3.0).cos() + 0.1 * (2.0 * angle).cos();
        DVec3::new(radius * angle.cos(), radius * angle.sin(), h)
    };
    let clean = grid_mesh(rows, cols, true, Faces::Triangles, clean_point);
    let mut rng = Rng::new(17);
    let mut noisy = clean.clone();
    for p in &mut noisy.positions {
        // Uniform on [-a, a] has RMS a / sqrt(3).
        let r = 1.0 + rng.range(-1.0, 1.0) * noise * 3f64.sqrt() / DVec2::new(p.x, p.y).length();
        *p = DVec3::new(p.x * r, p.y * r, p.z);
    }
    (clean, noisy)
}

fn rms_distance(a: &[DVec3], b: &[DVec3]) -> f64 {
    (a.iter()
        .zip(b)
        .map(|(p, q)| p.distance_squared(*q))
        .sum::<f64>()
        / a.len() as f64)
        .sqrt()
}

/// The surface at every vertex's parameters.
fn fitted(surface: &Surface, uv: &[DVec2]) -> Vec<DVec3> {
    uv.iter().map(|&q| surface.evaluate(q).position).collect()
}

tests! {
    fn auto_parametrization_reads_the_shape() {
        let (clean, tube) = noisy_tube(0.01);
        assert_eq!(Parametrization::auto(&tube).name(), "cylindrical");
        // A perfect upright cylinder casts no shadow on xy at all: not a height field.
        let upright = grid_mesh(10, 24, true, Faces::Triangles, |i, j| {
            let a = TAU * i as f64 / 24.0;
            DVec3::new(a.cos(), a.sin(), 0.3 * j as f64)
        });
        assert_eq!(Parametrization::auto(&upright).name(), "cylindrical");
        assert_eq!(Parametrization::auto(&clean).name(), "cylindrical");
        assert_eq!(Parametrization::auto(&icosphere(1)).name(), "spherical");
        let terrain = grid_mesh(10, 12, false, Faces::Triangles, |i, j| DVec3::new(i as f64, j as f64, (i * j) as f64 * 0.1));
        assert_eq!(Parametrization::auto(&terrain).name(), "planar");
        // The same terrain stood on its side: single-valued over its best-fit plane only.
        // A relief standing upright, over the xz plane: seen from above it folds over itself.
        let standing = grid_mesh(10, 12, false, Faces::Triangles, |i, j| {
            DVec3::new(i as f64, 0.3 * (0.7 * i as f64).sin() * (0.5 * j as f64).cos(), j as f64)
        });
        assert_eq!(Parametrization::auto(&standing).name(), "best-fit");
    }

    fn a_noisy_tube_is_followed_at_small_sigma_and_smoothed_at_large() {
        let noise = 0.02;
        let (clean, noisy) = noisy_tube(noise);
        let mesh_lines = MeshLines::new(&noisy, EdgeSelection::All, None).unwrap();
        assert_eq!(mesh_lines.parametrization.name(), "cylindrical");
        assert_eq!(mesh_lines.lines.len(), 48 * 24 * 3 + 48);
        let input_error = rms_distance(&noisy.positions, &clean.positions);
        assert_close("noise as made", input_error, noise, 0.15 * noise);
        let uv = &mesh_lines.vertex_uv;
        let mut follow = Vec::new();
        for sigma in [0.002, 0.01, 0.03] {
            let surface = Surface::new(mesh_lines.lines.clone(), Smoothness::new(sigma).unwrap()).unwrap();
            let report = surface.distance_to_points(&noisy.positions, uv).unwrap();
            let at_vertices = fitted(&surface, uv);
            assert_close(&format!("sigma={sigma} report rms"), report.rms, rms_distance(&at_vertices, &noisy.positions), 1e-6);
            follow.push((sigma, report.rms, rms_distance(&at_vertices, &clean.positions)));
        }
        // Small sigma: the surface passes through the noisy vertices (its distance to them a
        // fifth of the noise or less).
        let (_, to_data, _) = follow[0];
        assert!(to_data < 0.2 * input_error, "sigma 0.002: {to_data} from the data, noise {input_error}");
        // Larger sigma: it leaves the noisy vertices and comes closer to the clean shape than
        // the noisy input is.
        assert!(follow.windows(2).all(|w| w[1].1 > w[0].1), "distance to the data grows with sigma: {follow:?}");
        let (_, _, to_clean) = follow[2];
        assert!(to_clean < 0.7 * input_error, "sigma 0.03: {to_clean} from the clean tube, input {input_error}");
    }

    fn an_icosphere_mesh_gives_a_closed_sphere_through_its_vertices() {
        let mesh = icosphere(3);
        let mesh_lines = MeshLines::new(&mesh, EdgeSelection::All, None).unwrap();
        assert_eq!(mesh_lines.parametrization.name(), "spherical");
        assert_eq!(mesh_lines.lines.len(), 1920);
        let surface = Surface::new(mesh_lines.lines.clone(), Smoothness::new(0.004).unwrap()).unwrap();
        let report = surface.distance_to_points(&mesh.positions, &mesh_lines.vertex_uv).unwrap();
        // Unit sphere, diagonal 2 sqrt(3): the surface passes within 0.1% of it at the vertices.
        assert!(report.relative_max() < 1e-3, "max {} of {}", report.max, report.diagonal);
        let grid = surface.evaluate_grid(48, 25).unwrap();
        // Closed: the grid wraps in u and each pole row is a single point.
        assert_eq!(grid.indices.len(), 48 * 24 * 6);
        for pole in [0, 24] {
            let first = DVec3::from_slice(&grid.positions[3 * 48 * pole..][..3].iter().map(|&x| x as f64).collect::<Vec<_>>());
            for i in 1..48 {
                let k = 3 * (48 * pole + i);
                let p = DVec3::new(grid.positions[k] as f64, grid.positions[k + 1] as f64, grid.positions[k + 2] as f64);
                assert_close3(&format!("pole {pole} vertex {i}"), p, first, 1e-6);
            }
        }
    }

    fn crease_edges_alone_keep_a_subdivided_boxs_corners() {
        // A box whose six sides are 4 x 4 grids of quads: at 30 degrees only its 12 crease
        // edges (in 4 pieces each) remain, and the surface through them still reaches the
        // corners at small sigma, as the paper's partial edge lists do.
        let mut positions = Vec::new();
        let mut vertices = Vec::new();
        let mut index = std::collections::HashMap::new();
        let mut vertex = |p: DVec3, positions: &mut Vec<DVec3>| {
            let key = (p * 4.0).round().as_ivec3().to_array();
            *index.entry(key).or_insert_with(|| {
                positions.push(p);
                positions.len() as u32 - 1
            })
        };
        for axis in 0..3 {
            for side in [-1.0, 1.0] {
                for j in 0..4 {
                    for i in 0..4 {
                        let corner = |a: usize, b: usize| {
                            let (s, t) = (a as f64 / 2.0 - 1.0, b as f64 / 2.0 - 1.0);
                            let mut c = [0.0; 3];
                            c[axis] = side;
                            c[(axis + 1) % 3] = s;
                            c[(axis + 2) % 3] = t;
                            DVec3::from_array(c)
                        };
                        let quad = [corner(i, j), corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1)];
                        let quad = if side > 0.0 { quad } else { [quad[0], quad[3], quad[2], quad[1]] };
                        for p in quad {
                            vertices.push(vertex(p, &mut positions));
                        }
                    }
                }
            }
        }
        let offsets = (0..=vertices.len() as u32 / 4).map(|f| 4 * f).collect();
        let mesh = PolygonMesh::new(positions, offsets, vertices, None).unwrap();
        assert!(mesh.is_closed());
        let creases = MeshLines::new(&mesh, EdgeSelection::MinDihedral { degrees: 30.0 }, None).unwrap();
        assert_eq!(creases.lines.len(), 48);
        let surface = Surface::new(creases.lines.clone(), Smoothness::new(0.003).unwrap().with_stretch(0.05).unwrap()).unwrap();
        for (k, &p) in mesh.positions.iter().enumerate() {
            if p.abs().cmpeq(DVec3::ONE).all() {
                let got = surface.evaluate(creases.vertex_uv[k]).position;
                assert_close3(&format!("corner {p}"), got, p, 0.01);
            }
        }
    }
}

/// A ring (torus) of `around x tube` vertices, major radius 2, minor 0.5, tilted and moved.
fn ring(around: usize, tube: usize) -> PolygonMesh {
    let turn = glam::DMat3::from_rotation_x(0.7) * glam::DMat3::from_rotation_y(-0.4);
    let positions: Vec<DVec3> = (0..tube)
        .flat_map(|j| (0..around).map(move |i| (i, j)))
        .map(|(i, j)| {
            let (a, b) = (TAU * i as f64 / around as f64, TAU * j as f64 / tube as f64);
            let rho = 2.0 + 0.5 * b.cos();
            turn * DVec3::new(rho * a.cos(), rho * a.sin(), 0.5 * b.sin())
                + DVec3::new(1.0, -2.0, 0.5)
        })
        .collect();
    let v = |i: usize, j: usize| ((j % tube) * around + i % around) as u32;
    let mut vertices = Vec::new();
    for j in 0..tube {
        for i in 0..around {
            vertices.extend([v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    let offsets = (0..=vertices.len() as u32 / 4).map(|f| 4 * f).collect();
    PolygonMesh::new(positions, offsets, vertices, None).unwrap()
}

tests! {
    fn mixed_winding_does_not_hide_a_height_field() {
        // Every third triangle wound the other way, as exports often are: still planar.
        let mut terrain = grid_mesh(8, 9, false, Faces::Triangles, |i, j| DVec3::new(i as f64, j as f64, 0.3 * (i as f64).sin()));
        for f in (0..terrain.face_count()).step_by(3) {
            let start = terrain.face_offsets[f] as usize;
            terrain.face_vertices.swap(start, start + 1);
        }
        assert_eq!(Parametrization::auto(&terrain).name(), "planar");
    }

    fn a_ring_is_parametrized_on_the_torus_and_followed() {
        let mesh = ring(40, 16);
        assert!(mesh.is_closed());
        assert_eq!(Parametrization::auto(&mesh).name(), "toroidal");
        let fit = MeshLines::new(&mesh, EdgeSelection::All, None).unwrap();
        assert_eq!(fit.lines.topology(), raglines::Topology::Torus);
        // u steps by 1/40 around the ring and v by 1/16 around the tube (one way or the other).
        let step = |a: f64, b: f64| ((b - a) + 1.5).rem_euclid(1.0) - 0.5;
        for j in 0..16 {
            for i in 0..40 {
                let (here, next_u, next_v) = (fit.vertex_uv[j * 40 + i], fit.vertex_uv[j * 40 + (i + 1) % 40], fit.vertex_uv[((j + 1) % 16) * 40 + i]);
                assert_close(&format!("u step at ({i}, {j})"), step(here.x, next_u.x).abs(), 1.0 / 40.0, 1e-9);
                assert_close(&format!("v step at ({i}, {j})"), step(here.y, next_v.y).abs(), 1.0 / 16.0, 1e-9);
            }
        }
        let surface = Surface::new(fit.lines.clone(), Smoothness::new(0.004).unwrap()).unwrap();
        let report = surface.distance_to_points(&mesh.positions, &fit.vertex_uv).unwrap();
        assert!(report.relative_max() < 2e-3, "max {} of {}", report.max, report.diagonal);
        // The sphere cannot hold a ring: refused, not folded.
        let err = Parametrization::Spherical(None).apply(&mesh).unwrap_err().to_string();
        assert!(err.contains("not star-shaped"), "{err}");
        // Nor a ball about a centre outside it.
        let err = Parametrization::Spherical(Some(DVec3::new(100.0, 0.0, 0.0))).apply(&icosphere(1)).unwrap_err().to_string();
        assert!(err.contains("not star-shaped"), "{err}");
        assert!(Parametrization::Spherical(None).apply(&icosphere(2)).is_ok());
    }
}
