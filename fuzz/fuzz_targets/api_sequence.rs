//! Fuzz target 1: random sequences of API calls with random values through the safe Rust API
//! `fmi2_cs::Instance<M>` of the FMU of the build (`which.rs`), Co-Simulation, with every
//! property of `tests/common/reliability/api_ops.rs` checked after every call (a violated
//! property panics, which libFuzzer reports as a crash). `api_sequence_me.rs` runs the same
//! programs in Model Exchange.
#![no_main]

#[path = "../../tests/common/reliability/api_ops.rs"]
#[allow(dead_code, unused_macros)]
mod api_ops;
#[allow(dead_code)]
mod which;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    api_ops::run::<which::Model>(data, &api_ops::Limits::fuzzing());
});
