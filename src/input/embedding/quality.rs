//! How good a map from a mesh to a parameter domain is: folded triangles, and how evenly it
//! spreads the mesh's area.

use super::TriangleMesh;
use crate::model::{sphere_point, Topology};
use glam::DVec2;

/// The quality of a mesh's parametrization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapQuality {
    /// Triangles whose image in the domain is flat or turned the other way from most of the
    /// mesh's area: there the surface is torn.
    pub folded_faces: usize,
    /// Triangles in all (polygons count as fans).
    pub faces: usize,
    /// The 5th and 95th percentiles, over triangles weighted by their area in the mesh, of the
    /// ratio of a triangle's share of the domain's area to its share of the mesh's. 1 and 1
    /// for a map that keeps areas; far apart where one sigma cannot fit every part (a part
    /// with ratio 0.01 gets a tenth of the detail per unit of sigma).
    pub area_ratio: [f64; 2],
}

/// The quality of `uv` on `topology` for `mesh`.
pub(crate) fn map_quality(mesh: &TriangleMesh, uv: &[DVec2], topology: Topology) -> MapQuality {
    let areas = mesh.areas();
    let domain: Vec<f64> = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| uv[v as usize]);
            if topology == Topology::Sphere {
                let [a, b, c] = [a, b, c].map(sphere_point);
                a.dot(b.cross(c))
            } else {
                let (ab, ac) = (topology.wrap_delta(b - a), topology.wrap_delta(c - a));
                ab.perp_dot(ac)
            }
        })
        .collect();
    // A map mirrored as a whole (or a mesh wound inside out) is no fold: what disagrees with
    // most of the area is.
    let positive: f64 = domain.iter().filter(|d| **d > 0.0).sum();
    let negative: f64 = -domain.iter().filter(|d| **d < 0.0).sum::<f64>();
    let sign = if negative > positive { -1.0 } else { 1.0 };
    let domain: Vec<f64> = domain.into_iter().map(|d| sign * d).collect();
    let folded_faces = domain.iter().filter(|&&d| d <= 0.0 || d.is_nan()).count();
    let (mesh_total, domain_total): (f64, f64) =
        (areas.iter().sum(), domain.iter().map(|d| d.max(0.0)).sum());
    let mut ratios: Vec<(f64, f64)> = areas
        .iter()
        .zip(&domain)
        .filter(|(m, _)| **m > 0.0)
        .map(|(m, d)| ((d.max(0.0) / domain_total) / (m / mesh_total), *m))
        .collect();
    ratios.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let percentile = |p: f64| {
        let mut seen = 0.0;
        for &(ratio, weight) in &ratios {
            seen += weight;
            if seen >= p * mesh_total {
                return ratio;
            }
        }
        ratios.last().map_or(f64::NAN, |r| r.0)
    };
    MapQuality {
        folded_faces,
        faces: mesh.triangles.len(),
        area_ratio: [percentile(0.05), percentile(0.95)],
    }
}
