//! The built valve library through its C API: what it exports, the GUID it checks,
//! every declared variable readable and settable, and every FMI function in a normal run,
//! including the capabilities the model description declares (FMU state and serialization,
//! directional derivatives, input interpolation, output derivatives).

mod common;
#[allow(unused_macros)]
#[path = "../fmus/common/fmu_checks.rs"]
mod fmu_checks;

use std::ptr::null_mut;

use common::{CStrings, ERROR, Instance, OK, fmu, library_path, model_description, sys, vr};
use fmi2_build::{Causality, Value, VarType, Variability};
use fmi2_cs::testing::{FUNCTIONS, exported_symbols};

use hydraulics::units::{LPM, P_ATM as ATM};

#[test]
fn exports_exactly_the_fmi_functions() {
    let mut expected: Vec<String> = FUNCTIONS.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(exported_symbols(&library_path()).unwrap(), expected);
    // And every one resolves (LoadedFmu::load fails otherwise).
    let _ = fmu();
}

#[test]
fn the_xml_guid_is_the_one_the_binary_checks() {
    let md = model_description();
    assert_eq!(
        md.guid,
        fmi2_build::content_guid(
            &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription.xml"))
                .unwrap()
        )
    );
    assert!(Instance::with_guid("good", &md.guid).is_ok());
    let wrong = md
        .guid
        .replace(|c: char| c.is_ascii_hexdigit() && c != '0', "0");
    let rec = Instance::with_guid("bad", &wrong)
        .err()
        .expect("a wrong GUID is refused");
    assert!(
        rec.has(&["fmi2Instantiate", &wrong]),
        "log: {:?}",
        rec.all()
    );
    assert!(rec.violations().is_empty());
}

#[test]
fn every_category_the_fmu_logs_with_is_declared() {
    // An importer learns the categories for fmi2SetDebugLogging from <LogCategories> only.
    let declared: Vec<&str> = model_description()
        .log_categories
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    for cat in fmi2_cs::STANDARD_CATEGORIES
        .iter()
        .chain(&["logEvents", "logSolver"])
    {
        assert!(
            declared.contains(cat),
            "{cat} is not declared: {declared:?}"
        );
    }
}

#[test]
fn types_platform_and_version() {
    // SAFETY: the functions return static strings.
    unsafe {
        let p = std::ffi::CStr::from_ptr((fmu().fmi2GetTypesPlatform)());
        let v = std::ffi::CStr::from_ptr((fmu().fmi2GetVersion)());
        assert_eq!(p.to_str().unwrap(), "default");
        assert_eq!(v.to_str().unwrap(), "2.0");
    }
}

/// Reads a variable of any base type; `Err(status)` if the call fails.
fn read(inst: &Instance, ty: VarType, r: u32) -> Result<f64, sys::fmi2Status> {
    // SAFETY: live instance, one value each.
    unsafe {
        let s;
        let v = match ty {
            VarType::Real => {
                let mut x = 0.0;
                s = (fmu().fmi2GetReal)(inst.c, &r, 1, &mut x);
                x
            }
            VarType::Integer | VarType::Enumeration => {
                let mut x = 0;
                s = (fmu().fmi2GetInteger)(inst.c, &r, 1, &mut x);
                f64::from(x)
            }
            VarType::Boolean => {
                let mut x = 0;
                s = (fmu().fmi2GetBoolean)(inst.c, &r, 1, &mut x);
                f64::from(x)
            }
            VarType::String => return Err(ERROR),
        };
        if s == OK { Ok(v) } else { Err(s) }
    }
}

/// Sets a variable to its start value.
fn write_start(inst: &Instance, r: u32, start: &Value) -> sys::fmi2Status {
    // SAFETY: live instance, one value each.
    unsafe {
        match start {
            Value::Real(x) => (fmu().fmi2SetReal)(inst.c, &r, 1, x),
            Value::Integer(x) => (fmu().fmi2SetInteger)(inst.c, &r, 1, x),
            Value::Boolean(x) => (fmu().fmi2SetBoolean)(inst.c, &r, 1, &i32::from(*x)),
            Value::String(_) => ERROR,
        }
    }
}

