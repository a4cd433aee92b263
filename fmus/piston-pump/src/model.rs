//! The three-throw piston pump of the paper's test rig (Section 4.1, Fig. 7: rated 21 MPa,
//! 20 L/min). Pure Rust: no `unsafe`, no FFI.
//!
//! # Equations
//!
//! Three pistons driven by one crank at 120° to each other. Piston `k` (k = 0, 1, 2) has the
//! crank angle `theta - phi_k`, `phi_k = 2 pi k / 3`, and delivers while it moves out, at a
//! rate proportional to `max(0, sin(theta - phi_k))` (sinusoidal piston motion, ideal check
//! valves). With the displacement `V_disp` per revolution (all three pistons) and the shaft
//! speed `n` (rad/s):
//!
//! ```text
//! q_disp = n V_disp / 6 * sum_k max(0, sin(theta - phi_k))          (displacement flow)
//! q_leak = k_leak (p - p_case)                                       (leakage, laminar)
//! q_relief = k_r max(0, p - p_case - dp_crack)   (relief valve, if relief.on)
//! q = q_disp - q_leak - q_relief                                     (delivered flow)
//! ```
//!
//! Over one revolution `sum_k max(0, sin)` integrates to 6, so the mean displacement flow is
//! `n V_disp / (2 pi)`. The sum of three half-sines lies between `cos 30° = 0.866` and 1: the
//! flow ripples by 14 % of its mean (`(1 - 0.866) / (3 / pi)`), at six times the shaft
//! frequency.
//!
//! The pump is specified by its rating: delivered flow `rated.q` at speed `rated.n` and
//! pressure rise `rated.dp` with volumetric efficiency `rated.eta_v`, so that
//!
//! ```text
//! V_disp = 2 pi rated.q / (rated.eta_v rated.n)
//! k_leak = rated.q (1 - rated.eta_v) / (rated.eta_v rated.dp)
//! ```
//!
//! # States, events and stepping
//!
//! The continuous state is the shaft angle `theta` (`dtheta/dt = n`), with the quadrature
//! `vol = int q dt`. The flow law has kinks where a piston starts or ends its stroke
//! (`sin(theta - phi_k)` changes sign) and where the relief valve cracks; each is an event
//! indicator, and the discrete mode (which pistons deliver, whether the relief valve is open)
//! switches there, so that within a mode `q` is smooth: the delivering pistons' `sin` terms
//! and a linear relief law. A fifth indicator, `2 pi - theta`, takes the angle back by one
//! revolution (a state change), so `theta` stays in `[0, 2 pi)`.
//!
//! Co-Simulation integrates this with the classical Runge-Kutta method (`stiff-ode`'s RK4)
//! at a fixed step of [`RK4_STEP_RAD`] of crank angle at the rated speed, the kinks located as
//! events. Why this, and not a closed-form step (`theta` advanced by `n0 h + n' h^2 / 2`, the
//! volume from the antiderivative of `max(0, sin)` and the exact integrals of leakage and
//! relief over ramps, [`closed_form_volume`], kept as the tests' reference):
//!
//! * One model for both interfaces: Model Exchange needs the derivatives, indicators and
//!   mode anyway, and with them Co-Simulation is the same equations integrated, not a second
//!   formula that must be kept in step.
//! * Between events `q` is analytic in time, so a fourth-order method with located kinks
//!   loses nothing measurable: against [`closed_form_volume`] over 0.1 s of pressure and
//!   speed ramps through every kink, in steps of 0.1, 2 and 20 ms, the volume differs by at
//!   most 5.5e-12 of itself and the angle by 2.7e-13 rad
//!   (`fmus/piston-pump/tests/simulation.rs` prints the figures).
//! * The system is not stiff (nothing feeds back into `theta`), so an implicit method buys
//!   nothing. Measured on 60 s at 2 ms steps with the pressure set at every step (release
//!   build): RK4 at 0.01 rad takes 1.6 s; at 0.003 rad 5.0 s for an error of 2.8e-14. Radau
//!   IIA with `vol` under error control at `rtol` 1e-10 differed by 1.2e-11 and took about
//!   the same time, but half of its steps were rejected and it failed (step limit) within a
//!   2 ms step after 23 s (53 s at `rtol` 1e-9).
//! * The Gauss-Legendre path of models without states cannot carry `theta` (the angle is a
//!   state that the integrand depends on), and across a kink a fixed quadrature is not exact
//!   either; the events are what keeps the kinks exact.

