//! Coupled (mimic) joints for the recursions on the graph ([`super::floating`],
//! [`super::named_frames`], [`super::contacts`]): each function is built for the robot with
//! every link's joint free, then restricted to the coordinates q = A q_r + c as
//! [`crate::model::coupling`] restricts the closed forms: the follower's inputs are written
//! in its leader's (cos θ_f = cos c cos θ_l − k sin c sin θ_l, sin θ_f = sin c cos θ_l +
//! k cos c sin θ_l for a revolute pair, d_f = k d_l + c for a prismatic one, q̇_f = k q̇_l,
//! q̈_f = k q̈_l, sgn q̇_f = sgn k sgn q̇_l), every link's inputs renumbered to its coordinate,
//! and the results projected: a generalized force or a row by Aᵀ (τ_r = Aᵀ τ), a Jacobian's
//! columns by A, a matrix on both sides (B_r = Aᵀ B A).

use super::horner::Leaves;
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input};
use crate::robot::{JointVar, Robot};

/// A follower: its leader's coordinate, k, the offset c, cos c, sin c, and whether the pair
/// is revolute.
type Follow = (u32, f64, f64, f64, f64, bool);

/// The restriction of a free robot's graphs to the coordinates of `robot`.
pub(super) struct Reduce {
    /// The free-flyer's six velocity coordinates in front (0 for a fixed base).
    fb: u32,
    /// Per link: its coordinate and the factor k (1 for a coordinate).
    rows: Vec<(u32, f64)>,
    /// Per follower link: how it follows its leader.
    follows: Vec<Option<Follow>>,
    /// Number of coordinates.
    dof: usize,
}

impl Reduce {
    /// The reduction of `robot` (`None` without coupled joints), and the robot with every
    /// link's joint free, whose graphs it restricts.
    pub(super) fn of(robot: &Robot) -> Option<(Reduce, Robot)> {
        if robot.coupled.is_empty() {
            return None;
        }
        let coords = robot.coordinates();
        let index = |link: usize| {
            coords
                .iter()
                .position(|&c| c == link)
                .expect("a coordinate") as u32
        };
        let n = robot.n();
        let mut rows = Vec::with_capacity(n);
        let mut follows = vec![None; n];
        for j in 0..n {
            match robot.coupled.iter().find(|c| c.follower == j) {
                None => rows.push((index(j), 1.0)),
                Some(c) => {
                    let (r, k) = (index(c.leader), c.multiplier.to_f64());
                    rows.push((r, k));
                    let revolute = matches!(robot.links[j].q, JointVar::Revolute { .. });
                    follows[j] = Some((
                        r,
                        k,
                        c.offset.to_f64(),
                        c.offset_trig.0.to_f64(),
                        c.offset_trig.1.to_f64(),
                        revolute,
                    ));
                }
            }
        }
        let mut free = robot.clone();
        free.coupled.clear();
        let fb = if robot.floating.is_some() { 6 } else { 0 };
        Some((
            Reduce {
                fb,
                rows,
                follows,
                dof: coords.len(),
            },
            free,
        ))
    }

    /// The reduction of `robot` as [`Reduce::of`], with the free robot's leaves (every
    /// parameter its value, as the free-flyer's functions need).
    ///
    /// # Errors
    /// As [`Leaves::new`] and [`Robot::param_values`].
    pub(super) fn with_leaves(robot: &Robot) -> Result<Option<(Reduce, Robot, Leaves)>> {
        let Some((red, free)) = Reduce::of(robot) else {
            return Ok(None);
        };
        let leaves = Leaves::new(&free, &free.param_values(&[])?, &[])?;
        Ok(Some((red, free, leaves)))
    }

    /// Number of velocity coordinates of the restricted model.
    pub(super) fn nv(&self) -> usize {
        self.fb as usize + self.dof
    }

    /// Number of velocity coordinates of the free model (every link's joint).
    pub(super) fn nv_free(&self) -> usize {
        self.fb as usize + self.rows.len()
    }

