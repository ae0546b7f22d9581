//! The evaluation kernel the package runs: per-line coefficients prepared once per sigma, one
//! pass per sample with a running exponent shift (online softmax).
//!
//! This is the one place to swap for a faster kernel (SIMD, culling): everything above it
//! (grids, normals, bindings) only calls [`Prepared::evaluate`].
//!
//! Precision: the exponent of each term is formed in float64. Far from the lines at small
//! sigma the exponents are huge (1e8 at sigma = 1e-4) while the differences between them that
//! decide the weights are of order 1, so a float32 exponent would misweight the lines where
//! two of them compete; SPEC.md's 1e-5 position tolerance rules that out. Results are stored
//! as float32.

use crate::images::{for_each_image, nearest_offset, Exponent};
use crate::{LineSet, Sample, Smoothness, Topology};
use glam::{DVec2, DVec3};

/// Images weighing less than `exp(-KERNEL_SLACK)` (about 4e-18) of their line's nearest image
/// are skipped; their total stays far below SPEC.md's tolerance for any N this crate serves.
pub const KERNEL_SLACK: f64 = 40.0;

/// One line's coefficients at one smoothness.
#[derive(Clone, Copy, Debug)]
struct PreparedLine {
    mid: DVec2,
    dir: DVec2,
    form: Exponent,
    ln_weight: f64,
    mid_point: DVec3,
    slope: DVec3,
}

/// All lines' coefficients at one smoothness: rebuilt in O(N) when sigma or stretch change,
/// without touching the validated lines.
#[derive(Clone, Debug)]
pub struct Prepared {
    topology: Topology,
    lines: Vec<PreparedLine>,
}

impl Prepared {
    /// Prepares the lines for evaluation at `smoothness`.
    pub fn new(lines: &LineSet, smoothness: Smoothness) -> Self {
        let lines_prepared = lines
            .geometry()
            .iter()
            .map(|g| PreparedLine {
                mid: g.mid,
                dir: g.dir,
                form: Exponent::new(g, smoothness),
                ln_weight: g.weight.ln(),
                mid_point: g.mid_point,
                slope: g.slope(),
            })
            .collect();
        Prepared {
            topology: lines.topology(),
            lines: lines_prepared,
        }
    }

    /// The surface and its analytic derivatives at parameter point `q`.
    pub fn evaluate(&self, q: DVec2) -> Sample {
        let mut sums = Sums::default();
        for line in &self.lines {
            let r0 = nearest_offset(self.topology, q, line.mid);
            if self.topology == Topology::Plane {
                sums.add(line, r0);
            } else {
                for_each_image(self.topology, &line.form, r0, KERNEL_SLACK, |r| {
                    sums.add(line, r)
                });
            }
        }
        sums.finish()
    }
}

/// The running sums of one sample, all relative to `exp(-shift)`.
struct Sums {
    /// The smallest exponent seen so far.
    shift: f64,
    weight: f64,
    value: DVec3,
    /// `sum w dE/du`, `sum w dE/dv`.
    exponent_grad: DVec2,
    /// `sum w (dv/du - v dE/du)` and the same for v.
    value_grad: [DVec3; 2],
}

impl Default for Sums {
    fn default() -> Self {
        Sums {
            shift: f64::INFINITY,
            weight: 0.0,
            value: DVec3::ZERO,
            exponent_grad: DVec2::ZERO,
            value_grad: [DVec3::ZERO; 2],
        }
    }
}

impl Sums {
    fn add(&mut self, line: &PreparedLine, r: DVec2) {
        let exponent = line.form.at(r) - line.ln_weight;
        if exponent < self.shift {
            // A new largest term: rescale what was summed so far (0 on the first term).
            let scale = (exponent - self.shift).exp();
            self.weight *= scale;
            self.value *= scale;
            self.exponent_grad *= scale;
            self.value_grad[0] *= scale;
            self.value_grad[1] *= scale;
            self.shift = exponent;
        }
        let w = (self.shift - exponent).exp();
        let value = line.mid_point + line.slope * r.dot(line.dir);
        let grad = line.form.gradient(r);
        self.weight += w;
        self.value += value * w;
        self.exponent_grad += grad * w;
        self.value_grad[0] += (line.slope * line.dir.x - value * grad.x) * w;
        self.value_grad[1] += (line.slope * line.dir.y - value * grad.y) * w;
    }

    fn finish(self) -> Sample {
        let position = self.value / self.weight;
        Sample {
            position,
            du: (self.value_grad[0] + position * self.exponent_grad.x) / self.weight,
            dv: (self.value_grad[1] + position * self.exponent_grad.y) / self.weight,
        }
    }
}
