//! The derivatives of the dynamics on the expression graph: ∂τ/∂q and ∂τ/∂q̇, ∂g/∂q, B⁻¹ and
//! the forward dynamics' derivatives. Each is exact: forward-mode differentiation of the graph
//! the generator chose for τ or g (the chain rule enters at the trig-table leaves), an unrolled
//! LDLᵀ factorisation of the chosen B, and ∂q̈/∂x = −B⁻¹ ∂τ/∂x at q̈ = FD(q, q̇, τ).

use super::linear;
use crate::ir::graph::{Graph, Id, Input};
use crate::ir::{Func, Function};

/// The derivative of leaf `x` with respect to joint coordinate `j` (θ_j = q_j + offset):
/// ∂cos θ_j/∂q_j = −sin θ_j, ∂sin θ_j/∂q_j = cos θ_j, ∂q_j/∂q_j = 1; `None` for zero.
pub(crate) fn d_dq(g: &mut Graph, x: Input, j: usize) -> Option<Id> {
    let j = j as u32;
    match x {
        Input::Cos(i) if i == j => {
            let s = g.input(Input::Sin(i));
            Some(g.neg(s))
        }
        Input::Sin(i) if i == j => Some(g.input(Input::Cos(i))),
        Input::Q(i) if i == j => Some(g.constant(1.0)),
        _ => None,
    }
}

/// ∂q̇_j: one for q̇_j (sgn q̇ is piecewise constant: zero).
pub(super) fn d_dqd(g: &mut Graph, x: Input, j: usize) -> Option<Id> {
    (x == Input::Qd(j as u32)).then(|| g.constant(1.0))
}

/// The `n × n` Jacobians `[i][j] = ∂output_i/∂x_j` of `f`'s outputs with respect to each
/// family of variables in `seeds` (one per matrix), as `(graph, outputs)`: matrix after matrix,
/// each row-major.
pub(super) type Seed = fn(&mut Graph, Input, usize) -> Option<Id>;
pub(super) fn jacobians(f: &Function, n: usize, seeds: &[Seed]) -> (Graph, Vec<Id>) {
    let (g, d) = f.graph.directional(&f.outputs, n * seeds.len(), |g, x, k| {
        seeds[k / n](g, x, k % n)
    });
    let mut outs = Vec::with_capacity(n * n * seeds.len());
    for m in 0..seeds.len() {
        for i in 0..n {
            for j in 0..n {
                outs.push(d[m * n + j][i]);
            }
        }
    }
    (g, outs)
}

/// A function from a graph: pruned and folded again, then its linear forms shared.
fn finish(func: Func, doc: String, g: &Graph, outs: &[Id]) -> Function {
    let (g, outs) = g.substitute(outs, |_| None);
    let (graph, outputs) = linear::share_linear_forms(&g, &outs);
    Function {
        func,
        doc,
        graph,
        outputs,
    }
}

/// (∂τ/∂q, ∂τ/∂q̇): forward mode on the chosen τ graph, with ∂τ/∂q̇ also tried as 2C + F_v
/// (exact for the Christoffel form, c_ijk = c_ikj) from the chosen C and friction; the
/// cheaper is kept.
pub(super) fn inverse_dynamics_derivatives(
    tau: &Function,
    coriolis: &Function,
    friction: &Function,
    n: usize,
) -> Function {
    let about = Func::InverseDynamicsDerivatives.about();
    let (g, outs) = jacobians(tau, n, &[d_dq, d_dqd]);
    let forward = finish(
        Func::InverseDynamicsDerivatives,
        format!("{about}: forward-mode derivatives of the graph of `inverse_dynamics`."),
        &g,
        &outs,
    );
    // ∂τ/∂q from τ's graph, ∂τ/∂q̇ = 2C + ∂friction/∂q̇.
    let (fg, fd) = jacobians(friction, n, &[d_dqd]);
    let (mut g2, dq_outs) = jacobians(tau, n, &[d_dq]);
    let c = g2.import(&coriolis.graph, &coriolis.outputs, |g, x| g.input(x));
    let f = g2.import(&fg, &fd, |g, x| g.input(x));
    let two = g2.constant(2.0);
    let mut outs2 = dq_outs;
    for (c, f) in c.into_iter().zip(f) {
        let c2 = g2.mul(two, c);
        outs2.push(g2.add(c2, f));
    }
    let christoffel = finish(
        Func::InverseDynamicsDerivatives,
        format!(
            "{about}: ∂τ/∂q by forward-mode derivatives of the graph of `inverse_dynamics`, \
             ∂τ/∂q̇ = 2C + F_v with C from `coriolis`."
        ),
        &g2,
        &outs2,
    );
    if christoffel.ops().arith() < forward.ops().arith() {
        christoffel
    } else {
        forward
    }
}

