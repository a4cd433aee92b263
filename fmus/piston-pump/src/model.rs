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
//! # Integration over a communication step
//!
//! Exact, no integrator: with the speed a ramp `n(t) = n0 + n' t` the angle advances by
//! `n0 h + n' h^2 / 2`, and the displaced volume is `V_disp / 6` times the change of
//! `sum_k F(theta - phi_k)`, where `F(phi) = int_0^phi max(0, sin) = 2 floor(phi / 2pi) +
//! G(phi mod 2pi)`, `G(r) = 1 - cos r` on `[0, pi)` and `2` on `[pi, 2pi)`. The pressure is a
//! ramp too, and the leakage (linear in `p`) and relief (piecewise linear in `p`) volumes are
//! integrated in closed form.

#![allow(non_snake_case)]
#![forbid(unsafe_code)]

use std::f64::consts::{PI, TAU};
use std::fmt;

use serde::{Deserialize, Serialize};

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

/// All variables of the FMU: the target of the generated value-reference accessors.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Variables {
    /// Parameters and calculated parameters.
    pub params: Parameters,
    /// Inputs.
    pub inputs: Inputs,
    /// Outputs.
    pub outputs: Outputs,
}

// Value references (`vr::...`), `Variables::start_values()` and the get/set accessors, generated
// by `build.rs` from `modelDescription.xml`.
include!(concat!(env!("OUT_DIR"), "/variables_access.rs"));

/// Why the pump cannot start or step.
#[derive(Debug, Clone, PartialEq)]
pub enum PumpError {
    /// A parameter is out of its physical range.
    Parameter(String),
    /// The inputs over the step are not usable.
    Input(String),
}

impl fmt::Display for PumpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PumpError::Parameter(m) => write!(f, "invalid parameter: {m}"),
            PumpError::Input(m) => write!(f, "invalid input: {m}"),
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

/// The pump being simulated: the parameters and the state (angle, delivered volume).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pump {
    params: Parameters,
    /// Shaft angle in `[0, 2 pi)`, rad.
    theta: f64,
    /// Delivered volume since the start, m^3.
    vol: f64,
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
        self.V_disp = TAU * r.q / (r.eta_v * r.n);
        self.k_leak = r.q * (1.0 - r.eta_v) / (r.eta_v * r.dp);
        Ok(self)
    }
}

impl Pump {
    /// A pump at `init.theta` with nothing delivered yet.
    pub fn new(params: &Parameters) -> Result<Self, PumpError> {
        let params = params.with_calculated()?;
        if !params.init.theta.is_finite() {
            return Err(PumpError::Parameter("init.theta must be finite".into()));
        }
        Ok(Self {
            params,
            theta: params.init.theta.rem_euclid(TAU),
            vol: 0.0,
        })
    }

    /// The parameters, with the calculated ones.
    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// Leakage flow at delivery pressure `p_pa`, m^3/s.
    fn leak(&self, p_pa: f64) -> f64 {
        self.params.k_leak * (p_pa - self.params.p_case)
    }

    /// Relief flow at delivery pressure `p_pa`, m^3/s.
    fn relief(&self, p_pa: f64) -> f64 {
        let r = self.params.relief;
        if r.on {
            r.k * (p_pa - self.params.p_case - r.dp_crack).max(0.0)
        } else {
            0.0
        }
    }

    /// The outputs for the current state and inputs.
    pub fn outputs(&self, u: &Inputs) -> Outputs {
        let q_disp = u.n * self.params.V_disp / 6.0 * delivery_shape(self.theta);
        let q_leak = self.leak(u.p);
        let q_relief = self.relief(u.p);
        Outputs {
            q: q_disp - q_leak - q_relief,
            vol: self.vol,
            theta: self.theta,
            q_disp,
            q_leak,
            q_relief,
        }
    }

    /// Time derivative of the delivered flow, m^3/s^2, with the pressure changing at `dp_dt`
    /// (Pa/s) and the speed at `dn_dt` (rad/s^2): the ripple, `n^2 V_disp / 6` times the sum of
    /// `cos(theta - phi_k)` over the delivering pistons, the speed change, and the pressure
    /// dependence of leakage and relief.
    pub fn flow_rate_of_change(&self, u: &Inputs, dp_dt: f64, dn_dt: f64) -> f64 {
        let slope: f64 = (0..THROWS)
            .map(|k| {
                let a = self.theta - phase(k);
                if a.sin() > 0.0 { a.cos() } else { 0.0 }
            })
            .sum();
        let per_rev = self.params.V_disp / 6.0;
        let r = self.params.relief;
        let relief_gain = if r.on && u.p - self.params.p_case > r.dp_crack {
            r.k
        } else {
            0.0
        };
        per_rev * (u.n * u.n * slope + dn_dt * delivery_shape(self.theta))
            - (self.params.k_leak + relief_gain) * dp_dt
    }

