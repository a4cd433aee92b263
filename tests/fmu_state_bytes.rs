//! Serialized FMU states through the C API of the four FMUs (the valve, PistonPump,
//! Accumulator, NeedleValve), each library loaded with `dlopen` as an importer does, in both
//! interface types. One suite, run on every FMU of [`PLANS`]:
//!
//! * The round trip is bit-exact: at every stage of a run the bytes deserialize, in the same
//!   instance (also after `fmi2Terminate`), in a fresh one and into an existing state, into
//!   a state that serializes to the same bytes and continues bit-identically to the run that
//!   never left. Co-Simulation stages: instantiated (the start values set),
//!   initializationMode, stepComplete after initialization, in the middle of a transient, on
//!   an input ramp, after a discarded step, terminated; the continuation is `fmi2DoStep`s.
//!   Model Exchange stages: instantiated, initializationMode, eventMode after
//!   initialization, continuousTimeMode in the middle of a transient (after the importer's
//!   explicit Euler steps through `fmi2SetTime`, `fmi2SetContinuousStates`,
//!   `fmi2CompletedIntegratorStep`), inside such a step (time and states set, the step not
//!   completed; the importer then goes back to the last completed point), eventMode at an
//!   event before its iteration and after it, terminated; the continuation is the same
//!   Euler steps with an event between them. After every step every variable is compared,
//!   in Co-Simulation also the outputs' derivatives, in Model Exchange also the states,
//!   derivatives, event indicators and nominals; at the end the serialized state, which
//!   holds what the variables do not show yet (the integrator's warm start, the last
//!   accepted point).
//! * Every FMU reaches every stage: each has an input with a declared bound that a ramp
//!   leaves within a step (the discarded step), and an importer may enter eventMode without
//!   an event indicator. The NeedleValve has no event indicators and no integrator: its one
//!   continuous state in Model Exchange is the volume passed, a quadrature, and its
//!   integrator data in the payload are empty (so the edit "integrator data cut short" does
//!   not apply to it).
//! * Truncated, extended, bit-flipped (every bit of the header's fields and of a few payload
//!   positions, plus random flips), empty, random and foreign bytes (another GUID, format
//!   version, model identifier, payload layout, the genuine bytes of the other FMUs) are
//!   refused with `fmi2Error` and a log naming the reason, and leave the instance unchanged:
//!   what it reads equals what an untouched twin reads, the target `*FMUstate` is unchanged,
//!   and after restoring it the following steps are bit-identical to the twin's.
//! * The comparisons can fail: the bytes of the stages of a run differ (but for an event
//!   iteration in which no indicator fired), every continuation moves, and what the twin
//!   reads changes in its first step.
//! * Between the interface types (crates/fmi2-cs/DESIGN.md, "FMU states"): a state taken in
//!   instantiated, initializationMode or terminated restores into an instance of the other
//!   type and continues there as that type's own run; a state taken in a state the other
//!   type does not have (stepComplete, stepFailed; eventMode, continuousTimeMode) is refused
//!   with a message naming the state and the type, and changes nothing.
//! * The committed fuzzer cases of `tests/cases/state_bytes/` still pass
//!   (`tests/common/reliability/state_bytes_check.rs`; found against the valve, so replayed
//!   on the valve: the rig FMUs run that check on seeded inputs, `state_bytes_suite!` in their
//!   `tests/fmu.rs`).

mod common;
#[path = "common/reliability/mod.rs"]
mod reliability;

use std::sync::OnceLock;

use fmi2_build::{ModelDescription, VarType};
use fmi2_cs::Status;
use fmi2_cs::sys;
use reliability::c_fmu::{self as c, CFmu, InstantiateArgs, bits, lib, md, st};
use reliability::prng::Rng;
use reliability::reference::P_U0;
use reliability::state_bytes_check::{self as sbc, Layout, fix_crc, with_payload};

const CS: sys::fmi2Type = sys::fmi2Type_fmi2CoSimulation;
const ME: sys::fmi2Type = sys::fmi2Type_fmi2ModelExchange;

/// What the runs of one FMU do with its inputs (values in the units of its description).
struct Plan {
    /// Cargo package: the top-level crate or a directory under `fmus/`.
    package: &'static str,
    /// Set before initialization: a parameter away from its default and inputs.
    start: &'static [(&'static str, f64)],
    /// Set after initialization: the input step that starts the transient.
    kick: &'static [(&'static str, f64)],
    /// Set in the continuation: the first before its first step, the second before its 7th.
    later: [(&'static str, f64); 2],
    /// `fmi2SetRealInputDerivatives` of the ramp stage: input, order, value (the input's unit
    /// per s^order).
    ramp: &'static [(&'static str, i32, f64)],
    /// A first derivative of an input (its unit per s) that takes it outside its declared
    /// range within 1 s: a step of 1 s is discarded.
    discard: (&'static str, f64),
    /// Set in continuousTimeMode before `fmi2EnterEventMode` (Model Exchange), and how many
    /// event indicators change sign with it.
    event: (&'static [(&'static str, f64)], usize),
    /// Co-Simulation communication step, s.
    h_cs: f64,
    /// The importer's explicit Euler step in Model Exchange, s.
    h_me: f64,
}

