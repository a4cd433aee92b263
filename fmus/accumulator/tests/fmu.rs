//! The node's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`), and its Model Exchange
//! through the C API (the suite of `fmus/common/me_checks.rs`).

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[macro_use]
#[path = "../../common/me_checks.rs"]
mod me_checks;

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
