//! TableSource: an FMI 2.0 FMU (Model Exchange and Co-Simulation) of a piecewise-linear time
//! table whose breakpoints are parameters; the test rig's bypass schedule (`docs/RIG.md`).
//!
//! Layout: [`model`] is the table (pure Rust, equations in its documentation) as a
//! [`hybrid_model::HybridModel`]; [`fmu`] holds the generated model-description table and
//! exports the FMI functions of its [`hybrid_model::Simulation`].

#![warn(missing_docs)]

pub mod fmu;
pub mod model;
