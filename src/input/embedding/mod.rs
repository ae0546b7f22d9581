//! Parametrizations computed from a mesh's connectivity and geometry, fold-free by
//! construction, for meshes no projection can parametrize.
//!
//! The paper names its own weakness: the surface needs parameter coordinates at the line
//! endpoints, and for real meshes (closed models with ears and legs, open scans) no projection
//! onto a plane, around an axis or from a centre gives them without folds. Here the map comes
//! from the mesh itself, chosen by its topology ([`MeshTopology`]):
//!
//! - a disk (one boundary loop) goes to the plane: Tutte's barycentric embedding (W. T.
//!   Tutte, "How to draw a graph", 1963) with positive, symmetric weights and the boundary on a
//!   circle, which Floater ("One-to-one piecewise linear mappings over triangulations", 2003)
//!   proves one-to-one;
//! - a closed surface of genus 0 goes to the sphere: the mesh punctured at one face, embedded
//!   in that face's triangle as above and lifted to the sphere by inverse stereographic
//!   projection (as Choi, Lam and Lui's fast spherical conformal map does with a conformal
//!   start), then relaxed towards equal area ratios by moves that never flip a triangle.
//!
//! Area matters more than angles here: one sigma serves the whole object, so a part squeezed
//! into a small patch of the domain gets no detail. [`MapQuality`] reports how well areas
//! were kept, and the folds (none for these maps).

mod arap;
mod coverage;
mod cylinder;
mod disk;
mod quality;
mod reweight;
mod sparse;
mod sphere;
mod topology;

pub use quality::MapQuality;
pub use topology::{Component, MeshTopology};

pub(crate) use coverage::mesh_coverage;
pub(crate) use cylinder::cylinder_map;
pub(crate) use disk::disk_map;
pub(crate) use quality::map_quality;
pub(crate) use sphere::sphere_map;

use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Error;
use glam::DVec3;

/// One component of a mesh as triangles over its own vertices.
pub(crate) struct TriangleMesh {
    /// Positions of the component's vertices.
    pub(crate) positions: Vec<DVec3>,
    /// Triangles, counter-clockwise as the mesh's faces are (polygons as fans).
    pub(crate) triangles: Vec<[u32; 3]>,
    /// The mesh vertex of each of the component's vertices.
    pub(crate) mesh_vertex: Vec<u32>,
}

