//! The check of a parameter set that the emitted `prepare` makes before any
//! arithmetic, as a plan in no language: from the parameter table
//! (`delta_runtime::params`), so that a new parameter or rule reaches every
//! backend, and each backend only spells [`ParamCheck`].

use crate::signature::{Param, Relation, Rule, PARAMS, RELATIONS};

/// One comparison of the parameter check (docs/model.md section 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamCheck {
    /// `|p| <= PARAM_MAX`: a number, and not so large that the prepared
    /// products overflow. Every parameter's comes first, so that the rules
    /// after it compare only numbers.
    Bounded(Param),
    /// `p >= PARAM_MIN_POSITIVE`: a positive length, mass or gravity.
    Positive(Param),
    /// `p >= 0`: an inertia, a gear ratio or a friction coefficient.
    NonNegative(Param),
    /// `a < b`.
    Below(Param, Param),
    /// `a <= b`.
    AtMost(Param, Param),
}

/// Every comparison, in the order a backend joins them with its `and`: the
/// magnitudes, then each parameter's rule, then the relations.
pub fn param_checks() -> Vec<ParamCheck> {
    let mut checks: Vec<ParamCheck> = PARAMS.iter().map(|p| ParamCheck::Bounded(p.id)).collect();
    checks.extend(PARAMS.iter().map(|p| match p.rule {
        Rule::Positive => ParamCheck::Positive(p.id),
        Rule::NonNegative => ParamCheck::NonNegative(p.id),
    }));
    checks.extend(RELATIONS.iter().map(|r| match *r {
        Relation::Below(a, b) => ParamCheck::Below(a, b),
        Relation::AtMost(a, b) => ParamCheck::AtMost(a, b),
    }));
    checks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_is_bounded_before_any_rule() {
        let checks = param_checks();
        let first_rule = checks.iter().position(|c| !matches!(c, ParamCheck::Bounded(_))).unwrap();
        assert_eq!(first_rule, PARAMS.len());
        assert!(checks[first_rule..].iter().all(|c| !matches!(c, ParamCheck::Bounded(_))));
        assert_eq!(checks.len(), 2 * PARAMS.len() + RELATIONS.len());
    }
}
