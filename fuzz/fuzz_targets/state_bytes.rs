//! Fuzz target 2: arbitrary bytes into `fmi2DeSerializeFMUstate` of the FMU that `FUZZ_FMU`
//! names (`which.rs`), framed four ways so that the layer's header and checksum, the model's
//! payload and the integrator's warm-start data are all reached (see
//! `tests/common/reliability/state_bytes_check.rs` for the framings and properties).
#![no_main]

#[path = "../../tests/common/reliability/state_bytes_check.rs"]
#[allow(dead_code, unused_macros)]
mod state_bytes_check;
mod which;

use std::cell::RefCell;
use std::thread::LocalKey;

use fmi2_cs::Fmi2Model;
use libfuzzer_sys::fuzz_target;
use state_bytes_check::Base;
use which::Which;

thread_local! {
    static VALVE: RefCell<Option<Base<which::Valve>>> = const { RefCell::new(None) };
    static PUMP: RefCell<Option<Base<which::Pump>>> = const { RefCell::new(None) };
    static NODE: RefCell<Option<Base<which::Node>>> = const { RefCell::new(None) };
    static NEEDLE: RefCell<Option<Base<which::Needle>>> = const { RefCell::new(None) };
}

/// Checks `data` against the base state of `M`, built on first use.
fn check<M: Fmi2Model>(base: &'static LocalKey<RefCell<Option<Base<M>>>>, data: &[u8]) {
    base.with(|b| {
        let mut b = b.borrow_mut();
        let base = b.get_or_insert_with(|| {
            let (before, after) = which::base_inputs(which::which());
            Base::new(before, after)
        });
        state_bytes_check::check(base, data);
    });
}

fuzz_target!(|data: &[u8]| {
    match which::which() {
        Which::Valve => check(&VALVE, data),
        Which::Pump => check(&PUMP, data),
        Which::Node => check(&NODE, data),
        Which::Needle => check(&NEEDLE, data),
    }
});
