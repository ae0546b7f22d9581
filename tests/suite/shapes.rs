//! The test meshes of `crate::common::shapes`: their topology (components, boundary loops, Euler
//! characteristic), manifold and consistently oriented triangles, outward normals of the
//! closed ones, no zero-area faces, folds or self-intersections, and the properties each is
//! built for (not star-shaped, folded in every plane projection, atlas charts).

use crate::common::shapes::*;
use crate::common::*;
use glam::DVec3;
use raglines::PolygonMesh;
use std::collections::HashMap;

/// The size the tests build, small enough for the browser.
const N: usize = 1000;

fn triangles(mesh: &PolygonMesh) -> Vec<[u32; 3]> {
    mesh.faces()
        .map(|f| {
            assert_eq!(f.len(), 3, "a face of {} vertices", f.len());
            [f[0], f[1], f[2]]
        })
        .collect()
}

/// A triangle's normal scaled by twice its area.
fn area_vector(p: &[DVec3], t: [u32; 3]) -> DVec3 {
    let [a, b, c] = t.map(|v| p[v as usize]);
    (b - a).cross(c - a)
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Whether the corners `(previous, next)` at a vertex make one fan: one cycle around an
/// interior vertex, one path from a boundary edge to the other at a boundary vertex.
fn is_one_fan(corners: &[(u32, u32)]) -> bool {
    let after = |v: u32| corners.iter().find(|c| c.0 == v).map(|c| c.1);
    let starts: Vec<u32> = corners
        .iter()
        .map(|c| c.0)
        .filter(|&v| !corners.iter().any(|c| c.1 == v))
        .collect();
    let start = starts.first().copied().unwrap_or(corners[0].0);
    let (mut at, mut walked) = (start, 0);
    while let Some(next) = after(at) {
        walked += 1;
        at = next;
        if at == start || walked > corners.len() {
            break;
        }
    }
    starts.len() <= 1 && walked == corners.len()
}

/// What the tests measure of a mesh.
#[derive(Debug)]
struct Stats {
    vertices: usize,
    faces: usize,
    edges: usize,
    boundary_edges: usize,
    boundary_loops: usize,
    components: usize,
    euler: i64,
    /// Directed edges used by more than one face (a flipped neighbour), and undirected edges
    /// used by more than two.
    repeated_directed_edges: usize,
    nonmanifold_edges: usize,
    /// Vertices whose faces are not one fan, and vertices in no face.
    nonmanifold_vertices: usize,
    unused_vertices: usize,
    /// Pairs of vertices closer than 1e-9 of the bounding box's diagonal.
    duplicate_vertices: usize,
    signed_volume: f64,
    area: f64,
    /// The smallest face area over the mean.
    min_area_ratio: f64,
    /// The smallest angle of a triangle, in degrees.
    min_angle: f64,
    /// Interior edges whose faces turn back on each other (normals at over 120 degrees).
    folds: usize,
}

/// A face's use of an edge: the edge `(low, high)`, its direction in the face, the face.
type EdgeUse = ((u32, u32), (u32, u32), usize);

fn stats(mesh: &PolygonMesh) -> Stats {
    let p = &mesh.positions;
    let tris = triangles(mesh);
    // Directed edges with their faces, sorted by the undirected edge.
    let mut uses: Vec<EdgeUse> = tris
        .iter()
        .enumerate()
        .flat_map(|(f, t)| {
            (0..3).map(move |k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                ((a.min(b), a.max(b)), (a, b), f)
            })
        })
        .collect();
    uses.sort_unstable();
    let edges: Vec<&[EdgeUse]> = uses.chunk_by(|x, y| x.0 == y.0).collect();
    let repeated_directed_edges = uses.windows(2).filter(|w| w[0].1 == w[1].1).count();
    // Walk the boundary loops: each boundary vertex must start exactly one boundary edge.
    let mut boundary_next = vec![u32::MAX; p.len()];
    let mut boundary_edges = 0;
    for e in edges.iter().filter(|e| e.len() == 1) {
        let (a, b) = e[0].1;
        assert_eq!(
            boundary_next[a as usize],
            u32::MAX,
            "vertex {a} starts two boundary edges"
        );
        boundary_next[a as usize] = b;
        boundary_edges += 1;
    }
    let mut boundary_loops = 0;
    let mut seen = vec![false; p.len()];
    for start in 0..p.len() {
        if boundary_next[start] == u32::MAX || seen[start] {
            continue;
        }
        boundary_loops += 1;
        let mut v = start;
        while !seen[v] {
            seen[v] = true;
            v = boundary_next[v] as usize;
            assert_ne!(v, u32::MAX as usize, "a boundary that does not close");
        }
    }
    // Fans: the corners at each vertex, (previous, next); walk from next to the corner whose
    // previous it is.
    let mut corners: Vec<Vec<(u32, u32)>> = vec![Vec::new(); p.len()];
    for t in &tris {
        for k in 0..3 {
            corners[t[k] as usize].push((t[(k + 2) % 3], t[(k + 1) % 3]));
        }
    }
    let nonmanifold_vertices = corners
        .iter()
        .filter(|c| !c.is_empty() && !is_one_fan(c))
        .count();
    let mut parent: Vec<usize> = (0..p.len()).collect();
    for t in &tris {
        for k in 1..3 {
            let (a, b) = (
                find(&mut parent, t[0] as usize),
                find(&mut parent, t[k] as usize),
            );
            parent[a] = b;
        }
    }
    let used: Vec<bool> = (0..p.len()).map(|v| !corners[v].is_empty()).collect();
    let components = (0..p.len())
        .filter(|&v| used[v] && find(&mut parent, v) == v)
        .count();
    let areas: Vec<f64> = tris
        .iter()
        .map(|&t| area_vector(p, t).length() / 2.0)
        .collect();
    let area: f64 = areas.iter().sum();
    let min_angle = tris
        .iter()
        .flat_map(|&t| {
            (0..3).map(move |k| {
                let [a, b, c] = [t[k], t[(k + 1) % 3], t[(k + 2) % 3]].map(|v| p[v as usize]);
                (b - a).angle_between(c - a).to_degrees()
            })
        })
        .fold(f64::INFINITY, f64::min);
    let folds = edges
        .iter()
        .filter(|e| e.len() == 2)
        .filter(|e| {
            let [a, b] = [e[0].2, e[1].2].map(|f| area_vector(p, tris[f]).normalize());
            a.dot(b) < -0.5
        })
        .count();
    Stats {
        vertices: p.len(),
        faces: tris.len(),
        edges: edges.len(),
        boundary_edges,
        boundary_loops,
        components,
        euler: p.len() as i64 - edges.len() as i64 + tris.len() as i64,
        repeated_directed_edges,
        nonmanifold_edges: edges.iter().filter(|e| e.len() > 2).count(),
        nonmanifold_vertices,
        unused_vertices: used.iter().filter(|&&u| !u).count(),
        duplicate_vertices: duplicate_vertices(mesh),
        signed_volume: tris
            .iter()
            .map(|t| p[t[0] as usize].dot(area_vector(p, *t)) / 6.0)
            .sum(),
        area,
        min_area_ratio: areas.iter().copied().fold(f64::INFINITY, f64::min) * tris.len() as f64
            / area,
        min_angle,
        folds,
    }
}

