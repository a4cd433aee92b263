//! Fixed-step classical Runge-Kutta (order 4), the reference method of the
//! paper, with events located on the cubic Hermite interpolant and
//! quadratures integrated with the RK4 stage weights.

use crate::checks::{all_finite, is_quiescent};
use crate::events::{EventCounter, EventTracker, quad_on_dense};
use crate::integrator::{Call, Integrator};
use crate::system::{MAX_QUAD, OdeSystem};
use crate::types::{Settings, SolverError, Stats, StepReport};
use crate::warm::{WordReader, WordWriter};

const MAGIC: u64 = 0x524B_3400_0000_0001; // "RK4", format 1

/// Fixed-step RK4 with step `h` (the last step of a call is shortened to hit
/// `t_end` exactly). Uses `Settings::{max_steps, quiescent_threshold, rtol
/// (for the quiescent test only), max_events_*, event_time_rtol}`.
#[derive(Clone, Debug)]
pub struct Rk4<const N: usize> {
    h: f64,
    settings: Settings,
    stats: Stats,
}

/// One RK4 step from `(t, y0)` with size `h`: the end state and `f` there,
/// with the cubic Hermite interpolant between them as dense output.
struct Rk4Step<const N: usize> {
    t0: f64,
    h: f64,
    y0: [f64; N],
    f0: [f64; N],
    y1: [f64; N],
    f1: [f64; N],
    /// `sum_s w_s g(t_s, y_s)` over the stages with the RK4 weights
    /// `1, 2, 2, 1` (the quadrature increment is `h/6` times this).
    q_acc: [f64; MAX_QUAD],
}

