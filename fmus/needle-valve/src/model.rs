//! The manually set bypass needle valve of the paper's test rig (Section 4.1, Fig. 7): it
//! sets the inlet pressure of the test valve by passing the pump flow that the test valve does
//! not take. Pure Rust: no `unsafe`, no FFI.
//!
//! # Equations
//!
//! A sharp-edged orifice whose open area is proportional to the opening `s` (0 closed, 1 fully
//! open, the seat bore `orifice.d`):
//!
//! ```text
//! A(s) = s pi d^2 / 4
//! q    = c_d A(s) sqrt(2 / rho) R(p_u - p_d)
//! ```
//!
//! `R` is a signed square root regularised below the transition pressure `dp_cubic`, so that the
//! flow may reverse and its derivative stays finite at zero pressure drop:
//!
//! ```text
//! R(dp) = sign(dp) sqrt(|dp|)                                  for |dp| >= dp_cubic
//! R(dp) = dp / sqrt(dp_cubic) * (5/4 - (dp / dp_cubic)^2 / 4)         for |dp| <  dp_cubic
//! ```
//!
//! The cubic matches the root's value and slope at `|dp| = dp_cubic` (so `R` is continuously
//! differentiable), is odd and strictly increasing, and has the slope `5 / (4 sqrt(dp_cubic))` at
//! zero. Above `dp_cubic` the flow is the exact orifice law (unlike a regularisation that blends
//! everywhere, nothing changes at operating pressures).
//!
//! # States and stepping
//!
//! The valve has no dynamics: its only continuous state is the volume passed, `vol`, a
//! quadrature of `q` (`HybridModel<0>` with one quadrature). Model Exchange integrates it as
//! the FMU's one state; Co-Simulation (`hybrid_model::Simulation`) integrates it over each
//! communication step with 5-point Gauss-Legendre quadrature along the ramped inputs (exact
//! for held inputs and for flows polynomial in time up to degree 9, far below the model's
//! accuracy otherwise). There are no event indicators: `q` is continuously differentiable in
//! the inputs, and the opening cannot leave `[0, 1]` (the layer refuses a ramp that would).

#![allow(non_snake_case)]
#![forbid(unsafe_code)]

use std::f64::consts::PI;
use std::fmt;

use hybrid_model::{At, HybridModel, ModelResult, SolverChoice};
use hydraulics::orifice::{root_with_cubic_core, root_with_cubic_core_slope};
use serde::{Deserialize, Serialize};

use crate::fmu::table;

/// The orifice (`orifice.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Orifice {
    /// Seat bore: the open area at full opening is `pi d^2 / 4`, m.
    pub d: f64,
    /// Discharge coefficient, 1.
    pub c_d: f64,
    /// Transition pressure of the regularised root, Pa.
    pub dp_cubic: f64,
}

/// Fluid properties (`fluid.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Fluid {
    /// Density, kg/m^3.
    pub rho: f64,
}

/// Every parameter.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Orifice.
    pub orifice: Orifice,
    /// Fluid.
    pub fluid: Fluid,
}

/// Inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Inlet pressure, absolute, Pa.
    pub p_u: f64,
    /// Outlet pressure, absolute, Pa.
    pub p_d: f64,
    /// Opening, 0 (closed) to 1 (fully open), 1.
    pub opening: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Flow from inlet to outlet, m^3/s.
    pub q: f64,
    /// Volume passed since the start, m^3.
    pub vol: f64,
    /// Open area, m^2.
    pub A: f64,
}

// `Variables` (parameters, inputs and outputs) with the value references and accessors that
// `build.rs` generates from `modelDescription.xml`.
hybrid_model::fmu_variables!();

/// A parameter out of its physical range.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError(pub String);

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid parameter: {}", self.0)
    }
}

impl std::error::Error for ParameterError {}

/// Index of `vol` among the quadratures.
const Q_VOL: usize = 0;

/// The needle valve: parameters and inputs as set (the volume passed is the simulation's
/// quadrature).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeedleValve {
    /// Parameters, inputs, and outputs as last written (the layer reads outputs through
    /// [`HybridModel::outputs`]).
    vars: Variables,
}

