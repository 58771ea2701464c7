//! Sine and cosine of one angle in one evaluation, by a table of 161 cells
//! and two short polynomials on a bounded range: the kernel the generated
//! code calls for its joint angles with `delta generate --trig poly`, the
//! default (`--trig libm` calls the math library instead).
//!
//! # Why a bounded range is enough
//!
//! Inverse kinematics (docs/model.md section 1) returns each joint angle as an
//! `atan2`, so in (-pi, pi]; the elbow-out branch and the workspace narrow it
//! further for a real robot (the D3-1200's angles stay within about
//! [-0.6, 1.9] rad), but the kernel does not rely on that. Its table
//! path covers `|x| <= 5 pi / 4` ([`SinCosKernel::limit`]): every angle the
//! IK gives, with a margin of pi/4 for angles a caller wraps differently.
//! Outside it (and for NaN) the kernel returns the libm values: correct,
//! only slower.
//!
//! # The evaluation
//!
//! 1. Reduction, shared by both functions: `k = round(x * 64/pi)`
//!    (`|k| <= 80`, an integer conversion of `x * 64/pi +- 1/2`, clamped to
//!    the table: no rounding trick that excess precision or reassociation
//!    could break),
//!    `r = ((x - k P1) - k P2) - k P3` with `pi/64 = P1 + P2 + P3` split so
//!    that `k P1` and `k P2` are exact and `x - k P1` is exact (Sterbenz);
//!    `|r| <= pi/128`.
//! 2. `sin r = r + p` with `p = r^3 S(r^2)`, and `cos r - 1 = cm = r^2
//!    C(r^2)`: the Taylor polynomials, which on so short an interval are
//!    within a small fraction of an ulp (degree 7 and 6 in `double`, 3 and
//!    4 in `float`), each evaluated as `c0 + c1 t + c2 t^2` with the two
//!    products side by side.
//! 3. The cell of `k` ([`cells`], computed at compile time in
//!    double-double) gives `sin a` and `cos a` at `a = k pi / 64`, and
//!    `sin x = sin a + (sin a cm + cos a sin r)`, likewise the cosine.
//!    Where the result is small beside the table value (next to a zero of
//!    the sine or cosine, where the two terms nearly cancel), the product
//!    `cos a r` would round at the result's own scale: so `cos a` is split
//!    into its nearest integer `u` and the rest, `u r` is exact, and only
//!    `rest * r` and `cos a p`, both small, round. The terms that are ready
//!    last (`cm`, `p`) are summed first, among the small ones, so that the
//!    two sums at the result's scale come at the end.
//!
//! The work is the same in every cell: no branch but the range test.
//!
//! [`pair`] runs the kernel on two angles at once (on x86_64 in the lanes
//! of an SSE2 register), with the same bits as two calls of [`sin_cos`].
//!
//! # Accuracy (measured by the tests in this file)
//!
//! Against a double-double reference over a dense grid of the interval, its
//! ends, points scattered off the grid, and the doubles next to every
//! multiple of pi/128 in it (the cells' centres and edges):
//! `f64` at most `F64.max_ulp` ulp, `f32` at most `F32.max_ulp` ulp, for
//! both functions.
//!
//! ```
//! use delta_runtime::trig::{sin_cos, F64};
//! let (s, c) = sin_cos(0.405845_f64, &F64, &delta_runtime::trig::cells::F64);
//! assert!((s - 0.405845_f64.sin()).abs() <= 2.0 * f64::EPSILON * s.abs());
//! assert!((c - 0.405845_f64.cos()).abs() <= 2.0 * f64::EPSILON * c.abs());
//! ```

use crate::real::Real;

pub mod cells;
pub mod pair;

use cells::Cell;

/// The constants of one kernel besides its table; the generated C is written
/// from the same values, so the Rust and the C compute the same bits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SinCosKernel {
    /// The table path covers `|x| <= limit` (5 pi / 4 in the format).
    pub limit: f64,
    /// `64 / pi` in the format.
    pub cells_per_radian: f64,
    /// `pi / 64 = step[0] + step[1] + step[2]`; the first two have few
    /// enough significant bits that their products with `|k| <= 80` are
    /// exact.
    pub step: [f64; 3],
    /// `S`: `sin r = r + r^3 (S[0] + S[1] r^2 + ...)`.
    pub sin: &'static [f64],
    /// `C`: `cos r = 1 + r^2 (C[0] + C[1] r^2 + ...)`.
    pub cos: &'static [f64],
    /// The error bound the tests assert for both functions, in ulps.
    pub max_ulp: f64,
}

