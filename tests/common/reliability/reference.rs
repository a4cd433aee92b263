//! The reference run of the consistency checks: whatever a test did to an instance, resetting
//! it (or restoring a state saved before) must give an instance that reproduces this run bit
//! for bit. The run starts in the steady state at 2 MPa gauge inlet pressure and steps the
//! inlet to 14 MPa, closes the needle, steps the inlet back and raises the outlet, so that the
//! integrator, the stops and the output formulas are all exercised. [`Run`] describes such a
//! run for any FMU and either interface type (the call catalog has one per FMU and type).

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

/// The valve's Co-Simulation run (see the module documentation).
pub fn valve_run() -> Run {
    Run {
        label: "valve-cs",
        model_exchange: false,
        init: vec![("p_u", P_U0)],
        inputs: vec![
            (0, "p_u", 14.1e6),
            (15, "h_c", 1.5e-3),
            (25, "p_u", 2.1e6),
            (30, "p_d", 1.1e6),
        ],
        steps: STEPS,
        h: H,
    }
}

/// Output bits after each step of the valve's run from stepComplete at `t = 0` (as left by
/// `CFmu::init(P_U0)`), or the first failure.
pub fn continue_run(f: &CFmu) -> Result<Vec<Vec<u64>>, String> {
    continue_run_of(f, &valve_run())
}

/// The valve's whole run from instantiated.
pub fn full_run(f: &CFmu) -> Result<Vec<Vec<u64>>, String> {
    full_run_of(f, &valve_run())
}

/// The valve's run on a fresh instance (computed once per test process).
pub fn expected() -> &'static [Vec<u64>] {
    static TRACE: OnceLock<Vec<Vec<u64>>> = OnceLock::new();
    TRACE.get_or_init(|| expected_of(&valve_run()))
}

/// Asserts that `fmi2Reset` brings `f` back to an instance that reproduces the valve's run.
pub fn assert_reset_reproduces(f: &CFmu, what: &str) {
    assert_reset_reproduces_run(f, &valve_run(), what);
}

/// Asserts that restoring `state` (saved in stepComplete right after `init(P_U0)`, or in
/// instantiated if `from_start`) reproduces the valve's run.
pub fn assert_restore_reproduces(f: &CFmu, state: sys::fmi2FMUstate, from_start: bool, what: &str) {
    assert_restore_reproduces_run(f, state, from_start, &valve_run(), what);
}

