//! Coupled joints on the chain (URDF `<mimic>` whose leader is a coordinate): q_f = k q_l + c.
//!
//! Every link is derived as a free joint; the model is then restricted to the coordinates
//! q_r by q = A q_r + c, where row j of A is the unit vector of joint j's coordinate for a
//! coordinate and k times its leader's for a follower. With A constant:
//!
//! - B_r = Aᵀ B A, C_r = Aᵀ C A (q̇ = A q̇_r), c_r,ijk = Σ A_ai A_bj A_ck c_abc;
//! - g_r = Aᵀ g, friction Aᵀ f(A q̇_r), τ_r = Aᵀ τ (the generalized force: the sum over the
//!   coupled joints), Y_r = Aᵀ Y, J_r = J A;
//! - T and U are unchanged functions of the reduced state.
//!
//! The follower's variables are replaced by the leader's: for a revolute pair (k = ±1)
//! cos q_f = cos c cos q_l − k sin c sin q_l and sin q_f = sin c cos q_l + k cos c sin q_l;
//! for a prismatic pair d_f = k d_l + c; q̇_f = k q̇_l, q̈_f = k q̈_l, sgn q̇_f = sgn k sgn q̇_l.

use crate::poly::{Poly, Var, Q};
use crate::robot::{JointVar, Robot};

/// The restriction of a robot's free model to its coordinates.
#[derive(Clone, Debug)]
pub struct Reduction {
    /// Per link: (its coordinate's index, the factor k; 1 for a coordinate).
    rows: Vec<(usize, Q)>,
    /// Per link: the offset c (0 for a coordinate).
    offsets: Vec<f64>,
    /// Number of coordinates.
    dof: usize,
    /// The follower's variables in the leader's.
    subs: Vec<(Var, Poly)>,
}

impl Reduction {
    /// The reduction of `robot`, `None` when it has no coupled joint.
    pub fn of(robot: &Robot) -> Option<Reduction> {
        if robot.coupled.is_empty() {
            return None;
        }
        let coords = robot.coordinates();
        let index = |link: usize| coords.iter().position(|&c| c == link);
        let mut rows = Vec::with_capacity(robot.n());
        let mut offsets = vec![0.0; robot.n()];
        let mut subs = Vec::new();
        for j in 0..robot.n() {
            match robot.coupled.iter().find(|c| c.follower == j) {
                None => rows.push((index(j).expect("a coordinate"), Q::int(1))),
                Some(c) => {
                    let r = index(c.leader).expect("leaders are coordinates");
                    rows.push((r, c.multiplier.clone()));
                    offsets[j] = c.offset.to_f64();
                    let (f, l) = (&robot.links[j], &robot.links[c.leader]);
                    let k = &c.multiplier;
                    match (f.q, l.q) {
                        (JointVar::Revolute { angle: af }, JointVar::Revolute { angle: al }) => {
                            let (cc, sc) = (&c.offset_trig.0, &c.offset_trig.1);
                            let (cl, sl) = (Poly::var(Var::cos(al)), Poly::var(Var::sin(al)));
                            let cos_f = &cl.scale(cc) - &sl.scale(&(k * sc));
                            let sin_f = &cl.scale(sc) + &sl.scale(&(k * cc));
                            subs.push((Var::cos(af), cos_f));
                            subs.push((Var::sin(af), sin_f));
                        }
                        (JointVar::Prismatic { d: df }, JointVar::Prismatic { d: dl }) => {
                            let d = &Poly::var(dl).scale(k) + &Poly::constant(c.offset.clone());
                            subs.push((df, d));
                        }
                        _ => unreachable!("the reader couples joints of one kind"),
                    }
                    subs.push((f.qd, Poly::var(l.qd).scale(k)));
                    subs.push((f.qdd, Poly::var(l.qdd).scale(k)));
                    let sign = if k.is_negative() {
                        Q::int(-1)
                    } else {
                        Q::int(1)
                    };
                    subs.push((f.sgn, Poly::var(l.sgn).scale(&sign)));
                }
            }
        }
        Some(Reduction {
            rows,
            offsets,
            dof: coords.len(),
            subs,
        })
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of links.
    pub fn n(&self) -> usize {
        self.rows.len()
    }

    /// Row j of A: (the coordinate joint j moves with, the factor k).
    pub fn row(&self, j: usize) -> (usize, &Q) {
        (self.rows[j].0, &self.rows[j].1)
    }

    /// `p` with the followers' variables in the leaders'.
    pub fn poly(&self, p: &Poly) -> Poly {
        if p.vars()
            .iter()
            .any(|v| self.subs.iter().any(|(s, _)| s == v))
        {
            p.subs_all(&self.subs)
        } else {
            p.clone()
        }
    }

    /// Aᵀ v (v over the links).
    pub fn vector(&self, v: &[Poly]) -> Vec<Poly> {
        let mut out = vec![Poly::zero(); self.dof];
        for (j, x) in v.iter().enumerate() {
            let (r, k) = self.row(j);
            out[r] += &self.poly(x).scale(k);
        }
        out
    }

    /// Aᵀ M A (M over the links × links).
    pub fn matrix(&self, m: &[Vec<Poly>]) -> Vec<Vec<Poly>> {
        self.columns(&self.rows(m))
    }

    /// Aᵀ M (M over the links × anything: a regressor).
    pub fn rows(&self, m: &[Vec<Poly>]) -> Vec<Vec<Poly>> {
        let width = m.first().map_or(0, Vec::len);
        let mut out = vec![vec![Poly::zero(); width]; self.dof];
        for (i, row) in m.iter().enumerate() {
            let (r, k) = self.row(i);
            for (c, x) in row.iter().enumerate() {
                out[r][c] += &self.poly(x).scale(k);
            }
        }
        out
    }

    /// M A (M over anything × the links: a Jacobian).
    pub fn columns(&self, m: &[Vec<Poly>]) -> Vec<Vec<Poly>> {
        m.iter()
            .map(|row| {
                let mut out = vec![Poly::zero(); self.dof];
                for (j, x) in row.iter().enumerate() {
                    let (s, k) = self.row(j);
                    out[s] += &self.poly(x).scale(k);
                }
                out
            })
            .collect()
    }

    /// c_r,ijk = Σ A_ai A_bj A_ck c_abc.
    pub fn tensor(&self, c: &[Vec<Vec<Poly>>]) -> Vec<Vec<Vec<Poly>>> {
        let d = self.dof;
        let mut out = vec![vec![vec![Poly::zero(); d]; d]; d];
        for (a, ca) in c.iter().enumerate() {
            let (i, ka) = self.row(a);
            for (b, cb) in ca.iter().enumerate() {
                let (j, kb) = self.row(b);
                for (cc, x) in cb.iter().enumerate() {
                    if x.is_zero() {
                        continue;
                    }
                    let (k, kc) = self.row(cc);
                    out[i][j][k] += &self.poly(x).scale(&(&(ka * kb) * kc));
                }
            }
        }
        out
    }

    /// The links' positions from the coordinates': q = A q_r + c.
    pub fn positions(&self, q: &[f64]) -> Vec<f64> {
        let aq = self.rates(q);
        aq.iter().zip(&self.offsets).map(|(x, c)| x + c).collect()
    }

    /// The links' rates from the coordinates': A q̇_r (or A q̈_r).
    pub fn rates(&self, qd: &[f64]) -> Vec<f64> {
        (0..self.n())
            .map(|j| {
                let (r, k) = self.row(j);
                k.to_f64() * qd[r]
            })
            .collect()
    }
}
