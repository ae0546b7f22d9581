//! Geomview OFF: a header keyword, counts, one vertex per line, then one face per line.

use super::{
    bounded_capacity, end_error, finish, finite, line_error, parse_f64, parse_i64, quoted,
    strip_comment, tokens, FaceList, MeshFormat, TextLines,
};
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Error;
use glam::{DVec2, DVec3};

const FORMAT: MeshFormat = MeshFormat::Off;

/// What the header keyword says each vertex line holds beyond `x y z`.
#[derive(Clone, Copy, Default)]
struct VertexLayout {
    texcoords: bool,
    normals: bool,
}

/// The layout of an OFF header keyword (`[ST][C][N]OFF`), or `None` for another word.
fn header_layout(word: &[u8]) -> Option<VertexLayout> {
    let mut rest = word.strip_suffix(b"OFF")?;
    let texcoords = match rest.strip_prefix(b"ST") {
        Some(after) => {
            rest = after;
            true
        }
        None => false,
    };
    rest = rest.strip_prefix(b"C").unwrap_or(rest);
    let normals = match rest.strip_prefix(b"N") {
        Some(after) => {
            rest = after;
            true
        }
        None => false,
    };
    rest.is_empty()
        .then_some(VertexLayout { texcoords, normals })
}

/// Whether a word is an OFF header keyword (used to tell OFF content).
pub(super) fn is_header_keyword(word: &[u8]) -> bool {
    header_layout(word).is_some()
}

/// Reads an OFF file.
///
/// - The header keyword `OFF`, `COFF`, `NOFF`, `STOFF` or a combination (`STCNOFF`), optional
///   as in Geomview, then `vertices faces [edges]` on the header line or the next; the edge
///   count is not used. `#` starts a comment; blank lines are skipped.
/// - One vertex per line: `x y z`, then the normal (`N`), a colour (`C`, ignored) and, with
///   `ST`, texture coordinates as the line's last two numbers.
/// - One face per line: `n i0 .. i(n-1)`, indices from 0, followed by an optional colour
///   (ignored). Content after the last face is ignored.
/// - Binary OFF and the `4OFF`/`nOFF` dimensions are refused.
///
/// Errors: [`Error::Parse`] with the line, or `end of file` when lines are missing or there are
/// no faces.
pub fn read_off(bytes: &[u8]) -> Result<PolygonMesh, Error> {
    let mut lines = TextLines::new(bytes)
        .map(|(number, line)| (number, strip_comment(line)))
        .filter(|(_, line)| tokens(line).next().is_some());
    let Some((header_line, header)) = lines.next() else {
        return Err(end_error(FORMAT, "the file is empty"));
    };
    let mut words = tokens(header);
    let first = words.next().unwrap_or_default();
    let (layout, counts_line, counts) = match header_layout(first) {
        Some(layout) => {
            let rest: Vec<&[u8]> = words.collect();
            if rest.first() == Some(&&b"BINARY"[..]) {
                return Err(line_error(
                    FORMAT,
                    header_line,
                    "binary OFF is not supported",
                ));
            }
            if rest.is_empty() {
                let Some((number, line)) = lines.next() else {
                    return Err(end_error(FORMAT, "the vertex and face counts are missing"));
                };
                (layout, number, tokens(line).collect())
            } else {
                (layout, header_line, rest)
            }
        }
        None if parse_i64(first).is_some() => (VertexLayout::default(), header_line, {
            let mut all = vec![first];
            all.extend(words);
            all
        }),
        None => {
            return Err(line_error(
                FORMAT,
                header_line,
                format!(
                    "{} is not an OFF header (OFF, COFF, NOFF, STOFF, ...)",
                    quoted(first)
                ),
            ))
        }
    };
    let count = |i: usize, what: &str| -> Result<u64, Error> {
        let word = counts.get(i).ok_or_else(|| {
            line_error(
                FORMAT,
                counts_line,
                "expected the counts `vertices faces [edges]`",
            )
        })?;
        parse_i64(word)
            .and_then(|n| u64::try_from(n).ok())
            .ok_or_else(|| {
                line_error(
                    FORMAT,
                    counts_line,
                    format!(
                        "the {what} count {} is not a whole number >= 0",
                        quoted(word)
                    ),
                )
            })
    };
    let vertex_count = count(0, "vertex")?;
    let face_count = count(1, "face")?;
    if vertex_count > u64::from(u32::MAX) {
        return Err(line_error(
            FORMAT,
            counts_line,
            format!("{vertex_count} vertices are more than 2^32 - 1"),
        ));
    }

    // A vertex line is at least "0 0 0\n" (6 bytes).
    let remaining = bytes.len();
    let mut positions = Vec::with_capacity(bounded_capacity(vertex_count, remaining, 6));
    let mut texcoords = layout.texcoords.then(Vec::new);
    for read in 0..vertex_count {
        let Some((number, line)) = lines.next() else {
            return Err(end_error(
                FORMAT,
                format!("expected {vertex_count} vertices, found {read}"),
            ));
        };
        let (position, texcoord) =
            vertex(line, layout).map_err(|message| line_error(FORMAT, number, message))?;
        positions.push(position);
        if let (Some(all), Some(t)) = (texcoords.as_mut(), texcoord) {
            all.push(t);
        }
    }

    let mut faces = FaceList::new();
    for read in 0..face_count {
        let Some((number, line)) = lines.next() else {
            return Err(end_error(
                FORMAT,
                format!("expected {face_count} faces, found {read}"),
            ));
        };
        face(line, vertex_count, &mut faces)
            .map_err(|message| line_error(FORMAT, number, message))?;
    }
    finish(FORMAT, positions, faces, texcoords)
}

