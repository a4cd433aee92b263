//! The needle valve's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`), and its Model Exchange
//! through the C API (the suite of `fmus/common/me_checks.rs`); random Co-Simulation call
//! programs through the safe Rust API (`tests/common/reliability/api_ops.rs`) and arbitrary
//! state bytes (`state_bytes_check.rs` there).

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[macro_use]
#[path = "../../common/me_checks.rs"]
mod me_checks;
#[macro_use]
#[allow(dead_code)]
#[path = "../../../tests/common/reliability/api_ops.rs"]
mod api_ops;
#[allow(dead_code)]
#[path = "../../../tests/common/reliability/prng.rs"]
mod prng;
#[macro_use]
#[allow(dead_code)]
#[path = "../../../tests/common/reliability/state_bytes_check.rs"]
mod state_bytes_check;

use needle_valve::fmu::table;

// dq/dp_u is the orifice conductance q / (2 dp); a step with an inlet-pressure ramp repeats
// exactly from a restored FMU state.
rig_fmu_tests!(table, "p_u" = 2e6, "q", 1e-3);

// Model Exchange through the C API (`fmus/common/me_checks.rs`) at these operating points.
me_suite!(
    "turbulent forward flow, half open" => ["p_u" = 2.1e6, "p_d" = 1.1e6, "opening" = 0.5],
    "laminar reverse flow" => ["p_u" = 1.0e6, "p_d" = 1.0005e6, "opening" = 0.3],
);

// Random call programs (`tests/common/reliability/api_ops.rs`), Co-Simulation and Model
// Exchange, and the committed fuzzer cases of both (`tests/cases/`).
sequence_suite!(hybrid_model::Simulation<needle_valve::model::NeedleValve, 0>);
sequence_suite!(model_exchange hybrid_model::Simulation<needle_valve::model::NeedleValve, 0>);
sequence_suite!(regression_cases hybrid_model::Simulation<needle_valve::model::NeedleValve, 0>);

// Arbitrary bytes into fmi2DeSerializeFMUstate of a Co-Simulation instance in the middle of a
// run, in the four framings of `tests/common/reliability/state_bytes_check.rs`.
state_bytes_suite!(
    hybrid_model::Simulation<needle_valve::model::NeedleValve, 0>,
    &[("p_u", 2e6), ("opening", 0.3)],
    &[("p_u", 4e6)],
    2000
);

/// `fmi2GetRealOutputDerivatives` against a 1 us step, through the C ABI.
#[test]
fn output_derivatives_match_a_short_step() {
    use fmu_checks::OutputDerivativePoint as Point;
    let points = [
        Point {
            name: "turbulent forward flow, opening and inlet pressure ramped",
            start: &[("p_u", 2.1e6), ("p_d", 1.1e6), ("opening", 0.5)],
            rates: &[("p_u", 2e8), ("p_d", -5e7), ("opening", 10.0)],
            warmup: (1e-3, 3),
            feedthrough: true,
        },
        Point {
            name: "laminar reverse flow, closing",
            start: &[("p_u", 1.0e6), ("p_d", 1.0005e6), ("opening", 0.3)],
            rates: &[("p_u", 1e5), ("opening", -20.0)],
            warmup: (1e-3, 2),
            feedthrough: true,
        },
    ];
    fmu_checks::output_derivatives_at_points(&SUBJECT, &points, 1e-6, 1e-6);
}
