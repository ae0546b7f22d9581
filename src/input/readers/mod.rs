//! Mesh files (OBJ, PLY, OFF, STL) read into a [`PolygonMesh`], with the format told from the
//! file name or the content.
//!
//! The readers are written here rather than taken from crates: tobj's `LoadError` carries no
//! line, ply-rs reserves `Vec::with_capacity(count)` from the header's element count, and stl_io
//! tells ASCII from binary by a leading `"solid "` (and reports no byte offset).
//!
//! Every reader works on the whole file in memory, never panics, and reports a malformed or
//! truncated file as [`Error::Parse`] with the line (text) or byte (binary) where the problem is,
//! or `"end of file"` when the file stops early. Declared counts only size allocations as far as
//! the remaining bytes could hold them.

mod obj;
mod off;
mod ply;
mod stl;

pub use obj::read_obj;
pub use off::read_off;
pub use ply::read_ply;
pub use stl::read_stl;

use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Error;
use glam::{DVec2, DVec3};

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MeshFormat {
    /// Wavefront OBJ (text).
    Obj,
    /// Stanford PLY (ASCII, binary little endian or binary big endian).
    Ply,
    /// Geomview OFF (text).
    Off,
    /// STL (ASCII or binary).
    Stl,
}

impl MeshFormat {
    /// The format of a file: from the file name's extension (`.obj`, `.ply`, `.off`, `.stl`, in
    /// any case) when there is one the readers know, else from the content: the `ply` magic
    /// line, the binary STL size rule (`84 + 50 n` bytes with `n` at byte 80), an OFF header
    /// keyword (`OFF`, `COFF`, `NOFF`, `STOFF`, ...), a leading `solid` (ASCII STL), or a first
    /// statement that OBJ knows (`v`, `f`, `o`, ...). `None` when nothing matches.
    pub fn detect(bytes: &[u8], file_name: Option<&str>) -> Option<MeshFormat> {
        file_name
            .and_then(Self::from_extension)
            .or_else(|| Self::from_content(bytes))
    }

    /// The name used in [`Error::Parse`]: `"OBJ"`, `"PLY"`, `"OFF"` or `"STL"`.
    pub fn name(self) -> &'static str {
        match self {
            MeshFormat::Obj => "OBJ",
            MeshFormat::Ply => "PLY",
            MeshFormat::Off => "OFF",
            MeshFormat::Stl => "STL",
        }
    }

    fn from_extension(file_name: &str) -> Option<MeshFormat> {
        let (_, extension) = file_name.rsplit_once('.')?;
        match extension.to_ascii_lowercase().as_str() {
            "obj" => Some(MeshFormat::Obj),
            "ply" => Some(MeshFormat::Ply),
            "off" => Some(MeshFormat::Off),
            "stl" => Some(MeshFormat::Stl),
            _ => None,
        }
    }

    fn from_content(bytes: &[u8]) -> Option<MeshFormat> {
        if bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r") {
            return Some(MeshFormat::Ply);
        }
        if stl::is_binary(bytes) {
            return Some(MeshFormat::Stl);
        }
        let first = TextLines::new(bytes)
            .map(|(_, line)| strip_comment(line))
            .find_map(|line| tokens(line).next())?;
        if off::is_header_keyword(first) {
            Some(MeshFormat::Off)
        } else if first.eq_ignore_ascii_case(b"solid") {
            Some(MeshFormat::Stl)
        } else if obj::is_statement(first) {
            Some(MeshFormat::Obj)
        } else {
            None
        }
    }
}

