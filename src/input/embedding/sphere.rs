//! A closed genus-0 mesh onto the sphere: punctured, embedded in a triangle, lifted by inverse
//! stereographic projection, then relaxed towards equal area ratios without a fold.

use super::reweight::{reweighted, shares, Spread};
use super::TriangleMesh;
use crate::model::{sphere_uv, Error};
use glam::{DVec2, DVec3};

/// Vertex moves the area relaxation makes at most, over all its sweeps: its moves are local,
/// so it polishes what the reweighted embeddings (global moves) leave, and needs more sweeps
/// the finer the mesh is; this bounds its time (about 9 ms a sweep for 30,000 vertices
/// natively, 200 sweeps).
const MOVES: usize = 6_000_000;

/// Sweeps at least and at most, whatever the mesh's size.
const SWEEPS: (usize, usize) = (200, 2000);

/// Parameters on the sphere (longitude, latitude as [`sphere_uv`] gives them) for every
/// vertex of `mesh`, a closed surface of genus 0. No triangle is folded: the start is a Tutte
/// embedding, and each move of the relaxation is taken only where it keeps its triangles
/// positively oriented.
pub(crate) fn sphere_map(mesh: &TriangleMesh) -> Result<Vec<DVec2>, Error> {
    let share = shares(&mesh.areas());
    // The start nearest equal areas is relaxed; the others are squeezed where it is not.
    let best = lifted_tutte(mesh, &share)
        .into_iter()
        .map(|points| (Spread::of(&volumes(mesh, &points), &share), points))
        .min_by(|a, b| {
            (a.0.folds, a.0.energy)
                .partial_cmp(&(b.0.folds, b.0.energy))
                .unwrap_or(core::cmp::Ordering::Equal)
        });
    let points = best.map_or_else(Vec::new, |(_, points)| relax(mesh, &share, points));
    let folded = if points.is_empty() {
        mesh.triangles.len()
    } else {
        mesh.triangles.iter().filter(|t| folded(&points, t)).count()
    };
    if folded > 0 {
        // A protrusion many times longer than wide is squeezed exponentially by the start,
        // below what float64 resolves.
        return Err(Error::InvalidArgument {
            argument: "parametrization",
            message: format!(
                "\"sphere-map\" left {folded} of {} triangles folded: the mesh has parts too \
                 long and thin for it (a protrusion many times longer than wide)",
                mesh.triangles.len()
            ),
        });
    }
    Ok(points.into_iter().map(sphere_uv).collect())
}

/// The starts, one for each of a few holes: the mesh without one triangle, embedded in that
/// triangle (Tutte, with the weights of [`TriangleMesh::edge_weights`]), lifted to the unit
/// sphere and reweighted ([`reweighted`]) until its areas are spread as evenly as the rounds
/// reach. Each is a Tutte embedding with positive weights, so none folds.
fn lifted_tutte(mesh: &TriangleMesh, share: &[f64]) -> Vec<Vec<DVec3>> {
    let areas = mesh.areas();
    // The largest triangle, with areas equal to rounding taken as equal (the first of them),
    // so that a rigid motion of the mesh does not change which; then the triangles farthest
    // from it and from both: a protrusion far from the hole is squeezed most, and which part
    // is far depends on where the hole is.
    let largest = areas.iter().copied().fold(0.0, f64::max);
    let key = |t: usize| (areas[t] / largest * 1e6).round() as i64;
    let first = (0..areas.len()).min_by_key(|&t| (-key(t), t)).unwrap_or(0);
    let centre = |t: usize| {
        mesh.triangles[t]
            .iter()
            .map(|&v| mesh.positions[v as usize])
            .sum::<DVec3>()
    };
    let farthest = |from: &[usize]| {
        (0..areas.len())
            .max_by(|&a, &b| {
                let d = |t: usize| {
                    from.iter()
                        .map(|&f| (centre(t) - centre(f)).length())
                        .fold(f64::INFINITY, f64::min)
                };
                d(a).total_cmp(&d(b)).then(b.cmp(&a))
            })
            .unwrap_or(0)
    };
    let second = farthest(&[first]);
    let third = farthest(&[first, second]);
    let mut holes = vec![first, second, third];
    holes.dedup();
    holes
        .into_iter()
        .map(|hole| embedded_from(mesh, hole, share))
        .filter(|(lift, _)| lift.folds == 0)
        .map(|(_, points)| points)
        .collect()
}

