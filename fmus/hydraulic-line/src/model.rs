//! A hydraulic line (hose or pipe) as a transmission-line (TLM) element. Pure Rust: no
//! `unsafe`, no FFI.
//!
//! # Equations
//!
//! A liquid column of length `L` and flow area `A = pi d^2 / 4` carries pressure waves at the
//! speed `a = sqrt(beta_eff / rho)` (`beta_eff` includes the wall's compliance), so that
//! neither end feels the other before the delay `T = L / a`. With the characteristic impedance
//! `Zc = rho a / A`, the lossless line is exactly (the method of characteristics of the
//! one-dimensional wave equation):
//!
//! ```text
//! p1(t) = c1(t) + Zc q1(t)          c1(t) = c2(t - T) + 2 Zc q2(t - T)
//! p2(t) = c2(t) + Zc q2(t)          c2(t) = c1(t - T) + 2 Zc q1(t - T)
//! ```
//!
//! `q1`, `q2` are the flows delivered into the line at its two ends (so that `q1 = -q2` in a
//! steady state), `c1`, `c2` the wave variables: `c1 + 2 Zc q1 = p1 + Zc q1` is the wave that
//! leaves end 1 and arrives at end 2 after `T`.
//!
//! **Friction.** The laminar (Hagen-Poiseuille) resistance of the whole line,
//! `R = 128 mu L / (pi d^4)`, is lumped in halves at the two ends of the lossless line:
//! `p1 = p1' + (R / 2) q1` with `p1'` the lossless line's end pressure, likewise at end 2.
//! The recursion of the wave variables stays the same, only the impedance the neighbours see
//! becomes `Zc1 = Zc2 = Zc + R / 2`:
//!
//! ```text
//! p1 = c1 + (Zc + R / 2) q1,        c1(t) = c2(t - T) + 2 Zc q2(t - T)   (likewise at end 2)
//! ```
//!
//! In a steady flow `q = q1 = -q2` this gives `p1 - p2 = R q` exactly, the Hagen-Poiseuille
//! law; the energy dissipated is `(R / 2)(q1^2 + q2^2)` per unit time. Why this form and not a
//! distributed or frequency-dependent friction is in `docs/RIG.md` ("The hydraulic line").
//!
//! **Attenuation.** With `line.tau > 0` each wave passes a first-order low-pass on its way,
//! `tau dc1/dt = w2(t - T) - c1` (likewise `c2`): a damping that grows with frequency, as the
//! viscoelastic wall of a hose gives, and leaves a steady flow alone. It is integrated exactly
//! along the arriving waves, which are linear between the stored samples.
//!
//! # Sampling
//!
//! The line is a discrete-time element at the communication points. At the start of each step (at
//! `t_k`, with the inputs the master set) it stores the two outgoing waves from what the components
//! at its ends report, their flow `q` into the line and their port pressure `p_port`:
//! `w1 = p1_port + (Zc - R/2) q1` (the lossless line's end pressure `p1_port - (R/2) q1` plus
//! `Zc q1`), likewise `w2`. A component that solved its port with the wave `c1` the line gave at `t_k` reports
//! `p1_port = c1 + Zc1 q1`, and then `w1 = c1 + 2 Zc q1`. Masters that read a component's outputs
//! right after its step, before they set its new inputs (fmpy's SSP runner, libcosim's fixed-step
//! algorithm), hand the line flows that the component computed with the wave of the previous point;
//! the wave it sent is still `p_port + (Zc - R/2) q`, whereas `c1(t_k) + 2 Zc q1` would add the
//! change of the arriving wave over one step to the outgoing one, a reflection that grows (measured
//! in libcosim at 1 ms: the valve's inlet below zero absolute after 60 steps).
//!
//! Its outputs at any `t` are `c1(t) = w2(t - T)` and `c2(t) = w1(t - T)`, linear between the
//! stored samples. A step `h <= T` never needs a wave the line has not stored yet, so the
//! outputs never depend on the inputs of the same instant (no direct feedthrough of `c`,
//! `Zc`): any master, Jacobi or Gauss-Seidel, gets the same values. A step `h > T` would need
//! a wave from inside the step and is refused. When `T` is a whole multiple of the step, the
//! samples are met exactly and the line is the exact method of characteristics for held flows;
//! otherwise the interpolation damps the highest frequencies slightly.
//!
//! Before the first step the line is in the steady state of `init.q` with `p1 = init.p`:
//! `w1 = init.p + (Zc - R/2) init.q`, `w2 = init.p - (Zc + R/2) init.q` at every time before
//! the start. The stored samples are part of the model (and so of every FMU state and its
//! serialized bytes); only those still inside the delay are kept.

