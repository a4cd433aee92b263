//! Model Exchange through the Rust API and the exported C functions, with the bouncing ball of
//! `support/ball.rs`: every Model Exchange function (and every function whose rules differ
//! from Co-Simulation) in every state, argument checks, event iteration, FMU states across the
//! Model Exchange states and their serialization, and the functions of the other interface
//! type refused.

#[path = "support/ball.rs"]
mod ball;
#[path = "support/recorder.rs"]
mod recorder;

use ball::*;
use fmi2_cs::{
    EventInfo, Fmi2Model, FmuState, FmuType, Instance, LogRecord, MachineState, Status, sys,
};

type Me = Instance<BallBoth>;

fn me() -> Me {
    Instance::with_memory_log(FmuType::ModelExchange, "ball", GUID, None, false).unwrap()
}

fn cs() -> Me {
    Instance::with_memory_log(FmuType::CoSimulation, "ball", GUID, None, false).unwrap()
}

/// The error messages logged since the last call, joined.
fn errors(i: &mut Me) -> String {
    i.take_log()
        .into_iter()
        .filter(|r| r.status == Status::Error)
        .map(|r| r.message)
        .collect::<Vec<_>>()
        .join("\n")
}

/// Event iteration until it converges (at most 10 iterations); the infos in order.
fn iterate(i: &mut Me) -> Vec<EventInfo> {
    let mut infos = Vec::new();
    loop {
        let info = i.new_discrete_states().expect("fmi2NewDiscreteStates");
        infos.push(info);
        if !info.new_discrete_states_needed {
            return infos;
        }
        assert!(infos.len() < 10, "the event iteration does not converge");
    }
}

/// The reachable states of a Model Exchange instance, in the order of the table below.
const STATES: [MachineState; 6] = [
    MachineState::Instantiated,
    MachineState::InitializationMode,
    MachineState::EventMode,
    MachineState::ContinuousTimeMode,
    MachineState::Terminated,
    MachineState::Error,
];

/// A fresh instance brought into `state` (start time 0).
fn in_state(state: MachineState) -> Me {
    let mut i = me();
    let path: &[fn(&mut Me) -> Status] = match state {
        MachineState::Instantiated => &[],
        MachineState::InitializationMode => &[|i| i.enter_initialization_mode()],
        MachineState::EventMode => &[
            |i| i.enter_initialization_mode(),
            |i| i.exit_initialization_mode(),
        ],
        MachineState::ContinuousTimeMode | MachineState::Terminated => &[
            |i| i.enter_initialization_mode(),
            |i| i.exit_initialization_mode(),
            |i| {
                iterate(i);
                i.enter_continuous_time_mode()
            },
        ],
        MachineState::Error => &[|i| i.set_real(&[G], &[f64::NAN])],
        s => panic!("{s:?} is not a Model Exchange state"),
    };
    for (k, step) in path.iter().enumerate() {
        let s = step(&mut i);
        let expected = if state == MachineState::Error {
            Status::Error
        } else {
            Status::Ok
        };
        assert_eq!(s, expected, "step {k} to {state:?}: {:?}", i.take_log());
    }
    if state == MachineState::Terminated {
        assert_eq!(i.terminate(), Status::Ok);
    }
    assert_eq!(i.machine_state(), state);
    i.take_log();
    i
}

/// Calls by name, each returning its status.
type Call = fn(&mut Me) -> Status;

fn status_of<T>(r: Result<T, Status>) -> Status {
    r.map_or_else(|s| s, |_| Status::Ok)
}