/// The four FMUs and their runs.
const PLANS: [Plan; 4] = [
    Plan {
        package: "pc-flow-control-valve",
        start: &[("damper.delta_t", 30e-6), ("p_u", P_U0)],
        kick: &[("p_u", 14.1e6)],
        later: [("p_u", 4.1e6), ("h_c", 3.5e-3)],
        ramp: &[("p_d", 1, 2e9), ("h_c", 2, -10.0)],
        discard: ("p_u", -1e12),
        // An event of the importer: the indicators watch the spool's stops, its break-away
        // and the chambers, which an input does not move at once.
        event: (&[("p_u", 8e6)], 0),
        h_cs: 1e-4,
        h_me: 1e-7,
    },
    Plan {
        package: "piston-pump",
        start: &[("rated.eta_v", 0.9), ("p", 10e6)],
        kick: &[("p", 14e6)],
        later: [("p", 12e6), ("n", 100.0)],
        ramp: &[("p", 1, 1e9), ("n", 2, -1e4)],
        discard: ("p", -1e9),
        // The relief valve opens.
        event: (&[("p", 22.5e6)], 1),
        h_cs: 1e-4,
        h_me: 1e-5,
    },
    Plan {
        package: "accumulator",
        start: &[("gas.p_pre", 1e6), ("q_in", 3e-4), ("q_out1", 1e-4)],
        kick: &[("q_in", 4e-4)],
        later: [("q_out1", 2e-4), ("q_out2", 0.5e-4)],
        ramp: &[("q_in", 1, 1e-2), ("q_out2", 2, 1.0)],
        discard: ("dq_dp", -1.0),
        // An event of the importer (the indicator is the stored volume, a state).
        event: (&[("q_out2", 1e-4)], 0),
        h_cs: 1e-3,
        h_me: 1e-5,
    },
    Plan {
        package: "needle-valve",
        start: &[("orifice.c_d", 0.65), ("p_u", 2e6), ("opening", 0.3)],
        kick: &[("p_u", 4e6)],
        later: [("p_d", 1.5e6), ("opening", 0.6)],
        ramp: &[("p_u", 1, 1e9), ("opening", 2, -100.0)],
        discard: ("opening", -10.0),
        // An event of the importer (the needle valve has no event indicators).
        event: (&[("opening", 0.5)], 0),
        h_cs: 1e-4,
        h_me: 1e-4,
    },
];

/// One FMU under test: its library and description, and its plan.
struct Subject {
    fmu: &'static c::Fmu,
    plan: &'static Plan,
}

impl Subject {
    /// Makes this FMU the one of the thread's calls ([`c::use_fmu`]).
    fn select(&self) {
        c::use_fmu(self.fmu);
    }

    /// A new instance of type `ty` (and this FMU the thread's).
    fn instance(&self, ty: sys::fmi2Type) -> CFmu {
        self.select();
        let args = InstantiateArgs {
            fmu_type: ty,
            ..InstantiateArgs::default()
        };
        CFmu::instantiate(&args).unwrap_or_else(|log| panic!("fmi2Instantiate: {log:?}"))
    }

    /// The model identifier.
    fn name(&self) -> &'static str {
        id(self.fmu.md)
    }
}

/// The FMUs of [`PLANS`], their libraries loaded once per test process
/// (`tests/common/reliability/c_fmu.rs`: the rig FMUs' built first, so never older than their
/// sources).
fn subjects() -> &'static [Subject] {
    static SUBJECTS: OnceLock<Vec<Subject>> = OnceLock::new();
    SUBJECTS.get_or_init(|| {
        PLANS
            .iter()
            .map(|plan| Subject {
                fmu: if plan.package == env!("CARGO_PKG_NAME") {
                    c::valve_fmu()
                } else {
                    c::rig_fmu(plan.package)
                },
                plan,
            })
            .collect()
    })
}

/// A stage of a run at which the state is saved: the first two and the last of both types,
/// `Initialized` to `StepFailed` of Co-Simulation, `EventMode` to `AfterEvent` of Model
/// Exchange. `InsideStep`: the importer has set the time and
/// the states of its next step, and not completed it. `AtEvent`: in eventMode at an event,
/// before its iteration; `AfterEvent`: after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    Instantiated,
    InitializationMode,
    Initialized,
    Transient,
    Ramp,
    StepFailed,
    EventMode,
    ContinuousTime,
    InsideStep,
    AtEvent,
    AfterEvent,
    Terminated,
}

/// The stages an instance of type `ty` passes through.
fn stages(ty: sys::fmi2Type) -> &'static [Stage] {
    use Stage::*;
    if ty == CS {
        &[
            Instantiated,
            InitializationMode,
            Initialized,
            Transient,
            Ramp,
            StepFailed,
            Terminated,
        ]
    } else {
        &[
            Instantiated,
            InitializationMode,
            EventMode,
            ContinuousTime,
            InsideStep,
            AtEvent,
            AfterEvent,
            Terminated,
        ]
    }
}

/// The stage in the middle of a transient, where the refusals are tried.
fn mid_transient(ty: sys::fmi2Type) -> Stage {
    if ty == CS {
        Stage::Transient
    } else {
        Stage::ContinuousTime
    }
}

/// The model identifier of `md`.
fn id(md: &ModelDescription) -> &str {
    md.model_identifier().expect("a model identifier")
}

/// Panics with the log unless `s` is OK.
fn ok(f: &CFmu, s: Status, what: &str) {
    assert_eq!(s, Status::Ok, "{}: {what}: {:?}", id(md()), f.take_log());
}