/// [`lifted_tutte`] with the hole at triangle `hole`: the most even of the reweighted
/// embeddings.
fn embedded_from(mesh: &TriangleMesh, hole: usize, share: &[f64]) -> (Spread, Vec<DVec3>) {
    let [a, b, c] = mesh.triangles[hole];
    // Without the hole, the boundary runs a -> c -> b: the other way round its triangle.
    let mut fixed = vec![None; mesh.positions.len()];
    for (k, v) in [a, c, b].into_iter().enumerate() {
        let angle = core::f64::consts::TAU * k as f64 / 3.0;
        fixed[v as usize] = Some([angle.cos(), angle.sin()]);
    }
    let punctured = TriangleMesh {
        positions: mesh.positions.clone(),
        triangles: mesh
            .triangles
            .iter()
            .enumerate()
            .filter(|&(t, _)| t != hole)
            .map(|(_, t)| *t)
            .collect(),
        mesh_vertex: Vec::new(),
    };
    let mut pattern = None;
    let mapped = reweighted(mesh, &punctured.edge_weights(), share, |weights| {
        let plane = punctured.tutte::<2>(weights, &fixed, &mut pattern).ok()?;
        let (_, points) = best_lift(mesh, &plane, share);
        let domain = volumes(mesh, &points);
        Some((points, domain))
    });
    mapped.unwrap_or((Spread::WORST, Vec::new()))
}

/// The lift of `plane` to the sphere at the scale that makes the best [`Spread`].
fn best_lift(mesh: &TriangleMesh, plane: &[[f64; 2]], share: &[f64]) -> (Spread, Vec<DVec3>) {
    // Scales from e^-6 to e^6 of the hole's triangle (circumradius 1), then finer around the
    // best: the energy, not a statistic of the points, decides.
    let at = |log_scale: f64| {
        let points = lift(plane, log_scale.exp());
        (Spread::of(&volumes(mesh, &points), share), points)
    };
    let mut best = (at(0.0).0, 0.0);
    for k in -12..=12 {
        let x = 0.5 * f64::from(k);
        let l = at(x).0;
        if l.better_than(&best.0) {
            best = (l, x);
        }
    }
    for k in -5..=5 {
        let x = best.1 + 0.1 * f64::from(k);
        let l = at(x).0;
        if l.better_than(&best.0) {
            best = (l, x);
        }
    }
    at(best.1)
}

/// Inverse stereographic projection from the north pole of a plane scaled by `scale`, mirrored so that a triangle counter-clockwise in the plane
/// is counter-clockwise seen from outside the sphere.
fn lift(plane: &[[f64; 2]], scale: f64) -> Vec<DVec3> {
    plane
        .iter()
        .map(|&[x, y]| {
            let p = DVec2::new(x, -y) * scale;
            let r2 = p.length_squared();
            DVec3::new(2.0 * p.x, 2.0 * p.y, r2 - 1.0) / (r2 + 1.0)
        })
        .collect()
}

/// [`volume`] of every triangle of `mesh` at `points`.
fn volumes(mesh: &TriangleMesh, points: &[DVec3]) -> Vec<f64> {
    mesh.triangles
        .iter()
        .map(|t| {
            volume(
                points[t[0] as usize],
                points[t[1] as usize],
                points[t[2] as usize],
            )
        })
        .collect()
}

