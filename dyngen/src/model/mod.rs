//! The symbolic model of a described robot: its kinematics ([`crate::Kinematics`]), the closed-form
//! Lagrange model ([`crate::SymbolicModel`]) restricted to the coordinates of coupled joints
//! ([`coupling`]), the regressor and exact base parameters ([`regressor`], by the exact
//! elimination of [`linsolve`]), and the model in numbers at a state ([`numeric`], and
//! [`recursive`] for chains whose closed forms are not derived).
//!
//! This stage reads the description (`crate::robot`) and the exact core (`crate::poly`,
//! `crate::spatial`); it knows nothing of expression graphs or generated code.

pub mod coupling;
pub(crate) mod kinematics;
pub(crate) mod lagrange;
pub use lagrange::inertia_matrix;
pub mod linsolve;
pub mod numeric;
pub mod recursive;
pub mod regressor;

use crate::model::regressor::{BaseParams, Regressor};
use crate::robot::Robot;

/// The regressor and the base parameters of `robot`. For a robot lowered from its graphs only
/// ([`graph_only`]) the regressor's closed forms are not derived (its `y` is empty) and the
/// base parameters come from exact elimination at random rational states
/// ([`crate::model::recursive::Recursion::dependencies`]): the same set and coefficients.
pub(crate) fn regressor_and_base(robot: &Robot) -> (Regressor, BaseParams) {
    if graph_only(robot) {
        let (r, params) = crate::model::regressor::standard_params(robot);
        let bp = crate::model::recursive::Recursion::new(robot, &params).base_params();
        let reg = Regressor {
            robot: r,
            params,
            y: Vec::new(),
        };
        return (reg, bp);
    }
    let reg = Regressor::new(robot);
    let bp = reg.base_params();
    (reg, bp)
}

/// Whether `robot` is lowered from the expression graphs alone, without deriving its closed
/// forms (B, C, g, T, τ and the regressor's columns): a robot with numeric kinematics and
/// gravity (its inertial data and friction may be free symbols) of 7 joints or more, or with
/// numeric angles kept by their residues (as [`crate::model::numeric::evaluates_recursively`] for
/// numeric robots). Their closed forms grow with every joint while
/// the graphs grow as n² at most: on the PR2, TIAGo, iCub and Bravo chains the generator had
/// already chosen the graphs for B, g, C, T, τ and the regressors (same operation counts), and
/// deriving the closed forms was nearly all of the lowering's time. Its base parameters come
/// from the exact numeric recursion; the kinematic functions see `kinematic_graphs`.
pub fn graph_only(robot: &Robot) -> bool {
    // Free inertial symbols (a payload mass, an unknown tensor) do not change the base
    // parameters, which the numeric geometry fixes: the graphs take them as `Params` fields.
    crate::model::recursive::geometry_is_numeric(robot)
        && robot.coupled.is_empty()
        && (robot.n() >= 7 || crate::model::recursive::has_residues(robot))
}