/// `fmi2SetReal` of each (name, value).
fn set(f: &CFmu, values: &[(&str, f64)]) {
    for (name, x) in values {
        ok(f, f.set_real(&[c::vr(name)], &[*x]), name);
    }
}

/// `fmi2SetupExperiment` (the default relative tolerance of the FMUs with a solver, a stop
/// time of 10 s: both are held in the state bytes' header) and
/// `fmi2EnterInitializationMode`, after the start values.
fn enter(f: &CFmu) {
    let s = f.setup_experiment(Some(1e-6), 0.0, Some(10.0));
    ok(f, s, "fmi2SetupExperiment");
    ok(f, f.enter(), "fmi2EnterInitializationMode");
}

/// From eventMode: the event iteration, then continuousTimeMode.
fn to_continuous_time(f: &CFmu) {
    iterate(f);
    ok(f, f.enter_ct(), "fmi2EnterContinuousTimeMode");
}

/// `fmi2NewDiscreteStates` until no new discrete states are needed.
fn iterate(f: &CFmu) {
    for _ in 0..20 {
        let (s, info) = f.new_discrete_states();
        ok(f, s, "fmi2NewDiscreteStates");
        if info.newDiscreteStatesNeeded == 0 {
            return;
        }
    }
    panic!("{}: the event iteration does not end", id(md()));
}

/// Every Real, Integer and Boolean variable, bit for bit.
fn variables(f: &CFmu) -> Vec<u64> {
    let of = |types: &[VarType]| -> Vec<u32> {
        let all = md().variables.iter();
        all.filter(|v| types.contains(&v.ty))
            .map(|v| v.vr)
            .collect()
    };
    let (s, reals) = f.get_real(&of(&[VarType::Real]));
    ok(f, s, "fmi2GetReal");
    let (s, integers) = f.get_integer(&of(&[VarType::Integer, VarType::Enumeration]));
    ok(f, s, "fmi2GetInteger");
    let (s, booleans) = f.get_boolean(&of(&[VarType::Boolean]));
    ok(f, s, "fmi2GetBoolean");
    let mut v = bits(&reals);
    v.extend(integers.iter().chain(&booleans).map(|&i| i as u64));
    v
}

/// What the importer can read, bit for bit: the variables, and in Model Exchange the states,
/// derivatives, event indicators and nominals.
fn observe(f: &CFmu) -> Vec<u64> {
    let mut v = variables(f);
    if f.fmu_type == ME {
        for (what, (s, a)) in [
            ("fmi2GetContinuousStates", f.get_x()),
            ("fmi2GetDerivatives", f.get_dx()),
            ("fmi2GetEventIndicators", f.get_z()),
            ("fmi2GetNominalsOfContinuousStates", f.nominals()),
        ] {
            ok(f, s, what);
            v.extend(bits(&a));
        }
    }
    v
}

/// One step from `t`: `fmi2DoStep`, or in Model Exchange an explicit Euler step of the
/// importer; returns the new time.
fn step(f: &CFmu, p: &Plan, t: f64) -> f64 {
    if f.fmu_type == CS {
        ok(f, f.do_step(t, p.h_cs), &format!("fmi2DoStep at {t}"));
        return t + p.h_cs;
    }
    euler(f, t, p.h_me);
    let s = f.completed().0;
    ok(f, s, "fmi2CompletedIntegratorStep");
    t + p.h_me
}

/// The importer's explicit Euler step of `h` s from `t`, not yet completed: the time and the
/// states along the derivatives set.
fn euler(f: &CFmu, t: f64, h: f64) {
    let (s, x) = f.get_x();
    ok(f, s, "fmi2GetContinuousStates");
    let (s, dx) = f.get_dx();
    ok(f, s, "fmi2GetDerivatives");
    let x: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
    ok(f, f.set_time(t + h), "fmi2SetTime");
    ok(f, f.set_x(&x), "fmi2SetContinuousStates");
}

/// Steps of a continuation.
const CONTINUE: usize = 12;

/// Continues from `t` (stepComplete or continuousTimeMode): the first input of `later`
/// changes, then the second (in Model Exchange at an event, with its event iteration); what
/// the importer reads after every step (in Co-Simulation also the outputs' first
/// derivatives), and at the end the serialized state (which holds what the variables do not
/// show yet, such as the integrator's warm start).
fn continuation(f: &CFmu, p: &Plan, t: f64) -> Vec<Vec<u64>> {
    let mut trace = vec![observe(f)];
    let mut t = t;
    for k in 0..CONTINUE {
        match k {
            0 => set(f, &p.later[..1]),
            6 if f.fmu_type == ME => {
                ok(f, f.enter_event(), "fmi2EnterEventMode");
                set(f, &p.later[1..]);
                to_continuous_time(f);
            }
            6 => set(f, &p.later[1..]),
            _ => {}
        }
        t = step(f, p, t);
        trace.push(observe(f));
        if f.fmu_type == CS {
            let (s, d) = f.output_derivatives(&c::real_output_vrs(), 1);
            ok(f, s, "fmi2GetRealOutputDerivatives");
            trace.push(bits(&d));
        }
    }
    let (s, mut saved) = f.get_state();
    ok(f, s, "fmi2GetFMUstate");
    let (s, bytes) = f.serialize(saved);
    ok(f, s, "fmi2SerializeFMUstate");
    ok(f, f.free_state(&mut saved), "fmi2FreeFMUstate");
    trace.push(bytes.into_iter().map(u64::from).collect());
    trace
}

