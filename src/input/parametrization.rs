//! Parameter coordinates for the vertices of a mesh: plane, best-fit plane, cylinder, sphere,
//! or the file's own texture coordinates.

use crate::input::edges::{newell_normal, oriented_face_normals};
use crate::input::embedding::{
    cylinder_map, disk_map, map_quality, sphere_map, Component, MeshTopology, TriangleMesh,
};
use crate::input::polygon_mesh::PolygonMesh;
use crate::model::bounding_box::{bounds2, bounds3};
use crate::model::topology::wrap_unit;
use crate::model::{sphere_uv, Error, PlanarDomain, Topology};
use core::f64::consts::TAU;
use glam::{DMat3, DVec2, DVec3};

/// How vertices get their `(u, v)`. Each says what it assumes of the data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Parametrization {
    /// `u, v` from `x, y` through the domain (the vertices' bounding box when `None`):
    /// SPEC.md's eqs. 20-25, on the plane. Assumes the data is single-valued over the xy plane,
    /// as terrain is.
    Planar(Option<PlanarDomain>),
    /// `u, v` along the two largest principal axes of the vertices, each scaled to [0, 1] over
    /// the vertices' extent; on the plane. For tilted scans: assumes the data is single-valued
    /// over its best-fit plane.
    BestFitPlane,
    /// `u` the angle around an axis over 2 pi (periodic), `v` the height along it scaled to
    /// [0, 1]; on the cylinder. The axis is given, or found from the data ([`cylinder_axis`]).
    /// Assumes every ray from the axis, square to it, meets the surface once (a tube, a knee).
    Cylindrical(Option<Axis>),
    /// Longitude and latitude of the direction from a centre (given, or the vertices'
    /// centroid) on the parameter sphere ([`sphere_point`](crate::sphere_point)); closed, no seam, no pole. The
    /// polar axis is the vertices' largest principal axis, which only decides where the grid
    /// is densest. Assumes the object is star-shaped about the centre (every ray from it meets
    /// the surface once).
    Spherical(Option<DVec3>),
    /// For ring-shaped closed objects (genus 1): `u` the angle around the ring's axis (the
    /// vertices' smallest principal axis, through their centroid) over 2 pi, `v` the angle
    /// around the ring's core circle (radius: the vertices' mean distance from the axis) over
    /// 2 pi; on the torus. Assumes each half-plane from the axis cuts the surface in one loop
    /// around the core circle, as the paper's Fig. 6 does.
    Toroidal,
    /// The mesh's texture coordinates as they are; on the plane. The only parametrization
    /// that keeps a file's copies of a vertex along its texture seams apart (the others weld
    /// them: [`Parametrization::apply`]); auto takes it only for one chart that folds nothing.
    TexCoords,
    /// For a mesh with one boundary loop (a disk: a scan, a cap, a strip), whatever its
    /// shape: a map computed from the mesh itself (Tutte's embedding with the boundary on the
    /// circle inscribed in the unit square), with no folded triangle; on the plane.
    Disk,
    /// For a closed mesh of genus 0 (an animal with ears and legs, a bone), whatever its
    /// shape: a map computed from the mesh itself onto the parameter sphere, with no folded
    /// triangle and areas spread as evenly as the relaxation reaches ([`MapQuality`]
    /// reports how evenly).
    ///
    /// [`MapQuality`]: crate::MapQuality
    SphereMap,
    /// For a mesh with two boundary loops and genus 0 (an annulus: an open tube, bent or
    /// flared, a ring-shaped band), whatever its shape: a map computed from the mesh itself
    /// onto the cylinder (a periodic Tutte embedding, cut open between the loops, one loop at
    /// v = 0 and the other at v = 1), with no folded triangle and areas spread as evenly as
    /// its reweighting reaches; u periodic.
    CylinderMap,
}

/// A line in space: a cylinder's axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// A point on the axis.
    pub origin: DVec3,
    /// Its direction (any length but zero).
    pub direction: DVec3,
}

/// The parameters of every vertex of a mesh, and the domain they live on.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexParameters {
    /// `(u, v)` per vertex, in the mesh's vertex order.
    pub uv: Vec<DVec2>,
    /// The domain: plane, cylinder or sphere.
    pub topology: Topology,
}

