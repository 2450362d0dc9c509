//! The course's recursive Newton–Euler algorithm (§22.4–22.6, link frames) run symbolically on
//! the expression graph: a customised Newton–Euler. Every known zero and constant folds away
//! as the graph is built, so only the operations the robot really needs remain.
//!
//! The recursion uses each link's standard inertial parameters about its frame origin
//! (m, m·r, I_O), which keeps it linear in them (so symbolic parameters cost no more), and
//! carries the joint axis through a point A on it, so both DH conventions are covered:
//! standard DH has A = O_{i−1} (axis z_{i−1}), modified DH has A = O_i (axis z_i).

use super::horner::Leaves;
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input};
use crate::poly::Poly;
use crate::robot::{JointAxis, JointKind, Robot};

pub(super) type V = [Id; 3];
pub(super) type M = [[Id; 3]; 3];

pub(super) fn zero(g: &mut Graph) -> V {
    let z = g.constant(0.0);
    [z, z, z]
}

pub(super) fn add(g: &mut Graph, a: V, b: V) -> V {
    [g.add(a[0], b[0]), g.add(a[1], b[1]), g.add(a[2], b[2])]
}

pub(super) fn sub(g: &mut Graph, a: V, b: V) -> V {
    [g.sub(a[0], b[0]), g.sub(a[1], b[1]), g.sub(a[2], b[2])]
}

pub(super) fn scale(g: &mut Graph, a: V, s: Id) -> V {
    [g.mul(a[0], s), g.mul(a[1], s), g.mul(a[2], s)]
}

pub(super) fn dot(g: &mut Graph, a: V, b: V) -> Id {
    let t = [g.mul(a[0], b[0]), g.mul(a[1], b[1]), g.mul(a[2], b[2])];
    g.sum(t)
}

pub(super) fn cross(g: &mut Graph, a: V, b: V) -> V {
    let mut c = [Id::UNSET; 3];
    for (i, ci) in c.iter_mut().enumerate() {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let x = g.mul(a[j], b[k]);
        let y = g.mul(a[k], b[j]);
        *ci = g.sub(x, y);
    }
    c
}

/// Entry (r, c) of Khalil's `U = [ω̇]× + [ω]×[ω]×`, built from the same nodes wherever it is
/// used (the six products ω_a ω_b are hash-consed), so [`u_times`] and [`euler`] share them.
pub(super) fn u_entry(g: &mut Graph, w: V, wd: V, r: usize, c: usize) -> Id {
    if r == c {
        let (a, b) = ((r + 1) % 3, (r + 2) % 3);
        let sa = g.mul(w[a], w[a]);
        let sb = g.mul(w[b], w[b]);
        let s = g.add(sa, sb);
        g.neg(s)
    } else {
        let (lo, hi) = (r.min(c), r.max(c));
        let ww = g.mul(w[lo], w[hi]);
        // [ω̇]×: entry (r, c) is −ε_rck ω̇_k.
        let k = 3 - r - c;
        if (c + 3 - r) % 3 == 1 {
            g.sub(ww, wd[k])
        } else {
            g.add(ww, wd[k])
        }
    }
}

/// `ω̇ × v + ω × (ω × v)` as `U v` with Khalil's `U = [ω̇]× + [ω]×[ω]×`: the entries of U
/// (six products ω_a ω_b) are hash-consed, so every vector a link multiplies by U (its first
/// moment, the next link's origin) shares them.
pub(super) fn u_times(g: &mut Graph, w: V, wd: V, v: V) -> V {
    let mut out = [Id::UNSET; 3];
    for (r, o) in out.iter_mut().enumerate() {
        let mut terms = [Id::UNSET; 3];
        for (c, t) in terms.iter_mut().enumerate() {
            let u = u_entry(g, w, wd, r, c);
            *t = g.mul(u, v[c]);
        }
        *o = g.sum(terms);
    }
    out
}

