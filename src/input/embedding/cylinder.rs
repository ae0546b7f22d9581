//! An annulus (two boundary loops, genus 0) onto the cylinder: a periodic Tutte embedding.
//!
//! The mesh is cut open along a shortest path from one boundary loop to the other. On the
//! universal cover of the cylinder (a strip `0 <= v <= 1`, u unbounded) the cut-open mesh and
//! its translates by whole periods tile a strip whose boundaries are two straight lines; a
//! Tutte embedding with positive, symmetric weights of such a periodic graph, the boundary
//! vertices placed monotonically along the lines, is one-to-one (Floater's theorem applied to
//! the cover). In the cylinder's own coordinates that is: every vertex off the boundary at the
//! weighted mean of its neighbours, where a neighbour across the cut counts one period further
//! (the edge's jump), and u wrapped into [0, 1) at the end.

use super::reweight::{reweighted, shares};
use super::TriangleMesh;
use crate::model::topology::wrap_unit;
use crate::model::{Error, Topology};
use core::cmp::Ordering;
use glam::DVec2;
use std::collections::BinaryHeap;

/// Parameters on the cylinder (u in [0, 1), periodic; v in [0, 1], but for the tip of an
/// ear, a triangle with two edges on a boundary loop, just outside) for every vertex of
/// `mesh`, an annulus. The boundary loop holding the lowest-numbered boundary vertex goes to
/// v = 0 (a rule of the numbering, not of the geometry: the map of a renumbered mesh may be
/// the same one turned upside down), the other to v = 1, each spaced by its 3-D arc length
/// from where the cut meets it; the faces' orientation sets the direction u runs in, so that
/// triangles counter-clockwise on the mesh are counter-clockwise in (u, v). The weights are
/// then lowered where the map squeezes the mesh ([`reweighted`], as the sphere map does),
/// each round again a Tutte embedding: no triangle is folded.
pub(crate) fn cylinder_map(mesh: &TriangleMesh) -> Result<Vec<DVec2>, Error> {
    let loops = mesh.boundary_loops();
    let [first, second] = loops.as_slice() else {
        return Err(Error::InvalidArgument {
            argument: "parametrization",
            message: format!(
                "\"cylinder-map\" needs a mesh with two boundary loops (an annulus); this part \
                 has {}",
                loops.len()
            ),
        });
    };
    // The loops come in the order of their lowest vertex: `first` holds the lowest one.
    let (bottom, top) = (first.as_slice(), second.as_slice());
    let cut = shortest_cut(mesh, bottom, top).ok_or_else(|| Error::InvalidArgument {
        argument: "parametrization",
        message: "\"cylinder-map\" found no path between the two boundary loops through the \
                  mesh's interior"
            .into(),
    })?;
    let offsets = corner_offsets(mesh, &cut)?;
    let weights = mesh.edge_weights();
    let jumps = edge_jumps(mesh, &offsets, &weights);
    let fixed = boundary_positions(mesh, bottom, top, &cut);

    let share = shares(&mesh.areas());
    let mut pattern = None;
    let wrapped = |plane: Vec<[f64; 2]>| -> Vec<DVec2> {
        plane
            .into_iter()
            .map(|[u, v]| DVec2::new(wrap_unit(u), v))
            .collect()
    };
    let mut first = None;
    let best = reweighted(mesh, &weights, &share, |weights| {
        let plane = mesh
            .tutte_with_jumps::<2>(weights, &jumps, &fixed, &mut pattern)
            .ok()?;
        let uv = wrapped(plane);
        let domain = domain_areas(mesh, &uv);
        first.get_or_insert_with(|| domain.clone());
        Some((uv, domain))
    })
    .filter(|(spread, _)| spread.folds == 0);
    let Some((_, uv)) = best else {
        // Tutte's theorem holds in exact arithmetic; flat or needle triangles can still
        // defeat it in float64.
        let folded = first.map_or(mesh.triangles.len(), |domain| {
            domain.iter().filter(|a| folded(**a)).count()
        });
        return Err(Error::InvalidArgument {
            argument: "parametrization",
            message: format!(
                "\"cylinder-map\" left {folded} of {} triangles folded: the mesh has flat or \
                 needle-thin triangles it cannot place",
                mesh.triangles.len()
            ),
        });
    };
    Ok(uv)
}

