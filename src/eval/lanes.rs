//! A four-lane f32 vector, `F32x4`: wasm simd128 where the build has it (with relaxed SIMD's
//! fused multiply-adds in the relaxed build), a plain array elsewhere. The kernels are written
//! once against it, so native tests and benches run the same algorithm as the browser.

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod imp {
    use core::arch::wasm32::*;

    /// Four f32 lanes in one `v128`.
    #[derive(Clone, Copy, Debug)]
    pub struct F32x4(pub(super) v128);

    impl F32x4 {
        /// All four lanes `x`.
        #[inline(always)]
        pub fn splat(x: f32) -> Self {
            F32x4(f32x4_splat(x))
        }
        /// Lanes from an array.
        #[inline(always)]
        pub fn from_array(a: [f32; 4]) -> Self {
            F32x4(f32x4(a[0], a[1], a[2], a[3]))
        }
        /// Lanes as an array.
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            [
                f32x4_extract_lane::<0>(self.0),
                f32x4_extract_lane::<1>(self.0),
                f32x4_extract_lane::<2>(self.0),
                f32x4_extract_lane::<3>(self.0),
            ]
        }
        /// Lane-wise maximum (the first operand where either is NaN).
        #[inline(always)]
        pub fn max(self, o: Self) -> Self {
            F32x4(f32x4_pmax(self.0, o.0))
        }
        /// Lane-wise square root.
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            F32x4(f32x4_sqrt(self.0))
        }
        /// Lane-wise absolute value.
        #[inline(always)]
        pub fn abs(self) -> Self {
            F32x4(f32x4_abs(self.0))
        }
        /// `2^-n` for lanes holding `n + ROUNDER` with `n` an integer in [-127, 126], built
        /// in the exponent field from the integer in the low bits.
        #[inline(always)]
        pub(crate) fn pow2i_neg_rounded(self) -> Self {
            let bias = i32x4_splat(127 + super::ROUNDER.to_bits() as i32);
            F32x4(i32x4_shl(i32x4_sub(bias, self.0), 23))
        }
        /// Each lane of `self` where `a < b`, else 0.
        #[inline(always)]
        pub fn keep_where_lt(self, a: Self, b: Self) -> Self {
            F32x4(v128_and(self.0, f32x4_lt(a.0, b.0)))
        }
    }

    impl core::ops::Add for F32x4 {
        type Output = F32x4;
        #[inline(always)]
        fn add(self, o: F32x4) -> F32x4 {
            F32x4(f32x4_add(self.0, o.0))
        }
    }

    impl core::ops::Sub for F32x4 {
        type Output = F32x4;
        #[inline(always)]
        fn sub(self, o: F32x4) -> F32x4 {
            F32x4(f32x4_sub(self.0, o.0))
        }
    }

    impl core::ops::Mul for F32x4 {
        type Output = F32x4;
        #[inline(always)]
        fn mul(self, o: F32x4) -> F32x4 {
            F32x4(f32x4_mul(self.0, o.0))
        }
    }

    impl core::ops::Div for F32x4 {
        type Output = F32x4;
        #[inline(always)]
        fn div(self, o: F32x4) -> F32x4 {
            F32x4(f32x4_div(self.0, o.0))
        }
    }
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
mod imp {
    /// Four f32 lanes in an array (the baseline build and native code).
    #[derive(Clone, Copy, Debug)]
    pub struct F32x4(pub(super) [f32; 4]);