#![allow(non_snake_case)]
#![forbid(unsafe_code)]

use std::f64::consts::{PI, TAU};
use std::fmt;

use hybrid_model::{At, HybridModel, ModelResult, SolverChoice};
use serde::{Deserialize, Serialize};

use crate::fmu::table;

/// The rating of the pump (`rated.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Rated {
    /// Delivered flow at the rated speed and pressure, m^3/s.
    pub q: f64,
    /// Rated shaft speed, rad/s.
    pub n: f64,
    /// Rated pressure rise over the case pressure, Pa.
    pub dp: f64,
    /// Volumetric efficiency at the rated point, 1.
    pub eta_v: f64,
}

/// The relief valve at the pump outlet (`relief.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Relief {
    /// Whether the relief valve is fitted.
    pub on: bool,
    /// Cracking pressure over the case pressure, Pa.
    pub dp_crack: f64,
    /// Flow gain above the cracking pressure, m^3/(s Pa).
    pub k: f64,
}

/// Initial values (`init.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Init {
    /// Shaft angle at the start, rad (0: piston 0 at the start of its delivery stroke).
    pub theta: f64,
}

/// Every parameter, with the two calculated ones.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Rating.
    pub rated: Rated,
    /// Case (suction) pressure that leakage and relief flow return to, absolute, Pa.
    pub p_case: f64,
    /// Relief valve.
    pub relief: Relief,
    /// Initial values.
    pub init: Init,
    /// Displacement per revolution, all three pistons, m^3 (calculated).
    pub V_disp: f64,
    /// Leakage coefficient, m^3/(s Pa) (calculated).
    pub k_leak: f64,
}

/// Inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Delivery pressure, absolute, Pa.
    pub p: f64,
    /// Shaft speed, rad/s.
    pub n: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Delivered flow, m^3/s.
    pub q: f64,
    /// Delivered volume since the start, m^3.
    pub vol: f64,
    /// Shaft angle in `[0, 2 pi)`, rad.
    pub theta: f64,
    /// Displacement flow of the three pistons, m^3/s.
    pub q_disp: f64,
    /// Internal leakage to the case, m^3/s.
    pub q_leak: f64,
    /// Relief-valve flow to the case, m^3/s.
    pub q_relief: f64,
}

// `Variables` (parameters, inputs and outputs) with the value references and accessors that
// `build.rs` generates from `modelDescription.xml`.
hybrid_model::fmu_variables!();

/// Why the pump cannot start.
#[derive(Debug, Clone, PartialEq)]
pub enum PumpError {
    /// A parameter is out of its physical range.
    Parameter(String),
}

impl fmt::Display for PumpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PumpError::Parameter(m) => write!(f, "invalid parameter: {m}"),
        }
    }
}

impl std::error::Error for PumpError {}

/// Number of pistons.
pub const THROWS: usize = 3;

/// Crank phase of piston `k`, rad.
fn phase(k: usize) -> f64 {
    TAU * k as f64 / THROWS as f64
}

/// `F(phi) = int_0^phi max(0, sin u) du`: the delivery of one piston up to crank angle `phi`
/// (rad), 2 per revolution.
pub fn stroke_integral(phi: f64) -> f64 {
    let revolutions = (phi / TAU).floor();
    let r = phi - revolutions * TAU;
    2.0 * revolutions + if r < PI { 1.0 - r.cos() } else { 2.0 }
}

