//! Fuzz target 2: arbitrary bytes into `fmi2DeSerializeFMUstate`, framed four ways so that
//! the layer's header and checksum, the model's payload and the integrator's warm-start data
//! are all reached (see `tests/common/reliability/state_bytes_check.rs` for the framings and properties).
#![no_main]

#[path = "../../tests/common/reliability/state_bytes_check.rs"]
#[allow(dead_code)]
mod state_bytes_check;

use std::cell::RefCell;

use libfuzzer_sys::fuzz_target;

thread_local! {
    static BASE: RefCell<state_bytes_check::Base<pc_flow_control_valve::ValveFmu>> =
        RefCell::new(state_bytes_check::Base::new(&[("p_u", 2.1e6)], &[("p_u", 14.1e6)]));
}

fuzz_target!(|data: &[u8]| {
    BASE.with(|b| {
        state_bytes_check::check(&mut b.borrow_mut(), data);
    });
});
