//! The Q-type needle valve's shared library as an importer sees it (checks shared by the rig
//! FMUs, `fmus/common/fmu_checks.rs`).

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use needle_valve_q::table;

// The flow into the inlet line reacts to the inlet line's wave variable; a step with a ramped
// wave repeats exactly from a restored FMU state.
rig_fmu_tests!(table, "inlet.c" = 2e6, "inlet.q", 1e-3);