/// `(function, the call, expected per state: instantiated, initializationMode, eventMode,
/// continuousTimeMode, terminated, error)`, written from the FMI 2.0 Model Exchange state table
/// (section 3.2.3) and the layer's documented choices; `O` OK, `E` error.
fn table() -> Vec<(&'static str, Call, &'static str)> {
    vec![
        ("fmi2EnterEventMode", |i| i.enter_event_mode(), "EEOOEE"),
        (
            "fmi2NewDiscreteStates",
            |i| status_of(i.new_discrete_states()),
            "EEOEEE",
        ),
        (
            "fmi2EnterContinuousTimeMode",
            |i| i.enter_continuous_time_mode(),
            "EEOEEE",
        ),
        (
            "fmi2CompletedIntegratorStep",
            |i| status_of(i.completed_integrator_step(true)),
            "EEEOEE",
        ),
        ("fmi2SetTime", |i| i.set_time(0.0), "EEOOEE"),
        (
            "fmi2SetContinuousStates",
            |i| i.set_continuous_states(&[1.0, 0.0]),
            "EEEOEE",
        ),
        (
            "fmi2GetDerivatives",
            |i| i.get_derivatives(&mut [0.0; 2]),
            "EOOOOO",
        ),
        (
            "fmi2GetEventIndicators",
            |i| i.get_event_indicators(&mut [0.0]),
            "EOOOOO",
        ),
        (
            "fmi2GetContinuousStates",
            |i| i.get_continuous_states(&mut [0.0; 2]),
            "EOOOOO",
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            |i| i.get_nominals_of_continuous_states(&mut [0.0; 2]),
            "OOOOOO",
        ),
        ("fmi2Terminate", |i| i.terminate(), "EEOOEE"),
        (
            "fmi2SetupExperiment",
            |i| i.setup_experiment(None, 0.0, None),
            "OEEEEE",
        ),
        (
            "fmi2EnterInitializationMode",
            |i| i.enter_initialization_mode(),
            "OEEEEE",
        ),
        (
            "fmi2ExitInitializationMode",
            |i| i.exit_initialization_mode(),
            "EOEEEE",
        ),
        ("fmi2Reset", |i| i.reset(), "OOOOOO"),
        ("fmi2SetReal", |i| i.set_real(&[U], &[1.0]), "OOOOEE"),
        ("fmi2SetReal", |i| i.set_real(&[U_D], &[1.0]), "OOOEEE"),
        ("fmi2SetReal", |i| i.set_real(&[E], &[0.5]), "OOOEEE"),
        ("fmi2SetReal", |i| i.set_real(&[G], &[9.0]), "OOEEEE"),
        (
            "fmi2GetReal",
            |i| i.get_real(&[DER_V], &mut [0.0]),
            "EOOOOO",
        ),
        (
            "fmi2GetDirectionalDerivative",
            |i| i.get_directional_derivative(&[DER_V], &[U], &[1.0], &mut [0.0]),
            "EOOOOE",
        ),
        (
            "fmi2GetFMUstate",
            |i| status_of(i.get_fmu_state()),
            "OOOOOO",
        ),
        ("fmi2DoStep", |i| i.do_step(0.0, 0.1, true), "EEEEEE"),
        ("fmi2CancelStep", |i| i.cancel_step(), "EEEEEE"),
        (
            "fmi2GetStatus",
            |i| status_of(i.get_status(sys::fmi2StatusKind_fmi2DoStepStatus)),
            "EEEEEE",
        ),
        (
            "fmi2GetRealStatus",
            |i| status_of(i.get_real_status(sys::fmi2StatusKind_fmi2LastSuccessfulTime)),
            "EEEEEE",
        ),
        (
            "fmi2SetRealInputDerivatives",
            |i| i.set_real_input_derivatives(&[U], &[1], &[0.0]),
            "EEEEEE",
        ),
        (
            "fmi2GetRealOutputDerivatives",
            |i| i.get_real_output_derivatives(&[H], &[1], &mut [0.0]),
            "EEEEEE",
        ),
    ]
}

#[test]
fn every_model_exchange_function_in_every_state() {
    let co_simulation_only = [
        "fmi2DoStep",
        "fmi2CancelStep",
        "fmi2GetStatus",
        "fmi2GetRealStatus",
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
    ];
    let mut covered: Vec<&str> = Vec::new();
    for (name, call, expected) in table() {
        covered.push(name);
        for (state, want) in STATES.iter().zip(expected.bytes()) {
            let mut i = in_state(*state);
            let got = call(&mut i);
            let want = if want == b'O' {
                Status::Ok
            } else {
                Status::Error
            };
            assert_eq!(got, want, "{name} in {}: {:?}", state.name(), i.take_log());
            if got == Status::Error {
                let log = errors(&mut i);
                let s = state.name();
                let ok = if co_simulation_only.contains(&name) {
                    log.contains(
                        "a Co-Simulation function, not available in a Model Exchange instance",
                    )
                } else {
                    // The function's state rule, or a variable's (allowed in this state, but
                    // not for this variable).
                    log.contains(&format!("not allowed in state {s}"))
                        || log.contains(&format!("cannot be set in state {s}"))
                        || log.contains("has no value before fmi2EnterInitializationMode")
                };
                assert!(log.starts_with(name) && ok, "{name} in {s}: {log}");
                assert_eq!(i.machine_state(), MachineState::Error, "{name}");
            }
        }
    }
    for f in fmi2_cs::testing::MODEL_EXCHANGE_FUNCTIONS {
        assert!(covered.contains(&f), "{f} is not in the table");
    }
}

#[test]
fn transitions_of_the_model_exchange_state_machine() {
    let mut i = me();
    assert_eq!(i.fmu_type(), FmuType::ModelExchange);
    assert_eq!(i.model().ty, Some(FmuType::ModelExchange));
    assert_eq!(i.setup_experiment(None, 0.5, Some(10.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::EventMode);
    assert_eq!(i.time(), 0.5);
    let infos = iterate(&mut i);
    assert_eq!(infos.len(), 1);
    assert_eq!(
        infos[0].next_event_time,
        Some(1e3),
        "the kick is a time event"
    );
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::ContinuousTimeMode);
    assert_eq!(i.set_time(0.6), Status::Ok);
    assert_eq!(i.time(), 0.6);
    assert_eq!(i.completed_integrator_step(false), Ok(false));
    assert_eq!(i.enter_event_mode(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::EventMode);
    assert_eq!(i.enter_event_mode(), Status::Ok, "again in eventMode");
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::Terminated);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::Instantiated);
    assert_eq!(
        i.model().ty,
        Some(FmuType::ModelExchange),
        "told again after reset"
    );
    assert!(i.take_log().is_empty());
}

