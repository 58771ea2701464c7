//! The files the commands read and write: CSV read as named columns, the
//! trajectory files of every state form, torque logs and state files, the
//! check that an output is not an input, the form numbers are written in, and the progress bar of long runs, and the plausibility checks on
//! what files give (degrees for radians, milliseconds for seconds).

pub mod columns;
pub mod logs;
pub mod numbers;
pub mod outputs;
pub mod plausible;
pub mod progress;
pub mod trajectory_csv;
