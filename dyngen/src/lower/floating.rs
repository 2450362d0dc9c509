//! Floating-base dynamics on the expression graph, in Pinocchio's free-flyer conventions:
//! q = [x, y, z, qx, qy, qz, qw, joint coordinates] (NQ = 7 + n), v = [base linear velocity,
//! base angular velocity, both in the base frame, joint rates] (NV = 6 + n), τ = [the wrench on
//! the base (force, moment about the base origin, base frame), joint torques].
//!
//! The Newton–Euler recursion runs as for a fixed base, but from a moving root body: the base
//! frame's ω, ω̇ and classical acceleration v̇ + ω × v − g_b, with gravity g_b = Rᵀ g0 in the
//! base frame from the unit quaternion; the links hanging from the base send it their
//! wrenches, and the base body's own is added. B(q) (columns of τ at unit accelerations, no
//! velocity or gravity), g(q), h(q, v) = C v + g and the forward dynamics (B factored leaves
//! first, the base last) follow from it. The graphs are built with the joints' inputs as for
//! a fixed base and the base's after them, then renumbered to the layout above.

use super::derivatives::Ldlt;
use super::horner::Leaves;
use super::rnea::{
    add, add_child, backward, body_inertials, cross, forward_from, inertial_wrench, lower_v, scale,
    V,
};
use crate::error::{Error, Result};
use crate::ir::graph::{Graph, Id, Input};
use crate::robot::Robot;

/// The free-flyer's functions, each a graph with its outputs (row-major for matrices).
#[derive(Clone, Debug)]
pub struct FloatingModel {
    /// NQ = 7 + n.
    pub nq: usize,
    /// NV = 6 + n.
    pub nv: usize,
    /// τ(q, v, a), NV outputs (friction included where the description has it).
    pub tau: (Graph, Vec<Id>),
    /// B(q), NV × NV.
    pub inertia: (Graph, Vec<Id>),
    /// g(q), NV.
    pub gravity: (Graph, Vec<Id>),
    /// h(q, v) = C(q, v) v + g(q) (+ friction), NV.
    pub nonlinear_effects: (Graph, Vec<Id>),
    /// a = B⁻¹(τ − h), NV, from the inputs `Tau(k)`.
    pub forward_dynamics: (Graph, Vec<Id>),
}

/// The inputs of the graphs: `Q(k)` for q (NQ), `Qd(k)`, `Qdd(k)`, `Tau(k)`, `Sgn(k)` for v,
/// a, τ and sgn v (NV), `Cos(i)`, `Sin(i)` of joint i's angle q[7 + i] (offset included).
impl FloatingModel {
    /// The free-flyer model of `robot` (which must be floating).
    ///
    /// # Errors
    /// [`Error::Request`] for a fixed-base robot; as [`Leaves::lower`] for a constant
    /// without a value.
    pub fn new(leaves: &Leaves, robot: &Robot) -> Result<FloatingModel> {
        if robot.floating.is_none() {
            return Err(Error::Request(format!(
                "`{}` has a fixed base: the free-flyer model needs a floating one",
                robot.name()
            )));
        }
        if !robot.coupled.is_empty() {
            return Err(Error::Request(format!(
                "`{}`: coupled (mimic) joints on a floating base are not supported yet; lock \
                 the followers",
                robot.name()
            )));
        }
        let n = robot.n();
        let nv = 6 + n;
        let tau_full = inverse_dynamics(leaves, robot, true, true)?;
        let tau_rigid = inverse_dynamics(leaves, robot, true, false)?;
        let motion = inverse_dynamics(leaves, robot, false, false)?;
        let fixed =
            |(g, outs): &(Graph, Vec<Id>), f: &dyn Fn(Input) -> Option<f64>| g.substitute(outs, f);
        // B's column k: τ at a = e_k without velocity or gravity.
        let mut bg = Graph::new();
        let mut b = vec![Id::UNSET; nv * nv];
        for k in 0..nv {
            let (cg, col) = fixed(&motion, &|i| match i {
                Input::Qd(_) | Input::Sgn(_) => Some(0.0),
                Input::Qdd(j) => Some(f64::from(u8::from(j as usize == k))),
                _ => None,
            });
            let ids = bg.import(&cg, &col, |g, x| g.input(x));
            for (r, id) in ids.into_iter().enumerate() {
                b[r * nv + k] = id;
            }
        }
        // Symmetric: the lower triangle's nodes, mirrored.
        for r in 0..nv {
            for c in r + 1..nv {
                b[r * nv + c] = b[c * nv + r];
            }
        }
        let gravity = fixed(&tau_rigid, &|i| match i {
            Input::Qd(_) | Input::Qdd(_) | Input::Sgn(_) => Some(0.0),
            _ => None,
        });
        let nle = fixed(&tau_full, &|i| matches!(i, Input::Qdd(_)).then_some(0.0));
        // a = B⁻¹ (τ − h).
        let mut fg = Graph::new();
        let bm: Vec<Vec<Id>> = {
            let ids = fg.import(&bg, &b, |g, x| g.input(x));
            (0..nv)
                .map(|r| ids[r * nv..(r + 1) * nv].to_vec())
                .collect()
        };
        let h = fg.import(&nle.0, &nle.1, |g, x| g.input(x));
        let rhs: Vec<Id> = h
            .into_iter()
            .enumerate()
            .map(|(k, x)| {
                let t = fg.input(Input::Tau(k as u32));
                fg.sub(t, x)
            })
            .collect();
        let a = Ldlt::factor(&mut fg, &bm, true).solve(&mut fg, &rhs);
        let (fg, a) = fg.substitute(&a, |_| None);
        let (bg, b) = bg.substitute(&b, |_| None);
        Ok(FloatingModel {
            nq: 7 + n,
            nv,
            tau: tau_full,
            inertia: (bg, b),
            gravity,
            nonlinear_effects: nle,
            forward_dynamics: (fg, a),
        })
    }
}

