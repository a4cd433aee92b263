//! The Co-Simulation state machine through the C API: calls in the wrong state, the access
//! rules of setters and getters, the error state, discarded steps, time checks.

#[path = "support/recorder.rs"]
mod recorder;
#[path = "support/toy.rs"]
mod toy;

use fmi2_cs::sys;
use toy::*;

#[test]
fn step_before_initialization_is_an_error_and_only_reset_helps() {
    let fmu = Fmu::new("early");
    assert_eq!(fmu.step(0.0, 0.1), ERROR);
    fmu.assert_error_logged(&[
        "fmi2DoStep",
        "not allowed in state instantiated",
        "stepComplete",
    ]);
    // Now in state error: setting and stepping are refused, reading is allowed.
    assert_eq!(fmu.set_real(U, 1.0), ERROR);
    fmu.assert_error_logged(&["fmi2SetReal", "state error"]);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(fmu.c), ERROR);
        fmu.assert_error_logged(&["fmi2EnterInitializationMode", "state error"]);
        assert_eq!(fmi2Terminate(fmu.c), ERROR);
    }
    assert_eq!(fmu.get_real(TAU).0, OK);
    assert_eq!(fmu.reset(), OK);
    fmu.init(0.0);
    assert_eq!(fmu.step(0.0, 0.1), OK);
}

#[test]
fn calls_in_the_wrong_state_name_function_and_state() {
    // (function, how to call it, state it is called in)
    type Call = fn(&Fmu) -> sys::fmi2Status;
    let cases: [(&str, Call, &str); 6] = [
        // SAFETY (all): a live instance.
        (
            "fmi2ExitInitializationMode",
            |f| unsafe { fmi2ExitInitializationMode(f.c) },
            "instantiated",
        ),
        (
            "fmi2Terminate",
            |f| unsafe { fmi2Terminate(f.c) },
            "instantiated",
        ),
        (
            "fmi2GetStatus",
            |f| {
                let mut s = 0;
                unsafe { fmi2GetStatus(f.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut s) }
            },
            "instantiated",
        ),
        (
            "fmi2GetRealOutputDerivatives",
            |f| {
                let (o, mut x) = (1, 0.0);
                unsafe { fmi2GetRealOutputDerivatives(f.c, &Y, 1, &o, &mut x) }
            },
            "instantiated",
        ),
        (
            "fmi2GetDirectionalDerivative",
            |f| {
                let (s, mut x) = (1.0, 0.0);
                unsafe { fmi2GetDirectionalDerivative(f.c, &Z, 1, &U, 1, &s, &mut x) }
            },
            "instantiated",
        ),
        (
            "fmi2SetupExperiment",
            |f| {
                f.init(0.0);
                unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) }
            },
            "stepComplete",
        ),
    ];
    for (name, call, state) in cases {
        let fmu = Fmu::new(name);
        assert_eq!(call(&fmu), ERROR, "{name}");
        fmu.assert_error_logged(&[name, &format!("not allowed in state {state}")]);
    }

    // Enter twice, exit twice.
    let fmu = Fmu::new("twice");
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), ERROR);
        fmu.assert_error_logged(&["fmi2EnterInitializationMode", "initializationMode"]);
    }
}

#[test]
fn setter_rules_by_causality_and_variability() {
    let fmu = Fmu::new("rules");
    // instantiated: parameters and inputs yes, outputs/constants/locals no.
    assert_eq!(fmu.set_real(TAU, 2.0), OK);
    assert_eq!(fmu.set_real(Y, 1.0), ERROR);
    fmu.assert_error_logged(&["fmi2SetReal", "y (continuous output) can never be set"]);
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.set_real(ONE, 2.0), ERROR);
    fmu.assert_error_logged(&["fmi2SetReal", "one (constant) can never be set"]);
    assert_eq!(fmu.reset(), OK);

    // initializationMode: a fixed parameter still yes.
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    }
    assert_eq!(fmu.set_real(TAU, 3.0), OK);
    assert_eq!(fmu.set_integer(SUBSTEPS, 2), OK);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2ExitInitializationMode(fmu.c), OK) };

    // stepComplete: tunable parameter and input yes, fixed parameter no.
    assert_eq!(fmu.set_real(K, 1.5), OK);
    assert_eq!(fmu.set_real(U, 1.5), OK);
    assert_eq!(fmu.set_real(TAU, 4.0), ERROR);
    fmu.assert_error_logged(&[
        "fmi2SetReal",
        "tau (fixed parameter) cannot be set in state stepComplete",
        "only in instantiated, initializationMode",
    ]);
    assert_eq!(fmu.reset(), OK);
    fmu.init(0.0);
    assert_eq!(fmu.set_integer(SUBSTEPS, 3), ERROR);
    fmu.assert_error_logged(&["fmi2SetInteger", "substeps (fixed parameter)"]);
}

