//! A counting scalar: a [`Real`] that tallies every arithmetic operation and
//! elementary function it performs, so that operation counts are measured on
//! the code itself (hand-derived or generated) rather than estimated.
//!
//! ```
//! use delta_runtime::count::{measure, Counted};
//! let (v, ops) = measure(|| Counted::from(2.0) * Counted::from(3.0) + Counted::from(1.0));
//! assert_eq!(v.value(), 7.0);
//! assert_eq!((ops.mul, ops.add, ops.total()), (1, 1, 2));
//! ```

use crate::real::Real;
use crate::trig::{sin_cos, SinCosKernel};
use core::fmt;
use core::ops::{Add, Div, Mul, Neg, Sub};
use std::cell::Cell;

/// Operation counts by kind, in the columns of the paper's Table 6 plus the
/// ones it does not list.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct OpCounts {
    /// Additions.
    pub add: u64,
    /// Subtractions.
    pub sub: u64,
    /// Multiplications.
    pub mul: u64,
    /// Divisions.
    pub div: u64,
    /// Negations.
    pub neg: u64,
    /// Sines.
    pub sin: u64,
    /// Cosines.
    pub cos: u64,
    /// Square roots.
    pub sqrt: u64,
    /// Arc sines.
    pub asin: u64,
    /// Arc cosines.
    pub acos: u64,
    /// Two-argument arc tangents.
    pub atan2: u64,
    /// Signs (the Coulomb friction term's direction).
    pub sign: u64,
}

impl OpCounts {
    /// `(field name, count)` for every field, in declaration order.
    pub fn fields(&self) -> [(&'static str, u64); 12] {
        [
            ("add", self.add),
            ("sub", self.sub),
            ("mul", self.mul),
            ("div", self.div),
            ("neg", self.neg),
            ("sin", self.sin),
            ("cos", self.cos),
            ("sqrt", self.sqrt),
            ("asin", self.asin),
            ("acos", self.acos),
            ("atan2", self.atan2),
            ("sign", self.sign),
        ]
    }

    /// Operations that are not in Table 6's columns (sqrt, asin, acos, atan2, sign).
    pub fn other(&self) -> u64 {
        self.sqrt + self.asin + self.acos + self.atan2 + self.sign
    }
    /// Every counted operation.
    pub fn total(&self) -> u64 {
        self.add + self.sub + self.mul + self.div + self.neg + self.sin + self.cos + self.other()
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} +, {} -, {} *, {} /, {} neg, {} sin, {} cos, {} other ({} in all)",
            self.add,
            self.sub,
            self.mul,
            self.div,
            self.neg,
            self.sin,
            self.cos,
            self.other(),
            self.total()
        )
    }
}

std::thread_local! {
    static COUNTS: Cell<OpCounts> = Cell::new(OpCounts::default());
}

fn tally(f: impl FnOnce(&mut OpCounts)) {
    COUNTS.with(|c| {
        let mut v = c.get();
        f(&mut v);
        c.set(v);
    });
}

/// Runs `f` and returns its result with the operations it performed on
/// [`Counted`] values in this thread.
pub fn measure<R>(f: impl FnOnce() -> R) -> (R, OpCounts) {
    let before = COUNTS.with(|c| c.replace(OpCounts::default()));
    let r = f();
    let counted = COUNTS.with(|c| c.replace(before));
    (r, counted)
}

/// An `f64` that counts the operations performed on it (per thread).
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
pub struct Counted(f64);

impl Counted {
    /// The value.
    pub fn value(self) -> f64 {
        self.0
    }
}

impl From<f64> for Counted {
    fn from(v: f64) -> Self {
        Counted(v)
    }
}

macro_rules! counted_binop {
    ($tr:ident, $m:ident, $field:ident, $op:tt) => {
        impl $tr for Counted {
            type Output = Counted;
            // The `+= 1` tallies the operation; it is not the operation.
            #[allow(clippy::suspicious_arithmetic_impl)]
            #[inline]
            fn $m(self, o: Counted) -> Counted {
                tally(|c| c.$field += 1);
                Counted(self.0 $op o.0)
            }
        }
    };
}
counted_binop!(Add, add, add, +);
counted_binop!(Sub, sub, sub, -);
counted_binop!(Mul, mul, mul, *);
counted_binop!(Div, div, div, /);

impl Neg for Counted {
    type Output = Counted;
    #[inline]
    fn neg(self) -> Counted {
        tally(|c| c.neg += 1);
        Counted(-self.0)
    }
}

macro_rules! counted_fn {
    ($m:ident, $field:ident) => {
        #[inline]
        fn $m(self) -> Self {
            tally(|c| c.$field += 1);
            Counted(Real::$m(self.0))
        }
    };
}

impl Real for Counted {
    fn from_f64(v: f64) -> Self {
        Counted(v)
    }
    fn to_f64(self) -> f64 {
        self.0
    }
    counted_fn!(sin, sin);
    counted_fn!(cos, cos);
    counted_fn!(sqrt, sqrt);
    counted_fn!(asin, asin);
    counted_fn!(acos, acos);
    fn atan2(self, x: Self) -> Self {
        tally(|c| c.atan2 += 1);
        Counted(Real::atan2(self.0, x.0))
    }
    fn sign(self) -> Self {
        tally(|c| c.sign += 1);
        Counted(Real::sign(self.0))
    }
    fn abs(self) -> Self {
        Counted(self.0.abs())
    }
    fn is_finite(self) -> bool {
        self.0.is_finite()
    }
    fn epsilon() -> Self {
        Counted(f64::EPSILON)
    }
}

/// The operations of one call of the polynomial sine and cosine
/// ([`crate::trig::sin_cos`]) on its table path, the same in every cell of
/// the table: the kernel run on the counting scalar.
pub fn sin_cos_counts(kernel: &SinCosKernel) -> OpCounts {
    measure(|| sin_cos(Counted::from(0.5), kernel, &counted_cells())).1
}

/// The kernel's table in the counting scalar (its values, loaded, cost no
/// operation).
fn counted_cells() -> [crate::trig::cells::Cell<Counted>; crate::trig::cells::COUNT] {
    core::array::from_fn(|i| crate::trig::cells::F64[i].map(Counted::from))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trig::{F32, F64};

    #[test]
    fn every_cell_of_the_sine_and_cosine_kernel_costs_the_same_operations() {
        let counts = sin_cos_counts(&F64);
        let cells = counted_cells();
        for x in [-3.9, -3.0, -2.0, -1.0, 0.0, 0.1, 1.0, 2.0, 3.0, 3.9] {
            assert_eq!(measure(|| sin_cos(Counted::from(x), &F64, &cells)).1, counts, "{x}");
        }
        assert_eq!((counts.mul, counts.add, counts.sub, counts.sin, counts.cos), (21, 12, 6, 0, 0));
        let short = sin_cos_counts(&F32);
        assert_eq!(short.total(), counts.total() - 7);
    }

    #[test]
    fn every_kind_is_counted_and_measure_nests() {
        let a = Counted::from(0.5);
        let (_, outer) = measure(|| {
            let (_, inner) = measure(|| a.sin() + a.cos() - a.sqrt() * a.asin() / a.acos());
            assert_eq!(inner.total(), 9);
            -a.atan2(a) + a.sign()
        });
        assert_eq!((outer.neg, outer.atan2, outer.sign, outer.total()), (1, 1, 1, 4));
        let (_, free) = measure(|| (Counted::from_f64(2.0).abs(), a < a));
        assert_eq!(free.total(), 0);
    }
}
