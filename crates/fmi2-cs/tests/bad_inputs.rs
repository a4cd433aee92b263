//! Every class of bad argument: NULL instance, NULL arrays, unknown or mistyped value
//! references, non-finite and out-of-range values, NULL strings; each refused with
//! `fmi2Error` and a message naming the function, the variable and the value.

#[path = "support/recorder.rs"]
mod recorder;
#[path = "support/toy.rs"]
mod toy;

use std::ptr::{null, null_mut};

use fmi2_cs::sys;
use toy::*;

#[test]
fn null_instance_is_an_error_everywhere() {
    let c: sys::fmi2Component = null_mut();
    let mut st: sys::fmi2FMUstate = null_mut();
    let mut size = 0usize;
    let mut x = 0.0;
    let mut i = 0;
    let mut s: sys::fmi2String = null();
    let mut status = 0;
    // SAFETY: NULL instance; the functions must not touch anything else.
    unsafe {
        let results = [
            fmi2SetDebugLogging(c, 1, 0, null()),
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2EnterInitializationMode(c),
            fmi2ExitInitializationMode(c),
            fmi2Terminate(c),
            fmi2Reset(c),
            fmi2GetReal(c, &U, 1, &mut x),
            fmi2GetInteger(c, &U, 1, &mut i),
            fmi2GetBoolean(c, &U, 1, &mut i),
            fmi2GetString(c, &U, 1, &mut s),
            fmi2SetReal(c, &U, 1, &x),
            fmi2SetInteger(c, &U, 1, &i),
            fmi2SetBoolean(c, &U, 1, &i),
            fmi2SetString(c, &U, 1, &s),
            fmi2GetFMUstate(c, &mut st),
            fmi2SetFMUstate(c, st),
            fmi2FreeFMUstate(c, &mut st),
            fmi2SerializedFMUstateSize(c, st, &mut size),
            fmi2SerializeFMUstate(c, st, null_mut(), 0),
            fmi2DeSerializeFMUstate(c, null(), 0, &mut st),
            fmi2GetDirectionalDerivative(c, &Z, 1, &U, 1, &x, &mut x),
            fmi2SetRealInputDerivatives(c, &U, 1, &i, &x),
            fmi2GetRealOutputDerivatives(c, &Y, 1, &i, &mut x),
            fmi2DoStep(c, 0.0, 0.1, 0),
            fmi2CancelStep(c),
            fmi2GetStatus(c, 0, &mut status),
            fmi2GetRealStatus(c, 2, &mut x),
            fmi2GetIntegerStatus(c, 0, &mut i),
            fmi2GetBooleanStatus(c, 3, &mut i),
            fmi2GetStringStatus(c, 1, &mut s),
        ];
        assert!(results.iter().all(|&r| r == ERROR), "{results:?}");
        fmi2FreeInstance(c);
    }
}

#[test]
fn foreign_pointer_is_refused_as_instance() {
    let mut not_an_instance = [0u64; 64];
    let c = not_an_instance.as_mut_ptr().cast();
    // SAFETY: readable memory that is not an instance: the tag check refuses it.
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), ERROR);
        fmi2FreeInstance(c);
    }
}