#[test]
fn getter_rules_before_initialization() {
    let fmu = Fmu::new("get");
    assert_eq!(fmu.get_real(TAU).0, OK);
    assert_eq!(fmu.get_real(U).0, OK);
    assert_eq!(fmu.get_real(Y).0, ERROR);
    fmu.assert_error_logged(&["fmi2GetReal", "y (continuous output) has no value before"]);
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.get_integer(STEPS).0, ERROR);
    fmu.assert_error_logged(&["fmi2GetInteger", "steps"]);
    assert_eq!(fmu.reset(), OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
    }
    assert_eq!(fmu.get_real(Y).0, OK);
    assert_eq!(fmu.get_string(RESOURCE).0, OK);
}

#[test]
fn error_state_allows_restoring_a_saved_state() {
    let fmu = Fmu::new("restore");
    fmu.init(0.0);
    assert_eq!(fmu.set_real(U, 1.0), OK);
    let mut state: sys::fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance, valid pointers.
    unsafe {
        assert_eq!(fmi2GetFMUstate(fmu.c, &mut state), OK);
        assert_eq!(fmu.set_real(U, 1e9), ERROR);
        fmu.log();
        assert_eq!(fmu.step(0.0, 0.1), ERROR, "error state");
        assert_eq!(fmi2SetFMUstate(fmu.c, state), OK);
        assert_eq!(fmu.step(0.0, 0.1), OK);
        assert_eq!(fmu.real(Y), lag(0.0, 2.0, 1.0, 1.0, 0.1));
        assert_eq!(fmi2FreeFMUstate(fmu.c, &mut state), OK);
    }
}

#[test]
fn discarded_step_goes_to_step_failed() {
    let fmu = Fmu::new("discard");
    fmu.init(0.0);
    assert_eq!(fmu.set_real(U, 1.0), OK);
    assert_eq!(fmu.step(0.0, 0.1), OK);
    let y_before = fmu.real(Y);
    assert_eq!(fmu.set_real(FAIL_ABOVE, 0.2), OK);
    assert_eq!(fmu.step(0.1, 0.1), DISCARD);
    let log = fmu.log();
    assert!(
        log.iter().any(|r| r.status == DISCARD
            && r.category == "logStatusDiscard"
            && r.message.contains("fmi2DoStep: y = ")
            && r.message.contains("fail_above = 0.2")),
        "{log:#?}"
    );
    assert_eq!(fmu.real(Y), y_before, "state unchanged");
    // SAFETY: live instance, valid pointers.
    unsafe {
        let mut last = 0.0;
        assert_eq!(
            fmi2GetRealStatus(fmu.c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut last),
            OK
        );
        assert_eq!(last, 0.1);
        let mut term = 1;
        assert_eq!(
            fmi2GetBooleanStatus(fmu.c, sys::fmi2StatusKind_fmi2Terminated, &mut term),
            OK
        );
        assert_eq!(term, 0);
        let mut st = 0;
        assert_eq!(
            fmi2GetStatus(fmu.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut st),
            OK
        );
        assert_eq!(st, DISCARD);
        // stepFailed: no further step, no setting; terminate is fine.
        assert_eq!(fmu.step(0.1, 0.05), ERROR);
        fmu.assert_error_logged(&["fmi2DoStep", "stepFailed"]);
    }
    assert_eq!(fmu.reset(), OK);
    fmu.init(0.0);
    assert_eq!(fmu.set_real(FAIL_ABOVE, 0.0), OK);
    assert_eq!(fmu.set_real(U, 1.0), OK);
    assert_eq!(fmu.step(0.0, 0.1), DISCARD);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Terminate(fmu.c), OK) };
}

