//! The one list of generated functions: name, arguments, result shape, what it computes, and
//! whether `dyngen_rt::Model<N>` has it. The lowering builds each [`Function`](super::Function)
//! for a [`Func`], the emitter names and types it from here, the runtime trait implementation
//! and the `simulate` interpreter take their methods from [`Func::MODEL`], and
//! [`Lowered::get`](super::Lowered::get) finds it. Adding a function is one entry here (and its
//! lowering).

use super::{Arg, Dim, Shape};
use Arg::{Pi, Qd, Qdd, Tau, Q};

/// A generated function.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// τ = B q̈ + C q̇ + g + friction.
    InverseDynamics,
    /// B(q).
    Inertia,
    /// C(q, q̇).
    Coriolis,
    /// g(q).
    Gravity,
    /// F_v q̇ + F_s sgn(q̇).
    Friction,
    /// q̈ = B⁻¹ (τ − C q̇ − g − friction).
    ForwardDynamics,
    /// The end-effector pose.
    ForwardKinematics,
    /// The geometric Jacobian.
    Jacobian,
    /// J̇ q̇.
    JacobianDotQdot,
    /// T(q, q̇).
    KineticEnergy,
    /// U(q).
    PotentialEnergy,
    /// (∂τ/∂q, ∂τ/∂q̇).
    InverseDynamicsDerivatives,
    /// B(q)⁻¹.
    InertiaInverse,
    /// (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ = B⁻¹).
    ForwardDynamicsDerivatives,
    /// ∂g/∂q.
    GravityJacobian,
    /// Y(q, q̇, q̈).
    Regressor,
    /// Y_b(q, q̇, q̈).
    BaseRegressor,
    /// π_b = K π.
    BaseParameters,
    /// π from the description (the `PI` constant or `Params::pi`).
    StandardParameters,
    /// π_b from the description (the `PIB` constant or `Params::pib`).
    BaseParameterValues,
    /// h(q, q̇) = C q̇ + g + friction.
    NonlinearEffects,
}

impl Func {
    /// Every generated function (the `dyngen_rt::Model<N>` methods first, in the trait's order).
    pub const ALL: [Func; 21] = [
        Func::InverseDynamics,
        Func::Inertia,
        Func::Coriolis,
        Func::Gravity,
        Func::Friction,
        Func::ForwardDynamics,
        Func::ForwardKinematics,
        Func::Jacobian,
        Func::JacobianDotQdot,
        Func::KineticEnergy,
        Func::PotentialEnergy,
        Func::InverseDynamicsDerivatives,
        Func::InertiaInverse,
        Func::ForwardDynamicsDerivatives,
        Func::GravityJacobian,
        Func::Regressor,
        Func::BaseRegressor,
        Func::BaseParameters,
        Func::StandardParameters,
        Func::BaseParameterValues,
        Func::NonlinearEffects,
    ];

    /// The methods of `dyngen_rt::Model<N>`, in the trait's order: the first fifteen of
    /// [`Func::ALL`].
    pub const MODEL: &'static [Func] = Func::ALL.split_at(15).0;

