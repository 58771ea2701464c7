//! Fingerprints: a parameter-only coefficient is known by its values at a
//! few fixed parameter points. Whether it is zero, one, or equal to another up
//! to sign is decided on them (exact in real arithmetic with probability one;
//! translation validation catches a wrong decision).

use super::Normalizer;
use crate::graph::{Graph, Id};

/// Fingerprint points.
pub(super) const NP: usize = 3;
/// Relative tolerance of the fingerprint tests.
const TOL: f64 = 1e-10;

/// A parameter-only coefficient: its fingerprint and its expression.
#[derive(Clone, Copy, Debug)]
pub(super) struct Coef {
    pub(super) fp: [f64; NP],
    /// Sum of the magnitudes that went into `fp`, the scale for zero tests.
    pub(super) mag: [f64; NP],
    pub(super) id: Id,
}

/// The fingerprint of every node of `src`: its values at [`NP`] fixed
/// pseudo-random parameter points in `[0.5, 1.5)`, where no parameter
/// expression of the models vanishes or blows up (inputs at zero: only the
/// parameter-only nodes' fingerprints are used).
pub(super) fn fingerprints(src: &Graph) -> Vec<[f64; NP]> {
    let mut next = crate::graph::sample_sequence(0x2545_F491_4F6C_DD1D, 0.5);
    let points: Vec<Vec<f64>> = (0..NP).map(|_| src.params().iter().map(|_| next()).collect()).collect();
    let zeros = vec![0.0; src.inputs().len()];
    let values: Vec<Vec<f64>> = points.iter().map(|p| src.eval_all(&zeros, p)).collect();
    (0..src.len()).map(|k| std::array::from_fn(|j| values[j][k])).collect()
}

impl Normalizer<'_> {
    pub(super) fn constant(&mut self, v: f64) -> Coef {
        Coef { fp: [v; NP], mag: [v.abs(); NP], id: self.dst.constant(v) }
    }

    pub(super) fn coef_of_src(&mut self, id: Id) -> Coef {
        let fp = self.fingerprint[id.index()];
        Coef { fp, mag: fp.map(f64::abs), id: self.copy(id) }
    }

    pub(super) fn coef_add(&mut self, a: &Coef, b: &Coef, subtract: bool) -> Coef {
        let id = if subtract { self.dst.sub(a.id, b.id) } else { self.dst.add(a.id, b.id) };
        let s = if subtract { -1.0 } else { 1.0 };
        Coef {
            fp: std::array::from_fn(|k| a.fp[k] + s * b.fp[k]),
            mag: std::array::from_fn(|k| a.mag[k] + b.mag[k]),
            id,
        }
    }

    pub(super) fn coef_mul(&mut self, a: &Coef, b: &Coef) -> Coef {
        let id = if is_one(a) {
            b.id
        } else if is_one(b) {
            a.id
        } else {
            self.dst.mul(a.id, b.id)
        };
        Coef { fp: std::array::from_fn(|k| a.fp[k] * b.fp[k]), mag: std::array::from_fn(|k| a.mag[k] * b.mag[k]), id }
    }

    pub(super) fn coef_neg(&mut self, a: &Coef) -> Coef {
        Coef { fp: a.fp.map(|v| -v), mag: a.mag, id: self.dst.neg(a.id) }
    }
}

pub(super) fn is_zero(c: &Coef) -> bool {
    (0..NP).all(|k| c.fp[k].abs() <= TOL * c.mag[k].max(f64::MIN_POSITIVE))
}

pub(super) fn is_one(c: &Coef) -> bool {
    c.fp.iter().all(|v| (v - 1.0).abs() <= TOL)
}

/// `Some(s)` when `b = s a` for `s = +-1` at every fingerprint point.
pub(super) fn same_up_to_sign(a: &Coef, b: &Coef) -> Option<f64> {
    [1.0, -1.0]
        .into_iter()
        .find(|&s| (0..NP).all(|k| (b.fp[k] - s * a.fp[k]).abs() <= TOL * (a.fp[k].abs() + b.fp[k].abs())))
}
