//! The Model Exchange test model: a bouncing ball.
//!
//! States `h` (height, m) and `v` (velocity, m/s): `der(h) = v`, `der(v) = -g + u` with the
//! input acceleration `u` (m/s^2). One event indicator, `z = h`: when the ball reaches the
//! ground moving down, the event iteration reverses the velocity, `v := -e * v`, sets `h := 0`
//! and counts the bounce. The iteration is a fixed point: `newDiscreteStatesNeeded` is true
//! as long as an iteration changed a discrete value, so a bounce takes two iterations. A time
//! event at `t_kick` (s) adds `kick` (m/s) to `v` once. A completed integrator step with the
//! ball more than 1 mm below ground (a missed event) asks for event mode (a step event).
//!
//! `fmi2GetDerivatives` panics when `u_d` is 666 (to test the panic boundary).
//!
//! `Ball<CS>` implements Model Exchange, and Co-Simulation too when `CS` is true (its
//! `fmi2DoStep` steps the same equations exactly between bounces).

#![allow(dead_code)]

use fmi2_cs::{
    Causality, Ctx, EventInfo, Fmi2Model, FmuType, ModelError, VarInfo, VarType, Variability,
};

pub const GUID: &str = "{5a0c5e1e-ba11-4d2e-8f00-00000000ba11}";

// Real value references.
pub const H: u32 = 0;
pub const DER_H: u32 = 1;
pub const V: u32 = 2;
pub const DER_V: u32 = 3;
pub const G: u32 = 4;
pub const E: u32 = 5;
pub const U: u32 = 6;
pub const U_D: u32 = 7;
pub const T_KICK: u32 = 8;
pub const KICK: u32 = 9;
// Integer.
pub const BOUNCES: u32 = 0;

const INF: f64 = f64::INFINITY;

const fn real(
    name: &'static str,
    vr: u32,
    causality: Causality,
    variability: Variability,
    min: f64,
    max: f64,
    nominal: f64,
) -> VarInfo {
    VarInfo {
        name,
        vr,
        ty: VarType::Real,
        causality,
        variability,
        min,
        max,
        nominal,
        unit: "",
    }
}

use Causality::{Input, Local, Output, Parameter};
use Variability::{Continuous, Discrete, Fixed, Tunable};

pub static VARS: [VarInfo; 11] = [
    real("h", H, Output, Continuous, -INF, INF, 1.0),
    real("der(h)", DER_H, Local, Continuous, -INF, INF, 5.0),
    real("v", V, Output, Continuous, -INF, INF, 5.0),
    real("der(v)", DER_V, Local, Continuous, -INF, INF, 10.0),
    real("g", G, Parameter, Fixed, 0.0, 100.0, 10.0),
    real("e", E, Parameter, Tunable, 0.0, 1.0, 1.0),
    real("u", U, Input, Continuous, -4e7, 4e7, 1.0),
    real("u_d", U_D, Input, Discrete, -INF, INF, 1.0),
    real("t_kick", T_KICK, Parameter, Fixed, -INF, INF, 1.0),
    real("kick", KICK, Parameter, Fixed, -INF, INF, 1.0),
    VarInfo {
        name: "bounces",
        vr: BOUNCES,
        ty: VarType::Integer,
        causality: Output,
        variability: Discrete,
        min: -INF,
        max: INF,
        nominal: 1.0,
        unit: "",
    },
];

/// Nominal sizes of `h` (m) and `v` (m/s).
pub const NOMINALS: [f64; 2] = [1.0, 5.0];

#[derive(Clone, Debug, PartialEq)]
pub struct Ball<const CS: bool> {
    pub t: f64,
    pub h: f64,
    pub v: f64,
    pub g: f64,
    pub e: f64,
    pub u: f64,
    pub u_d: f64,
    pub t_kick: f64,
    pub kick: f64,
    pub kicked: bool,
    pub bounces: i32,
    pub ty: Option<FmuType>,
    /// Iterations of the current event (for the tests).
    pub iterations: u32,
}

/// Model Exchange and Co-Simulation.
pub type BallBoth = Ball<true>;
/// Model Exchange only.
pub type BallMe = Ball<false>;

impl<const CS: bool> Ball<CS> {
    fn accel(&self) -> f64 {
        -self.g + self.u
    }
}

