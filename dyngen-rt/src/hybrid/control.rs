//! The hybrid position/force controller of hybrid-force-control.md §5.6–§5.11.

use nalgebra::{Cholesky, Const, SMatrix, SVector};

use super::geometry::{Task, TaskGeometry};
use super::linalg::{arr, finite_arr, finite_mat, mat, spd, vec};
use super::HybridError;
use crate::Model;

/// The joint-space terms at one state, reduced to an M-dimensional task space:
/// B(q), n(q, q̇), J(q) (the M task rows of the geometric Jacobian), J̇(q)q̇, and the factored
/// B and J B⁻¹ Jᵀ the controller and the simulator share.
///
/// n(q, q̇) = C(q, q̇) q̇ + g(q), plus the model's friction F_v q̇ + F_s sgn(q̇) where the
/// description declares it (the course's hybrid notes have no friction; with it, n is
/// `dynamics.md` §25's n). It is read off the model as τ(q, q̇, 0).
#[derive(Clone, Debug)]
pub struct TaskSpaceDynamics<const N: usize, const M: usize> {
    b: Cholesky<f64, Const<N>>,
    n: SVector<f64, N>,
    j: SMatrix<f64, M, N>,
    jdot_qdot: SVector<f64, M>,
    b_inv_jt: SMatrix<f64, N, M>,
    lambda_inv: SMatrix<f64, M, M>,
    lambda_inv_chol: Cholesky<f64, Const<M>>,
}

impl<const N: usize, const M: usize> TaskSpaceDynamics<N, M> {
    /// From the matrices: `b` = B (N×N), `n` = n(q, q̇), `j` = J (M×N), `jdot_qdot` = J̇ q̇.
    ///
    /// # Errors
    /// [`HybridError::NonFinite`] for NaN/∞ entries, [`HybridError::SingularInertia`] if B is
    /// not positive definite, [`HybridError::SingularJacobian`] if J B⁻¹ Jᵀ is singular (J
    /// not of full row rank).
    pub fn from_matrices(
        b: SMatrix<f64, N, N>,
        n: SVector<f64, N>,
        j: SMatrix<f64, M, N>,
        jdot_qdot: SVector<f64, M>,
    ) -> Result<Self, HybridError> {
        finite_mat(&b, "B(q)")?;
        finite_mat(&n, "n(q, qd)")?;
        finite_mat(&j, "J(q)")?;
        finite_mat(&jdot_qdot, "Jdot(q, qd) qd")?;
        let b = spd(b).map_err(|rcond| HybridError::SingularInertia { rcond })?;
        let b_inv_jt = b.solve(&j.transpose());
        let lambda_inv = j * b_inv_jt;
        let lambda_inv_chol =
            spd(lambda_inv).map_err(|rcond| HybridError::SingularJacobian { rcond })?;
        Ok(Self {
            b,
            n,
            j,
            jdot_qdot,
            b_inv_jt,
            lambda_inv,
            lambda_inv_chol,
        })
    }

    /// From a model at (q, q̇), keeping the Jacobian rows `rows` (see
    /// [`Task::rows`]).
    ///
    /// # Errors
    /// [`HybridError::NonFinite`] for a non-finite state or model output, then as
    /// [`from_matrices`](Self::from_matrices). [`HybridError::InvalidParameter`] for a row
    /// index above 5.
    pub fn from_model<Md: Model<N> + ?Sized>(
        model: &Md,
        rows: &[usize; M],
        q: &[f64; N],
        qd: &[f64; N],
    ) -> Result<Self, HybridError> {
        finite_arr(q, "q")?;
        finite_arr(qd, "qd")?;
        if rows.iter().any(|&r| r > 5) {
            return Err(HybridError::InvalidParameter {
                what: "task rows must index the twist [v; ω] (0..=5)",
            });
        }
        let j6 = model.jacobian(q);
        let jd6 = model.jacobian_dot_qdot(q, qd);
        let n = model.inverse_dynamics(q, qd, &[0.0; N]);
        Self::from_matrices(
            mat(&model.inertia(q)),
            vec(&n),
            SMatrix::from_fn(|i, k| j6[rows[i]][k]),
            SVector::from_fn(|i, _| jd6[rows[i]]),
        )
    }

