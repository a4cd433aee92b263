//! [`Simulation`]: a model with its time, continuous states and quadratures; the operations
//! of Model Exchange on them, and the Co-Simulation step on top of the `stiff-ode`
//! integrators. Pure Rust: the FMI layer only forwards to it, so that everything an importer
//! can do is testable and measurable without FFI.

use serde::{Deserialize, Serialize};
use stiff_ode::{
    Call, EventAction, Integrator, MAX_EVENTS, MAX_KEY, MAX_QUAD, OdeSystem, Radau5, Rk4, Settings,
    SolverError, Stats,
};

use crate::bounds::{check_in_range, within_bounds};
use crate::model::{
    At, HybridModel, Jacobian, MAX_INPUTS, ModelResult, OutputPartials, SolverChoice,
};
use crate::variables::{Causality, VarInfo, VarType};

/// Mode switches recorded in one step (the first this many are kept for the log).
pub const MAX_LOGGED_SWITCHES: usize = 16;

/// A mode switch at an event, for the event log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switch<Mode> {
    /// Time, s.
    pub t: f64,
    /// Mode before.
    pub from: Mode,
    /// Mode after.
    pub to: Mode,
}

/// The switches of the last step or event update (the first [`MAX_LOGGED_SWITCHES`]) and
/// their total count.
#[derive(Debug, Clone, Copy)]
pub struct Switches<Mode> {
    kept: [Option<Switch<Mode>>; MAX_LOGGED_SWITCHES],
    count: usize,
}

impl<Mode: Copy> Switches<Mode> {
    fn new() -> Self {
        Switches {
            kept: [None; MAX_LOGGED_SWITCHES],
            count: 0,
        }
    }

    fn clear(&mut self) {
        self.count = 0;
    }

    fn record(&mut self, t: f64, from: Mode, to: Mode) {
        if self.count < MAX_LOGGED_SWITCHES {
            self.kept[self.count] = Some(Switch { t, from, to });
        }
        self.count += 1;
    }

    /// The kept switches, in time order.
    pub fn iter(&self) -> impl Iterator<Item = &Switch<Mode>> {
        self.kept[..self.count.min(MAX_LOGGED_SWITCHES)]
            .iter()
            .flatten()
    }

    /// How many switches there were (also those not kept).
    pub fn count(&self) -> usize {
        self.count
    }
}

/// Why a Co-Simulation step was not done. In every case the simulation is exactly as before
/// the call.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step cannot be taken as asked (step size, input ramp leaving its range, the model
    /// refusing it): the importer may retry differently.
    Refused(String),
    /// The integrator could not meet its tolerance, or the model refused the state reached.
    Failed(String),
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::Refused(m) | StepError::Failed(m) => f.write_str(m),
        }
    }
}

/// What an event update (`fmi2NewDiscreteStates`) found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventUpdate {
    /// A continuous state was changed (an impact).
    pub states_changed: bool,
    /// The mode changed.
    pub mode_changed: bool,
    /// The next time event, if any.
    pub next_time_event: Option<f64>,
}

/// The integrator of a Co-Simulation step.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // held once per simulation; inline so a rollback copy does not allocate
enum Solver<const N: usize> {
    Radau(Radau5<N>),
    Rk4(Rk4<N>),
    /// No continuous states: the quadratures are integrated by Gauss-Legendre quadrature.
    Quadrature,
}

impl<const N: usize> Solver<N> {
    fn new(choice: SolverChoice) -> ModelResult<Self> {
        if N == 0 {
            return Ok(Solver::Quadrature);
        }
        match choice {
            SolverChoice::Radau {
                rtol,
                jac_reuse_theta,
                always_step,
            } => Ok(Solver::Radau(Radau5::new(Settings {
                rtol,
                jac_reuse_theta,
                quiescent_threshold: if always_step { -1.0 } else { 1e-2 },
                ..Settings::default()
            }))),
            SolverChoice::Rk4 { h_s, rtol } => {
                if !(h_s.is_finite() && h_s > 0.0) {
                    return Err(format!("the RK4 step {h_s} s must be positive and finite"));
                }
                // The paper's method, literally: every step taken, no quiescent shortcut.
                let settings = Settings {
                    rtol,
                    quiescent_threshold: -1.0,
                    ..Settings::default()
                };
                Ok(Solver::Rk4(Rk4::new(h_s, settings)))
            }
        }
    }

    fn integrate<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        call: Call<'_, N>,
    ) -> Result<(), SolverError> {
        match self {
            Solver::Radau(r) => r.integrate_call(sys, call).map(|_| ()),
            Solver::Rk4(r) => r.integrate_call(sys, call).map(|_| ()),
            Solver::Quadrature => gauss_quadrature(sys, call),
        }
    }

    /// Prepares `slot` for the rollback of a step that integrates once: Radau undoes its
    /// last call itself ([`Radau5::undo_last_call`]), RK4 is copied whole.
    fn begin_step(&mut self, slot: &mut SolverCheckpoint<N>) {
        match self {
            Solver::Radau(r) => {
                r.forget_undo();
                *slot = SolverCheckpoint::RadauLastCall;
            }
            Solver::Rk4(r) => *slot = SolverCheckpoint::Rk4(r.clone()),
            Solver::Quadrature => *slot = SolverCheckpoint::Quadrature,
        }
    }

    /// Before the first of several integrations in one step (a time event inside it): a
    /// Radau solver's undo of its last call would not reach back, so its warm state and
    /// counters are copied into `slot`.
    fn before_several(&self, slot: &mut SolverCheckpoint<N>) {
        if let Solver::Radau(r) = self {
            *slot = SolverCheckpoint::Radau(r.checkpoint());
        }
    }

    /// Back to where [`begin_step`](Self::begin_step) found the solver.
    fn rollback(&mut self, cp: &SolverCheckpoint<N>) {
        match (self, cp) {
            (Solver::Radau(r), SolverCheckpoint::Radau(c)) => r.rollback(c),
            (Solver::Radau(r), SolverCheckpoint::RadauLastCall) => r.undo_last_call(),
            (s @ Solver::Rk4(_), SolverCheckpoint::Rk4(c)) => *s = Solver::Rk4(c.clone()),
            _ => {}
        }
    }

    fn stats(&self) -> Stats {
        match self {
            Solver::Radau(r) => *r.stats(),
            Solver::Rk4(r) => *r.stats(),
            Solver::Quadrature => Stats::default(),
        }
    }

    fn save_warm(&self, out: &mut Vec<u64>) {
        match self {
            Solver::Radau(r) => r.save_warm(out),
            Solver::Rk4(r) => r.save_warm(out),
            Solver::Quadrature => {}
        }
    }

    fn restore_warm(&mut self, words: &[u64]) -> Result<(), SolverError> {
        match self {
            Solver::Radau(r) => r.restore_warm(words),
            Solver::Rk4(r) => r.restore_warm(words),
            Solver::Quadrature if words.is_empty() => Ok(()),
            Solver::Quadrature => Err(SolverError::BadWarmState("no warm state expected")),
        }
    }
}

