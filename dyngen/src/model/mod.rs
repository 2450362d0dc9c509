//! The symbolic model of a described robot: its kinematics ([`kinematics`]), the closed-form
//! Lagrange model ([`lagrange`]) restricted to the coordinates of coupled joints
//! ([`coupling`]), the regressor and exact base parameters ([`regressor`], by the exact
//! elimination of [`linsolve`]), and the model in numbers at a state ([`numeric`], and
//! [`recursive`] for chains whose closed forms are not derived).
//!
//! This stage reads the description (`crate::robot`) and the exact core (`crate::poly`,
//! `crate::spatial`); it knows nothing of expression graphs or generated code.

pub mod coupling;
pub mod kinematics;
pub mod lagrange;
pub mod linsolve;
pub mod numeric;
pub mod recursive;
pub mod regressor;
