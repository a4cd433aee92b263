//! Fuzz target 1: random sequences of API calls with random values through the safe Rust API
//! `fmi2_cs::Instance<M>` of the FMU of the build (`which.rs`), with every property of
//! `tests/common/reliability/api_ops.rs` checked after every call (a violated property
//! panics, which libFuzzer reports as a crash).
#![no_main]

#[path = "../../tests/common/reliability/api_ops.rs"]
#[allow(dead_code, unused_macros)]
mod api_ops;
#[allow(dead_code)]
mod which;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let limits = api_ops::Limits {
        per_call: std::time::Duration::from_secs(2),
        ..api_ops::Limits::default()
    };
    api_ops::run::<which::Model>(data, &limits);
});
