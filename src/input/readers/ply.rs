//! Stanford PLY, ASCII and binary of either byte order: the vertex and face elements, others
//! skipped.

use super::{
    bounded_capacity, end_error, finish, line_error, parse_f64, parse_i64, quoted, tokens,
    FaceList, MeshFormat, TextLines, Tokens,
};
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Error;
use glam::{DVec2, DVec3};

const FORMAT: MeshFormat = MeshFormat::Ply;

/// Reads a PLY file (`format ascii 1.0`, `binary_little_endian 1.0` or `binary_big_endian 1.0`).
///
/// - The header may hold `comment` and `obj_info` lines and any elements in any order; element
///   `vertex` needs scalar properties `x`, `y`, `z` of any type (`char` ... `double` or `int8`
///   ... `float64`) and may have texture coordinates `s, t`, `u, v`, `texture_u, texture_v` or
///   `texture_s, texture_t` (the first pair present is used). Element `face` needs an
///   integer list `vertex_indices` or `vertex_index` (any count and index types).
/// - Every other element and property, lists included, is read past.
/// - In ASCII the values are read as a stream of numbers (line breaks need not match
///   elements); data after the last element is ignored.
///
/// Errors: [`Error::Parse`] at the line (header and ASCII data) or byte (binary data), or
/// `end of file` when the data stops before the declared elements end or there are no faces.
pub fn read_ply(bytes: &[u8]) -> Result<PolygonMesh, Error> {
    let header = Header::parse(bytes)?;
    let data = &bytes[header.data_start..];
    let mut values: Box<dyn Values + '_> = match header.encoding {
        Encoding::Ascii => Box::new(AsciiValues {
            tokens: Tokens::new(data, header.data_line),
        }),
        Encoding::Binary { big_endian } => Box::new(BinaryValues {
            data,
            start: header.data_start,
            offset: 0,
            last: 0,
            big_endian,
        }),
    };
    let mut mesh = MeshData::default();
    for index in 0..header.elements.len() {
        mesh.read_element(index, &header, values.as_mut())?;
    }
    let (vertex, _) = header
        .vertex
        .ok_or_else(|| end_error(FORMAT, "the header declares no `vertex` element"))?;
    if header.face.is_none() {
        return Err(end_error(
            FORMAT,
            format!(
                "the header declares no `face` element ({} vertices); a mesh needs faces",
                header.elements[vertex].count
            ),
        ));
    }
    let texcoords = header.texcoords.map(|_| mesh.texcoords);
    finish(FORMAT, mesh.positions, mesh.faces, texcoords)
}

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &[u8]) -> Option<Scalar> {
        Some(match name {
            b"char" | b"int8" => Scalar::I8,
            b"uchar" | b"uint8" => Scalar::U8,
            b"short" | b"int16" => Scalar::I16,
            b"ushort" | b"uint16" => Scalar::U16,
            b"int" | b"int32" => Scalar::I32,
            b"uint" | b"uint32" => Scalar::U32,
            b"float" | b"float32" => Scalar::F32,
            b"double" | b"float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// The range of an integer type.
    fn range(self) -> (i64, i64) {
        match self {
            Scalar::I8 => (i8::MIN.into(), i8::MAX.into()),
            Scalar::U8 => (0, u8::MAX.into()),
            Scalar::I16 => (i16::MIN.into(), i16::MAX.into()),
            Scalar::U16 => (0, u16::MAX.into()),
            Scalar::I32 => (i32::MIN.into(), i32::MAX.into()),
            _ => (0, u32::MAX.into()),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Property {
    name: Vec<u8>,
    kind: Kind,
}

#[derive(Debug)]
struct Element {
    name: Vec<u8>,
    count: u64,
    properties: Vec<Property>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Encoding {
    Ascii,
    Binary { big_endian: bool },
}

#[derive(Debug)]
struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Index of the `vertex` element and of its x, y, z properties.
    vertex: Option<(usize, [usize; 3])>,
    /// Index of the texture coordinate properties within the vertex element.
    texcoords: Option<[usize; 2]>,
    /// Index of the `face` element and of its index list property.
    face: Option<(usize, usize)>,
    data_start: usize,
    /// The line the data starts on (for ASCII).
    data_line: usize,
}

impl Header {
    fn parse(bytes: &[u8]) -> Result<Header, Error> {
        let mut lines = TextLines::new(bytes);
        match lines.next() {
            Some((_, b"ply")) => {}
            _ => return Err(line_error(FORMAT, 1, "the file does not start with `ply`")),
        }
        let mut encoding = None;
        let mut elements: Vec<Element> = Vec::new();
        let mut element_lines = Vec::new();
        let mut end = None;
        for (number, line) in lines.by_ref() {
            let err = |message: String| line_error(FORMAT, number, message);
            let mut words = tokens(line);
            let Some(keyword) = words.next() else {
                continue;
            };
            let rest: Vec<&[u8]> = words.collect();
            match keyword {
                b"comment" | b"obj_info" => {}
                b"format" => {
                    encoding = Some(match rest.as_slice() {
                        [b"ascii", version] if is_version_1(version) => Encoding::Ascii,
                        [b"binary_little_endian", version] if is_version_1(version) => {
                            Encoding::Binary { big_endian: false }
                        }
                        [b"binary_big_endian", version] if is_version_1(version) => {
                            Encoding::Binary { big_endian: true }
                        }
                        _ => {
                            return Err(err(format!(
                                "unsupported format line {}; expected ascii, \
                                 binary_little_endian or binary_big_endian with version 1.0",
                                quoted(line)
                            )))
                        }
                    })
                }
                b"element" => {
                    let [name, count] = rest.as_slice() else {
                        return Err(err("expected `element <name> <count>`".into()));
                    };
                    let count = parse_i64(count)
                        .and_then(|c| u64::try_from(c).ok())
                        .ok_or_else(|| {
                            err(format!(
                                "element count {} is not a whole number >= 0",
                                quoted(count)
                            ))
                        })?;
                    elements.push(Element {
                        name: name.to_vec(),
                        count,
                        properties: Vec::new(),
                    });
                    element_lines.push(number);
                }
                b"property" => {
                    let element = elements
                        .last_mut()
                        .ok_or_else(|| err("a property before any element".into()))?;
                    let scalar = |word: &[u8]| {
                        Scalar::parse(word)
                            .ok_or_else(|| err(format!("unknown property type {}", quoted(word))))
                    };
                    let (kind, name) = match rest.as_slice() {
                        [b"list", count, item, name] => {
                            let count = scalar(count)?;
                            if !count.is_integer() {
                                return Err(err("a list's count type must be an integer".into()));
                            }
                            (
                                Kind::List {
                                    count,
                                    item: scalar(item)?,
                                },
                                name,
                            )
                        }
                        [ty, name] if *ty != b"list" => (Kind::Scalar(scalar(ty)?), name),
                        _ => {
                            return Err(err("expected `property <type> <name>` or \
                                 `property list <count type> <item type> <name>`"
                                .into()))
                        }
                    };
                    element.properties.push(Property {
                        name: name.to_vec(),
                        kind,
                    });
                }
                b"end_header" => {
                    end = Some(number);
                    break;
                }
                _ => return Err(err(format!("unknown header line {}", quoted(keyword)))),
            }
        }
        let Some(end_line) = end else {
            return Err(end_error(FORMAT, "the header has no `end_header`"));
        };
        let encoding = encoding
            .ok_or_else(|| line_error(FORMAT, end_line, "the header has no format line"))?;
        let mut header = Header {
            encoding,
            elements,
            vertex: None,
            texcoords: None,
            face: None,
            data_start: lines.offset(),
            data_line: end_line + 1,
        };
        header.find_mesh_properties(&element_lines)?;
        Ok(header)
    }

    fn find_mesh_properties(&mut self, element_lines: &[usize]) -> Result<(), Error> {
        for (e, element) in self.elements.iter().enumerate() {
            let err = |message: String| line_error(FORMAT, element_lines[e], message);
            let scalar = |name: &[u8]| {
                element
                    .properties
                    .iter()
                    .position(|p| p.name == name && matches!(p.kind, Kind::Scalar(_)))
            };
            match element.name.as_slice() {
                b"vertex" if self.vertex.is_none() => {
                    if element.count > u64::from(u32::MAX) {
                        return Err(err(format!(
                            "{} vertices are more than 2^32 - 1",
                            element.count
                        )));
                    }
                    let mut xyz = [0; 3];
                    for (slot, name) in xyz.iter_mut().zip(["x", "y", "z"]) {
                        *slot = scalar(name.as_bytes()).ok_or_else(|| {
                            err(format!(
                                "the vertex element has no scalar property `{name}`"
                            ))
                        })?;
                    }
                    self.vertex = Some((e, xyz));
                    self.texcoords = [
                        ("s", "t"),
                        ("u", "v"),
                        ("texture_u", "texture_v"),
                        ("texture_s", "texture_t"),
                    ]
                    .iter()
                    .find_map(|(a, b)| Some([scalar(a.as_bytes())?, scalar(b.as_bytes())?]));
                }
                b"face" if self.face.is_none() => {
                    let list = element
                        .properties
                        .iter()
                        .position(|p| p.name == b"vertex_indices" || p.name == b"vertex_index")
                        .ok_or_else(|| {
                            err("the face element has no `vertex_indices` list".into())
                        })?;
                    match element.properties[list].kind {
                        Kind::List { item, .. } if item.is_integer() => {}
                        _ => {
                            return Err(err(
                                "`vertex_indices` must be a list of an integer type".into()
                            ))
                        }
                    }
                    self.face = Some((e, list));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

fn is_version_1(word: &[u8]) -> bool {
    parse_f64(word) == Some(1.0)
}

/// Why a value could not be read.
enum ValueError {
    /// The data ends first.
    End,
    /// The value is malformed; the message says how (the position is the reader's).
    Invalid(String),
}

/// The values of the data section, in file order.
trait Values {
    /// The next value of a scalar type (integers exactly, in range of their type).
    fn read(&mut self, scalar: Scalar) -> Result<f64, ValueError>;
    /// Reads past `count` values of a type.
    fn skip(&mut self, scalar: Scalar, count: u64) -> Result<(), ValueError>;
    /// Where the last value read is: `"line N"` or `"byte N"`.
    fn position(&self) -> String;
    /// Bytes left, to bound what a declared count may reserve.
    fn remaining(&self) -> usize;
}

struct AsciiValues<'a> {
    tokens: Tokens<'a>,
}

impl Values for AsciiValues<'_> {
    fn read(&mut self, scalar: Scalar) -> Result<f64, ValueError> {
        let word = self.tokens.next().ok_or(ValueError::End)?;
        if scalar.is_integer() {
            let (lo, hi) = scalar.range();
            match parse_i64(word) {
                Some(v) if (lo..=hi).contains(&v) => Ok(v as f64),
                _ => Err(ValueError::Invalid(format!(
                    "{} is not an integer from {lo} to {hi}",
                    quoted(word)
                ))),
            }
        } else {
            parse_f64(word)
                .ok_or_else(|| ValueError::Invalid(format!("{} is not a number", quoted(word))))
        }
    }

    fn skip(&mut self, scalar: Scalar, count: u64) -> Result<(), ValueError> {
        for _ in 0..count {
            self.read(scalar)?;
        }
        Ok(())
    }

    fn position(&self) -> String {
        format!("line {}", self.tokens.line())
    }

    fn remaining(&self) -> usize {
        self.tokens.bytes.len() - self.tokens.offset
    }
}

struct BinaryValues<'a> {
    data: &'a [u8],
    /// Offset of `data` in the file.
    start: usize,
    offset: usize,
    /// Offset in `data` of the last value read.
    last: usize,
    big_endian: bool,
}

impl Values for BinaryValues<'_> {
    fn read(&mut self, scalar: Scalar) -> Result<f64, ValueError> {
        let size = scalar.size();
        let raw = self
            .data
            .get(self.offset..self.offset + size)
            .ok_or(ValueError::End)?;
        self.last = self.offset;
        self.offset += size;
        let mut buffer = [0u8; 8];
        buffer[..size].copy_from_slice(raw);
        if self.big_endian {
            buffer[..size].reverse();
        }
        let [b0, b1, b2, b3, ..] = buffer;
        Ok(match scalar {
            Scalar::I8 => f64::from(b0 as i8),
            Scalar::U8 => f64::from(b0),
            Scalar::I16 => f64::from(i16::from_le_bytes([b0, b1])),
            Scalar::U16 => f64::from(u16::from_le_bytes([b0, b1])),
            Scalar::I32 => f64::from(i32::from_le_bytes([b0, b1, b2, b3])),
            Scalar::U32 => f64::from(u32::from_le_bytes([b0, b1, b2, b3])),
            Scalar::F32 => f64::from(f32::from_le_bytes([b0, b1, b2, b3])),
            Scalar::F64 => f64::from_le_bytes(buffer),
        })
    }

    fn skip(&mut self, scalar: Scalar, count: u64) -> Result<(), ValueError> {
        let bytes = usize::try_from(count)
            .ok()
            .and_then(|c| c.checked_mul(scalar.size()))
            .filter(|&b| b <= self.remaining())
            .ok_or(ValueError::End)?;
        self.last = self.offset;
        self.offset += bytes;
        Ok(())
    }

    fn position(&self) -> String {
        format!("byte {}", self.start + self.last)
    }

    fn remaining(&self) -> usize {
        self.data.len() - self.offset
    }
}

#[derive(Default)]
struct MeshData {
    positions: Vec<DVec3>,
    texcoords: Vec<DVec2>,
    faces: FaceList,
}

impl MeshData {
    fn read_element(
        &mut self,
        index: usize,
        header: &Header,
        values: &mut dyn Values,
    ) -> Result<(), Error> {
        let element = &header.elements[index];
        let name = String::from_utf8_lossy(&element.name).into_owned();
        let is_vertex = header.vertex.is_some_and(|(e, _)| e == index);
        let face_list = header.face.filter(|&(e, _)| e == index).map(|(_, p)| p);
        let vertex_count = header.vertex.map_or(0, |(e, _)| header.elements[e].count);
        if is_vertex {
            // A vertex takes at least one byte per property.
            let capacity =
                bounded_capacity(element.count, values.remaining(), element.properties.len());
            self.positions.reserve(capacity);
            if header.texcoords.is_some() {
                self.texcoords.reserve(capacity);
            }
        }
        if element.properties.is_empty() {
            // Rows of no properties hold no data, whatever the count: nothing to read (and no
            // loop over a count of 10^19 to do it).
            return Ok(());
        }
        let mut row = [0.0f64; 5];
        for i in 0..element.count {
            let context = |e: ValueError, values: &dyn Values| match e {
                ValueError::End => end_error(
                    FORMAT,
                    format!(
                        "the data ends inside {name} {i} ({} declared)",
                        element.count
                    ),
                ),
                ValueError::Invalid(message) => Error::Parse {
                    format: FORMAT.name(),
                    position: values.position(),
                    message: format!("{name} {i}: {message}"),
                },
            };
            for (p, property) in element.properties.iter().enumerate() {
                match property.kind {
                    Kind::Scalar(scalar) => {
                        let value = values.read(scalar).map_err(|e| context(e, values))?;
                        if is_vertex {
                            if let Some(slot) = vertex_slot(header, p) {
                                if !value.is_finite() {
                                    return Err(context(
                                        ValueError::Invalid(format!(
                                            "{} is {value}; coordinates must be finite",
                                            String::from_utf8_lossy(&property.name)
                                        )),
                                        values,
                                    ));
                                }
                                row[slot] = value;
                            }
                        }
                    }
                    Kind::List { count, item } => {
                        let n = values.read(count).map_err(|e| context(e, values))?;
                        if n < 0.0 {
                            return Err(context(
                                ValueError::Invalid(format!("list length {n} is negative")),
                                values,
                            ));
                        }
                        let n = n as u64;
                        if face_list == Some(p) {
                            self.face(n, item, vertex_count, values)
                                .map_err(|e| context(e, values))?;
                        } else {
                            values.skip(item, n).map_err(|e| context(e, values))?;
                        }
                    }
                }
            }
            if is_vertex {
                self.positions.push(DVec3::new(row[0], row[1], row[2]));
                if header.texcoords.is_some() {
                    self.texcoords.push(DVec2::new(row[3], row[4]));
                }
            }
        }
        Ok(())
    }

    fn face(
        &mut self,
        n: u64,
        item: Scalar,
        vertex_count: u64,
        values: &mut dyn Values,
    ) -> Result<(), ValueError> {
        if n < 3 {
            return Err(ValueError::Invalid(format!(
                "a face has {n} vertices; a face needs at least 3"
            )));
        }
        // Items are pushed as they are read, so a huge declared length stops at the data's end.
        for _ in 0..n {
            let index = values.read(item)?;
            if index < 0.0 || index >= vertex_count as f64 {
                return Err(ValueError::Invalid(format!(
                    "face vertex index {index} is out of range ({vertex_count} vertices)"
                )));
            }
            self.faces.push(index as u32);
        }
        self.faces.close().map_err(ValueError::Invalid)
    }
}

/// Where a vertex property goes in a row: 0..3 for x, y, z, 3..5 for the texture coordinates.
fn vertex_slot(header: &Header, property: usize) -> Option<usize> {
    let (_, xyz) = header.vertex?;
    if let Some(slot) = xyz.iter().position(|&p| p == property) {
        return Some(slot);
    }
    let st = header.texcoords?;
    st.iter().position(|&p| p == property).map(|s| 3 + s)
}
