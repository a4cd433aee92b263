//! The node's shared library as an importer sees it (checks shared by the rig FMUs,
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

use accumulator::fmu::table;

// The stored volume has no direct feedthrough from the inflow (derivative 0 = finite
// difference 0); a step with a ramped inflow repeats exactly from a restored FMU state.
rig_fmu_tests!(table, "q_in" = 1e-4, "vol_stored", 1e-3);

// Model Exchange through the C API (`fmus/common/me_checks.rs`) at these operating points.
me_suite!(
    "gas compressed, flows in and out" =>
        ["init.p" = 5e6, "q_in" = 2e-4, "q_out1" = 1e-4, "q_out2" = 0.5e-4, "dq_dp" = 1e-11],
    "below the precharge pressure" =>
        ["init.p" = 0.5e6, "q_in" = 1e-4, "q_out1" = 0.2e-4, "q_out2" = 0.1e-4, "dq_dp" = 1e-11],
);

// Random call programs (`tests/common/reliability/api_ops.rs`), Co-Simulation and Model
// Exchange, and the committed fuzzer cases of both (`tests/cases/`).
sequence_suite!(hybrid_model::Simulation<accumulator::model::Node, 1>);
sequence_suite!(model_exchange hybrid_model::Simulation<accumulator::model::Node, 1>);
sequence_suite!(regression_cases hybrid_model::Simulation<accumulator::model::Node, 1>);

// Arbitrary bytes into fmi2DeSerializeFMUstate of a Co-Simulation instance in the middle of a
// run, in the four framings of `tests/common/reliability/state_bytes_check.rs`.
state_bytes_suite!(
    hybrid_model::Simulation<accumulator::model::Node, 1>,
    &[("q_in", 2e-4), ("q_out1", 1e-4)],
    &[("q_in", 3e-4)],
    2000
);

/// `fmi2GetRealOutputDerivatives` against a 1 us step, through the C ABI (no output feeds
/// through from an input: the derivatives follow the stored volume and the quadrature).
/// `dq_dp` stays 0: its linearisation point is the start of each step, so the derivative at a
/// communication point is the one of the step before, not of the step that follows.
#[test]
fn output_derivatives_match_a_short_step() {
    use fmu_checks::OutputDerivativePoint as Point;
    let points = [
        Point {
            name: "gas compressed, flows in and out",
            start: &[
                ("init.p", 5e6),
                ("q_in", 2e-4),
                ("q_out1", 1e-4),
                ("q_out2", 0.5e-4),
            ],
            rates: &[("q_in", -2e-2), ("q_out1", 1e-2)],
            warmup: (1e-3, 3),
            feedthrough: false,
        },
        Point {
            name: "below the precharge pressure",
            start: &[
                ("init.p", 0.5e6),
                ("q_in", 1e-4),
                ("q_out1", 0.2e-4),
                ("q_out2", 0.1e-4),
            ],
            rates: &[("q_out2", 1e-2)],
            warmup: (1e-3, 2),
            feedthrough: false,
        },
    ];
    fmu_checks::output_derivatives_at_points(&SUBJECT, &points, 1e-6, 1e-6);
}

/// A time derivative that overflows (an inflow of 1e300 m^3/s times `dp/dS`) is `fmi2Error`
/// with a message naming the function, the output and the value, not infinity with `fmi2OK`.
#[test]
fn an_overflowing_output_derivative_is_refused() {
    let fmu = SUBJECT.load();
    let inst = fmu_checks::Instance::new(&fmu, SUBJECT.guid).expect("instantiates");
    inst.enter_initialization();
    let vr = |name: &str| {
        SUBJECT
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .vr
    };
    assert_eq!(inst.set_real(vr("q_in"), 1e300), fmu_checks::OK);
    inst.exit_initialization();
    let (p, mut d) = (vr("p"), f64::NAN);
    // SAFETY: a live instance, one value each.
    let st = unsafe { (fmu.fmi2GetRealOutputDerivatives)(inst.c, &p, 1, &1, &mut d) };
    assert_eq!(st, fmi2_cs::sys::fmi2Status_fmi2Error, "d = {d}");
    assert!(
        inst.rec.has(&[
            "fmi2GetRealOutputDerivatives",
            "p (order 1)",
            "evaluates to inf"
        ]),
        "{:?}",
        inst.rec.all()
    );
}
