//! Polygon meshes read from files or built from grids: vertices, faces and their edges.

use crate::input::edges::EdgeUse;
use crate::input::embedding::MeshTopology;
use crate::model::bounding_box::bounds3;
use crate::model::lines::check_finite_at;
use crate::model::Error;
use glam::{DVec2, DVec3};
use std::collections::HashMap;

/// Vertices closer than this fraction of the bounding-box diagonal are one to
/// [`PolygonMesh::welded`]: far below any mesh's detail, far above rounding.
pub(crate) const WELD_TOLERANCE: f64 = 1e-9;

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
    /// box's diagonal, Euclidean) made one: the copies a file makes along texture seams (or
    /// for split normals) joined, so that its charts become the surface they cut. Each vertex
    /// goes to the first earlier one within the tolerance (no chains). `None` when no two
    /// vertices are that close. Faces may come out with a corner given twice (a sliver under
    /// the tolerance); [`MeshTopology`] leaves those out.
    pub(crate) fn welded(&self) -> Option<Welded> {
        let (lo, hi) = self.bounding_box();
        let tolerance = WELD_TOLERANCE * (hi - lo).length();
        // A grid of cells as wide as the tolerance: a vertex within it of another is in one
        // of the 27 cells around it. (All vertices on one point: one cell, and exact equality.)
        let cell = if tolerance > 0.0 { tolerance } else { 1.0 };
        let key = |p: DVec3| ((p - lo) / cell).floor().as_i64vec3().to_array();
        let mut cells: HashMap<[i64; 3], Vec<u32>> = HashMap::with_capacity(self.positions.len());
        let mut positions: Vec<DVec3> = Vec::new();
        let mut vertex = Vec::with_capacity(self.positions.len());
        for &p in &self.positions {
            let [x, y, z] = key(p);
            let mut found = None;
            'search: for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let near = cells.get(&[x + dx, y + dy, z + dz]);
                        let hit = near.into_iter().flatten().find(|&&w| {
                            (positions[w as usize] - p).length() <= tolerance
                        });
                        if let Some(&w) = hit {
                            found = Some(w);
                            break 'search;
                        }
                    }
                }
            }
            let w = found.unwrap_or_else(|| {
                positions.push(p);
                let w = positions.len() as u32 - 1;
                cells.entry([x, y, z]).or_default().push(w);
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
