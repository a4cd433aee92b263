//! The toy model of the tests and a thin wrapper over its exported C functions.
//!
//! Model: first-order lag `y' = (k*u - y) / tau` stepped exactly,
//! `y(t+h) = k*u + (y - k*u) * exp(-h/tau)` (done `substeps` times with `h/substeps`), and
//! a direct-feedthrough output `z = k*u + y`. A step whose new `|y|` would exceed `fail_above`
//! is discarded (state untouched).
//!
//! The variable table is deliberately unsorted and sparse.

#![allow(dead_code)]

use std::ffi::{CStr, CString, c_char};

use fmi2_cs::sys;
use fmi2_cs::{Causality, Ctx, Fmi2Model, ModelError, Status, VarInfo, VarType, Variability};

use super::recorder::{self, Rec, Recorder};

pub const GUID: &str = "{2f1e6a52-toy0-4c3b-9d7e-000000000001}";

// Real value references.
pub const TAU: u32 = 0;
pub const K: u32 = 1;
pub const U: u32 = 2;
pub const Y: u32 = 3;
pub const Z: u32 = 4;
pub const FAIL_ABOVE: u32 = 10;
pub const ONE: u32 = 20;
// Integer.
pub const SUBSTEPS: u32 = 0;
pub const STEPS: u32 = 1;
// Boolean.
pub const STEADY: u32 = 0;
// String.
pub const LABEL: u32 = 0;
pub const RESOURCE: u32 = 1;

const fn v(
    name: &'static str,
    vr: u32,
    ty: VarType,
    causality: Causality,
    variability: Variability,
    min: f64,
    max: f64,
) -> VarInfo {
    VarInfo {
        min,
        max,
        ..VarInfo::new(name, vr, ty, causality, variability)
    }
}

const INF: f64 = f64::INFINITY;

pub static VARS: [VarInfo; 12] = [
    v(
        "z",
        Z,
        VarType::Real,
        Causality::Output,
        Variability::Continuous,
        -INF,
        INF,
    ),
    v(
        "tau",
        TAU,
        VarType::Real,
        Causality::Parameter,
        Variability::Fixed,
        1e-3,
        1e3,
    ),
    v(
        "u",
        U,
        VarType::Real,
        Causality::Input,
        Variability::Continuous,
        -100.0,
        100.0,
    ),
    v(
        "k",
        K,
        VarType::Real,
        Causality::Parameter,
        Variability::Tunable,
        -10.0,
        10.0,
    ),
    v(
        "y",
        Y,
        VarType::Real,
        Causality::Output,
        Variability::Continuous,
        -INF,
        INF,
    ),
    v(
        "fail_above",
        FAIL_ABOVE,
        VarType::Real,
        Causality::Parameter,
        Variability::Tunable,
        0.0,
        INF,
    ),
    v(
        "one",
        ONE,
        VarType::Real,
        Causality::Local,
        Variability::Constant,
        -INF,
        INF,
    ),
    v(
        "substeps",
        SUBSTEPS,
        VarType::Integer,
        Causality::Parameter,
        Variability::Fixed,
        1.0,
        10.0,
    ),
    v(
        "steps",
        STEPS,
        VarType::Integer,
        Causality::Output,
        Variability::Discrete,
        -INF,
        INF,
    ),
    v(
        "steady",
        STEADY,
        VarType::Boolean,
        Causality::Parameter,
        Variability::Fixed,
        -INF,
        INF,
    ),
    v(
        "label",
        LABEL,
        VarType::String,
        Causality::Parameter,
        Variability::Fixed,
        -INF,
        INF,
    ),
    v(
        "resource",
        RESOURCE,
        VarType::String,
        Causality::Local,
        Variability::Fixed,
        -INF,
        INF,
    ),
];

#[derive(Clone, Debug, PartialEq)]
pub struct Toy {
    pub tau: f64,
    pub k: f64,
    pub u: f64,
    pub du: f64,
    pub y: f64,
    pub fail_above: f64,
    pub substeps: i32,
    pub steps: i32,
    pub steady: bool,
    pub label: String,
    pub resource: String,
}

impl Toy {
    fn der_y(&self) -> f64 {
        (self.k * self.u - self.y) / self.tau
    }
}

