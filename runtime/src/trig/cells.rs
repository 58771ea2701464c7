//! The kernel's table: the sine and cosine at every multiple `k pi / 64`,
//! `|k| <= 80`, computed when the crate is compiled (in double-double
//! arithmetic, by `const fn`), so that no table of magic numbers is written
//! by hand and the Rust and the emitted C read the same values.

/// `k` runs over `-HALF..=HALF`; the cell of `k` is at index `k + HALF`.
pub const HALF: i32 = 80;

/// The number of cells: `2 HALF + 1`.
pub const COUNT: usize = 161;

/// The values the kernel needs at one multiple `a = k pi / 64`, in the
/// format `T`.
///
/// `sin a = sin + sin_lo` and `cos a = cos + cos_lo` to twice the format's
/// precision. `cos a = cos_unit + cos_rest` with `cos_unit` the integer
/// nearest `cos a` (`-1`, `0` or `1`), and likewise for the sine: the
/// kernel multiplies `r` by the unit, which is exact, and by the small rest
/// apart, so that the product the result leans on carries no rounding (see
/// [`super::sin_cos`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell<T> {
    /// `sin a`, rounded to the format.
    pub sin: T,
    /// `sin a - sin`, rounded to the format.
    pub sin_lo: T,
    /// `cos a`, rounded to the format.
    pub cos: T,
    /// `cos a - cos`, rounded to the format.
    pub cos_lo: T,
    /// The integer nearest `cos a`.
    pub cos_unit: T,
    /// `cos a - cos_unit`, rounded to the format.
    pub cos_rest: T,
    /// The integer nearest `sin a`.
    pub sin_unit: T,
    /// `sin a - sin_unit`, rounded to the format.
    pub sin_rest: T,
}

impl<T: Copy> Cell<T> {
    /// The eight values in declaration order (the C table's columns).
    pub fn values(&self) -> [T; 8] {
        [self.sin, self.sin_lo, self.cos, self.cos_lo, self.cos_unit, self.cos_rest, self.sin_unit, self.sin_rest]
    }

    /// Every value through `f`.
    pub fn map<U>(self, f: impl Fn(T) -> U) -> Cell<U> {
        Cell {
            sin: f(self.sin),
            sin_lo: f(self.sin_lo),
            cos: f(self.cos),
            cos_lo: f(self.cos_lo),
            cos_unit: f(self.cos_unit),
            cos_rest: f(self.cos_rest),
            sin_unit: f(self.sin_unit),
            sin_rest: f(self.sin_rest),
        }
    }
}

/// The table in `double`.
pub static F64: [Cell<f64>; COUNT] = TABLE_F64;

/// The table in `float`.
pub static F32: [Cell<f32>; COUNT] = TABLE_F32;

/// A double-double `hi + lo`, `|lo| <= ulp(hi) / 2`.
#[derive(Clone, Copy)]
struct Dd {
    hi: f64,
    lo: f64,
}

/// `a + b` exactly, as a rounded sum and its error (Knuth).
const fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd { hi: s, lo: (a - (s - bb)) + (b - bb) }
}

