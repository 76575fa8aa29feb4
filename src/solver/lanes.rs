//! Vectors of f64 lanes for the batched DG operator (`solver::block`): one lane per element,
//! so that the square roots, divisions, interpolations and projections of several elements
//! share one instruction.
//!
//! The lanes are independent: every lane computes exactly what the scalar formula computes for
//! its element (IEEE add, sub, mul, div and sqrt are correctly rounded lane by lane, and no
//! operation is fused or reassociated), so a batched evaluation is bit-identical to the one
//! element at a time it replaces, whatever the lane type.
//!
//! [`F2`] is two lanes of `wide::f64x2` (SSE2 on baseline x86-64, NEON on aarch64, plain
//! arrays elsewhere); on x86-64, [`F4`] is four lanes of AVX, through `pulp`'s safe
//! intrinsics, for code run inside `pulp::x86::V3::vectorize` (compiled for AVX2, where the
//! processor has it: `V3::try_new`).

use std::ops::{Add, Mul, Sub};
use wide::f64x2;

/// The most lanes of any [`Lane`] type.
pub(crate) const MAX_LANES: usize = 4;

/// A vector of `N` f64 lanes. `Token` is the proof that the processor has the instructions
/// the type uses (nothing for [`F2`]); the constructors take it.
pub(crate) trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Sized
{
    type Token: Copy;
    /// Number of lanes.
    const N: usize;
    /// All `N` lane bits.
    const ALL: u32 = (1 << Self::N) - 1;
    /// Every lane `x`.
    fn splat(t: Self::Token, x: f64) -> Self;
    /// The lanes `x[..N]`.
    fn load(t: Self::Token, x: &[f64]) -> Self;
    /// The lanes as an array (entries `N..` are zero).
    fn lanes(self) -> [f64; MAX_LANES];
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
    /// Lane-wise comparisons as masks: every bit of a lane set where true (false for NaN).
    fn lt_mask(self, o: Self) -> Self;
    fn le_mask(self, o: Self) -> Self;
    fn gt_mask(self, o: Self) -> Self;
    fn eq_mask(self, o: Self) -> Self;
    /// Masks combined: `self & o`, `!self & o`.
    fn and(self, o: Self) -> Self;
    fn andnot(self, o: Self) -> Self;
    /// Lane by lane, `a` where the mask `self` is set, else `b`.
    fn select(self, a: Self, b: Self) -> Self;
    /// Bit `l` set where lane `l` of the mask `self` is set.
    fn bits(self) -> u32;
    /// The coefficients of `N` elements: lane `l` of `a[i]` is `y[off[l] + i]`, of `u[i]`
    /// `y[off[l] + NM + i]`.
    fn coefficients<const NM: usize>(
        t: Self::Token,
        y: &[f64],
        off: &[usize; MAX_LANES],
    ) -> ([Self; NM], [Self; NM]);
    /// The inverse of [`Lane::coefficients`]: writes `a` and `u` into `dy`.
    fn store<const NM: usize>(
        dy: &mut [f64],
        off: &[usize; MAX_LANES],
        a: &[Self; NM],
        u: &[Self; NM],
    );
    /// Lane `l` of the pair is `v[el[l]]`.
    fn pairs(t: Self::Token, v: &[(f64, f64)], el: &[usize; MAX_LANES]) -> (Self, Self);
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
    type Token = ();
    const N: usize = 2;

    #[inline(always)]
    fn splat(_: (), x: f64) -> Self {
        F2(f64x2::splat(x))
    }

    #[inline(always)]
    fn load(_: (), x: &[f64]) -> Self {
        F2(f64x2::new([x[0], x[1]]))
    }

    #[inline(always)]
    fn lanes(self) -> [f64; MAX_LANES] {
        let [a, b] = self.0.to_array();
        [a, b, 0.0, 0.0]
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

    #[inline(always)]
    fn lt_mask(self, o: Self) -> Self {
        F2(self.0.simd_lt(o.0))
    }

    #[inline(always)]
    fn le_mask(self, o: Self) -> Self {
        F2(self.0.simd_le(o.0))
    }

    #[inline(always)]
    fn gt_mask(self, o: Self) -> Self {
        F2(self.0.simd_gt(o.0))
    }

    #[inline(always)]
    fn eq_mask(self, o: Self) -> Self {
        F2(self.0.simd_eq(o.0))
    }

    #[inline(always)]
    fn and(self, o: Self) -> Self {
        F2(self.0 & o.0)
    }

    #[inline(always)]
    fn andnot(self, o: Self) -> Self {
        F2(!self.0 & o.0)
    }

    #[inline(always)]
    fn select(self, a: Self, b: Self) -> Self {
        F2(self.0.select(a.0, b.0))
    }

    #[inline(always)]
    fn bits(self) -> u32 {
        self.0.to_bitmask()
    }

    #[inline(always)]
    fn coefficients<const NM: usize>(
        _: (),
        y: &[f64],
        off: &[usize; MAX_LANES],
    ) -> ([Self; NM], [Self; NM]) {
        let [a0, u0] = element::<NM>(y, off[0]);
        let [a1, u1] = element::<NM>(y, off[1]);
        let mut a = [F2(f64x2::splat(0.0)); NM];
        let mut u = a;
        for i in 0..NM {
            a[i] = F2(f64x2::new([a0[i], a1[i]]));
            u[i] = F2(f64x2::new([u0[i], u1[i]]));
        }
        (a, u)
    }

    #[inline(always)]
    fn store<const NM: usize>(
        dy: &mut [f64],
        off: &[usize; MAX_LANES],
        a: &[Self; NM],
        u: &[Self; NM],
    ) {
        for l in 0..2 {
            let [da, du] = element_mut::<NM>(dy, off[l]);
            for i in 0..NM {
                da[i] = a[i].0.to_array()[l];
                du[i] = u[i].0.to_array()[l];
            }
        }
    }

    #[inline(always)]
    fn pairs(_: (), v: &[(f64, f64)], el: &[usize; MAX_LANES]) -> (Self, Self) {
        let (p, q) = (v[el[0]], v[el[1]]);
        (F2(f64x2::new([p.0, q.0])), F2(f64x2::new([p.1, q.1])))
    }
}

/// The area and velocity coefficients of the element at `o` of `y`.
#[inline(always)]
fn element<const NM: usize>(y: &[f64], o: usize) -> [&[f64; NM]; 2] {
    let (a, u) = y[o..o + 2 * NM].split_at(NM);
    [
        a.try_into().expect("NM coefficients"),
        u.try_into().expect("NM coefficients"),
    ]
}

/// [`element`], to write.
#[inline(always)]
fn element_mut<const NM: usize>(y: &mut [f64], o: usize) -> [&mut [f64; NM]; 2] {
    let (a, u) = y[o..o + 2 * NM].split_at_mut(NM);
    [
        a.try_into().expect("NM coefficients"),
        u.try_into().expect("NM coefficients"),
    ]
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx::F4;

/// Four lanes of AVX (see the module docs).
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{element, element_mut, Lane, MAX_LANES};
    use pulp::x86::V3;
    use std::arch::x86_64::{__m256d, _CMP_EQ_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ};
    use std::ops::{Add, Mul, Sub};

    /// Four lanes and the proof that the processor has AVX2.
    #[derive(Clone, Copy, Debug)]
    pub(crate) struct F4 {
        s: V3,
        v: __m256d,
    }

    impl F4 {
        #[inline(always)]
        fn with(self, v: __m256d) -> F4 {
            F4 { s: self.s, v }
        }
    }

    impl Add for F4 {
        type Output = F4;
        #[inline(always)]
        fn add(self, o: F4) -> F4 {
            self.with(self.s.avx._mm256_add_pd(self.v, o.v))
        }
    }

    impl Sub for F4 {
        type Output = F4;
        #[inline(always)]
        fn sub(self, o: F4) -> F4 {
            self.with(self.s.avx._mm256_sub_pd(self.v, o.v))
        }
    }

    impl Mul for F4 {
        type Output = F4;
        #[inline(always)]
        fn mul(self, o: F4) -> F4 {
            self.with(self.s.avx._mm256_mul_pd(self.v, o.v))
        }
    }

    impl Lane for F4 {
        type Token = V3;
        const N: usize = 4;

        #[inline(always)]
        fn splat(s: V3, x: f64) -> Self {
            F4 {
                s,
                v: s.avx._mm256_set1_pd(x),
            }
        }

        #[inline(always)]
        fn load(s: V3, x: &[f64]) -> Self {
            let x: [f64; 4] = x[..4].try_into().expect("four lanes");
            // One unaligned load (`_mm256_setr_pd` of four scalars was a call when the
            // caller was not inlined into the AVX2 context).
            F4 {
                s,
                v: pulp::bytemuck::cast(x),
            }
        }

        #[inline(always)]
        fn lanes(self) -> [f64; MAX_LANES] {
            pulp::bytemuck::cast(self.v)
        }

        #[inline(always)]
        fn div(self, d: Self) -> Self {
            self.with(self.s.avx._mm256_div_pd(self.v, d.v))
        }

        #[inline(always)]
        fn sqrt(self) -> Self {
            self.with(self.s.avx._mm256_sqrt_pd(self.v))
        }

        #[inline(always)]
        fn abs(self) -> Self {
            let sign = self.s.avx._mm256_set1_pd(-0.0);
            self.with(self.s.avx._mm256_andnot_pd(sign, self.v))
        }

        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // The operand order of F2's `maxpd`.
            self.with(self.s.avx._mm256_max_pd(self.v, o.v))
        }

        #[inline(always)]
        fn gt(self, o: Self) -> u32 {
            let avx = self.s.avx;
            avx._mm256_movemask_pd(avx._mm256_cmp_pd::<_CMP_GT_OQ>(self.v, o.v)) as u32
        }

        #[inline(always)]
        fn lt(self, o: Self) -> u32 {
            let avx = self.s.avx;
            avx._mm256_movemask_pd(avx._mm256_cmp_pd::<_CMP_LT_OQ>(self.v, o.v)) as u32
        }

        #[inline(always)]
        fn lt_mask(self, o: Self) -> Self {
            self.with(self.s.avx._mm256_cmp_pd::<_CMP_LT_OQ>(self.v, o.v))
        }

        #[inline(always)]
        fn le_mask(self, o: Self) -> Self {
            self.with(self.s.avx._mm256_cmp_pd::<_CMP_LE_OQ>(self.v, o.v))
        }

        #[inline(always)]
        fn gt_mask(self, o: Self) -> Self {
            self.with(self.s.avx._mm256_cmp_pd::<_CMP_GT_OQ>(self.v, o.v))
        }

        #[inline(always)]
        fn eq_mask(self, o: Self) -> Self {
            self.with(self.s.avx._mm256_cmp_pd::<_CMP_EQ_OQ>(self.v, o.v))
        }

        #[inline(always)]
        fn and(self, o: Self) -> Self {
            self.with(self.s.avx._mm256_and_pd(self.v, o.v))
        }

        #[inline(always)]
        fn andnot(self, o: Self) -> Self {
            self.with(self.s.avx._mm256_andnot_pd(self.v, o.v))
        }

        #[inline(always)]
        fn select(self, a: Self, b: Self) -> Self {
            self.with(self.s.avx._mm256_blendv_pd(b.v, a.v, self.v))
        }

        #[inline(always)]
        fn bits(self) -> u32 {
            self.s.avx._mm256_movemask_pd(self.v) as u32
        }

        #[inline(always)]
        fn coefficients<const NM: usize>(
            s: V3,
            y: &[f64],
            off: &[usize; MAX_LANES],
        ) -> ([Self; NM], [Self; NM]) {
            let [a0, u0] = element::<NM>(y, off[0]);
            let [a1, u1] = element::<NM>(y, off[1]);
            let [a2, u2] = element::<NM>(y, off[2]);
            let [a3, u3] = element::<NM>(y, off[3]);
            let mut a = [Self::splat(s, 0.0); NM];
            let mut u = a;
            for i in 0..NM {
                a[i].v = s.avx._mm256_setr_pd(a0[i], a1[i], a2[i], a3[i]);
                u[i].v = s.avx._mm256_setr_pd(u0[i], u1[i], u2[i], u3[i]);
            }
            (a, u)
        }

        #[inline(always)]
        fn store<const NM: usize>(
            dy: &mut [f64],
            off: &[usize; MAX_LANES],
            a: &[Self; NM],
            u: &[Self; NM],
        ) {
            let mut la = [[0.0; 4]; NM];
            let mut lu = la;
            for i in 0..NM {
                la[i] = a[i].lanes();
                lu[i] = u[i].lanes();
            }
            for l in 0..4 {
                let [da, du] = element_mut::<NM>(dy, off[l]);
                for i in 0..NM {
                    da[i] = la[i][l];
                    du[i] = lu[i][l];
                }
            }
        }

        #[inline(always)]
        fn pairs(s: V3, v: &[(f64, f64)], el: &[usize; MAX_LANES]) -> (Self, Self) {
            let (p0, p1, p2, p3) = (v[el[0]], v[el[1]], v[el[2]], v[el[3]]);
            (
                F4 {
                    s,
                    v: s.avx._mm256_setr_pd(p0.0, p1.0, p2.0, p3.0),
                },
                F4 {
                    s,
                    v: s.avx._mm256_setr_pd(p0.1, p1.1, p2.1, p3.1),
                },
            )
        }
    }
}