    impl F32x4 {
        #[inline(always)]
        fn map2(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
            F32x4([
                f(self.0[0], o.0[0]),
                f(self.0[1], o.0[1]),
                f(self.0[2], o.0[2]),
                f(self.0[3], o.0[3]),
            ])
        }
        /// All four lanes `x`.
        #[inline(always)]
        pub fn splat(x: f32) -> Self {
            F32x4([x; 4])
        }
        /// Lanes from an array.
        #[inline(always)]
        pub fn from_array(a: [f32; 4]) -> Self {
            F32x4(a)
        }
        /// Lanes as an array.
        #[inline(always)]
        pub fn to_array(self) -> [f32; 4] {
            self.0
        }
        /// Lane-wise maximum (the first operand where either is NaN).
        #[inline(always)]
        pub fn max(self, o: Self) -> Self {
            self.map2(o, |a, b| if a < b { b } else { a })
        }
        /// Lane-wise square root.
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            F32x4(self.0.map(f32::sqrt))
        }
        /// Lane-wise absolute value.
        #[inline(always)]
        pub fn abs(self) -> Self {
            F32x4(self.0.map(f32::abs))
        }
        /// `2^-n` for lanes holding `n + ROUNDER` with `n` an integer in [-127, 126], built
        /// in the exponent field (other lanes give some float, as wasm's integer ops would:
        /// they wrap).
        #[inline(always)]
        pub(crate) fn pow2i_neg_rounded(self) -> Self {
            let bias = 127i32.wrapping_add(super::ROUNDER.to_bits() as i32);
            F32x4(self.0.map(|t| {
                f32::from_bits(bias.wrapping_sub(t.to_bits() as i32).wrapping_shl(23) as u32)
            }))
        }
        /// Each lane of `self` where `a < b`, else 0.
        #[inline(always)]
        pub fn keep_where_lt(self, a: Self, b: Self) -> Self {
            F32x4(core::array::from_fn(|k| {
                if a.0[k] < b.0[k] {
                    self.0[k]
                } else {
                    0.0
                }
            }))
        }
    }

    impl core::ops::Add for F32x4 {
        type Output = F32x4;
        #[inline(always)]
        fn add(self, o: F32x4) -> F32x4 {
            self.map2(o, |a, b| a + b)
        }
    }

    impl core::ops::Sub for F32x4 {
        type Output = F32x4;
        #[inline(always)]
        fn sub(self, o: F32x4) -> F32x4 {
            self.map2(o, |a, b| a - b)
        }
    }

    impl core::ops::Mul for F32x4 {
        type Output = F32x4;
        #[inline(always)]
        fn mul(self, o: F32x4) -> F32x4 {
            self.map2(o, |a, b| a * b)
        }
    }

    impl core::ops::Div for F32x4 {
        type Output = F32x4;
        #[inline(always)]
        fn div(self, o: F32x4) -> F32x4 {
            self.map2(o, |a, b| a / b)
        }
    }
}

pub use imp::F32x4;

/// Whether this build evaluates with wasm simd128.
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub const SIMD: bool = cfg!(all(target_arch = "wasm32", target_feature = "simd128"));

/// Whether this build also has wasm relaxed SIMD (fused multiply-adds where the processor has
/// them).
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub const RELAXED_SIMD: bool = cfg!(all(
    target_arch = "wasm32",
    target_feature = "simd128",
    target_feature = "relaxed-simd"
));

/// At and above this, `2^-x` is flushed to 0 rather than computed into the denormal range
/// (which wasm cannot flush and runs slowly): `2^-124` is about 4.7e-38, above the smallest
/// normal f32. In natural units the flush is at `exp(-86)`.
pub const EXP2_FLUSH: f32 = 124.0;

/// `1.5 * 2^23`: adding it to a float32 of magnitude below `2^22` rounds that to an integer
/// (to nearest, ties to even), which the low bits of the sum then hold.
const ROUNDER: f32 = 12_582_912.0;

impl F32x4 {
    /// `self * a + b`: one rounding in the relaxed-SIMD build where the processor fuses
    /// multiply-adds, else a multiplication and an addition.
    #[inline(always)]
    pub fn mul_add(self, a: Self, b: Self) -> Self {
        #[cfg(all(target_arch = "wasm32", target_feature = "relaxed-simd"))]
        return F32x4(core::arch::wasm32::f32x4_relaxed_madd(self.0, a.0, b.0));
        #[cfg(not(all(target_arch = "wasm32", target_feature = "relaxed-simd")))]
        return self * a + b;
    }