impl Fmi2Model for Toy {
    const MODEL_IDENTIFIER: &'static str = "Toy";
    const GUID: &'static str = GUID;
    const VARIABLES: &'static [VarInfo] = &VARS;
    const LOG_CATEGORIES: &'static [&'static str] = &["logToy"];

    fn instantiate(resource_location: Option<&str>) -> Result<Self, String> {
        if resource_location == Some("file:///refuse") {
            return Err("Toy refuses the resource location file:///refuse".to_owned());
        }
        let resource = match resource_location {
            Some(r) => fmi2_cs::resource_path(r)?.display().to_string(),
            None => String::new(),
        };
        Ok(Toy {
            tau: 1.0,
            k: 2.0,
            u: 0.0,
            du: 0.0,
            y: 0.0,
            fail_above: 1e9,
            substeps: 1,
            steps: 0,
            steady: false,
            label: "toy".to_owned(),
            resource,
        })
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        Ok(match vr {
            TAU => self.tau,
            K => self.k,
            U => self.u,
            Y => self.y,
            Z => self.k * self.u + self.y,
            FAIL_ABOVE => self.fail_above,
            ONE => 1.0,
            _ => unreachable!("validated by the layer"),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        match vr {
            TAU => self.tau = value,
            K => self.k = value,
            U => self.u = value,
            FAIL_ABOVE => self.fail_above = value,
            _ => return Err(format!("vr {vr} is not settable")),
        }
        Ok(())
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, String> {
        Ok(match vr {
            SUBSTEPS => self.substeps,
            _ => self.steps,
        })
    }

    fn set_integer(&mut self, _vr: u32, value: i32) -> Result<(), String> {
        self.substeps = value;
        Ok(())
    }

    fn get_boolean(&mut self, _vr: u32) -> Result<bool, String> {
        Ok(self.steady)
    }

    fn set_boolean(&mut self, _vr: u32, value: bool) -> Result<(), String> {
        self.steady = value;
        Ok(())
    }

    fn get_string(&mut self, vr: u32) -> Result<String, String> {
        Ok(match vr {
            LABEL => self.label.clone(),
            _ => self.resource.clone(),
        })
    }

    fn set_string(&mut self, _vr: u32, value: &str) -> Result<(), String> {
        self.label = value.to_owned();
        Ok(())
    }

    fn enter_initialization(&mut self, ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        ctx.log(Status::Ok, "logToy", "Toy: entering initialization");
        Ok(())
    }

    fn exit_initialization(&mut self, ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        if self.steady {
            self.y = self.k * self.u;
        }
        let text = format!("Toy {}: initialized y = {}", ctx.instance_name(), self.y);
        ctx.log(Status::Ok, "logToy", &text);
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        let n = self.substeps.max(1);
        let dt = h / f64::from(n);
        let target = self.k * self.u;
        let mut y = self.y;
        for _ in 0..n {
            y = target + (y - target) * (-dt / self.tau).exp();
        }
        if y.abs() > self.fail_above {
            ctx.log(Status::Warning, "logToy", "Toy: limit reached");
            return Err(ModelError::discard(format!(
                "y = {y} would exceed fail_above = {}",
                self.fail_above
            )));
        }
        self.y = y;
        self.steps += 1;
        Ok(())
    }

    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        if vr == U && order == 1 {
            self.du = value;
            Ok(())
        } else {
            Err(format!("only the first derivative of u (order {order})"))
        }
    }

    fn get_real_output_derivative(&mut self, vr: u32, order: i32) -> Result<f64, String> {
        match (vr, order) {
            (Y, 1) => Ok(self.der_y()),
            (Z, 1) => Ok(self.k * self.du + self.der_y()),
            _ => Err(format!("no derivative of order {order}")),
        }
    }

    fn serialize_state(&self) -> Vec<u8> {
        let mut b = Vec::new();
        for x in [self.tau, self.k, self.u, self.du, self.y, self.fail_above] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        b.extend_from_slice(&self.substeps.to_le_bytes());
        b.extend_from_slice(&self.steps.to_le_bytes());
        b.push(u8::from(self.steady));
        b.extend_from_slice(self.label.as_bytes());
        b
    }

    fn deserialize_state(&self, bytes: &[u8]) -> Result<Self, String> {
        if bytes.len() < 57 {
            return Err(format!("Toy payload of {} bytes is too short", bytes.len()));
        }
        let f = |i: usize| f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap());
        let i = |at: usize| i32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
        Ok(Toy {
            tau: f(0),
            k: f(1),
            u: f(2),
            du: f(3),
            y: f(4),
            fail_above: f(5),
            substeps: i(48),
            steps: i(52),
            steady: bytes[56] != 0,
            label: String::from_utf8(bytes[57..].to_vec()).map_err(|e| e.to_string())?,
            resource: self.resource.clone(),
        })
    }
}

fmi2_cs::export_fmi2!(Toy);

