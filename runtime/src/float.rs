//! [`Real`] for `f64` and `f32`: the elementary functions through `std` (the
//! platform's libm) or, without it, the `libm` crate; and `sin_cos_poly` by
//! the polynomial kernel of [`crate::trig`]. Apart from the trait so that the
//! trait does not depend on the kernel, which is generic over it (the
//! counting scalar runs the same kernel).

use crate::real::Real;

macro_rules! impl_real {
    ($t:ident, $kernel:ident, $sin:ident, $cos:ident, $sqrt:ident, $asin:ident, $acos:ident, $atan2:ident, $fabs:ident $(, pair = $pair:ident)?) => {
        impl Real for $t {
            #[inline(always)]
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn sin(self) -> Self {
                #[cfg(feature = "std")]
                return $t::sin(self);
                #[cfg(not(feature = "std"))]
                return libm::$sin(self);
            }
            #[inline(always)]
            fn cos(self) -> Self {
                #[cfg(feature = "std")]
                return $t::cos(self);
                #[cfg(not(feature = "std"))]
                return libm::$cos(self);
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                #[cfg(feature = "std")]
                return $t::sqrt(self);
                #[cfg(not(feature = "std"))]
                return libm::$sqrt(self);
            }
            #[inline(always)]
            fn asin(self) -> Self {
                #[cfg(feature = "std")]
                return $t::asin(self);
                #[cfg(not(feature = "std"))]
                return libm::$asin(self);
            }
            #[inline(always)]
            fn acos(self) -> Self {
                #[cfg(feature = "std")]
                return $t::acos(self);
                #[cfg(not(feature = "std"))]
                return libm::$acos(self);
            }
            #[inline(always)]
            fn atan2(self, x: Self) -> Self {
                #[cfg(feature = "std")]
                return $t::atan2(self, x);
                #[cfg(not(feature = "std"))]
                return libm::$atan2(self, x);
            }
            #[inline(always)]
            fn abs(self) -> Self {
                libm::$fabs(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                $t::is_finite(self)
            }
            #[inline(always)]
            fn epsilon() -> Self {
                $t::EPSILON
            }
            #[inline(always)]
            fn sin_cos_poly(self) -> (Self, Self) {
                crate::trig::sin_cos(self, &crate::trig::$kernel, &crate::trig::cells::$kernel)
            }
            $(
            #[inline(always)]
            fn sin_cos_poly_pair(a: Self, b: Self) -> [(Self, Self); 2] {
                crate::trig::pair::$pair(a, b)
            }
            )?
        }
    };
}

impl_real!(f64, F64, sin, cos, sqrt, asin, acos, atan2, fabs, pair = pair_f64);
// The f32 kernel's polynomials are shorter than the lanes' code expects: the
// trait's default, two calls of the kernel.
impl_real!(f32, F32, sinf, cosf, sqrtf, asinf, acosf, atan2f, fabsf);

#[cfg(test)]
mod tests {
    use crate::real::Real;

    #[test]
    fn f32_and_f64_agree_on_elementary_functions() {
        for &v in &[0.3_f64, -0.7, 0.95] {
            assert!((Real::sin(v) - Real::sin(v as f32).to_f64()).abs() < 1e-6);
            assert!((Real::asin(v) - Real::asin(v as f32).to_f64()).abs() < 1e-6);
            assert!((Real::atan2(v, -0.5) - Real::atan2(v as f32, -0.5).to_f64()).abs() < 1e-6);
        }
        assert!(!Real::is_finite(f64::NAN));
        assert_eq!(Real::abs(-2.0_f64), 2.0);
    }

    #[test]
    fn the_sign_is_plus_zero_at_rest_and_for_nan_and_plus_or_minus_one_elsewhere() {
        // (value, its sign): what the trait's if chain gives, as values.
        let cases = [
            (1.0, 1.0),
            (-1.0, -1.0),
            (0.0, 0.0),
            (-0.0, 0.0),
            (5e-324, 1.0),
            (-5e-324, -1.0),
            (1e-40, 1.0),
            (-1e-40, -1.0),
            (1e300, 1.0),
            (-1e300, -1.0),
            (f64::INFINITY, 1.0),
            (f64::NEG_INFINITY, -1.0),
            (f64::NAN, 0.0),
        ];
        for (v, want) in cases {
            assert_eq!(Real::sign(v).to_bits(), f64::to_bits(want), "f64 sign({v:e})");
            // In f32, 5e-324 rounds to zero and 1e300 to infinity.
            let w = v as f32;
            let want32: f32 = if w == 0.0 || w.is_nan() { 0.0 } else { want as f32 };
            assert_eq!(Real::sign(w).to_bits(), want32.to_bits(), "f32 sign({w:e})");
        }
    }
}
