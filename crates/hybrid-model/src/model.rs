//! The model interface: what every FMU of the workspace implements once, and what both Model
//! Exchange (the importer integrates) and Co-Simulation (the [`Simulation`](crate::Simulation)
//! integrates) are built on.
//!
//! The split follows the FMI 2.0 Model Exchange view of a hybrid ODE:
//!
//! * **continuous states** `y` (`N` of them, fed back into the derivatives) and
//!   **quadratures** `q` (integrals that do not feed back, such as volumes from flows), owned
//!   by the caller, not by the model, and handed to every method;
//! * **inputs** `u`: the model's continuous Real inputs, passed explicitly so that derivatives
//!   along them are available;
//! * **derivatives** and **outputs** at a point `(t, u, y, q)` in the current mode;
//! * **event indicators** whose sign changes mark mode switches, and a **discrete update**
//!   that settles the model's discrete mode for the current point (idempotent: called again
//!   at the same point it changes nothing);
//! * parameters, inputs and the other variables addressed by value reference, as in
//!   `modelDescription.xml`.

use std::fmt::Debug;

use serde::Serialize;
use serde::de::DeserializeOwned;

pub use crate::variables::{Description, StateVar};

pub use stiff_ode::MAX_QUAD;

/// Most continuous Real inputs a model may have.
pub const MAX_INPUTS: usize = 8;

/// The point at which the equations are evaluated: time (s), inputs, states, quadratures.
#[derive(Debug, Clone, Copy)]
pub struct At<'a, const N: usize> {
    /// Time, s.
    pub t: f64,
    /// The continuous inputs, in the order of [`HybridModel::INPUTS`].
    pub u: &'a [f64],
    /// The continuous states.
    pub y: &'a [f64; N],
    /// The quadratures (`HybridModel::N_QUAD` of them; empty where the caller has none at
    /// hand, e.g. inside the integrator).
    pub quad: &'a [f64],
}

/// Partial derivatives of [`HybridModel::derivatives`] at one point in the current mode, in
/// the units of each derivative per unit of the state or input: rows are the state
/// derivatives and the quadrature integrands, columns the states and the continuous inputs
/// (in the order of [`HybridModel::INPUTS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobian<const N: usize> {
    /// `dy_dy[i][j] = d (dy_i/dt) / d y_j`.
    pub dy_dy: [[f64; N]; N],
    /// `dy_du[i][k] = d (dy_i/dt) / d u_k`.
    pub dy_du: [[f64; MAX_INPUTS]; N],
    /// `dq_dy[k][j] = d dq_k / d y_j` (quadrature integrand `k`).
    pub dq_dy: [[f64; N]; MAX_QUAD],
    /// `dq_du[k][l] = d dq_k / d u_l`.
    pub dq_du: [[f64; MAX_INPUTS]; MAX_QUAD],
}

impl<const N: usize> Default for Jacobian<N> {
    fn default() -> Self {
        Jacobian {
            dy_dy: [[0.0; N]; N],
            dy_du: [[0.0; MAX_INPUTS]; N],
            dq_dy: [[0.0; N]; MAX_QUAD],
            dq_du: [[0.0; MAX_INPUTS]; MAX_QUAD],
        }
    }
}

/// Partial derivatives of one Real output at one point in the current mode, in the output's
/// unit per unit of the state, quadrature or input: by the `N` states (`dy`), the quadratures
/// (`dq`, [`HybridModel::N_QUAD`] used) and the continuous inputs (`du`, in the order of
/// [`HybridModel::INPUTS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputPartials<const N: usize> {
    /// By the states.
    pub dy: [f64; N],
    /// By the quadratures.
    pub dq: [f64; MAX_QUAD],
    /// By the inputs.
    pub du: [f64; MAX_INPUTS],
}

impl<const N: usize> Default for OutputPartials<N> {
    fn default() -> Self {
        OutputPartials {
            dy: [0.0; N],
            dq: [0.0; MAX_QUAD],
            du: [0.0; MAX_INPUTS],
        }
    }
}

