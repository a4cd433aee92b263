//! HydraulicLine: an FMI 2.0 Co-Simulation FMU of a hydraulic line (hose or pipe) as a
//! transmission-line (TLM) element, with C-type ends: it gives the wave variable and the
//! characteristic impedance at each end and takes the flow the neighbour delivers.
//!
//! Layout: [`model`] is the physics (pure Rust, equations in its documentation) as a
//! [`hybrid_model::HybridModel`]; [`fmu`] holds the generated model-description table and
//! exports the FMI functions of its [`hybrid_model::Simulation`].

#![warn(missing_docs)]

pub mod fmu;
pub mod model;
