//! The dynamic model in the operational space (course §26), for non-redundant tasks:
//!
//! B_A = (J_A B⁻¹ J_Aᵀ)⁻¹ (= J_A⁻ᵀ B J_A⁻¹), C_A ẋ = J_A⁻ᵀ C q̇ − B_A J̇_A q̇, g_A = J_A⁻ᵀ g,
//! so that B_A ẍ + C_A ẋ + g_A = γ_A − h_A with τ = J_Aᵀ γ_A (friction neglected, as in the
//! course).
//!
//! **Task.** The task vector has as many components as the arm has joints (m = N, so J_A is
//! square): a [`Task`] picks N of the six rows [x, y, z, o₁, o₂, o₃] of the end effector's
//! velocity, where the orientation rows o are either the angular velocity ω of the geometric
//! Jacobian ([`Orientation::Geometric`]) or the rates of the ZYZ Euler angles φ = (ϕ, ϑ, ψ)
//! of the analytical Jacobian ([`Orientation::EulerZyz`]). A 6-joint arm takes all six rows;
//! a planar 2R arm in the xy plane takes [x, y] (rows 0, 1); a planar 3R arm [x, y, ω_z]
//! (rows 0, 1, 5, geometric: its ZYZ angles sit at the representation singularity ϑ = 0).
//!
//! **Analytical Jacobian (ZYZ).** R = R_z(ϕ) R_y(ϑ) R_z(ψ), ω = T(φ) φ̇ with
//! T = [[0, −s_ϕ, c_ϕ s_ϑ], [0, c_ϕ, s_ϕ s_ϑ], [1, 0, c_ϑ]], so J_A = diag(I, T⁻¹) J and
//! J̇_A q̇ = [(J̇ q̇)_P; T⁻¹((J̇ q̇)_O − Ṫ φ̇)] with φ̇ = T⁻¹ J_O q̇. The angles are extracted
//! with ϑ ∈ [0, π]; sin ϑ ≈ 0 is a representation singularity and an error.
//!
//! **Singularities** never produce NaNs: a (numerically) singular J_A or B is an
//! [`OpSpaceError`].

use crate::linalg::{self, Lu};
use crate::Model;
use core::fmt;

/// Default relative tolerance for singularity tests (pivots of J_A, B and sin ϑ).
pub const SINGULAR_TOL: f64 = 1e-9;

/// What the orientation rows of the task velocity are.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Orientation {
    /// The angular velocity ω (geometric Jacobian rows 3..6, base frame).
    #[default]
    Geometric,
    /// Rates of the ZYZ Euler angles (ϕ, ϑ, ψ) (analytical Jacobian).
    EulerZyz,
}

/// Errors of the operational-space model.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum OpSpaceError {
    /// A task row is ≥ 6 or repeated.
    InvalidTask {
        /// The offending row index.
        row: usize,
    },
    /// q or q̇ has a NaN or infinite entry.
    NonFiniteState,
    /// B(q) is not (numerically) positive definite.
    SingularInertia,
    /// J_A is (numerically) singular: a kinematic singularity of the task.
    SingularJacobian,
    /// sin ϑ ≈ 0: the ZYZ Euler angles are at their representation singularity.
    EulerSingularity {
        /// ϑ (0 or π).
        theta: f64,
    },
}

impl fmt::Display for OpSpaceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            OpSpaceError::InvalidTask { row } => write!(
                f,
                "task row {row} is out of range (0..6: x, y, z, o1, o2, o3) or repeated"
            ),
            OpSpaceError::NonFiniteState => write!(f, "q or qd has a non-finite entry"),
            OpSpaceError::SingularInertia => {
                write!(f, "the inertia matrix B(q) is not positive definite")
            }
            OpSpaceError::SingularJacobian => write!(
                f,
                "the task Jacobian J_A is singular (kinematic singularity)"
            ),
            OpSpaceError::EulerSingularity { theta } => write!(
                f,
                "ZYZ Euler angles at their representation singularity (theta = {theta})"
            ),
        }
    }
}

impl core::error::Error for OpSpaceError {}

/// A non-redundant task: N rows of [x, y, z, o₁, o₂, o₃] and what the orientation rows are.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Task<const N: usize> {
    rows: [usize; N],
    orientation: Orientation,
    tol: f64,
}

impl<const N: usize> Task<N> {
    /// The task of the given rows (0..6: x, y, z, then the three orientation rows).
    ///
    /// # Errors
    /// [`OpSpaceError::InvalidTask`] for a row ≥ 6 or a repeated row.
    pub fn new(rows: [usize; N], orientation: Orientation) -> Result<Task<N>, OpSpaceError> {
        for (i, &r) in rows.iter().enumerate() {
            if r >= 6 || rows[..i].contains(&r) {
                return Err(OpSpaceError::InvalidTask { row: r });
            }
        }
        Ok(Task {
            rows,
            orientation,
            tol: SINGULAR_TOL,
        })
    }

