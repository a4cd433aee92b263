#![forbid(unsafe_code)]
//! The model interface that every FMU of the workspace implements, and the simulation
//! built on it.
//!
//! * [`HybridModel`]: a model's states with nominal sizes, derivatives, event indicators,
//!   discrete update, outputs and parameters, in pure Rust;
//! * [`Simulation`]: a model with its time and states; the Model Exchange operations
//!   (set time and states, derivatives, event update) and the Co-Simulation step on top of
//!   `stiff-ode` (Radau IIA with events, or fixed-step RK4), with the checks every FMU
//!   shares (input ramps inside their ranges, state bytes that re-serialize exactly and hold
//!   values inside their ranges, finite output derivatives);
//! * [`bounds`]: declared ranges with rounding at the bounds.
//!
//! The FMI layer (`fmi2-cs`) forwards the C API to a [`Simulation`]; nothing here knows
//! about FFI.

pub mod bounds;
pub mod model;
pub mod simulation;
pub mod variables;

pub use model::{
    At, Description, HybridModel, Jacobian, MAX_INPUTS, ModelResult, OutputPartials, SolverChoice,
    StateVar,
};
pub use simulation::{EventUpdate, MAX_LOGGED_SWITCHES, Simulation, StepError, Switch, Switches};
pub use variables::{Causality, VarInfo, VarType, Variability};