#![allow(non_snake_case)]
#![forbid(unsafe_code)]

use std::collections::VecDeque;
use std::f64::consts::PI;

use hybrid_model::{At, HybridModel, ModelResult, SolverChoice};
use serde::{Deserialize, Serialize};

use crate::fmu::table;

/// The line (`line.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct LineParams {
    /// Length, m.
    pub L: f64,
    /// Inner diameter, m.
    pub d: f64,
    /// Effective bulk modulus including the wall's compliance, Pa.
    pub beta_eff: f64,
    /// Whether the line has laminar friction.
    pub friction: bool,
    /// Time constant of the wave attenuation, s (0: none).
    pub tau: f64,
}

/// Fluid properties (`fluid.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Fluid {
    /// Density, kg/m^3.
    pub rho: f64,
    /// Dynamic viscosity, Pa s.
    pub mu: f64,
}

/// The initial steady state (`init.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Init {
    /// Pressure at end 1, absolute, Pa.
    pub p: f64,
    /// Steady flow from end 1 to end 2, m^3/s.
    pub q: f64,
}

/// Every parameter, with the calculated ones.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// The line.
    pub line: LineParams,
    /// The fluid.
    pub fluid: Fluid,
    /// The initial steady state.
    pub init: Init,
    /// Wave speed, m/s (calculated).
    pub a: f64,
    /// Wave delay, s (calculated).
    pub T: f64,
    /// Characteristic impedance of the lossless line, Pa s/m^3 (calculated).
    pub Zc: f64,
    /// Laminar resistance of the whole line, Pa s/m^3 (calculated; 0 without friction).
    pub R: f64,
}

/// Inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Flow delivered into the line at end 1, m^3/s.
    pub q1: f64,
    /// Flow delivered into the line at end 2, m^3/s.
    pub q2: f64,
    /// Pressure of the port at end 1 as the component there computed it, absolute, Pa.
    pub p1_port: f64,
    /// Pressure of the port at end 2 as the component there computed it, absolute, Pa.
    pub p2_port: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Wave variable at end 1, Pa.
    pub c1: f64,
    /// Impedance seen at end 1, Pa s/m^3.
    pub Zc1: f64,
    /// Wave variable at end 2, Pa.
    pub c2: f64,
    /// Impedance seen at end 2, Pa s/m^3.
    pub Zc2: f64,
    /// Pressure at end 1, absolute, Pa.
    pub p1: f64,
    /// Pressure at end 2, absolute, Pa.
    pub p2: f64,
}

// `Variables` (parameters, inputs and outputs) with the value references and accessors that
// `build.rs` generates from `modelDescription.xml`.
hybrid_model::fmu_variables!();

/// What the equations need, derived from the parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derived {
    /// Wave speed, m/s.
    pub a: f64,
    /// Wave delay, s.
    pub T: f64,
    /// Characteristic impedance of the lossless line, Pa s/m^3.
    pub Zc: f64,
    /// Laminar resistance of the whole line, Pa s/m^3.
    pub R: f64,
}