/// The `f64` kernel: Taylor polynomials of degree 7 (sine) and 6 (cosine).
pub const F64: SinCosKernel = SinCosKernel {
    limit: 3.9269908169872414,
    cells_per_radian: 20.371832715762604,
    step: [0.04908738521234213, -1.6079098750828183e-15, 9.074549918685502e-30],
    sin: &[-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0],
    cos: &[-0.5, 1.0 / 24.0, -1.0 / 720.0],
    // The largest errors the tests measured: 0.97 (sine) and 0.96 (cosine);
    // the bound leaves room for points between theirs.
    max_ulp: 1.25,
};

/// The `f32` kernel: degree 3 and 4; every constant is a `f32` value
/// written exactly.
pub const F32: SinCosKernel = SinCosKernel {
    limit: 3.9269907474517822,
    cells_per_radian: 20.3718318939209,
    step: [0.0490875244140625, -1.391999830957502e-07, -1.738884860755241e-12],
    sin: &[-0.1666666716337204],
    cos: &[-0.5, 0.0416666679084301],
    // The largest error the tests measured: 1.00.
    max_ulp: 1.25,
};

/// `c[0] + c[1] t + c[2] t^2 + ...`: up to three coefficients with the two
/// products side by side (Estrin's scheme, `t2 = t^2`), which is shorter in
/// latency than Horner's rule; longer lists by Horner's rule.
#[inline(always)]
fn poly<T: Real>(t: T, t2: T, c: &[f64]) -> T {
    let k = T::from_f64;
    match *c {
        [] => T::zero(),
        [a] => k(a),
        [a, b] => k(a) + k(b) * t,
        [a, b, d] => (k(a) + k(b) * t) + k(d) * t2,
        _ => c.iter().rev().fold(T::zero(), |p, &ci| p * t + k(ci)),
    }
}

