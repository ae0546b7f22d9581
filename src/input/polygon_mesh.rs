//! Polygon meshes read from files or built from grids: vertices, faces and their edges.

use crate::input::edges::EdgeUse;
use crate::input::embedding::MeshTopology;
use crate::model::bounding_box::bounds3;
use crate::model::lines::check_finite_at;
use crate::model::Error;
use glam::{DVec2, DVec3};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Vertices closer than this fraction of the bounding-box diagonal are one to
/// [`PolygonMesh::welded`]: far below any mesh's detail, far above rounding.
pub(crate) const WELD_TOLERANCE: f64 = 1e-9;

/// A fast hash of the weld's cell indices (multiply and rotate, as FxHash does, high bits
/// folded down): they are small integers from the mesh's own coordinates, with no adversary
/// to guard against.
#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn finish(&self) -> u64 {
        // The table takes the low bits, which a product leaves to the low bits of the input:
        // fold the high ones down.
        let h = self.0;
        (h ^ (h >> 32)).wrapping_mul(0xff51_afd7_ed55_8ccd) ^ (h >> 29)
    }

    fn write(&mut self, bytes: &[u8]) {
        // Integer arrays arrive as their bytes: eight at a time.
        let mut words = bytes.chunks_exact(8);
        for word in &mut words {
            self.write_u64(u64::from_le_bytes(word.try_into().unwrap_or_default()));
        }
        for &b in words.remainder() {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u64(&mut self, i: u64) {
        self.0 = (self.0.rotate_left(5) ^ i).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

/// A mesh with its vertices at one position made one ([`PolygonMesh::welded`]), and which
/// vertex of it each vertex of the original became.
pub(crate) struct Welded {
    /// The welded mesh: the first of each group of vertices at one position, in their order,
    /// the faces over them, no texture coordinates.
    pub(crate) mesh: PolygonMesh,
    /// The welded vertex of each original vertex.
    pub(crate) vertex: Vec<u32>,
}

impl Welded {
    /// Per original vertex, the value of its welded vertex: copies get equal values.
    pub(crate) fn pull_back<T: Copy>(&self, values: &[T]) -> Vec<T> {
        self.vertex.iter().map(|&v| values[v as usize]).collect()
    }

    /// How many vertices were merged into others.
    pub(crate) fn merged(&self) -> usize {
        self.vertex.len() - self.mesh.positions.len()
    }
}

/// A polygon mesh: vertex positions, faces as vertex loops, and optional per-vertex texture
/// coordinates.
///
/// Faces are stored flat (compressed rows): face `f` is
/// `face_vertices[face_offsets[f]..face_offsets[f + 1]]`, its vertices in order around it. Faces
/// keep the polygons of the file (a quad stays a quad), so taking edges adds no diagonals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolygonMesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Start of each face in `face_vertices`, plus one final entry: `faces + 1` values,
    /// starting at 0 and non-decreasing.
    pub face_offsets: Vec<u32>,
    /// Vertex indices of all faces, face after face.
    pub face_vertices: Vec<u32>,
    /// Texture coordinates `(s, t)` per vertex, when the file has them.
    pub texcoords: Option<Vec<DVec2>>,
}

impl PolygonMesh {
    /// A validated mesh: finite positions and texture coordinates (one per vertex), offsets that
    /// start at 0, never decrease and end at `face_vertices.len()`, faces of at least 3 vertices,
    /// and indices within the vertices.
    pub fn new(
        positions: Vec<DVec3>,
        face_offsets: Vec<u32>,
        face_vertices: Vec<u32>,
        texcoords: Option<Vec<DVec2>>,
    ) -> Result<Self, Error> {
        let mesh = PolygonMesh {
            positions,
            face_offsets,
            face_vertices,
            texcoords,
        };
        mesh.validate()?;
        Ok(mesh)
    }

    /// Checks what [`PolygonMesh::new`] checks, for a mesh whose public fields were set
    /// directly: `Err(Error::InvalidMesh)` (or `Error::NotFinite` for a coordinate) naming the
    /// first problem.
    pub fn validate(&self) -> Result<(), Error> {
        let invalid = |message: String| Error::InvalidMesh(message);
        let (positions, face_offsets, face_vertices) =
            (&self.positions, &self.face_offsets, &self.face_vertices);
        for (i, p) in positions.iter().enumerate() {
            check_finite_at("positions", &p.to_array(), 3 * i)?;
        }
        if let Some(t) = &self.texcoords {
            if t.len() != positions.len() {
                return Err(invalid(format!(
                    "{} texture coordinates for {} vertices",
                    t.len(),
                    positions.len()
                )));
            }
            for (i, q) in t.iter().enumerate() {
                check_finite_at("texcoords", &q.to_array(), 2 * i)?;
            }
        }
        if face_offsets.first() != Some(&0)
            || face_offsets.last().map(|&e| e as usize) != Some(face_vertices.len())
        {
            return Err(invalid(
                "face offsets must start at 0 and end at the number of face vertices".into(),
            ));
        }
        for (f, w) in face_offsets.windows(2).enumerate() {
            if w[1] < w[0].saturating_add(3) {
                return Err(invalid(format!(
                    "face {f} has {} vertices; a face needs at least 3",
                    w[1].saturating_sub(w[0])
                )));
            }
        }
        if let Some(&bad) = face_vertices
            .iter()
            .find(|&&v| v as usize >= positions.len())
        {
            return Err(invalid(format!(
                "vertex index {bad} is out of range ({} vertices)",
                positions.len()
            )));
        }
        Ok(())
    }

    /// The number of boundary edges: undirected edges that exactly one face uses (once).
    /// Edges are those of [`crate::input::edges::mesh_edges`]; 0 for a mesh without faces.
    pub fn boundary_edge_count(&self) -> usize {
        let uses = EdgeUse::collect(self);
        uses.chunk_by(|a, b| a.edge == b.edge)
            .filter(|g| g.len() == 1)
            .count()
    }

    /// Whether the mesh is closed: it has faces and every edge is used by exactly two faces
    /// (a watertight, manifold surface such as a cube; split OBJ uv seams open it). `false`
    /// for a mesh without faces.
    pub fn is_closed(&self) -> bool {
        let uses = EdgeUse::collect(self);
        !uses.is_empty() && uses.chunk_by(|a, b| a.edge == b.edge).all(|g| g.len() == 2)
    }

    /// The mesh's parts, their boundary loops, Euler characteristics and genera, and what keeps
    /// it from being one manifold surface: what decides how it can be parametrized.
    pub fn topology(&self) -> MeshTopology {
        MeshTopology::of(self)
    }

    /// The part `index` of [`PolygonMesh::topology`]'s components (0 is the largest) as a mesh
    /// of its own: its faces, and only the vertices they use, in their order here. Fails when
    /// there is no such part.
    pub fn component(&self, index: usize) -> Result<PolygonMesh, Error> {
        let topology = self.topology();
        let Some(part) = topology.components.get(index) else {
            return Err(Error::InvalidArgument {
                argument: "component",
                message: format!(
                    "there is no part {index}; the mesh has {} (0 is the largest)",
                    topology.components.len()
                ),
            });
        };
        let mut new_index = vec![u32::MAX; self.positions.len()];
        let mut faces: Vec<u32> = part.faces.clone();
        faces.sort_unstable();
        for &f in &faces {
            for &v in self.face(f as usize) {
                new_index[v as usize] = 0;
            }
        }
        let mut kept = Vec::new();
        for (v, slot) in new_index.iter_mut().enumerate() {
            if *slot == 0 {
                *slot = kept.len() as u32;
                kept.push(v);
            }
        }
        let mut face_offsets = vec![0];
        let mut face_vertices = Vec::new();
        for &f in &faces {
            face_vertices.extend(self.face(f as usize).iter().map(|&v| new_index[v as usize]));
            face_offsets.push(face_vertices.len() as u32);
        }
        Ok(PolygonMesh {
            positions: kept.iter().map(|&v| self.positions[v]).collect(),
            face_offsets,
            face_vertices,
            texcoords: self
                .texcoords
                .as_ref()
                .map(|t| kept.iter().map(|&v| t[v]).collect()),
        })
    }

    /// The mesh with vertices at equal positions (within [`WELD_TOLERANCE`] of the bounding
    /// box's diagonal, Euclidean, the box of the vertices faces use) made one: the copies a
    /// file makes along texture seams (or for split normals) joined, so that its charts
    /// become the surface they cut. Each vertex goes to an earlier kept one within the
    /// tolerance (no chains). `None` when no two
    /// vertices are that close. Faces may come out with a corner given twice (a sliver under
    /// the tolerance); [`MeshTopology`] leaves those out.
    pub(crate) fn welded(&self) -> Option<Welded> {
        // The box of the vertices faces use: a stray vertex far off must not widen the
        // tolerance until it merges real ones.
        let (lo, hi) = bounds3(
            self.face_vertices
                .iter()
                .map(|&v| self.positions[v as usize]),
        );
        let extent = hi - lo;
        let largest = extent.max_element();
        if !largest.is_finite() {
            return None;
        }
        // The diagonal without overflow for coordinates near f64::MAX.
        let diagonal = if largest > 0.0 {
            largest * (extent / largest).length()
        } else {
            0.0
        };
        let tolerance = WELD_TOLERANCE * diagonal;
        // Cells 1024 tolerances wide: a vertex is compared with those in its own cell, and in
        // the next one along an axis only where it is within the tolerance of that side. (All
        // vertices on one point: one cell, and exact equality.)
        let cell = if tolerance > 0.0 {
            1024.0 * tolerance
        } else {
            1.0
        };
        // The last welded vertex of each cell, and before each welded vertex the cell's one
        // before it.
        let mut last: HashMap<u64, u32, BuildHasherDefault<CellHasher>> =
            HashMap::with_capacity_and_hasher(self.positions.len(), Default::default());
        let mut before: Vec<u32> = Vec::new();
        let mut positions: Vec<DVec3> = Vec::new();
        let mut vertex = Vec::with_capacity(self.positions.len());
        for &p in &self.positions {
            let scaled = (p - lo) / cell;
            let corner = scaled.floor();
            let (near_low, near_high) = ((scaled - corner) * cell, (corner + 1.0 - scaled) * cell);
            let span = |d: usize| {
                let from = if near_low[d] <= tolerance { -1 } else { 0 };
                let to = if near_high[d] <= tolerance { 1 } else { 0 };
                from..=to
            };
            // A cell's three indices, each under 2^20 (the box is one diagonal wide, a cell
            // 1024e-9 of it) but for one below 0 or above, in 21 bits each. A box of
            // subnormal size makes cells too small for that; the indices then wrap, and cells
            // that share a key only cost comparisons (found by fuzzing: an overflow).
            let home = corner.as_i64vec3().to_array();
            let cell_key = |[x, y, z]: [i64; 3]| {
                let bits = |i: i64| i.wrapping_add(1) as u64 & 0x1f_ffff;
                bits(x) | bits(y) << 21 | bits(z) << 42
            };
            let mut found = None;
            'search: for dx in span(0) {
                for dy in span(1) {
                    for dz in span(2) {
                        let key = cell_key([
                            home[0].wrapping_add(dx),
                            home[1].wrapping_add(dy),
                            home[2].wrapping_add(dz),
                        ]);
                        let mut w = last.get(&key).copied().unwrap_or(u32::MAX);
                        while w != u32::MAX {
                            if (positions[w as usize] - p).length() <= tolerance {
                                found = Some(w);
                                break 'search;
                            }
                            w = before[w as usize];
                        }
                    }
                }
            }
            let w = found.unwrap_or_else(|| {
                let w = positions.len() as u32;
                positions.push(p);
                before.push(last.insert(cell_key(home), w).unwrap_or(u32::MAX));
                w
            });
            vertex.push(w);
        }
        if positions.len() == self.positions.len() {
            return None;
        }
        let mesh = PolygonMesh {
            positions,
            face_offsets: self.face_offsets.clone(),
            face_vertices: self
                .face_vertices
                .iter()
                .map(|&v| vertex[v as usize])
                .collect(),
            texcoords: None,
        };
        Some(Welded { mesh, vertex })
    }

    /// The number of faces.
    pub fn face_count(&self) -> usize {
        self.face_offsets.len().saturating_sub(1)
    }

    /// The vertex indices of face `f`, in order around it.
    pub fn face(&self, f: usize) -> &[u32] {
        let (start, end) = (
            self.face_offsets[f] as usize,
            self.face_offsets[f + 1] as usize,
        );
        &self.face_vertices[start..end]
    }

    /// Iterates over the faces.
    pub fn faces(&self) -> impl Iterator<Item = &[u32]> + '_ {
        (0..self.face_count()).map(move |f| self.face(f))
    }

    /// Corners of the axis-aligned bounding box of the vertices.
    pub fn bounding_box(&self) -> (DVec3, DVec3) {
        bounds3(self.positions.iter().copied())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangles(positions: Vec<DVec3>) -> PolygonMesh {
        let n = positions.len() as u32 / 3;
        let offsets = (0..=n).map(|f| 3 * f).collect();
        PolygonMesh::new(positions, offsets, (0..3 * n).collect(), None).unwrap()
    }

    tests! {
        fn vertices_within_the_tolerance_weld_to_the_first_and_others_stay() {
            // The box's diagonal is 3 (a 2 x 2 x 1 box), so the tolerance is 3e-9. A cell is 1024
            // of those: 3.072e-6 wide, so x = 3.072e-6 is a cell's edge, straddled below.
            let edge = 1024.0 * 3e-9;
            let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
            let mesh = triangles(vec![
                p(edge - 1e-9, 0.0, 0.0),
                p(2.0, 0.0, 0.0),
                p(0.0, 2.0, 1.0),
                p(edge + 1e-9, 0.0, 0.0), // 2e-9 from the first, across the cell's edge: welded
                p(2.0, 0.0, 0.0),         // equal: welded
                p(0.0, 2.0, 1.0 - 1e-8),  // 1e-8 from the third: kept
            ]);
            let welded = mesh.welded().unwrap();
            assert_eq!(welded.vertex, [0, 1, 2, 0, 1, 3]);
            assert_eq!(welded.merged(), 2);
            assert_eq!(welded.mesh.face_vertices, [0, 1, 2, 0, 1, 3]);
            assert_eq!(welded.pull_back(&[10, 11, 12, 13]), [10, 11, 12, 10, 11, 13]);
            assert!(welded.mesh.welded().is_none(), "welding twice changes nothing");
            // Nothing within the tolerance: no welded mesh.
            let apart = triangles(vec![p(0.0, 0.0, 0.0), p(1.0, 0.0, 0.0), p(0.0, 1.0, 0.0)]);
            assert!(apart.welded().is_none());
            // All vertices on one point: one vertex.
            let point = triangles(vec![p(1.0, 1.0, 1.0); 3]);
            assert_eq!(point.welded().unwrap().vertex, [0, 0, 0]);
        }
    }
}