/// `sum_k max(0, sin(theta - phi_k))`: the displacement flow per unit of `n V_disp / 6`.
pub fn delivery_shape(theta: f64) -> f64 {
    (0..THROWS).map(|k| (theta - phase(k)).sin().max(0.0)).sum()
}

/// `sum_k F(theta - phi_k)`: the displaced volume per unit of `V_disp / 6`.
fn delivery_integral(theta: f64) -> f64 {
    (0..THROWS).map(|k| stroke_integral(theta - phase(k))).sum()
}

/// `int_0^h max(0, a + b t) dt`, exactly.
fn positive_part_integral(a: f64, b: f64, h: f64) -> f64 {
    let e = a + b * h;
    match (a > 0.0, e > 0.0) {
        (true, true) => 0.5 * (a + e) * h,
        (false, false) => 0.0,
        // One sign change: a triangle of height max(a, e) over the part where it is positive.
        _ => {
            let top = a.max(e);
            0.5 * top * top / b.abs()
        }
    }
}

/// The volume delivered over `h_s` seconds in closed form, m^3, from the angle `theta_rad`
/// with the inputs starting at `u` and changing at `dp_dt` (Pa/s) and `dn_dt` (rad/s^2):
/// the angle advances by `n0 h + n' h^2 / 2`, the displaced volume is `V_disp / 6` times the
/// change of `sum_k F(theta - phi_k)`, and leakage (linear in `p`) and relief (piecewise
/// linear) are integrated exactly along the pressure ramp. `params` with the calculated
/// parameters. The reference for the integrated quadrature.
pub fn closed_form_volume(
    params: &Parameters,
    theta_rad: f64,
    u: &Inputs,
    dp_dt: f64,
    dn_dt: f64,
    h_s: f64,
) -> f64 {
    let d_theta = h_s * (u.n + 0.5 * dn_dt * h_s);
    let displaced = params.V_disp / 6.0
        * (delivery_integral(theta_rad + d_theta) - delivery_integral(theta_rad));
    let gauge = u.p - params.p_case;
    let leaked = params.k_leak * h_s * (gauge + 0.5 * dp_dt * h_s);
    let r = params.relief;
    let relieved = if r.on {
        r.k * positive_part_integral(gauge - r.dp_crack, dp_dt, h_s)
    } else {
        0.0
    };
    displaced - leaked - relieved
}

/// Relative accuracy of the event times that Co-Simulation locates.
pub const EVENT_RTOL: f64 = 1e-10;

/// Crank angle per RK4 step of Co-Simulation at the rated speed, rad (66 us at 1450 rpm).
pub const RK4_STEP_RAD: f64 = 1e-2;

/// Event indicator of the revolution wrap, after the three pistons'.
const Z_WRAP: usize = THROWS;
/// Event indicator of the relief valve.
const Z_RELIEF: usize = THROWS + 1;
/// Index of `vol` among the quadratures.
const Q_VOL: usize = 0;
/// Indices of `p` and `n` in [`HybridModel::INPUTS`].
const U_P: usize = 0;
const U_N: usize = 1;

/// The discrete mode: which pistons deliver, and whether the relief valve passes flow.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PumpMode {
    /// Piston `k` is on its delivery stroke (`sin(theta - phi_k) > 0`).
    pub delivering: [bool; THROWS],
    /// The relief valve is open (`p - p_case > relief.dp_crack`, with `relief.on`).
    pub relief_open: bool,
}

/// Whether a piston at crank angle `a_rad` delivers: `sin a > 0`, or `sin a = 0` at the start
/// of its stroke (`cos a > 0`, the shaft turns forward).
fn delivers(a_rad: f64) -> bool {
    let s = a_rad.sin();
    s > 0.0 || (s == 0.0 && a_rad.cos() > 0.0)
}