/// A shortest path along the mesh's edges (by 3-D length) from a vertex of `bottom` to one of
/// `top`, every vertex between them off the boundary: the first vertex on `bottom`, the last
/// on `top`. Ties go to the lower vertex numbers.
fn shortest_cut(mesh: &TriangleMesh, bottom: &[u32], top: &[u32]) -> Option<Vec<u32>> {
    let n = mesh.positions.len();
    let neighbours = neighbours(mesh);
    // 0 off the boundary, 1 on `bottom`, 2 on `top`.
    let mut side = vec![0u8; n];
    bottom.iter().for_each(|&v| side[v as usize] = 1);
    top.iter().for_each(|&v| side[v as usize] = 2);
    let mut distance = vec![f64::INFINITY; n];
    let mut previous = vec![u32::MAX; n];
    let mut heap = BinaryHeap::new();
    for &v in bottom {
        distance[v as usize] = 0.0;
        heap.push(Visit(0.0, v));
    }
    while let Some(Visit(d, v)) = heap.pop() {
        if d > distance[v as usize] {
            continue;
        }
        if side[v as usize] == 2 {
            let mut path = vec![v];
            while previous[*path.last()? as usize] != u32::MAX {
                path.push(previous[*path.last()? as usize]);
            }
            path.reverse();
            return Some(path);
        }
        for &w in &neighbours[v as usize] {
            if side[w as usize] == 1 {
                continue;
            }
            let next = d + (mesh.positions[w as usize] - mesh.positions[v as usize]).length();
            if next < distance[w as usize] {
                distance[w as usize] = next;
                previous[w as usize] = v;
                heap.push(Visit(next, w));
            }
        }
    }
    None
}

/// A vertex to visit at a distance: the heap's order is the nearest first, then the lowest
/// vertex.
struct Visit(f64, u32);

