//! The float32 kernel for one tile of samples: four samples per vector, the exponent of each
//! term written as a quadratic in the sample's offset from the tile centre, with coefficients
//! formed in float64 per tile.
//!
//! Float32 is only used where it is exact enough: [`TileTerms::build`] refuses a tile (and the
//! caller splits it, or falls back to the float64 kernel) unless every term that can matter
//! varies little across it (or, on a 4 x 4 tile, across the quarter it is built for), so that
//! the rounding of `a0 + g . d + d^T Q d / 2` stays below about 1e-6 in the exponent: a
//! relative error of 1e-6 in each weight. Values are summed relative to the value
//! of the tile's best line, and partial sums go to float64 every [`FLUSH_TERMS`] terms, so the
//! float32 sums stay short.

use super::line::{LineTerm, Prepared, PreparedLine};
use crate::eval::culling::Rect;
use crate::eval::gaussian::{for_each_image, nearest_offset};
use crate::eval::lanes::{greater, lesser, select, F32x4};
use crate::eval::normal_writer::{FourSamples, GridVisit};
use crate::eval::tile_export::{TileExport, FLAT_SLOT_WORDS, FLAT_TERM_WORDS};
use crate::eval::tile_sums::{sum_in_chunks, too_coarse, Partial, Totals, FLUSH_TERMS, MAX_WIDTH};
use crate::model::Topology;
use core::f64::consts::LOG2_E;
use core::mem::take;
use glam::{DVec2, DVec3};

/// How far below its value at the centre of a rectangle of half-size `half` an exponent with
/// gradient `g` there can go over it: `g . d` reaches `-(|g_u| h_u + |g_v| h_v)` at a corner,
/// and the quadratic part `d^T Q d / 2` is never negative (Q is positive semi-definite). The
/// most it can rise is that plus `|h|^2 / (2 sigma^2)`, Q's largest eigenvalue being at most
/// `1 / sigma^2`. (Tighter than `|g| |h|`, so culling keeps fewer lines; the float32 guard
/// keeps the `variation` it was tuned with.)
#[inline(always)]
fn drop_over(g: DVec2, half: DVec2) -> f64 {
    g.x.abs() * half.x + g.y.abs() * half.y
}

/// Line `line`'s image at offset `x` from the centre of a rectangle of half-size `half`
/// (half-diagonal `h`, `quad` the most the quadratic part rises over it): its exponent's
/// gradient and value at the centre, and whether float32 is too coarse for it there
/// ([`too_coarse`] against `best_upper`); `None` if it stays above `cutoff` on the rectangle.
#[inline(always)]
fn bound_image(
    line: &PreparedLine,
    x: DVec2,
    (half, h, quad): (DVec2, f64, f64),
    (cutoff, best_upper): (f64, f64),
) -> Option<(DVec2, f64, bool)> {
    let g = line.form.gradient(x);
    let e_c = line.form.at(x) - line.ln_weight;
    if e_c - drop_over(g, half) > cutoff {
        return None;
    }
    Some((g, e_c, too_coarse(e_c, g.length() * h + quad, best_upper)))
}

/// One term (a line, or one periodic image of it) in tile coordinates, float32. The exponent
/// and its derivatives are in units of ln 2 (multiplied by `log2(e)`), for
/// [`F32x4::exp2_neg`].
#[derive(Clone, Copy, Debug, Default)]
struct Term {
    /// Exponent at the tile centre, minus the tile's best upper bound.
    a0: f32,
    /// Gradient of the exponent at the centre.
    gu: f32,
    gv: f32,
    /// Value at the centre, minus the tile's reference value.
    value: [f32; 3],
    /// The rest, the same on every tile.
    line: LineTerm,
    /// The line's index, for the GPU's table of lines ([`TileExport`]).
    index: u32,
}

impl Term {
    /// The term of line `i`'s image at offset `x` from the tile centre, where the exponent's
    /// gradient is `g` and the exponent is `shifted` above the tile's best upper bound; values
    /// relative to `reference`.
    #[inline(always)]
    fn new(
        prepared: &Prepared,
        i: usize,
        (x, g): (DVec2, DVec2),
        shifted: f64,
        reference: DVec3,
    ) -> Self {
        let line = prepared.line(i);
        let value = line.mid_point + line.slope * x.dot(line.dir) - reference;
        Term {
            a0: (shifted * LOG2_E) as f32,
            gu: (g.x * LOG2_E) as f32,
            gv: (g.y * LOG2_E) as f32,
            value: value.as_vec3().to_array(),
            line: prepared.line_term(i),
            index: i as u32,
        }
    }

