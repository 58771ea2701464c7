//! The scalar trait every model is generic over.
//!
//! `Real` is implemented for `f64` and `f32` (in the private module `float`,
//! which stands on this trait and on the polynomial kernel of
//! [`crate::trig`]), and by the counting scalar `count::Counted` (with the
//! `std` feature, so not linked here), so that the hand-derived runtime and the
//! generated code are evaluated, and counted, by the same instrument.
//! Elementary functions go through `std` when it is available (the
//! platform's libm, as a C controller would use) and through the `libm` crate
//! otherwise.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real scalar: the arithmetic and elementary functions the models use.
///
/// Constants enter through [`Real::from_f64`], which is free: a compiler folds
/// it, and the counting scalar does not count it.
pub trait Real:
    Copy
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The scalar nearest to `v` (a constant, not an operation).
    fn from_f64(v: f64) -> Self;
    /// The value as `f64`, for reporting and tolerances.
    fn to_f64(self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Arc sine, in [-pi/2, pi/2].
    fn asin(self) -> Self;
    /// Arc cosine, in [0, pi].
    fn acos(self) -> Self;
    /// Four-quadrant arc tangent of `self / x`.
    fn atan2(self, x: Self) -> Self;
    /// Absolute value (a sign operation, not counted as arithmetic).
    fn abs(self) -> Self;
    /// Whether the value is neither infinite nor NaN.
    fn is_finite(self) -> bool;
    /// Machine epsilon of the underlying floating-point format.
    fn epsilon() -> Self;

    /// `(sin self, cos self)` in one evaluation: for `f64` and `f32` the
    /// bounded-range table kernel of [`crate::trig`] (within 1.25 ulp,
    /// libm outside `|x| <= 5 pi / 4`); by default the two libm functions,
    /// so that the counting scalar counts one sine and one cosine as the
    /// paper's Table 6 does. The generated code calls it with `--trig poly`
    /// (the default).
    #[inline(always)]
    fn sin_cos_poly(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }

    /// [`Real::sin_cos_poly`] of two angles, `[(sin a, cos a), (sin b, cos
    /// b)]`: the same values, and for `f64` on x86_64 both angles at once in
    /// the lanes of one SSE2 register ([`crate::trig::pair`]). By default
    /// the two calls, so that every other scalar (the counting one among
    /// them) sees exactly the work of two angles.
    #[inline(always)]
    fn sin_cos_poly_pair(a: Self, b: Self) -> [(Self, Self); 2] {
        [a.sin_cos_poly(), b.sin_cos_poly()]
    }

    /// The sign: one for positive values, minus one for negative ones, zero
    /// for zero (either sign) and NaN. The direction of Coulomb friction,
    /// `fc sign(thd)`, which is zero at rest.
    #[inline(always)]
    fn sign(self) -> Self {
        let zero = Self::zero();
        if self > zero {
            Self::one()
        } else if self < zero {
            -Self::one()
        } else {
            zero
        }
    }

    /// Zero.
    #[inline(always)]
    fn zero() -> Self {
        Self::from_f64(0.0)
    }
    /// One.
    #[inline(always)]
    fn one() -> Self {
        Self::from_f64(1.0)
    }
}

/// Whether every entry of `v` is finite.
#[inline]
pub fn all_finite<T: Real>(v: &[T]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The largest magnitude an input may have, in SI units (m, rad, s, N,
/// N m): beyond it, as for NaN and the infinities, every entry point of the
/// generated code and of the hand-derived runtime returns
/// [`crate::Error::InvalidInput`] before any arithmetic. A billion metres,
/// radians per second or newton metres is far beyond any delta robot (the
/// rates near a singular pose stay well below it), and keeps the products
/// the dynamics form from inputs (at most the fourth power of a position,
/// the square of a rate over a guarded pivot) from overflow in `float` as
/// in `double`; the two implementations then refuse the same rows.
pub const INPUT_BOUND: f64 = 1.0e9;

/// Whether every entry of `v` is a number of magnitude at most
/// [`INPUT_BOUND`] (a NaN fails the comparison).
#[inline]
pub fn all_bounded<T: Real>(v: &[T]) -> bool {
    let bound = T::from_f64(INPUT_BOUND);
    v.iter().all(|x| x.abs() <= bound)
}
