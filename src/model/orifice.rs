//! The regularised signed square root of the orifice equations (MODEL.md reading 1).
//!
//! Eq. 1-3 and Eq. 10 take `sqrt(dp)` of a pressure difference that can reverse. We use
//! `S(dp) = dp / (dp^2 + p_tr^2)^(1/4)`, odd, smooth and strictly increasing, linear near zero
//! (slope `1/sqrt(p_tr)`) so the Jacobian stays finite at zero drop. Its relative deviation from
//! `sign(dp) sqrt(|dp|)` is about `p_tr^2 / (4 dp^2)`: 2.5e-5 at 0.1 MPa and 1e-6 at 0.5 MPa for
//! the default `p_tr` = 1 kPa.

/// `S(dp)` in Pa^(1/2) for a pressure drop `dp` in Pa and transition pressure `p_tr` in Pa.
#[inline]
pub fn signed_root(dp_pa: f64, p_tr_pa: f64) -> f64 {
    dp_pa / (dp_pa * dp_pa + p_tr_pa * p_tr_pa).sqrt().sqrt()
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_square_root_away_from_zero() {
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
    fn linear_near_zero() {
        let slope = signed_root(1e-3, 1e3) / 1e-3;
        assert!((slope - 1.0 / 1e3f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn inverse_round_trips() {
        for dp in [-1.4e7, -3e5, -10.0, 0.0, 1e-6, 1.0, 999.0, 2.5e4, 7e5, 3e7] {
            let back = signed_root_inverse(signed_root(dp, 1e3), 1e3);
            assert!(
                (back - dp).abs() <= 1e-12 * dp.abs().max(1.0),
                "{dp} -> {back}"
            );
        }
    }
}
