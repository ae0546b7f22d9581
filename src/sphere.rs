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

use crate::culling::cull_with;
use crate::points::cells;
use crate::sums::{OnlineSums, Term};
use crate::topology::wrap_unit;
use crate::{LineSet, Sample, Smoothness, Topology};
use core::f64::consts::{PI, TAU};
use core::ops::Range;
use glam::{DVec2, DVec3};

/// Radius of the parameter sphere: its equator has length 1.
pub const SPHERE_RADIUS: f64 = 1.0 / TAU;

/// Samples per side of the tiles grid evaluation culls for.
pub const SPHERE_TILE: usize = 2;

/// Samples per side of the blocks whose tiles are culled in one run: 16 tiles.
const SPHERE_BLOCK: usize = 8;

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
    dir: DVec3,
    /// `1 / (2 sigma_along^2)`.
    along: f64,
    /// `1 / (2 sigma^2)`.
    across: f64,
    ln_weight: f64,
    mid_point: DVec3,
    /// `dP / D`: the value's change per unit of `a`; zero for a point.
    slope: DVec3,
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

    /// The line's term at the sphere point `s` with tangents `frame`.
    pub(crate) fn term(&self, s: DVec3, frame: &[DVec3; 2]) -> Term {
        let r = s - self.mid;
        let a = r.dot(self.dir);
        let across = r - self.dir * a;
        // dE/ds; `across` is orthogonal to `dir`, so d|across|^2/ds = 2 across.
        let grad = self.dir * (2.0 * self.along * a) + across * (2.0 * self.across);
        Term {
            exponent: a * a * self.along + across.length_squared() * self.across - self.ln_weight,
            value: self.mid_point + self.slope * a,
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
        let gap = |x: f64| (x - radius).max(0.0).powi(2);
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
pub(crate) struct SphereScratch {
    bounds: Vec<f64>,
    run_kept: Vec<u32>,
    kept: Vec<u32>,
    /// Sample points and their tangents.
    points: Vec<(DVec3, [DVec3; 2])>,
    /// Ranges of `points` culled together.
    groups: Vec<Range<usize>>,
    /// Ranges of `groups` that cull all lines first, together.
    runs: Vec<Range<usize>>,
    balls: Vec<Ball>,
    /// `0..N`.
    all: Vec<u32>,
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
    /// the best line's there (0: every line), and calls `visit(i, j, sample)`. Returns the
    /// number of (sample, line) pairs summed. Tiles start at row 0 of `vs` and a tile keeps
    /// the same lines, in the same order, whatever else is evaluated, so bands cut at
    /// multiples of [`SPHERE_TILE`] rows give exactly the values of the whole grid.
    pub(crate) fn for_each_sample(
        &self,
        scratch: &mut SphereScratch,
        us: &[f64],
        vs: &[f64],
        tolerance: f64,
        mut visit: impl FnMut(usize, usize, Sample),
    ) -> u64 {
        let slack = self.slack(tolerance);
        let mut pairs = 0;
        let mut at = Vec::new();
        // Block by block, each block's tiles one run of the culling (see `evaluate_groups`).
        for bj in (0..vs.len()).step_by(SPHERE_BLOCK) {
            for bi in (0..us.len()).step_by(SPHERE_BLOCK) {
                scratch.points.clear();
                scratch.groups.clear();
                at.clear();
                for j0 in (bj..(bj + SPHERE_BLOCK).min(vs.len())).step_by(SPHERE_TILE) {
                    for i0 in (bi..(bi + SPHERE_BLOCK).min(us.len())).step_by(SPHERE_TILE) {
                        let start = scratch.points.len();
                        let (rows, cols) = (
                            j0..(j0 + SPHERE_TILE).min(vs.len()),
                            i0..(i0 + SPHERE_TILE).min(us.len()),
                        );
                        for (j, &v) in rows.clone().zip(&vs[rows]) {
                            for (i, &u) in cols.clone().zip(&us[cols.clone()]) {
                                let uv = DVec2::new(u, v);
                                scratch.points.push((sphere_point(uv), sphere_tangents(uv)));
                                at.push((i, j));
                            }
                        }
                        scratch.groups.push(start..scratch.points.len());
                    }
                }
                scratch.runs.clear();
                scratch.runs.push(0..scratch.groups.len());
                pairs += self.evaluate_groups(scratch, slack, |k, sample| {
                    let (i, j) = at[k];
                    visit(i, j, sample)
                });
            }
        }
        pairs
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
        scratch.groups.clear();
        scratch
            .groups
            .extend(cells.starts.windows(2).map(|w| w[0]..w[1]));
        scratch.runs.clear();
        scratch
            .runs
            .extend(cells.runs.windows(2).map(|w| w[0]..w[1]));
        self.evaluate_groups(scratch, slack, |k, sample| {
            visit(cells.order[k] as usize, sample)
        })
    }

    /// `ln(N / tolerance)`, or infinity (keep every line) for tolerance 0.
    fn slack(&self, tolerance: f64) -> f64 {
        if tolerance > 0.0 {
            (self.lines.len() as f64 / tolerance).ln()
        } else {
            f64::INFINITY
        }
    }

    /// Evaluates `scratch.points`, group by group (`scratch.groups`: ranges of points), and
    /// calls `visit(k, sample)` for point `k`; returns the pairs summed.
    ///
    /// Two levels: each run of groups (`scratch.runs`) culls all lines against a ball holding
    /// the balls of its groups, then each group culls the run's survivors
    /// against its own ball. The bounds of a ball are never tighter than those of a ball it
    /// holds, so every line a group would keep from all lines survives its run: a group keeps
    /// the same lines whatever run it is in.
    fn evaluate_groups(
        &self,
        scratch: &mut SphereScratch,
        slack: f64,
        mut visit: impl FnMut(usize, Sample),
    ) -> u64 {
        let mut pairs = 0;
        let SphereScratch {
            bounds,
            run_kept,
            kept,
            points,
            groups,
            runs,
            balls,
            all,
        } = scratch;
        if all.len() != self.lines.len() {
            all.clear();
            all.extend(0..self.lines.len() as u32);
        }
        for run in runs.iter().map(|r| &groups[r.clone()]) {
            balls.clear();
            balls.extend(run.iter().map(|g| Ball::around(&points[g.clone()])));
            let run_ball = Ball::holding(balls);
            self.cull(all, run_ball, slack, bounds, run_kept);
            for (group, ball) in run.iter().zip(balls.iter()) {
                self.cull(run_kept, *ball, slack, bounds, kept);
                for k in group.clone() {
                    let (s, frame) = &points[k];
                    let mut sums = OnlineSums::default();
                    for &line in kept.iter() {
                        sums.add(&self.lines[line as usize].term(*s, frame));
                    }
                    visit(k, sums.finish());
                }
                pairs += (group.len() * kept.len()) as u64;
            }
        }
        pairs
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
    ) {
        cull_with(&self.lines, candidates, slack, bounds, kept, |line| {
            line.bounds(ball.center, ball.radius)
        });
    }
}
