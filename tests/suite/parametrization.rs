//! Parametrizations recover the coordinates their shapes are built from.

use crate::common::*;
use core::f64::consts::TAU;
use glam::{DMat3, DVec2, DVec3};
use raglines::sphere_point;
use raglines::{cylinder_axis, Axis, Error, Parametrization, PolygonMesh, Topology};

fn points_only(positions: Vec<DVec3>) -> PolygonMesh {
    PolygonMesh::new(positions, vec![0], vec![], None).unwrap()
}

fn tilt() -> DMat3 {
    DMat3::from_rotation_z(0.4) * DMat3::from_rotation_x(0.9) * DMat3::from_rotation_y(-0.3)
}

tests! {
    fn best_fit_plane_recovers_in_plane_coordinates_of_a_tilted_grid() {
        // s in [0, 2] along a, t in [0, 1] along b, tilted and moved: uv is (s / 2, t) up to a
        // flip of each axis.
        let (a, b) = (tilt() * DVec3::X, tilt() * DVec3::Y);
        let origin = DVec3::new(3.0, -1.0, 7.0);
        let st: Vec<DVec2> = (0..11).flat_map(|j| (0..21).map(move |i| DVec2::new(i as f64 * 0.1, j as f64 * 0.1))).collect();
        let mesh = points_only(st.iter().map(|q| origin + a * q.x + b * q.y).collect());
        let p = Parametrization::BestFitPlane.apply(&mesh).unwrap();
        assert_eq!(p.topology, Topology::Plane);
        let flip = |x: f64, reference: f64| if (x - reference).abs() < 1e-6 { x } else { 1.0 - x };
        for (q, uv) in st.iter().zip(&p.uv) {
            let (u0, v0) = (q.x / 2.0, q.y);
            let (u, v) = (flip(uv.x, u0), flip(uv.y, v0));
            assert_close(&format!("u of {q}"), u, u0, 1e-9);
            assert_close(&format!("v of {q}"), v, v0, 1e-9);
        }
    }

    fn planar_is_spec_eqs_20_to_25() {
        let mesh = points_only(vec![DVec3::new(-2.0, 1.0, 5.0), DVec3::new(2.0, 3.0, 0.0), DVec3::new(0.0, 2.0, 9.0)]);
        let p = Parametrization::Planar(None).apply(&mesh).unwrap();
        assert_eq!(p.uv, vec![DVec2::new(0.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(0.5, 0.5)]);
    }

    fn cylindrical_recovers_angle_and_height_of_a_short_wide_tube() {
        // Radius 2, height 1, axis tilted: wider than tall, so only the normals find the axis.
        let (n, rows) = (24, 5);
        let axis = tilt() * DVec3::Z;
        let (e1, e2) = (tilt() * DVec3::X, tilt() * DVec3::Y);
        let origin = DVec3::new(1.0, 2.0, 3.0);
        let mesh = grid_mesh(rows, n, true, Faces::Quads, |i, j| {
            let angle = TAU * i as f64 / n as f64;
            origin + (e1 * angle.cos() + e2 * angle.sin()) * 2.0 + axis * (j as f64 / (rows - 1) as f64)
        });
        let found = cylinder_axis(&mesh);
        assert!(found.direction.cross(axis).length() < 1e-9, "axis {} vs {axis}", found.direction);
        let p = Parametrization::Cylindrical(None).apply(&mesh).unwrap();
        assert_eq!(p.topology, Topology::Cylinder);
        // v is the height (or 1 - height); u steps by 1/n round each ring, one way or the other.
        let v_sign = if p.uv[n].y > p.uv[0].y { 1.0 } else { -1.0 };
        let step = (p.uv[1].x - p.uv[0].x + 1.5).rem_euclid(1.0) - 0.5;
        assert_close("u step", step.abs(), 1.0 / n as f64, 1e-9);
        for j in 0..rows {
            for i in 0..n {
                let uv = p.uv[j * n + i];
                let height = j as f64 / (rows - 1) as f64;
                let v = if v_sign > 0.0 { height } else { 1.0 - height };
                assert_close(&format!("v at ({i}, {j})"), uv.y, v, 1e-9);
                let du = (uv.x - p.uv[j * n].x - step * i as f64 + 10.5).rem_euclid(1.0) - 0.5;
                assert_close(&format!("u at ({i}, {j})"), du, 0.0, 1e-9);
            }
        }
        // A given axis is used as it is.
        let given = Axis { origin, direction: axis * 3.0 };
        let q = Parametrization::Cylindrical(Some(given)).apply(&mesh).unwrap();
        for (j, b) in q.uv.iter().enumerate() {
            let height = (j / n) as f64 / (rows - 1) as f64;
            assert_close("v is the height along the given axis", b.y, height, 1e-9);
        }
    }

    fn spherical_keeps_the_angles_between_directions() {
        let mut rng = Rng::new(4);
        let center = DVec3::new(0.5, -2.0, 1.0);
        let directions: Vec<DVec3> = (0..60).map(|_| rng.vec3(-1.0, 1.0).normalize()).collect();
        let mesh = points_only(directions.iter().map(|&d| center + d * rng.range(0.5, 2.0)).collect());
        let p = Parametrization::Spherical(Some(center)).apply(&mesh).unwrap();
        assert_eq!(p.topology, Topology::Sphere);
        for i in 0..directions.len() {
            for j in 0..i {
                let on_sphere = sphere_point(p.uv[i]).angle_between(sphere_point(p.uv[j]));
                let in_data = directions[i].angle_between(directions[j]);
                assert_close(&format!("angle {i}-{j}"), on_sphere, in_data, 1e-9);
            }
        }
    }

    fn texcoords_are_taken_as_given() {
        let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
        let t = vec![DVec2::new(0.1, 0.2), DVec2::new(0.9, 0.2), DVec2::new(0.1, 0.8)];
        let mesh = PolygonMesh::new(positions.clone(), vec![0, 3], vec![0, 1, 2], Some(t.clone())).unwrap();
        assert_eq!(Parametrization::TexCoords.apply(&mesh).unwrap().uv, t);
        let err = Parametrization::TexCoords.apply(&points_only(positions)).unwrap_err();
        assert!(err.to_string().contains("texture coordinates"), "{err}");
    }

    fn degenerate_data_gives_clear_errors() {
        let line = points_only((0..5).map(|i| DVec3::splat(i as f64)).collect());
        let err = Parametrization::BestFitPlane.apply(&line).unwrap_err();
        assert!(err.to_string().contains("no plane fits"), "{err}");
        let at_centre = points_only(vec![DVec3::ZERO, DVec3::X, -DVec3::X, DVec3::Y]);
        let err = Parametrization::Spherical(Some(DVec3::ZERO)).apply(&at_centre).unwrap_err();
        assert!(err.to_string().contains("vertex 0 is at the centre"), "{err}");
        let zero_axis = Axis { origin: DVec3::ZERO, direction: DVec3::ZERO };
        let err = Parametrization::Cylindrical(Some(zero_axis)).apply(&at_centre).unwrap_err();
        assert!(matches!(err, Error::InvalidArgument { argument: "axis", .. }), "{err}");
        let flat = points_only(vec![DVec3::ZERO, DVec3::X, DVec3::Y]);
        let err = Parametrization::Cylindrical(Some(Axis { origin: DVec3::ZERO, direction: DVec3::Z })).apply(&flat).unwrap_err();
        assert!(err.to_string().contains("no extent along the cylinder's axis"), "{err}");
    }
}

tests! {
    fn the_axis_of_a_finely_meshed_noisy_scan_is_found() {
        // 134 rings 0.03 apart with radial noise 0.02: the face normals are mostly noise, the
        // vertices still lie round the axis.
        let (n, rows) = (125, 134);
        let mut rng = Rng::new(12);
        let axis = tilt() * DVec3::Z;
        let (e1, e2) = (tilt() * DVec3::X, tilt() * DVec3::Y);
        let noise: Vec<f64> = (0..n * rows).map(|_| rng.range(-0.02, 0.02) * 3f64.sqrt()).collect();
        let mesh = grid_mesh(rows, n, true, Faces::Triangles, |i, j| {
            let angle = TAU * i as f64 / n as f64;
            let h = 0.03 * j as f64;
            let radius = 1.0 + 0.2 * (h * 2.0).cos() + noise[j * n + i];
            (e1 * angle.cos() + e2 * angle.sin()) * radius + axis * h
        });
        let found = cylinder_axis(&mesh).direction;
        let degrees = found.angle_between(axis).min(found.angle_between(-axis)).to_degrees();
        assert!(degrees < 0.5, "axis {found} is {degrees} degrees off {axis}");
    }
}

tests! {
    fn a_hand_made_invalid_mesh_is_refused_not_a_panic() {
        let mut mesh = points_only(vec![DVec3::ZERO, DVec3::X, DVec3::Y]);
        mesh.face_offsets = vec![0, 3];
        mesh.face_vertices = vec![0, 1, 7];
        assert_eq!(Parametrization::auto(&mesh).name(), "planar");
        for p in [Parametrization::Spherical(None), Parametrization::Toroidal, Parametrization::BestFitPlane] {
            let err = p.apply(&mesh).unwrap_err().to_string();
            assert!(err.contains("out of range"), "{err}");
        }
        let err = raglines::MeshLines::new(&mesh, raglines::EdgeSelection::All, None).unwrap_err().to_string();
        assert!(err.contains("out of range"), "{err}");
    }
}
