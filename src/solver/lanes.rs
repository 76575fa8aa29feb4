//! Vectors of f64 lanes for the batched DG operator (`solver::block`): one lane per element,
//! so that the square roots, divisions, interpolations and projections of several elements
//! share one instruction.
//!
//! The lanes are independent: every lane computes exactly what the scalar formula computes for
//! its element (IEEE add, sub, mul, div and sqrt are correctly rounded lane by lane, and no
//! operation is fused or reassociated), so a batched evaluation is bit-identical to the one
//! element at a time it replaces.
//!
//! [`F2`] is two lanes of `wide::f64x2` (SSE2 on baseline x86-64, NEON on aarch64, plain
//! arrays elsewhere).

use std::ops::{Add, Mul, Sub};
use wide::f64x2;

/// A vector of `N` f64 lanes.
pub(crate) trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Sized
{
    /// Number of lanes.
    const N: usize;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// The lanes `x[..N]`.
    fn load(x: &[f64]) -> Self;
    /// Lane `l` is `y[off[l] + i]` (`off` has at least `N` entries).
    fn gather(y: &[f64], off: &[usize], i: usize) -> Self;
    /// The lanes as an array of `N` values in `out[..N]`.
    fn write(self, out: &mut [f64]);
    /// Lane-wise `self / d`.
    fn div(self, d: Self) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// Lane-wise maximum of two vectors without NaN.
    fn max(self, o: Self) -> Self;
    /// Bit `l` set where lane `l` of `self` is greater than that of `o` (false for NaN).
    fn gt(self, o: Self) -> u32;
    /// Bit `l` set where lane `l` of `self` is less than that of `o` (false for NaN).
    fn lt(self, o: Self) -> u32;
    /// All `N` lane bits.
    const ALL: u32 = (1 << Self::N) - 1;
}

/// Two lanes (see the module docs).
#[derive(Clone, Copy, Debug)]
pub(crate) struct F2(f64x2);

impl Add for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, o: F2) -> F2 {
        F2(self.0 + o.0)
    }
}

impl Sub for F2 {
    type Output = F2;
    #[inline(always)]
    fn sub(self, o: F2) -> F2 {
        F2(self.0 - o.0)
    }
}

impl Mul for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, o: F2) -> F2 {
        F2(self.0 * o.0)
    }
}

impl Lane for F2 {
    const N: usize = 2;

    #[inline(always)]
    fn splat(x: f64) -> Self {
        F2(f64x2::splat(x))
    }

    #[inline(always)]
    fn load(x: &[f64]) -> Self {
        F2(f64x2::new([x[0], x[1]]))
    }

    #[inline(always)]
    fn gather(y: &[f64], off: &[usize], i: usize) -> Self {
        F2(f64x2::new([y[off[0] + i], y[off[1] + i]]))
    }

    #[inline(always)]
    fn write(self, out: &mut [f64]) {
        out[..2].copy_from_slice(&self.0.to_array());
    }

    #[inline(always)]
    fn div(self, d: Self) -> Self {
        F2(self.0 / d.0)
    }

    #[inline(always)]
    fn sqrt(self) -> Self {
        F2(self.0.sqrt())
    }

    #[inline(always)]
    fn abs(self) -> Self {
        F2(self.0.abs())
    }

    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F2(self.0.fast_max(o.0))
    }

    #[inline(always)]
    fn gt(self, o: Self) -> u32 {
        self.0.simd_gt(o.0).to_bitmask()
    }

    #[inline(always)]
    fn lt(self, o: Self) -> u32 {
        self.0.simd_lt(o.0).to_bitmask()
    }
}
