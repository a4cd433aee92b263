//! Fuzz target 3: the programs of `api_sequence` on a Model Exchange instance of the FMU of
//! the build (`which.rs`): the steps are an importer's (time and states set along the
//! derivatives, completed integrator steps, event iteration at a sign change), arbitrary
//! times, states and array sizes are set, the Co-Simulation functions must be refused, and
//! every property of `tests/common/reliability/api_ops.rs` is checked after every call
//! against the Model Exchange state machine (FMI 2.0 section 3.2.3).
#![no_main]

#[path = "../../tests/common/reliability/api_ops.rs"]
#[allow(dead_code, unused_macros)]
mod api_ops;
#[allow(dead_code)]
mod which;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    api_ops::run_as::<which::Model>(
        fmi2_cs::FmuType::ModelExchange,
        data,
        &api_ops::Limits::fuzzing(),
    );
});
