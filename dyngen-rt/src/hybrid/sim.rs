//! A constrained-dynamics simulator: the contact of a [`Task`] enforced with Lagrange
//! multipliers and Baumgarte stabilisation.

use nalgebra::{SMatrix, SVector};

use super::control::TaskSpaceDynamics;
use super::geometry::Task;
use super::linalg::{arr, finite_arr, finite_mat, spd, vec};
use super::HybridError;
use crate::Model;

/// The contact at one state under one torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact<const N: usize, const M: usize, const K: usize, const L: usize> {
    /// q̈ of the constrained dynamics.
    pub qdd: [f64; N],
    /// λ, the Lagrange multipliers: h_ext = Y λ.
    pub lambda: SVector<f64, L>,
    /// h_ext = Y λ: the wrench the end effector exerts on the environment (task rows, base
    /// frame) — what an ideal force/torque sensor reads.
    pub wrench: SVector<f64, M>,
    /// s(q).
    pub s: SVector<f64, K>,
    /// ṡ = T⁺ J q̇.
    pub s_dot: SVector<f64, K>,
    /// φ(q), the position-level constraint violation.
    pub violation: SVector<f64, L>,
}

/// Simulates B q̈ + n = τ − Jᵀ Y λ under the contact of `task` (the environment's truth).
///
/// The contact is bilateral and frictionless: at every evaluation λ is solved from the
/// constrained equations,
/// (Yᵀ J B⁻¹ Jᵀ Y) λ = Yᵀ J B⁻¹ (τ − n) + Yᵀ (J̇ q̇ − Ṫ ṡ) + 2α φ̇ + β² φ,
/// which is the course's J q̈ + J̇ q̇ = T s̈ + Ṫ ṡ (§5.6) projected on Y, with the Baumgarte
/// terms making the constraint drift obey φ̈ + 2α φ̇ + β² φ = 0 (φ̇ = Yᵀ J q̇). Then
/// q̈ = B⁻¹ (τ − n − Jᵀ Y λ). The torque is held over a step (zero-order hold) and the state
/// advanced with classical RK4.
#[derive(Clone, Debug)]
pub struct ConstrainedSimulator<
    Md,
    Tk,
    const N: usize,
    const M: usize,
    const K: usize,
    const L: usize,
> {
    model: Md,
    task: Tk,
    alpha: f64,
    beta: f64,
    q: [f64; N],
    qd: [f64; N],
    t: f64,
}

impl<Md, Tk, const N: usize, const M: usize, const K: usize, const L: usize>
    ConstrainedSimulator<Md, Tk, N, M, K, L>