#[test]
fn array_lengths_must_match_the_model() {
    let cases: [(Call, &str); 5] = [
        (
            |i| i.set_continuous_states(&[1.0]),
            "fmi2SetContinuousStates: nx = 1, but Ball has numberOfContinuousStates = 2",
        ),
        (
            |i| i.get_continuous_states(&mut [0.0; 3]),
            "fmi2GetContinuousStates: nx = 3, but Ball has numberOfContinuousStates = 2",
        ),
        (
            |i| i.get_derivatives(&mut []),
            "fmi2GetDerivatives: nx = 0, but Ball has numberOfContinuousStates = 2",
        ),
        (
            |i| i.get_nominals_of_continuous_states(&mut [0.0]),
            "fmi2GetNominalsOfContinuousStates: nx = 1, but Ball has \
             numberOfContinuousStates = 2",
        ),
        (
            |i| i.get_event_indicators(&mut [0.0; 2]),
            "fmi2GetEventIndicators: ni = 2, but Ball has numberOfEventIndicators = 1",
        ),
    ];
    for (call, message) in cases {
        let mut i = in_state(MachineState::ContinuousTimeMode);
        let saved = i.get_fmu_state().unwrap();
        assert_eq!(call(&mut i), Status::Error, "{message}");
        assert_eq!(errors(&mut i), message);
        assert_eq!(i.machine_state(), MachineState::Error);
        // Usable again after restoring a state.
        assert_eq!(i.set_fmu_state(&saved), Status::Ok);
        assert_eq!(i.machine_state(), MachineState::ContinuousTimeMode);
        assert_eq!(i.set_continuous_states(&[0.5, -1.0]), Status::Ok);
    }
}

#[test]
fn bad_states_and_time_are_refused_and_the_instance_recovers() {
    let mut i = in_state(MachineState::ContinuousTimeMode);
    let saved = i.get_fmu_state().unwrap();
    assert_eq!(i.set_continuous_states(&[0.5, f64::NAN]), Status::Error);
    assert_eq!(
        errors(&mut i),
        "fmi2SetContinuousStates: x[1] = NaN is not a finite number"
    );
    assert_eq!(i.model().h, 1.0, "nothing was set");

    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(i.set_time(f64::INFINITY), Status::Error);
    assert_eq!(
        errors(&mut i),
        "fmi2SetTime: time = inf is not a finite number"
    );

    // A rejected integrator step may be retried from an earlier time; before the last
    // completed step the time may not go.
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(i.set_time(0.2), Status::Ok);
    assert_eq!(i.set_time(0.1), Status::Ok);
    assert_eq!(i.completed_integrator_step(true), Ok(false));
    assert_eq!(i.set_time(0.05), Status::Error);
    let e = errors(&mut i);
    assert!(
        e.starts_with("fmi2SetTime: time = 0.05 goes backwards")
            && e.contains("at 0.1 (tolerance 1e-9)"),
        "{e}"
    );

    // An input set in the wrong mode.
    assert_eq!(i.reset(), Status::Ok);
    let mut i = in_state(MachineState::ContinuousTimeMode);
    assert_eq!(i.set_real(&[U_D], &[1.0]), Status::Error);
    assert_eq!(
        errors(&mut i),
        "fmi2SetReal: u_d (discrete input) cannot be set in state continuousTimeMode, only in \
         instantiated, initializationMode, eventMode (value 1 refused)"
    );
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::Instantiated);
}

#[test]
fn values_within_a_few_ulps_of_a_bound_are_taken_as_the_bound() {
    let mut i = in_state(MachineState::ContinuousTimeMode);
    let sent: f64 = "40000000.00000001".parse().unwrap();
    assert!(sent > 4e7);
    assert_eq!(i.set_real(&[U], &[sent]), Status::Ok, "{:?}", i.take_log());
    assert_eq!(i.model().u, 4e7, "the model gets the bound itself");
    assert_eq!(i.set_real(&[U], &[4.0000001e7]), Status::Error);
    assert_eq!(
        errors(&mut i),
        "fmi2SetReal: u = 40000001 is outside its range [-40000000, 40000000]"
    );
}