impl Parametrization {
    /// The name used in options objects: `"planar"`, `"best-fit"`, `"cylindrical"`,
    /// `"spherical"`, `"toroidal"`, `"texcoords"`, `"disk"`, `"sphere-map"` or
    /// `"cylinder-map"`.
    pub fn name(&self) -> &'static str {
        match self {
            Parametrization::Planar(_) => "planar",
            Parametrization::BestFitPlane => "best-fit",
            Parametrization::Cylindrical(_) => "cylindrical",
            Parametrization::Spherical(_) => "spherical",
            Parametrization::Toroidal => "toroidal",
            Parametrization::TexCoords => "texcoords",
            Parametrization::Disk => "disk",
            Parametrization::SphereMap => "sphere-map",
            Parametrization::CylinderMap => "cylinder-map",
        }
    }

    /// The parametrization that fits a mesh, chosen by its topology first
    /// ([`MeshTopology`]), in this order: the file's texture coordinates if they are one chart
    /// that folds nothing (the mesh one manifold, consistently oriented part, and no triangle
    /// turned over or flat in texture space); otherwise the mesh's shape decides, with its
    /// vertices at equal positions welded first (an atlas's copies along its seams, so that
    /// its charts become the surface they cut; see [`Parametrization::apply`]): for one
    /// closed part of genus 0, spherical if it is star-shaped about its centroid (the
    /// projection is then fold-free and fast), else [`Parametrization::SphereMap`]; toroidal
    /// for a closed part of genus 1 (Euler characteristic 0) and spherical for one of higher
    /// genus, which [`MeshLines::new`] refuses with a message when the projection is measured
    /// to fold it or does not fit (no map from the mesh itself covers genus 1 or more yet: a
    /// ring fits, a knotted tube does not); planar (x, y) for a height
    /// field over the xy plane (with the faces oriented alike, 99% of their shadow on the xy
    /// plane cast from the same side, and that shadow at least 1% of their area); best-fit
    /// for one over a tilted plane (the same along the best-fit plane's normal);
    /// [`Parametrization::Disk`] for another mesh of one part with one boundary loop; for one
    /// part with two boundary loops and genus 0 (an annulus), cylindrical if that projection
    /// is measured to fold nothing, else [`Parametrization::CylinderMap`]; cylindrical
    /// otherwise. A mesh without faces gets its texture coordinates if it has them, else
    /// planar; an invalid one (which [`Parametrization::apply`] refuses) gets planar.
    ///
    /// [`MeshLines::new`]: crate::MeshLines::new
    pub fn auto(mesh: &PolygonMesh) -> Parametrization {
        choose(mesh).parametrization()
    }

    /// [`Parametrization::auto`], refused where its choice is known to fold the mesh with
    /// nothing better to offer (a closed surface of genus 1 or more the toroidal or spherical
    /// projection folds):
    /// what "auto" means to [`MeshLines::new`](crate::MeshLines::new) and to JS `lines()`.
    pub(crate) fn auto_checked(mesh: &PolygonMesh) -> Result<Parametrization, Error> {
        match choose(mesh) {
            Choice::Fits(p) => Ok(p),
            Choice::Folds {
                parametrization,
                found,
                folded,
                triangles,
            } => {
                let name = parametrization.name();
                // A projection `apply` refuses (a surface not star-shaped) folds everything.
                let (folds, take) = if folded < triangles {
                    (
                        format!("folds ({folded} of {triangles} triangles)"),
                        format!(
                            "ask for \"{name}\" to take the folded projection (its quality \
                             reports the folds), or "
                        ),
                    )
                } else {
                    ("does not fit".to_string(), String::new())
                };
                Err(Error::InvalidArgument {
                    argument: "parametrization",
                    message: format!(
                        "\"auto\" found no map for this mesh: it is {found} that the {name} \
                         projection {folds}, and no map from the mesh itself covers closed \
                         surfaces of genus 1 or more yet; {take}split the mesh into disks or \
                         annuli"
                    ),
                })
            }
        }
    }

    /// [`Parametrization::auto_checked`] with the hints a caller gave: the axis goes to the
    /// cylindrical projection and the centre to the spherical one when auto picks them; where
    /// auto picks a map computed from the mesh, the projection about the given axis (for a
    /// disk or an annulus) or centre (for a closed surface) is taken instead when it is
    /// measured to fold nothing, being exact and fast there. The JS options' `axis` and
    /// `center` come here; the Rust API takes a projection's hint by naming it.
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    pub(crate) fn auto_hinted(
        mesh: &PolygonMesh,
        axis: Option<Axis>,
        center: Option<DVec3>,
    ) -> Result<Parametrization, Error> {
        let chosen = Self::auto_checked(mesh)?;
        let hinted = match chosen {
            Parametrization::Cylindrical(None) => return Ok(Parametrization::Cylindrical(axis)),
            Parametrization::Spherical(None) => return Ok(Parametrization::Spherical(center)),
            Parametrization::Disk | Parametrization::CylinderMap => {
                axis.map(|a| Parametrization::Cylindrical(Some(a)))
            }
            Parametrization::SphereMap => center.map(|c| Parametrization::Spherical(Some(c))),
            _ => None,
        };
        // Measured on the welded shape, as `apply` parametrizes it.
        let welded = mesh.welded();
        let shape = welded.as_ref().map_or(mesh, |w| &w.mesh);
        let faces: Vec<u32> = (0..shape.face_count() as u32).collect();
        Ok(hinted
            .filter(|&p| measured_folds(shape, &TriangleMesh::new(shape, &faces), p) == 0)
            .unwrap_or(chosen))
    }

    /// Parameters for every vertex of `mesh`. Fails when the data has no extent the method
    /// needs (all vertices on one point or line, a vertex at the sphere's centre or on the
    /// cylinder's axis), when `TexCoords` is asked of a mesh without them, or for a zero axis.
    ///
    /// But for `TexCoords`, vertices at equal positions (within [`PolygonMesh`]'s weld
    /// tolerance, 1e-9 of the bounding box's diagonal) are one vertex: an atlas's copies along
    /// its seams get equal parameters, its charts are parametrized as the surface they cut
    /// (the maps computed from the mesh see the welded topology: an atlas of a cube is a
    /// closed surface of genus 0), and the projections' centroids and axes count each
    /// position once.
    pub fn apply(&self, mesh: &PolygonMesh) -> Result<VertexParameters, Error> {
        mesh.validate()?;
        if mesh.positions.is_empty() {
            return Err(Error::InvalidMesh("no vertices to parametrize".into()));
        }
        // The texture coordinates are per vertex: copies keep their own.
        let welded = match self {
            Parametrization::TexCoords => None,
            _ => mesh.welded(),
        };
        match welded {
            None => self.apply_welded(mesh, 0),
            Some(welded) => {
                let p = self.apply_welded(&welded.mesh, welded.merged())?;
                Ok(VertexParameters {
                    uv: welded.pull_back(&p.uv),
                    topology: p.topology,
                })
            }
        }
    }

    /// [`Parametrization::apply`] on a valid mesh with vertices, without copies of a vertex
    /// but for `TexCoords` (`merged` of them were welded away, for messages).
    fn apply_welded(&self, mesh: &PolygonMesh, merged: usize) -> Result<VertexParameters, Error> {
        let points = &mesh.positions;
        let plane = |uv| {
            Ok(VertexParameters {
                uv,
                topology: Topology::Plane,
            })
        };
        match *self {
            Parametrization::Planar(domain) => {
                let domain = match domain {
                    Some(d) => d,
                    None => PlanarDomain::bounding(points)?,
                };
                plane(domain.map(points))
            }
            Parametrization::BestFitPlane => {
                let frame = principal_frame(points);
                let (e1, e2, _) = frame.axes;
                plane(scaled(points, |p| {
                    let r = p - frame.centroid;
                    DVec2::new(r.dot(e1), r.dot(e2))
                })?)
            }
            Parametrization::Cylindrical(axis) => {
                let axis = match axis {
                    Some(a) => check_axis(a)?,
                    None => cylinder_axis(mesh),
                };
                cylindrical(points, axis)
            }
            Parametrization::Spherical(center) => {
                let frame = principal_frame(points);
                let center = center.unwrap_or(frame.centroid);
                if !center.is_finite() {
                    return Err(Error::InvalidArgument {
                        argument: "center",
                        message: format!("{center} is not a finite point"),
                    });
                }
                // Poles on the largest axis: (e2, e3, e1) is right-handed as (e1, e2, e3) is.
                let (e1, e2, e3) = frame.axes;
                let uv = points
                    .iter()
                    .enumerate()
                    .map(|(i, &p)| {
                        let r = p - center;
                        if r.length() <= 1e-12 * frame.size {
                            return Err(Error::InvalidMesh(format!(
                                "vertex {i} is at the centre of the spherical parametrization; \
                                 give a centre the object is star-shaped about"
                            )));
                        }
                        Ok(sphere_uv(DVec3::new(r.dot(e2), r.dot(e3), r.dot(e1))))
                    })
                    .collect::<Result<_, _>>()?;
                check_star_shaped(mesh, center)?;
                Ok(VertexParameters { uv, topology: Topology::Sphere })
            }
            Parametrization::Toroidal => toroidal(mesh),
            Parametrization::Disk => embedded(mesh, self, Topology::Plane, merged),
            Parametrization::SphereMap => embedded(mesh, self, Topology::Sphere, merged),
            Parametrization::CylinderMap => embedded(mesh, self, Topology::Cylinder, merged),
            Parametrization::TexCoords => match &mesh.texcoords {
                Some(t) => plane(t.clone()),
                None => Err(Error::InvalidMesh(
                    "the texcoords parametrization needs texture coordinates, and the mesh has none"
                        .into(),
                )),
            },
        }
    }
}

