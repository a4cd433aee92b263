//! The valve as a hybrid model ([`ValveModel`], the one implementation of the model
//! interface that both Model Exchange and Co-Simulation use) and [`Valve`], the same model
//! with its simulation for Rust callers (tests, benchmarks, examples).

use std::fmt;

use hybrid_model::{At, HybridModel, ModelResult, Simulation, SolverChoice, StepError};
use serde::{Deserialize, Serialize};
use stiff_ode::Stats;

use super::contact::{Contact, ContactEvent, active_events, event_value, mode_at_rest};
use super::equations::{
    CHAMBERS, InputValues, Mode, N_STATES, V, X, evaluate, rates, stored_volume,
};
use super::geometry::{Geometry, ParamError, positive};
use super::jacobian::{N_INPUTS, output_partials, partials};
use super::steady::{Branch, steady_state};
use super::variables::{Outputs, Parameters, Variables, vr};

/// The generated model-description table (identifier, GUID, variables, states).
pub mod description {
    include!(concat!(env!("OUT_DIR"), "/fmi_table.rs"));
}

/// Quadrature slots: volume in at the inlet, out at the outlet (m^3), and the work term of
/// [`stored_volume`] (m^3).
const Q_IN: usize = 0;
const Q_OUT: usize = 1;
const Q_WORK: usize = 2;
/// Index of each input in [`Valve::set_input_rate`]: `p_u`, `p_d`, `h_c`.
pub const INPUT_P_U: usize = 0;
/// Index of `p_d`.
pub const INPUT_P_D: usize = 1;
/// Index of `h_c`.
pub const INPUT_H_C: usize = 2;

/// Number of quadratures.
const N_QUAD: usize = 3;

/// Event slots: three for the contact events of the current mode, three for the chambers.
const CONTACT_SLOTS: usize = 3;
const N_EVENT_SLOTS: usize = CONTACT_SLOTS + 3;
const _: () = assert!(N_EVENT_SLOTS == description::DESCRIPTION.event_indicators);
/// Value of an unused event slot: constant, so it never changes sign.
const INACTIVE: f64 = 1.0;

/// Cavitation indices are capped here, and where the drop is below [`SIGMA_MIN_DROP_PA`].
pub const SIGMA_CAP: f64 = 1000.0;
/// Pressure drop (Pa) below which a cavitation index is reported as [`SIGMA_CAP`].
pub const SIGMA_MIN_DROP_PA: f64 = 1e3;
/// Below this `p_u - p_c` (Pa) `r_m` is reported as 0.5 (docs/INTERFACE.md, outputs).
pub const R_M_MIN_DROP_PA: f64 = 1e3;

/// Why a simulation call failed.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// The parameters are meaningless.
    Param(ParamError),
    /// No static solution for these inputs.
    NoSteadyState(String),
    /// A step was refused or failed; the valve is as before the call.
    Step(StepError),
    /// An argument is unusable (non-finite, out of range, ...).
    Invalid(String),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Param(e) => write!(f, "invalid parameter: {e}"),
            SimError::NoSteadyState(m) => write!(f, "no steady state: {m}"),
            SimError::Step(e) => write!(f, "{e}"),
            SimError::Invalid(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for SimError {}

/// The valve: parameters and inputs as variables, the derived constants, the discrete mode.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ValveModel {
    /// Parameters and inputs (and the output storage the generated accessors know).
    vars: Variables,
    /// Friction band of the steady initialization.
    branch: Branch,
    /// Spool contact and chamber cavitation.
    mode: Mode,
    /// Constant added to the stored volume at cavitation switches, m^3.
    stored_offset: f64,
    /// [`stored_volume`] at initialization, m^3.
    stored_at_start: f64,
    /// The constants derived from the parameters (at initialization and restore).
    #[serde(skip)]
    geo: Option<Geometry>,
}

impl ValveModel {
    /// A valve with parameters `params`, not initialized.
    pub fn with_params(params: Parameters) -> Self {
        let mut m = <Self as HybridModel<N_STATES>>::new();
        m.vars.params = params;
        m
    }

    /// The derived constants (after initialization).
    pub fn geometry(&self) -> Option<&Geometry> {
        self.geo.as_ref()
    }

    /// The parameters.
    pub fn params(&self) -> &Parameters {
        &self.vars.params
    }

    /// The inputs as set.
    pub fn input_values(&self) -> InputValues {
        self.vars.inputs
    }

