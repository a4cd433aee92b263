//! The piston pump's Model Exchange through its C API (checks shared by every FMU,
//! `fmus/common/me_checks.rs`).

#[allow(unused_macros)]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[path = "../../common/me_checks.rs"]
mod me_checks;

use me_checks::{Point, Start, Subject};
use piston_pump::fmu::table;

fn subject() -> Subject<'static> {
    let library = fmu_checks::Subject {
        package: env!("CARGO_PKG_NAME"),
        manifest_dir: env!("CARGO_MANIFEST_DIR"),
        guid: table::GUID,
        variables: table::VARIABLES,
    }
    .library();
    let (fmu, md) = me_checks::load(&library, env!("CARGO_MANIFEST_DIR"));
    Subject {
        fmu,
        md,
        points: vec![
            Point {
                label: "delivering below the relief setting",
                starts: vec![("p", Start::Real(14e6))],
            },
            Point {
                label: "relief valve open",
                starts: vec![("p", Start::Real(22.5e6))],
            },
            Point {
                label: "no relief valve, at a shaft angle",
                starts: vec![
                    ("p", Start::Real(22.5e6)),
                    ("relief.on", Start::Boolean(false)),
                    ("init.theta", Start::Real(0.7)),
                ],
            },
        ],
    }
}

#[test]
fn declared_structure_covers_the_detected_sparsity() {
    me_checks::declared_structure_covers_the_detected_sparsity(&subject());
}

#[test]
fn directional_derivatives_match_central_differences() {
    me_checks::directional_derivatives_match_central_differences(&subject());
}

#[test]
fn serialized_states_round_trip_in_continuous_time_mode() {
    me_checks::serialized_states_round_trip_in_continuous_time_mode(&subject());
}

#[test]
fn bad_calls_are_refused_and_the_instance_recovers() {
    me_checks::bad_calls_are_refused_and_the_instance_recovers(&subject());
}

#[test]
fn random_call_sequences_follow_the_state_machine() {
    me_checks::random_call_sequences_follow_the_state_machine(&subject(), 1000);
}

#[test]
fn initialization_mode_gives_the_initial_values() {
    me_checks::initialization_mode_gives_the_initial_values(&subject());
}

#[test]
fn corrupted_state_bytes_are_refused_or_restored_sanely() {
    me_checks::corrupted_state_bytes_are_refused_or_restored_sanely(&subject(), 2000);
}
