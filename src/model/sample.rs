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
    /// Degenerate case: where the cross product vanishes, the normal is `(0, 0, 0)`. It
    /// vanishes where the surface is locally ruled or flat in one direction, as it is along a
    /// line at small sigma (the paper's flat spots); "vanishes" means below `1e-10` of
    /// `|dF/du|^2 + |dF/dv|^2`, where its direction is rounding noise. (Grids of the float32
    /// kernel form their normals in its lanes, with a threshold for float32's rounding:
    /// [`crate::eval::normal_writer::FourSamples::positions_normals`].)
    pub fn normal(&self) -> DVec3 {
        let n = self.du.cross(self.dv);
        let len = n.length();
        let scale = self.du.length_squared() + self.dv.length_squared();
        if len > 1e-10 * scale && len.is_finite() {
            n / len
        } else {
            DVec3::ZERO
        }
    }
}