    /// J (task rows).
    pub fn jacobian(&self) -> &SMatrix<f64, M, N> {
        &self.j
    }

    /// n(q, q̇).
    pub fn n(&self) -> &SVector<f64, N> {
        &self.n
    }

    /// J̇ q̇ (task rows).
    pub fn jdot_qdot(&self) -> &SVector<f64, M> {
        &self.jdot_qdot
    }

    /// J B⁻¹ Jᵀ (M×M, symmetric positive definite).
    pub fn j_binv_jt(&self) -> &SMatrix<f64, M, M> {
        &self.lambda_inv
    }

    /// B⁻¹ x.
    pub fn b_solve(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.b.solve(x)
    }

    /// Course §5.7: τ = Jᵀ h_int + τ₀ with h_int = (J B⁻¹ Jᵀ)⁻¹ J B⁻¹ τ and
    /// τ₀ = (I − Jᵀ (J B⁻¹ Jᵀ)⁻¹ J B⁻¹) τ, the part in the null space of J B⁻¹.
    pub fn decompose(&self, tau: &SVector<f64, N>) -> (SVector<f64, M>, SVector<f64, N>) {
        let h_int = self
            .lambda_inv_chol
            .solve(&(self.b_inv_jt.transpose() * tau));
        let tau0 = tau - self.j.transpose() * h_int;
        (h_int, tau0)
    }

    /// The task matrix A = [T(s)  J B⁻¹ Jᵀ Y(s)] of course §5.6–§5.9.
    pub fn task_matrix<const K: usize, const L: usize>(
        &self,
        g: &TaskGeometry<M, K, L>,
    ) -> SMatrix<f64, M, M> {
        let my = self.lambda_inv * g.y();
        SMatrix::from_fn(|i, j| if j < K { g.t()[(i, j)] } else { my[(i, j - K)] })
    }

    /// The response of the contact to a torque (course §5.6): solves
    /// [T  J B⁻¹ Jᵀ Y] [s̈; λ] = J B⁻¹ (τ − n) + J̇ q̇ − Ṫ ṡ.
    ///
    /// Solved as in the course's direct invertibility proof (§5.9): premultiplying by Yᵀ
    /// (YᵀT = 0) gives λ = (Yᵀ J B⁻¹ Jᵀ Y)⁻¹ Yᵀ r, then s̈ = T⁺ (r − J B⁻¹ Jᵀ Y λ).
    ///
    /// # Errors
    /// [`HybridError::SingularConstraint`] if Yᵀ J B⁻¹ Jᵀ Y is singular;
    /// [`HybridError::NonFinite`].
    pub fn contact_response<const K: usize, const L: usize>(
        &self,
        g: &TaskGeometry<M, K, L>,
        t_dot_s_dot: &SVector<f64, M>,
        tau: &SVector<f64, N>,
    ) -> Result<(SVector<f64, K>, SVector<f64, L>), HybridError> {
        let r = self.b_inv_jt.transpose() * (tau - self.n) + self.jdot_qdot - t_dot_s_dot;
        let my = self.lambda_inv * g.y();
        let sys = spd(g.y().transpose() * my)
            .map_err(|rcond| HybridError::SingularConstraint { rcond })?;
        let lambda = sys.solve(&(g.y().transpose() * r));
        let s_ddot = g.t_pinv() * (r - my * lambda);
        finite_mat(&lambda, "lambda")?;
        finite_mat(&s_ddot, "sdd")?;
        Ok((s_ddot, lambda))
    }

