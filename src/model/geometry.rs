//! Parameter validation and the constants the equations use, derived once from [`Parameters`].

use std::f64::consts::PI;
use std::fmt;

use super::fluid::Properties;
use super::variables::Parameters;

/// A parameter set that makes the model meaningless: names the parameter, its value and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// Structured name of the offending parameter (as in modelDescription.xml).
    pub name: &'static str,
    /// Its value (SI).
    pub value: f64,
    /// What is wrong with it.
    pub reason: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {} {}", self.name, self.value, self.reason)
    }
}

impl std::error::Error for ParamError {}

/// Constants of Eq. 1-14 for one parameter set. Every field is SI; the comment gives the unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// `c_d1 d1 pi sqrt(2/rho)`, m^4/(s Pa^0.5) per m of opening: Eq. 1 is `q1 = k1 a1 S(dp)`.
    pub k1: f64,
    /// Same for throttle 2 (Eq. 2).
    pub k2: f64,
    /// `c_dc pi sin(theta_c) sqrt(2/rho)`, m/(s Pa^0.5): Eq. 3 is `qc = kc_per_area A(h_c) S(dp)`.
    pub kc: f64,
    /// `d_c`, m.
    pub d_c: f64,
    /// `sin(2 theta_c) / 2`, 1.
    pub half_sin_2theta_c: f64,
    /// Laminar conductance of the clearance d_t (Eq. 4), m^3/(s Pa).
    pub g_t: f64,
    /// Laminar conductance of the clearance d_p (Eq. 5), m^3/(s Pa).
    pub g_p: f64,
    /// Initial axial openings, m.
    pub h01: f64,
    /// Initial axial opening of throttle 2, m.
    pub h02: f64,
    /// Squared radial clearances `((D_i - d_i)/2)^2`, m^2 (Eq. 6).
    pub delta1_sq: f64,
    /// Squared radial clearance of throttle 2, m^2.
    pub delta2_sq: f64,
    /// Spool areas of Eq. 8, m^2.
    pub a_c: f64,
    /// `A_u`, m^2.
    pub a_u: f64,
    /// `A_m`, m^2.
    pub a_m: f64,
    /// `A_p`, m^2.
    pub a_p: f64,
    /// `A_d`, m^2.
    pub a_d: f64,
    /// `2 pi cos(theta_f) c_d1 d1`, m (Eq. 9, first term per m of opening and Pa).
    pub fs1: f64,
    /// `2 pi cos(theta_f) c_d2 d2`, m.
    pub fs2: f64,
    /// `pi sqrt(2 rho) c_d1 d1 l_1`, m^2 (kg/m^3)^0.5 (Eq. 10, first term).
    pub fd1: f64,
    /// `pi sqrt(2 rho) c_d2 d2 l_2`.
    pub fd2: f64,
    /// Spring rate, N/m.
    pub k: f64,
    /// Spring precompression, m.
    pub x0: f64,
    /// Moving mass `m + m_f`, kg.
    pub mass: f64,
    /// Coulomb friction, N.
    pub f_c: f64,
    /// Right stop, m.
    pub x_max: f64,
    /// Chamber volumes at x = 0, m^3.
    pub v_m: f64,
    /// Valve-chamber volume at x = 0, m^3.
    pub v_c0: f64,
    /// Damping-chamber volume at x = 0, m^3.
    pub v_p0: f64,
    /// Bulk modulus, Pa.
    pub beta: f64,
    /// Vapour pressure, Pa.
    pub p_vap: f64,
    /// Orifice regularisation pressure, Pa.
    pub p_tr: f64,
}

impl ParamError {
    /// `name = value` and what is wrong with it.
    pub fn new(name: &'static str, value: f64, reason: impl Into<String>) -> Self {
        ParamError {
            name,
            value,
            reason: reason.into(),
        }
    }
}

/// `Ok(value)` when `ok` holds, else the error `name = value <reason>`.
fn require(name: &'static str, value: f64, ok: bool, reason: &str) -> Result<f64, ParamError> {
    if ok {
        Ok(value)
    } else {
        Err(ParamError::new(name, value, reason))
    }
}

pub(super) fn positive(name: &'static str, value: f64) -> Result<f64, ParamError> {
    let ok = value.is_finite() && value > 0.0;
    require(name, value, ok, "must be positive and finite")
}