/// What [`Parametrization::auto`] found.
enum Choice {
    /// A parametrization that fits the mesh.
    Fits(Parametrization),
    /// The parametrization of the mesh's class, measured to fold it, with no map from the
    /// mesh itself to offer instead.
    Folds {
        parametrization: Parametrization,
        /// What the mesh is, for the message.
        found: String,
        folded: usize,
        triangles: usize,
    },
}

impl Choice {
    fn parametrization(&self) -> Parametrization {
        match *self {
            Choice::Fits(p)
            | Choice::Folds {
                parametrization: p, ..
            } => p,
        }
    }
}

/// [`Parametrization::auto`]'s choice: the texture coordinates when they are one chart that
/// folds nothing, else by the shape of the mesh with its copies of a vertex welded.
fn choose(mesh: &PolygonMesh) -> Choice {
    // A mesh whose public fields were set to something invalid: whatever `apply` refuses.
    if mesh.validate().is_err() {
        return Choice::Fits(Parametrization::Planar(None));
    }
    if mesh.texcoords.is_some() && (mesh.face_count() == 0 || one_flat_chart(mesh)) {
        return Choice::Fits(Parametrization::TexCoords);
    }
    let welded = mesh.welded();
    let shape = welded.as_ref().map_or(mesh, |w| &w.mesh);
    let chosen = by_shape(shape);
    // Closed surfaces of genus 1 and more have no map from the mesh itself yet: toroidal goes
    // to a simple part of genus 1 (it fits a ring, the paper's Fig. 6, and folds a knotted
    // tube), spherical to the others (it fits none: no ray from a centre meets a handle
    // once). Where the projection folds the mesh, auto says so instead of tearing it.
    let closed = MeshTopology::of(shape)
        .components
        .first()
        .is_some_and(|part| part.boundaries == 0 && part.genus() != Some(0));
    let projected = matches!(
        chosen,
        Parametrization::Toroidal | Parametrization::Spherical(None)
    );
    if !(closed && projected) {
        return Choice::Fits(chosen);
    }
    let faces: Vec<u32> = (0..shape.face_count() as u32).collect();
    let triangles = TriangleMesh::new(shape, &faces);
    let folded = measured_folds(shape, &triangles, chosen);
    if folded == 0 {
        return Choice::Fits(chosen);
    }
    let merged = welded.as_ref().map_or(0, |w| w.merged());
    Choice::Folds {
        parametrization: chosen,
        found: format!(
            "{}{}",
            MeshTopology::of(shape).describe(),
            if merged > 0 {
                format!(", with its {merged} copies of vertices at equal positions welded,")
            } else {
                String::new()
            }
        ),
        folded: folded.min(triangles.triangles.len()),
        triangles: triangles.triangles.len(),
    }
}