/// The solver's part of a step's rollback copy.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // inline so a rollback copy does not allocate
enum SolverCheckpoint<const N: usize> {
    /// Radau's warm state and counters (a step that integrates several times).
    Radau(stiff_ode::Checkpoint<N>),
    /// Radau undoes its last call (a step that integrates once).
    RadauLastCall,
    Rk4(Rk4<N>),
    Quadrature,
}

/// Nodes and weights of 5-point Gauss-Legendre quadrature on `[0, 1]`.
const GAUSS_5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_004, 0.118_463_442_528_094_54),
    (0.230_765_344_947_158_45, 0.239_314_335_249_683_23),
    (0.5, 0.284_444_444_444_444_45),
    (0.769_234_655_052_841_6, 0.239_314_335_249_683_23),
    (0.953_089_922_969_332, 0.118_463_442_528_094_54),
];

/// The quadratures of a system without states over `[t0, t_end]`: exact for integrands that
/// are polynomials of degree 9 in time, far below the models' accuracy for ramped inputs.
fn gauss_quadrature<S: OdeSystem<N>, const N: usize>(
    sys: &mut S,
    call: Call<'_, N>,
) -> Result<(), SolverError> {
    let Call { t0, t_end, y, quad } = call;
    let nq = sys.n_quadratures();
    let h = t_end - t0;
    let mut sum = [0.0; MAX_QUAD];
    let mut dq = [0.0; MAX_QUAD];
    for (x, w) in GAUSS_5 {
        let t = t0 + x * h;
        sys.quadrature(t, y, &mut dq[..nq]);
        for k in 0..nq {
            sum[k] += w * dq[k];
        }
    }
    if !sum[..nq].iter().all(|s| s.is_finite()) {
        return Err(SolverError::NonFinite { t: t0 });
    }
    for k in 0..nq {
        quad[k] += h * sum[k];
    }
    Ok(())
}

/// Computed variables (outputs) at the current point, by value reference; recomputed when
/// anything they depend on changed.
#[derive(Debug, Clone, Default)]
struct OutputCache {
    valid: bool,
    vrs: Vec<u32>,
    values: Vec<f64>,
}

impl OutputCache {
    fn get(&self, vr: u32) -> Option<f64> {
        let i = self.vrs.iter().position(|&v| v == vr)?;
        Some(self.values[i])
    }
}

/// A model with its time, states, quadratures and input derivatives: Model Exchange
/// operations and the Co-Simulation step.
#[derive(Debug, Clone)]
pub struct Simulation<M: HybridModel<N>, const N: usize> {
    model: M,
    /// Time, s.
    t: f64,
    y: [f64; N],
    quad: [f64; MAX_QUAD],
    /// First and second time derivatives of each continuous input (Co-Simulation), in the
    /// input's unit per s and s^2.
    rates: [[f64; 2]; MAX_INPUTS],
    /// The integrator, from initialization on.
    solver: Option<Solver<N>>,
    switches: Switches<M::Mode>,
    cache: OutputCache,
    /// Model Exchange: the event indicators at the last accepted point (the signs against
    /// which an event update tells which indicators crossed zero).
    z_accepted: [f64; MAX_EVENTS],
    /// Model Exchange: time of the last accepted point (initialization, event, completed
    /// integrator step), s; time may not be set before it.
    t_accepted: f64,
    /// The integrator's part of the rollback copy of the step in progress (kept here so that
    /// each step copies into it once).
    undo: SolverCheckpoint<N>,
    /// The model's part of that copy ([`HybridModel::save_step_undo`]).
    undo_model: M,
    /// Declared `[min, max]` of each continuous input (unbounded where none is declared), in
    /// the input's unit: looked up once, not at every step.
    input_ranges: [(f64, f64); MAX_INPUTS],
}

/// Inputs at `t` for values `u0` at `t0` moving along `rates` (Taylor polynomial).
fn inputs_along(
    u0: &[f64; MAX_INPUTS],
    rates: &[[f64; 2]; MAX_INPUTS],
    n: usize,
    t0: f64,
    t: f64,
) -> [f64; MAX_INPUTS] {
    let tau = t - t0;
    let mut u = *u0;
    for i in 0..n {
        let [r1, r2] = rates[i];
        if r1 != 0.0 || r2 != 0.0 {
            u[i] = u0[i] + tau * (r1 + 0.5 * tau * r2);
        }
    }
    u
}

/// The model as the integrator sees it over one interval.
struct Ode<'a, M: HybridModel<N>, const N: usize> {
    model: &'a mut M,
    t0: f64,
    u0: [f64; MAX_INPUTS],
    rates: &'a [[f64; 2]; MAX_INPUTS],
    switches: &'a mut Switches<M::Mode>,
    /// An event update that failed: the step is abandoned with this message.
    failure: Option<String>,
    /// No input moves (all rates zero): the inputs are `u0` throughout.
    still: bool,
}

impl<M: HybridModel<N>, const N: usize> Ode<'_, M, N> {
    const N_U: usize = M::INPUTS.len();

    fn u(&self, t: f64) -> [f64; MAX_INPUTS] {
        if self.still {
            return self.u0;
        }
        inputs_along(&self.u0, self.rates, Self::N_U, self.t0, t)
    }

    fn eval(&self, t: f64, y: &[f64; N], dy: &mut [f64; N], dq: &mut [f64]) {
        let moved;
        let u = if self.still {
            &self.u0[..Self::N_U]
        } else {
            moved = self.u(t);
            &moved[..Self::N_U]
        };
        let at = At { t, u, y, quad: &[] };
        self.model.derivatives(&at, dy, dq);
    }
}

