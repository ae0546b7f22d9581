//! One line's term at one sample, and the running sums that turn terms into a [`Sample`].

use crate::model::Sample;
use glam::{DVec2, DVec3};

/// What one line (or one periodic image of it) adds at one sample point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Term {
    /// `E - ln W`: the weight is `exp(-exponent)`.
    pub(crate) exponent: f64,
    /// The line's linear value there.
    pub(crate) value: DVec3,
    /// The value's derivatives along the sample's two parameter directions.
    pub(crate) value_grad: [DVec3; 2],
    /// The exponent's derivatives along the same two directions.
    pub(crate) exponent_grad: DVec2,
}

/// The weighted sums of one sample, all relative to `exp(-shift)` where `shift` is the
/// smallest exponent seen so far (online softmax), so no sample is 0/0 for any sigma.
#[derive(Clone, Copy, Debug)]
pub(crate) struct OnlineSums {
    shift: f64,
    weight: f64,
    value: DVec3,
    /// `sum w dE`, per direction.
    exponent_grad: DVec2,
    /// `sum w (dv - v dE)`, per direction.
    value_grad: [DVec3; 2],
}

impl Default for OnlineSums {
    fn default() -> Self {
        OnlineSums {
            shift: f64::INFINITY,
            weight: 0.0,
            value: DVec3::ZERO,
            exponent_grad: DVec2::ZERO,
            value_grad: [DVec3::ZERO; 2],
        }
    }
}

impl OnlineSums {
    /// Adds one term.
    pub(crate) fn add(&mut self, term: &Term) {
        if term.exponent < self.shift {
            // A new largest term: rescale what was summed so far (0 on the first term).
            let scale = (term.exponent - self.shift).exp();
            self.weight *= scale;
            self.value *= scale;
            self.exponent_grad *= scale;
            self.value_grad[0] *= scale;
            self.value_grad[1] *= scale;
            self.shift = term.exponent;
        }
        let w = (self.shift - term.exponent).exp();
        self.weight += w;
        self.value += term.value * w;
        self.exponent_grad += term.exponent_grad * w;
        for axis in 0..2 {
            self.value_grad[axis] +=
                (term.value_grad[axis] - term.value * term.exponent_grad[axis]) * w;
        }
    }

    /// The weighted mean and its derivatives (quotient rule on the same sums).
    pub(crate) fn finish(self) -> Sample {
        let position = self.value / self.weight;
        Sample {
            position,
            du: (self.value_grad[0] + position * self.exponent_grad.x) / self.weight,
            dv: (self.value_grad[1] + position * self.exponent_grad.y) / self.weight,
        }
    }
}