where
    Md: Model<N>,
    Tk: Task<M, K, L>,
{
    /// Default Baumgarte damping α (1/s).
    pub const DEFAULT_ALPHA: f64 = 20.0;
    /// Default Baumgarte stiffness β (1/s).
    pub const DEFAULT_BETA: f64 = 20.0;

    /// A simulator at t = 0 in state (q₀, q̇₀). The state is taken as given; call
    /// [`project`](Self::project) to put it exactly on the contact.
    ///
    /// # Errors
    /// [`HybridError::NonFinite`] for a non-finite state.
    pub fn new(model: Md, task: Tk, q0: [f64; N], qd0: [f64; N]) -> Result<Self, HybridError> {
        finite_arr(&q0, "q")?;
        finite_arr(&qd0, "qd")?;
        Ok(Self {
            model,
            task,
            alpha: Self::DEFAULT_ALPHA,
            beta: Self::DEFAULT_BETA,
            q: q0,
            qd: qd0,
            t: 0.0,
        })
    }

    /// Sets the Baumgarte parameters α, β (1/s; 0, 0 turns stabilisation off).
    ///
    /// # Errors
    /// [`HybridError::InvalidParameter`] unless both are finite and ≥ 0.
    pub fn with_baumgarte(mut self, alpha: f64, beta: f64) -> Result<Self, HybridError> {
        if !(alpha.is_finite() && beta.is_finite() && alpha >= 0.0 && beta >= 0.0) {
            return Err(HybridError::InvalidParameter {
                what: "Baumgarte alpha and beta must be finite and non-negative",
            });
        }
        self.alpha = alpha;
        self.beta = beta;
        Ok(self)
    }

    /// The simulated model.
    pub fn model(&self) -> &Md {
        &self.model
    }

    /// The environment's task.
    pub fn task(&self) -> &Tk {
        &self.task
    }

    /// q.
    pub fn q(&self) -> &[f64; N] {
        &self.q
    }

    /// q̇.
    pub fn qd(&self) -> &[f64; N] {
        &self.qd
    }

    /// Simulated time.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The constraint Jacobian G = Yᵀ J (L×N) and the violation φ at q.
    fn constraint(
        &self,
        q: &[f64; N],
    ) -> Result<(SMatrix<f64, L, N>, SVector<f64, L>), HybridError> {
        finite_arr(q, "q")?;
        let rows = self.task.rows();
        if rows.iter().any(|&r| r > 5) {
            return Err(HybridError::InvalidParameter {
                what: "task rows must index the twist [v; ω] (0..=5)",
            });
        }
        let pose = self.model.forward_kinematics(q);
        finite_arr(pose.as_flattened(), "forward kinematics")?;
        let j6 = self.model.jacobian(q);
        finite_arr(j6.as_flattened(), "J(q)")?;
        let j = SMatrix::<f64, M, N>::from_fn(|i, k| j6[rows[i]][k]);
        let s = self.task.s_from_pose(&pose);
        let g = self.task.geometry(&s)?;
        let phi = self.task.violation(&pose);
        finite_mat(&phi, "constraint violation")?;
        Ok((g.y().transpose() * j, phi))
    }

    /// Moves the state onto the contact: Gauss–Newton steps q ← q − Gᵀ (G Gᵀ)⁻¹ φ(q) with
    /// G = Yᵀ J until ‖φ‖ ≤ 1e-12, then removes the constraint-violating velocity,
    /// q̇ ← q̇ − Gᵀ (G Gᵀ)⁻¹ G q̇ (the minimum-norm corrections).
    ///
    /// # Errors
    /// [`HybridError::SingularConstraint`] if G loses rank, [`HybridError::NoConvergence`]
    /// after 50 iterations, [`HybridError::NonFinite`]. The state is unchanged on error.
    pub fn project(&mut self) -> Result<(), HybridError> {
        let mut q = vec(&self.q);
        let mut converged = false;
        let mut residual = f64::INFINITY;
        for _ in 0..50 {
            let (g, phi) = self.constraint(&arr(&q))?;
            residual = phi.norm();
            if residual <= 1e-12 {
                converged = true;
                break;
            }
            let ggt = spd(g * g.transpose())
                .map_err(|rcond| HybridError::SingularConstraint { rcond })?;
            q -= g.transpose() * ggt.solve(&phi);
        }
        if !converged {
            return Err(HybridError::NoConvergence { residual });
        }
        let (g, _) = self.constraint(&arr(&q))?;
        let ggt =
            spd(g * g.transpose()).map_err(|rcond| HybridError::SingularConstraint { rcond })?;
        let qd = vec(&self.qd);
        let qd = qd - g.transpose() * ggt.solve(&(g * qd));
        finite_mat(&qd, "qd")?;
        self.q = arr(&q);
        self.qd = arr(&qd);
        Ok(())
    }

    /// The constrained dynamics at (q, q̇) under τ.
    ///
    /// # Errors
    /// [`HybridError::NonFinite`], [`HybridError::SingularInertia`],
    /// [`HybridError::SingularJacobian`], [`HybridError::SingularConstraint`], or what the
    /// task's geometry reports.
    pub fn contact_at(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> Result<Contact<N, M, K, L>, HybridError> {
        finite_arr(tau, "tau")?;
        let d = TaskSpaceDynamics::<N, M>::from_model(&self.model, &self.task.rows(), q, qd)?;
        let pose = self.model.forward_kinematics(q);
        finite_arr(pose.as_flattened(), "forward kinematics")?;
        let s = self.task.s_from_pose(&pose);
        finite_mat(&s, "s(q)")?;
        let g = self.task.geometry(&s)?;
        let qdv = vec(qd);
        let twist = d.jacobian() * qdv;
        let s_dot = g.s_dot(&twist);
        let t_dot_s_dot = self.task.t_dot_s_dot(&s, &s_dot);
        let phi = self.task.violation(&pose);
        finite_mat(&phi, "constraint violation")?;
        let phi_dot = g.y().transpose() * twist;

        let yt = g.y().transpose();
        let free = vec(tau) - d.n();
        let sys = yt * d.j_binv_jt() * g.y();
        let sys = spd(sys).map_err(|rcond| HybridError::SingularConstraint { rcond })?;
        let rhs = yt * (d.jacobian() * d.b_solve(&free))
            + yt * (d.jdot_qdot() - t_dot_s_dot)
            + phi_dot * (2.0 * self.alpha)
            + phi * (self.beta * self.beta);
        let lambda = sys.solve(&rhs);
        let wrench = g.y() * lambda;
        let qdd = d.b_solve(&(free - d.jacobian().transpose() * wrench));
        finite_mat(&qdd, "qdd")?;
        finite_mat(&lambda, "lambda")?;
        Ok(Contact {
            qdd: arr(&qdd),
            lambda,
            wrench,
            s,
            s_dot,
            violation: phi,
        })
    }

    /// [`contact_at`](Self::contact_at) the current state.
    ///
    /// # Errors
    /// As [`contact_at`](Self::contact_at).
    pub fn contact(&self, tau: &[f64; N]) -> Result<Contact<N, M, K, L>, HybridError> {
        self.contact_at(&self.q, &self.qd, tau)
    }

    /// Advances by `dt` with τ held (RK4). Returns the contact at the start of the step (the
    /// λ and wrench that τ produces at the sampling instant).
    ///
    /// # Errors
    /// [`HybridError::InvalidTimeStep`] for `dt` ≤ 0 or non-finite, and what
    /// [`contact_at`](Self::contact_at) reports at any RK4 stage, or
    /// [`HybridError::NonFinite`] for a non-finite new state. The state is unchanged on
    /// error.
    pub fn step(&mut self, tau: &[f64; N], dt: f64) -> Result<Contact<N, M, K, L>, HybridError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(HybridError::InvalidTimeStep { dt });
        }
        let (q, qd) = (vec(&self.q), vec(&self.qd));
        let c1 = self.contact_at(&self.q, &self.qd, tau)?;
        let k1 = (qd, vec(&c1.qdd));
        let eval = |dq: &SVector<f64, N>, dqd: &SVector<f64, N>, h: f64| {
            let (qs, qds) = (q + dq * h, qd + dqd * h);
            let c = self.contact_at(&arr(&qs), &arr(&qds), tau)?;
            Ok::<_, HybridError>((qds, vec(&c.qdd)))
        };
        let k2 = eval(&k1.0, &k1.1, dt / 2.0)?;
        let k3 = eval(&k2.0, &k2.1, dt / 2.0)?;
        let k4 = eval(&k3.0, &k3.1, dt)?;
        let q_new = q + (k1.0 + (k2.0 + k3.0) * 2.0 + k4.0) * (dt / 6.0);
        let qd_new = qd + (k1.1 + (k2.1 + k3.1) * 2.0 + k4.1) * (dt / 6.0);
        finite_mat(&q_new, "q")?;
        finite_mat(&qd_new, "qd")?;
        self.q = arr(&q_new);
        self.qd = arr(&qd_new);
        self.t += dt;
        Ok(c1)
    }
}
