//! Two angles through the `f64` kernel at once: on x86_64 in the two lanes
//! of an SSE2 register (part of every x86_64 processor), elsewhere one after
//! the other.
//!
//! Each lane performs the operations of [`super::sin_cos`] in the same order,
//! and a lane of `mulpd`, `addpd` or `subpd` rounds as `mulsd`, `addsd` or
//! `subsd` does, so the results are the same bits as two calls of the scalar
//! kernel (a test holds them to that). What changes is the work: one
//! reduction, two polynomials and one combination for both angles, where two
//! calls do each twice. The generated code calls it for the first two of a
//! model's three joint angles ([`crate::Real::sin_cos_poly_pair`]).

use super::cells::{Cell, COUNT};
use super::{sin_cos, SinCosKernel};

/// `[(sin a, cos a), (sin b, cos b)]` by `kernel` and its table `cells`, the
/// same bits as [`sin_cos`] on each angle.
#[inline(always)]
pub fn sin_cos_pair(a: f64, b: f64, kernel: &SinCosKernel, cells: &[Cell<f64>; COUNT]) -> [(f64, f64); 2] {
    #[cfg(target_arch = "x86_64")]
    if kernel.sin.len() == 3 && kernel.cos.len() == 3 {
        // SAFETY: SSE2 is part of the x86_64 baseline, so the intrinsics
        // exist on every processor this code is compiled for.
        if let Some(pair) = unsafe { sse2::sin_cos_pair(a, b, kernel, cells) } {
            return pair;
        }
    }
    [sin_cos(a, kernel, cells), sin_cos(b, kernel, cells)]
}

/// [`sin_cos_pair`] with the `f64` kernel and table: [`crate::Real::sin_cos_poly_pair`] for `f64`.
#[inline(always)]
pub fn pair_f64(a: f64, b: f64) -> [(f64, f64); 2] {
    sin_cos_pair(a, b, &super::F64, &super::cells::F64)
}

#[cfg(target_arch = "x86_64")]
mod sse2 {
    use super::{Cell, SinCosKernel, COUNT};
    use crate::trig::cells::HALF;
    use core::arch::x86_64::*;

    /// The kernel on both lanes, or `None` when an angle is outside the
    /// table's range (or NaN): the caller then takes the scalar path, which
    /// calls libm for it. Requires three coefficients in each polynomial.
    #[inline(always)]
    pub(super) unsafe fn sin_cos_pair(
        a: f64,
        b: f64,
        k: &SinCosKernel,
        cells: &[Cell<f64>; COUNT],
    ) -> Option<[(f64, f64); 2]> {
        let c = |v: f64| _mm_set1_pd(v);
        let x = _mm_set_pd(b, a);
        // |x| <= limit in both lanes (false for NaN).
        let ax = _mm_andnot_pd(c(-0.0), x);
        if _mm_movemask_pd(_mm_cmple_pd(ax, c(k.limit))) != 3 {
            return None;
        }
        // k = trunc(y +- 1/2) with the sign of y, as super::sin_cos: the
        // half takes y's sign bit (a y of -0 gives -1/2, which truncates to
        // 0 as +1/2 does). |x| <= limit keeps |k| <= HALF.
        let y = _mm_mul_pd(x, c(k.cells_per_radian));
        let half = _mm_or_pd(_mm_and_pd(y, c(-0.0)), c(0.5));
        let ki = _mm_cvttpd_epi32(_mm_add_pd(y, half));
        let kf = _mm_cvtepi32_pd(ki);
        let index = |v: i32| (v + HALF).clamp(0, 2 * HALF) as usize;
        let (ea, eb) =
            (&cells[index(_mm_cvtsi128_si32(ki))], &cells[index(_mm_cvtsi128_si32(_mm_shuffle_epi32(ki, 1)))]);
        // One field of both cells: a in the low lane, b in the high one.
        let field = |f: fn(&Cell<f64>) -> &f64| _mm_loadh_pd(_mm_load_sd(f(ea)), f(eb));
        let (mul, add, sub) = (|p, q| _mm_mul_pd(p, q), |p, q| _mm_add_pd(p, q), |p, q| _mm_sub_pd(p, q));
        let r = sub(sub(sub(x, mul(kf, c(k.step[0]))), mul(kf, c(k.step[1]))), mul(kf, c(k.step[2])));
        let t = mul(r, r);
        let t2 = mul(t, t);
        let poly = |q: &[f64]| add(add(c(q[0]), mul(c(q[1]), t)), mul(c(q[2]), t2));
        let p = mul(mul(r, t), poly(k.sin));
        let cm = mul(t, poly(k.cos));
        let (sin, sin_lo, cos, cos_lo) =
            (field(|e| &e.sin), field(|e| &e.sin_lo), field(|e| &e.cos), field(|e| &e.cos_lo));
        let (cos_unit, cos_rest) = (field(|e| &e.cos_unit), field(|e| &e.cos_rest));
        let (sin_unit, sin_rest) = (field(|e| &e.sin_unit), field(|e| &e.sin_rest));
        // The association of super::sin_cos, term for term.
        let s = add(sin, add(mul(cos_unit, r), add(add(sin_lo, mul(cos_rest, r)), add(mul(sin, cm), mul(cos, p)))));
        let co = add(cos, sub(add(sub(cos_lo, mul(sin_rest, r)), sub(mul(cos, cm), mul(sin, p))), mul(sin_unit, r)));
        let lane = |v: __m128d| (_mm_cvtsd_f64(v), _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)));
        let ((sa, sb), (ca, cb)) = (lane(s), lane(co));
        Some([(sa, ca), (sb, cb)])
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use crate::trig::{cells, F64};

    #[test]
    fn the_pair_is_the_scalar_kernel_bit_for_bit() {
        let phi = 0.5 * (5.0_f64.sqrt() - 1.0);
        let mut xs: Vec<f64> = (0..100_000).map(|i| F64.limit * (2.0 * (i as f64 * phi).fract() - 1.0)).collect();
        // Beyond the table, NaN and infinities: the scalar path, libm.
        xs.extend([F64.limit, -F64.limit, 0.0, -0.0, 1e-300, 4.0, -100.0, f64::NAN, f64::INFINITY]);
        for w in xs.windows(2) {
            let [pa, pb] = sin_cos_pair(w[0], w[1], &F64, &cells::F64);
            for (x, (s, c)) in [(w[0], pa), (w[1], pb)] {
                let (ws, wc) = sin_cos(x, &F64, &cells::F64);
                assert_eq!((s.to_bits(), c.to_bits()), (ws.to_bits(), wc.to_bits()), "x = {x:e}");
            }
        }
    }
}
