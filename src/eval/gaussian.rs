//! The anisotropic Gaussian of one line as a quadratic form, and which periodic images of it count.

use crate::eval::lanes::greater;
use crate::model::smoothness::inverse_square;
use crate::model::{LineGeometry, Smoothness, Topology};
use glam::DVec2;

/// The exponent of a line's Gaussian, `E(r) = a^2 / (2 sa^2) + b^2 / (2 s^2) = r^T Q r / 2`,
/// with `a = r . d` along the line and `b = r x d` across it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exponent {
    /// `Q_uu = d_u^2 / sa^2 + d_v^2 / s^2`.
    pub quu: f64,
    /// `Q_uv = d_u d_v (1 / sa^2 - 1 / s^2)`.
    pub quv: f64,
    /// `Q_vv = d_v^2 / sa^2 + d_u^2 / s^2`.
    pub qvv: f64,
    /// `det Q = 1 / (sa^2 s^2)`, kept exact rather than recomputed from the entries.
    pub det: f64,
}

impl Exponent {
    /// The form of one line at one smoothness.
    pub fn new(line: &LineGeometry, smoothness: Smoothness) -> Self {
        Exponent::with_scales(line.dir, line.sigma_along(smoothness), smoothness.sigma)
    }

    /// The form of a line in direction `d` whose Gaussian has standard deviations
    /// `sigma_along` along it and `sigma` across.
    pub fn with_scales(d: DVec2, sigma_along: f64, sigma: f64) -> Self {
        let along = inverse_square(sigma_along);
        let across = inverse_square(sigma);
        Exponent {
            quu: d.x * d.x * along + d.y * d.y * across,
            quv: d.x * d.y * (along - across),
            qvv: d.y * d.y * along + d.x * d.x * across,
            det: along * across,
        }
    }

    /// `E(r)`.
    pub fn at(&self, r: DVec2) -> f64 {
        0.5 * (self.quu * r.x * r.x + 2.0 * self.quv * r.x * r.y + self.qvv * r.y * r.y)
    }

    /// The gradient `(dE/du, dE/dv) = Q r`.
    pub fn gradient(&self, r: DVec2) -> DVec2 {
        DVec2::new(
            self.quu * r.x + self.quv * r.y,
            self.quv * r.x + self.qvv * r.y,
        )
    }
}

/// The offset from a line's midpoint to `q` through its nearest image (each periodic
/// component wrapped into [-1/2, 1/2)).
pub fn nearest_offset(topology: Topology, q: DVec2, mid: DVec2) -> DVec2 {
    topology.wrap_delta(q - mid)
}

/// The least exponent `E(r0 + k)` over a line's periodic images (at most `E(r0)`, where `r0`
/// is the nearest image's offset). Far from a line at small sigma, a long, thin Gaussian can
/// weigh far more at an image many periods along its axis than at the nearest one: the
/// images worth summing are those near this least exponent, not near `E(r0)`, which can
/// exceed it by millions.
pub fn least_image_exponent(topology: Topology, form: &Exponent, r0: DVec2) -> f64 {
    // The lattice points on either side of the real minimum of one axis.
    let around = |x: f64, center: f64| {
        let k = (center - x).floor();
        [x + k, x + k + 1.0]
    };
    match topology {
        Topology::Plane => form.at(r0),
        Topology::Cylinder | Topology::Sphere => {
            let center = -form.quv * r0.y / form.quu;
            around(r0.x, center)
                .into_iter()
                .map(|xu| form.at(DVec2::new(xu, r0.y)))
                .fold(form.at(r0), f64::min)
        }
        Topology::Torus => {
            // Each column of images at its best row; no column beyond E(r0) can do better.
            let budget = form.at(r0);
            let half_u = (2.0 * budget * form.qvv / form.det).sqrt();
            let lo = (-half_u - r0.x).ceil() as i64;
            let hi = (half_u - r0.x).floor() as i64;
            let mut least = budget;
            for ku in lo.min(0)..=hi.max(0) {
                let xu = r0.x + ku as f64;
                let center = -form.quv * xu / form.qvv;
                for xv in around(r0.y, center) {
                    least = least.min(form.at(DVec2::new(xu, xv)));
                }
            }
            least
        }
    }
}

/// Calls `visit(r)` for the offset `r = r0 + k` of every periodic image of a line whose
/// exponent is at most `budget`, and for `r0`, the nearest image's offset, whatever its
/// exponent. Callers set the budget from a term that is kept (the line's heaviest image,
/// [`least_image_exponent`], plus a slack): every image left out then weighs less than
/// `exp(-slack)` times it, relative to what is kept, as SPEC.md asks. The budget is absolute,
/// not a slack over `E(r0)`: far from a line at small sigma `E(r0)` can pass 1e17, where
/// adding a slack of 40 to it is lost to rounding. The ranges come from minimizing the
/// quadratic form exactly over each free axis, so a long, thin Gaussian costs no more images
/// than it needs. On the plane only `r0` itself is visited.
pub fn for_each_image(
    topology: Topology,
    form: &Exponent,
    r0: DVec2,
    budget: f64,
    mut visit: impl FnMut(DVec2),
) {
    // The integer shifts k with |start + k - center| <= half_width, and 0 (r0's own) when
    // `with_zero`: added on its own, not by widening the range, so that a heaviest image
    // many periods away costs no walk over the images between.
    let shifts = |start: f64, center: f64, half_width: f64, with_zero: bool| {
        let lo = (center - half_width - start).ceil() as i64;
        let hi = (center + half_width - start).floor() as i64;
        let zero = (with_zero && !(lo..=hi).contains(&0)).then_some(0);
        zero.into_iter().chain(lo..=hi)
    };
    match topology {
        Topology::Plane => visit(r0),
        // The sphere's own evaluator never asks; its chart wraps in u as the cylinder does.
        Topology::Cylinder | Topology::Sphere => {
            // v is fixed; E as a function of x_u is minimal at -Q_uv x_v / Q_uu.
            let center = -form.quv * r0.y / form.quu;
            let floor = 0.5 * r0.y * r0.y * form.det / form.quu;
            let half = (2.0 * greater(budget - floor, 0.0) / form.quu).sqrt();
            for k in shifts(r0.x, center, half, true) {
                visit(DVec2::new(r0.x + k as f64, r0.y));
            }
        }
        Topology::Torus => {
            // Minimized over x_v, E(x_u) = x_u^2 det / (2 Q_vv).
            let half_u = (2.0 * budget * form.qvv / form.det).sqrt();
            for ku in shifts(r0.x, 0.0, half_u, true) {
                let xu = r0.x + ku as f64;
                let center = -form.quv * xu / form.qvv;
                let floor = 0.5 * xu * xu * form.det / form.qvv;
                let half_v = (2.0 * greater(budget - floor, 0.0) / form.qvv).sqrt();
                // Column 0 holds r0, which is always visited.
                if budget < floor && ku != 0 {
                    continue;
                }
                for kv in shifts(r0.y, center, half_v, ku == 0) {
                    visit(DVec2::new(xu, r0.y + kv as f64));
                }
            }
        }
    }
}