    /// The term's record for [`TileExport`] (its layout is documented there).
    fn words(&self) -> [u32; FLAT_TERM_WORDS] {
        let v = self.value;
        let [a, b, c, d, e, f] = [self.a0, self.gu, self.gv, v[0], v[1], v[2]].map(f32::to_bits);
        [a, b, c, d, e, f, self.index, 0]
    }
}

/// The terms of one tile, ready for the float32 kernel.
#[derive(Debug, Default)]
pub struct TileTerms {
    terms: Vec<Term>,
    /// Per candidate of [`TileTerms::build_culling`]: its exponent at the centre, how far
    /// that can go down over the tile ([`drop_over`]), the variation the float32 guard uses,
    /// and its gradient there.
    ranges: Vec<(f64, f64, f64, DVec2)>,
    /// Per image of a line that can matter on the tile of a [`TileTerms::build`]: the line,
    /// the image's offset to the centre, its exponent's gradient there, and the exponent.
    images: Vec<(u32, DVec2, DVec2, f64)>,
    /// The terms of the images float32 is too coarse for on the whole tile, built again at
    /// the centre of each quarter of a 4 x 4 tile (see [`TileTerms::build`]), quarter after
    /// quarter; `quarter_ends[q]` is where quarter `q`'s terms end.
    quarter_terms: Vec<Term>,
    quarter_ends: [usize; 4],
    quarter_centers: [DVec2; 4],
    /// Whether the last build was of a 4 x 4 tile with quarter terms.
    quartered: bool,
    /// The images float32 is too coarse for on the whole tile: the line and the image's
    /// offset to the centre.
    steep: Vec<(u32, DVec2)>,
    /// Whether `ranges` holds every candidate of the last `build_culling`.
    ranged: bool,
    /// That build's cutoff.
    cutoff: f64,
    center: DVec2,
    reference_value: DVec3,
}

