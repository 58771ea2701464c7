//! The C of the bounded-range sine and cosine kernel (`--trig poly`):
//! `delta_sincos` and its one-sided forms in `delta_common.h`, written from
//! the constants of `delta_runtime::trig` so that the C computes, operation
//! for operation, what the Rust computes.

use super::Float;
use delta_runtime::trig::{SinCosKernel, F32, F64};

/// `c[0] + t * (c[1] + t * (...))`, the nesting the Rust's Horner loop
/// evaluates (same operations, same order).
fn horner(lit: &dyn Fn(f64) -> Result<String, String>, c: &[f64]) -> Result<String, String> {
    let (last, rest) = c.split_last().ok_or("an empty polynomial")?;
    let mut text = lit(*last)?;
    for ci in rest.iter().rev() {
        text = format!("{} + t * ({text})", lit(*ci)?);
    }
    Ok(text)
}

/// The kernel's functions, for a build of `float` whose literals `lit` and
/// math-library names `func` (`sin`, or `sinf`) write.
pub fn kernel(
    float: Float,
    lit: &dyn Fn(f64) -> Result<String, String>,
    func: &dyn Fn(&str) -> String,
) -> Result<String, String> {
    let k: &SinCosKernel = match float {
        Float::F64 => &F64,
        Float::F32 => &F32,
    };
    let bound = k.max_ulp;
    let (fabs, sin, cos) = (func("fabs"), func("sin"), func("cos"));
    let (half, one) = (lit(0.5)?, lit(1.0)?);
    let (neg_half, neg_one) = (lit(-0.5)?, lit(-1.0)?);
    let [p1, p2, p3] = [lit(k.pio2[0])?, lit(k.pio2[1])?, lit(k.pio2[2])?];
    let (limit, two_over_pi) = (lit(k.limit)?, lit(k.two_over_pi)?);
    let (sin_poly, cos_poly) = (horner(lit, k.sin)?, horner(lit, k.cos)?);
    let zero = lit(0.0)?;
    Ok(format!(
        r#"/* (sin x, cos x) in one evaluation: a shared reduction by pi/2 and two
 * polynomials (delta_runtime::trig, the same constants and operations as the
 * Rust), within {bound} ulp for |x| <= 5 pi / 4; the math library outside that
 * range and for NaN. Both outputs are always written. */
static inline void delta_sincos(delta_real x, delta_real *s, delta_real *c)
{{
    if (!({fabs}(x) <= {limit})) {{
        *s = {sin}(x);
        *c = {cos}(x);
    }} else {{
        /* Rounds to nearest; |x| <= 5 pi / 4 keeps k in [-3, 3]. */
        const int k = (int)((x * {two_over_pi}) + ((x >= {zero}) ? {half} : {neg_half}));
        const delta_real kf = (delta_real)k;
        const delta_real r = ((x - (kf * {p1})) - (kf * {p2})) - (kf * {p3});
        const delta_real t = r * r;
        const delta_real sr = r + ((r * t) * ({sin_poly}));
        const delta_real hz = {half} * t;
        const delta_real w = {one} - hz;
        /* ((1 - w) - hz) is the rounding error of w, added back. */
        const delta_real cr = w + ((({one} - w) - hz) + ((t * t) * ({cos_poly})));
        /* Quadrant k mod 4: (s, c), (c, -s), (-s, -c), (-c, s). */
        const unsigned int q = ((unsigned int)k) & 3u;
        *s = ((q & 1u) != 0u ? cr : sr) * ((q & 2u) != 0u ? {neg_one} : {one});
        *c = ((q & 1u) != 0u ? sr : cr) * (((q + 1u) & 2u) != 0u ? {neg_one} : {one});
    }}
}}

/* The sine alone, for an angle whose cosine the code does not use. */
static inline delta_real delta_sin(delta_real x)
{{
    delta_real s, c;
    delta_sincos(x, &s, &c);
    return s;
}}

/* The cosine alone, for an angle whose sine the code does not use. */
static inline delta_real delta_cos(delta_real x)
{{
    delta_real s, c;
    delta_sincos(x, &s, &c);
    return c;
}}
"#
    ))
}