#[test]
fn every_declared_variable_can_be_read_and_set() {
    let md = model_description();
    assert!(md.variables.len() > 60);
    let inst = Instance::new("all");
    // Instantiated: parameters and inputs are set to their start values and read back.
    for v in &md.variables {
        if let Some(start) = &v.start {
            assert_eq!(
                write_start(&inst, v.vr, start),
                OK,
                "set {}: {:?}",
                v.name,
                inst.rec.all()
            );
            let back = read(&inst, v.ty, v.vr).unwrap_or_else(|s| panic!("get {} -> {s}", v.name));
            let want = match start {
                Value::Real(x) => *x,
                Value::Integer(x) => f64::from(*x),
                Value::Boolean(x) => f64::from(u8::from(*x)),
                Value::String(_) => unreachable!(),
            };
            assert_eq!(back, want, "{} reads back {back}, start {want}", v.name);
        }
    }
    // Initialization mode and step mode: everything reads, outputs are finite.
    // SAFETY: live instance.
    unsafe {
        assert_eq!((fmu().fmi2SetupExperiment)(inst.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((fmu().fmi2EnterInitializationMode)(inst.c), OK);
    }
    for v in &md.variables {
        let x =
            read(&inst, v.ty, v.vr).unwrap_or_else(|s| panic!("init mode: get {} -> {s}", v.name));
        assert!(x.is_finite(), "{} = {x}", v.name);
    }
    // SAFETY: live instance.
    unsafe { assert_eq!((fmu().fmi2ExitInitializationMode)(inst.c), OK) };
    assert_eq!(inst.step(0.0, 1e-3), OK);
    for v in &md.variables {
        let x =
            read(&inst, v.ty, v.vr).unwrap_or_else(|s| panic!("step mode: get {} -> {s}", v.name));
        assert!(x.is_finite(), "{} = {x}", v.name);
        // Inputs (and tunables, none here) can still be set; fixed parameters cannot.
        if let Some(start) = &v.start {
            let status = write_start(&inst, v.vr, start);
            match (v.causality, v.variability) {
                (Causality::Input, _) => assert_eq!(status, OK, "{}", v.name),
                (Causality::Parameter, Variability::Fixed) => {
                    assert_eq!(status, ERROR, "{} is fixed", v.name);
                    // SAFETY: live instance; an error is recoverable by reset.
                    unsafe { assert_eq!((fmu().fmi2Reset)(inst.c), OK) };
                    unsafe {
                        assert_eq!((fmu().fmi2SetupExperiment)(inst.c, 0, 0.0, 0.0, 0, 0.0), OK);
                        assert_eq!((fmu().fmi2EnterInitializationMode)(inst.c), OK);
                        assert_eq!((fmu().fmi2ExitInitializationMode)(inst.c), OK);
                    }
                }
                _ => {}
            }
        }
    }
    assert!(
        inst.rec.violations().is_empty(),
        "{:?}",
        inst.rec.violations()
    );
}

#[test]
fn a_normal_run_uses_every_function() {
    let inst = Instance::new("run");
    let cats = CStrings::new(&["logEvents", "logSolver", "logStatusError"]);
    // SAFETY: live instance; all pointers point at live data of the stated lengths.
    unsafe {
        let f = fmu();
        assert_eq!(
            (f.fmi2SetDebugLogging)(inst.c, 1, cats.ptrs.len(), cats.ptrs.as_ptr()),
            OK
        );
        let (p_u, p_d) = (vr("p_u"), vr("p_d"));
        assert_eq!(
            (f.fmi2SetReal)(inst.c, [p_u, p_d].as_ptr(), 2, [2e6 + ATM, ATM].as_ptr()),
            OK
        );
        let method = vr("solver.method");
        assert_eq!((f.fmi2SetInteger)(inst.c, &method, 1, &1), OK);
        let steady = vr("init.steady");
        assert_eq!((f.fmi2SetBoolean)(inst.c, &steady, 1, &1), OK);
        // No String variables: zero-length calls are fine, a string call on a Real is not.
        assert_eq!(
            (f.fmi2SetString)(inst.c, std::ptr::null(), 0, std::ptr::null()),
            OK
        );
        assert_eq!(
            (f.fmi2GetString)(inst.c, std::ptr::null(), 0, null_mut()),
            OK
        );
        assert_eq!((f.fmi2SetupExperiment)(inst.c, 1, 1e-6, 0.0, 1, 0.05), OK);
        assert_eq!((f.fmi2EnterInitializationMode)(inst.c), OK);
        assert_eq!((f.fmi2ExitInitializationMode)(inst.c), OK);
        let q0 = inst.real("q_d");
        assert!((q0 / LPM - 15.0).abs() < 1e-4, "q_d = {} L/min", q0 / LPM);
        let contact = vr("contact");
        let mut c = -1;
        assert_eq!((f.fmi2GetInteger)(inst.c, &contact, 1, &mut c), OK);
        assert_eq!(c, 0, "regulating, not on a stop");

        // Step up to 14 MPa; save the state just after.
        assert_eq!(inst.set_real("p_u", 14e6 + ATM), OK);
        assert_eq!(inst.step(0.0, 1e-3), OK);
        let mut saved: sys::fmi2FMUstate = null_mut();
        assert_eq!((f.fmi2GetFMUstate)(inst.c, &mut saved), OK);
        let mut size = 0usize;
        assert_eq!((f.fmi2SerializedFMUstateSize)(inst.c, saved, &mut size), OK);
        let mut bytes = vec![0 as sys::fmi2Byte; size];
        assert_eq!(
            (f.fmi2SerializeFMUstate)(inst.c, saved, bytes.as_mut_ptr(), size),
            OK
        );
        let run = |n: usize| -> Vec<f64> {
            let mut out = Vec::new();
            for k in 0..n {
                assert_eq!(inst.step(1e-3 + k as f64 * 1e-3, 1e-3), OK);
                out.push(inst.real("q_d"));
            }
            out
        };
        let first = run(5);
        assert_eq!((f.fmi2SetFMUstate)(inst.c, saved), OK);
        assert_eq!(run(5), first, "restored FMU state continues bit for bit");
        let mut restored: sys::fmi2FMUstate = null_mut();
        assert_eq!(
            (f.fmi2DeSerializeFMUstate)(inst.c, bytes.as_ptr(), size, &mut restored),
            OK
        );
        assert_eq!((f.fmi2SetFMUstate)(inst.c, restored), OK);
        assert_eq!(
            run(5),
            first,
            "deserialized FMU state continues bit for bit"
        );
        assert_eq!((f.fmi2FreeFMUstate)(inst.c, &mut saved), OK);
        assert_eq!((f.fmi2FreeFMUstate)(inst.c, &mut restored), OK);
        assert!(saved.is_null() && restored.is_null());

        // Status queries.
        let mut st = 0;
        assert_eq!(
            (f.fmi2GetStatus)(inst.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut st),
            OK
        );
        let mut t_last = 0.0;
        assert_eq!(
            (f.fmi2GetRealStatus)(
                inst.c,
                sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                &mut t_last
            ),
            OK
        );
        assert!(
            (t_last - 6e-3).abs() < 1e-12,
            "last successful time {t_last}"
        );
        let mut terminated = 1;
        assert_eq!(
            (f.fmi2GetBooleanStatus)(inst.c, sys::fmi2StatusKind_fmi2Terminated, &mut terminated),
            OK
        );
        assert_eq!(terminated, 0);
        let mut i = 0;
        let _ = (f.fmi2GetIntegerStatus)(inst.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut i);
        let mut s: sys::fmi2String = std::ptr::null();
        let _ = (f.fmi2GetStringStatus)(inst.c, sys::fmi2StatusKind_fmi2PendingStatus, &mut s);
        // No asynchronous steps: cancel is refused (and the instance can be reset).
        assert_eq!((f.fmi2CancelStep)(inst.c), ERROR);
        assert!(inst.rec.has(&["fmi2CancelStep"]));
        assert_eq!((f.fmi2Reset)(inst.c), OK);
        assert_eq!(inst.real("p_u"), ATM, "reset restores start values");
        assert_eq!((f.fmi2SetupExperiment)(inst.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((f.fmi2EnterInitializationMode)(inst.c), OK);
        assert_eq!((f.fmi2ExitInitializationMode)(inst.c), OK);
        assert_eq!((f.fmi2Terminate)(inst.c), OK);
    }
    assert!(
        inst.rec.has(&["initialized"]),
        "logEvents reports the initial state"
    );
    assert!(
        inst.rec.violations().is_empty(),
        "{:?}",
        inst.rec.violations()
    );
}

#[test]
fn directional_derivatives_match_finite_differences() {
    let inst = Instance::initialized("dd", 0.0, &[("p_u", 8e6 + ATM)]);
    assert_eq!(inst.set_real("p_u", 9e6 + ATM), OK);
    assert_eq!(inst.step(0.0, 2e-4), OK); // mid-transient, the spool moving
    let unknowns = ["q_u", "q_d", "dp_c", "r_m"];
    let knowns = ["p_u", "p_d", "h_c"];
    let (u_vr, k_vr): (Vec<u32>, Vec<u32>) = (
        unknowns.iter().map(|n| vr(n)).collect(),
        knowns.iter().map(|n| vr(n)).collect(),
    );
    for (j, known) in knowns.iter().enumerate() {
        let mut seed = [0.0; 3];
        seed[j] = 1.0;
        let mut out = [0.0; 4];
        // SAFETY: live instance, arrays of the stated lengths.
        let s = unsafe {
            (fmu().fmi2GetDirectionalDerivative)(
                inst.c,
                u_vr.as_ptr(),
                4,
                k_vr.as_ptr(),
                3,
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(s, OK, "{:?}", inst.rec.all());
        // The importer's own central difference on the instance (and back).
        let u0 = inst.real(known);
        let d = if *known == "h_c" { 1e-8 } else { 10.0 };
        assert_eq!(inst.set_real(known, u0 + d), OK);
        let hi = inst.reals(&unknowns);
        assert_eq!(inst.set_real(known, u0 - d), OK);
        let lo = inst.reals(&unknowns);
        assert_eq!(inst.set_real(known, u0), OK);
        for i in 0..4 {
            let fd = (hi[i] - lo[i]) / (2.0 * d);
            let scale = fd.abs().max(out[i].abs()).max(1e-30);
            assert!(
                (out[i] - fd).abs() <= 1e-4 * scale + 1e-18,
                "d{}/d{known}: FMU {} vs FD {fd}",
                unknowns[i],
                out[i]
            );
        }
    }
    // A structural zero of ModelStructure is a zero: q_u does not depend on p_d directly.
    let mut out = [1.0];
    let (a, b) = (vr("q_u"), vr("p_d"));
    // SAFETY: as above.
    let s = unsafe {
        (fmu().fmi2GetDirectionalDerivative)(inst.c, &a, 1, &b, 1, &1.0, out.as_mut_ptr())
    };
    assert_eq!(s, OK);
    assert_eq!(out[0], 0.0);
}

#[test]
fn input_derivatives_ramp_the_inputs_within_a_step() {
    // One 2 ms step with dp_u/dt given equals many small steps that follow the same ramp.
    let rate = 3e9; // Pa/s: 6 MPa in 2 ms
    let a = Instance::initialized("ramp", 0.0, &[("p_u", 2e6 + ATM)]);
    let order = 1;
    let r = vr("p_u");
    // SAFETY: live instance, one value.
    assert_eq!(
        unsafe { (fmu().fmi2SetRealInputDerivatives)(a.c, &r, 1, &order, &rate) },
        OK
    );
    assert_eq!(a.step(0.0, 2e-3), OK);
    let b = Instance::initialized("zoh", 0.0, &[("p_u", 2e6 + ATM)]);
    let n = 2000;
    for k in 0..n {
        let t = k as f64 * 1e-6;
        assert_eq!(b.set_real("p_u", 2e6 + ATM + rate * (t + 0.5e-6)), OK);
        assert_eq!(b.step(t, 1e-6), OK);
    }
    assert!(
        (a.real("p_u") - (8e6 + ATM)).abs() < 1e-3,
        "the input moved with its ramp: {}",
        a.real("p_u")
    );
    let (qa, qb) = (a.real("q_d"), b.real("q_d"));
    assert!(
        (qa - qb).abs() < 1e-4 * qa.abs(),
        "ramped {qa} vs fine steps {qb}"
    );
    // Without the derivative the step sees a constant inlet pressure: clearly different.
    let c = Instance::initialized("const", 0.0, &[("p_u", 2e6 + ATM)]);
    assert_eq!(c.step(0.0, 2e-3), OK);
    assert!((c.real("q_d") - qb).abs() > 10.0 * (qa - qb).abs());
}

/// The spool's contact state (`contact`: 0 moving, 1 on the left stop, ...).
fn contact(inst: &Instance) -> i32 {
    let (r, mut c) = (vr("contact"), -1);
    // SAFETY: live instance, one value.
    assert_eq!(unsafe { (fmu().fmi2GetInteger)(inst.c, &r, 1, &mut c) }, OK);
    c
}

#[test]
fn output_derivatives_are_the_time_derivatives() {
    // At `t` s, with the inputs ramped at `rates` (input, per s) since the last step: the
    // output derivatives against a 20 ns step (at an integrator tolerance of 1e-10, so that the
    // step's end state is exact enough for the difference quotient).
    let check = |inst: &Instance, rates: &[(&str, f64)], t: f64| {
        let ramps: Vec<(u32, f64)> = rates.iter().map(|&(n, r)| (vr(n), r)).collect();
        let worst = fmu_checks::output_derivatives_over_a_step(
            fmu(),
            inst.c,
            <pc_flow_control_valve::ValveFmu as fmi2_cs::Fmi2Model>::VARIABLES,
            (&ramps, true),
            t,
            2e-8,
            1e-5,
        );
        println!("contact {}: {worst}", contact(inst));
    };
    let ramp = |inst: &Instance, rates: &[(&str, f64)]| {
        for &(n, r) in rates {
            let v = vr(n);
            // SAFETY: live instance, one value.
            let s = unsafe { (fmu().fmi2SetRealInputDerivatives)(inst.c, &v, 1, &1, &r) };
            assert_eq!(s, OK);
        }
    };
    // Moving: the flow falling back after a jump of the inlet pressure that keeps rising.
    let rates = [("p_u", 2e8), ("p_d", -3e7), ("h_c", 0.05)];
    let moving = Instance::initialized("od", 0.0, &[("p_u", 2e6 + ATM), ("solver.rtol", 1e-10)]);
    assert_eq!(moving.set_real("p_u", 14e6 + ATM), OK);
    ramp(&moving, &rates);
    assert_eq!(moving.step(0.0, 5e-4), OK);
    assert_eq!(contact(&moving), 0, "the spool moves");
    check(&moving, &rates, 5e-4);
    // On the left stop (fully open): the inlet pressure too low to move the spool.
    let rates = [("p_u", 1e8), ("p_d", -1e7), ("h_c", 0.01)];
    let resting =
        Instance::initialized("rest", 0.0, &[("p_u", 0.3e6 + ATM), ("solver.rtol", 1e-10)]);
    ramp(&resting, &rates);
    assert_eq!(resting.step(0.0, 1e-3), OK);
    assert_eq!(contact(&resting), 1, "the spool rests on the left stop");
    check(&resting, &rates, 1e-3);
    assert_eq!(contact(&resting), 1, "and still does after the step");

    // dx/dt is v.
    let (r, mut d) = ([vr("x")], [0.0]);
    // SAFETY: live instance, one value each.
    let s = unsafe {
        (fmu().fmi2GetRealOutputDerivatives)(moving.c, r.as_ptr(), 1, &1, d.as_mut_ptr())
    };
    assert_eq!(s, OK);
    assert!(
        (d[0] - moving.real("v")).abs() <= 1e-9 * d[0].abs(),
        "dx/dt {} is v {}",
        d[0],
        moving.real("v")
    );
    // Order 2 is not declared (maxOutputDerivativeOrder = 1) and is refused.
    // SAFETY: as above.
    let s = unsafe {
        (fmu().fmi2GetRealOutputDerivatives)(moving.c, r.as_ptr(), 1, &2, d.as_mut_ptr())
    };
    assert_eq!(s, ERROR);
}

#[test]
fn two_instances_are_independent() {
    let a = Instance::initialized("a", 0.0, &[("p_u", 2e6 + ATM)]);
    let b = Instance::initialized("b", 0.0, &[("p_u", 2e6 + ATM)]);
    assert_eq!(a.set_real("p_u", 14e6 + ATM), OK);
    for k in 0..20 {
        assert_eq!(a.step(k as f64 * 1e-4, 1e-4), OK);
        assert_eq!(b.step(k as f64 * 1e-4, 1e-4), OK);
    }
    assert_ne!(a.real("x"), b.real("x"));
    assert!(
        (b.real("q_d") / LPM - 15.0).abs() < 1e-6,
        "b stayed in its steady state"
    );
}