impl TileTerms {
    /// Builds the terms of the lines `kept` (as culled for `rect` with cutoff `best_upper +
    /// slack`, `best_line` the line with that best bound) and checks that float32 is exact
    /// enough for them. Returns false (and the caller splits the tile or uses float64) when
    /// it is not. Reuses its buffers.
    ///
    /// `quarters`, for a tile of 4 x 4 samples, are the rectangles of its 2 x 2 quarters: the
    /// images float32 is too coarse for over the whole tile (steep exponents where their
    /// weight counts) are then built again at each quarter's centre, under the same guard
    /// for the quarter's smaller size, and each quarter's vector sums the tile's terms and
    /// its own. At small sigma most 4 x 4 tiles have a few such images among many that
    /// vary little: this builds the many once instead of once per quarter. Shift and
    /// reference value are the tile's, so the sums are what the tile's terms would be.
    pub fn build(
        &mut self,
        prepared: &Prepared,
        kept: &[u32],
        rect: &Rect,
        (best_upper, best_line): (f64, u32),
        slack: f64,
        quarters: Option<&[Rect; 4]>,
    ) -> bool {
        let topology = prepared.topology();
        self.quartered = false;
        self.quarter_terms.clear();
        let h = rect.half.length();
        // Tiles much wider than sigma vary too much for float32 anyway; the image budget
        // below is derived for h <= MAX_WIDTH sigma.
        let k = h / prepared.sigma();
        if k > MAX_WIDTH {
            return false;
        }
        let lambda = prepared.lambda();
        // The extremes of an image's exponent over the tile, shifted by ln W, from its centre.
        let range = |line: &PreparedLine, x: DVec2| {
            let e_c = line.form.at(x) - line.ln_weight;
            let variation = line.form.gradient(x).length() * h + 0.5 * lambda * h * h;
            (e_c, variation)
        };
        // Fail fast: the line with the best bound is the likeliest to vary too much for
        // float32, so it is checked before anything is built (the loop checks it again),
        // unless quarters can take it.
        if let Some(line) = prepared
            .lines()
            .get(best_line as usize)
            .filter(|_| quarters.is_none())
        {
            let (e_c, variation) = range(line, nearest_offset(topology, rect.center, line.mid));
            if too_coarse(e_c, variation, best_upper) {
                return false;
            }
        }
        let cutoff = best_upper + slack;
        self.terms.clear();
        self.center = rect.center;
        // Values relative to the best line's (its nearest image), differenced in float64.
        let Some(best) = prepared.lines().get(best_line as usize) else {
            return false;
        };
        let reference = best.mid_point
            + best.slope * nearest_offset(topology, rect.center, best.mid).dot(best.dir);
        self.reference_value = reference;
        // Two passes: every image that can matter through the guard, then the terms. Most
        // tiles refused at small sigma fail the guard for some line other than the best
        // (three in four of the 4 x 4 tiles at sigma 0.005 without quarters, after six terms
        // on average), and so build nothing before they are refused. A tile with quarters
        // is refused only in its quarters, after this: it builds its terms in one pass.
        let quad = 0.5 * lambda * h * h;
        let mut images = take(&mut self.images);
        let mut steep = take(&mut self.steep);
        images.clear();
        steep.clear();
        // Keeps line i's image at offset x if it can matter, apart if float32 is too coarse
        // for it on the whole tile; false then, unless the tile has quarters.
        // A macro so that both call sites are inlined, which a closure called twice is not.
        macro_rules! keep {
            ($i:expr, $x:expr) => {{
                let (i, x): (u32, DVec2) = ($i, $x);
                let line = prepared.line(i as usize);
                match bound_image(line, x, (rect.half, h, quad), (cutoff, best_upper)) {
                    None => true,
                    // With quarters nothing refuses the tile here: its term, at once.
                    Some((g, e_c, false)) if quarters.is_some() => {
                        let shifted = e_c - best_upper;
                        let term = Term::new(prepared, i as usize, (x, g), shifted, reference);
                        self.terms.push(term);
                        true
                    }
                    Some((g, e_c, false)) => {
                        images.push((i, x, g, e_c));
                        true
                    }
                    Some((_, _, true)) => {
                        steep.push((i, x));
                        quarters.is_some()
                    }
                }
            }};
        }
        let mut ok = true;
        for &i in kept {
            let line = prepared.line(i as usize);
            let r0 = nearest_offset(topology, rect.center, line.mid);
            if topology == Topology::Plane {
                ok = keep!(i, r0);
            } else {
                // Over the tile an image's exponent drops at most |g| h + lambda h^2 / 2 with
                // |g| <= sqrt(2 lambda E), that is k sqrt(2 E) + k^2 / 2 for h = k sigma; so
                // images whose unshifted exponent at the centre exceeds y = C + k sqrt(2 C) +
                // 2.5 k^2, C = cutoff + ln W, stay above the cutoff everywhere
                // (y - k sqrt(2 y) - k^2 / 2 >= C, as sqrt(2 y) <= sqrt(2 C) + 2 k).
                let form = line.form;
                let c = greater(cutoff + line.ln_weight, 0.0);
                let y = c + k * (2.0 * c).sqrt() + 2.5 * k * k;
                for_each_image(topology, &form, r0, y, |x| ok &= keep!(i, x));
            }
            if !ok {
                break;
            }
        }
        if ok {
            self.terms.extend(images.iter().map(|&(i, x, g, e_c)| {
                Term::new(prepared, i as usize, (x, g), e_c - best_upper, reference)
            }));
        }
        self.images = images;
        if ok && !steep.is_empty() {
            ok = quarters.is_some_and(|quarters| {
                self.build_quarters(prepared, &steep, quarters, (best_upper, cutoff))
            });
        }
        self.steep = steep;
        // No terms, no weight; with quarters, the best line is in every quarter.
        ok && !(self.terms.is_empty() && self.quarter_terms.is_empty())
    }

