//! The needle valve's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`).

#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use fmu_checks::Subject;
use needle_valve::fmu::table;

const NEEDLE: Subject = Subject {
    package: env!("CARGO_PKG_NAME"),
    manifest_dir: env!("CARGO_MANIFEST_DIR"),
    guid: table::GUID,
    variables: table::VARIABLES,
};

#[test]
fn exports_exactly_the_fmi2_functions() {
    fmu_checks::exports_exactly_the_fmi2_functions(&NEEDLE);
}

#[test]
fn a_wrong_guid_is_refused() {
    fmu_checks::a_wrong_guid_is_refused(&NEEDLE);
}

#[test]
fn every_variable_can_be_read_and_set() {
    fmu_checks::every_variable_can_be_read_and_set(&NEEDLE, 1e-3, 50);
}

#[test]
fn conductance_and_fmu_state() {
    // dq/dp_u is the orifice conductance q / (2 dp); a step with an inlet-pressure ramp
    // repeats exactly from a restored FMU state.
    fmu_checks::derivatives_and_states_through_the_c_abi(&NEEDLE, "p_u", 2e6, "q", 1e-3);
}