impl<M: HybridModel<N>, const N: usize> OdeSystem<N> for Ode<'_, M, N> {
    fn rhs(&mut self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        let mut dq = [0.0; MAX_QUAD];
        self.eval(t, y, dydt, &mut dq[..M::N_QUAD]);
    }

    fn scale(&self) -> [f64; N] {
        self.model.nominals()
    }

    fn jacobian_with_quadrature(
        &mut self,
        t: f64,
        y: &[f64; N],
        jac: &mut [[f64; N]; N],
        gjac: &mut [[f64; N]; MAX_QUAD],
    ) -> (bool, bool) {
        let u = self.u(t);
        let at = At {
            t,
            u: &u[..Self::N_U],
            y,
            quad: &[],
        };
        let mut j = Jacobian::default();
        if !self.model.jacobian(&at, &mut j) {
            return (false, false);
        }
        *jac = j.dy_dy;
        *gjac = j.dq_dy;
        (true, M::N_QUAD > 0)
    }

    fn n_events(&self) -> usize {
        M::DESCRIPTION.event_indicators
    }

    fn events(&mut self, t: f64, y: &[f64; N], g: &mut [f64]) {
        let u = self.u(t);
        let at = At {
            t,
            u: &u[..Self::N_U],
            y,
            quad: &[],
        };
        self.model.event_indicators(&at, g);
    }

    fn handle_event(&mut self, t: f64, y: &mut [f64; N], which: usize) -> EventAction {
        let u = self.u(t);
        let before = self.model.mode();
        let mut fired = [false; MAX_EVENTS];
        if which < MAX_EVENTS {
            fired[which] = true;
        }
        let nz = M::DESCRIPTION.event_indicators;
        match self.model.update(t, &u[..Self::N_U], y, &fired[..nz]) {
            Ok(_) => {
                let after = self.model.mode();
                if after != before {
                    self.switches.record(t, before, after);
                }
                EventAction::Continue
            }
            Err(e) => {
                self.failure = Some(format!("event update at t = {t} s: {e}"));
                EventAction::Stop
            }
        }
    }

    fn n_quadratures(&self) -> usize {
        M::N_QUAD
    }

    fn quadrature(&mut self, t: f64, y: &[f64; N], dq: &mut [f64]) {
        let mut dy = [0.0; N];
        self.eval(t, y, &mut dy, dq);
    }

    fn quadrature_scale(&self) -> Option<[f64; MAX_QUAD]> {
        self.model
            .quadrature_error_control()
            .then(|| self.model.quadrature_nominals())
    }

    fn rhs_and_quadrature(
        &mut self,
        t: f64,
        y: &[f64; N],
        dydt: &mut [f64; N],
        dq: &mut [f64],
    ) -> bool {
        self.eval(t, y, dydt, dq);
        true
    }

    #[inline]
    fn continuation_key(&self, t: f64, key: &mut [f64; MAX_KEY]) -> bool {
        let n = Self::N_U;
        if 3 * n + 1 > MAX_KEY {
            return false;
        }
        *key = [0.0; MAX_KEY];
        let u = self.u(t);
        for i in 0..n {
            key[3 * i] = u[i];
            key[3 * i + 1] = self.rates[i][0];
            key[3 * i + 2] = self.rates[i][1];
        }
        key[3 * n] = self.model.mode_code();
        true
    }

    fn time_invariant(&self) -> bool {
        !self.model.explicit_time() && self.still
    }
}

/// What a serialized simulation holds: everything that determines how it continues.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Saved<M> {
    model: M,
    t: f64,
    y: Vec<f64>,
    quad: Vec<f64>,
    rates: Vec<[f64; 2]>,
    /// The integrator's warm-start words, `None` before initialization.
    warm: Option<Vec<u64>>,
    z_accepted: Vec<f64>,
    t_accepted: f64,
}

impl<M: HybridModel<N>, const N: usize> Default for Simulation<M, N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M: HybridModel<N>, const N: usize> Simulation<M, N> {
    const N_U: usize = M::INPUTS.len();

    /// A simulation of a model at its start values, at time 0, not initialized.
    pub fn new() -> Self {
        assert!(M::INPUTS.len() <= MAX_INPUTS, "too many inputs");
        assert!(M::N_QUAD <= MAX_QUAD, "too many quadratures");
        assert!(
            M::DESCRIPTION.event_indicators <= MAX_EVENTS,
            "too many event indicators"
        );
        Simulation {
            model: M::new(),
            t: 0.0,
            y: [0.0; N],
            quad: [0.0; MAX_QUAD],
            rates: [[0.0; 2]; MAX_INPUTS],
            solver: None,
            switches: Switches::new(),
            cache: OutputCache::default(),
            z_accepted: [1.0; MAX_EVENTS],
            t_accepted: f64::MIN,
            undo: SolverCheckpoint::Quadrature,
            undo_model: M::new(),
            input_ranges: std::array::from_fn(|i| {
                M::INPUTS
                    .get(i)
                    .and_then(|&vr| M::DESCRIPTION.real(vr))
                    .map_or((f64::NEG_INFINITY, f64::INFINITY), |v| (v.min, v.max))
            }),
        }
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The model, to change it directly (Rust callers that keep it consistent themselves;
    /// the FMI layer goes through the checked setters).
    pub fn model_mut(&mut self) -> &mut M {
        self.cache.valid = false;
        &mut self.model
    }

    /// Time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The continuous states.
    pub fn states(&self) -> &[f64; N] {
        &self.y
    }

    /// The quadratures (`M::N_QUAD` of them).
    pub fn quadratures(&self) -> &[f64] {
        &self.quad[..M::N_QUAD]
    }

    /// Whether [`initialize`](Self::initialize) has succeeded.
    pub fn is_initialized(&self) -> bool {
        self.solver.is_some()
    }

    /// Number of continuous states Model Exchange sees (states and quadratures).
    pub const fn n_continuous() -> usize {
        N + M::N_QUAD
    }

    /// Integrator work counters (zero before initialization).
    pub fn stats(&self) -> Stats {
        self.solver
            .as_ref()
            .map_or_else(Stats::default, Solver::stats)
    }

    /// The mode switches of the last step or event update.
    pub fn last_switches(&self) -> &Switches<M::Mode> {
        &self.switches
    }

    /// The current continuous inputs, read from the model.
    pub fn inputs(&self) -> [f64; MAX_INPUTS] {
        let mut u = [0.0; MAX_INPUTS];
        self.model.inputs(&mut u[..Self::N_U]);
        u
    }

    /// The input derivatives `[input][order - 1]` (Co-Simulation).
    pub fn input_rates(&self) -> &[[f64; 2]] {
        &self.rates[..Self::N_U]
    }

    /// Sets the start time (`fmi2SetupExperiment`, before initialization).
    pub fn set_start_time(&mut self, t0_s: f64) {
        self.t = t0_s;
        self.cache.valid = false;
    }

    /// Sets a Real parameter or input through the model. Setting an input cancels its
    /// derivatives (a new value starts a new polynomial).
    pub fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        self.model.set_real(vr, value)?;
        if let Some(i) = M::INPUTS.iter().position(|&v| v == vr) {
            self.rates[i] = [0.0; 2];
        }
        self.cache.valid = false;
        Ok(())
    }

    /// Sets an Integer parameter.
    pub fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult<()> {
        self.model.set_integer(vr, value)?;
        self.cache.valid = false;
        Ok(())
    }

    /// Sets a Boolean parameter.
    pub fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult<()> {
        self.model.set_boolean(vr, value)?;
        self.cache.valid = false;
        Ok(())
    }

    /// Takes the importer's tolerance.
    pub fn set_tolerance(&mut self, rtol: f64) -> ModelResult<()> {
        self.model.set_tolerance(rtol)?;
        self.cache.valid = false;
        Ok(())
    }

    /// The `order`-th (1 or 2) time derivative of the continuous input `vr` (Co-Simulation,
    /// `fmi2SetRealInputDerivatives`), in the input's unit per s^order.
    pub fn set_input_rate(&mut self, vr: u32, order: usize, value: f64) -> ModelResult<()> {
        let i = M::INPUTS
            .iter()
            .position(|&v| v == vr)
            .ok_or_else(|| format!("value reference {vr} is not a continuous input"))?;
        if !(1..=2).contains(&order) {
            return Err(format!(
                "input derivative order {order} is not supported (1 or 2)"
            ));
        }
        if !value.is_finite() {
            return Err(format!("the input derivative {value} is not finite"));
        }
        self.rates[i][order - 1] = value;
        Ok(())
    }

    /// Initializes the model for the inputs at the current time: the initial states, the
    /// quadratures at zero, the integrator. On `Err` nothing changed.
    pub fn initialize(&mut self) -> ModelResult<()> {
        let mut model = self.model.clone();
        let u = self.inputs();
        let y = model.initialize(self.t, &u[..Self::N_U])?;
        if !y.iter().all(|x| x.is_finite()) {
            return Err(format!("the initial state {y:?} is not finite"));
        }
        let solver = Solver::new(model.solver())?;
        self.model = model;
        self.y = y;
        self.quad = [0.0; MAX_QUAD];
        self.solver = Some(solver);
        self.switches.clear();
        self.cache.valid = false;
        self.accept_point();
        Ok(())
    }

    /// A provisional initialized copy (to read outputs, states and derivatives before
    /// initialization is complete).
    pub fn provisional(&self) -> ModelResult<Self> {
        let mut s = self.clone();
        s.initialize()?;
        Ok(s)
    }
}

/// Fraction of the step below which a time event counts as at the step's end, relative to
/// the step end time.
const TIME_EVENT_TOLERANCE: f64 = 1e-12;

impl<M: HybridModel<N>, const N: usize> Simulation<M, N> {
    fn n_z() -> usize {
        M::DESCRIPTION.event_indicators
    }

