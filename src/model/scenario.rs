//! The paper's scenarios on the pure model, shared by tests, benchmarks and tools.
//!
//! Pressures here are absolute (Pa): the paper's gauge values plus [`P_ATM`].

use super::equations::InputValues;
use super::steady::{Branch, h_c_for_flow};
use super::valve::{SimError, Valve};
use super::variables::{Outputs, Parameters};

pub use hydraulics::units::{LPM, P_ATM};
/// Fig. 6: inlet pressure before the step and after 15 ms, Pa (2 MPa gauge).
pub const FIG6_P_LOW: f64 = 2e6 + P_ATM;
/// Fig. 6: inlet pressure from 0 to 15 ms, Pa (14 MPa gauge).
pub const FIG6_P_HIGH: f64 = 14e6 + P_ATM;
/// Fig. 6: time of the pressure fall, s.
pub const FIG6_T_FALL: f64 = 15e-3;
/// Fig. 6: end of the run, s.
pub const FIG6_T_END: f64 = 30e-3;
/// Fig. 6: initial flow, m^3/s (15 L/min).
pub const FIG6_Q0: f64 = 15.0 * LPM;

/// The paper's operating point: inlet 2 MPa above the outlet at atmosphere, needle opening
/// `h_c` (m).
pub fn inputs_at_2_mpa(h_c: f64) -> InputValues {
    InputValues {
        p_u: FIG6_P_LOW,
        p_d: P_ATM,
        h_c,
    }
}

/// A valve with parameters `p` in its steady state (centre branch) at
/// [`inputs_at_2_mpa`]`(h_c)`, and those inputs.
pub fn valve_at_2_mpa(p: Parameters, h_c: f64) -> Result<(Valve, InputValues), SimError> {
    let mut valve = Valve::new(p)?;
    let u = inputs_at_2_mpa(h_c);
    valve.initialize(0.0, u, true, Branch::Centre)?;
    Ok((valve, u))
}

/// The hard input jumps of the stress tests: the inlet steps to 14 MPa, to atmosphere (the
/// spool slams onto its left stop and the flow reverses) and back to 2 MPa, held for
/// [`STRESS_DROP_STEPS`] communication steps of [`STRESS_DROP_STEP_S`] each.
pub const STRESS_DROP_INLETS: [f64; 3] = [FIG6_P_HIGH, P_ATM, FIG6_P_LOW];
/// Communication steps per inlet pressure of [`run_stress_drop`].
pub const STRESS_DROP_STEPS: usize = 50;
/// Communication step of [`run_stress_drop`], s.
pub const STRESS_DROP_STEP_S: f64 = 2e-4;

/// Runs the jumps of [`STRESS_DROP_INLETS`] on an initialized valve whose other inputs are
/// `u`, calling `after_step` after every communication step. Allocation-free apart from what
/// `after_step` does.
pub fn run_stress_drop(
    valve: &mut Valve,
    u: InputValues,
    mut after_step: impl FnMut(&Valve),
) -> Result<(), SimError> {
    for p_u in STRESS_DROP_INLETS {
        valve.set_inputs(InputValues { p_u, ..u })?;
        for _ in 0..STRESS_DROP_STEPS {
            valve.advance(STRESS_DROP_STEP_S)?;
            after_step(valve);
        }
    }
    Ok(())
}

/// Outputs sampled at communication points.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Outputs at those times.
    pub out: Vec<Outputs>,
}

impl Trace {
    /// The largest `|q_d|` difference to `other` over common samples, m^3/s.
    pub fn max_q_d_difference(&self, other: &Trace) -> f64 {
        self.out
            .iter()
            .zip(&other.out)
            .map(|(a, b)| (a.q_d - b.q_d).abs())
            .fold(0.0, f64::max)
    }
}

/// The needle opening (m) that gives `q` (m^3/s) at a 2 MPa inlet-outlet difference, outlet at
/// atmosphere, with parameters `p`.
pub fn h_c_for_reference_flow(p: &Parameters, q: f64) -> Option<f64> {
    let g = super::geometry::Geometry::new(p).ok()?;
    h_c_for_flow(&g, &p.model, q, FIG6_P_LOW, P_ATM, 4e-3)
}

/// Runs the Fig. 6 scenario (inlet 2 -> 14 MPa at 0 s, back to 2 MPa at 15 ms, outlet at
/// atmosphere, from the steady state at `h_c`) in communication steps of `comm_step_s`.
pub fn run_fig6(p: &Parameters, h_c: f64, comm_step_s: f64) -> Result<(Trace, Valve), SimError> {
    let (mut valve, u0) = valve_at_2_mpa(*p, h_c)?;
    let n = (FIG6_T_END / comm_step_s).round() as usize;
    // Sized once: growing by reallocation would copy the samples again.
    let mut trace = Trace {
        t: Vec::with_capacity(n + 1),
        out: Vec::with_capacity(n + 1),
    };
    trace.t.push(0.0);
    trace.out.push(valve.outputs());
    for k in 0..n {
        let t = k as f64 * comm_step_s;
        let p_u = if t < FIG6_T_FALL - 0.5 * comm_step_s {
            FIG6_P_HIGH
        } else {
            FIG6_P_LOW
        };
        valve.set_inputs(InputValues { p_u, ..u0 })?;
        valve.advance(comm_step_s)?;
        trace.t.push((k + 1) as f64 * comm_step_s);
        trace.out.push(valve.outputs());
    }
    Ok((trace, valve))
}