/// `a` as the sum of two halves of 26 bits (Veltkamp), whose products are
/// exact.
const fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a b` exactly, as a rounded product and its error (Dekker), without the
/// fused multiply-add a `const fn` cannot call.
const fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    Dd { hi: p, lo: (((ah * bh - p) + ah * bl) + al * bh) + al * bl }
}

const fn add(a: Dd, b: Dd) -> Dd {
    let s = two_sum(a.hi, b.hi);
    let t = two_sum(a.lo, b.lo);
    let u = two_sum(s.hi, s.lo + t.hi);
    two_sum(u.hi, u.lo + t.lo)
}

const fn mul(a: Dd, b: Dd) -> Dd {
    let p = two_prod(a.hi, b.hi);
    two_sum(p.hi, p.lo + (a.hi * b.lo + a.lo * b.hi))
}

/// `a / d` for a double `d`.
const fn div(a: Dd, d: f64) -> Dd {
    let q = a.hi / d;
    let p = two_prod(q, d);
    let rem = add(a, Dd { hi: -p.hi, lo: -p.lo });
    two_sum(q, (rem.hi + rem.lo) / d)
}

const fn neg(a: Dd) -> Dd {
    Dd { hi: -a.hi, lo: -a.lo }
}

/// `pi / 64` to twice double precision (`pi`'s double and the rest,
/// divided by a power of two, which is exact).
const STEP: Dd = Dd { hi: core::f64::consts::PI / 64.0, lo: 1.2246467991473532e-16 / 64.0 };

/// `(sin y, cos y)` for `|y| <= pi / 4` by their Taylor series, summed in
/// double-double until the terms no longer matter (`(pi/4)^61 / 61!` is
/// below `1e-90`).
const fn sin_cos_dd(y: Dd) -> (Dd, Dd) {
    let y2 = mul(y, y);
    let (mut s, mut c) = (y, Dd { hi: 1.0, lo: 0.0 });
    let (mut ts, mut tc) = (y, Dd { hi: 1.0, lo: 0.0 });
    let mut n = 1;
    while n <= 30 {
        let m = (2 * n) as f64;
        ts = div(mul(ts, y2), -m * (m + 1.0));
        tc = div(mul(tc, y2), -(m - 1.0) * m);
        s = add(s, ts);
        c = add(c, tc);
        n += 1;
    }
    (s, c)
}

/// `(sin, cos)` of `k pi / 64`: `k = 32 q + j` with `|j| <= 16`, the series
/// at `j pi / 64` and the quadrant `q` by symmetry, which is exact.
const fn sin_cos_of_cell(k: i32) -> (Dd, Dd) {
    let q = (k + 16).div_euclid(32);
    let j = (k - 32 * q) as f64;
    let p = two_prod(j, STEP.hi);
    let (s, c) = sin_cos_dd(two_sum(p.hi, p.lo + j * STEP.lo));
    match q.rem_euclid(4) {
        0 => (s, c),
        1 => (c, neg(s)),
        2 => (neg(s), neg(c)),
        _ => (neg(c), s),
    }
}

/// The integer nearest `v` (`|v| <= 1`) and `v` less it.
const fn unit_and_rest(v: Dd) -> (f64, Dd) {
    let unit = if v.hi >= 0.5 {
        1.0
    } else if v.hi <= -0.5 {
        -1.0
    } else {
        0.0
    };
    (unit, add(v, Dd { hi: -unit, lo: 0.0 }))
}

/// The cell of index `i` in `double`.
const fn cell_f64(i: usize) -> Cell<f64> {
    let (s, c) = sin_cos_of_cell(i as i32 - HALF);
    let (cu, cr) = unit_and_rest(c);
    let (su, sr) = unit_and_rest(s);
    Cell {
        sin: s.hi,
        sin_lo: s.lo,
        cos: c.hi,
        cos_lo: c.lo,
        cos_unit: cu,
        cos_rest: cr.hi,
        sin_unit: su,
        sin_rest: sr.hi,
    }
}

const TABLE_F64: [Cell<f64>; COUNT] = {
    let mut t = [cell_f64(0); COUNT];
    let mut i = 1;
    while i < COUNT {
        t[i] = cell_f64(i);
        i += 1;
    }
    t
};

/// `v` as a `float` and the `float` nearest what that leaves.
const fn f32_pair(v: Dd) -> (f32, f32) {
    let hi = v.hi as f32;
    let rest = add(v, Dd { hi: -(hi as f64), lo: 0.0 });
    (hi, rest.hi as f32)
}

/// A `double` cell in `float`: the pairs split anew, so that `sin + sin_lo`
/// keeps twice the `float` precision (the `double` pair is a double-double
/// of the exact value).
const fn cell_f32(c: Cell<f64>) -> Cell<f32> {
    let (sin, sin_lo) = f32_pair(Dd { hi: c.sin, lo: c.sin_lo });
    let (cos, cos_lo) = f32_pair(Dd { hi: c.cos, lo: c.cos_lo });
    Cell {
        sin,
        sin_lo,
        cos,
        cos_lo,
        cos_unit: c.cos_unit as f32,
        cos_rest: c.cos_rest as f32,
        sin_unit: c.sin_unit as f32,
        sin_rest: c.sin_rest as f32,
    }
}

const TABLE_F32: [Cell<f32>; COUNT] = {
    let mut t = [cell_f32(TABLE_F64[0]); COUNT];
    let mut i = 1;
    while i < COUNT {
        t[i] = cell_f32(TABLE_F64[i]);
        i += 1;
    }
    t
};

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    /// The table against the platform's libm, which is independent of the
    /// series above: the doubles within one ulp, the pairs consistent.
    #[test]
    fn the_cells_are_the_sine_and_cosine_of_their_multiples() {
        for (i, cell) in F64.iter().enumerate() {
            let a = (i as i32 - HALF) as f64 * core::f64::consts::PI / 64.0;
            // Within the rounding of `a` (2.2e-16 at pi) and of both results.
            for (got, want) in [(cell.sin, a.sin()), (cell.cos, a.cos())] {
                assert!((got - want).abs() <= 4.5e-16, "cell {i}: {got:e} against {want:e}");
            }
            assert!(cell.sin_lo.abs() <= 0.5 * f64::EPSILON * cell.sin.abs(), "cell {i}");
            assert!(cell.cos_lo.abs() <= 0.5 * f64::EPSILON * cell.cos.abs(), "cell {i}");
            assert!(cell.cos_rest.abs() <= 0.5 && cell.sin_rest.abs() <= 0.5, "cell {i}");
            assert!(((cell.cos_unit + cell.cos_rest) - (cell.cos + cell.cos_lo)).abs() <= 2.3e-16, "cell {i}");
            let f = F32[i];
            assert!((f64::from(f.sin) + f64::from(f.sin_lo) - cell.sin).abs() <= 1e-14, "cell {i}");
            assert!((f64::from(f.cos) + f64::from(f.cos_lo) - cell.cos).abs() <= 1e-14, "cell {i}");
        }
        // The exact points: zero, the quarter turns, the half turns.
        assert_eq!((F64[80].sin, F64[80].cos), (0.0, 1.0));
        assert_eq!((F64[112].sin, F64[112].cos, F64[48].sin), (1.0, 0.0, -1.0));
        assert_eq!((F64[16].cos, F64[144].cos, F64[144].sin), (-1.0, -1.0, 0.0));
    }
}
