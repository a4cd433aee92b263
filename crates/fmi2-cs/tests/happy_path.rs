//! Every FMI function once in a normal simulation, through the exported C functions.

#[path = "support/recorder.rs"]
mod recorder;
#[path = "support/toy.rs"]
mod toy;

use std::ffi::{CStr, CString};

use fmi2_cs::sys;
use toy::*;

#[test]
fn types_platform_and_version() {
    // SAFETY: no arguments.
    unsafe {
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_bytes(),
            b"default"
        );
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_bytes(), b"2.0");
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_bytes_with_nul(),
            sys::fmi2TypesPlatform
        );
        assert_eq!(
            CStr::from_ptr(fmi2GetVersion()).to_bytes_with_nul(),
            sys::fmi2Version
        );
    }
}

#[test]
fn every_function_in_a_normal_run() {
    let fmu = Fmu::with_logging("happy", true);
    let c = fmu.c;
    // SAFETY: a live instance and valid arrays throughout.
    unsafe {
        // Logging: all on, then only the model's category.
        let cats = [c"logToy".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(c, 1, 1, cats.as_ptr()), OK);
        assert_eq!(fmi2SetDebugLogging(c, 0, 0, std::ptr::null()), OK);
        assert_eq!(fmi2SetDebugLogging(c, 1, 1, cats.as_ptr()), OK);

        // Start values can be read before initialization (parameters, inputs, constants).
        assert_eq!(fmu.real(TAU), 1.0);
        assert_eq!(fmu.real(ONE), 1.0);

        assert_eq!(fmi2SetupExperiment(c, 1, 1e-6, 0.5, 1, 10.0), OK);
        // Parameters of every type in instantiated.
        let vrs = [TAU, K, U];
        let vals = [0.5, 3.0, 1.0];
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 3, vals.as_ptr()), OK);
        assert_eq!(fmu.set_integer(SUBSTEPS, 1), OK);
        let steady = 0;
        assert_eq!(fmi2SetBoolean(c, &STEADY, 1, &steady), OK);
        let label = CString::new("lag of 100%s %n").unwrap();
        let labels = [label.as_ptr()];
        assert_eq!(fmi2SetString(c, &LABEL, 1, labels.as_ptr()), OK);

        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmu.set_real(U, 2.0), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        let log = fmu.log();
        assert!(
            log.iter()
                .any(|r| r.category == "logToy" && r.message == "Toy happy: initialized y = 0"),
            "{log:#?}"
        );
        assert!(log.iter().all(|r| r.instance == "happy"));

        // Getters of every type.
        let mut out = [0.0; 3];
        assert_eq!(fmi2GetReal(c, vrs.as_ptr(), 3, out.as_mut_ptr()), OK);
        assert_eq!(out, [0.5, 3.0, 2.0]);
        assert_eq!(fmu.get_integer(SUBSTEPS), (OK, 1));
        let mut b = -1;
        assert_eq!(fmi2GetBoolean(c, &STEADY, 1, &mut b), OK);
        assert_eq!(b, sys::fmi2False as i32);
        assert_eq!(fmu.get_string(LABEL), (OK, "lag of 100%s %n".to_owned()));
        assert_eq!(
            fmu.get_string(RESOURCE),
            (OK, "/tmp/toy/resources".to_owned())
        );

        // Steps against the analytic solution.
        let h = 0.1;
        let mut t = 0.5;
        let mut y = 0.0;
        for _ in 0..5 {
            assert_eq!(fmu.step(t, h), OK);
            y = lag(y, 3.0, 2.0, 0.5, h);
            t += h;
        }
        assert_eq!(fmu.real(Y), y);
        assert_eq!(fmu.real(Z), 6.0 + y);
        assert_eq!(fmu.get_integer(STEPS), (OK, 5));

        // Tunable parameter and input in stepComplete.
        assert_eq!(fmu.set_real(K, 1.0), OK);
        assert_eq!(fmu.set_real(U, 0.0), OK);

        // Status functions.
        let mut st = 99;
        assert_eq!(
            fmi2GetStatus(c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut st),
            OK
        );
        assert_eq!(st, OK);
        let mut last = 0.0;
        assert_eq!(
            fmi2GetRealStatus(c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut last),
            OK
        );
        assert_eq!(last, t);
        let mut term = 7;
        assert_eq!(
            fmi2GetBooleanStatus(c, sys::fmi2StatusKind_fmi2Terminated, &mut term),
            OK
        );
        assert_eq!(term, 0);
        let mut i = 0;
        assert_eq!(
            fmi2GetIntegerStatus(c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut i),
            DISCARD
        );
        let mut s: sys::fmi2String = std::ptr::null();
        assert_eq!(
            fmi2GetStringStatus(c, sys::fmi2StatusKind_fmi2PendingStatus, &mut s),
            DISCARD
        );
        assert_eq!(
            fmi2GetStatus(c, sys::fmi2StatusKind_fmi2PendingStatus, &mut st),
            DISCARD
        );
        fmu.log();

        // Input and output derivatives.
        let order = 1;
        let du = 4.0;
        assert_eq!(fmi2SetRealInputDerivatives(c, &U, 1, &order, &du), OK);
        let mut dz = 0.0;
        assert_eq!(fmi2GetRealOutputDerivatives(c, &Z, 1, &order, &mut dz), OK);
        let y_now = fmu.real(Y);
        assert_eq!(dz, 1.0 * 4.0 + (0.0 - y_now) / 0.5);

        // Directional derivative dz/du = k = 1.
        let mut d = 0.0;
        let seed = 1.0;
        assert_eq!(
            fmi2GetDirectionalDerivative(c, &Z, 1, &U, 1, &seed, &mut d),
            OK
        );
        assert!((d - 1.0).abs() < 1e-8, "{d}");

        // FMU state: save, step, restore, step again: identical.
        let mut state: sys::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), OK);
        assert!(!state.is_null());
        assert_eq!(fmu.step(t, h), OK);
        let y1 = fmu.real(Y);
        assert_eq!(fmi2SetFMUstate(c, state), OK);
        assert_eq!(fmu.step(t, h), OK);
        assert_eq!(fmu.real(Y).to_bits(), y1.to_bits());

        // Serialization roundtrip.
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), OK);
        let mut bytes = vec![0 as sys::fmi2Byte; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
            OK
        );
        let mut copy: sys::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut copy),
            OK
        );
        assert!(!copy.is_null() && copy != state);
        assert_eq!(fmi2SetFMUstate(c, copy), OK);
        assert_eq!(fmu.step(t, h), OK);
        assert_eq!(fmu.real(Y).to_bits(), y1.to_bits());
        assert_eq!(fmi2FreeFMUstate(c, &mut state), OK);
        assert!(state.is_null());
        assert_eq!(fmi2FreeFMUstate(c, &mut copy), OK);
        assert!(copy.is_null());

        // Terminate, reset to start values, run again.
        assert_eq!(fmi2Terminate(c), OK);
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmu.real(TAU), 1.0);
        assert_eq!(fmu.real(K), 2.0);
        fmu.init(0.0);
        assert_eq!(fmu.real(Y), 0.0);
        assert_eq!(fmu.step(0.0, 0.1), OK);

        // CancelStep: there is never a step to cancel.
        fmu.log();
        assert_eq!(fmi2CancelStep(c), ERROR);
        fmu.assert_error_logged(&["fmi2CancelStep", "no asynchronous step"]);
        assert_eq!(fmi2Reset(c), OK);
    }
    assert!(fmu.rec.violations().is_empty());
}