/// The integrator that Co-Simulation uses for a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolverChoice {
    /// Adaptive Radau IIA (order 5) with events, from `stiff-ode`.
    Radau {
        /// Relative tolerance.
        rtol: f64,
        /// Keep the Jacobian while Newton contracts at least this well
        /// ([`stiff_ode::Settings::jac_reuse_theta`]).
        jac_reuse_theta: f64,
        /// Never skip an interval as quiescent (every net flow must reach the states).
        always_step: bool,
    },
    /// Fixed-step classical Runge-Kutta.
    Rk4 {
        /// Step, s.
        h_s: f64,
        /// Relative tolerance (for the event-time accuracy only).
        rtol: f64,
    },
}

/// A failure of a model call, with the message the layer logs.
pub type ModelResult<T> = Result<T, String>;

/// A model behind the FMI layer and the co-simulation driver.
///
/// The caller owns time, states and quadratures; the model owns its parameters, the input
/// values as set, its discrete mode and whatever it derives from the parameters. `Clone`
/// makes FMU states; `Serialize`/`Deserialize` make serialized FMU states (the layer
/// refuses payloads that do not re-serialize to the same bytes, so unknown fields are
/// refused for every model). All methods must be free of panics for any finite input.
pub trait HybridModel<const N: usize>:
    Clone + Send + Serialize + DeserializeOwned + 'static
{
    /// The model-description facts (generated).
    const DESCRIPTION: &'static Description;
    /// Value references of the continuous Real inputs, in the order of [`At::u`]. Co-
    /// Simulation moves them along their derivatives (`fmi2SetRealInputDerivatives`).
    const INPUTS: &'static [u32];
    /// Number of quadratures (`<= MAX_QUAD`), exposed to Model Exchange as the continuous
    /// states after the `N` others.
    const N_QUAD: usize = 0;
    /// The discrete mode, for the event log and for telling whether two instants are in the
    /// same mode.
    type Mode: Copy + PartialEq + Debug + Send + 'static;

    /// A model with every variable at its start value, not yet initialized.
    fn new() -> Self;

    /// The Real variable `vr` (parameter, input, or output as last computed by
    /// [`outputs`](Self::outputs) through the layer); `None` if the model stores no such
    /// Real (states and derivatives are the caller's).
    fn get_real(&self, vr: u32) -> Option<f64>;
    /// Sets the Real variable `vr` (checked by the layer to be settable now, finite and in
    /// range). An `Err` explains why the value is refused.
    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()>;
    /// The continuous inputs ([`INPUTS`](Self::INPUTS), in that order) into `u`: what
    /// [`get_real`](Self::get_real) returns for them. A model that holds them together may copy
    /// them instead of looking each up (the layer reads them at every step).
    fn inputs(&self, u: &mut [f64]) {
        for (x, &vr) in u.iter_mut().zip(Self::INPUTS) {
            *x = self.get_real(vr).unwrap_or(f64::NAN);
        }
    }
    /// The Integer variable `vr`.
    fn get_integer(&self, _vr: u32) -> Option<i32> {
        None
    }
    /// Sets the Integer variable `vr`.
    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult<()> {
        Err(format!(
            "no settable Integer with value reference {vr} (value {value})"
        ))
    }
    /// The Boolean variable `vr`.
    fn get_boolean(&self, _vr: u32) -> Option<bool> {
        None
    }
    /// Sets the Boolean variable `vr`.
    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult<()> {
        Err(format!(
            "no settable Boolean with value reference {vr} (value {value})"
        ))
    }
    /// Takes the importer's tolerance (`fmi2SetupExperiment`); the default ignores it.
    fn set_tolerance(&mut self, _rtol: f64) -> ModelResult<()> {
        Ok(())
    }

    /// Checks the parameters, derives what the equations need, sets the discrete mode and
    /// returns the initial states for the inputs `u` at `t0_s` (quadratures start at zero).
    fn initialize(&mut self, t0_s: f64, u: &[f64]) -> ModelResult<[f64; N]>;

    /// After deserialization: rebuilds what is derived from the parameters and checks that
    /// the restored data is consistent. The default accepts.
    fn restored(&mut self) -> ModelResult<()> {
        Ok(())
    }

    /// Nominal magnitude of each state (> 0, the state's unit): error weights of the
    /// integrators and `fmi2GetNominalsOfContinuousStates`.
    fn nominals(&self) -> [f64; N];
    /// Nominal magnitude of each quadrature (> 0).
    fn quadrature_nominals(&self) -> [f64; MAX_QUAD] {
        [1.0; MAX_QUAD]
    }
    /// Whether Radau keeps the quadratures under error control (with
    /// [`quadrature_nominals`](Self::quadrature_nominals) as their scale).
    fn quadrature_error_control(&self) -> bool {
        false
    }

    /// Time derivatives of the states (`dy`) and the quadrature integrands (`dq`, `N_QUAD`
    /// long) at `at`, in the current mode.
    fn derivatives(&self, at: &At<'_, N>, dy: &mut [f64; N], dq: &mut [f64]);

    /// Analytic partial derivatives of [`derivatives`](Self::derivatives) at `at` in the
    /// current mode, written into `jac` (which starts at zero). Returns `false` (the default)
    /// to leave them to finite differences. Co-Simulation's Radau uses them as its Jacobian,
    /// and `fmi2GetDirectionalDerivative` for state derivatives by states and inputs.
    fn jacobian(&self, _at: &At<'_, N>, _jac: &mut Jacobian<N>) -> bool {
        false
    }

    /// Analytic partial derivatives of the Real outputs of [`outputs`](Self::outputs) at `at`
    /// in the current mode, one row per output through `emit(vr, row)` (outputs that are a
    /// state or a quadrature need none). Returns `false` (the default) to leave them to finite
    /// differences. `fmi2GetDirectionalDerivative` of outputs by states and inputs uses them,
    /// and `fmi2GetRealOutputDerivatives` (the chain rule along the state and input
    /// derivatives, unless [`explicit_time`](Self::explicit_time)).
    fn output_jacobian(
        &self,
        _at: &At<'_, N>,
        _emit: &mut impl FnMut(u32, &OutputPartials<N>),
    ) -> bool {
        false
    }

    /// Whether the derivatives or the outputs depend on time other than through the inputs and
    /// states (then output derivatives are central differences along time).
    fn explicit_time(&self) -> bool {
        false
    }

    /// Event indicators at `at` (`DESCRIPTION.event_indicators` of them): a sign change
    /// marks a mode switch that [`update`](Self::update) performs.
    fn event_indicators(&self, _at: &At<'_, N>, _z: &mut [f64]) {}

    /// The discrete update at an event at `(t, u, y)`: `fired[i]` says that event indicator
    /// `i` crossed zero (all false at a step event, a time event, or after inputs jumped).
    /// Settles the mode and may change the states (an impact). Returns whether it changed
    /// a continuous state.
    fn update(
        &mut self,
        _t_s: f64,
        _u: &[f64],
        _y: &mut [f64; N],
        _fired: &[bool],
    ) -> ModelResult<bool> {
        Ok(false)
    }

    /// The next time event after `t_s`, if any.
    fn next_time_event(&self, _t_s: f64) -> Option<f64> {
        None
    }

    /// The current discrete mode.
    fn mode(&self) -> Self::Mode;
    /// A number that differs between any two modes (for the integrator's continuation key).
    fn mode_code(&self) -> f64 {
        0.0
    }

    /// Every computed variable (outputs, and locals or calculated parameters the model
    /// computes) at `at`, as `(value reference, value)` pairs through `emit`.
    fn outputs(&self, at: &At<'_, N>, emit: &mut impl FnMut(u32, f64));

    /// The integrator Co-Simulation uses (read at initialization).
    fn solver(&self) -> SolverChoice;

    /// Copies into `undo` (a model of this type that the caller keeps) what a
    /// Co-Simulation step may change in this one, for the rollback of a step that fails:
    /// by default the whole model. A model whose steps change only a few fields (its
    /// discrete mode, its inputs, the bookkeeping of its switches) copies just those; its
    /// tests must show that a failed step leaves it exactly as before.
    fn save_step_undo(&self, undo: &mut Self) {
        undo.clone_from(self);
    }

    /// Puts back what [`save_step_undo`](Self::save_step_undo) copied into `undo`.
    fn restore_step_undo(&mut self, undo: &Self) {
        self.clone_from(undo);
    }

    /// Called by Co-Simulation before each communication step of `h_s` from `at` (e.g. to
    /// refuse a step longer than the model allows, or to sample inputs). An `Err` discards
    /// the step.
    fn begin_step(&mut self, _at: &At<'_, N>, _h_s: f64) -> ModelResult<()> {
        Ok(())
    }

    /// Checks a state reached by the integrator (e.g. a pressure below zero absolute); an
    /// `Err` makes Co-Simulation discard the step.
    fn check(&self, _at: &At<'_, N>) -> ModelResult<()> {
        Ok(())
    }
}

/// The variable methods of [`HybridModel`] (`get_real`, `set_real` and the Integer and Boolean
/// pairs) for a model whose parameters and inputs live in one field with the accessors that
/// `fmi2-build` generates (`get_real(vr) -> Option<f64>`, `set_real(vr, value) -> bool`, and
/// likewise for Integer and Boolean). Invoke it inside `impl HybridModel<N> for Model`, e.g.
/// `hybrid_model::delegate_variables!(vars);`; a model whose setters do more writes its own.
#[macro_export]
macro_rules! delegate_variables {
    ($field:ident) => {
        $crate::delegate_variables!(@pair $field, get_real, set_real, f64, "Real");
        $crate::delegate_variables!(@pair $field, get_integer, set_integer, i32, "Integer");
        $crate::delegate_variables!(@pair $field, get_boolean, set_boolean, bool, "Boolean");
    };
    (@pair $field:ident, $get:ident, $set:ident, $ty:ty, $name:literal) => {
        fn $get(&self, vr: u32) -> Option<$ty> {
            self.$field.$get(vr)
        }

        fn $set(&mut self, vr: u32, value: $ty) -> $crate::ModelResult<()> {
            if self.$field.$set(vr, value) {
                Ok(())
            } else {
                Err(format!(
                    concat!("value reference {} is not a settable ", $name),
                    vr
                ))
            }
        }
    };
}

/// The `Variables` struct of an FMU crate (its `Parameters`, `Inputs` and `Outputs` structs,
/// which the crate defines, side by side) and the code `fmi2-build` generates for it from
/// `modelDescription.xml` (value references `vr::...`, `Variables::start_values()` and the
/// get/set accessors). Invoke it once at module level, e.g. `hybrid_model::fmu_variables!();`;
/// the crate depends on `serde`, and a state payload with unknown fields is refused.
#[macro_export]
macro_rules! fmu_variables {
    () => {
        /// All variables of the FMU: the target of the generated value-reference accessors.
        #[derive(
            Debug, Clone, Copy, Default, PartialEq, ::serde::Serialize, ::serde::Deserialize,
        )]
        #[serde(deny_unknown_fields)]
        pub struct Variables {
            /// Parameters and calculated parameters (`causality="parameter"` and
            /// `"calculatedParameter"`).
            pub params: Parameters,
            /// Inputs (`causality="input"`).
            pub inputs: Inputs,
            /// Outputs (`causality="output"`).
            pub outputs: Outputs,
        }

        include!(concat!(env!("OUT_DIR"), "/variables_access.rs"));
    };
}
