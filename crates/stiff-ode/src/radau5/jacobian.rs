//! The Jacobian `df/dy` (analytic, or forward differences scaled with the
//! system's nominal sizes) and, along with it, `d g / d y` of the
//! quadrature integrands (analytic where the system gives it, else
//! differenced).

use super::{CallCtx, Point, Radau5};
use crate::checks::all_finite;
use crate::system::{MAX_QUAD, OdeSystem};

impl<const N: usize> Radau5<N> {
    /// Evaluates the Jacobian at the step start `p` (analytic or scaled
    /// forward differences using `p.f0`). Returns false if it is not finite.
    ///
    /// With the integrands at `p` known (`p.g0_ok`), `d g / d y` of the
    /// quadrature integrands is differenced along (`warm.gjac`): from the
    /// fused rhs where the system gives the integrands with it, else (only
    /// with quadrature error control) from separate
    /// [`OdeSystem::quadrature`] calls.
    pub(super) fn compute_jac<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        p: &Point<N>,
        ctx: &CallCtx<N>,
    ) -> bool {
        let (t, y, f0) = (p.t, &p.y, &p.f0);
        let g0 = p.g0_ok.then_some(&p.g0);
        let (nq, scale, need_g) = (ctx.nq, &ctx.scale, ctx.qc.on);
        self.stats.jac_evals += 1;
        let mut jac = [[0.0; N]; N];
        let mut gjac_analytic = [[0.0; N]; MAX_QUAD];
        self.warm.gjac_valid = false;
        let (analytic, analytic_g) =
            sys.jacobian_with_quadrature(t, y, &mut jac, &mut gjac_analytic);
        let analytic_g = analytic_g && nq > 0;
        if analytic_g && gjac_analytic[..nq].iter().all(|r| all_finite(r)) {
            self.warm.gjac = gjac_analytic;
            self.warm.gjac_valid = true;
        }
        let want_g = g0.is_some() && nq > 0 && !analytic_g;
        if !analytic || (want_g && need_g) {
            let sq = f64::EPSILON.sqrt();
            let mut yp = *y;
            let mut fp = [0.0; N];
            let mut gp = [0.0; MAX_QUAD];
            let mut gjac = [[0.0; N]; MAX_QUAD];
            let mut have_g = want_g;
            for j in 0..N {
                let yj = y[j];
                let mut d = sq * scale[j].max(yj.abs());
                // make the increment exactly representable
                let tmp = yj + d;
                d = tmp - yj;
                if d == 0.0 {
                    d = sq;
                }
                yp[j] = yj + d;
                if !analytic {
                    let fused = sys.rhs_and_quadrature(t, &yp, &mut fp, &mut gp[..nq]);
                    self.stats.rhs_evals += 1;
                    for i in 0..N {
                        jac[i][j] = (fp[i] - f0[i]) / d;
                    }
                    if have_g && !fused {
                        if need_g {
                            sys.quadrature(t, &yp, &mut gp[..nq]);
                        } else {
                            have_g = false;
                        }
                    }
                } else if have_g {
                    sys.quadrature(t, &yp, &mut gp[..nq]);
                }
                yp[j] = yj;
                if let (true, Some(g0)) = (have_g, g0) {
                    for k in 0..nq {
                        gjac[k][j] = (gp[k] - g0[k]) / d;
                    }
                }
            }
            if have_g && gjac.iter().all(|r| all_finite(r)) {
                self.warm.gjac = gjac;
                self.warm.gjac_valid = true;
            }
        }
        self.warm.set_jac(jac);
        self.warm.jac_valid = true;
        self.warm.h_lu = 0.0;
        jac.iter().all(|r| all_finite(r))
    }
}
