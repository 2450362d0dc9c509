//! The regressors Y and Y_b, the base-parameter map π_b = K π and the parameter vectors π
//! and π_b: Horner on the expanded columns, the derivatives ∂τ/∂π of the Newton–Euler graph,
//! or the projections of the links' unit wrenches onto the joint twists, the cheapest kept.

use super::dynamics::too_long_for_horner;
use super::horner::Leaves;
use super::regressor_ne::Combine;
use super::{build, in_function, mat_of, Ingredients, SEARCH_MAX_JOINTS};
use super::{linear, regressor_ne, rnea};
use crate::error::Result;
use crate::ir::graph::{Graph, Id, Input};
use crate::ir::{Func, Function};
use crate::poly::Poly;
use crate::robot::Robot;

/// The regressors Y and Y_b: Horner on the expanded columns, the derivatives ∂τ/∂π of the
/// Newton–Euler graph, or the projections of the links' unit wrenches onto the joint twists,
/// whichever needs fewest operations.
pub(super) fn regressor_functions(ing: &Ingredients<'_>) -> Result<Vec<Function>> {
    if ing.coupled {
        return coupled_regressors(ing);
    }
    let (reg, bp) = (&ing.reg, &ing.bp);
    let families = [
        RegressorFamily {
            func: Func::Regressor,
            polys: mat_of(&reg.y),
            columns: (0..reg.p()).collect(),
        },
        RegressorFamily {
            func: Func::BaseRegressor,
            polys: mat_of(&bp.yb),
            columns: bp.params.iter().map(|b| b.std).collect(),
        },
    ];
    let derivatives = regressor_derivatives(ing)?;
    let searched = regressor_searches(ing, &families)?;
    families
        .iter()
        .zip(searched)
        .map(|(family, found)| {
            let ne = derivative_candidate(ing, &derivatives, family);
            pick_regressor(ing, family, ne, found)
        })
        .collect()
}

/// One of the regressors: the function, its expanded columns (empty where they are not
/// derived) and the standard parameters of its columns.
pub(super) struct RegressorFamily<'a> {
    func: Func,
    polys: Vec<&'a Poly>,
    columns: Vec<usize>,
}

/// A projection candidate of a regressor family.
pub(super) struct Projection<'a> {
    /// The graph.
    graph: Graph,
    /// Its columns: `cols[k][i]` = ∂τ_i/∂π_k.
    cols: Vec<Vec<Id>>,
    /// How its meeting frames were chosen, as the doc says it ("" or " in the equivalent
    /// modified-DH frames").
    frames: &'a str,
}

/// What the parallel step found for one regressor family: its projections (one per search
/// setting, in order) and its Horner form where that was built.
pub(super) struct Searched<'a> {
    /// The projection candidates.
    pub(super) projections: Vec<Projection<'a>>,
    /// Horner on the expanded columns.
    pub(super) horner: Option<Function>,
}

/// A robot with coupled joints: the reduced regressor's closed forms, by Horner.
pub(super) fn coupled_regressors(ing: &Ingredients<'_>) -> Result<Vec<Function>> {
    [
        (Func::Regressor, mat_of(&ing.reg.y)),
        (Func::BaseRegressor, mat_of(&ing.bp.yb)),
    ]
    .into_iter()
    .map(|(func, polys)| {
        let mut c = build(&ing.leaves, func, "", &polys)?;
        c.doc = format!(
            "{}, by Horner on the expanded columns ({} + − × ÷).",
            func.about(),
            c.ops().arith()
        );
        Ok(c)
    })
    .collect()
}

