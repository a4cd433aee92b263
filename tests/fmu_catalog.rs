//! The call catalog: every one of the 44 FMI 2.0 functions of each of the four FMUs (the valve,
//! the piston pump, the accumulator and the needle valve), called through the C API of its
//! built library (dlopen, as an importer does) on Co-Simulation and on Model Exchange
//! instances, in every reachable state of that interface type, and a list of
//! invalid-argument cases. The functions of the other interface type are refused.
//!
//! For every call it proves that
//!
//! * the status is the one of the expected table (written below from the FMI 2.0 state
//!   machines, sections 4.2.4 and 3.2.3, and the layer's documented choices,
//!   crates/fmi2-cs/DESIGN.md);
//! * a non-OK status comes with a log message of that status that starts with the function's
//!   name (and says "not allowed in state <state>" for a call in the wrong state, or names the
//!   interface type for a function of the other one, or names the variable and the value for
//!   a value error);
//! * no log call had a NULL category or instance name, or a format other than "%s";
//! * the instance is consistent afterwards: restoring a state saved before (in instantiated,
//!   and right after initialization where the path went through it) and `fmi2Reset` each give
//!   an instance that reproduces the FMU's reference run ([`Recipe::run`], through
//!   `tests/common/reliability/reference.rs`) bit for bit.
//!
//! What is FMU-specific is one [`Recipe`] per FMU and interface type: which input is set, which
//! ramp makes a step fail, the reference run, and the cases only that FMU has. Each recipe
//! gives one table, which must equal the committed `tests/golden/catalog/<fmu>-<cs|me>.md`
//! (numbers inside messages aside), so that a changed status or message is a visible change of
//! that file; `FMU_CATALOG_BLESS=1 cargo test --release --test fmu_catalog` rewrites the files
//! after an intended change. The rig FMUs' libraries are built (`cargo build --lib -p <crate>`,
//! same profile) by the test itself before they are loaded.
//!
//! The state `fatal` is not reachable: no call path of these FMUs returns `fmi2Fatal` (it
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
    self, CFmu, Fmu, InstantiateArgs, a_fixed_real_parameter, lib, md, real_output_vrs, st,
    unused_vr, use_fmu, vr,
};
use reliability::reference::{self, P_U0, Run};

/// The interface type of a catalog.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Iface {
    Cs,
    Me,
}

/// The reachable states of Co-Simulation, in the order of the table.
const CS_STATES: [St; 6] = [
    St::Instantiated,
    St::InitializationMode,
    St::StepComplete,
    St::StepFailed,
    St::Terminated,
    St::Error,
];

/// The reachable states of Model Exchange, in the order of the table.
const ME_STATES: [St; 6] = [
    St::Instantiated,
    St::InitializationMode,
    St::EventMode,
    St::ContinuousTimeMode,
    St::Terminated,
    St::Error,
];

