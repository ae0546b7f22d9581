//! A disk-like mesh onto the plane: Tutte's embedding with the boundary on a circle.

use super::arap::arap;
use super::TriangleMesh;
use crate::model::Error;
use core::f64::consts::TAU;
use glam::DVec2;

/// Parameters in the unit square for every vertex of `mesh`, a disk (one boundary loop): the
/// boundary on the circle inscribed in the square, spaced by its 3-D arc length, and each
/// other vertex at the weighted mean of its neighbours. No triangle is folded.
pub(crate) fn disk_map(mesh: &TriangleMesh) -> Result<Vec<DVec2>, Error> {
    let loops = mesh.boundary_loops();
    let [boundary] = loops.as_slice() else {
        return Err(Error::InvalidArgument {
            argument: "parametrization",
            message: format!(
                "\"disk\" needs a mesh with one boundary loop; this part has {}",
                loops.len()
            ),
        });
    };
    let length = |k: usize| {
        let (a, b) = (boundary[k], boundary[(k + 1) % boundary.len()]);
        (mesh.positions[b as usize] - mesh.positions[a as usize]).length()
    };
    let total: f64 = (0..boundary.len()).map(length).sum();
    let mut fixed = vec![None; mesh.positions.len()];
    let mut along = 0.0;
    for (k, &v) in boundary.iter().enumerate() {
        // Counter-clockwise, the way the faces run along their boundary: the disk inside.
        let angle = TAU * along / total;
        fixed[v as usize] = Some([0.5 + 0.5 * angle.cos(), 0.5 + 0.5 * angle.sin()]);
        along += length(k);
    }
    let weights = mesh.edge_weights();
    let mut uv: Vec<DVec2> = mesh
        .tutte::<2>(&weights, &fixed, &mut None)?
        .into_iter()
        .map(DVec2::from)
        .collect();
    arap(mesh, &mut uv);
    let folded = mesh
        .triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| uv[v as usize]);
            let area = (b - a).perp_dot(c - a);
            area <= 0.0 || area.is_nan()
        })
        .count();
    if folded > 0 {
        // Tutte's theorem holds in exact arithmetic; flat or needle triangles can still
        // defeat it in float64.
        return Err(Error::InvalidArgument {
            argument: "parametrization",
            message: format!(
                "\"disk\" left {folded} of {} triangles folded: the mesh has flat or \
                 needle-thin triangles it cannot place",
                mesh.triangles.len()
            ),
        });
    }
    Ok(into_unit_square(uv))
}

/// `uv` turned so that it fills as much of the unit square as it can (of turns by whole
/// degrees, the one with the smallest bounding square, its longer side along u), scaled alike
/// in u and v (a map that keeps lengths still does) and centred in the square.
fn into_unit_square(uv: Vec<DVec2>) -> Vec<DVec2> {
    let extent = |angle: f64| {
        let (sin, cos) = angle.sin_cos();
        let turned = |p: DVec2| DVec2::new(cos * p.x + sin * p.y, -sin * p.x + cos * p.y);
        let lo = uv.iter().fold(DVec2::INFINITY, |a, p| a.min(turned(*p)));
        let hi = uv
            .iter()
            .fold(DVec2::NEG_INFINITY, |a, p| a.max(turned(*p)));
        hi - lo
    };
    let mut angle = (0..90)
        .map(|k| f64::from(k).to_radians())
        .min_by(|a, b| {
            extent(*a)
                .max_element()
                .total_cmp(&extent(*b).max_element())
        })
        .unwrap_or(0.0);
    let size = extent(angle);
    if size.y > size.x {
        angle += core::f64::consts::FRAC_PI_2;
    }
    let (sin, cos) = angle.sin_cos();
    let turned: Vec<DVec2> = uv
        .iter()
        .map(|p| DVec2::new(cos * p.x + sin * p.y, -sin * p.x + cos * p.y))
        .collect();
    let lo = turned.iter().fold(DVec2::INFINITY, |a, p| a.min(*p));
    let hi = turned.iter().fold(DVec2::NEG_INFINITY, |a, p| a.max(*p));
    let scale = 1.0 / (hi - lo).max_element().max(f64::MIN_POSITIVE);
    let offset = DVec2::splat(0.5) - 0.5 * (hi + lo) * scale;
    turned.into_iter().map(|p| p * scale + offset).collect()
}
