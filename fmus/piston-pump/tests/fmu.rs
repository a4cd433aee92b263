//! The packed pump's shared library as an importer sees it (checks shared by the rig FMUs,
//! `fmus/common/fmu_checks.rs`).

#[path = "../../common/fmu_checks.rs"]
mod fmu_checks;

use fmu_checks::Subject;
use piston_pump::fmu::table;

const PUMP: Subject = Subject {
    package: env!("CARGO_PKG_NAME"),
    manifest_dir: env!("CARGO_MANIFEST_DIR"),
    guid: table::GUID,
    variables: table::VARIABLES,
};

#[test]
fn exports_exactly_the_fmi2_functions() {
    fmu_checks::exports_exactly_the_fmi2_functions(&PUMP);
}

#[test]
fn a_wrong_guid_is_refused() {
    fmu_checks::a_wrong_guid_is_refused(&PUMP);
}

#[test]
fn every_variable_can_be_read_and_set() {
    fmu_checks::every_variable_can_be_read_and_set(&PUMP, 1e-3, 50);
}

#[test]
fn leakage_derivative_and_fmu_state() {
    // dq/dp is minus the leakage coefficient; the delivered flow after a step with a
    // pressure ramp repeats exactly from a restored FMU state.
    fmu_checks::derivatives_and_states_through_the_c_abi(&PUMP, "p", 1.4e7, "q", 1e-3);
}