/// A whole simulation the way an importer drives Model Exchange: exact parabolic steps of
/// `dt` with the derivatives read from the FMU, a sign change of the event indicator located
/// by bisection, and event iteration at each bounce and at the time event.
#[test]
fn bounces_and_a_time_event_by_event_iteration() {
    let (h0, g, e, t_kick, kick) = (1.0, 9.81, 0.7, 0.9, 2.0);
    let mut i = me();
    assert_eq!(i.set_real(&[T_KICK, KICK], &[t_kick, kick]), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let first = iterate(&mut i);
    assert_eq!(first.len(), 1);
    let mut next_event = first[0].next_event_time;
    assert_eq!(next_event, Some(t_kick));
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);

    let mut nominals = [0.0; 2];
    assert_eq!(
        i.get_nominals_of_continuous_states(&mut nominals),
        Status::Ok
    );
    assert_eq!(nominals, NOMINALS);

    // The states after a step of `s` from `x` with the FMU's derivatives at `x`.
    let step = |i: &mut Me, x: [f64; 2], s: f64| -> [f64; 2] {
        let mut dx = [0.0; 2];
        assert_eq!(i.get_derivatives(&mut dx), Status::Ok);
        [x[0] + dx[0] * s + 0.5 * (-g) * s * s, x[1] - g * s]
    };
    let dt: f64 = 1e-3;
    let mut t = 0.0;
    let mut x = [0.0; 2];
    assert_eq!(i.get_continuous_states(&mut x), Status::Ok);
    let mut events: Vec<(f64, Vec<EventInfo>, [f64; 2])> = Vec::new();
    while t < 1.5 {
        let mut s = dt.min(1.5 - t);
        let time_event = next_event.is_some_and(|te| te <= t + s);
        if let Some(te) = next_event.filter(|_| time_event) {
            s = te - t;
        }
        let mut z = [0.0];
        assert_eq!(i.get_event_indicators(&mut z), Status::Ok);
        let z0 = z[0];
        let mut x1 = step(&mut i, x, s);
        let state_event = z0 > 0.0 && x1[0] <= 0.0;
        if state_event {
            // Bisection for the crossing of z = h.
            let (mut lo, mut hi) = (0.0, s);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if step(&mut i, x, mid)[0] > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            s = hi;
            x1 = step(&mut i, x, s);
        }
        t += s;
        x = x1;
        assert_eq!(i.set_time(t), Status::Ok);
        assert_eq!(i.set_continuous_states(&x), Status::Ok);
        assert_eq!(i.completed_integrator_step(true), Ok(false));
        if state_event || time_event {
            assert_eq!(i.enter_event_mode(), Status::Ok);
            let infos = iterate(&mut i);
            next_event = infos.last().unwrap().next_event_time;
            assert_eq!(i.get_continuous_states(&mut x), Status::Ok);
            events.push((t, infos, x));
            assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
        }
    }
    // Ground at t1 = sqrt(2 h0 / g) with speed g t1; then up with e g t1 and down again at
    // t1 + 2 e t1, unless the kick at 0.9 s (between the two) came first.
    let t1 = (2.0 * h0 / g).sqrt();
    assert_eq!(events.len(), 3, "{events:?}");
    let (tb, infos, xb) = &events[0];
    assert!(
        (tb - t1).abs() < 1e-12,
        "first bounce at {tb}, expected {t1}"
    );
    assert_eq!(infos.len(), 2, "a bounce takes two iterations: {infos:?}");
    assert!(infos[0].values_of_continuous_states_changed && infos[0].new_discrete_states_needed);
    assert!(!infos[1].values_of_continuous_states_changed);
    assert_eq!(xb[0], 0.0);
    assert!((xb[1] - e * g * t1).abs() < 1e-9, "{xb:?}");
    let (tk, infos, xk) = &events[1];
    assert!((tk - t_kick).abs() < 1e-12, "{tk}");
    assert_eq!(infos[0].next_event_time, None, "the kick happens once");
    let v_before = e * g * t1 - g * (t_kick - t1);
    assert!((xk[1] - (v_before + kick)).abs() < 1e-9, "{xk:?}");
    let mut bounces = [0];
    assert_eq!(i.get_integer(&[BOUNCES], &mut bounces), Status::Ok);
    assert_eq!(bounces[0], 2);
    assert!(events[2].0 > t_kick);
}

#[test]
fn a_step_event_is_reported_by_completed_integrator_step() {
    let mut i = in_state(MachineState::ContinuousTimeMode);
    assert_eq!(i.set_continuous_states(&[-0.01, -1.0]), Status::Ok);
    assert_eq!(i.completed_integrator_step(false), Ok(true));
    assert_eq!(i.enter_event_mode(), Status::Ok);
    let infos = iterate(&mut i);
    assert!(infos[0].values_of_continuous_states_changed);
    let mut x = [0.0; 2];
    assert_eq!(i.get_continuous_states(&mut x), Status::Ok);
    assert_eq!(x, [0.0, 0.7]);
}

#[test]
fn fmu_states_across_the_model_exchange_states() {
    let mut i = in_state(MachineState::EventMode);
    let in_event = i.get_fmu_state().unwrap();
    assert_eq!(in_event.machine_state(), MachineState::EventMode);
    iterate(&mut i);
    assert_eq!(i.enter_continuous_time_mode(), Status::Ok);
    assert_eq!(i.set_time(0.25), Status::Ok);
    assert_eq!(i.set_continuous_states(&[0.5, -2.0]), Status::Ok);
    assert_eq!(i.completed_integrator_step(true), Ok(false));
    let in_continuous = i.get_fmu_state().unwrap();
    assert_eq!(i.terminate(), Status::Ok);

    // From terminated back to continuousTimeMode, time and states restored.
    assert_eq!(i.set_fmu_state(&in_continuous), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::ContinuousTimeMode);
    assert_eq!(i.time(), 0.25);
    let mut x = [0.0; 2];
    assert_eq!(i.get_continuous_states(&mut x), Status::Ok);
    assert_eq!(x, [0.5, -2.0]);
    // The restored last completed step is the limit for going back in time.
    assert_eq!(i.set_time(0.2), Status::Error);
    errors(&mut i);
    // And back to eventMode.
    assert_eq!(i.set_fmu_state(&in_event), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::EventMode);
    assert_eq!(i.time(), 0.0);
    assert_eq!(i.get_continuous_states(&mut x), Status::Ok);
    assert_eq!(x, [1.0, 0.0]);
    assert_eq!(
        i.new_discrete_states()
            .map(|e| e.new_discrete_states_needed),
        Ok(false)
    );

    // A Co-Simulation state cannot be restored into a Model Exchange instance (nor the
    // other way round).
    let mut c = cs();
    assert_eq!(c.enter_initialization_mode(), Status::Ok);
    assert_eq!(c.exit_initialization_mode(), Status::Ok);
    let step_complete = c.get_fmu_state().unwrap();
    assert_eq!(i.set_fmu_state(&step_complete), Status::Error);
    assert_eq!(
        errors(&mut i),
        "fmi2SetFMUstate: the FMU state was taken in state stepComplete, which a Model \
         Exchange instance does not have"
    );
    assert_eq!(c.set_fmu_state(&in_event), Status::Error);
    assert!(errors(&mut c).contains("state eventMode, which a Co-Simulation instance"));
    // Nor its bytes, refused as every other refused bytes are.
    let bytes = i.serialize_fmu_state(&in_event).unwrap();
    assert_eq!(c.deserialize_fmu_state(&bytes).err(), Some(Status::Error));
    assert_eq!(
        errors(&mut c),
        format!(
            "fmi2DeSerializeFMUstate: refused {} bytes: the FMU state was taken in state \
             eventMode, which a Co-Simulation instance does not have",
            bytes.len()
        )
    );
}

