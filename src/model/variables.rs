//! The valve's variables, grouped as in `modelDescription.xml`.
//!
//! The structs here are the storage; the list of variables, their value references, units and
//! start values live in `modelDescription.xml` only. `build.rs` reads the XML and generates the
//! value-reference accessors and `Variables::start_values()` onto these fields by the naming
//! convention: a parameter `group.name` is `params.group.name`, an input `name` is
//! `inputs.name`, an output `name` (or `group.name`) is `outputs.name` (or `outputs.group.name`).
//! Field names keep the paper's symbols (`D1` and `d1` are different diameters), hence the
//! `non_snake_case` allowance.
#![allow(non_snake_case)]

use serde::{Deserialize, Serialize};

/// Compensator spool (`pc.`): paper Table 1, Fig. 3, Eq. 1-10. Lengths in m, masses in kg.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PcParams {
    /// Sleeve bore of throttle 1, m.
    pub D1: f64,
    /// Spool land diameter at throttle 1, m.
    pub d1: f64,
    /// Axial opening of throttle 1 at x = 0, m.
    pub h01: f64,
    /// Sleeve bore of throttle 2, m.
    pub D2: f64,
    /// Spool land diameter at throttle 2, m.
    pub d2: f64,
    /// Axial opening of throttle 2 at x = 0, m.
    pub h02: f64,
    /// Bore of the flow-force compensation ring, m (`D0 = d1`: no compensation).
    pub D0: f64,
    /// Bias spring rate, N/m.
    pub k: f64,
    /// Spring precompression at x = 0, m.
    pub x0: f64,
    /// Equivalent spool mass (incl. 1/3 of the spring), kg.
    pub m: f64,
    /// Water mass moving with the spool, kg.
    pub m_f: f64,
    /// Volume of the chamber between the throttles at x = 0, m^3.
    pub V_m: f64,
    /// Discharge coefficient of throttle 1, 1.
    pub c_d1: f64,
    /// Discharge coefficient of throttle 2, 1.
    pub c_d2: f64,
    /// Jet angle of the throttle flow, rad.
    pub theta_f: f64,
    /// Damping length of throttle 1, m.
    pub l_1: f64,
    /// Damping length of throttle 2, m.
    pub l_2: f64,
    /// Coulomb friction force, N.
    pub F_c: f64,
    /// Right stop (closing travel), m.
    pub x_max: f64,
}

/// Viscous damper (`damper.`): two annular clearances and the damping chamber. SI units.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperParams {
    /// Diameter of the clearance between valve chamber and damping chamber, m.
    pub d_t: f64,
    /// Length of that clearance, m.
    pub l_t: f64,
    /// Radial height of that clearance, m.
    pub delta_t: f64,
    /// Diameter of the clearance between damping chamber and outlet, m.
    pub d_p: f64,
    /// Length of that clearance, m.
    pub l_p: f64,
    /// Radial height of that clearance, m.
    pub delta_p: f64,
    /// Damping-chamber volume at x = 0, m^3.
    pub V_p0: f64,
}

/// Metering needle (`meter.`). SI units.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeterParams {
    /// Seat diameter, m.
    pub d_c: f64,
    /// Half cone angle of the needle, rad.
    pub theta_c: f64,
    /// Valve-chamber volume at x = 0, m^3.
    pub V_c0: f64,
    /// Discharge coefficient of the metering orifice, 1.
    pub c_dc: f64,
}

/// Fluid properties (`fluid.`): the constants, or the temperature and pressure from which
/// [`super::fluid::Properties`] derives them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidParams {
    /// Density, kg/m^3 (with `properties = 0`).
    pub rho: f64,
    /// Dynamic viscosity, Pa s (with `properties = 0`).
    pub mu: f64,
    /// Bulk modulus, Pa (with `properties = 0`).
    pub beta: f64,
    /// Vapour pressure (absolute), Pa (with `properties = 0`).
    pub p_vap: f64,
    /// 0: the constants above; 1: liquid water at `T` and `p_ref` (IAPWS-IF97, IAPWS 2008).
    pub properties: i32,
    /// Water temperature, K (with `properties = 1`).
    pub T: f64,
    /// Absolute pressure at which the properties are evaluated, Pa (with `properties = 1`).
    pub p_ref: f64,
}

