//! Analytic partial derivatives of the valve's equations (paper Eq. 1-14 as
//! [`evaluate`](super::equations::evaluate) implements them) in one hybrid mode: the state
//! derivatives and the quadrature integrands (`q_u`, `q_d`, the work term) with respect to the
//! states `[x, v, psi_m, psi_c, psi_p]` and the inputs `[p_u, p_d, h_c]`.
//!
//! Each intermediate quantity of `evaluate` carries its gradient with respect to those eight
//! variables, and each line below applies the derivative of the corresponding line there
//! (chain rule by hand, forward mode). Where `evaluate` has a kink (the overlap clamp
//! `max(h_0 - x, 0)`, the needle-opening clamp), the derivative is the one of the branch that
//! the point is on. The signed root's slope is [`signed_root_slope`].

use super::contact::Contact;
use super::equations::{CHAMBERS, Mode, N_STATES, PC, PM, PP, V, X};
use super::geometry::Geometry;
use super::valve::{R_M_MIN_DROP_PA, SIGMA_CAP, SIGMA_MIN_DROP_PA};
use super::variables::{Inputs, ModelSwitches, vr};
use hydraulics::orifice::{signed_root, signed_root_slope};

/// Number of continuous inputs: `p_u`, `p_d`, `h_c`.
pub const N_INPUTS: usize = 3;
/// Number of quadrature integrands: `q_u`, `q_d`, the work term.
pub const N_INTEGRANDS: usize = 3;

/// The variables the gradients are taken against: the five states, then the three inputs.
const NZ: usize = N_STATES + N_INPUTS;
const IPU: usize = N_STATES;
const IPD: usize = N_STATES + 1;
const IHC: usize = N_STATES + 2;

/// A gradient over the states and inputs (state units and input units in the denominators).
type Grad = [f64; NZ];

const ZERO: Grad = [0.0; NZ];

fn unit(k: usize) -> Grad {
    let mut g = ZERO;
    g[k] = 1.0;
    g
}

/// `a ga + b gb`.
#[inline]
fn lin(a: f64, ga: &Grad, b: f64, gb: &Grad) -> Grad {
    std::array::from_fn(|k| a * ga[k] + b * gb[k])
}

/// `a ga`.
#[inline]
fn scaled(a: f64, ga: &Grad) -> Grad {
    std::array::from_fn(|k| a * ga[k])
}

/// The partial derivatives at one point, SI units: `dydt_y[i][j] = d (dy_i/dt) / d y_j`
/// (1/s, or the ratio of the units), `dydt_u[i][k] = d (dy_i/dt) / d u_k`, and the same for the
/// integrands `[q_u, q_d, work_rate]` (m^3/s per unit of the state or input).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Partials {
    /// State derivatives by states.
    pub dydt_y: [[f64; N_STATES]; N_STATES],
    /// State derivatives by inputs `[p_u, p_d, h_c]`.
    pub dydt_u: [[f64; N_INPUTS]; N_STATES],
    /// Integrands `[q_u, q_d, work_rate]` by states.
    pub quad_y: [[f64; N_STATES]; N_INTEGRANDS],
    /// Integrands by inputs.
    pub quad_u: [[f64; N_INPUTS]; N_INTEGRANDS],
}

/// The gradients of the quantities of [`evaluate`](super::equations::evaluate) at one point
/// that the state derivatives and the outputs are made of.
struct Gradients {
    /// The acting chamber pressures m, c, p.
    p: [Grad; 3],
    /// Eq. 1-5: `q1, q2, qc, qt, qp`.
    q: [Grad; 5],
    /// Eq. 9 and Eq. 10: `f_s`, `f_d`.
    f_s: Grad,
    f_d: Grad,
    /// The state derivatives.
    rows: [Grad; N_STATES],
    /// The integrands `[q_u, q_d, work_rate]`.
    integrands: [Grad; N_INTEGRANDS],
}

/// The partial derivatives of Eq. 1-14 at state `y`, inputs `u` (with `h_c` as the valve
/// reads it, `max(h_c, 0)`), in mode `mode`.
pub fn partials(
    g: &Geometry,
    sw: &ModelSwitches,
    u: &Inputs,
    y: &[f64; N_STATES],
    mode: &Mode,
) -> Partials {
    let d = gradients(g, sw, u, y, mode);
    let mut out = Partials::default();
    for i in 0..N_STATES {
        out.dydt_y[i].copy_from_slice(&d.rows[i][..N_STATES]);
        out.dydt_u[i].copy_from_slice(&d.rows[i][N_STATES..]);
    }
    for (k, gk) in d.integrands.iter().enumerate() {
        out.quad_y[k].copy_from_slice(&gk[..N_STATES]);
        out.quad_u[k].copy_from_slice(&gk[N_STATES..]);
    }
    out
}