/// Euler's moment `I ω̇ + ω × (I ω)` written on the entries of U, the squares ω_a² and the
/// differences of the diagonal moments (component x shown, the others by cycling x → y → z):
/// `I_xx ω̇_x + (I_zz − I_yy) ω_y ω_z − I_xy U_zx + I_xz U_yx + I_yz (ω_y² − ω_z²)`.
/// Five products per component instead of the nine of `I ω̇` and `ω × (I ω)`, and the U
/// entries are those the link's force `U (m r)` uses.
pub(super) fn euler(g: &mut Graph, w: V, wd: V, io: &M) -> V {
    let mut out = [Id::UNSET; 3];
    for (x, o) in out.iter_mut().enumerate() {
        let (y, z) = ((x + 1) % 3, (x + 2) % 3);
        let own = g.mul(io[x][x], wd[x]);
        let diff = g.sub(io[z][z], io[y][y]);
        let wyz = g.mul(w[y.min(z)], w[y.max(z)]);
        let gyro = g.mul(diff, wyz);
        // I_xy (ω̇_y − ω_x ω_z) and I_xz (ω̇_z + ω_x ω_y) are −I_xy U_zx and I_xz U_yx.
        let uzx = u_entry(g, w, wd, z, x);
        let uyx = u_entry(g, w, wd, y, x);
        let pxy = g.mul(io[x][y], uzx);
        let pxz = g.mul(io[x][z], uyx);
        let sy = g.mul(w[y], w[y]);
        let sz = g.mul(w[z], w[z]);
        let sq = g.sub(sy, sz);
        let pyz = g.mul(io[y][z], sq);
        let a = g.add(own, gyro);
        let b = g.sub(pxz, pxy);
        let ab = g.add(a, b);
        *o = g.add(ab, pyz);
    }
    out
}

/// `R v`.
pub(super) fn mv(g: &mut Graph, r: &M, v: V) -> V {
    [dot(g, r[0], v), dot(g, r[1], v), dot(g, r[2], v)]
}

/// `Rᵀ v`.
pub(super) fn mtv(g: &mut Graph, r: &M, v: V) -> V {
    let col = |k: usize| [r[0][k], r[1][k], r[2][k]];
    [dot(g, col(0), v), dot(g, col(1), v), dot(g, col(2), v)]
}

pub(super) fn lower_v(g: &mut Graph, leaves: &Leaves, v: &[Poly; 3]) -> Result<V> {
    Ok([
        leaves.lower(g, &v[0])?,
        leaves.lower(g, &v[1])?,
        leaves.lower(g, &v[2])?,
    ])
}

/// A link's mass m, first moment m·r and inertia tensor I_O about its frame origin (symmetric:
/// the upper triangle is lowered and mirrored), in its own frame.
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub(super) fn link_inertials(
    g: &mut Graph,
    leaves: &Leaves,
    l: &crate::robot::Link,
) -> Result<(Id, V, M)> {
    body_inertials(g, leaves, l.inertial())
}

/// A body's m, m·r and I_O on the graph.
pub(super) fn body_inertials(
    g: &mut Graph,
    leaves: &Leaves,
    b: &crate::spatial::Inertial,
) -> Result<(Id, V, M)> {
    let m = leaves.lower(g, b.mass())?;
    let h = lower_v(g, leaves, b.first_moment())?;
    let mut io = [[Id::UNSET; 3]; 3];
    for x in 0..3 {
        for y in x..3 {
            let id = leaves.lower(g, &b.inertia_origin()[x][y])?;
            io[x][y] = id;
            io[y][x] = id;
        }
    }
    Ok((m, h, io))
}

/// One link's kinematic state from the forward recursion, in its own frame i.
pub(super) struct LinkState {
    /// ω_i.
    pub w: V,
    /// ω̇_i.
    pub wd: V,
    /// p̈ of the origin O_i (with −g0 when gravity is on).
    pub acc: V,
    /// The joint axis in frame i.
    pub axis: V,
    /// O_i relative to the axis point A (standard DH only; A = O_i otherwise).
    pub r_ao: Option<V>,
}

/// The forward recursion of the Newton–Euler algorithm on the graph.
pub(super) struct Forward {
    /// Rotation frame i−1 ← frame i.
    pub rot: Vec<M>,
    /// Origin O_i in frame i−1.
    pub pos: Vec<V>,
    /// Per-link velocities and accelerations.
    pub links: Vec<LinkState>,
}

