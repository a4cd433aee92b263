//! The pressure node of the paper's test rig (Section 4.1, Fig. 7): the line between the pump,
//! the bypass needle valve and the test valve, with the pump's gas-charged accumulator on it.
//! Pure Rust: no `unsafe`, no FFI.
//!
//! # Equations
//!
//! The node stores liquid by compressing the liquid in the line (volume `line.V`, bulk modulus
//! `fluid.beta`) and, above the precharge pressure `gas.p_pre`, by compressing the gas of the
//! accumulator (volume `gas.V_0` at precharge, polytropic `p V^n = const`). With the stored
//! volume `S` counted from the state at the precharge pressure:
//!
//! ```text
//! S(p) = line.V (p - p_pre) / beta + [p > p_pre] V_0 (1 - (p_pre / p)^(1/n))
//! C(p) = dS/dp = line.V / beta + [p > p_pre] V_gas(p) / (n p),  V_gas = V_0 (p_pre / p)^(1/n)
//! dS/dt = q_in - q_out1 - q_out2 - dq_dp (p - p_0)
//! ```
//!
//! `p_0` is the node pressure at the start of the communication step. The last term is the
//! linearly implicit coupling: an importer that knows how the outflows depend on the node
//! pressure (`dq_dp = d(q_out1 + q_out2)/dp`, e.g. from the directional derivatives of the
//! valves) passes it, and the node takes the outflows as `q_out1 + q_out2 + dq_dp (p - p_0)`
//! within the step. With `dq_dp = 0` the flows are held (or ramped) as given. The liquid in
//! the accumulator is taken as incompressible (its volume is at most `V_0`, against the line's
//! hundreds of cm^3 it is negligible).
//!
//! Below the precharge pressure the node is the line alone: with the defaults `C = line.V /
//! beta` is 2300 times smaller than just above it, and the node's time constant `C / dq_dp`
//! drops to tens of microseconds against the valves. The state is `S` (not `p`), so the balance of volumes is
//! exact: over every step `vol_in - vol_out = S(end) - S(start)`.
//!
//! # States, events and stepping
//!
//! The continuous state is `S` (not `p`), with the quadrature `vol_in = int q_in dt`, so the
//! balance of volumes is exact: `vol_out` is defined as `vol_in - vol_stored`, and the volume
//! the outflows and the linearisation term take is what the state lost. The one event
//! indicator is `S` itself (with gas): where it changes sign the gas starts or stops taking
//! liquid and `C` jumps, so the integrator restarts there.
//!
//! * **Model Exchange**: `dS/dt = q_in - q_out1 - q_out2`, the outflows as the importer's
//!   integrator gives them at each point (it couples the node, so no linearisation term and
//!   `dq_dp` is not used).
//! * **Co-Simulation**: at the start of each step ([`HybridModel::begin_step`]) the node
//!   samples its pressure `p_0` (with `dq_dp > 0`); over the step the derivative carries the
//!   term `- dq_dp (p - p_0)`, integrated with the L-stable Radau IIA method of `stiff-ode`
//!   (error weights on `S` of the line's volume per 0.1 MPa). A step at whose end the pressure
//!   would be zero or below is refused ([`HybridModel::check`]). Between steps the derivative,
//!   and with it `fmi2GetRealOutputDerivatives`, keeps the last step's `p_0`: the outflows the
//!   valves report at the new pressure are `q_out1 + q_out2 + dq_dp (p - p_0)` to first order,
//!   so a master that extrapolates `p` into the next step, where it passes those outflows, follows
//!   the coupled slope. Sampling `p_0` at the communication point instead would give the slope of
//!   held outflows, which the next step does not have once the master updates them.
//!
//! `p(S)` is inverted with Newton's method in `u = (p_pre / p)^(1/n)`, where `S` is convex and
//! decreasing, from a starting point left of the root (monotone convergence).

#![allow(non_snake_case)]
#![forbid(unsafe_code)]

use std::fmt;

use hybrid_model::{At, HybridModel, ModelResult, SolverChoice};
use serde::{Deserialize, Serialize};

use crate::fmu::table;

/// The accumulator's gas (`gas.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Gas {
    /// Precharge pressure, absolute, Pa.
    pub p_pre: f64,
    /// Gas volume at the precharge pressure (the accumulator's size), m^3.
    pub V_0: f64,
    /// Polytropic exponent, 1.
    pub n: f64,
}

/// The connecting line (`line.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// Liquid volume of the line and the ports it connects, m^3.
    pub V: f64,
}