    /// Checks the parameters (geometry and solver settings) and derives the constants.
    pub fn checked_geometry(params: &Parameters) -> Result<Geometry, ParamError> {
        let geo = Geometry::new(params)?;
        let s = &params.solver;
        if !(s.rtol.is_finite() && s.rtol > 0.0 && s.rtol <= 1e-2) {
            return Err(ParamError::new(
                "solver.rtol",
                s.rtol,
                "must lie in (0, 1e-2]",
            ));
        }
        match s.method {
            1 => {}
            2 => {
                positive("solver.h_fixed", s.h_fixed)?;
            }
            m => {
                return Err(ParamError::new(
                    "solver.method",
                    f64::from(m),
                    "must be 1 (adaptive Radau IIA) or 2 (fixed-step RK4)",
                ));
            }
        }
        Ok(geo)
    }

    fn inputs_of(u: &[f64]) -> InputValues {
        InputValues {
            p_u: u[0],
            p_d: u[1],
            h_c: u[2].max(0.0),
        }
    }

    /// All outputs at a point (quadratures `[vol_u, vol_d, work]`).
    pub fn outputs_at(&self, u: &InputValues, y: &[f64; N_STATES], quad: &[f64]) -> Outputs {
        let Some(g) = &self.geo else {
            return Outputs::default();
        };
        let e = evaluate(g, &self.vars.params.model, u, y, &self.mode);
        let [p_m, p_c, p_p] = e.p;
        let resting = self.mode.contact.is_resting();
        let q = |i: usize| quad.get(i).copied().unwrap_or(0.0);
        Outputs {
            q_d: e.q_d,
            q_u: e.q_u,
            x: y[X],
            v: if resting { 0.0 } else { y[V] },
            p_m,
            p_c,
            p_p,
            dp_c: p_c - u.p_d,
            r_m: if u.p_u - p_c < R_M_MIN_DROP_PA {
                0.5
            } else {
                (p_m - p_c) / (u.p_u - p_c)
            },
            sigma_1: cavitation_index(u.p_u, p_m, g.p_vap),
            sigma_2: cavitation_index(p_m, p_c, g.p_vap),
            sigma_c: cavitation_index(p_c, u.p_d, g.p_vap),
            q_1: e.q1,
            q_2: e.q2,
            q_c: e.qc,
            q_t: e.qt,
            q_p: e.qp,
            F_s: e.f_s,
            F_d: e.f_d,
            vol_u: q(Q_IN),
            vol_d: q(Q_OUT),
            vol_stored: stored_volume(g, y, &self.mode) - self.stored_at_start - q(Q_WORK)
                + self.stored_offset,
            contact: self.mode.contact.code(),
        }
    }

    /// The contact event in slot `slot` fired at `(t, u, y)`: a stop, a reversal or a
    /// break-away.
    fn contact_event(
        &mut self,
        g: &Geometry,
        u: &InputValues,
        y: &mut [f64; N_STATES],
        slot: usize,
    ) {
        let Some(&ev) = active_events(self.mode.contact, g.f_c > 0.0).get(slot) else {
            return;
        };
        match ev {
            ContactEvent::HitLeft | ContactEvent::HitRight | ContactEvent::Reverse { .. } => {
                // A fully inelastic stop, or a velocity reversal: v = 0 and the force decides.
                if ev == ContactEvent::HitLeft {
                    y[X] = 0.0;
                } else if ev == ContactEvent::HitRight {
                    y[X] = g.x_max;
                }
                y[V] = 0.0;
                let f_net = evaluate(g, &self.vars.params.model, u, y, &self.mode).f_net;
                self.mode.contact = mode_at_rest(y[X], f_net, g.x_max, g.f_c);
            }
            ContactEvent::BreakAwayRight => self.mode.contact = Contact::Moving { dir: 1 },
            ContactEvent::BreakAwayLeft => self.mode.contact = Contact::Moving { dir: -1 },
        }
    }

    /// Chamber `i` starts or stops cavitating at state `y`; the stored volume stays
    /// continuous when its weight switches between `V_i(x)` and `V_i0`.
    fn cavitation_event(&mut self, g: &Geometry, y: &[f64; N_STATES], i: usize) {
        let vol = [
            g.v_m + g.a_m * y[X],
            g.v_c0 + g.a_c * y[X],
            g.v_p0 + g.a_p * y[X],
        ];
        let vol0 = [g.v_m, g.v_c0, g.v_p0];
        let jump = (vol0[i] - vol[i]) * y[CHAMBERS[i]] / g.beta;
        let sign = if self.mode.cavitating[i] { -1.0 } else { 1.0 };
        self.stored_offset -= sign * jump;
        self.mode.cavitating[i] = !self.mode.cavitating[i];
    }