/// The flows at angle `theta_rad` and inputs `u` in `mode` (within the mode, smooth), m^3/s:
/// displacement, leakage, relief.
fn flows(params: &Parameters, mode: &PumpMode, theta_rad: f64, u: &Inputs) -> (f64, f64, f64) {
    let shape: f64 = (0..THROWS)
        .filter(|&k| mode.delivering[k])
        .map(|k| (theta_rad - phase(k)).sin())
        .sum();
    let q_disp = u.n * params.V_disp / 6.0 * shape;
    let q_leak = params.k_leak * (u.p - params.p_case);
    let r = params.relief;
    let q_relief = if r.on && mode.relief_open {
        r.k * (u.p - params.p_case - r.dp_crack)
    } else {
        0.0
    };
    (q_disp, q_leak, q_relief)
}

/// The pump: parameters (with the calculated ones) and inputs as set, and the discrete mode.
/// The angle and the delivered volume are the simulation's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pump {
    /// Parameters, inputs, and outputs as last written.
    vars: Variables,
    /// The discrete mode.
    mode: PumpMode,
}

impl Parameters {
    /// The parameters with the calculated ones (`V_disp`, `k_leak`) filled in from the rating.
    pub fn with_calculated(mut self) -> Result<Self, PumpError> {
        let r = self.rated;
        let bad = |m: String| Err(PumpError::Parameter(m));
        if !(r.q > 0.0 && r.n > 0.0 && r.dp > 0.0) {
            return bad(format!(
                "rated.q = {} m3/s, rated.n = {} rad/s and rated.dp = {} Pa must be positive",
                r.q, r.n, r.dp
            ));
        }
        if !(r.eta_v > 0.0 && r.eta_v <= 1.0) {
            return bad(format!("rated.eta_v = {} must lie in (0, 1]", r.eta_v));
        }
        if self.relief.on && !(self.relief.k >= 0.0 && self.relief.dp_crack > 0.0) {
            return bad(format!(
                "relief.dp_crack = {} Pa must be positive and relief.k = {} m3/(s Pa) not negative",
                self.relief.dp_crack, self.relief.k
            ));
        }
        if !self.init.theta.is_finite() {
            return bad("init.theta must be finite".into());
        }
        self.V_disp = TAU * r.q / (r.eta_v * r.n);
        self.k_leak = r.q * (1.0 - r.eta_v) / (r.eta_v * r.dp);
        Ok(self)
    }
}

impl Pump {
    /// The parameters, with the calculated ones.
    pub fn params(&self) -> &Parameters {
        &self.vars.params
    }

    /// The discrete mode.
    pub fn pump_mode(&self) -> PumpMode {
        self.mode
    }

    /// The inputs in the order of [`HybridModel::INPUTS`].
    fn inputs_of(u: &[f64]) -> Inputs {
        Inputs {
            p: u[U_P],
            n: u[U_N],
        }
    }

    /// The mode at angle `theta_rad` and delivery pressure `p_pa`.
    fn mode_at(&self, theta_rad: f64, p_pa: f64) -> PumpMode {
        let p = &self.vars.params;
        PumpMode {
            delivering: std::array::from_fn(|k| delivers(theta_rad - phase(k))),
            relief_open: p.relief.on && p_pa - p.p_case - p.relief.dp_crack > 0.0,
        }
    }

    /// The outputs at angle `theta_rad` with the inputs `u`, in the current mode (`vol` is
    /// the caller's).
    pub fn outputs_at(&self, theta_rad: f64, u: &Inputs) -> Outputs {
        let (q_disp, q_leak, q_relief) = flows(&self.vars.params, &self.mode, theta_rad, u);
        Outputs {
            q: q_disp - q_leak - q_relief,
            vol: 0.0,
            theta: theta_rad,
            q_disp,
            q_leak,
            q_relief,
        }
    }

