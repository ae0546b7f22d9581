//! Wavefront OBJ: vertices, texture coordinates and polygon faces; everything else is skipped.

use super::{
    finish, finite, line_error, parse_f64, parse_i64, quoted, strip_comment, tokens, FaceList,
    MeshFormat, TextLines,
};
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Error;
use glam::{DVec2, DVec3};

const FORMAT: MeshFormat = MeshFormat::Obj;

/// Statements read for their data.
const READ: [&[u8]; 4] = [b"v", b"vt", b"vn", b"f"];

/// Statements that are valid OBJ but carry nothing a polygon mesh keeps (normals, groups,
/// materials, lines, points, free-form geometry, display attributes).
const SKIPPED: [&[u8]; 37] = [
    b"vp",
    b"l",
    b"p",
    b"o",
    b"g",
    b"s",
    b"mg",
    b"usemtl",
    b"mtllib",
    b"maplib",
    b"usemap",
    b"lod",
    b"bevel",
    b"c_interp",
    b"d_interp",
    b"trace_obj",
    b"shadow_obj",
    b"ctech",
    b"stech",
    b"cstype",
    b"deg",
    b"bmat",
    b"step",
    b"curv",
    b"curv2",
    b"surf",
    b"parm",
    b"trim",
    b"hole",
    b"scrv",
    b"sp",
    b"end",
    b"con",
    b"call",
    b"csh",
    b"vc",
    b"fo",
];

/// Whether a token starts an OBJ statement (used to tell OBJ content).
pub(super) fn is_statement(keyword: &[u8]) -> bool {
    READ.contains(&keyword) || SKIPPED.contains(&keyword)
}

/// Reads a Wavefront OBJ file.
///
/// - `v x y z` (a fourth weight and trailing vertex colours are ignored), `vt u [v [w]]`
///   (`v` defaults to 0), and `f` with corners `v`, `v/vt`, `v//vn` or `v/vt/vn`; indices
///   count from 1 and refer to the vertices above the face, negative ones back from the last
///   of them (`-1` is the last). Faces
///   keep their polygons (a quad stays a quad).
/// - `vn`, `o`, `g`, `s`, `usemtl`, `mtllib`, `l`, `p`, free-form statements and `#` comments
///   are skipped; a line ending in `\` continues on the next. Any other statement is an error.
/// - Texture coordinates are per corner in OBJ. They are kept only when every face corner has
///   one: then each vertex whose corners carry different `vt` (a uv seam) becomes one copy per
///   distinct `vt`, vertices no face uses are dropped, and the copies keep the order of the
///   file's vertices (copies of one vertex by `vt` index). When only some corners have `vt`,
///   texture coordinates are dropped and the vertices are the file's.
///
/// Errors: [`Error::Parse`] with the line, for example
/// `OBJ file, line 3: face vertex index 9 is out of range (8 vertices)`, or `end of file` for a
/// file without faces.
pub fn read_obj(bytes: &[u8]) -> Result<PolygonMesh, Error> {
    let mut reader = ObjReader::default();
    let mut lines = TextLines::new(bytes);
    let mut joined = Vec::new();
    while let Some((number, physical)) = lines.next() {
        let mut line = strip_comment(physical);
        if let Some(first) = continued(line) {
            // Join continued lines into one statement, reported at its first line.
            joined.clear();
            joined.extend_from_slice(first);
            loop {
                joined.push(b' ');
                let Some((_, next)) = lines.next() else { break };
                let next = strip_comment(next);
                match continued(next) {
                    Some(part) => joined.extend_from_slice(part),
                    None => {
                        joined.extend_from_slice(next);
                        break;
                    }
                }
            }
            line = &joined;
        }
        reader
            .statement(line)
            .map_err(|message| line_error(FORMAT, number, message))?;
    }
    reader.finish()
}

/// The line without its trailing `\` when it continues on the next line.
fn continued(line: &[u8]) -> Option<&[u8]> {
    let end = line
        .iter()
        .rposition(|b| !b.is_ascii_whitespace())
        .map_or(0, |i| i + 1);
    line[..end].strip_suffix(b"\\")
}

#[derive(Default)]
struct ObjReader {
    positions: Vec<DVec3>,
    file_texcoords: Vec<DVec2>,
    normal_count: usize,
    faces: Option<FaceList>,
    /// `vt` index of every corner so far, while every corner has one.
    corner_texcoords: Vec<u32>,
    all_corners_textured: bool,
}

