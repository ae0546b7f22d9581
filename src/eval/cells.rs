//! Scattered parameter points, grouped into cells so that nearby points share one culling pass.

use crate::model::bounding_box::bounds2;
use crate::model::error::{reserve, zeros};
use crate::model::{Error, Topology};
use core::ops::Range;
use glam::DVec2;

/// Points per cell aimed at: enough to share a culling pass, few enough to keep cells tight.
const POINTS_PER_CELL: usize = 16;

/// Cells per side of a run: runs of 4 x 4 cells cull the lines first, then each cell culls
/// what its run kept.
const CELLS_PER_RUN_SIDE: usize = 4;

/// Scattered points grouped into the cells of a regular grid over their bounding box (after
/// wrapping periodic axes into [0, 1)), cells ordered run by run.
pub(crate) struct Cells {
    /// Point indices, cell after cell.
    pub(crate) order: Vec<u32>,
    /// Where each non-empty cell starts in `order`, plus a final end.
    pub(crate) starts: Vec<usize>,
    /// Where each run (its non-empty cells) starts in the cells, plus a final end.
    pub(crate) runs: Vec<usize>,
}

impl Cells {
    /// The runs: each the range of `order` it covers, and its cells' ranges of `order`.
    pub(crate) fn runs(
        &self,
    ) -> impl Iterator<Item = (Range<usize>, impl Iterator<Item = Range<usize>> + '_)> + '_ {
        self.runs.windows(2).map(move |run| {
            let span = self.starts[run[0]]..self.starts[run[1]];
            let cells = (run[0]..run[1]).map(move |c| self.starts[c]..self.starts[c + 1]);
            (span, cells)
        })
    }
}

/// Groups `points` into cells of about [`POINTS_PER_CELL`] points and runs of cells;
/// [`Error::OutOfMemory`] if the memory for the grouping cannot be had.
pub(crate) fn cells(points: &[DVec2], topology: Topology) -> Result<Cells, Error> {
    const WHAT: &str = "the grouping of the points";
    let mut wrapped = Vec::new();
    reserve(&mut wrapped, points.len(), WHAT)?;
    wrapped.extend(points.iter().map(|&q| topology.wrap_point(q)));
    let (lo, hi) = bounds2(wrapped.iter().copied());
    let side = ((points.len() / POINTS_PER_CELL) as f64)
        .sqrt()
        .ceil()
        .clamp(1.0, 256.0) as usize;
    let run_side = CELLS_PER_RUN_SIDE;
    let runs_per_row = side.div_ceil(run_side);
    let per_run = run_side * run_side;
    let extent = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
    // A cell's key orders cells run by run (runs row by row), and row by row within a run.
    let key_of = |q: DVec2| {
        let t = ((q - lo) / extent * side as f64).floor();
        let (i, j) = (
            t.x.clamp(0.0, (side - 1) as f64) as usize,
            t.y.clamp(0.0, (side - 1) as f64) as usize,
        );
        let run = (j / run_side) * runs_per_row + i / run_side;
        run * per_run + (j % run_side) * run_side + i % run_side
    };
    let keys = runs_per_row * runs_per_row * per_run;
    // Counting sort by key.
    let mut starts: Vec<usize> = zeros(keys + 1, WHAT)?;
    for &q in &wrapped {
        starts[key_of(q) + 1] += 1;
    }
    for c in 0..keys {
        starts[c + 1] += starts[c];
    }
    let mut next = starts.clone();
    let mut order: Vec<u32> = zeros(points.len(), WHAT)?;
    for (k, &q) in wrapped.iter().enumerate() {
        let c = key_of(q);
        order[next[c]] = k as u32;
        next[c] += 1;
    }
    // Keep the non-empty cells, noting where each run's cells begin.
    // At most one cell a point, and one run a cell.
    let (mut cell_starts, mut runs) = (Vec::new(), Vec::new());
    reserve(&mut cell_starts, keys.min(points.len()) + 1, WHAT)?;
    reserve(&mut runs, keys.min(points.len()) + 1, WHAT)?;
    let mut last_run = usize::MAX;
    for key in 0..keys {
        if starts[key + 1] > starts[key] {
            if key / per_run != last_run {
                runs.push(cell_starts.len());
                last_run = key / per_run;
            }
            cell_starts.push(starts[key]);
        }
    }
    cell_starts.push(points.len());
    runs.push(cell_starts.len() - 1);
    Ok(Cells {
        order,
        starts: cell_starts,
        runs,
    })
}
