//! A model that panics: every panic becomes `fmi2Fatal` (never an abort of the importer), the
//! instance is marked fatal and logged, and afterwards only freeing is possible.

#[path = "support/recorder.rs"]
mod recorder;

use std::ffi::CString;
use std::ptr::null_mut;

use fmi2_cs::{Causality, Ctx, Fmi2Model, ModelError, VarInfo, VarType, Variability, sys};
use recorder::Recorder;

const GUID: &str = "{bomb}";
const U: u32 = 0;
const BOOM: u32 = 1;
const N: u32 = 0;

static VARS: [VarInfo; 3] = [
    VarInfo::new(
        "u",
        U,
        VarType::Real,
        Causality::Input,
        Variability::Continuous,
    ),
    VarInfo::new(
        "boom",
        BOOM,
        VarType::Real,
        Causality::Output,
        Variability::Continuous,
    ),
    // Declared, but `get_integer` is not implemented: the default refuses.
    VarInfo::new(
        "n",
        N,
        VarType::Integer,
        Causality::Output,
        Variability::Discrete,
    ),
];

#[derive(Clone)]
struct Bomb {
    u: f64,
}

impl Fmi2Model for Bomb {
    const MODEL_IDENTIFIER: &'static str = "Bomb";
    const GUID: &'static str = GUID;
    const VARIABLES: &'static [VarInfo] = &VARS;
    const LOG_CATEGORIES: &'static [&'static str] = &[];

    fn instantiate(resource_location: Option<&str>) -> Result<Self, String> {
        if resource_location == Some("file:///panic") {
            panic!("Bomb cannot instantiate here");
        }
        Ok(Bomb { u: 0.0 })
    }
    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        if vr == BOOM {
            panic!("boom read");
        }
        Ok(self.u)
    }
    fn set_real(&mut self, _vr: u32, value: f64) -> Result<(), String> {
        self.u = value;
        Ok(())
    }
    fn exit_initialization(&mut self, _: &mut Ctx<'_>) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, _h: f64, _: &mut Ctx<'_>) -> Result<(), ModelError> {
        if self.u > 2.0 {
            return Err(ModelError::fatal(format!(
                "u = {} broke the model at t = {t}",
                self.u
            )));
        }
        if self.u > 1.0 {
            let v: Vec<f64> = Vec::new();
            let _ = v[self.u as usize]; // index out of bounds: a real panic
        }
        Ok(())
    }
    fn serialize_state(&self) -> Vec<u8> {
        self.u.to_le_bytes().to_vec()
    }
    fn deserialize_state(&self, _bytes: &[u8]) -> Result<Self, String> {
        Ok(self.clone())
    }
}

fmi2_cs::export_fmi2!(Bomb);

const OK: u32 = sys::fmi2Status_fmi2OK;
const ERROR: u32 = sys::fmi2Status_fmi2Error;
const FATAL: u32 = sys::fmi2Status_fmi2Fatal;

struct Inst {
    c: sys::fmi2Component,
    rec: Box<Recorder>,
    _cb: Box<sys::fmi2CallbackFunctions>,
}

fn instantiate(
    resource: Option<&str>,
) -> (
    sys::fmi2Component,
    Box<Recorder>,
    Box<sys::fmi2CallbackFunctions>,
) {
    let rec = Box::<Recorder>::default();
    let cb = recorder::callbacks(Some(&rec));
    let guid = CString::new(GUID).unwrap();
    let res = resource.map(|r| CString::new(r).unwrap());
    // SAFETY: valid arguments.
    let c = unsafe {
        fmi2Instantiate(
            c"bomb".as_ptr(),
            sys::fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
            &*cb,
            0,
            0,
        )
    };
    (c, rec, cb)
}

fn running() -> Inst {
    let (c, rec, cb) = instantiate(None);
    assert!(!c.is_null());
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
    }
    Inst { c, rec, _cb: cb }
}

fn fatal_logged(rec: &Recorder, needles: &[&str]) {
    let log = rec.take();
    assert!(
        log.iter().any(|r| r.status == FATAL
            && r.category == "logStatusFatal"
            && needles.iter().all(|n| r.message.contains(n))),
        "no fatal message with {needles:?}: {log:#?}"
    );
}

/// After a fatal error nothing but freeing works.
fn only_free_remains(inst: &Inst) {
    let mut x = 0.0;
    let mut st: sys::fmi2FMUstate = null_mut();
    // SAFETY: live (fatal) instance.
    unsafe {
        assert_eq!(fmi2DoStep(inst.c, 0.0, 0.1, 0), ERROR);
        assert_eq!(fmi2GetReal(inst.c, &U, 1, &mut x), ERROR);
        assert_eq!(fmi2Reset(inst.c), ERROR);
        assert_eq!(fmi2GetFMUstate(inst.c, &mut st), ERROR);
        assert_eq!(fmi2SetDebugLogging(inst.c, 1, 0, std::ptr::null()), ERROR);
        assert_eq!(fmi2CancelStep(inst.c), ERROR);
        let log = inst.rec.take();
        assert!(log.iter().all(|r| r.message.contains("fatal")), "{log:#?}");
        assert_eq!(
            fmi2FreeFMUstate(inst.c, &mut st),
            OK,
            "freeing memory still works"
        );
        fmi2FreeInstance(inst.c);
    }
}

/// A running instance with `u` set: its step is fatal, logged with every one of `expected`, and
/// only freeing it remains.
fn fatal_step(u: f64, expected: &[&str]) {
    let inst = running();
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetReal(inst.c, &U, 1, &u), OK);
        assert_eq!(fmi2DoStep(inst.c, 0.0, 0.1, 0), FATAL);
    }
    fatal_logged(&inst.rec, expected);
    only_free_remains(&inst);
}

#[test]
fn panic_in_do_step_is_fatal_not_an_abort() {
    fatal_step(
        1.5,
        &["fmi2DoStep", "panic in the FMU", "index out of bounds"],
    );
}

#[test]
fn panic_in_a_getter_is_fatal() {
    let inst = running();
    let mut x = 0.0;
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2GetReal(inst.c, &BOOM, 1, &mut x), FATAL) };
    fatal_logged(&inst.rec, &["fmi2GetReal", "boom read"]);
    only_free_remains(&inst);
}

#[test]
fn unimplemented_integer_getter_is_an_error_not_a_value() {
    let inst = running();
    let mut n = 0;
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2GetInteger(inst.c, &N, 1, &mut n), ERROR) };
    let log = inst.rec.take();
    assert!(
        log.iter().any(|r| r.status == ERROR
            && r.message.contains("fmi2GetInteger")
            && r.message.contains("n cannot be read")
            && r.message.contains("does not implement get_integer")),
        "no error message: {log:#?}"
    );
    // The instance is in the error state: reset brings it back.
    // SAFETY: live instance, freed once here.
    unsafe {
        assert_eq!(fmi2Reset(inst.c), OK);
        fmi2FreeInstance(inst.c);
    }
}

#[test]
fn model_reported_fatal_error() {
    fatal_step(3.0, &["fmi2DoStep: u = 3 broke the model at t = 0"]);
}

#[test]
fn panic_in_instantiate_returns_null() {
    let (c, rec, _cb) = instantiate(Some("file:///panic"));
    assert!(c.is_null());
    fatal_logged(&rec, &["fmi2Instantiate", "Bomb cannot instantiate here"]);
}