/// Drives `f` to `stage`; returns the time.
fn drive(f: &CFmu, p: &Plan, stage: Stage) -> f64 {
    set(f, p.start);
    if stage == Stage::Instantiated {
        return 0.0;
    }
    enter(f);
    if stage == Stage::InitializationMode {
        return 0.0;
    }
    ok(f, f.exit(), "fmi2ExitInitializationMode");
    if matches!(stage, Stage::Initialized | Stage::EventMode) {
        return 0.0;
    }
    if f.fmu_type == ME {
        to_continuous_time(f);
    }
    set(f, p.kick);
    let mut t = 0.0;
    for _ in 0..7 {
        t = step(f, p, t);
    }
    match stage {
        Stage::Ramp => {
            for (name, order, x) in p.ramp {
                let s = f.set_input_derivative(c::vr(name), *order, *x);
                ok(f, s, "fmi2SetRealInputDerivatives");
            }
        }
        Stage::StepFailed => {
            let s = f.set_input_derivative(c::vr(p.discard.0), 1, p.discard.1);
            ok(f, s, "fmi2SetRealInputDerivatives");
            assert_eq!(f.do_step(t, 1.0), Status::Discard, "{:?}", f.take_log());
            f.assert_logged(
                Status::Discard,
                &["fmi2DoStep", p.discard.0, "outside its range"],
            );
        }
        Stage::InsideStep => euler(f, t, 0.5 * p.h_me),
        Stage::AtEvent | Stage::AfterEvent => {
            let (s, before) = f.get_z();
            ok(f, s, "fmi2GetEventIndicators");
            set(f, p.event.0);
            let (s, at) = f.get_z();
            ok(f, s, "fmi2GetEventIndicators");
            let fired = before
                .iter()
                .zip(&at)
                .filter(|(a, b)| (**a > 0.0) != (**b > 0.0))
                .count();
            assert_eq!(fired, p.event.1, "{}: indicators fired", id(md()));
            ok(f, f.enter_event(), "fmi2EnterEventMode");
            if stage == Stage::AfterEvent {
                iterate(f);
            }
        }
        Stage::Terminated => ok(f, f.terminate(), "fmi2Terminate"),
        _ => {}
    }
    f.take_log();
    t
}

/// What happens after the save point: on to stepComplete or continuousTimeMode if needed,
/// then the continuation; after a discarded step and after termination what the importer
/// reads (and the step status) only.
fn after(f: &CFmu, p: &Plan, stage: Stage, t: f64) -> Vec<Vec<u64>> {
    match stage {
        Stage::Instantiated => {
            enter(f);
            after(f, p, Stage::InitializationMode, t)
        }
        Stage::InitializationMode => {
            ok(f, f.exit(), "fmi2ExitInitializationMode");
            let next = if f.fmu_type == CS {
                Stage::Initialized
            } else {
                Stage::EventMode
            };
            after(f, p, next, t)
        }
        Stage::EventMode | Stage::AtEvent => {
            to_continuous_time(f);
            continuation(f, p, t)
        }
        Stage::AfterEvent => {
            ok(f, f.enter_ct(), "fmi2EnterContinuousTimeMode");
            continuation(f, p, t)
        }
        Stage::StepFailed => {
            let mut v = 0;
            // SAFETY: live instance, a valid slot.
            let s =
                unsafe { (lib().fmi2GetStatus)(f.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut v) };
            assert_eq!(
                (s, v),
                (sys::fmi2Status_fmi2OK, sys::fmi2Status_fmi2Discard)
            );
            let mut last = f64::NAN;
            // SAFETY: live instance, a valid slot.
            let s = unsafe {
                (lib().fmi2GetRealStatus)(
                    f.c,
                    sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                    &mut last,
                )
            };
            ok(f, st(s), "fmi2GetRealStatus(fmi2LastSuccessfulTime)");
            vec![observe(f), bits(&[last])]
        }
        Stage::Terminated => vec![observe(f)],
        _ => continuation(f, p, t),
    }
}

