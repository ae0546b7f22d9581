//! Where a grid evaluation's samples go: one [`Sample`] at a time, or four at once as the
//! float32 kernel finishes them, so that a mesh writer can form their normals in its lanes.

use crate::eval::lanes::F32x4;
use crate::model::Sample;
use glam::DVec3;

/// Where [`FourSamples::positions_normals`] takes a normal of the float32 lanes as undefined:
/// a cross product below this much of `|dF/du|^2 + |dF/dv|^2` (each scaled to a largest
/// component of 1). Float32 rounds each scaled component by up to 6e-8, so below about 1e-6
/// the direction is that rounding's.
pub const LANE_DEGENERATE: f32 = 1e-6;

/// Four samples of a tile, as the float32 kernel finishes them.
#[derive(Clone, Copy, Debug)]
pub enum FourSamples {
    /// Float32 vector lanes: positions relative to `reference`, and the derivatives.
    Lanes {
        /// Added to every position, in float64.
        reference: DVec3,
        /// `x, y, z` of the positions, minus `reference`.
        position: [F32x4; 3],
        /// `dF/du`.
        du: [F32x4; 3],
        /// `dF/dv`.
        dv: [F32x4; 3],
    },
    /// Samples whose sums went on in float64 (tiles of many terms).
    Samples([Sample; 4]),
}

impl FourSamples {
    /// Sample `k` (0 to 3), in float64.
    #[inline(always)]
    pub fn sample(&self, k: usize) -> Sample {
        match self {
            FourSamples::Lanes {
                reference,
                position,
                du,
                dv,
            } => {
                let lane = |x: &[F32x4; 3]| {
                    let [a, b, c] = x.map(|v| f64::from(v.to_array()[k]));
                    DVec3::new(a, b, c)
                };
                Sample {
                    position: *reference + lane(position),
                    du: lane(du),
                    dv: lane(dv),
                }
            }
            FourSamples::Samples(samples) => samples[k],
        }
    }

    /// The positions and unit normals of the four samples, in float32 (positions within about
    /// an ulp of float32 of the larger of the lane and the reference), normals `(0, 0, 0)` where
    /// the cross product vanishes or is not finite. [`FourSamples::Samples`] follow
    /// [`Sample::normal`]. The lanes' normals are formed in float32 vectors, from derivatives
    /// the float32 sums already rounded: each derivative is first scaled to a largest
    /// component of 1, which turns no normal and keeps the products in range, and "vanishes"
    /// means below [`LANE_DEGENERATE`] of the scale, where float32's own rounding would set
    /// the direction (a sine below about 1e-6; the float64 rule keeps them down to about
    /// 1e-10, and drops them where the two derivatives' lengths differ by more than 1e10).
    #[inline(always)]
    pub fn positions_normals(&self) -> [([f32; 3], [f32; 3]); 4] {
        match self {
            FourSamples::Lanes {
                reference,
                position,
                du,
                dv,
            } => {
                let unit = |x: &[F32x4; 3]| {
                    let largest = x[0].abs().max(x[1].abs()).max(x[2].abs());
                    // A zero derivative stays zero (and its normal with it).
                    let inverse = F32x4::splat(1.0) / largest.max(F32x4::splat(f32::MIN_POSITIVE));
                    x.map(|c| c * inverse)
                };
                let (a, b) = (unit(du), unit(dv));
                let n = [
                    a[2].neg_mul_add(b[1], a[1] * b[2]),
                    a[0].neg_mul_add(b[2], a[2] * b[0]),
                    a[1].neg_mul_add(b[0], a[0] * b[1]),
                ];
                let dot = |x: &[F32x4; 3], y: &[F32x4; 3]| {
                    x[0].mul_add(y[0], x[1].mul_add(y[1], x[2] * y[2]))
                };
                let length = dot(&n, &n).sqrt();
                let scale = dot(&a, &a) + dot(&b, &b);
                // The unit normal where the length is above its threshold, else 0: masked
                // after the division, so that a NaN (from a non-finite derivative) goes too.
                let threshold = scale * F32x4::splat(LANE_DEGENERATE);
                let inverse = F32x4::splat(1.0) / length;
                let normal = n.map(|c| (c * inverse).keep_where_lt(threshold, length).to_array());
                // The reference in two float32 parts, the small one added first: the sum
                // rounds twice, within about an ulp of float32 of the larger of the lane and
                // the reference (what the float32 lane itself holds), where float64 rounded
                // once.
                let high = reference.as_vec3();
                let low = (*reference - high.as_dvec3()).as_vec3();
                let p = [0, 1, 2].map(|c| {
                    let (high, low) = (F32x4::splat(high[c]), F32x4::splat(low[c]));
                    ((position[c] + low) + high).to_array()
                });
                core::array::from_fn(|k| {
                    (
                        [p[0][k], p[1][k], p[2][k]],
                        [normal[0][k], normal[1][k], normal[2][k]],
                    )
                })
            }
            FourSamples::Samples(samples) => samples.map(|s| {
                (
                    s.position.as_vec3().to_array(),
                    s.normal().as_vec3().to_array(),
                )
            }),
        }
    }
}

/// Where a grid evaluation's samples go.
pub trait GridVisit {
    /// Sample `(i, j)` of the grid.
    fn sample(&mut self, i: usize, j: usize, sample: Sample);

    /// The samples `at[k]` of the grid, `at` holding 1 to 4 of them, as `samples` lane `k`.
    /// By default each goes to [`GridVisit::sample`].
    #[inline(always)]
    fn four(&mut self, at: &[(usize, usize)], samples: &FourSamples) {
        for (k, &(i, j)) in at.iter().enumerate() {
            self.sample(i, j, samples.sample(k));
        }
    }
}

impl<F: FnMut(usize, usize, Sample)> GridVisit for F {
    #[inline(always)]
    fn sample(&mut self, i: usize, j: usize, sample: Sample) {
        self(i, j, sample)
    }
}
