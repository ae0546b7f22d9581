//! The output of grid evaluation: triangulated grids of samples, in flat arrays.

use crate::model::error::{grow, Error};
use glam::DVec3;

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
    /// samples, [`FourSamples::positions_normals`](crate::eval::normal_writer::FourSamples::positions_normals)).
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
    /// Makes room for `vertices` samples; an error, and nothing taken, if the memory is not
    /// there.
    pub(crate) fn resize(&mut self, vertices: usize) -> Result<(), Error> {
        let n = vertices.saturating_mul(3);
        grow(&mut self.positions, n, "the grid's positions")?;
        grow(&mut self.normals, n, "the grid's normals")?;
        self.pairs = 0;
        Ok(())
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
