//! The regressor Y(q, q̇, q̈) built directly on the expression graph from the Newton–Euler
//! forward recursion, by projecting each link's wrench onto the joint axes.
//!
//! Link j's wrench about its origin O_j is linear in its standard parameters π_j (frame j):
//! f_j = m p̈_j + U_j (m r), n_j = I_O ω̇_j + ω_j × (I_O ω_j) + (m r) × p̈_j with Khalil's
//! U = [ω̇]× + [ω]×². Each parameter therefore has a unit wrench (f_k, n_k) computed once per
//! link. Joint i ≤ j feels link j's wrench through its unit twist S_i = (u, v) expressed at
//! O_j in frame j (u the axis, v the velocity of O_j for a unit joint rate), so
//! Y_{i,k} = u·n_k + v·f_k. The twists are carried forward link by link
//! (u' = Rᵀu, v' = Rᵀ(v + u × p)), one 6-vector per pair i ≤ j, instead of carrying the ten
//! columns of every link backward.

use super::graph::{Graph, Id, Input};
use super::lower::Leaves;
use super::rnea::{add, cross, dot, forward, mtv, u_times, zero, V};
use crate::error::Result;
use crate::regressor::{ParamKind, StdParam};
use crate::robot::{JointKind, Robot};

/// The regressor entries `cols[k][i]` = ∂τ_i/∂π_k for the standard parameters `params`
/// (of [`crate::regressor::Regressor`]), friction and rotor-inertia columns included.
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub fn regressor_columns(
    g: &mut Graph,
    leaves: &Leaves,
    robot: &Robot,
    params: &[StdParam],
) -> Result<Vec<Vec<Id>>> {
    let n = robot.n();
    let fw = forward(g, leaves, robot, true)?;
    let zero_v = zero(g);
    let (z, one) = (g.constant(0.0), g.constant(1.0));
    // twist[i][j]: joint i's unit twist at O_j in frame j (j ≥ i).
    let mut twist: Vec<Vec<(V, V)>> = vec![Vec::new(); n];
    for (i, tw) in twist.iter_mut().enumerate() {
        let k = &fw.links[i];
        let own = match robot.links[i].joint {
            JointKind::Revolute => {
                let v = match k.r_ao {
                    Some(rao) => cross(g, k.axis, rao),
                    None => zero_v,
                };
                (k.axis, v)
            }
            JointKind::Prismatic => (zero_v, k.axis),
        };
        tw.push(own);
        for j in i + 1..n {
            let (u, v) = tw[j - i - 1];
            let r = &fw.rot[j];
            let arm = cross(g, u, fw.pos[j]);
            let vp = add(g, v, arm);
            tw.push((mtv(g, r, u), mtv(g, r, vp)));
        }
    }
    let unit = |a: usize| -> V {
        let mut e = [z; 3];
        e[a] = one;
        e
    };
    let mut cols = Vec::with_capacity(params.len());
    for sp in params {
        let j = sp.link;
        let k = &fw.links[j];
        // The unit wrench (f, n) of this parameter at O_j, or a joint-local column.
        let wrench = |g: &mut Graph| -> Option<(V, V)> {
            use ParamKind as P;
            let inertia = |g: &mut Graph, a: usize, b: usize| {
                // E = e_a e_bᵀ + e_b e_aᵀ (or e_a e_aᵀ): n = E ω̇ + ω × (E ω).
                let mut ew = [z; 3];
                let mut ewd = [z; 3];
                ew[a] = k.w[b];
                ewd[a] = k.wd[b];
                if a != b {
                    ew[b] = k.w[a];
                    ewd[b] = k.wd[a];
                }
                let gyro = cross(g, k.w, ew);
                (zero_v, add(g, ewd, gyro))
            };
            let first = |g: &mut Graph, a: usize| {
                let e = unit(a);
                (u_times(g, k.w, k.wd, e), cross(g, e, k.acc))
            };
            Some(match sp.kind {
                P::XX => inertia(g, 0, 0),
                P::XY => inertia(g, 0, 1),
                P::XZ => inertia(g, 0, 2),
                P::YY => inertia(g, 1, 1),
                P::YZ => inertia(g, 1, 2),
                P::ZZ => inertia(g, 2, 2),
                P::MX => first(g, 0),
                P::MY => first(g, 1),
                P::MZ => first(g, 2),
                P::M => (k.acc, zero_v),
                P::IA | P::FV | P::FS => return None,
            })
        };
        let col: Vec<Id> = match wrench(g) {
            Some((f, m)) => (0..n)
                .map(|i| {
                    if i > j {
                        return z;
                    }
                    let (u, v) = twist[i][j - i];
                    let a = dot(g, u, m);
                    let b = dot(g, v, f);
                    g.add(a, b)
                })
                .collect(),
            None => {
                let x = match sp.kind {
                    ParamKind::IA => g.input(Input::Qdd(j as u32)),
                    ParamKind::FV => g.input(Input::Qd(j as u32)),
                    _ => g.input(Input::Sgn(j as u32)),
                };
                (0..n).map(|i| if i == j { x } else { z }).collect()
            }
        };
        cols.push(col);
    }
    Ok(cols)
}