impl ObjReader {
    fn statement(&mut self, line: &[u8]) -> Result<(), String> {
        let mut words = tokens(line);
        let Some(keyword) = words.next() else {
            return Ok(());
        };
        match keyword {
            b"v" => {
                let p = numbers::<3>(&mut words, 3, "a vertex needs 3 coordinates (v x y z)")?;
                let x = finite(p[0], "vertex x")?;
                let y = finite(p[1], "vertex y")?;
                let z = finite(p[2], "vertex z")?;
                self.positions.push(DVec3::new(x, y, z));
            }
            b"vt" => {
                let t = numbers::<2>(&mut words, 1, "a texture coordinate needs u (vt u [v])")?;
                let u = finite(t[0], "texture coordinate u")?;
                let v = finite(t[1], "texture coordinate v")?;
                self.file_texcoords.push(DVec2::new(u, v));
            }
            b"vn" => self.normal_count += 1,
            b"f" => self.face(words)?,
            _ if SKIPPED.contains(&keyword) => {}
            _ => return Err(format!("unknown statement {}", quoted(keyword))),
        }
        Ok(())
    }

    fn face<'a>(&mut self, corners: impl Iterator<Item = &'a [u8]>) -> Result<(), String> {
        let first_face = self.faces.is_none();
        let faces = self.faces.get_or_insert_with(FaceList::new);
        if first_face {
            self.all_corners_textured = true;
        }
        for corner in corners {
            let mut parts = corner.split(|&b| b == b'/');
            let vertex = parts.next().unwrap_or_default();
            let texcoord = parts.next().filter(|p| !p.is_empty());
            let normal = parts.next().filter(|p| !p.is_empty());
            if parts.next().is_some() {
                return Err(format!(
                    "face corner {} has more than v/vt/vn",
                    quoted(corner)
                ));
            }
            faces.push(resolve(vertex, self.positions.len(), "vertex")?);
            match texcoord {
                Some(t) => {
                    let t = resolve(t, self.file_texcoords.len(), "texture coordinate")?;
                    if self.all_corners_textured {
                        self.corner_texcoords.push(t);
                    }
                }
                None => {
                    self.all_corners_textured = false;
                    self.corner_texcoords = Vec::new();
                }
            }
            if let Some(n) = normal {
                resolve(n, self.normal_count, "normal")?;
            }
        }
        faces.close()
    }

    fn finish(self) -> Result<PolygonMesh, Error> {
        let faces = self.faces.unwrap_or_default();
        if !self.all_corners_textured || faces.count() == 0 {
            return finish(FORMAT, self.positions, faces, None);
        }
        // One vertex per distinct (vertex, vt) pair: uv seams split, order kept by vertex.
        let mut pairs: Vec<(u32, u32)> = faces
            .vertices
            .iter()
            .copied()
            .zip(self.corner_texcoords.iter().copied())
            .collect();
        pairs.sort_unstable();
        pairs.dedup();
        let mut faces = faces;
        for (vertex, &texcoord) in faces.vertices.iter_mut().zip(&self.corner_texcoords) {
            // Every corner's pair is in `pairs`, so the search finds it.
            let index = pairs
                .binary_search(&(*vertex, texcoord))
                .unwrap_or_default();
            *vertex = index as u32;
        }
        let positions = pairs
            .iter()
            .map(|&(v, _)| self.positions[v as usize])
            .collect();
        let texcoords = pairs
            .iter()
            .map(|&(_, t)| self.file_texcoords[t as usize])
            .collect();
        finish(FORMAT, positions, faces, Some(texcoords))
    }
}

/// Up to `N` numbers from the statement's words, at least `required` of them; the rest are 0.
fn numbers<'a, const N: usize>(
    words: &mut impl Iterator<Item = &'a [u8]>,
    required: usize,
    missing: &str,
) -> Result<[f64; N], String> {
    let mut values = [0.0; N];
    for (i, value) in values.iter_mut().enumerate() {
        match words.next() {
            Some(word) => {
                *value =
                    parse_f64(word).ok_or_else(|| format!("{} is not a number", quoted(word)))?;
            }
            None if i < required => return Err(missing.to_string()),
            None => break,
        }
    }
    Ok(values)
}

/// A 1-based (or negative, relative) OBJ index into `count` items, as a 0-based index.
fn resolve(word: &[u8], count: usize, what: &str) -> Result<u32, String> {
    let index = parse_i64(word)
        .ok_or_else(|| format!("face {what} index {} is not an integer", quoted(word)))?;
    let resolved = if index > 0 {
        index - 1
    } else if index < 0 {
        count as i64 + index
    } else {
        -1
    };
    if resolved < 0 || resolved >= count as i64 {
        let plural = match what {
            "vertex" => "vertices",
            "texture coordinate" => "texture coordinates",
            _ => "normals",
        };
        return Err(format!(
            "face {what} index {index} is out of range ({count} {plural})"
        ));
    }
    u32::try_from(resolved).map_err(|_| format!("face {what} index {index} is beyond 2^32"))
}
