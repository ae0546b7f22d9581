//! The float32 kernel for one tile of samples: four samples per vector, the exponent of each
//! term written as a quadratic in the sample's offset from the tile centre, with coefficients
//! formed in float64 per tile.
//!
//! Float32 is only used where it is exact enough: [`TileTerms::build`] refuses a tile (and the
//! caller falls back to the float64 kernel) unless every term that can matter varies little
//! across it, so that the rounding of `a0 + g . d + d^T Q d / 2` stays below about 1e-6 in the
//! exponent: a relative error of 1e-6 in each weight. Values are summed relative to the value
//! of the tile's best line, and partial sums go to float64 every [`FLUSH_TERMS`] terms, so the
//! float32 sums stay short.

use crate::culling::Rect;
use crate::images::{for_each_image, nearest_offset};
use crate::kernel::Prepared;
use crate::simd::F32x4;
use crate::Sample;
use glam::{DVec2, DVec3};

/// Terms summed in float32 before the partial sums are added to float64 totals.
pub const FLUSH_TERMS: usize = 32;

/// The largest rounding magnitude allowed for a term near the best: `|a0| + |g| h + |Q| h^2 / 2`
/// at most this, times `exp(-(its bound above the best))`. Float32 rounds that sum to about
/// `8 * 6e-8 = 5e-7`: each weight is off by at most that, relative, so the position by at most
/// that times the spread of the lines' values. The derivatives multiply it by the exponent's
/// gradient, which is why this is not larger: at 24 normals were seen 0.17 degree off (SPEC.md
/// allows 0.1), at 12 within it but with little margin.
const GUARD: f64 = 8.0;

/// The widest tile the float32 kernel takes: half-diagonal at most this many sigma.
const MAX_WIDTH: f64 = 2.0;

/// The largest spread of exponents across a tile that the float32 sums hold comfortably.
const MAX_SPREAD: f64 = 20.0;

/// One term (a line, or one periodic image of it) in tile coordinates, float32.
#[derive(Clone, Copy, Debug, Default)]
struct Term {
    /// Exponent at the tile centre, minus the tile's reference.
    a0: f32,
    /// Gradient of the exponent at the centre.
    gu: f32,
    gv: f32,
    /// The quadratic form.
    quu: f32,
    quv: f32,
    qvv: f32,
    /// Value at the centre, minus the tile's reference value.
    value: [f32; 3],
    /// Value per unit of offset along the line, times the direction: `slope * d_u`, `slope * d_v`.
    value_u: [f32; 3],
    value_v: [f32; 3],
}

/// The terms of one tile, ready for the float32 kernel.
#[derive(Debug, Default)]
pub struct TileTerms {
    terms: Vec<Term>,
    values: Vec<DVec3>,
    center: DVec2,
    reference_value: DVec3,
}

impl TileTerms {
    /// Builds the terms of the lines `kept` (as culled for `rect` with cutoff `best_upper +
    /// slack`) and checks that float32 is exact enough for them. Returns false (and the caller
    /// uses float64) when it is not. Reuses its buffers.
    pub fn build(
        &mut self,
        prepared: &Prepared,
        kept: &[u32],
        rect: &Rect,
        best_upper: f64,
        slack: f64,
    ) -> bool {
        let topology = prepared.topology();
        let h = rect.half.length();
        // Tiles much wider than sigma vary too much for float32 anyway; the image budget
        // below is derived for h <= MAX_WIDTH sigma.
        let k = h / prepared.sigma();
        if k > MAX_WIDTH {
            return false;
        }
        let lambda = 1.0 / (prepared.sigma() * prepared.sigma());
        let cutoff = best_upper + slack;
        self.terms.clear();
        self.values.clear();
        self.center = rect.center;
        let mut best: Option<(f64, DVec3)> = None;
        let mut ok = true;
        for &i in kept {
            let line = prepared.line(i as usize);
            let form = line.form;
            let r0 = nearest_offset(topology, rect.center, line.mid);
            // Over the tile an image's exponent drops at most |g| h + lambda h^2 / 2 with
            // |g| <= sqrt(2 lambda E), that is k sqrt(2 E) + k^2 / 2 for h = k sigma; so images
            // whose unshifted exponent at the centre exceeds y = C + k sqrt(2 C) + 2.5 k^2,
            // C = cutoff + ln W, stay above the cutoff everywhere
            // (y - k sqrt(2 y) - k^2 / 2 >= C, as sqrt(2 y) <= sqrt(2 C) + 2 k).
            let c = (cutoff + line.ln_weight).max(0.0);
            let y = c + k * (2.0 * c).sqrt() + 2.5 * k * k;
            for_each_image(topology, &form, r0, (y - form.at(r0)).max(0.0), |x| {
                let e_c = form.at(x) - line.ln_weight;
                let g = form.gradient(x);
                let variation = g.length() * h + 0.5 * lambda * h * h;
                let lower = e_c - variation;
                if lower > cutoff {
                    return;
                }
                let value = line.mid_point + line.slope * x.dot(line.dir);
                if best.is_none_or(|(upper, _)| e_c + variation < upper) {
                    best = Some((e_c + variation, value));
                }
                // The float32 rounding of a0 + g.d + d^T Q d / 2 is about eps times this
                // magnitude; it must stay small wherever the term's weight counts.
                let magnitude = (e_c - best_upper).abs() + variation;
                let above = (lower - best_upper).max(0.0);
                if (magnitude > GUARD && magnitude * (-above).exp() > GUARD)
                    || best_upper - lower > MAX_SPREAD
                {
                    ok = false;
                }
                self.values.push(value);
                self.terms.push(Term {
                    a0: (e_c - best_upper) as f32,
                    gu: g.x as f32,
                    gv: g.y as f32,
                    quu: form.quu as f32,
                    quv: form.quv as f32,
                    qvv: form.qvv as f32,
                    value: [0.0; 3],
                    value_u: (line.slope * line.dir.x).as_vec3().to_array(),
                    value_v: (line.slope * line.dir.y).as_vec3().to_array(),
                });
            });
            if !ok {
                return false;
            }
        }
        let Some((_, reference)) = best else {
            return false;
        };
        self.reference_value = reference;
        // Values relative to the best line's, differenced in float64.
        for (term, value) in self.terms.iter_mut().zip(&self.values) {
            term.value = (*value - reference).as_vec3().to_array();
        }
        true
    }