    /// The terms of the images `steep` (line, offset to the tile centre) for each quarter of
    /// a 4 x 4 tile, at the quarter's centre, with the tile's shift and reference value;
    /// false if float32 is too coarse for one of them even there.
    fn build_quarters(
        &mut self,
        prepared: &Prepared,
        steep: &[(u32, DVec2)],
        quarters: &[Rect; 4],
        (best_upper, cutoff): (f64, f64),
    ) -> bool {
        let limits = (cutoff, best_upper);
        let lambda = prepared.lambda();
        for (q, quarter) in quarters.iter().enumerate() {
            let h = quarter.half.length();
            let quad = 0.5 * lambda * h * h;
            let shift = quarter.center - self.center;
            for &(i, x) in steep {
                let x = x + shift;
                let bounds = (quarter.half, h, quad);
                let (g, e_c) = match bound_image(prepared.line(i as usize), x, bounds, limits) {
                    None => continue,
                    Some((_, _, true)) => return false,
                    Some((g, e_c, false)) => (g, e_c),
                };
                let term = Term::new(
                    prepared,
                    i as usize,
                    (x, g),
                    e_c - best_upper,
                    self.reference_value,
                );
                self.quarter_terms.push(term);
            }
            self.quarter_ends[q] = self.quarter_terms.len();
            self.quarter_centers[q] = quarter.center;
        }
        self.quartered = true;
        true
    }

    /// The (sample, term) pairs an evaluation of the last build sums, if it built quarters.
    pub(crate) fn quartered_pairs(&self) -> Option<u64> {
        let pairs = 16 * self.terms.len() + 4 * self.quarter_terms.len();
        self.quartered.then_some(pairs as u64)
    }

    /// [`TileTerms::build`] for a tile of the plane whose lines `candidates` were culled for a
    /// larger rectangle only: culls them here with the same rule (a line is left out if its
    /// exponent's lower bound over the tile exceeds the smallest upper bound by more than
    /// `slack`), with the bounds the build computes anyway (the exponent at the centre, and how
    /// far it can go down and up over the tile, see [`drop_over`]) instead of a separate pass.
    /// Returns false, with nothing usable built, where `build` would, or when there are no
    /// candidates; the caller then culls (with [`TileTerms::culled`] when it can) and builds
    /// as usual.
    pub fn build_culling(
        &mut self,
        prepared: &Prepared,
        candidates: &[u32],
        rect: &Rect,
        slack: f64,
    ) -> bool {
        let h = rect.half.length();
        self.ranged = false;
        self.quartered = false;
        if h / prepared.sigma() > MAX_WIDTH || prepared.topology() != Topology::Plane {
            return false;
        }
        let lambda = prepared.lambda();
        let quad = 0.5 * lambda * h * h;
        self.ranges.clear();
        // The smallest upper bound, for culling, and the smallest with the guard's
        // variation, whose line is the tile's best.
        let mut cull_upper = f64::INFINITY;
        let (mut best_upper, mut best) = (f64::INFINITY, 0);
        for &i in candidates {
            let line = prepared.line(i as usize);
            let x = rect.center - line.mid;
            // The form is x^T Q x / 2 and its gradient Q x: one from the other.
            let g = line.form.gradient(x);
            let e_c = 0.5 * x.dot(g) - line.ln_weight;
            let down = drop_over(g, rect.half);
            let variation = g.length() * h + quad;
            cull_upper = lesser(cull_upper, e_c + down + quad);
            let index = self.ranges.len() as u32;
            best = select(e_c + variation < best_upper, index, best);
            best_upper = lesser(best_upper, e_c + variation);
            self.ranges.push((e_c, down, variation, g));
        }
        self.ranged = true;
        self.cutoff = cull_upper + slack;
        let best = best as usize;
        let Some(&(e_c, _, variation, _)) = self.ranges.get(best) else {
            return false;
        };
        if too_coarse(e_c, variation, best_upper) {
            return false;
        }
        let best_line = prepared.line(candidates[best] as usize);
        let x = rect.center - best_line.mid;
        let reference = best_line.mid_point + best_line.slope * x.dot(best_line.dir);
        self.center = rect.center;
        self.reference_value = reference;
        self.terms.clear();
        let cutoff = self.cutoff;
        for (&i, &(e_c, down, variation, g)) in candidates.iter().zip(&self.ranges) {
            if e_c - down > cutoff {
                continue;
            }
            if too_coarse(e_c, variation, best_upper) {
                return false;
            }
            let x = rect.center - prepared.line(i as usize).mid;
            let term = Term::new(prepared, i as usize, (x, g), e_c - best_upper, reference);
            self.terms.push(term);
        }
        true
    }

