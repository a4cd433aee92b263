//! Allocation-free integrators for small stiff hybrid ODE systems with a
//! fixed-size state `[f64; N]`, written for an FMI 2.0 Co-Simulation FMU that
//! calls [`Integrator::integrate`] once per communication step.
//!
//! * [`Radau5`]: Radau IIA, 3 stages, order 5 (L-stable, stiffly accurate),
//!   adaptive, simplified Newton with one real and one complex LU, warm start
//!   (step size, Jacobian, LU) across calls, events on the collocation dense
//!   output, quadratures (optionally error controlled,
//!   [`OdeSystem::quadrature_scale`]), quiescent fast path, continuation of
//!   the step in progress across calls.
//! * [`Rk4`]: fixed-step classical Runge-Kutta, the reference method.
//!
//! # Tolerances
//! The user gives `rtol` ([`Settings::rtol`]); the error estimate of a step
//! is measured in the RMS norm with weights
//! `w_i = rtol * (scale_i + max(|y0_i|, |y1_i|))`, so `rtol * scale_i` plays
//! the absolute tolerance, in the unit of `y_i` ([`OdeSystem::scale`]).
//! Finite-difference Jacobian increments are `sqrt(eps) * max(scale_j, |y_j|)`.
//!
//! # Errors and consistency
//! A failing call returns [`SolverError`] and leaves `y`, `quad` and the warm
//! state exactly as on entry (the system's own mode may have been changed by
//! event handlers; the FMU snapshots its model state anyway). Nothing panics
//! on NaN: a NaN rhs at the start of an interval is an error, inside a step
//! it shrinks the step, and repeated failures end in an error.
//!
//! # Example
//! ```
//! use stiff_ode::{Integrator, OdeSystem, Radau5, Settings, MAX_QUAD};
//! struct Decay;
//! impl OdeSystem<1> for Decay {
//!     fn rhs(&mut self, _t: f64, y: &[f64; 1], f: &mut [f64; 1]) { f[0] = -1e4 * y[0]; }
//!     fn scale(&self) -> [f64; 1] { [1.0] }
//! }
//! let mut solver = Radau5::<1>::new(Settings::default());
//! let mut y = [1.0];
//! let mut q = [0.0; MAX_QUAD];
//! solver.integrate(&mut Decay, 0.0, &mut y, &mut q, 1e-3).unwrap();
//! // absolute tolerance is rtol * scale = 1e-6
//! assert!((y[0] - (-10f64).exp()).abs() < 1e-6);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod checks;
mod events;
mod integrator;
pub mod linalg;
mod radau5;
mod radau_coeffs;
mod rk4;
mod system;
mod types;
mod warm;

pub use integrator::{Call, Integrator};
pub use radau5::{Checkpoint, Radau5};
pub use rk4::Rk4;
pub use system::{EventAction, MAX_EVENTS, MAX_KEY, MAX_QUAD, OdeSystem};
pub use types::{Settings, SolverError, Stats, StepReport};
