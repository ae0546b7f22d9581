//! The sphere domain: parameters on a sphere of circumference 1, distances measured in 3-D.
//!
//! Closed objects with no boundary (an icosphere, a scanned figure) have no chart on a plane,
//! cylinder or torus without a seam or a pole where the surface pinches. Here the parameters
//! live on the sphere itself. A line's parameter endpoints `(u, v)` (longitude and latitude,
//! [`sphere_point`]) become points `s0`, `s1` of a sphere of radius [`SPHERE_RADIUS`] =
//! `1 / (2 pi)` (its equator has length 1, the period of the other domains, so sigma means the
//! same), and SPEC.md's kernel is applied in 3-D to the chord between them: `r = s - m`,
//! `a = r . d`, `b = |r - a d|`, with `m`, `d` and `L` the chord's midpoint, direction and
//! length; `sigma_along = sigma + stretch L` and the linear value `Pm + (a / D) dP` as in
//! SPEC.md. Every Gaussian is a smooth function of the 3-D point `s`, so the surface is smooth
//! everywhere on the sphere: no seam at u = 0, nothing special at the poles, and turning the
//! parameter sphere turns nothing on the surface (tested).
//!
//! What it assumes: a chord runs below the sphere by `R (1 - cos(alpha / 2))` at its middle
//! (`alpha` the arc's angle, about `L^2 pi / 4`), so a line's Gaussian is a little weaker
//! halfway along than at its ends once that sag nears sigma, i.e. for arcs longer than about
//! `sqrt(sigma)`. Mesh edges are far shorter.
//!
//! Derivatives: a [`Sample`] of this domain holds `dF/ds` along the unit east and north
//! tangents of the parameter sphere (per unit of arc length) in `du` and `dv`: finite at the
//! poles, where `dF/du` itself vanishes, and oriented so that `du x dv` points the way
//! `dF/du x dF/dv` does everywhere else.

mod line;
mod tile;
mod walk;

pub(crate) use line::{Prepared, PreparedLine};
pub(crate) use walk::Scratch;
#[cfg(test)]
pub(crate) use walk::SPHERE_TILE;
