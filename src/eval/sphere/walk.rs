//! Sphere grids and scattered points evaluated tile by tile, in balls of 3-D space, each tile
//! summing only the lines that can matter on it.

use super::line::Prepared;
use super::tile::TileTerms;
use crate::eval::cells::cells;
use crate::eval::culling::cull_with;
use crate::eval::online_sums::OnlineSums;
use crate::eval::tile_export::TileExport;
use crate::eval::tiling::{squares, Kernel, Stats, TILE};
use crate::model::{sphere_point, sphere_tangents, Error, Sample, Topology};
use core::mem::take;
use core::ops::Range;
use glam::{DVec2, DVec3};

/// Samples per side of the tiles grid evaluation culls for.
pub const SPHERE_TILE: usize = 4;

// Workers cut grids into bands at multiples of the plane's tile rows (`gridTileRows`): those
// must be whole sphere tiles too.
const _: () = assert!(TILE % SPHERE_TILE == 0);

/// Samples per side of the quads a tile is split into when float32 cannot take it whole.
const SPHERE_QUAD: usize = 2;

/// Samples per side of the blocks whose tiles are culled in one run: 4 tiles.
const SPHERE_BLOCK: usize = 8;

/// Samples per side of the super-blocks that cull all lines for their blocks: 16 blocks.
const SPHERE_SUPER: usize = 32;

/// Buffers grid evaluation on the sphere reuses.
#[derive(Debug, Default)]
pub struct Scratch {
    bounds: Vec<f64>,
    super_kept: Vec<u32>,
    run_kept: Vec<u32>,
    kept: Vec<u32>,
    quad_kept: Vec<u32>,
    /// Sample points and their tangents.
    points: Vec<(DVec3, [DVec3; 2])>,
    /// Ranges of `points` culled together, ...
    quads: Vec<Range<usize>>,
    /// ... after the tiles that hold them (ranges of `quads`, their points contiguous) ...
    tiles: Vec<Range<usize>>,
    /// ... after the runs of tiles culled together (ranges of `tiles`) ...
    runs: Vec<Range<usize>>,
    /// ... after the super-runs that cull all lines first (ranges of `runs`).
    supers: Vec<Range<usize>>,
    balls: Vec<Ball>,
    run_balls: Vec<Ball>,
    /// The grid indices of `points`.
    at: Vec<(usize, usize)>,
    /// `0..N`.
    all: Vec<u32>,
    terms: TileTerms,
}

/// A ball of 3-D space holding some sample points.
#[derive(Clone, Copy, Debug)]
struct Ball {
    center: DVec3,
    radius: f64,
}

impl Ball {
    /// Around points: centred on their mean.
    fn around(points: &[(DVec3, [DVec3; 2])]) -> Ball {
        let center = points.iter().map(|p| p.0).sum::<DVec3>() / points.len() as f64;
        let radius = points
            .iter()
            .map(|p| (p.0 - center).length())
            .fold(0.0, f64::max);
        Ball { center, radius }
    }

    /// A ball holding each of `balls` entirely (so its bounds are never tighter).
    fn holding(balls: &[Ball]) -> Ball {
        let center = balls.iter().map(|b| b.center).sum::<DVec3>() / balls.len() as f64;
        let radius = balls
            .iter()
            .map(|b| (b.center - center).length() + b.radius)
            .fold(0.0, f64::max);
        Ball { center, radius }
    }
}

impl Prepared {
    /// The GPU's table of lines for [`TileExport`]'s terms, into `out`.
    pub(crate) fn line_table(&self, out: &mut Vec<u32>) {
        super::tile::line_table(&self.lines, out);
    }