/// The round trip at every stage of type `ty`, for every FMU, in the same instance and in a
/// fresh one. The bytes of the stages differ, and each continuation moves, so that the
/// comparisons compare something.
fn round_trip(ty: sys::fmi2Type) {
    let mut n = 0;
    for u in subjects() {
        let mut seen: Vec<(Stage, Vec<u8>)> = Vec::new();
        for &stage in stages(ty) {
            let what = format!("{} {stage:?}", u.name());
            let a = u.instance(ty);
            let t = drive(&a, u.plan, stage);
            let (s, saved) = a.get_state();
            ok(&a, s, "fmi2GetFMUstate");
            let (s, bytes) = a.serialize(saved);
            ok(&a, s, "fmi2SerializeFMUstate");
            let without = after(&a, u.plan, stage, t);
            if without.len() > CONTINUE {
                // The observation after the last step (before the output derivatives in
                // Co-Simulation, and the state bytes).
                let last = without.len() - if ty == CS { 3 } else { 2 };
                assert_ne!(without[0], without[last], "{what}: the run does not move");
            }

            // The same instance, from its own bytes.
            let (s, back) = a.deserialize(&bytes);
            ok(&a, s, &format!("{what}: fmi2DeSerializeFMUstate"));
            assert_eq!(
                a.serialize(back).1,
                bytes,
                "{what}: serialize(deserialize(b)) != b"
            );
            ok(&a, a.set_state(back), "fmi2SetFMUstate");
            assert!(
                after(&a, u.plan, stage, t) == without,
                "{what}: restored run differs (same instance)"
            );
            // The same instance once more, after fmi2Terminate.
            if stage != Stage::Terminated {
                ok(&a, a.terminate(), "fmi2Terminate");
            }
            ok(&a, a.set_state(back), "fmi2SetFMUstate in terminated");
            assert!(
                after(&a, u.plan, stage, t) == without,
                "{what}: restored run differs (same instance, terminated)"
            );

            // A fresh instance, as after reading the bytes from a file in another process.
            let b = u.instance(ty);
            let (s, back) = b.deserialize(&bytes);
            ok(&b, s, &format!("{what}: fmi2DeSerializeFMUstate"));
            ok(&b, b.set_state(back), "fmi2SetFMUstate");
            assert!(
                after(&b, u.plan, stage, t) == without,
                "{what}: restored run differs (fresh instance)"
            );
            a.assert_no_violations();
            b.assert_no_violations();
            // An event iteration with no indicator fired changes nothing.
            let same_as = seen.iter().find(|(_, b)| *b == bytes).map(|(s, _)| *s);
            let nothing_fired = u.plan.event.1 == 0 && stage == Stage::AfterEvent;
            if let Some(other) = same_as.filter(|&s| !(nothing_fired && s == Stage::AtEvent)) {
                panic!("{what}: the same bytes as at {other:?}");
            }
            // Into the existing state: it becomes that of the bytes (here of the stage
            // before).
            if let Some((other, earlier)) = seen.last() {
                let mut slot = saved;
                ok(&a, a.deserialize_into(earlier, &mut slot), "into a state");
                assert_eq!(
                    slot, saved,
                    "{what}: the state was not overwritten in place"
                );
                assert_eq!(
                    a.serialize(slot).1,
                    *earlier,
                    "{what}: the bytes of {other:?} deserialized into its state"
                );
            }
            seen.push((stage, bytes));
            n += 1;
        }
    }
    println!("{n} stages round-tripped ({})", type_name(ty));
}

#[test]
fn co_simulation_round_trip_is_bit_exact_at_every_stage() {
    round_trip(CS);
}

#[test]
fn model_exchange_round_trip_is_bit_exact_at_every_stage() {
    round_trip(ME);
}

/// One instance in the middle of a transient with its saved state and bytes, and what its
/// untouched twin reads and does from there.
struct Refusals {
    u: &'static Subject,
    a: CFmu,
    saved: sys::fmi2FMUstate,
    bytes: Vec<u8>,
    t: f64,
    twin_reads: Vec<u64>,
    twin_continuation: Vec<Vec<u64>>,
    cases: usize,
}

impl Refusals {
    fn new(u: &'static Subject, ty: sys::fmi2Type) -> Refusals {
        let stage = mid_transient(ty);
        let a = u.instance(ty);
        let t = drive(&a, u.plan, stage);
        let (s, saved) = a.get_state();
        ok(&a, s, "fmi2GetFMUstate");
        let (s, bytes) = a.serialize(saved);
        ok(&a, s, "fmi2SerializeFMUstate");
        let twin = u.instance(ty);
        assert_eq!(drive(&twin, u.plan, stage), t);
        let twin_reads = observe(&twin);
        let twin_continuation = continuation(&twin, u.plan, t);
        // The comparisons can fail: the twin's outputs move in its first step.
        assert_ne!(
            observe(&twin),
            twin_reads,
            "{}: the outputs do not move",
            u.name()
        );
        Refusals {
            u,
            a,
            saved,
            bytes,
            t,
            twin_reads,
            twin_continuation,
            cases: 0,
        }
    }

    /// `bad` must be refused with a message containing `reason`.
    fn refused(&mut self, what: &str, bad: &[u8], reason: &str) {
        self.refused_with(what, bad, &["fmi2DeSerializeFMUstate: refused", reason]);
    }

    /// `bad` must be refused with a message containing every needle, into the live state
    /// `saved` (which must stay as it was) as well as into a new one, and leave the instance
    /// as its twin.
    fn refused_with(&mut self, what: &str, bad: &[u8], needles: &[&str]) {
        let what = format!("{} {}: {what}", self.u.name(), type_name(self.a.fmu_type));
        self.cases += 1;
        let before = self.saved;
        let mut slot = self.saved;
        let s = self.a.deserialize_into(bad, &mut slot);
        assert_eq!(s, Status::Error, "{what}: accepted");
        assert_eq!(slot, before, "{what}: *FMUstate changed");
        self.a.assert_logged(Status::Error, needles);
        let (s, fresh) = self.a.deserialize(bad);
        assert_eq!(s, Status::Error, "{what}: accepted into a new state");
        assert!(fresh.is_null(), "{what}: a refused state was handed out");
        self.a.take_log();
        // Unchanged: the outputs now, and after restoring the saved state every step.
        assert!(
            observe(&self.a) == self.twin_reads,
            "{what}: what the instance reads differs from the untouched twin's"
        );
        let (s, again) = self.a.serialize(self.saved);
        assert_eq!(
            (s, again == self.bytes),
            (Status::Ok, true),
            "{what}: saved state changed"
        );
        ok(&self.a, self.a.set_state(self.saved), "fmi2SetFMUstate");
        assert!(
            continuation(&self.a, self.u.plan, self.t) == self.twin_continuation,
            "{what}: the steps after restoring differ from the twin's"
        );
        ok(&self.a, self.a.set_state(self.saved), "fmi2SetFMUstate");
        self.a.assert_no_violations();
    }
}

