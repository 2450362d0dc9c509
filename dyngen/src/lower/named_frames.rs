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
use super::rnea::{
    add, body_inertials, cross, forward_from, inertial_wrench, lower_v, mv, scale, sub, u_times,
    zero, Forward, V,
};
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input};
use crate::robot::{JointAxis, JointKind, Robot};

/// The outputs per frame, in order: p (3), R row-major (9), J row-major (6 × NV), J̇ v (6).
pub fn per_frame(nv: usize) -> usize {
    12 + 6 * nv + 6
}

/// The world kinematics shared by the frames and the centroidal quantities, on one graph
/// being built (the base's inputs after the joints', see [`finish`]).
struct Tree {
    g: Graph,
    z: Id,
    floating: bool,
    base_index: u32,
    /// World ← base.
    base: GFrame,
    /// The base's linear and angular velocity (base frame), zero for a fixed base.
    bv: V,
    bw: V,
    /// World ← frame i (frame 0 the base's, i + 1 link i's).
    link_world: Vec<GFrame>,
    /// Joint axes (direction, a point) in the world.
    axes: Vec<(V, V)>,
    /// The recursion at v̇ = 0 without gravity (the free-flyer's origin accelerating by ω × v).
    fw: Forward,
}

fn tree(leaves: &Leaves, robot: &Robot) -> Result<Tree> {
    let n = robot.n();
    let floating = robot.floating.is_some();
    let base_index = n as u32;
    let mut g = Graph::new();
    let (z, one) = (g.constant(0.0), g.constant(1.0));
    let identity = GFrame {
        r: [[one, z, z], [z, one, z], [z, z, one]],
        p: [z, z, z],
    };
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
    let fw = forward_from(&mut g, leaves, robot, |g| {
        let acc = cross(g, bw, bv);
        Ok((bw, zero(g), acc))
    })?;
    Ok(Tree {
        g,
        z,
        floating,
        base_index,
        base,
        bv,
        bw,
        link_world,
        axes,
        fw,
    })
}

impl Tree {
    /// The Jacobian columns (v of the point, ω; world axes) of the point `p` (world) fixed to
    /// `body` (`None`: the base): the base's six, then the joints'.
    fn columns(&mut self, robot: &Robot, body: Option<usize>, p: V) -> Vec<[Id; 6]> {
        let (g, z) = (&mut self.g, self.z);
        let mut cols = Vec::new();
        if self.floating {
            let d = sub(g, p, self.base.p);
            for k in 0..3 {
                let e = [self.base.r[0][k], self.base.r[1][k], self.base.r[2][k]];
                cols.push([e[0], e[1], e[2], z, z, z]);
            }
            for k in 0..3 {
                let e = [self.base.r[0][k], self.base.r[1][k], self.base.r[2][k]];
                let v = cross(g, e, d);
                cols.push([v[0], v[1], v[2], e[0], e[1], e[2]]);
            }
        }
        for (j, &(zz, o)) in self.axes.iter().enumerate() {
            let moves = body.is_some_and(|i| robot.supports(j, i));
            cols.push(match robot.links[j].joint {
                _ if !moves => [z; 6],
                JointKind::Prismatic => [zz[0], zz[1], zz[2], z, z, z],
                JointKind::Revolute => {
                    let d = sub(g, p, o);
                    let v = cross(g, zz, d);
                    [v[0], v[1], v[2], zz[0], zz[1], zz[2]]
                }
            });
        }
        cols
    }

    /// A body's world frame and its (ω, ω̇, origin acceleration) at v̇ = 0, own frame.
    fn body(&mut self, body: Option<usize>) -> (GFrame, (V, V, V)) {
        match body {
            Some(i) => {
                let l = &self.fw.links[i];
                (self.link_world[i + 1], (l.w, l.wd, l.acc))
            }
            None => {
                let acc = cross(&mut self.g, self.bw, self.bv);
                (self.link_world[0], (self.bw, [self.z; 3], acc))
            }
        }
    }

    /// The graph with v̇ = 0 and, for a floating base, the inputs renumbered.
    fn finish(self, outs: &[Id]) -> (Graph, Vec<Id>) {
        let (g, outs) = self
            .g
            .substitute(outs, |i| matches!(i, Input::Qdd(_)).then_some(0.0));
        if self.floating {
            remap_floating(&g, &outs, self.base_index)
        } else {
            (g, outs)
        }
    }
}

/// The named frames' kinematics of `robot`: one graph, [`per_frame`] outputs per frame.
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub fn named_frames(leaves: &Leaves, robot: &Robot) -> Result<(Graph, Vec<Id>)> {
    let mut t = tree(leaves, robot)?;
    let mut outs = Vec::new();
    for f in &robot.frames {
        let pose = lower_frame(&mut t.g, leaves, &f.pose)?;
        let (body, (om, omd, acc)) = t.body(f.body);
        let wf = compose(&mut t.g, &body, &pose);
        outs.extend(wf.p);
        outs.extend(wf.r.iter().flatten());
        let cols = t.columns(robot, f.body, wf.p);
        for r in 0..6 {
            outs.extend(cols.iter().map(|c| c[r]));
        }
        // Drift: the body's motion at the frame's origin, world axes.
        let g = &mut t.g;
        let u = u_times(g, om, omd, pose.p);
        let a = add(g, acc, u);
        let lin = mv(g, &body.r, a);
        let ang = mv(g, &body.r, omd);
        outs.extend(lin);
        outs.extend(ang);
    }
    Ok(t.finish(&outs))
}