impl NeedleValve {
    /// The parameters.
    pub fn params(&self) -> &Parameters {
        &self.vars.params
    }

    /// Checks the parameters.
    pub fn check_params(params: &Parameters) -> Result<(), ParameterError> {
        let o = params.orifice;
        if !(o.d > 0.0 && o.c_d > 0.0 && o.dp_cubic > 0.0 && params.fluid.rho > 0.0) {
            return Err(ParameterError(format!(
                "orifice.d = {} m, orifice.c_d = {}, orifice.dp_cubic = {} Pa and fluid.rho = {} kg/m3 \
                 must be positive",
                o.d, o.c_d, o.dp_cubic, params.fluid.rho
            )));
        }
        Ok(())
    }

    /// Open area at opening `s` (clamped to `[0, 1]`), m^2.
    pub fn area(&self, s: f64) -> f64 {
        s.clamp(0.0, 1.0) * PI * self.vars.params.orifice.d.powi(2) / 4.0
    }

    /// Rate of change of the open area, m^2/s, at opening `s` changing at `ds_dt` (1/s); zero
    /// where the opening is clamped.
    pub fn area_rate(&self, s: f64, ds_dt: f64) -> f64 {
        if (0.0..=1.0).contains(&s) {
            PI * self.vars.params.orifice.d.powi(2) / 4.0 * ds_dt
        } else {
            0.0
        }
    }

    /// Flow at the inputs `u`, m^3/s.
    pub fn flow(&self, u: &Inputs) -> f64 {
        let o = self.vars.params.orifice;
        o.c_d
            * self.area(u.opening)
            * (2.0 / self.vars.params.fluid.rho).sqrt()
            * root_with_cubic_core(u.p_u - u.p_d, o.dp_cubic)
    }

    /// Time derivative of the flow, m^3/s^2, with the inputs changing at `rates`
    /// (`[p_u, p_d, opening]` per second).
    pub fn flow_rate_of_change(&self, u: &Inputs, rates: [f64; 3]) -> f64 {
        let o = self.vars.params.orifice;
        let k = o.c_d * (2.0 / self.vars.params.fluid.rho).sqrt();
        let dp = u.p_u - u.p_d;
        k * (self.area(u.opening)
            * root_with_cubic_core_slope(dp, o.dp_cubic)
            * (rates[0] - rates[1])
            + self.area_rate(u.opening, rates[2]) * root_with_cubic_core(dp, o.dp_cubic))
    }

    /// The inputs in the order of [`HybridModel::INPUTS`].
    fn inputs_of(u: &[f64]) -> Inputs {
        Inputs {
            p_u: u[0],
            p_d: u[1],
            opening: u[2],
        }
    }
}

impl HybridModel<0> for NeedleValve {
    const DESCRIPTION: &'static hybrid_model::Description = &table::DESCRIPTION;
    const INPUTS: &'static [u32] = &[vr::p_u, vr::p_d, vr::opening];
    const N_QUAD: usize = 1;
    type Mode = ();

    fn new() -> Self {
        Self {
            vars: Variables::start_values(),
        }
    }

    hybrid_model::delegate_variables!(vars);

    fn initialize(&mut self, _t0_s: f64, _u: &[f64]) -> ModelResult<[f64; 0]> {
        Self::check_params(&self.vars.params).map_err(|e| e.to_string())?;
        Ok([])
    }

    fn nominals(&self) -> [f64; 0] {
        []
    }

    /// The declared nominal of `vol`.
    fn quadrature_nominals(&self) -> [f64; hybrid_model::model::MAX_QUAD] {
        let v = table::DESCRIPTION.real(vr::vol).map_or(1.0, |v| v.nominal);
        [v; hybrid_model::model::MAX_QUAD]
    }

    /// `dvol/dt = q`.
    fn derivatives(&self, at: &At<'_, 0>, _dy: &mut [f64; 0], dq: &mut [f64]) {
        if let Some(d) = dq.get_mut(Q_VOL) {
            *d = self.flow(&Self::inputs_of(at.u));
        }
    }

