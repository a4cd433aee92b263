//! Radau5 vs fixed-step RK4 (1 us, the paper's method) on stiff linear test
//! problems with eigenvalues from -5e2 to -7e5 1/s over a 30 ms transient.
//!
//! `cargo run --release -p stiff-ode --example bench_linear`

use std::time::Instant;
use stiff_ode::{Integrator, MAX_QUAD, OdeSystem, Radau5, Rk4, Settings};

/// y' = A (y - phi(t)) + phi'(t), A = D V diag(lambda) V^-1 D^-1 with a
/// component scaling D (so the unknowns have valve-like magnitudes), exact
/// solution y = phi + D V exp(diag(lambda) t) V^-1 D^-1 (y0 - phi(0)).
struct Linear<const N: usize> {
    a: [[f64; N]; N],
    m: [[f64; N]; N],  // D V
    mi: [[f64; N]; N], // V^-1 D^-1
    lambda: [f64; N],
    d: [f64; N],
    y0: [f64; N],
}

fn matmul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
    let mut c = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..N {
            c[i][j] = (0..N).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Gauss-Jordan inverse (bench set-up only).
fn inverse<const N: usize>(a: &[[f64; N]; N]) -> [[f64; N]; N] {
    let mut m = *a;
    let mut r = [[0.0; N]; N];
    for (i, row) in r.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for k in 0..N {
        let p = (k..N)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap();
        m.swap(k, p);
        r.swap(k, p);
        let piv = m[k][k];
        for j in 0..N {
            m[k][j] /= piv;
            r[k][j] /= piv;
        }
        for i in 0..N {
            if i != k {
                let f = m[i][k];
                for j in 0..N {
                    m[i][j] -= f * m[k][j];
                    r[i][j] -= f * r[k][j];
                }
            }
        }
    }
    r
}

impl<const N: usize> Linear<N> {
    fn new(lambda: [f64; N], d: [f64; N], y0: [f64; N]) -> Self {
        // well-conditioned, non-orthogonal eigenvectors
        let mut v = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                v[i][j] = if i == j {
                    1.0
                } else {
                    0.3 / (1.0 + (i as f64 - j as f64).abs())
                };
            }
        }
        let mut dm = [[0.0; N]; N];
        for i in 0..N {
            dm[i][i] = d[i];
        }
        let m = matmul(&dm, &v);
        let mi = inverse(&m);
        let mut l = [[0.0; N]; N];
        for i in 0..N {
            l[i][i] = lambda[i];
        }
        let a = matmul(&matmul(&m, &l), &mi);
        Self {
            a,
            m,
            mi,
            lambda,
            d,
            y0,
        }
    }
    fn phi(&self, t: f64) -> ([f64; N], [f64; N]) {
        let mut p = [0.0; N];
        let mut dp = [0.0; N];
        for i in 0..N {
            let w = 2.0 * std::f64::consts::PI * 100.0 * (1.0 + 0.5 * i as f64);
            p[i] = self.d[i] * (1.0 + 0.5 * (w * t).sin());
            dp[i] = self.d[i] * 0.5 * w * (w * t).cos();
        }
        (p, dp)
    }
    fn exact(&self, t: f64) -> [f64; N] {
        let (p0, _) = self.phi(0.0);
        let (p, _) = self.phi(t);
        let mut c = [0.0; N];
        for i in 0..N {
            c[i] = (0..N)
                .map(|j| self.mi[i][j] * (self.y0[j] - p0[j]))
                .sum::<f64>()
                * (self.lambda[i] * t).exp();
        }
        let mut y = p;
        for i in 0..N {
            y[i] += (0..N).map(|j| self.m[i][j] * c[j]).sum::<f64>();
        }
        y
    }
}