    /// After a [`TileTerms::build_culling`] of `candidates` that returned false having bounded
    /// them all: writes to `kept` the candidates its rule keeps (in order) and returns true.
    /// Returns false, writing nothing, if that build did not get as far.
    pub fn culled(&self, candidates: &[u32], kept: &mut Vec<u32>) -> bool {
        if !self.ranged || self.ranges.len() != candidates.len() {
            return false;
        }
        kept.clear();
        let cutoff = self.cutoff;
        kept.extend(
            candidates
                .iter()
                .zip(&self.ranges)
                .filter(|(_, &(e_c, down, _, _))| e_c - down <= cutoff)
                .map(|(&i, _)| i),
        );
        true
    }

    /// Whether [`TileTerms::build`] can take the tile `rect` at all: false where it is too
    /// wide for float32 whatever its lines.
    pub(crate) fn may_take(prepared: &Prepared, rect: &Rect) -> bool {
        rect.half.length() / prepared.sigma() <= MAX_WIDTH
    }

    /// How many terms the last successful build kept.
    pub(crate) fn term_count(&self) -> usize {
        self.terms.len()
    }

    /// Evaluates the samples `(us[i], vs[j])` of the tile and gives them to `visit` as
    /// samples `(i0 + i, j0 + j)`, four at a time. The samples go four to a vector in
    /// row-major order across rows, so that a 2 x 2 tile fills one vector.
    pub fn evaluate(
        &self,
        us: &[f64],
        vs: &[f64],
        i0: usize,
        j0: usize,
        visit: &mut impl GridVisit,
    ) {
        if self.quartered {
            return self.evaluate_quarters(us, vs, i0, j0, visit);
        }
        let (width, count) = (us.len(), us.len() * vs.len());
        let next = |(i, j): (usize, usize)| {
            if i + 1 < width {
                (i + 1, j)
            } else {
                (0, j + 1)
            }
        };
        let mut first = (0, 0);
        for start in (0..count).step_by(4) {
            // Lanes past the last sample repeat it.
            let mut lanes = [first; 4];
            for k in 1..4 {
                lanes[k] = if start + k < count {
                    next(lanes[k - 1])
                } else {
                    lanes[k - 1]
                };
            }
            first = next(lanes[3]);
            let du = F32x4::from_array(lanes.map(|(i, _)| (us[i] - self.center.x) as f32));
            let dv = F32x4::from_array(lanes.map(|(_, j)| (vs[j] - self.center.y) as f32));
            let samples = self.sum(du, dv);
            let at = lanes.map(|(i, j)| (i0 + i, j0 + j));
            visit.four(&at[..(count - start).min(4)], &samples);
        }
    }

    /// Writes the tile the last build took to `export` instead of evaluating it: the samples
    /// `(us[i], vs[j])` as vertices `(j0 + j) nu + i0 + i`, with the offsets
    /// [`TileTerms::evaluate`] would give its lanes. False, writing nothing, when the export
    /// has no room for it.
    pub(crate) fn export(
        &self,
        (us, vs): (&[f64], &[f64]),
        (i0, j0, nu): (usize, usize, usize),
        export: &mut TileExport,
    ) -> bool {
        let samples = us.len() * vs.len();
        let terms = self.terms.len() + self.quarter_terms.len();
        let patches = if self.quartered { 4 } else { 1 };
        let slot_room = (samples, FLAT_SLOT_WORDS);
        if !export.room(patches, slot_room, (terms, FLAT_TERM_WORDS)) {
            return false;
        }
        let main = export.push_terms(self.terms.iter().flat_map(Term::words), FLAT_TERM_WORDS);
        let offset = |i: usize, j: usize, center: DVec2| {
            [(us[i] - center.x) as f32, (vs[j] - center.y) as f32]
        };
        if !self.quartered {
            let patch = export.push_patch(main, 0..0, self.reference_value);
            for j in 0..vs.len() {
                for i in 0..us.len() {
                    let [du, dv] = offset(i, j, self.center);
                    export.push_slot((j0 + j) * nu + i0 + i, patch, &[du, dv, 0.0, 0.0]);
                }
            }
            export.pairs += (samples * self.terms.len()) as u64;
            return true;
        }
        let mut start = 0;
        for (q, &end) in self.quarter_ends.iter().enumerate() {
            let own = &self.quarter_terms[start..end];
            start = end;
            let extra = export.push_terms(own.iter().flat_map(Term::words), FLAT_TERM_WORDS);
            let patch = export.push_patch(main.clone(), extra, self.reference_value);
            let (qi, qj) = (2 * (q % 2), 2 * (q / 2));
            for (i, j) in [(qi, qj), (qi + 1, qj), (qi, qj + 1), (qi + 1, qj + 1)] {
                let [du, dv] = offset(i, j, self.center);
                let [qu, qv] = offset(i, j, self.quarter_centers[q]);
                export.push_slot((j0 + j) * nu + i0 + i, patch, &[du, dv, qu, qv]);
            }
            export.pairs += (4 * (self.terms.len() + own.len())) as u64;
        }
        true
    }