    /// `b - self * a`, fused like [`F32x4::mul_add`].
    #[inline(always)]
    pub fn neg_mul_add(self, a: Self, b: Self) -> Self {
        #[cfg(all(target_arch = "wasm32", target_feature = "relaxed-simd"))]
        return F32x4(core::arch::wasm32::f32x4_relaxed_nmadd(self.0, a.0, b.0));
        #[cfg(not(all(target_arch = "wasm32", target_feature = "relaxed-simd")))]
        return b - self * a;
    }

    /// `2^-x` for `x >= -127`, relative error below 2e-7 (see the tests); exactly 0 for
    /// `x >= EXP2_FLUSH`, for infinity and for NaN.
    ///
    /// `2^-x = 2^-n 2^r` with `n = round(x)` and `r = n - x` (exact in float32), `|r| <= 1/2`;
    /// `2^r` is a degree-5 polynomial fitted for the least relative error over [-1/2, 1/2]
    /// (1.8e-7 with its float32 coefficients and Horner rounding), and `2^-n` is built in the
    /// exponent field. The kernels fold `log2(e)` into their coefficients, so that this costs
    /// neither a multiplication by it nor a Cody-Waite reduction. `n` comes from adding
    /// [`ROUNDER`], whose sum also holds it as an integer: V8 compiles wasm's saturating
    /// float-to-integer conversion to several instructions, this to one addition.
    #[inline(always)]
    pub fn exp2_neg(self) -> F32x4 {
        const C: [f32; 6] = [
            1.000_000_1,
            // 0.693147: fitted, three ulps below ln 2.
            f32::from_bits(0x3f31_7215),
            0.240_221_13,
            0.055_507_135,
            0.009_675_541,
            0.001_327_647_2,
        ];
        let rounded = self + F32x4::splat(ROUNDER);
        let n = rounded - F32x4::splat(ROUNDER);
        let r = n - self;
        let s = F32x4::splat;
        let p = C[..5]
            .iter()
            .rev()
            .fold(s(C[5]), |p, &c| p.mul_add(r, s(c)));
        (p * rounded.pow2i_neg_rounded()).keep_where_lt(self, s(EXP2_FLUSH))
    }
}

/// The smaller of two numbers that are not NaN. A compare and select: Rust's `f64::min` has
/// NaN rules wasm's `f64.min` lacks, so in wasm it is a call to a library function. In the
/// simd128 builds it is a vector `pmin` (the same rule) on lane 0: V8 compiles a float
/// `select` to a branch, which the bounds' clamps and minima take in no predictable pattern.
#[inline(always)]
pub(crate) fn lesser(a: f64, b: f64) -> f64 {
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        use core::arch::wasm32::{f64x2_extract_lane, f64x2_pmin, f64x2_splat};
        f64x2_extract_lane::<0>(f64x2_pmin(f64x2_splat(a), f64x2_splat(b)))
    }
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    if b < a {
        b
    } else {
        a
    }
}

/// The larger of two numbers that are not NaN (see [`lesser`]).
#[inline(always)]
pub(crate) fn greater(a: f64, b: f64) -> f64 {
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        use core::arch::wasm32::{f64x2_extract_lane, f64x2_pmax, f64x2_splat};
        f64x2_extract_lane::<0>(f64x2_pmax(f64x2_splat(a), f64x2_splat(b)))
    }
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    if b > a {
        b
    } else {
        a
    }
}

/// `a` if `condition`, else `b`, computed without a branch (a new best comes in no pattern a
/// predictor learns).
#[inline(always)]
pub(crate) fn select(condition: bool, a: u32, b: u32) -> u32 {
    let mask = u32::from(condition).wrapping_neg();
    (a & mask) | (b & !mask)
}
