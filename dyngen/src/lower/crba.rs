//! The composite-rigid-body algorithm for B(q) run symbolically on the expression graph, in
//! link frames and linear in each link's standard inertial parameters (m, m·r, I_O), with
//! every known zero and constant folded as the graph is built.
//!
//! Composite inertias are accumulated from the tip (C_i = link i + C_{i+1} moved into frame
//! i); column j of B is the wrench that accelerates C_j by a unit q̈_j, carried down the chain
//! and projected on each joint axis. Kinematic constants (Rᵀp, p pᵀ, …) are simplified
//! exactly as polynomials before they reach the graph.

use super::horner::Leaves;
use super::rnea::{add, cross, dot, lower_v, mv, scale, sub, M, V};
use crate::error::Result;
use crate::ir::graph::{Graph, Id};
use crate::model::kinematics::{dh_transform, dot as pdot};
use crate::poly::Poly;
use crate::robot::{JointAxis, JointKind, Robot};

/// A rigid body in some frame: mass, first moment h = m·c about the origin, inertia about the
/// origin (symmetric; both triangles hold the same node ids).
#[derive(Clone, Copy)]
struct Body {
    m: Id,
    h: V,
    i: M,
}

/// `R I Rᵀ` for symmetric `I`, computing only the upper triangle.
fn rotate_sym(g: &mut Graph, r: &M, i: &M) -> M {
    let mut ri = [[Id::UNSET; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            let col = [i[0][b], i[1][b], i[2][b]];
            ri[a][b] = dot(g, r[a], col);
        }
    }
    let mut out = [[Id::UNSET; 3]; 3];
    for a in 0..3 {
        for b in a..3 {
            let x = dot(g, ri[a], r[b]);
            out[a][b] = x;
            out[b][a] = x;
        }
    }
    out
}

