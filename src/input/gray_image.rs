//! One-channel images (height maps, depth maps) and their reading from grayscale PNG files.

use crate::model::Error;
use std::io::Cursor;

/// The most pixels [`GrayImage::from_png`] accepts: 2^22 (2048 x 2048), 32 MiB of samples.
/// It is also the largest depth map: the lines found in one and the surface over them must
/// fit wasm32's 4 GiB beside it.
pub const MAX_PIXELS: usize = 1 << 22;

/// How many bytes of image data one byte of a PNG can hold at most: deflate's largest
/// expansion is 1032:1 (258-byte copies in a few bits each). A header that declares more data
/// than its file can hold is refused before anything is allocated.
const MAX_DEFLATE_RATIO: usize = 1032;

/// A one-channel image: one sample per pixel, row-major, top row first.
///
/// `values[row * width + column]` is the raw sample: an integer from 0 to `2^bit_depth - 1`
/// (0..255 for 8-bit, 0..65535 for 16-bit files), or NaN where the file marks the pixel as
/// having no data (see [`GrayImage::from_png`]).
#[derive(Clone, Debug, PartialEq)]
pub struct GrayImage {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `width * height` samples, row-major, top row first; NaN = no data.
    pub values: Vec<f64>,
    /// Bits per sample in the file: 1, 2, 4, 8 or 16.
    pub bit_depth: u8,
}

impl GrayImage {
    /// Reads a grayscale PNG file.
    ///
    /// Accepted: grayscale at 1, 2, 4, 8 or 16 bits, and grayscale with alpha at 8 or 16 bits,
    /// interlaced or not. Samples are kept raw (no gamma, no scaling to a common range). Pixels
    /// the file marks as transparent have no data and read as NaN: those whose alpha is 0, and,
    /// in a file without an alpha channel, those equal to the gray value of a `tRNS` chunk. Any
    /// other alpha is ignored (a height is there or not; it is not blended).
    ///
    /// Refused with [`Error::Parse`] (format `"PNG"`): colour and palette files (convert them to
    /// grayscale first: which channel or mix is the height is the caller's decision), files
    /// that are truncated or corrupt (position `"end of file"` or the byte where decoding
    /// stopped), and headers that declare more pixels than [`MAX_PIXELS`] or more data than the
    /// file's size can hold. Never panics, and allocates no more than the file can justify.
    pub fn from_png(bytes: &[u8]) -> Result<GrayImage, Error> {
        GrayImage::from_png_at_most(bytes, MAX_PIXELS)
    }

    /// [`GrayImage::from_png`] refusing, from the header and before decoding anything, images
    /// of more than `max_pixels` (at most [`MAX_PIXELS`]): for a caller with a smaller limit.
    pub fn from_png_at_most(bytes: &[u8], max_pixels: usize) -> Result<GrayImage, Error> {
        let mut cursor = Cursor::new(bytes);
        let result = decode(&mut cursor, bytes.len(), max_pixels.min(MAX_PIXELS));
        result.map_err(|failure| {
            let at = cursor.position();
            match failure {
                Failure::Decoder(png::DecodingError::IoError(e))
                    if e.kind() == std::io::ErrorKind::UnexpectedEof =>
                {
                    parse_error("end of file".into(), "the file is truncated".into())
                }
                Failure::Decoder(e) => parse_error(format!("byte {at}"), e.to_string()),
                Failure::Refused(position, message) => parse_error(position, message),
            }
        })
    }
}

/// Why decoding stopped: the decoder's own error, or a file this reader refuses.
enum Failure {
    Decoder(png::DecodingError),
    Refused(String, String),
}

impl From<png::DecodingError> for Failure {
    fn from(e: png::DecodingError) -> Self {
        Failure::Decoder(e)
    }
}

fn parse_error(position: String, message: String) -> Error {
    Error::Parse {
        format: "PNG",
        position,
        message,
    }
}