    /// Time derivative of the delivered flow, m^3/s^2, at angle `theta_rad` with the
    /// pressure changing at `dp_dt` (Pa/s) and the speed at `dn_dt` (rad/s^2): the ripple,
    /// `n^2 V_disp / 6` times the sum of `cos(theta - phi_k)` over the delivering pistons, the
    /// speed change, and the pressure dependence of leakage and relief.
    pub fn flow_rate_of_change(&self, theta_rad: f64, u: &Inputs, dp_dt: f64, dn_dt: f64) -> f64 {
        let (by_theta, [by_p, by_n]) = self.flow_partials(theta_rad, u)[0];
        u.n * by_theta + by_p * dp_dt + by_n * dn_dt
    }

    /// The partial derivatives of `[q, q_disp, q_leak, q_relief]` at angle `theta_rad` and
    /// inputs `u` in the current mode, each as (by `theta` (m^3/(s rad)), by `[p, n]`
    /// (m^3/(s Pa), m^3/rad)): the derivatives of [`flows`] within the mode.
    fn flow_partials(&self, theta_rad: f64, u: &Inputs) -> [(f64, [f64; 2]); 4] {
        let p = &self.vars.params;
        let delivering = (0..THROWS).filter(|&k| self.mode.delivering[k]);
        let slope: f64 = delivering
            .clone()
            .map(|k| (theta_rad - phase(k)).cos())
            .sum();
        let shape: f64 = delivering.map(|k| (theta_rad - phase(k)).sin()).sum();
        let relief_gain = if p.relief.on && self.mode.relief_open {
            p.relief.k
        } else {
            0.0
        };
        let disp = (u.n * p.V_disp / 6.0 * slope, [0.0, p.V_disp / 6.0 * shape]);
        let leak = (0.0, [p.k_leak, 0.0]);
        let relief = (0.0, [relief_gain, 0.0]);
        let q = (disp.0, [-leak.1[0] - relief.1[0], disp.1[1]]);
        [q, disp, leak, relief]
    }

    /// Recomputes the calculated parameters after a parameter changed (NaN while the
    /// parameters are invalid: initialization then refuses them).
    fn recalculate(&mut self) {
        match self.vars.params.with_calculated() {
            Ok(p) => self.vars.params = p,
            Err(_) => {
                self.vars.params.V_disp = f64::NAN;
                self.vars.params.k_leak = f64::NAN;
            }
        }
    }
}

impl HybridModel<1> for Pump {
    const DESCRIPTION: &'static hybrid_model::Description = &table::DESCRIPTION;
    const INPUTS: &'static [u32] = &[vr::p, vr::n];
    const N_QUAD: usize = 1;
    type Mode = PumpMode;

    fn new() -> Self {
        let mut pump = Self {
            vars: Variables::start_values(),
            mode: PumpMode::default(),
        };
        pump.recalculate();
        pump
    }

