//! The forward dynamics q̈ = B⁻¹(τ − n) by an unrolled LDLᵀ factorisation of B in the graph.

use super::horner::Leaves;
use super::{crba, derivatives, horner, linear, rnea};
use super::{in_function, HORNER_MAX_TERMS};
use crate::error::{Error, Result};
use crate::ir::graph::{Graph, Id, Input};
use crate::ir::{Func, Function};
use crate::model::lagrange::SymbolicModel;
use crate::poly::Poly;
use crate::robot::Robot;

/// q̈ = B⁻¹(τ − n) by an unrolled LDLᵀ factorisation of B in the graph.
pub(super) fn forward_dynamics(
    leaves: &Leaves,
    robot: &Robot,
    model: Option<&SymbolicModel>,
) -> Result<Function> {
    let mut best: Option<Function> = None;
    // Without closed forms, or with a closed-form B too long for Horner (see
    // `too_long_for_horner`), B comes from the composite-rigid-body graph and n(q, q̇) from
    // Newton–Euler.
    let coupled = !robot.coupled.is_empty();
    let closed = model.filter(|model| {
        if coupled {
            // The reduced closed forms are the only route (the graphs run over every link).
            return true;
        }
        let terms: usize = (0..robot.n())
            .flat_map(|i| (0..=i).map(move |j| (i, j)))
            .map(|(i, j)| model.b[i][j].len())
            .sum();
        terms <= HORNER_MAX_TERMS
    });
    let options: Vec<(Option<(&SymbolicModel, horner::Strategy)>, bool)> =
        if let Some(model) = closed {
            horner::Strategy::ALL
                .into_iter()
                .flat_map(|s| [(Some((model, s)), false), (Some((model, s)), true)])
                .filter(|(_, ne)| !(coupled && *ne))
                .collect()
        } else {
            vec![(None, true)]
        };
    for (s, ne) in options {
        let f = forward_dynamics_with(leaves, robot, s, ne)?;
        if best
            .as_ref()
            .is_none_or(|b| f.ops().arith() < b.ops().arith())
        {
            best = Some(f);
        }
    }
    best.ok_or_else(|| Error::Internal("no lowering strategy".to_string()))
}

pub(super) fn forward_dynamics_with(
    leaves: &Leaves,
    robot: &Robot,
    closed: Option<(&SymbolicModel, horner::Strategy)>,
    newton_euler_bias: bool,
) -> Result<Function> {
    let n = robot.dof();
    let mut g = Graph::new();
    let mut b = vec![vec![Id::UNSET; n]; n];
    // B by Horner on its closed form with `strategy`, or (`None`) by the composite-rigid-body
    // algorithm on the graph.
    match closed {
        Some((model, strategy)) => {
            let lower_tri: Vec<&Poly> = (0..n)
                .flat_map(|i| (0..=i).map(move |j| (i, j)))
                .map(|(i, j)| &model.b[i][j])
                .collect();
            let ids = leaves.lower_all(&mut g, &lower_tri, strategy)?;
            let mut it = ids.into_iter();
            for i in 0..n {
                for j in 0..=i {
                    b[i][j] = it.next().expect("one id per entry of the lower triangle");
                }
            }
        }
        None => {
            let ids = crba::composite_rigid_body(&mut g, leaves, robot)
                .map_err(in_function("forward_dynamics"))?;
            for i in 0..n {
                for j in 0..=i {
                    b[i][j] = ids[i * n + j];
                }
            }
        }
    }
    // n(q, q̇) = C q̇ + g + friction: from the closed forms or from Newton–Euler with q̈ = 0.
    let nids = match closed {
        Some((model, strategy)) if !newton_euler_bias => {
            let nv = model.n_vector(robot);
            leaves.lower_all(&mut g, &nv.iter().collect::<Vec<_>>(), strategy)?
        }
        _ => rnea::newton_euler(&mut g, &leaves.without_qdd(), robot, rnea::Terms::ALL)
            .map_err(in_function("forward_dynamics"))?,
    };
    let mut rhs = Vec::with_capacity(n);
    for (i, x) in nids.into_iter().enumerate() {
        let t = g.input(Input::Tau(i as u32));
        rhs.push(g.sub(t, x));
    }
    let out = derivatives::Ldlt::factor(&mut g, &b, !robot.is_chain()).solve(&mut g, &rhs);
    // q̈ is the unknown: it must not be read (Newton–Euler's bias pass may have q̈ terms that
    // the leaves did not zero, e.g. rotor inertias).
    let (g, out) = g.substitute(&out, |i| matches!(i, Input::Qdd(_)).then_some(0.0));
    let (g, out) = linear::share_linear_forms(&g, &out);
    Ok(Function {
        func: Func::ForwardDynamics,
        doc: Func::ForwardDynamics.about().to_string(),
        graph: g,
        outputs: out,
    })
}
