//! Contact dynamics for point contacts fixed at generation ([`crate::Config::contact`]), fixed
//! or floating base, on the expression graph: the acceleration v̇ and the contact forces λ
//! (world axes, applied to the robot at each contact point) of the KKT system
//!
//! ```text
//! [ B   J_cᵀ ] [  v̇ ]   [ τ − h ]
//! [ J_c  0   ] [ −λ ] = [  −γ   ]
//! ```
//!
//! with J_c the contacts' 3 × NV linear Jacobians (world-aligned, at each point) and γ their
//! drifts J̇_c v (the classical accelerations at v̇ = 0): B v̇ + h = τ + J_cᵀ λ and J_c v̇ + γ = 0.
//! Solved by the Schur complement on B's leaves-first factorisation: v̇₀ = B⁻¹ (τ − h),
//! X = B⁻¹ J_cᵀ, Λ = J_c X (3k × 3k, factored densely), λ = −Λ⁻¹ (J_c v̇₀ + γ), v̇ = v̇₀ + X λ.
//! Λ is singular when the contacts are redundant (two on one rigid body, or more constraints
//! than the joints can meet): the result is then not finite.

use super::derivatives::Ldlt;
use super::floating::FloatingModel;
use super::named_frames::per_frame;
use crate::ir::graph::{Graph, Id, Input};
use crate::robot::Robot;

/// (v̇, λ) of the contact dynamics: NV outputs, then 3 per contact (in the order of
/// [`Robot::contacts`]), from the inputs q, v and `Tau(k)`; `fm` is `robot`'s model and `fr`
/// its named frames (of [`super::named_frames::named_frames`]), which hold the contacts.
pub fn contact_dynamics(
    robot: &Robot,
    fm: &FloatingModel,
    fr: &(Graph, Vec<Id>),
) -> (Graph, Vec<Id>) {
    let nv = fm.nv;
    let per = per_frame(nv);
    let mut g = Graph::new();
    let bi = g.import(&fm.inertia.0, &fm.inertia.1, |g, x| g.input(x));
    let b: Vec<Vec<Id>> = (0..nv).map(|r| bi[r * nv..(r + 1) * nv].to_vec()).collect();
    let h = g.import(&fm.nonlinear_effects.0, &fm.nonlinear_effects.1, |g, x| {
        g.input(x)
    });
    let f = g.import(&fr.0, &fr.1, |g, x| g.input(x));
    // Each contact's three linear rows of J and of the drift.
    let mut jc: Vec<Vec<Id>> = Vec::new();
    let mut gamma: Vec<Id> = Vec::new();
    for &c in &robot.contacts {
        let o = &f[c * per..(c + 1) * per];
        for r in 0..3 {
            jc.push(o[12 + r * nv..12 + (r + 1) * nv].to_vec());
            gamma.push(o[12 + 6 * nv + r]);
        }
    }
    let ldlt = Ldlt::factor(&mut g, &b, true);
    let rhs: Vec<Id> = h
        .iter()
        .enumerate()
        .map(|(k, &x)| {
            let t = g.input(Input::Tau(k as u32));
            g.sub(t, x)
        })
        .collect();
    let a0 = ldlt.solve(&mut g, &rhs);
    let x: Vec<Vec<Id>> = jc.iter().map(|row| ldlt.solve(&mut g, row)).collect();
    let dot = |g: &mut Graph, a: &[Id], b: &[Id]| -> Id {
        let t: Vec<Id> = a.iter().zip(b).map(|(&p, &q)| g.mul(p, q)).collect();
        g.sum(t)
    };
    let m = jc.len();
    let mut lam = vec![vec![Id::UNSET; m]; m];
    for r in 0..m {
        for s in 0..=r {
            lam[r][s] = dot(&mut g, &jc[r], &x[s]);
        }
    }
    let rhs: Vec<Id> = (0..m)
        .map(|r| {
            let ja = dot(&mut g, &jc[r], &a0);
            let s = g.add(ja, gamma[r]);
            g.neg(s)
        })
        .collect();
    let forces = Ldlt::factor(&mut g, &lam, false).solve(&mut g, &rhs);
    let mut outs = Vec::with_capacity(nv + m);
    for i in 0..nv {
        let t: Vec<Id> = (0..m).map(|r| g.mul(x[r][i], forces[r])).collect();
        let s = g.sum(t);
        outs.push(g.add(a0[i], s));
    }
    outs.extend(forces);
    // v̇ is the unknown: the bias terms must not read it.
    g.substitute(&outs, |i| matches!(i, Input::Qdd(_)).then_some(0.0))
}
