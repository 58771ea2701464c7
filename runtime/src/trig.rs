//! Sine and cosine of one angle in one evaluation, by polynomials on a
//! bounded range: the kernel the generated code calls for its joint angles
//! with `delta generate --trig poly` (the math library is the default: on
//! the measured machine glibc is faster, see BENCHMARKS.md).
//!
//! # Why a bounded range is enough
//!
//! Inverse kinematics (MODEL.md section 1) returns each joint angle as an
//! `atan2`, so in (-pi, pi]; the elbow-out branch and the workspace narrow it
//! further for a real robot (the D3-1200's angles stay within about
//! [-0.6, 1.9] rad), but the kernel does not rely on that. Its polynomial
//! path covers `|x| <= 5 pi / 4` ([`SinCosKernel::limit`]): every angle the
//! IK gives, with a margin of pi/4 for angles a caller wraps differently.
//! Outside it (and for NaN) the kernel returns the libm values: correct,
//! only slower.
//!
//! # The evaluation
//!
//! 1. Reduction, shared by both functions: `k = round(x * 2/pi)` (|k| <= 3),
//!    `r = ((x - k P1) - k P2) - k P3` with `pi/2 = P1 + P2 + P3` split so
//!    that `k P1` and `k P2` are exact and `x - k P1` is exact (Sterbenz);
//!    `|r| <= pi/4`.
//! 2. `sin r = r + r^3 S(r^2)` and `cos r = 1 - r^2/2 + r^4 C(r^2)`, `S` and
//!    `C` weighted-minimax fits of the relative error on `[0, (pi/4)^2]`
//!    (Remez exchange in 60-digit arithmetic, coefficients then rounded to
//!    the format). The cosine adds back the rounding error of `1 - r^2/2`,
//!    which would otherwise cost an ulp.
//! 3. The quadrant `k mod 4` swaps the two and sets their signs, by a
//!    selection and a multiplication by +-1 (exact), so that the work, and
//!    the count of it, is the same in every quadrant.
//!
//! # Accuracy (measured by the tests in this file)
//!
//! Against a double-double reference over a dense grid of the interval, its
//! ends, points scattered off the grid and the doubles next to every
//! multiple of pi/4 in it:
//! `f64` at most `F64.max_ulp` (1.5) ulp, `f32` at most `F32.max_ulp` (2)
//! ulp, for both functions.
//!
//! ```
//! use delta_runtime::trig::{sin_cos, F64};
//! let (s, c) = sin_cos(0.405845_f64, &F64);
//! assert!((s - 0.405845_f64.sin()).abs() <= 2.0 * f64::EPSILON * s.abs());
//! assert!((c - 0.405845_f64.cos()).abs() <= 2.0 * f64::EPSILON * c.abs());
//! ```

use crate::real::Real;

/// The constants of one kernel; the generated C is written from the same
/// values, so the Rust and the C compute the same bits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SinCosKernel {
    /// The polynomial path covers `|x| <= limit` (5 pi / 4 in the format).
    pub limit: f64,
    /// `2 / pi` in the format.
    pub two_over_pi: f64,
    /// `pi / 2 = pio2[0] + pio2[1] + pio2[2]`; the first two have few enough
    /// significant bits that their products with `|k| <= 3` are exact.
    pub pio2: [f64; 3],
    /// `S`: `sin r = r + r^3 (S[0] + S[1] r^2 + ...)`.
    pub sin: &'static [f64],
    /// `C`: `cos r = 1 - r^2/2 + r^4 (C[0] + C[1] r^2 + ...)`.
    pub cos: &'static [f64],
    /// The error bound the tests assert for both functions, in ulps.
    pub max_ulp: f64,
}

/// The `f64` kernel: polynomials of degree 13 (sine) and 14 (cosine).
pub const F64: SinCosKernel = SinCosKernel {
    limit: 3.9269908169872414,
    two_over_pi: core::f64::consts::FRAC_2_PI,
    pio2: [1.5707963267341256, 6.077100506303966e-11, 2.0222662487959506e-21],
    sin: &[
        -0.1666666666666663,
        0.008333333333322118,
        -0.00019841269829589542,
        2.75573136213867e-06,
        -2.5050747762987452e-08,
        1.589623016401917e-10,
    ],
    cos: &[
        0.041666666666666595,
        -0.0013888888888873056,
        2.4801587288851694e-05,
        -2.755731417929413e-07,
        2.0875700841639375e-09,
        -1.1358536504874294e-11,
    ],
    // The largest errors the tests measured: 1.27 (sine) and 1.44 (cosine).
    max_ulp: 1.5,
};

/// The `f32` kernel: shorter polynomials (degree 7 and 8); every constant
/// is a `f32` value written exactly.
pub const F32: SinCosKernel = SinCosKernel {
    limit: 3.9269907474517822,
    two_over_pi: 0.6366197466850281,
    pio2: [1.57080078125, -4.453584551811218e-06, -8.705515752716053e-10],
    sin: &[-0.16666655242443085, 0.00833216030150652, -0.00019515282474458218],
    cos: &[0.04166664555668831, -0.0013887316454201937, 2.44331567955669e-05],
    // The largest error the tests measured: 1.49.
    max_ulp: 2.0,
};

