//! Small dense linear algebra on fixed-size arrays: LU factorisation with
//! partial pivoting for real and complex `N x N` matrices.
//!
//! Everything lives on the stack; nothing allocates.

/// A complex number `re + i*im` (only the operations the solver needs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct C64 {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl C64 {
    /// Builds `re + i*im`.
    #[inline]
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    /// The 1-norm `|re| + |im|`, used for pivoting (cheap and adequate).
    #[inline]
    pub fn abs1(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

impl std::ops::Mul for C64 {
    type Output = C64;
    /// Complex product.
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl std::ops::Sub for C64 {
    type Output = C64;
    /// Complex difference.
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}

impl std::ops::Div for C64 {
    type Output = C64;
    /// Complex quotient (Smith's algorithm, avoids overflow of `|o|^2`).
    #[inline]
    fn div(self, o: Self) -> Self {
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Self::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Self::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
}

/// The factorisation hit an exactly zero or non-finite pivot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Singular;

impl C64 {
    /// `1 / self`: `conj / |self|^2` with one division where `|self|^2`
    /// cannot over- or underflow, else Smith's algorithm.
    #[inline]
    pub fn recip(self) -> Self {
        let m = self.re.abs().max(self.im.abs());
        if m > 1e-150 && m < 1e150 {
            let d = 1.0 / (self.re * self.re + self.im * self.im);
            Self::new(self.re * d, -self.im * d)
        } else if self.re.abs() >= self.im.abs() {
            let r = self.im / self.re;
            let d = 1.0 / (self.re + self.im * r);
            Self::new(d, -r * d)
        } else {
            let r = self.re / self.im;
            let d = 1.0 / (self.re * r + self.im);
            Self::new(r * d, -d)
        }
    }
}

/// The entries an LU factorisation works on: `f64` and [`C64`].
pub trait Entry: Copy + std::ops::Mul<Output = Self> + std::ops::Sub<Output = Self> {
    /// The size used to choose the pivot (the absolute value, or the 1-norm for [`C64`]).
    fn pivot_size(self) -> f64;
    /// `1 / self`.
    fn recip(self) -> Self;
}

impl Entry for f64 {
    #[inline]
    fn pivot_size(self) -> f64 {
        self.abs()
    }
    #[inline]
    fn recip(self) -> Self {
        1.0 / self
    }
}

impl Entry for C64 {
    #[inline]
    fn pivot_size(self) -> f64 {
        self.abs1()
    }
    #[inline]
    fn recip(self) -> Self {
        C64::recip(self)
    }
}

/// In-place LU factorisation `P A = L U` with partial (row) pivoting.
///
/// On return `a` holds `U` above the diagonal, the reciprocals `1 / u_kk` on
/// the diagonal (so that solving needs no division), and the multipliers of
/// `L` (unit diagonal) below it; `piv[k]` is the row swapped with row `k` at
/// elimination step `k`.
///
/// The loops run over all of `0..N` with the triangle selected by
/// comparisons: with constant trip counts the compiler unrolls them for small
/// `N` (5x5: 13 % fewer instructions for `f64`, 7 % for [`C64`], than loops
/// over `k + 1..N`, same arithmetic in the same order). Complex matrices
/// pivot on the 1-norm of the entries.
pub fn lu<T: Entry, const N: usize>(
    a: &mut [[T; N]; N],
    piv: &mut [usize; N],
) -> Result<(), Singular> {
    lu_after_sparse(a, piv, &SparseLead::none())
}

/// The leading rows of a matrix that need no pivot search and update a single entry of each
/// row below them: row `k < n` has, besides its diagonal, at most one nonzero entry, in column
/// `col[k] >= n` (`col[k] == N`: none). In an iteration matrix `a I - J` these are the rows of a
/// kinematic state (`dx/dt = v`: `J` has one entry) or of a state held constant (a spool at
/// rest: `J` has none); their diagonal is `a` itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SparseLead<const N: usize> {
    /// How many leading rows are sparse.
    pub n: usize,
    /// The column of the one off-diagonal entry of each sparse row (`N` if none).
    pub col: [usize; N],
}

impl<const N: usize> SparseLead<N> {
    /// No sparse leading rows: the dense factorisation.
    pub const fn none() -> Self {
        Self { n: 0, col: [N; N] }
    }
}

/// [`lu`] of a matrix whose leading rows are sparse as `lead` says. Those rows pivot on their
/// diagonal (it is the shift `a` of `a I - J`, never small next to the one entry it
/// eliminates against) and update one entry of each row below; the trailing block is then
/// factored with partial pivoting as in [`lu`]. The factors have the same layout as those of
/// [`lu`] (`piv[k] = k` for the sparse rows), so [`solve_real`] and [`solve_complex`] apply.
pub fn lu_after_sparse<T: Entry, const N: usize>(
    a: &mut [[T; N]; N],
    piv: &mut [usize; N],
    lead: &SparseLead<N>,
) -> Result<(), Singular> {
    for k in 0..N {
        if k < lead.n {
            eliminate_sparse_row(a, k, lead.col[k])?;
            piv[k] = k;
            continue;
        }
        let mut p = k;
        let mut best = a[k][k].pivot_size();
        for i in 0..N {
            if i > k {
                let v = a[i][k].pivot_size();
                if v > best {
                    best = v;
                    p = i;
                }
            }
        }
        if best == 0.0 || !best.is_finite() {
            return Err(Singular);
        }
        piv[k] = p;
        if p != k {
            a.swap(p, k);
        }
        let inv = a[k][k].recip();
        a[k][k] = inv;
        let rowk = a[k];
        for i in 0..N {
            if i > k {
                let m = a[i][k] * inv;
                a[i][k] = m;
                for j in 0..N {
                    if j > k {
                        a[i][j] = a[i][j] - m * rowk[j];
                    }
                }
            }
        }
    }
    Ok(())
}

/// Elimination step `k` on the sparse row `k` (one off-diagonal entry in column `col`, or
/// none if `col == N`): pivot on the diagonal, one update per row below.
#[inline(always)]
fn eliminate_sparse_row<T: Entry, const N: usize>(
    a: &mut [[T; N]; N],
    k: usize,
    col: usize,
) -> Result<(), Singular> {
    let d = a[k][k].pivot_size();
    if d == 0.0 || !d.is_finite() {
        return Err(Singular);
    }
    let inv = a[k][k].recip();
    a[k][k] = inv;
    let off = (col < N).then(|| a[k][col]);
    for i in 0..N {
        if i > k {
            let m = a[i][k] * inv;
            a[i][k] = m;
            if let Some(u) = off {
                a[i][col] = a[i][col] - m * u;
            }
        }
    }
    Ok(())
}

/// Solves `A x = b` in place with the real factors from [`lu`].
///
/// All row interchanges are applied to `b` first, then forward substitution
/// with `L`, then back substitution with `U`.
pub fn solve_real<const N: usize>(lu: &[[f64; N]; N], piv: &[usize; N], b: &mut [f64; N]) {
    for k in 0..N {
        let p = piv[k];
        if p != k {
            b.swap(k, p);
        }
    }
    for i in 1..N {
        let mut s = b[i];
        for j in 0..i {
            s -= lu[i][j] * b[j];
        }
        b[i] = s;
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for j in i + 1..N {
            s -= lu[i][j] * b[j];
        }
        b[i] = s * lu[i][i];
    }
}

/// Solves the complex system with the complex factors from [`lu`]; the
/// right-hand side is given and returned as separate real and imaginary parts.
pub fn solve_complex<const N: usize>(
    lu: &[[C64; N]; N],
    piv: &[usize; N],
    re: &mut [f64; N],
    im: &mut [f64; N],
) {
    for k in 0..N {
        let p = piv[k];
        if p != k {
            re.swap(k, p);
            im.swap(k, p);
        }
    }
    for i in 1..N {
        let (mut sr, mut si) = (re[i], im[i]);
        for j in 0..i {
            let l = lu[i][j];
            sr -= l.re * re[j] - l.im * im[j];
            si -= l.re * im[j] + l.im * re[j];
        }
        re[i] = sr;
        im[i] = si;
    }
    for i in (0..N).rev() {
        let (mut sr, mut si) = (re[i], im[i]);
        for j in i + 1..N {
            let u = lu[i][j];
            sr -= u.re * re[j] - u.im * im[j];
            si -= u.re * im[j] + u.im * re[j];
        }
        let d = lu[i][i];
        re[i] = sr * d.re - si * d.im;
        im[i] = sr * d.im + si * d.re;
    }
}

/// Inverse of a 3 x 3 matrix by cofactors (used only for method constants).
pub(crate) fn inv3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |i: usize, j: usize| {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
        m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            // inverse = adjugate / det, adjugate = transpose of cofactors
            *v = c(j, i) / det;
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_lu_solves_with_pivoting() {
        // needs a row swap at the first step (zero leading entry)
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 1.0], [4.0, -1.0, 3.0]];
        let x = [1.0, -2.0, 0.5];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| a[i][j] * x[j]).sum();
        }
        let mut f = a;
        let mut piv = [0; 3];
        lu(&mut f, &mut piv).unwrap();
        solve_real(&f, &piv, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn singular_is_reported() {
        let mut a = [[1.0, 2.0], [2.0, 4.0]];
        let mut piv = [0; 2];
        assert_eq!(lu(&mut a, &mut piv), Err(Singular));
        let mut n = [[f64::NAN, 0.0], [0.0, 1.0]];
        assert_eq!(lu(&mut n, &mut piv), Err(Singular));
    }

    #[test]
    fn complex_lu_solves() {
        let a = [
            [C64::new(0.0, 0.0), C64::new(1.0, 2.0), C64::new(3.0, 0.0)],
            [C64::new(2.0, -1.0), C64::new(0.5, 0.0), C64::new(0.0, 1.0)],
            [C64::new(1.0, 1.0), C64::new(-1.0, 0.0), C64::new(4.0, 4.0)],
        ];
        let x = [
            C64::new(1.0, -1.0),
            C64::new(0.0, 2.0),
            C64::new(-3.0, 0.25),
        ];
        let mut re = [0.0; 3];
        let mut im = [0.0; 3];
        for i in 0..3 {
            let mut s = C64::default();
            for j in 0..3 {
                let p = a[i][j] * x[j];
                s = C64::new(s.re + p.re, s.im + p.im);
            }
            re[i] = s.re;
            im[i] = s.im;
        }
        let mut f = a;
        let mut piv = [0; 3];
        lu(&mut f, &mut piv).unwrap();
        solve_complex(&f, &piv, &mut re, &mut im);
        for i in 0..3 {
            assert!((re[i] - x[i].re).abs() < 1e-14 && (im[i] - x[i].im).abs() < 1e-14);
        }
    }

    /// `a x` for a complex matrix.
    fn mul_complex<const N: usize>(a: &[[C64; N]; N], x: &[C64; N]) -> [C64; N] {
        std::array::from_fn(|i| {
            (0..N).fold(C64::default(), |s, j| {
                let p = a[i][j] * x[j];
                C64::new(s.re + p.re, s.im + p.im)
            })
        })
    }

    /// `shift I - J` for a 4x4 `J` whose row 0 is kinematic (`J[0][2] = 1`) and row 1 is zero
    /// (a state held constant): the sparse leading rows of the valve's iteration matrices.
    fn kinematic_matrix(shift: C64) -> [[C64; 4]; 4] {
        let j = [
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [-4.5e6, 3.1e2, 6.8e2, 3.3e-3],
            [-5.0e15, 8.0e4, -8.2e10, -2.7e5],
        ];
        std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                let d = if r == c { shift } else { C64::default() };
                C64::new(d.re - j[r][c], d.im)
            })
        })
    }

    #[test]
    fn sparse_lead_solves_like_the_dense_factorisation() {
        let lead = SparseLead {
            n: 2,
            col: [2, 4, 4, 4],
        };
        let x = [
            C64::new(1e-6, -2e-6),
            C64::new(0.5, 0.0),
            C64::new(-3e-3, 1e-3),
            C64::new(2e5, -7e4),
        ];
        for shift in [C64::new(3.6e4, 0.0), C64::new(2.7e6, 3.1e6)] {
            let a = kinematic_matrix(shift);
            let b = mul_complex(&a, &x);
            let (mut fs, mut fd) = (a, a);
            let (mut ps, mut pd) = ([0; 4], [0; 4]);
            lu_after_sparse(&mut fs, &mut ps, &lead).unwrap();
            lu(&mut fd, &mut pd).unwrap();
            assert_eq!(&ps[..2], &[0, 1], "sparse rows pivot on their diagonal");
            let solve = |f: &[[C64; 4]; 4], p: &[usize; 4]| {
                let mut re = b.map(|v| v.re);
                let mut im = b.map(|v| v.im);
                solve_complex(f, p, &mut re, &mut im);
                (re, im)
            };
            let (sr, si) = solve(&fs, &ps);
            let (dr, di) = solve(&fd, &pd);
            for i in 0..4 {
                let size = x[i].abs1();
                assert!((sr[i] - x[i].re).abs() + (si[i] - x[i].im).abs() < 1e-9 * size);
                assert!((sr[i] - dr[i]).abs() + (si[i] - di[i]).abs() < 1e-9 * size);
            }
            if shift.im == 0.0 {
                // the real factorisation of the same matrix
                let ar = a.map(|row| row.map(|v| v.re));
                let mut f = ar;
                let mut p = [0; 4];
                lu_after_sparse(&mut f, &mut p, &lead).unwrap();
                let mut y = b.map(|v| v.re);
                solve_real(&f, &p, &mut y);
                let mut yd = b.map(|v| v.re);
                let (mut g, mut q) = (ar, [0; 4]);
                lu(&mut g, &mut q).unwrap();
                solve_real(&g, &q, &mut yd);
                for i in 0..4 {
                    assert!(
                        (y[i] - yd[i]).abs() < 1e-9 * yd[i].abs().max(1e-12),
                        "{y:?} {yd:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn sparse_lead_with_a_zero_diagonal_is_singular() {
        let mut a = [[0.0, 1.0], [2.0, 3.0]];
        let lead = SparseLead { n: 1, col: [1, 2] };
        assert_eq!(lu_after_sparse(&mut a, &mut [0; 2], &lead), Err(Singular));
    }

    #[test]
    fn inv3_is_inverse() {
        let m = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let r = inv3(&m);
        for i in 0..3 {
            for j in 0..3 {
                let s: f64 = (0..3).map(|k| m[i][k] * r[k][j]).sum();
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((s - e).abs() < 1e-14);
            }
        }
    }
}
