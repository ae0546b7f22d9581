//! The edges of a polygon mesh, each undirected edge once: all of them, the creases, or a
//! reproducible random part.

use crate::input::polygon_mesh::PolygonMesh;
use crate::model::Error;
use glam::DVec3;

/// Which edges [`mesh_edges`] returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EdgeSelection {
    /// Every edge.
    All,
    /// Edges whose two faces' normals differ by at least `degrees` (0 keeps every edge, 90
    /// keeps a cube's edges and drops the edges inside its flat sides). Boundary edges (one
    /// face), non-manifold edges (three or more faces), edges a face passes twice and edges of a
    /// face whose normal is zero are always kept. Normals are Newell normals; when the two faces
    /// run through the edge in the same direction (inconsistent orientation) one is flipped, so
    /// that coplanar faces count as 0 degrees either way. `degrees` must be in [0, 180].
    MinDihedral {
        /// The smallest angle between the faces' normals that keeps an edge, in degrees.
        degrees: f64,
    },
    /// `round(fraction * E)` of the `E` edges, drawn uniformly without replacement by a
    /// SplitMix64 generator started at `seed`: the same mesh, fraction and seed always give the
    /// same edges. `fraction` must be in (0, 1]; a small fraction of few edges may round to none.
    Fraction {
        /// The part of the edges kept, in (0, 1].
        fraction: f64,
        /// Seed of the generator.
        seed: u64,
    },
}

/// The mesh's undirected edges, each once as `[a, b]` with `a < b`, in increasing order, taken
/// from each face's consecutive vertices (last to first included) and then selected.
///
/// A face that repeats a vertex consecutively (a degenerate triangle of an STL file) gives no
/// edge from a vertex to itself. Seams split by a reader (OBJ texture seams) are separate
/// vertices, so their edges count as boundary edges.
///
/// Errors: [`Error::InvalidParameter`] for `degrees` outside [0, 180] or `fraction` outside
/// (0, 1] (NaN included), and [`Error::InvalidMesh`] for a mesh that
/// [`PolygonMesh::validate`] refuses.
pub fn mesh_edges(mesh: &PolygonMesh, selection: EdgeSelection) -> Result<Vec<[u32; 2]>, Error> {
    match selection {
        EdgeSelection::MinDihedral { degrees } if !(0.0..=180.0).contains(&degrees) => {
            return Err(Error::InvalidParameter {
                name: "degrees",
                value: degrees,
                requirement: "a number of degrees from 0 to 180",
            })
        }
        EdgeSelection::Fraction { fraction, .. } if !(fraction > 0.0 && fraction <= 1.0) => {
            return Err(Error::InvalidParameter {
                name: "fraction",
                value: fraction,
                requirement: "a number > 0 and <= 1",
            })
        }
        _ => {}
    }
    mesh.validate()?;
    let uses = EdgeUse::collect(mesh);
    let groups = uses.chunk_by(|a, b| a.edge == b.edge);
    Ok(match selection {
        EdgeSelection::All => groups.map(|g| g[0].edge).collect(),
        EdgeSelection::MinDihedral { degrees } => {
            let normals: Vec<DVec3> = mesh.faces().map(|f| newell_normal(mesh, f)).collect();
            groups
                .filter(|g| match g {
                    [a, b] => dihedral_degrees(a, b, &normals).is_none_or(|angle| angle >= degrees),
                    _ => true,
                })
                .map(|g| g[0].edge)
                .collect()
        }
        EdgeSelection::Fraction { fraction, seed } => {
            let mut edges: Vec<[u32; 2]> = groups.map(|g| g[0].edge).collect();
            let keep = ((fraction * edges.len() as f64).round() as usize).min(edges.len());
            // A partial Fisher-Yates shuffle: the first `keep` places get a uniform sample.
            let mut rng = SplitMix64(seed);
            for i in 0..keep {
                let j = i + rng.below(edges.len() - i);
                edges.swap(i, j);
            }
            edges.truncate(keep);
            edges.sort_unstable();
            edges
        }
    })
}

/// One face's use of an edge.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EdgeUse {
    /// The edge's vertices, smaller first.
    pub edge: [u32; 2],
    /// The face using it.
    pub face: u32,
    /// Whether the face runs from `edge[0]` to `edge[1]`.
    pub forward: bool,
}