/// Fluid properties (`fluid.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Fluid {
    /// Bulk modulus, Pa.
    pub beta: f64,
}

/// Initial values (`init.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Init {
    /// Node pressure at the start, absolute, Pa.
    pub p: f64,
}

/// Numerical settings (`solver.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Solver {
    /// Relative tolerance of the integrator, 1.
    pub rtol: f64,
}

/// Every parameter.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Gas.
    pub gas: Gas,
    /// Line.
    pub line: Line,
    /// Fluid.
    pub fluid: Fluid,
    /// Initial values.
    pub init: Init,
    /// Solver settings.
    pub solver: Solver,
}

/// Inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Flow into the node (the pump), m^3/s.
    pub q_in: f64,
    /// First flow out of the node (the test valve's inlet flow), m^3/s.
    pub q_out1: f64,
    /// Second flow out of the node (the bypass), m^3/s.
    pub q_out2: f64,
    /// Sensitivity of `q_out1 + q_out2` to the node pressure, m^3/(s Pa).
    pub dq_dp: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Node pressure, absolute, Pa.
    pub p: f64,
    /// Liquid stored since the start, m^3.
    pub vol_stored: f64,
    /// Volume taken in through `q_in` since the start, m^3.
    pub vol_in: f64,
    /// Volume given out since the start (both outflows and the linearisation term), m^3.
    pub vol_out: f64,
    /// Gas volume of the accumulator, m^3.
    pub V_gas: f64,
    /// Compliance `dS/dp` of the node, m^3/Pa.
    pub C: f64,
}

// `Variables` (parameters, inputs and outputs) with the value references and accessors that
// `build.rs` generates from `modelDescription.xml`.
hybrid_model::fmu_variables!();

/// Why the node cannot start or step.
#[derive(Debug, Clone, PartialEq)]
pub enum NodeError {
    /// A parameter is out of its physical range.
    Parameter(String),
    /// The step cannot be computed or leads to an impossible state.
    Step(String),
}

impl fmt::Display for NodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NodeError::Parameter(m) => write!(f, "invalid parameter: {m}"),
            NodeError::Step(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for NodeError {}

/// The pressure-volume law of the node (no state): `S(p)`, `p(S)`, `C(p)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Storage {
    /// `line.V / beta`, m^3/Pa.
    c_line: f64,
    /// Precharge pressure, Pa.
    p_pre: f64,
    /// Gas volume at precharge, m^3.
    v_0: f64,
    /// Polytropic exponent.
    n: f64,
}

impl Storage {
    /// The law for these parameters (checked).
    pub fn new(p: &Parameters) -> Result<Self, NodeError> {
        let bad = |m: String| Err(NodeError::Parameter(m));
        if !(p.line.V > 0.0 && p.fluid.beta > 0.0) {
            return bad(format!(
                "line.V = {} m3 and fluid.beta = {} Pa must be positive",
                p.line.V, p.fluid.beta
            ));
        }
        if !(p.gas.p_pre > 0.0 && p.gas.V_0 >= 0.0 && p.gas.n >= 1.0) {
            return bad(format!(
                "gas.p_pre = {} Pa must be positive, gas.V_0 = {} m3 not negative, gas.n = {} at least 1",
                p.gas.p_pre, p.gas.V_0, p.gas.n
            ));
        }
        Ok(Self {
            c_line: p.line.V / p.fluid.beta,
            p_pre: p.gas.p_pre,
            v_0: p.gas.V_0,
            n: p.gas.n,
        })
    }

    /// Whether there is gas at all.
    pub fn has_gas(&self) -> bool {
        self.v_0 > 0.0
    }

    /// Stored volume at pressure `p_pa`, m^3.
    pub fn stored(&self, p_pa: f64) -> f64 {
        let line = self.c_line * (p_pa - self.p_pre);
        if self.has_gas() && p_pa > self.p_pre {
            line + self.v_0 * (1.0 - (self.p_pre / p_pa).powf(1.0 / self.n))
        } else {
            line
        }
    }

    /// Gas volume at pressure `p_pa`, m^3.
    pub fn gas_volume(&self, p_pa: f64) -> f64 {
        if p_pa > self.p_pre {
            self.v_0 * (self.p_pre / p_pa).powf(1.0 / self.n)
        } else {
            self.v_0
        }
    }

