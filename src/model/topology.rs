//! The parameter domains: plane, cylinder (u periodic), torus (u and v periodic) and sphere.

use crate::model::error::Error;
use core::str::FromStr;
use glam::DVec2;

/// The topology of the parameter domain. Periodic axes have period 1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Topology {
    /// u and v open (the paper's Fig. 2, 3, 4). The default.
    #[default]
    Plane,
    /// u periodic, v open (Fig. 5, 7).
    Cylinder,
    /// u and v periodic: a closed surface (Fig. 6).
    Torus,
    /// The parameter sphere ([`sphere_point`](crate::sphere_point)): a closed surface with no seam and no pole.
    /// `(u, v)` are longitude (period 1) and latitude (0 at the south pole, 1 at the north);
    /// distances are measured in 3-D on the sphere itself, so the chart's seam and poles leave
    /// no trace on the surface.
    Sphere,
}

impl Topology {
    /// Whether the u axis wraps around.
    pub fn periodic_u(self) -> bool {
        matches!(
            self,
            Topology::Cylinder | Topology::Torus | Topology::Sphere
        )
    }

    /// Whether the v axis wraps around.
    pub fn periodic_v(self) -> bool {
        matches!(self, Topology::Torus)
    }

    /// The name used in options objects: `"plane"`, `"cylinder"`, `"torus"` or `"sphere"`.
    pub fn name(self) -> &'static str {
        match self {
            Topology::Plane => "plane",
            Topology::Cylinder => "cylinder",
            Topology::Torus => "torus",
            Topology::Sphere => "sphere",
        }
    }

    /// Wraps a parameter difference into [-1/2, 1/2) on periodic axes: the short way round.
    pub fn wrap_delta(self, delta: DVec2) -> DVec2 {
        let wrap = |x: f64| x - (x + 0.5).floor();
        DVec2::new(
            if self.periodic_u() {
                wrap(delta.x)
            } else {
                delta.x
            },
            if self.periodic_v() {
                wrap(delta.y)
            } else {
                delta.y
            },
        )
    }

    /// Wraps a parameter point into [0, 1) on periodic axes.
    pub fn wrap_point(self, q: DVec2) -> DVec2 {
        DVec2::new(
            if self.periodic_u() {
                wrap_unit(q.x)
            } else {
                q.x
            },
            if self.periodic_v() {
                wrap_unit(q.y)
            } else {
                q.y
            },
        )
    }
}

/// `x` wrapped into [0, 1): `x - floor(x)`, which can round up to exactly 1.0 for tiny
/// negative `x`, folded back to 0.
pub(crate) fn wrap_unit(x: f64) -> f64 {
    let w = x - x.floor();
    if w >= 1.0 {
        0.0
    } else {
        w
    }
}

impl FromStr for Topology {
    type Err = Error;

    fn from_str(name: &str) -> Result<Self, Error> {
        match name {
            "plane" => Ok(Topology::Plane),
            "cylinder" => Ok(Topology::Cylinder),
            "torus" => Ok(Topology::Torus),
            "sphere" => Ok(Topology::Sphere),
            other => Err(Error::UnknownTopology(other.to_string())),
        }
    }
}
