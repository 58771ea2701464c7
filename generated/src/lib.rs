//! Generated code placeholder