/// How the catalog drives one FMU in one interface type.
struct Recipe {
    /// Short name of the FMU, the stem of its golden files (`valve`, `piston-pump`, ...).
    name: &'static str,
    /// The FMU.
    fmu: &'static Fmu,
    iface: Iface,
    /// The input set before initialization and in the cells (the first of `run.init`), and
    /// its value.
    input: &'static str,
    value: f64,
    /// A Real output (directional and output derivatives).
    output: &'static str,
    /// An Integer fixed parameter and its start value, if the FMU has one.
    integer: Option<(&'static str, i32)>,
    /// A Boolean fixed parameter and its start value, if the FMU has one.
    boolean: Option<(&'static str, bool)>,
    /// Co-Simulation: the input ramp (input, first derivative per s, step in s) that makes the
    /// model discard a step from stepComplete, or why no step of the FMU can fail.
    fail: Result<(&'static str, f64, f64), &'static str>,
    /// The reference run of the consistency checks.
    run: Run,
    /// The invalid-argument cases of this FMU only.
    extra: fn(&'static Recipe) -> Vec<Case>,
}

impl Recipe {
    fn states(&self) -> [St; 6] {
        match self.iface {
            Iface::Cs => CS_STATES,
            Iface::Me => ME_STATES,
        }
    }

    fn args(&self) -> InstantiateArgs {
        InstantiateArgs {
            name: Some(CString::new(self.name).expect("no NUL")),
            fmu_type: match self.iface {
                Iface::Cs => sys::fmi2Type_fmi2CoSimulation,
                Iface::Me => sys::fmi2Type_fmi2ModelExchange,
            },
            ..InstantiateArgs::default()
        }
    }

    /// A new instance of the recipe's type; panics if that fails.
    fn instance(&self) -> CFmu {
        CFmu::instantiate(&self.args())
            .unwrap_or_else(|log| panic!("{}: fmi2Instantiate failed: {log:?}", self.name))
    }

    /// Whether a new instance reproduces the reference run.
    fn fresh_instance_reproduces(&self) -> bool {
        let f = self.instance();
        let ok =
            reference::full_run_of(&f, &self.run).ok() == Some(reference::expected_of(&self.run));
        f.assert_no_violations();
        ok
    }

    /// Whether the recipe reaches `state` (stepFailed needs a failing step).
    fn reachable(&self, state: St) -> bool {
        state != St::StepFailed || self.fail.is_ok()
    }

    fn golden_name(&self) -> String {
        let t = match self.iface {
            Iface::Cs => "cs",
            Iface::Me => "me",
        };
        format!("{}-{t}", self.name)
    }

    /// The start value of the recipe's input (what it reads before it is set).
    fn input_start(&self) -> f64 {
        match c_fmu::var(self.input).start {
            Some(fmi2_build::Value::Real(x)) => x,
            ref other => panic!("{}: start {other:?}", self.input),
        }
    }

    /// How each state is reached (the golden file's header).
    fn how_reached(&self) -> String {
        let init: Vec<String> = self
            .run
            .init
            .iter()
            .map(|(n, x)| format!("`{n} = {x}`"))
            .collect();
        let init = format!(
            "initializationMode: `fmi2SetupExperiment`, {}, `fmi2EnterInitializationMode`",
            init.join(", ")
        );
        match self.iface {
            Iface::Cs => {
                let failed = match self.fail {
                    Ok((name, slope, h)) => format!(
                        "stepFailed: a `{name}` ramp of {slope:e} per s and a step of {h} s \
                         (discarded)"
                    ),
                    Err(why) => format!("stepFailed: n/r ({why})"),
                };
                format!(
                    "instantiated: `fmi2Instantiate`; {init}; stepComplete: \
                     `fmi2ExitInitializationMode`; {failed}; terminated: `fmi2Terminate` from \
                     stepComplete; error: `fmi2SetReal({} = NaN)` in stepComplete",
                    self.input
                )
            }
            Iface::Me => format!(
                "instantiated: `fmi2Instantiate(fmi2ModelExchange)`; {init}; \
                 continuousTimeMode: `fmi2ExitInitializationMode`, `fmi2NewDiscreteStates` \
                 until no new discrete states are needed, `fmi2EnterContinuousTimeMode`; \
                 eventMode: `fmi2EnterEventMode` from continuousTimeMode; terminated: \
                 `fmi2Terminate` from continuousTimeMode; error: `fmi2SetReal({} = NaN)` in \
                 continuousTimeMode",
                self.input
            ),
        }
    }
}

/// The recipe `name` in `iface` (built once per test, leaked: the cases keep references).
fn recipe(name: &str, iface: Iface) -> &'static Recipe {
    let me = iface == Iface::Me;
    let run =
        |label, init: &[(&'static str, f64)], inputs: &[(usize, &'static str, f64)], steps, h| {
            Run {
                label,
                model_exchange: me,
                init: init.to_vec(),
                inputs: inputs.to_vec(),
                steps,
                h,
            }
        };
    let r = match name {
        "valve" => Recipe {
            name: "valve",
            fmu: c_fmu::valve_fmu(),
            iface,
            input: "p_u",
            value: P_U0,
            output: "q_d",
            integer: Some(("solver.method", 1)),
            boolean: Some(("init.steady", true)),
            fail: Ok(("p_u", -1e12, 1.0)),
            // Co-Simulation: the run of reference.rs (the inlet to 14 MPa, the needle closed,
            // the inlet back, the outlet raised). Model Exchange: explicit Euler steps of
            // 0.1 µs (the valve's chamber is stiff) with a small inlet step.
            run: if me {
                run(
                    "valve-me",
                    &[("p_u", P_U0)],
                    &[(5, "p_u", 2.2e6), (12, "h_c", 2.5e-3)],
                    20,
                    1e-7,
                )
            } else {
                reference::valve_run()
            },
            extra: valve_cases,
        },
        "piston-pump" => Recipe {
            name: "piston-pump",
            fmu: c_fmu::rig_fmu("piston-pump"),
            iface,
            input: "p",
            value: 14e6,
            output: "q",
            integer: None,
            boolean: Some(("relief.on", true)),
            fail: Ok(("p", -1e12, 1.0)),
            // The delivery pressure up, the shaft slower, then above the relief setting.
            run: run(
                if me {
                    "piston-pump-me"
                } else {
                    "piston-pump-cs"
                },
                &[("p", 14e6)],
                &[(0, "p", 16e6), (15, "n", 100.0), (25, "p", 22.5e6)],
                40,
                if me { 1e-5 } else { 1e-4 },
            ),
            extra: no_cases,
        },
        "accumulator" => Recipe {
            name: "accumulator",
            fmu: c_fmu::rig_fmu("accumulator"),
            iface,
            input: "q_in",
            value: 1e-4,
            output: "p",
            integer: None,
            boolean: None,
            // q_in has no declared range: the ramp takes dq_dp below its minimum 0.
            fail: Ok(("dq_dp", -1.0, 1.0)),
            // Charging, one outlet opened, a load conductance.
            run: run(
                if me {
                    "accumulator-me"
                } else {
                    "accumulator-cs"
                },
                &[("q_in", 1e-4)],
                &[
                    (0, "q_in", 2e-4),
                    (15, "q_out1", 1e-4),
                    (25, "dq_dp", 1e-12),
                ],
                40,
                1e-3,
            ),
            extra: no_cases,
        },
        "needle-valve" => Recipe {
            name: "needle-valve",
            fmu: c_fmu::rig_fmu("needle-valve"),
            iface,
            input: "p_u",
            value: 2.1e6,
            output: "q",
            integer: None,
            boolean: None,
            fail: Ok(("p_u", -1e12, 1.0)),
            // Half closed, the inlet up, the outlet close to the inlet (laminar).
            run: run(
                if me {
                    "needle-valve-me"
                } else {
                    "needle-valve-cs"
                },
                &[("p_u", 2.1e6), ("p_d", 1.1e6)],
                &[(0, "opening", 0.5), (15, "p_u", 4e6), (25, "p_d", 3.9995e6)],
                40,
                1e-3,
            ),
            extra: no_cases,
        },
        other => panic!("no recipe {other}"),
    };
    // Kept reachable from a static, so that memcheck does not count it as lost.
    static KEPT: std::sync::Mutex<Vec<&'static Recipe>> = std::sync::Mutex::new(Vec::new());
    let r: &'static Recipe = Box::leak(Box::new(r));
    KEPT.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .push(r);
    r
}

/// An instance driven into a state, with states saved on the way for the consistency check.
struct Cell {
    r: &'static Recipe,
    f: CFmu,
    state: St,
    /// Saved in instantiated, right after `fmi2Instantiate`.
    s_inst: sys::fmi2FMUstate,
    /// Saved right after initialization (stepComplete, continuousTimeMode), on the paths
    /// through it.
    s_done: Option<sys::fmi2FMUstate>,
}

impl Cell {
    fn new(r: &'static Recipe, state: St) -> Cell {
        let f = r.instance();
        let (s, s_inst) = f.get_state();
        assert_eq!(s, Status::Ok);
        let mut s_done = None;
        let ok = |s: Status, what: &str| assert_eq!(s, Status::Ok, "{what}: {:?}", f.take_log());
        match state {
            St::Instantiated => {}
            St::InitializationMode => {
                ok(f.setup(0.0), "fmi2SetupExperiment");
                for (name, x) in &r.run.init {
                    ok(f.set_real(&[vr(name)], &[*x]), "fmi2SetReal");
                }
                ok(f.enter(), "fmi2EnterInitializationMode");
            }
            _ => {
                reference::initialize_for(&f, &r.run).unwrap_or_else(|e| panic!("{e}"));
                s_done = Some(f.get_state().1);
                match state {
                    St::StepFailed => {
                        let (name, slope, h) = r.fail.expect("a failing step");
                        ok(
                            f.set_input_derivative(vr(name), 1, slope),
                            "fmi2SetRealInputDerivatives",
                        );
                        assert_eq!(f.do_step(0.0, h), Status::Discard);
                        f.assert_logged(Status::Discard, &["fmi2DoStep", name]);
                    }
                    St::EventMode => ok(f.enter_event(), "fmi2EnterEventMode"),
                    St::Terminated => ok(f.terminate(), "fmi2Terminate"),
                    St::Error => {
                        assert_eq!(f.set_real(&[vr(r.input)], &[f64::NAN]), Status::Error);
                    }
                    _ => {}
                }
            }
        }
        f.take_log();
        Cell {
            r,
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
        let run = &self.r.run;
        self.f.assert_no_violations();
        if let Some(s) = self.s_done {
            reference::assert_restore_reproduces_run(&self.f, s, false, run, what);
        }
        reference::assert_restore_reproduces_run(&self.f, self.s_inst, true, run, what);
        reference::assert_reset_reproduces_run(&self.f, run, what);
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

/// One row: a function, its canonical (valid) arguments, and the expected result per state of
/// each interface type (`cs`, `me`, in the order of [`CS_STATES`] and [`ME_STATES`]): `O` OK,
/// `E` Error because the state does not allow the call, `x` Error because the function is one
/// of the other interface type, `e` Error for another reason (said in `why`), `D` Discard,
/// `V` void, `P` an instance, `S` a string.
struct Row {
    name: &'static str,
    args: String,
    cs: &'static str,
    me: &'static str,
    why: &'static str,
    call: CallFn,
}

impl Row {
    fn expect(&self, iface: Iface) -> &'static str {
        match iface {
            Iface::Cs => self.cs,
            Iface::Me => self.me,
        }
    }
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

/// The number of continuous states and of event indicators of the description.
fn nx_ni() -> (usize, usize) {
    (md().states().len(), md().number_of_event_indicators)
}

/// Checks `values` of an array getter that returned `s`: finite when OK.
fn finite_if_ok(s: Status, values: &[f64], what: &str) -> Got {
    if s == Status::Ok {
        assert!(values.iter().all(|x| x.is_finite()), "{what}: {values:?}");
    }
    Got::Status(s)
}

/// The 44 functions (the order of the standard's header).
#[allow(clippy::too_many_lines)]
fn rows(r: &Recipe) -> Vec<Row> {
    // Setting a fixed parameter after initialization is an Error of the variable, not of the
    // state; with no variable of the type, the call sets nothing.
    let fixed_why = "Error after initialization (stepComplete, eventMode): a fixed parameter may \
                     only be set before initialization ends";
    let (int_args, int_cs, int_me, int_why) = match r.integer {
        Some((n, v)) => (format!("{n} = {v}"), "OOeEEE", "OOeEEE", fixed_why),
        None => (
            "none (no Integer variables)".to_owned(),
            "OOOEEE",
            "OOOEEE",
            "",
        ),
    };
    let (bool_args, bool_cs, bool_me, bool_why) = match r.boolean {
        Some((n, v)) => (format!("{n} = {v}"), "OOeEEE", "OOeEEE", fixed_why),
        None => (
            "none (no Boolean variables)".to_owned(),
            "OOOEEE",
            "OOOEEE",
            "",
        ),
    };
    let (nx, ni) = nx_ni();
    vec![
        Row {
            name: "fmi2GetTypesPlatform",
            args: String::new(),
            cs: "SSSSSS",
            me: "SSSSSS",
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
            args: String::new(),
            cs: "SSSSSS",
            me: "SSSSSS",
            why: "",
            // SAFETY: returns a static string.
            call: |_| {
                Got::Text(unsafe { c_fmu::text((lib().fmi2GetVersion)()) }.unwrap_or_default())
            },
        },
        Row {
            name: "fmi2SetDebugLogging",
            args: "on, all categories".to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            // SAFETY: live instance, no categories.
            call: |c| status(unsafe { (lib().fmi2SetDebugLogging)(c.c(), 1, 0, null()) }),
        },
        Row {
            name: "fmi2Instantiate",
            args: "a second instance".to_owned(),
            cs: "PPPPPP",
            me: "PPPPPP",
            why: "",
            call: |c| match CFmu::instantiate(&c.r.args()) {
                Ok(second) => {
                    assert!(
                        reference::full_run_of(&second, &c.r.run).ok()
                            == Some(reference::expected_of(&c.r.run)),
                        "a second instance does not reproduce the reference run"
                    );
                    Got::NonNull
                }
                Err(_) => Got::Null,
            },
        },
        Row {
            name: "fmi2FreeInstance",
            args: String::new(),
            cs: "VVVVVV",
            me: "VVVVVV",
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
            args: "no tolerance, start 0, no stop".to_owned(),
            cs: "OEEEEE",
            me: "OEEEEE",
            why: "",
            call: |c| Got::Status(c.f.setup(0.0)),
        },
        Row {
            name: "fmi2EnterInitializationMode",
            args: String::new(),
            cs: "OEEEEE",
            me: "OEEEEE",
            why: "",
            call: |c| Got::Status(c.f.enter()),
        },
        Row {
            name: "fmi2ExitInitializationMode",
            args: String::new(),
            cs: "EOEEEE",
            me: "EOEEEE",
            why: "",
            call: |c| Got::Status(c.f.exit()),
        },
        Row {
            name: "fmi2Terminate",
            args: String::new(),
            cs: "EEOOEE",
            me: "EEOOEE",
            why: "",
            call: |c| Got::Status(c.f.terminate()),
        },
        Row {
            name: "fmi2Reset",
            args: String::new(),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            call: |c| Got::Status(c.f.reset()),
        },
        Row {
            name: "fmi2GetReal",
            args: r.input.to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            call: |c| {
                let (s, v) = c.f.get_real(&[vr(c.r.input)]);
                if s == Status::Ok {
                    let want = if c.state == St::Instantiated {
                        c.r.input_start()
                    } else {
                        c.r.value
                    };
                    assert_eq!(v[0], want, "{} read back in {}", c.r.input, c.state.name());
                }
                Got::Status(s)
            },
        },
        Row {
            name: "fmi2GetInteger",
            args: r
                .integer
                .map_or("none (no Integer variables)".to_owned(), |(n, _)| {
                    n.to_owned()
                }),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            call: |c| match c.r.integer {
                Some((n, want)) => {
                    let (s, v) = c.f.get_integer(&[vr(n)]);
                    if s == Status::Ok {
                        assert_eq!(v[0], want, "{n}");
                    }
                    Got::Status(s)
                }
                None => Got::Status(c.f.get_integer(&[]).0),
            },
        },
        Row {
            name: "fmi2GetBoolean",
            args: r
                .boolean
                .map_or("none (no Boolean variables)".to_owned(), |(n, _)| {
                    n.to_owned()
                }),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            call: |c| {
                let Some((n, want)) = c.r.boolean else {
                    // SAFETY: live instance, zero-length arrays.
                    return status(unsafe { (lib().fmi2GetBoolean)(c.c(), null(), 0, null_mut()) });
                };
                let mut b = 0;
                // SAFETY: live instance, one element.
                let s = st(unsafe { (lib().fmi2GetBoolean)(c.c(), &vr(n), 1, &mut b) });
                if s == Status::Ok {
                    assert_eq!(b, sys::fmi2Boolean::from(want), "{n}");
                }
                Got::Status(s)
            },
        },
        Row {
            name: "fmi2GetString",
            args: "none (no String variables)".to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            // SAFETY: live instance, zero-length arrays.
            call: |c| status(unsafe { (lib().fmi2GetString)(c.c(), null(), 0, null_mut()) }),
        },
        Row {
            name: "fmi2SetReal",
            args: format!("{} = {}", r.input, r.value),
            cs: "OOOEEE",
            me: "OOOOEE",
            why: "",
            call: |c| Got::Status(c.f.set_real(&[vr(c.r.input)], &[c.r.value])),
        },
        Row {
            name: "fmi2SetInteger",
            args: int_args,
            cs: int_cs,
            me: int_me,
            why: int_why,
            call: |c| match c.r.integer {
                Some((n, v)) => Got::Status(c.f.set_integer(&[vr(n)], &[v])),
                None => Got::Status(c.f.set_integer(&[], &[])),
            },
        },
        Row {
            name: "fmi2SetBoolean",
            args: bool_args,
            cs: bool_cs,
            me: bool_me,
            why: bool_why,
            call: |c| {
                let Some((n, v)) = c.r.boolean else {
                    // SAFETY: live instance, zero-length arrays.
                    return status(unsafe { (lib().fmi2SetBoolean)(c.c(), null(), 0, null()) });
                };
                let b = sys::fmi2Boolean::from(v);
                // SAFETY: live instance, one element.
                status(unsafe { (lib().fmi2SetBoolean)(c.c(), &vr(n), 1, &b) })
            },
        },
        Row {
            name: "fmi2SetString",
            args: "none".to_owned(),
            cs: "OOOEEE",
            me: "OOOEEE",
            why: "",
            // SAFETY: live instance, zero-length arrays.
            call: |c| status(unsafe { (lib().fmi2SetString)(c.c(), null(), 0, null()) }),
        },
        Row {
            name: "fmi2GetFMUstate",
            args: "new state".to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            call: |c| Got::Status(c.f.get_state().0),
        },
        Row {
            name: "fmi2SetFMUstate",
            args: "a state taken just before".to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            call: |c| {
                let s = state_now(c);
                Got::Status(c.f.set_state(s))
            },
        },
        Row {
            name: "fmi2FreeFMUstate",
            args: "a state taken just before".to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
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
            args: "a state taken just before".to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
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
            args: "a state taken just before".to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
            why: "",
            call: |c| {
                let s = state_now(c);
                Got::Status(c.f.serialize(s).0)
            },
        },
        Row {
            name: "fmi2DeSerializeFMUstate",
            args: "bytes of a state taken just before".to_owned(),
            cs: "OOOOOO",
            me: "OOOOOO",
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
            args: format!("d {} / d {}", r.output, r.input),
            cs: "EOOOOE",
            me: "EOOOOE",
            why: "Error in error: the layer refuses there (the standard allows it; an errored \
                  model is not worth differentiating)",
            call: |c| {
                let mut d = f64::NAN;
                let r = directional(c, c.r.output, c.r.input, 1.0, &mut d);
                if r == Status::Ok {
                    assert!(d.is_finite(), "d {} / d {} = {d}", c.r.output, c.r.input);
                }
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2SetRealInputDerivatives",
            args: format!("d {} / dt = 0", r.input),
            cs: "OOOEEE",
            me: "xxxxxx",
            why: "",
            call: |c| Got::Status(c.f.set_input_derivative(vr(c.r.input), 1, 0.0)),
        },
        Row {
            name: "fmi2GetRealOutputDerivatives",
            args: format!("d {} / dt", r.output),
            cs: "EEOOOO",
            me: "xxxxxx",
            why: "",
            call: |c| {
                let mut d = f64::NAN;
                // SAFETY: live instance, one-element arrays.
                let r = st(unsafe {
                    (lib().fmi2GetRealOutputDerivatives)(c.c(), &vr(c.r.output), 1, &1, &mut d)
                });
                if r == Status::Ok {
                    assert!(d.is_finite(), "d {} / dt = {d}", c.r.output);
                }
                Got::Status(r)
            },
        },
        Row {
            name: "fmi2DoStep",
            args: "t = 0, h = 0.1 ms".to_owned(),
            cs: "EEOEEE",
            me: "xxxxxx",
            why: "",
            call: |c| Got::Status(c.f.do_step(0.0, 1e-4)),
        },
        Row {
            name: "fmi2CancelStep",
            args: String::new(),
            cs: "eeeeee",
            me: "xxxxxx",
            why: "Error in every state: steps are synchronous, none is ever in progress to cancel",
            // SAFETY: live instance.
            call: |c| status(unsafe { (lib().fmi2CancelStep)(c.c()) }),
        },
        Row {
            name: "fmi2GetStatus",
            args: "fmi2DoStepStatus".to_owned(),
            cs: "EEOOOE",
            me: "xxxxxx",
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
            args: "fmi2LastSuccessfulTime".to_owned(),
            cs: "EEOOOE",
            me: "xxxxxx",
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
            args: "fmi2DoStepStatus".to_owned(),
            cs: "EEDDDE",
            me: "xxxxxx",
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
            args: "fmi2Terminated".to_owned(),
            cs: "EEOOOE",
            me: "xxxxxx",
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
            args: "fmi2PendingStatus".to_owned(),
            cs: "EEDDDE",
            me: "xxxxxx",
            why: "Discard: fmi2PendingStatus exists only while a step is pending, which never \
                  happens",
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
        // Model Exchange.
        Row {
            name: "fmi2EnterEventMode",
            args: String::new(),
            cs: "xxxxxx",
            me: "EEOOEE",
            why: "",
            call: |c| Got::Status(c.f.enter_event()),
        },
        Row {
            name: "fmi2NewDiscreteStates",
            args: "an event info".to_owned(),
            cs: "xxxxxx",
            me: "EEOEEE",
            why: "",
            call: |c| Got::Status(c.f.new_discrete_states().0),
        },
        Row {
            name: "fmi2EnterContinuousTimeMode",
            args: String::new(),
            cs: "xxxxxx",
            me: "EEOEEE",
            why: "",
            call: |c| Got::Status(c.f.enter_ct()),
        },
        Row {
            name: "fmi2CompletedIntegratorStep",
            args: "noSetFMUStatePriorToCurrentPoint = false".to_owned(),
            cs: "xxxxxx",
            me: "EEEOEE",
            why: "",
            call: |c| Got::Status(c.f.completed().0),
        },
        Row {
            name: "fmi2SetTime",
            args: "t = 1 µs".to_owned(),
            cs: "xxxxxx",
            me: "EEOOEE",
            why: "",
            call: |c| Got::Status(c.f.set_time(1e-6)),
        },
        Row {
            name: "fmi2SetContinuousStates",
            args: format!("the {nx} states read back in continuousTimeMode, else ones"),
            cs: "xxxxxx",
            me: "EEEOEE",
            why: "",
            call: |c| {
                // Reading where it is refused would put the instance into error first.
                let x = if c.state == St::ContinuousTimeMode {
                    c.f.get_x().1
                } else {
                    vec![1.0; nx_ni().0]
                };
                Got::Status(c.f.set_x(&x))
            },
        },
        Row {
            name: "fmi2GetDerivatives",
            args: format!("nx = {nx}"),
            cs: "xxxxxx",
            me: "EOOOOO",
            why: "",
            call: |c| {
                let (s, v) = c.f.get_dx();
                finite_if_ok(s, &v, "derivatives")
            },
        },
        Row {
            name: "fmi2GetEventIndicators",
            args: format!("ni = {ni}"),
            cs: "xxxxxx",
            me: "EOOOOO",
            why: "",
            call: |c| {
                let (s, v) = c.f.get_z();
                finite_if_ok(s, &v, "event indicators")
            },
        },
        Row {
            name: "fmi2GetContinuousStates",
            args: format!("nx = {nx}"),
            cs: "xxxxxx",
            me: "EOOOOO",
            why: "",
            call: |c| {
                let (s, v) = c.f.get_x();
                finite_if_ok(s, &v, "states")
            },
        },
        Row {
            name: "fmi2GetNominalsOfContinuousStates",
            args: format!("nx = {nx}"),
            cs: "xxxxxx",
            me: "OOOOOO",
            why: "OK in instantiated too: the 2.0 table allows it, the 2.0.3 errata add \
                  initializationMode; the layer allows the union (DESIGN.md)",
            call: |c| {
                let (s, v) = c.f.nominals();
                if s == Status::Ok {
                    assert!(
                        v.iter().all(|x| x.is_finite() && *x > 0.0),
                        "nominals {v:?}"
                    );
                }
                Got::Status(s)
            },
        },
    ]
}

fn expected_got(letter: u8) -> Got {
    match letter {
        b'O' => Got::Status(Status::Ok),
        b'E' | b'e' | b'x' => Got::Status(Status::Error),
        b'D' => Got::Status(Status::Discard),
        b'V' => Got::Void,
        b'P' => Got::NonNull,
        b'S' => Got::Text(String::new()),
        other => panic!("unknown letter {}", other as char),
    }
}

/// The message part that says a function is one of the other interface type.
fn other_type_message(iface: Iface) -> &'static str {
    match iface {
        Iface::Cs => "a Model Exchange function, not available in a Co-Simulation instance",
        Iface::Me => "a Co-Simulation function, not available in a Model Exchange instance",
    }
}

/// Runs one catalog cell; returns its table text.
fn run_cell(r: &'static Recipe, row: &Row, state: St) -> String {
    let mut cell = Cell::new(r, state);
    let what = format!(
        "{} {}: {} in {}",
        r.name,
        r.golden_name(),
        row.name,
        state.name()
    );
    let got = (row.call)(&mut cell);
    let letter =
        row.expect(r.iface).as_bytes()[r.states().iter().position(|s| *s == state).unwrap()];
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
        match letter {
            b'E' => needles.push(format!("not allowed in state {}", state.name())),
            b'x' => needles.push(other_type_message(r.iface).to_owned()),
            _ => {}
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
        assert!(
            r.fresh_instance_reproduces(),
            "{what}: a new instance does not reproduce the reference run"
        );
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

/// The state right after initialization (stepComplete, continuousTimeMode).
fn initialized(r: &Recipe) -> St {
    match r.iface {
        Iface::Cs => St::StepComplete,
        Iface::Me => St::ContinuousTimeMode,
    }
}

/// The cases of both interface types (on an initialized instance: stepComplete or
/// continuousTimeMode).
#[allow(clippy::too_many_lines)]
fn common_cases(r: &'static Recipe) -> Vec<Case> {
    use St::*;
    use Status::Error;
    let done = initialized(r);
    let (input, output) = (r.input, r.output);
    let fixed = a_fixed_real_parameter();
    let fixed_name: &'static str = fixed.name.as_str();
    let unused = unused_vr();
    let unused_text = format!("unknown value reference {unused}");
    let real_not_integer = format!("the Real variable {input}, not a Integer");
    let real_not_boolean = format!("the Real variable {input}, not a Boolean");
    let output_never = format!("{output} (continuous output)");
    let fixed_text = format!("(fixed parameter) cannot be set in state {}", done.name());
    let nan_text = format!("{input} = NaN is not a finite number");
    let inf_text = format!("{input} = inf is not a finite number");
    let dv_nan = format!("dvKnown for {input} = NaN is not a finite number");
    // A discrete variable for the NULL-array cases, else the input (the array is checked
    // first).
    let int_var: &'static str = r.integer.map_or(input, |(n, _)| n);
    let bool_var: &'static str = r.boolean.map_or(input, |(n, _)| n);
    let mut v = vec![
        // NULL arrays with a non-zero count, NULL output pointers.
        case(
            "fmi2GetReal vr[] NULL",
            done,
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
            done,
            Error,
            &["fmi2GetReal", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetReal)(c.c(), &vr(c.r.output), 1, null_mut()) })
            },
        ),
        case(
            "fmi2SetReal value[] NULL",
            done,
            Error,
            &["fmi2SetReal", "value[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetReal)(c.c(), &vr(c.r.input), 1, null()) })
            },
        ),
        case(
            "fmi2SetReal vr[] NULL",
            done,
            Error,
            &["fmi2SetReal", "vr[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetReal)(c.c(), null(), 2, [1.0, 2.0].as_ptr()) })
            },
        ),
        case(
            "fmi2GetInteger value[] NULL",
            done,
            Error,
            &["fmi2GetInteger", "value[] is NULL"],
            move |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetInteger)(c.c(), &vr(int_var), 1, null_mut()) })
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
            done,
            Error,
            &["fmi2GetBoolean", "value[] is NULL"],
            move |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetBoolean)(c.c(), &vr(bool_var), 1, null_mut()) })
            },
        ),
        case(
            "fmi2SetBoolean value[] NULL",
            Instantiated,
            Error,
            &["fmi2SetBoolean", "value[] is NULL"],
            move |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetBoolean)(c.c(), &vr(bool_var), 1, null()) })
            },
        ),
        case(
            "fmi2GetString value[] NULL",
            done,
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
            done,
            Error,
            &["fmi2SetDebugLogging", "categories[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2SetDebugLogging)(c.c(), 1, 2, null()) })
            },
        ),
        case(
            "fmi2SetDebugLogging categories[0] NULL",
            done,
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
            done,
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
            done,
            Error,
            &["fmi2GetFMUstate", "FMUstate is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe { (lib().fmi2GetFMUstate)(c.c(), null_mut()) })
            },
        ),
        case(
            "fmi2SetFMUstate NULL",
            done,
            Error,
            &["fmi2SetFMUstate", "FMUstate is NULL"],
            |c| c.f.set_state(null_mut()),
        ),
        case(
            "fmi2FreeFMUstate FMUstate NULL",
            done,
            Error,
            &["fmi2FreeFMUstate", "FMUstate is NULL"],
            |c| {
                // SAFETY: live instance; the NULL slot is the point.
                st(unsafe { (lib().fmi2FreeFMUstate)(c.c(), null_mut()) })
            },
        ),
        case(
            "fmi2SetFMUstate of another instance",
            done,
            Error,
            &["fmi2SetFMUstate", "not a live FMU state of this instance"],
            |c| {
                let other = c.r.instance();
                let (_, s) = other.get_state();
                c.f.set_state(s)
            },
        ),
        case(
            "fmi2FreeFMUstate of another instance",
            done,
            Error,
            &["fmi2FreeFMUstate", "not a live FMU state of this instance"],
            |c| {
                let other = c.r.instance();
                let (_, mut s) = other.get_state();
                c.f.free_state(&mut s)
            },
        ),
        case(
            "fmi2SerializedFMUstateSize size NULL",
            done,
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
            done,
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
            done,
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
            done,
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
            done,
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
            done,
            Error,
            &["fmi2DeSerializeFMUstate", "refused 5 bytes", "truncated"],
            |c| c.f.deserialize(b"FMI2C").0,
        ),
        case(
            "fmi2GetDirectionalDerivative dvUnknown[] NULL",
            done,
            Error,
            &["fmi2GetDirectionalDerivative", "dvUnknown[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe {
                    (lib().fmi2GetDirectionalDerivative)(
                        c.c(),
                        &vr(c.r.output),
                        1,
                        &vr(c.r.input),
                        1,
                        &1.0,
                        null_mut(),
                    )
                })
            },
        ),
        case(
            "fmi2GetDirectionalDerivative vKnown_ref[] NULL",
            done,
            Error,
            &["fmi2GetDirectionalDerivative", "vKnown_ref[] is NULL"],
            |c| {
                let mut d = 0.0;
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe {
                    (lib().fmi2GetDirectionalDerivative)(
                        c.c(),
                        &vr(c.r.output),
                        1,
                        null(),
                        1,
                        &1.0,
                        &mut d,
                    )
                })
            },
        ),
        // Value references.
        case(
            "fmi2GetReal unknown vr",
            done,
            Error,
            &["fmi2GetReal", &unused_text],
            move |c| c.f.get_real(&[unused]).0,
        ),
        case(
            "fmi2SetReal unknown vr",
            done,
            Error,
            &["fmi2SetReal", &unused_text],
            move |c| c.f.set_real(&[unused], &[1.0]),
        ),
        case(
            format!("fmi2GetInteger of a Real ({input})"),
            done,
            Error,
            &["fmi2GetInteger", &real_not_integer],
            |c| c.f.get_integer(&[vr(c.r.input)]).0,
        ),
        case(
            format!("fmi2SetBoolean of a Real ({input})"),
            Instantiated,
            Error,
            &["fmi2SetBoolean", &real_not_boolean],
            |c| {
                // SAFETY: live instance, one element.
                st(unsafe { (lib().fmi2SetBoolean)(c.c(), &vr(c.r.input), 1, &1) })
            },
        ),
        case(
            format!("fmi2SetReal of an output ({output})"),
            done,
            Error,
            &["fmi2SetReal", &output_never, "can never be set"],
            |c| c.f.set_real(&[vr(c.r.output)], &[1e-4]),
        ),
        case(
            "fmi2GetReal of an output before initialization",
            Instantiated,
            Error,
            &[
                "fmi2GetReal",
                &output_never,
                "has no value before fmi2EnterInitializationMode",
            ],
            |c| c.f.get_real(&[vr(c.r.output)]).0,
        ),
        case(
            format!("fmi2SetReal fixed parameter {fixed_name} after initialization"),
            done,
            Error,
            &["fmi2SetReal", fixed_name, &fixed_text],
            move |c| c.f.set_real(&[vr(fixed_name)], &[1e-3]),
        ),
        // Values.
        set_real_case(done, input, f64::NAN, &[&nan_text]),
        set_real_case(done, input, f64::INFINITY, &[&inf_text]),
        case(
            format!("fmi2SetReal {input} twice, the second NaN: none is set"),
            done,
            Error,
            &["fmi2SetReal", &nan_text],
            |c| {
                let i = vr(c.r.input);
                let s = c.f.set_real(&[i, i], &[0.5 * c.r.value, f64::NAN]);
                assert_eq!(
                    c.f.get_real(&[i]).1[0],
                    c.r.value,
                    "{} was set by a refused call",
                    c.r.input
                );
                s
            },
        ),
        case(
            "fmi2GetDirectionalDerivative dvKnown NaN",
            done,
            Error,
            &["fmi2GetDirectionalDerivative", &dv_nan],
            |c| {
                let mut d = 0.0;
                directional(c, c.r.output, c.r.input, f64::NAN, &mut d)
            },
        ),
        case(
            "fmi2GetDirectionalDerivative known is an output",
            done,
            Error,
            &["fmi2GetDirectionalDerivative", "vKnown_ref", output],
            |c| {
                let mut d = 0.0;
                directional(c, c.r.output, c.r.output, 1.0, &mut d)
            },
        ),
        case(
            "fmi2GetDirectionalDerivative unknown is an input",
            done,
            Error,
            &["fmi2GetDirectionalDerivative", "vUnknown_ref", input],
            |c| {
                let mut d = 0.0;
                directional(c, c.r.input, c.r.input, 1.0, &mut d)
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
    ];
    // Bounds of the input, where it has them.
    let var = c_fmu::var(input);
    if let Some(min) = var.min {
        let x = min - 1.0;
        let text = format!("{input} = {x} is outside its range");
        v.push(set_real_case(done, input, x, &[&text]));
    }
    if let Some(max) = var.max {
        let x = max * 1.000_000_1;
        let text = format!("{input} = {x} is outside its range");
        v.push(set_real_case(done, input, x, &[&text]));
    }
    v
}