    /// Compliance `dS/dp` at pressure `p_pa`, m^3/Pa.
    pub fn compliance(&self, p_pa: f64) -> f64 {
        if self.has_gas() && p_pa > self.p_pre {
            self.c_line + self.gas_volume(p_pa) / (self.n * p_pa)
        } else {
            self.c_line
        }
    }

    /// `dp/dS` at pressure `p_pa`, Pa/m^3: `1 / C(p)` on either branch of [`pressure`](Self::pressure).
    pub fn pressure_slope(&self, p_pa: f64) -> f64 {
        1.0 / self.compliance(p_pa)
    }

    /// `dV_gas/dp` (m^3/Pa) and `dC/dp` (m^3/Pa^2) at pressure `p_pa`, as
    /// [`gas_volume`](Self::gas_volume) and [`compliance`](Self::compliance) compute them:
    /// above precharge `dV_gas/dp = -V_gas / (n p)` and `dC/dp = -(1 + 1/n) V_gas / (n p^2)`,
    /// zero below.
    pub fn gas_volume_and_compliance_slopes(&self, p_pa: f64) -> (f64, f64) {
        if p_pa <= self.p_pre {
            return (0.0, 0.0);
        }
        let dv_dp = -self.gas_volume(p_pa) / (self.n * p_pa);
        let dc_dp = if self.has_gas() {
            (1.0 + 1.0 / self.n) * dv_dp / p_pa
        } else {
            0.0
        };
        (dv_dp, dc_dp)
    }

    /// The pressure at which the stored volume is `s_m3`, Pa.
    ///
    /// Below precharge `S` is linear. Above it, with `u = (p_pre / p)^(1/n)` in `(0, 1)`,
    /// `f(u) = c_line p_pre (u^-n - 1) + V_0 (1 - u)` is convex and decreasing, and
    /// `f(u) = S` is solved by Newton's method from the larger of two points where `f >= S`
    /// (the gas-only estimate `1 - S / V_0` and the line-only one), so the iterates rise
    /// monotonically to the root.
    pub fn pressure(&self, s_m3: f64) -> f64 {
        if s_m3 <= 0.0 || !self.has_gas() {
            return self.p_pre + s_m3 / self.c_line;
        }
        let (a, n) = (self.c_line * self.p_pre, self.n);
        let f = |u: f64| a * (u.powf(-n) - 1.0) + self.v_0 * (1.0 - u) - s_m3;
        let df = |u: f64| -n * a * u.powf(-n - 1.0) - self.v_0;
        let u_gas = 1.0 - s_m3 / self.v_0;
        let u_line = (a / (s_m3 + a)).powf(1.0 / n);
        let mut u = u_gas.max(u_line);
        for _ in 0..100 {
            let step = f(u) / df(u);
            u -= step;
            if step.abs() <= 1e-15 * u {
                break;
            }
        }
        self.p_pre * u.powf(-n)
    }
}

/// Index of `vol_in` among the quadratures.
const Q_VOL_IN: usize = 0;
/// Index of `dq_dp` in [`HybridModel::INPUTS`].
const U_DQ_DP: usize = 3;

/// The node: parameters and inputs as set, the pressure-volume law, and what the discrete
/// part of the model holds (the linearisation point of the current Co-Simulation step, the
/// gas mode). The state `S` and the quadrature `vol_in` are the simulation's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Node {
    /// Parameters, inputs, and outputs as last written.
    vars: Variables,
    /// The pressure-volume law, from initialization (and restore) on.
    #[serde(skip)]
    storage: Option<Storage>,
    /// Co-Simulation with `dq_dp > 0`: the node pressure at the start of the current step, Pa,
    /// where the outflows are linearised. `None`: no linearisation term.
    p_step_start: Option<f64>,
    /// Whether the gas takes liquid (`S > 0`, with an accumulator).
    gas: bool,
}

impl Node {
    /// The parameters.
    pub fn params(&self) -> &Parameters {
        &self.vars.params
    }

    /// The pressure-volume law (`None` before initialization).
    pub fn storage(&self) -> Option<&Storage> {
        self.storage.as_ref()
    }

    /// The node pressure at the stored volume `s_m3` (`S`), Pa; NaN before initialization.
    pub fn pressure(&self, s_m3: f64) -> f64 {
        self.storage.map_or(f64::NAN, |st| st.pressure(s_m3))
    }

