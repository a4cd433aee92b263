//! The call catalog: every one of the 34 common and Co-Simulation FMI 2.0 functions of the
//! built valve library, called through its C API (dlopen, as an importer does) in every
//! reachable state, and a list of invalid-argument cases. The 10 Model Exchange functions,
//! which the library exports too, are refused on its Co-Simulation instances.
//!
//! For every call it proves that
//!
//! * the status is the one of the expected table (written from the FMI 2.0 state machine,
//!   section 4.2.4, and the layer's documented choices);
//! * a non-OK status comes with a log message of that status that starts with the function's
//!   name (and says "not allowed in state <state>" for a call in the wrong state, or names the
//!   variable and the value for a value error);
//! * no log call had a NULL category or instance name, or a format other than "%s";
//! * the instance is consistent afterwards: restoring a state saved before (in instantiated,
//!   and in stepComplete where the path went through it) and `fmi2Reset` each give an
//!   instance that reproduces the reference run of `tests/common/reliability/reference.rs` bit for bit.
//!
//! The table is printed (`cargo test --release --test fmu_catalog -- --nocapture`) and must
//! equal the committed `tests/golden/fmu_catalog.md` (numbers inside messages aside), so that a
//! changed status or message is a visible change of that file.
//!
//! The state `fatal` is not reachable: no call path of the valve returns `fmi2Fatal` (it
//! would take a panic in the model; crates/fmi2-cs/tests/panics.rs covers that path with a
//! toy model). Its column says "n/r".

mod common;
#[path = "common/reliability/mod.rs"]
mod reliability;

use std::cell::RefCell;
use std::ffi::{CString, c_char};
use std::fmt::Write as _;
use std::ptr::{null, null_mut};
use std::rc::Rc;

// The layer's machine states, named as the standard names them.
use fmi2_cs::MachineState as St;
use fmi2_cs::Status;
use fmi2_cs::sys;
use reliability::c_fmu::{
    self, CFmu, InstantiateArgs, a_fixed_real_parameter, lib, real_output_vrs, st, unused_vr, vr,
};
use reliability::reference::{self, P_U0};

/// The reachable states of Co-Simulation, in the order of the table.
const STATES: [St; 6] = [
    St::Instantiated,
    St::InitializationMode,
    St::StepComplete,
    St::StepFailed,
    St::Terminated,
    St::Error,
];

/// An instance driven into a state, with states saved on the way for the consistency check.
struct Cell {
    f: CFmu,
    state: St,
    /// Saved in instantiated, right after `fmi2Instantiate`.
    s_inst: sys::fmi2FMUstate,
    /// Saved in stepComplete right after initialization (paths through stepComplete only).
    s_done: Option<sys::fmi2FMUstate>,
}

impl Cell {
    fn new(state: St) -> Cell {
        let f = CFmu::new();
        let (s, s_inst) = f.get_state();
        assert_eq!(s, Status::Ok);
        let mut s_done = None;
        match state {
            St::Instantiated => {}
            St::InitializationMode => {
                assert_eq!(f.setup(0.0), Status::Ok);
                assert_eq!(f.set_real(&[vr("p_u")], &[P_U0]), Status::Ok);
                assert_eq!(f.enter(), Status::Ok);
            }
            _ => {
                f.init(P_U0);
                s_done = Some(f.get_state().1);
                match state {
                    St::StepFailed => {
                        // A ramp that takes p_u below zero within the step: the model discards.
                        assert_eq!(f.set_input_derivative(vr("p_u"), 1, -1e12), Status::Ok);
                        assert_eq!(f.do_step(0.0, 1.0), Status::Discard);
                        f.assert_logged(Status::Discard, &["fmi2DoStep", "p_u"]);
                    }
                    St::Terminated => assert_eq!(f.terminate(), Status::Ok),
                    St::Error => {
                        assert_eq!(f.set_real(&[vr("p_u")], &[f64::NAN]), Status::Error);
                    }
                    _ => {}
                }
            }
        }
        f.take_log();
        Cell {
            f,
            state,
            s_inst,
            s_done,
        }
    }

    fn c(&self) -> sys::fmi2Component {
        self.f.c
    }

    /// The consistency check (see the module documentation).
    fn assert_consistent(&self, what: &str) {
        self.f.assert_no_violations();
        if let Some(s) = self.s_done {
            reference::assert_restore_reproduces(&self.f, s, false, what);
        }
        reference::assert_restore_reproduces(&self.f, self.s_inst, true, what);
        reference::assert_reset_reproduces(&self.f, what);
        self.f.assert_no_violations();
    }
}

/// What a catalog call returned.
#[derive(Debug, Clone, PartialEq)]
enum Got {
    Status(Status),
    /// A function without a result (`fmi2FreeInstance`).
    Void,
    /// `fmi2Instantiate` returned an instance.
    NonNull,
    /// `fmi2Instantiate` returned NULL.
    Null,
    /// A string result.
    Text(String),
}

impl Got {
    fn cell(&self) -> String {
        match self {
            Got::Status(s) => s.c_name().trim_start_matches("fmi2").to_owned(),
            Got::Void => "void".to_owned(),
            Got::NonNull => "instance".to_owned(),
            Got::Null => "NULL".to_owned(),
            Got::Text(t) => format!("\"{t}\""),
        }
    }
}

type CallFn = fn(&mut Cell) -> Got;

/// One row: a function, its canonical (valid) arguments, and the expected result per state:
/// `O` OK, `E` Error because the state does not allow the call, `e` Error for another reason
/// (said in `why`), `D` Discard, `V` void, `P` an instance, `S` a string.
struct Row {
    name: &'static str,
    args: &'static str,
    expect: &'static str,
    why: &'static str,
    call: CallFn,
}

fn status(s: sys::fmi2Status) -> Got {
    Got::Status(st(s))
}

/// A state of the cell's instance taken now (the canonical argument of the state functions).
fn state_now(cell: &Cell) -> sys::fmi2FMUstate {
    let (s, p) = cell.f.get_state();
    assert_eq!(s, Status::Ok, "{:?}", cell.f.take_log());
    p
}

