//! Mesh file readers: a unit cube in every format and encoding, texture coordinates, format
//! detection, truncation at every byte, and malformed files with their exact error positions.

use glam::{DVec2, DVec3};
use raglines::{
    mesh_edges, read_mesh, read_obj, read_off, read_ply, read_stl, EdgeSelection, Error,
    MeshFormat, PolygonMesh,
};
use std::collections::BTreeSet;

/// A fixture of tests/fixtures/meshes/, built in so that the tests run in the browser too.
fn fixture(name: &str) -> Vec<u8> {
    macro_rules! files {
        ($($file:literal),*) => {
            match name {
                $($file => include_bytes!(concat!("../fixtures/meshes/", $file)).to_vec(),)*
                _ => panic!("no fixture {name}"),
            }
        };
    }
    files!(
        "cube.obj",
        "strip_seam.obj",
        "cube_ascii.ply",
        "cube_le.ply",
        "cube_be.ply",
        "cube.off",
        "cube_ascii.stl",
        "cube_binary.stl"
    )
}

/// The cube fixtures: file, format, and whether its faces are quads (else triangles).
const CUBES: [(&str, MeshFormat, bool); 7] = [
    ("cube.obj", MeshFormat::Obj, true),
    ("cube_ascii.ply", MeshFormat::Ply, true),
    ("cube_le.ply", MeshFormat::Ply, true),
    ("cube_be.ply", MeshFormat::Ply, true),
    ("cube.off", MeshFormat::Off, true),
    ("cube_ascii.stl", MeshFormat::Stl, false),
    ("cube_binary.stl", MeshFormat::Stl, false),
];

fn reader(format: MeshFormat) -> fn(&[u8]) -> Result<PolygonMesh, Error> {
    match format {
        MeshFormat::Obj => read_obj,
        MeshFormat::Ply => read_ply,
        MeshFormat::Off => read_off,
        MeshFormat::Stl => read_stl,
    }
}

/// An edge as its two end positions (integers: the cube's corners are 0 or 1), smaller first.
type PositionEdge = ([i64; 3], [i64; 3]);

fn position_edges(mesh: &PolygonMesh) -> BTreeSet<PositionEdge> {
    let corner = |v: u32| {
        let p = mesh.positions[v as usize];
        assert!(
            p.to_array().iter().all(|&c| c == 0.0 || c == 1.0),
            "{p} is not a cube corner"
        );
        p.to_array().map(|c| c as i64)
    };
    mesh_edges(mesh, EdgeSelection::All)
        .unwrap()
        .into_iter()
        .map(|[a, b]| {
            let (p, q) = (corner(a), corner(b));
            (p.min(q), p.max(q))
        })
        .collect()
}

/// The 12 edges of the unit cube: corner pairs that differ in exactly one coordinate.
fn cube_edges() -> BTreeSet<PositionEdge> {
    let corners: Vec<[i64; 3]> = (0..8)
        .map(|i| [i & 1, (i >> 1) & 1, (i >> 2) & 1])
        .collect();
    let mut edges = BTreeSet::new();
    for &p in &corners {
        for &q in &corners {
            let differing = (0..3).filter(|&k| p[k] != q[k]).count();
            if p < q && differing == 1 {
                edges.insert((p, q));
            }
        }
    }
    edges
}

/// Checks that a result is Ok or a parse error whose position is well formed.
fn ok_or_positioned(result: Result<PolygonMesh, Error>, context: &str) {
    match result {
        Ok(mesh) => assert!(mesh.validate().is_ok(), "{context}: invalid mesh"),
        Err(Error::Parse { position, .. }) => {
            let well_formed = position == "end of file"
                || ["line ", "byte "].iter().any(|prefix| {
                    position
                        .strip_prefix(prefix)
                        .is_some_and(|n| n.parse::<usize>().is_ok())
                });
            assert!(well_formed, "{context}: position {position:?}");
        }
        Err(other) => panic!("{context}: not a parse error: {other:?}"),
    }
}

