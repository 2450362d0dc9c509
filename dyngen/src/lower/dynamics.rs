//! The candidates of B, g, C, τ and T: the Newton–Euler and composite-rigid-body graphs of
//! each robot form against Horner on the closed forms, the cheapest kept.

use super::horner::Leaves;
use super::{build, in_function, mat_of, Forms, Ingredients, HORNER_MAX_TERMS, NOT_DERIVED};
use super::{crba, linear, rnea};
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input};
use crate::ir::{Func, Function};
use crate::poly::Poly;
use crate::robot::Robot;

/// Whether the closed forms `polys` are too long for Horner to compete with a graph of
/// `graph_ops` operations: more than [`HORNER_MAX_TERMS`] terms in all and more than eight
/// per graph operation (Horner has never been measured below a fifth of an operation per
/// term on the robots in `robots/`). Skipping them saves the lowering its longest step.
pub(super) fn too_long_for_horner(polys: &[&Poly], graph_ops: usize) -> Option<usize> {
    let terms: usize = polys.iter().map(|p| p.len()).sum();
    (terms > HORNER_MAX_TERMS && terms > 8 * graph_ops).then_some(terms)
}

/// The Newton–Euler inverse dynamics or Horner on the expanded closed forms, whichever needs
/// fewer operations (the graph on ties), documented with both counts.
pub(super) fn choose_inverse_dynamics(
    mut ne: Function,
    ne_ops: usize,
    mut closed: Function,
    closed_ops: usize,
    id_label: &str,
) -> Function {
    if ne_ops <= closed_ops {
        ne.doc = format!(
            "Inverse dynamics τ = B(q) q̈ + C(q, q̇) q̇ + g(q) + friction {id_label} ({ne_ops} \
             + − × ÷; the expanded closed forms would need {closed_ops})."
        );
        ne
    } else {
        closed.doc = format!(
            "Inverse dynamics τ = B(q) q̈ + C(q, q̇) q̇ + g(q) + friction from the expanded \
             closed forms ({closed_ops} + − × ÷; the Newton–Euler graph would need {ne_ops})."
        );
        closed
    }
}

