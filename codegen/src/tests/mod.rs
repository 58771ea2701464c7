//! Tests of the generator's internals that need more room than a module's
//! own `tests`: the optimiser end to end, and differentiation against
//! hyper-dual numbers on random expressions.

mod diff_properties;
mod optimizer;
mod rules;
