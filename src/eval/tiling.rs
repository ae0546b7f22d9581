//! The vocabulary both engines' tile walks share: the tile size, the choice of kernel, what
//! an evaluation did, and the squares a grid is cut into.

use core::ops::Range;

/// Samples per side of a tile.
pub const TILE: usize = 8;

/// Which kernel tiles use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// The float32 vector kernel wherever it is exact enough (see [`crate::eval::tile_sums`]),
    /// float64 elsewhere. The default.
    Auto,
    /// The float64 kernel everywhere.
    #[cfg_attr(not(test), allow(dead_code))]
    Float64,
}

/// What an evaluation did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// (sample, line) pairs summed.
    pub pairs: u64,
    /// Tiles evaluated by the float32 kernel.
    pub tiles_f32: u64,
    /// Of those, 4 x 4 tiles that summed some lines at the centres of their quarters (see
    /// [`TileTerms::build`]).
    pub tiles_quartered: u64,
    /// Tiles evaluated by the float64 kernel.
    pub tiles_f64: u64,
    /// Of the float32 tiles, those written to a [`crate::eval::tile_export::TileExport`]
    /// instead (their pairs are not in `pairs`).
    pub tiles_exported: u64,
}

impl core::ops::AddAssign for Stats {
    fn add_assign(&mut self, more: Stats) {
        self.pairs += more.pairs;
        self.tiles_f32 += more.tiles_f32;
        self.tiles_quartered += more.tiles_quartered;
        self.tiles_f64 += more.tiles_f64;
        self.tiles_exported += more.tiles_exported;
    }
}

/// The squares of side `side` (smaller at the far edges) that cover `is x js`, rows outer.
pub(crate) fn squares(
    is: Range<usize>,
    js: Range<usize>,
    side: usize,
) -> impl Iterator<Item = (Range<usize>, Range<usize>)> {
    js.clone().step_by(side).flat_map(move |j| {
        let is = is.clone();
        is.clone()
            .step_by(side)
            .map(move |i| (i..(i + side).min(is.end), j..(j + side).min(js.end)))
    })
}
