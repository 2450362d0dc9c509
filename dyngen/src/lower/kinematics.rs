//! The kinematic functions (the pose, the Jacobian, J̇ q̇, the potential energy): Horner on
//! the closed forms or the world frames composed on the graph, the cheaper kept.

use super::frames;
use super::horner::Leaves;
use super::{build, in_function, mat_of, Ingredients, SEARCH_MAX_JOINTS};
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input};
use crate::ir::{Func, Function};
use crate::poly::Poly;
use crate::robot::Robot;

/// The forward kinematics, Jacobian and potential energy: the closed forms or the graphs,
/// the cheaper function by function (the graphs only with residue angles).
pub(super) fn kinematic_functions(ing: &Ingredients<'_>) -> Result<Vec<Function>> {
    let Ingredients {
        robot,
        leaves,
        closed_forms,
        ..
    } = ing;
    let mut fs = Vec::new();
    match &closed_forms {
        Some(c) => fs.extend(kinematic_closed_forms(
            leaves,
            robot,
            &c.model.kin.ee,
            &c.model.jacobian,
            &c.model.coords,
            &c.model.potential,
        )?),
        None => {
            let graphs = kinematic_graphs(leaves, robot)?;
            // Exact angles keep these closed forms short (the PR2's U: 51 operations by Horner,
            // 88 on the graph): derive them and keep whichever is cheaper, function by
            // function. Residue angles make them long: the graphs only. Past a dozen joints
            // they grow about 2× per joint even so: the graphs only.
            if crate::model::recursive::has_residues(robot) || robot.dof() > SEARCH_MAX_JOINTS {
                fs.extend(graphs);
            } else {
                let kin = crate::model::kinematics::Kinematics::new(robot);
                let closed = kinematic_closed_forms(
                    leaves,
                    robot,
                    &kin.ee,
                    &kin.jacobian(robot),
                    &robot.coordinates(),
                    &crate::model::lagrange::potential_energy(robot, &kin),
                )?;
                for (g, mut c) in graphs.into_iter().zip(closed) {
                    let (go, co) = (g.ops().arith(), c.ops().arith());
                    fs.push(if co < go {
                        c.doc = format!(
                            "{}, by Horner on the closed form ({co} + − × ÷; on the graph it \
                             would need {go}).",
                            c.doc.trim_end_matches('.')
                        );
                        c
                    } else {
                        g
                    });
                }
            }
        }
    }
    Ok(fs)
}

pub(super) const POSE: &str = Func::ForwardKinematics.about();

pub(super) const JACOBIAN: &str = Func::Jacobian.about();

pub(super) const JDOT: &str = Func::JacobianDotQdot.about();

pub(super) const POTENTIAL: &str = Func::PotentialEnergy.about();

/// `forward_kinematics`, `jacobian`, `jacobian_dot_qdot` and `potential_energy` by Horner on
/// their closed forms (the end-effector frame `ee`, the Jacobian over the coordinates `coords`,
/// U).
pub(super) fn kinematic_closed_forms(
    leaves: &Leaves,
    robot: &Robot,
    ee: &crate::model::kinematics::Frame,
    jacobian: &[Vec<Poly>],
    coords: &[usize],
    potential: &Poly,
) -> Result<Vec<Function>> {
    let mut fs = Vec::with_capacity(4);
    let pose = ee.to_mat4();
    fs.push(build(
        leaves,
        Func::ForwardKinematics,
        &format!("{POSE}."),
        &pose.iter().flatten().collect::<Vec<_>>(),
    )?);
    fs.push(build(
        leaves,
        Func::Jacobian,
        &format!("{JACOBIAN}."),
        &mat_of(jacobian),
    )?);
    let jdot: Vec<Poly> = jacobian
        .iter()
        .map(|row| {
            row.iter()
                .zip(coords)
                .map(|(j, &l)| &robot.dt(j) * &Poly::var(robot.links[l].qd))
                .sum()
        })
        .collect();
    fs.push(build(
        leaves,
        Func::JacobianDotQdot,
        &format!("{JDOT}."),
        &jdot.iter().collect::<Vec<_>>(),
    )?);
    fs.push(build(
        leaves,
        Func::PotentialEnergy,
        &format!("{POTENTIAL}."),
        &[potential],
    )?);
    Ok(fs)
}

/// The same four functions on the expression graph, from world frames composed link by link.
pub(super) fn kinematic_graphs(leaves: &Leaves, robot: &Robot) -> Result<Vec<Function>> {
    let mut fs = Vec::with_capacity(4);
    let on_graph =
        |func: Func, doc: String, f: &dyn Fn(&mut Graph) -> Result<Vec<Id>>| -> Result<Function> {
            let mut g = Graph::sharing_negated_differences();
            let outs = f(&mut g).map_err(in_function(func.name()))?;
            // (None of them takes q̈: the forward recursion's q̈ inputs are zero.)
            let (graph, outputs) =
                g.substitute(&outs, |i| matches!(i, Input::Qdd(_)).then_some(0.0));
            Ok(Function {
                func,
                doc,
                graph,
                outputs,
            })
        };
    let composed = "composed link by link on the expression graph";
    fs.push(on_graph(
        Func::ForwardKinematics,
        format!("{POSE}, {composed}."),
        &|g| frames::pose(g, leaves, robot),
    )?);
    fs.push(on_graph(
        Func::Jacobian,
        format!("{JACOBIAN}, from the joint axes of the world frames {composed}."),
        &|g| frames::jacobian(g, leaves, robot),
    )?);
    fs.push(on_graph(
        Func::JacobianDotQdot,
        format!(
            "{JDOT}: the end effector's acceleration at q̈ = 0 without gravity, from \
             the Newton–Euler forward recursion on the expression graph."
        ),
        &|g| frames::jacobian_dot_qdot(g, leaves, robot),
    )?);
    fs.push(on_graph(
        Func::PotentialEnergy,
        format!("{POTENTIAL}, with the world frames {composed}."),
        &|g| Ok(vec![frames::potential_energy(g, leaves, robot)?]),
    )?);
    Ok(fs)
}