/// The derivatives ∂τ/∂π of the Newton–Euler graph run with the standard parameters as inputs
/// (τ is linear in them): the graph and `cols[k][i]` = ∂τ_i/∂π_k.
pub(super) fn regressor_derivatives(ing: &Ingredients<'_>) -> Result<(Graph, Vec<Vec<Id>>)> {
    let (reg, free_vars) = (&ing.reg, &ing.free_vars);
    let std_leaves = {
        let mut vars = free_vars.clone();
        vars.extend(reg.params.iter().map(|p| p.var));
        Leaves::new(&reg.robot, &ing.values, &vars)?
    };
    let mut ne_graph = Graph::new();
    let ne_tau = rnea::newton_euler(&mut ne_graph, &std_leaves, &reg.robot, rnea::Terms::ALL)
        .map_err(in_function("regressor"))?;
    let wrt: Vec<Input> = (0..reg.p())
        .map(|k| Input::Param((free_vars.len() + k) as u32))
        .collect();
    Ok(ne_graph.derivatives(&ne_tau, &wrt))
}

/// The derivative candidate of a family: its columns of ∂τ/∂π.
pub(super) fn derivative_candidate(
    ing: &Ingredients<'_>,
    (dgraph, cols): &(Graph, Vec<Vec<Id>>),
    family: &RegressorFamily<'_>,
) -> Function {
    let outs: Vec<Id> = entries(ing.robot.dof(), &family.columns, cols);
    let (graph, outputs) = dgraph.substitute(&outs, |_| None);
    Function {
        func: family.func,
        doc: String::new(),
        graph,
        outputs,
    }
}

/// The family's entries (row i, column k) of `cols[k][i]`, row-major.
pub(super) fn entries(n: usize, columns: &[usize], cols: &[Vec<Id>]) -> Vec<Id> {
    (0..n)
        .flat_map(|i| columns.iter().map(move |&k| cols[k][i]))
        .collect()
}

/// The projection candidates of every family (each link's unit wrenches projected onto the
/// joint twists, in meeting frames chosen for the family's columns: the description's frames,
/// and for a standard-DH robot also the equivalent modified-DH frames, whose inertial data are
/// constant combinations of the same parameters), and its Horner form where it is short
/// enough to be built whatever the searches find: all run in parallel.
pub(super) fn regressor_searches<'f>(
    ing: &Ingredients<'_>,
    families: &[RegressorFamily<'_>],
) -> Result<Vec<Searched<'f>>> {
    let reg = &ing.reg;
    let n = ing.robot.dof();
    let reg_equiv = reg.robot.modified_equivalent();
    // (frames, label, combine first): the greedy searches of the meeting frames.
    let settings: Vec<(&Robot, &'f str, Combine)> = std::iter::once((&reg.robot, ""))
        .chain(
            reg_equiv
                .as_ref()
                .map(|r| (r, " in the equivalent modified-DH frames")),
        )
        .flat_map(|(r, label)| {
            [Combine::SlotsFirst, Combine::ProjectionsAfter].map(|combine| (r, label, combine))
        })
        // The projections follow one chain of frames; a tree's regressor is ∂τ/∂π or Horner.
        .filter(|(r, _, _)| r.is_chain())
        .collect();
    // The Horner forms first: they are the longest jobs, and the searches fill in around them.
    let closed: Vec<bool> = families
        .iter()
        .map(|f| !f.polys.is_empty() && too_long_for_horner(&f.polys, 0).is_none())
        .collect();
    let jobs: Vec<(usize, Option<usize>)> = (0..families.len())
        .filter(|&f| closed[f])
        .map(|f| (f, None))
        .chain((0..families.len()).flat_map(|f| (0..settings.len()).map(move |k| (f, Some(k)))))
        .collect();
    let mut done: Vec<Option<Result<Job<'f>>>> = crate::par::map(&jobs, |&(f, setting)| {
        let family = &families[f];
        match setting {
            Some(k) => {
                let (r, label, combine) = settings[k];
                let mut pg = Graph::sharing_negated_differences();
                // The greedy search of the meeting frames costs about n⁴ trials: long chains
                // meet in the joints' own frames.
                let search = (n <= SEARCH_MAX_JOINTS).then_some(family.columns.as_slice());
                regressor_ne::regressor_columns(
                    &mut pg,
                    &ing.leaves,
                    r,
                    &reg.params,
                    combine,
                    search,
                )
                .map(|pc| Job::Projected(pg, pc, label))
            }
            None => build(&ing.leaves, family.func, "", &family.polys).map(Job::Closed),
        }
    })
    .into_iter()
    .map(Some)
    .collect();
    // Each family's settings in order, then its Horner form: the first error as in a
    // sequential run. Each result goes where its kind says.
    let mut out: Vec<Searched<'f>> = families
        .iter()
        .map(|_| Searched {
            projections: Vec::new(),
            horner: None,
        })
        .collect();
    let sequential = (0..families.len()).flat_map(|f| {
        (0..settings.len())
            .map(move |k| (f, Some(k)))
            .chain(closed[f].then_some((f, None)))
    });
    for job in sequential {
        let k = jobs.iter().position(|&j| j == job).expect("a job");
        let searched = &mut out[job.0];
        match done[k].take().expect("each job's result taken once")? {
            Job::Projected(graph, cols, frames) => searched.projections.push(Projection {
                graph,
                cols,
                frames,
            }),
            Job::Closed(c) => searched.horner = Some(c),
        }
    }
    Ok(out)
}

