//! What a mesh is, topologically: its connected parts, the boundary loops of each, the Euler
//! characteristic and genus, and what keeps it from being a manifold surface. The
//! parametrizations are chosen by this, not by the mesh's shape.

use crate::input::polygon_mesh::PolygonMesh;

/// The topology of a polygon mesh's faces, as found.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshTopology {
    /// Connected parts (faces sharing an edge are connected), largest first by face count.
    pub components: Vec<Component>,
    /// Edges used by more than two faces.
    pub non_manifold_edges: usize,
    /// Edges used twice in the same direction: faces whose orientations disagree.
    pub misoriented_edges: usize,
    /// Faces with fewer than three distinct vertices (an STL facet welded to an edge): left
    /// out of the parts.
    pub degenerate_faces: usize,
}

/// One connected part of a mesh.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Component {
    /// Its faces, in the mesh's order.
    pub faces: Vec<u32>,
    /// The vertices its faces use.
    pub vertices: usize,
    /// Its undirected edges.
    pub edges: usize,
    /// Its boundary loops (chains of edges used by one face).
    pub boundaries: usize,
    /// `V - E + F`.
    pub euler: i64,
}

impl Component {
    /// The genus of an orientable surface with this Euler characteristic and boundary count:
    /// `(2 - euler - boundaries) / 2`, `None` when that is not a whole number >= 0.
    pub fn genus(&self) -> Option<u32> {
        let twice = 2 - self.euler - self.boundaries as i64;
        (twice >= 0 && twice % 2 == 0).then_some((twice / 2) as u32)
    }

    /// "a closed surface of genus 0", "a disk", "an annulus", ...: for messages.
    pub fn describe(&self) -> String {
        match (self.boundaries, self.genus()) {
            (0, Some(0)) => "a closed surface of genus 0 (sphere-like)".into(),
            (0, Some(1)) => "a closed surface of genus 1 (torus-like)".into(),
            (0, Some(g)) => format!("a closed surface of genus {g}"),
            (1, Some(0)) => "a disk (one boundary loop)".into(),
            (2, Some(0)) => "an annulus (two boundary loops)".into(),
            (b, Some(g)) => format!("a surface of genus {g} with {b} boundary loops"),
            (b, None) => format!(
                "a surface with Euler characteristic {} and {b} boundary loops",
                self.euler
            ),
        }
    }
}

/// One directed edge of a face: its endpoints, smaller first, and whether it runs that way.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct HalfEdge {
    edge: (u32, u32),
    forward: bool,
    face: u32,
}

impl MeshTopology {
    /// The topology of `mesh` (assumed valid: [`PolygonMesh::validate`]).
    pub fn of(mesh: &PolygonMesh) -> MeshTopology {
        let mut halves = Vec::with_capacity(mesh.face_vertices.len());
        let distinct = |face: &[u32]| {
            let mut v = face.to_vec();
            v.sort_unstable();
            v.dedup();
            v.len()
        };
        let valid: Vec<bool> = mesh.faces().map(|face| distinct(face) >= 3).collect();
        for (f, face) in mesh.faces().enumerate() {
            if !valid[f] {
                continue;
            }
            for (k, &a) in face.iter().enumerate() {
                let b = face[(k + 1) % face.len()];
                if a != b {
                    let (edge, forward) = if a < b {
                        ((a, b), true)
                    } else {
                        ((b, a), false)
                    };
                    halves.push(HalfEdge {
                        edge,
                        forward,
                        face: f as u32,
                    });
                }
            }
        }
        halves.sort_unstable();
        let mut faces = UnionFind::new(mesh.face_count());
        let (mut non_manifold_edges, mut misoriented_edges) = (0, 0);
        // Boundary half-edges as they run in their face: (from, to).
        let mut boundary = Vec::new();
        for group in halves.chunk_by(|a, b| a.edge == b.edge) {
            for pair in group.windows(2) {
                faces.join(pair[0].face, pair[1].face);
            }
            match group {
                [only] => {
                    let (a, b) = only.edge;
                    boundary.push((only.face, if only.forward { (a, b) } else { (b, a) }));
                }
                [x, y] => misoriented_edges += usize::from(x.forward == y.forward),
                _ => non_manifold_edges += 1,
            }
        }
        let mut by_root: Vec<Vec<u32>> = vec![Vec::new(); mesh.face_count()];
        for f in 0..mesh.face_count() as u32 {
            if valid[f as usize] {
                by_root[faces.find(f) as usize].push(f);
            }
        }
        let mut components: Vec<Component> = by_root
            .into_iter()
            .filter(|f| !f.is_empty())
            .map(|f| Component {
                faces: f,
                vertices: 0,
                edges: 0,
                boundaries: 0,
                euler: 0,
            })
            .collect();
        components.sort_by_key(|c| (std::cmp::Reverse(c.faces.len()), c.faces[0]));
        let mut component_of = vec![0u32; mesh.face_count()];
        for (c, component) in components.iter().enumerate() {
            for &f in &component.faces {
                component_of[f as usize] = c as u32;
            }
        }
        let mut seen = vec![u32::MAX; mesh.positions.len()];
        for (c, component) in components.iter_mut().enumerate() {
            for &f in &component.faces {
                for &v in mesh.face(f as usize) {
                    if seen[v as usize] != c as u32 {
                        seen[v as usize] = c as u32;
                        component.vertices += 1;
                    }
                }
            }
        }
        for group in halves.chunk_by(|a, b| a.edge == b.edge) {
            components[component_of[group[0].face as usize] as usize].edges += 1;
        }
        for face in boundary_loops(&boundary) {
            components[component_of[face as usize] as usize].boundaries += 1;
        }
        for c in &mut components {
            c.euler = c.vertices as i64 - c.edges as i64 + c.faces.len() as i64;
        }
        MeshTopology {
            components,
            non_manifold_edges,
            misoriented_edges,
            degenerate_faces: valid.iter().filter(|&&v| !v).count(),
        }
    }

