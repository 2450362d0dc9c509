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
use super::rnea::{add, cross, dot, forward, mtv, scale, u_times, zero, V};
use crate::error::Result;
use crate::regressor::{ParamKind, StdParam};
use crate::robot::{JointKind, Robot};

/// The regressor entries `cols[k][i]` = ∂τ_i/∂π_k for the standard parameters `params`
/// (of [`crate::regressor::Regressor`]), friction and rotor-inertia columns included.
/// `robot`'s inertial data must be linear in the parameters' symbols: the regressor's own
/// robot (each slot one symbol), or the same robot in other frames (each slot a constant
/// combination of one link's symbols). With `combine_first` a parameter's slot wrenches are
/// combined into one before the projections, else each slot is projected and the
/// projections combined (cheaper when slots are shared by several parameters).
///
/// # Errors
/// As [`Leaves::lower`], for a constant of the description without a value.
pub fn regressor_columns(
    g: &mut Graph,
    leaves: &Leaves,
    robot: &Robot,
    params: &[StdParam],
    combine_first: bool,
) -> Result<Vec<Vec<Id>>> {
    let n = robot.n();
    let fw = forward(g, leaves, robot, true)?;
    let zero_v = zero(g);
    let (z, one) = (g.constant(0.0), g.constant(1.0));
    // twist[i][j − i]: joint i's unit twist (axis u, velocity v of O_j) at O_j in frame j, j ≥ i.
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
    // The unit wrench (f, n) at O_j of each of link j's ten inertial slots.
    const SLOTS: [(usize, usize); 10] = [
        (0, 0),
        (0, 1),
        (0, 2),
        (1, 1),
        (1, 2),
        (2, 2),
        (3, 0),
        (3, 1),
        (3, 2),
        (4, 0),
    ];
    let slot_poly = |j: usize, s: (usize, usize)| -> &crate::poly::Poly {
        let l = &robot.links[j];
        match s {
            (3, a) => &l.first_moment[a],
            (4, _) => &l.mass,
            (a, b) => &l.inertia_origin[a][b],
        }
    };
    let slot_wrench = |g: &mut Graph, j: usize, s: (usize, usize)| -> (V, V) {
        let k = &fw.links[j];
        match s {
            (3, a) => {
                let e = unit(a);
                (u_times(g, k.w, k.wd, e), cross(g, e, k.acc))
            }
            (4, _) => (k.acc, zero_v),
            (a, b) => {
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
            }
        }
    };
    let mut cols = Vec::with_capacity(params.len());
    for sp in params {
        let local = match sp.kind {
            ParamKind::IA => Some(Input::Qdd(sp.link as u32)),
            ParamKind::FV => Some(Input::Qd(sp.link as u32)),
            ParamKind::FS => Some(Input::Sgn(sp.link as u32)),
            _ => None,
        };
        if let Some(input) = local {
            let x = g.input(input);
            cols.push((0..n).map(|i| if i == sp.link { x } else { z }).collect());
            continue;
        }
        // The parameter's wrench on every link whose inertial data depend on it (linearly).
        let mut col = vec![z; n];
        for j in 0..n {
            let mut terms = Vec::new();
            for s in SLOTS {
                let c = slot_poly(j, s).diff_var(sp.var);
                if !c.is_zero() {
                    terms.push((leaves.lower(g, &c)?, slot_wrench(g, j, s)));
                }
            }
            if terms.is_empty() {
                continue;
            }
            let project = |g: &mut Graph, i: usize, (f, m): (V, V)| {
                let (u, v) = twist[i][j - i];
                let a = dot(g, u, m);
                let b = dot(g, v, f);
                g.add(a, b)
            };
            if combine_first {
                // One wrench per parameter and link, projected once per joint.
                let (mut f, mut m) = (zero_v, zero_v);
                for &(c, (fs, ms)) in &terms {
                    let fs = scale(g, fs, c);
                    let ms = scale(g, ms, c);
                    f = add(g, f, fs);
                    m = add(g, m, ms);
                }
                for (i, y) in col.iter_mut().enumerate().take(j + 1) {
                    let t = project(g, i, (f, m));
                    *y = g.add(*y, t);
                }
            } else {
                // Each slot's wrench projected (shared by every parameter in that slot), then
                // combined.
                for (i, y) in col.iter_mut().enumerate().take(j + 1) {
                    for &(c, w) in &terms {
                        let t = project(g, i, w);
                        let t = g.mul(c, t);
                        *y = g.add(*y, t);
                    }
                }
            }
        }
        cols.push(col);
    }
    Ok(cols)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::regressor::Regressor;
    use crate::LoadOptions;

    /// Every projection variant (description frames or the equivalent modified-DH frames;
    /// wrenches combined first or not) gives the derivatives ∂τ/∂π of the Newton–Euler graph.
    #[test]
    fn projections_equal_newton_euler_derivatives() {
        for name in ["puma560", "stanford", "ur5", "planar2"] {
            let path = format!("{}/../robots/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
            let robot = Robot::from_file(&path, &LoadOptions::default()).unwrap();
            let values = robot.param_values(&[]).unwrap();
            let free: Vec<_> = robot
                .params
                .iter()
                .filter(|p| !p.substituted && !values.contains_key(&p.var))
                .map(|p| p.var)
                .collect();
            let reg = Regressor::new(&robot);
            let n = robot.n();
            let leaves = Leaves::new(&reg.robot, &values, &free).unwrap();
            let mut vars = free.clone();
            vars.extend(reg.params.iter().map(|p| p.var));
            let std_leaves = Leaves::new(&reg.robot, &values, &vars).unwrap();
            let mut ng = Graph::new();
            let tau =
                super::super::rnea::newton_euler(&mut ng, &std_leaves, &reg.robot, true, true)
                    .unwrap();
            let wrt: Vec<Input> = (0..reg.p())
                .map(|k| Input::Param((free.len() + k) as u32))
                .collect();
            let (dg, dcols) = ng.derivatives(&tau, &wrt);
            let flat = |c: &[Vec<Id>]| c.iter().flatten().copied().collect::<Vec<Id>>();
            let mut state = 0x9e37_79b9_7f4a_7c15u64;
            let mut rnd = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
            };
            let equiv = super::super::modified_equivalent(&reg.robot);
            for _ in 0..5 {
                let x: Vec<f64> = (0..4 * n + free.len()).map(|_| rnd()).collect();
                let mut input = |i: Input| match i {
                    Input::Cos(k) => x[k as usize].cos(),
                    Input::Sin(k) => x[k as usize].sin(),
                    Input::Q(k) => x[k as usize],
                    Input::Qd(k) => x[n + k as usize],
                    Input::Qdd(k) => x[2 * n + k as usize],
                    Input::Sgn(k) => x[3 * n + k as usize].signum(),
                    Input::Param(k) if (k as usize) < free.len() => x[4 * n + k as usize],
                    _ => 0.0,
                };
                let want = dg.eval(&flat(&dcols), &mut input);
                let scale = want.iter().fold(1.0f64, |a, b| a.max(b.abs()));
                for r in std::iter::once(&reg.robot).chain(equiv.as_ref()) {
                    for combine in [true, false] {
                        let mut g = Graph::new();
                        let cols =
                            regressor_columns(&mut g, &leaves, r, &reg.params, combine).unwrap();
                        let got = g.eval(&flat(&cols), &mut input);
                        for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                            assert!(
                                (a - b).abs() <= 1e-12 * scale,
                                "{name} (combine {combine}): column {} row {}: {a} vs {b}",
                                k / n,
                                k % n
                            );
                        }
                    }
                }
            }
        }
    }
}
