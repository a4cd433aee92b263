//! The two regularised signed square roots of the orifice laws, and why there are two.
//!
//! An orifice passes `q = c A sqrt(2/rho) sqrt(dp)`. The flow may reverse, and the slope of
//! `sqrt` is infinite at `dp = 0`, which an implicit integrator's Newton iteration (and any
//! linearised coupling) cannot use. Both laws below are odd, strictly increasing and have a
//! finite slope at zero; they differ in where they leave the square root:
//!
//! * [`signed_root`] (the PC valve, Eq. 1-3 and 10, parameter `solver.p_tr`) blends smoothly
//!   everywhere: `S(dp) = dp / (dp^2 + p_tr^2)^(1/4)`. It is infinitely differentiable (no
//!   kink for the implicit integrator's error estimate to resolve) and has a closed-form
//!   inverse, [`signed_root_inverse`], which the valve's steady-state solver uses to walk the
//!   chain of chambers; its relative deviation from the root, about
//!   `p_tr^2 / (4 dp^2)`, is 2.5e-5 at 0.1 MPa and 1e-6 at 0.5 MPa for `p_tr` = 1 kPa, far below
//!   the model's accuracy. `p_tr` is a scale, not a switch point.
//! * [`root_with_cubic_core`] (the rig's bypass needle valve, parameter `orifice.dp_cubic`) is
//!   the exact root above `dp_cubic` and an odd cubic below it, matching value and slope there
//!   (continuously differentiable, not smoother). The needle valve has no dynamics: its flow is
//!   integrated by quadrature over a step and enters the rig's steady states, which are then
//!   those of the exact orifice law at every operating pressure.
//!
//! The two are kept apart because replacing either changes the results it was measured with
//! (the valve's golden curves, the rig's steady states); the different parameter names say that
//! they are different laws.

/// `S(dp)` in Pa^(1/2) for a pressure drop `dp_pa` in Pa and the regularisation scale `p_tr_pa`
/// in Pa (the valve's `solver.p_tr`): linear near zero with slope `1/sqrt(p_tr)`.
#[inline]
pub fn signed_root(dp_pa: f64, p_tr_pa: f64) -> f64 {
    dp_pa / (dp_pa * dp_pa + p_tr_pa * p_tr_pa).sqrt().sqrt()
}

/// `dS/d(dp)` of [`signed_root`], Pa^(-1/2): `(dp^2/2 + p_tr^2) / (dp^2 + p_tr^2)^(5/4)`,
/// `1/sqrt(p_tr)` at zero and about `1 / (2 sqrt(|dp|))` far from it.
#[inline]
pub fn signed_root_slope(dp_pa: f64, p_tr_pa: f64) -> f64 {
    let r = dp_pa * dp_pa + p_tr_pa * p_tr_pa;
    let q = r.sqrt().sqrt(); // r^(1/4)
    (0.5 * dp_pa * dp_pa + p_tr_pa * p_tr_pa) / (r * q)
}

/// Inverse of [`signed_root`]: the pressure drop in Pa whose regularised root is `s` (Pa^(1/2)).
///
/// From `s^4 (dp^2 + p_tr^2) = dp^4`: `dp^2 = (s^4 + sqrt(s^8 + 4 s^4 p_tr^2)) / 2`.
#[inline]
pub fn signed_root_inverse(s: f64, p_tr_pa: f64) -> f64 {
    let s2 = s * s;
    let s4 = s2 * s2;
    // s^8 + 4 s^4 p_tr^2 = s4 (s4 + 4 p_tr^2); written so it cannot overflow before s4 does.
    let dp2 = 0.5 * (s4 + (s4 * (s4 + 4.0 * p_tr_pa * p_tr_pa)).sqrt());
    dp2.sqrt().copysign(s)
}

/// `R(dp)`, Pa^(1/2), for a drop `dp_pa` and the switch pressure `dp_cubic_pa` (both Pa; the
/// needle valve's `orifice.dp_cubic`):
///
/// ```text
/// R(dp) = sign(dp) sqrt(|dp|)                                   for |dp| >= dp_cubic
/// R(dp) = dp / sqrt(dp_cubic) (5/4 - (dp / dp_cubic)^2 / 4)     for |dp| <  dp_cubic
/// ```
///
/// The cubic has the slope `5 / (4 sqrt(dp_cubic))` at zero.
#[inline]
pub fn root_with_cubic_core(dp_pa: f64, dp_cubic_pa: f64) -> f64 {
    if dp_pa.abs() >= dp_cubic_pa {
        dp_pa.abs().sqrt().copysign(dp_pa)
    } else {
        let x = dp_pa / dp_cubic_pa;
        dp_pa / dp_cubic_pa.sqrt() * (1.25 - 0.25 * x * x)
    }
}