impl<const N: usize> OdeSystem<N> for Linear<N> {
    fn rhs(&mut self, t: f64, y: &[f64; N], f: &mut [f64; N]) {
        let (p, dp) = self.phi(t);
        for i in 0..N {
            f[i] = dp[i] + (0..N).map(|j| self.a[i][j] * (y[j] - p[j])).sum::<f64>();
        }
    }
    fn scale(&self) -> [f64; N] {
        self.d
    }
}

fn rel_err<const N: usize>(y: &[f64; N], ex: &[f64; N], d: &[f64; N]) -> f64 {
    (0..N)
        .map(|i| (y[i] - ex[i]).abs() / (d[i] + ex[i].abs()))
        .fold(0.0, f64::max)
}

fn run<const N: usize, I: Integrator<N>>(
    name: &str,
    mut solver: I,
    sys: &mut Linear<N>,
    comm: f64,
    t_end: f64,
    reps: u32,
) -> f64 {
    let mut best = f64::INFINITY;
    let mut y = sys.y0;
    let mut err: f64 = 0.0;
    for _ in 0..reps {
        solver.reset();
        solver.reset_stats();
        y = sys.y0;
        let mut q = [0.0; MAX_QUAD];
        let start = Instant::now();
        let n = (t_end / comm).round() as usize;
        err = 0.0;
        for k in 0..n {
            let (a, b) = (k as f64 * comm, (k + 1) as f64 * comm);
            solver.integrate(sys, a, &mut y, &mut q, b).unwrap();
            if k % (n / 10).max(1) == 0 || k + 1 == n {
                err = err.max(rel_err(&y, &sys.exact(b), &sys.d));
            }
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    let _ = y;
    let s = solver.stats();
    println!(
        "{name:<28} comm {comm:>7.0e}  steps {:>6} (rej {:>3})  rhs {:>7}  jac {:>4}  lu {:>5}  newton {:>6}  time {:>9.1} us  max rel err {err:.1e}",
        s.steps,
        s.rejected,
        s.rhs_evals,
        s.jac_evals,
        s.lu_decomps,
        s.newton_iters,
        best * 1e6
    );
    best
}

fn bench<const N: usize>(title: &str, mut sys: Linear<N>) {
    println!("\n== {title} (N = {N}), 30 ms ==");
    let t_end = 0.03;
    let rk = run(
        "RK4 h = 1 us",
        Rk4::<N>::new(1e-6, Settings::default()),
        &mut sys,
        0.03,
        t_end,
        5,
    );
    for (theta, label) in [
        (0.001, "Radau5 rtol 1e-6"),
        (0.1, "Radau5 rtol 1e-6 theta 0.1"),
    ] {
        let st = Settings {
            rtol: 1e-6,
            jac_reuse_theta: theta,
            ..Settings::default()
        };
        let r = run(label, Radau5::<N>::new(st), &mut sys, 0.03, t_end, 20);
        println!("{:<28} speed-up vs RK4: {:.0}x", "", rk / r);
    }
    for comm in [1e-3, 1e-4, 1e-5] {
        let r = run(
            "Radau5 rtol 1e-6 (FMU-like)",
            Radau5::<N>::new(Settings::default()),
            &mut sys,
            comm,
            t_end,
            5,
        );
        let rkc = run(
            "RK4 h = 1 us (FMU-like)",
            Rk4::<N>::new(1e-6, Settings::default()),
            &mut sys,
            comm,
            t_end,
            3,
        );
        println!("{:<28} speed-up vs RK4: {:.0}x", "", rkc / r);
    }
}

fn main() {
    bench(
        "stiff linear, eigenvalues -5e2, -7e5",
        Linear::new([-5e2, -7e5], [1.0, 1.0], [3.0, -1.0]),
    );
    bench(
        "valve-like scaled linear, eigenvalues -5e2 .. -7e5",
        Linear::new(
            [-5e2, -4e3, -3e4, -2e5, -7e5],
            [1e-3, 0.1, 1e6, 1e7, 1.4e7],
            [0.0, 0.0, 2e6, 5e6, 1.4e7],
        ),
    );
}
