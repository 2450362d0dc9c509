//! The frames named at loading ([`crate::Config::frame`]) on the expression graph, fixed or
//! floating base, in Pinocchio's LOCAL_WORLD_ALIGNED convention: each frame's placement in
//! the world, its Jacobian (6 × NV, linear rows first, world-aligned axes at the frame's
//! origin) and its drift J̇ v (the classical acceleration of its origin and the angular
//! acceleration at v̇ = 0, same axes).
//!
//! Inputs: a fixed base's as the fixed-base functions' (joint i's `Q(i)`, `Qd(i)`, trig);
//! a floating base's as [`super::floating::FloatingModel`]'s (q of NQ, v of NV).

use super::floating::{remap_floating, rotation};
use super::frames::{compose, lower_frame, world, GFrame};
use super::horner::Leaves;
use super::rnea::{add, cross, forward_from, lower_v, mv, scale, u_times, zero, V};
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input};
use crate::robot::{JointAxis, JointKind, Robot};

/// a − b.
fn sub(g: &mut Graph, a: V, b: V) -> V {
    let m1 = g.constant(-1.0);
    let nb = scale(g, b, m1);
    add(g, a, nb)
}

/// The outputs per frame, in order: p (3), R row-major (9), J row-major (6 × NV), J̇ v (6).
pub fn per_frame(nv: usize) -> usize {
    12 + 6 * nv + 6
}

/// The named frames' kinematics of `robot`: one graph, [`per_frame`] outputs per frame.
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub fn named_frames(leaves: &Leaves, robot: &Robot) -> Result<(Graph, Vec<Id>)> {
    let n = robot.n();
    let floating = robot.floating.is_some();
    let nv = if floating { 6 + n } else { n };
    let base_index = n as u32;
    let mut g = Graph::new();
    let (z, one) = (g.constant(0.0), g.constant(1.0));
    let identity = GFrame {
        r: [[one, z, z], [z, one, z], [z, z, one]],
        p: [z, z, z],
    };
    // World ← base: the free-flyer's position and unit quaternion (placeholders after the
    // joints' inputs while building), or the identity.
    let (base, bv, bw) = if floating {
        let bq = |g: &mut Graph, k: u32| g.input(Input::Q(base_index + k));
        let [x, y, zz, w] = std::array::from_fn(|k| bq(&mut g, 3 + k as u32));
        let r = rotation(&mut g, x, y, zz, w);
        let p: V = std::array::from_fn(|k| bq(&mut g, k as u32));
        let v: V = std::array::from_fn(|k| g.input(Input::Qd(base_index + k as u32)));
        let om: V = std::array::from_fn(|k| g.input(Input::Qd(base_index + 3 + k as u32)));
        (GFrame { r, p }, v, om)
    } else {
        (identity, [z; 3], [z; 3])
    };
    let w = world(&mut g, leaves, robot)?;
    let link_world: Vec<GFrame> = w.frames.iter().map(|f| compose(&mut g, &base, f)).collect();
    // Joint axes (direction, a point) in the world.
    let mut axes = Vec::with_capacity(n);
    for j in 0..n {
        let (zz, o) = match robot.links[j].axis() {
            JointAxis::Previous => {
                let f = &link_world[robot.parent_frame(j)];
                ([f.r[0][2], f.r[1][2], f.r[2][2]], f.p)
            }
            JointAxis::Own(u) => {
                let u = lower_v(&mut g, leaves, &u)?;
                let f = &link_world[j + 1];
                (mv(&mut g, &f.r, u), f.p)
            }
        };
        axes.push((zz, o));
    }
    // The drift's recursion: v̇ = 0, no gravity; the free-flyer's origin accelerates by ω × v.
    let fw = forward_from(&mut g, leaves, robot, |g| {
        let acc = cross(g, bw, bv);
        Ok((bw, zero(g), acc))
    })?;
    let mut outs = Vec::new();
    for f in &robot.frames {
        let pose = lower_frame(&mut g, leaves, &f.pose)?;
        let body = match f.body {
            Some(i) => link_world[i + 1],
            None => link_world[0],
        };
        let wf = compose(&mut g, &body, &pose);
        outs.extend(wf.p);
        outs.extend(wf.r.iter().flatten());
        // Columns: the base's six, then the joints'.
        let mut cols: Vec<[Id; 6]> = Vec::with_capacity(nv);
        if floating {
            let d = sub(&mut g, wf.p, base.p);
            for k in 0..3 {
                let e = [base.r[0][k], base.r[1][k], base.r[2][k]];
                cols.push([e[0], e[1], e[2], z, z, z]);
            }
            for k in 0..3 {
                let e = [base.r[0][k], base.r[1][k], base.r[2][k]];
                let v = cross(&mut g, e, d);
                cols.push([v[0], v[1], v[2], e[0], e[1], e[2]]);
            }
        }
        for (j, &(zz, o)) in axes.iter().enumerate() {
            let moves = f.body.is_some_and(|i| robot.supports(j, i));
            cols.push(match robot.links[j].joint {
                _ if !moves => [z; 6],
                JointKind::Prismatic => [zz[0], zz[1], zz[2], z, z, z],
                JointKind::Revolute => {
                    let d = sub(&mut g, wf.p, o);
                    let v = cross(&mut g, zz, d);
                    [v[0], v[1], v[2], zz[0], zz[1], zz[2]]
                }
            });
        }
        for r in 0..6 {
            outs.extend(cols.iter().map(|c| c[r]));
        }
        // Drift: the body's ω, ω̇ and origin acceleration (its frame), at the frame's origin.
        let (om, omd, acc, rot) = match f.body {
            Some(i) => {
                let l = &fw.links[i];
                (l.w, l.wd, l.acc, link_world[i + 1].r)
            }
            None => {
                let acc = cross(&mut g, bw, bv);
                (bw, [z; 3], acc, link_world[0].r)
            }
        };
        let u = u_times(&mut g, om, omd, pose.p);
        let a = add(&mut g, acc, u);
        let lin = mv(&mut g, &rot, a);
        let ang = mv(&mut g, &rot, omd);
        outs.extend(lin);
        outs.extend(ang);
    }
    // v̇ = 0.
    let (g, outs) = g.substitute(&outs, |i| matches!(i, Input::Qdd(_)).then_some(0.0));
    if floating {
        Ok(remap_floating(&g, &outs, base_index))
    } else {
        Ok((g, outs))
    }
}
