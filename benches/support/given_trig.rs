//! A scalar whose sines and cosines are given: each joint angle carries its
//! own sine and cosine, computed when the states are converted, and every
//! other operation is the `f64` one. A model evaluated on it does all its
//! work but the trigonometry, so the trigonometry's share of an evaluation
//! is measured (the time saved against the `f64` build), not estimated from
//! a loop of sines and cosines apart, which cannot show how much of their
//! latency the rest of the evaluation hides.

use delta_runtime::{MixedState, Real};
use std::cmp::Ordering;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value, and for a joint angle its sine and cosine (zero elsewhere, where
/// the compiler drops them).
#[derive(Clone, Copy, Debug)]
pub struct GivenTrig {
    v: f64,
    sin: f64,
    cos: f64,
}

impl GivenTrig {
    fn of(v: f64) -> Self {
        GivenTrig { v, sin: 0.0, cos: 0.0 }
    }

    /// The angle `th` with its sine and cosine.
    fn angle(th: f64) -> Self {
        GivenTrig { v: th, sin: th.sin(), cos: th.cos() }
    }
}

/// `s` on the scalar, its joint angles with their sines and cosines.
pub fn state(s: &MixedState<f64>) -> MixedState<GivenTrig> {
    let c = |a: [f64; 3]| a.map(GivenTrig::of);
    MixedState { x: c(s.x), xd: c(s.xd), xdd: c(s.xdd), th: s.th.map(GivenTrig::angle), thd: c(s.thd), thdd: c(s.thdd) }
}

impl PartialEq for GivenTrig {
    fn eq(&self, o: &Self) -> bool {
        self.v == o.v
    }
}

impl PartialOrd for GivenTrig {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        self.v.partial_cmp(&o.v)
    }
}

macro_rules! binary {
    ($tr:ident, $m:ident, $op:tt) => {
        impl $tr for GivenTrig {
            type Output = GivenTrig;
            #[inline(always)]
            fn $m(self, o: GivenTrig) -> GivenTrig {
                GivenTrig::of(self.v $op o.v)
            }
        }
    };
}

binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl Neg for GivenTrig {
    type Output = GivenTrig;
    #[inline(always)]
    fn neg(self) -> GivenTrig {
        GivenTrig::of(-self.v)
    }
}

impl Real for GivenTrig {
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        GivenTrig::of(v)
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self.v
    }
    #[inline(always)]
    fn sin(self) -> Self {
        GivenTrig::of(self.sin)
    }
    #[inline(always)]
    fn cos(self) -> Self {
        GivenTrig::of(self.cos)
    }
    #[inline(always)]
    fn sin_cos_poly(self) -> (Self, Self) {
        (GivenTrig::of(self.sin), GivenTrig::of(self.cos))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        GivenTrig::of(self.v.sqrt())
    }
    #[inline(always)]
    fn asin(self) -> Self {
        GivenTrig::of(self.v.asin())
    }
    #[inline(always)]
    fn acos(self) -> Self {
        GivenTrig::of(self.v.acos())
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        GivenTrig::of(self.v.atan2(x.v))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        GivenTrig::of(self.v.abs())
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.v.is_finite()
    }
    #[inline(always)]
    fn epsilon() -> Self {
        GivenTrig::of(f64::EPSILON)
    }
    // The `f64` sign itself, whatever it becomes: a sign written otherwise
    // for `f64` than for this scalar compiles differently (a branch-free
    // one, tried, took the given build's mispredictions away and not the
    // trigonometry's), and the time saved against the `f64` build must be
    // the trigonometry's alone.
    #[inline(always)]
    fn sign(self) -> Self {
        GivenTrig::of(self.v.sign())
    }
}

/// Panics unless `got`, from a model evaluated on the scalar, are the
/// torques `want` of the same model in `f64`: the given sines and cosines
/// change the trigonometry's cost, not the work the evaluation does (and no
/// check fails early and skips it).
pub fn assert_same_torques(want: [f64; 3], got: [GivenTrig; 3]) {
    for (w, g) in want.iter().zip(got) {
        assert!((w - g.v).abs() <= 1e-9 * (1.0 + w.abs()), "{want:?} against {got:?}");
    }
}