#[test]
fn null_arrays_with_nonzero_count_are_errors() {
    type Call = fn(&Fmu) -> sys::fmi2Status;
    let cases: [(&str, &str, Call); 8] = [
        // SAFETY (all): live instance; the NULL arrays are the point of the test.
        ("fmi2GetReal", "value[]", |f| unsafe {
            fmi2GetReal(f.c, [TAU, K].as_ptr(), 2, null_mut())
        }),
        ("fmi2GetReal", "vr[]", |f| {
            let mut v = [0.0; 2];
            unsafe { fmi2GetReal(f.c, null(), 2, v.as_mut_ptr()) }
        }),
        ("fmi2SetReal", "value[]", |f| unsafe {
            fmi2SetReal(f.c, [TAU].as_ptr(), 1, null())
        }),
        ("fmi2SetInteger", "vr[]", |f| unsafe {
            fmi2SetInteger(f.c, null(), 1, [1].as_ptr())
        }),
        ("fmi2GetBoolean", "value[]", |f| unsafe {
            fmi2GetBoolean(f.c, [STEADY].as_ptr(), 1, null_mut())
        }),
        ("fmi2SetString", "value[]", |f| unsafe {
            fmi2SetString(f.c, [LABEL].as_ptr(), 1, null())
        }),
        ("fmi2SetDebugLogging", "categories[]", |f| unsafe {
            fmi2SetDebugLogging(f.c, 1, 2, null())
        }),
        ("fmi2GetFMUstate", "FMUstate", |f| unsafe {
            fmi2GetFMUstate(f.c, null_mut())
        }),
    ];
    for (func, arg, call) in cases {
        let fmu = Fmu::new(func);
        assert_eq!(call(&fmu), ERROR, "{func} {arg}");
        fmu.assert_error_logged(&[func, arg, "NULL"]);
    }
    // NULL arrays with a zero count are fine.
    let fmu = Fmu::new("zero");
    // SAFETY: live instance, zero-length NULL arrays.
    unsafe {
        assert_eq!(fmi2GetReal(fmu.c, null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetReal(fmu.c, null(), 0, null()), OK);
        assert_eq!(fmi2SetString(fmu.c, null(), 0, null()), OK);
    }
}

#[test]
fn status_functions_need_a_value_pointer() {
    let fmu = Fmu::new("status");
    fmu.init(0.0);
    // SAFETY: live instance, NULL output pointer on purpose.
    unsafe {
        assert_eq!(
            fmi2GetRealStatus(
                fmu.c,
                sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                null_mut()
            ),
            ERROR
        );
    }
    fmu.assert_error_logged(&["fmi2GetRealStatus", "value", "NULL"]);
}

#[test]
fn unknown_and_mistyped_value_references() {
    let fmu = Fmu::new("vr");
    assert_eq!(fmu.get_real(99).0, ERROR);
    fmu.assert_error_logged(&["fmi2GetReal", "unknown value reference 99"]);
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.set_real(99, 1.0), ERROR);
    fmu.assert_error_logged(&["fmi2SetReal", "unknown value reference 99"]);
    assert_eq!(fmu.reset(), OK);
    // vr 1 is the Real k, the Integer steps and the String resource; there is no Boolean vr 1.
    let mut b = 0;
    // SAFETY: live instance, one element.
    unsafe { assert_eq!(fmi2GetBoolean(fmu.c, &1, 1, &mut b), ERROR) };
    fmu.assert_error_logged(&[
        "fmi2GetBoolean",
        "value reference 1 is the Real variable k and the Integer variable steps and the String \
         variable resource, not a Boolean",
    ]);
    assert_eq!(fmu.reset(), OK);
    // SAFETY: live instance, one element.
    unsafe { assert_eq!(fmi2SetInteger(fmu.c, &SUBSTEPS, 1, &3), OK) };
    // A Real vr 10 exists, an Integer vr 10 does not.
    // SAFETY: live instance, one element.
    unsafe { assert_eq!(fmi2SetInteger(fmu.c, &FAIL_ABOVE, 1, &3), ERROR) };
    fmu.assert_error_logged(&[
        "fmi2SetInteger",
        "value reference 10 is the Real variable fail_above",
    ]);
}

#[test]
fn non_finite_reals_are_refused() {
    for (x, shown) in [
        (f64::NAN, "NaN"),
        (f64::INFINITY, "inf"),
        (f64::NEG_INFINITY, "-inf"),
    ] {
        let fmu = Fmu::new("nan");
        assert_eq!(fmu.set_real(U, x), ERROR);
        fmu.assert_error_logged(&[&format!("fmi2SetReal: u = {shown} is not a finite number")]);
    }
}

#[test]
fn out_of_range_values_are_refused_with_bounds() {
    let fmu = Fmu::new("range");
    assert_eq!(fmu.set_real(TAU, -1.0), ERROR);
    fmu.assert_error_logged(&["fmi2SetReal: tau = -1 is outside its range [0.001, 1000]"]);
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.set_real(U, 100.5), ERROR);
    fmu.assert_error_logged(&["fmi2SetReal: u = 100.5 is outside its range [-100, 100]"]);
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.set_integer(SUBSTEPS, 11), ERROR);
    fmu.assert_error_logged(&["fmi2SetInteger: substeps = 11 is outside its range [1, 10]"]);
    assert_eq!(fmu.reset(), OK);
    // Bounds themselves are allowed.
    assert_eq!(fmu.set_real(U, -100.0), OK);
    assert_eq!(fmu.set_real(TAU, 1e3), OK);
    assert_eq!(fmu.set_integer(SUBSTEPS, 10), OK);
}

