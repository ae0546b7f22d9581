//! A fill-reducing elimination order: nested dissection by breadth-first level structures
//! (A. George, "Nested dissection of a regular finite element mesh", SIAM J. Numer. Anal.
//! 10, 1973; the automatic variant of George and Liu, "An automatic nested dissection
//! algorithm for irregular finite element problems", SIAM J. Numer. Anal. 15, 1978).
//!
//! The graphs here are meshes' edge graphs: planar, or nearly so, with a few neighbours a
//! vertex. For those a middle level of a breadth-first search from a far vertex is a small
//! separator (about the square root of the part's size), and ordering the separator after
//! the two halves it splits, recursively, keeps the Cholesky factor's fill near `n log n`
//! where a band order (Cuthill-McKee) fills `n^1.5`.

/// Parts this small are eliminated in the order they come: their fill is at most their size
/// squared, and splitting them costs more searches than it saves.
const LEAF: usize = 16;

/// The undirected graph of a symmetric matrix's off-diagonal entries, as compressed rows.
pub(crate) struct Graph<'a> {
    /// `neighbours[starts[v]..starts[v + 1]]` are `v`'s neighbours.
    pub(crate) starts: &'a [usize],
    pub(crate) neighbours: &'a [u32],
}

impl Graph<'_> {
    fn vertices(&self) -> usize {
        self.starts.len() - 1
    }

    fn of(&self, v: u32) -> &[u32] {
        &self.neighbours[self.starts[v as usize]..self.starts[v as usize + 1]]
    }
}

/// The elimination order: `order[k]` is the vertex eliminated `k`-th.
pub(crate) fn nested_dissection(graph: &Graph) -> Vec<u32> {
    let n = graph.vertices();
    let mut order = vec![0u32; n];
    let mut search = Search::new(n);
    // Parts still to order, each with the first position of its range in `order`.
    let mut parts: Vec<(Vec<u32>, usize)> = vec![((0..n as u32).collect(), 0)];
    while let Some((part, start)) = parts.pop() {
        if part.len() <= LEAF {
            order[start..start + part.len()].copy_from_slice(&part);
            continue;
        }
        search.enter(&part);
        let root = search.far_vertex(graph, part[0]);
        search.levels(graph, root);
        if search.reached.len() < part.len() {
            // Disconnected: each component a part of its own, with nothing between them.
            let mut at = start;
            for component in search.components(graph, &part) {
                let size = component.len();
                parts.push((component, at));
                at += size;
            }
            continue;
        }
        let Some(middle) = search.middle_level(part.len()) else {
            // Fewer than three levels (a star or a clique): nothing small separates it.
            order[start..start + part.len()].copy_from_slice(&part);
            continue;
        };
        let (below, above, separator) = search.dissect(graph, middle);
        let end = start + part.len();
        order[end - separator.len()..end].copy_from_slice(&separator);
        parts.push((above, start + below.len()));
        parts.push((below, start));
    }
    order
}

/// Breadth-first searches restricted to one part of the graph, with scratch kept across
/// parts (stamps instead of clearing).
struct Search {
    /// `part[v] == stamp` for the vertices of the current part.
    part: Vec<u32>,
    /// `seen[v] == visit` for the vertices the current search reached.
    seen: Vec<u32>,
    level: Vec<u32>,
    stamp: u32,
    visit: u32,
    /// The last search's vertices in the order reached, and where each level starts in it.
    reached: Vec<u32>,
    level_starts: Vec<usize>,
}

impl Search {
    fn new(n: usize) -> Search {
        Search {
            part: vec![0; n],
            seen: vec![0; n],
            level: vec![0; n],
            stamp: 0,
            visit: 0,
            reached: Vec::new(),
            level_starts: Vec::new(),
        }
    }

    fn enter(&mut self, part: &[u32]) {
        self.stamp += 1;
        for &v in part {
            self.part[v as usize] = self.stamp;
        }
    }

    fn in_part(&self, v: u32) -> bool {
        self.part[v as usize] == self.stamp
    }

    /// The level structure rooted at `root` over the current part.
    fn levels(&mut self, graph: &Graph, root: u32) {
        self.visit += 1;
        self.reached.clear();
        self.level_starts.clear();
        self.reached.push(root);
        self.seen[root as usize] = self.visit;
        self.level[root as usize] = 0;
        let mut head = 0;
        let mut depth = 0;
        while head < self.reached.len() {
            let v = self.reached[head];
            if head == 0 || self.level[v as usize] != depth {
                depth = self.level[v as usize];
                self.level_starts.push(head);
            }
            head += 1;
            for &w in graph.of(v) {
                if self.in_part(w) && self.seen[w as usize] != self.visit {
                    self.seen[w as usize] = self.visit;
                    self.level[w as usize] = depth + 1;
                    self.reached.push(w);
                }
            }
        }
        self.level_starts.push(self.reached.len());
    }

    /// A pseudo-peripheral vertex (Gibbs, Poole and Stockmeyer): from `start`, the vertex of
    /// least degree in the last level, again while the structure gets deeper.
    fn far_vertex(&mut self, graph: &Graph, start: u32) -> u32 {
        let mut root = start;
        self.levels(graph, root);
        for _ in 0..4 {
            let depth = self.level_starts.len();
            let last = &self.reached[self.level_starts[depth - 2]..];
            let candidate = *last.iter().min_by_key(|&&v| graph.of(v).len()).unwrap();
            self.levels(graph, candidate);
            if self.level_starts.len() <= depth {
                break;
            }
            root = candidate;
        }
        root
    }