fn decode(
    cursor: &mut Cursor<&[u8]>,
    file_len: usize,
    max_pixels: usize,
) -> Result<GrayImage, Failure> {
    // The declared size is checked from the header's bytes before the decoder sees it: on a
    // 32-bit target (wasm) the decoder's own buffer arithmetic would refuse a huge image first,
    // with a less telling message.
    let bytes = cursor.get_ref();
    if bytes.len() >= 24 && &bytes[12..16] == b"IHDR" {
        let word = |at: usize| {
            u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
        };
        check_pixels(word(16) as usize, word(20) as usize, max_pixels)?;
    }
    let mut reader = png::Decoder::new(cursor).read_info()?;
    let info = reader.info();
    let (width, height) = (info.width as usize, info.height as usize);
    let bit_depth = info.bit_depth as u8;
    let has_alpha = match info.color_type {
        png::ColorType::Grayscale => false,
        png::ColorType::GrayscaleAlpha => true,
        other => {
            return Err(Failure::Refused(
                COLOUR_TYPE_AT.into(),
                format!(
                "colour type {other:?} is not grayscale; only grayscale and grayscale-with-alpha \
                     images are read (convert the image to one channel first)"
            ),
            ))
        }
    };
    check_pixels(width, height, max_pixels)?;
    let pixels = width * height;
    let channels = if has_alpha { 2 } else { 1 };
    let row_bytes = (width * channels * bit_depth as usize).div_ceil(8);
    if height.saturating_mul(row_bytes + 1) > file_len.saturating_mul(MAX_DEFLATE_RATIO) {
        return Err(Failure::Refused(
            SIZE_AT.into(),
            format!(
                "{width} x {height} pixels cannot be stored in a file of {file_len} bytes; \
                 the header is corrupt or the file truncated"
            ),
        ));
    }
    // A transparent gray value (tRNS without alpha): the decoder keeps one byte below 16 bits
    // and the file's big-endian pair at 16.
    let transparent = match (info.trns.as_deref(), has_alpha) {
        (Some(&[value]), false) => Some(value as u16),
        (Some(&[high, low, ..]), false) => Some(u16::from_be_bytes([high, low])),
        _ => None,
    };
    let size = reader
        .output_buffer_size()
        .ok_or(png::DecodingError::LimitsExceeded)?;
    let mut buffer = vec![0u8; size];
    let frame = reader.next_frame(&mut buffer)?;
    let mut values = Vec::with_capacity(pixels);
    for row in buffer.chunks_exact(frame.line_size).take(height) {
        let sample = |k: usize| read_sample(row, k, bit_depth);
        for column in 0..width {
            let value = sample(channels * column);
            let no_data = if has_alpha {
                sample(channels * column + 1) == 0
            } else {
                transparent == Some(value)
            };
            values.push(if no_data { f64::NAN } else { value as f64 });
        }
    }
    Ok(GrayImage {
        width,
        height,
        values,
        bit_depth,
    })
}

/// Where the header's fields sit in a PNG file: after the 8-byte signature and the IHDR
/// chunk's length and type come width (byte 16), height, bit depth and colour type (byte 25).
fn check_pixels(width: usize, height: usize, max_pixels: usize) -> Result<(), Failure> {
    if width.saturating_mul(height) > max_pixels {
        return Err(Failure::Refused(
            SIZE_AT.into(),
            format!("{width} x {height} pixels is more than the {max_pixels} accepted here"),
        ));
    }
    Ok(())
}

const SIZE_AT: &str = "byte 16 (IHDR width and height)";
const COLOUR_TYPE_AT: &str = "byte 25 (IHDR colour type)";

/// Sample `k` of a row packed at `bit_depth` bits per sample, most significant bits first.
fn read_sample(row: &[u8], k: usize, bit_depth: u8) -> u16 {
    match bit_depth {
        16 => u16::from_be_bytes([row[2 * k], row[2 * k + 1]]),
        8 => row[k] as u16,
        bits => {
            let bits = bits as usize;
            let per_byte = 8 / bits;
            let byte = row[k / per_byte];
            let shift = 8 - bits * (k % per_byte + 1);
            ((byte >> shift) & ((1u8 << bits) - 1)) as u16
        }
    }
}