impl Derived {
    /// Checks the parameters (a meaningless one is named with its value) and derives the line's
    /// constants.
    pub fn from_params(p: &Parameters) -> Result<Self, String> {
        let positive = [
            ("line.L", p.line.L, "m"),
            ("line.d", p.line.d, "m"),
            ("line.beta_eff", p.line.beta_eff, "Pa"),
            ("fluid.rho", p.fluid.rho, "kg/m3"),
        ];
        for (name, value, unit) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(format!(
                    "invalid parameter: {name} = {value} {unit} must be positive"
                ));
            }
        }
        if !(p.line.tau.is_finite() && p.line.tau >= 0.0) {
            return Err(format!(
                "invalid parameter: line.tau = {} s must not be negative",
                p.line.tau
            ));
        }
        if !(p.fluid.mu.is_finite() && p.fluid.mu >= 0.0) {
            return Err(format!(
                "invalid parameter: fluid.mu = {} Pa.s must not be negative",
                p.fluid.mu
            ));
        }
        let a = (p.line.beta_eff / p.fluid.rho).sqrt();
        let area = PI * p.line.d.powi(2) / 4.0;
        let R = if p.line.friction {
            128.0 * p.fluid.mu * p.line.L / (PI * p.line.d.powi(4))
        } else {
            0.0
        };
        Ok(Derived {
            a,
            T: p.line.L / a,
            Zc: p.fluid.rho * a / area,
            R,
        })
    }

    /// The impedance the neighbours see at each end, `Zc + R / 2`, Pa s/m^3.
    pub fn Zc_end(&self) -> f64 {
        self.Zc + 0.5 * self.R
    }

    /// The outgoing waves `[w1, w2]` of the steady state with pressure `p1` at end 1 and flow `q`
    /// from end 1 to end 2, Pa.
    pub fn steady_waves(&self, p1: f64, q: f64) -> [f64; 2] {
        [
            p1 + (self.Zc - 0.5 * self.R) * q,
            p1 - (self.Zc + 0.5 * self.R) * q,
        ]
    }
}

/// Relative tolerance on times (of the delay `T`): a step up to `T (1 + STEP_TOLERANCE)` is
/// taken, and a delayed time within `STEP_TOLERANCE T` of a stored sample is that sample.
pub const STEP_TOLERANCE: f64 = 1e-9;

/// One stored sample: time, s, and the outgoing waves at end 1 and end 2, Pa.
type Sample = [f64; 3];

/// The hydraulic line: parameters, inputs as set, the initial steady waves and the stored
/// samples of the outgoing waves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Line {
    /// Parameters (with the calculated ones), inputs, and outputs as last written.
    vars: Variables,
    /// Start time, s.
    t_start: f64,
    /// The outgoing waves `[w1, w2]` at every time before the start, Pa.
    w_init: [f64; 2],
    /// Samples `[t, w1, w2]` in time order from the start on, the oldest still needed first.
    history: VecDeque<Sample>,
    /// With attenuation: the attenuated waves `[c1, c2]` at `t_filter`, Pa.
    filtered: [f64; 2],
    /// Time of `filtered`, s (the start of the current step).
    t_filter: f64,
}

impl Line {
    /// The parameters.
    pub fn params(&self) -> &Parameters {
        &self.vars.params
    }

    /// The derived constants (valid from initialization on).
    pub fn derived(&self) -> Derived {
        let p = &self.vars.params;
        Derived {
            a: p.a,
            T: p.T,
            Zc: p.Zc,
            R: p.R,
        }
    }

    /// Number of stored samples.
    pub fn stored_samples(&self) -> usize {
        self.history.len()
    }

    /// The outgoing waves `[w1, w2]` at time `tau`, Pa: the initial ones before the start, else
    /// linear between the stored samples.
    fn waves_at(&self, tau: f64) -> [f64; 2] {
        let tol = STEP_TOLERANCE * self.vars.params.T;
        if tau < self.t_start - tol || self.history.is_empty() {
            return self.w_init;
        }
        let i = self.history.partition_point(|s| s[0] <= tau + tol);
        if i == 0 {
            let s = self.history[0];
            return [s[1], s[2]];
        }
        let a = self.history[i - 1];
        if i == self.history.len() || (tau - a[0]).abs() <= tol {
            return [a[1], a[2]];
        }
        let b = self.history[i];
        let theta = ((tau - a[0]) / (b[0] - a[0])).clamp(0.0, 1.0);
        [a[1] + theta * (b[1] - a[1]), a[2] + theta * (b[2] - a[2])]
    }