    /// `dp/dt` at the stored volume `s_m3` for the flows `u` (`[q_in, q_out1, q_out2]`, m^3/s)
    /// without the linearisation term, Pa/s.
    pub fn pressure_rate(&self, s_m3: f64, u: &[f64]) -> f64 {
        let Some(st) = &self.storage else {
            return f64::NAN;
        };
        (u[0] - u[1] - u[2]) / st.compliance(st.pressure(s_m3))
    }

    /// Checks the parameters and builds the pressure-volume law.
    fn checked_storage(p: &Parameters) -> Result<Storage, NodeError> {
        let storage = Storage::new(p)?;
        if p.init.p.is_nan() || p.init.p <= 0.0 {
            return Err(NodeError::Parameter(format!(
                "init.p = {} Pa must be positive (absolute)",
                p.init.p
            )));
        }
        if !(p.solver.rtol > 0.0 && p.solver.rtol <= 1e-2) {
            return Err(NodeError::Parameter(format!(
                "solver.rtol = {} must lie in (0, 1e-2]",
                p.solver.rtol
            )));
        }
        Ok(storage)
    }
}

impl HybridModel<1> for Node {
    const DESCRIPTION: &'static hybrid_model::Description = &table::DESCRIPTION;
    /// The flows and `dq_dp`. `dq_dp` is an input here so that the integrator's continuation
    /// key sees it change; the rig's master holds it over a step.
    const INPUTS: &'static [u32] = &[vr::q_in, vr::q_out1, vr::q_out2, vr::dq_dp];
    const N_QUAD: usize = 1;
    /// Whether the gas takes liquid.
    type Mode = bool;

    fn new() -> Self {
        Self {
            vars: Variables::start_values(),
            storage: None,
            p_step_start: None,
            gas: false,
        }
    }

    hybrid_model::delegate_variables!(vars);

    /// The importer's tolerance is the integrator's `solver.rtol`.
    fn set_tolerance(&mut self, rtol: f64) -> ModelResult<()> {
        if !(rtol > 0.0 && rtol <= 1e-2) {
            return Err(format!("tolerance = {rtol} must lie in (0, 1e-2]"));
        }
        self.vars.params.solver.rtol = rtol;
        Ok(())
    }

    /// `S` at `init.p`.
    fn initialize(&mut self, _t0_s: f64, _u: &[f64]) -> ModelResult<[f64; 1]> {
        let storage = Self::checked_storage(&self.vars.params).map_err(|e| e.to_string())?;
        let s = storage.stored(self.vars.params.init.p);
        self.storage = Some(storage);
        self.p_step_start = None;
        self.gas = storage.has_gas() && s > 0.0;
        Ok([s])
    }

    fn restored(&mut self) -> ModelResult<()> {
        self.storage = Self::checked_storage(&self.vars.params).ok();
        Ok(())
    }

    /// The volume per 0.1 MPa of the line alone, m^3.
    fn nominals(&self) -> [f64; 1] {
        let p = &self.vars.params;
        let v = p.line.V / p.fluid.beta * 1e5;
        [if v.is_finite() && v > 0.0 { v } else { 1.0 }]
    }

    /// The declared nominal of `vol_in`.
    fn quadrature_nominals(&self) -> [f64; hybrid_model::model::MAX_QUAD] {
        let v = table::DESCRIPTION
            .real(vr::vol_in)
            .map_or(1.0, |v| v.nominal);
        [v; hybrid_model::model::MAX_QUAD]
    }

    /// `dS/dt` (with the linearisation term in a Co-Simulation step with `dq_dp > 0`) and
    /// `dvol_in/dt = q_in`.
    fn derivatives(&self, at: &At<'_, 1>, dy: &mut [f64; 1], dq: &mut [f64]) {
        let u = at.u;
        let linearised = self
            .p_step_start
            .map_or(0.0, |p_0| u[U_DQ_DP] * (self.pressure(at.y[0]) - p_0));
        dy[0] = u[0] - u[1] - u[2] - linearised;
        if let Some(d) = dq.get_mut(Q_VOL_IN) {
            *d = u[0];
        }
    }

    /// `dS/dt` by the flows, and by `S` and `dq_dp` through the linearisation term;
    /// `dvol_in/dt = q_in` by `q_in`.
    fn jacobian(&self, at: &At<'_, 1>, jac: &mut hybrid_model::Jacobian<1>) -> bool {
        let Some(st) = &self.storage else {
            return false;
        };
        jac.dy_du[0][..3].copy_from_slice(&[1.0, -1.0, -1.0]);
        if let Some(p_0) = self.p_step_start {
            let p = st.pressure(at.y[0]);
            jac.dy_dy[0][0] = -at.u[U_DQ_DP] * st.pressure_slope(p);
            jac.dy_du[0][U_DQ_DP] = -(p - p_0);
        }
        jac.dq_du[Q_VOL_IN][0] = 1.0;
        true
    }