/// Velocities and accelerations of every link frame (course §22.4, forward recursion), with
/// the base acceleration −g0 when `gravity` is set.
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub(super) fn forward(
    g: &mut Graph,
    leaves: &Leaves,
    robot: &Robot,
    gravity: bool,
) -> Result<Forward> {
    forward_from(g, leaves, robot, |g| {
        // Base: ω = ω̇ = 0, p̈_0 = −g0 expressed in frame 0 (g0 is given in the world frame).
        let base_w = zero(g);
        let base_wd = zero(g);
        let base_acc = if gravity {
            let g0: [Poly; 3] = match &robot.base {
                Some(b) => {
                    std::array::from_fn(|k| (0..3).map(|r| &b[r][k] * &robot.gravity[r]).sum())
                }
                None => robot.gravity.clone(),
            };
            let g0 = lower_v(g, leaves, &g0)?;
            let m1 = g.constant(-1.0);
            scale(g, g0, m1)
        } else {
            zero(g)
        };
        Ok((base_w, base_wd, base_acc))
    })
}

/// [`forward`] from a base moving as `base` builds it (ω, ω̇ and p̈ of the base frame's
/// origin, gravity included, in frame 0).
pub(super) fn forward_from(
    g: &mut Graph,
    leaves: &Leaves,
    robot: &Robot,
    base: impl FnOnce(&mut Graph) -> Result<(V, V, V)>,
) -> Result<Forward> {
    let n = robot.n();
    // Per link: R = rotation frame i−1 ← i, p = origin O_i in frame i−1 (DH transform A_i).
    let mut rot: Vec<M> = Vec::with_capacity(n);
    let mut pos: Vec<V> = Vec::with_capacity(n);
    // O_i relative to the axis point O_{i−1}, in frame i (standard DH): Rᵀ p, simplified
    // exactly (cos² + sin² = 1) before it reaches the graph.
    let mut rao: Vec<V> = Vec::with_capacity(n);
    for i in 0..n {
        let a = crate::model::kinematics::dh_transform(robot, i);
        let back = a.inverse().p.map(|x| -&x);
        rao.push(lower_v(g, leaves, &back)?);
        let mut r = [[Id::UNSET; 3]; 3];
        for (row, rrow) in r.iter_mut().zip(&a.r) {
            for (x, p) in row.iter_mut().zip(rrow) {
                *x = leaves.lower(g, p)?;
            }
        }
        rot.push(r);
        pos.push(lower_v(g, leaves, &a.p)?);
    }
    let ez = {
        let (z, o) = (g.constant(0.0), g.constant(1.0));
        [z, z, o]
    };
    let (base_w, base_wd, base_acc) = base(g)?;
    let mut links: Vec<LinkState> = Vec::with_capacity(n);
    for i in 0..n {
        let l = &robot.links[i];
        // The link it hangs from (frame i−1 of the placement), or the base.
        let (w, wd, acc) = match l.parent {
            Some(p) => (links[p].w, links[p].wd, links[p].acc),
            None => (base_w, base_wd, base_acc),
        };
        let (r, p) = (&rot[i], pos[i]);
        // The joint axis in frame i, and O_i relative to the axis point A (standard DH only).
        let standard = l.axis() == JointAxis::Previous;
        let (axis, r_ao) = match l.axis() {
            JointAxis::Previous => {
                let a = mtv(g, r, ez);
                (a, Some(rao[i]))
            }
            JointAxis::Own(u) => (lower_v(g, leaves, &u)?, None),
        };
        let qd = g.input(Input::Qd(i as u32));
        let qdd = g.input(Input::Qdd(i as u32));
        let w_prev = mtv(g, r, w);
        let wd_prev = mtv(g, r, wd);
        let (wi, wdi, acci);
        match l.joint {
            JointKind::Revolute => {
                let qa = scale(g, axis, qd);
                wi = add(g, w_prev, qa);
                let qdda = scale(g, axis, qdd);
                let cor = cross(g, w_prev, qa);
                let t = add(g, wd_prev, qdda);
                wdi = add(g, t, cor);
                // Acceleration of A via link i−1, then of O_i via link i.
                let acc_a = if standard {
                    acc
                } else {
                    let u = u_times(g, w, wd, p);
                    add(g, acc, u)
                };
                let mut a_i = mtv(g, r, acc_a);
                if let Some(rao) = r_ao {
                    let u = u_times(g, wi, wdi, rao);
                    a_i = add(g, a_i, u);
                }
                acci = a_i;
            }
            JointKind::Prismatic => {
                wi = w_prev;
                wdi = wd_prev;
                let u = u_times(g, w, wd, p);
                let s = add(g, acc, u);
                let base = mtv(g, r, s);
                let qdda = scale(g, axis, qdd);
                let two_qd = {
                    let two = g.constant(2.0);
                    g.mul(two, qd)
                };
                let va = scale(g, axis, two_qd);
                let cor = cross(g, wi, va);
                let s = add(g, base, qdda);
                acci = add(g, s, cor);
            }
        }
        links.push(LinkState {
            w: wi,
            wd: wdi,
            acc: acci,
            axis,
            r_ao,
        });
    }
    Ok(Forward { rot, pos, links })
}

