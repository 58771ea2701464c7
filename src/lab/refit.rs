//! The physical refit of identification: parameters a robot can have
//! (positive masses, centres of mass on their links, no negative
//! friction) whose base parameters are the identified ones.

use crate::lab::base_params::BaseParams;
use delta_runtime::regressor::{standard_values, STANDARD};
use delta_runtime::{Param, Params};
use nalgebra::{DMatrix, DVector};

/// Physical parameters for the identified base parameters `theta`: the
/// nominal ones changed as little as the constraint `K phi(p) = theta`
/// requires, in the relative sense (each change divided by the parameter's
/// scale: its nominal value, or a floor for a zero nominal), by Gauss-Newton
/// steps on the minimum-norm problem. Masses stay above a thousandth of
/// their nominal value, inertias and friction non-negative, centres of mass
/// on their links: a parameter the data push to its bound is held there, and
/// said in a warning. The geometry, `kr` and `g` are never changed.
/// `bounds` narrows the range of any of them (`--bounds FILE`).
pub fn physical(nominal: &Params, base: &BaseParams, theta: &[f64], user: &Bounds) -> Result<Physical, String> {
    let scale: Vec<f64> = FREE.iter().map(|n| nominal.get(*n).abs().max(floor(*n))).collect();
    let bounds: Vec<(f64, f64)> = FREE.iter().map(|&n| user.narrow(n, bound(nominal, n))).collect();
    let mut p = *nominal;
    let mut held = vec![false; FREE.len()];
    for _ in 0..100 {
        let c = residual(base, &p, theta);
        if c.iter().zip(theta).all(|(r, t)| r.abs() <= 1e-12 * t.abs().max(1e-9)) {
            break;
        }
        // u = (p - nominal) / scale; J_u = d c / d u on the free, unheld parameters.
        let cols: Vec<usize> = (0..FREE.len()).filter(|&k| !held[k]).collect();
        let j = DMatrix::from_fn(theta.len(), cols.len(), |r, k| {
            let name = FREE[cols[k]];
            derivative(base, &p, name, r) * scale[cols[k]]
        });
        let u =
            DVector::from_fn(cols.len(), |k, _| (p.get(FREE[cols[k]]) - nominal.get(FREE[cols[k]])) / scale[cols[k]]);
        let cv = DVector::from_column_slice(&c);
        // Minimum-norm u' with c + J (u' - u) = 0.
        let target = &j * &u - cv;
        let next = j.clone().svd(true, true).solve(&target, 1e-12).map_err(|e| format!("parameter fit: {e}"))?;
        let mut clamped = false;
        for (k, &col) in cols.iter().enumerate() {
            let name = FREE[col];
            let v = nominal.get(name) + next[k] * scale[col];
            let (lo, hi) = bounds[col];
            let v = if v < lo {
                clamped = true;
                held[col] = true;
                lo
            } else if v > hi {
                clamped = true;
                held[col] = true;
                hi
            } else {
                v
            };
            p.set(name, v);
        }
        if clamped && held.iter().all(|h| *h) {
            break;
        }
    }
    let c = residual(base, &p, theta);
    let mut warnings: Vec<String> = FREE
        .iter()
        .zip(&held)
        .filter(|(_, h)| **h)
        .map(|(n, _)| {
            let from = if user.get(*n).is_some() { " (from --bounds)" } else { "" };
            format!("the data push {n} to its bound ({}){from}; it is held there", p.get(*n))
        })
        .collect();
    for (j, r) in c.iter().enumerate() {
        if r.abs() > 1e-6 * theta[j].abs().max(1e-9) {
            warnings.push(format!(
                "no physically valid parameters reproduce theta{} = {} exactly: it is {:.6e} instead of {:.6e}",
                j + 1,
                base.formula(j),
                theta[j] + r,
                theta[j]
            ));
        }
    }
    p.validate().map_err(|e| format!("the identified parameters are not valid: {e}"))?;
    // A mass held at a thousandth of its nominal value, or an inertia the
    // nominal robot has held at zero: the data asked for less than nothing.
    // (A payload, a friction term or an inertia that is zero nominally and
    // held at zero is a physical value.)
    let at_floor = FREE
        .iter()
        .zip(&held)
        .filter(|(n, h)| {
            let shrunk = matches!(**n, Param::M0 | Param::M1 | Param::M2 | Param::I1 | Param::I2 | Param::I3)
                && nominal.get(**n) > 0.0;
            **h && shrunk && p.get(**n) <= bound(nominal, **n).0
        })
        .map(|(n, _)| (n.name(), p.get(*n)))
        .collect();
    Ok(Physical { params: p, warnings, at_floor })
}

