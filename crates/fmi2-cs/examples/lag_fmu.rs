//! A complete FMU in one file: a first-order lag `y' = (u - y) / tau`, exported through the
//! generic layer. Built as a `cdylib` (`cargo build --example lag_fmu`), it is the shared
//! library of a Co-Simulation and Model Exchange FMU with model identifier `Lag` (one
//! continuous state `y`, no event indicators); the `exports` test loads it.

use fmi2_cs::{Causality, Ctx, EventInfo, Fmi2Model, ModelError, VarInfo, VarType, Variability};

const TAU: u32 = 0;
const U: u32 = 1;
const Y: u32 = 2;

const fn real(
    name: &'static str,
    vr: u32,
    causality: Causality,
    variability: Variability,
) -> VarInfo {
    VarInfo::new(name, vr, VarType::Real, causality, variability)
}

static VARIABLES: [VarInfo; 3] = [
    real("tau", TAU, Causality::Parameter, Variability::Fixed),
    real("u", U, Causality::Input, Variability::Continuous),
    real("y", Y, Causality::Output, Variability::Continuous),
];

/// The whole state of the model.
#[derive(Clone)]
pub struct Lag {
    tau: f64,
    u: f64,
    y: f64,
}

impl Fmi2Model for Lag {
    const MODEL_IDENTIFIER: &'static str = "Lag";
    const GUID: &'static str = "{8c4e810f-3df3-4a00-8276-176fa3c9f000}";
    const VARIABLES: &'static [VarInfo] = &VARIABLES;
    const LOG_CATEGORIES: &'static [&'static str] = &[];
    const MODEL_EXCHANGE: bool = true;
    const N_STATES: usize = 1;

    fn instantiate(_resource_location: Option<&str>) -> Result<Self, String> {
        Ok(Lag {
            tau: 1.0,
            u: 0.0,
            y: 0.0,
        })
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        Ok(match vr {
            TAU => self.tau,
            U => self.u,
            _ => self.y,
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        match vr {
            TAU if value > 0.0 => self.tau = value,
            TAU => return Err("tau must be positive".to_owned()),
            _ => self.u = value,
        }
        Ok(())
    }

    fn exit_initialization(&mut self, _: &mut Ctx<'_>) -> Result<(), ModelError> {
        self.y = self.u; // start in steady state
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, _: &mut Ctx<'_>) -> Result<(), ModelError> {
        self.y = self.u + (self.y - self.u) * (-h / self.tau).exp();
        Ok(())
    }

    fn serialize_state(&self) -> Vec<u8> {
        [self.tau, self.u, self.y]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect()
    }

    fn deserialize_state(&self, bytes: &[u8]) -> Result<Self, String> {
        let x: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        match x[..] {
            [tau, u, y] if bytes.len() == 24 => Ok(Lag { tau, u, y }),
            _ => Err(format!("expected 24 bytes, got {}", bytes.len())),
        }
    }

    fn set_time(&mut self, _t: f64) -> Result<(), ModelError> {
        Ok(()) // the lag does not depend on time
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        self.y = x[0];
        Ok(())
    }

    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), ModelError> {
        x[0] = self.y;
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = (self.u - self.y) / self.tau;
        Ok(())
    }

    fn get_event_indicators(&mut self, _z: &mut [f64]) -> Result<(), ModelError> {
        Ok(())
    }

    fn get_nominals_of_continuous_states(&mut self, n: &mut [f64]) -> Result<(), ModelError> {
        n[0] = 1.0;
        Ok(())
    }

    fn enter_event_mode(&mut self, _: &mut Ctx<'_>) -> Result<(), ModelError> {
        Ok(())
    }

    fn new_discrete_states(&mut self, _: &mut Ctx<'_>) -> Result<EventInfo, ModelError> {
        Ok(EventInfo::default()) // no discrete states: the iteration converges at once
    }

    fn enter_continuous_time_mode(&mut self, _: &mut Ctx<'_>) -> Result<(), ModelError> {
        Ok(())
    }

    fn completed_integrator_step(&mut self, _: bool, _: &mut Ctx<'_>) -> Result<bool, ModelError> {
        Ok(false)
    }
}

fmi2_cs::export_fmi2!(Lag);