/// Integer cells of side `size` holding the items whose boxes `bounds` overlap them.
fn cells(bounds: &[(DVec3, DVec3)], size: f64) -> HashMap<[i64; 3], Vec<usize>> {
    let cell = |p: DVec3| (p / size).floor().as_i64vec3().to_array();
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (item, &(lo, hi)) in bounds.iter().enumerate() {
        let (lo, hi) = (cell(lo), cell(hi));
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    grid.entry([x, y, z]).or_default().push(item);
                }
            }
        }
    }
    grid
}

fn diagonal(mesh: &PolygonMesh) -> f64 {
    let (lo, hi) = mesh.bounding_box();
    (hi - lo).length()
}

fn duplicate_vertices(mesh: &PolygonMesh) -> usize {
    let tolerance = 1e-9 * diagonal(mesh);
    let bounds: Vec<(DVec3, DVec3)> = mesh.positions.iter().map(|&p| (p, p)).collect();
    let mut pairs = 0;
    for list in cells(&bounds, 1e3 * tolerance).values() {
        for (k, &a) in list.iter().enumerate() {
            pairs += list[k + 1..]
                .iter()
                .filter(|&&b| (mesh.positions[a] - mesh.positions[b]).length() <= tolerance)
                .count();
        }
    }
    pairs
}