fn vertex(line: &[u8], layout: VertexLayout) -> Result<(DVec3, Option<DVec2>), String> {
    let mut values = Vec::with_capacity(12);
    for word in tokens(line) {
        values.push(parse_f64(word).ok_or_else(|| format!("{} is not a number", quoted(word)))?);
    }
    let needed = 3 + if layout.normals { 3 } else { 0 } + if layout.texcoords { 2 } else { 0 };
    if values.len() < needed {
        return Err(format!(
            "a vertex line needs {needed} numbers here, found {}",
            values.len()
        ));
    }
    let position = DVec3::new(
        finite(values[0], "vertex x")?,
        finite(values[1], "vertex y")?,
        finite(values[2], "vertex z")?,
    );
    let texcoord = if layout.texcoords {
        let n = values.len();
        Some(DVec2::new(
            finite(values[n - 2], "texture coordinate s")?,
            finite(values[n - 1], "texture coordinate t")?,
        ))
    } else {
        None
    };
    Ok((position, texcoord))
}

fn face(line: &[u8], vertex_count: u64, faces: &mut FaceList) -> Result<(), String> {
    let mut words = tokens(line);
    let first = words.next().unwrap_or_default();
    let n = parse_i64(first)
        .and_then(|n| u64::try_from(n).ok())
        .ok_or_else(|| {
            format!(
                "the face's vertex count {} is not a whole number >= 0",
                quoted(first)
            )
        })?;
    if n < 3 {
        return Err(format!("a face has {n} vertices; a face needs at least 3"));
    }
    for k in 0..n {
        let word = words
            .next()
            .ok_or_else(|| format!("the face has {k} of its {n} vertex indices"))?;
        let index = parse_i64(word)
            .ok_or_else(|| format!("face vertex index {} is not an integer", quoted(word)))?;
        if index < 0 || index as u64 >= vertex_count {
            return Err(format!(
                "face vertex index {index} is out of range ({vertex_count} vertices)"
            ));
        }
        faces.push(index as u32);
    }
    faces.close()
}