/// `c[0] + c[1] t + c[2] t^2 + ...` by Horner's rule (`c` is never empty).
#[inline(always)]
fn horner<T: Real>(t: T, c: &[f64]) -> T {
    let (last, rest) = c.split_last().map_or((0.0, &[][..]), |(l, r)| (*l, r));
    let mut p = T::from_f64(last);
    for &ci in rest.iter().rev() {
        p = p * t + T::from_f64(ci);
    }
    p
}

/// `(sin x, cos x)` by `kernel` (use [`F64`] for `f64` and [`F32`] for
/// `f32`), libm outside `|x| <= kernel.limit`. Generic so that the counting
/// scalar measures exactly the operations the generated code performs.
#[inline(always)]
pub fn sin_cos<T: Real>(x: T, kernel: &SinCosKernel) -> (T, T) {
    let c = T::from_f64;
    // Also false for NaN, whose sine and cosine are NaN.
    if !(x.abs() <= c(kernel.limit)) {
        return (x.sin(), x.cos());
    }
    let half = if x >= T::zero() { c(0.5) } else { c(-0.5) };
    // Truncation after adding +-1/2 rounds to nearest; |x| <= limit keeps it small.
    let k = (x * c(kernel.two_over_pi) + half).to_f64() as i32;
    let kf = c(f64::from(k));
    let r = ((x - kf * c(kernel.pio2[0])) - kf * c(kernel.pio2[1])) - kf * c(kernel.pio2[2]);
    let t = r * r;
    let s = r + (r * t) * horner(t, kernel.sin);
    let hz = c(0.5) * t;
    let w = c(1.0) - hz;
    let co = w + (((c(1.0) - w) - hz) + (t * t) * horner(t, kernel.cos));
    // Quadrant k mod 4: (s, c), (c, -s), (-s, -c), (-c, s).
    let (a, b) = if k & 1 == 0 { (s, co) } else { (co, s) };
    let sign = |negative: bool| c(if negative { -1.0 } else { 1.0 });
    (a * sign(k & 2 != 0), b * sign((k + 1) & 2 != 0))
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
    /// multiple of pi/4 in the interval (where `r` is tiny, or the quadrant
    /// changes).
    fn points(limit: f64, next: impl Fn(f64, i32) -> f64) -> Vec<f64> {
        let n = 200_000;
        let mut v: Vec<f64> = (0..=n).map(|i| limit * (2.0 * i as f64 / n as f64 - 1.0)).collect();
        let phi = 0.5 * (5.0_f64.sqrt() - 1.0);
        v.extend((1..=200_000).map(|k| limit * (2.0 * (k as f64 * phi).fract() - 1.0)));
        for q in -5..=5 {
            let centre = f64::from(q) * core::f64::consts::FRAC_PI_4;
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
            let (s, c) = sin_cos(x, &F64);
            let (rs, rc) = reference(x);
            let (es, ec) = (ulps(s, rs, 52, -1022), ulps(c, rc, 52, -1022));
            assert!(es <= F64.max_ulp && ec <= F64.max_ulp, "x = {x:e}: {es} and {ec} ulp");
            worst = (worst.0.max(es), worst.1.max(ec));
        }
        // The bound is tight: a looser polynomial or reduction would show here.
        assert!(worst.1 > 1.0, "worst {worst:?}");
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
            let (s, c) = sin_cos(x, &F32);
            let (rs, rc) = reference(f64::from(x));
            let (es, ec) = (ulps(f64::from(s), rs, 23, -126), ulps(f64::from(c), rc, 23, -126));
            assert!(es <= F32.max_ulp && ec <= F32.max_ulp, "x = {x:e}: {es} and {ec} ulp");
            worst = worst.max(es).max(ec);
        }
        assert!(worst > 1.0, "worst {worst}");
    }

    #[test]
    fn outside_the_interval_the_kernel_is_libm() {
        for x in [F64.limit * (1.0 + f64::EPSILON), -4.0, 100.0, 1e300, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(sin_cos(x, &F64).0.to_bits(), x.sin().to_bits(), "{x}");
            assert_eq!(sin_cos(x, &F64).1.to_bits(), x.cos().to_bits(), "{x}");
        }
        let (s, c) = sin_cos(f64::NAN, &F64);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f32::NAN, &F32);
        assert!(s.is_nan() && c.is_nan());
        assert_eq!(sin_cos(5.0_f32, &F32), (5.0_f32.sin(), 5.0_f32.cos()));
    }

    #[test]
    fn the_constants_are_what_their_documentation_says() {
        for k in [&F64, &F32] {
            let pio2: f64 = k.pio2.iter().sum();
            assert!((pio2 - core::f64::consts::FRAC_PI_2).abs() < 1e-15);
            assert!(k.limit <= 1.25 * core::f64::consts::PI && k.limit > 3.92);
            // k * P1 and k * P2 exact for |k| <= 3: at most 33 significant bits.
            for p in &k.pio2[..2] {
                assert_eq!(p.to_bits() & ((1 << 20) - 1), 0, "{p:e} has too many bits");
            }
        }
        for v in F32.sin.iter().chain(F32.cos).chain(&F32.pio2).chain(&[F32.limit, F32.two_over_pi]) {
            assert_eq!(f64::from(*v as f32), *v, "{v:e} is not a f32 value");
        }
    }
}
