//! The safe core through its Rust API (no C pointers): what fuzzing and model tests use.

#[path = "support/recorder.rs"]
mod recorder;
#[path = "support/toy.rs"]
mod toy;

use fmi2_cs::{Ctx, Fmi2Model, Instance, LogRecord, MachineState, Status};
use toy::*;

fn instance() -> Instance<Toy> {
    Instance::<Toy>::new_with_memory_log("rust", GUID, None, false).unwrap()
}

#[test]
fn lifecycle_and_memory_log() {
    let mut i = instance();
    assert_eq!(i.machine_state(), MachineState::Instantiated);
    assert_eq!(i.setup_experiment(None, 2.0, Some(3.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::StepComplete);
    assert_eq!(i.set_real(&[U], &[1.0]), Status::Ok);
    assert_eq!(i.do_step(2.0, 0.5, false), Status::Ok);
    assert_eq!(i.time(), 2.5);
    assert_eq!(
        i.get_real_status(fmi2_cs::sys::fmi2StatusKind_fmi2LastSuccessfulTime),
        Ok(2.5)
    );
    let mut y = [0.0];
    assert_eq!(i.get_real(&[Y], &mut y), Status::Ok);
    assert_eq!(y[0], lag(0.0, 2.0, 1.0, 1.0, 0.5));
    assert!(i.take_log().is_empty());

    // Mismatched lengths are an error of the Rust API.
    assert_eq!(i.set_real(&[U, K], &[1.0]), Status::Error);
    let log = i.take_log();
    assert_eq!(
        log,
        [LogRecord {
            status: Status::Error,
            category: "logStatusError".to_owned(),
            message: "fmi2SetReal: 2 value references but 1 values".to_owned(),
        }]
    );
    assert_eq!(i.machine_state(), MachineState::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::Instantiated);
}

#[test]
fn strings_booleans_and_states() {
    let mut i = instance();
    assert_eq!(i.set_string(&[LABEL], &["näme"]), Status::Ok);
    assert_eq!(i.set_boolean(&[STEADY], &[true]), Status::Ok);
    assert_eq!(i.set_real(&[U], &[2.0]), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.get_string(&[LABEL, RESOURCE]), Status::Ok);
    assert_eq!(i.last_strings()[0].to_str().unwrap(), "näme");
    assert_eq!(i.last_strings()[1].to_str().unwrap(), "");
    let mut b = [false];
    assert_eq!(i.get_boolean(&[STEADY], &mut b), Status::Ok);
    assert!(b[0]);
    assert_eq!(i.model().y, 4.0, "steady start y = k*u");

    let saved = i.get_fmu_state().unwrap();
    assert_eq!(saved.time(), 0.0);
    assert_eq!(saved.machine_state(), MachineState::StepComplete);
    let bytes = i.serialize_fmu_state(&saved).unwrap();
    let back = i.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(back.model(), saved.model());
    assert_eq!(
        i.deserialize_fmu_state(&bytes[1..]).err(),
        Some(Status::Error)
    );
    assert_eq!(i.machine_state(), MachineState::Error);
    assert_eq!(i.set_fmu_state(&back), Status::Ok);
    assert_eq!(i.machine_state(), MachineState::StepComplete);
}

#[test]
fn failed_instantiation_returns_the_log() {
    let log = Instance::<Toy>::new_with_memory_log("x", "{wrong}", None, false)
        .err()
        .unwrap();
    assert_eq!(log.len(), 1);
    assert!(log[0].message.contains("{wrong}") && log[0].message.contains(GUID));
    let log = Instance::<Toy>::new_with_memory_log("x", GUID, Some("file:///refuse"), false)
        .err()
        .unwrap();
    assert!(log[0].message.contains("refuses"));
}

#[test]
fn a_model_can_be_tested_with_a_collecting_context() {
    let mut m = Toy::instantiate(None).unwrap();
    let mut records = Vec::new();
    m.exit_initialization(&mut Ctx::collecting(&mut records))
        .unwrap();
    assert_eq!(records.len(), 1);
    assert_eq!(records[0].category, "logToy");
    m.do_step(0.0, 0.1, &mut Ctx::silent()).unwrap();
}
