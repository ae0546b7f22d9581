//! The sphere domain: parameters on a sphere of circumference 1, distances measured in 3-D.
//!
//! Closed objects with no boundary (an icosphere, a scanned figure) have no chart on a plane,
//! cylinder or torus without a seam or a pole where the surface pinches. Here the parameters
//! live on the sphere itself. A line's parameter endpoints `(u, v)` (longitude and latitude,
//! [`sphere_point`]) become points `s0`, `s1` of a sphere of radius [`SPHERE_RADIUS`] =
//! `1 / (2 pi)` (its equator has length 1, the period of the other domains, so sigma means the
//! same), and SPEC.md's kernel is applied in 3-D to the chord between them: `r = s - m`,
//! `a = r . d`, `b = |r - a d|`, with `m`, `d` and `L` the chord's midpoint, direction and
//! length; `sigma_along = sigma + stretch L` and the linear value `Pm + (a / D) dP` as in
//! SPEC.md. Every Gaussian is a smooth function of the 3-D point `s`, so the surface is smooth
//! everywhere on the sphere: no seam at u = 0, nothing special at the poles, and turning the
//! parameter sphere turns nothing on the surface (tested).
//!
//! What it assumes: a chord runs below the sphere by `R (1 - cos(alpha / 2))` at its middle
//! (`alpha` the arc's angle, about `L^2 pi / 4`), so a line's Gaussian is a little weaker
//! halfway along than at its ends once that sag nears sigma, i.e. for arcs longer than about
//! `sqrt(sigma)`. Mesh edges are far shorter.
//!
//! Derivatives: a [`Sample`] of this domain holds `dF/ds` along the unit east and north
//! tangents of the parameter sphere (per unit of arc length) in `du` and `dv`: finite at the
//! poles, where `dF/du` itself vanishes, and oriented so that `du x dv` points the way
//! `dF/du x dF/dv` does everywhere else.

use crate::culling::{cull_with, greater};
use crate::points::cells;
use crate::sphere_tile::SphereTileTerms;
use crate::sums::{OnlineSums, Term};
use crate::tiles::{squares, Kernel, Stats, TILE};
use crate::topology::wrap_unit;
use crate::{LineSet, Sample, Smoothness, Topology};
use core::f64::consts::{PI, TAU};
use core::mem::take;
use core::ops::Range;
use glam::{DVec2, DVec3};

/// Radius of the parameter sphere: its equator has length 1.
pub const SPHERE_RADIUS: f64 = 1.0 / TAU;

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

/// The point of the parameter sphere at longitude `2 pi u` and polar angle `pi v` from the
/// south pole: `R (cos 2pi u sin pi v, sin 2pi u sin pi v, -cos pi v)`.
pub fn sphere_point(uv: DVec2) -> DVec3 {
    let (sin_lon, cos_lon) = (TAU * uv.x).sin_cos();
    let (sin_polar, cos_polar) = (PI * uv.y).sin_cos();
    SPHERE_RADIUS * DVec3::new(cos_lon * sin_polar, sin_lon * sin_polar, -cos_polar)
}

/// The unit east and north tangents at `(u, v)`; at a pole, the limits along meridian `u`.
/// `east x north` is the outward normal of the parameter sphere.
pub fn sphere_tangents(uv: DVec2) -> [DVec3; 2] {
    let (sin_lon, cos_lon) = (TAU * uv.x).sin_cos();
    let (sin_polar, cos_polar) = (PI * uv.y).sin_cos();
    [
        DVec3::new(-sin_lon, cos_lon, 0.0),
        DVec3::new(cos_lon * cos_polar, sin_lon * cos_polar, sin_polar),
    ]
}

/// The `(u, v)` of a direction from the sphere's centre: `u` in [0, 1), `v` in [0, 1].
/// Degenerate case: the zero vector gives the south pole `(0, 0)`.
pub fn sphere_uv(direction: DVec3) -> DVec2 {
    let length = direction.length();
    if length.is_nan() || length <= 0.0 {
        return DVec2::ZERO;
    }
    let u = wrap_unit(direction.y.atan2(direction.x) / TAU);
    let v = (-direction.z / length).clamp(-1.0, 1.0).acos() / PI;
    DVec2::new(u, v)
}