/// `(sin x, cos x)` by `kernel` and its table `cells` (use [`F64`] with
/// [`cells::F64`] for `f64`, [`F32`] with [`cells::F32`] for `f32`), libm
/// outside `|x| <= kernel.limit`. Generic so that the counting scalar
/// measures exactly the operations the generated code performs.
#[inline(always)]
pub fn sin_cos<T: Real>(x: T, kernel: &SinCosKernel, cells: &[Cell<T>; cells::COUNT]) -> (T, T) {
    let c = T::from_f64;
    // Also false for NaN, whose sine and cosine are NaN.
    if !(x.abs() <= c(kernel.limit)) {
        return (x.sin(), x.cos());
    }
    // k = round(x / step) by an integer conversion (truncation) of
    // y +- 1/2: exact in any precision the compiler evaluates y in, and
    // with no sum that reassociation could fold away. |x| <= limit keeps
    // |k| <= HALF; the clamp makes the index provably in range.
    let y = x * c(kernel.cells_per_radian);
    let half = if y < T::zero() { c(-0.5) } else { c(0.5) };
    let k = ((y + half).to_f64() as i32).clamp(-cells::HALF, cells::HALF);
    let kf = c(f64::from(k));
    let i = (k + cells::HALF) as usize;
    let e = &cells[i];
    let r = ((x - kf * c(kernel.step[0])) - kf * c(kernel.step[1])) - kf * c(kernel.step[2]);
    let t = r * r;
    let t2 = if kernel.sin.len() > 2 || kernel.cos.len() > 2 { t * t } else { T::zero() };
    // sin r = r + p and cos r = 1 + cm.
    let p = (r * t) * poly(t, t2, kernel.sin);
    let cm = t * poly(t, t2, kernel.cos);
    // sin x = sin a cos r + cos a sin r with cos a sin r = (cos_unit +
    // cos_rest) r + cos a p: cos_unit r is exact, and the terms that are
    // ready last (cm, p) are summed first, among the small ones.
    let s = e.sin + (e.cos_unit * r + ((e.sin_lo + e.cos_rest * r) + (e.sin * cm + e.cos * p)));
    let co = e.cos + ((e.cos_lo - e.sin_rest * r) + (e.cos * cm - e.sin * p) - e.sin_unit * r);
    (s, co)
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    /// A double-double `hi + lo`.
    #[derive(Clone, Copy, Debug)]
    struct Dd(f64, f64);

    impl Dd {
        fn two_sum(a: f64, b: f64) -> Dd {
            let s = a + b;
            let bb = s - a;
            Dd(s, (a - (s - bb)) + (b - bb))
        }
        fn add(self, b: Dd) -> Dd {
            let s = Dd::two_sum(self.0, b.0);
            Dd::two_sum(s.0, s.1 + self.1 + b.1)
        }
        fn mul(self, b: Dd) -> Dd {
            let p = self.0 * b.0;
            let e = self.0.mul_add(b.0, -p);
            Dd::two_sum(p, e + self.0 * b.1 + self.1 * b.0)
        }
        /// `self / d`, `d` a double.
        fn div(self, d: f64) -> Dd {
            let q = self.0 / d;
            let rem = self.add(Dd(q, 0.0).mul(Dd(-d, 0.0)));
            Dd::two_sum(q, (rem.0 + rem.1) / d)
        }
    }

    /// pi/2 to about 160 bits, as three doubles.
    const PIO2: [f64; 3] = [core::f64::consts::FRAC_PI_2, 6.123233995736766e-17, -1.4973849048591698e-33];

    /// `(sin x, cos x)` to about 100 bits: an exact reduction by the
    /// three-part pi/2, then the Taylor series in double-double.
    fn reference(x: f64) -> (Dd, Dd) {
        let k = (x / PIO2[0]).round();
        let mut r = Dd(x, 0.0);
        for p in PIO2 {
            r = r.add(Dd(p, 0.0).mul(Dd(-k, 0.0)));
        }
        let r2 = r.mul(r);
        let (mut s, mut c) = (Dd(0.0, 0.0), Dd(0.0, 0.0));
        let (mut ts, mut tc) = (r, Dd(1.0, 0.0));
        for n in 0..30 {
            s = s.add(ts);
            c = c.add(tc);
            let m = (2 * n + 2) as f64;
            ts = ts.mul(r2).div(-m * (m + 1.0));
            tc = tc.mul(r2).div(-(m - 1.0) * m);
        }
        let neg = |v: Dd| Dd(-v.0, -v.1);
        match (k as i64).rem_euclid(4) {
            0 => (s, c),
            1 => (c, neg(s)),
            2 => (neg(s), neg(c)),
            _ => (neg(c), s),
        }
    }

    /// `|got - exact|` in units of the last place of a format with
    /// `mantissa` fraction bits (52 or 23) at `exact`.
    fn ulps(got: f64, exact: Dd, mantissa: i32, min_exponent: i32) -> f64 {
        let err = ((got - exact.0) - exact.1).abs();
        let e = exact.0.abs().log2().floor().max(f64::from(min_exponent));
        if err == 0.0 {
            0.0
        } else {
            err / (e - f64::from(mantissa)).exp2()
        }
    }

    /// The test points: a dense grid with both ends, scattered points off
    /// the grid (the golden-ratio sequence, which fills the interval evenly
    /// without repeating the grid's spacing), and the values next to every
    /// multiple of pi/128 in the interval: the cells' centres, where `r` is
    /// tiny, and their edges, where the cell changes and the result is
    /// smallest beside the table value next to a zero.
    fn points(limit: f64, next: impl Fn(f64, i32) -> f64) -> Vec<f64> {
        let n = 200_000;
        let mut v: Vec<f64> = (0..=n).map(|i| limit * (2.0 * i as f64 / n as f64 - 1.0)).collect();
        let phi = 0.5 * (5.0_f64.sqrt() - 1.0);
        v.extend((1..=200_000).map(|k| limit * (2.0 * (k as f64 * phi).fract() - 1.0)));
        for q in -160..=160 {
            let centre = f64::from(q) * core::f64::consts::PI / 128.0;
            for d in -64..=64 {
                v.push(next(centre, d));
            }
        }
        v.extend([0.0, -0.0, 1e-300, -1e-300, 1e-8, limit, -limit]);
        v.retain(|x| x.abs() <= limit);
        v
    }

    /// `x` moved by `d` units in the last place of f64.
    fn next_f64(x: f64, d: i32) -> f64 {
        let ulp = if x == 0.0 { f64::MIN_POSITIVE } else { 2f64.powi(x.abs().log2().floor() as i32 - 52) };
        x + f64::from(d) * ulp
    }

    #[test]
    fn the_f64_kernel_is_within_its_ulp_bound_over_the_interval() {
        let mut worst = (0.0_f64, 0.0_f64);
        for x in points(F64.limit, next_f64) {
            let (s, c) = sin_cos(x, &F64, &cells::F64);
            let (rs, rc) = reference(x);
            let (es, ec) = (ulps(s, rs, 52, -1022), ulps(c, rc, 52, -1022));
            assert!(es <= F64.max_ulp && ec <= F64.max_ulp, "x = {x:e}: {es} and {ec} ulp");
            worst = (worst.0.max(es), worst.1.max(ec));
        }
        println!("f64 kernel: worst {worst:?} ulp (sine, cosine)");
        // The bound is tight: a looser polynomial, reduction or split would show here.
        assert!(worst.0 > 0.9 && worst.1 > 0.9, "worst {worst:?}");
    }

    #[test]
    fn the_f32_kernel_is_within_its_ulp_bound_over_the_interval() {
        let next_f32 = |x: f64, d: i32| {
            let x = x as f32;
            let ulp = if x == 0.0 { f32::MIN_POSITIVE } else { 2f32.powi(x.abs().log2().floor() as i32 - 23) };
            f64::from(x + d as f32 * ulp)
        };
        let mut worst = 0.0_f64;
        for x in points(F32.limit, next_f32) {
            let x = x as f32;
            let (s, c) = sin_cos(x, &F32, &cells::F32);
            let (rs, rc) = reference(f64::from(x));
            let (es, ec) = (ulps(f64::from(s), rs, 23, -126), ulps(f64::from(c), rc, 23, -126));
            assert!(es <= F32.max_ulp && ec <= F32.max_ulp, "x = {x:e}: {es} and {ec} ulp");
            worst = worst.max(es).max(ec);
        }
        println!("f32 kernel: worst {worst} ulp");
        assert!(worst > 0.9, "worst {worst}");
    }

    #[test]
    fn outside_the_interval_the_kernel_is_libm() {
        for x in [F64.limit * (1.0 + f64::EPSILON), -4.0, 100.0, 1e300, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x, &F64, &cells::F64);
            assert_eq!((s.to_bits(), c.to_bits()), (x.sin().to_bits(), x.cos().to_bits()), "{x}");
        }
        let (s, c) = sin_cos(f64::NAN, &F64, &cells::F64);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f32::NAN, &F32, &cells::F32);
        assert!(s.is_nan() && c.is_nan());
        assert_eq!(sin_cos(5.0_f32, &F32, &cells::F32), (5.0_f32.sin(), 5.0_f32.cos()));
    }

    #[test]
    fn the_constants_are_what_their_documentation_says() {
        for (k, bits) in [(&F64, 44), (&F32, 16)] {
            let step: f64 = k.step.iter().sum();
            assert!((step - core::f64::consts::PI / 64.0).abs() < 1e-17);
            assert!((k.cells_per_radian - 64.0 / core::f64::consts::PI).abs() < 1e-5);
            assert!(k.limit <= 1.25 * core::f64::consts::PI && k.limit > 3.92);
            // The largest k the range allows has a cell.
            assert!(k.limit * k.cells_per_radian + 0.5 < f64::from(cells::HALF + 1));
            // k P1 and k P2 exact for |k| <= 80 (7 bits): at most `bits` significant bits.
            let mantissa = if bits == 44 { 52 } else { 23 };
            for p in &k.step[..2] {
                let m = if bits == 44 {
                    p.to_bits() & ((1 << 52) - 1)
                } else {
                    u64::from((*p as f32).to_bits() & ((1 << 23) - 1))
                };
                assert_eq!(m & ((1 << (mantissa - bits + 1)) - 1), 0, "{p:e} has too many bits");
            }
        }
        for v in F32.sin.iter().chain(F32.cos).chain(&F32.step).chain(&[F32.limit, F32.cells_per_radian]) {
            assert_eq!(f64::from(*v as f32), *v, "{v:e} is not a f32 value");
        }
    }
}
