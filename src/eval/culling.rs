//! Which lines can matter on a rectangle of samples: bounds of each line's exponent over the
//! rectangle, and a cutoff relative to the best line there (never a fixed radius).
//!
//! For a line with exponent `E(q) - ln W` (the shift of [`crate::eval::flat`]), [`Rect::bounds`]
//! gives a lower bound over the rectangle (over every periodic image) and an upper bound (for
//! its nearest image). With `U` the smallest upper bound of all lines, every sample of the
//! rectangle has a sum of weights of at least `exp(-U)`. A line whose lower bound exceeds
//! `U + ln(K / eps)` weighs less than `eps / K` of that at every sample; dropping `K` such
//! lines loses less than `eps` of the total weight, relative, everywhere in the rectangle.

use crate::eval::lanes::{greater, lesser, select};
use crate::model::smoothness::half_inverse_square;
use crate::model::Topology;
use glam::DVec2;

/// The per-line data the bounds need (a view of the kernel's prepared line).
#[derive(Clone, Copy, Debug)]
pub struct CullLine {
    /// Parameter midpoint.
    pub mid: DVec2,
    /// Unit direction.
    pub dir: DVec2,
    /// `1 / (2 sigma_along^2)`.
    pub along: f64,
    /// `1 / (2 sigma^2)`.
    pub across: f64,
    /// `ln W`.
    pub ln_weight: f64,
}

impl CullLine {
    /// The data of one line at one smoothness.
    pub fn new(mid: DVec2, dir: DVec2, sigma_along: f64, sigma: f64, ln_weight: f64) -> Self {
        CullLine {
            mid,
            dir,
            along: half_inverse_square(sigma_along),
            across: half_inverse_square(sigma),
            ln_weight,
        }
    }
}

/// An axis-aligned rectangle of parameter space holding samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Centre.
    pub center: DVec2,
    /// Half the width and height (>= 0).
    pub half: DVec2,
}

/// Squared distance from 0 to the interval `[c - h, c + h]`.
#[inline(always)]
fn gap2(c: f64, h: f64) -> f64 {
    let d = greater(c.abs() - h, 0.0);
    d * d
}

impl Rect {
    /// The smallest rectangle holding the points `lo` and `hi` (corners).
    pub fn spanning(lo: DVec2, hi: DVec2) -> Self {
        Rect {
            center: (lo + hi) * 0.5,
            half: (hi - lo).abs() * 0.5,
        }
    }

    /// [`Rect::bounds`] on the plane, where there are no images.
    #[inline(always)]
    pub fn plane_bounds(&self, line: &CullLine) -> (f64, f64) {
        frame_bounds(self.frame(), &LineLanes::splat(line))
    }

    /// `[center x, center y, half x, half y]` in lanes, for [`frame_bounds`].
    #[inline(always)]
    fn frame<T: Lanes>(&self) -> [T; 4] {
        let (c, h) = (self.center, self.half);
        [c.x, c.y, h.x, h.y].map(T::splat)
    }

    /// `(lower, upper)` bounds of a line's shifted exponent `E - ln W` over the rectangle.
    ///
    /// The lower bound holds for every periodic image: the images next to the nearest one (3
    /// or 9 of them) get the exact bound of the rectangle turned into the line's frame, and all
    /// farther images, at least one period minus the half-size away along a periodic axis, get
    /// a round-Gaussian bound. The upper bound is that of the nearest image.
    #[inline(always)]
    pub fn bounds(&self, topology: Topology, line: &CullLine) -> (f64, f64) {
        let r = topology.wrap_delta(self.center - line.mid);
        let d = line.dir;
        // The rectangle seen in the line's frame: half-extents along and across the line.
        let ha = self.half.x * d.x.abs() + self.half.y * d.y.abs();
        let hb = self.half.x * d.y.abs() + self.half.y * d.x.abs();
        let frame = |x: DVec2| (x.dot(d), x.x * d.y - x.y * d.x);
        let (a0, b0) = frame(r);
        let upper = (a0.abs() + ha).powi(2) * line.along + (b0.abs() + hb).powi(2) * line.across;
        let near = |k: DVec2| {
            let (a, b) = frame(r + k);
            gap2(a, ha) * line.along + gap2(b, hb) * line.across
        };
        let mut lower = near(DVec2::ZERO);
        let (pu, pv) = (topology.periodic_u(), topology.periodic_v());
        if pu || pv {
            for ku in if pu { -1..=1 } else { 0..=0 } {
                for kv in if pv { -1..=1 } else { 0..=0 } {
                    lower = lesser(lower, near(DVec2::new(ku as f64, kv as f64)));
                }
            }
            // Every farther image is at least 1.5 periods from the centre along some periodic
            // axis, so at least 1.5 - half away, and E >= distance^2 / (2 sigma_along^2).
            let reach = |periodic: bool, half: f64| {
                if periodic {
                    greater(1.5 - half, 0.0)
                } else {
                    f64::INFINITY
                }
            };
            let far = lesser(reach(pu, self.half.x), reach(pv, self.half.y));
            lower = lesser(lower, far * far * lesser(line.along, line.across));
        }
        (lower - line.ln_weight, upper - line.ln_weight)
    }
}