    /// Evaluates the grid `us x vs` (longitudes and latitudes) tile by tile, each tile of
    /// [`SPHERE_TILE`]² samples summing only the lines whose weight can reach `tolerance` of
    /// the best line's there (0: every line), and calls `visit(i, j, sample)`. Tiles take the
    /// float32 kernel ([`super::tile`]) where it is exact enough, unless `kernel` says
    /// float64 or `tolerance` is 0. Returns the pairs summed and the tiles of each kernel.
    /// Tiles start at row 0 of `vs` and a tile keeps the same lines, in the same order,
    /// whatever else is evaluated, so bands cut at multiples of [`SPHERE_TILE`] rows give
    /// exactly the values of the whole grid. With `export`, the tiles the float32 kernel
    /// takes are written there (as vertices `j us.len() + i`) instead, as far as it has room,
    /// and `visit` gets only the others.
    #[allow(clippy::too_many_arguments)]
    pub fn for_each_sample(
        &self,
        scratch: &mut Scratch,
        us: &[f64],
        vs: &[f64],
        tolerance: f64,
        kernel: Kernel,
        mut visit: impl FnMut(usize, usize, Sample),
        mut export: Option<&mut TileExport>,
    ) -> Stats {
        let slack = self.slack(tolerance);
        // The exact sum (tolerance 0) stays in float64.
        let float32 = kernel == Kernel::Auto && tolerance > 0.0;
        let mut stats = Stats::default();
        let mut at = take(&mut scratch.at);
        // Super-block by super-block, each block's tiles one run of the culling (see
        // `evaluate_groups`), a tile's points quad by quad.
        for (super_u, super_v) in squares(0..us.len(), 0..vs.len(), SPHERE_SUPER) {
            scratch.points.clear();
            scratch.quads.clear();
            scratch.tiles.clear();
            scratch.runs.clear();
            at.clear();
            for (block_u, block_v) in squares(super_u, super_v, SPHERE_BLOCK) {
                let first_tile = scratch.tiles.len();
                for (tile_u, tile_v) in squares(block_u, block_v, SPHERE_TILE) {
                    let first_quad = scratch.quads.len();
                    for (cols, rows) in squares(tile_u, tile_v, SPHERE_QUAD) {
                        let start = scratch.points.len();
                        for (j, &v) in rows.clone().zip(&vs[rows]) {
                            for (i, &u) in cols.clone().zip(&us[cols.clone()]) {
                                let uv = DVec2::new(u, v);
                                scratch.points.push((sphere_point(uv), sphere_tangents(uv)));
                                at.push((i, j));
                            }
                        }
                        scratch.quads.push(start..scratch.points.len());
                    }
                    scratch.tiles.push(first_quad..scratch.quads.len());
                }
                scratch.runs.push(first_tile..scratch.tiles.len());
            }
            scratch.supers.clear();
            scratch.supers.push(0..scratch.runs.len());
            let exporting = export.as_deref_mut().map(|export| Exporting {
                export,
                at: &at,
                nu: us.len(),
            });
            let visit = |k: usize, sample| {
                let (i, j) = at[k];
                visit(i, j, sample)
            };
            let block = self.evaluate_groups(scratch, slack, float32, visit, exporting);
            stats += block;
        }
        scratch.at = at;
        stats
    }

    /// Evaluates scattered points `uv`, nearby ones culled together, with `tolerance` as in
    /// [`Prepared::for_each_sample`]; calls `visit(k, sample)` for point `k`. Returns the
    /// pairs summed, or [`Error::OutOfMemory`] if the points cannot be grouped.
    pub(crate) fn for_each_point(
        &self,
        scratch: &mut Scratch,
        uv: &[DVec2],
        tolerance: f64,
        mut visit: impl FnMut(usize, Sample),
    ) -> Result<u64, Error> {
        let slack = self.slack(tolerance);
        let cells = cells(uv, Topology::Sphere)?;
        scratch.points.clear();
        scratch.points.extend(cells.order.iter().map(|&k| {
            let q = uv[k as usize];
            (sphere_point(q), sphere_tangents(q))
        }));
        // A cell is a tile of one quad.
        scratch.quads.clear();
        scratch
            .quads
            .extend(cells.starts.windows(2).map(|w| w[0]..w[1]));
        scratch.tiles.clear();
        scratch
            .tiles
            .extend((0..scratch.quads.len()).map(|q| q..q + 1));
        scratch.runs.clear();
        scratch
            .runs
            .extend(cells.runs.windows(2).map(|w| w[0]..w[1]));
        scratch.supers.clear();
        scratch
            .supers
            .extend((0..scratch.runs.len()).map(|r| r..r + 1));
        Ok(self
            .evaluate_groups(
                scratch,
                slack,
                false,
                |k, sample| visit(cells.order[k] as usize, sample),
                None,
            )
            .pairs)
    }

    /// `ln(N / tolerance)`, or infinity (keep every line) for tolerance 0.
    fn slack(&self, tolerance: f64) -> f64 {
        if tolerance > 0.0 {
            (self.lines.len() as f64 / tolerance).ln()
        } else {
            f64::INFINITY
        }
    }