impl PartialEq for Visit {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Visit {}

impl PartialOrd for Visit {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Visit {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// Each vertex's neighbours along edges, in increasing order.
fn neighbours(mesh: &TriangleMesh) -> Vec<Vec<u32>> {
    let mut around = vec![Vec::new(); mesh.positions.len()];
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            around[a as usize].push(b);
            around[b as usize].push(a);
        }
    }
    for list in &mut around {
        list.sort_unstable();
        list.dedup();
    }
    around
}

/// The period each triangle's corners are lifted by: 1 at a vertex of the cut where the
/// triangle lies on the cut's left (the side the faces' orientation puts on the left of the
/// path walked from its first vertex to its last), 0 elsewhere.
fn corner_offsets(mesh: &TriangleMesh, cut: &[u32]) -> Result<Vec<[u8; 3]>, Error> {
    let mut offsets = vec![[0u8; 3]; mesh.triangles.len()];
    let mut cut_edges: Vec<(u32, u32)> = cut.windows(2).map(|w| key(w[0], w[1])).collect();
    cut_edges.sort_unstable();
    let is_cut = |a: u32, b: u32| cut_edges.binary_search(&key(a, b)).is_ok();
    let mut fans = vec![Vec::new(); mesh.positions.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for &v in tri {
            fans[v as usize].push(t as u32);
        }
    }
    for (k, &c) in cut.iter().enumerate() {
        let fan = &fans[c as usize];
        let corner = |t: u32| {
            let tri = mesh.triangles[t as usize];
            let i = tri.iter().position(|&x| x == c).unwrap_or(0);
            (i, tri[(i + 1) % 3], tri[(i + 2) % 3])
        };
        // The fan's triangles in groups joined across edges at `c` that are not cut edges:
        // one group each side of the cut.
        let mut group: Vec<usize> = (0..fan.len()).collect();
        fn root(group: &mut [usize], mut a: usize) -> usize {
            while group[a] != a {
                group[a] = group[group[a]];
                a = group[a];
            }
            a
        }
        let mut spokes: Vec<(u32, usize)> = Vec::with_capacity(2 * fan.len());
        for (f, &t) in fan.iter().enumerate() {
            let (_, next, last) = corner(t);
            spokes.extend([(next, f), (last, f)]);
        }
        spokes.sort_unstable();
        for pair in spokes.chunk_by(|a, b| a.0 == b.0) {
            if pair.len() == 2 && !is_cut(c, pair[0].0) {
                let (a, b) = (root(&mut group, pair[0].1), root(&mut group, pair[1].1));
                group[a] = b;
            } else if pair.len() > 2 {
                return Err(not_manifold(c));
            }
        }
        let roots: Vec<usize> = (0..fan.len()).map(|f| root(&mut group, f)).collect();
        let mut distinct = roots.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if distinct.len() != 2 {
            return Err(not_manifold(c));
        }
        // The triangle that runs along the cut edge in the cut's direction lies on its left.
        let mut left = None;
        for (f, &t) in fan.iter().enumerate() {
            let (_, next, last) = corner(t);
            let along = (k + 1 < cut.len() && next == cut[k + 1]) || (k > 0 && last == cut[k - 1]);
            if along {
                debug_assert!(
                    left.is_none_or(|l| l == roots[f]),
                    "both cut edges on one side"
                );
                left = Some(roots[f]);
            }
        }
        let left = left.ok_or_else(|| not_manifold(c))?;
        for (f, &t) in fan.iter().enumerate() {
            if roots[f] == left {
                let (i, _, _) = corner(t);
                offsets[t as usize][i] = 1;
            }
        }
    }
    Ok(offsets)
}

fn not_manifold(v: u32) -> Error {
    Error::InvalidArgument {
        argument: "parametrization",
        message: format!(
            "\"cylinder-map\" cannot cut the mesh open at vertex {v}: its triangles do not make \
             one fan"
        ),
    }
}

fn key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

/// The jump in u across each edge of `weights` (in their order, from their first vertex to
/// their second): the offset of the second's corner less the first's, the same in both
/// triangles on the edge.
fn edge_jumps(
    mesh: &TriangleMesh,
    offsets: &[[u8; 3]],
    weights: &[(u32, u32, f64)],
) -> Vec<[f64; 2]> {
    let seen = directed_jumps(mesh, offsets);
    weights
        .iter()
        .map(|&(i, j, _)| {
            let k = seen.partition_point(|e| (e.0, e.1) < (i, j));
            debug_assert!(seen.get(k).is_some_and(|e| (e.0, e.1) == (i, j)));
            let jump = seen.get(k).map_or(0, |e| e.2);
            debug_assert!(
                seen[k..]
                    .iter()
                    .take_while(|e| (e.0, e.1) == (i, j))
                    .all(|e| e.2 == jump),
                "the two triangles on edge ({i}, {j}) disagree on its jump"
            );
            [f64::from(jump), 0.0]
        })
        .collect()
}

/// Every triangle's edges as `(lower vertex, higher vertex, jump from lower to higher)`,
/// sorted: an interior edge twice.
fn directed_jumps(mesh: &TriangleMesh, offsets: &[[u8; 3]]) -> Vec<(u32, u32, i8)> {
    let mut seen = Vec::with_capacity(3 * mesh.triangles.len());
    for (t, s) in mesh.triangles.iter().zip(offsets) {
        for k in 0..3 {
            let (i, j) = (t[k], t[(k + 1) % 3]);
            let jump = s[(k + 1) % 3] as i8 - s[k] as i8;
            seen.push(if i < j { (i, j, jump) } else { (j, i, -jump) });
        }
    }
    seen.sort_unstable();
    seen
}

/// `bottom` at v = 0, u running along it (the way the faces run) by arc length from the cut's
/// first vertex; `top` at v = 1, u running against it from the cut's last vertex. The faces
/// run along `bottom` with the mesh on their left, so u increasing along it puts the mesh at
/// v > 0; along `top` they run the other way round the cylinder.
fn boundary_positions(
    mesh: &TriangleMesh,
    bottom: &[u32],
    top: &[u32],
    cut: &[u32],
) -> Vec<Option<[f64; 2]>> {
    let mut fixed = vec![None; mesh.positions.len()];
    let place = |fixed: &mut Vec<Option<[f64; 2]>>, ring: &[u32], start: u32, v: f64, sign: f64| {
        let begin = ring.iter().position(|&x| x == start).unwrap_or(0);
        let ring: Vec<u32> = ring[begin..]
            .iter()
            .chain(&ring[..begin])
            .copied()
            .collect();
        let length = |k: usize| {
            let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
            (mesh.positions[b as usize] - mesh.positions[a as usize]).length()
        };
        let total: f64 = (0..ring.len())
            .map(length)
            .sum::<f64>()
            .max(f64::MIN_POSITIVE);
        let mut along = 0.0;
        for (k, &x) in ring.iter().enumerate() {
            fixed[x as usize] = Some([wrap_unit(sign * along / total), v]);
            along += length(k);
        }
    };
    place(&mut fixed, bottom, cut[0], 0.0, 1.0);
    place(&mut fixed, top, cut[cut.len() - 1], 1.0, -1.0);
    // An ear, a triangle with two edges on one loop, would lie flat on the loop's line: its
    // tip goes outside the strip by half the ear's width, which keeps the boundary convex
    // (so the embedding stays one-to-one) and the ear positive.
    let mut triangles_at = vec![0u32; mesh.positions.len()];
    for t in &mesh.triangles {
        t.iter().for_each(|&v| triangles_at[v as usize] += 1);
    }
    for (ring, outward) in [(bottom, -1.0), (top, 1.0)] {
        let at = |k: usize| ring[k % ring.len()];
        // A loop vertex in one triangle is the tip of an ear between its loop neighbours.
        let tips: Vec<(u32, u32, u32)> = (0..ring.len())
            .filter(|&k| ring.len() > 3 && triangles_at[at(k + 1) as usize] == 1)
            .map(|k| (at(k), at(k + 1), at(k + 2)))
            .collect();
        for (a, m, b) in tips {
            let (Some([ua, _]), Some([ub, _]), Some([um, v])) =
                (fixed[a as usize], fixed[b as usize], fixed[m as usize])
            else {
                continue;
            };
            let width = (ub - ua - (ub - ua).round()).abs();
            fixed[m as usize] = Some([um, v + outward * 0.5 * width]);
        }
    }
    fixed
}

/// Each triangle's signed area in (u, v), u differences taken the short way round.
fn domain_areas(mesh: &TriangleMesh, uv: &[DVec2]) -> Vec<f64> {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| uv[v as usize]);
            let wrap = |d: DVec2| Topology::Cylinder.wrap_delta(d);
            0.5 * wrap(b - a).perp_dot(wrap(c - a))
        })
        .collect()
}