fn type_name(ty: sys::fmi2Type) -> &'static str {
    if ty == CS {
        "Co-Simulation"
    } else {
        "Model Exchange"
    }
}

/// Truncated, extended, empty and bit-flipped bytes, for every FMU in type `ty`.
fn corrupted(ty: sys::fmi2Type) {
    let mut total = 0;
    for u in subjects() {
        let mut r = Refusals::new(u, ty);
        let b = r.bytes.clone();
        let n = b.len();
        let l = Layout::of(&b);

        r.refused("empty", &[], "empty");
        // Truncated: every length through the header, then across the payload.
        let mut lengths: Vec<usize> = (1..l.payload.0 + 8).collect();
        lengths.extend((l.payload.0 + 8..n).step_by(97));
        lengths.extend([n - 4, n - 1]);
        for k in lengths {
            r.refused(&format!("truncated to {k} of {n}"), &b[..k], "truncated");
        }
        // Extended.
        for tail in [&[0u8][..], &[0xff], &[0, 0, 0, 0], &b[..]] {
            let mut x = b.clone();
            x.extend_from_slice(tail);
            r.refused(&format!("extended by {}", tail.len()), &x, "extended");
        }
        // Every bit of the header's fields and of a few payload bytes, and the checksum.
        let positions = [
            (0, "magic"),
            (7, "magic"),
            (l.version, "format version"),
            (l.identifier.0, "model identifier"),
            (l.guid.0 + 1, "GUID"),
            ((l.guid.0 + l.guid.1) / 2, "GUID"),
            (l.state_code, "state code"),
            (l.state_code + 1, "step status"),
            (l.flags, "flags"),
            (l.time + 7, "time"),
            (l.payload_len, "payload length"),
            (l.payload.0, "payload"),
            ((l.payload.0 + l.payload.1) / 2, "payload"),
            (l.payload.1 - 1, "payload"),
            (n - 4, "CRC"),
            (n - 1, "CRC"),
        ];
        for (at, field) in positions {
            for bit in 0..8 {
                let mut x = b.clone();
                x[at] ^= 1 << bit;
                // The magic and the version are read first, a flipped length bit is caught
                // as truncation or extension, anything else by the checksum.
                let reason = match field {
                    "magic" => "wrong magic",
                    "format version" => "format version",
                    "payload length" => "",
                    _ => "corrupted: CRC-32",
                };
                r.refused(&format!("bit {bit} of byte {at} ({field})"), &x, reason);
            }
        }
        // Random flips of 1 to 4 bits, and random edits of 1 to 16 bytes.
        let mut rng = Rng::new(0x5eed_b17e);
        for k in 0..300 {
            let mut x = b.clone();
            let edits = if k < 200 {
                1 + rng.below(4)
            } else {
                1 + rng.below(16)
            };
            for _ in 0..edits {
                let at = rng.below(n as u64) as usize;
                if k < 200 {
                    x[at] ^= 1 << rng.below(8);
                } else {
                    x[at] = rng.next_u64() as u8;
                }
            }
            if x != b {
                r.refused(&format!("random edit {k}"), &x, "");
            }
        }
        println!(
            "{} {}: {} corrupted states refused",
            u.name(),
            type_name(ty),
            r.cases
        );
        assert!(r.cases > 500);
        total += r.cases;
    }
    println!("{total} corrupted states refused");
}

#[test]
fn co_simulation_corrupted_bytes_are_refused_and_change_nothing() {
    corrupted(CS);
}

#[test]
fn model_exchange_corrupted_bytes_are_refused_and_change_nothing() {
    corrupted(ME);
}

/// The genuine bytes of `u` in the middle of a transient in type `ty` (`u` stays the thread's
/// FMU).
fn genuine(u: &Subject, ty: sys::fmi2Type) -> Vec<u8> {
    let f = u.instance(ty);
    drive(&f, u.plan, mid_transient(ty));
    let (s, saved) = f.get_state();
    ok(&f, s, "fmi2GetFMUstate");
    let (s, bytes) = f.serialize(saved);
    ok(&f, s, "fmi2SerializeFMUstate");
    bytes
}

