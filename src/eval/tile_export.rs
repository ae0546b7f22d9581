//! Float32 tiles written out for another processor to sum (the WebGPU kernels of the
//! package's `gpu.js`) instead of being summed here.
//!
//! The walks do everything else as always: they cull, build each tile's float32 terms in
//! float64 and apply the precision guard. A tile the float32 kernel would take is written
//! out as records instead of being evaluated; every tile the guard refuses, and every tile
//! past the export's size limit, is evaluated here into the mesh as usual. So the records
//! hold exactly the float32 terms the CPU kernel would sum, and the other processor only has
//! to repeat the float32 arithmetic of [`crate::eval::tile_sums`].
//!
//! Three arrays of 32-bit words (floats stored by their bits), in the layouts below, which
//! the WGSL kernels in `src/js/gpu_kernels.js` read word for word:
//!
//! - a **patch** is a set of samples sharing terms: `[main_start, main_count, extra_start,
//!   extra_count, ref_hi.xyz, ref_lo.xyz, 0, 0]` ([`PATCH_WORDS`]). Its samples sum the
//!   terms `main` at their offset from the tile centre, then the terms `extra` at their
//!   offset from a second centre (a quarter's, on the plane's 4 x 4 tiles with quarter
//!   terms), and add the reference value back as two float32 parts, the small one first.
//! - a **slot** is one sample: `[vertex, patch, inputs...]`, the vertex its index in the
//!   mesh, the inputs its offsets (formed in float64, then rounded, as the CPU lanes do):
//!   flat `[du, dv, qu, qv]` ([`FLAT_SLOT_WORDS`]); sphere `[offset.xyz, east.xyz,
//!   north.xyz, round, round_east, round_north]` ([`SPHERE_SLOT_WORDS`]).
//! - a **term** is one line (or periodic image) on one patch: the float32 coefficients that
//!   depend on the tile, and the line's index (an integer) into the table of lines: flat
//!   `[a0, gu, gv, value.xyz, line, 0]` ([`FLAT_TERM_WORDS`]); sphere `[e0, grad.xyz,
//!   value.xyz, line]` ([`SPHERE_TERM_WORDS`]).
//!
//! The **table of lines** holds what is the same on every tile, once per line and smoothness
//! (`line_table` of the flat and sphere engines): flat `[quu, quv, qvv, dir.uv, slope.xyz,
//! value_u.xyz, value_v.xyz, 0, 0]` ([`FLAT_LINE_WORDS`]); sphere `[dir.xyz, bend, slope.xyz,
//! 0]` ([`SPHERE_LINE_WORDS`]).

use core::ops::Range;
use glam::DVec3;

/// Words per patch record.
pub const PATCH_WORDS: usize = 12;
/// Words per slot record on the flat domains.
pub const FLAT_SLOT_WORDS: usize = 6;
/// Words per slot record on the sphere.
pub const SPHERE_SLOT_WORDS: usize = 14;
/// Words per term record on the flat domains.
pub const FLAT_TERM_WORDS: usize = 8;
/// Words per term record on the sphere.
pub const SPHERE_TERM_WORDS: usize = 8;
/// Words per line of the flat domains' table of lines.
pub const FLAT_LINE_WORDS: usize = 16;
/// Words per line of the sphere's table of lines.
pub const SPHERE_LINE_WORDS: usize = 8;

/// The records of one grid's exported tiles, reused from grid to grid.
#[derive(Debug, Default)]
pub struct TileExport {
    patches: Vec<u32>,
    slots: Vec<u32>,
    terms: Vec<u32>,
    /// The most words any one array may hold (a GPU buffer's size limit).
    limit_words: usize,
    /// (sample, term) pairs exported.
    pub(crate) pairs: u64,
}

// Filled natively too, but read only by the wasm bindings and the tests.
#[cfg_attr(not(any(test, target_arch = "wasm32")), allow(dead_code))]
impl TileExport {
    /// Clears the records for a new grid, each array to hold at most `limit_bytes`.
    pub fn begin(&mut self, limit_bytes: usize) {
        self.patches.clear();
        self.slots.clear();
        self.terms.clear();
        self.pairs = 0;
        self.limit_words = limit_bytes / 4;
    }

    /// The patch records.
    pub fn patches(&self) -> &[u32] {
        &self.patches
    }

    /// The slot records.
    pub fn slots(&self) -> &[u32] {
        &self.slots
    }

    /// The term records.
    pub fn terms(&self) -> &[u32] {
        &self.terms
    }

    /// Makes room for `patches` patches, `slots` slots of `slot_words` and `terms` terms of
    /// `term_words`: false where an array would pass the limit or its memory cannot be had
    /// (the tile is then evaluated here instead).
    pub(crate) fn room(
        &mut self,
        patches: usize,
        (slots, slot_words): (usize, usize),
        (terms, term_words): (usize, usize),
    ) -> bool {
        let limit = self.limit_words;
        let fits = |v: &mut Vec<u32>, words: usize| {
            v.len().saturating_add(words) <= limit && v.try_reserve(words).is_ok()
        };
        fits(&mut self.patches, patches * PATCH_WORDS)
            && fits(&mut self.slots, slots * slot_words)
            && fits(&mut self.terms, terms * term_words)
    }

    /// Appends term records (whole records, after [`TileExport::room`]); returns their range
    /// in records.
    pub(crate) fn push_terms(
        &mut self,
        words: impl Iterator<Item = u32>,
        stride: usize,
    ) -> Range<u32> {
        let start = self.terms.len() / stride;
        self.terms.extend(words);
        start as u32..(self.terms.len() / stride) as u32
    }

    /// Appends a patch summing `main` and then `extra`, values relative to `reference`;
    /// returns its index.
    pub(crate) fn push_patch(
        &mut self,
        main: Range<u32>,
        extra: Range<u32>,
        reference: DVec3,
    ) -> u32 {
        let index = (self.patches.len() / PATCH_WORDS) as u32;
        let high = reference.as_vec3();
        let low = (reference - high.as_dvec3()).as_vec3();
        self.patches.extend([
            main.start,
            main.end - main.start,
            extra.start,
            extra.end - extra.start,
        ]);
        self.patches.extend(high.to_array().map(f32::to_bits));
        self.patches.extend(low.to_array().map(f32::to_bits));
        self.patches.extend([0, 0]);
        index
    }

    /// Appends a slot: mesh vertex `vertex` of patch `patch`, with its inputs.
    pub(crate) fn push_slot(&mut self, vertex: usize, patch: u32, inputs: &[f32]) {
        self.slots.extend([vertex as u32, patch]);
        self.slots.extend(inputs.iter().map(|x| x.to_bits()));
    }
}