/// Reads a mesh file of any supported format, told by [`MeshFormat::detect`], and returns the
/// mesh with the format it was read as. When the name's format fails and the content is of
/// another format that reads, that one is used (a misnamed file); the error is the name's.
///
/// Errors: [`Error::InvalidArgument`] (argument `"file"`) when the format cannot be told, else
/// whatever the format's reader gives.
pub fn read_mesh(
    bytes: &[u8],
    file_name: Option<&str>,
) -> Result<(PolygonMesh, MeshFormat), Error> {
    let format = MeshFormat::detect(bytes, file_name).ok_or_else(|| Error::InvalidArgument {
        argument: "file",
        message: "not a mesh file this reader knows: the name has no .obj, .ply, .off or .stl \
                  extension and the content starts like none of them"
            .into(),
    })?;
    let read = |format| match format {
        MeshFormat::Obj => read_obj(bytes),
        MeshFormat::Ply => read_ply(bytes),
        MeshFormat::Off => read_off(bytes),
        MeshFormat::Stl => read_stl(bytes),
    };
    match read(format) {
        Ok(mesh) => Ok((mesh, format)),
        // A misnamed file (an OBJ saved as .stl): the content's own format, if it reads.
        Err(error) => match MeshFormat::detect(bytes, None) {
            Some(content) if content != format && file_name.is_some() => match read(content) {
                Ok(mesh) => Ok((mesh, content)),
                Err(_) => Err(error),
            },
            _ => Err(error),
        },
    }
}

/// A parse error at a (1-based) text line.
fn line_error(format: MeshFormat, line: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        format: format.name(),
        position: format!("line {line}"),
        message: message.into(),
    }
}

/// A parse error at a (0-based) byte offset of a binary file.
fn byte_error(format: MeshFormat, byte: usize, message: impl Into<String>) -> Error {
    Error::Parse {
        format: format.name(),
        position: format!("byte {byte}"),
        message: message.into(),
    }
}

/// A parse error for a file that stops before it is complete.
fn end_error(format: MeshFormat, message: impl Into<String>) -> Error {
    Error::Parse {
        format: format.name(),
        position: "end of file".into(),
        message: message.into(),
    }
}

/// How many items to reserve for `declared` items of at least `min_bytes` bytes each when
/// `remaining` bytes are left: never more than those bytes could hold.
fn bounded_capacity(declared: u64, remaining: usize, min_bytes: usize) -> usize {
    let fit = remaining / min_bytes.max(1);
    usize::try_from(declared).map_or(fit, |d| d.min(fit))
}

/// A token quoted for a message, cut short so that a binary blob does not fill the message.
fn quoted(token: &[u8]) -> String {
    const LIMIT: usize = 24;
    let text = String::from_utf8_lossy(&token[..token.len().min(LIMIT)]);
    if token.len() > LIMIT {
        format!("\"{text}...\"")
    } else {
        format!("\"{text}\"")
    }
}

/// A token as a number (any form `f64` parses, including `nan` and `inf`, which callers
/// refuse as not finite).
fn parse_f64(token: &[u8]) -> Option<f64> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

/// A token as a whole number.
fn parse_i64(token: &[u8]) -> Option<i64> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

/// The whitespace-separated tokens of a line.
fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
}

/// A line without its `#` comment.
fn strip_comment(line: &[u8]) -> &[u8] {
    match line.iter().position(|&b| b == b'#') {
        Some(hash) => &line[..hash],
        None => line,
    }
}

/// The lines of a text, numbered from 1, without their `\n` or `\r\n`.
struct TextLines<'a> {
    bytes: &'a [u8],
    offset: usize,
    number: usize,
}

impl<'a> TextLines<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        // A UTF-8 byte-order mark, as some Windows tools write, is not part of the first line.
        TextLines {
            bytes: bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes),
            offset: 0,
            number: 0,
        }
    }

    /// Byte offset of the first byte not yet returned.
    fn offset(&self) -> usize {
        self.offset
    }
}

impl<'a> Iterator for TextLines<'a> {
    type Item = (usize, &'a [u8]);

    fn next(&mut self) -> Option<Self::Item> {
        let rest = &self.bytes[self.offset..];
        if rest.is_empty() {
            return None;
        }
        let (line, advance) = match rest.iter().position(|&b| b == b'\n') {
            Some(newline) => (&rest[..newline], newline + 1),
            None => (rest, rest.len()),
        };
        self.offset += advance;
        self.number += 1;
        Some((self.number, line.strip_suffix(b"\r").unwrap_or(line)))
    }
}

/// Whitespace-separated tokens of a whole text with the line each is on, for formats whose
/// values may wrap across lines (ASCII PLY and STL).
struct Tokens<'a> {
    bytes: &'a [u8],
    offset: usize,
    line: usize,
}

