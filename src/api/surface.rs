//! The parametric surface F(u, v) over a line set: the crate's main entry point.

use crate::api::distance::DistanceReport;
use crate::api::grid_mesh::{GridRows, Mesh};
use crate::eval::cells::cells;
use crate::eval::culling;
use crate::eval::culling::Rect;
use crate::eval::normal_writer::{FourSamples, GridVisit};
use crate::eval::tile_export::TileExport;
use crate::eval::tiling::{Kernel, Stats};
use crate::eval::{flat, sphere};
use crate::model::bounding_box::{bounds2, bounds3};
use crate::model::error::{reserve, zeros};
use crate::model::lines::check_finite_at;
use crate::model::{grid_layout, Error, LineSet, Sample, Smoothness, Topology};
use core::mem::take;
use core::ops::Range;
use glam::{DVec2, DVec3};
use std::sync::Mutex;

/// A surface fitted to a line set at a smoothness, ready to evaluate.
///
/// ```
/// use raglines::{Line, LineSet, Smoothness, Surface, Topology};
/// use glam::{DVec2, DVec3};
/// let line = Line {
///     p0: DVec3::new(0.0, 0.0, 0.0), p1: DVec3::new(1.0, 0.0, 2.0),
///     uv0: DVec2::new(0.0, 0.5), uv1: DVec2::new(1.0, 0.5),
/// };
/// let lines = LineSet::new(vec![line], Topology::Plane).unwrap();
/// let surface = Surface::new(lines, Smoothness::new(0.1).unwrap()).unwrap();
/// // A single line gives its own linear extension everywhere.
/// let p = surface.evaluate(DVec2::new(0.25, 0.9)).position;
/// assert!((p - DVec3::new(0.25, 0.0, 0.5)).length() < 1e-12);
/// let mesh = surface.evaluate_grid(16, 16).unwrap();
/// assert_eq!(mesh.positions.len(), 3 * 16 * 16);
/// ```
#[derive(Debug)]
pub struct Surface {
    lines: LineSet,
    smoothness: Smoothness,
    tolerance: f64,
    kernel: Kernel,
    prepared: Evaluator,
    /// Buffers grid evaluation reuses, so that evaluating again allocates only the output.
    scratch: Mutex<Buffers>,
}

/// The prepared lines, for the flat domains or for the sphere.
#[derive(Clone, Debug)]
enum Evaluator {
    Flat(flat::Prepared),
    Sphere(sphere::Prepared),
}

impl Evaluator {
    fn new(lines: &LineSet, smoothness: Smoothness) -> Result<Self, Error> {
        Ok(match lines.topology() {
            Topology::Sphere => Evaluator::Sphere(sphere::Prepared::new(lines, smoothness)?),
            _ => Evaluator::Flat(flat::Prepared::new(lines, smoothness)?),
        })
    }
}

#[derive(Debug, Default)]
struct Buffers {
    flat: flat::Scratch,
    sphere: sphere::Scratch,
}

/// The relative weight grid evaluation may drop by culling, unless told otherwise: far below
/// what SPEC.md's 1e-5 position tolerance can see.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// `smoothness` if it suits `lines`: see `Smoothness::checked_for`.
fn checked(lines: &LineSet, smoothness: Smoothness) -> Result<Smoothness, Error> {
    let (lo, hi) = bounds2(lines.lines().iter().flat_map(|l| [l.uv0, l.uv1]));
    let topology = lines.topology();
    // The sphere sums no images: only the cylinder and the torus have a bound.
    let periodic = matches!(topology, Topology::Cylinder | Topology::Torus);
    let longest = lines
        .geometry()
        .iter()
        .map(|g| g.length)
        .fold(0.0, f64::max);
    smoothness.checked_for((hi - lo).max_element(), periodic, longest)
}