/// Whether a mesh's texture coordinates are one chart that folds nothing: one manifold,
/// consistently oriented part with no triangle flat or turned over in texture space. An
/// atlas (several charts, so several parts once its seams are cut) or coordinates that wrap
/// around a closed surface are not.
fn one_flat_chart(mesh: &PolygonMesh) -> bool {
    let faces: Vec<u32> = (0..mesh.face_count() as u32).collect();
    MeshTopology::of(mesh).is_simple()
        && measured_folds(
            mesh,
            &TriangleMesh::new(mesh, &faces),
            Parametrization::TexCoords,
        ) == 0
}

/// The choice by shape, for a mesh without copies of a vertex.
fn by_shape(mesh: &PolygonMesh) -> Parametrization {
    let topology = MeshTopology::of(mesh);
    // No faces, or none the topology counts (every one degenerate): nothing to map.
    let Some(part) = topology.components.first() else {
        return Parametrization::Planar(None);
    };
    let simple = topology.is_simple();
    if simple && part.boundaries == 0 && part.genus() == Some(0) {
        // A centre every ray from which meets the surface once makes the projection exact
        // enough and fast; other closed objects need a map of their own.
        let center = principal_frame(&mesh.positions).centroid;
        return if check_star_shaped(mesh, center).is_ok() {
            Parametrization::Spherical(None)
        } else {
            Parametrization::SphereMap
        };
    }
    if topology.components.len() > 1 && found_class(part).is_some() {
        // Several parts: a projection that is measured to fold nothing over all of them
        // (terrain with islands; tubes around one axis when the largest is an annulus),
        // else the map of the largest part's kind, which refuses the mesh with what was
        // found and how to take one part.
        let faces: Vec<u32> = (0..mesh.face_count() as u32).collect();
        let all = TriangleMesh::new(mesh, &faces);
        let around = found_class(part) == Some(Parametrization::CylinderMap);
        return [Parametrization::Planar(None), Parametrization::BestFitPlane]
            .into_iter()
            .chain(around.then_some(Parametrization::Cylindrical(None)))
            .find(|&p| measured_folds(mesh, &all, p) == 0)
            .or_else(|| found_class(part))
            .unwrap_or(Parametrization::Disk);
    }
    if part.boundaries == 0 && mesh.is_closed() {
        // Euler's characteristic V - E + F tells a ring (0) from a ball (2).
        return if part.euler == 0 && simple {
            Parametrization::Toroidal
        } else {
            Parametrization::Spherical(None)
        };
    }
    let normals = oriented_face_normals(mesh);
    // Single-valued along `direction`: the faces' shadows on the plane square to it barely
    // overlap (what faces the other way is under 1% of the shadow), and the surface is not
    // seen edge-on (the shadow is at least 1% of the area: an upright tube's is none, the
    // spikiest terrain's a few percent).
    let area: f64 = normals.iter().map(|n| n.length()).sum();
    let single_valued = |direction: DVec3| {
        let (mut up, mut down) = (0.0, 0.0);
        for n in &normals {
            let along = n.dot(direction);
            if along > 0.0 {
                up += along;
            } else {
                down -= along;
            }
        }
        up.min(down) <= 0.01 * (up + down) && up + down >= 0.01 * area
    };
    if simple && part.boundaries == 1 && part.genus() == Some(0) {
        // A disk: a projection where it is measured to fold nothing (exact and fast),
        // else the disk's own map.
        let triangles = TriangleMesh::new(mesh, &part.faces);
        return [Parametrization::Planar(None), Parametrization::BestFitPlane]
            .into_iter()
            .find(|&p| measured_folds(mesh, &triangles, p) == 0)
            .unwrap_or(Parametrization::Disk);
    }
    if simple && part.boundaries == 2 && part.genus() == Some(0) {
        // An annulus: the projection around the found axis where it folds nothing, else
        // the annulus's own map.
        let triangles = TriangleMesh::new(mesh, &part.faces);
        return if measured_folds(mesh, &triangles, Parametrization::Cylindrical(None)) == 0 {
            Parametrization::Cylindrical(None)
        } else {
            Parametrization::CylinderMap
        };
    }
    if single_valued(DVec3::Z) {
        Parametrization::Planar(None)
    } else if single_valued(principal_frame(&mesh.positions).axes.2) {
        Parametrization::BestFitPlane
    } else {
        Parametrization::Cylindrical(None)
    }
}

