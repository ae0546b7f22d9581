//! A mesh's edges as lines: the edges chosen, every endpoint parametrized.

use crate::input::edges::{mesh_edges, EdgeSelection};
use crate::input::embedding::{map_quality, mesh_coverage, MapQuality, TriangleMesh};
use crate::input::parametrization::Parametrization;
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::grid_layout::MAX_RESOLUTION;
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
    /// How good the parametrization is on this mesh: folded triangles and area spread.
    pub quality: MapQuality,
}

impl MeshLines {
    /// Takes the edges of `selection` and parametrizes the vertices by `parametrization`, or
    /// by [`Parametrization::auto`] when `None`. Fails when the mesh has no edges (or the
    /// selection keeps none), when the parametrization does not fit the data, or when auto's
    /// choice is measured to fold the mesh with no map from the mesh itself to offer instead
    /// (a closed surface of genus 1 or more that its projection folds: the message says so,
    /// and asking for [`Parametrization::Toroidal`] takes the folded projection).
    pub fn new(
        mesh: &PolygonMesh,
        selection: EdgeSelection,
        parametrization: Option<Parametrization>,
    ) -> Result<Self, Error> {
        let parametrization = match parametrization {
            Some(p) => p,
            None => Parametrization::auto_checked(mesh)?,
        };
        let edges = mesh_edges(mesh, selection)?;
        if edges.is_empty() {
            return Err(Error::InvalidMesh(
                "no edges to make lines of (no faces, or the selection kept none)".into(),
            ));
        }
        let parameters = parametrization.apply(mesh)?;
        let uv = &parameters.uv;
        let faces: Vec<u32> = (0..mesh.face_count() as u32).collect();
        let triangles = TriangleMesh::new(mesh, &faces);
        let local_uv: Vec<_> = triangles
            .mesh_vertex
            .iter()
            .map(|&v| uv[v as usize])
            .collect();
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
            quality: map_quality(&triangles, &local_uv, parameters.topology),
            vertex_uv: parameters.uv,
            parametrization,
        })
    }

    /// Which samples of an `nu x nv` grid (as [`Surface::evaluate_grid`](crate::Surface::evaluate_grid)
    /// lays them out) lie on `mesh`, the mesh these lines were made from: in the parameter
    /// image of one of its faces, or within a grid step of one. On an open mesh the rest of the
    /// grid is extrapolated, with no data under it; a grid triangle whose three vertices are
    /// covered is on the data. Every sample of a sphere is covered.
    pub fn coverage(&self, mesh: &PolygonMesh, nu: usize, nv: usize) -> Result<Vec<bool>, Error> {
        let topology = self.lines.topology();
        for (argument, n, periodic) in [
            ("nu", nu, topology.periodic_u()),
            ("nv", nv, topology.periodic_v()),
        ] {
            let min = if periodic { 3 } else { 2 };
            if !(min..=MAX_RESOLUTION).contains(&n) {
                return Err(Error::Resolution {
                    argument,
                    value: n as f64,
                    min,
                    max: MAX_RESOLUTION,
                });
            }
        }
        if mesh.positions.len() != self.vertex_uv.len() {
            return Err(Error::InvalidArgument {
                argument: "mesh",
                message: format!(
                    "{} vertices, but these lines parametrize {}: pass the mesh they were made from",
                    mesh.positions.len(),
                    self.vertex_uv.len()
                ),
            });
        }
        Ok(mesh_coverage(mesh, &self.vertex_uv, topology, (nu, nv)))
    }
}