/// A reference run of any FMU ([`super::c_fmu::use_fmu`]) in either interface type: the
/// inputs set before `fmi2EnterInitializationMode`, the inputs changed before some steps, and
/// the step. Co-Simulation steps with `fmi2DoStep`; Model Exchange integrates in
/// continuousTimeMode with explicit Euler steps (`fmi2SetTime`, `fmi2SetContinuousStates`,
/// `fmi2CompletedIntegratorStep`, an event iteration where the FMU asks for one) and sets the
/// inputs there. The trace holds the outputs (and, in Model Exchange, the states and
/// derivatives) after every step.
#[derive(Debug, Clone)]
pub struct Run {
    /// What the run is (the key of [`expected_of`]).
    pub label: &'static str,
    /// Model Exchange (else Co-Simulation).
    pub model_exchange: bool,
    /// Inputs set in instantiated, before initialization.
    pub init: Vec<(&'static str, f64)>,
    /// `(k, name, value)`: the input set before step `k`.
    pub inputs: Vec<(usize, &'static str, f64)>,
    /// Steps of the run.
    pub steps: usize,
    /// Step size, s.
    pub h: f64,
}

/// Output (and state) bits after each step of `run` from the point right after
/// initialization (stepComplete, or continuousTimeMode, at `t = 0`), or the first failure.
pub fn continue_run_of(f: &CFmu, run: &Run) -> Result<Vec<Vec<u64>>, String> {
    let fail = |k: usize, what: &str, s: Status| {
        Err(format!("step {k}: {what} = {s}: {:?}", f.take_log()))
    };
    let outs = super::c_fmu::real_output_vrs();
    let mut trace = Vec::with_capacity(run.steps);
    for k in 0..run.steps {
        for (_, name, x) in run.inputs.iter().filter(|(at, _, _)| *at == k) {
            let s = f.set_real(&[vr(name)], &[*x]);
            if s != Status::Ok {
                return fail(k, &format!("fmi2SetReal({name})"), s);
            }
        }
        let mut row = Vec::new();
        if run.model_exchange {
            let (s, x) = f.get_x();
            if s != Status::Ok {
                return fail(k, "fmi2GetContinuousStates", s);
            }
            let (s, dx) = f.get_dx();
            if s != Status::Ok {
                return fail(k, "fmi2GetDerivatives", s);
            }
            let x: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + run.h * d).collect();
            let s = f.set_time((k + 1) as f64 * run.h);
            if s != Status::Ok {
                return fail(k, "fmi2SetTime", s);
            }
            let s = f.set_x(&x);
            if s != Status::Ok {
                return fail(k, "fmi2SetContinuousStates", s);
            }
            let (s, event) = f.completed();
            if s != Status::Ok {
                return fail(k, "fmi2CompletedIntegratorStep", s);
            }
            if event {
                for (what, s) in [
                    ("fmi2EnterEventMode", f.enter_event()),
                    ("fmi2NewDiscreteStates", f.iterate()),
                    ("fmi2EnterContinuousTimeMode", f.enter_ct()),
                ] {
                    if s != Status::Ok {
                        return fail(k, what, s);
                    }
                }
            }
            row.extend(bits(&f.get_x().1));
            row.extend(bits(&f.get_dx().1));
        } else {
            let s = f.do_step(k as f64 * run.h, run.h);
            if s != Status::Ok {
                return fail(k, "fmi2DoStep", s);
            }
        }
        let (s, out) = f.get_real(&outs);
        if s != Status::Ok {
            return fail(k, "fmi2GetReal", s);
        }
        row.extend(bits(&out));
        trace.push(row);
    }
    Ok(trace)
}

/// Initializes `f` (in instantiated) for `run`: the inputs, `fmi2SetupExperiment`,
/// initialization and, in Model Exchange, the event iteration and
/// `fmi2EnterContinuousTimeMode`; the first failure.
pub fn initialize_for(f: &CFmu, run: &Run) -> Result<(), String> {
    let mut steps = vec![("fmi2SetupExperiment", f.setup(0.0))];
    for (name, x) in &run.init {
        steps.push(("fmi2SetReal", f.set_real(&[vr(name)], &[*x])));
    }
    steps.push(("fmi2EnterInitializationMode", f.enter()));
    steps.push(("fmi2ExitInitializationMode", f.exit()));
    if run.model_exchange {
        steps.push(("fmi2NewDiscreteStates", f.iterate()));
        steps.push(("fmi2EnterContinuousTimeMode", f.enter_ct()));
    }
    match steps.iter().find(|(_, s)| *s != Status::Ok) {
        Some((what, s)) => Err(format!("initialization: {what} = {s}: {:?}", f.take_log())),
        None => Ok(()),
    }
}

/// The whole run from instantiated.
pub fn full_run_of(f: &CFmu, run: &Run) -> Result<Vec<Vec<u64>>, String> {
    initialize_for(f, run)?;
    continue_run_of(f, run)
}

/// The run on a fresh instance of the type of `run` (computed once per test process and
/// run label).
pub fn expected_of(run: &Run) -> Vec<Vec<u64>> {
    /// Output bits per step.
    type Trace = Vec<Vec<u64>>;
    static TRACES: std::sync::Mutex<Vec<(&'static str, Trace)>> = std::sync::Mutex::new(Vec::new());
    let mut traces = TRACES
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some((_, t)) = traces.iter().find(|(l, _)| *l == run.label) {
        return t.clone();
    }
    let f = CFmu::instantiate(&super::c_fmu::InstantiateArgs {
        fmu_type: if run.model_exchange {
            sys::fmi2Type_fmi2ModelExchange
        } else {
            sys::fmi2Type_fmi2CoSimulation
        },
        ..Default::default()
    })
    .unwrap_or_else(|log| panic!("{}: fmi2Instantiate: {log:?}", run.label));
    let t =
        full_run_of(&f, run).unwrap_or_else(|e| panic!("{}: the reference run: {e}", run.label));
    traces.push((run.label, t.clone()));
    t
}

/// Asserts that `fmi2Reset` brings `f` back to an instance that reproduces `run`.
pub fn assert_reset_reproduces_run(f: &CFmu, run: &Run, what: &str) {
    assert_eq!(
        f.reset(),
        Status::Ok,
        "{what}: fmi2Reset: {:?}",
        f.take_log()
    );
    let trace = full_run_of(f, run).unwrap_or_else(|e| panic!("{what}: after fmi2Reset: {e}"));
    assert!(
        trace == expected_of(run),
        "{what}: after fmi2Reset the run differs from the reference"
    );
}

/// Asserts that restoring `state` (saved right after initialization for `run`, or in
/// instantiated if `from_start`) reproduces `run`.
pub fn assert_restore_reproduces_run(
    f: &CFmu,
    state: sys::fmi2FMUstate,
    from_start: bool,
    run: &Run,
    what: &str,
) {
    assert_eq!(
        f.set_state(state),
        Status::Ok,
        "{what}: fmi2SetFMUstate: {:?}",
        f.take_log()
    );
    let trace = if from_start {
        full_run_of(f, run)
    } else {
        continue_run_of(f, run)
    }
    .unwrap_or_else(|e| panic!("{what}: after fmi2SetFMUstate: {e}"));
    assert!(
        trace == expected_of(run),
        "{what}: after fmi2SetFMUstate the run differs from the reference"
    );
}
