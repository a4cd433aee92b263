//! The reference run of the consistency checks: whatever a test did to an instance, resetting
//! it (or restoring a state saved before) must give an instance that reproduces this run bit
//! for bit. The run starts in the steady state at 2 MPa gauge inlet pressure and steps the
//! inlet to 14 MPa, closes the needle, steps the inlet back and raises the outlet, so that the
//! integrator, the stops and the output formulas are all exercised.

use std::sync::OnceLock;

use fmi2_cs::Status;
use fmi2_cs::sys;

use super::c_fmu::{CFmu, bits, vr};

/// Steps of the run.
pub const STEPS: usize = 40;
/// Communication step, s.
pub const H: f64 = 1e-4;
/// Inlet pressure at initialization, Pa (2 MPa gauge).
pub const P_U0: f64 = 2.1e6;

/// The input set before step `k`, if any.
fn input_before(k: usize) -> Option<(&'static str, f64)> {
    match k {
        0 => Some(("p_u", 14.1e6)),
        15 => Some(("h_c", 1.5e-3)),
        25 => Some(("p_u", 2.1e6)),
        30 => Some(("p_d", 1.1e6)),
        _ => None,
    }
}

/// Output bits after each step of the run from stepComplete at `t = 0` (as left by
/// `CFmu::init(P_U0)`), or the first failure.
pub fn continue_run(f: &CFmu) -> Result<Vec<Vec<u64>>, String> {
    let mut trace = Vec::with_capacity(STEPS);
    for k in 0..STEPS {
        if let Some((name, x)) = input_before(k) {
            let s = f.set_real(&[vr(name)], &[x]);
            if s != Status::Ok {
                return Err(format!(
                    "step {k}: fmi2SetReal({name}) = {s}: {:?}",
                    f.take_log()
                ));
            }
        }
        let s = f.do_step(k as f64 * H, H);
        if s != Status::Ok {
            return Err(format!("step {k}: fmi2DoStep = {s}: {:?}", f.take_log()));
        }
        let (s, out) = f.get_real(&super::c_fmu::real_output_vrs());
        if s != Status::Ok {
            return Err(format!("step {k}: fmi2GetReal = {s}: {:?}", f.take_log()));
        }
        trace.push(bits(&out));
    }
    Ok(trace)
}

/// The whole run from instantiated.
pub fn full_run(f: &CFmu) -> Result<Vec<Vec<u64>>, String> {
    let s = [
        f.setup(0.0),
        f.set_real(&[vr("p_u")], &[P_U0]),
        f.enter(),
        f.exit(),
    ];
    if s.iter().any(|s| *s != Status::Ok) {
        return Err(format!("initialization {s:?}: {:?}", f.take_log()));
    }
    continue_run(f)
}

/// The run on a fresh instance (computed once per test process).
pub fn expected() -> &'static [Vec<u64>] {
    static TRACE: OnceLock<Vec<Vec<u64>>> = OnceLock::new();
    TRACE.get_or_init(|| full_run(&CFmu::new()).expect("the reference run works"))
}

/// Asserts that `fmi2Reset` brings `f` back to an instance that reproduces the run.
pub fn assert_reset_reproduces(f: &CFmu, what: &str) {
    assert_eq!(
        f.reset(),
        Status::Ok,
        "{what}: fmi2Reset: {:?}",
        f.take_log()
    );
    let trace = full_run(f).unwrap_or_else(|e| panic!("{what}: after fmi2Reset: {e}"));
    assert!(
        trace == expected(),
        "{what}: after fmi2Reset the run differs from the reference"
    );
}

/// Asserts that restoring `state` (saved in stepComplete right after `init(P_U0)`, or in
/// instantiated if `from_start`) reproduces the run.
pub fn assert_restore_reproduces(f: &CFmu, state: sys::fmi2FMUstate, from_start: bool, what: &str) {
    assert_eq!(
        f.set_state(state),
        Status::Ok,
        "{what}: fmi2SetFMUstate: {:?}",
        f.take_log()
    );
    let trace = if from_start {
        full_run(f)
    } else {
        continue_run(f)
    }
    .unwrap_or_else(|e| panic!("{what}: after fmi2SetFMUstate: {e}"));
    assert!(
        trace == expected(),
        "{what}: after fmi2SetFMUstate the run differs from the reference"
    );
}
