//! The planar parametrization of SPEC.md (the paper's eqs. 20-25): u, v proportional to x, y.

use crate::model::bounding_box::bounds2;
use crate::model::error::Error;
use glam::{DVec2, DVec3};

/// A rectangle in the data's x, y that maps onto the unit parameter square.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarDomain {
    /// Smallest x; maps to u = 0.
    pub x_min: f64,
    /// Largest x; maps to u = 1.
    pub x_max: f64,
    /// Smallest y; maps to v = 0.
    pub y_min: f64,
    /// Largest y; maps to v = 1.
    pub y_max: f64,
}

impl PlanarDomain {
    /// A validated domain: both extents finite and positive.
    pub fn new(x_min: f64, x_max: f64, y_min: f64, y_max: f64) -> Result<Self, Error> {
        for (axis, min, max) in [("x", x_min, x_max), ("y", y_min, y_max)] {
            if !(min.is_finite() && max.is_finite() && max > min) {
                return Err(Error::DegenerateDomain { axis, min, max });
            }
        }
        Ok(PlanarDomain {
            x_min,
            x_max,
            y_min,
            y_max,
        })
    }

    /// The x, y bounding box of some points. Fails when the points have no extent in x or in
    /// y (for example lines that all lie in one vertical plane): give the domain then.
    pub fn bounding<'a>(points: impl IntoIterator<Item = &'a DVec3>) -> Result<Self, Error> {
        let (lo, hi) = bounds2(points.into_iter().map(|p| p.truncate()));
        // Named after the points, not `bounds`: the caller gave no bounds.
        PlanarDomain::new(lo.x, hi.x, lo.y, hi.y).map_err(|error| match error {
            Error::DegenerateDomain { axis, min, max } => Error::InvalidArgument {
                argument: "p0, p1",
                message: format!(
                    "the points have no extent in {axis} (from {min} to {max}), so they span no \
                     domain to map; give uv0 and uv1, or options.bounds"
                ),
            },
            other => other,
        })
    }

    /// Parameter coordinates of one point: `u = (x - x_min) / (x_max - x_min)`, likewise v.
    pub fn uv(&self, p: DVec3) -> DVec2 {
        DVec2::new(
            (p.x - self.x_min) / (self.x_max - self.x_min),
            (p.y - self.y_min) / (self.y_max - self.y_min),
        )
    }

    /// Parameter coordinates of many points.
    pub fn map(&self, points: &[DVec3]) -> Vec<DVec2> {
        points.iter().map(|&p| self.uv(p)).collect()
    }
}