#[test]
fn serialized_states_round_trip_in_every_model_exchange_state() {
    for state in [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::EventMode,
        MachineState::ContinuousTimeMode,
        MachineState::Terminated,
    ] {
        let mut i = in_state(state);
        if state == MachineState::ContinuousTimeMode {
            assert_eq!(i.set_time(0.125), Status::Ok);
            assert_eq!(i.set_continuous_states(&[0.25, -3.0]), Status::Ok);
            assert_eq!(i.completed_integrator_step(true), Ok(false));
        }
        let saved = i.get_fmu_state().unwrap();
        let bytes = i.serialize_fmu_state(&saved).unwrap();
        let mut other = me();
        let back: FmuState<BallBoth> = other.deserialize_fmu_state(&bytes).unwrap();
        assert_eq!(back.machine_state(), state);
        assert_eq!(
            back.model().serialize_state(),
            saved.model().serialize_state()
        );
        assert_eq!(
            (back.model().h, back.model().v),
            (saved.model().h, saved.model().v)
        );
        assert_eq!(other.set_fmu_state(&back), Status::Ok);
        assert_eq!(other.machine_state(), state);
        assert_eq!(other.time(), i.time());
        if state == MachineState::ContinuousTimeMode {
            let mut x = [0.0; 2];
            assert_eq!(other.get_continuous_states(&mut x), Status::Ok);
            assert_eq!(x, [0.25, -3.0]);
            assert_eq!(other.set_time(0.1), Status::Error, "restored time limit");
        }
        // A Co-Simulation instance refuses the Model Exchange modes' bytes.
        let mut c = cs();
        let refused = c.deserialize_fmu_state(&bytes);
        let cs_has_it = !matches!(
            state,
            MachineState::EventMode | MachineState::ContinuousTimeMode
        );
        assert_eq!(refused.is_ok(), cs_has_it, "{}", state.name());
    }
}

#[test]
fn model_exchange_functions_are_refused_on_a_co_simulation_instance() {
    let calls: [(&str, Call); 10] = [
        ("fmi2EnterEventMode", |i| i.enter_event_mode()),
        ("fmi2NewDiscreteStates", |i| {
            status_of(i.new_discrete_states())
        }),
        ("fmi2EnterContinuousTimeMode", |i| {
            i.enter_continuous_time_mode()
        }),
        ("fmi2CompletedIntegratorStep", |i| {
            status_of(i.completed_integrator_step(false))
        }),
        ("fmi2SetTime", |i| i.set_time(0.0)),
        ("fmi2SetContinuousStates", |i| {
            i.set_continuous_states(&[0.0; 2])
        }),
        ("fmi2GetDerivatives", |i| i.get_derivatives(&mut [0.0; 2])),
        ("fmi2GetEventIndicators", |i| {
            i.get_event_indicators(&mut [0.0])
        }),
        ("fmi2GetContinuousStates", |i| {
            i.get_continuous_states(&mut [0.0; 2])
        }),
        ("fmi2GetNominalsOfContinuousStates", |i| {
            i.get_nominals_of_continuous_states(&mut [0.0; 2])
        }),
    ];
    for (name, call) in calls {
        let mut c = cs();
        assert_eq!(c.model().ty, Some(FmuType::CoSimulation));
        assert_eq!(c.enter_initialization_mode(), Status::Ok);
        assert_eq!(c.exit_initialization_mode(), Status::Ok);
        assert_eq!(c.machine_state(), MachineState::StepComplete);
        assert_eq!(call(&mut c), Status::Error, "{name}");
        assert_eq!(
            errors(&mut c),
            format!("{name}: a Model Exchange function, not available in a Co-Simulation instance")
        );
        assert_eq!(c.reset(), Status::Ok);
        // The same binary's Co-Simulation still works.
        assert_eq!(c.enter_initialization_mode(), Status::Ok);
        assert_eq!(c.exit_initialization_mode(), Status::Ok);
        assert_eq!(c.do_step(0.0, 0.25, true), Status::Ok);
        let mut h = [0.0];
        assert_eq!(c.get_real(&[H], &mut h), Status::Ok);
        assert!((h[0] - (1.0 - 0.5 * 9.81 * 0.0625)).abs() < 1e-12, "{h:?}");
    }
}

#[test]
fn instantiate_accepts_exactly_the_implemented_types() {
    let refused =
        Instance::<BallMe>::with_memory_log(FmuType::CoSimulation, "b", GUID, None, false)
            .err()
            .expect("a Model-Exchange-only model refuses Co-Simulation");
    assert_eq!(
        refused,
        [LogRecord {
            status: Status::Error,
            category: "logStatusError".to_owned(),
            message: "fmi2Instantiate: fmuType = 1 (fmi2CoSimulation) is not supported: Ball \
                      implements fmi2ModelExchange only"
                .to_owned(),
        }]
    );
    assert!(
        Instance::<BallMe>::with_memory_log(FmuType::ModelExchange, "b", GUID, None, false).is_ok()
    );
    const {
        assert!(BallBoth::MODEL_EXCHANGE && BallBoth::CO_SIMULATION);
    }
}