    /// The connected components of the current part, found in one pass: each search's
    /// vertices leave the part (stamp 0 is no part's), so the next starts from a vertex no
    /// earlier search reached. Splitting one component off at a time would cost the
    /// component count times the part's size (a hundred thousand isolated vertices).
    fn components(&mut self, graph: &Graph, part: &[u32]) -> Vec<Vec<u32>> {
        let mut components = Vec::new();
        for &v in part {
            if self.in_part(v) {
                self.levels(graph, v);
                for &w in &self.reached {
                    self.part[w as usize] = 0;
                }
                components.push(self.reached.clone());
            }
        }
        components
    }

    /// The level at which half the part has been reached, kept off the first and last.
    fn middle_level(&self, size: usize) -> Option<usize> {
        let levels = self.level_starts.len() - 1;
        if levels < 3 {
            return None;
        }
        let half = self.level_starts.partition_point(|&s| s < size / 2);
        Some(half.clamp(2, levels - 1) - 1)
    }

    /// The levels below `middle`, those above, and the middle level as the separator, less
    /// its vertices with no neighbour above (they join the lower half: the middle level
    /// still separates the halves without them).
    fn dissect(&self, graph: &Graph, middle: usize) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
        let s = &self.level_starts;
        let mut below = self.reached[..s[middle]].to_vec();
        let above = self.reached[s[middle + 1]..].to_vec();
        let mut separator = Vec::new();
        for &v in &self.reached[s[middle]..s[middle + 1]] {
            let touches_above = graph
                .of(v)
                .iter()
                .any(|&w| self.in_part(w) && self.level[w as usize] as usize > middle);
            if touches_above {
                separator.push(v);
            } else {
                below.push(v);
            }
        }
        (below, above, separator)
    }
}

#[cfg(test)]
mod tests {
    use super::{nested_dissection, Graph, Search};

    /// Compressed rows of the undirected graph with `edges` over `n` vertices.
    fn from_edges(n: u32, edges: &[(u32, u32)]) -> (Vec<usize>, Vec<u32>) {
        let mut lists = vec![Vec::new(); n as usize];
        for &(a, b) in edges {
            lists[a as usize].push(b);
            lists[b as usize].push(a);
        }
        let mut starts = vec![0];
        for l in &lists {
            starts.push(starts.last().unwrap() + l.len());
        }
        (starts, lists.concat())
    }

    /// The edges of the 5-point grid of `w x h` vertices, from vertex `first` on.
    fn grid_edges(w: u32, h: u32, first: u32) -> Vec<(u32, u32)> {
        let mut edges = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let v = first + y * w + x;
                if x + 1 < w {
                    edges.push((v, v + 1));
                }
                if y + 1 < h {
                    edges.push((v, v + w));
                }
            }
        }
        edges
    }

    tests! {
        fn the_order_is_a_permutation() {
            let path: Vec<(u32, u32)> = (0..99).map(|v| (v, v + 1)).collect();
            // Two grids and 7 vertices with no edges: three kinds of component.
            let mut apart = grid_edges(10, 10, 0);
            apart.extend(grid_edges(12, 9, 100));
            for (n, edges) in [(37 * 23, grid_edges(37, 23, 0)), (100, path), (215, apart)] {
                let (starts, neighbours) = from_edges(n, &edges);
                let order = nested_dissection(&Graph { starts: &starts, neighbours: &neighbours });
                let mut sorted = order.clone();
                sorted.sort_unstable();
                assert_eq!(sorted, (0..n).collect::<Vec<_>>());
            }
        }

        fn isolated_vertices_and_a_star_are_ordered_in_linear_time() {
            // 200,000 vertices with no edge, and a star of 200,000 leaves: one component a
            // pass would take minutes; the star's centre is its separator, ordered last.
            let (starts, neighbours) = from_edges(200_000, &[]);
            let order = nested_dissection(&Graph { starts: &starts, neighbours: &neighbours });
            assert_eq!(order.len(), 200_000);
            let star: Vec<(u32, u32)> = (1..200_000).map(|v| (0, v)).collect();
            let (starts, neighbours) = from_edges(200_000, &star);
            let order = nested_dissection(&Graph { starts: &starts, neighbours: &neighbours });
            assert_eq!(*order.last().unwrap(), 0, "the centre is eliminated last");
        }

        fn a_middle_level_splits_a_grid_in_balanced_halves() {
            let (w, h) = (40, 30);
            let (starts, neighbours) = from_edges(w * h, &grid_edges(w, h, 0));
            let graph = Graph { starts: &starts, neighbours: &neighbours };
            let all: Vec<u32> = (0..w * h).collect();
            let mut search = Search::new(all.len());
            search.enter(&all);
            let root = search.far_vertex(&graph, 17 * w + 20);
            search.levels(&graph, root);
            let middle = search.middle_level(all.len()).unwrap();
            let (below, above, separator) = search.dissect(&graph, middle);
            assert_eq!(below.len() + above.len() + separator.len(), all.len());
            let mut side = vec![0u8; all.len()];
            below.iter().for_each(|&v| side[v as usize] = 1);
            above.iter().for_each(|&v| side[v as usize] = 2);
            for &v in &below {
                assert!(graph.of(v).iter().all(|&u| side[u as usize] != 2), "edge at {v}");
            }
            // From a corner the levels are diagonals: at most min(w, h) vertices.
            assert!(separator.len() <= h as usize, "separator of {}", separator.len());
            let quarter = all.len() / 4;
            assert!(below.len() > quarter && above.len() > quarter, "{} / {}", below.len(), above.len());
        }
    }
}
