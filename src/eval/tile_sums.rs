//! What the float32 tile kernels of both engines share: the precision guard that decides
//! whether float32 can take a tile, and the sums of four samples per vector, flushed to
//! float64 every [`FLUSH_TERMS`] terms.
//!
//! Float32 is only used where it is exact enough: a tile is refused (and split, or handed to
//! the float64 kernel) unless every term that can matter varies little across it, so that the
//! rounding of an exponent stays below about 1e-6: a relative error of 1e-6 in each weight.
//! Values are summed relative to the value of the tile's best line, and partial sums go to
//! float64 every [`FLUSH_TERMS`] terms, so the float32 sums stay short.

use crate::eval::lanes::{greater, F32x4};
use crate::eval::normal_writer::FourSamples;
use crate::model::Sample;
use core::f64::consts::LOG2_E;
use glam::{DVec2, DVec3};

/// Terms summed in float32 before the partial sums are added to float64 totals.
pub const FLUSH_TERMS: usize = 32;

/// The largest rounding magnitude allowed for a term near the best: `|a0| + |g| h + |Q| h^2 / 2`
/// at most this, times `exp(-(its bound above the best))`. Float32 rounds that sum to about
/// `8 * 6e-8 = 5e-7`: each weight is off by at most that, relative, so the position by at most
/// that times the spread of the lines' values. The derivatives multiply it by the exponent's
/// gradient, so the normals set the limit: at three times this value they leave SPEC.md's 0.1
/// degree (BENCHMARKS.md, "Tuning").
const GUARD: f64 = 8.0;

/// The widest tile the float32 kernel takes: half-diagonal at most this many sigma.
pub(crate) const MAX_WIDTH: f64 = 2.0;

/// The largest spread of exponents across a tile that the float32 sums hold comfortably.
const MAX_SPREAD: f64 = 20.0;

/// Whether float32 is too coarse for an image whose shifted exponent is `e_c` at the tile
/// centre and varies by at most `variation` over the tile, on a tile whose best upper bound
/// is `best_upper`.
///
/// The float32 rounding of `a0 + g.d + d^T Q d / 2` is about eps times its magnitude
/// `|e_c - best_upper| + variation`; that must stay small wherever the term's weight counts:
/// `magnitude * exp(-above) <= GUARD`, `above` how far its lower bound is above the best.
/// The exponential is computed only when the cheap bound `exp(above) >= 1 + above + above^2
/// / 2` does not decide: most terms of a tile at small sigma are far above the best. (That
/// bound is at least 1, so it also covers `magnitude <= GUARD`; tested first, without a
/// branch on `magnitude > GUARD`, which holds for about two terms in three, unpredictably.)
#[inline(always)]
pub(crate) fn too_coarse(e_c: f64, variation: f64, best_upper: f64) -> bool {
    let lower = e_c - variation;
    let magnitude = (e_c - best_upper).abs() + variation;
    let above = greater(lower - best_upper, 0.0);
    let spread = best_upper - lower > MAX_SPREAD;
    let weighted = magnitude > GUARD * (1.0 + above + 0.5 * above * above);
    spread | (weighted && magnitude * (-above).exp() > GUARD)
}

/// Four samples from the float32 sums `partial` makes of `terms`, [`FLUSH_TERMS`] at a time,
/// added in float64 when there are more; values relative to `reference`.
#[inline(always)]
pub(crate) fn sum_in_chunks<T>(
    terms: &[T],
    reference: DVec3,
    partial: impl Fn(&[T]) -> Partial,
) -> FourSamples {
    if terms.len() <= FLUSH_TERMS {
        return partial(terms).finish(reference);
    }
    let mut chunks = terms.chunks(FLUSH_TERMS);
    let first = chunks.next().map_or_else(Partial::zero, &partial);
    let mut total = Totals::from(&first);
    for chunk in chunks {
        total.add(&partial(chunk));
    }
    total.finish(reference)
}

/// Float32 sums of up to [`FLUSH_TERMS`] terms, four samples to a vector: weights, weighted
/// values, and what the analytic derivatives need, with exponents and their derivatives in
/// units of ln 2.
pub(crate) struct Partial {
    weight: F32x4,
    value: [F32x4; 3],
    grad: [F32x4; 2],
    value_grad: [[F32x4; 3]; 2],
}