    /// The point at the current time, for inputs `u`.
    fn point<'a>(&'a self, u: &'a [f64; MAX_INPUTS]) -> At<'a, N> {
        At {
            t: self.t,
            u: &u[..Self::N_U],
            y: &self.y,
            quad: &self.quad[..M::N_QUAD],
        }
    }

    /// Refuses a step along which an input, moved along its derivatives, would leave its
    /// declared `[min, max]`: checks the end of the step and, for a second derivative, the
    /// extremum inside it.
    fn check_input_ramps(&self, h_s: f64, moving: bool) -> Result<(), String> {
        if !moving {
            return Ok(());
        }
        let u = self.inputs();
        for (i, &vr) in M::INPUTS.iter().enumerate() {
            let [r1, r2] = self.rates[i];
            if r1 == 0.0 && r2 == 0.0 {
                continue;
            }
            let Some(var) = M::DESCRIPTION.real(vr) else {
                continue;
            };
            let extremum = if r2 != 0.0 { -r1 / r2 } else { h_s };
            for tau in [h_s, extremum] {
                if !(tau > 0.0 && tau <= h_s) {
                    continue;
                }
                let x = u[i] + tau * (r1 + 0.5 * tau * r2);
                if within_bounds(x, var.min, var.max).is_none() {
                    return Err(format!(
                        "{} would reach {x} {} {tau} s into the step along its derivatives, \
                         outside its range [{}, {}]",
                        var.name, var.unit, var.min, var.max
                    ));
                }
            }
        }
        Ok(())
    }

    /// The discrete update at the current point with nothing fired (inputs set since the
    /// last step, a time event), recorded in the switch log.
    #[inline]
    fn settle(&mut self, u: &[f64; MAX_INPUTS], fired: &[bool]) -> ModelResult<bool> {
        let before = self.model.mode();
        let changed = self
            .model
            .update(self.t, &u[..Self::N_U], &mut self.y, fired)?;
        let after = self.model.mode();
        if after != before {
            self.switches.record(self.t, before, after);
        }
        self.cache.valid = false;
        Ok(changed)
    }

    /// Co-Simulation: advances by `h_s` seconds with the inputs moving along their
    /// derivatives. On `Err` the simulation is exactly as before the call.
    pub fn do_step(&mut self, h_s: f64) -> Result<(), StepError> {
        if self.solver.is_none() {
            return Err(StepError::Failed("the model is not initialized".to_owned()));
        }
        if !(h_s.is_finite() && h_s > 0.0) {
            return Err(StepError::Refused(format!(
                "the step {h_s} s must be positive and finite"
            )));
        }
        // A step changes no rate: whether inputs move holds for the whole step.
        let moving = self.inputs_move();
        self.check_input_ramps(h_s, moving)
            .map_err(StepError::Refused)?;
        // Everything a step changes, copied without allocating (of the integrator only what
        // a rollback needs, see Solver::begin_step). A step changes neither z_accepted nor
        // the inputs' rates.
        self.model.save_step_undo(&mut self.undo_model);
        let (t, y, quad, t_accepted) = (self.t, self.y, self.quad, self.t_accepted);
        if let Some(s) = self.solver.as_mut() {
            s.begin_step(&mut self.undo);
        }
        let result = self.step_inner(h_s, moving);
        if result.is_err() {
            self.model.restore_step_undo(&self.undo_model);
            (self.t, self.y, self.quad, self.t_accepted) = (t, y, quad, t_accepted);
            if let Some(s) = self.solver.as_mut() {
                s.rollback(&self.undo);
            }
            self.switches.clear();
            self.cache.valid = false;
        }
        result
    }