    /// The Rust name of the generated function (and of the trait method).
    pub const fn name(self) -> &'static str {
        match self {
            Func::InverseDynamics => "inverse_dynamics",
            Func::Inertia => "inertia",
            Func::Coriolis => "coriolis",
            Func::Gravity => "gravity",
            Func::Friction => "friction",
            Func::ForwardDynamics => "forward_dynamics",
            Func::ForwardKinematics => "forward_kinematics",
            Func::Jacobian => "jacobian",
            Func::JacobianDotQdot => "jacobian_dot_qdot",
            Func::KineticEnergy => "kinetic_energy",
            Func::PotentialEnergy => "potential_energy",
            Func::InverseDynamicsDerivatives => "inverse_dynamics_derivatives",
            Func::InertiaInverse => "inertia_inverse",
            Func::ForwardDynamicsDerivatives => "forward_dynamics_derivatives",
            Func::GravityJacobian => "gravity_jacobian",
            Func::Regressor => "regressor",
            Func::BaseRegressor => "base_regressor",
            Func::BaseParameters => "base_parameters",
            Func::StandardParameters => "standard_parameters",
            Func::BaseParameterValues => "base_parameter_values",
            Func::NonlinearEffects => "nonlinear_effects",
        }
    }

    /// The arguments, in order (besides `p: &Params`).
    pub const fn args(self) -> &'static [Arg] {
        match self {
            Func::InverseDynamics
            | Func::Regressor
            | Func::BaseRegressor
            | Func::InverseDynamicsDerivatives => &[Q, Qd, Qdd],
            Func::Inertia
            | Func::InertiaInverse
            | Func::GravityJacobian
            | Func::Gravity
            | Func::ForwardKinematics
            | Func::Jacobian
            | Func::PotentialEnergy => &[Q],
            Func::Coriolis
            | Func::JacobianDotQdot
            | Func::KineticEnergy
            | Func::NonlinearEffects => &[Q, Qd],
            Func::Friction => &[Qd],
            Func::ForwardDynamics | Func::ForwardDynamicsDerivatives => &[Q, Qd, Tau],
            Func::BaseParameters => &[Pi],
            Func::StandardParameters | Func::BaseParameterValues => &[],
        }
    }

    /// The shape of the result.
    pub const fn shape(self) -> Shape {
        match self {
            Func::InverseDynamics
            | Func::Gravity
            | Func::Friction
            | Func::ForwardDynamics
            | Func::NonlinearEffects => Shape::Vector(Dim::N),
            Func::Inertia | Func::Coriolis | Func::InertiaInverse | Func::GravityJacobian => {
                Shape::Matrix(Dim::N, Dim::N)
            }
            Func::InverseDynamicsDerivatives => Shape::Matrices(2, Dim::N, Dim::N),
            Func::ForwardDynamicsDerivatives => Shape::Matrices(3, Dim::N, Dim::N),
            Func::ForwardKinematics => Shape::Matrix(Dim::Lit(4), Dim::Lit(4)),
            Func::Jacobian => Shape::Matrix(Dim::Lit(6), Dim::N),
            Func::JacobianDotQdot => Shape::Vector(Dim::Lit(6)),
            Func::KineticEnergy | Func::PotentialEnergy => Shape::Scalar,
            Func::Regressor => Shape::Matrix(Dim::N, Dim::P),
            Func::BaseRegressor => Shape::Matrix(Dim::N, Dim::Pb),
            Func::BaseParameters | Func::BaseParameterValues => Shape::Vector(Dim::Pb),
            Func::StandardParameters => Shape::Vector(Dim::P),
        }
    }

    /// What it computes: the first sentence of its doc comment, which the lowering completes
    /// with how it was computed and at what cost.
    pub const fn about(self) -> &'static str {
        match self {
            Func::InverseDynamics => {
                "Inverse dynamics τ = B(q) q̈ + C(q, q̇) q̇ + g(q) + friction"
            }
            Func::Inertia => "The joint-space inertia matrix B(q)",
            Func::Coriolis => {
                "The Coriolis/centrifugal matrix C(q, q̇) in Christoffel form (c_ij = Σ_k c_ijk q̇_k)"
            }
            Func::Gravity => "The gravity torques g(q)",
            Func::Friction => {
                "The friction torques F_v q̇ + F_s sgn(q̇) (zero where the description declares none)."
            }
            Func::ForwardDynamics => {
                "Forward dynamics q̈ = B(q)⁻¹ (τ − C(q, q̇) q̇ − g(q) − friction), by an unrolled \
                 LDLᵀ factorisation of B (no allocation, no pivoting: B is positive definite); n from the \
                 closed forms or from Newton–Euler with q̈ = 0, whichever needs fewer operations."
            }
            Func::ForwardKinematics => {
                "The end-effector pose (4×4 homogeneous transform, base and tool included)"
            }
            Func::Jacobian => {
                "The geometric Jacobian of the end effector (6×N, rows v then ω, world frame)"
            }
            Func::JacobianDotQdot => {
                "J̇(q, q̇) q̇, the velocity-product term of the end-effector acceleration"
            }
            Func::KineticEnergy => "The kinetic energy T = ½ q̇ᵀ B(q) q̇",
            Func::PotentialEnergy => "The potential energy U(q) = −Σ m_i g0ᵀ p_{l_i}",
            Func::InverseDynamicsDerivatives => {
                "The derivatives (∂τ/∂q, ∂τ/∂q̇) of the inverse dynamics, `d[i][j] = ∂τ_i/∂x_j` \
                 (∂τ/∂q̈ = B is `inertia`); friction included: F_v in ∂τ/∂q̇, and sgn(q̇) taken as \
                 constant (its derivative is zero away from q̇_j = 0)"
            }
            Func::InertiaInverse => "The inverse B(q)⁻¹ of the inertia matrix",
            Func::ForwardDynamicsDerivatives => {
                "The derivatives (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ = B⁻¹) of the forward dynamics, \
                 `d[i][j] = ∂q̈_i/∂x_j`, with ∂q̈/∂x = −B⁻¹ ∂τ/∂x at q̈ = FD(q, q̇, τ) (sgn(q̇) taken \
                 as constant)"
            }
            Func::GravityJacobian => "The gravity Jacobian ∂g/∂q, `d[i][j] = ∂g_i/∂q_j`",
            Func::Regressor => {
                "The regressor Y(q, q̇, q̈) with τ = Y π (standard parameters, order of `PI`)"
            }
            Func::BaseRegressor => {
                "The base regressor Y_b(q, q̇, q̈) with τ = Y_b π_b (base parameters, order of `PIB`)"
            }
            Func::BaseParameters => {
                "The base parameters π_b = K π of standard parameters π (order of `PI`)."
            }
            Func::StandardParameters => "The standard parameters π from the description.",
            Func::BaseParameterValues => "The base parameters π_b from the description.",
            Func::NonlinearEffects => {
                "The nonlinear effects h(q, q̇) = C(q, q̇) q̇ + g(q) + friction: τ at q̈ = 0"
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names are distinct; the trait's methods are generated functions that take `q` or `qd`
    /// and return joint- or task-space quantities (not parameter vectors).
    #[test]
    fn the_table_is_consistent() {
        let mut names: Vec<&str> = Func::ALL.iter().map(|f| f.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Func::ALL.len());
        for f in Func::MODEL {
            assert!(
                f.args().iter().any(|a| matches!(a, Arg::Q | Arg::Qd)),
                "{f:?}"
            );
            assert!(!matches!(
                f.shape(),
                Shape::Vector(Dim::P | Dim::Pb) | Shape::Matrix(_, Dim::P | Dim::Pb)
            ));
        }
        // `q` comes first wherever it is taken: the `_with` variants replace it by the trig
        // table in front.
        for f in Func::ALL {
            if let Some(i) = f.args().iter().position(|a| *a == Arg::Q) {
                assert_eq!(i, 0, "{f:?}");
            }
        }
    }
}