    /// [`HybridModel::update`] beyond its inlined common case: the fired events, or a
    /// resting spool to settle.
    fn update_events(
        &mut self,
        u: &[f64],
        y: &mut [f64; N_STATES],
        fired: &[bool],
    ) -> ModelResult<bool> {
        let Some(geo) = self.geo.as_ref() else {
            return Err("the valve is not initialized".to_owned());
        };
        let g = *geo;
        let u = Self::inputs_of(u);
        let before = *y;
        let fired_slot = |i: usize| fired.get(i).copied().unwrap_or(false);
        if !fired.iter().any(|&f| f) {
            self.settle_contact(&g, &u, y);
        }
        if let Some(slot) = (0..CONTACT_SLOTS).find(|&s| fired_slot(s)) {
            self.contact_event(&g, &u, y, slot);
        }
        for i in 0..3 {
            if fired_slot(CONTACT_SLOTS + i) && self.vars.params.model.chamber_cavitation {
                self.cavitation_event(&g, y, i);
            }
        }
        Ok(*y != before)
    }

    /// Puts a resting spool in motion when the inputs already push it past its break-away
    /// force (inputs that jumped between steps cross the threshold at the step's start,
    /// where no event function sees a sign change).
    fn settle_contact(&mut self, g: &Geometry, u: &InputValues, y: &[f64; N_STATES]) {
        if !self.mode.contact.is_resting() {
            return;
        }
        let e = evaluate(g, &self.vars.params.model, u, y, &self.mode);
        // A spool resting on a stop is at that stop, whatever rounding left in `x` (an
        // importer hands back `x` = 3e-25 m at the left stop): the force alone decides.
        let x = match self.mode.contact {
            Contact::LeftStop => y[X].min(0.0),
            Contact::RightStop => y[X].max(g.x_max),
            _ => y[X],
        };
        self.mode.contact = mode_at_rest(x, e.f_net, g.x_max, g.f_c);
    }
}

/// Refuses inputs the valve cannot take (non-finite, a negative absolute pressure, the
/// needle beyond its travel). Inlined: the common case costs a few comparisons at the
/// caller; the messages are built out of line.
#[inline(always)]
fn check_inputs(u: &InputValues, g: &Geometry) -> Result<(), String> {
    if u.p_u >= 0.0
        && u.p_d >= 0.0
        && u.h_c >= 0.0
        && u.p_u.is_finite()
        && u.p_d.is_finite()
        && u.h_c <= g.h_c_limit()
    {
        return Ok(());
    }
    refusal(u, g)
}

/// Why [`check_inputs`] refuses `u`.
#[cold]
#[inline(never)]
fn refusal(u: &InputValues, g: &Geometry) -> Result<(), String> {
    for (name, v) in [("p_u", u.p_u), ("p_d", u.p_d), ("h_c", u.h_c)] {
        if !v.is_finite() {
            return Err(format!("{name} = {v} is not finite"));
        }
    }
    if u.p_u < 0.0 || u.p_d < 0.0 {
        return Err(format!(
            "pressures must be absolute and non-negative: p_u = {} Pa, p_d = {} Pa",
            u.p_u, u.p_d
        ));
    }
    if u.h_c < 0.0 || u.h_c > g.h_c_limit() {
        return Err(format!(
            "h_c = {} m is outside [0, {}] m",
            u.h_c,
            g.h_c_limit()
        ));
    }
    Ok(())
}

impl HybridModel<N_STATES> for ValveModel {
    const DESCRIPTION: &'static hybrid_model::Description = &description::DESCRIPTION;
    const INPUTS: &'static [u32] = &[vr::p_u, vr::p_d, vr::h_c];
    const N_QUAD: usize = N_QUAD;
    type Mode = Mode;

    fn new() -> Self {
        ValveModel {
            vars: Variables::start_values(),
            branch: Branch::Centre,
            mode: Mode::default(),
            stored_offset: 0.0,
            stored_at_start: 0.0,
            geo: None,
        }
    }

    hybrid_model::delegate_variables!(vars);