/// Whether segment `p`-`q` crosses triangle `t` (not in its plane).
fn segment_crosses(p: DVec3, q: DVec3, [a, b, c]: [DVec3; 3]) -> bool {
    let (d, e1, e2) = (q - p, b - a, c - a);
    let h = d.cross(e2);
    let det = e1.dot(h);
    if det.abs() <= 1e-12 * d.length() * e1.length() * e2.length() {
        return false;
    }
    let s = (p - a) / det;
    let u = s.dot(h);
    let r = s.cross(e1);
    let v = d.dot(r);
    let t = e2.dot(r);
    u >= 0.0 && v >= 0.0 && u + v <= 1.0 && (0.0..=1.0).contains(&t)
}

/// Pairs of faces with no common vertex that cut through each other.
fn self_intersections(mesh: &PolygonMesh) -> usize {
    let tris = triangles(mesh);
    let corners: Vec<[DVec3; 3]> = tris
        .iter()
        .map(|t| t.map(|v| mesh.positions[v as usize]))
        .collect();
    let bounds: Vec<(DVec3, DVec3)> = corners
        .iter()
        .map(|c| (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2])))
        .collect();
    let size = 2.0 * mean_edge(&corners);
    let grid = cells(&bounds, size);
    let crosses =
        |a: &[DVec3; 3], b: &[DVec3; 3]| (0..3).any(|k| segment_crosses(a[k], a[(k + 1) % 3], *b));
    let mut count = 0;
    for (key, list) in &grid {
        for (k, &f) in list.iter().enumerate() {
            for &g in &list[k + 1..] {
                let (lo, hi) = (bounds[f].0.max(bounds[g].0), bounds[f].1.min(bounds[g].1));
                // Each pair once: in the cell of its boxes' overlap's low corner.
                if lo.cmpgt(hi).any() || (lo / size).floor().as_i64vec3().to_array() != *key {
                    continue;
                }
                if tris[f].iter().any(|v| tris[g].contains(v)) {
                    continue;
                }
                if crosses(&corners[f], &corners[g]) || crosses(&corners[g], &corners[f]) {
                    count += 1;
                }
            }
        }
    }
    count
}

fn mean_edge(corners: &[[DVec3; 3]]) -> f64 {
    let total: f64 = corners
        .iter()
        .map(|c| {
            (0..3)
                .map(|k| (c[(k + 1) % 3] - c[k]).length())
                .sum::<f64>()
        })
        .sum();
    total / (3 * corners.len()) as f64
}

/// The centroid of the solid a closed mesh bounds.
fn volume_centroid(mesh: &PolygonMesh) -> DVec3 {
    let p = &mesh.positions;
    let (mut moment, mut volume) = (DVec3::ZERO, 0.0);
    for t in triangles(mesh) {
        let [a, b, c] = t.map(|v| p[v as usize]);
        let v = a.dot(b.cross(c)) / 6.0;
        moment += (a + b + c) / 4.0 * v;
        volume += v;
    }
    moment / volume
}

/// The fraction of the area whose faces face `centre`: (face centroid - centre) . normal < 0.
fn facing_fraction(mesh: &PolygonMesh, centre: DVec3) -> f64 {
    let p = &mesh.positions;
    let (mut facing, mut total) = (0.0, 0.0);
    for t in triangles(mesh) {
        let n = area_vector(p, t);
        let middle = t.iter().map(|&v| p[v as usize]).sum::<DVec3>() / 3.0;
        if (middle - centre).dot(n) < 0.0 {
            facing += n.length();
        }
        total += n.length();
    }
    facing / total
}

