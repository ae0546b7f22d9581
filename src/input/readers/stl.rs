//! STL, ASCII and binary: triangles whose equal corners are merged into shared vertices.

use super::{
    byte_error, end_error, finish, finite, line_error, parse_f64, quoted, FaceList, MeshFormat,
    Tokens,
};
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Error;
use glam::DVec3;
use std::collections::HashMap;

const FORMAT: MeshFormat = MeshFormat::Stl;

/// Bytes before the first triangle of a binary STL: an 80-byte header and the count.
const HEADER: usize = 84;
/// Bytes per binary triangle: normal, three corners (f32 each) and the attribute count.
const TRIANGLE: usize = 50;

/// Whether the file obeys the binary size rule: `84 + 50 n` bytes, `n` at byte 80.
pub(super) fn is_binary(bytes: &[u8]) -> bool {
    declared_triangles(bytes).is_some_and(|n| expected_len(n) == Some(bytes.len()))
}

fn declared_triangles(bytes: &[u8]) -> Option<u32> {
    let count = bytes.get(80..HEADER)?;
    Some(u32::from_le_bytes([count[0], count[1], count[2], count[3]]))
}

fn expected_len(triangles: u32) -> Option<usize> {
    (triangles as usize)
        .checked_mul(TRIANGLE)?
        .checked_add(HEADER)
}

/// Whether up to 256 bytes from the start of `bytes` are printable ASCII or white space, as the
/// facets of an ASCII STL file are and the float data of a binary one almost never is.
fn looks_like_text(bytes: &[u8]) -> bool {
    bytes[..bytes.len().min(256)]
        .iter()
        .all(|b| b.is_ascii_graphic() || b.is_ascii_whitespace())
}

/// Reads an STL file, binary when its size is `84 + 50 n` with `n` the count at byte 80 (a
/// binary header may start with `solid`), else ASCII when it starts with `solid`.
///
/// Corners at exactly the same position (`-0` and `0` alike) become one vertex, so triangles
/// share edges; the stored normals are not used. ASCII facets may have more than 3 vertices
/// (kept as polygons) and several `solid ... endsolid` blocks may follow each other; keywords
/// are matched in any case. A degenerate triangle (two equal corners) is kept.
///
/// Errors: [`Error::Parse`] at the line (ASCII) or byte (binary), or `end of file`; a file that
/// is neither ASCII nor of the binary size is reported at byte 80 with both sizes.
pub fn read_stl(bytes: &[u8]) -> Result<PolygonMesh, Error> {
    if is_binary(bytes) {
        return read_binary(bytes);
    }
    let start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    let head = &bytes[start..bytes.len().min(start + 5)];
    // Binary files often start with "solid" too: ASCII STL also has text after it.
    if head.eq_ignore_ascii_case(b"solid") && looks_like_text(&bytes[84.min(bytes.len())..]) {
        return read_ascii(bytes);
    }
    match declared_triangles(bytes) {
        Some(n) => Err(byte_error(
            FORMAT,
            80,
            format!(
                "binary STL declares {n} triangles, which take {} bytes, but the file has {} \
                 (and it is not ASCII STL: that starts with `solid` and holds text)",
                expected_len(n).map_or_else(|| "more than usize::MAX".into(), |l| l.to_string()),
                bytes.len()
            ),
        )),
        None => Err(end_error(
            FORMAT,
            format!(
                "{} bytes are too short for binary STL (84 or more) and the file does not start \
                 with `solid` as ASCII STL does",
                bytes.len()
            ),
        )),
    }
}

/// Merges corners at equal positions into shared vertices.
#[derive(Default)]
struct Welder {
    positions: Vec<DVec3>,
    index: HashMap<[u64; 3], u32>,
}

impl Welder {
    fn vertex(&mut self, p: DVec3) -> Result<u32, String> {
        // Adding 0 turns -0 into +0, so that the bit patterns of equal positions are equal.
        let key = [p.x + 0.0, p.y + 0.0, p.z + 0.0].map(f64::to_bits);
        if let Some(&i) = self.index.get(&key) {
            return Ok(i);
        }
        let i = u32::try_from(self.positions.len())
            .map_err(|_| "more than 2^32 distinct vertices".to_string())?;
        self.positions.push(p);
        self.index.insert(key, i);
        Ok(i)
    }
}