    /// Evaluates `scratch.points` tile by tile (`scratch.tiles`) and calls `visit(k, sample)`
    /// for point `k`; returns the pairs summed and how. With `float32`, a tile takes the
    /// float32 kernel ([`super::tile`]) where it is exact enough, else each of its
    /// quads does, culled apart, else float64.
    ///
    /// Culling: each super-run (`scratch.supers`) culls all lines against a ball holding the
    /// balls of its runs, each run of tiles (`scratch.runs`) the super-run's survivors
    /// against a ball holding the balls of its tiles, then each tile the run's survivors
    /// against its own ball (and a quad the tile's survivors against its own). The bounds of
    /// a ball are never tighter than those of a ball it holds, so every line a tile would keep
    /// from all lines, and its best line, survive the levels above: a tile keeps the same
    /// lines whatever runs hold it.
    fn evaluate_groups(
        &self,
        scratch: &mut Scratch,
        slack: f64,
        float32: bool,
        mut visit: impl FnMut(usize, Sample),
        mut export: Option<Exporting<'_>>,
    ) -> Stats {
        let mut stats = Stats::default();
        let Scratch {
            bounds,
            super_kept,
            run_kept,
            kept,
            quad_kept,
            points,
            quads,
            tiles,
            runs,
            supers,
            balls,
            run_balls,
            all,
            terms,
            at: _,
        } = scratch;
        if all.len() != self.lines.len() {
            all.clear();
            all.extend(0..self.lines.len() as u32);
        }
        let points_of = |tile: &Range<usize>| quads[tile.start].start..quads[tile.end - 1].end;
        let tile_ball = |tile: &Range<usize>| Ball::around(&points[points_of(tile)]);
        for super_run in supers.iter().map(|r| &runs[r.clone()]) {
            // The balls of the super-run's tiles (contiguous), of its runs, and of it.
            let first = super_run[0].start;
            let last = super_run[super_run.len() - 1].end;
            balls.clear();
            balls.extend(tiles[first..last].iter().map(tile_ball));
            let of_run = |run: &Range<usize>| run.start - first..run.end - first;
            run_balls.clear();
            run_balls.extend(super_run.iter().map(|r| Ball::holding(&balls[of_run(r)])));
            self.cull(all, Ball::holding(run_balls), slack, bounds, super_kept);
            for (run, run_ball) in super_run.iter().zip(run_balls.iter()) {
                if super_run.len() == 1 {
                    // The same ball: the same lines.
                    run_kept.clone_from(super_kept);
                } else {
                    self.cull(super_kept, *run_ball, slack, bounds, run_kept);
                }
                for (tile, ball) in tiles[run.clone()].iter().zip(&balls[of_run(run)]) {
                    let best = self.cull(run_kept, *ball, slack, bounds, kept);
                    let span = points_of(tile);
                    if float32 && terms.build(&self.lines, kept, (ball.center, ball.radius), best) {
                        float32_set(terms, points, span, &mut stats, &mut visit, &mut export);
                    } else if tile.len() == 1 {
                        self.float64_set(points, span, kept, &mut stats, &mut visit);
                    } else {
                        // Quad by quad, each culling the tile's lines while it builds.
                        for quad in quads[tile.clone()].iter().cloned() {
                            let ball = Ball::around(&points[quad.clone()]);
                            let at = (ball.center, ball.radius);
                            if float32 && terms.build_culling(&self.lines, kept, at, slack) {
                                float32_set(
                                    terms,
                                    points,
                                    quad,
                                    &mut stats,
                                    &mut visit,
                                    &mut export,
                                );
                            } else {
                                self.cull(kept, ball, slack, bounds, quad_kept);
                                self.float64_set(points, quad, quad_kept, &mut stats, &mut visit);
                            }
                        }
                    }
                }
            }
        }
        stats
    }

    /// Evaluates the points `range` of `points` in float64 on the lines `kept`.
    fn float64_set(
        &self,
        points: &[(DVec3, [DVec3; 2])],
        range: Range<usize>,
        kept: &[u32],
        stats: &mut Stats,
        visit: &mut impl FnMut(usize, Sample),
    ) {
        stats.tiles_f64 += 1;
        stats.pairs += (range.len() * kept.len()) as u64;
        for k in range {
            let (s, frame) = &points[k];
            let mut sums = OnlineSums::default();
            for &line in kept {
                sums.add(&self.lines[line as usize].term(*s, frame));
            }
            visit(k, sums.finish());
        }
    }

    /// Keeps in `kept` the lines of `candidates` that can matter on `ball`: a line goes when
    /// its lower bound exceeds the best upper bound by more than `slack` (`ln(N /
    /// tolerance)`), so what goes weighs less than `tolerance` of the best line at every
    /// point of the ball, all together (the rule of [`crate::eval::culling`]).
    fn cull(
        &self,
        candidates: &[u32],
        ball: Ball,
        slack: f64,
        bounds: &mut Vec<f64>,
        kept: &mut Vec<u32>,
    ) -> (f64, u32) {
        cull_with(&self.lines, candidates, slack, bounds, kept, |line| {
            line.bounds(ball.center, ball.radius)
        })
    }
}

/// Where a grid's float32 tiles go instead of being evaluated: the export, the grid indices
/// of the points, and the grid's width.
struct Exporting<'a> {
    export: &'a mut TileExport,
    at: &'a [(usize, usize)],
    nu: usize,
}

/// Evaluates the points `range` of `points` with the float32 terms just built for them, or
/// writes them to `export` if it has room.
fn float32_set(
    terms: &TileTerms,
    points: &[(DVec3, [DVec3; 2])],
    range: Range<usize>,
    stats: &mut Stats,
    visit: &mut impl FnMut(usize, Sample),
    export: &mut Option<Exporting<'_>>,
) {
    stats.tiles_f32 += 1;
    if let Some(Exporting { export, at, nu }) = export {
        let vertex = |k: usize| at[k].1 * *nu + at[k].0;
        if terms.export(&points[range.clone()], range.start, vertex, export) {
            stats.tiles_exported += 1;
            return;
        }
    }
    stats.pairs += (range.len() * terms.term_count()) as u64;
    let start = range.start;
    terms.evaluate(&points[range], |k, sample| visit(start + k, sample));
}