/// What [`physical`] found.
pub struct Physical {
    /// The parameters.
    pub params: Params,
    /// What the refit could not do as asked.
    pub warnings: Vec<String>,
    /// The masses and the nominally non-zero inertias the data pushed to
    /// their physical floor, with the value they are held at.
    pub at_floor: Vec<(&'static str, f64)>,
}

/// The physical parameters identification may change.
const FREE: [Param; 15] = [
    Param::M0,
    Param::Mp,
    Param::M1,
    Param::A1,
    Param::I1,
    Param::I3,
    Param::M2,
    Param::A2,
    Param::I2,
    Param::Fv1,
    Param::Fv2,
    Param::Fv3,
    Param::Fc1,
    Param::Fc2,
    Param::Fc3,
];

/// The scale of a change of `p` when its nominal value is zero.
fn floor(p: Param) -> f64 {
    match p {
        Param::M0 | Param::Mp | Param::M1 | Param::M2 => 0.1,
        Param::A1 | Param::A2 => 0.01,
        Param::I1 | Param::I2 | Param::I3 => 1e-3,
        _ => 0.1, // friction, N m s/rad or N m
    }
}

/// The ranges a user sets for free parameters (`delta identify --bounds
/// FILE`): a TOML table of `name = [min, max]` (docs/model.md names, `inf`
/// for no upper bound), each inside the parameter's physical range.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bounds {
    ranges: Vec<(Param, f64, f64)>,
}

impl Bounds {
    /// The bounds in `text`, the contents of the file called `file`, for the
    /// nominal robot `nominal`; every error names the file and the key.
    pub fn parse(file: &str, text: &str, nominal: &Params) -> Result<Bounds, String> {
        let table: toml::Table = toml::from_str(text).map_err(|e| format!("{file}: {}", e.to_string().trim_end()))?;
        let free: Vec<&str> = FREE.iter().map(|p| p.name()).collect();
        let mut ranges = Vec::new();
        for (key, value) in &table {
            let at = format!("{file}: {key}");
            let p = Param::from_name(key).ok_or(format!("{at}: not a parameter (docs/model.md section 2)"))?;
            if !FREE.contains(&p) {
                return Err(format!("{at}: identification does not change it (it changes {})", free.join(", ")));
            }
            let number = |v: &toml::Value| v.as_float().or(v.as_integer().map(|i| i as f64));
            let pair = value.as_array().filter(|a| a.len() == 2).and_then(|a| Some((number(&a[0])?, number(&a[1])?)));
            let (lo, hi) = pair.ok_or(format!("{at}: give [min, max], two numbers"))?;
            if !(lo.is_finite() && !hi.is_nan() && lo <= hi) {
                return Err(format!("{at}: [{lo}, {hi}] is not a range (a finite min, not above max)"));
            }
            let (plo, phi) = bound(nominal, p);
            if hi < plo || lo > phi {
                return Err(format!(
                    "{at}: [{lo}, {hi}] holds no physical value (the physical range is [{plo}, {phi}])"
                ));
            }
            ranges.push((p, lo, hi));
        }
        Ok(Bounds { ranges })
    }

    /// The user's range for `p`, if the file gives one.
    pub fn get(&self, p: Param) -> Option<(f64, f64)> {
        self.ranges.iter().find(|r| r.0 == p).map(|r| (r.1, r.2))
    }

    /// The physical range of `p` narrowed to the user's.
    fn narrow(&self, p: Param, (lo, hi): (f64, f64)) -> (f64, f64) {
        self.get(p).map_or((lo, hi), |(a, b)| (lo.max(a), hi.min(b)))
    }
}

/// The physical range `p` is held in.
fn bound(nominal: &Params, p: Param) -> (f64, f64) {
    match p {
        Param::M0 | Param::M1 | Param::M2 => (1e-3 * nominal.get(p), f64::INFINITY),
        Param::A1 => (0.0, nominal.l1),
        Param::A2 => (0.0, nominal.l2),
        _ => (0.0, f64::INFINITY),
    }
}

/// `K phi(p) - theta`.
fn residual(base: &BaseParams, p: &Params, theta: &[f64]) -> Vec<f64> {
    base.values(&standard_values(p)).iter().zip(theta).map(|(a, b)| a - b).collect()
}

/// `d (K phi)_row / d name` at `p`.
fn derivative(base: &BaseParams, p: &Params, name: Param, row: usize) -> f64 {
    STANDARD
        .iter()
        .enumerate()
        .map(|(c, s)| {
            let k = base.k[row][c];
            if k == 0.0 {
                return 0.0;
            }
            let d = match s.lever {
                None if s.factor == name => 1.0,
                None => 0.0,
                Some((lever, n)) => {
                    let (f, l) = (p.get(s.factor), p.get(lever));
                    if s.factor == name {
                        l.powi(n as i32)
                    } else if lever == name {
                        f64::from(n) * f * l.powi(n as i32 - 1)
                    } else {
                        0.0
                    }
                }
            };
            k * d
        })
        .sum()
}