impl<const CS: bool> Fmi2Model for Ball<CS> {
    const MODEL_IDENTIFIER: &'static str = "Ball";
    const GUID: &'static str = GUID;
    const VARIABLES: &'static [VarInfo] = &VARS;
    const LOG_CATEGORIES: &'static [&'static str] = &["logBall"];
    const MODEL_EXCHANGE: bool = true;
    const CO_SIMULATION: bool = CS;
    const N_STATES: usize = 2;
    const N_EVENT_INDICATORS: usize = 1;

    fn instantiate(_resource_location: Option<&str>) -> Result<Self, String> {
        Ok(Ball {
            t: 0.0,
            h: 1.0,
            v: 0.0,
            g: 9.81,
            e: 0.7,
            u: 0.0,
            u_d: 0.0,
            t_kick: 1e3,
            kick: 1.0,
            kicked: false,
            bounces: 0,
            ty: None,
            iterations: 0,
        })
    }

    fn fmu_type(&mut self, ty: FmuType) {
        self.ty = Some(ty);
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        Ok(match vr {
            H => self.h,
            DER_H => self.v,
            V => self.v,
            DER_V => self.accel(),
            G => self.g,
            E => self.e,
            U => self.u,
            U_D => self.u_d,
            T_KICK => self.t_kick,
            KICK => self.kick,
            _ => return Err(format!("no Real {vr}")),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        match vr {
            G => self.g = value,
            E => self.e = value,
            U => self.u = value,
            U_D => self.u_d = value,
            T_KICK => self.t_kick = value,
            KICK => self.kick = value,
            _ => return Err(format!("vr {vr} is not settable")),
        }
        Ok(())
    }

    fn get_integer(&mut self, _vr: u32) -> Result<i32, String> {
        Ok(self.bounces)
    }

    fn setup_experiment(
        &mut self,
        _: Option<f64>,
        start: f64,
        _: Option<f64>,
    ) -> Result<(), String> {
        self.t = start;
        Ok(())
    }

    fn exit_initialization(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        // Exact parabolas between bounces.
        let (mut now, end) = (t, t + h);
        while now < end {
            let a = self.accel();
            let dt = end - now;
            let h_end = self.h + self.v * dt + 0.5 * a * dt * dt;
            if h_end >= 0.0 || a >= 0.0 {
                self.h = h_end;
                self.v += a * dt;
                now = end;
            } else {
                // Time of impact: h + v s + a s^2 / 2 = 0, the positive root.
                let s = (-self.v - (self.v * self.v - 2.0 * a * self.h).sqrt()) / a;
                self.v = -self.e * (self.v + a * s);
                self.h = 0.0;
                self.bounces += 1;
                now += s.max(f64::EPSILON * now.abs().max(1.0));
            }
        }
        self.t = end;
        Ok(())
    }

    fn serialize_state(&self) -> Vec<u8> {
        let mut b = Vec::new();
        for x in [
            self.t,
            self.h,
            self.v,
            self.g,
            self.e,
            self.u,
            self.u_d,
            self.t_kick,
            self.kick,
        ] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        b.extend_from_slice(&self.bounces.to_le_bytes());
        b.push(u8::from(self.kicked));
        b
    }

    fn deserialize_state(&self, bytes: &[u8]) -> Result<Self, String> {
        if bytes.len() != 77 {
            return Err(format!("Ball payload of {} bytes, not 77", bytes.len()));
        }
        let f = |i: usize| f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap());
        Ok(Ball {
            t: f(0),
            h: f(1),
            v: f(2),
            g: f(3),
            e: f(4),
            u: f(5),
            u_d: f(6),
            t_kick: f(7),
            kick: f(8),
            bounces: i32::from_le_bytes(bytes[72..76].try_into().unwrap()),
            kicked: bytes[76] != 0,
            ty: self.ty,
            iterations: 0,
        })
    }

    fn set_time(&mut self, t: f64) -> Result<(), ModelError> {
        self.t = t;
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        self.h = x[0];
        self.v = x[1];
        Ok(())
    }

    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), ModelError> {
        x.copy_from_slice(&[self.h, self.v]);
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        assert!(self.u_d != 666.0, "Ball: u_d = 666");
        dx.copy_from_slice(&[self.v, self.accel()]);
        Ok(())
    }

    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), ModelError> {
        z[0] = self.h;
        Ok(())
    }

    fn get_nominals_of_continuous_states(&mut self, n: &mut [f64]) -> Result<(), ModelError> {
        n.copy_from_slice(&NOMINALS);
        Ok(())
    }

    fn enter_event_mode(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        self.iterations = 0;
        Ok(())
    }

    fn new_discrete_states(&mut self, ctx: &mut Ctx<'_>) -> Result<EventInfo, ModelError> {
        self.iterations += 1;
        let mut changed = false;
        if self.h <= 0.0 && self.v < 0.0 {
            self.v *= -self.e;
            self.h = 0.0;
            self.bounces += 1;
            changed = true;
            let text = format!("bounce {} at t = {}", self.bounces, self.t);
            ctx.log(fmi2_cs::Status::Ok, "logBall", &text);
        }
        if !self.kicked && self.t >= self.t_kick {
            self.v += self.kick;
            self.kicked = true;
            changed = true;
        }
        Ok(EventInfo {
            new_discrete_states_needed: changed,
            terminate_simulation: false,
            nominals_of_continuous_states_changed: false,
            values_of_continuous_states_changed: changed,
            next_event_time: (!self.kicked).then_some(self.t_kick),
        })
    }

    fn enter_continuous_time_mode(&mut self, _ctx: &mut Ctx<'_>) -> Result<(), ModelError> {
        Ok(())
    }

    fn completed_integrator_step(
        &mut self,
        _no_set_fmu_state_prior: bool,
        _ctx: &mut Ctx<'_>,
    ) -> Result<bool, ModelError> {
        Ok(self.h < -1e-3)
    }

    fn exact_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Option<Result<(), String>> {
        // d der(h) / d v = 1, d der(v) / d u = 1, d der(v) / d g = -1; everything else 0.
        if !unknowns.iter().all(|u| [DER_H, DER_V].contains(u)) {
            return None;
        }
        for (out, &unknown) in dv_unknown.iter_mut().zip(unknowns) {
            *out = knowns
                .iter()
                .zip(dv_known)
                .map(|(&k, &d)| match (unknown, k) {
                    (DER_H, V) | (DER_V, U) => d,
                    (DER_V, G) => -d,
                    _ => 0.0,
                })
                .sum();
        }
        Some(Ok(()))
    }
}
