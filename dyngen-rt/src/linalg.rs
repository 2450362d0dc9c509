//! Small dense linear algebra on fixed-size arrays (`[f64; N]`, `[[f64; N]; N]`, row-major),
//! allocation-free and `no_std`: what the simulator and the operational-space model need.
//!
//! Every factorisation reports failure with `None` instead of dividing by zero, so callers
//! turn a singular matrix into a typed error rather than NaNs.

/// Cholesky factor L (lower triangular, B = L Lᵀ) of a symmetric matrix.
///
/// Returns `None` unless `b` is numerically positive definite: a pivot must be finite and
/// larger than `rel_tol` times the largest diagonal entry.
pub fn cholesky<const N: usize>(b: &[[f64; N]; N], rel_tol: f64) -> Option<[[f64; N]; N]> {
    let mut scale = 0.0f64;
    for i in 0..N {
        scale = scale.max(b[i][i].abs());
    }
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let mut l = [[0.0; N]; N];
    for j in 0..N {
        let mut d = b[j][j];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if !(d.is_finite() && d > rel_tol * scale) {
            return None;
        }
        let d = libm::sqrt(d);
        l[j][j] = d;
        for i in j + 1..N {
            let mut x = b[i][j];
            for k in 0..j {
                x -= l[i][k] * l[j][k];
            }
            l[i][j] = x / d;
        }
    }
    Some(l)
}

/// Solves L Lᵀ x = y for the Cholesky factor `l` of [`cholesky`].
pub fn cholesky_solve<const N: usize>(l: &[[f64; N]; N], y: &[f64; N]) -> [f64; N] {
    let mut z = [0.0; N];
    for i in 0..N {
        let mut x = y[i];
        for k in 0..i {
            x -= l[i][k] * z[k];
        }
        z[i] = x / l[i][i];
    }
    let mut x = [0.0; N];
    for i in (0..N).rev() {
        let mut v = z[i];
        for k in i + 1..N {
            v -= l[k][i] * x[k];
        }
        x[i] = v / l[i][i];
    }
    x
}

/// An LU factorisation with partial pivoting, P A = L U (unit lower L and U packed in `lu`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorises `a`. Returns `None` when a pivot is not finite or not larger than `rel_tol`
    /// times the largest entry of `a` in absolute value (numerically singular).
    pub fn new(a: &[[f64; N]; N], rel_tol: f64) -> Option<Lu<N>> {
        let mut scale = 0.0f64;
        for row in a {
            for x in row {
                scale = scale.max(x.abs());
            }
        }
        if !(scale.is_finite() && scale > 0.0) {
            return None;
        }
        let mut lu = *a;
        let mut perm = [0usize; N];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..N {
            let mut p = k;
            for i in k + 1..N {
                if lu[i][k].abs() > lu[p][k].abs() {
                    p = i;
                }
            }
            let piv = lu[p][k];
            if !(piv.is_finite() && piv.abs() > rel_tol * scale) {
                return None;
            }
            lu.swap(p, k);
            perm.swap(p, k);
            for i in k + 1..N {
                let f = lu[i][k] / piv;
                lu[i][k] = f;
                for j in k + 1..N {
                    lu[i][j] -= f * lu[k][j];
                }
            }
        }
        Some(Lu { lu, perm })
    }

    /// Solves A x = b.
    pub fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let mut y = [0.0; N];
        for i in 0..N {
            let mut x = b[self.perm[i]];
            for k in 0..i {
                x -= self.lu[i][k] * y[k];
            }
            y[i] = x;
        }
        let mut x = [0.0; N];
        for i in (0..N).rev() {
            let mut v = y[i];
            for k in i + 1..N {
                v -= self.lu[i][k] * x[k];
            }
            x[i] = v / self.lu[i][i];
        }
        x
    }

    /// Solves Aᵀ x = b.
    pub fn solve_transpose(&self, b: &[f64; N]) -> [f64; N] {
        // Aᵀ = Uᵀ Lᵀ P: Uᵀ z = b, Lᵀ w = z, x = Pᵀ w.
        let mut z = [0.0; N];
        for i in 0..N {
            let mut v = b[i];
            for k in 0..i {
                v -= self.lu[k][i] * z[k];
            }
            z[i] = v / self.lu[i][i];
        }
        let mut w = [0.0; N];
        for i in (0..N).rev() {
            let mut v = z[i];
            for k in i + 1..N {
                v -= self.lu[k][i] * w[k];
            }
            w[i] = v;
        }
        let mut x = [0.0; N];
        for i in 0..N {
            x[self.perm[i]] = w[i];
        }
        x
    }

    /// A⁻¹.
    pub fn inverse(&self) -> [[f64; N]; N] {
        let mut inv = [[0.0; N]; N];
        for j in 0..N {
            let mut e = [0.0; N];
            e[j] = 1.0;
            let col = self.solve(&e);
            for i in 0..N {
                inv[i][j] = col[i];
            }
        }
        inv
    }
}