    /// The waves arriving at the ends before attenuation, `[w2(t - T), w1(t - T)]` at `t_s`, Pa.
    fn arriving(&self, t_s: f64) -> [f64; 2] {
        let [w1, w2] = self.waves_at(t_s - self.vars.params.T);
        [w2, w1]
    }

    /// The times in `(from, to)` where the arriving waves change slope (the stored samples and
    /// the start, one delay later), in order; those within the time tolerance of `from` or `to`
    /// are `from` or `to` (a segment of rounding length would divide by it).
    fn breakpoints(&self, from: f64, to: f64) -> impl Iterator<Item = f64> + '_ {
        let t_delay = self.vars.params.T;
        let tol = STEP_TOLERANCE * t_delay;
        std::iter::once(self.t_start)
            .chain(self.history.iter().map(|s| s[0]))
            .map(move |t| t + t_delay)
            .filter(move |&t| t > from + tol && t < to - tol)
    }

    /// The wave variables `[c1, c2]` at time `t_s`, Pa: `c1(t) = w2(t - T)`, `c2(t) = w1(t - T)`,
    /// each through the first-order low-pass of time constant `line.tau` when it is positive.
    /// The low-pass is integrated exactly along the arriving waves, which are linear between
    /// breakpoints, so its result does not depend on the communication step.
    pub fn waves(&self, t_s: f64) -> [f64; 2] {
        let tau = self.vars.params.line.tau;
        if tau == 0.0 {
            return self.arriving(t_s);
        }
        let mut y = self.filtered;
        let mut s0 = self.t_filter;
        let mut x0 = self.arriving(s0);
        let ends: Vec<f64> = self.breakpoints(s0, t_s).chain([t_s]).collect();
        let tol = STEP_TOLERANCE * self.vars.params.T;
        for s1 in ends {
            if s1 <= s0 + tol {
                continue;
            }
            // The arriving wave just before s1 (a jump at the start is taken after it).
            let x1 = self.arriving_before(s1);
            let decay = (-(s1 - s0) / tau).exp();
            for i in 0..2 {
                let slope = (x1[i] - x0[i]) / (s1 - s0);
                y[i] = x1[i] - tau * slope + (y[i] - x0[i] + tau * slope) * decay;
            }
            s0 = s1;
            x0 = self.arriving(s1);
        }
        y
    }

    /// The arriving waves just before `t_s` (the left limit at the start's jump), Pa.
    fn arriving_before(&self, t_s: f64) -> [f64; 2] {
        let tol = STEP_TOLERANCE * self.vars.params.T;
        if (t_s - self.vars.params.T - self.t_start).abs() <= tol {
            return [self.w_init[1], self.w_init[0]];
        }
        self.arriving(t_s)
    }

    /// The inputs in the order of [`HybridModel::INPUTS`].
    fn inputs_of(u: &[f64]) -> Inputs {
        Inputs {
            q1: u[0],
            q2: u[1],
            p1_port: u[2],
            p2_port: u[3],
        }
    }
}

impl HybridModel<0> for Line {
    const DESCRIPTION: &'static hybrid_model::Description = &table::DESCRIPTION;
    const INPUTS: &'static [u32] = &[vr::q1, vr::q2, vr::p1_port, vr::p2_port];
    type Mode = ();

    fn new() -> Self {
        Self {
            vars: Variables::start_values(),
            t_start: 0.0,
            w_init: [0.0; 2],
            history: VecDeque::new(),
            filtered: [0.0; 2],
            t_filter: 0.0,
        }
    }

    hybrid_model::delegate_variables!(vars);