impl TriangleMesh {
    /// The faces `faces` of `mesh`, polygons cut into fans, over the vertices they use.
    pub(crate) fn new(mesh: &PolygonMesh, faces: &[u32]) -> TriangleMesh {
        let mut local = vec![u32::MAX; mesh.positions.len()];
        let (mut positions, mut mesh_vertex) = (Vec::new(), Vec::new());
        let mut triangles = Vec::new();
        for &f in faces {
            let face: Vec<u32> = mesh
                .face(f as usize)
                .iter()
                .map(|&v| {
                    if local[v as usize] == u32::MAX {
                        local[v as usize] = positions.len() as u32;
                        positions.push(mesh.positions[v as usize]);
                        mesh_vertex.push(v);
                    }
                    local[v as usize]
                })
                .collect();
            for k in 1..face.len() - 1 {
                let t = [face[0], face[k], face[k + 1]];
                // A corner given twice makes no triangle (STL facets welded to an edge).
                if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
                    triangles.push(t);
                }
            }
        }
        TriangleMesh {
            positions,
            triangles,
            mesh_vertex,
        }
    }

    /// Each triangle's area.
    pub(crate) fn areas(&self) -> Vec<f64> {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| self.positions[v as usize]);
                0.5 * (b - a).cross(c - a).length()
            })
            .collect()
    }

    /// The cotangent weight of every edge, `(cot alpha + cot beta) / 2` over the angles facing
    /// it, raised to at least `1e-3` of the mean weight: positive and symmetric, as Tutte's
    /// theorem needs, and near the harmonic weights where the mesh's angles are acute.
    pub(crate) fn edge_weights(&self) -> Vec<(u32, u32, f64)> {
        let mut entries: Vec<(u32, u32, f64)> = Vec::with_capacity(3 * self.triangles.len());
        for t in &self.triangles {
            for k in 0..3 {
                let (i, j, o) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
                let [pi, pj, po] = [i, j, o].map(|v| self.positions[v as usize]);
                let (u, v) = (pi - po, pj - po);
                // A flat triangle (repeated or collinear corners) gets a large but finite
                // cotangent, not an infinite one that would swamp every other weight.
                let cot = u.dot(v)
                    / u.cross(v)
                        .length()
                        .max(1e-12 * u.length() * v.length())
                        .max(1e-300);
                entries.push((i.min(j), i.max(j), 0.5 * cot));
            }
        }
        entries.sort_unstable_by_key(|&(i, j, _)| (i, j));
        let mut weights: Vec<(u32, u32, f64)> = entries
            .chunk_by(|a, b| (a.0, a.1) == (b.0, b.1))
            .map(|g| (g[0].0, g[0].1, g.iter().map(|e| e.2).sum()))
            .collect();
        let finite = weights.iter().filter(|w| w.2.is_finite());
        let mean = finite.clone().map(|w| w.2.abs()).sum::<f64>() / finite.count().max(1) as f64;
        let floor = 1e-3 * mean.max(f64::MIN_POSITIVE);
        for w in &mut weights {
            if w.2 < floor || w.2.is_nan() {
                w.2 = floor;
            }
        }
        weights
    }

    /// The boundary loops, each as vertices in the order the faces run along it.
    pub(crate) fn boundary_loops(&self) -> Vec<Vec<u32>> {
        let mut directed: Vec<(u32, u32)> = self
            .triangles
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .collect();
        directed.sort_unstable();
        let has = |a: u32, b: u32| directed.binary_search(&(a, b)).is_ok();
        let mut next = vec![u32::MAX; self.positions.len()];
        for &(a, b) in &directed {
            if !has(b, a) {
                next[a as usize] = b;
            }
        }
        let mut loops = Vec::new();
        let mut done = vec![false; self.positions.len()];
        for start in 0..self.positions.len() {
            if next[start] == u32::MAX || done[start] {
                continue;
            }
            let mut chain = Vec::new();
            let mut v = start as u32;
            while !done[v as usize] && next[v as usize] != u32::MAX {
                done[v as usize] = true;
                chain.push(v);
                v = next[v as usize];
            }
            loops.push(chain);
        }
        loops
    }

    /// Solves for the free vertices of a Tutte embedding: every vertex not `fixed` at the
    /// weighted mean of its neighbours, coordinate by coordinate. `pattern` carries the
    /// system's analysis from one call to the next with the same edges and fixed vertices.
    pub(crate) fn tutte<const D: usize>(
        &self,
        weights: &[(u32, u32, f64)],
        fixed: &[Option<[f64; D]>],
        pattern: &mut Option<sparse::Pattern>,
    ) -> Result<Vec<[f64; D]>, Error> {
        self.tutte_with_jumps(weights, &[], fixed, pattern)
    }

    /// [`TriangleMesh::tutte`] on a periodic domain: `jumps[k]` (none: all zero) is added to
    /// the second vertex of `weights[k]` as its first sees it, so that each free vertex `i`
    /// solves `sum_j w_ij (x_j + jump_ij - x_i) = 0` (with `jump_ji = -jump_ij`).
    pub(crate) fn tutte_with_jumps<const D: usize>(
        &self,
        weights: &[(u32, u32, f64)],
        jumps: &[[f64; D]],
        fixed: &[Option<[f64; D]>],
        pattern: &mut Option<sparse::Pattern>,
    ) -> Result<Vec<[f64; D]>, Error> {
        let n = self.positions.len();
        let mut index = vec![u32::MAX; n];
        let mut free = 0u32;
        for v in 0..n {
            if fixed[v].is_none() {
                index[v] = free;
                free += 1;
            }
        }
        let mut entries = Vec::with_capacity(4 * weights.len());
        let mut rhs = vec![[0.0; D]; free as usize];
        for (k, &(i, j, w)) in weights.iter().enumerate() {
            let jump = jumps.get(k).copied().unwrap_or([0.0; D]);
            for (a, b, sign) in [(i, j, 1.0), (j, i, -1.0)] {
                let ia = index[a as usize];
                if ia == u32::MAX {
                    continue;
                }
                entries.push((ia, ia, w));
                (0..D).for_each(|d| rhs[ia as usize][d] += w * sign * jump[d]);
                match fixed[b as usize] {
                    Some(p) => (0..D).for_each(|d| rhs[ia as usize][d] += w * p[d]),
                    None => entries.push((ia, index[b as usize], -w)),
                }
            }
        }
        if free == 0 {
            // Every vertex on the boundary (a band one triangle wide): nothing to solve.
            return Ok((0..n).map(|v| fixed[v].unwrap_or([0.0; D])).collect());
        }
        let matrix = sparse::Cholesky::factor(free as usize, &entries, Some(pattern))?;
        let mut solution = vec![[0.0; D]; free as usize];
        for d in 0..D {
            let mut x: Vec<f64> = rhs.iter().map(|r| r[d]).collect();
            matrix.solve(&mut x);
            for (s, xk) in solution.iter_mut().zip(x) {
                s[d] = xk;
            }
        }
        Ok((0..n)
            .map(|v| fixed[v].unwrap_or_else(|| solution[index[v] as usize]))
            .collect())
    }
}