#[test]
fn the_exact_directional_derivative_comes_before_finite_differences() {
    let mut i = in_state(MachineState::ContinuousTimeMode);
    // With respect to a state: only the model's exact derivative can do this.
    let mut d = [f64::NAN; 2];
    assert_eq!(
        i.get_directional_derivative(&[DER_H, DER_V], &[V, U], &[2.0, 3.0], &mut d),
        Status::Ok,
        "{:?}",
        i.take_log()
    );
    assert_eq!(d, [2.0, 3.0]);
    // Unknowns the model has no exact derivative for: finite differences, which refuse a
    // state as a known.
    assert_eq!(
        i.get_directional_derivative(&[H], &[V], &[1.0], &mut [0.0]),
        Status::Error
    );
    assert!(errors(&mut i).contains("vKnown_ref: v (continuous output) is not an input"));
    let mut i = in_state(MachineState::InitializationMode);
    let mut d = [f64::NAN];
    assert_eq!(
        i.get_directional_derivative(&[DER_V], &[G], &[1.0], &mut d),
        Status::Ok
    );
    assert_eq!(d, [-1.0], "exact: d der(v) / d g = -1");
}

// ---------------------------------------------------------------------------------------------
// Through the exported C functions

fmi2_cs::export_fmi2!(BallBoth);

struct CBall {
    c: sys::fmi2Component,
    rec: Box<recorder::Recorder>,
    _callbacks: Box<sys::fmi2CallbackFunctions>,
}

impl CBall {
    fn new(ty: sys::fmi2Type) -> CBall {
        let rec = Box::<recorder::Recorder>::default();
        let callbacks = recorder::callbacks(Some(&rec));
        let guid = std::ffi::CString::new(GUID).unwrap();
        // SAFETY: valid arguments.
        let c = unsafe {
            fmi2Instantiate(
                c"cball".as_ptr(),
                ty,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{:?}", rec.all());
        CBall {
            c,
            rec,
            _callbacks: callbacks,
        }
    }

    fn errors(&self) -> String {
        self.rec
            .take()
            .into_iter()
            .filter(|r| r.status == sys::fmi2Status_fmi2Error)
            .map(|r| r.message)
            .collect::<Vec<_>>()
            .join("\n")
    }
}

impl Drop for CBall {
    fn drop(&mut self) {
        assert!(
            self.rec.violations().is_empty(),
            "{:?}",
            self.rec.violations()
        );
        // SAFETY: a live instance, freed once.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;
const ERROR: sys::fmi2Status = sys::fmi2Status_fmi2Error;

#[test]
fn the_c_functions_fill_event_info_and_check_pointers() {
    let f = CBall::new(sys::fmi2Type_fmi2ModelExchange);
    // SAFETY (all calls): a live instance, pointers valid for their counts or NULL.
    unsafe {
        assert_eq!(fmi2SetReal(f.c, &T_KICK, 1, &0.5), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        let mut x = [0.0; 2];
        assert_eq!(fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 2), OK);
        assert_eq!(x, [1.0, 0.0]);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
        assert_eq!(fmi2NewDiscreteStates(f.c, std::ptr::null_mut()), ERROR);
        assert!(
            f.errors()
                .starts_with("fmi2NewDiscreteStates: fmi2eventInfo is NULL")
        );
        assert_eq!(fmi2Reset(f.c), OK);
        assert_eq!(fmi2SetReal(f.c, &T_KICK, 1, &0.5), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
        let mut info = sys::fmi2EventInfo {
            newDiscreteStatesNeeded: 7,
            terminateSimulation: 7,
            nominalsOfContinuousStatesChanged: 7,
            valuesOfContinuousStatesChanged: 7,
            nextEventTimeDefined: 7,
            nextEventTime: f64::NAN,
        };
        assert_eq!(fmi2NewDiscreteStates(f.c, &mut info), OK);
        assert_eq!(
            (
                info.newDiscreteStatesNeeded,
                info.terminateSimulation,
                info.nominalsOfContinuousStatesChanged,
                info.valuesOfContinuousStatesChanged,
                info.nextEventTimeDefined,
                info.nextEventTime
            ),
            (0, 0, 0, 0, 1, 0.5)
        );
        assert_eq!(fmi2EnterContinuousTimeMode(f.c), OK);
        assert_eq!(fmi2SetTime(f.c, 0.5), OK);
        let mut dx = [0.0; 2];
        assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 2), OK);
        assert_eq!(dx, [0.0, -9.81]);
        let (mut enter, mut terminate) = (7, 7);
        assert_eq!(
            fmi2CompletedIntegratorStep(f.c, 1, &mut enter, &mut terminate),
            OK
        );
        assert_eq!((enter, terminate), (0, 0));
        assert_eq!(fmi2EnterEventMode(f.c), OK);
        assert_eq!(fmi2NewDiscreteStates(f.c, &mut info), OK);
        assert_eq!(
            (
                info.newDiscreteStatesNeeded,
                info.valuesOfContinuousStatesChanged
            ),
            (1, 1),
            "the kick"
        );
        assert_eq!(fmi2NewDiscreteStates(f.c, &mut info), OK);
        assert_eq!(
            (info.newDiscreteStatesNeeded, info.nextEventTimeDefined),
            (0, 0)
        );
        assert_eq!(info.nextEventTime, 0.0);
        assert_eq!(fmi2EnterContinuousTimeMode(f.c), OK);
        let mut z = [0.0];
        assert_eq!(fmi2GetEventIndicators(f.c, z.as_mut_ptr(), 1), OK);
        assert_eq!(z, [1.0]);
        let mut n = [0.0; 2];
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(f.c, n.as_mut_ptr(), 2),
            OK
        );
        assert_eq!(n, NOMINALS);

        // NULL arrays with a non-zero length, NULL output pointers.
        let state = {
            let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(f.c, &mut s), OK);
            s
        };
        let messages = [
            "fmi2SetContinuousStates: x[] is NULL but its length is 2",
            "fmi2GetDerivatives: derivatives[] is NULL but its length is 2",
            "fmi2GetEventIndicators: eventIndicators[] is NULL but its length is 1",
            "fmi2GetContinuousStates: x[] is NULL but its length is 2",
            "fmi2GetNominalsOfContinuousStates: x_nominal[] is NULL but its length is 2",
            "fmi2CompletedIntegratorStep: enterEventMode is NULL",
        ];
        let calls: [unsafe fn(sys::fmi2Component) -> sys::fmi2Status; 6] = [
            |c| fmi2SetContinuousStates(c, std::ptr::null(), 2),
            |c| fmi2GetDerivatives(c, std::ptr::null_mut(), 2),
            |c| fmi2GetEventIndicators(c, std::ptr::null_mut(), 1),
            |c| fmi2GetContinuousStates(c, std::ptr::null_mut(), 2),
            |c| fmi2GetNominalsOfContinuousStates(c, std::ptr::null_mut(), 2),
            |c| {
                let mut t = 0;
                fmi2CompletedIntegratorStep(c, 0, std::ptr::null_mut(), &mut t)
            },
        ];
        for (call, message) in calls.iter().zip(messages) {
            assert_eq!(call(f.c), ERROR, "{message}");
            let got = f.errors();
            assert!(got.starts_with(message), "{got} (expected {message})");
            // Usable again after restoring the state.
            assert_eq!(fmi2SetFMUstate(f.c, state), OK);
        }
        // NULL instance.
        assert_eq!(fmi2EnterEventMode(std::ptr::null_mut()), ERROR);
        assert_eq!(fmi2SetTime(std::ptr::null_mut(), 0.0), ERROR);
        let mut s = state;
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), OK);
    }
}