    /// Checks the parameters, derives `a`, `T`, `Zc`, `R`, and starts the line in the steady
    /// state of `init.q` and `init.p`.
    fn initialize(&mut self, t0_s: f64, _u: &[f64]) -> ModelResult<[f64; 0]> {
        let d = Derived::from_params(&self.vars.params)?;
        let p = &mut self.vars.params;
        (p.a, p.T, p.Zc, p.R) = (d.a, d.T, d.Zc, d.R);
        self.w_init = d.steady_waves(p.init.p, p.init.q);
        self.t_start = t0_s;
        self.history.clear();
        self.filtered = [self.w_init[1], self.w_init[0]];
        self.t_filter = t0_s;
        Ok([])
    }

    /// Rebuilds the calculated parameters and checks the stored samples (finite, in time
    /// order, none before the start).
    fn restored(&mut self) -> ModelResult<()> {
        // Before initialization nothing is derived yet (and the parameters may still change).
        if self.derived().T != 0.0 && Derived::from_params(&self.vars.params)? != self.derived() {
            return Err("the calculated parameters do not follow from the parameters".into());
        }
        let finite = self.history.iter().flatten().all(|x| x.is_finite())
            && self
                .w_init
                .iter()
                .chain(&self.filtered)
                .all(|x| x.is_finite())
            && self.t_start.is_finite()
            && self.t_filter.is_finite();
        let ordered = self
            .history
            .iter()
            .zip(self.history.iter().skip(1))
            .all(|(a, b)| a[0] < b[0]);
        if !finite || !ordered {
            return Err("the stored wave samples are not finite and in time order".into());
        }
        Ok(())
    }

    fn nominals(&self) -> [f64; 0] {
        []
    }

    fn derivatives(&self, _at: &At<'_, 0>, _dy: &mut [f64; 0], _dq: &mut [f64]) {}

    fn mode(&self) {}

    fn outputs(&self, at: &At<'_, 0>, emit: &mut impl FnMut(u32, f64)) {
        let u = Self::inputs_of(at.u);
        let z = self.derived().Zc_end();
        let [c1, c2] = self.waves(at.t);
        emit(vr::c1, c1);
        emit(vr::Zc1, z);
        emit(vr::c2, c2);
        emit(vr::Zc2, z);
        emit(vr::p1, c1 + z * u.q1);
        emit(vr::p2, c2 + z * u.q2);
    }

    /// Not used: without states Co-Simulation takes the quadrature path.
    fn solver(&self) -> SolverChoice {
        SolverChoice::Radau {
            rtol: 1e-6,
            jac_reuse_theta: 0.001,
            always_step: true,
        }
    }

    /// Refuses a step longer than the delay `T`; else stores the outgoing waves at the step's
    /// start, `w = p_port + (Zc - R/2) q` (the module documentation), and drops the samples no
    /// later output needs.
    fn begin_step(&mut self, at: &At<'_, 0>, h_s: f64) -> ModelResult<()> {
        let d = self.derived();
        if h_s > d.T * (1.0 + STEP_TOLERANCE) {
            let p = &self.vars.params;
            return Err(format!(
                "the communication step {h_s} s is longer than the line's wave delay T = {} s \
                 (line.L = {} m / a = {} m/s, a = sqrt(line.beta_eff / fluid.rho)); a TLM line \
                 takes steps up to T: shorten the step or lengthen line.L",
                d.T, p.line.L, d.a
            ));
        }
        let u = Self::inputs_of(at.u);
        self.filtered = self.waves(at.t);
        self.t_filter = at.t;
        let z_out = d.Zc - 0.5 * d.R;
        let sample = [at.t, u.p1_port + z_out * u.q1, u.p2_port + z_out * u.q2];
        let tol = STEP_TOLERANCE * d.T;
        while self.history.back().is_some_and(|s| s[0] >= at.t - tol) {
            self.history.pop_back();
        }
        self.history.push_back(sample);
        // Later outputs ask for times from at.t - T on: keep the last sample at or before it.
        while self.history.len() >= 2 && self.history[1][0] <= at.t - d.T - tol {
            self.history.pop_front();
        }
        Ok(())
    }
}
