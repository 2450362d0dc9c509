//! Small dense linear algebra on fixed-size arrays (`[f64; N]`, `[[f64; N]; N]`, row-major),
//! allocation-free and `no_std`: what the simulator and the operational-space model need.
//!
//! The arithmetic is nalgebra's (stack-allocated `SMatrix`, its Cholesky factorisation and
//! triangular solves); this module adds the array interface and the relative singularity
//! tests. Every factorisation reports failure with `None` instead of dividing by zero, so
//! callers turn a singular matrix into a typed error rather than NaNs. The conversions
//! between arrays and nalgebra types here are shared with [`crate::hybrid`].

use nalgebra::{Cholesky, Const, SMatrix, SVector};

/// Nested row-major array → nalgebra matrix.
pub(crate) fn mat<const R: usize, const C: usize>(a: &[[f64; C]; R]) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| a[i][j])
}

/// Array → nalgebra column vector.
pub(crate) fn vec<const D: usize>(a: &[f64; D]) -> SVector<f64, D> {
    SVector::from_fn(|i, _| a[i])
}

/// Column vector → array.
pub(crate) fn arr<const D: usize>(v: &SVector<f64, D>) -> [f64; D] {
    core::array::from_fn(|i| v[i])
}

/// nalgebra matrix → nested row-major array.
pub(crate) fn arr2<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> [[f64; C]; R] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

/// Largest |entry| of `m`'s diagonal (`diag`) or of all of `m`, NaNs ignored as in `f64::max`.
fn max_abs<const N: usize>(m: &SMatrix<f64, N, N>, diag: bool) -> f64 {
    if diag {
        m.diagonal().iter().fold(0.0f64, |s, x| s.max(x.abs()))
    } else {
        m.iter().fold(0.0f64, |s, x| s.max(x.abs()))
    }
}

/// nalgebra's Cholesky factorisation of the symmetric `b` (lower triangle read), accepted only
/// when `b` is numerically positive definite: every pivot (Lᵢᵢ²) finite and larger than
/// `rel_tol` times the largest diagonal entry, every entry of L finite.
pub(crate) fn cholesky_checked<const N: usize>(
    b: &SMatrix<f64, N, N>,
    rel_tol: f64,
) -> Option<Cholesky<f64, Const<N>>> {
    let scale = max_abs(b, true);
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let chol = Cholesky::new(*b)?;
    let l = chol.l_dirty();
    for j in 0..N {
        let d = l[(j, j)];
        if !(d.is_finite() && d * d > rel_tol * scale) {
            return None;
        }
        if !(j + 1..N).all(|i| l[(i, j)].is_finite()) {
            return None;
        }
    }
    Some(chol)
}

/// Cholesky factor L (lower triangular, B = L Lᵀ) of a symmetric matrix.
///
/// Returns `None` unless `b` is numerically positive definite: a pivot must be finite and
/// larger than `rel_tol` times the largest diagonal entry.
pub fn cholesky<const N: usize>(b: &[[f64; N]; N], rel_tol: f64) -> Option<[[f64; N]; N]> {
    cholesky_checked(&mat(b), rel_tol).map(|c| arr2(&c.unpack()))
}

/// Solves L Lᵀ x = y for the Cholesky factor `l` of [`cholesky`] (only its lower triangle is
/// read; a zero diagonal entry gives NaNs).
pub fn cholesky_solve<const N: usize>(l: &[[f64; N]; N], y: &[f64; N]) -> [f64; N] {
    if N == 0 {
        return [0.0; N];
    }
    let l = mat(l);
    let mut x = vec(y);
    if l.solve_lower_triangular_mut(&mut x) && l.tr_solve_lower_triangular_mut(&mut x) {
        arr(&x)
    } else {
        [f64::NAN; N]
    }
}

