//! Constants of the 3-stage Radau IIA method (order 5), derived at start-up
//! from the Butcher tableau rather than typed in as opaque decimals.
//!
//! * `A^{-1} = T diag(gamma, [[alpha, -beta], [beta, alpha]]) T^{-1}` splits
//!   the `3N x 3N` Newton system into one real system with
//!   `gamma/h I - J` and one complex system with `(alpha + i beta)/h I - J`.
//! * The embedded order-3 formula `y0 + h (gamma0 f(t0, y0) + sum bh_i f(Y_i))`
//!   with `gamma0 = 1/gamma` gives the error estimate
//!   `(I - h gamma0 J)^{-1} (h gamma0 f0 + sum e_i z_i)`, `e = A^{-T}(bh - b)`.

use crate::linalg::inv3;

/// Derived constants of Radau IIA(5).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RadauCoeffs {
    /// Nodes `c = ((4 - sqrt6)/10, (4 + sqrt6)/10, 1)`.
    pub c: [f64; 3],
    /// Real eigenvalue of `A^{-1}`.
    pub gamma: f64,
    /// Real part of the complex eigenvalue pair of `A^{-1}`.
    pub alpha: f64,
    /// Imaginary part (positive) of the complex eigenvalue pair of `A^{-1}`.
    pub beta: f64,
    /// Transformation `T` (columns: real eigenvector, Re v, -Im v).
    pub t: [[f64; 3]; 3],
    /// `T^{-1}`.
    pub ti: [[f64; 3]; 3],
    /// Error-estimate weights `e_i` on the stage increments `z_i`.
    pub e: [f64; 3],
    /// The Butcher matrix `A` (its last row is the weight vector `b`).
    pub a: [[f64; 3]; 3],
    /// Monomial coefficients of the Lagrange basis on the stage nodes
    /// `(c1, c2, 1)`: the derivative of the collocation polynomial is
    /// `u'(t0 + s h) = sum_j f(Y_j) lag3[j](s)`.
    pub lag3: [[f64; 3]; 3],
    /// For the Lagrange basis on the nodes `(0, c1, c2, 1)`,
    /// `l_i(s) = sum_k lag[i][k] s^k`: `lag[i][k] / (k + 1)`, the monomial
    /// coefficients of `int_0^s l_i` divided by `s` (for
    /// [`quad_weights`](Self::quad_weights)).
    lag_int: [[f64; 4]; 4],
    /// `lag3[j][k] / (k + 1)` (for [`stage_weights`](Self::stage_weights)).
    lag3_int: [[f64; 3]; 3],
    /// `bh - b`: embedded minus Radau weights on the stage values (the
    /// embedded formula adds `gamma0` on the value at the step start).
    pub bd: [f64; 3],
    /// `T^T b`: the Radau weights in the transformed Newton coordinates, so
    /// that `sum_j b_j dz_j = sum_m bt_m dw_m`.
    pub bt: [f64; 3],
}