/// ∂g/∂q: forward mode on the chosen g graph.
pub(super) fn gravity_jacobian(gravity: &Function, n: usize) -> Function {
    let (g, outs) = jacobians(gravity, n, &[d_dq]);
    finish(
        Func::GravityJacobian,
        format!(
            "{}: forward-mode derivatives of the graph of `gravity`.",
            Func::GravityJacobian.about()
        ),
        &g,
        &outs,
    )
}

/// B(q) from the chosen inertia function, imported into `g`: `b[i][j]` for `j ≤ i`.
fn import_inertia(g: &mut Graph, inertia: &Function, n: usize) -> Vec<Vec<Id>> {
    let ids = g.import(&inertia.graph, &inertia.outputs, |g, x| g.input(x));
    (0..n)
        .map(|i| (0..n).map(|j| ids[i * n + j.min(i)]).collect())
        .collect()
}

/// B⁻¹ from the unrolled LDLᵀ factorisation of the chosen B: B⁻¹ = L⁻ᵀ D⁻¹ L⁻¹.
pub(super) fn inertia_inverse(inertia: &Function, n: usize, tree: bool) -> Function {
    let mut g = Graph::new();
    let b = import_inertia(&mut g, inertia, n);
    let f = Ldlt::factor(&mut g, &b, tree);
    let inv = f.inverse(&mut g);
    let outs: Vec<Id> = inv.into_iter().flatten().collect();
    finish(
        Func::InertiaInverse,
        format!(
            "{}, as L⁻ᵀ D⁻¹ L⁻¹ from an unrolled LDLᵀ factorisation of B from `inertia` (no \
             pivoting: B is positive definite).",
            Func::InertiaInverse.about()
        ),
        &g,
        &outs,
    )
}

/// (∂q̈/∂q, ∂q̈/∂q̇, B⁻¹) at q̈ = FD(q, q̇, τ), all from one LDLᵀ factorisation of the chosen
/// B: q̈ = B⁻¹(τ − τ(q, q̇, 0)), then −B⁻¹ ∂τ/∂x with ∂τ/∂x evaluated at that q̈: either as
/// the product of B⁻¹ with each column (a chain's dense factor: n² per column) or by a solve
/// with the factors per column (a tree's sparse factor: twice its non-zeros), whichever
/// needs fewer operations.
pub(super) fn forward_dynamics_derivatives(
    inertia: &Function,
    tau: &Function,
    dtau: &Function,
    n: usize,
    tree: bool,
) -> Function {
    let product = forward_dynamics_derivatives_by(inertia, tau, dtau, n, tree, false);
    if !tree {
        return product;
    }
    let solved = forward_dynamics_derivatives_by(inertia, tau, dtau, n, tree, true);
    if solved.ops().arith() < product.ops().arith() {
        solved
    } else {
        product
    }
}

