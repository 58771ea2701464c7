//! The `delta` commands: each module reads its arguments (`crate::cli`),
//! files (`crate::io`) and numbers (`crate::lab`, the generated and
//! hand-derived models), and returns the exit code, or `Err` for an
//! unusable argument or file (exit 2).

pub mod base_params;
pub mod compare;
pub mod identify;
pub mod ops;
pub mod plot;
pub mod simulate;
pub mod smooth;
pub mod torque;
pub mod trajectory;