/// The 34 functions (the order of the standard's header).
fn rows() -> Vec<Row> {
    vec![
        Row {
            name: "fmi2GetTypesPlatform",
            args: "",
            expect: "SSSSSS",
            why: "",
            // SAFETY: returns a static string.
            call: |_| {
                Got::Text(
                    unsafe { c_fmu::text((lib().fmi2GetTypesPlatform)()) }.unwrap_or_default(),
                )
            },
        },
        Row {
            name: "fmi2GetVersion",
            args: "",
            expect: "SSSSSS",
            why: "",
            // SAFETY: returns a static string.
            call: |_| {
                Got::Text(unsafe { c_fmu::text((lib().fmi2GetVersion)()) }.unwrap_or_default())
            },
        },
        Row {
            name: "fmi2SetDebugLogging",
            args: "on, all categories",
            expect: "OOOOOO",
            why: "",
            // SAFETY: live instance, no categories.
            call: |c| status(unsafe { (lib().fmi2SetDebugLogging)(c.c(), 1, 0, null()) }),
        },
        Row {
            name: "fmi2Instantiate",
            args: "a second instance",
            expect: "PPPPPP",
            why: "",
            call: |_| match CFmu::instantiate(&InstantiateArgs::default()) {
                Ok(second) => {
                    assert!(
                        reference::full_run(&second).ok().as_deref() == Some(reference::expected()),
                        "a second instance does not reproduce the reference run"
                    );
                    Got::NonNull
                }
                Err(_) => Got::Null,
            },
        },
        Row {
            name: "fmi2FreeInstance",
            args: "",
            expect: "VVVVVV",
            why: "",
            call: |c| {
                // SAFETY: the live instance; marked freed below so that it is not freed again.
                unsafe { (lib().fmi2FreeInstance)(c.f.c) };
                c.f.c = null_mut();
                Got::Void
            },
        },
        Row {
            name: "fmi2SetupExperiment",
            args: "no tolerance, start 0, no stop",
            expect: "OEEEEE",
            why: "",
            call: |c| Got::Status(c.f.setup(0.0)),
        },
        Row {
            name: "fmi2EnterInitializationMode",
            args: "",
            expect: "OEEEEE",
            why: "",
            call: |c| Got::Status(c.f.enter()),
        },
        Row {
            name: "fmi2ExitInitializationMode",
            args: "",
            expect: "EOEEEE",
            why: "",
            call: |c| Got::Status(c.f.exit()),
        },
        Row {
            name: "fmi2Terminate",
            args: "",
            expect: "EEOOEE",
            why: "",
            call: |c| Got::Status(c.f.terminate()),
        },
        Row {
            name: "fmi2Reset",
            args: "",
            expect: "OOOOOO",
            why: "",
            call: |c| Got::Status(c.f.reset()),
        },
        Row {
            name: "fmi2GetReal",
            args: "p_u",
            expect: "OOOOOO",
            why: "",
            call: |c| {
                let (s, v) = c.f.get_real(&[vr("p_u")]);
                if s == Status::Ok {
                    let want = if c.state == St::Instantiated {
                        hydraulics::units::P_ATM
                    } else {
                        P_U0
                    };
                    assert_eq!(v[0], want, "p_u read back in {}", c.state.name());
                }
                Got::Status(s)
            },
        },
        Row {
            name: "fmi2GetInteger",
            args: "solver.method",
            expect: "OOOOOO",
            why: "",
            call: |c| {
                let (s, v) = c.f.get_integer(&[vr("solver.method")]);
                if s == Status::Ok {
                    assert_eq!(v[0], 1);
                }
                Got::Status(s)
            },
        },
        Row {
            name: "fmi2GetBoolean",
            args: "init.steady",
            expect: "OOOOOO",
            why: "",
            call: |c| {
                let mut b = 0;
                // SAFETY: live instance, one element.
                let s = st(unsafe { (lib().fmi2GetBoolean)(c.c(), &vr("init.steady"), 1, &mut b) });
                if s == Status::Ok {
                    assert_eq!(b, sys::fmi2True as i32);
                }
                Got::Status(s)
            },
        },
        Row {
            name: "fmi2GetString",
            args: "none (no String variables)",
            expect: "OOOOOO",
            why: "",
            // SAFETY: live instance, zero-length arrays.
            call: |c| status(unsafe { (lib().fmi2GetString)(c.c(), null(), 0, null_mut()) }),
        },
        Row {
            name: "fmi2SetReal",
            args: "p_u = 2.1 MPa",
            expect: "OOOEEE",
            why: "",
            call: |c| Got::Status(c.f.set_real(&[vr("p_u")], &[P_U0])),
        },
        Row {
            name: "fmi2SetInteger",
            args: "solver.method = 1",
            expect: "OOeEEE",
            why: "Error in stepComplete: a fixed parameter may only be set before initialization ends",
            call: |c| Got::Status(c.f.set_integer(&[vr("solver.method")], &[1])),
        },
        Row {
            name: "fmi2SetBoolean",
            args: "init.steady = true",
            expect: "OOeEEE",
            why: "Error in stepComplete: a fixed parameter may only be set before initialization ends",
            // SAFETY: live instance, one element.
            call: |c| status(unsafe { (lib().fmi2SetBoolean)(c.c(), &vr("init.steady"), 1, &1) }),
        },
        Row {
            name: "fmi2SetString",
            args: "none",
            expect: "OOOEEE",
            why: "",
            // SAFETY: live instance, zero-length arrays.
            call: |c| status(unsafe { (lib().fmi2SetString)(c.c(), null(), 0, null()) }),
        },
        Row {
            name: "fmi2GetFMUstate",
            args: "new state",
            expect: "OOOOOO",
            why: "",
            call: |c| Got::Status(c.f.get_state().0),
        },
        Row {
            name: "fmi2SetFMUstate",
            args: "a state taken just before",
            expect: "OOOOOO",
            why: "",
            call: |c| {
                let s = state_now(c);
                Got::Status(c.f.set_state(s))
            },
        },
        Row {
            name: "fmi2FreeFMUstate",
            args: "a state taken just before",
            expect: "OOOOOO",
            why: "",
            call: |c| {
                let mut s = state_now(c);
                let r = c.f.free_state(&mut s);
                assert!(s.is_null(), "fmi2FreeFMUstate must set *FMUstate to NULL");
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2SerializedFMUstateSize",
            args: "a state taken just before",
            expect: "OOOOOO",
            why: "",
            call: |c| {
                let s = state_now(c);
                let mut n = 0usize;
                // SAFETY: live instance and state, a valid size slot.
                let r = st(unsafe { (lib().fmi2SerializedFMUstateSize)(c.c(), s, &mut n) });
                assert!(r != Status::Ok || n > 0);
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2SerializeFMUstate",
            args: "a state taken just before",
            expect: "OOOOOO",
            why: "",
            call: |c| {
                let s = state_now(c);
                Got::Status(c.f.serialize(s).0)
            },
        },
        Row {
            name: "fmi2DeSerializeFMUstate",
            args: "bytes of a state taken just before",
            expect: "OOOOOO",
            why: "",
            call: |c| {
                let s = state_now(c);
                let (r, bytes) = c.f.serialize(s);
                assert_eq!(r, Status::Ok);
                Got::Status(c.f.deserialize(&bytes).0)
            },
        },
        Row {
            name: "fmi2GetDirectionalDerivative",
            args: "d q_d / d p_u",
            expect: "EOOOOE",
            why: "Error in error: the layer refuses there (the standard allows it; an errored model is not worth differentiating)",
            call: |c| {
                let mut d = f64::NAN;
                let r = directional(c, "q_d", "p_u", 1.0, &mut d);
                if r == Status::Ok {
                    assert!(d.is_finite(), "d q_d / d p_u = {d}");
                }
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2SetRealInputDerivatives",
            args: "d p_u / dt = 0",
            expect: "OOOEEE",
            why: "",
            call: |c| Got::Status(c.f.set_input_derivative(vr("p_u"), 1, 0.0)),
        },
        Row {
            name: "fmi2GetRealOutputDerivatives",
            args: "d q_d / dt",
            expect: "EEOOOO",
            why: "",
            call: |c| {
                let mut d = f64::NAN;
                // SAFETY: live instance, one-element arrays.
                let r = st(unsafe {
                    (lib().fmi2GetRealOutputDerivatives)(c.c(), &vr("q_d"), 1, &1, &mut d)
                });
                if r == Status::Ok {
                    assert!(d.is_finite(), "d q_d / dt = {d}");
                }
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2DoStep",
            args: "t = 0, h = 0.1 ms",
            expect: "EEOEEE",
            why: "",
            call: |c| Got::Status(c.f.do_step(0.0, 1e-4)),
        },
        Row {
            name: "fmi2CancelStep",
            args: "",
            expect: "eeeeee",
            why: "Error in every state: steps are synchronous, none is ever in progress to cancel",
            // SAFETY: live instance.
            call: |c| status(unsafe { (lib().fmi2CancelStep)(c.c()) }),
        },
        Row {
            name: "fmi2GetStatus",
            args: "fmi2DoStepStatus",
            expect: "EEOOOE",
            why: "",
            call: |c| {
                let mut v = 99;
                // SAFETY: live instance, a valid value slot.
                let r = st(unsafe {
                    (lib().fmi2GetStatus)(c.c(), sys::fmi2StatusKind_fmi2DoStepStatus, &mut v)
                });
                if r == Status::Ok {
                    let want = if c.state == St::StepFailed {
                        sys::fmi2Status_fmi2Discard
                    } else {
                        sys::fmi2Status_fmi2OK
                    };
                    assert_eq!(v, want, "fmi2DoStepStatus in {}", c.state.name());
                }
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2GetRealStatus",
            args: "fmi2LastSuccessfulTime",
            expect: "EEOOOE",
            why: "",
            call: |c| {
                let mut v = f64::NAN;
                // SAFETY: live instance, a valid value slot.
                let r = st(unsafe {
                    (lib().fmi2GetRealStatus)(
                        c.c(),
                        sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                        &mut v,
                    )
                });
                if r == Status::Ok {
                    assert_eq!(v, 0.0);
                }
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2GetIntegerStatus",
            args: "fmi2DoStepStatus",
            expect: "EEDDDE",
            why: "Discard: FMI 2.0 defines no Integer status kind",
            call: |c| {
                let mut v = 0;
                // SAFETY: live instance, a valid value slot.
                status(unsafe {
                    (lib().fmi2GetIntegerStatus)(
                        c.c(),
                        sys::fmi2StatusKind_fmi2DoStepStatus,
                        &mut v,
                    )
                })
            },
        },
        Row {
            name: "fmi2GetBooleanStatus",
            args: "fmi2Terminated",
            expect: "EEOOOE",
            why: "",
            call: |c| {
                let mut v = -1;
                // SAFETY: live instance, a valid value slot.
                let r = st(unsafe {
                    (lib().fmi2GetBooleanStatus)(c.c(), sys::fmi2StatusKind_fmi2Terminated, &mut v)
                });
                if r == Status::Ok {
                    assert_eq!(v, sys::fmi2False as i32);
                }
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2GetStringStatus",
            args: "fmi2PendingStatus",
            expect: "EEDDDE",
            why: "Discard: fmi2PendingStatus exists only while a step is pending, which never happens",
            call: |c| {
                let mut v: sys::fmi2String = null();
                // SAFETY: live instance, a valid value slot.
                status(unsafe {
                    (lib().fmi2GetStringStatus)(
                        c.c(),
                        sys::fmi2StatusKind_fmi2PendingStatus,
                        &mut v,
                    )
                })
            },
        },
    ]
}

fn expected_got(letter: u8) -> Got {
    match letter {
        b'O' => Got::Status(Status::Ok),
        b'E' | b'e' => Got::Status(Status::Error),
        b'D' => Got::Status(Status::Discard),
        b'V' => Got::Void,
        b'P' => Got::NonNull,
        b'S' => Got::Text(String::new()),
        other => panic!("unknown letter {}", other as char),
    }
}

/// Runs one catalog cell; returns its table text.
fn run_cell(row: &Row, state: St) -> String {
    let mut cell = Cell::new(state);
    let what = format!("{} in {}", row.name, state.name());
    let got = (row.call)(&mut cell);
    let letter = row.expect.as_bytes()[STATES.iter().position(|s| *s == state).unwrap()];
    match (&got, expected_got(letter)) {
        (Got::Text(t), Got::Text(_)) => {
            let want = if row.name == "fmi2GetVersion" {
                "2.0"
            } else {
                "default"
            };
            assert_eq!(t, want, "{what}");
        }
        (g, want) => assert_eq!(*g, want, "{what}: {:?}", cell.f.take_log()),
    }
    if let Got::Status(s) = got
        && s != Status::Ok
    {
        let mut needles = vec![format!("{}:", row.name)];
        if letter == b'E' {
            needles.push(format!("not allowed in state {}", state.name()));
        }
        let needles: Vec<&str> = needles.iter().map(String::as_str).collect();
        let log = cell.f.take_log();
        assert!(
            log.iter().any(|r| st(r.status) == s
                && r.message.starts_with(needles[0])
                && needles.iter().all(|n| r.message.contains(n))),
            "{what}: no {s} message with {needles:?}: {log:?}"
        );
    }
    if cell.f.c.is_null() {
        // Freed: the library must still give working instances.
        let fresh = CFmu::new();
        assert!(
            reference::full_run(&fresh).ok().as_deref() == Some(reference::expected()),
            "{what}: a new instance does not reproduce the reference run"
        );
        fresh.assert_no_violations();
    } else {
        cell.assert_consistent(&what);
    }
    got.cell()
}

// -------------------------------------------------------------------------------------------
// Invalid arguments

/// One invalid-argument case.
struct Case {
    name: String,
    state: St,
    expect: Status,
    /// Substrings of the expected log message (the first is the function name).
    needles: Vec<String>,
    call: Box<dyn Fn(&mut Cell) -> Status>,
    /// The message of a refused `fmi2Instantiate` (checked inside `call`).
    message: Rc<RefCell<String>>,
}

fn case(
    name: impl Into<String>,
    state: St,
    expect: Status,
    needles: &[&str],
    call: impl Fn(&mut Cell) -> Status + 'static,
) -> Case {
    Case {
        name: name.into(),
        state,
        expect,
        needles: needles.iter().map(|s| (*s).to_owned()).collect(),
        call: Box::new(call),
        message: Rc::default(),
    }
}

/// `fmi2GetDirectionalDerivative` of one unknown by one known with the seed `dv`, into `d`.
fn directional(c: &Cell, unknown: &str, known: &str, dv: f64, d: &mut f64) -> Status {
    // SAFETY: live instance, one-element arrays.
    st(unsafe {
        (lib().fmi2GetDirectionalDerivative)(c.c(), &vr(unknown), 1, &vr(known), 1, &dv, d)
    })
}

fn set_real_case(state: St, name: &'static str, x: f64, needles: &[&str]) -> Case {
    let mut all = vec!["fmi2SetReal", name];
    all.extend_from_slice(needles);
    case(
        format!("fmi2SetReal {name} = {x}"),
        state,
        Status::Error,
        &all,
        move |c| c.f.set_real(&[vr(name)], &[x]),
    )
}

fn do_step_case(t: f64, h: f64, needles: &[&str]) -> Case {
    let mut all = vec!["fmi2DoStep"];
    all.extend_from_slice(needles);
    case(
        format!("fmi2DoStep t = {t}, h = {h}"),
        St::StepComplete,
        Status::Error,
        &all,
        move |c| c.f.do_step(t, h),
    )
}

#[allow(clippy::too_many_lines)]
fn cases() -> Vec<Case> {
    use St::*;
    use Status::{Discard, Error};
    let fixed = a_fixed_real_parameter();
    let fixed_name: &'static str = fixed.name.as_str();
    let unused = unused_vr();
    let unused_text = format!("unknown value reference {unused}");
    let mut v = vec![
        // NULL arrays with a non-zero count, NULL output pointers.
        case(
            "fmi2GetReal vr[] NULL",
            StepComplete,
            Error,
            &["fmi2GetReal", "vr[] is NULL"],
            |c| {
                let mut x = 0.0;
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetReal)(c.c(), null(), 1, &mut x) })
            },
        ),
        case(
            "fmi2GetReal value[] NULL",
            StepComplete,
            Error,
            &["fmi2GetReal", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetReal)(c.c(), &vr("q_d"), 1, null_mut()) })
            },
        ),
        case(
            "fmi2SetReal value[] NULL",
            StepComplete,
            Error,
            &["fmi2SetReal", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetReal)(c.c(), &vr("p_u"), 1, null()) })
            },
        ),
        case(
            "fmi2SetReal vr[] NULL",
            StepComplete,
            Error,
            &["fmi2SetReal", "vr[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetReal)(c.c(), null(), 2, [1.0, 2.0].as_ptr()) })
            },
        ),
        case(
            "fmi2GetInteger value[] NULL",
            StepComplete,
            Error,
            &["fmi2GetInteger", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetInteger)(c.c(), &vr("contact"), 1, null_mut()) })
            },
        ),
        case(
            "fmi2SetInteger vr[] NULL",
            Instantiated,
            Error,
            &["fmi2SetInteger", "vr[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetInteger)(c.c(), null(), 1, &1) })
            },
        ),
        case(
            "fmi2GetBoolean value[] NULL",
            StepComplete,
            Error,
            &["fmi2GetBoolean", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetBoolean)(c.c(), &vr("init.steady"), 1, null_mut()) })
            },
        ),
        case(
            "fmi2SetBoolean value[] NULL",
            Instantiated,
            Error,
            &["fmi2SetBoolean", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetBoolean)(c.c(), &vr("init.steady"), 1, null()) })
            },
        ),
        case(
            "fmi2GetString value[] NULL",
            StepComplete,
            Error,
            &["fmi2GetString", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetString)(c.c(), &1, 1, null_mut()) })
            },
        ),
        case(
            "fmi2SetString value[] NULL",
            Instantiated,
            Error,
            &["fmi2SetString", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetString)(c.c(), &1, 1, null()) })
            },
        ),
        case(
            "fmi2SetDebugLogging categories[] NULL",
            StepComplete,
            Error,
            &["fmi2SetDebugLogging", "categories[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetDebugLogging)(c.c(), 1, 2, null()) })
            },
        ),
        case(
            "fmi2SetDebugLogging categories[0] NULL",
            StepComplete,
            Error,
            &["fmi2SetDebugLogging", "categories[0] is NULL"],
            |c| {
                let cats: [sys::fmi2String; 1] = [null()];
                // SAFETY: live instance; the NULL string is the point.
                st(unsafe { (lib().fmi2SetDebugLogging)(c.c(), 1, 1, cats.as_ptr()) })
            },
        ),
        case(
            "fmi2SetDebugLogging unknown category",
            StepComplete,
            Error,
            &[
                "fmi2SetDebugLogging",
                "unknown log category \"logNoSuchCategory\"",
            ],
            |c| {
                let cats: [sys::fmi2String; 1] = [c"logNoSuchCategory".as_ptr()];
                // SAFETY: live instance, one category string.
                st(unsafe { (lib().fmi2SetDebugLogging)(c.c(), 1, 1, cats.as_ptr()) })
            },
        ),
        case(
            "fmi2GetFMUstate FMUstate NULL",
            StepComplete,
            Error,
            &["fmi2GetFMUstate", "FMUstate is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe { (lib().fmi2GetFMUstate)(c.c(), null_mut()) })
            },
        ),
        case(
            "fmi2SetFMUstate NULL",
            StepComplete,
            Error,
            &["fmi2SetFMUstate", "FMUstate is NULL"],
            |c| c.f.set_state(null_mut()),
        ),
        case(
            "fmi2FreeFMUstate FMUstate NULL",
            StepComplete,
            Error,
            &["fmi2FreeFMUstate", "FMUstate is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe { (lib().fmi2FreeFMUstate)(c.c(), null_mut()) })
            },
        ),
        case(
            "fmi2SetFMUstate of another instance",
            StepComplete,
            Error,
            &["fmi2SetFMUstate", "not a live FMU state of this instance"],
            |c| {
                let other = CFmu::new();
                let (_, s) = other.get_state();
                c.f.set_state(s)
            },
        ),
        case(
            "fmi2FreeFMUstate of another instance",
            StepComplete,
            Error,
            &["fmi2FreeFMUstate", "not a live FMU state of this instance"],
            |c| {
                let other = CFmu::new();
                let (_, mut s) = other.get_state();
                c.f.free_state(&mut s)
            },
        ),
        case(
            "fmi2SerializedFMUstateSize size NULL",
            StepComplete,
            Error,
            &["fmi2SerializedFMUstateSize", "size is NULL"],
            |c| {
                let s = state_now(c);
                // SAFETY: live instance and state; the NULL size is the point.
                st(unsafe { (lib().fmi2SerializedFMUstateSize)(c.c(), s, null_mut()) })
            },
        ),
        case(
            "fmi2SerializeFMUstate buffer NULL",
            StepComplete,
            Error,
            &["fmi2SerializeFMUstate", "serializedState[] is NULL"],
            |c| {
                let s = state_now(c);
                let n = c.f.serialize(s).1.len();
                // SAFETY: live instance and state; the NULL buffer is the point.
                st(unsafe { (lib().fmi2SerializeFMUstate)(c.c(), s, null_mut(), n) })
            },
        ),
        case(
            "fmi2SerializeFMUstate size too small",
            StepComplete,
            Error,
            &[
                "fmi2SerializeFMUstate",
                "size = 10, but the serialized state has",
            ],
            |c| {
                let s = state_now(c);
                let mut buf = [0 as c_char; 10];
                // SAFETY: live instance and state, a buffer of 10 bytes.
                st(unsafe { (lib().fmi2SerializeFMUstate)(c.c(), s, buf.as_mut_ptr(), 10) })
            },
        ),
        case(
            "fmi2DeSerializeFMUstate bytes NULL",
            StepComplete,
            Error,
            &["fmi2DeSerializeFMUstate", "serializedState[] is NULL"],
            |c| {
                let mut s: sys::fmi2FMUstate = null_mut();
                // SAFETY: live instance; the NULL buffer is the point.
                st(unsafe { (lib().fmi2DeSerializeFMUstate)(c.c(), null(), 10, &mut s) })
            },
        ),
        case(
            "fmi2DeSerializeFMUstate FMUstate NULL",
            StepComplete,
            Error,
            &["fmi2DeSerializeFMUstate", "FMUstate is NULL"],
            |c| {
                let s = state_now(c);
                let bytes = c.f.serialize(s).1;
                // SAFETY: live instance, the bytes; the NULL slot is the point.
                st(unsafe {
                    (lib().fmi2DeSerializeFMUstate)(
                        c.c(),
                        bytes.as_ptr().cast(),
                        bytes.len(),
                        null_mut(),
                    )
                })
            },
        ),
        case(
            "fmi2DeSerializeFMUstate garbage",
            StepComplete,
            Error,
            &["fmi2DeSerializeFMUstate", "refused 5 bytes", "truncated"],
            |c| c.f.deserialize(b"FMI2C").0,
        ),
        case(
            "fmi2GetDirectionalDerivative dvUnknown[] NULL",
            StepComplete,
            Error,
            &["fmi2GetDirectionalDerivative", "dvUnknown[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe {
                    (lib().fmi2GetDirectionalDerivative)(
                        c.c(),
                        &vr("q_d"),
                        1,
                        &vr("p_u"),
                        1,
                        &1.0,
                        null_mut(),
                    )
                })
            },
        ),
        case(
            "fmi2GetDirectionalDerivative vKnown_ref[] NULL",
            StepComplete,
            Error,
            &["fmi2GetDirectionalDerivative", "vKnown_ref[] is NULL"],
            |c| {
                let mut d = 0.0;
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe {
                    (lib().fmi2GetDirectionalDerivative)(
                        c.c(),
                        &vr("q_d"),
                        1,
                        null(),
                        1,
                        &1.0,
                        &mut d,
                    )
                })
            },
        ),
        case(
            "fmi2SetRealInputDerivatives order[] NULL",
            StepComplete,
            Error,
            &["fmi2SetRealInputDerivatives", "order[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe {
                    (lib().fmi2SetRealInputDerivatives)(c.c(), &vr("p_u"), 1, null(), &0.0)
                })
            },
        ),
        case(
            "fmi2GetRealOutputDerivatives value[] NULL",
            StepComplete,
            Error,
            &["fmi2GetRealOutputDerivatives", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe {
                    (lib().fmi2GetRealOutputDerivatives)(c.c(), &vr("q_d"), 1, &1, null_mut())
                })
            },
        ),
        case(
            "fmi2GetStatus value NULL",
            StepComplete,
            Error,
            &["fmi2GetStatus", "value is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe {
                    (lib().fmi2GetStatus)(c.c(), sys::fmi2StatusKind_fmi2DoStepStatus, null_mut())
                })
            },
        ),
        case(
            "fmi2GetRealStatus value NULL",
            StepComplete,
            Error,
            &["fmi2GetRealStatus", "value is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe {
                    (lib().fmi2GetRealStatus)(
                        c.c(),
                        sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                        null_mut(),
                    )
                })
            },
        ),
        case(
            "fmi2GetIntegerStatus value NULL",
            StepComplete,
            Error,
            &["fmi2GetIntegerStatus", "value is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe {
                    (lib().fmi2GetIntegerStatus)(
                        c.c(),
                        sys::fmi2StatusKind_fmi2DoStepStatus,
                        null_mut(),
                    )
                })
            },
        ),
        case(
            "fmi2GetBooleanStatus value NULL",
            StepComplete,
            Error,
            &["fmi2GetBooleanStatus", "value is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe {
                    (lib().fmi2GetBooleanStatus)(
                        c.c(),
                        sys::fmi2StatusKind_fmi2Terminated,
                        null_mut(),
                    )
                })
            },
        ),
        case(
            "fmi2GetStringStatus value NULL",
            StepComplete,
            Error,
            &["fmi2GetStringStatus", "value is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe {
                    (lib().fmi2GetStringStatus)(
                        c.c(),
                        sys::fmi2StatusKind_fmi2PendingStatus,
                        null_mut(),
                    )
                })
            },
        ),
        // Value references.
        case(
            "fmi2GetReal unknown vr",
            StepComplete,
            Error,
            &["fmi2GetReal", &unused_text],
            move |c| c.f.get_real(&[unused]).0,
        ),
        case(
            "fmi2SetReal unknown vr",
            StepComplete,
            Error,
            &["fmi2SetReal", &unused_text],
            move |c| c.f.set_real(&[unused], &[1.0]),
        ),
        case(
            "fmi2GetInteger of a Real (p_u)",
            StepComplete,
            Error,
            &["fmi2GetInteger", "the Real variable p_u, not a Integer"],
            |c| c.f.get_integer(&[vr("p_u")]).0,
        ),
        case(
            "fmi2GetReal of an Integer (solver.method)",
            StepComplete,
            Error,
            &[
                "fmi2GetReal",
                "the Integer variable solver.method, not a Real",
            ],
            |c| c.f.get_real(&[vr("solver.method")]).0,
        ),
        case(
            "fmi2SetBoolean of a Real (p_u)",
            Instantiated,
            Error,
            &["fmi2SetBoolean", "the Real variable p_u, not a Boolean"],
            |c| {
                // SAFETY: live instance, one element.
                st(unsafe { (lib().fmi2SetBoolean)(c.c(), &vr("p_u"), 1, &1) })
            },
        ),
        case(
            "fmi2SetReal of an output (q_d)",
            StepComplete,
            Error,
            &["fmi2SetReal", "q_d (continuous output) can never be set"],
            |c| c.f.set_real(&[vr("q_d")], &[1e-4]),
        ),
        case(
            "fmi2GetReal of an output before initialization",
            Instantiated,
            Error,
            &[
                "fmi2GetReal",
                "q_d (continuous output) has no value before fmi2EnterInitializationMode",
            ],
            |c| c.f.get_real(&[vr("q_d")]).0,
        ),
        case(
            format!("fmi2SetReal fixed parameter {fixed_name} after initialization"),
            StepComplete,
            Error,
            &[
                "fmi2SetReal",
                fixed_name,
                "(fixed parameter) cannot be set in state stepComplete",
            ],
            move |c| c.f.set_real(&[vr(fixed_name)], &[1e-3]),
        ),
        case(
            "fmi2SetInteger solver.method = 3",
            Instantiated,
            Error,
            &[
                "fmi2SetInteger",
                "solver.method = 3 is outside its range [1, 2]",
            ],
            |c| c.f.set_integer(&[vr("solver.method")], &[3]),
        ),
        // Values.
        set_real_case(
            StepComplete,
            "p_u",
            f64::NAN,
            &["p_u = NaN is not a finite number"],
        ),
        set_real_case(
            StepComplete,
            "p_u",
            f64::INFINITY,
            &["p_u = inf is not a finite number"],
        ),
        set_real_case(
            Instantiated,
            "p_d",
            f64::NEG_INFINITY,
            &["p_d = -inf is not a finite number"],
        ),
        set_real_case(
            StepComplete,
            "p_u",
            -1.0,
            &["p_u = -1 is outside its range [0, 40000000]"],
        ),
        set_real_case(
            StepComplete,
            "p_u",
            4.000001e7,
            &["p_u = 40000010 is outside its range [0, 40000000]"],
        ),
        set_real_case(
            InitializationMode,
            "h_c",
            -1e-9,
            &["h_c = -0.000000001 is outside its range [0, 0.004]"],
        ),
        set_real_case(
            StepComplete,
            "h_c",
            4.1e-3,
            &["h_c = 0.0041 is outside its range [0, 0.004]"],
        ),
        case(
            "fmi2SetReal two values, the second NaN: none is set",
            StepComplete,
            Error,
            &["fmi2SetReal", "p_d = NaN"],
            |c| {
                let s = c.f.set_real(&[vr("p_u"), vr("p_d")], &[9e6, f64::NAN]);
                assert_eq!(
                    c.f.get_real(&[vr("p_u")]).1[0],
                    P_U0,
                    "p_u was set by a refused call"
                );
                s
            },
        ),
        case(
            "fmi2SetRealInputDerivatives NaN",
            StepComplete,
            Error,
            &[
                "fmi2SetRealInputDerivatives",
                "derivative of order 1 of p_u = NaN is not a finite number",
            ],
            |c| c.f.set_input_derivative(vr("p_u"), 1, f64::NAN),
        ),
        case(
            "fmi2SetRealInputDerivatives order 0",
            StepComplete,
            Error,
            &["fmi2SetRealInputDerivatives", "order 0 for p_u is not >= 1"],
            |c| c.f.set_input_derivative(vr("p_u"), 0, 1.0),
        ),
        case(
            "fmi2SetRealInputDerivatives order 3",
            StepComplete,
            Error,
            &[
                "fmi2SetRealInputDerivatives",
                "p_u (order 3)",
                "not supported",
            ],
            |c| c.f.set_input_derivative(vr("p_u"), 3, 1.0),
        ),
        case(
            "fmi2SetRealInputDerivatives of an output",
            StepComplete,
            Error,
            &["fmi2SetRealInputDerivatives", "q_d", "is not a Real input"],
            |c| c.f.set_input_derivative(vr("q_d"), 1, 1.0),
        ),
        case(
            "fmi2GetRealOutputDerivatives order 2",
            StepComplete,
            Error,
            &[
                "fmi2GetRealOutputDerivatives",
                "q_d (order 2)",
                "not provided",
            ],
            |c| {
                let mut d = 0.0;
                // SAFETY: live instance, one-element arrays.
                st(unsafe {
                    (lib().fmi2GetRealOutputDerivatives)(c.c(), &vr("q_d"), 1, &2, &mut d)
                })
            },
        ),
        case(
            "fmi2GetDirectionalDerivative dvKnown NaN",
            StepComplete,
            Error,
            &[
                "fmi2GetDirectionalDerivative",
                "dvKnown for p_u = NaN is not a finite number",
            ],
            |c| {
                let mut d = 0.0;
                directional(c, "q_d", "p_u", f64::NAN, &mut d)
            },
        ),
        case(
            "fmi2GetDirectionalDerivative known is an output",
            StepComplete,
            Error,
            &["fmi2GetDirectionalDerivative", "vKnown_ref", "q_u"],
            |c| {
                let mut d = 0.0;
                directional(c, "q_d", "q_u", 1.0, &mut d)
            },
        ),
        case(
            "fmi2GetDirectionalDerivative unknown is an input",
            StepComplete,
            Error,
            &["fmi2GetDirectionalDerivative", "vUnknown_ref", "p_d"],
            |c| {
                let mut d = 0.0;
                directional(c, "p_d", "p_u", 1.0, &mut d)
            },
        ),
        // Communication points and step sizes (the instance is at t = 0).
        do_step_case(
            1e-3,
            1e-4,
            &["currentCommunicationPoint = 0.001 does not match the time of the instance, 0"],
        ),
        do_step_case(
            -1e-4,
            1e-4,
            &["currentCommunicationPoint = -0.0001 does not match"],
        ),
        do_step_case(
            f64::NAN,
            1e-4,
            &["currentCommunicationPoint = NaN is not a finite number"],
        ),
        do_step_case(
            0.0,
            0.0,
            &["communicationStepSize = 0 is not a finite positive number"],
        ),
        do_step_case(
            0.0,
            -1e-4,
            &["communicationStepSize = -0.0001 is not a finite positive number"],
        ),
        do_step_case(
            0.0,
            f64::INFINITY,
            &["communicationStepSize = inf is not a finite positive number"],
        ),
        do_step_case(
            0.0,
            f64::NAN,
            &["communicationStepSize = NaN is not a finite positive number"],
        ),
        case(
            "fmi2DoStep beyond stopTime",
            Instantiated,
            Error,
            &["fmi2DoStep", "after stopTime = 0.001"],
            |c| {
                // SAFETY: live instance.
                assert_eq!(
                    st(unsafe { (lib().fmi2SetupExperiment)(c.c(), 0, 0.0, 0.0, 1, 1e-3) }),
                    Status::Ok
                );
                assert_eq!(c.f.enter(), Status::Ok);
                assert_eq!(c.f.exit(), Status::Ok);
                c.f.do_step(0.0, 2e-3)
            },
        ),
        case(
            "fmi2DoStep ramp leaving the input range",
            StepComplete,
            Discard,
            &[
                "fmi2DoStep",
                "p_u would reach -999997900000 Pa 1 s into the step",
                "outside its range [0, 40000000]",
            ],
            |c| {
                assert_eq!(c.f.set_input_derivative(vr("p_u"), 1, -1e12), Status::Ok);
                c.f.do_step(0.0, 1.0)
            },
        ),
        case(
            "fmi2DoStep ramp above the declared maximum",
            StepComplete,
            Discard,
            &[
                "fmi2DoStep",
                "p_d would reach",
                "outside its range [0, 40000000]",
            ],
            |c| {
                assert_eq!(c.f.set_input_derivative(vr("p_d"), 1, 1e9), Status::Ok);
                c.f.do_step(0.0, 0.1)
            },
        ),
        case(
            "fmi2DoStep quadratic ramp dipping below zero inside the step",
            StepComplete,
            Discard,
            &["fmi2DoStep", "p_u would reach", "0.0005 s into the step"],
            |c| {
                assert_eq!(c.f.set_input_derivative(vr("p_u"), 1, -1e10), Status::Ok);
                assert_eq!(c.f.set_input_derivative(vr("p_u"), 2, 2e13), Status::Ok);
                c.f.do_step(0.0, 1e-3)
            },
        ),
        case(
            "fmi2SetupExperiment startTime NaN",
            Instantiated,
            Error,
            &[
                "fmi2SetupExperiment",
                "startTime = NaN is not a finite number",
            ],
            |c| c.f.setup(f64::NAN),
        ),
        case(
            "fmi2SetupExperiment tolerance -1",
            Instantiated,
            Error,
            &[
                "fmi2SetupExperiment",
                "tolerance = -1 is not a finite positive number",
            ],
            |c| {
                // SAFETY: live instance.
                st(unsafe { (lib().fmi2SetupExperiment)(c.c(), 1, -1.0, 0.0, 0, 0.0) })
            },
        ),
        case(
            "fmi2SetupExperiment tolerance 0.5 (model)",
            Instantiated,
            Error,
            &[
                "fmi2SetupExperiment",
                "tolerance = 0.5 must lie in [1e-12, 1e-2], the range of solver.rtol",
            ],
            |c| {
                // SAFETY: live instance.
                st(unsafe { (lib().fmi2SetupExperiment)(c.c(), 1, 0.5, 0.0, 0, 0.0) })
            },
        ),
        case(
            "fmi2SetupExperiment tolerance 1e-20 (below the range of solver.rtol)",
            Instantiated,
            Error,
            &[
                "fmi2SetupExperiment",
                "tolerance = 0.00000000000000000001 must lie in [1e-12, 1e-2]",
            ],
            |c| {
                // SAFETY: live instance.
                st(unsafe { (lib().fmi2SetupExperiment)(c.c(), 1, 1e-20, 0.0, 0, 0.0) })
            },
        ),
        case(
            "fmi2SetupExperiment stopTime < startTime",
            Instantiated,
            Error,
            &[
                "fmi2SetupExperiment",
                "stopTime = 1 is not a finite number >= startTime = 2",
            ],
            |c| {
                // SAFETY: live instance.
                st(unsafe { (lib().fmi2SetupExperiment)(c.c(), 0, 0.0, 2.0, 1, 1.0) })
            },
        ),
        case(
            "fmi2ExitInitializationMode with pc.m = 0 (model)",
            InitializationMode,
            Error,
            &["fmi2ExitInitializationMode", "pc.m = 0"],
            |c| {
                assert_eq!(c.f.set_real(&[vr("pc.m")], &[0.0]), Status::Ok);
                c.f.exit()
            },
        ),
        case(
            "fmi2GetStatus unknown kind 99",
            StepComplete,
            Discard,
            &["fmi2GetStatus", "an unknown status kind (99)"],
            |c| {
                let mut v = 0;
                // SAFETY: live instance, a valid slot.
                st(unsafe { (lib().fmi2GetStatus)(c.c(), 99, &mut v) })
            },
        ),
        case(
            "fmi2GetRealStatus fmi2DoStepStatus",
            StepComplete,
            Discard,
            &["fmi2GetRealStatus", "fmi2DoStepStatus"],
            |c| {
                let mut v = 0.0;
                // SAFETY: live instance, a valid slot.
                st(unsafe {
                    (lib().fmi2GetRealStatus)(c.c(), sys::fmi2StatusKind_fmi2DoStepStatus, &mut v)
                })
            },
        ),
    ];
    v.extend(instantiate_cases());
    v
}