/// Asserts a parse error's format and position exactly and its message in full.
#[track_caller]
fn assert_parse_error(
    result: Result<PolygonMesh, Error>,
    format: &str,
    position: &str,
    message: &str,
) {
    match result {
        Err(Error::Parse {
            format: f,
            position: p,
            message: m,
        }) => {
            assert_eq!((f, p.as_str()), (format, position), "message: {m}");
            assert_eq!(m, message);
        }
        other => panic!("expected a {format} error at {position}, got {other:?}"),
    }
}

const TRIANGLE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

const SQUARE_PLY_HEADER: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n\
    property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
    end_header\n";

fn binary_stl(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut bytes = vec![0u8; 80];
    bytes.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
    for t in triangles {
        bytes.extend_from_slice(&[0; 12]);
        for corner in t {
            for c in corner {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
        bytes.extend_from_slice(&[0; 2]);
    }
    bytes
}

tests! {
    fn cube_in_every_format_has_the_cube_counts() {
        for (name, format, quads) in CUBES {
            let mesh = reader(format)(&fixture(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(mesh.positions.len(), 8, "{name} vertices");
            let (faces, corners, edges) = if quads { (6, 4, 12) } else { (12, 3, 18) };
            assert_eq!(mesh.face_count(), faces, "{name} faces");
            assert!(
                mesh.faces().all(|f| f.len() == corners),
                "{name} face sizes"
            );
            assert_eq!(
                mesh_edges(&mesh, EdgeSelection::All).unwrap().len(),
                edges,
                "{name} edges"
            );
            assert!(mesh.is_closed(), "{name} is closed");
            assert_eq!(mesh.boundary_edge_count(), 0, "{name}");
            assert_eq!(
                mesh.bounding_box(),
                (DVec3::ZERO, DVec3::ONE),
                "{name} bounds"
            );
        }
    }

    fn cube_edges_are_the_same_positions_in_every_format() {
        let cube = cube_edges();
        assert_eq!(cube.len(), 12);
        let mut triangle_edges = None;
        for (name, format, quads) in CUBES {
            let edges = position_edges(&reader(format)(&fixture(name)).unwrap());
            if quads {
                assert_eq!(edges, cube, "{name}");
            } else {
                // The 12 cube edges and one diagonal on each of the 6 sides.
                assert!(edges.is_superset(&cube), "{name}");
                let diagonals: Vec<_> = edges.difference(&cube).collect();
                assert_eq!(diagonals.len(), 6, "{name}");
                let mut sides = BTreeSet::new();
                for (p, q) in diagonals {
                    let fixed: Vec<usize> = (0..3).filter(|&k| p[k] == q[k]).collect();
                    assert_eq!(
                        fixed.len(),
                        1,
                        "{name}: {p:?}-{q:?} is not a side's diagonal"
                    );
                    sides.insert((fixed[0], p[fixed[0]]));
                }
                assert_eq!(sides.len(), 6, "{name}: one diagonal per side");
                match &triangle_edges {
                    None => triangle_edges = Some(edges),
                    Some(first) => assert_eq!(&edges, first, "{name} against the other STL"),
                }
            }
        }
    }

    fn formats_are_told_by_extension_and_by_content() {
        for (name, format, _) in CUBES {
            let bytes = fixture(name);
            assert_eq!(
                MeshFormat::detect(&bytes, Some(name)),
                Some(format),
                "{name}"
            );
            assert_eq!(
                MeshFormat::detect(&bytes, None),
                Some(format),
                "{name} content"
            );
            let upper = name.to_uppercase();
            assert_eq!(
                MeshFormat::detect(b"", Some(&upper)),
                Some(format),
                "{upper}"
            );
            let (mesh, read_as) = read_mesh(&bytes, None).unwrap();
            assert_eq!(read_as, format);
            assert_eq!(mesh.positions.len(), 8);
        }
        // An unknown extension falls back to the content.
        assert_eq!(
            MeshFormat::detect(&fixture("cube.off"), Some("cube.txt")),
            Some(MeshFormat::Off)
        );
        // The extension wins over the content.
        assert_eq!(
            MeshFormat::detect(&fixture("cube.off"), Some("cube.obj")),
            Some(MeshFormat::Obj)
        );
        assert_eq!(MeshFormat::detect(b"hello world", None), None);
        assert_eq!(MeshFormat::detect(b"", None), None);
        match read_mesh(b"hello world", Some("notes.txt")) {
            Err(Error::InvalidArgument {
                argument: "file", ..
            }) => {}
            other => panic!("{other:?}"),
        }
        let names: Vec<_> = [
            MeshFormat::Obj,
            MeshFormat::Ply,
            MeshFormat::Off,
            MeshFormat::Stl,
        ]
        .map(MeshFormat::name)
        .to_vec();
        assert_eq!(names, ["OBJ", "PLY", "OFF", "STL"]);
    }

    fn binary_stl_starting_with_solid_is_read_as_binary() {
        let bytes = fixture("cube_binary.stl");
        assert!(bytes.starts_with(b"solid"));
        assert_eq!(bytes.len(), 84 + 50 * 12);
        let mesh = read_stl(&bytes).unwrap();
        assert_eq!((mesh.positions.len(), mesh.face_count()), (8, 12));
    }

    fn obj_texture_seams_split_vertices() {
        let mesh = read_obj(&fixture("strip_seam.obj")).unwrap();
        // 8 vertices, of which the two at x = 2 carry two texture coordinates each.
        assert_eq!(mesh.positions.len(), 10);
        assert_eq!(mesh.face_count(), 3);
        let texcoords = mesh.texcoords.as_ref().expect("every corner has vt");
        // Each copy of a vertex sits at its position with the vt its faces give it: the strip's
        // layout is u = x / 4 left of the seam and u = (x + 1) / 4 right of it, v = y.
        let mut at_seam = Vec::new();
        for (p, t) in mesh.positions.iter().zip(texcoords) {
            assert_eq!(t.y, p.y, "{p} {t}");
            if p.x == 2.0 {
                at_seam.push((p.y, t.x));
            } else if p.x < 2.0 {
                assert_eq!(t.x, p.x / 4.0, "{p} {t}");
            } else {
                assert_eq!(t.x, (p.x + 1.0) / 4.0, "{p} {t}");
            }
        }
        at_seam.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(at_seam, [(0.0, 0.5), (0.0, 0.75), (1.0, 0.5), (1.0, 0.75)]);
        // The seam's edge is there twice (once per side), the shared edge at x = 1 once.
        assert_eq!(mesh_edges(&mesh, EdgeSelection::All).unwrap().len(), 11);
        assert_eq!(mesh.boundary_edge_count(), 10);

        // Without texture coordinates on one corner, they are dropped and nothing is split.
        let text = String::from_utf8(fixture("strip_seam.obj")).unwrap();
        let partial = text.replace("f 1/1 2/2 6/5 5/4", "f 1 2/2 6/5 5/4");
        let mesh = read_obj(partial.as_bytes()).unwrap();
        assert_eq!(mesh.texcoords, None);
        assert_eq!(mesh.positions.len(), 8);
        assert_eq!(mesh_edges(&mesh, EdgeSelection::All).unwrap().len(), 10);
        assert_eq!(mesh.boundary_edge_count(), 8);
    }

    fn ply_texture_coordinates_are_read() {
        for name in ["cube_ascii.ply", "cube_le.ply"] {
            let mesh = read_ply(&fixture(name)).unwrap();
            let texcoords = mesh.texcoords.as_ref().expect(name);
            for (p, t) in mesh.positions.iter().zip(texcoords) {
                assert_eq!(
                    *t,
                    DVec2::new((p.x + 2.0 * p.z) / 4.0, p.y / 2.0),
                    "{name} at {p}"
                );
            }
        }
        assert_eq!(read_ply(&fixture("cube_be.ply")).unwrap().texcoords, None);
    }

    fn off_variants() {
        let square = "4 0 1 2 3";
        let counts_on_header = format!("OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n{square}\n");
        let headerless = format!("4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n{square}\n");
        let coloured = format!(
            "COFF\n4 1 4\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 9 9 9 9\n{square} 1 1 1\n"
        );
        let normals =
            format!("NOFF\n4 1 4\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n{square}\n");
        for text in [&counts_on_header, &headerless, &coloured, &normals] {
            let mesh = read_off(text.as_bytes()).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert_eq!(mesh.positions[2], DVec3::new(1.0, 1.0, 0.0), "{text}");
            assert_eq!(mesh.face(0), [0, 1, 2, 3]);
            assert_eq!(mesh.texcoords, None);
        }
        let textured =
            format!("STOFF\n4 1 4\n0 0 0 0.5 0.25\n1 0 0 1 0.25\n1 1 0 1 1\n0 1 0 0.5 1\n{square}\n");
        let mesh = read_off(textured.as_bytes()).unwrap();
        assert_eq!(
            mesh.texcoords.unwrap(),
            [
                DVec2::new(0.5, 0.25),
                DVec2::new(1.0, 0.25),
                DVec2::new(1.0, 1.0),
                DVec2::new(0.5, 1.0)
            ]
        );
    }

    fn obj_negative_indices_and_polygons() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\nf -5 -4 -3 -1 -2\n";
        let mesh = read_obj(text.as_bytes()).unwrap();
        assert_eq!(mesh.face(0), [0, 1, 2, 4, 3]);
        assert_eq!(mesh_edges(&mesh, EdgeSelection::All).unwrap().len(), 5);
    }

    fn truncation_at_every_byte_never_panics() {
        let mut errors = 0;
        let mut fixtures: Vec<(&str, MeshFormat)> = CUBES.iter().map(|&(n, f, _)| (n, f)).collect();
        fixtures.push(("strip_seam.obj", MeshFormat::Obj));
        for (name, format) in fixtures {
            let bytes = fixture(name);
            for len in 0..bytes.len() {
                let result = reader(format)(&bytes[..len]);
                errors += usize::from(result.is_err());
                ok_or_positioned(result, &format!("{name} cut at {len}"));
            }
        }
        // Most prefixes are incomplete; the point is that none panics and all errors are placed.
        assert!(errors > 0);
    }

    fn binary_truncation_says_end_of_file() {
        for name in ["cube_le.ply", "cube_be.ply"] {
            let bytes = fixture(name);
            let data_start = bytes
                .windows(11)
                .position(|w| w == b"end_header\n")
                .unwrap()
                + 11;
            for len in data_start..bytes.len() {
                match read_ply(&bytes[..len]) {
                    Err(Error::Parse { position, .. }) if position == "end of file" => {}
                    // Cutting into the last element (the LE camera) still leaves a complete mesh,
                    // but it must be refused as truncated too.
                    other => panic!("{name} cut at {len}: {other:?}"),
                }
            }
        }
    }

    fn malformed_obj_files_name_line_and_problem() {
        let with = |tail: &str| read_obj(format!("{TRIANGLE_OBJ}{tail}").as_bytes());
        assert_parse_error(
            with("f 1 2 9\n"),
            "OBJ",
            "line 4",
            "face vertex index 9 is out of range (3 vertices)",
        );
        assert_eq!(
            with("f 1 2 9\n").unwrap_err().to_string(),
            "OBJ file, line 4: face vertex index 9 is out of range (3 vertices)"
        );
        assert_parse_error(
            with("f 0 1 2\n"),
            "OBJ",
            "line 4",
            "face vertex index 0 is out of range (3 vertices)",
        );
        assert_parse_error(
            with("f -4 1 2\n"),
            "OBJ",
            "line 4",
            "face vertex index -4 is out of range (3 vertices)",
        );
        assert_parse_error(
            with("vt 0 0\nf 1/2 2/1 3/1\n"),
            "OBJ",
            "line 5",
            "face texture coordinate index 2 is out of range (1 texture coordinates)",
        );
        assert_parse_error(
            with("f 1 2\n"),
            "OBJ",
            "line 4",
            "a face has 2 vertices; a face needs at least 3",
        );
        assert_parse_error(
            read_obj(b"v 0 x 0\n"),
            "OBJ",
            "line 1",
            "\"x\" is not a number",
        );
        assert_parse_error(
            read_obj(b"# header\nv 0 0\n"),
            "OBJ",
            "line 2",
            "a vertex needs 3 coordinates (v x y z)",
        );
        assert_parse_error(
            read_obj(b"v 0 0 nan\n"),
            "OBJ",
            "line 1",
            "vertex z is NaN; coordinates must be finite",
        );
        assert_parse_error(
            with("vertex 1 2 3\n"),
            "OBJ",
            "line 4",
            "unknown statement \"vertex\"",
        );
        assert_parse_error(
            with("f 1/1/1/1 2 3\n"),
            "OBJ",
            "line 4",
            "face corner \"1/1/1/1\" has more than v/vt/vn",
        );
        assert_parse_error(
            with("o no faces\n"),
            "OBJ",
            "end of file",
            "the file has no faces (3 vertices); a mesh needs at least one face",
        );
    }

    fn malformed_ply_files_name_line_or_byte_and_problem() {
        let ascii = |data: &str| read_ply(format!("{SQUARE_PLY_HEADER}{data}").as_bytes());
        let square = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
        assert!(ascii(&format!("{square}4 0 1 2 3\n")).is_ok());
        assert_parse_error(
            ascii(&format!("{square}4 0 1 2 4\n")),
            "PLY",
            "line 14",
            "face 0: face vertex index 4 is out of range (4 vertices)",
        );
        assert_parse_error(
            ascii("0 0 0\n1 zero 0\n"),
            "PLY",
            "line 11",
            "vertex 1: \"zero\" is not a number",
        );
        assert_parse_error(
            ascii(&format!("{square}4 0 1 2 -1\n")),
            "PLY",
            "line 14",
            "face 0: face vertex index -1 is out of range (4 vertices)",
        );
        assert_parse_error(
            ascii(&format!("{square}300 0 1 2\n")),
            "PLY",
            "line 14",
            "face 0: \"300\" is not an integer from 0 to 255",
        );
        assert_parse_error(
            ascii(&format!("{square}4 0 1\n")),
            "PLY",
            "end of file",
            "the data ends inside face 0 (1 declared)",
        );
        assert_parse_error(
            read_ply(b"ply\nformat binary 1.0\nend_header\n"),
            "PLY",
            "line 2",
            "unsupported format line \"format binary 1.0\"; expected ascii, binary_little_endian \
             or binary_big_endian with version 1.0",
        );
        assert_parse_error(
            read_ply(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"),
            "PLY",
            "end of file",
            "the header has no `end_header`",
        );
        assert_parse_error(
            read_ply(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"),
            "PLY",
            "line 3",
            "the vertex element has no scalar property `y`",
        );
        assert_parse_error(
            read_ply(b"PLY\n"),
            "PLY",
            "line 1",
            "the file does not start with `ply`",
        );
    }

    fn ply_declared_counts_do_not_allocate_beyond_the_data() {
        // Four billion vertices declared, a few bytes given: a prompt end-of-file error, not an
        // attempt to reserve gigabytes.
        let header = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n\
            property float x\nproperty float y\nproperty float z\nelement face 1\n\
            property list uint uint vertex_indices\nend_header\n";
        let mut bytes = header.as_bytes().to_vec();
        bytes.extend_from_slice(&[0; 30]);
        assert_parse_error(
            read_ply(&bytes),
            "PLY",
            "end of file",
            "the data ends inside vertex 2 (4000000000 declared)",
        );
        // A face that claims 4 billion indices.
        let header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
            property float y\nproperty float z\nelement face 1\n\
            property list uint uint vertex_indices\nend_header\n";
        let mut bytes = header.as_bytes().to_vec();
        bytes.extend_from_slice(&[0; 36]);
        bytes.extend_from_slice(&u32::MAX.to_le_bytes());
        bytes.extend_from_slice(&[0; 12]);
        assert_parse_error(
            read_ply(&bytes),
            "PLY",
            "end of file",
            "the data ends inside face 0 (1 declared)",
        );
        // A NaN coordinate is reported at its byte.
        let mut bytes = header.as_bytes().to_vec();
        let data_start = bytes.len();
        bytes.extend_from_slice(&[0; 36]);
        bytes[data_start + 16..data_start + 20].copy_from_slice(&f32::NAN.to_le_bytes());
        bytes.extend_from_slice(&3u32.to_le_bytes());
        for i in 0..3u32 {
            bytes.extend_from_slice(&i.to_le_bytes());
        }
        assert_parse_error(
            read_ply(&bytes),
            "PLY",
            &format!("byte {}", data_start + 16),
            "vertex 1: y is NaN; coordinates must be finite",
        );
        // An element of no properties holds no data however many rows it declares: read at
        // once, in ASCII and binary alike (it once looped over all 9e18 of them).
        for format in ["ascii", "binary_little_endian"] {
            let header = format!(
                "ply\nformat {format} 1.0\nelement junk 9000000000000000000\nelement vertex 3\n\
                 property float x\nproperty float y\nproperty float z\nelement face 1\n\
                 property list uchar uint vertex_indices\nend_header\n"
            );
            let mut bytes = header.into_bytes();
            if format == "ascii" {
                bytes.extend_from_slice(b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
            } else {
                for p in [[0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
                    p.iter().for_each(|c| bytes.extend_from_slice(&c.to_le_bytes()));
                }
                bytes.push(3);
                (0..3u32).for_each(|i| bytes.extend_from_slice(&i.to_le_bytes()));
            }
            let mesh = read_ply(&bytes).unwrap();
            assert_eq!((mesh.positions.len(), mesh.face_count()), (3, 1), "{format}");
        }
    }

    fn malformed_off_files_name_line_and_problem() {
        let cube = String::from_utf8(fixture("cube.off")).unwrap();
        let cut: String = cube.lines().take(9).map(|l| format!("{l}\n")).collect();
        assert_parse_error(
            read_off(cut.as_bytes()),
            "OFF",
            "end of file",
            "expected 8 vertices, found 5",
        );
        assert_parse_error(
            read_off(cube.replace("4 1 2 6 5", "4 1 2 6 8").as_bytes()),
            "OFF",
            "line 18",
            "face vertex index 8 is out of range (8 vertices)",
        );
        assert_parse_error(
            read_off(cube.replace("4 1 2 6 5", "2 1 2").as_bytes()),
            "OFF",
            "line 18",
            "a face has 2 vertices; a face needs at least 3",
        );
        assert_parse_error(
            read_off(b"OFX\n3 1 0\n"),
            "OFF",
            "line 1",
            "\"OFX\" is not an OFF header (OFF, COFF, NOFF, STOFF, ...)",
        );
        assert_parse_error(
            read_off(b"OFF\n3 -1 0\n"),
            "OFF",
            "line 2",
            "the face count \"-1\" is not a whole number >= 0",
        );
        assert_parse_error(
            read_off(b"OFF BINARY\n"),
            "OFF",
            "line 1",
            "binary OFF is not supported",
        );
        assert_parse_error(
            read_off(b"OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"),
            "OFF",
            "end of file",
            "the file has no faces (3 vertices); a mesh needs at least one face",
        );
    }

    fn malformed_stl_files_name_line_or_byte_and_problem() {
        let triangle = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let good = binary_stl(&[triangle, triangle]);
        assert_eq!(read_stl(&good).unwrap().positions.len(), 3);
        assert_parse_error(
            read_stl(&good[..good.len() - 1]),
            "STL",
            "byte 80",
            "binary STL declares 2 triangles, which take 184 bytes, but the file has 183 (and it \
             is not ASCII STL: that starts with `solid` and holds text)",
        );
        let mut infinite = triangle;
        infinite[2][1] = f32::INFINITY;
        assert_parse_error(
            read_stl(&binary_stl(&[triangle, infinite])),
            "STL",
            // Second record at 134; its normal (12), two corners (24) and x (4) come first.
            &format!("byte {}", 134 + 12 + 24 + 4),
            "triangle 1 corner 2 is inf; coordinates must be finite",
        );
        assert_parse_error(
            read_stl(b"cube"),
            "STL",
            "end of file",
            "4 bytes are too short for binary STL (84 or more) and the file does not start with \
             `solid` as ASCII STL does",
        );
        let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
            vertex 0 1\nendloop\nendfacet\nendsolid t\n";
        assert_parse_error(
            read_stl(ascii.as_bytes()),
            "STL",
            "line 7",
            "\"endloop\" is not a number",
        );
        let unclosed = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
            vertex 0 1 0\nendloop\nendfacet\n";
        assert_parse_error(
            read_stl(unclosed.as_bytes()),
            "STL",
            "end of file",
            "the file ends where `facet` or `endsolid` belongs",
        );
        assert_parse_error(
            read_stl(unclosed.replace("outer loop", "outer lop").as_bytes()),
            "STL",
            "line 3",
            "expected `loop`, found \"lop\"",
        );
        assert!(read_stl(format!("{unclosed}endsolid t\n").as_bytes()).is_ok());
        assert_parse_error(
            read_stl(b"solid empty\nendsolid empty\n"),
            "STL",
            "end of file",
            "the file has no faces (0 vertices); a mesh needs at least one face",
        );
    }
}

/// Every input kept from fuzzing (tests/fixtures/fuzz/<format>/, `any` for `read_mesh`).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn fuzz_inputs_give_ok_or_error_without_panic() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fuzz");
    let mut files = 0;
    for format in ["obj", "ply", "off", "stl", "any"] {
        let Ok(entries) = std::fs::read_dir(root.join(format)) else {
            continue;
        };
        for entry in entries {
            let path = entry.unwrap().path();
            let bytes = std::fs::read(&path).unwrap();
            let context = path.display().to_string();
            let result = match format {
                "obj" => read_obj(&bytes),
                "ply" => read_ply(&bytes),
                "off" => read_off(&bytes),
                "stl" => read_stl(&bytes),
                _ => read_mesh(&bytes, None).map(|(mesh, _)| mesh),
            };
            if let Err(Error::InvalidArgument { .. }) = result {
                continue;
            }
            if let Ok(mesh) = &result {
                // As the fuzz target does: lines with the automatic parametrization, Ok or an
                // error, never a panic (one input, all its triangles degenerate, panicked).
                let _ = raglines::MeshLines::new(mesh, EdgeSelection::All, None);
            }
            ok_or_positioned(result, &context);
            files += 1;
        }
    }
    eprintln!("{files} fuzz inputs read");
}

tests! {
    fn a_byte_order_mark_does_not_hide_the_first_line() {
        let obj = b"\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let mesh = raglines::read_obj(obj).unwrap();
        assert_eq!((mesh.positions.len(), mesh.face_count()), (3, 1));
        let off = b"\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
        assert_eq!(raglines::read_off(off).unwrap().face_count(), 1);
    }
}

tests! {
    fn a_binary_stl_whose_header_says_solid_reports_its_size_when_cut() {
        let good = include_bytes!("../fixtures/meshes/cube_binary.stl");
        assert!(good.starts_with(b"solid"));
        for bytes in [&good[..good.len() - 10], &[&good[..], &[0, 0]].concat()[..]] {
            let err = raglines::read_stl(bytes).unwrap_err().to_string();
            assert!(err.contains("byte 80: binary STL declares 12 triangles, which take 684 bytes"), "{err}");
        }
    }
}

tests! {
    fn a_misnamed_file_is_read_by_its_content() {
        let obj = include_bytes!("../fixtures/meshes/cube.obj");
        let (mesh, format) = raglines::read_mesh(obj, Some("cube.stl")).unwrap();
        assert_eq!((format, mesh.face_count()), (raglines::MeshFormat::Obj, 6));
        // Content that reads as nothing keeps the name's error.
        let err = raglines::read_mesh(b"v 0 0 0\nf 1 2 3\n", Some("broken.stl")).unwrap_err();
        assert!(err.to_string().starts_with("STL file"), "{err}");
    }
}
