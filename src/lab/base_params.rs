//! Base parameters: the combinations of standard parameters the torques can
//! identify, found numerically (Gautier's method).
//!
//! The regressor `Y` of the standard parameters
//! ([`delta_runtime::regressor::STANDARD`]) is stacked over a rich random
//! sample of consistent states. A QR factorisation of the stack, taking
//! the columns in the standard order, shows which columns are zero (the
//! parameter does not enter the model), which are independent of the ones
//! before them (each gives a base parameter) and which are combinations of
//! those (their parameter regroups into the base parameters with the
//! combination's coefficients). Then `tau = Y_b theta` with `Y_b` the
//! independent columns and `theta = K phi`.

use clap::ValueEnum;
use delta_runtime::regressor::{Regressor, COLUMNS, STANDARD};
use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::Params;
use nalgebra::{DMatrix, DVector};

/// Which joint friction terms identification fits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FrictionArg {
    /// None: the nominal file's friction is kept as it is.
    None,
    /// Viscous `fv` per joint.
    Viscous,
    /// Coulomb `fc` per joint.
    Coulomb,
    /// Both.
    #[value(name = "viscous+coulomb")]
    Both,
}

impl FrictionArg {
    /// Whether the viscous and the Coulomb terms are fitted.
    pub fn fits(self) -> (bool, bool) {
        match self {
            FrictionArg::None => (false, false),
            FrictionArg::Viscous => (true, false),
            FrictionArg::Coulomb => (false, true),
            FrictionArg::Both => (true, true),
        }
    }
}

/// A column counts as zero below this fraction of the largest column's norm,
/// and as dependent when its part orthogonal to the columns before it is
/// below this fraction of its own norm.
const RANK_TOL: f64 = 1e-9;

/// States in the sample.
const SAMPLE_STATES: usize = 300;