/// `fmi2Instantiate` with bad arguments: each must return NULL (with a log where a logger
/// exists); the good variants must give working instances.
fn instantiate_cases() -> Vec<Case> {
    let bad = |name: &str, needles: &[&str], args: InstantiateArgs| {
        let needles: Vec<String> = needles.iter().map(|s| (*s).to_owned()).collect();
        let n2 = needles.clone();
        let message: Rc<RefCell<String>> = Rc::default();
        let m2 = message.clone();
        Case {
            name: name.to_owned(),
            state: St::Instantiated,
            expect: Status::Error,
            needles,
            call: Box::new(move |_| match CFmu::instantiate(&args) {
                Ok(_) => Status::Ok,
                Err(log) => {
                    if n2.is_empty() {
                        assert!(log.is_empty(), "logged without a logger? {log:?}");
                    } else {
                        let r = log
                            .iter()
                            .find(|r| {
                                st(r.status) == Status::Error
                                    && r.message.starts_with("fmi2Instantiate:")
                                    && n2.iter().all(|n| r.message.contains(n.as_str()))
                            })
                            .unwrap_or_else(|| panic!("no message with {n2:?}: {log:?}"));
                        *m2.borrow_mut() = r.message.clone();
                    }
                    Status::Error
                }
            }),
            message,
        }
    };
    let d = InstantiateArgs::default;
    vec![
        bad(
            "fmi2Instantiate wrong GUID",
            &[
                "fmi2Instantiate",
                "fmuGUID \"{00000000-0000-0000-0000-000000000000}\" does not match",
            ],
            InstantiateArgs {
                guid: Some(c"{00000000-0000-0000-0000-000000000000}".to_owned()),
                ..d()
            },
        ),
        bad(
            "fmi2Instantiate GUID NULL",
            &["fmi2Instantiate", "fmuGUID is NULL"],
            InstantiateArgs { guid: None, ..d() },
        ),
        bad(
            "fmi2Instantiate instanceName NULL",
            &["fmi2Instantiate", "instanceName is NULL"],
            InstantiateArgs { name: None, ..d() },
        ),
        bad(
            "fmi2Instantiate fmuType 7",
            &["fmi2Instantiate", "fmuType = 7 (unknown)"],
            InstantiateArgs { fmu_type: 7, ..d() },
        ),
        bad(
            "fmi2Instantiate resource location not UTF-8",
            &["fmi2Instantiate", "fmuResourceLocation is not UTF-8"],
            InstantiateArgs {
                resources: Some(CString::new(vec![b'f', 0xff, 0xfe]).expect("no NUL")),
                ..d()
            },
        ),
        // Nothing can be logged without callbacks or logger: only NULL is checked.
        bad(
            "fmi2Instantiate functions NULL",
            &[],
            InstantiateArgs {
                null_callbacks: true,
                ..d()
            },
        ),
        bad(
            "fmi2Instantiate logger NULL",
            &[],
            InstantiateArgs {
                null_logger: true,
                ..d()
            },
        ),
        good_instance(
            "fmi2Instantiate resource location file URI",
            InstantiateArgs {
                resources: Some(c"file:///tmp/PCFlowControlValve/resources".to_owned()),
                ..d()
            },
        ),
        good_instance(
            "fmi2Instantiate loggingOn",
            InstantiateArgs {
                logging_on: true,
                ..d()
            },
        ),
        Case {
            name: "fmi2Instantiate componentEnvironment NULL".to_owned(),
            state: St::Instantiated,
            expect: Status::Ok,
            needles: Vec::new(),
            message: Rc::default(),
            call: Box::new(|_| {
                let cb = fmi2_cs::testing::callbacks(None);
                let g = c_fmu::guid();
                // SAFETY: valid strings and callbacks, alive until the instance is freed.
                unsafe {
                    let c = (lib().fmi2Instantiate)(
                        c"valve".as_ptr(),
                        sys::fmi2Type_fmi2CoSimulation,
                        g.as_ptr(),
                        null(),
                        &*cb,
                        0,
                        0,
                    );
                    assert!(!c.is_null());
                    let before =
                        fmi2_cs::testing::NULL_ENV_CALLS.load(std::sync::atomic::Ordering::SeqCst);
                    // An error is still reported, to the NULL environment.
                    assert_eq!(st((lib().fmi2DoStep)(c, 0.0, 1e-4, 0)), Status::Error);
                    let after =
                        fmi2_cs::testing::NULL_ENV_CALLS.load(std::sync::atomic::Ordering::SeqCst);
                    assert!(after > before, "the error was not logged");
                    (lib().fmi2FreeInstance)(c);
                }
                Status::Ok
            }),
        },
    ]
}