/// `dR/d(dp)` of [`root_with_cubic_core`], Pa^(-1/2): `1 / (2 sqrt(|dp|))` above the switch,
/// `(5/4 - 3 x^2 / 4) / sqrt(dp_cubic)` with `x = dp / dp_cubic` below it.
#[inline]
pub fn root_with_cubic_core_slope(dp_pa: f64, dp_cubic_pa: f64) -> f64 {
    if dp_pa.abs() >= dp_cubic_pa {
        0.5 / dp_pa.abs().sqrt()
    } else {
        let x = dp_pa / dp_cubic_pa;
        (1.25 - 0.75 * x * x) / dp_cubic_pa.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_root_matches_square_root_away_from_zero() {
        for dp in [1e5, 5e5, 2e6, 1.4e7] {
            let rel = signed_root(dp, 1e3) / dp.sqrt() - 1.0;
            assert!(
                rel.abs() < 1e3f64.powi(2) / (4.0 * dp * dp) * 1.01,
                "dp {dp}: {rel}"
            );
            assert_eq!(signed_root(-dp, 1e3), -signed_root(dp, 1e3));
        }
    }

    #[test]
    fn signed_root_slope_is_the_derivative() {
        for dp in [-1.4e7f64, -3e5, -2e3, -10.0, 0.0, 1.0, 999.0, 2.5e4, 7e5] {
            let e = 1e-5 * dp.abs().max(1e3);
            let fd = (signed_root(dp + e, 1e3) - signed_root(dp - e, 1e3)) / (2.0 * e);
            let slope = signed_root_slope(dp, 1e3);
            assert!((fd - slope).abs() <= 1e-7 * slope, "{dp}: {fd} {slope}");
        }
        assert!((signed_root_slope(0.0, 1e3) - 1e3f64.powf(-0.5)).abs() < 1e-15);
    }

    #[test]
    fn signed_root_is_linear_near_zero() {
        let slope = signed_root(1e-3, 1e3) / 1e-3;
        assert!((slope - 1.0 / 1e3f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn signed_root_inverse_round_trips() {
        for dp in [-1.4e7, -3e5, -10.0, 0.0, 1e-6, 1.0, 999.0, 2.5e4, 7e5, 3e7] {
            let back = signed_root_inverse(signed_root(dp, 1e3), 1e3);
            assert!(
                (back - dp).abs() <= 1e-12 * dp.abs().max(1.0),
                "{dp} -> {back}"
            );
        }
    }

    #[test]
    fn cubic_core_root_is_exact_above_the_switch_and_smooth_at_it() {
        let dp_cubic = 1e3;
        for dp in [1e3, 5e4, 1.4e7] {
            assert_eq!(root_with_cubic_core(dp, dp_cubic), dp.sqrt());
            assert_eq!(root_with_cubic_core(-dp, dp_cubic), -dp.sqrt());
        }
        // Value and slope match across the switch.
        let e = 1e-6;
        let below = root_with_cubic_core(dp_cubic - e, dp_cubic);
        let above = root_with_cubic_core(dp_cubic + e, dp_cubic);
        assert!(((above - below) - 2.0 * e * 0.5 / dp_cubic.sqrt()).abs() < 1e-12);
        let slope_below = (root_with_cubic_core(dp_cubic - e, dp_cubic)
            - root_with_cubic_core(dp_cubic - 2.0 * e, dp_cubic))
            / e;
        assert!((slope_below - 0.5 / dp_cubic.sqrt()).abs() < 1e-7);
        // Strictly increasing through zero, slope 5/(4 sqrt(dp_cubic)) there.
        let s0 = root_with_cubic_core(1e-9, dp_cubic) / 1e-9;
        assert!((s0 - 1.25 / dp_cubic.sqrt()).abs() < 1e-9);
        let mut last = f64::NEG_INFINITY;
        for i in -2000..=2000 {
            let r = root_with_cubic_core(i as f64, dp_cubic);
            assert!(r > last);
            last = r;
        }
    }

    #[test]
    fn cubic_core_slope_is_the_derivative() {
        for dp in [-2e3f64, -999.0, -10.0, 0.0, 3.0, 500.0, 999.5, 4e5] {
            let e = 1e-4 * dp.abs().max(1.0);
            let fd =
                (root_with_cubic_core(dp + e, 1e3) - root_with_cubic_core(dp - e, 1e3)) / (2.0 * e);
            let slope = root_with_cubic_core_slope(dp, 1e3);
            assert!(
                (fd - slope).abs() <= 1e-5 * slope.abs(),
                "{dp}: {fd} {slope}"
            );
        }
    }
}
