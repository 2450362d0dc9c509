//! Model adapters: the same robot with its friction removed or replaced, and `&M` as a model.

use crate::Model;

/// Forwards every method to the referenced model.
impl<M: Model<N> + ?Sized, const N: usize> Model<N> for &M {
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        (**self).inverse_dynamics(q, qd, qdd)
    }
    fn inertia(&self, q: &[f64; N]) -> [[f64; N]; N] {
        (**self).inertia(q)
    }
    fn coriolis(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        (**self).coriolis(q, qd)
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        (**self).gravity(q)
    }
    fn friction(&self, qd: &[f64; N]) -> [f64; N] {
        (**self).friction(qd)
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        (**self).forward_dynamics(q, qd, tau)
    }
    fn forward_kinematics(&self, q: &[f64; N]) -> [[f64; 4]; 4] {
        (**self).forward_kinematics(q)
    }
    fn jacobian(&self, q: &[f64; N]) -> [[f64; N]; 6] {
        (**self).jacobian(q)
    }
    fn jacobian_dot_qdot(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; 6] {
        (**self).jacobian_dot_qdot(q, qd)
    }
    fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        (**self).kinetic_energy(q, qd)
    }
    fn potential_energy(&self, q: &[f64; N]) -> f64 {
        (**self).potential_energy(q)
    }
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> ([[f64; N]; N], [[f64; N]; N]) {
        (**self).inverse_dynamics_derivatives(q, qd, qdd)
    }
    fn inertia_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        (**self).inertia_inverse(q)
    }
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        tau: &[f64; N],
    ) -> ([[f64; N]; N], [[f64; N]; N], [[f64; N]; N]) {
        (**self).forward_dynamics_derivatives(q, qd, tau)
    }
    fn gravity_jacobian(&self, q: &[f64; N]) -> [[f64; N]; N] {
        (**self).gravity_jacobian(q)
    }
}

/// `model` with its friction replaced by F_v q̇ + F_s sgn(q̇) (diagonal, joint side).
/// [`WithFriction::none`] removes it: the conservative model of the energy tests.
///
/// The generated code folds friction into `inverse_dynamics` and `forward_dynamics`; the
/// adapter subtracts the model's own `friction(q̇)` and adds the new one, so the other
/// methods are the model's own.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct WithFriction<M, const N: usize> {
    /// The underlying model.
    pub model: M,
    /// Viscous coefficients F_v (diagonal).
    pub viscous: [f64; N],
    /// Coulomb coefficients F_s (diagonal).
    pub coulomb: [f64; N],
}

impl<M: Model<N>, const N: usize> WithFriction<M, N> {
    /// Friction F_v q̇ + F_s sgn(q̇) instead of the model's.
    pub fn new(model: M, viscous: [f64; N], coulomb: [f64; N]) -> Self {
        WithFriction {
            model,
            viscous,
            coulomb,
        }
    }

    /// No friction at all.
    pub fn none(model: M) -> Self {
        Self::new(model, [0.0; N], [0.0; N])
    }

    /// Viscous friction F_v q̇ only.
    pub fn viscous(model: M, viscous: [f64; N]) -> Self {
        Self::new(model, viscous, [0.0; N])
    }

    /// τ + (model's friction) − (this friction), the torque to hand the model's own
    /// forward dynamics.
    fn shift(&self, qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        let old = self.model.friction(qd);
        let new = self.friction(qd);
        let mut t = *tau;
        for i in 0..N {
            t[i] += old[i] - new[i];
        }
        t
    }
}

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl<M: Model<N>, const N: usize> Model<N> for WithFriction<M, N> {
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N] {
        let mut tau = self.model.inverse_dynamics(q, qd, qdd);
        let old = self.model.friction(qd);
        let new = self.friction(qd);
        for i in 0..N {
            tau[i] += new[i] - old[i];
        }
        tau
    }
    fn inertia(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.model.inertia(q)
    }
    fn coriolis(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; N] {
        self.model.coriolis(q, qd)
    }
    fn gravity(&self, q: &[f64; N]) -> [f64; N] {
        self.model.gravity(q)
    }
    fn friction(&self, qd: &[f64; N]) -> [f64; N] {
        let mut f = [0.0; N];
        for i in 0..N {
            f[i] = self.viscous[i] * qd[i] + self.coulomb[i] * sgn(qd[i]);
        }
        f
    }
    fn forward_dynamics(&self, q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
        self.model.forward_dynamics(q, qd, &self.shift(qd, tau))
    }
    fn forward_kinematics(&self, q: &[f64; N]) -> [[f64; 4]; 4] {
        self.model.forward_kinematics(q)
    }
    fn jacobian(&self, q: &[f64; N]) -> [[f64; N]; 6] {
        self.model.jacobian(q)
    }
    fn jacobian_dot_qdot(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; 6] {
        self.model.jacobian_dot_qdot(q, qd)
    }
    fn kinetic_energy(&self, q: &[f64; N], qd: &[f64; N]) -> f64 {
        self.model.kinetic_energy(q, qd)
    }
    fn potential_energy(&self, q: &[f64; N]) -> f64 {
        self.model.potential_energy(q)
    }
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> ([[f64; N]; N], [[f64; N]; N]) {
        let (dq, mut dqd) = self.model.inverse_dynamics_derivatives(q, qd, qdd);
        let old = self.model_viscous(qd);
        for i in 0..N {
            dqd[i][i] += self.viscous[i] - old[i];
        }
        (dq, dqd)
    }
    fn inertia_inverse(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.model.inertia_inverse(q)
    }
    fn gravity_jacobian(&self, q: &[f64; N]) -> [[f64; N]; N] {
        self.model.gravity_jacobian(q)
    }
}

impl<M: Model<N>, const N: usize> WithFriction<M, N> {
    /// The model's own viscous coefficients F_v, read off its diagonal friction on the side of
    /// each q̇_i's sign (f(2s) − f(s) = F_v s for s = ±1: the Coulomb term cancels).
    fn model_viscous(&self, qd: &[f64; N]) -> [f64; N] {
        let s: [f64; N] = core::array::from_fn(|i| if qd[i] < 0.0 { -1.0 } else { 1.0 });
        let (f1, f2) = (
            self.model.friction(&s),
            self.model.friction(&s.map(|x| 2.0 * x)),
        );
        core::array::from_fn(|i| (f2[i] - f1[i]) * s[i])
    }
}
