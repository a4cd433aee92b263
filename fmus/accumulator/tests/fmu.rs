//! The node's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`).

#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use accumulator::fmu::table;
use fmu_checks::Subject;

const NODE: Subject = Subject {
    package: env!("CARGO_PKG_NAME"),
    manifest_dir: env!("CARGO_MANIFEST_DIR"),
    guid: table::GUID,
    variables: table::VARIABLES,
};

#[test]
fn exports_exactly_the_fmi2_functions() {
    fmu_checks::exports_exactly_the_fmi2_functions(&NODE);
}

#[test]
fn a_wrong_guid_is_refused() {
    fmu_checks::a_wrong_guid_is_refused(&NODE);
}

#[test]
fn every_variable_can_be_read_and_set() {
    fmu_checks::every_variable_can_be_read_and_set(&NODE, 1e-3, 50);
}

#[test]
fn stored_volume_and_fmu_state() {
    // The stored volume has no direct feedthrough from the inflow (derivative 0 = finite
    // difference 0); a step with a ramped inflow repeats exactly from a restored FMU state.
    fmu_checks::derivatives_and_states_through_the_c_abi(&NODE, "q_in", 1e-4, "vol_stored", 1e-3);
}
