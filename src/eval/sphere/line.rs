//! One line's chord on the parameter sphere and its Gaussian, and all lines at one smoothness.

use crate::eval::lanes::greater;
use crate::eval::online_sums::{OnlineSums, Term};
use crate::model::error::reserve;
use crate::model::smoothness::half_inverse_square;
use crate::model::{sphere_point, sphere_tangents, Error, LineSet, Sample, Smoothness};
use glam::{DVec2, DVec3};

/// One line's chord and coefficients at one smoothness.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PreparedLine {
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

impl PreparedLine {
    /// The coefficients of line `i` of a line set.
    pub(crate) fn new(lines: &LineSet, i: usize, smoothness: Smoothness) -> Self {
        let (line, geometry) = (&lines.lines()[i], &lines.geometry()[i]);
        let (s0, s1) = (sphere_point(line.uv0), sphere_point(line.uv1));
        let chord = s1 - s0;
        let length = chord.length();
        let sigma_along = smoothness.sigma_along(length);
        PreparedLine {
            mid: (s0 + s1) * 0.5,
            dir: if length > 0.0 {
                chord / length
            } else {
                DVec3::X
            },
            along: half_inverse_square(sigma_along),
            across: half_inverse_square(smoothness.sigma),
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
    pub(super) fn bounds(&self, center: DVec3, radius: f64) -> (f64, f64) {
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
pub struct Prepared {
    pub(super) lines: Vec<PreparedLine>,
}

impl Prepared {
    /// Prepares every line of `lines` (whose parameters are sphere `(u, v)`) at `smoothness`;
    /// [`Error::OutOfMemory`] if the memory for them cannot be had.
    pub fn new(lines: &LineSet, smoothness: Smoothness) -> Result<Self, Error> {
        let mut prepared = Vec::new();
        reserve(&mut prepared, lines.len(), "the prepared lines")?;
        prepared.extend((0..lines.len()).map(|i| PreparedLine::new(lines, i, smoothness)));
        Ok(Prepared { lines: prepared })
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
}