/// The axis of a tube-like mesh, through the vertices' centroid. Two estimates compete: the
/// direction the face normals vary least in (the smallest principal axis of the area-weighted
/// normals; a cylinder's normals are all square to its axis, which finds the axis of short,
/// wide tubes too) and each principal axis of the vertices (robust where noise swamps the
/// normals of a finely meshed scan). The one around which the vertices' distances vary least,
/// relative to their mean, wins: that is the axis the data is most nearly round about.
pub fn cylinder_axis(mesh: &PolygonMesh) -> Axis {
    let frame = principal_frame(&mesh.positions);
    let mut normals = DMat3::ZERO;
    for n in mesh.faces().map(|face| newell_normal(mesh, face)) {
        let length = n.length();
        if length > 0.0 {
            // Weight by area: n n^T / |n| = area * unit n unit n^T (times 2).
            normals += outer(n, n) * (1.0 / length);
        }
    }
    let (e1, e2, e3) = frame.axes;
    let mut candidates = vec![e1, e2, e3];
    if normals != DMat3::ZERO {
        candidates.insert(0, symmetric_eigen(normals).1[2]);
    }
    // Relative spread of the distances from a candidate axis through the centroid.
    let spread = |w: DVec3| {
        let (mut sum, mut sum2) = (0.0, 0.0);
        for &p in &mesh.positions {
            let r = p - frame.centroid;
            let d = (r - w * r.dot(w)).length();
            sum += d;
            sum2 += d * d;
        }
        let n = mesh.positions.len() as f64;
        let mean = sum / n;
        let variance = (sum2 / n - mean * mean).max(0.0);
        if mean > 0.0 {
            variance.sqrt() / mean
        } else {
            f64::INFINITY
        }
    };
    let direction = candidates
        .into_iter()
        .map(|w| (spread(w), w))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map_or(e1, |(_, w)| w);
    Axis {
        origin: frame.centroid,
        direction,
    }
}

