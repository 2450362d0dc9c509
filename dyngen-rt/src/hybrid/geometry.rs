//! Task geometry: the admissible twists T(s) and the constraint wrenches Y(s)
//! (hybrid-force-control.md §1–§5.3).

use nalgebra::{DMatrixView, Matrix3, SMatrix, SVector};

use super::linalg::{finite_mat, spd};
use super::HybridError;

/// Largest cosine |t_iᵀ y_j| / (‖t_i‖ ‖y_j‖) accepted as TᵀY = 0.
pub const ORTHOGONALITY_TOL: f64 = 1e-9;

/// A checked pair T ∈ ℝ^{m×k}, Y ∈ ℝ^{m×(m−k)} with TᵀY = 0 and [T Y] invertible.
///
/// The columns of T span the admissible twists, [v; ω] = T ṡ, and the columns of Y the
/// constraint wrenches, h = Y λ (course §5.1, §5.3), both in the base frame. `M` is the
/// dimension of the task space: 6 for the full twist [v_x v_y v_z ω_x ω_y ω_z] as in the
/// course; a planar arm works in a subspace (e.g. `M = 2`, [v_x v_y]), where every formula
/// holds with 6 replaced by `M` (see [`Task::rows`]). `K` is the number k of free-motion
/// directions and `L` = m − k the number of constraint-wrench directions.
///
/// The pseudo-inverses T⁺ = (TᵀT)⁻¹Tᵀ and Y⁺ = (YᵀY)⁻¹Yᵀ are computed once here; they give
/// ṡ = T⁺ [v; ω] and the course's least-squares estimate λ = Y⁺ h (§5.11).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskGeometry<const M: usize, const K: usize, const L: usize> {
    t: SMatrix<f64, M, K>,
    y: SMatrix<f64, M, L>,
    t_pinv: SMatrix<f64, K, M>,
    y_pinv: SMatrix<f64, L, M>,
}

impl<const M: usize, const K: usize, const L: usize> TaskGeometry<M, K, L> {
    /// Checks and stores T and Y.
    ///
    /// # Errors
    /// [`HybridError::Dimensions`] if `K + L ≠ M`; [`HybridError::NonFinite`] for NaN/∞
    /// entries; [`HybridError::RankDeficient`] if a column is zero or T or Y does not have
    /// full column rank (then [T Y] is singular); [`HybridError::NotOrthogonal`] if some
    /// column of T is not orthogonal to some column of Y (cosine above
    /// [`ORTHOGONALITY_TOL`]).
    pub fn new(t: SMatrix<f64, M, K>, y: SMatrix<f64, M, L>) -> Result<Self, HybridError> {
        if K + L != M {
            return Err(HybridError::Dimensions { m: M, k: K, l: L });
        }
        finite_mat(&t, "T")?;
        finite_mat(&y, "Y")?;
        let tn = normalised(&t, "T")?;
        let yn = normalised(&y, "Y")?;
        let cos = tn.transpose() * yn;
        let max_cosine = cos.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        if max_cosine > ORTHOGONALITY_TOL {
            return Err(HybridError::NotOrthogonal { max_cosine });
        }
        // With TᵀY = 0, [T Y] is invertible iff T and Y have full column rank.
        spd(tn.transpose() * tn)
            .map_err(|rcond| HybridError::RankDeficient { matrix: "T", rcond })?;
        spd(yn.transpose() * yn)
            .map_err(|rcond| HybridError::RankDeficient { matrix: "Y", rcond })?;
        let t_pinv = pinv(&t, "T")?;
        let y_pinv = pinv(&y, "Y")?;
        Ok(Self {
            t,
            y,
            t_pinv,
            y_pinv,
        })
    }

    /// [`new`](Self::new) from matrices whose shape is known only at run time (for example
    /// read from a file): `t` must be M×K and `y` M×L.
    ///
    /// # Errors
    /// [`HybridError::Shape`] for a wrong shape, then everything [`new`](Self::new) checks.
    pub fn from_dyn(t: DMatrixView<'_, f64>, y: DMatrixView<'_, f64>) -> Result<Self, HybridError> {
        if t.shape() != (M, K) {
            return Err(HybridError::Shape {
                matrix: "T",
                expected: (M, K),
                found: t.shape(),
            });
        }
        if y.shape() != (M, L) {
            return Err(HybridError::Shape {
                matrix: "Y",
                expected: (M, L),
                found: y.shape(),
            });
        }
        Self::new(
            SMatrix::from_fn(|i, j| t[(i, j)]),
            SMatrix::from_fn(|i, j| y[(i, j)]),
        )
    }

    /// T: columns span the admissible twists.
    pub fn t(&self) -> &SMatrix<f64, M, K> {
        &self.t
    }

    /// Y: columns span the constraint wrenches.
    pub fn y(&self) -> &SMatrix<f64, M, L> {
        &self.y
    }

    /// T⁺ = (TᵀT)⁻¹Tᵀ.
    pub fn t_pinv(&self) -> &SMatrix<f64, K, M> {
        &self.t_pinv
    }

    /// Y⁺ = (YᵀY)⁻¹Yᵀ (course §5.11).
    pub fn y_pinv(&self) -> &SMatrix<f64, L, M> {
        &self.y_pinv
    }