/// Whether triangle `t` is flat or reversed on the sphere.
fn folded(points: &[DVec3], t: &[u32; 3]) -> bool {
    let v = volume(
        points[t[0] as usize],
        points[t[1] as usize],
        points[t[2] as usize],
    );
    v <= 0.0 || v.is_nan()
}

/// `a . (b x c)`: six times the signed volume of the tetrahedron from the centre, positive
/// when the triangle runs counter-clockwise seen from outside.
fn volume(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    a.dot(b.cross(c))
}

/// Moves the points on the sphere, vertex by vertex, down the energy
/// `sum over triangles of share_mesh^2 / share_sphere`, whose minimum (for a fixed total) has
/// every triangle's share of the sphere equal to its share of the mesh's area, and which is
/// infinite for a flat or reversed triangle: a move is kept only if it lowers the energy of
/// the vertex's triangles, so none ever folds.
fn relax(mesh: &TriangleMesh, share: &[f64], mut points: Vec<DVec3>) -> Vec<DVec3> {
    // Each vertex's triangles as the other two corners, in order, and the triangle's share:
    // vertex v's are `ring[starts[v]..starts[v + 1]]`.
    let mut starts = vec![0usize; points.len() + 1];
    for tri in &mesh.triangles {
        for &v in tri {
            starts[v as usize + 1] += 1;
        }
    }
    for v in 0..points.len() {
        starts[v + 1] += starts[v];
    }
    let mut ring = vec![(0u32, 0u32, 0.0); starts[points.len()]];
    let mut filled = starts.clone();
    for (tri, &s) in mesh.triangles.iter().zip(share) {
        for k in 0..3 {
            let v = tri[k] as usize;
            ring[filled[v]] = (tri[(k + 1) % 3], tri[(k + 2) % 3], s);
            filled[v] += 1;
        }
    }
    let term = |vol: f64, s: f64| -> (f64, f64) {
        if vol > 0.0 {
            (s * s / vol, -s * s / (vol * vol))
        } else {
            (f64::INFINITY, 0.0)
        }
    };
    let mut previous = f64::INFINITY;
    let mut stalls = 0;
    let mut total: f64 = volumes(mesh, &points).iter().sum();
    for _ in 0..(MOVES / points.len().max(1)).clamp(SWEEPS.0, SWEEPS.1) {
        for v in 0..points.len() {
            let around = &ring[starts[v]..starts[v + 1]];
            let local = |x: DVec3, points: &[DVec3]| {
                let mut e = 0.0;
                for &(j, k, s) in around {
                    let vol = volume(x, points[j as usize], points[k as usize]) / total;
                    e += term(vol, s).0;
                }
                e
            };
            let x = points[v];
            let (mut gradient, mut here) = (DVec3::ZERO, 0.0);
            let mut reach = f64::INFINITY;
            for &(j, k, s) in around {
                let (pj, pk) = (points[j as usize], points[k as usize]);
                let (e, de) = term(volume(x, pj, pk) / total, s);
                here += e;
                gradient += de * pj.cross(pk) / total;
                reach = reach.min((pj - x).length()).min((pk - x).length());
            }
            let tangent = gradient - gradient.dot(x) * x;
            let length = tangent.length();
            if length > 0.0 && here.is_finite() {
                let mut step = 0.25 * reach / length;
                for _ in 0..6 {
                    let moved = (x - step * tangent).normalize();
                    if local(moved, &points) < here {
                        points[v] = moved;
                        break;
                    }
                    step *= 0.5;
                }
            }
        }
        let swept = volumes(mesh, &points);
        total = swept.iter().sum();
        // Stop once three sweeps in a row gain almost nothing.
        let now = Spread::of(&swept, share).energy;
        stalls = if now > previous * (1.0 - 1e-4) {
            stalls + 1
        } else {
            0
        };
        if stalls == 3 {
            break;
        }
        previous = previous.min(now);
    }
    points
}