#[inline(always)]
fn gradients(
    g: &Geometry,
    sw: &ModelSwitches,
    u: &Inputs,
    y: &[f64; N_STATES],
    mode: &Mode,
) -> Gradients {
    let x = y[X];
    let v = y[V];
    // The acting chamber pressures: psi while liquid, the constant p_vap while cavitating.
    let mut p = [y[PM], y[PC], y[PP]];
    let mut gp = [unit(PM), unit(PC), unit(PP)];
    for i in 0..3 {
        if mode.cavitating[i] {
            p[i] = g.p_vap;
            gp[i] = ZERO;
        }
    }
    let [p_m, p_c, p_p] = p;
    let [gp_m, gp_c, gp_p] = gp;
    let (gpu, gpd) = (unit(IPU), unit(IPD));

    // Eq. 6 with the overlap clamp: d hx / dx = -1 while the throttle is open.
    let hx1 = (g.h01 - x).max(0.0);
    let hx2 = (g.h02 - x).max(0.0);
    let ghx1 = if g.h01 - x > 0.0 {
        scaled(-1.0, &unit(X))
    } else {
        ZERO
    };
    let ghx2 = if g.h02 - x > 0.0 {
        scaled(-1.0, &unit(X))
    } else {
        ZERO
    };
    let a1 = (hx1 * hx1 + g.delta1_sq).sqrt();
    let a2 = (hx2 * hx2 + g.delta2_sq).sqrt();
    let ga1 = scaled(hx1 / a1, &ghx1);
    let ga2 = scaled(hx2 / a2, &ghx2);

    let dp1 = u.p_u - p_m;
    let dp2 = p_m - p_c;
    let dpc = p_c - u.p_d;
    let gdp1 = lin(1.0, &gpu, -1.0, &gp_m);
    let gdp2 = lin(1.0, &gp_m, -1.0, &gp_c);
    let gdpc = lin(1.0, &gp_c, -1.0, &gpd);
    let (s1, s2, sc) = (
        signed_root(dp1, g.p_tr),
        signed_root(dp2, g.p_tr),
        signed_root(dpc, g.p_tr),
    );
    let gs1 = scaled(signed_root_slope(dp1, g.p_tr), &gdp1);
    let gs2 = scaled(signed_root_slope(dp2, g.p_tr), &gdp2);
    let gsc = scaled(signed_root_slope(dpc, g.p_tr), &gdpc);

    // Eq. 1-5.
    let gq1 = lin(g.k1 * s1, &ga1, g.k1 * a1, &gs1);
    let gq2 = lin(g.k2 * s2, &ga2, g.k2 * a2, &gs2);
    let h_c = u.h_c.max(0.0);
    let c_m = g.metering_coefficient(h_c);
    // d/dh of kc h (d_c - h sin(2 theta)/2) inside the clamp [0, h_c_limit].
    let dc_dh = if u.h_c > 0.0 && u.h_c < g.h_c_limit() {
        g.kc * (g.d_c - 2.0 * h_c * g.half_sin_2theta_c)
    } else {
        0.0
    };
    let gqc = lin(sc * dc_dh, &unit(IHC), c_m, &gsc);
    let gqt = lin(g.g_t, &gp_c, -g.g_t, &gp_p);
    let gqp = lin(g.g_p, &gp_p, -g.g_p, &gpd);

    // Eq. 9 and Eq. 10.
    let (dp2f, gdp2f) = if sw.eq9_literal {
        (p_m - u.p_d, lin(1.0, &gp_m, -1.0, &gpd))
    } else {
        (dp2, gdp2)
    };
    let gfs1 = lin(g.fs1 * dp1, &ga1, g.fs1 * a1, &gdp1);
    let gfs2 = lin(g.fs2 * dp2f, &ga2, g.fs2 * a2, &gdp2f);
    let gf_s = lin(1.0, &gfs1, 1.0, &gfs2);
    // f_d = v D, D = fd1 (hx1/a1) s1 + fd2 (hx2/a2) s2; d(hx/a) = (dhx - (hx/a) da) / a.
    let (r1, r2) = (hx1 / a1, hx2 / a2);
    let gr1 = scaled(1.0 / a1, &lin(1.0, &ghx1, -r1, &ga1));
    let gr2 = scaled(1.0 / a2, &lin(1.0, &ghx2, -r2, &ga2));
    let damp = g.fd1 * r1 * s1 + g.fd2 * r2 * s2;
    let gd1 = lin(g.fd1 * s1, &gr1, g.fd1 * r1, &gs1);
    let gd2 = lin(g.fd2 * s2, &gr2, g.fd2 * r2, &gs2);
    let gdamp = lin(1.0, &gd1, 1.0, &gd2);
    let gf_d = lin(damp, &unit(V), v, &gdamp);
    // Eq. 7 right-hand side with Eq. 8's areas, minus the spring.
    let gf_p: Grad = std::array::from_fn(|k| {
        g.a_c * gp_c[k] - g.a_u * gpu[k] + g.a_m * gp_m[k] + g.a_p * gp_p[k] - g.a_d * gpd[k]
    });
    let gf_net: Grad =
        std::array::from_fn(|k| gf_p[k] + gf_s[k] + gf_d[k] - if k == X { g.k } else { 0.0 });

    let mut rows = [ZERO; N_STATES];
    let moving = matches!(mode.contact, Contact::Moving { .. });
    if moving {
        rows[X] = unit(V);
        rows[V] = scaled(1.0 / g.mass, &gf_net);
    }
    let (v_eff, gv_eff) = if moving { (v, unit(V)) } else { (0.0, ZERO) };

    // Eq. 11-13: net inflow over compliance.
    let q = [
        g.k1 * a1 * s1,
        g.k2 * a2 * s2,
        c_m * sc,
        g.g_t * (p_c - p_p),
        g.g_p * (p_p - u.p_d),
    ];
    let net = [
        q[0] - q[1] - g.a_m * v_eff,
        q[1] - q[2] - q[3] - g.a_c * v_eff,
        q[3] - q[4] - g.a_p * v_eff,
    ];
    let gnet: [Grad; 3] = [
        std::array::from_fn(|k| gq1[k] - gq2[k] - g.a_m * gv_eff[k]),
        std::array::from_fn(|k| gq2[k] - gqc[k] - gqt[k] - g.a_c * gv_eff[k]),
        std::array::from_fn(|k| gqt[k] - gqp[k] - g.a_p * gv_eff[k]),
    ];
    let vol0 = [g.v_m, g.v_c0, g.v_p0];
    let area = [g.a_m, g.a_c, g.a_p];
    let mut gwork = ZERO;
    for i in 0..3 {
        let cav = mode.cavitating[i];
        let compliance = if cav { vol0[i] } else { vol0[i] + area[i] * x } / g.beta;
        let gcompliance = if cav {
            ZERO
        } else {
            scaled(area[i] / g.beta, &unit(X))
        };
        let rate = net[i] / compliance;
        rows[CHAMBERS[i]] = scaled(1.0 / compliance, &lin(1.0, &gnet[i], -rate, &gcompliance));
        if !cav {
            // work_rate term A_i psi_i v_eff / beta (psi, the state itself)
            let psi = y[CHAMBERS[i]];
            let gterm = lin(
                area[i] * v_eff / g.beta,
                &unit(CHAMBERS[i]),
                area[i] * psi / g.beta,
                &gv_eff,
            );
            gwork = lin(1.0, &gwork, 1.0, &gterm);
        }
    }

    // The integrands: q_u = q1 - A_u v_eff, q_d (Eq. 14) = qc + qp + A_out v_eff.
    let a_out = if sw.eq14_literal { g.a_p } else { g.a_d };
    let gq_u = lin(1.0, &gq1, -g.a_u, &gv_eff);
    let gq_d: Grad = std::array::from_fn(|k| gqc[k] + gqp[k] + a_out * gv_eff[k]);
    Gradients {
        p: gp,
        q: [gq1, gq2, gqc, gqt, gqp],
        f_s: gf_s,
        f_d: gf_d,
        rows,
        integrands: [gq_u, gq_d, gwork],
    }
}

