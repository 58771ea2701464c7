//! The C of the bounded-range sine and cosine kernel (`--trig poly`):
//! `delta_sincos`, its table and its one-sided forms in `delta_common.h`,
//! written from the constants and the table of `delta_runtime::trig` so that
//! the C computes, operation for operation, what the Rust computes.

use super::Float;
use delta_runtime::trig::cells::{self, Cell};
use delta_runtime::trig::{SinCosKernel, F32, F64};

/// The polynomial `c[0] + c[1] t + c[2] t^2` as the Rust's `poly` evaluates
/// it (same operations, same order): Estrin's scheme up to three
/// coefficients, Horner's rule beyond.
fn poly(lit: &dyn Fn(f64) -> Result<String, String>, c: &[f64]) -> Result<String, String> {
    Ok(match c {
        [] => lit(0.0)?,
        [a] => lit(*a)?,
        [a, b] => format!("{} + ({} * t)", lit(*a)?, lit(*b)?),
        [a, b, d] => format!("({} + ({} * t)) + ({} * t2)", lit(*a)?, lit(*b)?, lit(*d)?),
        _ => {
            let mut text = lit(0.0)?;
            for ci in c.iter().rev() {
                text = format!("(({text}) * t) + {}", lit(*ci)?);
            }
            text
        }
    })
}

/// The kernel's table: one row of eight values per cell, in the order of
/// `Cell::values`, for the format whose literals `lit` writes.
fn table(float: Float, lit: &dyn Fn(f64) -> Result<String, String>) -> Result<String, String> {
    let rows: Vec<[f64; 8]> = match float {
        Float::F64 => cells::F64.iter().map(Cell::values).collect(),
        Float::F32 => cells::F32.iter().map(|c| c.map(f64::from).values()).collect(),
    };
    let mut text = String::new();
    for (i, row) in rows.iter().enumerate() {
        let values = row.iter().map(|v| lit(*v)).collect::<Result<Vec<_>, _>>()?;
        let comma = if i + 1 < rows.len() { "," } else { "" };
        text.push_str(&format!("        {{{}}}{comma}\n", values.join(", ")));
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
    let [p1, p2, p3] = [lit(k.step[0])?, lit(k.step[1])?, lit(k.step[2])?];
    let (limit, cells_per_radian) = (lit(k.limit)?, lit(k.cells_per_radian)?);
    let (sin_poly, cos_poly) = (poly(lit, k.sin)?, poly(lit, k.cos)?);
    let (half, minus_half) = (lit(0.5)?, lit(-0.5)?);
    let zero = lit(0.0)?;
    // t^2 only where a polynomial has a third coefficient (an unused
    // variable is an error under the strict flags).
    let t2 = if k.sin.len() > 2 || k.cos.len() > 2 { "        const delta_real t2 = t * t;\n" } else { "" };
    let (count, centre) = (cells::COUNT, cells::HALF);
    let rows = table(float, lit)?;
    Ok(format!(
        r#"/* (sin x, cos x) in one evaluation: a shared reduction by pi / 64, two short
 * polynomials and the cell of the nearest multiple (delta_runtime::trig, the
 * same constants and operations as the Rust), within {bound} ulp for
 * |x| <= 5 pi / 4; the math library outside that range and for NaN. Both
 * outputs are always written. */
static inline void delta_sincos(delta_real x, delta_real *s, delta_real *c)
{{
    /* The cells, at a = k pi / 64 for k = -{centre} .. {centre} (row k + {centre}),
     * computed in double-double by delta_runtime::trig::cells: sin a = [0] +
     * [1] and cos a = [2] + [3] to twice the precision; [4] is the integer
     * nearest cos a and [5] = cos a - [4]; [6] is the integer nearest sin a
     * and [7] = sin a - [6]. At block scope: only this function reads them. */
    static const delta_real cells[{count}][8] = {{
{rows}    }};
    if (!({fabs}(x) <= {limit})) {{
        *s = {sin}(x);
        *c = {cos}(x);
    }} else {{
        /* k = round(x * 64 / pi) by an integer conversion of y +- 1/2: the
         * same in any precision the compiler evaluates y in (x87's excess
         * precision included), and no sum that reassociation could fold.
         * |x| <= 5 pi / 4 keeps k in [-{centre}, {centre}]; the clamp makes the
         * row k + {centre} provably exist. */
        const delta_real y = x * {cells_per_radian};
        const delta_real half = (y < {zero}) ? {minus_half} : {half};
        const delta_real shifted = y + half;
        int ki = (int)shifted;
        if (ki < -{centre}) {{
            ki = -{centre};
        }}
        if (ki > {centre}) {{
            ki = {centre};
        }}
        const delta_real kf = (delta_real)ki;
        const delta_real *e = cells[ki + {centre}];
        const delta_real r = ((x - (kf * {p1})) - (kf * {p2})) - (kf * {p3});
        const delta_real t = r * r;
{t2}        /* sin r = r + p; cos r = 1 + cm. */
        const delta_real p = (r * t) * ({sin_poly});
        const delta_real cm = t * ({cos_poly});
        /* sin x = sin a cos r + cos a sin r, with cos a = [4] + [5] and [4] r
         * exact; likewise cos x = cos a cos r - sin a sin r. */
        *s = e[0] + ((e[4] * r) + ((e[1] + (e[5] * r)) + ((e[0] * cm) + (e[2] * p))));
        *c = e[2] + ((((e[3] - (e[7] * r)) + ((e[2] * cm) - (e[0] * p))) - (e[6] * r)));
    }}
}}

/* The sine alone, for an angle whose cosine the code does not use. */
static inline delta_real delta_sin(delta_real x)
{{
    delta_real s;
    delta_real c;
    delta_sincos(x, &s, &c);
    return s;
}}

/* The cosine alone, for an angle whose sine the code does not use. */
static inline delta_real delta_cos(delta_real x)
{{
    delta_real s;
    delta_real c;
    delta_sincos(x, &s, &c);
    return c;
}}
"#
    ))
}
