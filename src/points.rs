//! Scattered parameter points, grouped into cells so that nearby points share one culling pass.

use crate::Topology;
use glam::DVec2;

/// Points per cell aimed at: enough to share a culling pass, few enough to keep cells tight.
const POINTS_PER_CELL: usize = 16;

/// Groups points into the cells of a regular grid over their bounding box (after wrapping
/// periodic axes into [0, 1)): returns the point indices ordered cell by cell, and the start
/// of each non-empty cell in that order plus a final end.
pub(crate) fn cells(points: &[DVec2], topology: Topology) -> (Vec<u32>, Vec<usize>) {
    let wrapped: Vec<DVec2> = points.iter().map(|&q| topology.wrap_point(q)).collect();
    let (lo, hi) = wrapped.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &q| (lo.min(q), hi.max(q)),
    );
    let side = ((points.len() / POINTS_PER_CELL) as f64)
        .sqrt()
        .ceil()
        .clamp(1.0, 256.0) as usize;
    let extent = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
    let cell_of = |q: DVec2| {
        let t = ((q - lo) / extent * side as f64).floor();
        let (i, j) = (
            t.x.clamp(0.0, (side - 1) as f64),
            t.y.clamp(0.0, (side - 1) as f64),
        );
        j as usize * side + i as usize
    };
    // Counting sort by cell.
    let mut starts = vec![0usize; side * side + 1];
    for &q in &wrapped {
        starts[cell_of(q) + 1] += 1;
    }
    for c in 0..side * side {
        starts[c + 1] += starts[c];
    }
    let mut next = starts.clone();
    let mut order = vec![0u32; points.len()];
    for (k, &q) in wrapped.iter().enumerate() {
        let c = cell_of(q);
        order[next[c]] = k as u32;
        next[c] += 1;
    }
    starts.dedup();
    (order, starts)
}
