//! The one error type of the crate: every invalid input, named and explained.

use core::fmt;

/// Why an input was refused. The message names the argument and the problem.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A flat coordinate array whose length is not a whole number of points.
    NotMultiple {
        /// The argument, for example `"p0"`.
        argument: &'static str,
        /// Its length in numbers.
        len: usize,
        /// Numbers per point (3 for positions, 2 for parameters).
        stride: usize,
    },
    /// Two arrays that must describe the same lines have different lengths.
    LengthMismatch {
        /// The argument that is off.
        argument: &'static str,
        /// Its length in numbers.
        len: usize,
        /// The length it must have.
        expected: usize,
        /// The argument that set the expectation.
        reference: &'static str,
    },
    /// One of `uv0`, `uv1` was given without the other.
    MissingPair {
        /// The argument that is present.
        present: &'static str,
        /// The argument that is missing.
        missing: &'static str,
    },
    /// No lines at all (N = 0).
    NoLines,
    /// A coordinate that is NaN, infinite, or larger in magnitude than
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE).
    NotFinite {
        /// The argument, for example `"uv1"`.
        argument: &'static str,
        /// Index of the offending number in the flat array.
        index: usize,
        /// The value itself.
        value: f64,
    },
    /// A scalar parameter outside its range.
    InvalidParameter {
        /// The parameter, for example `"sigma"`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be, for example `"a finite number > 0"`.
        requirement: &'static str,
    },
    /// A topology name that is not `plane`, `cylinder`, `torus` or `sphere`.
    UnknownTopology(String),
    /// A grid resolution outside the supported range or not an integer.
    Resolution {
        /// The argument, for example `"nu"`.
        argument: &'static str,
        /// The value given.
        value: f64,
        /// The smallest allowed value.
        min: usize,
        /// The largest allowed value.
        max: usize,
    },
    /// A range of grid rows that does not lie within the grid.
    Rows {
        /// First row asked for.
        start: usize,
        /// One past the last row asked for.
        end: usize,
        /// Rows in the grid.
        rows: usize,
    },
    /// Two arrays of sample coordinates with different lengths.
    SampleMismatch {
        /// Length of the first coordinate array.
        first: usize,
        /// Length of the second coordinate array.
        second: usize,
    },
    /// A domain whose extent along an axis is zero, negative or not finite.
    DegenerateDomain {
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A file that cannot be read: its format, where the problem is, and what it is.
    Parse {
        /// `"OBJ"`, `"PLY"`, `"OFF"`, `"STL"` or `"PNG"`.
        format: &'static str,
        /// Where: `"line 12"`, `"byte 84"`, `"vertex 3"` or `"end of file"`.
        position: String,
        /// What is wrong.
        message: String,
    },
    /// A mesh whose faces or texture coordinates do not fit its vertices.
    InvalidMesh(String),
    /// An argument of a reader or converter that is not what it must be.
    InvalidArgument {
        /// The argument, for example `"width"`.
        argument: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// Memory for an input's size could not be had (wasm32 has at most 4 GiB).
    OutOfMemory {
        /// What the memory was for, for example `"the grid"`.
        what: &'static str,
        /// The bytes asked for.
        bytes: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NotMultiple { argument, len, stride } => write!(
                f,
                "{argument}: length {len} is not a multiple of {stride} ({stride} numbers per endpoint)"
            ),
            Error::LengthMismatch { argument, len, expected, reference } => write!(
                f,
                "{argument}: length {len} does not match {reference} (expected {expected} numbers, one endpoint per line)"
            ),
            Error::MissingPair { present, missing } => write!(
                f,
                "{missing}: missing while {present} is given (give both parameter arrays, or neither for the planar parametrization)"
            ),
            Error::NoLines => write!(f, "p0: no lines given (N = 0); at least one line is needed"),
            Error::NotFinite { argument, index, value } if value.is_finite() => write!(
                f,
                "{argument}[{index}]: coordinate is {}, beyond the +-1e30 this engine takes \
                 (its output is float32); scale the data down",
                Number(*value)
            ),
            Error::NotFinite { argument, index, value } => {
                write!(f, "{argument}[{index}]: coordinate is {value}, must be a finite number")
            }
            Error::InvalidParameter { name, value, requirement } => {
                write!(f, "{name}: must be {requirement}, got {}", Number(*value))
            }
            Error::UnknownTopology(name) => write!(
                f,
                "topology: unknown topology {name:?}; expected \"plane\", \"cylinder\", \"torus\" or \"sphere\""
            ),
            Error::Resolution { argument, value, min, max } => write!(
                f,
                "{argument}: resolution must be an integer from {min} to {max}, got {value}"
            ),
            Error::Rows { start, end, rows } => write!(
                f,
                "rows: {start}..{end} is not a range of rows within a grid of {rows} rows"
            ),
            Error::SampleMismatch { first, second } => write!(
                f,
                "sample coordinates: the two arrays have different lengths ({first} and {second})"
            ),
            Error::DegenerateDomain { axis, min, max } => write!(
                f,
                "bounds: the domain in {axis} runs from {min} to {max}; it needs a finite, positive extent"
            ),
            Error::Parse { format, position, message } => {
                write!(f, "{format} file, {position}: {message}")
            }
            Error::InvalidMesh(message) => write!(f, "mesh: {message}"),
            Error::InvalidArgument { argument, message } => write!(f, "{argument}: {message}"),
            Error::OutOfMemory { what, bytes } => write!(
                f,
                "{what}: {bytes} bytes of memory could not be had (wasm32 has at most 4 GiB); \
                 free what is not needed, or ask for less"
            ),
        }
    }
}

impl std::error::Error for Error {}

/// Checks that a parameter is a finite number greater than zero (`sigma`).
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            requirement: "a finite number > 0",
        })
    }
}

/// `n` zeros, or [`Error::OutOfMemory`] naming `what` when the memory cannot be had: for the
/// buffers whose size an input sets, so that a size too large is an error and not an abort.
pub(crate) fn zeros<T: Clone + Default>(n: usize, what: &'static str) -> Result<Vec<T>, Error> {
    let mut v = Vec::new();
    grow(&mut v, n, what)?;
    Ok(v)
}

/// Resizes `v` to `n` elements (new ones default), checking the memory first as [`zeros`].
pub(crate) fn grow<T: Clone + Default>(
    v: &mut Vec<T>,
    n: usize,
    what: &'static str,
) -> Result<(), Error> {
    reserve(v, n.saturating_sub(v.len()), what)?;
    v.resize(n, T::default());
    Ok(())
}

/// Reserves room for `n` more elements of `v`, or [`Error::OutOfMemory`] naming `what`.
pub(crate) fn reserve<T>(v: &mut Vec<T>, n: usize, what: &'static str) -> Result<(), Error> {
    v.try_reserve_exact(n).map_err(|_| Error::OutOfMemory {
        what,
        bytes: v
            .len()
            .saturating_add(n)
            .saturating_mul(core::mem::size_of::<T>()),
    })
}

/// A number as a message shows it: in exponent form when very small or large (Rust's plain
/// form writes 1e-160 with 160 digits).
pub(crate) struct Number(pub(crate) f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x != 0.0 && x.is_finite() && !(1e-4..1e9).contains(&x.abs()) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

/// Checks that a parameter is a finite number at least zero (`stretch`).
pub(crate) fn check_non_negative(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            requirement: "a finite number >= 0",
        })
    }
}