/// The triangles of `triangles` (faces of `mesh`) that `p` folds; all of them where `p` does
/// not apply.
/// `mesh` is valid and, but for `TexCoords`, already welded.
fn measured_folds(mesh: &PolygonMesh, triangles: &TriangleMesh, p: Parametrization) -> usize {
    p.apply_welded(mesh, 0).map_or(usize::MAX, |params| {
        let local: Vec<DVec2> = triangles
            .mesh_vertex
            .iter()
            .map(|&v| params.uv[v as usize])
            .collect();
        map_quality(triangles, &local, params.topology).folded_faces
    })
}

/// The map computed from the mesh that fits a part: the sphere map for a closed surface of
/// genus 0, the disk map for a disk, the cylinder map for an annulus.
fn found_class(part: &Component) -> Option<Parametrization> {
    match (part.boundaries, part.genus()) {
        (0, Some(0)) => Some(Parametrization::SphereMap),
        (1, Some(0)) => Some(Parametrization::Disk),
        (2, Some(0)) => Some(Parametrization::CylinderMap),
        _ => None,
    }
}

/// The maps of [`crate::input::embedding`]: refused unless the mesh is one part of the
/// topology the map needs (a disk, an annulus, or a closed genus-0 surface), with what was
/// found (on `mesh`, from which `merged` copies of vertices were welded away).
fn embedded(
    mesh: &PolygonMesh,
    method: &Parametrization,
    topology: Topology,
    merged: usize,
) -> Result<VertexParameters, Error> {
    let found = MeshTopology::of(mesh);
    let part = found.components.first();
    let wanted = match topology {
        Topology::Sphere => (0, "a closed surface of genus 0"),
        Topology::Cylinder => (2, "an annulus (two boundary loops)"),
        _ => (1, "a disk (one boundary loop)"),
    };
    let fits =
        found.is_simple() && part.is_some_and(|p| p.boundaries == wanted.0 && p.genus() == Some(0));
    let Some(part) = part.filter(|_| fits) else {
        return Err(Error::InvalidArgument {
            argument: "parametrization",
            message: format!(
                "{:?} needs {}; the mesh is {}{}{}",
                method.name(),
                wanted.1,
                found.describe(),
                if merged > 0 {
                    format!(" (with its {merged} copies of vertices at equal positions welded)")
                } else {
                    String::new()
                },
                if found.components.len() > 1 {
                    " (take one part: PolygonMesh::component, or component: \"largest\" or an index in JS)"
                } else {
                    ""
                }
            ),
        });
    };
    let triangles = TriangleMesh::new(mesh, &part.faces);
    let local = match topology {
        Topology::Sphere => sphere_map(&triangles)?,
        Topology::Cylinder => cylinder_map(&triangles)?,
        _ => disk_map(&triangles)?,
    };
    // Vertices no face uses make no edges; they get the domain's first point.
    let mut uv = vec![DVec2::ZERO; mesh.positions.len()];
    for (k, &v) in triangles.mesh_vertex.iter().enumerate() {
        uv[v as usize] = local[k];
    }
    Ok(VertexParameters { uv, topology })
}