/// A B.
pub fn mat_mul<const R: usize, const K: usize, const C: usize>(
    a: &[[f64; K]; R],
    b: &[[f64; C]; K],
) -> [[f64; C]; R] {
    let mut m = [[0.0; C]; R];
    for i in 0..R {
        for k in 0..K {
            let aik = a[i][k];
            for j in 0..C {
                m[i][j] += aik * b[k][j];
            }
        }
    }
    m
}

/// A x.
pub fn mat_vec<const R: usize, const C: usize>(a: &[[f64; C]; R], x: &[f64; C]) -> [f64; R] {
    let mut y = [0.0; R];
    for i in 0..R {
        for j in 0..C {
            y[i] += a[i][j] * x[j];
        }
    }
    y
}

/// Aᵀ.
pub fn transpose<const R: usize, const C: usize>(a: &[[f64; C]; R]) -> [[f64; R]; C] {
    let mut t = [[0.0; R]; C];
    for i in 0..R {
        for j in 0..C {
            t[j][i] = a[i][j];
        }
    }
    t
}

/// xᵀ y.
pub fn dot<const N: usize>(x: &[f64; N], y: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        s += x[i] * y[i];
    }
    s
}

/// Are all entries finite?
pub fn all_finite<const N: usize>(x: &[f64; N]) -> bool {
    x.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_and_cholesky_solve() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let b = [1.0, -2.0, 0.5];
        let lu = Lu::new(&a, 1e-12).unwrap();
        let x = lu.solve(&b);
        let r = mat_vec(&a, &x);
        for i in 0..3 {
            assert!((r[i] - b[i]).abs() < 1e-14);
        }
        let xt = lu.solve_transpose(&b);
        let rt = mat_vec(&transpose(&a), &xt);
        for i in 0..3 {
            assert!((rt[i] - b[i]).abs() < 1e-14);
        }
        let l = cholesky(&a, 1e-12).unwrap();
        let xc = cholesky_solve(&l, &b);
        for i in 0..3 {
            assert!((xc[i] - x[i]).abs() < 1e-14);
        }
        let inv = lu.inverse();
        let id = mat_mul(&a, &inv);
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((id[i][j] - e).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn pivoting_and_singular() {
        // Needs a row swap: a zero leading entry.
        let a = [[0.0, 2.0], [3.0, 1.0]];
        let lu = Lu::new(&a, 1e-12).unwrap();
        let x = lu.solve(&[2.0, 4.0]);
        assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 1.0).abs() < 1e-15);
        let xt = lu.solve_transpose(&[3.0, 3.0]);
        let r = mat_vec(&transpose(&a), &xt);
        assert!((r[0] - 3.0).abs() < 1e-15 && (r[1] - 3.0).abs() < 1e-15);
        assert!(Lu::new(&[[1.0, 2.0], [2.0, 4.0]], 1e-12).is_none());
        assert!(Lu::new(&[[f64::NAN, 0.0], [0.0, 1.0]], 1e-12).is_none());
        assert!(cholesky(&[[1.0, 2.0], [2.0, 1.0]], 1e-12).is_none());
        assert!(cholesky(&[[0.0, 0.0], [0.0, 0.0]], 1e-12).is_none());
    }
}