/// Random bytes, and bytes of other FMUs, formats and versions (made consistent, with a valid
/// checksum, so that the field itself is what is refused), for every FMU in type `ty`.
fn foreign(ty: sys::fmi2Type) {
    for u in subjects() {
        let mut r = Refusals::new(u, ty);
        let b = r.bytes.clone();
        let l = Layout::of(&b);
        let mut rng = Rng::new(0xf0_4e16);
        for k in 0..100 {
            let len = rng.below(2 * b.len() as u64) as usize;
            let mut x = rng.bytes(len);
            if k % 2 == 0 && len >= 8 {
                // Past the magic, to reach the next checks.
                x[..8].copy_from_slice(&b[..8]);
            }
            r.refused(&format!("random bytes {k} ({len})"), &x, "");
        }

        let crc_fixed = |edit: &dyn Fn(&mut Vec<u8>)| {
            let mut x = b.clone();
            edit(&mut x);
            fix_crc(&mut x);
            x
        };
        let text = |x: &[u8], (from, to): (usize, usize)| {
            String::from_utf8_lossy(&x[from..to]).into_owned()
        };
        // Another GUID (same length), another format version, another model identifier.
        let other_guid = crc_fixed(&|x| {
            x[l.guid.0 + 1..l.guid.0 + 9].copy_from_slice(b"0badc0de");
        });
        let guid = text(&other_guid, l.guid);
        assert_ne!(guid, u.fmu.md.guid);
        r.refused(
            "another GUID",
            &other_guid,
            &format!("the state is of GUID {guid:?}"),
        );
        let v2 = crc_fixed(&|x| x[l.version] = 2);
        r.refused(
            "format version 2",
            &v2,
            "format version 2, but only version 1",
        );
        let other_model = crc_fixed(&|x| x[l.identifier.0] = b'X');
        let model = text(&other_model, l.identifier);
        assert_ne!(model, u.name());
        r.refused(
            "another model",
            &other_model,
            &format!("the state is of model {model:?}"),
        );
        // Header fields no serializer writes.
        let fatal = crc_fixed(&|x| x[l.state_code] = 6);
        r.refused("state code fatal", &fatal, "unknown state code 6");
        let flags = crc_fixed(&|x| x[l.flags] |= 0x80);
        r.refused("unknown flag", &flags, "unknown flags 0x");
        let nan_time = crc_fixed(&|x| {
            x[l.time..l.time + 8].copy_from_slice(&f64::NAN.to_bits().to_le_bytes())
        });
        r.refused("NaN time", &nan_time, "time = NaN is not finite");
        // A clock that no instance has (the runs define a tolerance and a stop time).
        let clock = |at: usize, x: f64| {
            crc_fixed(&|b: &mut Vec<u8>| {
                b[l.time + at..l.time + at + 8].copy_from_slice(&x.to_bits().to_le_bytes())
            })
        };
        let t = f64::from_bits(u64::from_le_bytes(
            b[l.time..l.time + 8].try_into().expect("8 bytes"),
        ));
        assert!(
            t > 0.0 && b[l.flags] == 7,
            "a run with a tolerance and a stop time"
        );
        for (what, bad, reason) in [
            (
                "time before the last successful time",
                clock(8, t + 1.0),
                "lies before the last successful time",
            ),
            (
                "stop time before the start time",
                clock(24, -1.0),
                "lies before the start time",
            ),
            (
                "tolerance zero",
                clock(32, 0.0),
                "tolerance = 0 is not positive",
            ),
            ("tolerance negative", clock(32, -1e-6), "is not positive"),
            (
                "stop time given, none defined",
                crc_fixed(&|b| b[l.flags] &= !2),
                "stop time = 10 given, but none defined",
            ),
            (
                "tolerance given, none defined",
                crc_fixed(&|b| b[l.flags] &= !4),
                "given, but none defined",
            ),
        ] {
            r.refused(what, &bad, reason);
        }

        // The genuine bytes of the other FMUs, and their payloads in this FMU's header.
        for v in subjects().iter().filter(|v| v.name() != u.name()) {
            let theirs = genuine(v, ty);
            u.select();
            r.refused(
                &format!("the bytes of {}", v.name()),
                &theirs,
                &format!("the state is of model {:?}", v.name()),
            );
            let lv = Layout::of(&theirs);
            r.refused(
                &format!("the payload of {}", v.name()),
                &with_payload(&b, &theirs[lv.payload.0..lv.payload.1]),
                "the model refused its payload",
            );
        }

        // Payloads of another version of the model (a renamed, a missing, a mistyped, an
        // unknown field; integrator data of another kind or cut short), and payloads that are
        // not the model's at all. The unedited payload in the same framing is the genuine
        // state, so the edit is what is refused.
        let payload =
            String::from_utf8(b[l.payload.0..l.payload.1].to_vec()).expect("JSON payload");
        assert_eq!(with_payload(&b, payload.as_bytes()), b);
        let last = payload
            .rfind(",\"t_accepted\":")
            .expect("t_accepted is the last field");
        let warm = payload.find("\"warm\":[").expect("integrator data") + 8;
        let warm_end = warm
            + payload[warm..]
                .find(']')
                .expect("end of the integrator data");
        let mut edits = vec![
            (
                "renamed field",
                payload.replacen("\"t_accepted\"", "\"t_last\"", 1),
            ),
            ("missing field", format!("{}}}", &payload[..last])),
            (
                "mistyped field",
                format!(
                    "{}\"t_accepted\":\"{}\"}}",
                    &payload[..last + 1],
                    &payload[last + 14..payload.len() - 1]
                ),
            ),
            ("unknown field", payload.replacen('{', "{\"wear\":0.25,", 1)),
            (
                "unknown field of the model",
                payload.replacen("{\"model\":{", "{\"model\":{\"wear\":0.25,", 1),
            ),
            (
                "integrator of another kind",
                payload.replacen("\"warm\":[", "\"warm\":[1,", 1),
            ),
            ("not the model's", "{\"hello\":\"world\"}".to_owned()),
            ("empty payload", String::new()),
        ];
        // The last word of the integrator's data cut off (the NeedleValve has no integrator:
        // its one continuous state is a quadrature, and its data are empty).
        if warm_end > warm {
            let cut = payload[..warm_end]
                .rfind(',')
                .expect("two integrator words");
            assert!(cut > warm);
            let text = format!("{}{}", &payload[..cut], &payload[warm_end..]);
            edits.push(("truncated integrator data", text));
        }
        for (what, text) in edits {
            assert_ne!(text, payload, "{what}: the edit did not apply");
            r.refused(
                what,
                &with_payload(&b, text.as_bytes()),
                "the model refused its payload",
            );
        }
        println!(
            "{} {}: {} random and foreign states refused",
            u.name(),
            type_name(ty),
            r.cases
        );
    }
}