/// Refuses a spherical parametrization that folds the surface over: with the faces oriented
/// alike, a star-shaped object's faces all face away from its centre (or all towards it).
/// More than 2% of the face area facing the other way means rays from the centre cross the
/// surface more than once, and the fit would be folded there.
fn check_star_shaped(mesh: &PolygonMesh, center: DVec3) -> Result<(), Error> {
    let (mut out, mut inward) = (0.0, 0.0);
    for (face, n) in mesh.faces().zip(oriented_face_normals(mesh)) {
        let middle = face
            .iter()
            .map(|&v| mesh.positions[v as usize])
            .sum::<DVec3>()
            / face.len() as f64;
        let along = n.dot(middle - center);
        if along > 0.0 {
            out += n.length();
        } else if along < 0.0 {
            inward += n.length();
        }
    }
    let folded = out.min(inward) / (out + inward).max(f64::MIN_POSITIVE);
    if folded > 0.02 {
        return Err(Error::InvalidMesh(format!(
            "the object is not star-shaped about the centre {center}: {:.0}% of its face area \
             faces the centre, so the spherical parametrization would fold it; give a centre \
             every ray from which meets the surface once, or another parametrization",
            100.0 * folded
        )));
    }
    Ok(())
}

fn toroidal(mesh: &PolygonMesh) -> Result<VertexParameters, Error> {
    let frame = principal_frame(&mesh.positions);
    let (e1, e2, w) = frame.axes;
    let local: Vec<(f64, f64, f64)> = mesh
        .positions
        .iter()
        .map(|&p| {
            let r = p - frame.centroid;
            let (x, y, h) = (r.dot(e1), r.dot(e2), r.dot(w));
            (y.atan2(x), x.hypot(y), h)
        })
        .collect();
    let ring = local.iter().map(|l| l.1).sum::<f64>() / local.len() as f64;
    if ring.is_nan() || ring <= 1e-12 * frame.size {
        return Err(Error::InvalidMesh(
            "the vertices have no ring around their smallest principal axis: no torus fits them"
                .into(),
        ));
    }
    let turn = |angle: f64| wrap_unit(angle / TAU);
    let uv = local
        .iter()
        .map(|&(angle, rho, h)| DVec2::new(turn(angle), turn(h.atan2(rho - ring))))
        .collect();
    Ok(VertexParameters {
        uv,
        topology: Topology::Torus,
    })
}

fn check_axis(axis: Axis) -> Result<Axis, Error> {
    let ok = axis.origin.is_finite() && axis.direction.is_finite() && axis.direction.length() > 0.0;
    if ok {
        Ok(axis)
    } else {
        Err(Error::InvalidArgument {
            argument: "axis",
            message: "needs a finite origin and a finite, non-zero direction".into(),
        })
    }
}

fn cylindrical(points: &[DVec3], axis: Axis) -> Result<VertexParameters, Error> {
    let w = axis.direction.normalize();
    // u = 0 along the direction, square to the axis, the vertices spread most in.
    let mut spread = DMat3::ZERO;
    for &p in points {
        let r = p - axis.origin;
        let r = r - w * r.dot(w);
        spread += outer(r, r);
    }
    let e1 = symmetric_eigen(spread).1[0];
    let e1 = (e1 - w * e1.dot(w)).normalize_or(w.any_orthonormal_vector());
    let e2 = w.cross(e1);
    let heights: Vec<f64> = points.iter().map(|&p| (p - axis.origin).dot(w)).collect();
    let (lo, hi) = heights
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &h| {
            (lo.min(h), hi.max(h))
        });
    if hi.partial_cmp(&lo) != Some(core::cmp::Ordering::Greater) {
        return Err(Error::InvalidMesh(
            "the vertices have no extent along the cylinder's axis".into(),
        ));
    }
    let uv = points
        .iter()
        .zip(&heights)
        .map(|(&p, &h)| {
            let r = p - axis.origin;
            let u = wrap_unit(r.dot(e2).atan2(r.dot(e1)) / TAU);
            DVec2::new(u, (h - lo) / (hi - lo))
        })
        .collect();
    Ok(VertexParameters {
        uv,
        topology: Topology::Cylinder,
    })
}