/// The cheapest graph candidate of each output family [B, g, C, τ, T] over the robot forms:
/// B, g and C read off the Newton–Euler graph (B = ∂τ/∂q̈; g = τ(q, 0, 0); C = ½ ∂(C q̇)/∂q̇,
/// exact for the Christoffel form since c_ijk = c_ikj) or, for B, by the composite rigid
/// bodies; `None` for a robot with coupled joints.
pub(super) fn graph_candidates(
    ing: &Ingredients<'_>,
    forms: &Forms,
) -> Result<Families<Option<Candidate>>> {
    let (robot, leaves) = (ing.robot, &ing.leaves);
    let forms: Vec<(&Robot, &'static str)> = std::iter::once((robot, ""))
        .filter(|_| !ing.coupled)
        .chain(forms.base.as_ref().map(|r| (r, " in base-parameter form")))
        .chain(forms.equiv.as_ref().map(|r| (r, " in modified-DH frames")))
        .chain(
            forms
                .equiv_base
                .as_ref()
                .map(|r| (r, " in modified-DH frames and base-parameter form")),
        )
        .collect();
    // Each form's candidates, the forms in parallel (in order: ties keep the first).
    let mut candidates: Families<Vec<Candidate>> = Families::default();
    for form in crate::par::map(&forms, |&(r, label)| form_candidates(leaves, r, label)) {
        candidates.append(form?);
    }
    Ok(candidates.map(|mut list| pick_cheapest(&mut list)))
}

/// The candidate with the fewest `+ − × ÷` (the first on ties), taken out of `list`.
pub(super) fn pick_cheapest(list: &mut Vec<Candidate>) -> Option<Candidate> {
    let k = (0..list.len()).min_by_key(|&k| list[k].arith())?;
    Some(list.swap_remove(k))
}

/// B, g, C and T: Horner on the closed forms or the cheapest graph, whichever needs fewer
/// operations.
pub(super) fn dynamics_functions(
    ing: &Ingredients<'_>,
    Families {
        inertia: inertia_ne,
        gravity: gravity_ne,
        coriolis: coriolis_ne,
        kinetic: kinetic_ne,
        ..
    }: Families<Option<Candidate>>,
) -> Result<Vec<Function>> {
    let Ingredients {
        leaves,
        closed_forms,
        ..
    } = ing;
    let mut fs = Vec::new();
    for (func, polys, ne) in [
        (
            Func::Inertia,
            closed_forms.as_ref().map(|c| mat_of(&c.model.b)),
            inertia_ne,
        ),
        (
            Func::Gravity,
            closed_forms.as_ref().map(|c| c.model.g.iter().collect()),
            gravity_ne,
        ),
        (
            Func::Coriolis,
            closed_forms.as_ref().map(|c| mat_of(&c.model.c)),
            coriolis_ne,
        ),
        (
            Func::KineticEnergy,
            closed_forms.as_ref().map(|c| vec![&c.model.kinetic]),
            kinetic_ne,
        ),
    ] {
        let doc = func.about();
        let Some(Candidate {
            graph: g,
            outputs: outs,
            how: label,
        }) = ne
        else {
            let polys = polys.expect("closed forms where there is no graph");
            let mut c = build(leaves, func, "", &polys)?;
            c.doc = format!(
                "{doc}, by Horner on the closed form ({} + − × ÷).",
                c.ops().arith()
            );
            fs.push(c);
            continue;
        };
        let mut ne = Function {
            func,
            doc: String::new(),
            graph: g,
            outputs: outs,
        };
        let ne_ops = ne.ops().arith();
        let Some(polys) = polys else {
            ne.doc = format!("{doc}, {label} ({ne_ops} + − × ÷; {NOT_DERIVED}).");
            fs.push(ne);
            continue;
        };
        if let Some(terms) = too_long_for_horner(&polys, ne_ops) {
            ne.doc = format!(
                "{doc}, {label} ({ne_ops} + − × ÷; the closed form has {terms} terms, too many \
                 for Horner to compete)."
            );
            fs.push(ne);
            continue;
        }
        let closed = build(leaves, func, "", &polys)?;
        let closed_ops = closed.ops().arith();
        if ne_ops < closed_ops {
            ne.doc = format!(
                "{doc}, {label} ({ne_ops} + − × ÷; Horner on the closed form would need \
                 {closed_ops})."
            );
            fs.push(ne);
        } else {
            let mut c = closed;
            c.doc = format!(
                "{doc}, by Horner on the closed form ({closed_ops} + − × ÷; {label} it would \
                 need {ne_ops})."
            );
            fs.push(c);
        }
    }
    Ok(fs)
}

/// Inverse dynamics: the customised Newton–Euler graph or the expanded closed forms,
/// whichever needs fewer operations (measured).
pub(super) fn inverse_dynamics_function(
    ing: &Ingredients<'_>,
    id_ne: Option<Candidate>,
) -> Result<Function> {
    let Ingredients {
        leaves,
        closed_forms,
        ..
    } = ing;
    let tau_doc = Func::InverseDynamics.about();
    let chosen = match id_ne {
        None => {
            let tau = &closed_forms
                .as_ref()
                .expect("closed forms where there is no graph")
                .tau;
            let mut c = build(
                leaves,
                Func::InverseDynamics,
                "",
                &tau.iter().collect::<Vec<_>>(),
            )?;
            c.doc = format!(
                "{tau_doc} from the expanded closed forms ({} + − × ÷).",
                c.ops().arith()
            );
            c
        }
        Some(Candidate {
            graph: id_graph,
            outputs: id_out,
            how: id_label,
        }) => {
            let mut ne = Function {
                func: Func::InverseDynamics,
                doc: String::new(),
                graph: id_graph,
                outputs: id_out,
            };
            let ne_ops = ne.ops().arith();
            let tau_polys = closed_forms
                .as_ref()
                .map(|c| c.tau.iter().collect::<Vec<_>>());
            let chosen = match tau_polys {
                None => {
                    ne.doc = format!("{tau_doc} {id_label} ({ne_ops} + − × ÷; {NOT_DERIVED}).");
                    ne
                }
                Some(tau_polys) => match too_long_for_horner(&tau_polys, ne_ops) {
                    Some(terms) => {
                        ne.doc = format!(
                            "{tau_doc} {id_label} ({ne_ops} + − × ÷; the expanded closed forms have {terms} \
                             terms, too many for Horner to compete)."
                        );
                        ne
                    }
                    None => {
                        let closed = build(leaves, Func::InverseDynamics, "", &tau_polys)?;
                        let closed_ops = closed.ops().arith();
                        choose_inverse_dynamics(ne, ne_ops, closed, closed_ops, &id_label)
                    }
                },
            };
            chosen
        }
    };
    Ok(chosen)
}

/// A candidate graph for an output family.
pub(super) struct Candidate {
    /// The graph.
    pub(super) graph: Graph,
    /// Its outputs, row-major.
    pub(super) outputs: Vec<Id>,
    /// How it was built, as the function's doc says it ("by the composite-rigid-body
    /// algorithm on the expression graph").
    pub(super) how: String,
}

impl Candidate {
    fn new(graph: Graph, outputs: Vec<Id>, how: String) -> Candidate {
        Candidate {
            graph,
            outputs,
            how,
        }
    }

    /// Its `+ − × ÷`.
    fn arith(&self) -> usize {
        self.graph.count(&self.outputs).arith()
    }
}

/// One value for each output family of the model's graphs: B, g, C, τ and T.
#[derive(Default)]
pub(super) struct Families<T> {
    /// B, `inertia`.
    pub(super) inertia: T,
    /// g, `gravity`.
    pub(super) gravity: T,
    /// C, `coriolis`.
    pub(super) coriolis: T,
    /// τ, `inverse_dynamics`.
    pub(super) inverse: T,
    /// T, `kinetic_energy`.
    pub(super) kinetic: T,
}

impl<T> Families<T> {
    /// `f` of each family's value.
    fn map<U>(self, mut f: impl FnMut(T) -> U) -> Families<U> {
        Families {
            inertia: f(self.inertia),
            gravity: f(self.gravity),
            coriolis: f(self.coriolis),
            inverse: f(self.inverse),
            kinetic: f(self.kinetic),
        }
    }
}

impl<T> Families<Vec<T>> {
    /// Each family's list followed by `other`'s.
    fn append(&mut self, other: Families<Vec<T>>) {
        self.inertia.extend(other.inertia);
        self.gravity.extend(other.gravity);
        self.coriolis.extend(other.coriolis);
        self.inverse.extend(other.inverse);
        self.kinetic.extend(other.kinetic);
    }
}

/// The Newton–Euler and composite-rigid-body candidates of one robot form (`label` says which)
/// for [B, g, C, τ, T]: B, g and C read off the Newton–Euler graph, B also by the composite
/// rigid bodies, τ by the customised Newton–Euler algorithm, T from the link velocities.
pub(super) fn form_candidates(
    leaves: &Leaves,
    r: &Robot,
    label: &str,
) -> Result<Families<Vec<Candidate>>> {
    let nn = r.dof() as u32;
    let n = r.dof();
    let mut out: Families<Vec<Candidate>> = Families::default();
    let mut ne_g = Graph::sharing_negated_differences();
    let ne_tau = rnea::newton_euler(&mut ne_g, leaves, r, rnea::Terms::RIGID)
        .map_err(in_function("gravity"))?;
    let mut ne_v = Graph::sharing_negated_differences();
    let ne_vel = rnea::newton_euler(&mut ne_v, leaves, r, rnea::Terms::MOTION)
        .map_err(in_function("coriolis"))?;
    let inertia_ne = {
        let wrt: Vec<Input> = (0..nn).map(Input::Qdd).collect();
        let (g, cols) = ne_g.derivatives(&ne_tau, &wrt);
        let outs: Vec<Id> = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| cols[j][i])
            .collect();
        g.substitute(&outs, |i| {
            matches!(i, Input::Qd(_) | Input::Qdd(_)).then_some(0.0)
        })
    };
    let gravity_ne = ne_g.substitute(&ne_tau, |i| {
        matches!(i, Input::Qd(_) | Input::Qdd(_)).then_some(0.0)
    });
    let coriolis_ne = {
        let (v, vout) = ne_v.substitute(&ne_vel, |i| matches!(i, Input::Qdd(_)).then_some(0.0));
        let wrt: Vec<Input> = (0..nn).map(Input::Qd).collect();
        let (mut g, cols) = v.derivatives(&vout, &wrt);
        let half = g.constant(0.5);
        let outs: Vec<Id> = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| cols[j][i])
            .collect::<Vec<_>>()
            .into_iter()
            .map(|d| g.mul(half, d))
            .collect();
        g.substitute(&outs, |_| None)
    };
    let mut ke_g = Graph::sharing_negated_differences();
    let ke = rnea::kinetic_energy(&mut ke_g, leaves, r).map_err(in_function("kinetic_energy"))?;
    let (ke_g, ke) = ke_g.substitute(&[ke], |_| None);
    let (ke_g, ke) = linear::share_linear_forms(&ke_g, &ke);
    out.kinetic.push(Candidate::new(
        ke_g,
        ke,
        format!("from the link velocities of the Newton–Euler forward recursion{label}"),
    ));
    let mut id_g = Graph::sharing_negated_differences();
    let id_out = rnea::newton_euler(&mut id_g, leaves, r, rnea::Terms::ALL)
        .map_err(in_function("inverse_dynamics"))?;
    let mut crba_g = Graph::sharing_negated_differences();
    let crba_out =
        crba::composite_rigid_body(&mut crba_g, leaves, r).map_err(in_function("inertia"))?;
    let crba_out = crba_g.substitute(&crba_out, |_| None);
    let crba_out = linear::share_linear_forms(&crba_out.0, &crba_out.1);
    out.inertia.push(Candidate::new(
        crba_out.0,
        crba_out.1,
        format!("by the composite-rigid-body algorithm on the expression graph{label}"),
    ));
    let read_off = format!("read off the customised Newton–Euler graph{label}");
    for (list, (g, outs), method) in [
        (&mut out.inertia, inertia_ne, read_off.clone()),
        (&mut out.gravity, gravity_ne, read_off.clone()),
        (&mut out.coriolis, coriolis_ne, read_off),
        (
            &mut out.inverse,
            (id_g, id_out),
            format!(
                "by the customised recursive Newton–Euler algorithm on the expression \
                 graph{label}"
            ),
        ),
    ] {
        let (g, outs) = linear::share_linear_forms(&g, &outs);
        list.push(Candidate::new(g, outs, method));
    }
    Ok(out)
}