#[test]
fn co_simulation_random_and_foreign_bytes_are_refused_and_change_nothing() {
    foreign(CS);
}

#[test]
fn model_exchange_random_and_foreign_bytes_are_refused_and_change_nothing() {
    foreign(ME);
}

/// A state serialized by an instance of one type, deserialized by one of the other: taken in
/// instantiated or initializationMode it continues there exactly as that type's own run
/// from the same stage, taken in terminated it reads the same variables; taken in a state the
/// other type does not have it is refused and changes nothing.
#[test]
fn states_move_between_the_interface_types_where_both_have_the_state() {
    for u in subjects() {
        for (from, to) in [(CS, ME), (ME, CS)] {
            let mut r = Refusals::new(u, to);
            for &stage in stages(from) {
                let what = format!(
                    "{} {stage:?} {} -> {}",
                    u.name(),
                    type_name(from),
                    type_name(to)
                );
                let a = u.instance(from);
                let t = drive(&a, u.plan, stage);
                let (s, saved) = a.get_state();
                ok(&a, s, "fmi2GetFMUstate");
                let (s, bytes) = a.serialize(saved);
                ok(&a, s, "fmi2SerializeFMUstate");
                if !stages(to).contains(&stage) {
                    let name = match stage {
                        Stage::Initialized | Stage::Transient | Stage::Ramp => "stepComplete",
                        Stage::StepFailed => "stepFailed",
                        Stage::ContinuousTime | Stage::InsideStep => "continuousTimeMode",
                        _ => "eventMode",
                    };
                    let reason = format!(
                        "bytes: the FMU state was taken in state {name}, which a {} instance \
                         does not have",
                        type_name(to)
                    );
                    r.refused_with(
                        &what,
                        &bytes,
                        &["fmi2DeSerializeFMUstate: refused ", &reason],
                    );
                    continue;
                }
                let b = u.instance(to);
                let (s, back) = b.deserialize(&bytes);
                ok(&b, s, &format!("{what}: fmi2DeSerializeFMUstate"));
                ok(&b, b.set_state(back), &format!("{what}: fmi2SetFMUstate"));
                if stage == Stage::Terminated {
                    assert!(
                        variables(&b) == variables(&a),
                        "{what}: the variables differ"
                    );
                } else {
                    let own = u.instance(to);
                    drive(&own, u.plan, stage);
                    assert!(
                        after(&b, u.plan, stage, t) == after(&own, u.plan, stage, t),
                        "{what}: the run differs from the {} instance's own",
                        type_name(to)
                    );
                }
                b.assert_no_violations();
            }
        }
    }
}

/// The base state of the valve's fuzz cases: in the middle of the transient of an inlet step
/// from 2 to 14 MPa.
fn valve_base() -> sbc::Base<pc_flow_control_valve::ValveFmu> {
    sbc::Base::new(&[("p_u", 2.1e6)], &[("p_u", 14.1e6)])
}

/// The committed fuzzer cases (tests/cases/state_bytes/) keep passing.
#[test]
fn fuzz_regression_cases() {
    // FMU_CASES_DIR replays another directory, e.g. a whole fuzz corpus.
    let (dir, entries) = reliability::api_ops::regression_cases("state_bytes");
    let mut base = valve_base();
    let (mut n, mut accepted) = (0, 0);
    // FMU_CASES_LIST=1 prints each case with its outcome.
    let list = std::env::var_os("FMU_CASES_LIST").is_some();
    for path in entries {
        let data = std::fs::read(&path).expect("read case");
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            sbc::check(&mut base, &data)
        }));
        let what = match outcome {
            Ok(sbc::Outcome::Accepted) => {
                accepted += 1;
                "accepted".to_owned()
            }
            Ok(sbc::Outcome::Refused(reason)) => reason,
            Err(_) => panic!("{} fails (message above)", path.display()),
        };
        if list {
            println!("{}\t{what}", path.display());
        }
        n += 1;
    }
    assert!(n > 0, "no cases in {dir}");
    println!("{n} state-bytes cases pass ({accepted} accepted and stepped, the rest refused)");
}

/// Writes the seed corpus and dictionary of the fuzz target `state_bytes` for the valve
/// (`state_bytes_check::write_fuzz_seeds`; run by scripts/reliability).
#[test]
#[ignore = "writes the fuzz seeds of FUZZ_SEEDS_DIR and FUZZ_DICT; run by scripts/reliability"]
fn write_fuzz_seeds() {
    sbc::write_fuzz_seeds(&valve_base(), &[("p_u", 2.1e6)]);
}