    /// Evaluates the samples `(us[i], vs[j])` of the tile and calls `visit(i, j, sample)`.
    pub fn evaluate(
        &self,
        us: &[f64],
        vs: &[f64],
        i0: usize,
        j0: usize,
        mut visit: impl FnMut(usize, usize, Sample),
    ) {
        for (j, &v) in vs.iter().enumerate() {
            for start in (0..us.len()).step_by(4) {
                let lane = |k: usize| us[(start + k).min(us.len() - 1)];
                let du = F32x4::from_array([0, 1, 2, 3].map(|k| (lane(k) - self.center.x) as f32));
                let dv = F32x4::splat((v - self.center.y) as f32);
                let samples = self.sum(du, dv);
                for (k, sample) in samples.into_iter().enumerate().take(us.len() - start) {
                    visit(i0 + start + k, j0 + j, sample);
                }
            }
        }
    }

    /// The four samples at offsets `(du, dv)` from the centre.
    fn sum(&self, du: F32x4, dv: F32x4) -> [Sample; 4] {
        let mut total = Totals::default();
        for chunk in self.terms.chunks(FLUSH_TERMS) {
            let mut part = Partial::zero();
            let (du2, dudv, dv2) = (du * du, du * dv, dv * dv);
            let half = F32x4::splat(0.5);
            for t in chunk {
                let s = F32x4::splat;
                let e = s(t.a0)
                    + s(t.gu) * du
                    + s(t.gv) * dv
                    + half * (s(t.quu) * du2 + s(t.qvv) * dv2)
                    + s(t.quv) * dudv;
                let w = e.exp_neg();
                let eu = s(t.gu) + s(t.quu) * du + s(t.quv) * dv;
                let ev = s(t.gv) + s(t.quv) * du + s(t.qvv) * dv;
                let (weu, wev) = (w * eu, w * ev);
                part.weight = part.weight + w;
                part.grad[0] = part.grad[0] + weu;
                part.grad[1] = part.grad[1] + wev;
                for c in 0..3 {
                    let value = s(t.value[c]) + s(t.value_u[c]) * du + s(t.value_v[c]) * dv;
                    part.value[c] = part.value[c] + w * value;
                    part.value_grad[0][c] =
                        part.value_grad[0][c] + (w * s(t.value_u[c]) - value * weu);
                    part.value_grad[1][c] =
                        part.value_grad[1][c] + (w * s(t.value_v[c]) - value * wev);
                }
            }
            total.add(&part);
        }
        total.finish(self.reference_value)
    }
}

/// Float32 sums of up to [`FLUSH_TERMS`] terms.
struct Partial {
    weight: F32x4,
    value: [F32x4; 3],
    grad: [F32x4; 2],
    value_grad: [[F32x4; 3]; 2],
}

impl Partial {
    fn zero() -> Self {
        let z = F32x4::splat(0.0);
        Partial {
            weight: z,
            value: [z; 3],
            grad: [z; 2],
            value_grad: [[z; 3]; 2],
        }
    }
}

/// Float64 totals per lane.
#[derive(Default)]
struct Totals {
    weight: [f64; 4],
    value: [DVec3; 4],
    grad: [DVec2; 4],
    value_grad: [[DVec3; 4]; 2],
}

impl Totals {
    fn add(&mut self, p: &Partial) {
        let lanes = |x: F32x4| x.to_array().map(f64::from);
        let vec3 = |x: &[F32x4; 3]| {
            let [a, b, c] = x.map(lanes);
            [0, 1, 2, 3].map(|k| DVec3::new(a[k], b[k], c[k]))
        };
        let w = lanes(p.weight);
        let (gu, gv) = (lanes(p.grad[0]), lanes(p.grad[1]));
        let value = vec3(&p.value);
        let vu = vec3(&p.value_grad[0]);
        let vv = vec3(&p.value_grad[1]);
        for k in 0..4 {
            self.weight[k] += w[k];
            self.value[k] += value[k];
            self.grad[k] += DVec2::new(gu[k], gv[k]);
            self.value_grad[0][k] += vu[k];
            self.value_grad[1][k] += vv[k];
        }
    }

    fn finish(&self, reference: DVec3) -> [Sample; 4] {
        [0, 1, 2, 3].map(|k| {
            let w = self.weight[k];
            let relative = self.value[k] / w;
            Sample {
                position: reference + relative,
                du: (self.value_grad[0][k] + relative * self.grad[k].x) / w,
                dv: (self.value_grad[1][k] + relative * self.grad[k].y) / w,
            }
        })
    }
}
