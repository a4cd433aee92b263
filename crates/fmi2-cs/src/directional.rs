//! `fmi2GetDirectionalDerivative` by finite differences on clones of the model.
//!
//! `dvUnknown = J * dvKnown` with `J[i][j] = d unknown_i / d known_j` at the current values.
//! Each column `j` with a non-zero seed `dvKnown[j]` is computed from two fresh clones of the
//! model in which only `known_j` is changed, by `-d` and `+d`, after which the unknowns are
//! read (the model refreshes its outputs lazily, as for `fmi2GetReal`). The instance itself is
//! never touched.
//!
//! Increment: `d = cbrt(EPSILON) * max(|u|, nominal)` (about `6e-6` relative, the optimum for
//! central differences, whose truncation error is `O(d^2)` and rounding error `O(eps/d)`).
//! If `u + d` or `u - d` leaves the declared `[min, max]`, a one-sided difference with
//! `d = sqrt(EPSILON) * max(|u|, nominal)` is used on the side that stays inside; if neither
//! side fits, the call fails.

use crate::model::Fmi2Model;
use crate::variables::VarInfo;

/// Central increment factor, `EPSILON^(1/3)`.
fn central_factor() -> f64 {
    f64::EPSILON.cbrt()
}

/// One-sided increment factor, `EPSILON^(1/2)`.
fn one_sided_factor() -> f64 {
    f64::EPSILON.sqrt()
}

/// Values of `unknowns` on a clone of `model` with `known` set to `value`.
fn probe<M: Fmi2Model>(
    model: &M,
    known: &VarInfo,
    value: f64,
    unknowns: &[&VarInfo],
    out: &mut [f64],
) -> Result<(), String> {
    let mut m = model.clone();
    m.set_real(known.vr, value).map_err(|e| {
        format!(
            "setting {} = {value} on a copy of the model failed: {e}",
            known.name
        )
    })?;
    for (o, u) in out.iter_mut().zip(unknowns) {
        *o = m
            .get_real(u.vr)
            .map_err(|e| format!("reading {} on a copy of the model failed: {e}", u.name))?;
    }
    Ok(())
}

/// Computes `out = J * seed` (see the module documentation). `model` is only cloned.
pub(crate) fn directional_derivative<M: Fmi2Model>(
    model: &M,
    unknowns: &[&VarInfo],
    knowns: &[&VarInfo],
    seed: &[f64],
    out: &mut [f64],
) -> Result<(), String> {
    debug_assert_eq!(knowns.len(), seed.len());
    debug_assert_eq!(unknowns.len(), out.len());
    out.iter_mut().for_each(|o| *o = 0.0);
    let mut hi = vec![0.0; unknowns.len()];
    let mut lo = vec![0.0; unknowns.len()];
    for (known, &s) in knowns.iter().zip(seed) {
        if s == 0.0 {
            continue;
        }
        let u = model
            .clone()
            .get_real(known.vr)
            .map_err(|e| format!("reading {} failed: {e}", known.name))?;
        let scale = u.abs().max(known.nominal);
        let d = central_factor() * scale;
        let (u_hi, u_lo) = if u + d <= known.max && u - d >= known.min {
            (u + d, u - d)
        } else {
            let d1 = one_sided_factor() * scale;
            if u + d1 <= known.max {
                (u + d1, u)
            } else if u - d1 >= known.min {
                (u, u - d1)
            } else {
                return Err(format!(
                    "the range [{}, {}] of {} is too narrow for a finite difference at {u}",
                    known.min, known.max, known.name
                ));
            }
        };
        probe(model, known, u_hi, unknowns, &mut hi)?;
        probe(model, known, u_lo, unknowns, &mut lo)?;
        let width = u_hi - u_lo;
        for ((o, h), l) in out.iter_mut().zip(&hi).zip(&lo) {
            *o += (h - l) / width * s;
        }
    }
    for (o, u) in out.iter().zip(unknowns) {
        if !o.is_finite() {
            return Err(format!(
                "the derivative of {} is {o}, not a finite number",
                u.name
            ));
        }
    }
    Ok(())
}