impl Surface {
    /// Prepares the surface; fails only if `smoothness` is invalid or out of the range that
    /// suits these lines: sigma from 1e-6 to 1e6 times the larger side of their parameters'
    /// box (and at least 1e-15), at most [`MAX_PERIODIC_SIGMA`](crate::MAX_PERIODIC_SIGMA)
    /// on a cylinder or torus, which also bounds stretch there.
    pub fn new(lines: LineSet, smoothness: Smoothness) -> Result<Self, Error> {
        let smoothness = checked(&lines, smoothness)?;
        let prepared = Evaluator::new(&lines, smoothness)?;
        Ok(Surface {
            lines,
            smoothness,
            tolerance: DEFAULT_TOLERANCE,
            kernel: Kernel::Auto,
            prepared,
            scratch: Mutex::default(),
        })
    }

    /// The relative weight that grid evaluation may drop by culling lines that cannot matter
    /// on a tile (default [`DEFAULT_TOLERANCE`]); 0 sums every line at every sample.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Sets the culling tolerance: a finite number from 0 to below 1. On error nothing changes.
    pub fn set_tolerance(&mut self, tolerance: f64) -> Result<(), Error> {
        if tolerance.is_finite() && (0.0..1.0).contains(&tolerance) {
            self.tolerance = tolerance;
            Ok(())
        } else {
            Err(Error::InvalidParameter {
                name: "tolerance",
                value: tolerance,
                requirement: "a finite number from 0 to below 1",
            })
        }
    }

    /// Which kernel grid tiles use: [`Kernel::Auto`] (the default) or float64 everywhere, for
    /// comparisons.
    #[cfg(test)]
    pub(crate) fn set_kernel(&mut self, kernel: Kernel) {
        self.kernel = kernel;
    }

    /// The lines.
    pub fn lines(&self) -> &LineSet {
        &self.lines
    }

    /// The current smoothness.
    pub fn smoothness(&self) -> Smoothness {
        self.smoothness
    }

    /// Changes sigma and stretch. O(N); the lines are neither copied nor re-validated.
    /// On error nothing changes.
    pub fn set_smoothness(&mut self, smoothness: Smoothness) -> Result<(), Error> {
        let smoothness = checked(&self.lines, smoothness)?;
        self.prepared = Evaluator::new(&self.lines, smoothness)?;
        self.smoothness = smoothness;
        Ok(())
    }

    /// The surface and its analytic derivatives at parameter point `q` (on the sphere, the
    /// derivatives along its unit tangents: see [`sphere_point`](crate::sphere_point)).
    pub fn evaluate(&self, q: DVec2) -> Sample {
        match &self.prepared {
            Evaluator::Flat(prepared) => prepared.evaluate(q),
            Evaluator::Sphere(sphere) => sphere.evaluate(q),
        }
    }

    /// Positions at the parameter points `(u[k], v[k])`: `x, y, z` per point. Nearby points
    /// are culled together, with this surface's tolerance.
    pub fn evaluate_at(&self, u: &[f64], v: &[f64]) -> Result<Vec<f32>, Error> {
        check_samples(u, v, ("u", "v"))?;
        let mut points = Vec::new();
        reserve(&mut points, u.len(), "the points")?;
        points.extend(u.iter().zip(v).map(|(&u, &v)| DVec2::new(u, v)));
        let mut out = zeros(3 * u.len(), "the positions")?;
        self.for_each_point(&points, |k, sample| {
            out[3 * k..3 * k + 3].copy_from_slice(&sample.position.as_vec3().to_array())
        })?;
        Ok(out)
    }