#[test]
fn communication_point_and_step_size_checks() {
    let fmu = Fmu::new("time");
    fmu.init(1.0);
    assert_eq!(fmu.step(0.0, 0.1), ERROR);
    fmu.assert_error_logged(&[
        "fmi2DoStep",
        "currentCommunicationPoint = 0",
        "time of the instance, 1",
    ]);
    for (t, h, needle) in [
        (1.0, 0.0, "communicationStepSize = 0"),
        (1.0, -0.1, "communicationStepSize = -0.1"),
        (1.0, f64::NAN, "communicationStepSize = NaN"),
        (1.0, f64::INFINITY, "communicationStepSize = inf"),
        (f64::NAN, 0.1, "currentCommunicationPoint = NaN"),
        (1.0 + 1e-6, 0.1, "does not match"),
    ] {
        assert_eq!(fmu.reset(), OK);
        fmu.init(1.0);
        assert_eq!(fmu.step(t, h), ERROR, "{t} {h}");
        fmu.assert_error_logged(&["fmi2DoStep", needle]);
    }
    // Tiny rounding differences are accepted, in both directions.
    assert_eq!(fmu.reset(), OK);
    fmu.init(1.0);
    assert_eq!(fmu.step(1.0 + 1e-12, 0.1), OK);
    assert_eq!(fmu.step(1.1 - 1e-12, 0.1), OK);
}

#[test]
fn long_run_with_drifting_master_clock_is_accepted() {
    let fmu = Fmu::new("drift");
    fmu.init(0.0);
    // The master computes t = k * h, the FMU accumulates t + h: they drift apart by rounding.
    let h = 1e-3;
    let mut fmu_clock = 0.0f64;
    let mut max_drift = 0.0f64;
    for k in 0..100_000u32 {
        let t = f64::from(k) * h;
        max_drift = max_drift.max((t - fmu_clock).abs());
        assert_eq!(fmu.step(t, h), OK, "step {k} at t = {t}");
        fmu_clock += h;
    }
    assert!(
        max_drift > 0.0,
        "the clocks did drift apart, so the tolerance was needed"
    );
}

#[test]
fn stop_time_is_enforced_with_tolerance() {
    let fmu = Fmu::new("stop");
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 1, 0.3), OK);
        assert_eq!(fmi2EnterInitializationMode(fmu.c), OK);
        assert_eq!(fmi2ExitInitializationMode(fmu.c), OK);
    }
    assert_eq!(fmu.step(0.0, 0.1), OK);
    assert_eq!(fmu.step(0.1, 0.1), OK);
    assert_eq!(
        fmu.step(0.2, 0.1),
        OK,
        "0.2 + 0.1 = 0.30000000000000004 is within tolerance"
    );
    assert_eq!(fmu.step(0.30000000000000004, 0.1), ERROR);
    fmu.assert_error_logged(&["fmi2DoStep", "after stopTime = 0.3"]);

    // Bad experiment setups.
    for (tol_def, tol, start, stop_def, stop, needle) in [
        (1, -1.0, 0.0, 0, 0.0, "tolerance = -1"),
        (0, 0.0, f64::NAN, 0, 0.0, "startTime = NaN"),
        (0, 0.0, 1.0, 1, 0.5, "stopTime = 0.5"),
    ] {
        assert_eq!(fmu.reset(), OK);
        // SAFETY: live instance.
        let s = unsafe { fmi2SetupExperiment(fmu.c, tol_def, tol, start, stop_def, stop) };
        assert_eq!(s, ERROR);
        fmu.assert_error_logged(&["fmi2SetupExperiment", needle]);
    }
}

#[test]
fn reset_restores_start_values_and_keeps_logging_settings() {
    let fmu = Fmu::new("reset");
    // SAFETY: live instance, valid arrays.
    unsafe {
        let cats = [c"logToy".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 1, cats.as_ptr()), OK);
    }
    assert_eq!(fmu.set_real(TAU, 5.0), OK);
    fmu.init(0.0);
    assert_eq!(fmu.set_real(U, 3.0), OK);
    assert_eq!(fmu.step(0.0, 1.0), OK);
    assert_eq!(fmu.reset(), OK);
    fmu.log();
    assert_eq!(fmu.real(TAU), 1.0);
    assert_eq!(fmu.real(U), 0.0);
    fmu.init(0.0);
    assert_eq!(fmu.real(Y), 0.0);
    assert_eq!(fmu.get_integer(STEPS), (OK, 0));
    let log = fmu.log();
    assert!(
        log.iter().any(|r| r.category == "logToy"),
        "logToy still on after reset: {log:#?}"
    );
    // Time restarts: a step from the old time is refused.
    assert_eq!(fmu.step(1.0, 0.1), ERROR);
}
