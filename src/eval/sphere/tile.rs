//! The float32 kernel on the sphere: up to four sample points to a vector, each line's
//! exponent written as a quadratic in the point's 3-D offset from the group's centre, with
//! coefficients formed in float64 per group of points.
//!
//! For a chord with midpoint `m`, direction `d` and coefficients `alpha = 1 / (2
//! sigma_along^2)`, `beta = 1 / (2 sigma^2)`, the exponent at `s = c + x` is exactly
//! `E(c) + G . x + beta |x|^2 + (alpha - beta) (d . x)^2` with `G` its gradient at `c`, and
//! the value `Pm + slope (a(c) + d . x)`: so a group's terms need only `E(c)`, `G`, `d`, the
//! value at `c` and the slope, and the points their offsets and tangents. Float32 is used
//! under the plane's rule ([`crate::eval::tile_sums`]): a group is refused, and evaluated in
//! float64, unless every term that can matter varies little enough over its ball.

use super::line::PreparedLine;
use crate::eval::lanes::F32x4;
use crate::eval::tile_export::{
    TileExport, SPHERE_LINE_WORDS, SPHERE_SLOT_WORDS, SPHERE_TERM_WORDS,
};
use crate::eval::tile_sums::{sum_in_chunks, too_coarse, Partial, MAX_WIDTH};
use crate::model::Sample;
use core::f64::consts::LOG2_E;
use glam::DVec3;

/// One line's term on one group, float32, exponents in units of ln 2 (times `log2(e)`).
#[derive(Clone, Copy, Debug, Default)]
struct SphereTerm {
    /// Exponent at the centre, minus the group's best upper bound.
    e0: f32,
    /// Gradient of the exponent at the centre.
    grad: [f32; 3],
    /// The chord's unit direction.
    dir: [f32; 3],
    /// `alpha - beta`.
    bend: f32,
    /// Value at the centre, minus the group's reference value.
    value: [f32; 3],
    /// Value per unit of offset along the chord.
    slope: [f32; 3],
    /// The line's index, for the GPU's table of lines ([`TileExport`]).
    index: u32,
}

impl SphereTerm {
    /// The term's record for [`TileExport`] (its layout is documented there).
    fn words(&self) -> [u32; SPHERE_TERM_WORDS] {
        let [g, v] = [self.grad, self.value];
        let [a, b, c, d, e, f, h] = [self.e0, g[0], g[1], g[2], v[0], v[1], v[2]].map(f32::to_bits);
        [a, b, c, d, e, f, h, self.index]
    }
}

/// Up to four points as vector lanes: offsets from the centre and tangents, and the parts of
/// the exponent and its derivatives that are the same for every line (`beta` is).
struct Lanes {
    offset: [F32x4; 3],
    east: [F32x4; 3],
    north: [F32x4; 3],
    /// `beta |x|^2`.
    round: F32x4,
    /// `2 beta x . east`, `2 beta x . north`.
    round_east: F32x4,
    round_north: F32x4,
}

/// The terms of one group of sphere points, ready for the float32 kernel.
#[derive(Debug, Default)]
pub(crate) struct TileTerms {
    terms: Vec<SphereTerm>,
    /// Per candidate of [`TileTerms::build_culling`]: its exponent at the centre, how
    /// far that can vary over the ball, and its gradient there.
    ranges: Vec<(f64, f64, DVec3)>,
    center: DVec3,
    reference_value: DVec3,
    /// `beta`, in units of ln 2.
    beta: f64,
}

impl TileTerms {
    /// Builds the terms of the lines `kept` of `lines` (culled for the ball `center`,
    /// `radius`; `best` the smallest upper bound and the line that has it) and checks that
    /// float32 is exact enough for them. Returns false (the caller uses float64) when it is
    /// not, or when there are no lines.
    pub(crate) fn build(
        &mut self,
        lines: &[PreparedLine],
        kept: &[u32],
        (center, radius): (DVec3, f64),
        (best_upper, best_line): (f64, u32),
    ) -> bool {
        let Some(best) = lines.get(best_line as usize) else {
            return false;
        };
        if too_wide(best, radius) {
            return false;
        }
        self.start(best, center);
        for &i in kept {
            let line = &lines[i as usize];
            if !self.push((line, i), range(line, center, radius), best_upper) {
                return false;
            }
        }
        !self.terms.is_empty()
    }