/// The terms of τ the Newton–Euler recursion includes besides the inertial and velocity ones.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Terms {
    /// The gravity torques g(q).
    pub gravity: bool,
    /// The friction torques F_v q̇ + F_s sgn(q̇).
    pub friction: bool,
}

impl Terms {
    /// Gravity and friction: the whole τ.
    pub const ALL: Terms = Terms {
        gravity: true,
        friction: true,
    };
    /// Gravity without friction.
    pub const RIGID: Terms = Terms {
        gravity: true,
        friction: false,
    };
    /// Neither: the inertial and velocity terms B q̈ + C q̇.
    pub const MOTION: Terms = Terms {
        gravity: false,
        friction: false,
    };
}

/// Joint torques τ (one graph node per joint) from the recursive Newton–Euler algorithm:
/// τ = B q̈ + C q̇ + g (+ F_v q̇ + F_s sgn(q̇) with `friction`), rotor inertias k_r² I_m q̈
/// included; `gravity = false` drops g (for building B column by column).
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub fn newton_euler(
    g: &mut Graph,
    leaves: &Leaves,
    robot: &Robot,
    terms: Terms,
) -> Result<Vec<Id>> {
    let fw = forward(g, leaves, robot, terms.gravity)?;
    Ok(backward(g, leaves, robot, &fw, terms.friction)?.tau)
}

/// A body's inertial wrench about its frame's origin, its frame's axes, from its m, h = m·r,
/// I_O and its ω, ω̇ and origin acceleration p̈: F = m p̈ + ω̇ × h + ω × (ω × h),
/// N = I_O ω̇ + ω × (I_O ω) + h × p̈.
pub(super) fn inertial_wrench(
    g: &mut Graph,
    (m, h, io): (Id, V, &M),
    (w, wd, acc): (V, V, V),
) -> (V, V) {
    let ma = scale(g, acc, m);
    let u = u_times(g, w, wd, h);
    let force = add(g, ma, u);
    let ha = cross(g, h, acc);
    let s = euler(g, w, wd, io);
    (force, add(g, s, ha))
}

/// The wrench (f, n about the origin) with a child's (R f_c, R n_c), sent from its origin at
/// `p`, added: (f + R f_c, n + R n_c + p × R f_c).
pub(super) fn add_child(g: &mut Graph, (f, n): (V, V), p: V, (fr, nr): (V, V)) -> (V, V) {
    let arm = cross(g, p, fr);
    let f = add(g, f, fr);
    let s = add(g, n, nr);
    (f, add(g, s, arm))
}

/// What the backward recursion gives: the joint torques and, per link, the force and moment
/// it exerts on its parent (R_i f_i, R_i n_i), in the parent's frame (frame 0 for a link
/// hanging from the base).
pub(super) struct Backward {
    /// τ, one node per joint.
    pub tau: Vec<Id>,
    /// Per link: R_i f_i and R_i n_i (the moment about O_i), parent-frame axes.
    pub to_parent: Vec<Option<(V, V)>>,
}

