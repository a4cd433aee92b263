//! The packed pump's shared library as an importer sees it (checks shared by the rig FMUs,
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

use piston_pump::fmu::table;

// dq/dp is minus the leakage coefficient; the delivered flow after a step with a pressure
// ramp repeats exactly from a restored FMU state.
rig_fmu_tests!(table, "p" = 1.4e7, "q", 1e-3);

// Model Exchange through the C API (`fmus/common/me_checks.rs`) at these operating points.
me_suite!(
    "delivering below the relief setting" => ["p" = 14e6],
    "relief valve open" => ["p" = 22.5e6],
    "no relief valve, at a shaft angle" => ["p" = 22.5e6, "relief.on" = false, "init.theta" = 0.7],
);

// Random call programs (`tests/common/reliability/api_ops.rs`), Co-Simulation and Model
// Exchange, and the committed fuzzer cases of both (`tests/cases/`).
sequence_suite!(hybrid_model::Simulation<piston_pump::model::Pump, 1>);
sequence_suite!(model_exchange hybrid_model::Simulation<piston_pump::model::Pump, 1>);
sequence_suite!(regression_cases hybrid_model::Simulation<piston_pump::model::Pump, 1>);

// Arbitrary bytes into fmi2DeSerializeFMUstate of a Co-Simulation instance in the middle of a
// run, in the four framings of `tests/common/reliability/state_bytes_check.rs`.
state_bytes_suite!(
    hybrid_model::Simulation<piston_pump::model::Pump, 1>,
    &[("p", 10e6)],
    &[("p", 12e6)],
    2000
);

/// `fmi2GetRealOutputDerivatives` against a 1 us step, through the C ABI.
#[test]
fn output_derivatives_match_a_short_step() {
    use fmu_checks::OutputDerivativePoint as Point;
    let points = [
        Point {
            name: "delivering below the relief setting, pressure and speed ramped",
            start: &[("p", 14e6), ("n", 120.0)],
            rates: &[("p", 1e9), ("n", 1e4)],
            warmup: (1e-3, 3),
            feedthrough: true,
        },
        Point {
            name: "relief valve open, pressure falling",
            start: &[("p", 23e6)],
            rates: &[("p", -1e8), ("n", -2e3)],
            warmup: (1e-3, 4),
            feedthrough: true,
        },
    ];
    fmu_checks::output_derivatives_at_points(&SUBJECT, &points, 1e-6, 1e-6);
}
