//! End-effector kinematics on the expression graph: the world frames composed link by link
//! (O(n) products, where the expanded closed forms of a long chain grow with every joint), and
//! from them the pose, the geometric Jacobian, J̇ q̇ and the potential energy. Used for the
//! robots lowered from their graphs only.

use super::horner::Leaves;
use super::rnea::{add, cross, forward, link_inertials, lower_v, mv, scale, u_times, M, V};
use crate::error::Result;
use crate::ir::graph::{Graph, Id};
use crate::model::kinematics::{dh_transform, Frame};
use crate::robot::{JointAxis, JointKind, Robot};

/// A frame on the graph: rotation and origin (of the frame in the one it is expressed in).
#[derive(Clone, Copy)]
pub(super) struct GFrame {
    pub(super) r: M,
    pub(super) p: V,
}

pub(super) fn lower_frame(g: &mut Graph, leaves: &Leaves, f: &Frame) -> Result<GFrame> {
    let mut r = [[Id::UNSET; 3]; 3];
    for (row, prow) in r.iter_mut().zip(&f.r) {
        for (x, p) in row.iter_mut().zip(prow) {
            *x = leaves.lower(g, p)?;
        }
    }
    Ok(GFrame {
        r,
        p: lower_v(g, leaves, &f.p)?,
    })
}

/// `a ∘ b`.
pub(super) fn compose(g: &mut Graph, a: &GFrame, b: &GFrame) -> GFrame {
    let col = |m: &M, k: usize| [m[0][k], m[1][k], m[2][k]];
    let mut r = [[Id::UNSET; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().enumerate() {
            *x = super::rnea::dot(g, a.r[i], col(&b.r, k));
        }
    }
    let ap = mv(g, &a.r, b.p);
    GFrame {
        r,
        p: add(g, a.p, ap),
    }
}

/// World ← frame i for i = 0..=n (frame 0 is the base), and world ← end effector.
pub(super) struct World {
    pub(super) frames: Vec<GFrame>,
    ee: GFrame,
}

pub(super) fn world(g: &mut Graph, leaves: &Leaves, robot: &Robot) -> Result<World> {
    let base = match &robot.base {
        Some(b) => Frame::from_mat4(b),
        None => Frame::identity(),
    };
    let mut frames = vec![lower_frame(g, leaves, &base)?];
    for i in 0..robot.n() {
        let a = lower_frame(g, leaves, &dh_transform(robot, i))?;
        let next = compose(g, &frames[robot.parent_frame(i)], &a);
        frames.push(next);
    }
    let last = frames[robot.n()];
    let ee = match &robot.tool {
        Some(t) => {
            let t = lower_frame(g, leaves, &Frame::from_mat4(t))?;
            compose(g, &last, &t)
        }
        None => last,
    };
    Ok(World { frames, ee })
}

/// The end-effector pose, a 4×4 homogeneous transform row by row.
pub(super) fn pose(g: &mut Graph, leaves: &Leaves, robot: &Robot) -> Result<Vec<Id>> {
    let ee = world(g, leaves, robot)?.ee;
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    let mut out = Vec::with_capacity(16);
    for r in 0..3 {
        out.extend(ee.r[r]);
        out.push(ee.p[r]);
    }
    out.extend([zero, zero, zero, one]);
    Ok(out)
}

/// The geometric Jacobian of the end effector (rows v then ω, world frame), row by row: column
/// j is (z_j × (p_e − o_j), z_j) for a revolute joint and (z_j, 0) for a prismatic one, with
/// the axis z_j through o_j as [`crate::model::kinematics::Kinematics`] places it.
pub(super) fn jacobian(g: &mut Graph, leaves: &Leaves, robot: &Robot) -> Result<Vec<Id>> {
    let n = robot.n();
    let w = world(g, leaves, robot)?;
    let zero = g.constant(0.0);
    let mut cols: Vec<[Id; 6]> = Vec::with_capacity(n);
    for j in 0..n {
        let l = &robot.links[j];
        let (z, o) = match l.axis() {
            JointAxis::Previous => {
                let f = &w.frames[robot.parent_frame(j)];
                ([f.r[0][2], f.r[1][2], f.r[2][2]], f.p)
            }
            JointAxis::Own(u) => {
                let u = lower_v(g, leaves, &u)?;
                let f = &w.frames[j + 1];
                (mv(g, &f.r, u), f.p)
            }
        };
        cols.push(match l.joint {
            // A joint the end effector does not hang from does not move it.
            _ if !robot.supports(j, n - 1) => [zero; 6],
            JointKind::Prismatic => [z[0], z[1], z[2], zero, zero, zero],
            JointKind::Revolute => {
                let m1 = g.constant(-1.0);
                let neg_o = scale(g, o, m1);
                let d = add(g, w.ee.p, neg_o);
                let v = cross(g, z, d);
                [v[0], v[1], v[2], z[0], z[1], z[2]]
            }
        });
    }
    Ok((0..6)
        .flat_map(|r| cols.iter().map(move |c| c[r]))
        .collect())
}

/// J̇(q, q̇) q̇: the end effector's linear and angular acceleration at q̈ = 0 without gravity,
/// from the Newton–Euler forward recursion, in the world frame. The recursion reads the q̈
/// inputs: the caller sets them to zero.
pub(super) fn jacobian_dot_qdot(g: &mut Graph, leaves: &Leaves, robot: &Robot) -> Result<Vec<Id>> {
    let n = robot.n();
    let w = world(g, leaves, robot)?;
    let fwd = forward(g, leaves, robot, false)?;
    let rn = w.frames[n].r;
    let (acc, wd) = match fwd.links.last() {
        None => {
            let z = g.constant(0.0);
            ([z; 3], [z; 3])
        }
        Some(last) => {
            // The tool origin t (frame n): p̈_e = p̈_n + ω̇ × t + ω × (ω × t).
            let acc = match &robot.tool {
                Some(t) => {
                    let t = lower_v(g, leaves, &Frame::from_mat4(t).p)?;
                    let u = u_times(g, last.w, last.wd, t);
                    add(g, last.acc, u)
                }
                None => last.acc,
            };
            (acc, last.wd)
        }
    };
    let a = mv(g, &rn, acc);
    let al = mv(g, &rn, wd);
    Ok(a.into_iter().chain(al).collect())
}

/// The potential energy U = −Σ g0ᵀ (m_i p_i + R_i m_i r_i), world frames on the graph.
pub(super) fn potential_energy(g: &mut Graph, leaves: &Leaves, robot: &Robot) -> Result<Id> {
    let w = world(g, leaves, robot)?;
    let g0 = lower_v(g, leaves, &robot.gravity)?;
    let mut terms = Vec::with_capacity(robot.n());
    for (i, l) in robot.links.iter().enumerate() {
        let f = &w.frames[i + 1];
        let (m, h, _) = link_inertials(g, leaves, l)?;
        let mp = scale(g, f.p, m);
        let rh = mv(g, &f.r, h);
        let s = add(g, mp, rh);
        let d = super::rnea::dot(g, g0, s);
        terms.push(d);
    }
    let u = g.sum(terms);
    Ok(g.neg(u))
}
