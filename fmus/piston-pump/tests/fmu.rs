//! The packed pump's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`), and its Model Exchange
//! through the C API (the suite of `fmus/common/me_checks.rs`).

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;
#[macro_use]
#[path = "../../common/me_checks.rs"]
mod me_checks;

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