impl EdgeUse {
    /// Every face's uses of its edges, sorted by edge (then face). Faces whose offsets or
    /// vertices are out of bounds are skipped, so that this never panics on a mesh whose public
    /// fields were set by hand.
    pub(crate) fn collect(mesh: &PolygonMesh) -> Vec<EdgeUse> {
        let mut uses = Vec::with_capacity(mesh.face_vertices.len());
        for (f, w) in mesh.face_offsets.windows(2).enumerate() {
            let Some(face) = mesh.face_vertices.get(w[0] as usize..w[1] as usize) else {
                continue;
            };
            for (k, &a) in face.iter().enumerate() {
                let b = face[(k + 1) % face.len()];
                if a != b {
                    uses.push(EdgeUse {
                        edge: [a.min(b), a.max(b)],
                        face: f as u32,
                        forward: a < b,
                    });
                }
            }
        }
        uses.sort_unstable_by_key(|u| (u.edge, u.face));
        uses
    }
}

/// The Newell normal of a face (its vector area, doubled); zero for a degenerate face.
pub(crate) fn newell_normal(mesh: &PolygonMesh, face: &[u32]) -> DVec3 {
    let origin = mesh.positions[face[0] as usize];
    let mut normal = DVec3::ZERO;
    for k in 1..face.len().saturating_sub(1) {
        let a = mesh.positions[face[k] as usize] - origin;
        let b = mesh.positions[face[k + 1] as usize] - origin;
        normal += a.cross(b);
    }
    normal
}

/// The angle between the normals of the two faces at an edge, in degrees; `None` when it is
/// not defined (one face twice, or a zero normal).
fn dihedral_degrees(a: &EdgeUse, b: &EdgeUse, normals: &[DVec3]) -> Option<f64> {
    if a.face == b.face {
        return None;
    }
    let na = normals[a.face as usize];
    let mut nb = normals[b.face as usize];
    if na == DVec3::ZERO || nb == DVec3::ZERO {
        return None;
    }
    if a.forward == b.forward {
        nb = -nb;
    }
    // atan2 of |cross| and dot stays accurate near 0 and 180 degrees, unlike acos.
    Some(na.cross(nb).length().atan2(na.dot(nb)).to_degrees())
}

/// SplitMix64: a small, well-mixed generator, enough to draw edges reproducibly.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n > 0`), by the high half of a 128-bit product.
    fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }
}

/// Every face's Newell normal, turned so that faces sharing an edge agree on their side: a
/// face that runs through a shared edge the same way as the neighbour it is reached from is
/// flipped, spreading outward from the first face of each connected part. Files with mixed
/// winding (common in exports) get one side; on a non-orientable mesh some faces stay as read.
pub(crate) fn oriented_face_normals(mesh: &PolygonMesh) -> Vec<DVec3> {
    let faces = mesh.face_count();
    let uses = EdgeUse::collect(mesh);
    // Edge uses grouped by edge: neighbours of each face through each of its edges.
    let mut by_face: Vec<Vec<usize>> = vec![Vec::new(); faces];
    for (k, u) in uses.iter().enumerate() {
        by_face[u.face as usize].push(k);
    }
    let group = |k: usize| {
        let edge = uses[k].edge;
        let start = uses.partition_point(|u| u.edge < edge);
        let end = uses.partition_point(|u| u.edge <= edge);
        start..end
    };
    let mut flip: Vec<Option<bool>> = vec![None; faces];
    let mut stack = Vec::new();
    for seed in 0..faces {
        if flip[seed].is_some() {
            continue;
        }
        flip[seed] = Some(false);
        stack.push(seed);
        while let Some(f) = stack.pop() {
            let flipped = flip[f] == Some(true);
            for &k in &by_face[f] {
                let runs_forward = uses[k].forward != flipped;
                for other in group(k) {
                    let g = uses[other].face as usize;
                    if flip[g].is_none() {
                        // g must run through the edge the other way round.
                        flip[g] = Some(uses[other].forward == runs_forward);
                        stack.push(g);
                    }
                }
            }
        }
    }
    mesh.faces()
        .zip(&flip)
        .map(|(face, flip)| {
            let n = newell_normal(mesh, face);
            if *flip == Some(true) {
                -n
            } else {
                n
            }
        })
        .collect()
}