/// R(q) for the unit quaternion (qx, qy, qz, qw): world ← base.
pub(super) fn rotation(g: &mut Graph, x: Id, y: Id, z: Id, w: Id) -> [[Id; 3]; 3] {
    let two = g.constant(2.0);
    let one = g.constant(1.0);
    let mut p = |a: Id, b: Id| {
        let m = g.mul(a, b);
        g.mul(two, m)
    };
    let (xx, yy, zz) = (p(x, x), p(y, y), p(z, z));
    let (xy, xz, yz) = (p(x, y), p(x, z), p(y, z));
    let (wx, wy, wz) = (p(w, x), p(w, y), p(w, z));
    let d = |g: &mut Graph, a: Id, b: Id| {
        let s = g.add(a, b);
        g.sub(one, s)
    };
    let r00 = d(g, yy, zz);
    let r11 = d(g, xx, zz);
    let r22 = d(g, xx, yy);
    [
        [r00, g.sub(xy, wz), g.add(xz, wy)],
        [g.add(xy, wz), r11, g.sub(yz, wx)],
        [g.sub(xz, wy), g.add(yz, wx), r22],
    ]
}

/// τ(q, v, a) of the free-flyer (NV outputs) with `gravity` and `friction` as asked, in the
/// layout of [`FloatingModel`].
fn inverse_dynamics(
    leaves: &Leaves,
    robot: &Robot,
    gravity: bool,
    friction: bool,
) -> Result<(Graph, Vec<Id>)> {
    let n = robot.n() as u32;
    let body = robot.floating.as_ref().expect("a floating robot");
    let mut g = Graph::new();
    // While building: the joints' inputs as for a fixed base, the base's after them.
    let bq = |g: &mut Graph, k: u32| g.input(Input::Q(n + k));
    let bv = |g: &mut Graph, k: u32| g.input(Input::Qd(n + k));
    let ba = |g: &mut Graph, k: u32| g.input(Input::Qdd(n + k));
    let v: V = std::array::from_fn(|k| bv(&mut g, k as u32));
    let w: V = std::array::from_fn(|k| bv(&mut g, 3 + k as u32));
    let vd: V = std::array::from_fn(|k| ba(&mut g, k as u32));
    let wd: V = std::array::from_fn(|k| ba(&mut g, 3 + k as u32));
    let wv = cross(&mut g, w, v);
    let mut acc = add(&mut g, vd, wv);
    if gravity {
        let [x, y, z, qw] = std::array::from_fn(|k| bq(&mut g, 3 + k as u32));
        let r = rotation(&mut g, x, y, z, qw);
        let g0 = lower_v(&mut g, leaves, &robot.gravity)?;
        // g_b = Rᵀ g0.
        let gb: V = std::array::from_fn(|c| {
            let t: Vec<Id> = (0..3).map(|k| g.mul(r[k][c], g0[k])).collect();
            g.sum(t)
        });
        let m1 = g.constant(-1.0);
        let ngb = scale(&mut g, gb, m1);
        acc = add(&mut g, acc, ngb);
    }
    let fw = forward_from(&mut g, leaves, robot, |_| Ok((w, wd, acc)))?;
    let super::rnea::Backward {
        tau,
        to_parent: sent,
    } = backward(&mut g, leaves, robot, &fw, friction)?;
    // The base body's own wrench, then its children's.
    let (m, h, io) = body_inertials(&mut g, leaves, body)?;
    let mut wrench = inertial_wrench(&mut g, (m, h, &io), (w, wd, acc));
    for c in robot.children(None) {
        let sent = sent[c].expect("every link sends its wrench");
        wrench = add_child(&mut g, wrench, fw.pos[c], sent);
    }
    let (force, moment) = wrench;
    let outs: Vec<Id> = force.into_iter().chain(moment).chain(tau).collect();
    Ok(remap_floating(&g, &outs, n))
}

/// `g`'s `outs` renumbered from the building layout (joint i's inputs at i, the base's after
/// the `n` joints) to q = [base 7, joints], v = [base 6, joints].
pub(super) fn remap_floating(g: &Graph, outs: &[Id], n: u32) -> (Graph, Vec<Id>) {
    let mut out = Graph::new();
    let ids = out.import(g, outs, |o, x| {
        o.input(match x {
            Input::Q(i) if i < n => Input::Q(7 + i),
            Input::Q(i) => Input::Q(i - n),
            Input::Qd(i) if i < n => Input::Qd(6 + i),
            Input::Qd(i) => Input::Qd(i - n),
            Input::Qdd(i) if i < n => Input::Qdd(6 + i),
            Input::Qdd(i) => Input::Qdd(i - n),
            Input::Sgn(i) => Input::Sgn(6 + i),
            other => other,
        })
    });
    (out, ids)
}