impl Partial {
    pub(crate) fn zero() -> Self {
        let z = F32x4::splat(0.0);
        Partial {
            weight: z,
            value: [z; 3],
            grad: [z; 2],
            value_grad: [[z; 3]; 2],
        }
    }

    /// The samples from sums of at most [`FLUSH_TERMS`] terms, finished in float32 vectors:
    /// the ratios round once more in float32, far below what the sums' own rounding (and the
    /// exponents', see [`GUARD`]) already holds; values are relative to `reference`, so the
    /// quotient rule's two parts do not cancel from large magnitudes.
    #[inline(always)]
    pub(crate) fn finish(&self, reference: DVec3) -> FourSamples {
        let inverse = F32x4::splat(1.0) / self.weight;
        let position = self.value.map(|x| x * inverse);
        let scale = inverse * F32x4::splat(core::f32::consts::LN_2);
        let derivative = |axis: usize| {
            [0, 1, 2].map(|c| (self.value_grad[axis][c] + position[c] * self.grad[axis]) * scale)
        };
        FourSamples::Lanes {
            reference,
            position,
            du: derivative(0),
            dv: derivative(1),
        }
    }

    /// Adds one term: weight `w`, the exponent's derivatives `(eu, ev)`, the value, and the
    /// value's derivatives, component `c` along u being `du.0 * du.1[c]` (along v the same
    /// with `dv`), in units of ln 2 like the exponent's.
    #[inline(always)]
    pub(crate) fn add(
        &mut self,
        w: F32x4,
        (eu, ev): (F32x4, F32x4),
        value: [F32x4; 3],
        du: (F32x4, [F32x4; 3]),
        dv: (F32x4, [F32x4; 3]),
    ) {
        let (weu, wev) = (w * eu, w * ev);
        self.weight = self.weight + w;
        self.grad[0] = self.grad[0] + weu;
        self.grad[1] = self.grad[1] + wev;
        for c in 0..3 {
            self.value[c] = w.mul_add(value[c], self.value[c]);
            let [gu, gv] = &mut self.value_grad;
            gu[c] = value[c].neg_mul_add(weu, du.0.mul_add(du.1[c], gu[c]));
            gv[c] = value[c].neg_mul_add(wev, dv.0.mul_add(dv.1[c], gv[c]));
        }
    }
}

/// Float64 totals per lane.
pub(crate) struct Totals {
    weight: [f64; 4],
    value: [DVec3; 4],
    grad: [DVec2; 4],
    value_grad: [[DVec3; 4]; 2],
}

impl Totals {
    /// The float64 sums of one [`Partial`].
    fn from(p: &Partial) -> Self {
        let lanes = |x: F32x4| x.to_array().map(f64::from);
        let vec3 = |x: &[F32x4; 3]| {
            let [a, b, c] = x.map(lanes);
            [0, 1, 2, 3].map(|k| DVec3::new(a[k], b[k], c[k]))
        };
        let (gu, gv) = (lanes(p.grad[0]), lanes(p.grad[1]));
        Totals {
            weight: lanes(p.weight),
            value: vec3(&p.value),
            grad: [0, 1, 2, 3].map(|k| DVec2::new(gu[k], gv[k])),
            value_grad: [vec3(&p.value_grad[0]), vec3(&p.value_grad[1])],
        }
    }

    pub(crate) fn zero() -> Self {
        Totals {
            weight: [0.0; 4],
            value: [DVec3::ZERO; 4],
            grad: [DVec2::ZERO; 4],
            value_grad: [[DVec3::ZERO; 4]; 2],
        }
    }

    pub(crate) fn add(&mut self, p: &Partial) {
        let more = Totals::from(p);
        for k in 0..4 {
            self.weight[k] += more.weight[k];
            self.value[k] += more.value[k];
            self.grad[k] += more.grad[k];
            self.value_grad[0][k] += more.value_grad[0][k];
            self.value_grad[1][k] += more.value_grad[1][k];
        }
    }

    /// The samples: the sums' ratios, with the derivatives back from units of ln 2.
    pub(crate) fn finish(&self, reference: DVec3) -> FourSamples {
        FourSamples::Samples([0, 1, 2, 3].map(|k| {
            let w = self.weight[k];
            let relative = self.value[k] / w;
            let scale = 1.0 / (w * LOG2_E);
            Sample {
                position: reference + relative,
                du: (self.value_grad[0][k] + relative * self.grad[k].x) * scale,
                dv: (self.value_grad[1][k] + relative * self.grad[k].y) * scale,
            }
        }))
    }
}
