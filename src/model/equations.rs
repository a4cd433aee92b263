//! The valve's equations: paper Eq. 1-14 as docs/MODEL.md reads them, for one hybrid mode.
//!
//! State vector (SI): `[x (m), v (m/s), psi_m, psi_c, psi_p (Pa)]`. `psi_i` is the pressure of
//! chamber `i` while it holds liquid. With `model.chamber_cavitation` on and chamber `i`
//! cavitating, its pressure is `fluid.p_vap` and `psi_i < p_vap` encodes the vapour volume
//! `V_vap = (p_vap - psi_i) V_i0 / beta` (docs/MODEL.md, "Chamber cavitation"): vapour forms and collapses
//! without creating or losing liquid volume, and `psi_i` stays continuous through the switch.

use super::contact::Contact;
use super::geometry::Geometry;
use super::variables::ModelSwitches;
use hydraulics::orifice::signed_root;

/// Number of continuous states.
pub const N_STATES: usize = 5;
/// Index of the spool displacement `x`, m.
pub const X: usize = 0;
/// Index of the spool velocity `v`, m/s.
pub const V: usize = 1;
/// Index of the intermediate chamber's `psi_m`, Pa.
pub const PM: usize = 2;
/// Index of the valve chamber's `psi_c`, Pa.
pub const PC: usize = 3;
/// Index of the damping chamber's `psi_p`, Pa.
pub const PP: usize = 4;
/// The three chambers' state indices, in the order m, c, p.
pub const CHAMBERS: [usize; 3] = [PM, PC, PP];

/// The discrete part of the state: spool contact and, per chamber, whether it holds vapour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mode {
    /// Spool contact (moving, on a stop, stuck).
    pub contact: Contact,
    /// Chambers m, c, p: true while cavitating (only with `model.chamber_cavitation`).
    pub cavitating: [bool; 3],
}

impl Default for Mode {
    fn default() -> Self {
        Self {
            contact: Contact::LeftStop,
            cavitating: [false; 3],
        }
    }
}

/// Inputs at one instant (SI): absolute pressures in Pa, needle opening in m. The same type
/// as the FMU's input variables.
pub use super::variables::Inputs as InputValues;

/// Everything Eq. 1-14 give at one instant. SI units throughout.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Evaluation {
    /// Chamber pressures m, c, p actually acting (p_vap while cavitating), Pa.
    pub p: [f64; 3],
    /// Throttle 1 flow (Eq. 1), m^3/s.
    pub q1: f64,
    /// Throttle 2 flow (Eq. 2), m^3/s.
    pub q2: f64,
    /// Metering flow (Eq. 3), m^3/s.
    pub qc: f64,
    /// Damper clearance d_t flow (Eq. 4), m^3/s.
    pub qt: f64,
    /// Damper clearance d_p flow (Eq. 5), m^3/s.
    pub qp: f64,
    /// Steady flow force (Eq. 9), N, positive closing.
    pub f_s: f64,
    /// Transient flow force (Eq. 10), N.
    pub f_d: f64,
    /// Net force on the spool without friction and stop reactions (Eq. 7 right side minus spring), N.
    pub f_net: f64,
    /// Inlet port flow `q1 - A_u v`, m^3/s.
    pub q_u: f64,
    /// Outlet port flow (Eq. 14), m^3/s.
    pub q_d: f64,
    /// Time derivative of the state.
    pub dydt: [f64; N_STATES],
    /// `sum_i A_i psi_i v / beta` over the liquid chambers, m^3/s: the part of
    /// `d/dt (V_i(x) psi_i / beta)` that is not compression (see [`stored_volume`]).
    pub work_rate: f64,
}

/// Evaluates Eq. 1-14 at state `y`, inputs `u`, in mode `mode`.
#[inline]
pub fn evaluate(
    g: &Geometry,
    sw: &ModelSwitches,
    u: &InputValues,
    y: &[f64; N_STATES],
    mode: &Mode,
) -> Evaluation {
    evaluate_inlined(g, sw, u, y, mode)
}

/// The state derivatives and the quadrature integrands `[q_u, q_d, work_rate]` of
/// [`evaluate`], bit for bit: the same code inlined, so that what the integrator does not need
/// is not stored (the integrator calls this several times per step). Inlined into its caller,
/// so that the results go straight where the caller keeps them.
#[inline(always)]
pub fn rates(
    g: &Geometry,
    sw: &ModelSwitches,
    u: &InputValues,
    y: &[f64; N_STATES],
    mode: &Mode,
) -> ([f64; N_STATES], [f64; 3]) {
    let e = evaluate_inlined(g, sw, u, y, mode);
    (e.dydt, [e.q_u, e.q_d, e.work_rate])
}

