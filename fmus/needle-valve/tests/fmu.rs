//! The needle valve's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`), and its Model Exchange
//! through the C API (the suite of `fmus/common/me_checks.rs`).

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[macro_use]
#[path = "../../common/me_checks.rs"]
mod me_checks;

use needle_valve::fmu::table;

// dq/dp_u is the orifice conductance q / (2 dp); a step with an inlet-pressure ramp repeats
// exactly from a restored FMU state.
rig_fmu_tests!(table, "p_u" = 2e6, "q", 1e-3);

// Model Exchange through the C API (`fmus/common/me_checks.rs`) at these operating points.
me_suite!(
    "turbulent forward flow, half open" => ["p_u" = 2.1e6, "p_d" = 1.1e6, "opening" = 0.5],
    "laminar reverse flow" => ["p_u" = 1.0e6, "p_d" = 1.0005e6, "opening" = 0.3],
);