/// An LU factorisation with partial pivoting, P A = L U (unit lower L and U packed in `lu`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lu<const N: usize> {
    lu: SMatrix<f64, N, N>,
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorises `a`. Returns `None` when a pivot is not finite or not larger than `rel_tol`
    /// times the largest entry of `a` in absolute value (numerically singular).
    pub fn new(a: &[[f64; N]; N], rel_tol: f64) -> Option<Lu<N>> {
        let mut lu = mat(a);
        let scale = max_abs(&lu, false);
        if !(scale.is_finite() && scale > 0.0) {
            return None;
        }
        let mut perm: [usize; N] = core::array::from_fn(|i| i);
        for k in 0..N {
            // Partial pivoting (first largest |entry| of column k on or below the diagonal),
            // then one Gauss step through nalgebra's column operations.
            let p = k + lu.view_range(k.., k).iamax();
            let piv = lu[(p, k)];
            if !(piv.is_finite() && piv.abs() > rel_tol * scale) {
                return None;
            }
            lu.swap_rows(p, k);
            perm.swap(p, k);
            let (row_k, mut below) = lu.rows_range_pair_mut(k, k + 1..);
            let (mut coeffs, mut rest) = below.columns_range_pair_mut(k, k + 1..);
            coeffs /= piv;
            for j in 0..rest.ncols() {
                rest.column_mut(j).axpy(-row_k[k + 1 + j], &coeffs, 1.0);
            }
        }
        Some(Lu { lu, perm })
    }

    /// P b.
    fn permuted(&self, b: &[f64; N]) -> SVector<f64, N> {
        SVector::from_fn(|i, _| b[self.perm[i]])
    }

    /// Solves L U x = P b in place (pivots are non-zero by construction).
    fn lu_solve_mut<const C: usize>(&self, x: &mut SMatrix<f64, N, C>) {
        if N > 0 {
            self.lu.solve_lower_triangular_with_diag_mut(x, 1.0);
            self.lu.solve_upper_triangular_mut(x);
        }
    }

    /// Solves A x = b.
    pub fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let mut x = self.permuted(b);
        self.lu_solve_mut(&mut x);
        arr(&x)
    }

    /// Solves Aᵀ x = b.
    pub fn solve_transpose(&self, b: &[f64; N]) -> [f64; N] {
        // Aᵀ = Uᵀ Lᵀ P: Uᵀ z = b, Lᵀ w = z, x = Pᵀ w.
        let mut w = vec(b);
        if N > 0 {
            let mut l = self.lu;
            l.fill_diagonal(1.0);
            self.lu.tr_solve_upper_triangular_mut(&mut w);
            l.tr_solve_lower_triangular_mut(&mut w);
        }
        let mut x = [0.0; N];
        for i in 0..N {
            x[self.perm[i]] = w[i];
        }
        x
    }

    /// A⁻¹.
    pub fn inverse(&self) -> [[f64; N]; N] {
        let mut inv = SMatrix::<f64, N, N>::from_fn(|i, j| f64::from(u8::from(self.perm[i] == j)));
        self.lu_solve_mut(&mut inv);
        arr2(&inv)
    }
}

/// A B.
pub fn mat_mul<const R: usize, const K: usize, const C: usize>(
    a: &[[f64; K]; R],
    b: &[[f64; C]; K],
) -> [[f64; C]; R] {
    arr2(&(mat(a) * mat(b)))
}

/// A x.
pub fn mat_vec<const R: usize, const C: usize>(a: &[[f64; C]; R], x: &[f64; C]) -> [f64; R] {
    arr(&(mat(a) * vec(x)))
}

/// Aᵀ.
pub fn transpose<const R: usize, const C: usize>(a: &[[f64; C]; R]) -> [[f64; R]; C] {
    arr2(&mat(a).transpose())
}

/// xᵀ y.
pub fn dot<const N: usize>(x: &[f64; N], y: &[f64; N]) -> f64 {
    vec(x).dot(&vec(y))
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

    #[test]
    fn relative_pivot_tolerance() {
        // Pivot 1e-13 · scale: rejected at rel_tol 1e-12, accepted at 1e-14 (for any scale).
        for scale in [1e-6, 1.0, 1e6] {
            let a = [[scale, scale], [scale, scale * (1.0 + 1e-13)]];
            assert!(Lu::new(&a, 1e-12).is_none());
            assert!(Lu::new(&a, 1e-14).is_some());
            assert!(cholesky(&a, 1e-12).is_none());
            assert!(cholesky(&a, 1e-14).is_some());
        }
        assert!(Lu::new(&[[f64::INFINITY, 0.0], [0.0, 1.0]], 1e-12).is_none());
        assert!(cholesky(&[[1.0, 0.0], [f64::NAN, 1.0]], 1e-12).is_none());
        // A row swap at the second step: P A = L U reproduces A, and A A⁻¹ = I.
        let a = [[1.0, 2.0, 3.0], [2.0, 4.0, 1.0], [4.0, 1.0, 2.0]];
        let lu = Lu::new(&a, 1e-12).unwrap();
        let id = mat_mul(&a, &lu.inverse());
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((id[i][j] - e).abs() < 1e-14);
            }
        }
        let b = [1.0, 2.0, 3.0];
        let r = mat_vec(&transpose(&a), &lu.solve_transpose(&b));
        assert!((0..3).all(|i| (r[i] - b[i]).abs() < 1e-14));
        assert_eq!(cholesky_solve::<0>(&[], &[]), [0.0; 0]);
    }
}