/// The cutoff above the best upper bound: `ln(K / eps)`, plus, on periodic axes, room for the
/// sum over a dropped line's images. Images a period apart with Gaussians of deviation at most
/// `max_sigma_along` sum to at most `3 + 2.5 max_sigma_along` times the largest, per axis.
pub fn slack(lines: usize, tolerance: f64, topology: Topology, max_sigma_along: f64) -> f64 {
    let axes = topology.periodic_u() as u8 + topology.periodic_v() as u8;
    (lines.max(1) as f64 / tolerance).ln() + f64::from(axes) * (3.0 + 2.5 * max_sigma_along).ln()
}

/// Keeps the lines of `candidates` that can matter on `rect` (see the module docs), writing
/// them to `kept` (cleared first), and returns the smallest upper bound and the line that has
/// it (`(infinity, 0)` without candidates). `bounds` is scratch space, reused between calls.
pub fn cull(
    topology: Topology,
    lines: &[CullLine],
    candidates: &[u32],
    rect: &Rect,
    slack: f64,
    bounds: &mut Vec<f64>,
    kept: &mut Vec<u32>,
) -> (f64, u32) {
    if topology == Topology::Plane {
        cull_plane(lines, candidates, rect, slack, bounds, kept)
    } else {
        cull_with(lines, candidates, slack, bounds, kept, |line| {
            rect.bounds(topology, line)
        })
    }
}

/// [`cull`] on the plane: two lines to a [`Pair`] of lanes (each lane rounds as the scalar
/// [`Rect::plane_bounds`] does, so the result is bit for bit the same).
fn cull_plane(
    lines: &[CullLine],
    candidates: &[u32],
    rect: &Rect,
    slack: f64,
    bounds: &mut Vec<f64>,
    kept: &mut Vec<u32>,
) -> (f64, u32) {
    let frame = rect.frame::<Pair>();
    let mut best = Best::NONE;
    bounds.clear();
    bounds.resize(candidates.len(), 0.0);
    let mut pairs = candidates.chunks_exact(2);
    for (pair, lower) in pairs.by_ref().zip(bounds.chunks_exact_mut(2)) {
        let (i, j) = (pair[0], pair[1]);
        let two = LineLanes::two(&lines[i as usize], &lines[j as usize]);
        let (low, high) = frame_bounds(frame, &two);
        let [u0, u1] = high.lanes();
        best.offer(u0, i);
        best.offer(u1, j);
        lower.copy_from_slice(&low.lanes());
    }
    if let (&[i], Some(last)) = (pairs.remainder(), bounds.last_mut()) {
        let (low, high) = rect.plane_bounds(&lines[i as usize]);
        best.offer(high, i);
        *last = low;
    }
    keep_within(candidates, bounds.iter().copied(), best.upper + slack, kept);
    best.into()
}

/// The smallest upper bound offered so far and its line: the first of equal ones, without a
/// branch.
#[derive(Clone, Copy)]
struct Best {
    upper: f64,
    line: u32,
}

impl Best {
    const NONE: Best = Best {
        upper: f64::INFINITY,
        line: 0,
    };

    #[inline(always)]
    fn offer(&mut self, upper: f64, line: u32) {
        self.line = select(upper < self.upper, line, self.line);
        self.upper = lesser(self.upper, upper);
    }
}

impl From<Best> for (f64, u32) {
    fn from(best: Best) -> Self {
        (best.upper, best.line)
    }
}