    /// [`TileTerms::build`] for lines `candidates` culled for a larger ball only: culls
    /// them here with the same rule (a line goes when its exponent's lower bound over the
    /// ball exceeds the smallest upper bound by more than `slack`), with the bounds the build
    /// computes anyway, the exponent at the centre plus or minus how far it can vary over the
    /// ball (it is convex, so it is at least `E(c) - |G| r`). Returns false, with nothing
    /// usable built, where `build` would; the caller then culls and uses float64.
    pub(crate) fn build_culling(
        &mut self,
        lines: &[PreparedLine],
        candidates: &[u32],
        (center, radius): (DVec3, f64),
        slack: f64,
    ) -> bool {
        let Some(first) = candidates.first().map(|&i| &lines[i as usize]) else {
            return false;
        };
        if too_wide(first, radius) {
            return false;
        }
        self.ranges.clear();
        let (mut best_upper, mut best) = (f64::INFINITY, 0);
        for &i in candidates {
            let (exponent, variation, grad) = range(&lines[i as usize], center, radius);
            if exponent + variation < best_upper {
                (best_upper, best) = (exponent + variation, self.ranges.len());
            }
            self.ranges.push((exponent, variation, grad));
        }
        let (exponent, variation, _) = self.ranges[best];
        if too_coarse(exponent, variation, best_upper) {
            return false;
        }
        self.start(&lines[candidates[best] as usize], center);
        let cutoff = best_upper + slack;
        for (k, &i) in candidates.iter().enumerate() {
            let range = self.ranges[k];
            if range.0 - range.1 <= cutoff && !self.push((&lines[i as usize], i), range, best_upper)
            {
                return false;
            }
        }
        true
    }

    /// Starts a build on the ball around `center`, values relative to line `best`'s there.
    fn start(&mut self, best: &PreparedLine, center: DVec3) {
        self.terms.clear();
        self.center = center;
        self.reference_value = best.value_at(center);
        // All lines share beta = 1 / (2 sigma^2).
        self.beta = best.across * LOG2_E;
    }

    /// Adds the term of `line`, whose exponent at the centre is `exponent`, varying by at most
    /// `variation` over the ball, with gradient `grad`; false if float32 is too coarse for it.
    fn push(
        &mut self,
        (line, index): (&PreparedLine, u32),
        (exponent, variation, grad): (f64, f64, DVec3),
        best_upper: f64,
    ) -> bool {
        if too_coarse(exponent, variation, best_upper) {
            return false;
        }
        self.terms.push(SphereTerm {
            e0: ((exponent - best_upper) * LOG2_E) as f32,
            grad: (grad * LOG2_E).as_vec3().to_array(),
            dir: line.dir.as_vec3().to_array(),
            bend: ((line.along - line.across) * LOG2_E) as f32,
            value: (line.value_at(self.center) - self.reference_value)
                .as_vec3()
                .to_array(),
            slope: line.slope.as_vec3().to_array(),
            index,
        });
        true
    }

    /// How many terms the last successful build kept.
    pub(crate) fn term_count(&self) -> usize {
        self.terms.len()
    }

    /// Writes the group the last build took to `export` instead of evaluating it: point `k`
    /// of `points` (point `first + k` of the walk) as vertex `vertex(first + k)`, with the
    /// offsets and tangents [`TileTerms::evaluate`] would give its lanes. False, writing
    /// nothing, when the export has no room for it.
    pub(crate) fn export(
        &self,
        points: &[(DVec3, [DVec3; 2])],
        first: usize,
        vertex: impl Fn(usize) -> usize,
        export: &mut TileExport,
    ) -> bool {
        let room = (points.len(), SPHERE_SLOT_WORDS);
        if !export.room(1, room, (self.terms.len(), SPHERE_TERM_WORDS)) {
            return false;
        }
        let terms = self.terms.iter().flat_map(SphereTerm::words);
        let main = export.push_terms(terms, SPHERE_TERM_WORDS);
        let patch = export.push_patch(main, 0..0, self.reference_value);
        let beta = self.beta;
        for (k, &(s, [east, north])) in points.iter().enumerate() {
            let x = s - self.center;
            let [o, e, n] = [x, east, north].map(|v| v.as_vec3().to_array());
            let round = [
                beta * x.length_squared(),
                2.0 * beta * x.dot(east),
                2.0 * beta * x.dot(north),
            ]
            .map(|r| r as f32);
            let inputs = [
                o[0], o[1], o[2], e[0], e[1], e[2], n[0], n[1], n[2], round[0], round[1], round[2],
            ];
            export.push_slot(vertex(first + k), patch, &inputs);
        }
        export.pairs += (points.len() * self.terms.len()) as u64;
        true
    }