/// One line's chord and coefficients at one smoothness.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SphereLine {
    mid: DVec3,
    pub(crate) dir: DVec3,
    /// `1 / (2 sigma_along^2)`.
    pub(crate) along: f64,
    /// `1 / (2 sigma^2)`.
    pub(crate) across: f64,
    ln_weight: f64,
    mid_point: DVec3,
    /// `dP / D`: the value's change per unit of `a`; zero for a point.
    pub(crate) slope: DVec3,
}

impl SphereLine {
    /// The coefficients of line `i` of a line set.
    pub(crate) fn new(lines: &LineSet, i: usize, smoothness: Smoothness) -> Self {
        let (line, geometry) = (&lines.lines()[i], &lines.geometry()[i]);
        let (s0, s1) = (sphere_point(line.uv0), sphere_point(line.uv1));
        let chord = s1 - s0;
        let length = chord.length();
        let sigma_along = smoothness.sigma + smoothness.stretch * length;
        SphereLine {
            mid: (s0 + s1) * 0.5,
            dir: if length > 0.0 {
                chord / length
            } else {
                DVec3::X
            },
            along: 0.5 / (sigma_along * sigma_along),
            across: 0.5 / (smoothness.sigma * smoothness.sigma),
            ln_weight: geometry.weight.ln(),
            mid_point: geometry.mid_point,
            slope: if length > 0.0 {
                geometry.half_delta / (0.5 * length)
            } else {
                DVec3::ZERO
            },
        }
    }

    /// The exponent `E - ln W` at the 3-D point `s` (on the sphere or not) and its gradient.
    pub(crate) fn exponent_at(&self, s: DVec3) -> (f64, DVec3) {
        let r = s - self.mid;
        let a = r.dot(self.dir);
        let across = r - self.dir * a;
        // dE/ds; `across` is orthogonal to `dir`, so d|across|^2/ds = 2 across.
        let grad = self.dir * (2.0 * self.along * a) + across * (2.0 * self.across);
        let exponent = a * a * self.along + across.length_squared() * self.across;
        (exponent - self.ln_weight, grad)
    }

    /// The linear value at the 3-D point `s`.
    pub(crate) fn value_at(&self, s: DVec3) -> DVec3 {
        self.mid_point + self.slope * (s - self.mid).dot(self.dir)
    }

    /// The line's term at the sphere point `s` with tangents `frame`.
    pub(crate) fn term(&self, s: DVec3, frame: &[DVec3; 2]) -> Term {
        let (exponent, grad) = self.exponent_at(s);
        Term {
            exponent,
            value: self.value_at(s),
            value_grad: frame.map(|t| self.slope * t.dot(self.dir)),
            exponent_grad: DVec2::new(grad.dot(frame[0]), grad.dot(frame[1])),
        }
    }

    /// `(lower, upper)` bounds of the term's exponent over the ball of radius `radius` around
    /// `center`: `a` and `b` each move by at most `radius` within it.
    fn bounds(&self, center: DVec3, radius: f64) -> (f64, f64) {
        let r = center - self.mid;
        let a = r.dot(self.dir).abs();
        let b = (r - self.dir * r.dot(self.dir)).length();
        let gap = |x: f64| greater(x - radius, 0.0).powi(2);
        let lower = gap(a) * self.along + gap(b) * self.across;
        let upper = (a + radius).powi(2) * self.along + (b + radius).powi(2) * self.across;
        (lower - self.ln_weight, upper - self.ln_weight)
    }
}

/// All lines' chords at one smoothness: what sphere evaluation reads, rebuilt in O(N) when
/// sigma or stretch change.
#[derive(Clone, Debug)]
pub struct SphereKernel {
    lines: Vec<SphereLine>,
}

