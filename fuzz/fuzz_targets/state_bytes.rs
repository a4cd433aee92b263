//! Fuzz target 2: arbitrary bytes into `fmi2DeSerializeFMUstate` of the FMU of the build
//! (`which.rs`), framed four ways so that the layer's header and checksum, the model's
//! payload and the integrator's warm-start data are all reached (see
//! `tests/common/reliability/state_bytes_check.rs` for the framings and properties).
#![no_main]

#[path = "../../tests/common/reliability/state_bytes_check.rs"]
#[allow(dead_code, unused_macros)]
mod state_bytes_check;
mod which;

use std::cell::RefCell;

use libfuzzer_sys::fuzz_target;
use state_bytes_check::Base;

thread_local! {
    static BASE: RefCell<Base<which::Model>> =
        RefCell::new(Base::new(which::BASE_INPUTS.0, which::BASE_INPUTS.1));
}

fuzz_target!(|data: &[u8]| {
    BASE.with(|b| {
        state_bytes_check::check(&mut b.borrow_mut(), data);
    });
});
