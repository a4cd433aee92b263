//! The valve's Model Exchange through its C API (checks shared by every FMU,
//! `fmus/common/me_checks.rs`), at operating points that reach its modes: regulating at a
//! high and a low inlet pressure, resting on the left stop below the spring setting, pushed
//! against the right stop, stuck by Coulomb friction, the printed Eq. 9 and Eq. 14, chamber
//! cavitation enabled, and water properties from the temperature.

mod common;
#[path = "../fmus/common/me_checks.rs"]
mod me_checks;

use me_checks::{Point, Start, Subject};

fn subject() -> Subject<'static> {
    let (fmu, md) = me_checks::load(&common::library_path(), env!("CARGO_MANIFEST_DIR"));
    let p = |label, starts: &[(&'static str, Start)]| Point {
        label,
        starts: starts.to_vec(),
    };
    let pu = |x: f64| ("p_u", Start::Real(x));
    Subject {
        fmu,
        md,
        points: vec![
            p("regulating at 14 MPa", &[pu(14.1e6)]),
            p(
                "regulating at 2 MPa",
                &[pu(2.1e6), ("p_d", Start::Real(0.3e6))],
            ),
            p("on the left stop", &[pu(0.4e6)]),
            p("on the right stop", &[pu(40e6)]),
            p(
                "stuck by friction",
                &[pu(8e6), ("pc.F_c", Start::Real(5.0))],
            ),
            p(
                "printed Eq. 9 and Eq. 14",
                &[
                    pu(8e6),
                    ("model.eq9_literal", Start::Boolean(true)),
                    ("model.eq14_literal", Start::Boolean(true)),
                ],
            ),
            p(
                "outlet below the vapour pressure, chamber cavitation",
                &[
                    pu(2.1e6),
                    ("p_d", Start::Real(1000.0)),
                    ("model.chamber_cavitation", Start::Boolean(true)),
                ],
            ),
            p(
                "chamber cavitation, water from the temperature",
                &[
                    pu(8e6),
                    ("model.chamber_cavitation", Start::Boolean(true)),
                    ("fluid.properties", Start::Integer(1)),
                ],
            ),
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
    me_checks::random_call_sequences_follow_the_state_machine(&subject(), 300);
}

#[test]
fn initialization_mode_gives_the_initial_values() {
    me_checks::initialization_mode_gives_the_initial_values(&subject());
}