    /// The first N rows in order (all six for a 6-joint arm; x, y for N = 2; …).
    ///
    /// # Errors
    /// [`OpSpaceError::InvalidTask`] when N > 6.
    pub fn leading(orientation: Orientation) -> Result<Task<N>, OpSpaceError> {
        let mut rows = [0usize; N];
        for (i, r) in rows.iter_mut().enumerate() {
            *r = i;
        }
        Self::new(rows, orientation)
    }

    /// The same task with another relative singularity tolerance.
    pub fn with_tolerance(mut self, tol: f64) -> Task<N> {
        self.tol = tol;
        self
    }

    /// The selected rows.
    pub fn rows(&self) -> &[usize; N] {
        &self.rows
    }

    /// The orientation representation.
    pub fn orientation(&self) -> Orientation {
        self.orientation
    }

    /// The task coordinates x of a pose: positions, and the ZYZ angles for
    /// [`Orientation::EulerZyz`]. `None` when an orientation row is geometric (ω has no
    /// coordinates).
    pub fn coordinates(&self, pose: &[[f64; 4]; 4]) -> Option<[f64; N]> {
        let phi = euler_zyz(pose);
        let mut x = [0.0; N];
        for (k, &r) in self.rows.iter().enumerate() {
            x[k] = match (r, self.orientation) {
                (0..=2, _) => pose[r][3],
                (_, Orientation::EulerZyz) => phi[r - 3],
                (_, Orientation::Geometric) => return None,
            };
        }
        Some(x)
    }
}

/// ZYZ Euler angles (ϕ, ϑ, ψ) of the rotation part of `pose`, with ϑ ∈ [0, π].
pub fn euler_zyz(pose: &[[f64; 4]; 4]) -> [f64; 3] {
    let r = pose;
    let st = libm::sqrt(r[0][2] * r[0][2] + r[1][2] * r[1][2]);
    [
        libm::atan2(r[1][2], r[0][2]),
        libm::atan2(st, r[2][2]),
        libm::atan2(r[2][1], -r[2][0]),
    ]
}

/// The full (6×N) task Jacobian and J̇ q̇ in the chosen orientation representation.
fn full_jacobian<M: Model<N>, const N: usize>(
    model: &M,
    orientation: Orientation,
    tol: f64,
    q: &[f64; N],
    qd: &[f64; N],
) -> Result<([[f64; N]; 6], [f64; 6]), OpSpaceError> {
    let mut j = model.jacobian(q);
    let mut jdqd = model.jacobian_dot_qdot(q, qd);
    if orientation == Orientation::EulerZyz {
        let pose = model.forward_kinematics(q);
        let [phi, theta, _] = euler_zyz(&pose);
        let (sp, cp) = (libm::sin(phi), libm::cos(phi));
        let (st, ct) = (libm::sin(theta), libm::cos(theta));
        if st.is_nan() || st.abs() <= tol {
            return Err(OpSpaceError::EulerSingularity { theta });
        }
        // φ̇ = T⁻¹ ω in closed form.
        let tinv = |w: [f64; 3]| -> [f64; 3] {
            let psi_d = (cp * w[0] + sp * w[1]) / st;
            let theta_d = -sp * w[0] + cp * w[1];
            [w[2] - ct * psi_d, theta_d, psi_d]
        };
        let mut omega = [0.0; 3];
        for k in 0..3 {
            for i in 0..N {
                omega[k] += j[3 + k][i] * qd[i];
            }
        }
        let [pd, td, sd] = tinv(omega);
        // Ṫ φ̇ = ϕ̇ ∂T/∂ϕ φ̇ + ϑ̇ ∂T/∂ϑ φ̇.
        let tdot_phid = [
            pd * (-cp * td - sp * st * sd) + td * (cp * ct * sd),
            pd * (-sp * td + cp * st * sd) + td * (sp * ct * sd),
            td * (-st * sd),
        ];
        let a = tinv([
            jdqd[3] - tdot_phid[0],
            jdqd[4] - tdot_phid[1],
            jdqd[5] - tdot_phid[2],
        ]);
        jdqd[3..6].copy_from_slice(&a);
        for i in 0..N {
            let c = tinv([j[3][i], j[4][i], j[5][i]]);
            for k in 0..3 {
                j[3 + k][i] = c[k];
            }
        }
    }
    Ok((j, jdqd))
}

/// The task Jacobian J_A (N×N) and J̇_A q̇ of `task` at (q, q̇).
///
/// # Errors
/// [`OpSpaceError::NonFiniteState`], [`OpSpaceError::EulerSingularity`].
pub fn task_jacobian<M: Model<N>, const N: usize>(
    model: &M,
    task: &Task<N>,
    q: &[f64; N],
    qd: &[f64; N],
) -> Result<([[f64; N]; N], [f64; N]), OpSpaceError> {
    if !(linalg::all_finite(q) && linalg::all_finite(qd)) {
        return Err(OpSpaceError::NonFiniteState);
    }
    let (j, jdqd) = full_jacobian(model, task.orientation, task.tol, q, qd)?;
    let mut ja = [[0.0; N]; N];
    let mut jd = [0.0; N];
    for (k, &r) in task.rows.iter().enumerate() {
        ja[k] = j[r];
        jd[k] = jdqd[r];
    }
    Ok((ja, jd))
}