    /// Evaluates the points `(s, [east, north])` of the group and calls `visit(k, sample)`
    /// for point `k` of them, four to a vector.
    pub(crate) fn evaluate(
        &self,
        points: &[(DVec3, [DVec3; 2])],
        mut visit: impl FnMut(usize, Sample),
    ) {
        for (chunk, start) in points.chunks(4).zip((0..).step_by(4)) {
            // Lanes past the last point repeat it.
            let point = |k: usize| chunk[k.min(chunk.len() - 1)];
            let offset = |k: usize| point(k).0 - self.center;
            let lanes3 = |f: &dyn Fn(usize) -> DVec3| {
                let v = [0, 1, 2, 3].map(|k| f(k).as_vec3());
                [0, 1, 2].map(|c| F32x4::from_array(v.map(|x| x[c])))
            };
            let lanes =
                |f: &dyn Fn(usize) -> f64| F32x4::from_array([0, 1, 2, 3].map(|k| f(k) as f32));
            let beta = self.beta;
            let lanes = Lanes {
                offset: lanes3(&offset),
                east: lanes3(&|k| point(k).1[0]),
                north: lanes3(&|k| point(k).1[1]),
                round: lanes(&|k| beta * offset(k).length_squared()),
                round_east: lanes(&|k| 2.0 * beta * offset(k).dot(point(k).1[0])),
                round_north: lanes(&|k| 2.0 * beta * offset(k).dot(point(k).1[1])),
            };
            let samples = sum_in_chunks(&self.terms, self.reference_value, |terms| {
                sum(terms, &lanes)
            });
            for k in 0..chunk.len() {
                visit(start + k, samples.sample(k));
            }
        }
    }
}

/// The GPU's table of lines ([`TileExport`]): per line `[dir.xyz, bend, slope.xyz, 0]`, as
/// the terms of [`TileTerms::build`] hold them.
pub(crate) fn line_table(lines: &[PreparedLine], out: &mut Vec<u32>) {
    out.clear();
    out.extend(lines.iter().flat_map(|line| {
        let (d, s) = (line.dir.as_vec3(), line.slope.as_vec3());
        let bend = ((line.along - line.across) * LOG2_E) as f32;
        let words: [u32; SPHERE_LINE_WORDS] =
            [d.x, d.y, d.z, bend, s.x, s.y, s.z, 0.0].map(f32::to_bits);
        words
    }));
}

/// Whether a ball of `radius` is wider than the float32 kernel takes (all lines share sigma).
fn too_wide(line: &PreparedLine, radius: f64) -> bool {
    radius * (2.0 * line.across).sqrt() > MAX_WIDTH
}

/// A line's exponent at `center`, how far it can vary over the ball of `radius` around it
/// (the Hessian's eigenvalues are `2 alpha` and `2 beta`), and its gradient there.
fn range(line: &PreparedLine, center: DVec3, radius: f64) -> (f64, f64, DVec3) {
    let (exponent, grad) = line.exponent_at(center);
    let curvature = line.along.max(line.across);
    (
        exponent,
        grad.length() * radius + curvature * radius * radius,
        grad,
    )
}

/// `a . x + init`, with `a` the same in every lane.
#[inline(always)]
fn dot(a: [f32; 3], x: &[F32x4; 3], init: F32x4) -> F32x4 {
    let s = F32x4::splat;
    s(a[0]).mul_add(x[0], s(a[1]).mul_add(x[1], s(a[2]).mul_add(x[2], init)))
}

/// The float32 sums of `terms` at the four points of `lanes`.
#[inline(always)]
fn sum(terms: &[SphereTerm], lanes: &Lanes) -> Partial {
    let mut part = Partial::zero();
    let s = F32x4::splat;
    let (zero, log2_e) = (s(0.0), s(LOG2_E as f32));
    for t in terms {
        // Offset along the chord, and the exponent from the centre's.
        let along = dot(t.dir, &lanes.offset, zero);
        let bend = s(t.bend) * along;
        let e = bend.mul_add(along, dot(t.grad, &lanes.offset, s(t.e0) + lanes.round));
        let w = e.exp2_neg();
        // The exponent's gradient G + 2 beta x + 2 (alpha - beta) (d . x) d along each tangent.
        let (dir_east, dir_north) = (
            dot(t.dir, &lanes.east, zero),
            dot(t.dir, &lanes.north, zero),
        );
        let bend2 = bend + bend;
        let eu = bend2.mul_add(dir_east, dot(t.grad, &lanes.east, lanes.round_east));
        let ev = bend2.mul_add(dir_north, dot(t.grad, &lanes.north, lanes.round_north));
        let value = [0, 1, 2].map(|c| s(t.slope[c]).mul_add(along, s(t.value[c])));
        // The value's derivative along a tangent is slope (d . tangent), in units of ln 2.
        let wl = w * log2_e;
        let slope = t.slope.map(s);
        part.add(
            w,
            (eu, ev),
            value,
            (wl * dir_east, slope),
            (wl * dir_north, slope),
        );
    }
    part
}