/// The cheaper of a family's graph candidates, and its `+ − × ÷`.
struct Chosen {
    f: Function,
    ops: usize,
}

/// The cheapest regressor of a family: the derivatives ∂τ/∂π, the cheapest projection, or
/// Horner on the expanded columns (where they are derived and short enough), documented with
/// the others' counts.
pub(super) fn pick_regressor(
    ing: &Ingredients<'_>,
    family: &RegressorFamily<'_>,
    mut ne: Function,
    found: Searched<'_>,
) -> Result<Function> {
    let Searched {
        projections,
        horner: closed,
    } = found;
    let (func, polys) = (family.func, &family.polys);
    let doc = func.about();
    let n = ing.robot.dof();
    let (projected, plabel) = projections
        .iter()
        .map(|p| {
            let pouts = entries(n, &family.columns, &p.cols);
            let (pg, pouts) = p.graph.substitute(&pouts, |_| None);
            let f = Function {
                func,
                doc: String::new(),
                graph: pg,
                outputs: pouts,
            };
            (f, p.frames)
        })
        .min_by_key(|(f, _)| f.ops().arith())
        .map_or((None, ""), |(f, l)| (Some(f), l));
    // Every standard parameter must have gone (τ is linear in them).
    let std_left = ne.graph.uses(
        &ne.outputs,
        |i| matches!(i, Input::Param(k) if k as usize >= ing.free_vars.len()),
    );
    let ne_ops = ne.ops().arith();
    let mut best = match projected {
        // A tree: no chain of frames to project along.
        None => {
            if std_left {
                return Err(crate::Error::generation(format!(
                    "`{}`: the regressor's Newton–Euler derivatives keep standard parameters",
                    func.name()
                )));
            }
            ne.doc = format!(
                "{doc}, as the derivatives ∂τ/∂π of the customised Newton–Euler graph \
                 ({ne_ops} + − × ÷)"
            );
            Chosen { f: ne, ops: ne_ops }
        }
        Some(projected) => {
            let proj_ops = projected.ops().arith();
            let derivs = if std_left {
                "the Newton–Euler derivatives would keep standard parameters".to_string()
            } else {
                format!("the Newton–Euler derivatives ∂τ/∂π would need {ne_ops}")
            };
            if !std_left && ne_ops < proj_ops {
                ne.doc = format!(
                    "{doc}, as the derivatives ∂τ/∂π of the customised Newton–Euler graph \
                     ({ne_ops} + − × ÷; projecting the links' unit wrenches onto the joint \
                     twists would need {proj_ops})"
                );
                Chosen { f: ne, ops: ne_ops }
            } else {
                let mut p = projected;
                p.doc = format!(
                    "{doc}, by projecting each link's unit wrenches (one per parameter, from \
                     the Newton–Euler forward recursion) onto the joint twists{plabel} \
                     ({proj_ops} + − × ÷; {derivs})"
                );
                Chosen {
                    f: p,
                    ops: proj_ops,
                }
            }
        }
    };
    if polys.is_empty() {
        best.f.doc = format!(
            "{}; the expanded columns were not derived (numeric angles make them long).",
            best.f.doc
        );
        return Ok(best.f);
    }
    if let Some(terms) = too_long_for_horner(polys, best.ops) {
        best.f.doc = format!(
            "{}; the expanded columns have {terms} terms, too many for Horner to compete.",
            best.f.doc
        );
        return Ok(best.f);
    }
    let closed = match closed {
        Some(c) => c,
        None => build(&ing.leaves, func, "", polys)?,
    };
    let closed_ops = closed.ops().arith();
    if closed_ops < best.ops {
        let mut c = closed;
        c.doc = format!(
            "{doc}, by Horner on the expanded columns ({closed_ops} + − × ÷; the \
             Newton–Euler forms would need {})",
            best.ops
        );
        return Ok(c);
    }
    best.f.doc = format!(
        "{}; Horner on the expanded columns would need {closed_ops}.",
        best.f.doc
    );
    Ok(best.f)
}