/// The joint-space inertia matrix B (row-major node ids, rotor inertias included); for a
/// floating robot the free-flyer's NV × NV one ([`super::floating`]'s layout: the base's six
/// first, in the base frame), built while the joints' inputs are numbered as for a fixed base.
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub fn composite_rigid_body(g: &mut Graph, leaves: &Leaves, robot: &Robot) -> Result<Vec<Id>> {
    let n = robot.n();
    let fb = if robot.floating.is_some() { 6 } else { 0 };
    let nv = fb + n;
    let mut rot: Vec<M> = Vec::with_capacity(n);
    let mut pos: Vec<V> = Vec::with_capacity(n);
    // p pᵀ-terms of the parallel-axis shift (pᵀp E − p pᵀ), exact.
    let mut shift: Vec<M> = Vec::with_capacity(n);
    // Joint axis u and a point A on it, in the link's own frame.
    let mut axis: Vec<(V, V)> = Vec::with_capacity(n);
    for i in 0..n {
        let a = dh_transform(robot, i);
        let mut r = [[Id::UNSET; 3]; 3];
        for (row, rrow) in r.iter_mut().zip(&a.r) {
            for (x, p) in row.iter_mut().zip(rrow) {
                *x = leaves.lower(g, p)?;
            }
        }
        rot.push(r);
        pos.push(lower_v(g, leaves, &a.p)?);
        let pp = pdot(&a.p, &a.p);
        let mut s = [[Id::UNSET; 3]; 3];
        for x in 0..3 {
            for y in x..3 {
                let mut e = -&(&a.p[x] * &a.p[y]);
                if x == y {
                    e = &e + &pp;
                }
                let id = leaves.lower(g, &e)?;
                s[x][y] = id;
                s[y][x] = id;
            }
        }
        shift.push(s);
        let (u, pa): ([Poly; 3], [Poly; 3]) = match robot.links[i].axis() {
            // u = Rᵀ e_z (the third row of R), A = O_{i−1} = −Rᵀ p.
            JointAxis::Previous => (a.r[2].clone(), a.inverse().p),
            JointAxis::Own(u) => (u, [Poly::zero(), Poly::zero(), Poly::zero()]),
        };
        axis.push((lower_v(g, leaves, &u)?, lower_v(g, leaves, &pa)?));
    }
    // Composite bodies C_i in frame i, from the tip.
    let mut comp: Vec<Option<Body>> = vec![None; n];
    for i in (0..n).rev() {
        let l = &robot.links[i];
        let (m, h, io) = super::rnea::link_inertials(g, leaves, l)?;
        let mut body = Body { m, h, i: io };
        for ch in robot.children(Some(i)) {
            let c = comp[ch].expect("children first");
            body = moved(g, body, c, (&rot[ch], pos[ch], &shift[ch]));
        }
        comp[i] = Some(body);
    }
    let mut b = vec![g.constant(0.0); nv * nv];
    // Moment about the axis point A from the moment about the origin: n_A = n_O − A × f.
    let project = |g: &mut Graph, k: usize, f: V, nm: V| -> Id {
        let (u, a) = axis[k];
        match robot.links[k].joint {
            JointKind::Prismatic => dot(g, u, f),
            JointKind::Revolute => {
                let af = cross(g, a, f);
                let na = sub(g, nm, af);
                dot(g, u, na)
            }
        }
    };
    for j in 0..n {
        let c = comp[j].expect("every composite is built");
        let (u, a) = axis[j];
        // The wrench (force, moment about O_j) that gives C_j a unit q̈_j.
        let (mut f, mut nm) = match robot.links[j].joint {
            JointKind::Revolute => {
                let ma = scale(g, a, c.m);
                let r = sub(g, c.h, ma);
                let f = cross(g, u, r);
                let iu = mv(g, &c.i, u);
                let ua = cross(g, u, a);
                let hua = cross(g, c.h, ua);
                (f, sub(g, iu, hua))
            }
            JointKind::Prismatic => {
                let f = scale(g, u, c.m);
                (f, cross(g, c.h, u))
            }
        };
        let mut bjj = project(g, j, f, nm);
        if let Some((im, kr)) = &robot.links[j].motor {
            let ia = leaves.lower(g, &(&(kr * kr) * im))?;
            bjj = g.add(bjj, ia);
        }
        b[(fb + j) * nv + fb + j] = bjj;
        // Up the links C_j hangs from; the entries of the other joints are zero.
        let mut x = j;
        while let Some(k) = robot.links[x].parent {
            // Into frame k from its child x: R_x f, R_x n + p_x × R_x f.
            let (r, p) = (&rot[x], pos[x]);
            x = k;
            let fr = mv(g, r, f);
            let nr = mv(g, r, nm);
            let arm = cross(g, p, fr);
            f = fr;
            nm = add(g, nr, arm);
            let x = project(g, k, f, nm);
            b[(fb + k) * nv + fb + j] = x;
            b[(fb + j) * nv + fb + k] = x;
        }
        if fb > 0 {
            // Into the base frame: the base's rows are the force and the moment about its
            // origin.
            let fr = mv(g, &rot[x], f);
            let nr = mv(g, &rot[x], nm);
            let arm = cross(g, pos[x], fr);
            let nb = add(g, nr, arm);
            for (k, e) in fr.into_iter().chain(nb).enumerate() {
                b[k * nv + fb + j] = e;
                b[(fb + j) * nv + k] = e;
            }
        }
    }
    if let Some(base) = &robot.floating {
        // The whole robot as one body in the base frame: [m 1, −[h]×; [h]×, I_O].
        let (m, h, io) = super::rnea::body_inertials(g, leaves, base)?;
        let mut all = Body { m, h, i: io };
        for ch in robot.children(None) {
            let c = comp[ch].expect("every composite is built");
            all = moved(g, all, c, (&rot[ch], pos[ch], &shift[ch]));
        }
        let z = g.constant(0.0);
        let hx = |g: &mut Graph, r: usize, c: usize| -> Id {
            // ([h]×)_rc = −ε_rck h_k.
            match (r, c) {
                _ if r == c => z,
                (0, 1) => g.neg(all.h[2]),
                (0, 2) => all.h[1],
                (1, 0) => all.h[2],
                (1, 2) => g.neg(all.h[0]),
                (2, 0) => g.neg(all.h[1]),
                _ => all.h[0],
            }
        };
        for r in 0..3 {
            for c in 0..3 {
                b[r * nv + c] = if r == c { all.m } else { z };
                let x = hx(g, r, c);
                b[(3 + r) * nv + c] = x;
                b[c * nv + 3 + r] = x;
                b[(3 + r) * nv + 3 + c] = all.i[r][c];
            }
        }
    }
    Ok(b)
}

/// `body` with the composite `c` of a child added, `c` moved into `body`'s frame by the
/// child's rotation R, origin p and p pᵀ-terms s: I_O = R I Rᵀ + (2 pᵀh E − p hᵀ − h pᵀ) +
/// m (pᵀp E − p pᵀ), h = R h_c.
fn moved(g: &mut Graph, body: Body, c: Body, (r, p, s): (&M, V, &M)) -> Body {
    let hr = mv(g, r, c.h);
    let ir = rotate_sym(g, r, &c.i);
    let mp = scale(g, p, c.m);
    let h2 = add(g, hr, mp);
    let ph = dot(g, p, hr);
    let two_ph = {
        let two = g.constant(2.0);
        g.mul(two, ph)
    };
    let mut i2 = [[Id::UNSET; 3]; 3];
    for x in 0..3 {
        for y in x..3 {
            let a1 = g.mul(p[x], hr[y]);
            let a2 = g.mul(hr[x], p[y]);
            let cross_terms = g.add(a1, a2);
            let mut e = g.sub(ir[x][y], cross_terms);
            if x == y {
                e = g.add(e, two_ph);
            }
            let ms = g.mul(c.m, s[x][y]);
            e = g.add(e, ms);
            let own = g.add(body.i[x][y], e);
            i2[x][y] = own;
            i2[y][x] = own;
        }
    }
    Body {
        m: g.add(body.m, c.m),
        h: add(g, body.h, h2),
        i: i2,
    }
}