    fn step_inner(&mut self, h_s: f64, moving: bool) -> Result<(), StepError> {
        self.switches.clear();
        let nz = Self::n_z();
        // The inputs as the model holds them (a discrete update does not change them).
        let u0 = self.inputs();
        self.settle(&u0, &[false; MAX_EVENTS][..nz])
            .map_err(|e| StepError::Failed(format!("update at the step start: {e}")))?;
        let t0 = self.t;
        let t_end = t0 + h_s;
        {
            // A refusal leaves the model changed: do_step restores the whole step's copy.
            let at = At {
                t: self.t,
                u: &u0[..Self::N_U],
                y: &self.y,
                quad: &self.quad[..M::N_QUAD],
            };
            self.model
                .begin_step(&at, h_s)
                .map_err(StepError::Refused)?;
        }
        let tol = TIME_EVENT_TOLERANCE * t_end.abs().max(h_s);
        // Inputs that do not move hold their values: nothing to write back.
        let mut t = t0;
        let mut held = u0;
        while t < t_end {
            let t_next = match self.model.next_time_event(t) {
                Some(te) if te > t && te < t_end - tol => te,
                _ => t_end,
            };
            if t == t0
                && t_next < t_end
                && let Some(s) = &self.solver
            {
                s.before_several(&mut self.undo);
            }
            self.integrate(t0, &u0, t, t_next, !moving)?;
            t = t_next;
            if t < t_end {
                self.t = t;
                if moving {
                    let u = inputs_along(&u0, &self.rates, Self::N_U, t0, t);
                    self.write_inputs(&mut held, &u);
                }
                self.settle(&held, &[false; MAX_EVENTS][..nz])
                    .map_err(|e| StepError::Failed(format!("time event at t = {t} s: {e}")))?;
            }
        }
        self.t = t_end;
        if moving {
            let u = inputs_along(&u0, &self.rates, Self::N_U, t0, t_end);
            self.write_inputs(&mut held, &u);
        }
        self.model
            .check(&self.point(&held))
            .map_err(StepError::Failed)?;
        self.cache.valid = false;
        // Only Model Exchange compares event indicators against an accepted point; a step
        // does not pay for evaluating them.
        self.t_accepted = self.t;
        Ok(())
    }

    /// Integrates from `t_a` to `t_b` with the inputs moving from `u0` at `t0` (`still`: no
    /// input moves).
    fn integrate(
        &mut self,
        t0: f64,
        u0: &[f64; MAX_INPUTS],
        t_a: f64,
        t_b: f64,
        still: bool,
    ) -> Result<(), StepError> {
        // Borrowed in place: moving the solver out and back would copy it twice.
        let Some(solver) = self.solver.as_mut() else {
            return Err(StepError::Failed("the model is not initialized".to_owned()));
        };
        let mut ode = Ode {
            model: &mut self.model,
            t0,
            u0: *u0,
            rates: &self.rates,
            switches: &mut self.switches,
            failure: None,
            still,
        };
        let call = Call {
            t0: t_a,
            t_end: t_b,
            y: &mut self.y,
            quad: &mut self.quad,
        };
        let result = solver.integrate(&mut ode, call);
        let failure = ode.failure.take();
        if let Some(f) = failure {
            return Err(StepError::Failed(f));
        }
        result.map_err(|e| StepError::Failed(format!("integrator failed: {e}")))
    }

    /// Writes input values `u` reached along the derivatives back into the model, each taken
    /// onto its declared range where rounding put it a hair outside. `held` is what the model
    /// holds (and is updated): an input whose value does not change is not set again.
    fn write_inputs(&mut self, held: &mut [f64; MAX_INPUTS], u: &[f64; MAX_INPUTS]) {
        for (i, &vr) in M::INPUTS.iter().enumerate() {
            let (min, max) = self.input_ranges[i];
            let v = within_bounds(u[i], min, max).unwrap_or(u[i]);
            if v.to_bits() == held[i].to_bits() {
                continue;
            }
            // Checked in range before the step: the model takes it.
            let _ = self.model.set_real(vr, v);
            held[i] = self.model.get_real(vr).unwrap_or(f64::NAN);
        }
    }

    /// Whether any input moves along derivatives in a step.
    fn inputs_move(&self) -> bool {
        // every rate tested, without a branch per rate (a handful of inputs)
        let mut moving = false;
        for r in &self.rates[..Self::N_U] {
            moving |= (r[0] != 0.0) | (r[1] != 0.0);
        }
        moving
    }

    // ---------------------------------------------------------------- Model Exchange

    /// Records the current point as accepted: time may not go back before it, and event
    /// indicators are compared against its signs.
    fn accept_point(&mut self) {
        let mut z = [1.0; MAX_EVENTS];
        self.event_indicators(&mut z[..Self::n_z()]);
        self.z_accepted = z;
        self.t_accepted = self.t;
    }

    /// `fmi2SetTime`: refuses a time before the last accepted point.
    pub fn set_time(&mut self, t_s: f64) -> ModelResult<()> {
        if !t_s.is_finite() {
            return Err(format!("time {t_s} s is not finite"));
        }
        let tol = 1e-12 * self.t_accepted.abs().max(1.0);
        if t_s < self.t_accepted - tol {
            return Err(format!(
                "time {t_s} s is before the last completed step or event at {} s",
                self.t_accepted
            ));
        }
        self.t = t_s;
        self.cache.valid = false;
        Ok(())
    }