    /// How far the surface is from data points `points` whose parameters are `uv` (a mesh's
    /// vertices and the parametrization the lines came from): see [`DistanceReport`].
    /// Fails when the arrays differ in length, are empty, or hold a value that is not finite.
    pub fn distance_to_points(
        &self,
        points: &[DVec3],
        uv: &[DVec2],
    ) -> Result<DistanceReport, Error> {
        if points.len() != uv.len() {
            return Err(Error::SampleMismatch {
                first: points.len(),
                second: uv.len(),
            });
        }
        if points.is_empty() {
            return Err(Error::InvalidArgument {
                argument: "points",
                message: "no points to measure".into(),
            });
        }
        for (k, (p, q)) in points.iter().zip(uv).enumerate() {
            check_finite_at("points", &p.to_array(), 3 * k)?;
            check_finite_at("uv", &q.to_array(), 2 * k)?;
        }
        let (mut sum, mut max, mut max_vertex) = (0.0, 0.0, 0);
        self.for_each_point(uv, |k, sample| {
            let d = (sample.position - points[k]).length();
            sum += d * d;
            if d > max {
                (max, max_vertex) = (d, k);
            }
        })?;
        let (lo, hi) = bounds3(points.iter().copied());
        Ok(DistanceReport {
            rms: (sum / points.len() as f64).sqrt(),
            max,
            max_vertex,
            diagonal: (hi - lo).length(),
            count: points.len(),
        })
    }