/// The gradient of `(p_down - p_vap) / (p_up - p_down)` as
/// [`cavitation_index`](super::valve::cavitation_index) computes it: zero where it reports
/// the cap.
fn cavitation_index_gradient(p_up: (f64, &Grad), p_down: (f64, &Grad), p_vap: f64) -> Grad {
    let drop = p_up.0 - p_down.0;
    if drop < SIGMA_MIN_DROP_PA {
        return ZERO;
    }
    let sigma = (p_down.0 - p_vap) / drop;
    if sigma >= SIGMA_CAP {
        return ZERO;
    }
    let gdrop = lin(1.0, p_up.1, -1.0, p_down.1);
    scaled(1.0 / drop, &lin(1.0, p_down.1, -sigma, &gdrop))
}

/// The partial derivatives of every Real output of
/// [`ValveModel::outputs_at`](super::valve::ValveModel::outputs_at) that is not a state or a
/// quadrature, at state `y` and inputs `u` in mode `mode`: `emit(vr, d/d[x, v, psi_m, psi_c,
/// psi_p], d/d[p_u, p_d, h_c], d/d[vol_u, vol_d, work])` (SI units of the output per unit
/// of the state, input or quadrature). The derivatives of the branch the point is on, as in
/// [`partials`].
pub fn output_partials(
    g: &Geometry,
    sw: &ModelSwitches,
    u: &Inputs,
    y: &[f64; N_STATES],
    mode: &Mode,
    emit: &mut impl FnMut(u32, &[f64; N_STATES], &[f64; N_INPUTS], &[f64; N_INTEGRANDS]),
) {
    let d = gradients(g, sw, u, y, mode);
    let no_quad = [0.0; N_INTEGRANDS];
    let mut put = |vr: u32, gr: &Grad, dq: &[f64; N_INTEGRANDS]| {
        let mut dy = [0.0; N_STATES];
        let mut du = [0.0; N_INPUTS];
        dy.copy_from_slice(&gr[..N_STATES]);
        du.copy_from_slice(&gr[N_STATES..]);
        emit(vr, &dy, &du, dq);
    };
    // The acting pressures, as `evaluate` gives them.
    let mut p = [y[PM], y[PC], y[PP]];
    for (pi, &cav) in p.iter_mut().zip(&mode.cavitating) {
        if cav {
            *pi = g.p_vap;
        }
    }
    let [p_m, p_c, _] = p;
    let [gp_m, gp_c, gp_p] = &d.p;
    let (gpu, gpd) = (unit(IPU), unit(IPD));
    put(vr::q_u, &d.integrands[0], &no_quad);
    put(vr::q_d, &d.integrands[1], &no_quad);
    put(vr::x, &unit(X), &no_quad);
    let resting = mode.contact.is_resting();
    put(vr::v, &if resting { ZERO } else { unit(V) }, &no_quad);
    put(vr::p_m, gp_m, &no_quad);
    put(vr::p_c, gp_c, &no_quad);
    put(vr::p_p, gp_p, &no_quad);
    put(vr::dp_c, &lin(1.0, gp_c, -1.0, &gpd), &no_quad);
    // r_m = (p_m - p_c) / (p_u - p_c), constant below R_M_MIN_DROP_PA.
    let drop = u.p_u - p_c;
    let gr_m = if drop < R_M_MIN_DROP_PA {
        ZERO
    } else {
        let r = (p_m - p_c) / drop;
        let gnum = lin(1.0, gp_m, -1.0, gp_c);
        let gdrop = lin(1.0, &gpu, -1.0, gp_c);
        scaled(1.0 / drop, &lin(1.0, &gnum, -r, &gdrop))
    };
    put(vr::r_m, &gr_m, &no_quad);
    let sigma = |up: (f64, &Grad), down: (f64, &Grad)| cavitation_index_gradient(up, down, g.p_vap);
    put(vr::sigma_1, &sigma((u.p_u, &gpu), (p_m, gp_m)), &no_quad);
    put(vr::sigma_2, &sigma((p_m, gp_m), (p_c, gp_c)), &no_quad);
    put(vr::sigma_c, &sigma((p_c, gp_c), (u.p_d, &gpd)), &no_quad);
    for (vr, gq) in [vr::q_1, vr::q_2, vr::q_c, vr::q_t, vr::q_p]
        .into_iter()
        .zip(&d.q)
    {
        put(vr, gq, &no_quad);
    }
    put(vr::F_s, &d.f_s, &no_quad);
    put(vr::F_d, &d.f_d, &no_quad);
    // vol_stored = stored_volume(y) - work + constants (valve.rs, outputs_at): d/dx is
    // sum A_i psi_i / beta over the liquid chambers, d/dpsi_i the chamber's weight.
    let vol = [
        g.v_m + g.a_m * y[X],
        g.v_c0 + g.a_c * y[X],
        g.v_p0 + g.a_p * y[X],
    ];
    let vol0 = [g.v_m, g.v_c0, g.v_p0];
    let area = [g.a_m, g.a_c, g.a_p];
    let mut gstored = ZERO;
    for i in 0..3 {
        let cav = mode.cavitating[i];
        gstored[CHAMBERS[i]] = if cav { vol0[i] } else { vol[i] } / g.beta;
        if !cav {
            gstored[X] += area[i] * y[CHAMBERS[i]] / g.beta;
        }
    }
    put(vr::vol_stored, &gstored, &[0.0, 0.0, -1.0]);
}