    /// The control law of course §5.8–§5.10 for given u = [u_s; u_λ]:
    /// û = [T  J B⁻¹ Jᵀ Y] u,
    /// h_int = (J B⁻¹ Jᵀ)⁻¹ [û + J B⁻¹ n − J̇ q̇ + Ṫ ṡ],
    /// τ = Jᵀ h_int + τ₀, with τ₀ the null-space projection (§5.7) of `tau0` (zero when J is
    /// square). Returns (τ, h_int). Then the constrained dynamics give s̈ = u_s and λ = u_λ.
    pub fn torque<const K: usize, const L: usize>(
        &self,
        g: &TaskGeometry<M, K, L>,
        t_dot_s_dot: &SVector<f64, M>,
        u_s: &SVector<f64, K>,
        u_lambda: &SVector<f64, L>,
        tau0: &SVector<f64, N>,
    ) -> (SVector<f64, N>, SVector<f64, M>) {
        let u_hat = g.t() * u_s + self.lambda_inv * (g.y() * u_lambda);
        let h_int = self
            .lambda_inv_chol
            .solve(&(u_hat + self.b_inv_jt.transpose() * self.n - self.jdot_qdot + t_dot_s_dot));
        let (_, tau0) = self.decompose(tau0);
        (self.j.transpose() * h_int + tau0, h_int)
    }
}

/// Gain matrices of course §5.10: K_p, K_d (k×k) for the motion, K_i ((m−k)×(m−k)) for the
/// optional integral force term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains<const K: usize, const L: usize> {
    /// Position gain K_p.
    pub kp: SMatrix<f64, K, K>,
    /// Velocity gain K_d.
    pub kd: SMatrix<f64, K, K>,
    /// Integral force gain K_i (zero for u_λ = λ_d).
    pub ki: SMatrix<f64, L, L>,
}

impl<const K: usize, const L: usize> Gains<K, L> {
    /// Scalar multiples of the identity.
    ///
    /// # Errors
    /// [`HybridError::InvalidParameter`] unless every gain is finite and ≥ 0.
    pub fn diagonal(kp: f64, kd: f64, ki: f64) -> Result<Self, HybridError> {
        if ![kp, kd, ki].iter().all(|g| g.is_finite() && *g >= 0.0) {
            return Err(HybridError::InvalidParameter {
                what: "gains must be finite and non-negative",
            });
        }
        Ok(Self {
            kp: SMatrix::identity() * kp,
            kd: SMatrix::identity() * kd,
            ki: SMatrix::identity() * ki,
        })
    }
}

/// The desired time histories at one instant: s_d, ṡ_d, s̈_d and λ_d (course §5.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<const K: usize, const L: usize> {
    /// s_d.
    pub s: SVector<f64, K>,
    /// ṡ_d.
    pub s_dot: SVector<f64, K>,
    /// s̈_d.
    pub s_ddot: SVector<f64, K>,
    /// λ_d.
    pub lambda: SVector<f64, L>,
}

/// What the controller computed in one call (for logging).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlOutput<const N: usize, const M: usize, const K: usize, const L: usize> {
    /// The joint torque τ = Jᵀ h_int + τ₀.
    pub tau: [f64; N],
    /// s measured from q.
    pub s: SVector<f64, K>,
    /// ṡ = T⁺ J q̇.
    pub s_dot: SVector<f64, K>,
    /// λ = Y⁺ h of the measured wrench, when one was given.
    pub lambda: Option<SVector<f64, L>>,
    /// u_s.
    pub u_s: SVector<f64, K>,
    /// u_λ.
    pub u_lambda: SVector<f64, L>,
    /// h_int.
    pub h_int: SVector<f64, M>,
}

/// The hybrid position/force controller of course §5: from the measured state, the measured
/// contact wrench and the reference it computes
/// u_s = s̈_d + K_d (ṡ_d − ṡ) + K_p (s_d − s) and u_λ = λ_d + K_i ∫ (λ_d − λ) dt,
/// then τ by [`TaskSpaceDynamics::torque`]. s is measured from q through the forward
/// kinematics ([`Task::s_from_pose`]), ṡ = T⁺ J q̇, and λ = Y⁺ h from the measured wrench h.
///
/// It works on any [`Model`]: the model given to [`torque`](Self::torque) is the controller's
/// model of the robot, which need not be the simulated one.
#[derive(Clone, Debug)]
pub struct HybridController<Tk, const N: usize, const M: usize, const K: usize, const L: usize> {
    task: Tk,
    gains: Gains<K, L>,
    integral: SVector<f64, L>,
    tau0: SVector<f64, N>,
}