fn good_instance(name: &str, args: InstantiateArgs) -> Case {
    Case {
        name: name.to_owned(),
        state: St::Instantiated,
        expect: Status::Ok,
        needles: Vec::new(),
        message: Rc::default(),
        call: Box::new(move |_| {
            let f = CFmu::instantiate(&args).expect("instantiates");
            assert!(
                reference::full_run(&f).ok().as_deref() == Some(reference::expected()),
                "does not reproduce the reference run"
            );
            f.assert_no_violations();
            Status::Ok
        }),
    }
}

fn run_case(c: &Case) -> String {
    let mut cell = Cell::new(c.state);
    let got = (c.call)(&mut cell);
    assert_eq!(got, c.expect, "{}: {:?}", c.name, cell.f.take_log());
    let log = cell.f.take_log();
    let mut shown = c.message.borrow().clone();
    // The log of a refused fmi2Instantiate is checked inside the call.
    if got != Status::Ok && !c.name.starts_with("fmi2Instantiate") {
        let m = log
            .iter()
            .find(|r| {
                st(r.status) == got
                    && r.message.starts_with(&format!("{}:", c.needles[0]))
                    && c.needles.iter().all(|n| r.message.contains(n.as_str()))
            })
            .unwrap_or_else(|| {
                panic!("{}: no {got} message with {:?}: {log:?}", c.name, c.needles)
            });
        shown = m.message.clone();
    }
    cell.assert_consistent(&c.name);
    shown
}