/// π_b = K π, from an argument π.
pub(super) fn base_parameters_function(ing: &Ingredients<'_>) -> Result<Function> {
    let (leaves, bp) = (&ing.leaves, &ing.bp);
    {
        let mut graph = Graph::new();
        let mut outputs = Vec::new();
        for b in &bp.params {
            let mut acc = graph.constant(0.0);
            for (p, k) in &b.combination {
                let kk = leaves
                    .lower_frac(&mut graph, k)
                    .map_err(in_function("base_parameters"))?;
                let x = graph.input(Input::Pi(*p as u32));
                let t = graph.mul(kk, x);
                acc = graph.add(acc, t);
            }
            outputs.push(acc);
        }
        let (graph, outputs) = linear::share_linear_forms(&graph, &outputs);
        Ok(Function {
            func: Func::BaseParameters,
            doc: Func::BaseParameters.about().to_string(),
            graph,
            outputs,
        })
    }
}

/// π and π_b from the description.
pub(super) fn parameter_value_functions(ing: &Ingredients<'_>) -> Result<(Function, Function)> {
    let (leaves, reg, bp) = (&ing.leaves, &ing.reg, &ing.bp);
    let mut graph = Graph::new();
    let pi_ids = reg
        .params
        .iter()
        .map(|p| {
            leaves
                .lower(&mut graph, &p.value)
                .map_err(in_function("standard_parameters"))
        })
        .collect::<Result<Vec<_>>>()?;
    let pi = Function {
        func: Func::StandardParameters,
        doc: Func::StandardParameters.about().to_string(),
        graph: graph.clone(),
        outputs: pi_ids.clone(),
    };
    let mut pib_out = Vec::new();
    for b in &bp.params {
        let mut acc = graph.constant(0.0);
        for (p, k) in &b.combination {
            let kk = leaves
                .lower_frac(&mut graph, k)
                .map_err(in_function("base_parameter_values"))?;
            let t = graph.mul(kk, pi_ids[*p]);
            acc = graph.add(acc, t);
        }
        pib_out.push(acc);
    }
    let (graph, pib_out) = linear::share_linear_forms(&graph, &pib_out);
    let pib = Function {
        func: Func::BaseParameterValues,
        doc: Func::BaseParameterValues.about().to_string(),
        graph,
        outputs: pib_out,
    };
    Ok((pi, pib))
}

/// A finished job of the regressors' parallel step: a projection search's graph and columns
/// (with the frames' label), or a Horner form.
pub(super) enum Job<'a> {
    Projected(Graph, Vec<Vec<Id>>, &'a str),
    Closed(Function),
}