impl<Tk, const N: usize, const M: usize, const K: usize, const L: usize>
    HybridController<Tk, N, M, K, L>
where
    Tk: Task<M, K, L>,
{
    /// A controller for `task` with `gains`; the force integral starts at zero.
    pub fn new(task: Tk, gains: Gains<K, L>) -> Self {
        Self {
            task,
            gains,
            integral: SVector::zeros(),
            tau0: SVector::zeros(),
        }
    }

    /// The task.
    pub fn task(&self) -> &Tk {
        &self.task
    }

    /// ∫ (λ_d − λ) dt so far.
    pub fn integral(&self) -> &SVector<f64, L> {
        &self.integral
    }

    /// Resets the force integral.
    pub fn reset(&mut self) {
        self.integral = SVector::zeros();
    }

    /// Sets the torque whose null-space projection τ₀ is added (course §5.7; it changes the
    /// configuration of a redundant arm without affecting s or λ; it has no effect when J is
    /// square).
    ///
    /// # Errors
    /// [`HybridError::NonFinite`].
    pub fn set_null_space_torque(&mut self, tau0: &[f64; N]) -> Result<(), HybridError> {
        finite_arr(tau0, "tau0")?;
        self.tau0 = vec(tau0);
        Ok(())
    }

    /// One control step of length `dt` at state (q, q̇) with the wrench h measured at the end
    /// effector (the wrench it exerts on the environment, task rows, base frame), if any.
    /// Without a wrench the force integral is held.
    ///
    /// # Errors
    /// [`HybridError::InvalidTimeStep`] for `dt` ≤ 0 or non-finite;
    /// [`HybridError::NonFinite`] for a non-finite state, reference or wrench (nothing is
    /// updated then); [`HybridError::SingularInertia`], [`HybridError::SingularJacobian`], or
    /// what the task's geometry reports.
    pub fn torque<Md: Model<N> + ?Sized>(
        &mut self,
        model: &Md,
        q: &[f64; N],
        qd: &[f64; N],
        reference: &Reference<K, L>,
        wrench: Option<&SVector<f64, M>>,
        dt: f64,
    ) -> Result<ControlOutput<N, M, K, L>, HybridError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(HybridError::InvalidTimeStep { dt });
        }
        finite_mat(&reference.s, "s_d")?;
        finite_mat(&reference.s_dot, "sd_d")?;
        finite_mat(&reference.s_ddot, "sdd_d")?;
        finite_mat(&reference.lambda, "lambda_d")?;
        if let Some(h) = wrench {
            finite_mat(h, "measured wrench")?;
        }
        let dynamics = TaskSpaceDynamics::from_model(model, &self.task.rows(), q, qd)?;
        let pose = model.forward_kinematics(q);
        finite_arr(pose.as_flattened(), "forward kinematics")?;
        let s = self.task.s_from_pose(&pose);
        finite_mat(&s, "s(q)")?;
        let g = self.task.geometry(&s)?;
        let s_dot = g.s_dot(&(dynamics.jacobian() * vec(qd)));
        let t_dot_s_dot = self.task.t_dot_s_dot(&s, &s_dot);
        finite_mat(&t_dot_s_dot, "Tdot sdot")?;

        let u_s = reference.s_ddot
            + self.gains.kd * (reference.s_dot - s_dot)
            + self.gains.kp * (reference.s - s);
        let lambda = wrench.map(|h| g.lambda(h));
        let mut integral = self.integral;
        if let Some(l) = &lambda {
            integral += (reference.lambda - l) * dt;
        }
        let u_lambda = reference.lambda + self.gains.ki * integral;
        let (tau, h_int) = dynamics.torque(&g, &t_dot_s_dot, &u_s, &u_lambda, &self.tau0);
        finite_mat(&tau, "tau")?;
        self.integral = integral;
        Ok(ControlOutput {
            tau: arr(&tau),
            s,
            s_dot,
            lambda,
            u_s,
            u_lambda,
            h_int,
        })
    }
}