/// The operational-space model at one state.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct OperationalSpace<const N: usize> {
    /// J_A (N×N).
    pub ja: [[f64; N]; N],
    /// J̇_A q̇.
    pub ja_dot_qd: [f64; N],
    /// ẋ = J_A q̇.
    pub xd: [f64; N],
    /// B_A = (J_A B⁻¹ J_Aᵀ)⁻¹.
    pub b_a: [[f64; N]; N],
    /// C_A ẋ = J_A⁻ᵀ C q̇ − B_A J̇_A q̇.
    pub c_a_xd: [f64; N],
    /// g_A = J_A⁻ᵀ g.
    pub g_a: [f64; N],
    lu: Lu<N>,
}

impl<const N: usize> OperationalSpace<N> {
    /// The joint torque τ = J_Aᵀ γ_A of an end-effector force γ_A.
    pub fn joint_torque(&self, gamma: &[f64; N]) -> [f64; N] {
        linalg::mat_vec(&linalg::transpose(&self.ja), gamma)
    }

    /// The end-effector force γ_A = J_A⁻ᵀ τ equivalent to a joint torque.
    pub fn task_force(&self, tau: &[f64; N]) -> [f64; N] {
        self.lu.solve_transpose(tau)
    }

    /// ẍ = J_A q̈ + J̇_A q̇.
    pub fn task_acceleration(&self, qdd: &[f64; N]) -> [f64; N] {
        let mut a = linalg::mat_vec(&self.ja, qdd);
        for i in 0..N {
            a[i] += self.ja_dot_qd[i];
        }
        a
    }

    /// γ_A = B_A ẍ + C_A ẋ + g_A, the task force that produces ẍ (no contact).
    pub fn inverse_dynamics(&self, xdd: &[f64; N]) -> [f64; N] {
        let mut g = linalg::mat_vec(&self.b_a, xdd);
        for i in 0..N {
            g[i] += self.c_a_xd[i] + self.g_a[i];
        }
        g
    }
}

/// B_A, C_A ẋ and g_A of `task` at (q, q̇), from the model's B, C, g, J and J̇ q̇.
///
/// # Errors
/// [`OpSpaceError::NonFiniteState`], [`OpSpaceError::EulerSingularity`],
/// [`OpSpaceError::SingularJacobian`] (kinematic singularity), [`OpSpaceError::SingularInertia`].
pub fn operational_space<M: Model<N>, const N: usize>(
    model: &M,
    task: &Task<N>,
    q: &[f64; N],
    qd: &[f64; N],
) -> Result<OperationalSpace<N>, OpSpaceError> {
    let (ja, ja_dot_qd) = task_jacobian(model, task, q, qd)?;
    let lu = Lu::new(&ja, task.tol).ok_or(OpSpaceError::SingularJacobian)?;
    let chol_b = linalg::cholesky_checked(&linalg::mat(&model.inertia(q)), task.tol)
        .ok_or(OpSpaceError::SingularInertia)?;
    // X = B⁻¹ J_Aᵀ; Λ⁻¹ = J_A X; B_A = Λ.
    let jam = linalg::mat(&ja);
    let lambda_inv = jam * chol_b.solve(&jam.transpose());
    let ll = linalg::cholesky_checked(&lambda_inv, task.tol * task.tol)
        .ok_or(OpSpaceError::SingularJacobian)?;
    let b_a = ll.inverse();
    // Symmetrise against rounding.
    let b_a = linalg::arr2(&((b_a + b_a.transpose()) * 0.5));
    let cqd = linalg::mat_vec(&model.coriolis(q, qd), qd);
    let jt_cqd = lu.solve_transpose(&cqd);
    let ba_jd = linalg::mat_vec(&b_a, &ja_dot_qd);
    let mut c_a_xd = [0.0; N];
    for i in 0..N {
        c_a_xd[i] = jt_cqd[i] - ba_jd[i];
    }
    let g_a = lu.solve_transpose(&model.gravity(q));
    let out = OperationalSpace {
        xd: linalg::mat_vec(&ja, qd),
        ja,
        ja_dot_qd,
        b_a,
        c_a_xd,
        g_a,
        lu,
    };
    let finite = out.b_a.iter().all(linalg::all_finite)
        && linalg::all_finite(&out.c_a_xd)
        && linalg::all_finite(&out.g_a);
    if finite {
        Ok(out)
    } else {
        Err(OpSpaceError::SingularJacobian)
    }
}