    /// `d vol/dt = q` by the inputs ([`NeedleValve::flow_rate_of_change`] along each input).
    fn jacobian(&self, at: &At<'_, 0>, jac: &mut hybrid_model::Jacobian<0>) -> bool {
        let u = Self::inputs_of(at.u);
        for (k, d) in jac.dq_du[Q_VOL].iter_mut().take(3).enumerate() {
            let mut along = [0.0; 3];
            along[k] = 1.0;
            *d = self.flow_rate_of_change(&u, along);
        }
        true
    }

    /// `q` as in [`jacobian`](HybridModel::jacobian), `A` by the opening
    /// ([`NeedleValve::area_rate`]).
    fn output_jacobian(
        &self,
        at: &At<'_, 0>,
        emit: &mut impl FnMut(u32, &hybrid_model::OutputPartials<0>),
    ) -> bool {
        let mut jac = hybrid_model::Jacobian::default();
        self.jacobian(at, &mut jac);
        let q = hybrid_model::OutputPartials {
            du: jac.dq_du[Q_VOL],
            ..Default::default()
        };
        emit(vr::q, &q);
        let mut a = hybrid_model::OutputPartials::default();
        a.du[2] = self.area_rate(at.u[2], 1.0);
        emit(vr::A, &a);
        true
    }

    fn mode(&self) {}

    fn outputs(&self, at: &At<'_, 0>, emit: &mut impl FnMut(u32, f64)) {
        let u = Self::inputs_of(at.u);
        emit(vr::q, self.flow(&u));
        emit(vr::A, self.area(u.opening));
        if let Some(&v) = at.quad.get(Q_VOL) {
            emit(vr::vol, v);
        }
    }

    /// Not used: without states Co-Simulation takes the Gauss-Legendre path.
    fn solver(&self) -> SolverChoice {
        SolverChoice::Radau {
            rtol: 1e-6,
            jac_reuse_theta: 0.001,
            always_step: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use hybrid_model::Simulation;

    fn valve() -> NeedleValve {
        <NeedleValve as HybridModel<0>>::new()
    }

    #[test]
    fn orifice_law() {
        let v = valve();
        let u = Inputs {
            p_u: 14e6 + 101_325.0,
            p_d: 101_325.0,
            opening: 0.25,
        };
        let p = Variables::start_values().params;
        let a = 0.25 * PI * p.orifice.d.powi(2) / 4.0;
        let expected = p.orifice.c_d * a * (2.0 * 14e6 / p.fluid.rho).sqrt();
        assert!((v.flow(&u) / expected - 1.0).abs() < 1e-14);
        let closed = Inputs { opening: 0.0, ..u };
        assert_eq!(v.flow(&closed), 0.0);
        let reversed = Inputs {
            p_u: u.p_d,
            p_d: u.p_u,
            ..u
        };
        assert_eq!(v.flow(&reversed), -v.flow(&u));
    }

    #[test]
    fn volume_over_a_ramp() {
        // Opening ramp at constant pressure: the flow is linear in time, the volume exact.
        let mut sim = Simulation::<NeedleValve, 0>::new();
        sim.set_real(vr::p_u, 2e6).unwrap();
        sim.set_real(vr::p_d, 1e5).unwrap();
        sim.set_real(vr::opening, 0.2).unwrap();
        sim.initialize().unwrap();
        sim.set_input_rate(vr::opening, 1, 0.5).unwrap();
        sim.do_step(0.4).unwrap();
        let mid = Inputs {
            p_u: 2e6,
            p_d: 1e5,
            opening: 0.3,
        };
        let expected = sim.model().flow(&mid) * 0.4;
        let vol = sim.quadratures()[Q_VOL];
        assert!((vol / expected - 1.0).abs() < 1e-13, "{vol} vs {expected}");
        assert!((sim.get_real(vr::opening).unwrap() - 0.4).abs() < 1e-15);
    }

    #[test]
    fn refuses_non_positive_parameters() {
        let mut p = Variables::start_values().params;
        p.orifice.dp_cubic = 0.0;
        assert!(NeedleValve::check_params(&p).is_err());
        let mut sim = Simulation::<NeedleValve, 0>::new();
        sim.set_real(vr::orifice_dp_cubic, 0.0).unwrap();
        assert!(sim.initialize().is_err());
    }
}