#[test]
fn a_bad_value_among_several_sets_none() {
    let fmu = Fmu::new("atomic");
    let vrs = [K, U, TAU];
    let vals = [3.0, 4.0, f64::NAN];
    // SAFETY: live instance, three elements.
    unsafe { assert_eq!(fmi2SetReal(fmu.c, vrs.as_ptr(), 3, vals.as_ptr()), ERROR) };
    fmu.assert_error_logged(&["fmi2SetReal: tau = NaN"]);
    assert_eq!(fmu.real(K), 2.0);
    assert_eq!(fmu.real(U), 0.0);
}

#[test]
fn null_string_values_are_refused_with_the_variable_name() {
    let fmu = Fmu::new("str");
    let values: [sys::fmi2String; 1] = [null()];
    // SAFETY: live instance, one element that is a NULL string.
    unsafe { assert_eq!(fmi2SetString(fmu.c, &LABEL, 1, values.as_ptr()), ERROR) };
    fmu.assert_error_logged(&["fmi2SetString", "value[0] (for label) is NULL"]);
    assert_eq!(fmu.reset(), OK);
    let bad = [0xffu8, 0xfe, 0];
    let values: [sys::fmi2String; 1] = [bad.as_ptr().cast()];
    // SAFETY: live instance, a NUL-terminated string that is not UTF-8.
    unsafe { assert_eq!(fmi2SetString(fmu.c, &LABEL, 1, values.as_ptr()), ERROR) };
    fmu.assert_error_logged(&["fmi2SetString", "label", "not UTF-8"]);
    assert_eq!(fmu.reset(), OK);
    let cats: [sys::fmi2String; 1] = [null()];
    // SAFETY: live instance, a NULL category.
    unsafe { assert_eq!(fmi2SetDebugLogging(fmu.c, 1, 1, cats.as_ptr()), ERROR) };
    fmu.assert_error_logged(&["fmi2SetDebugLogging", "categories[0] is NULL"]);
}

#[test]
fn derivative_argument_checks() {
    let fmu = Fmu::new("der");
    fmu.init(0.0);
    // SAFETY: live instance, one-element arrays.
    unsafe {
        assert_eq!(fmi2SetRealInputDerivatives(fmu.c, &U, 1, &0, &1.0), ERROR);
        fmu.assert_error_logged(&["fmi2SetRealInputDerivatives", "order 0 for u is not >= 1"]);
        assert_eq!(fmu.reset(), OK);
        fmu.init(0.0);
        assert_eq!(fmi2SetRealInputDerivatives(fmu.c, &Y, 1, &1, &1.0), ERROR);
        fmu.assert_error_logged(&[
            "fmi2SetRealInputDerivatives",
            "y (continuous output) is not a Real input",
        ]);
        assert_eq!(fmu.reset(), OK);
        fmu.init(0.0);
        assert_eq!(
            fmi2SetRealInputDerivatives(fmu.c, &U, 1, &1, &f64::NAN),
            ERROR
        );
        fmu.assert_error_logged(&["fmi2SetRealInputDerivatives", "u = NaN"]);
        assert_eq!(fmu.reset(), OK);
        fmu.init(0.0);
        assert_eq!(fmi2SetRealInputDerivatives(fmu.c, &U, 1, &2, &1.0), ERROR);
        fmu.assert_error_logged(&["fmi2SetRealInputDerivatives", "only the first derivative"]);
        assert_eq!(fmu.reset(), OK);
        fmu.init(0.0);
        let mut x = 0.0;
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, &U, 1, &1, &mut x),
            ERROR
        );
        fmu.assert_error_logged(&[
            "fmi2GetRealOutputDerivatives",
            "u (continuous input) is not a Real output",
        ]);
        assert_eq!(fmu.reset(), OK);
        fmu.init(0.0);
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, &Y, 1, &-1, &mut x),
            ERROR
        );
        fmu.assert_error_logged(&["fmi2GetRealOutputDerivatives", "order -1"]);
    }
}
