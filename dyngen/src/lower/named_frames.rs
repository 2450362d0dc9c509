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
use super::reduce::{restricted, Reduce};
use super::rnea::{
    add, body_inertials, cross, dot, forward_from, inertial_wrench, lower_v, mv, scale, sub,
    u_times, zero, Forward, V,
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
    if let Some((red, free, fl)) = Reduce::with_leaves(robot)? {
        let full = named_frames(&fl, &free)?;
        let nvf = red.nv_free();
        return Ok(restricted(&red, &full, |red, g, o| {
            let mut out = Vec::new();
            for x in o.chunks(per_frame(nvf)) {
                out.extend_from_slice(&x[..12]);
                out.extend(red.columns(g, &x[12..12 + 6 * nvf]));
                out.extend_from_slice(&x[12 + 6 * nvf..]);
            }
            out
        }));
    }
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
    if let Some((red, free, fl)) = Reduce::with_leaves(robot)? {
        let full = centroidal(&fl, &free)?;
        let nvf = red.nv_free();
        return Ok(restricted(&red, &full, |red, g, o| {
            let mut out = o[..3].to_vec();
            out.extend(red.columns(g, &o[3..3 + 3 * nvf]));
            out.extend(red.columns(g, &o[3 + 3 * nvf..3 + 9 * nvf]));
            out.extend_from_slice(&o[3 + 9 * nvf..]);
            out
        }));
    }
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
        let cols = if t.floating {
            Vec::new()
        } else {
            t.columns(robot, b, frame.p)
        };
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
        // (A floating base's momentum columns are B's base rows, below.)
        for (j, c) in cols.iter().enumerate().filter(|_| !t.floating) {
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
    if t.floating {
        (mass, moment, p_cols, l_cols) = base_rows(&mut t, leaves, robot)?;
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

/// A free-flyer's mass, first moment about the world origin and momentum columns (P and L
/// about the world origin, world axes) from the base rows of B (the composite-rigid-body
/// algorithm's): the whole robot's momentum is B's first six rows times v in the base frame.
type Momenta = (Id, V, Vec<V>, Vec<V>);
fn base_rows(t: &mut Tree, leaves: &Leaves, robot: &Robot) -> Result<Momenta> {
    let nv = 6 + robot.n();
    let b = super::crba::composite_rigid_body(&mut t.g, leaves, robot)?;
    let g = &mut t.g;
    let base = t.base;
    let m = b[0];
    // [h]× = B's rows 3..6, columns 0..3.
    let h = [b[5 * nv + 1], b[3 * nv + 2], b[4 * nv]];
    let hw = mv(g, &base.r, h);
    let mp = scale(g, base.p, m);
    let moment = add(g, hw, mp);
    let (mut p_cols, mut l_cols) = (Vec::with_capacity(nv), Vec::with_capacity(nv));
    for j in 0..nv {
        let pb = [b[j], b[nv + j], b[2 * nv + j]];
        let lb = [b[3 * nv + j], b[4 * nv + j], b[5 * nv + j]];
        let pw = mv(g, &base.r, pb);
        // L about the world origin: R L_O + p × R P.
        let lw = mv(g, &base.r, lb);
        let arm = cross(g, base.p, pw);
        p_cols.push(pw);
        l_cols.push(add(g, lw, arm));
    }
    Ok((m, moment, p_cols, l_cols))
}

/// A spatial motion or force (linear part, angular part), world axes at the world origin.
type Sv = (V, V);

/// m × n for motions: (ω × v₂ + v × ω₂, ω × ω₂).
fn motion_cross(g: &mut Graph, (v, w): Sv, (v2, w2): Sv) -> Sv {
    let a = cross(g, w, v2);
    let b = cross(g, v, w2);
    (add(g, a, b), cross(g, w, w2))
}

/// m ×* f for a motion and a force: (ω × f, v × f + ω × n).
fn force_cross(g: &mut Graph, (v, w): Sv, (f, n): Sv) -> Sv {
    let a = cross(g, v, f);
    let b = cross(g, w, n);
    (cross(g, w, f), add(g, a, b))
}

/// A body's spatial inertia at the world origin, world axes: its mass, its origin p, its
/// first moment R h and its inertia R I_O Rᵀ about its origin.
struct WorldInertia {
    m: Id,
    p: V,
    h: V,
    io: [[Id; 3]; 3],
}

impl WorldInertia {
    /// The momentum (P, L about the world origin) of the body moving with `m`.
    fn apply(&self, g: &mut Graph, (v, w): Sv) -> Sv {
        let wp = cross(g, w, self.p);
        let vo = add(g, v, wp);
        let mv0 = scale(g, vo, self.m);
        let wh = cross(g, w, self.h);
        let p = add(g, mv0, wh);
        let iw = mv(g, &self.io, w);
        let hv = cross(g, self.h, vo);
        let lo = add(g, iw, hv);
        let pp = cross(g, self.p, p);
        (p, add(g, lo, pp))
    }
}

/// Pinocchio's Coriolis matrix (computeCoriolisMatrix), NV × NV row-major: C = Σ_k J_kᵀ
/// (I_k J̇_k + B_k J_k) over the bodies k, with J_k's columns the motion axes S_j of the joints
/// that move body k (world axes at the world origin; the free-flyer's six first), J̇_k's
/// columns v_j × S_j (v_j the velocity of the body joint j moves) and B_k = ½ (v_k ×* I_k −
/// I_k v_k × + (·) ×* (I_k v_k)). It satisfies C v = h − g and Ḃ − 2C skew-symmetric.
///
/// # Errors
/// As [`Leaves::lower`].
pub fn coriolis(leaves: &Leaves, robot: &Robot) -> Result<(Graph, Vec<Id>)> {
    if let Some((red, free, fl)) = Reduce::with_leaves(robot)? {
        let full = coriolis(&fl, &free)?;
        return Ok(restricted(&red, &full, Reduce::matrix));
    }
    let mut t = tree(leaves, robot)?;
    let n = robot.n();
    let fb = if t.floating { 6 } else { 0 };
    let nv = fb + n;
    let z = t.z;
    let origin = [z; 3];
    // The velocity input of column c (building layout: the base's after the joints').
    let speed = |g: &mut Graph, c: usize| {
        let k = if c < fb { n + c } else { c - fb };
        g.input(Input::Qd(k as u32))
    };
    // Each joint's (and the free-flyer's) motion axes, from the body it moves.
    let mut axes: Vec<Sv> = vec![([z; 3], [z; 3]); nv];
    let mut moved_by: Vec<Vec<usize>> = Vec::new();
    let bodies: Vec<Option<usize>> = robot
        .floating
        .as_ref()
        .map(|_| None)
        .into_iter()
        .chain((0..n).map(Some))
        .collect();
    for &b in &bodies {
        let cols = t.columns(robot, b, origin);
        let moving: Vec<usize> = (0..nv)
            .filter(|&c| match (c < fb, b) {
                (true, _) => true,
                (false, Some(i)) => robot.supports(c - fb, i),
                (false, None) => false,
            })
            .collect();
        for &c in &moving {
            axes[c] = (
                [cols[c][0], cols[c][1], cols[c][2]],
                [cols[c][3], cols[c][4], cols[c][5]],
            );
        }
        moved_by.push(moving);
    }
    // Each body's velocity, and each column's rate v_j × S_j.
    let mut vel: Vec<Sv> = Vec::with_capacity(bodies.len());
    for moving in &moved_by {
        let g = &mut t.g;
        let (mut l, mut a) = ([z; 3], [z; 3]);
        for &c in moving {
            let s = speed(g, c);
            let (sl, sa) = axes[c];
            let x = scale(g, sl, s);
            l = add(g, l, x);
            let y = scale(g, sa, s);
            a = add(g, a, y);
        }
        vel.push((l, a));
    }
    let mut rate: Vec<Sv> = vec![([z; 3], [z; 3]); nv];
    for c in 0..nv {
        // The body column c moves directly: the base for the free-flyer's, link j for joint j.
        let body = if c < fb { 0 } else { fb.min(1) + c - fb };
        rate[c] = motion_cross(&mut t.g, vel[body], axes[c]);
    }
    let mut c_mat = vec![z; nv * nv];
    for (k, &b) in bodies.iter().enumerate() {
        let inertial = match b {
            Some(i) => robot.links[i].inertial(),
            None => robot.floating.as_ref().expect("floating"),
        };
        let (m, h, io) = body_inertials(&mut t.g, leaves, inertial)?;
        let frame = t.link_world[b.map_or(0, |i| i + 1)];
        let g = &mut t.g;
        let rh = mv(g, &frame.r, h);
        let iow: [[Id; 3]; 3] = std::array::from_fn(|i| {
            let x = mv(g, &io, frame.r[i]);
            mv(g, &frame.r, x)
        });
        let inertia = WorldInertia {
            m,
            p: frame.p,
            h: rh,
            io: iow,
        };
        let vk = vel[k];
        let ivk = inertia.apply(g, vk);
        let half = g.constant(0.5);
        for &j in &moved_by[k] {
            // F = I Ṡ_j + B_k S_j, B_k S = ½ (v ×* (I S) − I (v × S) + S ×* (I v)).
            let i_rate = inertia.apply(g, rate[j]);
            let is = inertia.apply(g, axes[j]);
            let a = force_cross(g, vk, is);
            let vs = motion_cross(g, vk, axes[j]);
            let b2 = inertia.apply(g, vs);
            let c2 = force_cross(g, axes[j], ivk);
            let (bl, ba) = (sub(g, a.0, b2.0), sub(g, a.1, b2.1));
            let (bl, ba) = (add(g, bl, c2.0), add(g, ba, c2.1));
            let (bl, ba) = (scale(g, bl, half), scale(g, ba, half));
            let f = (add(g, i_rate.0, bl), add(g, i_rate.1, ba));
            for &i in &moved_by[k] {
                let (sl, sa) = axes[i];
                let x = dot(g, sl, f.0);
                let y = dot(g, sa, f.1);
                let s = g.add(x, y);
                c_mat[i * nv + j] = g.add(c_mat[i * nv + j], s);
            }
        }
    }
    Ok(t.finish(&c_mat))
}
