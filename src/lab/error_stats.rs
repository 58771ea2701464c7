//! Per-joint error statistics (error = actual - estimate, or reference -
//! plant), in the layout the paper's Tables 3-5 use: mean and standard
//! deviation per joint, with the mean absolute, RMS and largest absolute
//! error beside them.

use serde_json::{json, Value};

/// Statistics of three error series over the same rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorStats {
    /// Rows counted.
    pub rows: usize,
    /// Mean per joint.
    pub mean: [f64; 3],
    /// Population standard deviation per joint.
    pub std: [f64; 3],
    /// Mean absolute value per joint.
    pub mean_abs: [f64; 3],
    /// Root mean square per joint.
    pub rms: [f64; 3],
    /// Largest absolute value per joint.
    pub max_abs: [f64; 3],
}

impl ErrorStats {
    /// The statistics of `errors`, one `[e1, e2, e3]` per row; `None` when
    /// there are no rows.
    pub fn of(errors: &[[f64; 3]]) -> Option<ErrorStats> {
        if errors.is_empty() {
            return None;
        }
        let n = errors.len() as f64;
        let per = |f: &dyn Fn(f64) -> f64| [0, 1, 2].map(|j| errors.iter().map(|e| f(e[j])).sum::<f64>() / n);
        let mean = per(&|e| e);
        let mean_abs = per(&|e| e.abs());
        let rms = per(&|e| e * e).map(f64::sqrt);
        // Two passes: the deviations from the mean, not E[e^2] - mean^2,
        // which cancels when the mean dominates.
        let std = [0, 1, 2].map(|j| (errors.iter().map(|e| (e[j] - mean[j]).powi(2)).sum::<f64>() / n).sqrt());
        let max_abs = [0, 1, 2].map(|j| errors.iter().fold(0.0f64, |m, e| m.max(e[j].abs())));
        Some(ErrorStats { rows: errors.len(), mean, std, mean_abs, rms, max_abs })
    }

    /// `{"rows": N, "mean": [3], "std": [3], "mean_abs": [3], "rms": [3], "max_abs": [3]}`.
    pub fn json(&self) -> Value {
        json!({
            "rows": self.rows,
            "mean": self.mean,
            "std": self.std,
            "mean_abs": self.mean_abs,
            "rms": self.rms,
            "max_abs": self.max_abs,
        })
    }

    /// A table: one row per joint, the statistics in `unit`.
    pub fn table(&self, unit: &str) -> String {
        let mut s = format!(
            "joint  {:>12} {:>12} {:>12} {:>12} {:>12}   ({unit}, {} rows)\n",
            "mean", "std", "mean |e|", "rms", "max |e|", self.rows
        );
        for j in 0..3 {
            s += &format!(
                "{:<5}  {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}\n",
                j + 1,
                self.mean[j],
                self.std[j],
                self.mean_abs[j],
                self.rms[j],
                self.max_abs[j]
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_match_a_direct_computation() {
        let e = [[1.0, -2.0, 0.0], [3.0, 2.0, 0.0], [-1.0, 3.0, 0.0], [5.0, 1.0, 0.0]];
        let s = ErrorStats::of(&e).unwrap();
        assert_eq!(s.rows, 4);
        assert_eq!(s.mean, [2.0, 1.0, 0.0]);
        // Joint 1: deviations -1, 1, -3, 3: variance (1 + 1 + 9 + 9) / 4 = 5.
        assert!((s.std[0] - 5.0f64.sqrt()).abs() < 1e-15);
        assert_eq!(s.mean_abs[1], 2.0);
        assert!((s.rms[0] - 9.0f64.sqrt()).abs() < 1e-15);
        assert_eq!(s.max_abs, [5.0, 3.0, 0.0]);
        assert!(ErrorStats::of(&[]).is_none());
        let j = s.json();
        assert_eq!(j["rows"], 4);
        assert_eq!(j["max_abs"][1], 3.0);
    }
}