impl<const N: usize> Rk4Step<N> {
    /// Takes the step to `t_new` (`t0 + h`, or exactly `t_end`); the
    /// integrands are evaluated on the stages for `nq` quadratures.
    fn take<S: OdeSystem<N> + ?Sized>(
        sys: &mut S,
        t: f64,
        h: f64,
        t_new: f64,
        y: &[f64; N],
        f0: &[f64; N],
        nq: usize,
    ) -> Self {
        let th = t + 0.5 * h;
        let (mut k2, mut k3, mut k4) = ([0.0; N], [0.0; N], [0.0; N]);
        let mut ys = [0.0; N];
        for i in 0..N {
            ys[i] = y[i] + 0.5 * h * f0[i];
        }
        let mut q_acc = [0.0; MAX_QUAD];
        let mut dq = [0.0; MAX_QUAD];
        let mut add_quad = |sys: &mut S, t: f64, ys: &[f64; N], w: f64| {
            if nq > 0 {
                sys.quadrature(t, ys, &mut dq[..nq]);
                for j in 0..nq {
                    q_acc[j] += w * dq[j];
                }
            }
        };
        add_quad(sys, t, y, 1.0);
        add_quad(sys, th, &ys, 2.0);
        sys.rhs(th, &ys, &mut k2);
        for i in 0..N {
            ys[i] = y[i] + 0.5 * h * k2[i];
        }
        add_quad(sys, th, &ys, 2.0);
        sys.rhs(th, &ys, &mut k3);
        for i in 0..N {
            ys[i] = y[i] + h * k3[i];
        }
        add_quad(sys, t_new, &ys, 1.0);
        sys.rhs(t_new, &ys, &mut k4);
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = y[i] + h / 6.0 * (f0[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        let mut f1 = [0.0; N];
        sys.rhs(t_new, &y1, &mut f1);
        Self {
            t0: t,
            h,
            y0: *y,
            f0: *f0,
            y1,
            f1,
            q_acc,
        }
    }

    /// The cubic Hermite interpolant on `[t0, t0 + h]` from the end values
    /// and slopes.
    #[inline]
    fn hermite(&self, t: f64, out: &mut [f64; N]) {
        let s = (t - self.t0) / self.h;
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        let h = self.h;
        for i in 0..N {
            out[i] =
                h00 * self.y0[i] + h * (h10 * self.f0[i] + h11 * self.f1[i]) + h01 * self.y1[i];
        }
    }
}

impl<const N: usize> Rk4<N> {
    /// Creates an RK4 integrator with fixed step `h` (> 0).
    pub fn new(h: f64, settings: Settings) -> Self {
        Self {
            h,
            settings,
            stats: Stats::default(),
        }
    }

    /// The fixed step size.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Changes the fixed step size.
    pub fn set_step_size(&mut self, h: f64) {
        self.h = h;
    }

    fn run<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        call: Call<'_, N>,
        rep: &mut StepReport,
    ) -> Result<(), SolverError> {
        let Call { t0, t_end, y, quad } = call;
        let st = self.settings;
        let nq = sys.n_quadratures().min(MAX_QUAD);
        let mut t = t0;
        let mut f0 = [0.0; N];
        sys.rhs(t, y, &mut f0);
        self.stats.rhs_evals += 1;
        if !all_finite(&f0) {
            return Err(SolverError::NonFinite { t });
        }
        if st.quiescent_threshold >= 0.0 && sys.time_invariant() {
            let dt = t_end - t0;
            if is_quiescent(&st, dt, &f0, y, &sys.scale()) {
                if nq > 0 {
                    let mut dq = [0.0; MAX_QUAD];
                    sys.quadrature(t0, y, &mut dq[..nq]);
                    for j in 0..nq {
                        quad[j] += dt * dq[j];
                    }
                }
                self.stats.quiescent += 1;
                rep.quiescent = true;
                rep.t = t_end;
                return Ok(());
            }
        }
        let mut events = EventTracker::default();
        events.init(sys, t, y);
        let mut counter = EventCounter::default();
        let mut steps = 0u64;
        while t < t_end {
            let mut h = self.h;
            let last = t + h * (1.0 + 1e-9) >= t_end;
            if last {
                h = t_end - t;
            }
            steps += 1;
            rep.steps += 1;
            self.stats.steps += 1;
            if steps > st.max_steps {
                return Err(SolverError::TooManySteps { t });
            }
            let t_new = if last { t_end } else { t + h };
            let step = Rk4Step::take(sys, t, h, t_new, y, &f0, nq);
            self.stats.rhs_evals += 4;
            if !all_finite(&step.y1) || !all_finite(&step.f1) {
                return Err(SolverError::NonFinite { t });
            }
            self.stats.accepted += 1;
            let dense = |tt: f64, out: &mut [f64; N]| step.hermite(tt, out);
            if let Some(loc) = events.check(sys, t, t_new, &step.y1, dense, st.event_time_rtol) {
                quad_on_dense(sys, nq, t, loc.t - t, dense, quad);
                let stop = counter.handle(sys, &loc, y, &st)?;
                self.stats.events += u64::from(loc.fired.count_ones());
                rep.events = counter.total;
                t = loc.t;
                events.init(sys, t, y);
                if let Some(j) = stop {
                    rep.stopped_by_event = Some(j);
                    rep.t = t;
                    return Ok(());
                }
                sys.rhs(t, y, &mut f0);
                self.stats.rhs_evals += 1;
                if !all_finite(&f0) {
                    return Err(SolverError::NonFinite { t });
                }
            } else {
                for j in 0..nq {
                    quad[j] += h / 6.0 * step.q_acc[j];
                }
                *y = step.y1;
                f0 = step.f1;
                t = t_new;
            }
        }
        if nq > 0 && !all_finite(&quad[..nq]) {
            return Err(SolverError::NonFinite { t });
        }
        rep.t = t_end;
        Ok(())
    }
}

impl<const N: usize> Integrator<N> for Rk4<N> {
    fn check_method(&self) -> Result<(), SolverError> {
        if self.h > 0.0 && self.h.is_finite() {
            Ok(())
        } else {
            Err(SolverError::InvalidInput(
                "RK4 step size must be finite and > 0",
            ))
        }
    }

    fn advance<S: OdeSystem<N> + ?Sized>(
        &mut self,
        sys: &mut S,
        call: Call<'_, N>,
    ) -> Result<StepReport, SolverError> {
        let mut rep = StepReport::start(call.t0);
        let mut yc = *call.y;
        let mut qc = *call.quad;
        let copy = Call {
            y: &mut yc,
            quad: &mut qc,
            ..call
        };
        self.run(sys, copy, &mut rep)?;
        *call.y = yc;
        *call.quad = qc;
        Ok(rep)
    }

    fn reset(&mut self) {}

    fn parts(&self) -> (&Settings, &Stats) {
        (&self.settings, &self.stats)
    }

    fn parts_mut(&mut self) -> (&mut Settings, &mut Stats) {
        (&mut self.settings, &mut self.stats)
    }

    /// RK4 has no warm state besides its step size, which is saved.
    fn save_warm(&self, out: &mut Vec<u64>) {
        let mut o = WordWriter(out);
        o.u(MAGIC);
        o.u(N as u64);
        o.f(self.h);
    }

    fn restore_warm(&mut self, words: &[u64]) -> Result<(), SolverError> {
        let mut r = WordReader::new(words);
        if r.u()? != MAGIC {
            return Err(SolverError::BadWarmState("not an RK4 warm state"));
        }
        if r.u()? != N as u64 {
            return Err(SolverError::BadWarmState("state dimension differs"));
        }
        let h = r.f()?;
        r.finish()?;
        self.h = h;
        Ok(())
    }
}
