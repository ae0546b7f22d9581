//! A four-lane f32 vector, `F32x4`: wasm simd128 where the build has it, a plain array
//! elsewhere. The kernels are written once against it, so native tests and benches run the
//! same algorithm as the browser.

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
        /// Lane-wise minimum.
        #[inline(always)]
        pub fn min(self, o: Self) -> Self {
            F32x4(f32x4_pmin(self.0, o.0))
        }
        /// Round to the nearest integer, ties to even.
        #[inline(always)]
        pub fn round(self) -> Self {
            F32x4(f32x4_nearest(self.0))
        }
        /// `2^n` for lanes holding integers in [-126, 127], built in the exponent field.
        #[inline(always)]
        pub fn pow2i(self) -> Self {
            let n = i32x4_trunc_sat_f32x4(self.0);
            F32x4(i32x4_shl(i32x4_add(n, i32x4_splat(127)), 23))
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
        /// Lane-wise minimum.
        #[inline(always)]
        pub fn min(self, o: Self) -> Self {
            self.map2(o, |a, b| if b < a { b } else { a })
        }
        /// Round to the nearest integer, ties to even.
        #[inline(always)]
        pub fn round(self) -> Self {
            F32x4(self.0.map(f32::round_ties_even))
        }
        /// `2^n` for lanes holding integers in [-126, 127], built in the exponent field.
        #[inline(always)]
        pub fn pow2i(self) -> Self {
            F32x4(
                self.0
                    .map(|n| f32::from_bits(((n as i32 + 127) as u32) << 23)),
            )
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
}

pub use imp::F32x4;

/// Whether this build evaluates with wasm simd128.
pub const SIMD: bool = cfg!(all(target_arch = "wasm32", target_feature = "simd128"));

/// Below this, `exp(-x)` is flushed to 0 rather than computed into the denormal range (which
/// wasm cannot flush and runs slowly): `exp(-86)` is about 4.4e-38, above the smallest
/// normal f32.
pub const EXP_FLUSH: f32 = 86.0;

impl F32x4 {
    /// `exp(-x)` for `x >= -87`, relative error below 2e-7 (see the tests); exactly 0 for
    /// `x >= EXP_FLUSH` or NaN.
    ///
    /// `exp(-x) = 2^-n e^-r` with `n = round(x log2(e))` and `r = x - n ln 2` (Cody-Waite: ln 2
    /// split into a 16-bit head, so `n * head` and the subtraction are exact), `|r| <= ln2 / 2`;
    /// `e^-r` is its Taylor polynomial of degree 7 (truncation error below
    /// `(ln2 / 2)^8 / 8! = 5e-9`; the rest is float32 rounding), and `2^-n` is built in the exponent field.
    #[inline(always)]
    pub fn exp_neg(self) -> F32x4 {
        const LOG2E: f32 = core::f32::consts::LOG2_E;
        // 0.693145751953125: ln 2 to 16 bits.
        const LN2_HEAD: f32 = f32::from_bits(0x3f31_7200);
        const LN2_TAIL: f32 = 1.428_606_8e-6;
        const C: [f32; 8] = [
            1.0,
            -1.0,
            0.5,
            -1.0 / 6.0,
            1.0 / 24.0,
            -1.0 / 120.0,
            1.0 / 720.0,
            -1.0 / 5040.0,
        ];
        let x = self.max(F32x4::splat(-87.0)).min(F32x4::splat(EXP_FLUSH));
        let n = (x * F32x4::splat(LOG2E)).round();
        let r = (x - n * F32x4::splat(LN2_HEAD)) - n * F32x4::splat(LN2_TAIL);
        let mut p = F32x4::splat(C[7]);
        for &c in C[..7].iter().rev() {
            p = p * r + F32x4::splat(c);
        }
        let n = F32x4::splat(0.0) - n;
        (p * n.pow2i()).keep_where_lt(self, F32x4::splat(EXP_FLUSH))
    }
}
