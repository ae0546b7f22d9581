//! Grids evaluated tile by tile, each tile summing only the lines that can matter on it.
//!
//! Levels: blocks of `BLOCK x BLOCK` samples cull the whole line set, their quarters of
//! `HALF_BLOCK x HALF_BLOCK` cull the block's survivors, sub-blocks of `SUB_BLOCK x SUB_BLOCK`
//! cull their quarter's, tiles of `TILE x TILE` cull their sub-block's (a line that can matter
//! on a tile can matter on every rectangle holding it, so nothing is lost between levels, and
//! a tile keeps the same lines whatever the levels above it). With tolerance 0 every sample
//! sums every line: the exact global sum.

use super::line::Prepared;
use super::tile::TileTerms;
use crate::eval::culling::{cull, cull_plane_many, slack, Rect};
use crate::eval::lanes::{greater, lesser};
use crate::eval::normal_writer::GridVisit;
use crate::eval::tile_export::TileExport;
use crate::eval::tiling::{squares, Kernel, Stats, TILE};
use crate::model::Topology;
use core::mem::take;
use core::ops::Range;
use glam::DVec2;

/// Samples per side of a culling block.
pub const BLOCK: usize = 64;
/// Samples per side of the quarters of a culling block.
pub const HALF_BLOCK: usize = 32;
/// Samples per side of a culling sub-block.
pub const SUB_BLOCK: usize = 16;
/// Buffers a grid evaluation reuses: evaluating again with the same `Scratch` allocates
/// nothing but what the caller's `visit` keeps.
#[derive(Debug, Default)]
pub struct Scratch {
    all: Vec<u32>,
    block_kept: Vec<u32>,
    half_kept: Vec<u32>,
    sub_kept: Vec<u32>,
    bounds: Vec<f64>,
    kept: [Vec<u32>; SPLITS + 1],
    quarter_kept: [[Vec<u32>; 4]; SPLITS],
    quarter_bounds: Vec<[f64; 4]>,
    terms: TileTerms,
    /// Sample coordinates, for callers that build the grid's axes (filled by them).
    pub(crate) axes: (Vec<f64>, Vec<f64>),
}

/// Evaluates the grid `us x vs` (sample `(i, j)` at `(us[i], vs[j])`) and calls
/// `visit` each sample `(i, j)` once, in tile order. `tolerance` is the relative weight
/// culling may drop (see [`crate::eval::culling`]); 0 sums every line at every sample in float64.
#[cfg(test)]
pub fn for_each_sample(
    prepared: &Prepared,
    us: &[f64],
    vs: &[f64],
    tolerance: f64,
    kernel: Kernel,
    visit: impl GridVisit,
) -> Stats {
    for_each_sample_with(
        &mut Scratch::default(),
        prepared,
        us,
        vs,
        tolerance,
        kernel,
        visit,
        None,
    )
}

