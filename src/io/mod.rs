//! The files the commands read and write: CSV read as named columns, the
//! trajectory files of every state form, torque logs and state files, the
//! check that an output is not an input, and the plausibility checks on
//! what files give (degrees for radians, milliseconds for seconds).

pub mod columns;
pub mod logs;
pub mod outputs;
pub mod plausible;
pub mod trajectory_csv;