/// [`cull`] on the plane for up to four rectangles at once (`rects[k]` keeps `kept[k]` and
/// gets result `k`), bit for bit the same as four calls: each line is loaded once for all of
/// them, and in the simd128 builds two rectangles share each vector operation. `bounds` is
/// scratch space, reused between calls.
pub fn cull_plane_many(
    lines: &[CullLine],
    candidates: &[u32],
    rects: &[Rect],
    slack: f64,
    bounds: &mut Vec<[f64; 4]>,
    kept: &mut [Vec<u32>; 4],
) -> [(f64, u32); 4] {
    // Missing rectangles repeat the first: the loop is the same for any count.
    let rect = |k: usize| {
        rects.get(k).or(rects.first()).copied().unwrap_or(Rect {
            center: DVec2::ZERO,
            half: DVec2::ZERO,
        })
    };
    let pair = |k: usize, f: fn(&Rect) -> f64| Pair::new(f(&rect(k)), f(&rect(k + 1)));
    let frames = [0, 2].map(|k| {
        [
            pair(k, |r| r.center.x),
            pair(k, |r| r.center.y),
            pair(k, |r| r.half.x),
            pair(k, |r| r.half.y),
        ]
    });
    let mut best = [Best::NONE; 4];
    bounds.clear();
    bounds.extend(candidates.iter().map(|&i| {
        let line = &lines[i as usize];
        let line = LineLanes::splat(line);
        let [(lower_01, upper_01), (lower_23, upper_23)] =
            frames.map(|frame| frame_bounds(frame, &line));
        let ([l0, l1], [l2, l3]) = (lower_01.lanes(), lower_23.lanes());
        let ([u0, u1], [u2, u3]) = (upper_01.lanes(), upper_23.lanes());
        for (best, upper) in best.iter_mut().zip([u0, u1, u2, u3]) {
            best.offer(upper, i);
        }
        [l0, l1, l2, l3]
    }));
    for (k, kept) in kept.iter_mut().enumerate() {
        let lower = bounds.iter().map(|b| b[k]);
        keep_within(candidates, lower, best[k].upper + slack, kept);
    }
    best.map(Into::into)
}

