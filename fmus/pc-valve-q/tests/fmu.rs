//! The Q-type the flow control valve's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`).

#[macro_use]
#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use pc_valve_q::table;

// At the start the inlet is a pressure source (inlet.Zc = 0), so the inlet pressure follows the
// wave variable one to one (the flow would not: the steady states the finite difference
// compares are pressure compensated); a step with a ramped wave repeats exactly from a
// restored FMU state.
rig_fmu_tests!(table, "inlet.c" = 10e6, "p_u", 1e-3);
