//! The Q-type the piston pump's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`).

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use piston_pump_q::table;

// The delivery into the line falls with the line's wave variable (leakage); a step with a ramped
// wave repeats exactly from a restored FMU state.
rig_fmu_tests!(table, "outlet.c" = 10e6, "outlet.q", 1e-3);
