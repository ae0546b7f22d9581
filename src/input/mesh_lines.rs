//! A mesh's edges as lines: the edges chosen, every endpoint parametrized.

use crate::input::edges::{mesh_edges, EdgeSelection};
use crate::input::parametrization::Parametrization;
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::{Error, Line, LineSet};
use glam::DVec2;

/// Lines along a mesh's edges, each undirected edge once, with the parameters of every
/// vertex: what a [`Surface`](crate::Surface) is fitted to, and what
/// [`Surface::distance_to_points`](crate::Surface::distance_to_points) measures against.
///
/// ```
/// use raglines::{read_mesh, EdgeSelection, MeshLines, Smoothness, Surface};
/// // A tent of two quads meeting at a ridge, as a file's bytes.
/// let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 1\nv 1 1 1\nv 0 2 0\nv 1 2 0\nf 1 2 4 3\nf 3 4 6 5\n";
/// let (mesh, _format) = read_mesh(obj, Some("tent.obj")).unwrap();
/// let fit = MeshLines::new(&mesh, EdgeSelection::All, None).unwrap();
/// assert_eq!((fit.lines.len(), fit.parametrization.name()), (7, "planar"));
/// // Little stretch, so that collinear edges do not reach past each other's ends.
/// let smoothness = Smoothness::new(0.02).unwrap().with_stretch(0.05).unwrap();
/// let surface = Surface::new(fit.lines.clone(), smoothness).unwrap();
/// let report = surface.distance_to_points(&mesh.positions, &fit.vertex_uv).unwrap();
/// // The vertices are the lines' endpoints: at small sigma the surface passes through them.
/// assert!(report.relative_max() < 1e-3);
/// ```
#[derive(Clone, Debug)]
pub struct MeshLines {
    /// One line per chosen edge, on the parametrization's topology.
    pub lines: LineSet,
    /// The chosen edges, `[a, b]` vertex indices, in the order of the lines.
    pub edges: Vec<[u32; 2]>,
    /// `(u, v)` per mesh vertex.
    pub vertex_uv: Vec<DVec2>,
    /// The parametrization used ([`Parametrization::auto`] resolved).
    pub parametrization: Parametrization,
}

impl MeshLines {
    /// Takes the edges of `selection` and parametrizes the vertices by `parametrization`, or
    /// by [`Parametrization::auto`] when `None`. Fails when the mesh has no edges (or the
    /// selection keeps none), or when the parametrization does not fit the data.
    pub fn new(
        mesh: &PolygonMesh,
        selection: EdgeSelection,
        parametrization: Option<Parametrization>,
    ) -> Result<Self, Error> {
        let parametrization = parametrization.unwrap_or_else(|| Parametrization::auto(mesh));
        let edges = mesh_edges(mesh, selection)?;
        if edges.is_empty() {
            return Err(Error::InvalidMesh(
                "no edges to make lines of (no faces, or the selection kept none)".into(),
            ));
        }
        let parameters = parametrization.apply(mesh)?;
        let uv = &parameters.uv;
        let lines = edges
            .iter()
            .map(|&[a, b]| {
                let (a, b) = (a as usize, b as usize);
                Line {
                    p0: mesh.positions[a],
                    p1: mesh.positions[b],
                    uv0: uv[a],
                    uv1: uv[b],
                }
            })
            .collect();
        Ok(MeshLines {
            lines: LineSet::new(lines, parameters.topology)?,
            edges,
            vertex_uv: parameters.uv,
            parametrization,
        })
    }
}
