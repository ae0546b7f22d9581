//! Edge extraction and selection: exact counts on built meshes, the crease rule on a
//! subdivided cube, reproducible random subsets, and a surface fitted to half a mesh's edges.

use glam::{DVec2, DVec3};
use raglines::{
    mesh_edges, EdgeSelection, Error, Line, LineSet, PolygonMesh, Smoothness, Surface, Topology,
};
use std::collections::HashMap;

/// A mesh from polygons given as position lists, equal positions merged into one vertex.
fn mesh_from_polygons(polygons: &[Vec<DVec3>]) -> PolygonMesh {
    let mut index: HashMap<[u64; 3], u32> = HashMap::new();
    let mut positions = Vec::new();
    let mut offsets = vec![0u32];
    let mut vertices = Vec::new();
    for polygon in polygons {
        for &p in polygon {
            let key = p.to_array().map(f64::to_bits);
            let i = *index.entry(key).or_insert_with(|| {
                positions.push(p);
                (positions.len() - 1) as u32
            });
            vertices.push(i);
        }
        offsets.push(vertices.len() as u32);
    }
    PolygonMesh::new(positions, offsets, vertices, None).unwrap()
}

/// The unit cube with each side cut into `n x n` quads, counter-clockwise seen from outside.
fn subdivided_cube_polygons(n: usize) -> Vec<Vec<DVec3>> {
    let mut polygons = Vec::new();
    let h = 1.0 / n as f64;
    // For each side: the fixed axis, its value, and two in-plane axes ordered so that
    // a x b points outward.
    for axis in 0..3 {
        for side in [0.0, 1.0] {
            let (mut a, mut b) = ((axis + 1) % 3, (axis + 2) % 3);
            if side == 0.0 {
                std::mem::swap(&mut a, &mut b);
            }
            let point = |i: usize, j: usize| {
                let mut p = [0.0; 3];
                p[axis] = side;
                p[a] = i as f64 * h;
                p[b] = j as f64 * h;
                DVec3::from_array(p)
            };
            for i in 0..n {
                for j in 0..n {
                    polygons.push(vec![
                        point(i, j),
                        point(i + 1, j),
                        point(i + 1, j + 1),
                        point(i, j + 1),
                    ]);
                }
            }
        }
    }
    polygons
}

/// Whether a segment lies on one of the cube's 12 edges: two coordinates, each 0 or 1, are
/// shared by both ends.
fn on_cube_edge(p: DVec3, q: DVec3) -> bool {
    (0..3)
        .filter(|&k| p[k] == q[k] && (p[k] == 0.0 || p[k] == 1.0))
        .count()
        >= 2
}

/// A flat `n x n` grid of unit quads in the z = 0 plane.
fn flat_grid(n: usize) -> PolygonMesh {
    let mut polygons = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let p = |di: usize, dj: usize| DVec3::new((i + di) as f64, (j + dj) as f64, 0.0);
            polygons.push(vec![p(0, 0), p(1, 0), p(1, 1), p(0, 1)]);
        }
    }
    mesh_from_polygons(&polygons)
}

fn height(x: f64, y: f64) -> f64 {
    (3.0 * x).sin() * (2.0 * y).cos()
}

