//! The valve model: parameters, equations (paper Eq. 1-14), outputs and steady state.
//! Pure Rust: no `unsafe`, no FFI.

pub mod contact;
pub mod equations;
pub mod fluid;
pub mod geometry;
pub mod jacobian;
pub mod roots;
pub mod scenario;
pub mod steady;
pub mod valve;
pub mod variables;

pub use equations::{InputValues, Mode};
pub use steady::{Branch, SteadyState, steady_state};
pub use valve::{SimError, Valve};
pub use variables::{Outputs, Parameters, Variables};
