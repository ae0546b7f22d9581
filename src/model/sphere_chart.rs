//! The sphere chart: parameters `(u, v)` as points of a sphere of circumference 1.
//!
//! `u` is the longitude (period 1) and `v` the polar angle from the south pole (0) to the
//! north pole (1). The sphere domain measures its Gaussians in 3-D between these points, so
//! its surfaces have no seam and nothing special at the poles (see the sphere engine).

use crate::model::topology::wrap_unit;
use core::f64::consts::{PI, TAU};
use glam::{DVec2, DVec3};

/// Radius of the parameter sphere: its equator has length 1.
pub const SPHERE_RADIUS: f64 = 1.0 / TAU;

/// The point of the parameter sphere at longitude `2 pi u` and polar angle `pi v` from the
/// south pole: `R (cos 2pi u sin pi v, sin 2pi u sin pi v, -cos pi v)`.
pub fn sphere_point(uv: DVec2) -> DVec3 {
    let (sin_lon, cos_lon) = (TAU * uv.x).sin_cos();
    let (sin_polar, cos_polar) = (PI * uv.y).sin_cos();
    SPHERE_RADIUS * DVec3::new(cos_lon * sin_polar, sin_lon * sin_polar, -cos_polar)
}

/// The unit east and north tangents at `(u, v)`; at a pole, the limits along meridian `u`.
/// `east x north` is the outward normal of the parameter sphere.
pub fn sphere_tangents(uv: DVec2) -> [DVec3; 2] {
    let (sin_lon, cos_lon) = (TAU * uv.x).sin_cos();
    let (sin_polar, cos_polar) = (PI * uv.y).sin_cos();
    [
        DVec3::new(-sin_lon, cos_lon, 0.0),
        DVec3::new(cos_lon * cos_polar, sin_lon * cos_polar, sin_polar),
    ]
}

/// The `(u, v)` of a direction from the sphere's centre: `u` in [0, 1), `v` in [0, 1].
/// Degenerate case: the zero vector gives the south pole `(0, 0)`.
pub fn sphere_uv(direction: DVec3) -> DVec2 {
    let length = direction.length();
    if length.is_nan() || length <= 0.0 {
        return DVec2::ZERO;
    }
    let u = wrap_unit(direction.y.atan2(direction.x) / TAU);
    let v = (-direction.z / length).clamp(-1.0, 1.0).acos() / PI;
    DVec2::new(u, v)
}