fn forward_dynamics_derivatives_by(
    inertia: &Function,
    tau: &Function,
    dtau: &Function,
    n: usize,
    tree: bool,
    solve: bool,
) -> Function {
    let mut g = Graph::new();
    let b = import_inertia(&mut g, inertia, n);
    let bias = g.import(&tau.graph, &tau.outputs, |g, x| match x {
        Input::Qdd(_) => g.constant(0.0),
        x => g.input(x),
    });
    let rhs: Vec<Id> = bias
        .into_iter()
        .enumerate()
        .map(|(i, x)| {
            let t = g.input(Input::Tau(i as u32));
            g.sub(t, x)
        })
        .collect();
    let f = Ldlt::factor(&mut g, &b, tree);
    let qdd = f.solve(&mut g, &rhs);
    let d = g.import(&dtau.graph, &dtau.outputs, |g, x| match x {
        Input::Qdd(i) => qdd[i as usize],
        x => g.input(x),
    });
    let inv = f.inverse(&mut g);
    let mut outs = vec![Id::UNSET; 2 * n * n];
    for m in 0..2 {
        if solve {
            for j in 0..n {
                let col: Vec<Id> = (0..n).map(|k| d[m * n * n + k * n + j]).collect();
                for (i, xi) in f.solve(&mut g, &col).into_iter().enumerate() {
                    outs[m * n * n + i * n + j] = g.neg(xi);
                }
            }
            continue;
        }
        for i in 0..n {
            for j in 0..n {
                let terms: Vec<Id> = (0..n)
                    .map(|k| g.mul(inv[i][k], d[m * n * n + k * n + j]))
                    .collect();
                let s = g.sum(terms);
                outs[m * n * n + i * n + j] = g.neg(s);
            }
        }
    }
    outs.extend(inv.into_iter().flatten());
    finish(
        Func::ForwardDynamicsDerivatives,
        format!(
            "{}: q̈ and B⁻¹ from one unrolled LDLᵀ factorisation of B from `inertia`, \
             ∂τ/∂x from `inverse_dynamics_derivatives` at that q̈{}.",
            Func::ForwardDynamicsDerivatives.about(),
            if solve {
                ", −B⁻¹ ∂τ/∂x by a solve with the factors per column"
            } else {
                ""
            }
        ),
        &g,
        &outs,
    )
}

/// An unrolled LDLᵀ factorisation B = L D Lᵀ in a graph (no pivoting: B is positive definite):
/// `l[i][k]` = L_ik for k < i, `inv[k]` = 1/d_k. For a tree it factors B with its joints in
/// reverse order (leaves first), Featherstone's LTDL B = Lᵀ D L: eliminating a joint then
/// touches only the joints it hangs from, so the zeros between branches stay zero (the graph
/// folds the products with them) and nothing fills in.
pub(super) struct Ldlt {
    l: Vec<Vec<Id>>,
    inv: Vec<Id>,
    reversed: bool,
}