/// The NULL instance: every function with an instance argument returns fmi2Error (and
/// `fmi2FreeInstance(NULL)` does nothing), without crashing.
fn null_instance_calls() -> usize {
    let c: sys::fmi2Component = null_mut();
    let l = lib();
    let mut st_: sys::fmi2FMUstate = null_mut();
    let (mut size, mut x, mut i, mut status) = (0usize, 0.0, 0, 0);
    let mut s: sys::fmi2String = null();
    let vr1 = vr("p_u");
    // SAFETY: NULL instance; the functions must not touch anything else.
    let results = unsafe {
        [
            (l.fmi2SetDebugLogging)(c, 1, 0, null()),
            (l.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            (l.fmi2EnterInitializationMode)(c),
            (l.fmi2ExitInitializationMode)(c),
            (l.fmi2Terminate)(c),
            (l.fmi2Reset)(c),
            (l.fmi2GetReal)(c, &vr1, 1, &mut x),
            (l.fmi2GetInteger)(c, &vr1, 1, &mut i),
            (l.fmi2GetBoolean)(c, &vr1, 1, &mut i),
            (l.fmi2GetString)(c, &vr1, 1, &mut s),
            (l.fmi2SetReal)(c, &vr1, 1, &x),
            (l.fmi2SetInteger)(c, &vr1, 1, &i),
            (l.fmi2SetBoolean)(c, &vr1, 1, &i),
            (l.fmi2SetString)(c, &vr1, 1, &s),
            (l.fmi2GetFMUstate)(c, &mut st_),
            (l.fmi2SetFMUstate)(c, st_),
            (l.fmi2FreeFMUstate)(c, &mut st_),
            (l.fmi2SerializedFMUstateSize)(c, st_, &mut size),
            (l.fmi2SerializeFMUstate)(c, st_, null_mut(), 0),
            (l.fmi2DeSerializeFMUstate)(c, null(), 0, &mut st_),
            (l.fmi2GetDirectionalDerivative)(c, &vr1, 1, &vr1, 1, &x, &mut x),
            (l.fmi2SetRealInputDerivatives)(c, &vr1, 1, &i, &x),
            (l.fmi2GetRealOutputDerivatives)(c, &vr1, 1, &i, &mut x),
            (l.fmi2DoStep)(c, 0.0, 1e-4, 0),
            (l.fmi2CancelStep)(c),
            (l.fmi2GetStatus)(c, 0, &mut status),
            (l.fmi2GetRealStatus)(c, 2, &mut x),
            (l.fmi2GetIntegerStatus)(c, 0, &mut i),
            (l.fmi2GetBooleanStatus)(c, 3, &mut i),
            (l.fmi2GetStringStatus)(c, 1, &mut s),
        ]
    };
    for (k, r) in results.iter().enumerate() {
        assert_eq!(st(*r), Status::Error, "call {k} with a NULL instance");
    }
    // SAFETY: NULL is ignored.
    unsafe { (l.fmi2FreeInstance)(c) };
    results.len() + 1
}

fn markdown_escape(s: &str) -> String {
    s.replace('|', "\\|")
}

/// `s` with pointer values (`0x7f...`) replaced by `0x…` (they differ from run to run) and
/// the GUID by `<GUID>` (it changes with every edit of modelDescription.xml).
fn hide_pointers(s: &str) -> String {
    let s = s.replace(&c_fmu::md().guid, "<GUID>");
    let s = s.as_str();
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(at) = rest.find("0x") {
        out.push_str(&rest[..at]);
        let tail = &rest[at + 2..];
        let n = tail
            .find(|c: char| !c.is_ascii_hexdigit())
            .unwrap_or(tail.len());
        out.push_str(if n > 0 { "0x…" } else { "0x" });
        rest = &tail[n..];
    }
    out.push_str(rest);
    out
}

/// `s` with every run of digits replaced by `#`: the document is compared in this form, so
/// that a change of a number inside a message (a state's size in bytes, say) does not fail
/// the check while any change of a status, a case or a wording does.
fn without_numbers(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut in_digits = false;
    for ch in s.chars() {
        if ch.is_ascii_digit() {
            if !in_digits {
                out.push('#');
            }
            in_digits = true;
        } else {
            out.push(ch);
            in_digits = false;
        }
    }
    out
}

/// The catalog: every function in every state, then the invalid-argument cases; prints both
/// tables and checks them against tests/golden/fmu_catalog.md.
#[test]
fn catalog_of_every_function_in_every_state() {
    let rows = rows();
    assert_eq!(rows.len(), 34);
    let mut names: Vec<&str> = rows.iter().map(|r| r.name).collect();
    names.sort_unstable();
    // The catalog drives a Co-Simulation instance: the common and Co-Simulation functions
    // (the Model Exchange ones are refused on it, see
    // `model_exchange_functions_are_refused_on_a_co_simulation_instance`).
    let mut all: Vec<&str> = fmi2_cs::testing::FUNCTIONS
        .iter()
        .copied()
        .filter(|f| !fmi2_cs::testing::MODEL_EXCHANGE_FUNCTIONS.contains(f))
        .collect();
    all.sort_unstable();
    assert_eq!(
        names, all,
        "the catalog must cover exactly the 34 common and Co-Simulation functions"
    );

    let mut table = String::from(
        "| function | arguments | instantiated | initializationMode | stepComplete | stepFailed \
         | terminated | error | fatal |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut notes = String::new();
    let mut cells = 0;
    for row in &rows {
        let got: Vec<String> = STATES.iter().map(|&s| run_cell(row, s)).collect();
        cells += got.len();
        writeln!(
            table,
            "| `{}` | {} | {} | n/r |",
            row.name,
            markdown_escape(row.args),
            got.join(" | ")
        )
        .unwrap();
        if !row.why.is_empty() {
            writeln!(notes, "- `{}`: {}", row.name, row.why).unwrap();
        }
    }

    let cases = cases();
    let mut args = String::from("| case | state | status | message |\n|---|---|---|---|\n");
    for c in &cases {
        let message = run_case(c);
        writeln!(
            args,
            "| {} | {} | {} | {} |",
            markdown_escape(&c.name),
            c.state.name(),
            c.expect.c_name().trim_start_matches("fmi2"),
            if message.is_empty() {
                String::new()
            } else {
                format!("`{}`", markdown_escape(&hide_pointers(&message)))
            }
        )
        .unwrap();
    }
    let null_calls = null_instance_calls();
    writeln!(
        args,
        "| NULL instance, all {} functions that take one | - | Error (FreeInstance: nothing) | (no logger) |",
        null_calls
    )
    .unwrap();

    let summary = format!(
        "{cells} function x state cells and {} invalid-argument cases ({} calls with a NULL \
         instance), each followed by the consistency check.",
        cases.len(),
        null_calls
    );
    let block = format!("{table}\n{notes}\n{summary}\n\n{args}");
    println!("{block}");
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("fmu_catalog.md");
    std::fs::write(&out, &block).expect("write the catalog");

    let golden_path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/fmu_catalog.md");
    let golden = std::fs::read_to_string(golden_path).expect("tests/golden/fmu_catalog.md");
    let begin = "<!-- catalog:begin (generated by tests/fmu_catalog.rs) -->\n";
    let end = "<!-- catalog:end -->";
    let inside = golden
        .split_once(begin)
        .and_then(|(_, rest)| rest.split_once(end))
        .map(|(inside, _)| inside);
    assert!(
        inside.map(without_numbers) == Some(without_numbers(&block)),
        "tests/golden/fmu_catalog.md does not contain the current catalog between the markers; \
         replace it with {} (printed above)",
        out.display()
    );
}

/// Sanity of the helpers the catalog relies on: the description's variables are the ones the
/// library's layer uses (same names, value references, types, bounds), so the catalog's
/// expectations come from the same source as the FMU.
#[test]
fn model_description_matches_the_layer_table() {
    use fmi2_cs::Fmi2Model;
    let table = <pc_flow_control_valve::ValveFmu as Fmi2Model>::VARIABLES;
    let md = c_fmu::md();
    assert_eq!(md.variables.len(), table.len());
    for v in &md.variables {
        let t = table
            .iter()
            .find(|t| t.name == v.name)
            .unwrap_or_else(|| panic!("{} not in the layer's table", v.name));
        assert_eq!(t.vr, v.vr, "{}", v.name);
        assert_eq!(
            format!("{:?}", t.causality),
            format!("{:?}", v.causality),
            "{}",
            v.name
        );
        assert_eq!(t.min, v.min.unwrap_or(t.min), "{}", v.name);
        assert_eq!(t.max, v.max.unwrap_or(t.max), "{}", v.name);
    }
    assert!(!real_output_vrs().is_empty());
}

/// The valve is instantiated as Co-Simulation only: each Model Exchange function is refused
/// with `fmi2Error` and a message naming the function and the instance type, and the instance
/// works again after `fmi2Reset`.
#[test]
fn model_exchange_functions_are_refused_on_a_co_simulation_instance() {
    type Call = fn(sys::fmi2Component) -> sys::fmi2Status;
    // SAFETY (all): a live instance; every pointer is valid for its count.
    let calls: [(&str, Call); 10] = [
        ("fmi2EnterEventMode", |c| unsafe {
            (lib().fmi2EnterEventMode)(c)
        }),
        ("fmi2NewDiscreteStates", |c| {
            let mut info = sys::fmi2EventInfo::default();
            unsafe { (lib().fmi2NewDiscreteStates)(c, &mut info) }
        }),
        ("fmi2EnterContinuousTimeMode", |c| unsafe {
            (lib().fmi2EnterContinuousTimeMode)(c)
        }),
        ("fmi2CompletedIntegratorStep", |c| {
            let (mut enter, mut terminate) = (0, 0);
            unsafe { (lib().fmi2CompletedIntegratorStep)(c, 1, &mut enter, &mut terminate) }
        }),
        ("fmi2SetTime", |c| unsafe { (lib().fmi2SetTime)(c, 0.0) }),
        ("fmi2SetContinuousStates", |c| unsafe {
            (lib().fmi2SetContinuousStates)(c, null(), 0)
        }),
        ("fmi2GetDerivatives", |c| unsafe {
            (lib().fmi2GetDerivatives)(c, null_mut(), 0)
        }),
        ("fmi2GetEventIndicators", |c| unsafe {
            (lib().fmi2GetEventIndicators)(c, null_mut(), 0)
        }),
        ("fmi2GetContinuousStates", |c| unsafe {
            (lib().fmi2GetContinuousStates)(c, null_mut(), 0)
        }),
        ("fmi2GetNominalsOfContinuousStates", |c| unsafe {
            (lib().fmi2GetNominalsOfContinuousStates)(c, null_mut(), 0)
        }),
    ];
    let mut names: Vec<&str> = calls.iter().map(|(n, _)| *n).collect();
    names.sort_unstable();
    let mut me = fmi2_cs::testing::MODEL_EXCHANGE_FUNCTIONS.to_vec();
    me.sort_unstable();
    assert_eq!(names, me);
    let f = CFmu::new();
    for (name, call) in calls {
        f.init(P_U0);
        assert_eq!(st(call(f.c)), Status::Error, "{name}");
        f.assert_logged(
            Status::Error,
            &[
                name,
                "a Model Exchange function, not available in a Co-Simulation instance",
            ],
        );
        assert_eq!(f.reset(), Status::Ok, "{name}: {:?}", f.take_log());
    }
    f.assert_no_violations();
}