    /// `g`'s `outs` with the free robot's inputs written in the coordinates' (in the final
    /// layout: a free-flyer's q of 7 and v of 6 in front).
    pub(super) fn inputs(&self, g: &Graph, outs: &[Id]) -> (Graph, Vec<Id>) {
        let (fq, fv) = if self.fb > 0 { (7, 6) } else { (0, 0) };
        let mut out = Graph::new();
        let ids = out.import(g, outs, |o, x| {
            let link = |i: u32, first: u32| (i >= first).then(|| (i - first) as usize);
            match x {
                Input::Cos(j) | Input::Sin(j) => {
                    let j = j as usize;
                    match self.follows[j] {
                        Some((r, k, _, cc, sc, true)) => {
                            let (cl, sl) = (o.input(Input::Cos(r)), o.input(Input::Sin(r)));
                            let (a, b) = if matches!(x, Input::Cos(_)) {
                                (cc, -k * sc)
                            } else {
                                (sc, k * cc)
                            };
                            let (a, b) = (o.constant(a), o.constant(b));
                            let x1 = o.mul(a, cl);
                            let x2 = o.mul(b, sl);
                            o.add(x1, x2)
                        }
                        _ => o.input(match x {
                            Input::Cos(_) => Input::Cos(self.rows[j].0),
                            _ => Input::Sin(self.rows[j].0),
                        }),
                    }
                }
                Input::Q(i) => match link(i, fq) {
                    None => o.input(x),
                    Some(j) => match self.follows[j] {
                        Some((r, k, c, ..)) => {
                            let q = o.input(Input::Q(fq + r));
                            let k = o.constant(k);
                            let kq = o.mul(k, q);
                            let c = o.constant(c);
                            o.add(kq, c)
                        }
                        None => o.input(Input::Q(fq + self.rows[j].0)),
                    },
                },
                Input::Qd(i) | Input::Qdd(i) | Input::Sgn(i) => match link(i, fv) {
                    None => o.input(x),
                    Some(j) => {
                        let (r, k) = self.rows[j];
                        let y = match x {
                            Input::Qd(_) => Input::Qd(fv + r),
                            Input::Qdd(_) => Input::Qdd(fv + r),
                            _ => Input::Sgn(fv + r),
                        };
                        let y = o.input(y);
                        let k = o.constant(if matches!(x, Input::Sgn(_)) {
                            k.signum()
                        } else {
                            k
                        });
                        o.mul(k, y)
                    }
                },
                other => o.input(other),
            }
        });
        (out, ids)
    }

    /// The restricted index and factor of the free model's velocity index `i`.
    fn row(&self, i: usize) -> (usize, f64) {
        let fb = self.fb as usize;
        if i < fb {
            (i, 1.0)
        } else {
            let (r, k) = self.rows[i - fb];
            (fb + r as usize, k)
        }
    }

    /// Aᵀ x for a vector `x` over the free model's velocities (a generalized force).
    pub(super) fn force(&self, g: &mut Graph, x: &[Id]) -> Vec<Id> {
        let mut out = vec![g.constant(0.0); self.nv()];
        for (i, &xi) in x.iter().enumerate() {
            let (r, k) = self.row(i);
            let kx = if k == 1.0 {
                xi
            } else {
                let k = g.constant(k);
                g.mul(k, xi)
            };
            out[r] = g.add(out[r], kx);
        }
        out
    }

    /// M A for a row-major matrix `m` whose columns are the free model's velocities (a
    /// Jacobian).
    pub(super) fn columns(&self, g: &mut Graph, m: &[Id]) -> Vec<Id> {
        let nf = self.nv_free();
        let rows = m.len() / nf;
        let nv = self.nv();
        let mut out = Vec::with_capacity(rows * nv);
        for r in 0..rows {
            out.extend(self.force(g, &m[r * nf..(r + 1) * nf]));
        }
        out
    }

    /// Aᵀ M A for a square row-major matrix over the free model's velocities.
    pub(super) fn matrix(&self, g: &mut Graph, m: &[Id]) -> Vec<Id> {
        let nf = self.nv_free();
        let right = self.columns(g, m);
        let nv = self.nv();
        // Aᵀ on the rows: column by column.
        let mut out = vec![Id::UNSET; nv * nv];
        for c in 0..nv {
            let col: Vec<Id> = (0..nf).map(|r| right[r * nv + c]).collect();
            for (r, x) in self.force(g, &col).into_iter().enumerate() {
                out[r * nv + c] = x;
            }
        }
        out
    }
}

/// `f`'s graph restricted by `red`: its inputs by [`Reduce::inputs`], its outputs by `project`.
pub(super) fn restricted(
    red: &Reduce,
    (g, outs): &(Graph, Vec<Id>),
    project: impl Fn(&Reduce, &mut Graph, &[Id]) -> Vec<Id>,
) -> (Graph, Vec<Id>) {
    let (mut g2, o2) = red.inputs(g, outs);
    let o3 = project(red, &mut g2, &o2);
    g2.substitute(&o3, |_| None)
}
