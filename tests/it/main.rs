//! The integration tests, as one binary: one link instead of thirty, and
//! one process, so that each model is optimised once per run (the
//! generator caches its optimised models per process) however many tests
//! emit it. `cargo test --test it <module>` runs one file's tests, e.g.
//! `cargo test --test it golden`.

mod common;

mod cli_chain;
mod cli_compare;
mod cli_extreme_rows;
mod cli_generate;
mod cli_help;
mod cli_identify;
mod cli_ops;
mod cli_plausibility;
mod cli_plot;
mod cli_simulate;
mod cli_smooth;
mod cli_torque;
mod cli_trajectory;
mod determinism;
mod docs_examples;
mod emitted_c;
mod emitted_st;
mod float_error_bound;
mod fpu_traps;
mod fuzz_readers;
mod generated_forms;
mod generated_forward;
mod generated_graph_sizes;
mod generated_matches_oracle;
mod generated_regressor;
mod generated_rust;
mod golden;
mod parameter_rules;
mod plcopen;
mod runtime_bad_input;
mod runtime_matches_oracle;
mod runtime_physics;
mod runtime_reference_vectors;
mod selftest;
mod simulation;