/// Numerical settings (`solver.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverParams {
    /// Relative tolerance of the adaptive integrator, 1.
    pub rtol: f64,
    /// 1: adaptive implicit (Radau IIA), 2: fixed-step RK4 as in the paper.
    pub method: i32,
    /// Step of the fixed-step RK4, s.
    pub h_fixed: f64,
    /// Transition pressure of the regularised orifice root, Pa.
    pub p_tr: f64,
}

/// Switches between the paper's printed equations and this project's readings (`model.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSwitches {
    /// Eq. 9 as printed (throttle-2 drop `p_m - p_d`) instead of `p_m - p_c`.
    pub eq9_literal: bool,
    /// Eq. 14 as printed (`A_p dx/dt`) instead of the volume-conserving `A_d dx/dt`.
    pub eq14_literal: bool,
    /// Keep every chamber pressure at or above `fluid.p_vap` (vapour fills the deficit).
    pub chamber_cavitation: bool,
}

/// Initialization options (`init.`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitParams {
    /// Start from the steady state for the start inputs (else at rest, left stop, pressures `p_d`).
    pub steady: bool,
}

/// Every parameter of the valve.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    /// Compensator spool.
    pub pc: PcParams,
    /// Viscous damper.
    pub damper: DamperParams,
    /// Metering needle.
    pub meter: MeterParams,
    /// Fluid.
    pub fluid: FluidParams,
    /// Solver settings.
    pub solver: SolverParams,
    /// Equation switches.
    pub model: ModelSwitches,
    /// Initialization.
    pub init: InitParams,
}

/// External inputs, held by the importer.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inputs {
    /// Inlet pressure (absolute), Pa.
    pub p_u: f64,
    /// Outlet pressure (absolute), Pa.
    pub p_d: f64,
    /// Opening of the metering needle, m.
    pub h_c: f64,
}

/// Everything the valve reports, recomputed from state and inputs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Flow out of the outlet port (Eq. 14), m^3/s.
    pub q_d: f64,
    /// Flow into the inlet port, m^3/s.
    pub q_u: f64,
    /// Spool displacement, m.
    pub x: f64,
    /// Spool velocity, m/s.
    pub v: f64,
    /// Intermediate pressure, Pa.
    pub p_m: f64,
    /// Valve-chamber pressure, Pa.
    pub p_c: f64,
    /// Damping-chamber pressure, Pa.
    pub p_p: f64,
    /// Metering pressure drop `p_c - p_d`, Pa.
    pub dp_c: f64,
    /// Dimensionless intermediate pressure, 1.
    pub r_m: f64,
    /// Cavitation index of throttle 1, 1.
    pub sigma_1: f64,
    /// Cavitation index of throttle 2, 1.
    pub sigma_2: f64,
    /// Cavitation index of the metering orifice, 1.
    pub sigma_c: f64,
    /// Flow through throttle 1 (Eq. 1), m^3/s.
    pub q_1: f64,
    /// Flow through throttle 2 (Eq. 2), m^3/s.
    pub q_2: f64,
    /// Flow through the metering orifice (Eq. 3), m^3/s.
    pub q_c: f64,
    /// Flow through the damper clearance d_t (Eq. 4), m^3/s.
    pub q_t: f64,
    /// Flow through the damper clearance d_p (Eq. 5), m^3/s.
    pub q_p: f64,
    /// Steady flow force (Eq. 9), N.
    pub F_s: f64,
    /// Transient flow force (Eq. 10), N.
    pub F_d: f64,
    /// Volume that has entered the inlet since initialization, m^3.
    pub vol_u: f64,
    /// Volume that has left the outlet since initialization, m^3.
    pub vol_d: f64,
    /// Fluid stored by compressibility since initialization (minus vapour), m^3.
    pub vol_stored: f64,
    /// Spool contact state: 0 moving, 1 on the left stop, 2 on the right stop, 3 stuck by friction.
    pub contact: i32,
}

// `Variables` (parameters, inputs and outputs) with the value references and accessors that
// `build.rs` generates from `modelDescription.xml`.
hybrid_model::fmu_variables!();