    /// `p`, `V_gas` and `C` by `S` through `dp/dS = 1 / C(p)` ([`Storage::pressure_slope`]),
    /// `vol_stored` and `vol_out` by `S` and `vol_in`.
    fn output_jacobian(
        &self,
        at: &At<'_, 1>,
        emit: &mut impl FnMut(u32, &hybrid_model::OutputPartials<1>),
    ) -> bool {
        let Some(st) = &self.storage else {
            return false;
        };
        let p = st.pressure(at.y[0]);
        let dp_ds = st.pressure_slope(p);
        let by_s = |d: f64| hybrid_model::OutputPartials {
            dy: [d],
            ..Default::default()
        };
        let (dv_dp, dc_dp) = st.gas_volume_and_compliance_slopes(p);
        emit(vr::p, &by_s(dp_ds));
        emit(vr::V_gas, &by_s(dv_dp * dp_ds));
        emit(vr::C, &by_s(dc_dp * dp_ds));
        emit(vr::vol_stored, &by_s(1.0));
        let mut vol_out = by_s(-1.0);
        vol_out.dq[Q_VOL_IN] = 1.0;
        emit(vr::vol_out, &vol_out);
        true
    }

    /// `S`, with an accumulator (else inactive, 1).
    fn event_indicators(&self, at: &At<'_, 1>, z: &mut [f64]) {
        if let Some(z) = z.first_mut() {
            *z = match &self.storage {
                Some(st) if st.has_gas() => at.y[0],
                _ => 1.0,
            };
        }
    }

    /// The gas mode from the sign of `S` (the state is not changed: only `C` jumps).
    fn update(
        &mut self,
        _t_s: f64,
        _u: &[f64],
        y: &mut [f64; 1],
        _fired: &[bool],
    ) -> ModelResult<bool> {
        let Some(st) = &self.storage else {
            return Err("the node is not initialized".to_owned());
        };
        self.gas = st.has_gas() && y[0] > 0.0;
        Ok(false)
    }

    fn mode(&self) -> bool {
        self.gas
    }

    /// The gas mode and the linearisation point of the step: `p_0` or `-p_0 - 2` (gas or not;
    /// `p_0 > 0`), `-1` or `-2` without linearisation.
    fn mode_code(&self) -> f64 {
        match (self.p_step_start, self.gas) {
            (Some(p_0), true) => p_0,
            (Some(p_0), false) => -p_0 - 2.0,
            (None, true) => -1.0,
            (None, false) => -2.0,
        }
    }

    fn outputs(&self, at: &At<'_, 1>, emit: &mut impl FnMut(u32, f64)) {
        let Some(st) = &self.storage else {
            return;
        };
        let s = at.y[0];
        let p = st.pressure(s);
        let vol_stored = s - st.stored(self.vars.params.init.p);
        emit(vr::p, p);
        emit(vr::vol_stored, vol_stored);
        emit(vr::V_gas, st.gas_volume(p));
        emit(vr::C, st.compliance(p));
        if let Some(&vol_in) = at.quad.get(Q_VOL_IN) {
            emit(vr::vol_in, vol_in);
            emit(vr::vol_out, vol_in - vol_stored);
        }
    }

    /// Radau IIA at `solver.rtol`; every interval stepped (every net flow must reach `S`).
    fn solver(&self) -> SolverChoice {
        SolverChoice::Radau {
            rtol: self.vars.params.solver.rtol,
            jac_reuse_theta: 0.001,
            always_step: true,
        }
    }

    /// Refuses a negative `dq_dp` and samples the linearisation point `p_0`.
    fn begin_step(&mut self, at: &At<'_, 1>, _h_s: f64) -> ModelResult<()> {
        let g = at.u[U_DQ_DP];
        if g.is_nan() || g < 0.0 {
            return Err(format!("dq_dp = {g} m3/(s Pa) must not be negative"));
        }
        self.p_step_start = (g > 0.0).then(|| self.pressure(at.y[0]));
        Ok(())
    }

