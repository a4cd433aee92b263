//! Which FMU a fuzz target runs against: the environment variable `FUZZ_FMU` (`valve`, the
//! default, `piston-pump`, `accumulator` or `needle-valve`; scripts/reliability runs each),
//! with the model types and the Co-Simulation start of each.

/// The valve.
pub type Valve = pc_flow_control_valve::ValveFmu;
/// The piston pump.
pub type Pump = hybrid_model::Simulation<piston_pump::model::Pump, 1>;
/// The pressure node.
pub type Node = hybrid_model::Simulation<accumulator::model::Node, 1>;
/// The needle valve.
pub type Needle = hybrid_model::Simulation<needle_valve::model::NeedleValve, 0>;

/// An FMU of the workspace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Which {
    /// [`Valve`].
    Valve,
    /// [`Pump`].
    Pump,
    /// [`Node`].
    Node,
    /// [`Needle`].
    Needle,
}

/// `FUZZ_FMU`, read once; panics on an unknown name.
pub fn which() -> Which {
    static WHICH: std::sync::OnceLock<Which> = std::sync::OnceLock::new();
    *WHICH.get_or_init(|| match std::env::var("FUZZ_FMU").as_deref() {
        Err(_) | Ok("valve") => Which::Valve,
        Ok("piston-pump") => Which::Pump,
        Ok("accumulator") => Which::Node,
        Ok("needle-valve") => Which::Needle,
        Ok(other) => panic!(
            "FUZZ_FMU={other}: expected valve, piston-pump, accumulator or needle-valve"
        ),
    })
}

/// The Reals set before and after initialization for the base state of `state_bytes` (as
/// the FMUs' tests set them).
pub fn base_inputs(w: Which) -> (&'static [(&'static str, f64)], &'static [(&'static str, f64)]) {
    match w {
        Which::Valve => (&[("p_u", 2.1e6)], &[("p_u", 14.1e6)]),
        Which::Pump => (&[("p", 10e6)], &[("p", 12e6)]),
        Which::Node => (&[("q_in", 2e-4), ("q_out1", 1e-4)], &[("q_in", 3e-4)]),
        Which::Needle => (&[("p_u", 2e6), ("opening", 0.3)], &[("p_u", 4e6)]),
    }
}