fn read_binary(bytes: &[u8]) -> Result<PolygonMesh, Error> {
    let mut welder = Welder::default();
    let mut faces = FaceList::new();
    // The size rule holds, so every triangle is there.
    for (t, record) in bytes[HEADER..].chunks_exact(TRIANGLE).enumerate() {
        let record_start = HEADER + t * TRIANGLE;
        for corner in 0..3 {
            let mut xyz = [0.0; 3];
            for (axis, value) in xyz.iter_mut().enumerate() {
                let offset = 12 + 12 * corner + 4 * axis;
                let raw = f32::from_le_bytes([
                    record[offset],
                    record[offset + 1],
                    record[offset + 2],
                    record[offset + 3],
                ]);
                *value = finite(f64::from(raw), &format!("triangle {t} corner {corner}"))
                    .map_err(|m| byte_error(FORMAT, record_start + offset, m))?;
            }
            let vertex = welder
                .vertex(DVec3::from_array(xyz))
                .map_err(|m| byte_error(FORMAT, record_start, m))?;
            faces.push(vertex);
        }
        faces
            .close()
            .map_err(|m| byte_error(FORMAT, record_start, m))?;
    }
    finish(FORMAT, welder.positions, faces, None)
}

/// ASCII STL tokens with the keyword checks and error positions.
struct AsciiReader<'a> {
    tokens: Tokens<'a>,
}

impl<'a> AsciiReader<'a> {
    fn error(&self, message: impl Into<String>) -> Error {
        line_error(FORMAT, self.tokens.line(), message)
    }

    fn next(&mut self, expected: &str) -> Result<&'a [u8], Error> {
        self.tokens
            .next()
            .ok_or_else(|| end_error(FORMAT, format!("the file ends where {expected} belongs")))
    }

    fn keyword(&mut self, keyword: &str) -> Result<(), Error> {
        let word = self.next(&format!("`{keyword}`"))?;
        if word.eq_ignore_ascii_case(keyword.as_bytes()) {
            Ok(())
        } else {
            Err(self.error(format!("expected `{keyword}`, found {}", quoted(word))))
        }
    }

    fn point(&mut self, what: &str) -> Result<DVec3, Error> {
        let mut xyz = [0.0; 3];
        for value in &mut xyz {
            let word = self.next(&format!("a {what} coordinate"))?;
            let number = parse_f64(word)
                .ok_or_else(|| self.error(format!("{} is not a number", quoted(word))))?;
            *value = finite(number, &format!("a {what} coordinate")).map_err(|m| self.error(m))?;
        }
        Ok(DVec3::from_array(xyz))
    }
}

fn read_ascii(bytes: &[u8]) -> Result<PolygonMesh, Error> {
    let mut reader = AsciiReader {
        tokens: Tokens::new(bytes, 1),
    };
    let mut welder = Welder::default();
    let mut faces = FaceList::new();
    reader.keyword("solid")?;
    reader.tokens.skip_line();
    loop {
        let word = reader.next("`facet` or `endsolid`")?;
        if word.eq_ignore_ascii_case(b"endsolid") {
            reader.tokens.skip_line();
            match reader.tokens.next() {
                None => break,
                Some(w) if w.eq_ignore_ascii_case(b"solid") => {
                    reader.tokens.skip_line();
                    continue;
                }
                Some(w) => {
                    return Err(reader.error(format!(
                        "expected `solid` or the end of the file, found {}",
                        quoted(w)
                    )))
                }
            }
        }
        if !word.eq_ignore_ascii_case(b"facet") {
            return Err(reader.error(format!(
                "expected `facet` or `endsolid`, found {}",
                quoted(word)
            )));
        }
        reader.keyword("normal")?;
        reader.point("normal")?;
        reader.keyword("outer")?;
        reader.keyword("loop")?;
        loop {
            let word = reader.next("`vertex` or `endloop`")?;
            if word.eq_ignore_ascii_case(b"endloop") {
                break;
            }
            if !word.eq_ignore_ascii_case(b"vertex") {
                return Err(reader.error(format!(
                    "expected `vertex` or `endloop`, found {}",
                    quoted(word)
                )));
            }
            let p = reader.point("vertex")?;
            let vertex = welder.vertex(p).map_err(|m| reader.error(m))?;
            faces.push(vertex);
        }
        faces.close().map_err(|m| reader.error(m))?;
        reader.keyword("endfacet")?;
    }
    finish(FORMAT, welder.positions, faces, None)
}
