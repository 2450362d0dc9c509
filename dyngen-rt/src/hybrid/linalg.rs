//! Small checked linear-algebra helpers on nalgebra's stack matrices (the array conversions
//! are [`crate::linalg`]'s).

use nalgebra::{Cholesky, Const, Matrix3, SMatrix, Vector3};

pub(crate) use crate::linalg::{arr, mat, vec};

use super::HybridError;

/// Threshold on the reciprocal condition estimate below which a symmetric positive definite
/// matrix is treated as singular.
pub(crate) const RCOND_MIN: f64 = 1e-12;

pub(crate) fn finite_mat<const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    what: &'static str,
) -> Result<(), HybridError> {
    if m.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(HybridError::NonFinite { what })
    }
}

pub(crate) fn finite_arr(a: &[f64], what: &'static str) -> Result<(), HybridError> {
    if a.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(HybridError::NonFinite { what })
    }
}

/// Cholesky factorisation of a symmetric positive definite matrix with a reciprocal condition
/// estimate (min Lᵢᵢ / max Lᵢᵢ)²; `Err(rcond)` when it fails or the estimate is below
/// [`RCOND_MIN`].
pub(crate) fn spd<const D: usize>(m: SMatrix<f64, D, D>) -> Result<Cholesky<f64, Const<D>>, f64> {
    if D == 0 {
        return Cholesky::new(m).ok_or(0.0);
    }
    if !m.iter().all(|x| x.is_finite()) {
        return Err(0.0);
    }
    let sym = (m + m.transpose()) * 0.5;
    let chol = Cholesky::new(sym).ok_or(0.0)?;
    let l = chol.l_dirty();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for i in 0..D {
        let d = l[(i, i)].abs();
        lo = lo.min(d);
        hi = hi.max(d);
    }
    let rcond = if hi > 0.0 { (lo / hi) * (lo / hi) } else { 0.0 };
    if rcond.is_finite() && rcond >= RCOND_MIN {
        Ok(chol)
    } else {
        Err(rcond)
    }
}

/// Elementary rotation about z by `a` (rad): maps components in a frame rotated by `a` about z
/// to the original frame.
pub(crate) fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = (libm::sin(a), libm::cos(a));
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rotation and position of a homogeneous pose.
pub(crate) fn split_pose(pose: &[[f64; 4]; 4]) -> (Matrix3<f64>, Vector3<f64>) {
    (
        Matrix3::from_fn(|i, j| pose[i][j]),
        Vector3::new(pose[0][3], pose[1][3], pose[2][3]),
    )
}

/// Rotation angle about `a` of the orientation error `r_err` (base frame), read off the image
/// of `b1`, with (`b1`, `b2`, `a`) a right-handed orthonormal basis.
pub(crate) fn yaw(r_err: &Matrix3<f64>, b1: &Vector3<f64>, b2: &Vector3<f64>) -> f64 {
    let img = r_err * b1;
    libm::atan2(b2.dot(&img), b1.dot(&img))
}

/// Tilt of the axis `a` under `r_err`, as the small rotation angles (about `b1`, about `b2`)
/// that move `a` to `r_err a`; (`b1`, `b2`, `a`) right-handed orthonormal. Their rates equal
/// the angular-velocity components along `b1` and `b2` while the tilt is zero.
pub(crate) fn tilt(
    r_err: &Matrix3<f64>,
    b1: &Vector3<f64>,
    b2: &Vector3<f64>,
    a: &Vector3<f64>,
) -> (f64, f64) {
    let img = r_err * a;
    (-b2.dot(&img), b1.dot(&img))
}
