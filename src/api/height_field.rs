//! The single-valued surface z = f(x, y) of the paper's eq. (11).

use crate::api::grid_mesh::{GridRows, Mesh};
use crate::api::surface::{check_samples, Surface};
use crate::model::{
    grid_layout, Error, LineArrays, LineSet, PlanarDomain, Sample, Smoothness, Topology,
};
use core::ops::Range;
use glam::{DVec2, DVec3};

/// A height field over 3-D lines: `f(x, y) = sum K_i z_i / sum K_i` with `q = (x, y)` in data
/// units and sigma in data units. It has flat spots along the lines at small sigma, as the
/// paper's Fig. 2b shows; the parametric [`Surface`] avoids them.
#[derive(Clone, Debug)]
pub struct HeightField {
    surface: Surface,
}

impl HeightField {
    /// A height field over the segments whose endpoints are `p0[i], p1[i]` (flat `x, y, z`
    /// arrays, as in the JS API).
    pub fn from_arrays(p0: &[f64], p1: &[f64], smoothness: Smoothness) -> Result<Self, Error> {
        // The identity domain: the parameters are x and y themselves.
        let identity = PlanarDomain {
            x_min: 0.0,
            x_max: 1.0,
            y_min: 0.0,
            y_max: 1.0,
        };
        let arrays = LineArrays {
            p0,
            p1,
            uv0: None,
            uv1: None,
        };
        let lines = LineSet::from_arrays(&arrays, Topology::Plane, Some(identity))?;
        Ok(HeightField {
            surface: Surface::new(lines, smoothness)?,
        })
    }

    /// The underlying surface in `(x, y)`; its z component is the height.
    pub fn surface(&self) -> &Surface {
        &self.surface
    }

    /// The underlying surface, to change sigma, stretch or the culling tolerance
    /// ([`Surface::set_smoothness`], [`Surface::set_tolerance`]).
    pub fn surface_mut(&mut self) -> &mut Surface {
        &mut self.surface
    }

    /// The height at `(x, y)`.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        self.surface.evaluate(DVec2::new(x, y)).position.z
    }

    /// Heights at the points `(x[k], y[k])`.
    pub fn evaluate_at(&self, x: &[f64], y: &[f64]) -> Result<Vec<f32>, Error> {
        check_samples(x, y, ("x", "y"))?;
        Ok(x.iter()
            .zip(y)
            .map(|(&x, &y)| self.height(x, y) as f32)
            .collect())
    }

    /// Heights on an `nx x ny` grid from `x_min` to `x_max` and `y_min` to `y_max`, both ends
    /// included; y outer, x inner: sample `(i, j)` is at index `j * nx + i`.
    pub fn evaluate_grid(
        &self,
        domain: PlanarDomain,
        nx: usize,
        ny: usize,
    ) -> Result<Vec<f32>, Error> {
        let mut out = vec![0.0; nx * ny];
        self.for_each_sample(domain, nx, ny, 0..ny, |k, _, _, sample| {
            out[k] = sample.position.z as f32
        })?;
        Ok(out)
    }

    /// The height field as a triangle mesh over the grid of [`HeightField::evaluate_grid`]:
    /// positions `(x, y, f(x, y))`, analytic normals `normalize(-df/dx, -df/dy, 1)` (always
    /// defined, pointing up), and the triangles of the plane (layout on [`Mesh`]).
    pub fn evaluate_mesh(&self, domain: PlanarDomain, nx: usize, ny: usize) -> Result<Mesh, Error> {
        let rows = self.evaluate_mesh_rows(domain, nx, ny, 0..ny)?;
        Ok(Mesh {
            positions: rows.positions,
            normals: rows.normals,
            pairs: rows.pairs,
            indices: grid_layout::triangles(nx, ny, Topology::Plane),
            nu: nx,
            nv: ny,
        })
    }

    /// Rows `rows` (y indices) of [`HeightField::evaluate_mesh`], for splitting across workers.
    pub fn evaluate_mesh_rows(
        &self,
        domain: PlanarDomain,
        nx: usize,
        ny: usize,
        rows: Range<usize>,
    ) -> Result<GridRows, Error> {
        let mut out = GridRows::default();
        self.evaluate_mesh_rows_into(domain, nx, ny, rows, &mut out)?;
        Ok(out)
    }

    /// [`HeightField::evaluate_mesh_rows`] into `out`, reusing its buffers (no allocation once
    /// they have held as many rows); on error `out` is left as it was.
    pub fn evaluate_mesh_rows_into(
        &self,
        domain: PlanarDomain,
        nx: usize,
        ny: usize,
        rows: Range<usize>,
        out: &mut GridRows,
    ) -> Result<(), Error> {
        let (domain, nx, ny) = validated(domain, nx, ny, &rows)?;
        out.resize(nx * rows.len())?;
        out.pairs = self.for_each_sample(domain, nx, ny, rows, |k, x, y, s| {
            let normal = DVec3::new(-s.du.z, -s.dv.z, 1.0).normalize();
            out.set(k, DVec3::new(x, y, s.position.z), normal);
        })?;
        Ok(())
    }

    /// Validates a grid and visits the samples of some of its rows: `visit(k, x, y, sample)`
    /// with `k` the sample's index among those rows (`(j - rows.start) * nx + i`). Returns the
    /// number of (sample, line) pairs summed.
    fn for_each_sample(
        &self,
        domain: PlanarDomain,
        nx: usize,
        ny: usize,
        rows: Range<usize>,
        mut visit: impl FnMut(usize, f64, f64, Sample),
    ) -> Result<u64, Error> {
        let (domain, nx, ny) = validated(domain, nx, ny, &rows)?;
        let x_at = |i| {
            domain.x_min + grid_layout::axis_value(i, nx, false) * (domain.x_max - domain.x_min)
        };
        let y_at = |j| {
            domain.y_min + grid_layout::axis_value(j, ny, false) * (domain.y_max - domain.y_min)
        };
        let start = rows.start;
        let stats = self.surface.for_each_grid_sample(
            (0..nx).map(x_at),
            (0..ny).map(y_at),
            rows,
            |i, j, sample| visit(j * nx + i, x_at(i), y_at(start + j), sample),
            None,
        );
        Ok(stats.pairs)
    }
}

/// The grid `nx x ny` over `domain` and its rows `rows`, checked.
fn validated(
    domain: PlanarDomain,
    nx: usize,
    ny: usize,
    rows: &Range<usize>,
) -> Result<(PlanarDomain, usize, usize), Error> {
    let domain = PlanarDomain::new(domain.x_min, domain.x_max, domain.y_min, domain.y_max)?;
    let nx = grid_layout::resolution("nx", nx as f64, false)?;
    let ny = grid_layout::resolution("ny", ny as f64, false)?;
    grid_layout::check_rows(rows, ny)?;
    Ok((domain, nx, ny))
}