/// The backward recursion of the Newton–Euler algorithm over the forward one's `fw`
/// ([`Backward`]).
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub(super) fn backward(
    g: &mut Graph,
    leaves: &Leaves,
    robot: &Robot,
    fw: &Forward,
    friction: bool,
) -> Result<Backward> {
    let n = robot.n();
    let Forward { rot, pos, links } = fw;
    // Backward recursion: force and moment (about O_i) that the parent exerts on link i,
    // each link's children's (R_c f_c, R_c n_c) in its frame added to its own.
    let mut tau = vec![Id::UNSET; n];
    let mut sent: Vec<Option<(V, V)>> = vec![None; n];
    for i in (0..n).rev() {
        let l = &robot.links[i];
        let k = &links[i];
        let (m, h, io) = link_inertials(g, leaves, l)?;
        let mut wrench = inertial_wrench(g, (m, h, &io), (k.w, k.wd, k.acc));
        for c in robot.children(Some(i)) {
            wrench = add_child(g, wrench, pos[c], sent[c].expect("children first"));
        }
        let (fi, ni) = wrench;
        let mut t = match l.joint {
            JointKind::Revolute => {
                // Moment about the axis point A: n_A = n_O + r_AO × f.
                let n_a = match k.r_ao {
                    Some(rao) => {
                        let c = cross(g, rao, fi);
                        add(g, ni, c)
                    }
                    None => ni,
                };
                dot(g, k.axis, n_a)
            }
            JointKind::Prismatic => dot(g, k.axis, fi),
        };
        let qd = g.input(Input::Qd(i as u32));
        let qdd = g.input(Input::Qdd(i as u32));
        if let Some((im, kr)) = &l.motor {
            let ia = leaves.lower(g, &(&(kr * kr) * im))?;
            let x = g.mul(ia, qdd);
            t = g.add(t, x);
        }
        if friction {
            if let Some(fv) = &l.viscous {
                let c = leaves.lower(g, fv)?;
                let x = g.mul(c, qd);
                t = g.add(t, x);
            }
            if let Some(fs) = &l.coulomb {
                let c = leaves.lower(g, fs)?;
                let sg = g.input(Input::Sgn(i as u32));
                let x = g.mul(c, sg);
                t = g.add(t, x);
            }
        }
        tau[i] = t;
        // Transmit to the parent (frame i−1): R_i f_i and R_i n_i.
        let r = &rot[i];
        let fr = mv(g, r, fi);
        let nr = mv(g, r, ni);
        sent[i] = Some((fr, nr));
    }
    Ok(Backward {
        tau,
        to_parent: sent,
    })
}

/// The kinetic energy T = ½ Σ_i (m_i v_i·v_i + 2 v_i·(ω_i × m_i r_i) + ω_iᵀ I_{O,i} ω_i) plus
/// ½ Σ_i k_r² I_m q̇_i², with v_i the velocity of the origin O_i and ω_i from the Newton–Euler
/// forward recursion (each link about its own frame origin, in its own frame).
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub fn kinetic_energy(g: &mut Graph, leaves: &Leaves, robot: &Robot) -> Result<Id> {
    let n = robot.n();
    let fw = forward(g, leaves, robot, false)?;
    let mut terms = Vec::with_capacity(2 * n);
    let (base_v, base_w) = (zero(g), zero(g));
    let mut velocity: Vec<V> = Vec::with_capacity(n);
    for i in 0..n {
        let l = &robot.links[i];
        let k = &fw.links[i];
        // The parent's origin velocity and angular velocity (the base is at rest).
        let (v, w_prev) = match l.parent {
            Some(p) => (velocity[p], fw.links[p].w),
            None => (base_v, base_w),
        };
        let (r, p) = (&fw.rot[i], fw.pos[i]);
        let qd = g.input(Input::Qd(i as u32));
        // Velocity of O_i: through the axis point A, as the accelerations in `forward`.
        let vi = match (l.joint, k.r_ao) {
            (JointKind::Revolute, Some(rao)) => {
                let base = mtv(g, r, v);
                let arm = cross(g, k.w, rao);
                add(g, base, arm)
            }
            _ => {
                let arm = cross(g, w_prev, p);
                let s = add(g, v, arm);
                let base = mtv(g, r, s);
                if l.joint == JointKind::Prismatic {
                    let slide = scale(g, k.axis, qd);
                    add(g, base, slide)
                } else {
                    base
                }
            }
        };
        let (m, h, io) = link_inertials(g, leaves, l)?;
        let vv = dot(g, vi, vi);
        let mvv = g.mul(m, vv);
        let wh = cross(g, k.w, h);
        let vwh = dot(g, vi, wh);
        let two = g.constant(2.0);
        let vwh2 = g.mul(two, vwh);
        let iw = mv(g, &io, k.w);
        let wiw = dot(g, k.w, iw);
        terms.push(g.sum([mvv, vwh2, wiw]));
        if let Some((im, kr)) = &l.motor {
            let ia = leaves.lower(g, &(&(kr * kr) * im))?;
            let q2 = g.mul(qd, qd);
            terms.push(g.mul(ia, q2));
        }
        velocity.push(vi);
    }
    let total = g.sum(terms);
    let half = g.constant(0.5);
    Ok(g.mul(half, total))
}