impl<'a> Tokens<'a> {
    /// Tokens of `bytes`, whose first byte is on line `first_line`.
    fn new(bytes: &'a [u8], first_line: usize) -> Self {
        Tokens {
            bytes,
            offset: 0,
            line: first_line,
        }
    }

    /// The line of the last token returned (or where reading stands).
    fn line(&self) -> usize {
        self.line
    }

    /// Skips the rest of the current line (an STL solid's name).
    fn skip_line(&mut self) {
        let rest = &self.bytes[self.offset..];
        match rest.iter().position(|&b| b == b'\n') {
            Some(newline) => {
                self.offset += newline + 1;
                self.line += 1;
            }
            None => self.offset = self.bytes.len(),
        }
    }
}

impl<'a> Iterator for Tokens<'a> {
    type Item = &'a [u8];

    fn next(&mut self) -> Option<&'a [u8]> {
        while let Some(&b) = self.bytes.get(self.offset) {
            if !b.is_ascii_whitespace() {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.offset += 1;
        }
        let rest = &self.bytes[self.offset..];
        if rest.is_empty() {
            return None;
        }
        let length = rest
            .iter()
            .position(|b| b.is_ascii_whitespace())
            .unwrap_or(rest.len());
        self.offset += length;
        Some(&rest[..length])
    }
}

/// Faces gathered flat, as [`PolygonMesh`] stores them.
struct FaceList {
    offsets: Vec<u32>,
    vertices: Vec<u32>,
}

impl Default for FaceList {
    fn default() -> Self {
        FaceList::new()
    }
}

impl FaceList {
    fn new() -> Self {
        FaceList {
            offsets: vec![0],
            vertices: Vec::new(),
        }
    }

    fn count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Vertices of the face being built, since the last [`FaceList::close`].
    fn open_len(&self) -> usize {
        self.vertices.len() - *self.offsets.last().unwrap_or(&0) as usize
    }

    fn push(&mut self, vertex: u32) {
        self.vertices.push(vertex);
    }

    /// Ends the face being built; `Err` with the message when it has fewer than 3 vertices or
    /// the faces hold more vertices than a `u32` offset can count.
    fn close(&mut self) -> Result<(), String> {
        let len = self.open_len();
        if len < 3 {
            return Err(format!(
                "a face has {len} vertices; a face needs at least 3"
            ));
        }
        let end = u32::try_from(self.vertices.len())
            .map_err(|_| "more than 2^32 face vertices in all".to_string())?;
        self.offsets.push(end);
        Ok(())
    }
}

/// The finished mesh, or the format's error for a file without faces.
fn finish(
    format: MeshFormat,
    positions: Vec<DVec3>,
    faces: FaceList,
    texcoords: Option<Vec<DVec2>>,
) -> Result<PolygonMesh, Error> {
    if faces.count() == 0 {
        return Err(end_error(
            format,
            format!(
                "the file has no faces ({} vertices); a mesh needs at least one face",
                positions.len()
            ),
        ));
    }
    // The readers check everything PolygonMesh::new checks, at the place in the file; this
    // mapping is a backstop that keeps the format in the error.
    PolygonMesh::new(positions, faces.offsets, faces.vertices, texcoords).map_err(|e| {
        let message = match e {
            Error::InvalidMesh(message) => message,
            other => other.to_string(),
        };
        end_error(format, message)
    })
}

/// Checks a coordinate read from a file; the message names it when it is NaN or infinite.
fn finite(value: f64, what: &str) -> Result<f64, String> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("{what} is {value}; coordinates must be finite"))
    }
}