#[inline(always)]
fn evaluate_inlined(
    g: &Geometry,
    sw: &ModelSwitches,
    u: &InputValues,
    y: &[f64; N_STATES],
    mode: &Mode,
) -> Evaluation {
    let x = y[X];
    let v = y[V];
    let mut p = [y[PM], y[PC], y[PP]];
    for (i, cav) in mode.cavitating.iter().enumerate() {
        if *cav {
            p[i] = g.p_vap;
        }
    }
    let [p_m, p_c, p_p] = p;

    // Eq. 6, h_x clamped at 0 (docs/MODEL.md, "Throttle overlap").
    let hx1 = (g.h01 - x).max(0.0);
    let hx2 = (g.h02 - x).max(0.0);
    let a1 = (hx1 * hx1 + g.delta1_sq).sqrt();
    let a2 = (hx2 * hx2 + g.delta2_sq).sqrt();
    let dp1 = u.p_u - p_m;
    let dp2 = p_m - p_c;
    let s1 = signed_root(dp1, g.p_tr);
    let s2 = signed_root(dp2, g.p_tr);
    let sc = signed_root(p_c - u.p_d, g.p_tr);

    let q1 = g.k1 * a1 * s1; // Eq. 1
    let q2 = g.k2 * a2 * s2; // Eq. 2
    let qc = g.metering_coefficient(u.h_c) * sc; // Eq. 3
    let qt = g.g_t * (p_c - p_p); // Eq. 4
    let qp = g.g_p * (p_p - u.p_d); // Eq. 5

    // Eq. 9: the second drop is p_m - p_c unless the printed form is asked for (docs/MODEL.md,
    // "Eq. 9, throttle 2").
    let dp2_force = if sw.eq9_literal { p_m - u.p_d } else { dp2 };
    let f_s = g.fs1 * a1 * dp1 + g.fs2 * a2 * dp2_force;
    // Eq. 10 with the signed root and the paper's sign (docs/MODEL.md, "Signed square root",
    // "Sign of the damping length").
    let f_d = v * (g.fd1 * hx1 * s1 / a1 + g.fd2 * hx2 * s2 / a2);
    // Eq. 7 right-hand side with Eq. 8's areas, minus the spring.
    let f_pressure = g.a_c * p_c - g.a_u * u.p_u + g.a_m * p_m + g.a_p * p_p - g.a_d * u.p_d;
    let f_net = f_pressure + f_s + f_d - g.k * (x + g.x0);

    let mut dydt = [0.0; N_STATES];
    let moving = match mode.contact {
        Contact::Moving { dir } => {
            dydt[X] = v;
            // Eq. 7: (m + m_f) dv/dt = f_net - sgn(v) F_c, the sign held by the mode
            // (docs/MODEL.md, "Coulomb friction").
            dydt[V] = (f_net - f64::from(dir) * g.f_c) / g.mass;
            true
        }
        Contact::LeftStop | Contact::RightStop | Contact::Stuck => false,
    };
    let v_eff = if moving { v } else { 0.0 };

    // Eq. 11 (with the A_m terms, docs/MODEL.md "Eq. 11"), Eq. 12, Eq. 13: net inflow minus
    // volume growth.
    let net = [
        q1 - q2 - g.a_m * v_eff,
        q2 - qc - qt - g.a_c * v_eff,
        qt - qp - g.a_p * v_eff,
    ];
    let vol = [g.v_m + g.a_m * x, g.v_c0 + g.a_c * x, g.v_p0 + g.a_p * x];
    let vol0 = [g.v_m, g.v_c0, g.v_p0];
    let area = [g.a_m, g.a_c, g.a_p];
    let mut work_rate = 0.0;
    for i in 0..3 {
        // While cavitating, psi is the scaled vapour volume, referred to the volume at x = 0.
        let compliance = if mode.cavitating[i] { vol0[i] } else { vol[i] } / g.beta;
        dydt[CHAMBERS[i]] = net[i] / compliance;
        if !mode.cavitating[i] {
            work_rate += area[i] * y[CHAMBERS[i]] * v_eff / g.beta;
        }
    }

    let q_u = q1 - g.a_u * v_eff;
    // Eq. 14: the outlet sees the whole right end, A_d, unless the printed A_p is asked for
    // (docs/MODEL.md, "Eq. 14, outlet flow").
    let a_out = if sw.eq14_literal { g.a_p } else { g.a_d };
    let q_d = qc + qp + a_out * v_eff;

    Evaluation {
        p,
        q1,
        q2,
        qc,
        qt,
        qp,
        f_s,
        f_d,
        f_net,
        q_u,
        q_d,
        dydt,
        work_rate,
    }
}

/// `sum_i w_i psi_i` with `w_i = V_i(x) / beta` for a liquid chamber and `V_i0 / beta` for a
/// cavitating one, m^3.
///
/// The fluid stored by compressibility (minus vapour) since a reference instant is
/// `stored_volume(t) - stored_volume(t0) - int work_rate dt` plus a constant at each cavitation
/// switch, because `V dpsi / beta = d(V psi / beta) - A psi dx / beta`. It is computed from the
/// states, independently of the port flows, so that the volume balance `int q_u - int q_d =
/// stored` is a real check on Eq. 11-14.
pub fn stored_volume(g: &Geometry, y: &[f64; N_STATES], mode: &Mode) -> f64 {
    let x = y[X];
    let vol = [g.v_m + g.a_m * x, g.v_c0 + g.a_c * x, g.v_p0 + g.a_p * x];
    let vol0 = [g.v_m, g.v_c0, g.v_p0];
    (0..3)
        .map(|i| if mode.cavitating[i] { vol0[i] } else { vol[i] } * y[CHAMBERS[i]] / g.beta)
        .sum()
}
