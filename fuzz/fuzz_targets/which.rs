//! Which FMU a fuzz target runs against: the one feature of `fuzz/Cargo.toml` that is on
//! (`valve`, the default, `piston-pump`, `accumulator` or `needle-valve`; scripts/reliability
//! builds and runs each). One FMU per build: every FMU crate exports the same `fmi2*` C
//! symbols, so two of them do not link into one binary.

/// How many FMU features are on: exactly one must be.
const FMU_FEATURES: usize = cfg!(feature = "valve") as usize
    + cfg!(feature = "piston-pump") as usize
    + cfg!(feature = "accumulator") as usize
    + cfg!(feature = "needle-valve") as usize;
const _: () = assert!(
    FMU_FEATURES == 1,
    "turn on exactly one FMU feature (with --no-default-features for a rig FMU)"
);

/// The model of the FMU.
#[cfg(feature = "valve")]
pub type Model = pc_flow_control_valve::ValveFmu;
/// The model of the FMU.
#[cfg(feature = "piston-pump")]
pub type Model = hybrid_model::Simulation<piston_pump::model::Pump, 1>;
/// The model of the FMU.
#[cfg(feature = "accumulator")]
pub type Model = hybrid_model::Simulation<accumulator::model::Node, 1>;
/// The model of the FMU.
#[cfg(feature = "needle-valve")]
pub type Model = hybrid_model::Simulation<needle_valve::model::NeedleValve, 0>;

/// A Real input set by name.
type Set = &'static [(&'static str, f64)];

/// The Reals set before and after initialization for the base state of `state_bytes` (as
/// the FMUs' tests set them).
#[cfg(feature = "valve")]
pub const BASE_INPUTS: (Set, Set) = (&[("p_u", 2.1e6)], &[("p_u", 14.1e6)]);
/// The Reals set before and after initialization for the base state of `state_bytes`.
#[cfg(feature = "piston-pump")]
pub const BASE_INPUTS: (Set, Set) = (&[("p", 10e6)], &[("p", 12e6)]);
/// The Reals set before and after initialization for the base state of `state_bytes`.
#[cfg(feature = "accumulator")]
pub const BASE_INPUTS: (Set, Set) = (&[("q_in", 2e-4), ("q_out1", 1e-4)], &[("q_in", 3e-4)]);
/// The Reals set before and after initialization for the base state of `state_bytes`.
#[cfg(feature = "needle-valve")]
pub const BASE_INPUTS: (Set, Set) = (&[("p_u", 2e6), ("opening", 0.3)], &[("p_u", 4e6)]);