/// [`for_each_sample`] with buffers kept between calls; with `export`, the tiles the float32
/// kernel takes are written there (as vertices `j us.len() + i`) instead, as far as it has
/// room, and `visit` gets only the others.
#[allow(clippy::too_many_arguments)]
pub fn for_each_sample_with(
    scratch: &mut Scratch,
    prepared: &Prepared,
    us: &[f64],
    vs: &[f64],
    tolerance: f64,
    kernel: Kernel,
    mut visit: impl GridVisit,
    export: Option<&mut TileExport>,
) -> Stats {
    if tolerance <= 0.0 {
        for (j, &v) in vs.iter().enumerate() {
            for (i, &u) in us.iter().enumerate() {
                visit.sample(i, j, prepared.evaluate(DVec2::new(u, v)));
            }
        }
        let pairs = (us.len() * vs.len() * prepared.len()) as u64;
        return Stats {
            pairs,
            ..Stats::default()
        };
    }
    // The levels above the tiles cull with the largest cutoff a tile uses, `ln(2 N / eps)`
    // (see `Walk::tile`), so that they keep every line any tile keeps.
    let slack = slack_for(prepared, prepared.len(), 0.5 * tolerance);

    let mut all = take(&mut scratch.all);
    all.clear();
    all.extend(0..prepared.len() as u32);
    let (mut block_kept, mut half_kept, mut sub_kept) = (
        take(&mut scratch.block_kept),
        take(&mut scratch.half_kept),
        take(&mut scratch.sub_kept),
    );
    let mut walk = Walk {
        prepared,
        us,
        vs,
        tolerance,
        inner_slack: slack,
        kernel,
        scratch: take(&mut scratch.bounds),
        kept: take(&mut scratch.kept),
        quarter_kept: take(&mut scratch.quarter_kept),
        quarter_bounds: take(&mut scratch.quarter_bounds),
        terms: take(&mut scratch.terms),
        stats: Stats::default(),
        export,
    };
    for (bi, bj) in squares(0..us.len(), 0..vs.len(), BLOCK) {
        let block = walk.rect(bi.start, bi.end, bj.start, bj.end);
        walk.cull(&all, &block, slack, &mut block_kept);
        for (hi, hj) in squares(bi, bj, HALF_BLOCK) {
            let half = walk.rect(hi.start, hi.end, hj.start, hj.end);
            walk.cull(&block_kept, &half, slack, &mut half_kept);
            for (si, sj) in squares(hi, hj, SUB_BLOCK) {
                let sub = walk.rect(si.start, si.end, sj.start, sj.end);
                walk.cull(&half_kept, &sub, slack, &mut sub_kept);
                for (ti, tj) in squares(si, sj, TILE) {
                    walk.tile(ti, tj, &sub_kept, 0, &mut visit);
                }
            }
        }
    }
    let stats = walk.stats;
    (scratch.all, scratch.block_kept) = (all, block_kept);
    (scratch.half_kept, scratch.sub_kept) = (half_kept, sub_kept);
    (scratch.bounds, scratch.kept, scratch.terms) = (walk.scratch, walk.kept, walk.terms);
    (scratch.quarter_kept, scratch.quarter_bounds) = (walk.quarter_kept, walk.quarter_bounds);
    stats
}

/// Tiles are split in four down to this many levels below [`TILE`] (8 -> 4 -> 2 samples a
/// side) when the float32 kernel cannot take them whole.
const SPLITS: usize = 2;

/// From this split level on, tiles of the plane try culling inside the tile build
/// ([`TileTerms::build_culling`]) before culling apart. Not at level 0: a tile's lines must
/// not depend on the sub-block above it (bands of rows start at any multiple of [`TILE`]),
/// and only the rectangle bounds of [`crate::eval::culling`] shrink with the rectangle. Not at
/// level 1 either: the build's own best upper bound rounds differently from the culling's,
/// which costs accuracy margin there (BENCHMARKS.md, "Tuning").
const CULL_IN_BUILD: usize = 2;

/// The state of one grid evaluation: the grid, scratch space for culling, and counts.
struct Walk<'a> {
    prepared: &'a Prepared,
    us: &'a [f64],
    vs: &'a [f64],
    tolerance: f64,
    /// The cutoff of the levels below the tile being evaluated (see [`Walk::tile`]).
    inner_slack: f64,
    kernel: Kernel,
    scratch: Vec<f64>,
    /// The lines kept at each tile level.
    kept: [Vec<u32>; SPLITS + 1],
    /// The lines kept by each quarter of a tile split at each level, where they cull at once.
    quarter_kept: [[Vec<u32>; 4]; SPLITS],
    quarter_bounds: Vec<[f64; 4]>,
    terms: TileTerms,
    stats: Stats,
    export: Option<&'a mut TileExport>,
}

