//! Parametrizations computed from the mesh itself: chosen by topology, fold-free, areas kept
//! within stated bounds, and surfaces through the vertices; rigid motions and renumbering
//! change nothing that matters; bad meshes are refused with what was found.

use crate::common::shapes::*;
use crate::common::*;
use glam::{DMat3, DVec3};
use raglines::{EdgeSelection, MeshLines, Parametrization, PolygonMesh, Smoothness, Surface};

/// Small enough for the browser's test page, large enough for the shapes' features.
const N: usize = 2000;

/// The smallest RMS distance, relative to the diagonal, from the vertices to the surface over
/// a few small sigmas, and the sigma that gave it.
fn best_fit(mesh: &PolygonMesh, fit: &MeshLines) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0);
    for sigma in [0.0005, 0.001, 0.002] {
        let surface = Surface::new(fit.lines.clone(), Smoothness::new(sigma).unwrap()).unwrap();
        let report = surface
            .distance_to_points(&mesh.positions, &fit.vertex_uv)
            .unwrap();
        if report.relative_rms() < best.0 {
            best = (report.relative_rms(), sigma);
        }
    }
    best
}

fn auto(mesh: &PolygonMesh) -> MeshLines {
    MeshLines::new(mesh, EdgeSelection::All, None).unwrap()
}