    /// Refuses a pressure at or below zero absolute.
    fn check(&self, at: &At<'_, 1>) -> ModelResult<()> {
        let p = self.pressure(at.y[0]);
        if p.is_nan() || p <= 0.0 {
            return Err(format!(
                "the node pressure would fall to {p} Pa, at or below zero absolute: more liquid \
                 leaves than the node holds (with explicit coupling, a step too large for the \
                 node's stiffness: pass dq_dp or take smaller steps)"
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> Parameters {
        Variables::start_values().params
    }

    #[test]
    fn pressure_inverts_the_stored_volume() {
        let st = Storage::new(&params()).unwrap();
        for p in [
            1e5,
            1e6,
            3.0e6,
            3.1e6,
            3.1e6 + 1.0,
            4e6,
            1.4e7,
            2.1e7,
            1e8,
            1e9,
        ] {
            let back = st.pressure(st.stored(p));
            assert!((back / p - 1.0).abs() < 1e-12, "{p} -> {back}");
        }
        // Beyond the gas volume: the line alone takes the rest.
        let p = st.pressure(2.0 * params().gas.V_0);
        assert!(p > 1e9 && (st.stored(p) / (2.0 * params().gas.V_0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn compliance_is_the_derivative_of_the_stored_volume() {
        let st = Storage::new(&params()).unwrap();
        for p in [2e6, 5e6, 1.4e7] {
            let d = 1.0;
            let fd = (st.stored(p + d) - st.stored(p - d)) / (2.0 * d);
            assert!((fd / st.compliance(p) - 1.0).abs() < 1e-6);
        }
    }

    type Sim = hybrid_model::Simulation<Node, 1>;

    fn node() -> Sim {
        let mut sim = Sim::new();
        sim.initialize().unwrap();
        sim
    }

    fn set_flows(sim: &mut Sim, q_in: f64, q_out1: f64, dq_dp: f64) {
        sim.set_real(vr::q_in, q_in).unwrap();
        sim.set_real(vr::q_out1, q_out1).unwrap();
        sim.set_real(vr::dq_dp, dq_dp).unwrap();
    }

    #[test]
    fn held_flows_are_integrated_exactly_across_the_precharge() {
        let mut sim = node();
        set_flows(&mut sim, 3.3e-4, 1e-4, 0.0);
        // 0.2 s: through the precharge pressure and well into the gas.
        sim.do_step(0.2).unwrap();
        let vol_stored = sim.get_real(vr::vol_stored).unwrap();
        assert!((vol_stored - 2.3e-4 * 0.2).abs() < 1e-15, "{vol_stored}");
        let vol_in = sim.get_real(vr::vol_in).unwrap();
        assert!((vol_in - 3.3e-4 * 0.2).abs() < 1e-18);
        let vol_out = sim.get_real(vr::vol_out).unwrap();
        assert_eq!(vol_in - vol_out, vol_stored);
        assert!(sim.get_real(vr::p).unwrap() > params().gas.p_pre);
        assert!(sim.model().mode(), "the gas takes liquid");
        assert_eq!(sim.last_switches().count(), 1);
    }

    #[test]
    fn linearised_outflow_settles_on_the_balance() {
        // An outflow q = g (p - p_atm) against a constant inflow: the node settles where they
        // balance, in one long step, without oscillation, even below precharge where the time
        // constant C/g is microseconds.
        let mut sim = node();
        let g = 2e-10;
        let p_atm = hydraulics::units::P_ATM;
        let q_in = 1e-4;
        for _ in 0..20 {
            let p = sim.get_real(vr::p).unwrap();
            set_flows(&mut sim, q_in, g * (p - p_atm), g);
            sim.do_step(1e-2).unwrap();
        }
        let p_eq = p_atm + q_in / g;
        assert!(
            p_eq < params().gas.p_pre,
            "the test is meant for the line alone"
        );
        let p = sim.get_real(vr::p).unwrap();
        assert!((p / p_eq - 1.0).abs() < 1e-6, "{p}");
    }

    #[test]
    fn explicit_overshoot_below_zero_is_refused() {
        let mut sim = node();
        set_flows(&mut sim, 0.0, 1e-4, 0.0);
        let before = sim.serialize();
        assert!(matches!(
            sim.do_step(1e-2),
            Err(hybrid_model::StepError::Failed(_))
        ));
        assert_eq!(sim.serialize(), before);
        // A negative dq_dp is refused before the step.
        set_flows(&mut sim, 0.0, 0.0, -1e-12);
        assert!(matches!(
            sim.do_step(1e-2),
            Err(hybrid_model::StepError::Refused(_))
        ));
    }
}
