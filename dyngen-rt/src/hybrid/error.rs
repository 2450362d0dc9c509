//! The one error type of the hybrid module.

use core::fmt;

/// Everything that can go wrong in task geometry, the hybrid controller and the constrained
/// simulator. Every fallible function returns one of these instead of producing NaN or
/// panicking.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HybridError {
    /// A matrix given with run-time shape does not have the shape the types ask for.
    Shape {
        /// `"T"` or `"Y"`.
        matrix: &'static str,
        /// Expected (rows, columns).
        expected: (usize, usize),
        /// Given (rows, columns).
        found: (usize, usize),
    },
    /// The free-motion and constraint dimensions do not add up to the task-space dimension
    /// (k + (m − k) ≠ m in the type parameters).
    Dimensions {
        /// Task-space dimension m (6 for the full twist).
        m: usize,
        /// Columns of T (free-motion directions).
        k: usize,
        /// Columns of Y (constraint-wrench directions).
        l: usize,
    },
    /// TᵀY ≠ 0: the constraint wrenches would do work on an admissible twist.
    NotOrthogonal {
        /// Largest |t_iᵀ y_j| / (‖t_i‖ ‖y_j‖) found.
        max_cosine: f64,
    },
    /// [T Y] is not invertible: T or Y is rank deficient (a zero or repeated column).
    RankDeficient {
        /// `"T"` or `"Y"`.
        matrix: &'static str,
        /// Estimated reciprocal condition number of the column-normalised Gram matrix.
        rcond: f64,
    },
    /// A matrix or vector that must be finite contains NaN or ±∞.
    NonFinite {
        /// What it was (`"q"`, `"qd"`, `"tau"`, `"T"`, `"B(q)"`, …).
        what: &'static str,
    },
    /// B(q) is not (numerically) symmetric positive definite.
    SingularInertia {
        /// Estimated reciprocal condition number (0 when the factorisation failed).
        rcond: f64,
    },
    /// J(q) B⁻¹(q) Jᵀ(q) is singular: the arm is at a kinematic singularity of the task
    /// space (J not of full row rank).
    SingularJacobian {
        /// Estimated reciprocal condition number (0 when the factorisation failed).
        rcond: f64,
    },
    /// The contact constraint Yᵀ J has lost rank (the simulator cannot solve for λ).
    SingularConstraint {
        /// Estimated reciprocal condition number (0 when the factorisation failed).
        rcond: f64,
    },
    /// The time step is not a positive finite number.
    InvalidTimeStep {
        /// The step given.
        dt: f64,
    },
    /// A scalar parameter of a task or gain is out of range.
    InvalidParameter {
        /// Which parameter and what it must be.
        what: &'static str,
    },
    /// Projection of a state onto the contact manifold did not converge.
    NoConvergence {
        /// The remaining constraint violation ‖φ‖.
        residual: f64,
    },
}

impl fmt::Display for HybridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Shape {
                matrix,
                expected,
                found,
            } => write!(
                f,
                "{matrix} has shape {}×{}, expected {}×{}",
                found.0, found.1, expected.0, expected.1
            ),
            Self::Dimensions { m, k, l } => write!(
                f,
                "T has {k} and Y has {l} columns, but they must add up to the task dimension {m}"
            ),
            Self::NotOrthogonal { max_cosine } => write!(
                f,
                "TᵀY ≠ 0 (largest cosine between a column of T and one of Y: {max_cosine:e})"
            ),
            Self::RankDeficient { matrix, rcond } => write!(
                f,
                "{matrix} does not have full column rank, so [T Y] is singular (rcond {rcond:e})"
            ),
            Self::NonFinite { what } => write!(f, "{what} is not finite (NaN or infinity)"),
            Self::SingularInertia { rcond } => {
                write!(f, "B(q) is not positive definite (rcond {rcond:e})")
            }
            Self::SingularJacobian { rcond } => write!(
                f,
                "J B⁻¹ Jᵀ is singular: the configuration is singular for the task (rcond {rcond:e})"
            ),
            Self::SingularConstraint { rcond } => write!(
                f,
                "Yᵀ J B⁻¹ Jᵀ Y is singular: the contact constraint lost rank (rcond {rcond:e})"
            ),
            Self::InvalidTimeStep { dt } => {
                write!(f, "time step {dt} is not a positive finite number")
            }
            Self::InvalidParameter { what } => write!(f, "invalid parameter: {what}"),
            Self::NoConvergence { residual } => write!(
                f,
                "projection onto the contact did not converge (residual {residual:e})"
            ),
        }
    }
}

impl core::error::Error for HybridError {}