    /// `p_u`, `p_d`, `h_c` as held.
    fn inputs(&self, u: &mut [f64]) {
        let i = &self.vars.inputs;
        u[..N_INPUTS].copy_from_slice(&[i.p_u, i.p_d, i.h_c]);
    }

    /// The importer's tolerance is the integrator's `solver.rtol`.
    fn set_tolerance(&mut self, rtol: f64) -> ModelResult<()> {
        let var = description::DESCRIPTION
            .real(vr::solver_rtol)
            .ok_or("solver.rtol is not declared")?;
        let v = hybrid_model::bounds::within_bounds(rtol, var.min, var.max).ok_or_else(|| {
            format!(
                "tolerance = {rtol} must lie in [{:e}, {:e}], the range of solver.rtol",
                var.min, var.max
            )
        })?;
        self.vars.params.solver.rtol = v;
        Ok(())
    }

    /// In the steady state for the inputs (`init.steady`), else at rest on the left stop
    /// with every chamber at `p_d`.
    fn initialize(&mut self, _t0_s: f64, u: &[f64]) -> ModelResult<[f64; N_STATES]> {
        let g = Self::checked_geometry(&self.vars.params)
            .map_err(|e| format!("invalid parameter: {e}"))?;
        let u = InputValues {
            p_u: u[0],
            p_d: u[1],
            h_c: u[2],
        };
        check_inputs(&u, &g)?;
        let (y, mut mode) = if self.vars.params.init.steady {
            let s =
                steady_state(&g, &self.vars.params.model, &u, self.branch).ok_or_else(|| {
                    format!(
                        "no steady state: p_u = {} Pa, p_d = {} Pa, h_c = {} m",
                        u.p_u, u.p_d, u.h_c
                    )
                })?;
            (s.y, s.mode)
        } else {
            let mut y = [0.0; N_STATES];
            for &i in &CHAMBERS {
                y[i] = u.p_d;
            }
            (y, Mode::default())
        };
        if self.vars.params.model.chamber_cavitation {
            for (i, &idx) in CHAMBERS.iter().enumerate() {
                mode.cavitating[i] = y[idx] < g.p_vap;
            }
        }
        self.mode = mode;
        self.stored_offset = 0.0;
        self.stored_at_start = stored_volume(&g, &y, &self.mode);
        self.geo = Some(g);
        Ok(y)
    }

    fn restored(&mut self) -> ModelResult<()> {
        self.geo = Geometry::new(&self.vars.params).ok();
        Ok(())
    }

    fn nominals(&self) -> [f64; N_STATES] {
        self.geo.map_or([1.0; N_STATES], |g| g.state_nominal())
    }

    /// Per step, the port volumes and the work term are error controlled (Newton iteration
    /// and error estimate) to `rtol` of the volume that compressing all three chambers by
    /// 1 MPa stores (the state's pressure scale, as a volume), so that near zero flow a stage
    /// pressure error far below the pressure tolerance cannot break the volume balance.
    fn quadrature_nominals(&self) -> [f64; hybrid_model::model::MAX_QUAD] {
        let Some(g) = &self.geo else {
            return [1.0; 4];
        };
        let v = (g.v_m + g.v_c0 + g.v_p0) * 1e6 / g.beta;
        [v, v, v, f64::INFINITY]
    }

    fn quadrature_error_control(&self) -> bool {
        true
    }

    /// Eq. 1-14 in the current mode.
    fn derivatives(&self, at: &At<'_, N_STATES>, dy: &mut [f64; N_STATES], dq: &mut [f64]) {
        let Some(g) = &self.geo else {
            dy.fill(f64::NAN);
            dq.fill(f64::NAN);
            return;
        };
        let (dydt, integrands) = rates(
            g,
            &self.vars.params.model,
            &Self::inputs_of(at.u),
            at.y,
            &self.mode,
        );
        *dy = dydt;
        if dq.len() == N_QUAD {
            dq[Q_IN] = integrands[0];
            dq[Q_OUT] = integrands[1];
            dq[Q_WORK] = integrands[2];
        }
    }