/// Maps points to 2-D by `project`, then scales each coordinate to [0, 1] over their extent.
fn scaled(points: &[DVec3], project: impl Fn(DVec3) -> DVec2) -> Result<Vec<DVec2>, Error> {
    let flat: Vec<DVec2> = points.iter().map(|&p| project(p)).collect();
    let (lo, hi) = bounds2(flat.iter().copied());
    let extent = hi - lo;
    if !(extent.x > 0.0 && extent.y > 0.0) {
        return Err(Error::InvalidMesh(
            "the vertices lie on a line or a point: no plane fits them".into(),
        ));
    }
    Ok(flat.iter().map(|&q| (q - lo) / extent).collect())
}

/// Centroid, principal axes (largest spread first, right-handed, the last turned towards +z
/// where it is not square to z) and the size of a point set.
struct PrincipalFrame {
    centroid: DVec3,
    axes: (DVec3, DVec3, DVec3),
    /// The bounding-box diagonal.
    size: f64,
}

fn principal_frame(points: &[DVec3]) -> PrincipalFrame {
    let centroid = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    let covariance = points
        .iter()
        .map(|&p| outer(p - centroid, p - centroid))
        .fold(DMat3::ZERO, |a, b| a + b);
    let [e1, _, e3] = symmetric_eigen(covariance).1;
    let e3 = if e3.z < 0.0 { -e3 } else { e3 };
    let e2 = e3.cross(e1);
    let (lo, hi) = bounds3(points.iter().copied());
    PrincipalFrame {
        centroid,
        axes: (e1, e2, e3),
        size: (hi - lo).length(),
    }
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Eigenvalues (largest first) and unit eigenvectors of a symmetric 3x3 matrix, by cyclic
/// Jacobi rotations (exact to rounding for any symmetric input, repeated eigenvalues too).
pub(crate) fn symmetric_eigen(m: DMat3) -> ([f64; 3], [DVec3; 3]) {
    let mut a = m.to_cols_array_2d();
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    for _sweep in 0..50 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * scale || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A <- J^T A J and V <- V J, with J the rotation in the (p, q) plane.
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (row_p, row_q) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * row_p[k] - s * row_q[k];
                a[q][k] = s * row_p[k] + c * row_q[k];
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    // The rotations treat `v[row][column]`: eigenvector k is column k.
    let mut pairs: Vec<(f64, DVec3)> = (0..3)
        .map(|k| (a[k][k], DVec3::new(v[0][k], v[1][k], v[2][k]).normalize()))
        .collect();
    pairs.sort_by(|x, y| y.0.total_cmp(&x.0));
    (
        [pairs[0].0, pairs[1].0, pairs[2].0],
        [pairs[0].1, pairs[1].1, pairs[2].1],
    )
}

#[cfg(test)]
mod tests {
    use super::{Axis, Parametrization};
    use crate::test_support::shapes::dumbbell;
    use crate::test_support::{grid_mesh, Faces};
    use glam::DVec3;

    tests! {
        fn auto_takes_the_projection_about_a_given_axis_where_it_folds_nothing() {
            // 250 degrees of a tube around z: a disk no plane projection fits.
            let tube = grid_mesh(40, 31, false, Faces::Triangles, |i, j| {
                let angle = 250f64.to_radians() * i as f64 / 39.0;
                DVec3::new(angle.cos(), angle.sin(), 0.1 * j as f64)
            });
            assert_eq!(Parametrization::auto(&tube), Parametrization::Disk);
            let axis = Axis { origin: DVec3::ZERO, direction: DVec3::Z };
            let hinted = Parametrization::auto_hinted(&tube, Some(axis), None).unwrap();
            assert_eq!(hinted, Parametrization::Cylindrical(Some(axis)));
            // An axis across the tube folds it: the disk's own map stays.
            let across = Axis { origin: DVec3::ZERO, direction: DVec3::X };
            let kept = Parametrization::auto_hinted(&tube, Some(across), None).unwrap();
            assert_eq!(kept, Parametrization::Disk);
            // No centre sees a bent dumbbell's every face once: its own map stays.
            let mesh = dumbbell(800);
            let kept = Parametrization::auto_hinted(&mesh, None, Some(DVec3::ZERO)).unwrap();
            assert_eq!(kept, Parametrization::SphereMap);
        }
    }
}