#[test]
fn co_simulation_functions_are_refused_through_c_on_a_model_exchange_instance() {
    let f = CBall::new(sys::fmi2Type_fmi2ModelExchange);
    // SAFETY: a live instance, valid pointers.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), OK);
        assert_eq!(fmi2DoStep(f.c, 0.0, 0.1, 1), ERROR);
        assert_eq!(
            f.errors(),
            "fmi2DoStep: a Co-Simulation function, not available in a Model Exchange instance"
        );
        assert_eq!(fmi2Reset(f.c), OK);
        assert_eq!(fmi2CancelStep(f.c), ERROR);
        assert_eq!(
            f.errors(),
            "fmi2CancelStep: a Co-Simulation function, not available in a Model Exchange \
             instance"
        );
        assert_eq!(fmi2Reset(f.c), OK);
        let mut b = 0;
        assert_eq!(
            fmi2GetBooleanStatus(f.c, sys::fmi2StatusKind_fmi2Terminated, &mut b),
            ERROR
        );
        assert!(
            f.errors()
                .starts_with("fmi2GetBooleanStatus: a Co-Simulation function")
        );
        let mut st = 0;
        assert_eq!(
            fmi2GetIntegerStatus(f.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut st),
            ERROR
        );
        let mut p: sys::fmi2String = std::ptr::null();
        assert_eq!(
            fmi2GetStringStatus(f.c, sys::fmi2StatusKind_fmi2PendingStatus, &mut p),
            ERROR
        );
    }
    // And the Co-Simulation type of the same binary runs a step.
    let c = CBall::new(sys::fmi2Type_fmi2CoSimulation);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(c.c), OK);
        assert_eq!(fmi2ExitInitializationMode(c.c), OK);
        assert_eq!(fmi2DoStep(c.c, 0.0, 1.0, 1), OK, "{:?}", c.rec.all());
        let mut n = 0;
        assert_eq!(fmi2GetInteger(c.c, &BOUNCES, 1, &mut n), OK);
        assert_eq!(n, 1);
        assert_eq!(fmi2SetTime(c.c, 1.0), ERROR);
    }
}

#[test]
fn a_panic_in_a_model_exchange_function_is_fatal() {
    let f = CBall::new(sys::fmi2Type_fmi2ModelExchange);
    // SAFETY: a live instance, valid pointers.
    unsafe {
        assert_eq!(fmi2SetReal(f.c, &U_D, 1, &666.0), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        let mut dx = [0.0; 2];
        assert_eq!(
            fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 2),
            sys::fmi2Status_fmi2Fatal
        );
        let log = f.rec.take();
        assert!(
            log.iter().any(|r| r.status == sys::fmi2Status_fmi2Fatal
                && r.message
                    .starts_with("fmi2GetDerivatives: panic in the FMU: Ball: u_d = 666")),
            "{log:?}"
        );
        // In fatal only freeing remains: every Model Exchange function is refused.
        let mut x = [0.0; 2];
        let mut info = sys::fmi2EventInfo::default();
        let (mut enter, mut terminate) = (0, 0);
        let statuses = [
            fmi2EnterEventMode(f.c),
            fmi2NewDiscreteStates(f.c, &mut info),
            fmi2EnterContinuousTimeMode(f.c),
            fmi2CompletedIntegratorStep(f.c, 1, &mut enter, &mut terminate),
            fmi2SetTime(f.c, 0.0),
            fmi2SetContinuousStates(f.c, x.as_ptr(), 2),
            fmi2GetDerivatives(f.c, x.as_mut_ptr(), 2),
            fmi2GetEventIndicators(f.c, x.as_mut_ptr(), 1),
            fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 2),
            fmi2GetNominalsOfContinuousStates(f.c, x.as_mut_ptr(), 2),
            fmi2Reset(f.c),
        ];
        assert_eq!(statuses, [ERROR; 11]);
        let errors = f.errors();
        assert_eq!(
            errors.matches("not allowed in state fatal").count(),
            11,
            "{errors}"
        );
    }
}

