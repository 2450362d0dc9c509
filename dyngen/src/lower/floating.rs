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

use super::derivatives::{self, d_dq, Ldlt};
use super::horner::Leaves;
use super::reduce::{restricted, Reduce};
use super::rnea::{
    add, add_child, backward, body_inertials, cross, forward_from, inertial_wrench, lower_v, scale,
    V,
};
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input};
use crate::ir::{Func, Function};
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
    /// Whether the base floats (otherwise NQ = NV = n and the joints' inputs are as the
    /// fixed-base functions').
    pub floating: bool,
}

/// The inputs of the graphs: `Q(k)` for q (NQ), `Qd(k)`, `Qdd(k)`, `Tau(k)`, `Sgn(k)` for v,
/// a, τ and sgn v (NV), `Cos(i)`, `Sin(i)` of joint i's angle q[7 + i] (offset included).
impl FloatingModel {
    /// The free-flyer model of `robot`; for a fixed base, the same functions by the same
    /// recursions in the fixed-base layout (NQ = NV = n: what `eval` reads for a fixed tree's
    /// forward dynamics and derivatives). Coupled (mimic) joints: built with every joint free,
    /// then restricted to the coordinates (`lower::reduce`).
    ///
    /// # Errors
    /// As [`Leaves::lower`] for a constant without a value.
    pub fn new(leaves: &Leaves, robot: &Robot) -> Result<FloatingModel> {
        if let Some((red, free, fl)) = Reduce::with_leaves(robot)? {
            let fm = FloatingModel::new(&fl, &free)?;
            let tau = restricted(&red, &fm.tau, Reduce::force);
            let inertia = restricted(&red, &fm.inertia, Reduce::matrix);
            let gravity = restricted(&red, &fm.gravity, Reduce::force);
            let nle = restricted(&red, &fm.nonlinear_effects, Reduce::force);
            let nv = red.nv();
            let forward_dynamics = forward(&inertia, &nle, nv);
            return Ok(FloatingModel {
                nq: nv + usize::from(fm.floating),
                nv,
                tau,
                inertia,
                gravity,
                nonlinear_effects: nle,
                forward_dynamics,
                floating: fm.floating,
            });
        }
        let n = robot.n();
        let floating = robot.floating.is_some();
        let nv = if floating { 6 + n } else { n };
        let tau_full = inverse_dynamics(leaves, robot, true, true)?;
        let tau_rigid = inverse_dynamics(leaves, robot, true, false)?;
        let fixed =
            |(g, outs): &(Graph, Vec<Id>), f: &dyn Fn(Input) -> Option<f64>| g.substitute(outs, f);
        // B by the composite-rigid-body algorithm (symmetric: both triangles hold one node).
        let (bg, b) = {
            let mut g = Graph::new();
            let b = super::crba::composite_rigid_body(&mut g, leaves, robot)?;
            if floating {
                remap_floating(&g, &b, n as u32)
            } else {
                g.substitute(&b, |_| None)
            }
        };
        let gravity = fixed(&tau_rigid, &|i| match i {
            Input::Qd(_) | Input::Qdd(_) | Input::Sgn(_) => Some(0.0),
            _ => None,
        });
        let nle = fixed(&tau_full, &|i| matches!(i, Input::Qdd(_)).then_some(0.0));
        let inertia = (bg, b);
        let forward_dynamics = forward(&inertia, &nle, nv);
        Ok(FloatingModel {
            nq: if floating { 7 + n } else { n },
            nv,
            tau: tau_full,
            inertia,
            gravity,
            nonlinear_effects: nle,
            forward_dynamics,
            floating,
        })
    }