    /// Advances by `h_s` seconds with the inputs starting at `u` and changing at
    /// `dp_dt` (Pa/s) and `dn_dt` (rad/s^2).
    pub fn step(&mut self, u: &Inputs, dp_dt: f64, dn_dt: f64, h_s: f64) -> Result<(), PumpError> {
        let n_end = u.n + dn_dt * h_s;
        if !(u.n >= 0.0 && n_end >= 0.0) {
            return Err(PumpError::Input(format!(
                "the shaft speed must not be negative (from {} to {n_end} rad/s over the step)",
                u.n
            )));
        }
        let d_theta = h_s * (u.n + 0.5 * dn_dt * h_s);
        let displaced = self.params.V_disp / 6.0
            * (delivery_integral(self.theta + d_theta) - delivery_integral(self.theta));
        let gauge = u.p - self.params.p_case;
        let leaked = self.params.k_leak * h_s * (gauge + 0.5 * dp_dt * h_s);
        let r = self.params.relief;
        let relieved = if r.on {
            r.k * positive_part_integral(gauge - r.dp_crack, dp_dt, h_s)
        } else {
            0.0
        };
        self.vol += displaced - leaked - relieved;
        self.theta = (self.theta + d_theta).rem_euclid(TAU);
        Ok(())
    }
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

    #[test]
    fn rating_is_met() {
        let p = defaults();
        let mut pump = Pump::new(&p).unwrap();
        let u = Inputs {
            p: p.p_case + p.rated.dp,
            n: p.rated.n,
        };
        // One revolution in 1000 steps: the mean delivered flow is the rated flow.
        let period = TAU / u.n;
        for _ in 0..1000 {
            pump.step(&u, 0.0, 0.0, period / 1000.0).unwrap();
        }
        let mean = pump.outputs(&u).vol / period;
        assert!((mean / p.rated.q - 1.0).abs() < 1e-9, "{mean}");
        assert!(pump.theta.abs() < 1e-9 || (pump.theta - TAU).abs() < 1e-9);
    }

    #[test]
    fn step_volume_is_the_integral_of_the_flow() {
        let p = defaults();
        let u0 = Inputs { p: 5e6, n: 100.0 };
        let (dp_dt, dn_dt, h) = (2e8, 3e3, 0.02);
        let mut pump = Pump::new(&p).unwrap();
        pump.step(&u0, dp_dt, dn_dt, h).unwrap();
        // The same from fine steps with the flow at each midpoint.
        let mut fine = Pump::new(&p).unwrap();
        let n = 20_000;
        let d = h / n as f64;
        let mut vol = 0.0;
        for i in 0..n {
            let t = i as f64 * d;
            let u = Inputs {
                p: u0.p + dp_dt * t,
                n: u0.n + dn_dt * t,
            };
            fine.step(&u, dp_dt, dn_dt, 0.5 * d).unwrap();
            let um = Inputs {
                p: u0.p + dp_dt * (t + 0.5 * d),
                n: u0.n + dn_dt * (t + 0.5 * d),
            };
            vol += fine.outputs(&um).q * d;
            fine.step(&um, dp_dt, dn_dt, 0.5 * d).unwrap();
        }
        let exact = pump.outputs(&u0).vol;
        assert!((exact - vol).abs() < 1e-9 * exact.abs(), "{exact} vs {vol}");
        assert!((exact - fine.vol).abs() < 1e-12 * exact.abs());
    }

    #[test]
    fn relief_integral_is_exact_across_cracking() {
        let mut p = defaults();
        p.relief.dp_crack = 1e6;
        p.relief.k = 1e-10;
        p.rated.eta_v = 1.0; // no leakage
        let mut pump = Pump::new(&p).unwrap();
        let u = Inputs {
            p: p.p_case,
            n: 0.0,
        };
        // Gauge pressure from 0 to 3 MPa over 1 s: the relief passes k * (2 MPa)^2 / 2 / (3 MPa/s).
        pump.step(&u, 3e6, 0.0, 1.0).unwrap();
        let expected = -1e-10 * 0.5 * 2e6 * 2e6 / 3e6;
        assert!((pump.vol - expected).abs() < 1e-15, "{}", pump.vol);
    }

    #[test]
    fn refuses_bad_ratings_and_negative_speed() {
        let mut p = defaults();
        p.rated.eta_v = 1.5;
        assert!(Pump::new(&p).is_err());
        let mut pump = Pump::new(&defaults()).unwrap();
        let u = Inputs { p: 1e5, n: 1.0 };
        assert!(pump.step(&u, 0.0, -100.0, 0.1).is_err());
    }
}
