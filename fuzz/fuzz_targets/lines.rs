//! What the bindings hand the engine, from arbitrary bytes: flat coordinate arrays (any f64,
//! NaN, huge, tiny), a sigma and stretch, a topology and a resolution. Every input must give
//! an error, or a surface whose grid is finite: never a panic, never a NaN surface.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raglines::{LineArrays, LineSet, Smoothness, Surface, Topology};

const TOPOLOGIES: [Topology; 4] = [
    Topology::Plane,
    Topology::Cylinder,
    Topology::Torus,
    Topology::Sphere,
];

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let (head, rest) = data.split_at(4);
    let topology = TOPOLOGIES[head[0] as usize % 4];
    let with_uv = head[1] & 1 == 1;
    let resolution = 3 + (head[2] % 14) as usize;
    let numbers: Vec<f64> = rest
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    if numbers.len() < 2 {
        return;
    }
    let (sigma, stretch) = (numbers[0], numbers[1].abs());
    let coordinates = &numbers[2..];
    // Split into p0, p1 (and uv0, uv1) of the lengths the bytes allow, up to 64 lines.
    let stride = if with_uv { 10 } else { 6 };
    let n = (coordinates.len() / stride).min(64);
    let take = |from: usize, len: usize| &coordinates[from..from + len];
    let arrays = LineArrays {
        p0: take(0, 3 * n),
        p1: take(3 * n, 3 * n),
        uv0: with_uv.then(|| take(6 * n, 2 * n)),
        uv1: with_uv.then(|| take(8 * n, 2 * n)),
    };
    let Ok(lines) = LineSet::from_arrays(&arrays, topology, None) else {
        return;
    };
    let Ok(smoothness) = (Smoothness { sigma, stretch }).validated() else {
        return;
    };
    let Ok(surface) = Surface::new(lines, smoothness) else {
        return;
    };
    let mesh = surface
        .evaluate_grid(resolution, resolution)
        .expect("a checked resolution");
    assert!(
        mesh.positions.iter().all(|x| x.is_finite()),
        "a NaN or infinite position"
    );
    assert!(
        mesh.normals.iter().all(|x| x.is_finite()),
        "a NaN or infinite normal"
    );
});
