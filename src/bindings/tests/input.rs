//! The real-data JS API as the browser sees it: mesh files in, lines equal to the native
//! core's out, distances, the sphere topology, and clear errors.

use crate::bindings::{input::JsInputMesh, surface::JsSurface};
use crate::test_support::js::*;
use crate::test_support::*;
use glam::{DVec2, DVec3};
use js_sys::Float64Array;
use raglines::{read_mesh, EdgeSelection, MeshLines, Parametrization, Smoothness, Surface};
use wasm_bindgen::{JsCast, JsValue};

/// An optional argument given, as the bindings' typed `Option` takes it.
fn arg<T: JsCast>(value: impl Into<JsValue>) -> Option<T> {
    Some(value.into().unchecked_into())
}

const CUBE_OBJ: &[u8] = include_bytes!("../../../tests/fixtures/meshes/cube.obj");
const CUBE_STL: &[u8] = include_bytes!("../../../tests/fixtures/meshes/cube_binary.stl");

fn u8s(bytes: &[u8]) -> JsValue {
    js_sys::Uint8Array::from(bytes).into()
}

fn floats(value: &JsValue) -> Vec<f64> {
    Float64Array::new(value).to_vec()
}

tests! {
    fn input_mesh_reads_files_and_counts_like_the_core() {
        for (bytes, name, format, faces, edges) in [
            (CUBE_OBJ, "cube.obj", "OBJ", 6, 12),
            (CUBE_STL, "cube.stl", "STL", 12, 18),
        ] {
            let mesh = JsInputMesh::read(u8s(bytes), arg(name)).unwrap();
            assert_eq!(mesh.format(), format);
            assert_eq!((mesh.vertex_count(), mesh.face_count(), mesh.edge_count()), (8, faces, edges));
            assert!(mesh.closed(), "{name} is a closed cube");
            assert_eq!(mesh.auto_parametrization(), "spherical");
            assert_eq!(mesh.positions().length(), 24);
            // Without a name the content decides.
            assert_eq!(JsInputMesh::read(u8s(bytes), None).unwrap().format(), format);
        }
    }

    fn mesh_lines_equal_the_native_ones() {
        let (native_mesh, _) = read_mesh(CUBE_STL, Some("cube.stl")).unwrap();
        let mesh = JsInputMesh::read(u8s(CUBE_STL), None).unwrap();
        let options = object(&[("parametrization", "spherical".into()), ("center", plain(&[0.5, 0.5, 0.5]))]);
        let lines = mesh.lines(arg(options)).unwrap();
        let native = MeshLines::new(&native_mesh, EdgeSelection::All, Some(Parametrization::Spherical(Some(DVec3::splat(0.5))))).unwrap();
        assert_eq!(get(&lines, "topology").as_string().unwrap(), "sphere");
        assert_eq!(get(&lines, "parametrization").as_string().unwrap(), "spherical");
        assert_eq!(get(&lines, "lineCount").as_f64().unwrap(), 18.0);
        let p0 = floats(&get(&lines, "p0"));
        let uv1 = floats(&get(&lines, "uv1"));
        for (k, l) in native.lines.lines().iter().enumerate() {
            assert_eq!(&p0[3 * k..3 * k + 3], &l.p0.to_array());
            assert_eq!(&uv1[2 * k..2 * k + 2], &l.uv1.to_array());
        }
        let vertex_uv = floats(&get(&lines, "vertexUv"));
        assert_eq!(vertex_uv.len(), 16);
        assert_eq!(DVec2::from_slice(&vertex_uv[6..8]), native.vertex_uv[3]);
        // Edge selections: creases of a cube of triangles are its 12 edges.
        let creases = mesh.lines(arg(object(&[("edges", object(&[("minDihedral", 30.0.into())]))]))).unwrap();
        assert_eq!(get(&creases, "lineCount").as_f64().unwrap(), 12.0);
        let half = mesh.lines(arg(object(&[("edges", object(&[("fraction", 0.5.into()), ("seed", 3.0.into())]))]))).unwrap();
        assert_eq!(get(&half, "lineCount").as_f64().unwrap(), 9.0);
    }

    fn a_sphere_surface_and_its_distances_match_the_core() {
        let mesh = JsInputMesh::read(u8s(CUBE_OBJ), None).unwrap();
        let lines = mesh.lines(None).unwrap();
        let options = object(&[("topology", get(&lines, "topology")), ("sigma", 0.05.into())]);
        let surface = JsSurface::new(lines.clone(), options).unwrap();
        assert_eq!(surface.topology(), "sphere");
        let (native_mesh, _) = read_mesh(CUBE_OBJ, None).unwrap();
        let native_lines = MeshLines::new(&native_mesh, EdgeSelection::All, None).unwrap();
        let native = Surface::new(native_lines.lines.clone(), Smoothness::new(0.05).unwrap()).unwrap();
        let grid = surface.evaluate_grid(16.0, 9.0, None).unwrap();
        let expected = native.evaluate_grid(16, 9).unwrap();
        assert_eq!(js_sys::Float32Array::new(&get(&grid, "positions")).to_vec(), expected.positions);
        let report = surface.distance_to_points(get(&lines, "vertexPositions"), get(&lines, "vertexUv")).unwrap();
        let native_report = native.distance_to_points(&native_mesh.positions, &native_lines.vertex_uv).unwrap();
        assert_eq!(get(&report, "rms").as_f64().unwrap(), native_report.rms);
        assert_eq!(get(&report, "relativeMax").as_f64().unwrap(), native_report.relative_max());
        assert_eq!(get(&report, "count").as_f64().unwrap(), 8.0);
    }

    fn bad_files_and_options_throw_errors_that_say_where() {
        let truncated = &CUBE_STL[..CUBE_STL.len() - 7];
        assert_error(JsInputMesh::read(u8s(truncated), arg("cube.stl")), &["STL file"]);
        assert_error(JsInputMesh::read(u8s(b"v 0 0 0\nf 1 2 3\n"), arg("bad.obj")), &["OBJ file, line 2"]);
        let mesh = JsInputMesh::read(u8s(CUBE_OBJ), None).unwrap();
        assert_error(mesh.lines(arg(object(&[("parametrisation", "planar".into())]))), &["options.parametrisation", "unknown option"]);
        assert_error(mesh.lines(arg(object(&[("parametrization", "conical".into())]))), &["options.parametrization", "conical"]);
        assert_error(mesh.lines(arg(object(&[("edges", "some".into())]))), &["options.edges"]);
        assert_error(mesh.lines(arg(object(&[("edges", object(&[("fraction", 2.0.into())]))]))), &["fraction", "<= 1"]);
        assert_error(mesh.lines(arg(object(&[("parametrization", "texcoords".into())]))), &["texture coordinates"]);
        let lines = mesh.lines(None).unwrap();
        let surface = JsSurface::new(lines.clone(), object(&[("topology", "sphere".into()), ("sigma", 0.1.into())])).unwrap();
        assert_error(surface.distance_to_points(plain(&[0.0, 0.0]), plain(&[0.0, 0.0])), &["positions", "multiple of 3"]);
        assert_error(surface.distance_to_points(plain(&[0.0, 0.0, 0.0]), plain(&[])), &["uv: 0 points", "1 positions"]);
        assert_error(JsInputMesh::read(u8s(CUBE_OBJ), arg(5.0)), &["fileName", "string"]);
        assert_error(JsInputMesh::read(JsValue::NULL, None), &["bytes", "Uint8Array"]);
        assert_error(mesh.lines(arg(object(&[("edges", object(&[("minDihedral", 200.0.into())]))]))), &["options.edges.minDihedral", "180"]);
        let nan_center = object(&[("parametrization", "spherical".into()), ("center", plain(&[f64::NAN, 0.0, 0.0]))]);
        assert_error(mesh.lines(arg(nan_center)), &["center", "finite"]);
        assert_error(surface.distance_to_points(plain(&[0.0, f64::NAN, 0.0]), plain(&[0.0, 0.0])), &["positions[1]", "NaN"]);
        // The instance keeps working after every error.
        assert!(surface.distance_to_points(get(&lines, "vertexPositions"), get(&lines, "vertexUv")).is_ok());
    }
}

