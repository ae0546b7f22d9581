//! Axis-aligned bounding boxes of point sets, as `(lowest, highest)` corners.

use glam::{DVec2, DVec3};

/// The corners of the box around `points`; `(inf, -inf)` for none.
pub(crate) fn bounds3(points: impl IntoIterator<Item = DVec3>) -> (DVec3, DVec3) {
    let start = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    points
        .into_iter()
        .fold(start, |(lo, hi), p| (lo.min(p), hi.max(p)))
}

/// The corners of the rectangle around `points`; `(inf, -inf)` for none.
pub(crate) fn bounds2(points: impl IntoIterator<Item = DVec2>) -> (DVec2, DVec2) {
    let start = (DVec2::INFINITY, DVec2::NEG_INFINITY);
    points
        .into_iter()
        .fold(start, |(lo, hi), q| (lo.min(q), hi.max(q)))
}