/// `count` directions spread over the upper half sphere (a Fibonacci spiral).
fn directions(count: usize) -> Vec<DVec3> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..count)
        .map(|k| {
            let z = (k as f64 + 0.5) / count as f64;
            let r = (1.0 - z * z).sqrt();
            let angle = golden * k as f64;
            DVec3::new(r * angle.cos(), r * angle.sin(), z)
        })
        .collect()
}

/// The fractions of the area that face along `d` and against it.
fn facing_along(mesh: &PolygonMesh, d: DVec3) -> (f64, f64) {
    let (mut along, mut against, mut total) = (0.0, 0.0, 0.0);
    for t in triangles(mesh) {
        let n = area_vector(&mesh.positions, t);
        let x = n.dot(d);
        if x > 0.0 {
            along += x;
        } else {
            against -= x;
        }
        total += n.length();
    }
    (along / total, against / total)
}

/// Over all directions, the least of the area fractions facing along and against it: above 0
/// when every plane projection folds the mesh.
fn least_folded(mesh: &PolygonMesh) -> f64 {
    directions(400)
        .into_iter()
        .map(|d| {
            let (along, against) = facing_along(mesh, d);
            along.min(against)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The topology a generator promises.
struct Expect {
    components: usize,
    boundary_loops: usize,
    euler: i64,
    /// Vertices may repeat a position (atlas seams).
    duplicates: bool,
}

/// One component with distinct vertices.
const fn connected(boundary_loops: usize, euler: i64) -> Expect {
    Expect {
        components: 1,
        boundary_loops,
        euler,
        duplicates: false,
    }
}

const CLOSED_GENUS_0: Expect = connected(0, 2);
const DISK: Expect = connected(1, 1);
const ANNULUS: Expect = connected(2, 0);
const CLOSED_GENUS_1: Expect = connected(0, 0);

/// Checks what every generator promises and returns the measurements.
#[track_caller]
fn check(name: &str, mesh: &PolygonMesh, expect: &Expect) -> Stats {
    let s = stats(mesh);
    println!("{name}: {s:?}");
    let again = PolygonMesh::new(
        mesh.positions.clone(),
        mesh.face_offsets.clone(),
        mesh.face_vertices.clone(),
        mesh.texcoords.clone(),
    );
    assert!(
        again.is_ok(),
        "{name}: PolygonMesh::new refuses it: {again:?}"
    );
    assert_eq!(s.faces, mesh.face_count(), "{name}");
    assert_eq!(s.components, expect.components, "{name}: components");
    assert_eq!(
        s.boundary_loops, expect.boundary_loops,
        "{name}: boundary loops"
    );
    assert_eq!(s.euler, expect.euler, "{name}: V - E + F");
    assert_eq!(s.nonmanifold_edges, 0, "{name}: edges in over two faces");
    assert_eq!(s.nonmanifold_vertices, 0, "{name}: vertices not on one fan");
    assert_eq!(
        s.repeated_directed_edges, 0,
        "{name}: inconsistent orientation"
    );
    assert_eq!(s.unused_vertices, 0, "{name}: vertices in no face");
    assert_eq!(s.boundary_edges, mesh.boundary_edge_count(), "{name}");
    assert_eq!(
        mesh.is_closed(),
        expect.boundary_loops == 0,
        "{name}: closed"
    );
    if expect.boundary_loops == 0 {
        assert_eq!(s.boundary_edges, 0, "{name}");
        assert_eq!(2 * s.edges, 3 * s.faces, "{name}: every edge in two faces");
        assert!(
            s.signed_volume > 0.0,
            "{name}: inward, volume {}",
            s.signed_volume
        );
    } else {
        assert!(s.boundary_edges >= 3 * expect.boundary_loops, "{name}");
    }
    if !expect.duplicates {
        assert_eq!(s.duplicate_vertices, 0, "{name}: duplicate vertices");
    }
    assert!(
        s.min_area_ratio > 1e-2,
        "{name}: a face of {} of the mean area",
        s.min_area_ratio
    );
    assert!(
        s.min_angle > 5.0,
        "{name}: an angle of {} degrees",
        s.min_angle
    );
    assert_eq!(s.folds, 0, "{name}: folds");
    if !expect.duplicates {
        // (Copies along seams touch without sharing a vertex: weld them first.)
        assert_eq!(self_intersections(mesh), 0, "{name}: self-intersections");
    }
    s
}

/// About `n` vertices: within 20%.
#[track_caller]
fn assert_near(name: &str, vertices: usize, n: usize) {
    let ratio = vertices as f64 / n as f64;
    assert!(
        (0.8..1.2).contains(&ratio),
        "{name}: {vertices} vertices for {n}"
    );
}

/// Checks a closed genus-0 shape that must not be star-shaped about its centroid.
fn check_not_star_shaped(name: &str, mesh: &PolygonMesh) {
    let s = check(name, mesh, &CLOSED_GENUS_0);
    assert_near(name, s.vertices, N);
    let facing = facing_fraction(mesh, volume_centroid(mesh));
    println!(
        "{name}: {:.1}% of the area faces the centroid",
        100.0 * facing
    );
    assert!(facing > 0.02, "{name}: only {facing} faces the centroid");
}

/// Checks a generator at 300 vertices, the default and 30,000 (natively only: the large
/// meshes take some 0.1 s each).
#[cfg(not(target_arch = "wasm32"))]
fn check_sizes(name: &str, generate: impl Fn(usize) -> PolygonMesh, expect: &Expect) {
    for n in [300, DEFAULT_VERTICES, 30_000] {
        let s = check(name, &generate(n), expect);
        assert_near(name, s.vertices, n);
    }
}

/// The mesh with coincident vertices merged.
fn welded(mesh: &PolygonMesh) -> PolygonMesh {
    let mut index = HashMap::new();
    let mut positions = Vec::new();
    let map: Vec<u32> = mesh
        .positions
        .iter()
        .map(|&p| {
            let key = (p * 1e6).round().as_i64vec3().to_array();
            *index.entry(key).or_insert_with(|| {
                positions.push(p);
                positions.len() as u32 - 1
            })
        })
        .collect();
    let vertices = mesh
        .face_vertices
        .iter()
        .map(|&v| map[v as usize])
        .collect();
    PolygonMesh::new(positions, mesh.face_offsets.clone(), vertices, None).unwrap()
}

tests! {
    fn eared_body_is_closed_genus_0_and_not_star_shaped() {
        check_not_star_shaped("eared_body", &eared_body(N));
    }

    fn dumbbell_is_closed_genus_0_and_not_star_shaped() {
        let mesh = dumbbell(N);
        check_not_star_shaped("dumbbell", &mesh);
        // Bent in the xz plane: across it, the balls' diameter.
        let (lo, hi) = mesh.bounding_box();
        assert_close("width", hi.y - lo.y, 2.0, 0.02);
    }

    fn concave_blob_is_closed_genus_0_and_not_star_shaped() {
        check_not_star_shaped("concave_blob", &concave_blob(N));
    }

    fn noisy_sphere_is_closed_genus_0_star_shaped_and_seeded() {
        let mesh = noisy_sphere(N, 7);
        let s = check("noisy_sphere", &mesh, &CLOSED_GENUS_0);
        assert_eq!((s.vertices, s.faces), (1002, 2000));
        assert_eq!(facing_fraction(&mesh, volume_centroid(&mesh)), 0.0);
        let radii: Vec<f64> = mesh.positions.iter().map(|p| p.length()).collect();
        let (min, max) = radii.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
        assert!(min >= 0.8 && max <= 1.2 && max - min > 0.1, "radii in [{min}, {max}]");
        assert_eq!(noisy_sphere(N, 7), mesh);
        assert_ne!(noisy_sphere(N, 8).positions, mesh.positions);
    }

    fn hemisphere_cap_is_a_disk_that_every_plane_projection_folds() {
        let mesh = hemisphere_cap(N);
        let s = check("hemisphere_cap", &mesh, &DISK);
        assert_near("hemisphere_cap", s.vertices, N);
        // On the unit sphere, down to 120 degrees from the pole; normals outward.
        for p in &mesh.positions {
            assert_close("radius", p.length(), 1.0, 1e-12);
            assert!(p.z >= -0.5 - 1e-12, "{p}");
        }
        let lowest = mesh.positions.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        assert_close("rim", lowest, -0.5, 1e-12);
        assert_eq!(facing_fraction(&mesh, DVec3::ZERO), 0.0);
        let least = least_folded(&mesh);
        println!("hemisphere_cap: least folded {least}");
        assert!(least > 0.01, "some projection does not fold it: {least}");
    }

    fn saddle_is_a_disk_over_the_plane() {
        let mesh = saddle(N);
        let s = check("saddle", &mesh, &DISK);
        assert_near("saddle", s.vertices, N);
        for p in &mesh.positions {
            assert_close("z", p.z, p.x * p.x - p.y * p.y, 1e-12);
            assert!(p.truncate().length() <= 1.0 + 1e-12, "{p}");
        }
        // A graph over xy, normals up.
        let (up, down) = facing_along(&mesh, DVec3::Z);
        assert!(up > 0.5 && down == 0.0, "up {up}, down {down}");
    }

    fn tilted_relief_is_a_graph_over_its_plane_but_folds_seen_down_z() {
        let mesh = tilted_relief(N);
        let s = check("tilted_relief", &mesh, &DISK);
        let k = (N as f64).sqrt().round() as usize;
        assert_eq!((s.vertices, s.faces, s.boundary_edges), (k * k, 2 * (k - 1) * (k - 1), 4 * (k - 1)));
        let (_, against) = facing_along(&mesh, TILTED_RELIEF_NORMAL);
        assert_eq!(against, 0.0);
        let (_, down) = facing_along(&mesh, DVec3::Z);
        println!("tilted_relief: {:.2}% faces down", 100.0 * down);
        assert!(down > 0.002, "no fold seen down z: {down}");
    }

    fn s_strip_is_a_long_disk_that_every_plane_projection_folds() {
        let mesh = s_strip(N);
        let s = check("s_strip", &mesh, &DISK);
        assert_near("s_strip", s.vertices, N);
        assert!(s.boundary_edges > 100);
        let least = least_folded(&mesh);
        println!("s_strip: least folded {least}");
        assert!(least > 0.005, "some projection does not fold it: {least}");
        assert_close("area", s.area, 0.8 * (2.0 * (0.4 + 0.8 * 220f64.to_radians()) + 1.0), 0.05);
    }

    fn partial_tube_is_a_disk() {
        let mesh = partial_tube(N);
        let s = check("partial_tube", &mesh, &DISK);
        assert_near("partial_tube", s.vertices, N);
        // 200 degrees of a tube of radius 0.5 around an arc of radius 1.6 and 150 degrees,
        // centred on the outer side: the integral of 0.5 (1.6 + 0.5 cos a) over a and the arc.
        let (span, r) = (200f64.to_radians(), 0.5);
        let area = r * 150f64.to_radians() * (1.6 * span + 2.0 * r * (span / 2.0).sin());
        assert!((s.area / area - 1.0).abs() < 0.05, "area {} for {area}", s.area);
    }

    fn flared_tube_is_an_annulus() {
        let mesh = flared_tube(N);
        let s = check("flared_tube", &mesh, &ANNULUS);
        assert_near("flared_tube", s.vertices, N);
    }

    fn torus_knot_tube_is_closed_genus_1() {
        let mesh = torus_knot_tube(N);
        let s = check("torus_knot_tube", &mesh, &CLOSED_GENUS_1);
        assert_near("torus_knot_tube", s.vertices, N);
    }

    fn plate_with_hole_is_closed_genus_1() {
        let mesh = plate_with_hole(N);
        let s = check("plate_with_hole", &mesh, &CLOSED_GENUS_1);
        assert_near("plate_with_hole", s.vertices, N);
        let volume = 0.3 * (4.0 - std::f64::consts::PI * 0.45 * 0.45);
        assert!((s.signed_volume / volume - 1.0).abs() < 0.01, "volume {} for {volume}", s.signed_volume);
        let (lo, hi) = mesh.bounding_box();
        assert_close3("low corner", lo, DVec3::new(-1.0, -1.0, -0.15), 1e-12);
        assert_close3("high corner", hi, DVec3::new(1.0, 1.0, 0.15), 1e-12);
    }

    fn two_parts_are_two_closed_spheres() {
        let mesh = two_parts();
        let s = check("two_parts", &mesh, &Expect { components: 2, boundary_loops: 0, euler: 4, duplicates: false });
        assert_eq!((s.vertices, s.faces), (1494, 2980));
        let volume = 4.0 / 3.0 * std::f64::consts::PI * (1.0 + 0.45f64.powi(3));
        assert!(s.signed_volume < volume && s.signed_volume > 0.97 * volume, "volume {}", s.signed_volume);
    }

    fn with_atlas_is_three_chart_disks_that_weld_into_a_cube() {
        let mesh = with_atlas();
        let s = check("with_atlas", &mesh, &Expect { components: 3, boundary_loops: 3, euler: 3, duplicates: true });
        assert_eq!((s.vertices, s.faces), (3 * 325, 3 * 576));
        // Two faces a chart: 2 x 4 of the cube's area; the seams' copies weld.
        assert_close("area", s.area, 24.0, 1e-9);
        let cube = welded(&mesh);
        let c = check("with_atlas welded", &cube, &CLOSED_GENUS_0);
        let k = ATLAS_CELLS;
        assert_eq!(c.vertices, 6 * k * k + 2);
        assert_close("volume", c.signed_volume, 8.0, 1e-9);
        // Texture coordinates: one per vertex in the unit square, every triangle counter-clockwise
        // and undistorted (uv area 0.15^2 / 4 of the 3-D area), the charts' boxes apart.
        let uv = mesh.texcoords.as_ref().unwrap();
        assert_eq!(uv.len(), mesh.positions.len());
        assert!(uv.iter().all(|q| q.min_element() >= 0.0 && q.max_element() <= 1.0));
        for t in triangles(&mesh) {
            let [a, b, c] = t.map(|v| uv[v as usize]);
            let uv_area = (b - a).perp_dot(c - a);
            let area = area_vector(&mesh.positions, t).length();
            assert_close("uv area", uv_area, area * 0.15 * 0.15, 1e-12);
        }
        let per_chart = mesh.positions.len() / 3;
        let boxes: Vec<(f64, f64)> = uv.chunks(per_chart).map(|c| {
            c.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| (lo.min(q.y), hi.max(q.y)))
        }).collect();
        for w in boxes.windows(2) {
            assert!(w[0].1 < w[1].0, "charts overlap in v: {boxes:?}");
        }
    }

    fn generators_are_deterministic() {
        assert_eq!(eared_body(500), eared_body(500));
        assert_eq!(concave_blob(500), concave_blob(500));
        assert_eq!(with_atlas(), with_atlas());
    }
}

/// One native test a generator: [`check_sizes`].
macro_rules! scale_tests {
    ($($test:ident: $generate:expr, $expect:expr;)*) => {
        $(
            #[cfg(not(target_arch = "wasm32"))]
            #[test]
            fn $test() {
                check_sizes(stringify!($test), $generate, &$expect);
            }
        )*
    };
}

scale_tests! {
    eared_body_scales: eared_body, CLOSED_GENUS_0;
    dumbbell_scales: dumbbell, CLOSED_GENUS_0;
    concave_blob_scales: concave_blob, CLOSED_GENUS_0;
    noisy_sphere_scales: |n| noisy_sphere(n, 3), CLOSED_GENUS_0;
    hemisphere_cap_scales: hemisphere_cap, DISK;
    saddle_scales: saddle, DISK;
    tilted_relief_scales: tilted_relief, DISK;
    s_strip_scales: s_strip, DISK;
    partial_tube_scales: partial_tube, DISK;
    flared_tube_scales: flared_tube, ANNULUS;
    torus_knot_tube_scales: torus_knot_tube, CLOSED_GENUS_1;
    plate_with_hole_scales: plate_with_hole, CLOSED_GENUS_1;
}