/// Two f64 lanes: a wasm `v128` in the simd128 builds, a pair elsewhere, with the same
/// rounding lane by lane as the scalar code.
#[derive(Clone, Copy)]
struct Pair {
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    v: core::arch::wasm32::v128,
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    v: [f64; 2],
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
impl Pair {
    #[inline(always)]
    fn new(a: f64, b: f64) -> Self {
        Pair {
            v: core::arch::wasm32::f64x2(a, b),
        }
    }
    #[inline(always)]
    fn lanes(self) -> [f64; 2] {
        use core::arch::wasm32::f64x2_extract_lane;
        [
            f64x2_extract_lane::<0>(self.v),
            f64x2_extract_lane::<1>(self.v),
        ]
    }
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
impl Lanes for Pair {
    #[inline(always)]
    fn splat(a: f64) -> Self {
        Pair {
            v: core::arch::wasm32::f64x2_splat(a),
        }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Pair {
            v: core::arch::wasm32::f64x2_add(self.v, o.v),
        }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Pair {
            v: core::arch::wasm32::f64x2_sub(self.v, o.v),
        }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Pair {
            v: core::arch::wasm32::f64x2_mul(self.v, o.v),
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Pair {
            v: core::arch::wasm32::f64x2_abs(self.v),
        }
    }
    /// [`greater`] of each lane and 0.
    #[inline(always)]
    fn at_least_zero(self) -> Self {
        use core::arch::wasm32::{f64x2_pmax, f64x2_splat};
        Pair {
            v: f64x2_pmax(self.v, f64x2_splat(0.0)),
        }
    }
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
impl Pair {
    #[inline(always)]
    fn new(a: f64, b: f64) -> Self {
        Pair { v: [a, b] }
    }
    #[inline(always)]
    fn lanes(self) -> [f64; 2] {
        self.v
    }
    #[inline(always)]
    fn map2(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Pair {
            v: [f(self.v[0], o.v[0]), f(self.v[1], o.v[1])],
        }
    }
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
impl Lanes for Pair {
    #[inline(always)]
    fn splat(a: f64) -> Self {
        Pair { v: [a, a] }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.map2(o, |a, b| a + b)
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.map2(o, |a, b| a - b)
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self.map2(o, |a, b| a * b)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Pair {
            v: self.v.map(f64::abs),
        }
    }
    /// [`greater`] of each lane and 0.
    #[inline(always)]
    fn at_least_zero(self) -> Self {
        Pair {
            v: self.v.map(|a| greater(a, 0.0)),
        }
    }
}

/// The arithmetic [`frame_bounds`] needs, on one rectangle and line (`f64`) or two ([`Pair`]).
trait Lanes: Copy {
    fn splat(a: f64) -> Self;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn abs(self) -> Self;
    /// [`greater`] of each lane and 0.
    fn at_least_zero(self) -> Self;
}

impl Lanes for f64 {
    #[inline(always)]
    fn splat(a: f64) -> Self {
        a
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self + o
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self - o
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self * o
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn at_least_zero(self) -> Self {
        greater(self, 0.0)
    }
}

/// A [`CullLine`] in lanes: the same line in every lane, or two lines in a [`Pair`].
struct LineLanes<T> {
    mid: [T; 2],
    dir: [T; 2],
    along: T,
    across: T,
    ln_weight: T,
}

impl<T: Lanes> LineLanes<T> {
    #[inline(always)]
    fn splat(line: &CullLine) -> Self {
        let s = T::splat;
        LineLanes {
            mid: [s(line.mid.x), s(line.mid.y)],
            dir: [s(line.dir.x), s(line.dir.y)],
            along: s(line.along),
            across: s(line.across),
            ln_weight: s(line.ln_weight),
        }
    }
}

impl LineLanes<Pair> {
    #[inline(always)]
    fn two(a: &CullLine, b: &CullLine) -> Self {
        let p = |f: fn(&CullLine) -> f64| Pair::new(f(a), f(b));
        LineLanes {
            mid: [p(|l| l.mid.x), p(|l| l.mid.y)],
            dir: [p(|l| l.dir.x), p(|l| l.dir.y)],
            along: p(|l| l.along),
            across: p(|l| l.across),
            ln_weight: p(|l| l.ln_weight),
        }
    }
}

/// [`Rect::plane_bounds`] of the rectangle(s) `[center x, center y, half x, half y]` for the
/// line(s) `line`: the rectangle seen in the line's frame, its nearest and farthest points
/// along and across the line.
#[inline(always)]
fn frame_bounds<T: Lanes>([cx, cy, hx, hy]: [T; 4], line: &LineLanes<T>) -> (T, T) {
    let [rx, ry] = [cx.sub(line.mid[0]), cy.sub(line.mid[1])];
    let [dx, dy] = line.dir;
    let (du, dv) = (dx.abs(), dy.abs());
    let ha = hx.mul(du).add(hy.mul(dv));
    let hb = hx.mul(dv).add(hy.mul(du));
    let a0 = rx.mul(dx).add(ry.mul(dy)).abs();
    let b0 = rx.mul(dy).sub(ry.mul(dx)).abs();
    let (far_a, far_b) = (a0.add(ha), b0.add(hb));
    let (near_a, near_b) = (a0.sub(ha).at_least_zero(), b0.sub(hb).at_least_zero());
    let (along, across) = (line.along, line.across);
    let upper = far_a
        .mul(far_a)
        .mul(along)
        .add(far_b.mul(far_b).mul(across));
    let lower = near_a
        .mul(near_a)
        .mul(along)
        .add(near_b.mul(near_b).mul(across));
    (lower.sub(line.ln_weight), upper.sub(line.ln_weight))
}

/// Writes to `kept` the `candidates` whose lower bound (`bounds`, in the same order) is at
/// most `cutoff`, in order, without a branch per line.
#[inline(always)]
fn keep_within(
    candidates: &[u32],
    bounds: impl Iterator<Item = f64>,
    cutoff: f64,
    kept: &mut Vec<u32>,
) {
    kept.clear();
    kept.resize(candidates.len(), 0);
    let mut write = 0;
    for (&i, lower) in candidates.iter().zip(bounds) {
        kept[write] = i;
        write += usize::from(lower <= cutoff);
    }
    kept.truncate(write);
}

/// [`cull`] with the bounds `bound` (one loop per topology). Every line is written to `kept`
/// with its lower bound, and filtered once the best upper bound is known, in order; neither
/// pass branches on a line (about half of a tile's candidates go, in no pattern a predictor
/// learns).
#[inline(always)]
pub(crate) fn cull_with<L>(
    lines: &[L],
    candidates: &[u32],
    slack: f64,
    bounds: &mut Vec<f64>,
    kept: &mut Vec<u32>,
    bound: impl Fn(&L) -> (f64, f64),
) -> (f64, u32) {
    let mut best = Best::NONE;
    bounds.clear();
    bounds.extend(candidates.iter().map(|&i| {
        let (lower, upper) = bound(&lines[i as usize]);
        best.offer(upper, i);
        lower
    }));
    keep_within(candidates, bounds.iter().copied(), best.upper + slack, kept);
    best.into()
}