    /// The analytic partial derivatives of Eq. 1-14 ([`partials`]).
    fn jacobian(&self, at: &At<'_, N_STATES>, jac: &mut hybrid_model::Jacobian<N_STATES>) -> bool {
        let Some(g) = &self.geo else {
            return false;
        };
        let d = partials(
            g,
            &self.vars.params.model,
            &Self::inputs_of(at.u),
            at.y,
            &self.mode,
        );
        jac.dy_dy = d.dydt_y;
        for i in 0..N_STATES {
            jac.dy_du[i][..N_INPUTS].copy_from_slice(&d.dydt_u[i]);
        }
        for k in [Q_IN, Q_OUT, Q_WORK] {
            jac.dq_dy[k] = d.quad_y[k];
            jac.dq_du[k][..N_INPUTS].copy_from_slice(&d.quad_u[k]);
        }
        true
    }

    /// The analytic partial derivatives of the outputs ([`output_partials`]).
    fn output_jacobian(
        &self,
        at: &At<'_, N_STATES>,
        emit: &mut impl FnMut(u32, &hybrid_model::OutputPartials<N_STATES>),
    ) -> bool {
        let Some(g) = &self.geo else {
            return false;
        };
        let sw = &self.vars.params.model;
        let u = Self::inputs_of(at.u);
        output_partials(g, sw, &u, at.y, &self.mode, &mut |vr, dy, du, dq| {
            let mut row = hybrid_model::OutputPartials {
                dy: *dy,
                ..Default::default()
            };
            row.du[..N_INPUTS].copy_from_slice(du);
            row.dq[..N_QUAD].copy_from_slice(dq);
            emit(vr, &row);
        });
        true
    }

    /// Slots 0-2: the contact events of the current mode (stops, reversal, break-away);
    /// slots 3-5: chamber pressure minus vapour pressure (with `model.chamber_cavitation`).
    fn event_indicators(&self, at: &At<'_, N_STATES>, z: &mut [f64]) {
        let Some(g) = &self.geo else {
            z.fill(INACTIVE);
            return;
        };
        let y = at.y;
        let contact = active_events(self.mode.contact, g.f_c > 0.0);
        // Only the break-away events need the net force (the full equations); the others
        // watch x and v.
        let needs_force = contact.iter().any(|ev| {
            matches!(
                ev,
                ContactEvent::BreakAwayLeft | ContactEvent::BreakAwayRight
            )
        });
        let f_net = if needs_force {
            evaluate(
                g,
                &self.vars.params.model,
                &Self::inputs_of(at.u),
                y,
                &self.mode,
            )
            .f_net
        } else {
            0.0
        };
        for (slot, value) in z.iter_mut().take(CONTACT_SLOTS).enumerate() {
            *value = contact.get(slot).map_or(INACTIVE, |ev| {
                event_value(*ev, y[X], y[V], f_net, g.x_max, g.f_c)
            });
        }
        for (i, &idx) in CHAMBERS.iter().enumerate() {
            if let Some(value) = z.get_mut(CONTACT_SLOTS + i) {
                *value = if self.vars.params.model.chamber_cavitation {
                    y[idx] - g.p_vap
                } else {
                    INACTIVE
                };
            }
        }
    }

    /// The fired contact slot (the first, if several) and every fired chamber; with none
    /// fired, a resting spool that the inputs push past break-away starts moving.
    #[inline]
    fn update(
        &mut self,
        _t_s: f64,
        u: &[f64],
        y: &mut [f64; N_STATES],
        fired: &[bool],
    ) -> ModelResult<bool> {
        // Inlined for the common case at every step start: nothing fired and nothing to
        // settle, a moving spool stays as it is.
        if self.geo.is_some()
            && !self.mode.contact.is_resting()
            && !fired.iter().fold(false, |any, &f| any | f)
        {
            return Ok(false);
        }
        self.update_events(u, y, fired)
    }

    fn mode(&self) -> Mode {
        self.mode
    }

    /// Contact code, direction and cavitation flags packed into one number.
    fn mode_code(&self) -> f64 {
        let (code, dir) = match self.mode.contact {
            Contact::Moving { dir } => (0, i32::from(dir)),
            c => (c.code(), 0),
        };
        let mut bits = 0;
        for (i, &cav) in self.mode.cavitating.iter().enumerate() {
            if cav {
                bits |= 1 << i;
            }
        }
        f64::from(code * 64 + (dir + 1) * 8 + bits)
    }