tests! {
    fn the_topology_of_each_class_is_found() {
        // (mesh, parts, boundary loops of the largest, its genus)
        let cases: [(&str, PolygonMesh, usize, usize, Option<u32>); 9] = [
            ("dumbbell", dumbbell(N), 1, 0, Some(0)),
            ("hemisphere cap", hemisphere_cap(N), 1, 1, Some(0)),
            ("s strip", s_strip(N), 1, 1, Some(0)),
            ("flared tube", flared_tube(N), 1, 2, Some(0)),
            ("bent tube", bent_tube(N), 1, 2, Some(0)),
            ("torus knot", torus_knot_tube(N), 1, 0, Some(1)),
            ("plate with a hole", plate_with_hole(N), 1, 0, Some(1)),
            ("two parts", two_parts(), 2, 0, Some(0)),
            ("atlas", with_atlas(), 3, 1, Some(0)),
        ];
        for (name, mesh, parts, boundaries, genus) in cases {
            let found = mesh.topology();
            assert_eq!(found.components.len(), parts, "{name}: {}", found.describe());
            let largest = &found.components[0];
            assert_eq!((largest.boundaries, largest.genus()), (boundaries, genus), "{name}: {}", found.describe());
            assert_eq!((found.non_manifold_edges, found.misoriented_edges), (0, 0), "{name}");
            let faces: usize = found.components.iter().map(|c| c.faces.len()).sum();
            assert_eq!(faces, mesh.face_count(), "{name}: every face in one part");
        }
    }

    fn auto_picks_by_topology_then_by_measured_folds() {
        let cases: [(&str, PolygonMesh, &str); 11] = [
            ("dumbbell", dumbbell(N), "sphere-map"),
            ("concave blob", concave_blob(N), "sphere-map"),
            ("noisy sphere (star-shaped)", noisy_sphere(N, 5), "spherical"),
            ("hemisphere cap", hemisphere_cap(N), "disk"),
            ("saddle (a height field)", saddle(N), "planar"),
            ("tilted relief", tilted_relief(N), "best-fit"),
            ("s strip", s_strip(N), "disk"),
            ("partial tube", partial_tube(N), "disk"),
            ("plate with a hole", plate_with_hole(N), "toroidal"),
            ("flared tube (folded around its axis at the flares)", flared_tube(N), "cylinder-map"),
            ("bent tube (folded around any axis)", bent_tube(N), "cylinder-map"),
        ];
        for (name, mesh, expected) in cases {
            assert_eq!(Parametrization::auto(&mesh).name(), expected, "{name}");
        }
    }

    fn closed_meshes_map_to_the_sphere_with_no_fold_areas_kept_and_a_close_fit() {
        check_maps([
            ("eared body", eared_body(N), Parametrization::SphereMap),
            ("dumbbell", dumbbell(N), Parametrization::SphereMap),
            ("concave blob", concave_blob(N), Parametrization::SphereMap),
            ("noisy sphere", noisy_sphere(N, 5), Parametrization::SphereMap),
        ], 3e-3);
    }

    fn disks_map_to_the_plane_with_no_fold_areas_kept_and_a_close_fit() {
        check_maps([
            ("hemisphere cap", hemisphere_cap(N), Parametrization::Disk),
            ("saddle", saddle(N), Parametrization::Disk),
            ("tilted relief", tilted_relief(N), Parametrization::Disk),
        ], 2e-3);
        check_maps([
            ("s strip", s_strip(N), Parametrization::Disk),
            ("partial tube", partial_tube(N), Parametrization::Disk),
        ], 2e-3);
    }

    fn annuli_map_to_the_cylinder_with_no_fold_areas_kept_and_a_close_fit() {
        check_maps([
            ("bent tube", bent_tube(N), Parametrization::CylinderMap),
            ("flared tube", flared_tube(N), Parametrization::CylinderMap),
        ], 2e-3);
    }

    fn projections_report_their_folds() {
        // The planar projection of a tilted relief folds where the relief leans over; the
        // quality says so, where the disk map has none.
        let mesh = tilted_relief(N);
        let planar = MeshLines::new(&mesh, EdgeSelection::All, Some(Parametrization::Planar(None))).unwrap();
        assert!(planar.quality.folded_faces > 0, "{:?}", planar.quality);
        let disk = MeshLines::new(&mesh, EdgeSelection::All, Some(Parametrization::Disk)).unwrap();
        assert_eq!(disk.quality.folded_faces, 0);
    }

    fn a_rigid_motion_moves_the_surface_with_it() {
        for (name, mesh, map) in [
            ("dumbbell", dumbbell(N), Parametrization::SphereMap),
            ("s strip", s_strip(N), Parametrization::Disk),
            ("bent tube", bent_tube(N), Parametrization::CylinderMap),
        ] {
            let turn = DMat3::from_rotation_z(0.7) * DMat3::from_rotation_x(-1.1);
            let shift = DVec3::new(3.0, -2.0, 5.0);
            let mut moved = mesh.clone();
            moved.positions.iter_mut().for_each(|p| *p = turn * *p + shift);
            let (a, b) = (
                MeshLines::new(&mesh, EdgeSelection::All, Some(map)).unwrap(),
                MeshLines::new(&moved, EdgeSelection::All, Some(map)).unwrap(),
            );
            for k in 0..2 {
                assert_close(name, b.quality.area_ratio[k], a.quality.area_ratio[k], 0.02 * a.quality.area_ratio[k]);
            }
            let smoothness = Smoothness::new(0.001).unwrap();
            let (sa, sb) = (
                Surface::new(a.lines, smoothness).unwrap(),
                Surface::new(b.lines, smoothness).unwrap(),
            );
            let diagonal = {
                let (lo, hi) = mesh.bounding_box();
                (hi - lo).length()
            };
            // The maps are found iteratively, so rounding makes them differ a little: the
            // surfaces agree within the fit's own accuracy (the maps test's bound), and fit
            // their meshes alike.
            let (mut sum, mut count) = (0.0, 0);
            for v in (0..mesh.positions.len()).step_by(7) {
                let pa = sa.evaluate(a.vertex_uv[v]).position;
                let pb = sb.evaluate(b.vertex_uv[v]).position;
                sum += (pb - (turn * pa + shift)).length_squared();
                count += 1;
            }
            let rms = (sum / count as f64).sqrt() / diagonal;
            assert!(rms <= 2e-3, "{name}: the surfaces differ by {rms:.2e} of the diagonal (RMS)");
            let ra = sa.distance_to_points(&mesh.positions, &a.vertex_uv).unwrap().relative_rms();
            let rb = sb.distance_to_points(&moved.positions, &b.vertex_uv).unwrap().relative_rms();
            assert!((rb / ra - 1.0).abs() < 0.25, "{name}: RMS {ra:.3e} then {rb:.3e}");
        }
    }

    fn renumbering_the_vertices_changes_the_quality_only_within_noise() {
        for (name, mesh, map) in [
            ("concave blob", concave_blob(N), Parametrization::SphereMap),
            ("hemisphere cap", hemisphere_cap(N), Parametrization::Disk),
            ("flared tube", flared_tube(N), Parametrization::CylinderMap),
        ] {
            let n = mesh.positions.len();
            // A fixed permutation: vertex v becomes (v * 7919 + 11) mod n (7919 is prime).
            let step = (0..).map(|k| 7919 + k).find(|s| gcd(*s, n) == 1).unwrap();
            let new_index: Vec<u32> = (0..n).map(|v| ((v * step + 11) % n) as u32).collect();
            let mut positions = vec![DVec3::ZERO; n];
            for v in 0..n {
                positions[new_index[v] as usize] = mesh.positions[v];
            }
            let vertices = mesh.face_vertices.iter().map(|&v| new_index[v as usize]).collect();
            let renumbered = PolygonMesh::new(positions, mesh.face_offsets.clone(), vertices, None).unwrap();
            let (a, b) = (
                MeshLines::new(&mesh, EdgeSelection::All, Some(map)).unwrap().quality,
                MeshLines::new(&renumbered, EdgeSelection::All, Some(map)).unwrap().quality,
            );
            assert_eq!(b.folded_faces, 0, "{name}");
            for k in 0..2 {
                let change = (b.area_ratio[k] / a.area_ratio[k] - 1.0).abs();
                assert!(change < 0.05, "{name}: {a:?} then {b:?}");
            }
        }
    }

    fn meshes_the_maps_do_not_fit_are_refused_with_what_was_found() {
        let message = |mesh: &PolygonMesh, map: Parametrization| {
            MeshLines::new(mesh, EdgeSelection::All, Some(map)).unwrap_err().to_string()
        };
        let m = message(&two_parts(), Parametrization::SphereMap);
        for word in ["sphere-map", "2 components", "component"] {
            assert!(m.contains(word), "{m}");
        }
        // Auto on several parts takes the largest one's kind of map, and says so.
        let m = MeshLines::new(&two_parts(), EdgeSelection::All, None).unwrap_err().to_string();
        assert!(m.contains("2 components") && m.contains("\"largest\""), "{m}");
        let m = message(&dumbbell(N), Parametrization::Disk);
        assert!(m.contains("needs a disk") && m.contains("closed surface of genus 0"), "{m}");
        let m = message(&flared_tube(N), Parametrization::SphereMap);
        assert!(m.contains("annulus"), "{m}");
        let m = message(&hemisphere_cap(N), Parametrization::CylinderMap);
        assert!(m.contains("cylinder-map") && m.contains("needs an annulus (two boundary loops)"), "{m}");
        // Three faces on one edge: not a manifold.
        let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        let fan = PolygonMesh::new(
            vec![p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(0.0, 1.0, 0.0), p(0.0, -1.0, 0.0), p(0.0, 0.0, 1.0)],
            vec![0, 3, 6, 9],
            vec![0, 1, 2, 1, 0, 3, 0, 1, 4],
            None,
        )
        .unwrap();
        let m = message(&fan, Parametrization::Disk);
        assert!(m.contains("1 edge in more than two faces"), "{m}");
        // A facet welded to an edge (a corner given twice) is left out, not a part of its own.
        let mut welded = hemisphere_cap(N);
        let [a, b] = [welded.face(0)[0], welded.face(0)[1]];
        welded.face_vertices.extend([a, b, b]);
        welded.face_offsets.push(welded.face_vertices.len() as u32);
        let found = welded.topology();
        assert_eq!((found.components.len(), found.degenerate_faces), (1, 1), "{}", found.describe());
        let fit = MeshLines::new(&welded, EdgeSelection::All, Some(Parametrization::Disk)).unwrap();
        assert_eq!(fit.quality.folded_faces, 0);
        // A "closed" mesh with a crack (one face missing) is a disk: the sphere map is refused
        // with what was found, and auto maps it as the disk it is, fold-free.
        let mut cracked = noisy_sphere(N, 5);
        cracked.face_offsets.pop();
        let keep = *cracked.face_offsets.last().unwrap() as usize;
        cracked.face_vertices.truncate(keep);
        let m = message(&cracked, Parametrization::SphereMap);
        assert!(m.contains("a disk (one boundary loop)"), "{m}");
        let fit = auto(&cracked);
        assert_eq!(fit.quality.folded_faces, 0, "{}: {:?}", fit.parametrization.name(), fit.quality);
        // Ears many times longer than wide, finely meshed: the start squeezes them by orders
        // of magnitude, which the map does not undo. It folds nothing, and its quality says
        // how squeezed it is, so that nobody takes one sigma for enough. Natively only:
        // 30,000 vertices.
        #[cfg(not(target_arch = "wasm32"))]
        {
            let fit = MeshLines::new(&eared_body(30_000), EdgeSelection::All, Some(Parametrization::SphereMap)).unwrap();
            assert_eq!(fit.quality.folded_faces, 0);
            assert!(fit.quality.area_ratio[0] < 0.1, "{:?}", fit.quality);
        }
    }

    fn one_part_of_several_can_be_taken() {
        let mesh = two_parts();
        let found = mesh.topology();
        let largest = mesh.component(0).unwrap();
        assert_eq!(largest.face_count(), found.components[0].faces.len());
        assert_eq!(largest.positions.len(), found.components[0].vertices);
        assert!(largest.topology().is_simple());
        let small = mesh.component(1).unwrap();
        assert_eq!(small.positions.len() + largest.positions.len(), mesh.positions.len());
        let fit = auto(&largest);
        assert_eq!(fit.quality.folded_faces, 0);
        let m = mesh.component(2).unwrap_err().to_string();
        assert!(m.contains("component") && m.contains("no part 2"), "{m}");
    }

    fn an_atlas_is_parametrized_as_the_surface_its_charts_cut() {
        // Three charts, three parts; welded at the seams, a closed cube: star-shaped about
        // its centre, so the spherical projection, whatever the texture coordinates say.
        let mesh = with_atlas();
        let picked = Parametrization::auto(&mesh);
        assert_eq!(picked, Parametrization::Spherical(None));
        check_maps([("atlas", mesh.clone(), picked)], 3e-3);
        // Copies of a vertex along the seams (at one position, to rounding: the charts compute
        // them apart) get its parameters, as one vertex would.
        let key = |p: &DVec3| (*p * 1e6).round().as_i64vec3().to_array();
        let fit = auto(&mesh);
        let mut by_position = std::collections::HashMap::new();
        let mut copies = 0;
        for (v, p) in mesh.positions.iter().enumerate() {
            match by_position.get(&key(p)) {
                Some(&first) => {
                    copies += 1;
                    assert_eq!(fit.vertex_uv[v], fit.vertex_uv[first], "vertex {v} at {p}");
                }
                None => {
                    by_position.insert(key(p), v);
                }
            }
        }
        let k = ATLAS_CELLS;
        assert_eq!(copies, mesh.positions.len() - (6 * k * k + 2));
        // The maps computed from the mesh see the welded cube too: the sphere map takes it,
        // fold-free, seam copies alike; the disk map refuses it as what it is once welded.
        check_maps([("atlas", mesh.clone(), Parametrization::SphereMap)], 3e-3);
        let map = MeshLines::new(&mesh, EdgeSelection::All, Some(Parametrization::SphereMap)).unwrap();
        for (v, p) in mesh.positions.iter().enumerate() {
            let first = by_position[&key(p)];
            assert_eq!(map.vertex_uv[v], map.vertex_uv[first], "vertex {v} at {p}");
        }
        let m = MeshLines::new(&mesh, EdgeSelection::All, Some(Parametrization::Disk)).unwrap_err().to_string();
        assert!(m.contains("closed surface of genus 0") && m.contains("welded"), "{m}");
        // Asked for, the texture coordinates are still the file's.
        let t = MeshLines::new(&mesh, EdgeSelection::All, Some(Parametrization::TexCoords)).unwrap();
        assert_eq!(&t.vertex_uv, mesh.texcoords.as_ref().unwrap());
    }

    fn one_chart_that_folds_nothing_keeps_its_texture_coordinates() {
        let mut mesh = saddle(N);
        mesh.texcoords = Some(mesh.positions.iter().map(|p| p.truncate() * 0.4 + 0.5).collect());
        assert_eq!(Parametrization::auto(&mesh), Parametrization::TexCoords);
        let fit = auto(&mesh);
        assert_eq!((fit.parametrization, fit.quality.folded_faces), (Parametrization::TexCoords, 0));
        // Texture coordinates that fold (one triangle's corners swapped in texture space) are
        // passed over for the shape: a height field, so planar.
        let corners = mesh.face(0).to_vec();
        let t = mesh.texcoords.as_mut().unwrap();
        t.swap(corners[0] as usize, corners[1] as usize);
        assert_eq!(Parametrization::auto(&mesh).name(), "planar");
    }

    fn a_closed_genus_2_surface_is_refused_by_auto_with_what_was_found() {
        let mesh = two_hole_slab(4);
        let found = mesh.topology();
        assert!(found.is_simple(), "{}", found.describe());
        assert_eq!((found.components[0].boundaries, found.components[0].genus()), (0, Some(2)));
        let m = MeshLines::new(&mesh, EdgeSelection::All, None).unwrap_err().to_string();
        for word in ["genus 2", "spherical", "genus 1 or more"] {
            assert!(m.contains(word), "{m}");
        }
    }

    fn a_closed_genus_1_surface_the_toroidal_projection_folds_is_refused_by_auto() {
        let mesh = torus_knot_tube(N);
        // auto names the projection of the class, but MeshLines does not take it silently.
        assert_eq!(Parametrization::auto(&mesh), Parametrization::Toroidal);
        let m = MeshLines::new(&mesh, EdgeSelection::All, None).unwrap_err().to_string();
        for word in ["genus 1", "toroidal", "folds", "triangles"] {
            assert!(m.contains(word), "{m}");
        }
        // Asked for, the folded projection is given, its folds reported.
        let toroidal = MeshLines::new(&mesh, EdgeSelection::All, Some(Parametrization::Toroidal)).unwrap();
        assert!(toroidal.quality.folded_faces > 0, "{:?}", toroidal.quality);
        assert!(m.contains(&format!("({} of {} triangles)", toroidal.quality.folded_faces, toroidal.quality.faces)), "{m}");
        // A ring the projection handles is taken as before.
        let plate = plate_with_hole(N);
        let fit = auto(&plate);
        assert_eq!((fit.parametrization, fit.quality.folded_faces), (Parametrization::Toroidal, 0));
    }

    fn coverage_marks_the_grid_samples_on_the_data() {
        // A strip laid flat along u covers a band of the square: its samples are covered,
        // the rest are not; a sphere covers everything.
        let mesh = s_strip(N);
        let fit = MeshLines::new(&mesh, EdgeSelection::All, Some(Parametrization::Disk)).unwrap();
        let (nu, nv) = (64, 64);
        let covered = fit.coverage(&mesh, nu, nv).unwrap();
        assert_eq!(covered.len(), nu * nv);
        let fraction = covered.iter().filter(|&&c| c).count() as f64 / (nu * nv) as f64;
        // The strip is about 0.8 by 8: a tenth of the square, plus a grid step each side
        // and what its slight twist bends it by when laid flat.
        assert!(fraction > 0.08 && fraction < 0.25, "covered {fraction}");
        for uv in fit.vertex_uv.iter().step_by(7) {
            let (i, j) = ((uv.x * (nu - 1) as f64).round() as usize, (uv.y * (nv - 1) as f64).round() as usize);
            assert!(covered[j * nu + i], "vertex at {uv} not covered");
        }
        assert!(!covered[0] && !covered[nu * nv - 1], "corners covered");
        let sphere = noisy_sphere(N, 5);
        let fit = auto(&sphere);
        assert!(fit.coverage(&sphere, 16, 9).unwrap().iter().all(|&c| c));
        assert!(fit.coverage(&mesh, 16, 9).is_err(), "another mesh's vertex count");
    }
}

/// Each map folds nothing, keeps the middle 90% of the mesh's area within a factor of 2 of its
/// share, and gives a surface within `bound` (RMS, relative to the diagonal: SPEC's 3e-3 for
/// closed meshes, 2e-3 for open ones) of the vertices at the best of a few sigmas.
fn check_maps<const K: usize>(cases: [(&str, PolygonMesh, Parametrization); K], bound: f64) {
    for (name, mesh, map) in cases {
        let fit = MeshLines::new(&mesh, EdgeSelection::All, Some(map)).unwrap();
        let q = fit.quality;
        assert_eq!(q.folded_faces, 0, "{name}: {q:?}");
        assert_eq!(q.faces, mesh.face_count(), "{name}");
        assert!(
            q.area_ratio[0] >= 0.5 && q.area_ratio[1] <= 2.0,
            "{name}: {q:?}"
        );
        let (rms, sigma) = best_fit(&mesh, &fit);
        assert!(
            rms <= bound,
            "{name}: RMS {rms:.2e} of the diagonal at best (sigma {sigma})"
        );
    }
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