impl Walk<'_> {
    #[inline(always)]
    fn rect(&self, i0: usize, i1: usize, j0: usize, j1: usize) -> Rect {
        let (u_min, u_max) = range(&self.us[i0..i1]);
        let (v_min, v_max) = range(&self.vs[j0..j1]);
        Rect::spanning(DVec2::new(u_min, v_min), DVec2::new(u_max, v_max))
    }

    fn cull(
        &mut self,
        candidates: &[u32],
        rect: &Rect,
        slack: f64,
        kept: &mut Vec<u32>,
    ) -> (f64, u32) {
        let lines = self.prepared.cull_lines();
        cull(
            self.prepared.topology(),
            lines,
            candidates,
            rect,
            slack,
            &mut self.scratch,
            kept,
        )
    }

    /// Evaluates the tile `is x js` with the float32 terms just built for it from `lines`
    /// lines.
    fn evaluate_f32(
        &mut self,
        is: &Range<usize>,
        js: &Range<usize>,
        lines: usize,
        visit: &mut impl GridVisit,
    ) {
        self.stats.tiles_f32 += 1;
        if let Some(export) = self.export.as_deref_mut() {
            let (us, vs) = (&self.us[is.clone()], &self.vs[js.clone()]);
            let at = (is.start, js.start, self.us.len());
            if self.terms.export((us, vs), at, export) {
                self.stats.tiles_exported += 1;
                return;
            }
        }
        let quartered = self.terms.quartered_pairs();
        self.stats.tiles_quartered += u64::from(quartered.is_some());
        self.stats.pairs += quartered.unwrap_or((is.len() * js.len() * lines) as u64);
        let (us, vs) = (&self.us[is.clone()], &self.vs[js.clone()]);
        self.terms.evaluate(us, vs, is.start, js.start, visit);
    }

    /// Culls `candidates` for the tile of samples `is x js` and evaluates it: with the float32
    /// kernel if it can take the tile, else split in four (at most [`SPLITS`] times), else
    /// with the float64 kernel.
    fn tile(
        &mut self,
        is: Range<usize>,
        js: Range<usize>,
        candidates: &[u32],
        level: usize,
        visit: &mut impl GridVisit,
    ) {
        let rect = self.rect(is.start, is.end, js.start, js.end);
        // The tolerance is shared between the lines a tile drops (at most N, each below
        // `(1 - d) eps / N` of the weight at every sample) and those its quarters drop (at most
        // the M the tile kept, each below `d eps / M`): less than `eps` in all. Where the tile
        // may be taken whole (no wider than the float32 kernel takes), `d` is small; where it
        // will be split, `d = 1/2`: `ln(2 M / eps)` culls its quarters much closer than
        // `ln(N / eps)` does. Both depend on the tile alone, never on the sub-block above it.
        let inner = if self.kernel != Kernel::Auto || level > 0 {
            0.0 // Unused below level 0 (quarters inherit `inner_slack`).
        } else if TileTerms::may_take(self.prepared, &rect) {
            1.0 / 16.0
        } else {
            0.5
        };
        let slack = if level == 0 {
            slack_for(
                self.prepared,
                self.prepared.len(),
                (1.0 - inner) * self.tolerance,
            )
        } else {
            self.inner_slack
        };
        // The smallest tiles keep most of their parent's lines: they cull while building.
        if self.kernel == Kernel::Auto
            && level >= CULL_IN_BUILD
            && self
                .terms
                .build_culling(self.prepared, candidates, &rect, slack)
        {
            self.evaluate_f32(&is, &js, self.terms.term_count(), visit);
            return;
        }
        let mut kept = take(&mut self.kept[level]);
        // A tile build that culled but found float32 too coarse leaves its own cull to use.
        let culled = self.kernel == Kernel::Auto
            && level >= CULL_IN_BUILD
            && self.terms.culled(candidates, &mut kept);
        let best = if culled {
            None
        } else {
            Some(self.cull(candidates, &rect, slack, &mut kept))
        };
        let tile = Culled { is, js, rect, best };
        self.evaluate_culled(tile, &kept, (slack, inner), level, visit);
        self.kept[level] = kept;
    }

    /// Evaluates the tile whose lines that can matter are `kept` (see [`Walk::tile`]), with
    /// `slack` its cutoff and `inner` its quarters' share of the tolerance.
    fn evaluate_culled(
        &mut self,
        Culled { is, js, rect, best }: Culled,
        kept: &[u32],
        (slack, inner): (f64, f64),
        level: usize,
        visit: &mut impl GridVisit,
    ) {
        let samples = is.len() * js.len();
        if let Some(best) = best.filter(|_| self.kernel == Kernel::Auto) {
            // A 4 x 4 tile may sum the lines float32 is too coarse for on it at its quarters.
            let quarters = (is.len() == 4 && js.len() == 4).then(|| {
                let (i, j) = (is.start, js.start);
                [(i, j), (i + 2, j), (i, j + 2), (i + 2, j + 2)]
                    .map(|(i, j)| self.rect(i, i + 2, j, j + 2))
            });
            let built =
                (self.terms).build(self.prepared, kept, &rect, best, slack, quarters.as_ref());
            if built {
                self.evaluate_f32(&is, &js, kept.len(), visit);
                return;
            }
        }
        if self.kernel == Kernel::Auto && level < SPLITS && samples > 1 {
            if level == 0 {
                self.inner_slack = slack_for(self.prepared, kept.len(), inner * self.tolerance);
            }
            let (mi, mj) = (
                (is.start + is.end).div_ceil(2),
                (js.start + js.end).div_ceil(2),
            );
            // The quarters, rows outer; fewer at the grid's far edges.
            let mut found: [(Range<usize>, Range<usize>); 4] = Default::default();
            let mut count = 0;
            for sub_j in [js.start..mj, mj..js.end] {
                for sub_i in [is.start..mi, mi..is.end] {
                    if !sub_i.is_empty() && !sub_j.is_empty() {
                        found[count] = (sub_i, sub_j.clone());
                        count += 1;
                    }
                }
            }
            if self.prepared.topology() != Topology::Plane || level + 1 >= CULL_IN_BUILD {
                for (sub_i, sub_j) in found.into_iter().take(count) {
                    self.tile(sub_i, sub_j, kept, level + 1, visit);
                }
                return;
            }
            // On the plane the quarters cull as `tile` would, all four at once.
            let rects = [0, 1, 2, 3].map(|k| {
                let (i, j) = &found[k.min(count - 1)];
                self.rect(i.start, i.end, j.start, j.end)
            });
            let mut lists = take(&mut self.quarter_kept[level]);
            let lines = self.prepared.cull_lines();
            let slack = self.inner_slack;
            let scratch = &mut self.quarter_bounds;
            let bests = cull_plane_many(lines, kept, &rects[..count], slack, scratch, &mut lists);
            for (k, (is, js)) in found.into_iter().take(count).enumerate() {
                let tile = Culled {
                    is,
                    js,
                    rect: rects[k],
                    best: Some(bests[k]),
                };
                self.evaluate_culled(tile, &lists[k], (slack, 0.0), level + 1, visit);
            }
            self.quarter_kept[level] = lists;
        } else {
            self.stats.tiles_f64 += 1;
            self.stats.pairs += (samples * kept.len()) as u64;
            for j in js.clone() {
                for i in is.clone() {
                    let q = DVec2::new(self.us[i], self.vs[j]);
                    visit.sample(i, j, self.prepared.evaluate_subset(q, kept));
                }
            }
        }
    }
}

/// A tile and how its lines were culled: its best upper bound and line, `None` where a
/// tile build culled them (and found float32 too coarse).
struct Culled {
    is: Range<usize>,
    js: Range<usize>,
    rect: Rect,
    best: Option<(f64, u32)>,
}

/// [`slack`] for `lines` lines.
fn slack_for(prepared: &Prepared, lines: usize, tolerance: f64) -> f64 {
    slack(
        lines,
        tolerance,
        prepared.topology(),
        prepared.max_sigma_along(),
    )
}

/// Smallest and largest value.
#[inline(always)]
fn range(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lesser(lo, x), greater(hi, x))
        })
}