    fn outputs(&self, at: &At<'_, N_STATES>, emit: &mut impl FnMut(u32, f64)) {
        let out = Variables {
            outputs: self.outputs_at(&Self::inputs_of(at.u), at.y, at.quad),
            ..Variables::default()
        };
        for v in description::VARIABLES {
            if v.causality != hybrid_model::Causality::Output {
                continue;
            }
            let value = match v.ty {
                hybrid_model::VarType::Real => out.get_real(v.vr),
                hybrid_model::VarType::Integer => out.get_integer(v.vr).map(f64::from),
                _ => None,
            };
            if let Some(x) = value {
                emit(v.vr, x);
            }
        }
        // The work term of the stored volume, a quadrature exposed as a local state.
        if let Some(&w) = at.quad.get(Q_WORK) {
            emit(vr::vol_work, w);
        }
    }

    fn solver(&self) -> SolverChoice {
        let s = &self.vars.params.solver;
        match s.method {
            2 => SolverChoice::Rk4 {
                h_s: s.h_fixed,
                rtol: s.rtol,
            },
            // Keep the Jacobian while Newton contracts by 0.01 or better: on the Fig. 6
            // bench this takes about a third of the Jacobians at equal accuracy.
            _ => SolverChoice::Radau {
                rtol: s.rtol,
                jac_reuse_theta: 0.01,
                always_step: false,
            },
        }
    }

    /// A step changes the mode, the stored-volume offset of the cavitation switches and
    /// the inputs (moved along their derivatives), nothing else.
    fn save_step_undo(&self, undo: &mut Self) {
        undo.mode = self.mode;
        undo.stored_offset = self.stored_offset;
        undo.vars.inputs = self.vars.inputs;
    }

    fn restore_step_undo(&mut self, undo: &Self) {
        self.mode = undo.mode;
        self.stored_offset = undo.stored_offset;
        self.vars.inputs = undo.vars.inputs;
    }

    /// Refuses a step at whose end the inputs leave what the valve can take (the needle
    /// opening beyond its travel, a negative absolute pressure).
    #[inline]
    fn begin_step(&mut self, at: &At<'_, N_STATES>, _h_s: f64) -> ModelResult<()> {
        let Some(g) = &self.geo else {
            return Err("the valve is not initialized".to_owned());
        };
        let u = at.u;
        check_inputs(
            &InputValues {
                p_u: u[0],
                p_d: u[1],
                h_c: u[2],
            },
            g,
        )
    }
}

/// `(p_down - p_vap) / (p_up - p_down)`, capped at [`SIGMA_CAP`] where the drop is below
/// [`SIGMA_MIN_DROP_PA`] or reversed.
pub fn cavitation_index(p_up_pa: f64, p_down_pa: f64, p_vap_pa: f64) -> f64 {
    let drop = p_up_pa - p_down_pa;
    if drop < SIGMA_MIN_DROP_PA {
        SIGMA_CAP
    } else {
        ((p_down_pa - p_vap_pa) / drop).min(SIGMA_CAP)
    }
}

/// The valve with its simulation, for Rust callers: the same model and integrator the FMU
/// runs.
#[derive(Debug, Clone)]
pub struct Valve {
    sim: Simulation<ValveModel, N_STATES>,
    geo: Geometry,
}

/// A mode switch, for the event log.
pub type ModeSwitch = hybrid_model::Switch<Mode>;

pub use hybrid_model::MAX_LOGGED_SWITCHES;

impl Valve {
    /// A valve with parameters `params`, not yet initialized. Fails if the parameters are
    /// meaningless.
    pub fn new(params: Parameters) -> Result<Self, SimError> {
        let geo = ValveModel::checked_geometry(&params).map_err(SimError::Param)?;
        let mut sim = Simulation::new();
        *sim.model_mut() = ValveModel::with_params(params);
        Ok(Valve { sim, geo })
    }

    /// Puts the valve at time `t0_s` with inputs `u`: in the steady state for `u` (friction
    /// band `branch`), or (`steady = false`) at rest on the left stop with every chamber at
    /// `p_d`. Volume counters start at zero.
    pub fn initialize(
        &mut self,
        t0_s: f64,
        u: InputValues,
        steady: bool,
        branch: Branch,
    ) -> Result<(), SimError> {
        if !t0_s.is_finite() {
            return Err(SimError::Invalid(format!(
                "start time {t0_s} s is not finite"
            )));
        }
        let mut sim = Simulation::new();
        let mut model = self.sim.model().clone();
        model.vars.params.init.steady = steady;
        model.branch = branch;
        model.vars.inputs = u;
        *sim.model_mut() = model;
        sim.set_start_time(t0_s);
        sim.initialize().map_err(|e| {
            if e.starts_with("no steady state") {
                SimError::NoSteadyState(e)
            } else {
                SimError::Invalid(e)
            }
        })?;
        self.sim = sim;
        Ok(())
    }