pub(super) fn non_negative(name: &'static str, value: f64) -> Result<f64, ParamError> {
    let ok = value.is_finite() && value >= 0.0;
    require(name, value, ok, "must be zero or positive and finite")
}

fn unit_interval(name: &'static str, value: f64) -> Result<f64, ParamError> {
    let ok = value.is_finite() && value > 0.0 && value <= 1.0;
    require(name, value, ok, "must lie in (0, 1]")
}

fn acute_angle(name: &'static str, value: f64) -> Result<f64, ParamError> {
    let ok = value.is_finite() && value > 0.0 && value < 0.5 * PI;
    require(name, value, ok, "must lie in (0, pi/2) rad")
}

fn less_than(
    name: &'static str,
    value: f64,
    other: &'static str,
    bound: f64,
) -> Result<(), ParamError> {
    let reason = format!("must be below {other} = {bound}");
    require(name, value, value < bound, &reason).map(|_| ())
}

fn disc(d: f64) -> f64 {
    0.25 * PI * d * d
}

/// `check!(rule: group.field, ...)`: `rule("group.field", group.field)?` for each parameter, in
/// order; the parameter's name (as in modelDescription.xml) is its path in [`Parameters`].
macro_rules! check {
    ($rule:ident: $($group:ident.$field:ident),+) => {
        $($rule(concat!(stringify!($group), ".", stringify!($field)), $group.$field)?;)+
    };
}

impl Geometry {
    /// Validates `p` and derives the constants. The first violated rule is reported.
    pub fn new(p: &Parameters) -> Result<Self, ParamError> {
        let (pc, damper, meter) = (&p.pc, &p.damper, &p.meter);
        check!(positive: pc.D1, pc.d1, pc.h01, pc.D2, pc.d2, pc.h02, pc.D0, pc.k);
        check!(non_negative: pc.x0);
        check!(positive: pc.m);
        check!(non_negative: pc.m_f);
        check!(positive: pc.V_m);
        check!(unit_interval: pc.c_d1, pc.c_d2);
        check!(acute_angle: pc.theta_f);
        check!(non_negative: pc.l_1, pc.l_2, pc.F_c);
        check!(positive: pc.x_max);
        less_than("pc.d1", pc.d1, "pc.D1", pc.D1)?;
        less_than("pc.d2", pc.d2, "pc.D2", pc.D2)?;
        less_than("pc.x_max", pc.x_max, "pc.h01", pc.h01)?;
        less_than("pc.x_max", pc.x_max, "pc.h02", pc.h02)?;
        if pc.D0 < pc.d1 {
            return Err(ParamError::new(
                "pc.D0",
                pc.D0,
                format!(
                    "must be at least pc.d1 = {} (D0 = d1: no compensation)",
                    pc.d1
                ),
            ));
        }
        check!(positive: damper.d_t, damper.l_t, damper.delta_t, damper.d_p, damper.l_p);
        check!(positive: damper.delta_p, damper.V_p0);
        less_than("damper.d_t", damper.d_t, "damper.d_p", damper.d_p)?;
        check!(positive: meter.d_c);
        check!(acute_angle: meter.theta_c);
        check!(positive: meter.V_c0);
        check!(unit_interval: meter.c_dc);
        let fl = Properties::new(&p.fluid)?;
        positive("solver.p_tr", p.solver.p_tr)?;

        // Eq. 8.
        let a_c = disc(pc.D0) + disc(damper.d_t) - disc(pc.d2);
        let a_u = disc(pc.D0) - disc(pc.d1);
        let a_m = disc(pc.d2) - disc(pc.d1);
        let a_p = disc(damper.d_p) - disc(damper.d_t);
        let a_d = disc(damper.d_p);
        if a_c <= 0.0 {
            return Err(ParamError::new(
                "damper.d_t",
                damper.d_t,
                format!("gives a non-positive valve-chamber area A_c = {a_c} m2 (Eq. 8)"),
            ));
        }
        // The chamber volumes must stay positive over the whole travel.
        for (name, v0, a) in [
            ("pc.V_m", pc.V_m, a_m),
            ("meter.V_c0", meter.V_c0, a_c),
            ("damper.V_p0", damper.V_p0, a_p),
        ] {
            if v0 + a.min(0.0) * pc.x_max <= 0.0 {
                return Err(ParamError::new(
                    name,
                    v0,
                    format!("leaves no volume at x = pc.x_max = {} m", pc.x_max),
                ));
            }
        }
        let sqrt_2_over_rho = (2.0 / fl.rho).sqrt();
        let sqrt_2rho = (2.0 * fl.rho).sqrt();
        let delta1 = 0.5 * (pc.D1 - pc.d1);
        let delta2 = 0.5 * (pc.D2 - pc.d2);
        Ok(Self {
            k1: pc.c_d1 * pc.d1 * PI * sqrt_2_over_rho,
            k2: pc.c_d2 * pc.d2 * PI * sqrt_2_over_rho,
            kc: meter.c_dc * PI * meter.theta_c.sin() * sqrt_2_over_rho,
            d_c: meter.d_c,
            half_sin_2theta_c: 0.5 * (2.0 * meter.theta_c).sin(),
            g_t: PI * damper.d_t * damper.delta_t.powi(3) / (12.0 * fl.mu * damper.l_t),
            g_p: PI * damper.d_p * damper.delta_p.powi(3) / (12.0 * fl.mu * damper.l_p),
            h01: pc.h01,
            h02: pc.h02,
            delta1_sq: delta1 * delta1,
            delta2_sq: delta2 * delta2,
            a_c,
            a_u,
            a_m,
            a_p,
            a_d,
            fs1: 2.0 * PI * pc.theta_f.cos() * pc.c_d1 * pc.d1,
            fs2: 2.0 * PI * pc.theta_f.cos() * pc.c_d2 * pc.d2,
            fd1: PI * sqrt_2rho * pc.c_d1 * pc.d1 * pc.l_1,
            fd2: PI * sqrt_2rho * pc.c_d2 * pc.d2 * pc.l_2,
            k: pc.k,
            x0: pc.x0,
            mass: pc.m + pc.m_f,
            f_c: pc.F_c,
            x_max: pc.x_max,
            v_m: pc.V_m,
            v_c0: meter.V_c0,
            v_p0: damper.V_p0,
            beta: fl.beta,
            p_vap: fl.p_vap,
            p_tr: p.solver.p_tr,
        })
    }