    /// `fmi2SetContinuousStates`: the states, then the quadratures.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult<()> {
        if x.len() != Self::n_continuous() {
            return Err(format!(
                "{} continuous states given, the model has {}",
                x.len(),
                Self::n_continuous()
            ));
        }
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(format!("continuous state {i} = {v} is not finite"));
        }
        self.y.copy_from_slice(&x[..N]);
        self.quad[..M::N_QUAD].copy_from_slice(&x[N..]);
        self.cache.valid = false;
        Ok(())
    }

    /// `fmi2GetContinuousStates`.
    pub fn continuous_states(&self, x: &mut [f64]) {
        x[..N].copy_from_slice(&self.y);
        x[N..].copy_from_slice(&self.quad[..M::N_QUAD]);
    }

    /// `fmi2GetDerivatives`: the state derivatives, then the quadrature integrands.
    pub fn derivatives(&self, dx: &mut [f64]) {
        let u = self.inputs();
        let mut dy = [0.0; N];
        let mut dq = [0.0; MAX_QUAD];
        self.model
            .derivatives(&self.point(&u), &mut dy, &mut dq[..M::N_QUAD]);
        dx[..N].copy_from_slice(&dy);
        dx[N..].copy_from_slice(&dq[..M::N_QUAD]);
    }

    /// `fmi2GetEventIndicators`.
    pub fn event_indicators(&self, z: &mut [f64]) {
        let u = self.inputs();
        self.model.event_indicators(&self.point(&u), z);
    }

    /// `fmi2GetNominalsOfContinuousStates`.
    pub fn nominals(&self, out: &mut [f64]) {
        out[..N].copy_from_slice(&self.model.nominals());
        out[N..].copy_from_slice(&self.model.quadrature_nominals()[..M::N_QUAD]);
    }

    /// `fmi2NewDiscreteStates`: the discrete update at the current point. The indicators
    /// whose sign differs from the last accepted point are the ones that fired.
    pub fn event_update(&mut self) -> ModelResult<EventUpdate> {
        let nz = Self::n_z();
        let mut z = [1.0; MAX_EVENTS];
        self.event_indicators(&mut z[..nz]);
        let mut fired = [false; MAX_EVENTS];
        for i in 0..nz {
            fired[i] = (self.z_accepted[i] > 0.0) != (z[i] > 0.0);
        }
        self.switches.clear();
        let before = self.model.mode();
        let saved = (self.model.clone(), self.y);
        let changed = match self.settle(&self.inputs(), &fired[..nz]) {
            Ok(c) => c,
            Err(e) => {
                (self.model, self.y) = saved;
                return Err(e);
            }
        };
        let mode_changed = self.model.mode() != before;
        self.accept_point();
        Ok(EventUpdate {
            states_changed: changed,
            mode_changed,
            next_time_event: self.model.next_time_event(self.t),
        })
    }

    /// `fmi2EnterContinuousTimeMode` and `fmi2CompletedIntegratorStep`: the current point
    /// is accepted.
    pub fn accept(&mut self) {
        self.accept_point();
    }

    // ---------------------------------------------------------------- variables

    /// Whether `vr` is a continuous state (or quadrature) of Model Exchange.
    pub fn is_state(vr: u32) -> bool {
        Self::state_index(vr).is_some()
    }

    /// Index of `vr` among the continuous states (states then quadratures), if it is one.
    fn state_index(vr: u32) -> Option<usize> {
        M::DESCRIPTION.states.iter().position(|s| s.state == vr)
    }

    /// Index of `vr` among the state derivatives, if it is one.
    fn derivative_index(vr: u32) -> Option<usize> {
        M::DESCRIPTION
            .states
            .iter()
            .position(|s| s.derivative == vr)
    }

    fn refresh_outputs(&mut self) {
        if self.cache.valid {
            return;
        }
        let u = self.inputs();
        let mut vrs = std::mem::take(&mut self.cache.vrs);
        let mut values = std::mem::take(&mut self.cache.values);
        vrs.clear();
        values.clear();
        self.model.outputs(&self.point(&u), &mut |vr, v| {
            vrs.push(vr);
            values.push(v);
        });
        self.cache = OutputCache {
            valid: true,
            vrs,
            values,
        };
    }

    /// A Real variable: a state or its derivative, an output computed at the current point,
    /// or what the model stores (parameters, inputs). Before initialization, states and
    /// outputs come from a provisional initialization (which may fail: never a made-up
    /// value).
    pub fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        let computed = Self::state_index(vr).is_some()
            || Self::derivative_index(vr).is_some()
            || !self.model_stores(vr);
        if computed && !self.is_initialized() {
            return self.provisional()?.get_real(vr);
        }
        if let Some(i) = Self::state_index(vr) {
            return Ok(if i < N { self.y[i] } else { self.quad[i - N] });
        }
        if let Some(i) = Self::derivative_index(vr) {
            let mut dx = [0.0; MAX_QUAD + 64];
            let n = Self::n_continuous();
            if n > dx.len() {
                return Err("too many states".to_owned());
            }
            self.derivatives(&mut dx[..n]);
            return Ok(dx[i]);
        }
        self.refresh_outputs();
        if let Some(v) = self.cache.get(vr) {
            return Ok(v);
        }
        self.model
            .get_real(vr)
            .ok_or_else(|| format!("value reference {vr} is not a Real of the model"))
    }

    /// Whether the model itself stores Real `vr` (a parameter or input).
    fn model_stores(&self, vr: u32) -> bool {
        M::DESCRIPTION.real(vr).is_some_and(|v| {
            matches!(
                v.causality,
                Causality::Parameter | Causality::Input | Causality::CalculatedParameter
            )
        })
    }

    /// An Integer variable (outputs computed like [`get_real`](Self::get_real)).
    pub fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        if let Some(v) = self.model.get_integer(vr) {
            let is_output = M::DESCRIPTION.variables.iter().any(|v| {
                v.vr == vr && v.ty == VarType::Integer && v.causality == Causality::Output
            });
            if !is_output {
                return Ok(v);
            }
        }
        if !self.is_initialized() {
            return self.provisional()?.get_integer(vr);
        }
        self.refresh_outputs_integer(vr)
    }

    fn refresh_outputs_integer(&mut self, vr: u32) -> ModelResult<i32> {
        // Integer outputs are emitted as Reals holding whole numbers.
        self.refresh_outputs();
        match self.cache.get(vr) {
            Some(v) if v.fract() == 0.0 && v.abs() <= f64::from(i32::MAX) => Ok(v as i32),
            Some(v) => Err(format!("Integer output {vr} evaluates to {v}")),
            None => self
                .model
                .get_integer(vr)
                .ok_or_else(|| format!("value reference {vr} is not an Integer of the model")),
        }
    }

    /// A Boolean variable.
    pub fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        self.model
            .get_boolean(vr)
            .ok_or_else(|| format!("value reference {vr} is not a Boolean of the model"))
    }

    /// The time derivative (`order` 1) of Real output `vr` at the current point, along the
    /// states' derivatives and the inputs' derivatives, in the current mode. Analytic where the
    /// model gives the output's row of [`HybridModel::output_jacobian`] and does not depend on
    /// time explicitly ([`HybridModel::explicit_time`]): the chain rule
    /// `sum_i dy/dx_i dx_i/dt + sum_j dy/du_j du_j/dt` over the states, quadratures and inputs
    /// (a state or quadrature output is its derivative). Otherwise
    /// [`output_derivative_by_difference`](Self::output_derivative_by_difference). A result
    /// that is not finite is refused.
    pub fn output_derivative(&mut self, vr: u32, order: i32) -> ModelResult<f64> {
        if order != 1 {
            return Err(format!(
                "output derivative order {order} is not provided (maxOutputDerivativeOrder = 1)"
            ));
        }
        let (u, dy, dq) = self.motion()?;
        let (d, how) = match self.analytic_output_derivative(vr, &u, &dy, &dq) {
            Some(d) => (d, "chain rule along"),
            None => (
                self.difference_output_derivative(vr, &u, &dy, &dq)?,
                "difference along",
            ),
        };
        if !d.is_finite() {
            return Err(format!(
                "the time derivative evaluates to {d} (overflow in the {how} the states and \
                 input derivatives)"
            ));
        }
        Ok(d)
    }

    /// The time derivative of Real output `vr` at the current point in the current mode (as
    /// [`output_derivative`](Self::output_derivative)) by a central difference over a time
    /// increment that moves every state and input by about 1e-6 of its nominal size: the path
    /// for a model without [`HybridModel::output_jacobian`] or with explicit time dependence,
    /// and a check of the analytic one.
    pub fn output_derivative_by_difference(&self, vr: u32) -> ModelResult<f64> {
        let (u, dy, dq) = self.motion()?;
        self.difference_output_derivative(vr, &u, &dy, &dq)
    }

    /// What output derivatives move along at the current point: the inputs, the state
    /// derivatives and the quadrature integrands. Refused before initialization.
    fn motion(&self) -> ModelResult<([f64; MAX_INPUTS], [f64; N], [f64; MAX_QUAD])> {
        if !self.is_initialized() {
            return Err("output derivatives need an initialized model".to_owned());
        }
        let u = self.inputs();
        let mut dy = [0.0; N];
        let mut dq = [0.0; MAX_QUAD];
        self.model
            .derivatives(&self.point(&u), &mut dy, &mut dq[..M::N_QUAD]);
        Ok((u, dy, dq))
    }

    /// The chain rule of [`output_derivative`](Self::output_derivative) at inputs `u` with state
    /// derivatives `dy` and quadrature integrands `dq`; `None` where the model does not give it
    /// (explicit time dependence, no analytic row for `vr`).
    fn analytic_output_derivative(
        &self,
        vr: u32,
        u: &[f64; MAX_INPUTS],
        dy: &[f64; N],
        dq: &[f64; MAX_QUAD],
    ) -> Option<f64> {
        if let Some(i) = Self::state_index(vr) {
            return Some(if i < N { dy[i] } else { dq[i - N] });
        }
        if self.model.explicit_time() {
            return None;
        }
        let mut found = None;
        let analytic = self.model.output_jacobian(&self.point(u), &mut |v, row| {
            if v == vr && found.is_none() {
                let mut d = 0.0;
                for i in 0..N {
                    d += row.dy[i] * dy[i];
                }
                for k in 0..M::N_QUAD {
                    d += row.dq[k] * dq[k];
                }
                for j in 0..Self::N_U {
                    d += row.du[j] * self.rates[j][0];
                }
                found = Some(d);
            }
        });
        if analytic { found } else { None }
    }

    /// The central difference of [`Self::output_derivative_by_difference`] at inputs `u` with
    /// state derivatives `dy` and quadrature integrands `dq` (the result may be non-finite).
    fn difference_output_derivative(
        &self,
        vr: u32,
        u: &[f64; MAX_INPUTS],
        dy: &[f64; N],
        dq: &[f64; MAX_QUAD],
    ) -> ModelResult<f64> {
        let nominal = self.model.nominals();
        let mut speed: f64 = 0.0;
        for i in 0..N {
            speed = speed.max(dy[i].abs() / nominal[i]);
        }
        for (i, &ivr) in M::INPUTS.iter().enumerate() {
            let nom = M::DESCRIPTION.real(ivr).map_or(1.0, |v| v.nominal);
            speed = speed.max(self.rates[i][0].abs() / nom);
        }
        if self.model.explicit_time() {
            speed = speed.max(1.0);
        }
        if speed == 0.0 {
            return Ok(0.0);
        }
        let dt = 1e-6 / speed;
        let value_at = |s: f64| -> Option<f64> {
            let mut y = self.y;
            let mut q = self.quad;
            for i in 0..N {
                y[i] += s * dt * dy[i];
            }
            for i in 0..M::N_QUAD {
                q[i] += s * dt * dq[i];
            }
            let u = inputs_along(u, &self.rates, Self::N_U, 0.0, s * dt);
            let at = At {
                t: self.t + s * dt,
                u: &u[..Self::N_U],
                y: &y,
                quad: &q[..M::N_QUAD],
            };
            if let Some(i) = Self::state_index(vr) {
                return Some(if i < N { y[i] } else { q[i - N] });
            }
            let mut found = None;
            self.model.outputs(&at, &mut |v, x| {
                if v == vr {
                    found = Some(x);
                }
            });
            found
        };
        let (Some(p), Some(m)) = (value_at(1.0), value_at(-1.0)) else {
            return Err(format!("value reference {vr} is not a Real output"));
        };
        Ok((p - m) / (2.0 * dt))
    }

    /// Directional derivative of the Real `unknowns` (outputs, state derivatives, states)
    /// with respect to the Real `knowns` (states, inputs) along `seed` at the current point
    /// in the current mode: from the model's analytic [`HybridModel::jacobian`] and
    /// [`HybridModel::output_jacobian`] where they cover every unknown; else by a central
    /// difference.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> ModelResult<()> {
        if !self.is_initialized() {
            return self
                .provisional()?
                .directional_derivative(unknowns, knowns, seed, out);
        }
        if self.analytic_directional(unknowns, knowns, seed, out) {
            return Ok(());
        }
        let mut scale: f64 = 0.0;
        for (&k, &s) in knowns.iter().zip(seed) {
            let nominal = M::DESCRIPTION.real(k).map_or(1.0, |v| v.nominal);
            if s != 0.0 {
                scale = scale.max(s.abs() / nominal);
            }
        }
        if scale == 0.0 {
            out.iter_mut().for_each(|o| *o = 0.0);
            return Ok(());
        }
        let eps = 1e-7 / scale;
        let shifted = |sign: f64| -> ModelResult<Vec<f64>> {
            let mut s = self.clone();
            for (&k, &d) in knowns.iter().zip(seed) {
                if d == 0.0 {
                    continue;
                }
                if let Some(i) = Self::state_index(k) {
                    if i < N {
                        s.y[i] += sign * eps * d;
                    } else {
                        s.quad[i - N] += sign * eps * d;
                    }
                } else {
                    let v = s.model.get_real(k).ok_or_else(|| {
                        format!("value reference {k} is neither a state nor an input")
                    })?;
                    s.model.set_real(k, v + sign * eps * d)?;
                }
            }
            s.cache.valid = false;
            unknowns.iter().map(|&u| s.get_real(u)).collect()
        };
        let (p, m) = (shifted(1.0)?, shifted(-1.0)?);
        for i in 0..unknowns.len() {
            out[i] = (p[i] - m[i]) / (2.0 * eps);
            if !out[i].is_finite() {
                return Err(format!(
                    "the directional derivative of value reference {} is {}",
                    unknowns[i], out[i]
                ));
            }
        }
        Ok(())
    }

    /// [`directional_derivative`](Self::directional_derivative) from the model's analytic
    /// [`HybridModel::jacobian`] (state derivatives) and [`HybridModel::output_jacobian`]
    /// (outputs); `false` (and `out` unspecified) where they do not cover the request.
    fn analytic_directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> bool {
        /// A known: a continuous state (or quadrature) or a continuous input, by index.
        #[derive(Clone, Copy)]
        enum Known {
            State(usize),
            Input(usize),
        }
        let classify = |k: u32| {
            Self::state_index(k)
                .map(Known::State)
                .or_else(|| M::INPUTS.iter().position(|&v| v == k).map(Known::Input))
        };
        if knowns.len() != seed.len() || knowns.iter().any(|&k| classify(k).is_none()) {
            return false;
        }
        let u = self.inputs();
        let at = self.point(&u);
        // Each source of rows is evaluated once, and only if an unknown needs it.
        let mut jac: Option<Option<Jacobian<N>>> = None;
        let mut rows: Option<Option<Vec<(u32, OutputPartials<N>)>>> = None;
        for (o, &unknown) in out.iter_mut().zip(unknowns) {
            // The row of the unknown: by the N states, the quadratures and the inputs.
            let zero_dq = [0.0; MAX_QUAD];
            let (dy, dq, du): (&[f64; N], &[f64; MAX_QUAD], &[f64; MAX_INPUTS]);
            let row;
            if let Some(i) = Self::derivative_index(unknown) {
                let jac = jac.get_or_insert_with(|| {
                    let mut j = Jacobian::default();
                    self.model.jacobian(&at, &mut j).then_some(j)
                });
                let Some(jac) = jac.as_ref() else {
                    return false;
                };
                (dy, dq, du) = if i < N {
                    (&jac.dy_dy[i], &zero_dq, &jac.dy_du[i])
                } else {
                    (&jac.dq_dy[i - N], &zero_dq, &jac.dq_du[i - N])
                };
            } else if let Some(i) = Self::state_index(unknown) {
                // a state by states: the seed of that state
                *o = knowns
                    .iter()
                    .zip(seed)
                    .filter(|(k, _)| Self::state_index(**k) == Some(i))
                    .map(|(_, s)| s)
                    .sum();
                continue;
            } else {
                let rows = rows.get_or_insert_with(|| {
                    let mut all = Vec::new();
                    self.model
                        .output_jacobian(&at, &mut |vr, r| all.push((vr, *r)))
                        .then_some(all)
                });
                let Some(found) = rows
                    .as_ref()
                    .and_then(|all| all.iter().find(|(vr, _)| *vr == unknown))
                else {
                    return false;
                };
                row = found.1;
                (dy, dq, du) = (&row.dy, &row.dq, &row.du);
            }
            let mut sum = 0.0;
            for (&k, &s) in knowns.iter().zip(seed) {
                sum += s * match classify(k) {
                    Some(Known::State(j)) if j < N => dy[j],
                    Some(Known::State(j)) => dq[j - N],
                    Some(Known::Input(l)) => du[l],
                    None => 0.0,
                };
            }
            *o = sum;
        }
        out.iter().all(|x| x.is_finite())
    }

    // ---------------------------------------------------------------- state bytes

    /// Serialized simulation (JSON).
    pub fn serialize(&self) -> Vec<u8> {
        let warm = self.solver.as_ref().map(|s| {
            let mut w = Vec::new();
            s.save_warm(&mut w);
            w
        });
        let saved = Saved {
            model: &self.model,
            t: self.t,
            y: self.y.to_vec(),
            quad: self.quad[..M::N_QUAD].to_vec(),
            rates: self.rates[..Self::N_U].to_vec(),
            warm,
            z_accepted: self.z_accepted[..Self::n_z()].to_vec(),
            t_accepted: self.t_accepted,
        };
        serde_json::to_vec(&saved).expect("a simulation serializes")
    }

    /// Rebuilds a simulation from [`serialize`](Self::serialize)d bytes. Refuses bytes that
    /// do not serialize back to themselves (unknown or duplicate fields, anything the
    /// serializer cannot have written) and values outside their declared ranges.
    pub fn deserialize(bytes: &[u8]) -> ModelResult<Self> {
        let saved: Saved<M> =
            serde_json::from_slice(bytes).map_err(|e| format!("state bytes: {e}"))?;
        let mut sim = Self::new();
        sim.model = saved.model;
        sim.t = saved.t;
        let lengths = [
            ("y", saved.y.len(), N),
            ("quad", saved.quad.len(), M::N_QUAD),
            ("rates", saved.rates.len(), Self::N_U),
            ("z_accepted", saved.z_accepted.len(), Self::n_z()),
        ];
        for (name, got, want) in lengths {
            if got != want {
                return Err(format!(
                    "state bytes: {name} holds {got} values, not {want}"
                ));
            }
        }
        sim.y.copy_from_slice(&saved.y);
        sim.quad[..M::N_QUAD].copy_from_slice(&saved.quad);
        sim.rates[..Self::N_U].copy_from_slice(&saved.rates);
        sim.z_accepted[..Self::n_z()].copy_from_slice(&saved.z_accepted);
        sim.t_accepted = saved.t_accepted;
        let all_finite = sim
            .y
            .iter()
            .chain(&sim.quad)
            .chain(sim.rates.iter().flatten())
            .chain(&sim.z_accepted)
            .chain([&sim.t])
            .all(|x| x.is_finite());
        if !all_finite || !sim.t_accepted.is_finite() {
            return Err("state bytes: a number is not finite".to_owned());
        }
        if let Some(words) = &saved.warm {
            let mut solver = Solver::new(sim.model.solver())?;
            solver
                .restore_warm(words)
                .map_err(|e| format!("state bytes: {e}"))?;
            sim.solver = Some(solver);
        }
        sim.model
            .restored()
            .map_err(|e| format!("state bytes: {e}"))?;
        let again = sim.serialize();
        if again != bytes {
            let at = again
                .iter()
                .zip(bytes)
                .position(|(a, b)| a != b)
                .unwrap_or(again.len().min(bytes.len()));
            let context =
                String::from_utf8_lossy(&bytes[at.saturating_sub(40)..(at + 40).min(bytes.len())])
                    .into_owned();
            return Err(format!(
                "state bytes: they hold fields or values that this model does not write \
                 (first difference at byte {at}: ...{context}...)"
            ));
        }
        sim.check_ranges()?;
        Ok(sim)
    }

    /// Every Real and Integer variable the model stores, and every state, finite and in its
    /// declared range.
    fn check_ranges(&self) -> ModelResult<()> {
        for v in M::DESCRIPTION.variables {
            let x = match v.ty {
                VarType::Real => match Self::state_index(v.vr) {
                    // States mean something from initialization on.
                    Some(i) if self.is_initialized() => {
                        if i < N {
                            self.y[i]
                        } else {
                            self.quad[i - N]
                        }
                    }
                    Some(_) => continue,
                    None if self.model_stores(v.vr) => match self.model.get_real(v.vr) {
                        Some(x) => x,
                        None => continue,
                    },
                    None => continue,
                },
                VarType::Integer => match self.model.get_integer(v.vr) {
                    Some(i) => f64::from(i),
                    None => continue,
                },
                _ => continue,
            };
            check_in_range(v, x).map_err(|e| format!("state bytes: {e}"))?;
        }
        Ok(())
    }

    /// Checks and sets a Real variable from the importer: in range (rounding onto a bound),
    /// then [`set_real`](Self::set_real).
    pub fn set_real_checked(&mut self, var: &VarInfo, value: f64) -> ModelResult<()> {
        let v = check_in_range(var, value)?;
        self.set_real(var.vr, v)
    }
}