    /// [`TileTerms::evaluate`] for a 4 x 4 tile with quarter terms: a vector per quarter,
    /// summing the tile's terms and then the quarter's.
    fn evaluate_quarters(
        &self,
        us: &[f64],
        vs: &[f64],
        i0: usize,
        j0: usize,
        visit: &mut impl GridVisit,
    ) {
        let mut start = 0;
        for (q, &end) in self.quarter_ends.iter().enumerate() {
            let (qi, qj) = (2 * (q % 2), 2 * (q / 2));
            let lanes = [(qi, qj), (qi + 1, qj), (qi, qj + 1), (qi + 1, qj + 1)];
            let offsets = |center: DVec2| {
                (
                    F32x4::from_array(lanes.map(|(i, _)| (us[i] - center.x) as f32)),
                    F32x4::from_array(lanes.map(|(_, j)| (vs[j] - center.y) as f32)),
                )
            };
            let (du, dv) = offsets(self.center);
            let (qu, qv) = offsets(self.quarter_centers[q]);
            let own = &self.quarter_terms[start..end];
            start = end;
            let samples = if self.terms.len() + own.len() <= FLUSH_TERMS {
                let mut part = Partial::sum(&self.terms, du, dv);
                part.add_terms(own, qu, qv);
                part.finish(self.reference_value)
            } else {
                let mut total = Totals::zero();
                for chunk in self.terms.chunks(FLUSH_TERMS) {
                    total.add(&Partial::sum(chunk, du, dv));
                }
                for chunk in own.chunks(FLUSH_TERMS) {
                    total.add(&Partial::sum(chunk, qu, qv));
                }
                total.finish(self.reference_value)
            };
            let at = lanes.map(|(i, j)| (i0 + i, j0 + j));
            visit.four(&at, &samples);
        }
    }

    /// The four samples at offsets `(du, dv)` from the centre.
    #[inline(always)]
    fn sum(&self, du: F32x4, dv: F32x4) -> FourSamples {
        sum_in_chunks(&self.terms, self.reference_value, |chunk| {
            Partial::sum(chunk, du, dv)
        })
    }
}

/// The flat engine's terms summed into the shared float32 sums.
impl Partial {
    /// The sums of `terms` at the four samples at offsets `(du, dv)` from the tile centre.
    #[inline(always)]
    fn sum(terms: &[Term], du: F32x4, dv: F32x4) -> Self {
        let mut part = Partial::zero();
        part.add_terms(terms, du, dv);
        part
    }

    /// Adds `terms` at the four samples at offsets `(du, dv)` from their centre.
    #[inline(always)]
    fn add_terms(&mut self, terms: &[Term], du: F32x4, dv: F32x4) {
        let half = F32x4::splat(0.5);
        for t in terms {
            let s = F32x4::splat;
            // The exponent's gradient at the sample, and the exponent from it:
            // a0 + g.d + d^T Q d / 2 = a0 + (d . (g + Q d) + d . g) / 2.
            let l = &t.line;
            let eu = s(l.quu).mul_add(du, s(l.quv).mul_add(dv, s(t.gu)));
            let ev = s(l.quv).mul_add(du, s(l.qvv).mul_add(dv, s(t.gv)));
            let e = half.mul_add(du.mul_add(eu + s(t.gu), dv * (ev + s(t.gv))), s(t.a0));
            let w = e.exp2_neg();
            let along = s(l.dir[0]).mul_add(du, s(l.dir[1]) * dv);
            let value = [0, 1, 2].map(|c| s(l.slope[c]).mul_add(along, s(t.value[c])));
            self.add(
                w,
                (eu, ev),
                value,
                (w, l.value_u.map(s)),
                (w, l.value_v.map(s)),
            );
        }
    }
}
