//! The water properties the equations use, from the `fluid.` parameters: the paper's constants
//! (`fluid.properties = 0`, the default) or liquid water at a temperature and pressure
//! (`fluid.properties = 1`) from the `water` crate: IAPWS-IF97 region 1 for the density and
//! the bulk modulus, the IF97 saturation-pressure equation for the vapour pressure, and the
//! IAPWS 2008 formulation for the viscosity.
//!
//! The bulk modulus with `fluid.properties = 1` is the isentropic one, `rho w^2`: the chamber
//! pressures (Eq. 11-13) change within micro- to milliseconds, while heat needs seconds to
//! diffuse across a chamber of millimetre size, so the compression is adiabatic (the reasoning
//! and the numbers are in `crates/water/README.md`).

use water::{Liquid, Quantity};

use super::geometry::{ParamError, non_negative, positive};
use super::variables::FluidParams;

/// `fluid.properties`: the paper's constant properties.
pub const PROPERTIES_CONSTANT: i32 = 0;
/// `fluid.properties`: liquid water at `fluid.T` and `fluid.p_ref` (IAPWS).
pub const PROPERTIES_IAPWS: i32 = 1;

/// The properties of the fluid in the valve, constant over a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Properties {
    /// Density, kg/m^3 (Eq. 1-3, 10).
    pub rho: f64,
    /// Dynamic viscosity, Pa s (Eq. 4, 5).
    pub mu: f64,
    /// Bulk modulus, Pa (Eq. 11-13).
    pub beta: f64,
    /// Vapour pressure (absolute), Pa (cavitation indices, chamber cavitation).
    pub p_vap: f64,
}

impl Properties {
    /// The properties selected by `fl.properties`; an error names the offending parameter.
    pub fn new(fl: &FluidParams) -> Result<Self, ParamError> {
        match fl.properties {
            PROPERTIES_CONSTANT => {
                positive("fluid.rho", fl.rho)?;
                positive("fluid.mu", fl.mu)?;
                positive("fluid.beta", fl.beta)?;
                non_negative("fluid.p_vap", fl.p_vap)?;
                Ok(Self {
                    rho: fl.rho,
                    mu: fl.mu,
                    beta: fl.beta,
                    p_vap: fl.p_vap,
                })
            }
            PROPERTIES_IAPWS => {
                let water = Liquid::new(fl.T, fl.p_ref).map_err(|e| {
                    let (name, value) = match e.quantity {
                        Quantity::Pressure => ("fluid.p_ref", fl.p_ref),
                        Quantity::Temperature | Quantity::Density => ("fluid.T", fl.T),
                    };
                    ParamError::new(
                        name,
                        value,
                        format!("{} (fluid.properties = {PROPERTIES_IAPWS})", e.reason),
                    )
                })?;
                Ok(Self {
                    rho: water.density_kg_m3,
                    mu: water.dynamic_viscosity_pa_s,
                    beta: water.isentropic_bulk_modulus_pa,
                    p_vap: water.vapour_pressure_pa,
                })
            }
            other => Err(ParamError::new(
                "fluid.properties",
                f64::from(other),
                format!(
                    "must be {PROPERTIES_CONSTANT} (constants) or {PROPERTIES_IAPWS} (IAPWS-IF97 at fluid.T)"
                ),
            )),
        }
    }
}
