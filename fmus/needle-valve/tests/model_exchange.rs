//! The needle valve's Model Exchange through its C API (checks shared by every FMU,
//! `fmus/common/me_checks.rs`).

#[allow(unused_macros)]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[path = "../../common/me_checks.rs"]
mod me_checks;

use me_checks::{Point, Start, Subject};
use needle_valve::fmu::table;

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
                label: "turbulent forward flow, half open",
                starts: vec![
                    ("p_u", Start::Real(2.1e6)),
                    ("p_d", Start::Real(1.1e6)),
                    ("opening", Start::Real(0.5)),
                ],
            },
            Point {
                label: "laminar reverse flow",
                starts: vec![
                    ("p_u", Start::Real(1.0e6)),
                    ("p_d", Start::Real(1.0005e6)),
                    ("opening", Start::Real(0.3)),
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