pub const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;
pub const WARNING: sys::fmi2Status = sys::fmi2Status_fmi2Warning;
pub const DISCARD: sys::fmi2Status = sys::fmi2Status_fmi2Discard;
pub const ERROR: sys::fmi2Status = sys::fmi2Status_fmi2Error;
pub const FATAL: sys::fmi2Status = sys::fmi2Status_fmi2Fatal;

/// An instance of the toy created through `fmi2Instantiate`, with its recorder.
pub struct Fmu {
    pub c: sys::fmi2Component,
    pub rec: Box<Recorder>,
    pub callbacks: Box<sys::fmi2CallbackFunctions>,
    pub name: CString,
}

// SAFETY: an instance may be used from any one thread at a time (the tests never share one).
unsafe impl Send for Fmu {}

impl Fmu {
    /// Instantiates with `loggingOn`.
    pub fn with_logging(name: &str, logging_on: bool) -> Fmu {
        let rec = Box::<Recorder>::default();
        let callbacks = recorder::callbacks(Some(&rec));
        let name = CString::new(name).unwrap();
        let guid = CString::new(GUID).unwrap();
        // SAFETY: valid arguments.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///tmp/toy/resources".as_ptr(),
                &*callbacks,
                0,
                i32::from(logging_on),
            )
        };
        assert!(!c.is_null(), "instantiate failed: {:?}", rec.all());
        Fmu {
            c,
            rec,
            callbacks,
            name,
        }
    }

    /// Instantiates with logging off.
    pub fn new(name: &str) -> Fmu {
        Self::with_logging(name, false)
    }

    /// setupExperiment(start) + enter + exit.
    pub fn init(&self, start: f64) {
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), OK);
        }
    }

    pub fn set_real(&self, vr: u32, value: f64) -> sys::fmi2Status {
        // SAFETY: live instance, one element.
        unsafe { fmi2SetReal(self.c, &vr, 1, &value) }
    }

    pub fn set_integer(&self, vr: u32, value: i32) -> sys::fmi2Status {
        // SAFETY: live instance, one element.
        unsafe { fmi2SetInteger(self.c, &vr, 1, &value) }
    }

    pub fn get_real(&self, vr: u32) -> (sys::fmi2Status, f64) {
        let mut x = f64::NAN;
        // SAFETY: live instance, one element.
        let s = unsafe { fmi2GetReal(self.c, &vr, 1, &mut x) };
        (s, x)
    }

    pub fn real(&self, vr: u32) -> f64 {
        let (s, x) = self.get_real(vr);
        assert_eq!(s, OK, "{:?}", self.rec.all());
        x
    }

    pub fn get_integer(&self, vr: u32) -> (sys::fmi2Status, i32) {
        let mut x = -1;
        // SAFETY: live instance, one element.
        let s = unsafe { fmi2GetInteger(self.c, &vr, 1, &mut x) };
        (s, x)
    }

    pub fn get_string(&self, vr: u32) -> (sys::fmi2Status, String) {
        let mut p: sys::fmi2String = std::ptr::null();
        // SAFETY: live instance, one element; the string is read before the next call.
        let s = unsafe { fmi2GetString(self.c, &vr, 1, &mut p) };
        let text = if p.is_null() {
            String::new()
        } else {
            // SAFETY: valid until the next call.
            unsafe { CStr::from_ptr(p as *const c_char) }
                .to_string_lossy()
                .into_owned()
        };
        (s, text)
    }

    pub fn step(&self, t: f64, h: f64) -> sys::fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }

    pub fn reset(&self) -> sys::fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2Reset(self.c) }
    }

    /// All messages so far (and clears them).
    pub fn log(&self) -> Vec<Rec> {
        self.rec.take()
    }

    /// The messages so far joined, for `contains` checks (clears them).
    pub fn log_text(&self) -> String {
        self.log()
            .iter()
            .map(|r| format!("[{}|{}] {}", r.status, r.category, r.message))
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Asserts that an error was logged containing every needle, and clears the log.
    pub fn assert_error_logged(&self, needles: &[&str]) {
        let log = self.log();
        let hit = log.iter().any(|r| {
            r.status == ERROR
                && r.category == "logStatusError"
                && needles.iter().all(|n| r.message.contains(n))
        });
        assert!(hit, "no error containing {needles:?} in {log:#?}");
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        assert!(
            self.rec.violations().is_empty(),
            "logger misuse: {:?}",
            self.rec.violations()
        );
        // SAFETY: live instance, freed once.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// The analytic value of `y` after one step `h` from `y0` with input `u`.
pub fn lag(y0: f64, k: f64, u: f64, tau: f64, h: f64) -> f64 {
    k * u + (y0 - k * u) * (-h / tau).exp()
}