#[test]
fn debug_logging_is_filtered_and_errors_always_reported() {
    let fmu = Fmu::new("quiet");
    fmu.init(0.0);
    assert!(fmu.log().is_empty(), "nothing logged with logging off");
    assert_eq!(fmu.step(0.0, 0.1), OK);
    assert!(fmu.log().is_empty());

    // Errors are reported with logging off.
    assert_eq!(fmu.set_real(U, f64::NAN), ERROR);
    fmu.assert_error_logged(&["fmi2SetReal: u = NaN is not a finite number"]);
    assert_eq!(fmu.reset(), OK);

    // logAll switches on the call trace of the layer.
    // SAFETY: live instance, valid array.
    unsafe {
        let all = [c"logAll".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 1, all.as_ptr()), OK);
    }
    fmu.init(0.0);
    let log = fmu.log();
    assert!(
        log.iter()
            .any(|r| r.category == "logAll" && r.message.contains("fmi2ExitInitializationMode")),
        "{log:#?}"
    );
    assert!(
        log.iter().any(|r| r.category == "logToy"),
        "logAll enables model categories too"
    );

    // Unknown category: error, nothing changed.
    // SAFETY: live instance, valid array.
    unsafe {
        let bad = [c"logToy".as_ptr(), c"logNoSuch".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 2, bad.as_ptr()), ERROR);
    }
    fmu.assert_error_logged(&["fmi2SetDebugLogging", "logNoSuch"]);
}