    /// Evaluates scattered parameter points, calling `visit(k, sample)` for point `k`: cell by
    /// cell, each cell culling the lines once with this surface's tolerance.
    /// [`Error::OutOfMemory`] if the memory for grouping the points cannot be had.
    fn for_each_point(
        &self,
        points: &[DVec2],
        mut visit: impl FnMut(usize, Sample),
    ) -> Result<(), Error> {
        let mut guard = self.scratch.try_lock();
        let mut fresh = Buffers::default();
        let buffers = match guard.as_deref_mut() {
            Ok(buffers) => buffers,
            Err(_) => &mut fresh,
        };
        match &self.prepared {
            Evaluator::Sphere(sphere) => {
                sphere.for_each_point(&mut buffers.sphere, points, self.tolerance, visit)?;
            }
            Evaluator::Flat(prepared) if self.tolerance <= 0.0 => {
                for (k, &q) in points.iter().enumerate() {
                    visit(k, prepared.evaluate(q));
                }
            }
            Evaluator::Flat(prepared) => {
                let topology = prepared.topology();
                let slack = culling::slack(
                    prepared.len(),
                    self.tolerance,
                    topology,
                    prepared.max_sigma_along(),
                );
                let mut all = Vec::new();
                reserve(&mut all, prepared.len(), "the culling lists")?;
                all.extend(0..prepared.len() as u32);
                let (mut bounds, mut run_kept, mut kept) = (Vec::new(), Vec::new(), Vec::new());
                let cells = cells(points, topology)?;
                let lines = prepared.cull_lines();
                // The rectangle holding some points (periodic axes wrapped).
                let rect_of = |members: &[u32]| {
                    let (lo, hi) = bounds2(
                        members
                            .iter()
                            .map(|&k| topology.wrap_point(points[k as usize])),
                    );
                    Rect::spanning(lo, hi)
                };
                // Two levels: a run of cells culls all lines, then each cell culls the run's
                // survivors (bounds over a rectangle hold over any rectangle inside it).
                for (span, run) in cells.runs() {
                    let rect = rect_of(&cells.order[span]);
                    culling::cull(
                        topology,
                        lines,
                        &all,
                        &rect,
                        slack,
                        &mut bounds,
                        &mut run_kept,
                    );
                    for cell in run {
                        let members = &cells.order[cell];
                        let rect = rect_of(members);
                        culling::cull(
                            topology,
                            lines,
                            &run_kept,
                            &rect,
                            slack,
                            &mut bounds,
                            &mut kept,
                        );
                        for &k in members {
                            visit(
                                k as usize,
                                prepared.evaluate_subset(points[k as usize], &kept),
                            );
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// The surface on an `nu x nv` grid over the unit parameter square, with analytic normals
    /// and triangles (layout on [`Mesh`]). Resolutions run from 2 (3 on periodic axes) to
    /// [`grid_layout::MAX_RESOLUTION`].
    pub fn evaluate_grid(&self, nu: usize, nv: usize) -> Result<Mesh, Error> {
        let rows = self.evaluate_rows(nu, nv, 0..nv)?;
        let topology = self.lines.topology();
        Ok(Mesh {
            positions: rows.positions,
            normals: rows.normals,
            pairs: rows.pairs,
            indices: grid_layout::triangles(nu, nv, topology),
            nu,
            nv,
        })
    }

    /// Rows `rows` (v indices) of the `nu x nv` grid of [`Surface::evaluate_grid`]: the piece a
    /// worker computes when a grid is split by rows. Row `j` starts at vertex
    /// `(j - rows.start) * nu` of the result. Bands that start at multiples of
    /// [`TILE`](crate::grid::BAND_ROWS) give exactly the values of the whole grid.
    pub fn evaluate_rows(
        &self,
        nu: usize,
        nv: usize,
        rows: Range<usize>,
    ) -> Result<GridRows, Error> {
        let mut out = GridRows::default();
        self.evaluate_rows_into(nu, nv, rows, &mut out)?;
        Ok(out)
    }

    /// [`Surface::evaluate_rows`] into `out`, reusing its buffers: no allocation once they
    /// have held as many rows (what a slider dragged over one grid wants). On error `out` is
    /// left as it was.
    pub fn evaluate_rows_into(
        &self,
        nu: usize,
        nv: usize,
        rows: Range<usize>,
        out: &mut GridRows,
    ) -> Result<(), Error> {
        let topology = self.lines.topology();
        let nu = grid_layout::resolution("nu", nu as f64, topology.periodic_u())?;
        let nv = grid_layout::resolution("nv", nv as f64, topology.periodic_v())?;
        grid_layout::check_rows(&rows, nv)?;
        out.resize(nu * rows.len())?;
        let us = grid_layout::axis(nu, topology.periodic_u());
        let vs = grid_layout::axis(nv, topology.periodic_v());
        let stats = self.for_each_grid_sample(us, vs, rows, RowsWriter { out, nu }, None);
        out.pairs = stats.pairs;
        Ok(())
    }

    /// Rows `rows` of the `nu x nv` grid of [`Surface::evaluate_rows`] into `out`, except the
    /// tiles the float32 kernel takes, which go to `export` as records (as far as each of its
    /// arrays stays within `limit_bytes`) for another processor to sum, their vertices counted
    /// from `rows.start` as in `out`, whose vertices of them are left as they were. What the
    /// evaluation did is returned; on error `out` and `export` are left as they were. (Used by
    /// the wasm bindings and the tests.)
    #[cfg_attr(not(any(test, target_arch = "wasm32")), allow(dead_code))]
    pub(crate) fn export_rows(
        &self,
        (nu, nv, rows): (usize, usize, Range<usize>),
        out: &mut GridRows,
        export: &mut TileExport,
        limit_bytes: usize,
    ) -> Result<Stats, Error> {
        let topology = self.lines.topology();
        let nu = grid_layout::resolution("nu", nu as f64, topology.periodic_u())?;
        let nv = grid_layout::resolution("nv", nv as f64, topology.periodic_v())?;
        grid_layout::check_rows(&rows, nv)?;
        out.resize(nu * rows.len())?;
        export.begin(limit_bytes);
        let us = grid_layout::axis(nu, topology.periodic_u());
        let vs = grid_layout::axis(nv, topology.periodic_v());
        let writer = RowsWriter { out, nu };
        let stats = self.for_each_grid_sample(us, vs, rows, writer, Some(export));
        out.pairs = stats.pairs + export.pairs;
        Ok(stats)
    }

    /// The table of lines the terms of [`Surface::export_rows`] refer to, at this smoothness,
    /// into `out` (layout in [`crate::eval::tile_export`]); [`Error::OutOfMemory`], and `out`
    /// empty, if its memory cannot be had.
    #[cfg_attr(not(any(test, target_arch = "wasm32")), allow(dead_code))]
    pub(crate) fn export_line_table(&self, out: &mut Vec<u32>) -> Result<(), Error> {
        use crate::eval::tile_export::{FLAT_LINE_WORDS, SPHERE_LINE_WORDS};
        let words = match &self.prepared {
            Evaluator::Flat(_) => FLAT_LINE_WORDS,
            Evaluator::Sphere(_) => SPHERE_LINE_WORDS,
        };
        out.clear();
        reserve(
            out,
            self.lines.len().saturating_mul(words),
            "the GPU's table of lines",
        )?;
        match &self.prepared {
            Evaluator::Flat(prepared) => prepared.line_table(out),
            Evaluator::Sphere(prepared) => prepared.line_table(out),
        }
        Ok(())
    }

    /// Evaluates the grid `us x vs[rows]` tile by tile, with this surface's tolerance and
    /// kernel and its reused buffers, giving `visit` sample `(i, j)` (`j` counted from
    /// `rows.start`); with `export`, the float32 tiles go there instead, as far as it has
    /// room.
    pub(crate) fn for_each_grid_sample(
        &self,
        us: impl Iterator<Item = f64>,
        vs: impl Iterator<Item = f64>,
        rows: Range<usize>,
        mut visit: impl GridVisit,
        export: Option<&mut TileExport>,
    ) -> Stats {
        let evaluate = move |buffers: &mut Buffers| {
            let (mut axis_u, mut axis_v) = take(&mut buffers.flat.axes);
            axis_u.clear();
            axis_u.extend(us);
            axis_v.clear();
            axis_v.extend(vs);
            let band = &axis_v[rows];
            let (tolerance, kernel) = (self.tolerance, self.kernel);
            let stats = match &self.prepared {
                Evaluator::Flat(prepared) => flat::for_each_sample_with(
                    &mut buffers.flat,
                    prepared,
                    &axis_u,
                    band,
                    tolerance,
                    kernel,
                    visit,
                    export,
                ),
                Evaluator::Sphere(sphere) => sphere.for_each_sample(
                    &mut buffers.sphere,
                    &axis_u,
                    band,
                    tolerance,
                    kernel,
                    |i, j, s| visit.sample(i, j, s),
                    export,
                ),
            };
            buffers.flat.axes = (axis_u, axis_v);
            stats
        };
        // Buffers in use elsewhere (another thread evaluating the same surface): fresh ones.
        match self.scratch.try_lock() {
            Ok(mut buffers) => evaluate(&mut buffers),
            Err(_) => evaluate(&mut Buffers::default()),
        }
    }
}

/// Writes a grid's samples into rows of a mesh; four at a time, it forms the float32 kernel's
/// normals in its vector lanes.
struct RowsWriter<'a> {
    out: &'a mut GridRows,
    nu: usize,
}

impl GridVisit for RowsWriter<'_> {
    fn sample(&mut self, i: usize, j: usize, sample: Sample) {
        self.out
            .set(j * self.nu + i, sample.position, sample.normal());
    }

    #[inline(always)]
    fn four(&mut self, at: &[(usize, usize)], samples: &FourSamples) {
        for (&(i, j), (position, normal)) in at.iter().zip(samples.positions_normals()) {
            self.out.set_f32(j * self.nu + i, position, normal);
        }
    }
}

impl Clone for Surface {
    fn clone(&self) -> Self {
        Surface {
            lines: self.lines.clone(),
            smoothness: self.smoothness,
            tolerance: self.tolerance,
            kernel: self.kernel,
            prepared: self.prepared.clone(),
            scratch: Mutex::default(),
        }
    }
}

/// Checks two coordinate arrays of sample points: equal lengths, finite values.
pub(crate) fn check_samples(
    first: &[f64],
    second: &[f64],
    names: (&'static str, &'static str),
) -> Result<(), Error> {
    if first.len() != second.len() {
        return Err(Error::SampleMismatch {
            first: first.len(),
            second: second.len(),
        });
    }
    check_finite_at(names.0, first, 0)?;
    check_finite_at(names.1, second, 0)?;
    Ok(())
}
