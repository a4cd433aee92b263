//! The Q-type the accumulator node's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`).

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use accumulator_q::table;

// The flow into the pump's line falls as that line's wave variable rises; a step with a ramped
// wave repeats exactly from a restored FMU state.
rig_fmu_tests!(table, "pump.c" = 2e6, "pump.q", 1e-3);
