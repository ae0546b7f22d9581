//! One evaluated point of a surface: its position and its two parameter derivatives.

use glam::DVec3;

/// The surface at one parameter point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// `F(u, v)`.
    pub position: DVec3,
    /// `dF/du`, analytic (quotient rule on the same sums).
    pub du: DVec3,
    /// `dF/dv`, analytic.
    pub dv: DVec3,
}

impl Sample {
    /// The unit normal `normalize(dF/du x dF/dv)`.
    ///
    /// Degenerate case: where the cross product is exactly zero or not finite (a point where
    /// the surface folds, or a flat spot of a height field), the normal is `(0, 0, 0)`.
    pub fn normal(&self) -> DVec3 {
        let n = self.du.cross(self.dv);
        let len = n.length();
        if len > 0.0 && len.is_finite() {
            n / len
        } else {
            DVec3::ZERO
        }
    }
}