    /// The free-flyer's B, C (Pinocchio's), g, τ and friction as `print` writes them, in the
    /// layout of [`FloatingModel`], with gravity as the vector g_b = Rᵀ g0 in the base frame
    /// (the form RobCoGen prints): the inputs `Param(gb)`, `Param(gb + 1)`, `Param(gb + 2)`
    /// (after the `Params` fields of `leaves`) in place of the base orientation. Since the
    /// base's classical acceleration enters the recursion as v̇ + ω × v − g_b, τ is the
    /// recursion without gravity at v̇ − g_b, and g the same at v = 0, a = 0.
    ///
    /// # Errors
    /// As [`Leaves::lower`] for a constant without a value.
    pub fn printed(leaves: &Leaves, robot: &Robot, gb: u32) -> Result<Vec<Function>> {
        if let Some((red, free, fl)) = Reduce::with_leaves(robot)? {
            return Ok(Self::printed(&fl, &free, gb)?
                .into_iter()
                .map(|f| {
                    let full = (f.graph, f.outputs);
                    let r = match f.func {
                        Func::Inertia | Func::Coriolis => restricted(&red, &full, Reduce::matrix),
                        _ => restricted(&red, &full, Reduce::force),
                    };
                    Self::function(f.func, &r)
                })
                .collect());
        }
        let n = robot.n() as u32;
        let floating = robot.floating.is_some();
        let bv = if floating { 6 } else { 0 };
        let inertia = {
            let mut g = Graph::new();
            let b = super::crba::composite_rigid_body(&mut g, leaves, robot)?;
            if floating {
                remap_floating(&g, &b, n)
            } else {
                g.substitute(&b, |_| None)
            }
        };
        // C does not depend on the base's placement (v is the base frame's twist): written at
        // the identity, it reads in the joint coordinates and v only.
        let coriolis = {
            let (g, outs) = super::named_frames::coriolis(leaves, robot)?;
            g.substitute(&outs, |x| match x {
                Input::Q(k) if floating && k < 7 => Some(if k == 6 { 1.0 } else { 0.0 }),
                _ => None,
            })
        };
        // Gravity as the base's acceleration −g_b.
        let gravity_in = |o: &mut Graph, k: u32| {
            let x = o.input(Input::Param(gb + k));
            o.neg(x)
        };
        let (tg, touts) = inverse_dynamics(leaves, robot, false, true)?;
        let mut t = Graph::new();
        let tau = t.import(&tg, &touts, |o, x| match x {
            Input::Qdd(k) if floating && k < 3 => {
                let a = o.input(x);
                let gk = gravity_in(o, k);
                o.add(a, gk)
            }
            x => o.input(x),
        });
        let (rg, routs) = inverse_dynamics(leaves, robot, false, false)?;
        let mut gr = Graph::new();
        let gravity = gr.import(&rg, &routs, |o, x| match x {
            Input::Qdd(k) if floating && k < 3 => gravity_in(o, k),
            Input::Qd(_) | Input::Qdd(_) | Input::Sgn(_) => o.constant(0.0),
            x => o.input(x),
        });
        // F_v q̇ + F_s sgn(q̇) of the joints (the base has none).
        let polys = crate::model::lagrange::friction(robot);
        let f = super::build(
            leaves,
            Func::Friction,
            "",
            &polys.iter().collect::<Vec<_>>(),
        )?;
        let (mut fg, fouts) = if floating {
            remap_floating(&f.graph, &f.outputs, n)
        } else {
            (f.graph, f.outputs)
        };
        let z = fg.constant(0.0);
        let friction: Vec<Id> = (0..bv).map(|_| z).chain(fouts).collect();
        let mut out = vec![
            Self::function(Func::Inertia, &inertia),
            Self::function(Func::Coriolis, &coriolis),
            Self::function(Func::Gravity, &(gr, gravity)),
            Self::function(Func::InverseDynamics, &(t, tau)),
            Self::function(Func::Friction, &(fg, friction)),
        ];
        for f in &mut out {
            let (g, o) = f.graph.with_chosen_signs(&f.outputs);
            (f.graph, f.outputs) = (g, o);
        }
        Ok(out)
    }

    fn function(func: Func, (graph, outputs): &(Graph, Vec<Id>)) -> Function {
        Function {
            func,
            doc: String::new(),
            graph: graph.clone(),
            outputs: outputs.clone(),
        }
    }