impl Ldlt {
    /// Factors B, reading `b[i][j]` for `j ≤ i`; `tree`: leaves first (see [`Ldlt`]).
    pub(super) fn factor(g: &mut Graph, b: &[Vec<Id>], tree: bool) -> Ldlt {
        if tree {
            let n = b.len();
            // B' = P B P (P the reversal): its lower triangle is B's upper one, b[j][i].
            let rb: Vec<Vec<Id>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| {
                            if j <= i {
                                b[n - 1 - j][n - 1 - i]
                            } else {
                                Id::UNSET
                            }
                        })
                        .collect()
                })
                .collect();
            let Ldlt { l, inv, .. } = Self::factor(g, &rb, false);
            return Ldlt {
                l,
                inv,
                reversed: true,
            };
        }
        let n = b.len();
        let mut l = vec![vec![Id::UNSET; n]; n];
        // ld[i][k] = L_ik d_k.
        let mut ld = vec![vec![Id::UNSET; n]; n];
        let mut inv = vec![Id::UNSET; n];
        let one = g.constant(1.0);
        for j in 0..n {
            let mut d = b[j][j];
            for k in 0..j {
                let t = g.mul(l[j][k], ld[j][k]);
                d = g.sub(d, t);
            }
            inv[j] = g.div(one, d);
            for i in j + 1..n {
                let mut x = b[i][j];
                for k in 0..j {
                    let t = g.mul(l[i][k], ld[j][k]);
                    x = g.sub(x, t);
                }
                ld[i][j] = x;
                l[i][j] = g.mul(x, inv[j]);
            }
        }
        Ldlt {
            l,
            inv,
            reversed: false,
        }
    }

    /// x = B⁻¹ rhs (B x = r is B' (P x) = P r for the reversed factorisation).
    pub(super) fn solve(&self, g: &mut Graph, rhs: &[Id]) -> Vec<Id> {
        if self.reversed {
            let r: Vec<Id> = rhs.iter().rev().copied().collect();
            let mut x = self.solve_factored(g, &r);
            x.reverse();
            return x;
        }
        self.solve_factored(g, rhs)
    }

    /// B⁻¹ (P B'⁻¹ P for the reversed factorisation).
    pub(super) fn inverse(&self, g: &mut Graph) -> Vec<Vec<Id>> {
        let m = self.inverse_factored(g);
        if !self.reversed {
            return m;
        }
        let n = m.len();
        (0..n)
            .map(|i| (0..n).map(|j| m[n - 1 - i][n - 1 - j]).collect())
            .collect()
    }

    /// x = (L D Lᵀ)⁻¹ rhs: forward substitution, scaling, back substitution.
    fn solve_factored(&self, g: &mut Graph, rhs: &[Id]) -> Vec<Id> {
        let (l, inv, n) = (&self.l, &self.inv, self.inv.len());
        let mut y = vec![Id::UNSET; n];
        for i in 0..n {
            let mut x = rhs[i];
            for k in 0..i {
                let t = g.mul(l[i][k], y[k]);
                x = g.sub(x, t);
            }
            y[i] = x;
        }
        let mut out = vec![Id::UNSET; n];
        for i in (0..n).rev() {
            let mut x = g.mul(y[i], inv[i]);
            for k in i + 1..n {
                let t = g.mul(l[k][i], out[k]);
                x = g.sub(x, t);
            }
            out[i] = x;
        }
        out
    }

    /// (L D Lᵀ)⁻¹ = Wᵀ D⁻¹ W with W = L⁻¹ (unit lower triangular), symmetric: the upper
    /// triangle is the lower one's nodes.
    fn inverse_factored(&self, g: &mut Graph) -> Vec<Vec<Id>> {
        let (l, inv, n) = (&self.l, &self.inv, self.inv.len());
        let (zero, one) = (g.constant(0.0), g.constant(1.0));
        // w[i][j] = W_ij for j ≤ i: W_ii = 1, W_ij = −Σ_{j ≤ k < i} L_ik W_kj.
        let mut w = vec![vec![zero; n]; n];
        for j in 0..n {
            w[j][j] = one;
            for i in j + 1..n {
                let terms: Vec<Id> = (j..i).map(|k| g.mul(l[i][k], w[k][j])).collect();
                let s = g.sum(terms);
                w[i][j] = g.neg(s);
            }
        }
        // wd[k][j] = W_kj / d_k.
        let wd: Vec<Vec<Id>> = (0..n)
            .map(|k| (0..=k).map(|j| g.mul(w[k][j], inv[k])).collect())
            .collect();
        let mut m = vec![vec![zero; n]; n];
        for i in 0..n {
            for j in 0..=i {
                // (B⁻¹)_ij = Σ_{k ≥ i} W_ki W_kj / d_k.
                let terms: Vec<Id> = (i..n).map(|k| g.mul(w[k][i], wd[k][j])).collect();
                m[i][j] = g.sum(terms);
                m[j][i] = m[i][j];
            }
        }
        m
    }
}
