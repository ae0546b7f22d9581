//! Regular grids of parameter samples and their triangles, with periodic axes wrapped.

use crate::{Error, Topology};
use core::ops::Range;
use glam::DVec3;

/// The largest resolution per axis that grids accept.
pub const MAX_RESOLUTION: usize = 4096;

/// A triangulated grid of surface samples, in flat arrays.
///
/// Layout: sample `(i, j)` (u index `i`, v index `j`) is vertex `j * nu + i` (row-major, v
/// outer). `positions` and `normals` hold `x, y, z` per vertex; `indices` holds three vertex
/// indices per triangle, two triangles per quad, counter-clockwise seen from the side the
/// normal points to. On a periodic axis the last column (row) connects back to the first, with
/// no duplicated seam vertices.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// `3 * nu * nv` coordinates.
    pub positions: Vec<f32>,
    /// `3 * nu * nv` unit normal components; `(0, 0, 0)` where the normal is undefined (see
    /// [`Sample::normal`](crate::Sample::normal); where the float32 kernel finished the
    /// samples, [`FourSamples::positions_normals`](crate::visit::FourSamples::positions_normals)).
    pub normals: Vec<f32>,
    /// Triangle vertex indices, 3 per triangle.
    pub indices: Vec<u32>,
    /// Samples along u.
    pub nu: usize,
    /// Samples along v.
    pub nv: usize,
    /// How many (sample, line) pairs the evaluation summed: a measure of the work culling left.
    pub pairs: u64,
}

/// Positions and normals of some rows of a grid, laid out as in [`Mesh`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GridRows {
    /// `x, y, z` per vertex.
    pub positions: Vec<f32>,
    /// Unit normal per vertex, `(0, 0, 0)` where undefined.
    pub normals: Vec<f32>,
    /// How many (sample, line) pairs the evaluation summed.
    pub pairs: u64,
}

impl GridRows {
    /// Room for `vertices` vertices. What the buffers held stays (an evaluation writes every
    /// vertex), so a reused buffer of the same size is neither allocated nor cleared again.
    pub(crate) fn resize(&mut self, vertices: usize) {
        self.positions.resize(3 * vertices, 0.0);
        self.normals.resize(3 * vertices, 0.0);
        self.pairs = 0;
    }

    pub(crate) fn set(&mut self, vertex: usize, position: DVec3, normal: DVec3) {
        self.set_f32(
            vertex,
            position.as_vec3().to_array(),
            normal.as_vec3().to_array(),
        );
    }

    pub(crate) fn set_f32(&mut self, vertex: usize, position: [f32; 3], normal: [f32; 3]) {
        let k = 3 * vertex;
        self.positions[k..k + 3].copy_from_slice(&position);
        self.normals[k..k + 3].copy_from_slice(&normal);
    }
}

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