    fn get_real(&self, vr: u32) -> Option<f64> {
        self.vars.get_real(vr)
    }

    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult<()> {
        if vr == vr::V_disp || vr == vr::k_leak || !self.vars.set_real(vr, value) {
            return Err(format!("value reference {vr} is not a settable Real"));
        }
        self.recalculate();
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Option<bool> {
        self.vars.get_boolean(vr)
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult<()> {
        if !self.vars.set_boolean(vr, value) {
            return Err(format!("value reference {vr} is not a settable Boolean"));
        }
        self.recalculate();
        Ok(())
    }

    /// At `init.theta` (taken into `[0, 2 pi)`), in the mode of that angle and pressure.
    fn initialize(&mut self, _t0_s: f64, u: &[f64]) -> ModelResult<[f64; 1]> {
        self.vars.params = self
            .vars
            .params
            .with_calculated()
            .map_err(|e| e.to_string())?;
        let theta = wrapped(self.vars.params.init.theta);
        self.mode = self.mode_at(theta, u[U_P]);
        Ok([theta])
    }

    /// One radian.
    fn nominals(&self) -> [f64; 1] {
        [1.0]
    }

    /// One piston's stroke volume, `V_disp / 3`.
    fn quadrature_nominals(&self) -> [f64; hybrid_model::model::MAX_QUAD] {
        let v = self.vars.params.V_disp / 3.0;
        [if v.is_finite() && v > 0.0 { v } else { 1.0 }; hybrid_model::model::MAX_QUAD]
    }

    /// `dtheta/dt = n`, `dvol/dt = q` in the current mode.
    fn derivatives(&self, at: &At<'_, 1>, dy: &mut [f64; 1], dq: &mut [f64]) {
        let u = Self::inputs_of(at.u);
        dy[0] = u.n;
        if let Some(d) = dq.get_mut(Q_VOL) {
            let (q_disp, q_leak, q_relief) = flows(&self.vars.params, &self.mode, at.y[0], &u);
            *d = q_disp - q_leak - q_relief;
        }
    }

    /// `dtheta/dt = n` by `n`; `dvol/dt = q` as in [`output_jacobian`](HybridModel::output_jacobian).
    fn jacobian(&self, at: &At<'_, 1>, jac: &mut hybrid_model::Jacobian<1>) -> bool {
        jac.dy_du[0][U_N] = 1.0;
        let rows = self.flow_partials(at.y[0], &Self::inputs_of(at.u));
        jac.dq_dy[Q_VOL][0] = rows[0].0;
        jac.dq_du[Q_VOL][..2].copy_from_slice(&rows[0].1);
        true
    }

    /// The flows of [`Pump::flow_partials`]; `theta` is the state.
    fn output_jacobian(
        &self,
        at: &At<'_, 1>,
        emit: &mut impl FnMut(u32, &hybrid_model::OutputPartials<1>),
    ) -> bool {
        let rows = self.flow_partials(at.y[0], &Self::inputs_of(at.u));
        for (vr, (dy, du)) in [vr::q, vr::q_disp, vr::q_leak, vr::q_relief]
            .into_iter()
            .zip(rows)
        {
            let mut row = hybrid_model::OutputPartials {
                dy: [dy],
                ..Default::default()
            };
            row.du[..2].copy_from_slice(&du);
            emit(vr, &row);
        }
        true
    }

    /// `sin(theta - phi_k)` for the three pistons, `2 pi - theta`, and the pressure over the
    /// cracking pressure (1 without relief valve).
    fn event_indicators(&self, at: &At<'_, 1>, z: &mut [f64]) {
        let theta = at.y[0];
        let p = &self.vars.params;
        for (k, zk) in z.iter_mut().take(THROWS).enumerate() {
            *zk = (theta - phase(k)).sin();
        }
        if let Some(zw) = z.get_mut(Z_WRAP) {
            *zw = TAU - theta;
        }
        if let Some(zr) = z.get_mut(Z_RELIEF) {
            *zr = if p.relief.on {
                at.u[U_P] - p.p_case - p.relief.dp_crack
            } else {
                1.0
            };
        }
    }

    /// Takes `theta` back into `[0, 2 pi)` (by one revolution at the wrap event) and sets the
    /// mode from the signs at the point; where an indicator that fired is exactly zero, from
    /// the direction of the crossing (a piston's `cos`, the relief valve's previous side).
    fn update(
        &mut self,
        _t_s: f64,
        u: &[f64],
        y: &mut [f64; 1],
        fired: &[bool],
    ) -> ModelResult<bool> {
        let before = y[0];
        if fired.get(Z_WRAP).copied().unwrap_or(false) && y[0] > PI {
            y[0] = (y[0] - TAU).max(0.0);
        }
        y[0] = wrapped(y[0]);
        let was_open = self.mode.relief_open;
        self.mode = self.mode_at(y[0], u[U_P]);
        // A crossing located exactly on the cracking pressure (a pressure ramp meets it
        // exactly): the valve goes to the other side.
        let p = &self.vars.params;
        if fired.get(Z_RELIEF).copied().unwrap_or(false)
            && p.relief.on
            && u[U_P] - p.p_case - p.relief.dp_crack == 0.0
        {
            self.mode.relief_open = !was_open;
        }
        Ok(y[0] != before)
    }

    fn mode(&self) -> PumpMode {
        self.mode
    }

    /// The mode's four flags as bits.
    fn mode_code(&self) -> f64 {
        let mut bits = u8::from(self.mode.relief_open) << THROWS;
        for (k, &d) in self.mode.delivering.iter().enumerate() {
            bits |= u8::from(d) << k;
        }
        f64::from(bits)
    }

    fn outputs(&self, at: &At<'_, 1>, emit: &mut impl FnMut(u32, f64)) {
        let o = self.outputs_at(at.y[0], &Self::inputs_of(at.u));
        emit(vr::q, o.q);
        emit(vr::theta, o.theta);
        emit(vr::q_disp, o.q_disp);
        emit(vr::q_leak, o.q_leak);
        emit(vr::q_relief, o.q_relief);
        if let Some(&v) = at.quad.get(Q_VOL) {
            emit(vr::vol, v);
        }
    }

    /// RK4 at [`RK4_STEP_RAD`] of crank angle at the rated speed (see the module
    /// documentation).
    fn solver(&self) -> SolverChoice {
        SolverChoice::Rk4 {
            h_s: RK4_STEP_RAD / self.vars.params.rated.n,
            rtol: EVENT_RTOL,
        }
    }

    /// Refuses a negative shaft speed (the layer refuses ramps that would reach one).
    fn begin_step(&mut self, at: &At<'_, 1>, _h_s: f64) -> ModelResult<()> {
        let n = at.u[U_N];
        if n.is_nan() || n < 0.0 {
            return Err(format!("the shaft speed {n} rad/s must not be negative"));
        }
        Ok(())
    }
}

/// `theta_rad` taken into `[0, 2 pi)`.
fn wrapped(theta_rad: f64) -> f64 {
    let w = theta_rad.rem_euclid(TAU);
    if w < TAU { w } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> Parameters {
        Variables::start_values().params
    }

    #[test]
    fn stroke_integral_is_the_integral_of_the_half_sine() {
        // Midpoint rule on a fine grid against the closed form, over several revolutions.
        let n = 200_000;
        let end = 3.7 * TAU;
        let d = end / n as f64;
        let numeric: f64 = (0..n)
            .map(|i| ((i as f64 + 0.5) * d).sin().max(0.0) * d)
            .sum();
        assert!((numeric - stroke_integral(end)).abs() < 1e-7);
        assert_eq!(stroke_integral(0.0), 0.0);
        assert!((stroke_integral(TAU) - 2.0).abs() < 1e-15);
        assert!((stroke_integral(-TAU) + 2.0).abs() < 1e-15);
    }

    #[test]
    fn ripple_of_three_half_sines() {
        let samples: Vec<f64> = (0..36_000)
            .map(|i| delivery_shape(i as f64 * TAU / 36_000.0))
            .collect();
        let max = samples.iter().cloned().fold(f64::MIN, f64::max);
        let min = samples.iter().cloned().fold(f64::MAX, f64::min);
        let mean = samples.iter().sum::<f64>() / samples.len() as f64;
        assert!((max - 1.0).abs() < 1e-6, "{max}");
        assert!((min - (PI / 6.0).cos()).abs() < 1e-6, "{min}");
        assert!((mean - 3.0 / PI).abs() < 1e-6, "{mean}");
    }

    type Sim = hybrid_model::Simulation<Pump, 1>;

    /// A pump at the inputs `u`, initialized.
    fn pump(u: &Inputs, relief: Option<Relief>, eta_v: f64) -> Sim {
        let mut sim = Sim::new();
        sim.set_real(vr::p, u.p).unwrap();
        sim.set_real(vr::n, u.n).unwrap();
        sim.set_real(vr::rated_eta_v, eta_v).unwrap();
        if let Some(r) = relief {
            sim.set_boolean(vr::relief_on, r.on).unwrap();
            sim.set_real(vr::relief_dp_crack, r.dp_crack).unwrap();
            sim.set_real(vr::relief_k, r.k).unwrap();
        }
        sim.initialize().unwrap();
        sim
    }

    #[test]
    fn rating_is_met() {
        let p = defaults();
        let u = Inputs {
            p: p.p_case + p.rated.dp,
            n: p.rated.n,
        };
        let mut sim = pump(&u, None, p.rated.eta_v);
        // One revolution in 1000 steps: the mean delivered flow is the rated flow.
        let period = TAU / u.n;
        for _ in 0..1000 {
            sim.do_step(period / 1000.0).unwrap();
        }
        let mean = sim.quadratures()[0] / period;
        assert!((mean / p.rated.q - 1.0).abs() < 1e-9, "{mean}");
        let theta = sim.states()[0];
        assert!(theta.abs() < 1e-9 || (theta - TAU).abs() < 1e-9, "{theta}");
        assert!((0.0..TAU).contains(&theta));
    }

    #[test]
    fn step_volume_is_the_integral_of_the_flow() {
        let p = defaults().with_calculated().unwrap();
        let u0 = Inputs { p: 5e6, n: 100.0 };
        let (dp_dt, dn_dt, h) = (2e8, 3e3, 0.02);
        let mut sim = pump(&u0, None, p.rated.eta_v);
        sim.set_input_rate(vr::p, 1, dp_dt).unwrap();
        sim.set_input_rate(vr::n, 1, dn_dt).unwrap();
        sim.do_step(h).unwrap();
        let exact = closed_form_volume(&p, 0.0, &u0, dp_dt, dn_dt, h);
        let vol = sim.quadratures()[0];
        assert!((exact - vol).abs() < 1e-9 * exact.abs(), "{exact} vs {vol}");
        // The angle advanced by n0 h + n' h^2 / 2 (2.6 rad, no wrap).
        let theta = sim.states()[0];
        assert!(
            (theta - (u0.n * h + 0.5 * dn_dt * h * h)).abs() < 1e-13,
            "{theta}"
        );
        // Two kinks were crossed: piston 2 ended its stroke, piston 1 began one.
        assert!(sim.last_switches().count() >= 2);
    }

    #[test]
    fn relief_integral_is_exact_across_cracking() {
        let p = defaults();
        let relief = Relief {
            on: true,
            dp_crack: 1e6,
            k: 1e-10,
        };
        let u = Inputs {
            p: p.p_case,
            n: 0.0,
        };
        // No leakage, no speed.
        let mut sim = pump(&u, Some(relief), 1.0);
        // Gauge pressure from 0 to 3 MPa over 1 s: the relief passes k * (2 MPa)^2 / 2 / (3 MPa/s).
        sim.set_input_rate(vr::p, 1, 3e6).unwrap();
        sim.do_step(1.0).unwrap();
        let expected = -1e-10 * 0.5 * 2e6 * 2e6 / 3e6;
        let vol = sim.quadratures()[0];
        assert!((vol - expected).abs() < 1e-15, "{vol}");
        assert!(sim.model().pump_mode().relief_open);
    }

    #[test]
    fn refuses_bad_ratings_and_negative_speed() {
        let mut p = defaults();
        p.rated.eta_v = 1.5;
        assert!(p.with_calculated().is_err());
        let mut sim = Sim::new();
        sim.set_real(vr::rated_eta_v, 1.5).unwrap();
        assert!(sim.initialize().is_err());
        assert!(sim.get_real(vr::V_disp).is_ok_and(f64::is_nan));
        let u = Inputs { p: 1e5, n: 1.0 };
        let mut sim = pump(&u, None, 0.95);
        sim.set_input_rate(vr::n, 1, -100.0).unwrap();
        assert!(matches!(
            sim.do_step(0.1),
            Err(hybrid_model::StepError::Refused(_))
        ));
    }
}