/// Random call sequences against a model of the Model Exchange state machine written from the
/// standard's table and transitions: after every call the status and the state are the
/// model's, also across FMU state restores (which bring back the state and the time limit).
#[test]
fn random_call_sequences_follow_the_state_machine() {
    use MachineState::{
        ContinuousTimeMode as Cont, Error as Err_, EventMode as Event, InitializationMode as Init,
        Instantiated as Inst, Terminated as Term,
    };
    const OPS: usize = 17;
    // Allowed states of each operation (FMI 2.0, section 3.2.3).
    let allowed = |op: usize, s: MachineState| -> bool {
        let set: &[MachineState] = match op {
            0 => &[Event, Cont],                               // enterEventMode
            1 | 2 => &[Event],   // newDiscreteStates, enterContinuousTimeMode
            3 | 5 => &[Cont],    // completedIntegratorStep, setContinuousStates
            4 => &[Event, Cont], // setTime
            6..=8 => &[Init, Event, Cont, Term, Err_], // derivatives, indicators, states
            9 => &[Inst, Init, Event, Cont, Term, Err_], // nominals
            10 => &[Event, Cont], // terminate
            11 | 12 => &[Inst],  // setupExperiment, enterInitializationMode
            13 => &[Init],       // exitInitializationMode
            14..=16 => &[Inst, Init, Event, Cont, Term, Err_], // reset, get/set FMU state
            _ => unreachable!(),
        };
        set.contains(&s)
    };
    let mut seed: u64 = 0x5eed_ba11;
    let mut rand = move |n: u64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) % n
    };
    let mut calls = 0;
    for _ in 0..300 {
        let mut i = me();
        let mut state = Inst;
        // Time of the last completed step or event, and the current time (s).
        let (mut t_last, mut t_now) = (0.0f64, 0.0f64);
        let mut saved: Vec<(FmuState<BallBoth>, MachineState, f64, f64)> = Vec::new();
        for _ in 0..40 {
            let op = rand(OPS as u64) as usize;
            let ok = allowed(op, state) && (op != 16 || !saved.is_empty());
            let got = match op {
                0 => i.enter_event_mode(),
                1 => status_of(i.new_discrete_states()),
                2 => i.enter_continuous_time_mode(),
                3 => status_of(i.completed_integrator_step(rand(2) == 0)),
                4 => {
                    let t = t_last + rand(1000) as f64 * 1e-3;
                    let s = i.set_time(t);
                    if s == Status::Ok {
                        t_now = t;
                    }
                    s
                }
                5 => i.set_continuous_states(&[rand(100) as f64 * 0.01, -1.0]),
                6 => i.get_derivatives(&mut [0.0; 2]),
                7 => i.get_event_indicators(&mut [0.0]),
                8 => i.get_continuous_states(&mut [0.0; 2]),
                9 => i.get_nominals_of_continuous_states(&mut [0.0; 2]),
                10 => i.terminate(),
                11 => i.setup_experiment(None, 0.0, None),
                12 => i.enter_initialization_mode(),
                13 => i.exit_initialization_mode(),
                14 => i.reset(),
                15 => match i.get_fmu_state() {
                    Ok(s) => {
                        saved.push((s, state, t_last, t_now));
                        Status::Ok
                    }
                    Err(s) => s,
                },
                16 => match saved.get(rand(saved.len().max(1) as u64) as usize) {
                    Some((s, st, tl, tn)) => {
                        let r = i.set_fmu_state(s);
                        if r == Status::Ok {
                            (state, t_last, t_now) = (*st, *tl, *tn);
                        }
                        r
                    }
                    None => continue,
                },
                _ => unreachable!(),
            };
            calls += 1;
            let want = if ok { Status::Ok } else { Status::Error };
            assert_eq!(got, want, "op {op} in {}: {:?}", state.name(), i.take_log());
            if !ok {
                state = Err_;
            } else {
                match op {
                    0 => {
                        state = Event;
                        t_last = t_now;
                    }
                    2 => {
                        state = Cont;
                        t_last = t_now;
                    }
                    3 => t_last = t_now,
                    10 => state = Term,
                    12 => state = Init,
                    13 => {
                        state = Event;
                        t_last = t_now;
                    }
                    14 => (state, t_last, t_now) = (Inst, 0.0, 0.0),
                    _ => {}
                }
            }
            assert_eq!(i.machine_state(), state, "after op {op}");
            assert_eq!(i.time(), t_now, "after op {op}");
            i.take_log();
        }
    }
    assert!(calls > 10_000);
}