/// A 24 x 16 depth map: a plane at depth 100 with a box at depth 60 in its middle.
fn box_scene() -> (Vec<f64>, usize, usize) {
    let (w, h) = (24, 16);
    let depth = (0..w * h)
        .map(|k| {
            let (c, r) = (k % w, k / w);
            if (8..16).contains(&c) && (5..11).contains(&r) {
                60.0
            } else {
                100.0 + c as f64
            }
        })
        .collect();
    (depth, w, h)
}

tests! {
    fn height_grids_and_depth_maps_equal_the_core() {
        let heights: Vec<f64> = (0..20).map(|k| (k * k % 7) as f64).collect();
        let mesh = crate::bindings::input::JsInputMesh::from_heights(plain(&heights), 5.0, 4.0, arg(object(&[("dx", 0.5.into())]))).unwrap();
        assert_eq!((mesh.format().as_str(), mesh.vertex_count(), mesh.face_count()), ("heights", 20, 24));
        assert_eq!(mesh.auto_parametrization(), "planar");
        let native = raglines::HeightGrid::new(heights.clone(), 5, 4, 0.5, 1.0).unwrap().to_mesh();
        let lines = mesh.lines(None).unwrap();
        let expected = MeshLines::new(&native, EdgeSelection::All, None).unwrap();
        assert_eq!(floats(&get(&lines, "p1")), expected.lines.lines().iter().flat_map(|l| l.p1.to_array()).collect::<Vec<_>>());
        // The same heights as a 16-bit PNG, scaled back by zScale.
        let png = gray16(5, 4, &heights.iter().rev().collect::<Vec<_>>().chunks(5).flat_map(|row| row.iter().rev().map(|&&h| (h * 1000.0) as u16)).collect::<Vec<_>>());
        let from_image = crate::bindings::input::JsInputMesh::from_height_image(u8s(&png), arg(object(&[("dx", 0.5.into()), ("zScale", 0.001.into())]))).unwrap();
        let image_lines = from_image.lines(None).unwrap();
        let (a, b) = (floats(&get(&lines, "p0")), floats(&get(&image_lines, "p0")));
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-12, "{x} vs {y}");
        }
        // Depth maps: the binding's lines are the core's.
        let (depth, w, h) = box_scene();
        let found = crate::bindings::input::depth_lines(plain(&depth), w as f64, h as f64, arg(object(&[("fillSpacing", 4.0.into())]))).unwrap();
        let as_u16: Vec<u16> = depth.iter().map(|&d| d as u16).collect();
        let from_u16 = crate::bindings::input::depth_lines(js_sys::Uint16Array::from(&as_u16[..]).into(), w as f64, h as f64, arg(object(&[("fillSpacing", 4.0.into())]))).unwrap();
        assert_eq!(floats(&get(&from_u16, "p0")), floats(&get(&found, "p0")));
        let map = raglines::DepthMap::new(depth.clone(), w, h).unwrap();
        let options = raglines::DepthLineOptions { fill_spacing: 4, ..Default::default() };
        let native = raglines::detect_depth_lines(&map, &options).unwrap();
        assert!(!native.is_empty());
        assert_eq!(get(&found, "lineCount").as_f64().unwrap(), native.len() as f64);
        assert_eq!(floats(&get(&found, "uv0")), native.iter().flat_map(|l| l.uv0.to_array()).collect::<Vec<_>>());
        let image = crate::bindings::input::read_depth_image(u8s(&gray16(3, 2, &[1, 2, 3, 4, 5, 0])), arg(object(&[("scale", 2.0.into())]))).unwrap();
        assert_eq!(js_sys::Float32Array::new(&get(&image, "depth")).to_vec()[..5], [2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!((get(&image, "width").as_f64(), get(&image, "height").as_f64()), (Some(3.0), Some(2.0)));
    }

    fn bad_grids_images_and_depth_options_say_what_is_wrong() {
        use crate::bindings::input::{depth_lines, read_depth_image, JsInputMesh};
        assert_error(JsInputMesh::from_heights(plain(&[1.0, 2.0, 3.0]), 2.0, 2.0, None), &["heights"]);
        assert_error(JsInputMesh::from_heights(plain(&[1.0; 4]), 2.5, 2.0, None), &["nx", "whole number"]);
        assert_error(JsInputMesh::from_heights(plain(&[1.0; 4]), 2.0, 2.0, arg(object(&[("dz", 1.0.into())]))), &["options.dz", "unknown option"]);
        assert_error(JsInputMesh::from_height_image(u8s(b"not a png"), None), &["PNG file"]);
        let png = gray16(2, 2, &[1, 2, 3, 4]);
        assert_error(JsInputMesh::from_height_image(u8s(&png), arg(object(&[("zScale", f64::NAN.into())]))), &["options.zScale"]);
        assert_error(JsInputMesh::from_heights(plain(&[1.0; 4]), 2.0, 2.0, arg(object(&[("dx", 0.0.into())]))), &["options.dx", "> 0"]);
        assert_error(read_depth_image(u8s(&gray16(3, 2, &[1; 6])[..30]), None), &["PNG file"]);
        assert_error(depth_lines(plain(&[5.0; 4]), 2.0, 2.0, None), &["depth: no lines found"]);
        let (depth, w, h) = box_scene();
        assert_error(depth_lines(plain(&depth), (w + 1) as f64, h as f64, None), &["depth"]);
        assert_error(depth_lines(plain(&depth), w as f64, h as f64, arg(object(&[("creaseAngle", 200.0.into())]))), &["options.creaseAngle", "from 0 to 180"]);
        assert_error(depth_lines(plain(&depth), w as f64, h as f64, arg(object(&[("farside", true.into())]))), &["options.farside", "unknown option"]);
    }
}

