//! Where the samples of a grid sit and how they are joined into triangles: resolutions,
//! axes (periodic axes wrapped, with no duplicated seam), and the triangle indices.

use crate::model::error::Error;
use crate::model::topology::Topology;
use core::ops::Range;

/// The largest resolution per axis that grids accept.
pub const MAX_RESOLUTION: usize = 4096;
/// Checks a range of rows of a grid with `n` rows: `start <= end <= n`.
pub fn check_rows(rows: &Range<usize>, n: usize) -> Result<(), Error> {
    if rows.start <= rows.end && rows.end <= n {
        Ok(())
    } else {
        Err(Error::Rows {
            start: rows.start,
            end: rows.end,
            rows: n,
        })
    }
}

/// Checks a resolution: an integer from 2 (3 on a periodic axis, where 2 samples would make
/// each quad twice) to [`MAX_RESOLUTION`].
pub fn resolution(argument: &'static str, value: f64, periodic: bool) -> Result<usize, Error> {
    let min = if periodic { 3 } else { 2 };
    if value.fract() == 0.0 && value >= min as f64 && value <= MAX_RESOLUTION as f64 {
        Ok(value as usize)
    } else {
        Err(Error::Resolution {
            argument,
            value,
            min,
            max: MAX_RESOLUTION,
        })
    }
}

/// The sample coordinates along one axis of the unit domain: `i / (n - 1)` on an open axis
/// (both ends included), `i / n` on a periodic one.
pub fn axis(n: usize, periodic: bool) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |i| axis_value(i, n, periodic))
}

/// Sample `i` of [`axis`]`(n, periodic)`; `n` at least 2 (1 on a periodic axis).
pub fn axis_value(i: usize, n: usize, periodic: bool) -> f64 {
    let steps = if periodic { n } else { n - 1 } as f64;
    i as f64 / steps
}

/// Triangle indices of an `nu x nv` grid on `topology`, as documented on [`Mesh`].
pub fn triangles(nu: usize, nv: usize, topology: Topology) -> Vec<u32> {
    let quads_u = if topology.periodic_u() { nu } else { nu - 1 };
    let quads_v = if topology.periodic_v() { nv } else { nv - 1 };
    let mut indices = vec![0; quads_u * quads_v * 6];
    // The next row or column, wrapped on periodic axes (no division per index).
    let next = |k: usize, n: usize| if k + 1 == n { 0 } else { k + 1 };
    for (j, row) in indices.chunks_exact_mut(quads_u * 6).enumerate() {
        let (this, above) = ((j * nu) as u32, (next(j, nv) * nu) as u32);
        for (i, quad) in row.chunks_exact_mut(6).enumerate() {
            let (left, right) = (i as u32, next(i, nu) as u32);
            let (a, b, c, d) = (this + left, this + right, above + right, above + left);
            quad.copy_from_slice(&[a, b, c, a, c, d]);
        }
    }
    indices
}

#[cfg(test)]
mod tests {
    use super::resolution;

    tests! {
        fn resolutions_given_as_numbers_are_checked() {
            let message = |value, periodic| resolution("nu", value, periodic).unwrap_err().to_string();
            for word in ["nu", "integer", "2.5"] {
                assert!(message(2.5, false).contains(word), "{} lacks {word}", message(2.5, false));
            }
            assert!(message(2.0, true).contains("from 3"), "{}", message(2.0, true));
        }
    }
}