    /// Nominal magnitude of each state `[x, v, psi_m, psi_c, psi_p]` (m, m/s, Pa): the stroke,
    /// a stroke per 10 ms, 1 MPa. The integrator's absolute tolerances and finite-difference
    /// increments, and the time increment of the output derivatives, are relative to it.
    pub fn state_nominal(&self) -> [f64; 5] {
        [self.x_max, 0.1, 1e6, 1e6, 1e6]
    }

    /// Largest needle opening for which Eq. 3's annulus stays positive, m.
    pub fn h_c_limit(&self) -> f64 {
        self.d_c / self.half_sin_2theta_c
    }

    /// Metering-orifice coefficient of Eq. 3, `c_dc pi h_c sin(theta_c) (d_c - h_c/2 sin 2theta_c) sqrt(2/rho)`,
    /// m^3/(s Pa^0.5), for an opening `h_c` in m (clamped to `[0, h_c_limit]`).
    #[inline]
    pub fn metering_coefficient(&self, h_c_m: f64) -> f64 {
        let h = h_c_m.clamp(0.0, self.h_c_limit());
        self.kc * h * (self.d_c - h * self.half_sin_2theta_c)
    }

    /// Laminar conductance of the two damper clearances in series, m^3/(s Pa).
    pub fn g_series(&self) -> f64 {
        self.g_t * self.g_p / (self.g_t + self.g_p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::valve::description::VARIABLES;
    use crate::model::variables::Variables;
    use hybrid_model::{Causality, VarType};

    /// A Real parameter set to NaN that `Geometry::new` refuses is named as in
    /// modelDescription.xml.
    #[test]
    fn a_refused_parameter_is_named_by_its_variable() {
        let mut refused = 0;
        for v in VARIABLES {
            if v.causality != Causality::Parameter || v.ty != VarType::Real {
                continue;
            }
            let mut vars = Variables::start_values();
            assert!(vars.set_real(v.vr, f64::NAN), "{}", v.name);
            if let Err(e) = Geometry::new(&vars.params) {
                assert_eq!(e.name, v.name);
                refused += 1;
            }
        }
        assert!(refused >= 30, "{refused} parameters refused");
    }
}
