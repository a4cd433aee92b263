//! Seeded property-based API sequences through the safe Rust API (`Instance<ValveFmu>`):
//! random programs for the interpreter of `tests/common/reliability/api_ops.rs`, whose module
//! documentation lists the nine properties checked after every call (no panic, no fmi2Fatal,
//! the FMI state machine, refusals of invalid arguments that change nothing, explained
//! statuses, finite values, bit-exact replays from restored states, state-byte round trips,
//! bounded time per call). Also replays every committed fuzzer case of
//! `tests/cases/api_sequence/` (Co-Simulation) and `tests/cases/api_sequence_me/` (Model
//! Exchange).
//!
//! Fast by default (about 2 s in a release build). Long mode: `FMU_SEQUENCES=<programs>`
//! (and `FMU_SEQUENCES_SEED=<first seed>`); scripts/reliability runs 200 000.

mod common;
#[macro_use]
#[path = "common/reliability/mod.rs"]
mod reliability;

use std::time::Duration;

use pc_flow_control_valve::ValveFmu;
use reliability::api_ops::{self, Depth, Limits};
use reliability::prng;

// Random programs keep every property; the run reaches every reachable state and exercises
// steps, discards, replays and state bytes.
sequence_suite!(
    ValveFmu,
    Depth {
        steps_ok: 10_000,
        steps_discarded: 20,
        replays: 1_000,
        round_trips: 1_000,
    }
);
sequence_suite!(model_exchange ValveFmu);

sequence_suite!(regression_cases ValveFmu);

/// The checks are live: with a zero time budget per call, the first call is reported with the
/// property and the call history.
#[test]
fn the_interpreter_reports_violations() {
    let strict = Limits {
        per_call: Duration::ZERO,
        ..Limits::default()
    };
    let r = std::panic::catch_unwind(|| api_ops::run::<ValveFmu>(&prng::program(1), &strict));
    let message = r
        .err()
        .and_then(|e| e.downcast_ref::<String>().cloned())
        .expect("a zero time budget must be reported");
    assert!(
        message.contains("property violated: the call took"),
        "{message}"
    );
    assert!(message.contains("calls (oldest first"), "{message}");
}