#[test]
fn null_component_environment_is_tolerated() {
    let before = recorder::NULL_ENV_CALLS.load(std::sync::atomic::Ordering::SeqCst);
    let callbacks = recorder::callbacks(None);
    let guid = CString::new(GUID).unwrap();
    // SAFETY: valid arguments; NULL resource location and environment.
    unsafe {
        let c = fmi2Instantiate(
            c"noenv".as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &*callbacks,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), ERROR);
        fmi2FreeInstance(c);
    }
    let after = recorder::NULL_ENV_CALLS.load(std::sync::atomic::Ordering::SeqCst);
    assert!(
        after > before,
        "the logger was called with the NULL environment"
    );
}

#[test]
fn instantiate_refusals_return_null_and_log() {
    let rec = recorder::Recorder::default();
    let callbacks = recorder::callbacks(Some(&rec));
    let guid = CString::new(GUID).unwrap();
    let inst = |name: *const i8,
                ty,
                guid: *const i8,
                res: *const i8,
                f: *const sys::fmi2CallbackFunctions| {
        // SAFETY: NULL or valid arguments.
        unsafe { fmi2Instantiate(name, ty, guid, res, f, 0, 0) }
    };
    let cs = sys::fmi2Type_fmi2CoSimulation;
    let log_of = |rec: &recorder::Recorder| {
        rec.take()
            .iter()
            .map(|r| format!("[{}|{}] {}", r.status, r.category, r.message))
            .collect::<Vec<_>>()
            .join("\n")
    };

    let mut no_logger = *callbacks;
    no_logger.logger = None;
    // A refused call (instance name, type, GUID, resource location, callbacks) and what its log
    // must contain (without functions or without a logger nothing can be logged).
    let refused = |name, ty, fmu_guid, res, f, expected: &[&str]| {
        assert!(inst(name, ty, fmu_guid, res, f).is_null(), "{expected:?}");
        let l = log_of(&rec);
        assert!(
            expected.iter().all(|e| l.contains(e)),
            "{expected:?} in {l}"
        );
    };
    let (g, null, logged) = (guid.as_ptr(), std::ptr::null(), &*callbacks as *const _);
    let me = sys::fmi2Type_fmi2ModelExchange;
    let wrong_type = ["fmi2Instantiate", "fmi2ModelExchange", "logStatusError"];
    refused(c"me".as_ptr(), me, g, null, logged, &wrong_type);
    refused(
        c"g".as_ptr(),
        cs,
        c"{other}".as_ptr(),
        null,
        logged,
        &["{other}", GUID],
    );
    refused(null, cs, g, null, logged, &["instanceName is NULL"]);
    refused(c"n".as_ptr(), cs, null, null, logged, &["fmuGUID is NULL"]);
    let refusing = c"file:///refuse".as_ptr();
    refused(
        c"r".as_ptr(),
        cs,
        g,
        refusing,
        logged,
        &["Toy refuses the resource location"],
    );
    refused(c"f".as_ptr(), cs, g, null, std::ptr::null(), &[]);
    refused(c"l".as_ptr(), cs, g, null, &no_logger, &[]);

    // Accepted resource forms, and NULL allocators.
    let mut no_alloc = *callbacks;
    no_alloc.allocateMemory = None;
    no_alloc.freeMemory = None;
    for res in [
        c"file:/tmp/x".as_ptr(),
        c"file:///tmp/x".as_ptr(),
        std::ptr::null(),
    ] {
        let c = inst(c"ok".as_ptr(), cs, guid.as_ptr(), res, &no_alloc);
        assert!(!c.is_null(), "{}", log_of(&rec));
        // SAFETY: live instance.
        unsafe { fmi2FreeInstance(c) };
    }
    assert!(rec.violations().is_empty());
}