    /// Sets the inputs at the current time (values, not rates).
    pub fn set_inputs(&mut self, u: InputValues) -> Result<(), SimError> {
        check_inputs(&u, &self.geo).map_err(SimError::Invalid)?;
        self.sim.model_mut().vars.inputs = u;
        Ok(())
    }

    /// Sets the `order`-th (1 or 2) time derivative of input `which` (0 `p_u`, 1 `p_d`,
    /// 2 `h_c`), in the input's unit per s^order.
    pub fn set_input_rate(
        &mut self,
        which: usize,
        order: usize,
        value: f64,
    ) -> Result<(), SimError> {
        let vr = *ValveModel::INPUTS
            .get(which)
            .ok_or_else(|| SimError::Invalid(format!("there is no input {which}")))?;
        self.sim
            .set_input_rate(vr, order, value)
            .map_err(SimError::Invalid)
    }

    /// Input derivatives `[p_u, p_d, h_c][order - 1]`.
    pub fn input_rates(&self) -> [[f64; 2]; 3] {
        let r = self.sim.input_rates();
        [r[0], r[1], r[2]]
    }

    /// Advances the valve by `h_s` seconds. On failure the valve is exactly as before.
    pub fn advance(&mut self, h_s: f64) -> Result<(), SimError> {
        self.sim.do_step(h_s).map_err(SimError::Step)
    }

    /// The complete continuation state, as bytes: restoring them with
    /// [`from_snapshot`](Self::from_snapshot) continues bit for bit.
    pub fn snapshot(&self) -> Vec<u8> {
        self.sim.serialize()
    }

    /// A valve that continues exactly where the one that made `bytes` was.
    pub fn from_snapshot(bytes: &[u8]) -> Result<Self, SimError> {
        let sim: Simulation<ValveModel, N_STATES> =
            Simulation::deserialize(bytes).map_err(SimError::Invalid)?;
        let geo = ValveModel::checked_geometry(sim.model().params()).map_err(SimError::Param)?;
        Ok(Valve { sim, geo })
    }

    /// The simulation (for the FMI layer's view of the same valve).
    pub fn simulation(&self) -> &Simulation<ValveModel, N_STATES> {
        &self.sim
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Current inputs.
    pub fn inputs(&self) -> InputValues {
        self.sim.model().input_values()
    }

    /// State vector `[x, v, psi_m, psi_c, psi_p]` (m, m/s, Pa).
    pub fn state(&self) -> [f64; N_STATES] {
        *self.sim.states()
    }

    /// Discrete mode.
    pub fn mode(&self) -> Mode {
        self.sim.model().mode
    }

    /// The parameters.
    pub fn params(&self) -> &Parameters {
        self.sim.model().params()
    }

    /// The derived constants.
    pub fn geometry(&self) -> &Geometry {
        &self.geo
    }

    /// Integrator work counters.
    pub fn stats(&self) -> Stats {
        self.sim.stats()
    }

    /// Mode switches of the last [`advance`](Self::advance) (the first
    /// [`MAX_LOGGED_SWITCHES`]) and their total count.
    pub fn last_switches(&self) -> (impl Iterator<Item = &ModeSwitch>, usize) {
        let s = self.sim.last_switches();
        (s.iter(), s.count())
    }

    /// Time derivative of the state, SI units per s.
    pub fn derivative(&self) -> [f64; N_STATES] {
        let mut dx = [0.0; N_STATES + N_QUAD];
        self.sim.derivatives(&mut dx);
        std::array::from_fn(|i| dx[i])
    }

    /// All outputs at the current instant.
    pub fn outputs(&self) -> Outputs {
        let m = self.sim.model();
        m.outputs_at(&m.input_values(), self.sim.states(), self.sim.quadratures())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_are_what_get_real_returns() {
        let mut m = ValveModel::with_params(Variables::start_values().params);
        for (k, &r) in ValveModel::INPUTS.iter().enumerate() {
            m.set_real(r, 1e5 * (k as f64 + 1.5)).unwrap();
        }
        let mut u = [f64::NAN; N_INPUTS];
        HybridModel::inputs(&m, &mut u);
        for (k, &r) in ValveModel::INPUTS.iter().enumerate() {
            assert_eq!(Some(u[k]), m.get_real(r), "input {k}");
        }
    }
}