    /// Whether the mesh is one manifold, consistently oriented part (faces with fewer than
    /// three distinct vertices aside).
    pub fn is_simple(&self) -> bool {
        self.components.len() == 1 && self.non_manifold_edges == 0 && self.misoriented_edges == 0
    }

    /// What was found, for messages: "2 components: a closed surface of genus 0 (...), ...".
    pub fn describe(&self) -> String {
        let mut text = match self.components.as_slice() {
            [] => "without faces".to_string(),
            [one] => one.describe(),
            many => {
                let parts: Vec<String> = many.iter().take(3).map(Component::describe).collect();
                let more = if many.len() > 3 { ", ..." } else { "" };
                format!("{} components: {}{more}", many.len(), parts.join(", "))
            }
        };
        let plural =
            |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        if self.non_manifold_edges > 0 {
            text += &format!(
                "; {} in more than two faces",
                plural(self.non_manifold_edges, "edge", "edges")
            );
        }
        if self.misoriented_edges > 0 {
            text += &format!(
                "; {} between faces of opposite orientation",
                plural(self.misoriented_edges, "edge", "edges")
            );
        }
        if self.degenerate_faces > 0 {
            text += &format!(
                "; {} with fewer than three distinct vertices, left out",
                plural(self.degenerate_faces, "face", "faces")
            );
        }
        text
    }
}

/// The face of one boundary half-edge of each boundary loop. Loops are followed from each
/// half-edge to the one that starts where it ends; at a vertex where several loops touch,
/// the walk takes any continuation, so loops that touch there may be counted as one (such a
/// mesh is not a manifold surface anyway).
fn boundary_loops(boundary: &[(u32, (u32, u32))]) -> Vec<u32> {
    let mut starts: Vec<(u32, usize)> = boundary
        .iter()
        .enumerate()
        .map(|(k, &(_, (a, _)))| (a, k))
        .collect();
    starts.sort_unstable();
    let mut used = vec![false; boundary.len()];
    let mut loops = Vec::new();
    for first in 0..boundary.len() {
        if used[first] {
            continue;
        }
        loops.push(boundary[first].0);
        let mut k = first;
        loop {
            used[k] = true;
            let to = boundary[k].1 .1;
            let from = starts.partition_point(|&(a, _)| a < to);
            let next = starts[from..]
                .iter()
                .take_while(|&&(a, _)| a == to)
                .find(|&&(_, j)| !used[j]);
            match next {
                Some(&(_, j)) => k = j,
                None => break,
            }
        }
    }
    loops
}

/// Disjoint sets of faces, with path halving.
struct UnionFind(Vec<u32>);

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind((0..n as u32).collect())
    }

    fn find(&mut self, mut x: u32) -> u32 {
        while self.0[x as usize] != x {
            let parent = self.0[self.0[x as usize] as usize];
            self.0[x as usize] = parent;
            x = parent;
        }
        x
    }

    fn join(&mut self, a: u32, b: u32) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[a.max(b) as usize] = a.min(b);
        }
    }
}