    /// ṡ = T⁺ [v; ω]: the free-motion rates of a twist (exact when the twist is admissible).
    pub fn s_dot(&self, twist: &SVector<f64, M>) -> SVector<f64, K> {
        self.t_pinv * twist
    }

    /// λ = Y⁺ h: least-squares estimate of the constraint-wrench parameters from a measured
    /// wrench h (course §5.11; the wrench the end effector exerts on the environment).
    pub fn lambda(&self, wrench: &SVector<f64, M>) -> SVector<f64, L> {
        self.y_pinv * wrench
    }

    /// [T Y], invertible by construction.
    pub fn basis(&self) -> SMatrix<f64, M, M> {
        SMatrix::from_fn(|i, j| {
            if j < K {
                self.t[(i, j)]
            } else {
                self.y[(i, j - K)]
            }
        })
    }
}

impl<const K: usize, const L: usize> TaskGeometry<6, K, L> {
    /// The same geometry re-expressed in another frame: diag(R, R) T and diag(R, R) Y, where
    /// `r` maps components in the task frame to the base frame (course §3; both blocks use the
    /// same rotation). Orthogonality and rank are preserved, so nothing is re-checked.
    pub fn rotated(&self, r: &Matrix3<f64>) -> Self {
        let t = rot6(r, &self.t);
        let y = rot6(r, &self.y);
        // Rotations preserve Gram matrices: (R̂T)⁺ = T⁺ R̂ᵀ.
        let t_pinv = rot6(r, &self.t_pinv.transpose()).transpose();
        let y_pinv = rot6(r, &self.y_pinv.transpose()).transpose();
        Self {
            t,
            y,
            t_pinv,
            y_pinv,
        }
    }
}

/// diag(R, R) X for a 6×C matrix.
pub(crate) fn rot6<const C: usize>(r: &Matrix3<f64>, x: &SMatrix<f64, 6, C>) -> SMatrix<f64, 6, C> {
    let mut out = SMatrix::<f64, 6, C>::zeros();
    for c in 0..C {
        for blk in [0, 3] {
            for i in 0..3 {
                out[(blk + i, c)] = (0..3).map(|k| r[(i, k)] * x[(blk + k, c)]).sum();
            }
        }
    }
    out
}

fn normalised<const M: usize, const C: usize>(
    x: &SMatrix<f64, M, C>,
    matrix: &'static str,
) -> Result<SMatrix<f64, M, C>, HybridError> {
    let mut out = *x;
    for mut col in out.column_iter_mut() {
        let n = col.norm();
        if !(n > 0.0 && n.is_finite()) {
            return Err(HybridError::RankDeficient { matrix, rcond: 0.0 });
        }
        col /= n;
    }
    Ok(out)
}

fn pinv<const M: usize, const C: usize>(
    x: &SMatrix<f64, M, C>,
    matrix: &'static str,
) -> Result<SMatrix<f64, C, M>, HybridError> {
    let chol =
        spd(x.transpose() * x).map_err(|rcond| HybridError::RankDeficient { matrix, rcond })?;
    Ok(chol.solve(&x.transpose()))
}

/// A contact task: the geometry T(s), Y(s) as a function of the free-motion coordinates s,
/// how s is measured from the end-effector pose, and (for simulation) the position-level
/// constraint.
///
/// `M` is the task-space dimension, `K` = k free-motion directions, `L` = m − k constraint
/// directions (see [`TaskGeometry`]).
pub trait Task<const M: usize, const K: usize, const L: usize> {
    /// Which components of the twist [v_x v_y v_z ω_x ω_y ω_z] (indices 0–5, rows of the
    /// geometric Jacobian) form the task space, in order. `[0, 1, 2, 3, 4, 5]` for the full
    /// space of the course, which needs an arm with n ≥ 6; `[0, 1]` for a planar arm in the
    /// xy plane, whose 2×n Jacobian rows must then have full row rank instead.
    fn rows(&self) -> [usize; M];

    /// T(s) and Y(s) in the base frame.
    ///
    /// # Errors
    /// Whatever [`TaskGeometry::new`] reports, or [`HybridError::NonFinite`] for a non-finite s.
    fn geometry(&self, s: &SVector<f64, K>) -> Result<TaskGeometry<M, K, L>, HybridError>;

    /// Ṫ(s) ṡ (zero for a geometry that does not depend on s).
    fn t_dot_s_dot(&self, s: &SVector<f64, K>, s_dot: &SVector<f64, K>) -> SVector<f64, M>;

    /// s(q), from the end-effector pose k(q) (4×4, base frame; course §5.11–5.12).
    fn s_from_pose(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, K>;

    /// φ(q) ∈ ℝ^{m−k}: the position-level contact constraint, zero in contact, with
    /// φ̇ = Yᵀ(s) [v; ω] on the contact (an entry is a displacement along, or a small rotation
    /// about, the direction of a column of Y). Used by the simulator's Baumgarte
    /// stabilisation and by [`ConstrainedSimulator::project`](super::ConstrainedSimulator::project).
    fn violation(&self, pose: &[[f64; 4]; 4]) -> SVector<f64, L>;
}