/// The cases of Co-Simulation only (the functions of Co-Simulation).
#[allow(clippy::too_many_lines)]
fn cs_cases(r: &'static Recipe) -> Vec<Case> {
    use St::*;
    use Status::{Discard, Error};
    let (input, output) = (r.input, r.output);
    let order1_nan = format!("derivative of order 1 of {input} = NaN is not a finite number");
    let order0 = format!("order 0 for {input} is not >= 1");
    let order3 = format!("{input} (order 3)");
    let order2 = format!("{output} (order 2)");
    let mut v = vec![
        case(
            "fmi2SetRealInputDerivatives order[] NULL",
            StepComplete,
            Error,
            &["fmi2SetRealInputDerivatives", "order[] is NULL"],
            |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe {
                    (lib().fmi2SetRealInputDerivatives)(c.c(), &vr(c.r.input), 1, null(), &0.0)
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
                    (lib().fmi2GetRealOutputDerivatives)(c.c(), &vr(c.r.output), 1, &1, null_mut())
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
        case(
            "fmi2SetRealInputDerivatives NaN",
            StepComplete,
            Error,
            &["fmi2SetRealInputDerivatives", &order1_nan],
            |c| c.f.set_input_derivative(vr(c.r.input), 1, f64::NAN),
        ),
        case(
            "fmi2SetRealInputDerivatives order 0",
            StepComplete,
            Error,
            &["fmi2SetRealInputDerivatives", &order0],
            |c| c.f.set_input_derivative(vr(c.r.input), 0, 1.0),
        ),
        case(
            "fmi2SetRealInputDerivatives order 3",
            StepComplete,
            Error,
            &["fmi2SetRealInputDerivatives", &order3, "not supported"],
            |c| c.f.set_input_derivative(vr(c.r.input), 3, 1.0),
        ),
        case(
            "fmi2SetRealInputDerivatives of an output",
            StepComplete,
            Error,
            &["fmi2SetRealInputDerivatives", output, "is not a Real input"],
            |c| c.f.set_input_derivative(vr(c.r.output), 1, 1.0),
        ),
        case(
            "fmi2GetRealOutputDerivatives order 2",
            StepComplete,
            Error,
            &["fmi2GetRealOutputDerivatives", &order2, "not provided"],
            |c| {
                let mut d = 0.0;
                // SAFETY: live instance, one-element arrays.
                st(unsafe {
                    (lib().fmi2GetRealOutputDerivatives)(c.c(), &vr(c.r.output), 1, &2, &mut d)
                })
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
    if let Ok((name, slope, h)) = r.fail {
        let range = format!("{name} would reach");
        v.push(case(
            "fmi2DoStep ramp leaving the input range",
            StepComplete,
            Discard,
            &["fmi2DoStep", &range, "outside its range"],
            move |c| {
                assert_eq!(c.f.set_input_derivative(vr(name), 1, slope), Status::Ok);
                c.f.do_step(0.0, h)
            },
        ));
    }
    v
}

fn no_cases(_: &'static Recipe) -> Vec<Case> {
    Vec::new()
}

/// The valve's own cases: its Integer parameter, its ranges, its tolerance parameter, a
/// parameter its initialization refuses, and (Co-Simulation) ramps found by the long runs.
#[allow(clippy::too_many_lines)]
fn valve_cases(r: &'static Recipe) -> Vec<Case> {
    use St::*;
    use Status::{Discard, Error};
    let done = initialized(r);
    let mut v = vec![
        case(
            "fmi2GetReal of an Integer (solver.method)",
            done,
            Error,
            &[
                "fmi2GetReal",
                "the Integer variable solver.method, not a Real",
            ],
            |c| c.f.get_real(&[vr("solver.method")]).0,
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
        set_real_case(
            Instantiated,
            "p_d",
            f64::NEG_INFINITY,
            &["p_d = -inf is not a finite number"],
        ),
        set_real_case(
            InitializationMode,
            "h_c",
            -1e-9,
            &["h_c = -0.000000001 is outside its range [0, 0.004]"],
        ),
        set_real_case(
            done,
            "h_c",
            4.1e-3,
            &["h_c = 0.0041 is outside its range [0, 0.004]"],
        ),
        case(
            "fmi2SetReal two values, the second NaN: none is set",
            done,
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
            "fmi2ExitInitializationMode with pc.m = 0 (model)",
            InitializationMode,
            Error,
            &["fmi2ExitInitializationMode", "pc.m = 0"],
            |c| {
                assert_eq!(c.f.set_real(&[vr("pc.m")], &[0.0]), Status::Ok);
                c.f.exit()
            },
        ),
    ];
    if r.iface == Iface::Me {
        return v;
    }
    v.extend([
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
    ]);
    v
}

/// FMU states of the other interface type (DESIGN.md: a state of a machine state the
/// instance's type does not have is refused; states of instantiated move between the types).
fn other_type_state_cases(r: &'static Recipe) -> Vec<Case> {
    /// The serialized state of an instance of the other type, initialized (`init`) or not.
    fn other_type_bytes(c: &Cell, init: bool) -> Vec<u8> {
        let run = Run {
            model_exchange: c.r.iface == Iface::Cs,
            ..c.r.run.clone()
        };
        let mut args = c.r.args();
        args.fmu_type = if run.model_exchange {
            sys::fmi2Type_fmi2ModelExchange
        } else {
            sys::fmi2Type_fmi2CoSimulation
        };
        let other = CFmu::instantiate(&args).expect("an instance of the other type");
        if init {
            reference::initialize_for(&other, &run).unwrap_or_else(|e| panic!("{e}"));
        }
        let (s, state) = other.get_state();
        assert_eq!(s, Status::Ok);
        let (s, bytes) = other.serialize(state);
        assert_eq!(s, Status::Ok);
        bytes
    }
    let other = match r.iface {
        Iface::Cs => "a Model Exchange instance's state in continuousTimeMode",
        Iface::Me => "a Co-Simulation instance's state in stepComplete",
    };
    vec![
        case(
            format!("fmi2DeSerializeFMUstate of {other}"),
            initialized(r),
            Status::Error,
            &["fmi2DeSerializeFMUstate"],
            |c| {
                let bytes = other_type_bytes(c, true);
                c.f.deserialize(&bytes).0
            },
        ),
        case(
            "fmi2DeSerializeFMUstate and fmi2SetFMUstate of the other type's state in instantiated",
            St::Instantiated,
            Status::Ok,
            &[],
            |c| {
                let bytes = other_type_bytes(c, false);
                let (s, state) = c.f.deserialize(&bytes);
                assert_eq!(s, Status::Ok, "{:?}", c.f.take_log());
                c.f.set_state(state)
            },
        ),
    ]
}

/// The cases of Model Exchange only: array sizes, NULL arrays, NaN states and times, time
/// going back, NULL event info and flags (on an instance in continuousTimeMode at `t = 0`
/// unless said otherwise). `fmi2SetTime` back within the last completed step is allowed (the
/// layer's choice, DESIGN.md: an integrator retries a rejected step).
#[allow(clippy::too_many_lines)]
fn me_cases(_: &'static Recipe) -> Vec<Case> {
    use St::*;
    use Status::{Error, Ok};
    let (nx, ni) = nx_ni();
    let wrong = |n: usize| format!("{}", n + 1);
    let (nx1, ni1) = (wrong(nx), wrong(ni));
    let mut v = vec![
        case(
            format!("fmi2GetContinuousStates nx = {nx1}"),
            ContinuousTimeMode,
            Error,
            &["fmi2GetContinuousStates", &nx1],
            move |c| {
                let mut x = vec![0.0; nx + 1];
                // SAFETY: live instance, nx + 1 writable values.
                st(unsafe { (lib().fmi2GetContinuousStates)(c.c(), x.as_mut_ptr(), nx + 1) })
            },
        ),
        case(
            format!("fmi2SetContinuousStates nx = {nx1}"),
            ContinuousTimeMode,
            Error,
            &["fmi2SetContinuousStates", &nx1],
            move |c| {
                let mut x = c.f.get_x().1;
                x.push(0.0);
                c.f.set_x(&x)
            },
        ),
        case(
            format!("fmi2GetDerivatives nx = {nx1}"),
            ContinuousTimeMode,
            Error,
            &["fmi2GetDerivatives", &nx1],
            move |c| {
                let mut x = vec![0.0; nx + 1];
                // SAFETY: live instance, nx + 1 writable values.
                st(unsafe { (lib().fmi2GetDerivatives)(c.c(), x.as_mut_ptr(), nx + 1) })
            },
        ),
        case(
            format!("fmi2GetNominalsOfContinuousStates nx = {nx1}"),
            ContinuousTimeMode,
            Error,
            &["fmi2GetNominalsOfContinuousStates", &nx1],
            move |c| {
                let mut x = vec![0.0; nx + 1];
                // SAFETY: live instance, nx + 1 writable values.
                st(unsafe {
                    (lib().fmi2GetNominalsOfContinuousStates)(c.c(), x.as_mut_ptr(), nx + 1)
                })
            },
        ),
        case(
            format!("fmi2GetEventIndicators ni = {ni1}"),
            ContinuousTimeMode,
            Error,
            &["fmi2GetEventIndicators", &ni1],
            move |c| {
                let mut z = vec![0.0; ni + 1];
                // SAFETY: live instance, ni + 1 writable values.
                st(unsafe { (lib().fmi2GetEventIndicators)(c.c(), z.as_mut_ptr(), ni + 1) })
            },
        ),
        case(
            "fmi2SetTime NaN",
            ContinuousTimeMode,
            Error,
            &["fmi2SetTime", "NaN"],
            |c| c.f.set_time(f64::NAN),
        ),
        case(
            "fmi2SetTime inf",
            EventMode,
            Error,
            &["fmi2SetTime", "inf"],
            |c| c.f.set_time(f64::INFINITY),
        ),
        case(
            "fmi2SetTime -1 (before the start)",
            ContinuousTimeMode,
            Error,
            &["fmi2SetTime", "-1"],
            |c| c.f.set_time(-1.0),
        ),
        case(
            "fmi2SetTime before the last completed integrator step",
            ContinuousTimeMode,
            Error,
            &["fmi2SetTime", "0.000001"],
            |c| {
                assert_eq!(c.f.set_time(2e-6), Status::Ok);
                assert_eq!(c.f.completed().0, Status::Ok);
                c.f.set_time(1e-6)
            },
        ),
        case(
            "fmi2SetTime back within an integrator step (a retried step)",
            ContinuousTimeMode,
            Ok,
            &[],
            |c| {
                assert_eq!(c.f.set_time(2e-6), Status::Ok);
                c.f.set_time(1e-6)
            },
        ),
        case(
            "fmi2NewDiscreteStates eventInfo NULL",
            EventMode,
            Error,
            &["fmi2NewDiscreteStates", "NULL"],
            |c| {
                // SAFETY: live instance; the NULL pointer is the point.
                st(unsafe { (lib().fmi2NewDiscreteStates)(c.c(), null_mut()) })
            },
        ),
        case(
            "fmi2CompletedIntegratorStep enterEventMode NULL",
            ContinuousTimeMode,
            Error,
            &["fmi2CompletedIntegratorStep", "NULL"],
            |c| {
                let mut term = 0;
                // SAFETY: live instance; the NULL pointer is the point.
                st(unsafe { (lib().fmi2CompletedIntegratorStep)(c.c(), 1, null_mut(), &mut term) })
            },
        ),
        case(
            "fmi2CompletedIntegratorStep terminateSimulation NULL",
            ContinuousTimeMode,
            Error,
            &["fmi2CompletedIntegratorStep", "NULL"],
            |c| {
                let mut enter = 0;
                // SAFETY: live instance; the NULL pointer is the point.
                st(
                    unsafe {
                        (lib().fmi2CompletedIntegratorStep)(c.c(), 1, &mut enter, null_mut())
                    },
                )
            },
        ),
        case(
            "fmi2SetReal input NaN in eventMode",
            EventMode,
            Error,
            &["fmi2SetReal", "NaN"],
            |c| c.f.set_real(&[vr(c.r.input)], &[f64::NAN]),
        ),
        case(
            "fmi2SetTime before the last event",
            ContinuousTimeMode,
            Error,
            &["fmi2SetTime", "0.000001", "goes backwards"],
            |c| {
                assert_eq!(c.f.set_time(2e-6), Status::Ok);
                assert_eq!(c.f.enter_event(), Status::Ok);
                c.f.set_time(1e-6)
            },
        ),
        case(
            "fmi2EnterContinuousTimeMode right after fmi2ExitInitializationMode",
            InitializationMode,
            Ok,
            &[],
            |c| {
                assert_eq!(c.f.exit(), Status::Ok, "{:?}", c.f.take_log());
                c.f.enter_ct()
            },
        ),
    ];
    if nx > 0 {
        v.extend([
            case(
                "fmi2SetContinuousStates then fmi2GetContinuousStates: the same bits",
                ContinuousTimeMode,
                Ok,
                &[],
                |c| {
                    let x: Vec<f64> = c.f.get_x().1.iter().map(|x| x * (1.0 + 1e-9)).collect();
                    let s = c.f.set_x(&x);
                    assert_eq!(c_fmu::bits(&c.f.get_x().1), c_fmu::bits(&x));
                    s
                },
            ),
            case(
                "fmi2GetDirectionalDerivative of each derivative by each state",
                ContinuousTimeMode,
                Ok,
                &[],
                |c| {
                    let states = md().states();
                    for (_, dx) in &states {
                        for (known, _) in &states {
                            let mut d = f64::NAN;
                            let s = directional(c, &dx.name, &known.name, 1.0, &mut d);
                            if s != Status::Ok {
                                return s;
                            }
                            assert!(d.is_finite(), "d {} / d {} = {d}", dx.name, known.name);
                        }
                    }
                    Status::Ok
                },
            ),
        ]);

        let nx_1 = format!("{}", nx - 1);
        v.extend([
            case(
                format!("fmi2SetContinuousStates nx = {nx_1}"),
                ContinuousTimeMode,
                Error,
                &["fmi2SetContinuousStates", &nx_1],
                move |c| {
                    let x = c.f.get_x().1;
                    c.f.set_x(&x[..nx - 1])
                },
            ),
            case(
                "fmi2GetContinuousStates into NULL",
                ContinuousTimeMode,
                Error,
                &["fmi2GetContinuousStates", "NULL"],
                move |c| {
                    // SAFETY: live instance; the NULL array is the point.
                    st(unsafe { (lib().fmi2GetContinuousStates)(c.c(), null_mut(), nx) })
                },
            ),
            case(
                "fmi2GetDerivatives into NULL",
                ContinuousTimeMode,
                Error,
                &["fmi2GetDerivatives", "NULL"],
                move |c| {
                    // SAFETY: live instance; the NULL array is the point.
                    st(unsafe { (lib().fmi2GetDerivatives)(c.c(), null_mut(), nx) })
                },
            ),
            case(
                "fmi2GetNominalsOfContinuousStates into NULL",
                ContinuousTimeMode,
                Error,
                &["fmi2GetNominalsOfContinuousStates", "NULL"],
                move |c| {
                    // SAFETY: live instance; the NULL array is the point.
                    st(unsafe { (lib().fmi2GetNominalsOfContinuousStates)(c.c(), null_mut(), nx) })
                },
            ),
            case(
                "fmi2SetContinuousStates from NULL",
                ContinuousTimeMode,
                Error,
                &["fmi2SetContinuousStates", "NULL"],
                move |c| {
                    // SAFETY: live instance; the NULL array is the point.
                    st(unsafe { (lib().fmi2SetContinuousStates)(c.c(), null(), nx) })
                },
            ),
            case(
                "fmi2SetContinuousStates a NaN state",
                ContinuousTimeMode,
                Error,
                &["fmi2SetContinuousStates", "NaN"],
                |c| {
                    let mut x = c.f.get_x().1;
                    x[0] = f64::NAN;
                    c.f.set_x(&x)
                },
            ),
            case(
                "fmi2SetContinuousStates an infinite state",
                ContinuousTimeMode,
                Error,
                &["fmi2SetContinuousStates", "inf"],
                |c| {
                    let mut x = c.f.get_x().1;
                    x[nx_ni().0 - 1] = f64::INFINITY;
                    c.f.set_x(&x)
                },
            ),
        ]);
    }
    if ni > 0 {
        v.push(case(
            "fmi2GetEventIndicators into NULL",
            ContinuousTimeMode,
            Error,
            &["fmi2GetEventIndicators", "NULL"],
            move |c| {
                // SAFETY: live instance; the NULL array is the point.
                st(unsafe { (lib().fmi2GetEventIndicators)(c.c(), null_mut(), ni) })
            },
        ));
    }
    v
}
/// `fmi2Instantiate` with bad arguments: each must return NULL (with a log where a logger
/// exists); the good variants must give working instances.
fn instantiate_cases(r: &'static Recipe) -> Vec<Case> {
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
    let d = || r.args();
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
            r,
            "fmi2Instantiate resource location file URI",
            InstantiateArgs {
                resources: Some(c"file:///tmp/PCFlowControlValve/resources".to_owned()),
                ..d()
            },
        ),
        good_instance(
            r,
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
            call: Box::new(|c| {
                let cb = fmi2_cs::testing::callbacks(None);
                let g = c_fmu::guid();
                // SAFETY: valid strings and callbacks, alive until the instance is freed.
                unsafe {
                    let c = (lib().fmi2Instantiate)(
                        c"valve".as_ptr(),
                        c.r.args().fmu_type,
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

fn good_instance(r: &'static Recipe, name: &str, args: InstantiateArgs) -> Case {
    Case {
        name: name.to_owned(),
        state: St::Instantiated,
        expect: Status::Ok,
        needles: Vec::new(),
        message: Rc::default(),
        call: Box::new(move |_| {
            let f = CFmu::instantiate(&args).expect("instantiates");
            assert!(
                reference::full_run_of(&f, &r.run).ok() == Some(reference::expected_of(&r.run)),
                "does not reproduce the reference run"
            );
            f.assert_no_violations();
            Status::Ok
        }),
    }
}

fn run_case(r: &'static Recipe, c: &Case) -> String {
    let mut cell = Cell::new(r, c.state);
    let got = (c.call)(&mut cell);
    assert_eq!(
        got,
        c.expect,
        "{} {}: {:?}",
        r.golden_name(),
        c.name,
        cell.f.take_log()
    );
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
                panic!(
                    "{} {}: no {got} message with {:?}: {log:?}",
                    r.golden_name(),
                    c.name,
                    c.needles
                )
            });
        shown = m.message.clone();
    }
    cell.assert_consistent(&format!("{} {}", r.golden_name(), c.name));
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
    let vr1 = 1;
    let mut info = sys::fmi2EventInfo::default();
    let mut b = 0;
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
            (l.fmi2EnterEventMode)(c),
            (l.fmi2NewDiscreteStates)(c, &mut info),
            (l.fmi2EnterContinuousTimeMode)(c),
            (l.fmi2CompletedIntegratorStep)(c, 1, &mut i, &mut b),
            (l.fmi2SetTime)(c, 0.0),
            (l.fmi2SetContinuousStates)(c, &x, 1),
            (l.fmi2GetDerivatives)(c, &mut x, 1),
            (l.fmi2GetEventIndicators)(c, &mut x, 1),
            (l.fmi2GetContinuousStates)(c, &mut x, 1),
            (l.fmi2GetNominalsOfContinuousStates)(c, &mut x, 1),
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

/// The catalog of one recipe: every function in every state, then the invalid-argument cases;
/// the whole golden file's text.
fn catalog(r: &'static Recipe) -> String {
    let rows = rows(r);
    let mut names: Vec<&str> = rows.iter().map(|r| r.name).collect();
    names.sort_unstable();
    let mut all = fmi2_cs::testing::FUNCTIONS.to_vec();
    all.sort_unstable();
    assert_eq!(
        names, all,
        "the catalog must cover exactly the 44 functions"
    );

    let states = r.states();
    let mut table = String::from("| function | arguments |");
    for s in states {
        write!(table, " {} |", s.name()).unwrap();
    }
    table.push_str(" fatal |\n|---|---|---|---|---|---|---|---|---|\n");
    let mut notes = String::new();
    let mut cells = 0;
    for row in &rows {
        let got: Vec<String> = states
            .iter()
            .map(|&s| {
                if r.reachable(s) {
                    run_cell(r, row, s)
                } else {
                    "n/r".to_owned()
                }
            })
            .collect();
        cells += got.len();
        writeln!(
            table,
            "| `{}` | {} | {} | n/r |",
            row.name,
            markdown_escape(&row.args),
            got.join(" | ")
        )
        .unwrap();
        if !row.why.is_empty() && row.expect(r.iface).contains(|l| l != 'x') {
            writeln!(notes, "- `{}`: {}", row.name, row.why).unwrap();
        }
    }

    let mut cases = common_cases(r);
    cases.extend(match r.iface {
        Iface::Cs => cs_cases(r),
        Iface::Me => me_cases(r),
    });
    cases.extend(other_type_state_cases(r));
    cases.extend((r.extra)(r));
    cases.extend(instantiate_cases(r));
    let mut args = String::from("| case | state | status | message |\n|---|---|---|---|\n");
    for c in &cases {
        let message = run_case(r, c);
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
        "| NULL instance, all {null_calls} functions that take one | - | Error (FreeInstance: \
         nothing) | (no logger) |"
    )
    .unwrap();

    let (iface, section) = match r.iface {
        Iface::Cs => ("Co-Simulation", "4.2.4"),
        Iface::Me => ("Model Exchange", "3.2.3"),
    };
    let (nx, ni) = nx_ni();
    format!(
        "# The call catalog of {} ({}), {iface}\n\n\
         Generated by `tests/fmu_catalog.rs` (do not edit): statuses of each of the 44 functions \
         called with valid arguments (the second column) in each state, through the C API of \
         the built library, on {iface} instances ({nx} continuous states, {ni} event \
         indicators). Reached as: {}. `fatal` is not reachable (\"n/r\": no call path of the \
         FMU returns `fmi2Fatal`). The expected table is written in the test from the FMI 2.0 \
         state machine (section {section}) and the layer's documented choices \
         (crates/fmi2-cs/DESIGN.md); the test fails if the FMU answers otherwise, and if this \
         file differs from what the test generates (numbers inside messages aside): regenerate \
         it with `FMU_CATALOG_BLESS=1 cargo test --release --test fmu_catalog` after an \
         intended change. The invalid-argument cases follow.\n\n\
         {table}\n{notes}\n\
         {cells} function x state cells and {} invalid-argument cases ({null_calls} calls with \
         a NULL instance), each followed by the consistency check.\n\n{args}",
        r.name,
        md().model_name,
        r.how_reached(),
        cases.len(),
    )
}

/// Runs the catalog of `name` in `iface` on this test's thread and compares it with its
/// golden file (or writes the file if `FMU_CATALOG_BLESS` is set).
fn check_catalog(name: &str, iface: Iface) {
    let r = recipe(name, iface);
    use_fmu(r.fmu);
    let text = catalog(r);
    let file = format!("{}.md", r.golden_name());
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(&file);
    std::fs::write(&out, &text).expect("write the catalog");
    let golden_path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden/catalog")
        .join(&file);
    if std::env::var_os("FMU_CATALOG_BLESS").is_some() {
        std::fs::write(&golden_path, &text).expect("write the golden catalog");
        return;
    }
    let golden = std::fs::read_to_string(&golden_path).unwrap_or_default();
    assert!(
        without_numbers(&golden) == without_numbers(&text),
        "{} differs from the catalog the test generated, {} (FMU_CATALOG_BLESS=1 rewrites it \
         after an intended change)",
        golden_path.display(),
        out.display()
    );
}

macro_rules! catalog_tests {
    ($($test:ident: $name:literal, $iface:ident;)*) => {
        $(
            #[test]
            fn $test() {
                check_catalog($name, Iface::$iface);
            }
        )*
    };
}

catalog_tests! {
    valve_co_simulation: "valve", Cs;
    valve_model_exchange: "valve", Me;
    piston_pump_co_simulation: "piston-pump", Cs;
    piston_pump_model_exchange: "piston-pump", Me;
    accumulator_co_simulation: "accumulator", Cs;
    accumulator_model_exchange: "accumulator", Me;
    needle_valve_co_simulation: "needle-valve", Cs;
    needle_valve_model_exchange: "needle-valve", Me;
}

/// The expected tables can fail: a row whose expected letter differs from what the FMU
/// answers is reported.
#[test]
fn a_wrong_expectation_is_reported() {
    use_fmu(c_fmu::valve_fmu());
    let r = recipe("valve", Iface::Cs);
    let mut row = rows(r)
        .into_iter()
        .find(|row| row.name == "fmi2DoStep")
        .expect("row");
    row.cs = "EEEEEE";
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run_cell(r, &row, St::StepComplete)
    }));
    assert!(result.is_err(), "a wrong expected status passed");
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