/// The base parameters of a model for one geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParams {
    /// The standard column each base parameter keeps, in standard order.
    pub columns: Vec<usize>,
    /// `theta = K phi`: row `j` has 1 at `columns[j]` and the regrouping
    /// coefficients of the dependent columns.
    pub k: Vec<[f64; COLUMNS]>,
    /// Standard parameters that do not enter the torques at all.
    pub absent: Vec<usize>,
    /// Standard parameters left out of the analysis (fixed at their values).
    pub fixed: Vec<usize>,
    /// The geometry the coefficients were computed for, for their names.
    lengths: [(&'static str, f64); 3],
}

impl BaseParams {
    /// The base parameters of `model` (built for `p`) among the standard
    /// parameters `free` (the others stay fixed), from a sample of
    /// consistent states of `p`.
    pub fn derive(model: &dyn Regressor<f64>, p: &Params, free: &[usize]) -> Result<BaseParams, String> {
        let states = consistent_states(p, 0x0ba5e, SAMPLE_STATES, &Limits::default());
        if states.len() < SAMPLE_STATES / 2 {
            return Err("the robot's workspace gave too few consistent sample states".into());
        }
        let mut rows: Vec<[f64; COLUMNS]> = Vec::with_capacity(3 * states.len());
        for s in &states {
            let y = model.regressor_mixed(s).map_err(|e| format!("regressor at a sample state: {e}"))?;
            for i in 0..3 {
                rows.push(std::array::from_fn(|k| y[COLUMNS * i + k]));
            }
        }
        let w = DMatrix::from_fn(rows.len(), COLUMNS, |r, c| rows[r][c]);
        let norms: Vec<f64> = (0..COLUMNS).map(|c| w.column(c).norm()).collect();
        let largest = norms.iter().copied().fold(0.0, f64::max);
        let fixed: Vec<usize> = (0..COLUMNS).filter(|c| !free.contains(c)).collect();
        let absent: Vec<usize> = free.iter().copied().filter(|&c| !(norms[c] > RANK_TOL * largest)).collect();
        // Columns in standard order; each kept when it is independent of the kept ones.
        let mut kept: Vec<usize> = Vec::new();
        let mut dependent: Vec<(usize, Vec<f64>)> = Vec::new();
        for c in (0..COLUMNS).filter(|c| free.contains(c) && !absent.contains(c)) {
            let col = DVector::from_column_slice(w.column(c).as_slice());
            match combination(&w, &kept, &col) {
                Some(beta) if (&col - columns_of(&w, &kept) * &beta).norm() <= 1e3 * RANK_TOL * norms[c] => {
                    dependent.push((c, beta.iter().copied().collect()));
                }
                _ => kept.push(c),
            }
        }
        let mut k: Vec<[f64; COLUMNS]> = kept
            .iter()
            .map(|&c| {
                let mut row = [0.0; COLUMNS];
                row[c] = 1.0;
                row
            })
            .collect();
        for (c, beta) in &dependent {
            // Y_d phi_d = Y_B beta phi_d: phi_d joins each base parameter with its beta.
            for (j, b) in beta.iter().enumerate() {
                if b.abs() > 1e-12 {
                    k[j][*c] = *b;
                }
            }
        }
        let lengths = [("l1", p.l1), ("l2", p.l2), ("r", p.r())];
        Ok(BaseParams { columns: kept, k, absent, fixed, lengths })
    }

    /// The number of base parameters.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// `theta = K phi`.
    pub fn values(&self, phi: &[f64; COLUMNS]) -> Vec<f64> {
        self.k.iter().map(|row| row.iter().zip(phi).map(|(a, b)| a * b).sum()).collect()
    }

    /// The rows of `Y_b` (3 x b) from a standard regressor `y` (row-major 3 x 17).
    pub fn reduce(&self, y: &[f64; 3 * COLUMNS]) -> [Vec<f64>; 3] {
        std::array::from_fn(|i| self.columns.iter().map(|&c| y[COLUMNS * i + c]).collect())
    }

    /// Base parameter `j` as a formula of the physical parameters, with each
    /// coefficient written as a power product of `l1`, `l2` and `r` where it
    /// is one (`m1 a1 + l1 m2`), else as a number.
    pub fn formula(&self, j: usize) -> String {
        let mut out = String::new();
        for (c, &coef) in self.k[j].iter().enumerate() {
            if coef == 0.0 {
                continue;
            }
            let (sign, magnitude) = if coef < 0.0 { ("-", -coef) } else { ("+", coef) };
            let factor = coefficient_name(magnitude, &self.lengths);
            let term = match factor.as_str() {
                "" => STANDARD[c].name.to_string(),
                f if f.contains(['/', ' ']) => format!("({f}) {}", STANDARD[c].name),
                f => format!("{f} {}", STANDARD[c].name),
            };
            if out.is_empty() {
                out = if sign == "-" { format!("-{term}") } else { term };
            } else {
                out += &format!(" {sign} {term}");
            }
        }
        out
    }
}

/// `beta` with `W_kept beta` closest to `col` (least squares), or `None`
/// when nothing is kept yet.
fn combination(w: &DMatrix<f64>, kept: &[usize], col: &DVector<f64>) -> Option<DVector<f64>> {
    if kept.is_empty() {
        return None;
    }
    let a = columns_of(w, kept);
    a.svd(true, true).solve(col, 1e-14).ok()
}

fn columns_of(w: &DMatrix<f64>, cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(w.nrows(), cols.len(), |r, c| w[(r, cols[c])])
}

/// `coef` as `s l1^a l2^b r^c` (small rational `s`, exponents -2..2) when one
/// matches within 1e-9 relative, the simplest first; `""` for 1; else the
/// number itself.
fn coefficient_name(coef: f64, lengths: &[(&'static str, f64); 3]) -> String {
    const SCALES: [(f64, &str); 9] = [
        (1.0, ""),
        (2.0, "2"),
        (0.5, "1/2"),
        (3.0, "3"),
        (1.0 / 3.0, "1/3"),
        (4.0, "4"),
        (0.25, "1/4"),
        (1.5, "3/2"),
        (2.0 / 3.0, "2/3"),
    ];
    let mut best: Option<(i32, String)> = None;
    for a in -2i32..=2 {
        for b in -2i32..=2 {
            for c in -2i32..=2 {
                let powers = [a, b, c];
                let base: f64 = lengths.iter().zip(powers).map(|((_, v), e)| v.powi(e)).product();
                for (s, s_name) in SCALES {
                    if (s * base - coef).abs() > 1e-9 * coef.abs() {
                        continue;
                    }
                    let complexity = a.abs() + b.abs() + c.abs() + i32::from(!s_name.is_empty());
                    if best.as_ref().is_some_and(|(k, _)| *k <= complexity) {
                        continue;
                    }
                    best = Some((complexity, power_product(s_name, lengths, powers)));
                }
            }
        }
    }
    best.map_or_else(|| format!("{coef:.6}"), |(_, name)| name)
}

/// `s l1^a l2^b r^c` written out: the positive powers, then `/` and the
/// negative ones.
fn power_product(scale: &str, lengths: &[(&'static str, f64); 3], powers: [i32; 3]) -> String {
    let part = |positive: bool| -> Vec<String> {
        lengths
            .iter()
            .zip(powers)
            .filter(|(_, e)| if positive { *e > 0 } else { *e < 0 })
            .map(|((n, _), e)| if e.abs() == 1 { n.to_string() } else { format!("{n}^{}", e.abs()) })
            .collect()
    };
    let (num, den) = (part(true), part(false));
    let mut s = if scale.is_empty() { num.join(" ") } else { [vec![scale.to_string()], num].concat().join(" ") };
    if !den.is_empty() {
        if s.is_empty() {
            s = "1".into();
        }
        s = format!("{s}/{}", if den.len() == 1 { den[0].clone() } else { format!("({})", den.join(" ")) });
    }
    s
}

/// The standard parameters identification treats as unknown: every inertial
/// one, and the friction terms `friction` asks for.
pub fn free_columns(friction: FrictionArg) -> Vec<usize> {
    let (viscous, coulomb) = friction.fits();
    (0..COLUMNS)
        .filter(|&c| {
            let name = STANDARD[c].name;
            match &name[..2] {
                "fv" => viscous,
                "fc" => coulomb,
                _ => true,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_are_named_by_the_simplest_power_product() {
        let lengths = [("l1", 0.375), ("l2", 0.9), ("r", 0.15)];
        assert_eq!(coefficient_name(1.0, &lengths), "");
        assert_eq!(coefficient_name(0.375 * 0.375, &lengths), "l1^2");
        assert_eq!(coefficient_name(0.375 / 0.9, &lengths), "l1/l2");
        assert_eq!(coefficient_name(2.0 / 0.9, &lengths), "2/l2");
        assert_eq!(coefficient_name(0.123456789, &lengths), "0.123457");
    }
}
