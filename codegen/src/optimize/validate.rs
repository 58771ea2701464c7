//! Translation validation: the optimised graph must compute what the
//! original computes, output by output, on sample states.

use crate::graph::{Graph, Id};

/// One sample: input values and parameter values, in the graphs' slot order.
#[derive(Clone, Debug)]
pub struct Case {
    /// Input values, indexed as `Graph::inputs`.
    pub inputs: Vec<f64>,
    /// Parameter values, indexed as `Graph::params`.
    pub params: Vec<f64>,
}

/// A validation failure.
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// The output that differs.
    pub output: String,
    /// Which case.
    pub case: usize,
    /// The original graph's value.
    pub original: f64,
    /// The optimised graph's value.
    pub optimized: f64,
}

/// Relative tolerance (with an absolute floor of the same size).
pub const TOLERANCE: f64 = 1e-9;

/// Checks `optimized` against `original` on every case; returns the largest
/// relative difference seen, or the first mismatch.
pub fn validate(
    original: (&Graph, &[Id]),
    optimized: (&Graph, &[Id]),
    names: &[String],
    cases: &[Case],
) -> Result<f64, Mismatch> {
    let mut worst = 0.0f64;
    for (k, case) in cases.iter().enumerate() {
        let a = original.0.eval(original.1, &case.inputs, &case.params);
        let b = optimized.0.eval(optimized.1, &case.inputs, &case.params);
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            let scale = x.abs().max(y.abs()).max(1.0);
            let rel = (x - y).abs() / scale;
            if !(rel <= TOLERANCE) {
                return Err(Mismatch { output: names[i].clone(), case: k, original: *x, optimized: *y });
            }
            worst = worst.max(rel);
        }
    }
    Ok(worst)
}