tests! {
    fn subdivided_cube_has_euler_edge_count_and_is_closed() {
        let mesh = mesh_from_polygons(&subdivided_cube_polygons(2));
        // A 2x2 grid per side: 26 vertices, 24 quads, and V - E + F = 2.
        assert_eq!(mesh.positions.len(), 26);
        assert_eq!(mesh.face_count(), 24);
        let edges = mesh_edges(&mesh, EdgeSelection::All).unwrap();
        assert_eq!(edges.len(), 26 + 24 - 2);
        assert!(edges.windows(2).all(|w| w[0] < w[1]), "sorted and unique");
        assert!(edges.iter().all(|e| e[0] < e[1]));
        assert!(mesh.is_closed());
        assert_eq!(mesh.boundary_edge_count(), 0);
    }

    fn min_dihedral_keeps_exactly_the_cube_edges() {
        let mesh = mesh_from_polygons(&subdivided_cube_polygons(2));
        let kept = mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 10.0 }).unwrap();
        // 12 cube edges, each cut in 2 pieces; the 24 edges inside the flat sides are dropped.
        assert_eq!(kept.len(), 24);
        for [a, b] in &kept {
            let (p, q) = (mesh.positions[*a as usize], mesh.positions[*b as usize]);
            assert!(on_cube_edge(p, q), "{p} - {q} is not on a cube edge");
        }
        let all = mesh_edges(&mesh, EdgeSelection::All).unwrap();
        let on_edges = all
            .iter()
            .filter(|[a, b]| on_cube_edge(mesh.positions[*a as usize], mesh.positions[*b as usize]))
            .count();
        assert_eq!(on_edges, 24);
        // 0 degrees keeps every edge; past the cube's 90 degrees, none is left.
        let zero = mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 0.0 }).unwrap();
        assert_eq!(zero, all);
        assert_eq!(
            mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 89.0 })
                .unwrap()
                .len(),
            24
        );
        assert!(
            mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 91.0 })
                .unwrap()
                .is_empty()
        );
    }

    fn min_dihedral_ignores_inconsistent_orientation() {
        let mut polygons = subdivided_cube_polygons(2);
        // Turn every other face inside out: the coplanar neighbours must still count as 0 degrees.
        for polygon in polygons.iter_mut().step_by(2) {
            polygon.reverse();
        }
        let mesh = mesh_from_polygons(&polygons);
        let kept = mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 10.0 }).unwrap();
        assert_eq!(kept.len(), 24);
    }

    fn boundary_edges_are_always_kept() {
        let mesh = flat_grid(2);
        assert_eq!(mesh_edges(&mesh, EdgeSelection::All).unwrap().len(), 12);
        assert_eq!(mesh.boundary_edge_count(), 8);
        assert!(!mesh.is_closed());
        let kept = mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 10.0 }).unwrap();
        assert_eq!(kept.len(), 8);
        for [a, b] in kept {
            let (p, q) = (mesh.positions[a as usize], mesh.positions[b as usize]);
            let on_rim = |k: usize| p[k] == q[k] && (p[k] == 0.0 || p[k] == 2.0);
            assert!(on_rim(0) || on_rim(1), "{p} - {q} is inside the grid");
        }
    }

    fn non_manifold_edges_are_always_kept() {
        // Three triangles on the edge (0,0,0)-(1,0,0): two coplanar, one folded up.
        let a = DVec3::ZERO;
        let b = DVec3::X;
        let polygons = vec![
            vec![a, b, DVec3::new(0.5, 1.0, 0.0)],
            vec![b, a, DVec3::new(0.5, -1.0, 0.0)],
            vec![a, b, DVec3::new(0.5, 0.0, 1.0)],
        ];
        let mesh = mesh_from_polygons(&polygons);
        let kept = mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 10.0 }).unwrap();
        // The shared edge (3 faces) and the 6 boundary edges: all 7.
        assert_eq!(kept.len(), 7);
        assert!(kept.contains(&[0, 1]));
        assert_eq!(mesh.boundary_edge_count(), 6);
        assert!(!mesh.is_closed());
    }

    fn degenerate_triangles_give_no_self_edges() {
        let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
        let mesh = PolygonMesh::new(positions, vec![0, 3, 6], vec![0, 0, 1, 0, 1, 2], None).unwrap();
        let edges = mesh_edges(&mesh, EdgeSelection::All).unwrap();
        assert_eq!(edges, vec![[0, 1], [0, 2], [1, 2]]);
        // The degenerate triangle has no normal: its edge to the real triangle is kept.
        let kept = mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 10.0 }).unwrap();
        assert!(kept.contains(&[0, 1]));
    }

    fn fraction_keeps_the_rounded_count_reproducibly() {
        let mesh = mesh_from_polygons(&subdivided_cube_polygons(2));
        let all = mesh_edges(&mesh, EdgeSelection::All).unwrap();
        assert_eq!(all.len(), 48);
        for (fraction, expected) in [(0.3, 14), (0.5, 24), (0.51, 24), (0.99, 48), (1.0, 48)] {
            let picked = mesh_edges(&mesh, EdgeSelection::Fraction { fraction, seed: 7 }).unwrap();
            assert_eq!(picked.len(), expected, "fraction {fraction}");
            assert!(picked.windows(2).all(|w| w[0] < w[1]), "sorted and unique");
            assert!(picked.iter().all(|e| all.binary_search(e).is_ok()));
        }
        assert_eq!(
            mesh_edges(
                &mesh,
                EdgeSelection::Fraction {
                    fraction: 1.0,
                    seed: 3
                }
            )
            .unwrap(),
            all
        );
        let half = |seed| {
            mesh_edges(
                &mesh,
                EdgeSelection::Fraction {
                    fraction: 0.5,
                    seed,
                },
            )
            .unwrap()
        };
        assert_eq!(half(11), half(11));
        assert_ne!(half(11), half(12));
        // 0.01 of 48 edges rounds to none.
        assert!(mesh_edges(
            &mesh,
            EdgeSelection::Fraction {
                fraction: 0.01,
                seed: 1
            }
        )
        .unwrap()
        .is_empty());
    }

    fn fraction_picks_every_edge_equally_often() {
        let mesh = mesh_from_polygons(&subdivided_cube_polygons(2));
        let all = mesh_edges(&mesh, EdgeSelection::All).unwrap();
        let seeds = 4000;
        let mut hits = vec![0usize; all.len()];
        for seed in 0..seeds {
            let picked = mesh_edges(
                &mesh,
                EdgeSelection::Fraction {
                    fraction: 0.25,
                    seed,
                },
            )
            .unwrap();
            for e in picked {
                hits[all.binary_search(&e).unwrap()] += 1;
            }
        }
        // Each edge is in a sample of 12 of 48 with probability 1/4: 1000 of 4000, standard
        // deviation sqrt(4000 * 1/4 * 3/4) = 27; 5 deviations either side.
        for (e, &h) in hits.iter().enumerate() {
            assert!(
                (865..=1135).contains(&h),
                "edge {e} picked {h} times of {seeds}"
            );
        }
    }

    fn invalid_parameters_are_named() {
        let mesh = flat_grid(1);
        for degrees in [-1.0, 180.5, f64::NAN] {
            match mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees }) {
                Err(Error::InvalidParameter {
                    name: "degrees", ..
                }) => {}
                other => panic!("degrees {degrees}: {other:?}"),
            }
        }
        for fraction in [0.0, -0.5, 1.0 + 1e-9, f64::NAN, f64::INFINITY] {
            match mesh_edges(&mesh, EdgeSelection::Fraction { fraction, seed: 0 }) {
                Err(Error::InvalidParameter {
                    name: "fraction", ..
                }) => {}
                other => panic!("fraction {fraction}: {other:?}"),
            }
        }
        assert!(mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 180.0 }).is_ok());
    }

    fn hand_built_invalid_meshes_are_refused_without_panic() {
        let broken = PolygonMesh {
            positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
            face_offsets: vec![0, 3, 9],
            face_vertices: vec![0, 1, 2],
            texcoords: None,
        };
        assert!(matches!(
            mesh_edges(&broken, EdgeSelection::All),
            Err(Error::InvalidMesh(_))
        ));
        // The counting methods skip what is out of bounds rather than panic.
        assert_eq!(broken.boundary_edge_count(), 3);
        let out_of_range = PolygonMesh {
            face_vertices: vec![0, 1, 7],
            face_offsets: vec![0, 3],
            ..broken
        };
        assert!(matches!(
            mesh_edges(&out_of_range, EdgeSelection::All),
            Err(Error::InvalidMesh(_))
        ));
        let empty = PolygonMesh::default();
        assert!(!empty.is_closed());
        assert_eq!(empty.boundary_edge_count(), 0);
    }

    fn half_the_edges_of_a_height_field_mesh_recover_the_surface() {
        // z = sin(3x) cos(2y) sampled on a 30 x 30 grid of [0, 1]^2, two triangles per cell.
        let n = 30;
        let at = |i: usize| i as f64 / (n - 1) as f64;
        let mut positions = Vec::new();
        for j in 0..n {
            for i in 0..n {
                positions.push(DVec3::new(at(i), at(j), height(at(i), at(j))));
            }
        }
        let mut offsets = vec![0u32];
        let mut vertices = Vec::new();
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let v = |di: usize, dj: usize| ((j + dj) * n + i + di) as u32;
                for triangle in [[v(0, 0), v(1, 0), v(1, 1)], [v(0, 0), v(1, 1), v(0, 1)]] {
                    vertices.extend_from_slice(&triangle);
                    offsets.push(vertices.len() as u32);
                }
            }
        }
        let mesh = PolygonMesh::new(positions, offsets, vertices, None).unwrap();
        let all = mesh_edges(&mesh, EdgeSelection::All).unwrap();
        // 29 x 30 edges along each axis and one diagonal per cell.
        assert_eq!(all.len(), 2 * 29 * 30 + 29 * 29);

        let (lo, hi) = mesh.bounding_box();
        let diag = (hi - lo).length();
        let error = |selection| {
            let edges = mesh_edges(&mesh, selection).unwrap();
            let lines = edges
                .iter()
                .map(|&[a, b]| {
                    let (p0, p1) = (mesh.positions[a as usize], mesh.positions[b as usize]);
                    Line {
                        p0,
                        p1,
                        uv0: p0.truncate(),
                        uv1: p1.truncate(),
                    }
                })
                .collect();
            let set = LineSet::new(lines, Topology::Plane).unwrap();
            let surface = Surface::new(set, Smoothness::new(0.03).unwrap()).unwrap();
            let (mut worst, mut worst_inside, mut sum_sq) = (0.0f64, 0.0f64, 0.0);
            for j in 0..n {
                for i in 0..n {
                    let (x, y) = (at(i), at(j));
                    let truth = DVec3::new(x, y, height(x, y));
                    let got = surface.evaluate(DVec2::new(x, y)).position;
                    let e = (got - truth).length();
                    worst = worst.max(e);
                    sum_sq += e * e;
                    if (3..n - 3).contains(&i) && (3..n - 3).contains(&j) {
                        worst_inside = worst_inside.max(e);
                    }
                }
            }
            let rms = (sum_sq / (n * n) as f64).sqrt();
            (edges.len(), [worst / diag, worst_inside / diag, rms / diag])
        };
        // Errors relative to the diagonal: [worst, worst 3 cells or more inside the rim, rms].
        // With every edge: about [0.019, 0.0019, 0.0033]; the rim's error is the weighted mean's
        // bias where lines lie on one side only.
        let (_, full) = error(EdgeSelection::All);
        assert!(
            full[0] < 0.025 && full[1] < 0.003 && full[2] < 0.005,
            "all edges: {full:?}"
        );
        for seed in [2024, 7, 99] {
            let (count, half) = error(EdgeSelection::Fraction {
                fraction: 0.5,
                seed,
            });
            assert_eq!(count, (all.len() as f64 * 0.5).round() as usize);
            eprintln!("seed {seed}: {half:?}");
            // Half the edges: within 4% of the diagonal everywhere, 2% inside, 0.6% rms.
            assert!(
                half[0] < 0.04 && half[1] < 0.02 && half[2] < 0.006,
                "half the edges, seed {seed}: {half:?}"
            );
        }
    }
}
