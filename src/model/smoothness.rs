//! The two parameters of the surface: sigma (smoothness) and stretch (Gaussian elongation).

use crate::model::error::{check_non_negative, check_positive, Error, Number};

/// The stretch used when none is given: `sigma_along = sigma + 0.5 * L`.
pub const DEFAULT_STRETCH: f64 = 0.5;

/// The largest sigma and stretch on a periodic topology (cylinder, torus): a line counts once
/// per image within reach of its Gaussian, so the work grows with sigma, and beyond one period
/// the surface is already the mean around that axis.
pub const MAX_PERIODIC_SIGMA: f64 = 10.0;

/// How smooth the surface is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Smoothness {
    /// Standard deviation of every Gaussian across its line, in parameter units (data units for
    /// a height field). Small follows the lines and keeps sharp edges; large gives a smooth
    /// global shape. No default: it depends on the data. Must be finite and > 0, and a surface
    /// takes it within the range `Smoothness::checked_for` states.
    pub sigma: f64,
    /// How much each Gaussian is stretched along its line: `sigma_along = sigma + stretch * L`,
    /// with `L` the line's parameter length. Default [`DEFAULT_STRETCH`] (0.5). Must be finite
    /// and >= 0; 0 gives round Gaussians at the line midpoints.
    pub stretch: f64,
}

impl Smoothness {
    /// A validated smoothness with the default stretch.
    pub fn new(sigma: f64) -> Result<Self, Error> {
        Smoothness {
            sigma,
            stretch: DEFAULT_STRETCH,
        }
        .validated()
    }

    /// The same sigma with another stretch, validated.
    pub fn with_stretch(self, stretch: f64) -> Result<Self, Error> {
        Smoothness { stretch, ..self }.validated()
    }

    /// The standard deviation of a line's Gaussian along the line, `sigma + stretch * length`,
    /// for a line of parameter length `length`.
    pub(crate) fn sigma_along(self, length: f64) -> f64 {
        self.sigma + self.stretch * length
    }

    /// Returns `self` if sigma > 0 and stretch >= 0 (both finite), else the error naming which.
    pub fn validated(self) -> Result<Self, Error> {
        check_positive("sigma", self.sigma)?;
        check_non_negative("stretch", self.stretch)?;
        Ok(self)
    }

    /// Returns `self` if it also suits lines whose parameters span `extent` (the larger side of
    /// their box) on a topology `periodic` or not: sigma from 1e-6 of the extent (and at least
    /// 1e-15: the float32 kernel's exponents leave its range below, and the surface comes out
    /// NaN) to 1e6 times it, or [`MAX_PERIODIC_SIGMA`] on a periodic axis, which also bounds
    /// stretch there. SPEC.md's accuracy holds from 1e-4 to 10 times the domain.
    ///
    /// `longest` is the longest line's parameter length: off the periodic axes the Gaussian
    /// along it, `sigma + stretch * longest`, is held to the same 1e6 times the extent (beyond,
    /// it is as flat along the line as it can be, and far beyond it overflows to infinity).
    pub(crate) fn checked_for(
        self,
        extent: f64,
        periodic: bool,
        longest: f64,
    ) -> Result<Self, Error> {
        let smoothness = self.validated()?;
        let extent = if extent > 0.0 { extent } else { 1.0 };
        let low = (1e-6 * extent).max(1e-15);
        let high = if periodic {
            MAX_PERIODIC_SIGMA
        } else {
            1e6 * extent
        };
        if !(low..=high).contains(&smoothness.sigma) {
            return Err(Error::InvalidArgument {
                argument: "sigma",
                message: format!(
                    "{} is outside the range these lines take, {} to {}{}",
                    Number(smoothness.sigma),
                    Number(low),
                    Number(high),
                    if periodic {
                        " (a periodic topology takes at most 10)"
                    } else {
                        " (1e-6 to 1e6 times the extent of their parameters)"
                    }
                ),
            });
        }
        let along = smoothness.sigma_along(longest);
        if !periodic && along > high {
            return Err(Error::InvalidArgument {
                argument: "stretch",
                message: format!(
                    "{} makes the Gaussian along the longest line ({} long) {} wide, more than \
                     the {} these lines take (1e6 times the extent of their parameters)",
                    Number(smoothness.stretch),
                    Number(longest),
                    Number(along),
                    Number(high)
                ),
            });
        }
        if periodic && smoothness.stretch > MAX_PERIODIC_SIGMA {
            return Err(Error::InvalidArgument {
                argument: "stretch",
                message: format!(
                    "{} is more than the {MAX_PERIODIC_SIGMA} a periodic topology takes",
                    Number(smoothness.stretch)
                ),
            });
        }
        Ok(smoothness)
    }
}

/// `1 / s^2` for a standard deviation `s`: the exponent `x^2 / s^2` of a Gaussian in units of
/// its curvature (the quadratic forms of the flat domains).
pub(crate) fn inverse_square(s: f64) -> f64 {
    1.0 / (s * s)
}

/// `1 / (2 s^2)`: the coefficient of `x^2` in the exponent `x^2 / (2 s^2)` of a Gaussian of
/// standard deviation `s` (culling bounds and the sphere's chords).
pub(crate) fn half_inverse_square(s: f64) -> f64 {
    0.5 / (s * s)
}
