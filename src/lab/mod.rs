//! The numerical work of the experiment commands, free of argument parsing
//! and files: trajectory planning and the excitation series, the smoother,
//! base parameters and the physical refit of identification, simulation
//! and the tracking experiment, and error statistics.

pub mod base_params;
pub mod error_stats;
pub mod excitation;
pub mod refit;
pub mod samples;
pub mod simulation;
pub mod smoother;
pub mod tracking;
pub mod trajectory;