/// Buffers grid evaluation on the sphere reuses.
#[derive(Debug, Default)]
pub struct SphereScratch {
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
    terms: SphereTileTerms,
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

impl SphereKernel {
    /// Prepares every line of `lines` (whose parameters are sphere `(u, v)`) at `smoothness`.
    pub fn new(lines: &LineSet, smoothness: Smoothness) -> Self {
        SphereKernel {
            lines: (0..lines.len())
                .map(|i| SphereLine::new(lines, i, smoothness))
                .collect(),
        }
    }

    /// The surface at `(u, v)`: the global sum over every line.
    pub fn evaluate(&self, uv: DVec2) -> Sample {
        let (s, frame) = (sphere_point(uv), sphere_tangents(uv));
        let mut sums = OnlineSums::default();
        for line in &self.lines {
            sums.add(&line.term(s, &frame));
        }
        sums.finish()
    }

    /// Evaluates the grid `us x vs` (longitudes and latitudes) tile by tile, each tile of
    /// [`SPHERE_TILE`]² samples summing only the lines whose weight can reach `tolerance` of
    /// the best line's there (0: every line), and calls `visit(i, j, sample)`. Tiles take the
    /// float32 kernel ([`crate::sphere_tile`]) where it is exact enough, unless `kernel` says
    /// float64 or `tolerance` is 0. Returns the pairs summed and the tiles of each kernel.
    /// Tiles start at row 0 of `vs` and a tile keeps the same lines, in the same order,
    /// whatever else is evaluated, so bands cut at multiples of [`SPHERE_TILE`] rows give
    /// exactly the values of the whole grid.
    pub fn for_each_sample(
        &self,
        scratch: &mut SphereScratch,
        us: &[f64],
        vs: &[f64],
        tolerance: f64,
        kernel: Kernel,
        mut visit: impl FnMut(usize, usize, Sample),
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
            let block = self.evaluate_groups(scratch, slack, float32, |k, sample| {
                let (i, j) = at[k];
                visit(i, j, sample)
            });
            stats += block;
        }
        scratch.at = at;
        stats
    }

    /// Evaluates scattered points `uv`, nearby ones culled together, with `tolerance` as in
    /// [`SphereKernel::for_each_sample`]; calls `visit(k, sample)` for point `k`. Returns the
    /// pairs summed.
    pub(crate) fn for_each_point(
        &self,
        scratch: &mut SphereScratch,
        uv: &[DVec2],
        tolerance: f64,
        mut visit: impl FnMut(usize, Sample),
    ) -> u64 {
        let slack = self.slack(tolerance);
        let cells = cells(uv, Topology::Sphere);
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
        self.evaluate_groups(scratch, slack, false, |k, sample| {
            visit(cells.order[k] as usize, sample)
        })
        .pairs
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
    /// float32 kernel ([`crate::sphere_tile`]) where it is exact enough, else each of its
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
        scratch: &mut SphereScratch,
        slack: f64,
        float32: bool,
        mut visit: impl FnMut(usize, Sample),
    ) -> Stats {
        let mut stats = Stats::default();
        let SphereScratch {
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
                        float32_set(terms, points, span, &mut stats, &mut visit);
                    } else if tile.len() == 1 {
                        self.float64_set(points, span, kept, &mut stats, &mut visit);
                    } else {
                        // Quad by quad, each culling the tile's lines while it builds.
                        for quad in quads[tile.clone()].iter().cloned() {
                            let ball = Ball::around(&points[quad.clone()]);
                            let at = (ball.center, ball.radius);
                            if float32 && terms.build_culling(&self.lines, kept, at, slack) {
                                float32_set(terms, points, quad, &mut stats, &mut visit);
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
    /// point of the ball, all together (the rule of [`crate::culling`]).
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

/// Evaluates the points `range` of `points` with the float32 terms just built for them.
fn float32_set(
    terms: &SphereTileTerms,
    points: &[(DVec3, [DVec3; 2])],
    range: Range<usize>,
    stats: &mut Stats,
    visit: &mut impl FnMut(usize, Sample),
) {
    stats.tiles_f32 += 1;
    stats.pairs += (range.len() * terms.term_count()) as u64;
    let start = range.start;
    terms.evaluate(&points[range], |k, sample| visit(start + k, sample));
}
