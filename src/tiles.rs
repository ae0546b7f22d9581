//! Grids evaluated tile by tile, each tile summing only the lines that can matter on it.
//!
//! Two levels: blocks of `BLOCK x BLOCK` samples cull the whole line set, tiles of
//! `TILE x TILE` samples cull their block's survivors (a line that can matter on a tile can
//! matter on its block, so nothing is lost between levels). With tolerance 0 every sample
//! sums every line: the exact global sum.

use crate::culling::{cull, slack, Rect};
use crate::kernel::Prepared;
use crate::tile_kernel::TileTerms;
use crate::Sample;
use glam::DVec2;

/// Samples per side of a culling block.
pub const BLOCK: usize = 64;
/// Samples per side of a tile.
pub const TILE: usize = 8;

/// Which kernel tiles use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// The float32 vector kernel wherever it is exact enough (see [`crate::tile_kernel`]),
    /// float64 elsewhere. The default.
    Auto,
    /// The float64 kernel everywhere.
    Float64,
}

/// What an evaluation did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// (sample, line) pairs summed.
    pub pairs: u64,
    /// Tiles evaluated by the float32 kernel.
    pub tiles_f32: u64,
    /// Tiles evaluated by the float64 kernel.
    pub tiles_f64: u64,
}

/// Evaluates the grid `us x vs` (sample `(i, j)` at `(us[i], vs[j])`) and calls
/// `visit(i, j, sample)` once per sample, in tile order. `tolerance` is the relative weight
/// culling may drop (see [`crate::culling`]); 0 sums every line at every sample in float64.
pub fn for_each_sample(
    prepared: &Prepared,
    us: &[f64],
    vs: &[f64],
    tolerance: f64,
    kernel: Kernel,
    mut visit: impl FnMut(usize, usize, Sample),
) -> Stats {
    if tolerance <= 0.0 {
        for (j, &v) in vs.iter().enumerate() {
            for (i, &u) in us.iter().enumerate() {
                visit(i, j, prepared.evaluate(DVec2::new(u, v)));
            }
        }
        let pairs = (us.len() * vs.len() * prepared.len()) as u64;
        return Stats {
            pairs,
            ..Stats::default()
        };
    }
    let topology = prepared.topology();
    let lines = prepared.cull_lines();
    let slack = slack(
        prepared.len(),
        tolerance,
        topology,
        prepared.max_sigma_along(),
    );
    let all: Vec<u32> = (0..prepared.len() as u32).collect();
    let (mut block_kept, mut tile_kept, mut scratch) = (Vec::new(), Vec::new(), Vec::new());
    let mut terms = TileTerms::default();
    let mut stats = Stats::default();
    let rect = |i0: usize, i1: usize, j0: usize, j1: usize| {
        let (u_min, u_max) = range(&us[i0..i1]);
        let (v_min, v_max) = range(&vs[j0..j1]);
        Rect::spanning(DVec2::new(u_min, v_min), DVec2::new(u_max, v_max))
    };
    for bj in (0..vs.len()).step_by(BLOCK) {
        for bi in (0..us.len()).step_by(BLOCK) {
            let (bi1, bj1) = ((bi + BLOCK).min(us.len()), (bj + BLOCK).min(vs.len()));
            let block = rect(bi, bi1, bj, bj1);
            cull(
                topology,
                lines,
                &all,
                &block,
                slack,
                &mut scratch,
                &mut block_kept,
            );
            for tj in (bj..bj1).step_by(TILE) {
                for ti in (bi..bi1).step_by(TILE) {
                    let (ti1, tj1) = ((ti + TILE).min(bi1), (tj + TILE).min(bj1));
                    let tile = rect(ti, ti1, tj, tj1);
                    let best = cull(
                        topology,
                        lines,
                        &block_kept,
                        &tile,
                        slack,
                        &mut scratch,
                        &mut tile_kept,
                    );
                    stats.pairs += ((ti1 - ti) * (tj1 - tj) * tile_kept.len()) as u64;
                    if kernel == Kernel::Auto
                        && terms.build(prepared, &tile_kept, &tile, best, slack)
                    {
                        stats.tiles_f32 += 1;
                        terms.evaluate(&us[ti..ti1], &vs[tj..tj1], ti, tj, &mut visit);
                        continue;
                    }
                    stats.tiles_f64 += 1;
                    for (j, &v) in vs.iter().enumerate().take(tj1).skip(tj) {
                        for (i, &u) in us.iter().enumerate().take(ti1).skip(ti) {
                            visit(i, j, prepared.evaluate_subset(DVec2::new(u, v), &tile_kept));
                        }
                    }
                }
            }
        }
    }
    stats
}

/// Smallest and largest value.
fn range(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}
