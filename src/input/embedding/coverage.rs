//! Which samples of a grid fall on the mesh: for open meshes, whose parameter image covers
//! only part of the domain, the rest of a grid is extrapolation with no data under it.

use super::TriangleMesh;
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Topology;
use glam::DVec2;

/// [`grid_coverage`] of all of `mesh`'s faces, `uv` per mesh vertex.
pub(crate) fn mesh_coverage(
    mesh: &PolygonMesh,
    uv: &[DVec2],
    topology: Topology,
    grid: (usize, usize),
) -> Vec<bool> {
    let faces: Vec<u32> = (0..mesh.face_count() as u32).collect();
    let triangles = TriangleMesh::new(mesh, &faces);
    let local: Vec<DVec2> = triangles
        .mesh_vertex
        .iter()
        .map(|&v| uv[v as usize])
        .collect();
    grid_coverage(&triangles, &local, topology, grid, 1.0)
}

/// For each sample of an `nu x nv` grid on `topology` (vertex `j * nu + i`, as in grids),
/// whether it lies in the parameter image of some triangle of `mesh` under `uv`, or within
/// `margin` grid steps of one (so that the grid's own triangles reach the mesh's boundary).
fn grid_coverage(
    mesh: &TriangleMesh,
    uv: &[DVec2],
    topology: Topology,
    (nu, nv): (usize, usize),
    margin: f64,
) -> Vec<bool> {
    let (periodic_u, periodic_v) = (topology.periodic_u(), topology.periodic_v());
    if topology == Topology::Sphere {
        return vec![true; nu * nv];
    }
    let step = DVec2::new(
        1.0 / if periodic_u { nu } else { nu - 1 } as f64,
        1.0 / if periodic_v { nv } else { nv - 1 } as f64,
    );
    let mut covered = vec![false; nu * nv];
    for t in &mesh.triangles {
        let a = uv[t[0] as usize];
        // The other corners the short way round a periodic axis, as lines are.
        let b = a + topology.wrap_delta(uv[t[1] as usize] - a);
        let c = a + topology.wrap_delta(uv[t[2] as usize] - a);
        let area = (b - a).perp_dot(c - a);
        if area.abs() <= 0.0 || area.is_nan() {
            continue;
        }
        let lo = a.min(b).min(c) - margin * step;
        let hi = a.max(b).max(c) + margin * step;
        if !(lo.is_finite() && hi.is_finite()) {
            continue;
        }
        // Samples of the triangle's box: within the grid on an open axis, at most one period
        // on a periodic one (parameters far outside the domain cost nothing more).
        let span = |lo: f64, hi: f64, step: f64, n: usize, periodic: bool| {
            let (first, last) = ((lo / step).floor(), (hi / step).ceil());
            if periodic {
                (first as i64, (last as i64).min(first as i64 + n as i64))
            } else {
                (first.max(0.0) as i64, last.min(n as f64 - 1.0) as i64)
            }
        };
        let (i0, i1) = span(lo.x, hi.x, step.x, nu, periodic_u);
        let (j0, j1) = span(lo.y, hi.y, step.y, nv, periodic_v);
        for jj in j0..=j1 {
            for ii in i0..=i1 {
                let (Some(i), Some(j)) = (
                    wrap_index(ii, nu, periodic_u),
                    wrap_index(jj, nv, periodic_v),
                ) else {
                    continue;
                };
                let q = DVec2::new(ii as f64, jj as f64) * step;
                if near_triangle(q, [a, b, c], area, margin * step.max_element()) {
                    covered[j * nu + i] = true;
                }
            }
        }
    }
    covered
}

/// The grid index of `k` steps along an axis of `n` samples: wrapped on a periodic axis,
/// `None` off the end of another.
fn wrap_index(k: i64, n: usize, periodic: bool) -> Option<usize> {
    if periodic {
        Some(k.rem_euclid(n as i64) as usize)
    } else {
        (0..n as i64).contains(&k).then_some(k as usize)
    }
}

/// Whether `q` is inside triangle `[a, b, c]` (signed area `area`) or within `reach` of it.
fn near_triangle(q: DVec2, [a, b, c]: [DVec2; 3], area: f64, reach: f64) -> bool {
    let edges = [(a, b), (b, c), (c, a)];
    let inside = edges
        .iter()
        .all(|&(p, r)| (r - p).perp_dot(q - p) * area.signum() >= 0.0);
    inside
        || edges.iter().any(|&(p, r)| {
            let d = r - p;
            let t = ((q - p).dot(d) / d.length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            (q - (p + t * d)).length() <= reach
        })
}