/// The outputs of [`centroidal`]: the centre of mass c (3), its Jacobian (3 × NV), the
/// centroidal momentum matrix A_G (6 × NV, linear rows first) and its drift Ȧ_G v (6).
pub fn centroidal_len(nv: usize) -> usize {
    3 + 3 * nv + 6 * nv + 6
}

/// The centroidal quantities of the moving bodies (the free-flyer's root body included; for
/// a fixed base, as Pinocchio, the links fixed to the world left out), world axes: c, J_c,
/// A_G (the momenta P = Σ m v_c and L_G = Σ I_c ω + m (c_i − c) × v_c of v) and Ȧ_G v (their
/// rates at v̇ = 0: Σ F_i and Σ N_i + (O_i − c) × F_i of the Newton–Euler inertial wrenches).
///
/// # Errors
/// As [`Leaves::lower`]; [`crate::Error::Generation`] for a robot without mass.
pub fn centroidal(leaves: &Leaves, robot: &Robot) -> Result<(Graph, Vec<Id>)> {
    let mut t = tree(leaves, robot)?;
    let n = robot.n();
    let nv = if t.floating { 6 + n } else { n };
    let bodies: Vec<Option<usize>> = robot
        .floating
        .as_ref()
        .map(|_| None)
        .into_iter()
        .chain((0..n).map(Some))
        .collect();
    let z = t.z;
    let (mut mass, mut moment) = (z, [z; 3]);
    let (mut p_cols, mut l_cols) = (vec![[z; 3]; nv], vec![[z; 3]; nv]);
    let (mut f_sum, mut n_sum) = ([z; 3], [z; 3]);
    for b in bodies {
        let inertial = match b {
            Some(i) => robot.links[i].inertial(),
            None => robot.floating.as_ref().expect("floating"),
        };
        let (m, h, io) = body_inertials(&mut t.g, leaves, inertial)?;
        let (frame, (om, omd, acc)) = t.body(b);
        let cols = t.columns(robot, b, frame.p);
        let g = &mut t.g;
        let rh = mv(g, &frame.r, h);
        // I_O in world axes: column i of R I_O Rᵀ is R I_O (row i of R); it is symmetric.
        let iow: [[Id; 3]; 3] = std::array::from_fn(|i| {
            let x = mv(g, &io, frame.r[i]);
            mv(g, &frame.r, x)
        });
        mass = g.add(mass, m);
        let mp = scale(g, frame.p, m);
        let s = add(g, mp, rh);
        moment = add(g, moment, s);
        for (j, c) in cols.iter().enumerate() {
            let (vo, w) = ([c[0], c[1], c[2]], [c[3], c[4], c[5]]);
            let mv0 = scale(g, vo, m);
            let wr = cross(g, w, rh);
            let pj = add(g, mv0, wr);
            let iw = mv(g, &iow, w);
            let rv = cross(g, rh, vo);
            let lo = add(g, iw, rv);
            let op = cross(g, frame.p, pj);
            let lj = add(g, lo, op);
            p_cols[j] = add(g, p_cols[j], pj);
            l_cols[j] = add(g, l_cols[j], lj);
        }
        // The inertial wrench at v̇ = 0 (own frame), then about the world origin.
        let (f, nm) = inertial_wrench(g, (m, h, &io), (om, omd, acc));
        let fw = mv(g, &frame.r, f);
        let nw = mv(g, &frame.r, nm);
        let arm = cross(g, frame.p, fw);
        f_sum = add(g, f_sum, fw);
        let s = add(g, n_sum, nw);
        n_sum = add(g, s, arm);
    }
    let g = &mut t.g;
    let one = g.constant(1.0);
    let inv = g.div(one, mass);
    let c = scale(g, moment, inv);
    let mut outs: Vec<Id> = c.to_vec();
    for r in 0..3 {
        for col in &p_cols {
            outs.push(g.mul(col[r], inv));
        }
    }
    let mut ag_ang = Vec::with_capacity(nv);
    for j in 0..nv {
        let cp = cross(g, c, p_cols[j]);
        ag_ang.push(sub(g, l_cols[j], cp));
    }
    for r in 0..3 {
        outs.extend(p_cols.iter().map(|p| p[r]));
    }
    for r in 0..3 {
        outs.extend(ag_ang.iter().map(|l| l[r]));
    }
    let cf = cross(g, c, f_sum);
    let nc = sub(g, n_sum, cf);
    outs.extend(f_sum);
    outs.extend(nc);
    if robot.links.iter().all(|l| l.mass().is_zero())
        && robot.floating.as_ref().is_none_or(|b| b.mass().is_zero())
    {
        return Err(crate::Error::generation(
            "the centre of mass of a robot without mass is undefined",
        ));
    }
    Ok(t.finish(&outs))
}