/// A mesh as OBJ text, to read through the JS API.
fn obj(mesh: &raglines::PolygonMesh) -> Vec<u8> {
    let mut text = String::new();
    for p in &mesh.positions {
        text += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    for face in mesh.faces() {
        let corners: Vec<String> = face.iter().map(|v| (v + 1).to_string()).collect();
        text += &format!("f {}\n", corners.join(" "));
    }
    text.into_bytes()
}

tests! {
    fn meshes_report_their_topology_and_the_quality_of_their_map() {
        let cap = JsInputMesh::read(u8s(&obj(&shapes::hemisphere_cap(400))), arg("cap.obj")).unwrap();
        let topology = cap.topology();
        let components = js_sys::Array::from(&get(&topology, "components"));
        assert_eq!(components.length(), 1);
        let part = components.get(0);
        assert_eq!((get(&part, "boundaries").as_f64(), get(&part, "genus").as_f64()), (Some(1.0), Some(0.0)));
        assert!(get(&topology, "description").as_string().unwrap().contains("disk"));
        assert_eq!(cap.auto_parametrization(), "disk");
        let lines = cap.lines(None).unwrap();
        assert_eq!(get(&lines, "parametrization").as_string().as_deref(), Some("disk"));
        let quality = get(&lines, "quality");
        assert_eq!(get(&quality, "foldedFaces").as_f64(), Some(0.0));
        let ratio = js_sys::Array::from(&get(&quality, "areaRatio"));
        assert!(ratio.get(0).as_f64().unwrap() > 0.3 && ratio.get(1).as_f64().unwrap() < 3.0);
        // Coverage: the cap's disk covers the middle of the square, not its corners.
        let covered = js_sys::Uint8Array::new(&cap.coverage(lines.clone(), 32.0, 32.0).unwrap().into()).to_vec();
        assert_eq!(covered.len(), 32 * 32);
        assert_eq!((covered[0], covered[16 * 32 + 16]), (0, 1));
        assert!(message(cap.coverage(lines, 1.0, 32.0)).contains("nu"));
    }

    fn an_annulus_maps_to_the_cylinder() {
        // A tube bent through 200 degrees: no axis sees it round, so auto takes the map from
        // the mesh, and a grid wraps around it.
        let tube = JsInputMesh::read(u8s(&obj(&shapes::bent_tube(400))), arg("tube.obj")).unwrap();
        let part = js_sys::Array::from(&get(&tube.topology(), "components")).get(0);
        assert_eq!((get(&part, "boundaries").as_f64(), get(&part, "genus").as_f64()), (Some(2.0), Some(0.0)));
        assert_eq!(tube.auto_parametrization(), "cylinder-map");
        let lines = tube.lines(None).unwrap();
        assert_eq!(get(&lines, "parametrization").as_string().as_deref(), Some("cylinder-map"));
        assert_eq!(get(&lines, "topology").as_string().as_deref(), Some("cylinder"));
        assert_eq!(get(&get(&lines, "quality"), "foldedFaces").as_f64(), Some(0.0));
        let uv = floats(&get(&lines, "vertexUv"));
        assert!(uv.chunks(2).all(|p| (0.0..1.0).contains(&p[0]) && (0.0..=1.0).contains(&p[1])));
        // The cylindrical projection, asked for, folds it; the quality says how much.
        let projected = tube.lines(arg(object(&[("parametrization", "cylindrical".into())]))).unwrap();
        assert!(get(&get(&projected, "quality"), "foldedFaces").as_f64().unwrap() > 0.0);
    }

    fn one_part_is_taken_and_a_map_that_does_not_fit_is_refused() {
        let two = JsInputMesh::read(u8s(&obj(&shapes::two_parts())), arg("two.obj")).unwrap();
        let m = message(two.lines(arg(object(&[("parametrization", "sphere-map".into())]))));
        assert!(m.contains("2 components") && m.contains("component"), "{m}");
        let largest = two.lines(arg(object(&[("component", "largest".into())]))).unwrap();
        let first = two.lines(arg(object(&[("component", 0.0.into())]))).unwrap();
        assert_eq!(floats(&get(&largest, "vertexUv")), floats(&get(&first, "vertexUv")));
        let vertices = floats(&get(&largest, "vertexPositions")).len() / 3;
        let parts = js_sys::Array::from(&get(&two.topology(), "components"));
        assert_eq!(Some(vertices as f64), get(&parts.get(0), "vertices").as_f64());
        for bad in [JsValue::from(-1.0), JsValue::from(0.5), "biggest".into()] {
            assert!(message(two.lines(arg(object(&[("component", bad)])))).contains("options.component"));
        }
        assert!(message(two.lines(arg(object(&[("component", 7.0.into())])))).contains("no part 7"));
    }
}
