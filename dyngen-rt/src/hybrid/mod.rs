//! Hybrid position/force control (course `hybrid-force-control.md`).
//!
//! - [`TaskGeometry`]: a checked pair T (admissible twists, m×k) and Y (constraint wrenches,
//!   m×(m−k)) with TᵀY = 0 and [T Y] invertible; [`Task`]: T(s), Y(s), Ṫ(s)ṡ, s(q) and the
//!   position-level constraint of a contact task. Ready-made: the course's [`Rail`],
//!   [`Crank`] and [`Screw`], and the demonstration tasks [`Wall`] (planar) and [`Plane`].
//! - [`TaskSpaceDynamics`]: the torque decomposition τ = Jᵀ h_int + τ₀ (§5.7), the task
//!   matrix [T  J B⁻¹ Jᵀ Y] (§5.6) and the control law (§5.8–§5.10) for given matrices.
//! - [`HybridController`]: u_s = s̈_d + K_d (ṡ_d − ṡ) + K_p (s_d − s),
//!   u_λ = λ_d + K_i ∫ (λ_d − λ) dt, with s measured from q and λ = Y⁺ h estimated from a
//!   measured wrench (§5.11), on any [`Model`](crate::Model).
//! - [`ConstrainedSimulator`]: the contact enforced with Lagrange multipliers and Baumgarte
//!   stabilisation, λ solved from the constrained equations, RK4.
//!
//! **Task space.** The course works with the full twist [v; ω] ∈ ℝ⁶ and needs J(q) (6×n) of
//! full row rank, so n ≥ 6. For an arm moving in a plane the same formulas are used in the
//! m-dimensional subspace of twists it can produce, picked by [`Task::rows`] (for the planar
//! [`Wall`]: m = 2, [v_x v_y]); every "6" of the notes becomes m.
//!
//! **Signs.** As in the course (§5.1), h = Y λ is the wrench the end effector exerts on the
//! environment: B q̈ + n = τ − Jᵀ h. Pressing on a wall with a positive λ along the wall's
//! inward normal is a positive force.
//!
//! Every fallible function returns [`HybridError`]; none panics or returns NaN.

mod control;
mod error;
mod geometry;
mod linalg;
mod sim;
mod tasks;

pub use control::{ControlOutput, Gains, HybridController, Reference, TaskSpaceDynamics};
pub use error::HybridError;
pub use geometry::{Task, TaskGeometry, ORTHOGONALITY_TOL};
pub use sim::{ConstrainedSimulator, Contact};
pub use tasks::{Crank, Frame, Plane, Rail, Screw, Wall, PLANAR_XY, SPATIAL};