    /// (∂τ/∂q, ∂τ/∂v), NV × NV each, row-major, in one graph of τ's inputs: q-derivatives in
    /// the tangent space as Pinocchio's computeRNEADerivatives (the base moved by q ⊕ δ, its
    /// orientation R exp(δθ), v held in the base frame).
    pub fn inverse_dynamics_derivatives(&self) -> (Graph, Vec<Id>) {
        let tau = Self::function(Func::InverseDynamics, &self.tau);
        let dq: derivatives::Seed = if self.floating { d_dq_floating } else { d_dq };
        derivatives::jacobians(&tau, self.nv, &[dq, derivatives::d_dqd])
    }

    /// B⁻¹ (NV × NV) from the leaves-first factorisation of B.
    pub fn inertia_inverse(&self) -> (Graph, Vec<Id>) {
        let f = derivatives::inertia_inverse(
            &Self::function(Func::Inertia, &self.inertia),
            self.nv,
            true,
        );
        (f.graph, f.outputs)
    }

    /// (∂v̇/∂q, ∂v̇/∂v, B⁻¹) at v̇ = FD(q, v, τ), NV × NV each: −B⁻¹ ∂τ/∂x at that v̇ (as
    /// Pinocchio's computeABADerivatives), from the inputs q, v and `Tau(k)`.
    pub fn forward_dynamics_derivatives(&self) -> (Graph, Vec<Id>) {
        let (dg, douts) = self.inverse_dynamics_derivatives();
        let f = derivatives::forward_dynamics_derivatives(
            &Self::function(Func::Inertia, &self.inertia),
            &Self::function(Func::InverseDynamics, &self.tau),
            &Self::function(Func::InverseDynamicsDerivatives, &(dg, douts)),
            self.nv,
            true,
        );
        (f.graph, f.outputs)
    }
}

/// a = B⁻¹ (τ − h) from the inputs `Tau(k)`, B factored leaves first.
fn forward((bg, b): &(Graph, Vec<Id>), nle: &(Graph, Vec<Id>), nv: usize) -> (Graph, Vec<Id>) {
    let mut fg = Graph::new();
    let bm: Vec<Vec<Id>> = {
        let ids = fg.import(bg, b, |g, x| g.input(x));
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
    fg.substitute(&a, |_| None)
}

/// The tangent-space seed of the free-flyer's q in direction `k` (of NV): none for the base
/// position; for the base rotation δθ_a the quaternion's rate ½ q ⊗ (e_a, 0); joint j's angle
/// (leaves `Cos(j)`, `Sin(j)`, `Q(7 + j)`) for k = 6 + j.
fn d_dq_floating(g: &mut Graph, x: Input, k: usize) -> Option<Id> {
    match (x, k) {
        (_, 0..=2) => None,
        (Input::Q(m @ 3..=6), 3..=5) => {
            let a = k - 3;
            let half = g.constant(0.5);
            let p = |g: &mut Graph, i: usize| g.input(Input::Q(3 + i as u32));
            let d = match m - 3 {
                3 => {
                    let pa = p(g, a);
                    g.neg(pa)
                }
                m => {
                    let m = m as usize;
                    // w δ_ma + (p × e_a)_m, (p × e_a)_m = p_(m+1) if a = m + 2, −p_(m+2) if
                    // a = m + 1 (indices mod 3).
                    if m == a {
                        p(g, 3)
                    } else if a == (m + 1) % 3 {
                        let x = p(g, (m + 2) % 3);
                        g.neg(x)
                    } else {
                        p(g, (m + 1) % 3)
                    }
                }
            };
            Some(g.mul(half, d))
        }
        (_, 3..=5) => None,
        (x, k) => match x {
            Input::Q(i) if i as usize == k + 1 => Some(g.constant(1.0)),
            Input::Q(_) => None,
            x => d_dq(g, x, k - 6),
        },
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
pub(super) fn inverse_dynamics(
    leaves: &Leaves,
    robot: &Robot,
    gravity: bool,
    friction: bool,
) -> Result<(Graph, Vec<Id>)> {
    let n = robot.n() as u32;
    let mut g = Graph::new();
    let Some(body) = robot.floating.as_ref() else {
        let terms = super::rnea::Terms { gravity, friction };
        let tau = super::rnea::newton_euler(&mut g, leaves, robot, terms)?;
        return Ok(g.substitute(&tau, |_| None));
    };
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