#[derive(Clone, Copy)]
struct Cx(f64, f64);
impl Cx {
    fn mul(self, o: Cx) -> Cx {
        Cx(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn sub(self, o: Cx) -> Cx {
        Cx(self.0 - o.0, self.1 - o.1)
    }
}

/// Null vector of a rank-2 3x3 (complex) matrix: cross product of the two
/// rows that give the largest result.
fn null_vector(m: [[Cx; 3]; 3]) -> [Cx; 3] {
    let cross = |r: [Cx; 3], s: [Cx; 3]| {
        [
            r[1].mul(s[2]).sub(r[2].mul(s[1])),
            r[2].mul(s[0]).sub(r[0].mul(s[2])),
            r[0].mul(s[1]).sub(r[1].mul(s[0])),
        ]
    };
    let size = |v: &[Cx; 3]| v.iter().map(|z| z.0 * z.0 + z.1 * z.1).sum::<f64>();
    let cands = [cross(m[0], m[1]), cross(m[0], m[2]), cross(m[1], m[2])];
    let mut best = cands[0];
    for c in &cands[1..] {
        if size(c) > size(&best) {
            best = *c;
        }
    }
    best
}

/// The eigenvalues of `A^{-1}`: the real one `gamma` and the pair
/// `alpha +- i beta`, from the characteristic polynomial.
fn eigenvalues(m: &[[f64; 3]; 3]) -> (f64, f64, f64) {
    // characteristic polynomial  l^3 - p2 l^2 + p1 l - p0
    let p2 = m[0][0] + m[1][1] + m[2][2];
    let p1 = m[0][0] * m[1][1] - m[0][1] * m[1][0] + m[0][0] * m[2][2] - m[0][2] * m[2][0]
        + m[1][1] * m[2][2]
        - m[1][2] * m[2][1];
    let p0 = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    // the real root, by Newton from above (the cubic is increasing there)
    let mut g = p2;
    for _ in 0..100 {
        let f = ((g - p2) * g + p1) * g - p0;
        let df = (3.0 * g - 2.0 * p2) * g + p1;
        let step = f / df;
        g -= step;
        if step.abs() <= 1e-16 * g.abs() {
            break;
        }
    }
    let gamma = g;
    // deflate: l^2 + (gamma - p2) l + p0/gamma
    let pb = gamma - p2;
    let qb = p0 / gamma;
    let alpha = -0.5 * pb;
    let beta = (qb - alpha * alpha).sqrt();
    (gamma, alpha, beta)
}

/// Monomial coefficients of the Lagrange basis on `nodes`:
/// `l_i(s) = sum_k lag[i][k] s^k`.
fn lagrange_basis<const M: usize>(nodes: [f64; M]) -> [[f64; M]; M] {
    let mut lag = [[0.0; M]; M];
    for (i, li) in lag.iter_mut().enumerate() {
        let mut p = [0.0; M];
        p[0] = 1.0;
        let mut den = 1.0;
        for (j, &nj) in nodes.iter().enumerate() {
            if j == i {
                continue;
            }
            // p *= (s - nj)
            for d in (0..M).rev() {
                let lower = if d > 0 { p[d - 1] } else { 0.0 };
                p[d] = lower - nj * p[d];
            }
            den *= nodes[i] - nj;
        }
        for d in 0..M {
            li[d] = p[d] / den;
        }
    }
    lag
}

impl RadauCoeffs {
    /// Computes all constants (a few hundred flops; done once per solver).
    pub fn new() -> Self {
        let s6 = 6f64.sqrt();
        let c = [(4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0];
        let a = [
            [
                (88.0 - 7.0 * s6) / 360.0,
                (296.0 - 169.0 * s6) / 1800.0,
                (-2.0 + 3.0 * s6) / 225.0,
            ],
            [
                (296.0 + 169.0 * s6) / 1800.0,
                (88.0 + 7.0 * s6) / 360.0,
                (-2.0 - 3.0 * s6) / 225.0,
            ],
            [(16.0 - s6) / 36.0, (16.0 + s6) / 36.0, 1.0 / 9.0],
        ];
        let m = inv3(&a);
        let (gamma, alpha, beta) = eigenvalues(&m);

        let shifted = |lr: f64, li: f64| {
            let mut s = [[Cx(0.0, 0.0); 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    s[i][j] = Cx(m[i][j], 0.0);
                }
                s[i][i] = Cx(m[i][i] - lr, -li);
            }
            s
        };
        let v1 = null_vector(shifted(gamma, 0.0));
        let v = null_vector(shifted(alpha, beta));
        let mut t = [[0.0; 3]; 3];
        for i in 0..3 {
            t[i][0] = v1[i].0;
            t[i][1] = v[i].0;
            t[i][2] = -v[i].1;
        }
        // normalise (conditioning only): column 0 alone, columns 1 and 2 by a
        // common factor (they are the real and imaginary part of one vector)
        let s0 = (0..3).map(|i| t[i][0].abs()).fold(0.0, f64::max);
        let s12 = (0..3)
            .map(|i| t[i][1].abs().max(t[i][2].abs()))
            .fold(0.0, f64::max);
        for row in t.iter_mut() {
            row[0] /= s0;
            row[1] /= s12;
            row[2] /= s12;
        }
        let ti = inv3(&t);

        // embedded order-3 weights bh with bh0 = 1/gamma on nodes (0, c1, c2, c3)
        let g0 = 1.0 / gamma;
        let vand = [
            [1.0, 1.0, 1.0],
            [c[0], c[1], c[2]],
            [c[0] * c[0], c[1] * c[1], c[2] * c[2]],
        ];
        let vi = inv3(&vand);
        let rhs = [1.0 - g0, 0.5, 1.0 / 3.0];
        let mut bh = [0.0; 3];
        for i in 0..3 {
            bh[i] = (0..3).map(|k| vi[i][k] * rhs[k]).sum();
        }
        let b = a[2];
        let bd = [bh[0] - b[0], bh[1] - b[1], bh[2] - b[2]];
        let bt = [
            (0..3).map(|s| b[s] * t[s][0]).sum(),
            (0..3).map(|s| b[s] * t[s][1]).sum(),
            (0..3).map(|s| b[s] * t[s][2]).sum(),
        ];
        let mut e = [0.0; 3];
        for j in 0..3 {
            e[j] = (0..3).map(|i| m[i][j] * (bh[i] - b[i])).sum();
        }
        // Lagrange bases in monomial form
        let lag = lagrange_basis([0.0, c[0], c[1], c[2]]);
        let lag3 = lagrange_basis(c);
        Self {
            lag_int: integrated(&lag),
            lag3_int: integrated(&lag3),
            c,
            gamma,
            alpha,
            beta,
            t,
            ti,
            e,
            a,
            lag3,
            bd,
            bt,
        }
    }

    /// `int_0^theta lag3_j(s) ds`: weights of the stage values for the
    /// integral over the first `theta` of a step of the quadratic through
    /// them. For the state this is the collocation polynomial itself
    /// (`u(theta) = y0 + h sum_j w_j f(Y_j)`), so quadratures formed with
    /// these weights are consistent with the state's dense output (a linear
    /// invariant of the ODE holds between them exactly, as at step ends); at
    /// `theta = 1` they are the Radau weights `b`.
    #[inline]
    pub fn stage_weights(&self, theta: f64) -> [f64; 3] {
        horner_integrals(&self.lag3_int, theta)
    }

    /// `int_0^theta l_i(s) ds` for the Lagrange basis on `(0, c1, c2, 1)`:
    /// weights of the integrands at those nodes for the integral over the
    /// first `theta` of a step.
    #[inline]
    pub fn quad_weights(&self, theta: f64) -> [f64; 4] {
        horner_integrals(&self.lag_int, theta)
    }
}

/// `p[i][k] / (k + 1)`: the coefficients of `int_0^s p_i` divided by `s`.
fn integrated<const M: usize>(p: &[[f64; M]; M]) -> [[f64; M]; M] {
    let mut q = [[0.0; M]; M];
    for (qi, pi) in q.iter_mut().zip(p) {
        for d in 0..M {
            qi[d] = pi[d] / (d + 1) as f64;
        }
    }
    q
}

/// `theta sum_k q[i][k] theta^k` for each row, by Horner.
#[inline]
fn horner_integrals<const M: usize>(q: &[[f64; M]; M], theta: f64) -> [f64; M] {
    let mut w = [0.0; M];
    for (wi, qi) in w.iter_mut().zip(q) {
        let mut acc = 0.0;
        for d in (0..M).rev() {
            acc = acc * theta + qi[d];
        }
        *wi = acc * theta;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_decomposition_holds() {
        let k = RadauCoeffs::new();
        let m = inv3(&k.a);
        let lam = [
            [k.gamma, 0.0, 0.0],
            [0.0, k.alpha, -k.beta],
            [0.0, k.beta, k.alpha],
        ];
        for i in 0..3 {
            for j in 0..3 {
                let lhs: f64 = (0..3).map(|l| m[i][l] * k.t[l][j]).sum();
                let rhs: f64 = (0..3).map(|l| k.t[i][l] * lam[l][j]).sum();
                assert!((lhs - rhs).abs() < 1e-12, "{i} {j} {lhs} {rhs}");
            }
        }
        // published values of the eigenvalues of A^{-1}
        assert!((k.gamma - 3.637_834_252_744_496).abs() < 1e-12);
        assert!((k.alpha - 2.681_082_873_627_752).abs() < 1e-12);
        assert!((k.beta - 3.050_430_199_247_411).abs() < 1e-12);
    }

    #[test]
    fn dense_quadrature_weights() {
        let k = RadauCoeffs::new();
        // exact for cubics: int_0^th s^m ds with integrands at the nodes
        let nodes = [0.0, k.c[0], k.c[1], k.c[2]];
        for th in [0.0, 0.1, 0.37, 0.8, 1.0] {
            let w = k.quad_weights(th);
            for m in 0..4 {
                let got: f64 = (0..4).map(|i| w[i] * nodes[i].powi(m)).sum();
                let want = th.powi(m + 1) / f64::from(m + 1);
                assert!((got - want).abs() < 1e-14, "{th} {m}: {got} {want}");
            }
        }
    }

    #[test]
    fn stage_weights_integrate_quadratics_and_end_in_b() {
        let k = RadauCoeffs::new();
        for th in [0.0, 0.2, 0.5, 0.9, 1.0] {
            let w = k.stage_weights(th);
            for m in 0..3 {
                let got: f64 = (0..3).map(|j| w[j] * k.c[j].powi(m)).sum();
                let want = th.powi(m + 1) / f64::from(m + 1);
                assert!((got - want).abs() < 1e-14, "{th} {m}: {got} {want}");
            }
        }
        let w1 = k.stage_weights(1.0);
        for j in 0..3 {
            assert!((w1[j] - k.a[2][j]).abs() < 1e-15);
        }
        // the embedded weights: gamma0 + sum bh = 1, exact for s and s^2
        let g0 = 1.0 / k.gamma;
        let bh: Vec<f64> = (0..3).map(|j| k.bd[j] + k.a[2][j]).collect();
        assert!((g0 + bh.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        for m in 1..3 {
            let got: f64 = (0..3).map(|j| bh[j] * k.c[j].powi(m)).sum();
            assert!((got - 1.0 / f64::from(m + 1)).abs() < 1e-14);
        }
        // bt = T^T b
        for m in 0..3 {
            let want: f64 = (0..3).map(|s| k.a[2][s] * k.t[s][m]).sum();
            assert_eq!(k.bt[m], want);
        }
    }

    #[test]
    fn error_weights_match_literature() {
        // Hairer & Wanner: e_i = gamma0 * d_i with
        // d = (-(13 + 7 sqrt6)/3, (-13 + 7 sqrt6)/3, -1/3)
        let k = RadauCoeffs::new();
        let s6 = 6f64.sqrt();
        let d = [
            -(13.0 + 7.0 * s6) / 3.0,
            (-13.0 + 7.0 * s6) / 3.0,
            -1.0 / 3.0,
        ];
        for i in 0..3 {
            assert!(
                (k.e[i] * k.gamma - d[i]).abs() < 1e-11,
                "{i}: {}",
                k.e[i] * k.gamma
            );
        }
    }
}