/// Whether a triangle of signed area `area` in the domain is flat or turned over.
fn folded(area: f64) -> bool {
    area <= 0.0 || area.is_nan()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::shapes::flared_tube;
    use crate::test_support::{grid_mesh, Faces};
    use glam::DVec3;

    fn all_faces(mesh: &crate::input::polygon_mesh::PolygonMesh) -> TriangleMesh {
        let faces: Vec<u32> = (0..mesh.face_count() as u32).collect();
        TriangleMesh::new(mesh, &faces)
    }

    tests! {
        fn ears_on_both_loops_map_without_a_flat_triangle() {
            // A tube with an ear (a triangle with two boundary edges) added on each open end.
            let tube = grid_mesh(6, 12, true, Faces::Triangles, |i, j| {
                let angle = core::f64::consts::TAU * i as f64 / 12.0;
                DVec3::new(angle.cos(), angle.sin(), 0.3 * j as f64)
            });
            let mut mesh = all_faces(&tube);
            for (ring, z) in [(0u32, -0.15), (5 * 12, 1.65)] {
                let (r0, r1) = (ring, ring + 1);
                let tip = mesh.positions.len() as u32;
                let (a, b) = (mesh.positions[r0 as usize], mesh.positions[r1 as usize]);
                mesh.positions.push(DVec3::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), z));
                mesh.mesh_vertex.push(tip);
                // The ear uses the edge the other way round from the triangle already on it.
                let forward = mesh.triangles.iter().any(|t| {
                    (0..3).any(|k| (t[k], t[(k + 1) % 3]) == (r0, r1))
                });
                mesh.triangles.push(if forward { [r1, r0, tip] } else { [r0, r1, tip] });
            }
            assert_eq!(mesh.boundary_loops().len(), 2);
            let uv = cylinder_map(&mesh).unwrap();
            let areas = domain_areas(&mesh, &uv);
            let flat = areas.iter().filter(|a| folded(**a)).count();
            assert_eq!(flat, 0, "{flat} triangles flat or folded");
            let n = mesh.positions.len();
            assert!(uv[n - 2].y < 0.0 && uv[n - 1].y > 1.0, "the tips: {} and {}", uv[n - 2], uv[n - 1]);
        }

        fn the_two_triangles_on_an_edge_agree_on_its_jump_and_only_the_cut_jumps() {
            let tube = grid_mesh(12, 20, true, Faces::Triangles, |i, j| {
                let angle = core::f64::consts::TAU * i as f64 / 20.0;
                DVec3::new(angle.cos(), angle.sin(), 0.2 * j as f64)
            });
            for (name, mesh) in [("grid tube", all_faces(&tube)), ("flared tube", all_faces(&flared_tube(800)))] {
                let loops = mesh.boundary_loops();
                assert_eq!(loops.len(), 2, "{name}");
                let cut = shortest_cut(&mesh, &loops[0], &loops[1]).unwrap();
                assert!(cut.len() >= 2, "{name}: {cut:?}");
                let offsets = corner_offsets(&mesh, &cut).unwrap();
                let seen = directed_jumps(&mesh, &offsets);
                let mut crossing = 0;
                for edge in seen.chunk_by(|a, b| (a.0, a.1) == (b.0, b.1)) {
                    assert!(edge.iter().all(|e| e.2 == edge[0].2), "{name}: {edge:?}");
                    if edge[0].2 != 0 {
                        crossing += 1;
                    }
                }
                // Around each cut vertex, the edges to the left side jump; the whole cut
                // is crossed by at least one edge per edge of it, and only edges from the
                // cut jump.
                assert!(crossing >= cut.len() - 1, "{name}: {crossing} edges cross the cut");
                for e in &seen {
                    if e.2 != 0 {
                        assert!(cut.contains(&e.0) != cut.contains(&e.1), "{name}: {e:?} jumps");
                    }
                }
                // Going once round any ring of triangles adds a period: the boundary's own
                // jumps sum to one.
                let ring = &loops[0];
                let total: i32 = (0..ring.len())
                    .map(|k| {
                        let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                        let e = seen[seen.partition_point(|e| (e.0, e.1) < key(a, b))];
                        i32::from(if a < b { e.2 } else { -e.2 })
                    })
                    .sum();
                assert_eq!(total, 1, "{name}");
                let uv = cylinder_map(&mesh).unwrap();
                let areas = domain_areas(&mesh, &uv);
                assert!(!areas.iter().any(|a| folded(*a)), "{name}: folded");
                assert!(uv.iter().all(|p| (0.0..1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y)), "{name}");
            }
        }
    }
}
