//! Lowering: every function of the generated module as a hash-consed expression graph
//! ([`crate::ir`]), each output from the cheapest of its candidates.
//!
//! The orchestration is here ([`lower`](fn@lower), [`lower_model`]: what the lowering reads,
//! which functions it builds, their signs); each job has its file: the candidates of B, g, C,
//! τ and T (`dynamics.rs`), the regressors and parameter vectors (`regressors.rs`), the
//! kinematic functions (`kinematics.rs`) and the forward dynamics (`forward.rs`). The graph
//! builders they choose from are Horner on the closed forms (`horner.rs`, with the graph's
//! [`Leaves`]), the customised Newton–Euler ([`rnea`]), the composite rigid bodies
//! (`crba.rs`), the Newton–Euler regressor projections (`regressor_ne.rs`), world frames on
//! the graph (`frames.rs`), derivatives (`derivatives.rs`) and the sharing of parameter-only
//! linear forms ([`linear`]).
//!
//! This stage reads the description, the model (closed forms where they are derived) and the
//! IR; it knows nothing of how a function is spelled in Rust.

pub mod contacts;
mod crba;
mod derivatives;
mod dynamics;
pub mod floating;
pub mod floating_regressor;
mod forward;
mod frames;
mod horner;
mod kinematics;
pub mod linear;
pub mod named_frames;
mod reduce;
pub(crate) mod regressor_ne;
mod regressors;
pub mod rnea;

use crate::error::{Error, Result};
use crate::ir::graph::{Graph, Id, Input};
use crate::ir::{Func, Function, Lowered};
use crate::model::lagrange::SymbolicModel;
use crate::model::regressor::{BaseParams, Regressor};
use crate::model::{graph_only, regressor_and_base};
use crate::poly::{Poly, Var};
use crate::robot::{JointKind, Robot};
pub use horner::{offset_value, Leaves, Strategy};

pub(crate) use derivatives::d_dq;
use dynamics::{dynamics_functions, graph_candidates, inverse_dynamics_function};
use forward::forward_dynamics;
use kinematics::kinematic_functions;
use regressors::{base_parameters_function, parameter_value_functions, regressor_functions};

fn mat_of(rows: &[Vec<Poly>]) -> Vec<&Poly> {
    rows.iter().flatten().collect()
}

/// Names the generated function in a code-generation error.
fn in_function(name: &str) -> impl Fn(Error) -> Error + '_ {
    move |e| match e {
        Error::Generation {
            function: None,
            message,
        } => Error::Generation {
            function: Some(name.to_string()),
            message,
        },
        e => e,
    }
}

fn build(leaves: &Leaves, func: Func, doc: &str, polys: &[&Poly]) -> Result<Function> {
    // The Horner variable order is measured, not guessed: every strategy is tried and the
    // graph with the fewest operations is kept (the first on ties).
    let mut best: Option<(usize, Graph, Vec<Id>)> = None;
    for s in horner::Strategy::ALL {
        let mut g = Graph::new();
        let out = leaves
            .lower_all(&mut g, polys, s)
            .map_err(in_function(func.name()))?;
        let (g, out) = linear::share_linear_forms(&g, &out);
        let ops = g.count(&out).arith();
        if best.as_ref().is_none_or(|b| ops < b.0) {
            best = Some((ops, g, out));
        }
    }
    let (_, graph, outputs) = best.unwrap_or_default();
    Ok(Function {
        func,
        doc: doc.to_string(),
        graph,
        outputs,
    })
}

/// What the documentation of a graph-only function says of its closed forms.
const NOT_DERIVED: &str =
    "the closed forms were not derived: they grow with every joint of a long numeric chain";

/// The closed forms lowered by Horner as candidates, when they are derived.
struct ClosedForms {
    model: SymbolicModel,
    tau: Vec<Poly>,
}

/// Chains of more joints than this skip the regressors' greedy search of meeting frames (about
/// n⁴ trials: 1.2 s at 12 joints, 11 s at 20) and the kinematic closed forms of exact-angle
/// chains (which grow about 2× per joint).
const SEARCH_MAX_JOINTS: usize = 12;

/// Closed forms with fewer terms than this are always lowered by Horner and measured.
const HORNER_MAX_TERMS: usize = 20_000;

/// Lowers every function of the generated module for `robot`.
///
/// # Errors
/// [`Error::Generation`] when a joint offset or a constant angle depends on a symbol without a
/// value, or the model contains a symbol the generated code cannot take as input.
#[allow(clippy::vec_init_then_push)] // one push per function, in emission order
pub fn lower(robot: &Robot) -> Result<Lowered> {
    let (ing, forms) = ingredients(robot)?;
    let coords = robot.coordinates();
    let offsets = coords
        .iter()
        .map(|&i| horner::offset_value(robot, i, &ing.values))
        .collect::<Result<Vec<_>>>()?;
    // The regressors, the longest step, are lowered beside the model, its forward dynamics and
    // their derivatives (which read only the model's functions).
    let (dynamics, regressors) = std::thread::scope(|s| {
        let regressors = s.spawn(|| {
            let mut fs = regressor_functions(&ing)?;
            choose_signs(&mut fs);
            balance(&mut fs);
            Ok::<_, Error>(fs)
        });
        let dynamics = (|| {
            let mut fs = model_functions(&ing, &forms)?;
            fs.push(forward_dynamics(
                &ing.leaves,
                robot,
                ing.closed_forms.as_ref().map(|c| &c.model),
            )?);
            choose_signs(&mut fs);
            let mut ds = derivative_functions(&fs, robot.dof(), !robot.is_chain());
            choose_signs(&mut ds);
            balance(&mut fs);
            balance(&mut ds);
            Ok::<_, Error>((fs, ds))
        })();
        (dynamics, crate::par::join(regressors))
    });
    let (mut fs, ds) = dynamics?;
    fs.extend(regressors?);
    fs.push(base_parameters_function(&ing)?);
    fs.extend(kinematic_functions(&ing)?);
    fs.extend(ds);
    fs.push(nonlinear_effects(&fs));
    let (pi, pib) = parameter_value_functions(&ing)?;
    Ok(Lowered {
        name: robot.name.clone(),
        n: robot.dof(),
        p: ing.reg.p(),
        pb: ing.bp.len(),
        revolute: coords
            .iter()
            .map(|&l| robot.links[l].joint == JointKind::Revolute)
            .collect(),
        offsets,
        params: ing.free_names.clone(),
        std_names: ing.reg.params.iter().map(|p| p.name.clone()).collect(),
        base_names: ing.bp.params.iter().map(|p| p.name.clone()).collect(),
        functions: fs,
        pi,
        pib,
    })
}

/// B, g, C, T, friction and τ, each from its cheapest candidate.
fn model_functions(ing: &Ingredients<'_>, forms: &Forms) -> Result<Vec<Function>> {
    let mut families = graph_candidates(ing, forms)?;
    let inverse = families.inverse.take();
    let mut fs = dynamics_functions(ing, families)?;
    fs.push(friction_function(ing)?);
    fs.push(inverse_dynamics_function(ing, inverse)?);
    Ok(fs)
}

/// The functions of the model that a printout of a chain without closed forms reads
/// ([`graph_only`]), lowered as for [`lower`](fn@lower) (the same graphs) but without the forward
/// dynamics, the regressors and the derivatives: B, g, C, T, friction, τ, and the kinematic
/// functions (the pose, J, J̇ q̇ and U). Returns them with the names of the inputs
/// [`Input::Param`] (the free symbols, as [`Lowered::params`]).
///
/// # Errors
/// As [`lower`](fn@lower).
pub fn lower_model(robot: &Robot) -> Result<(Vec<Function>, Vec<String>)> {
    let (ing, forms) = ingredients(robot)?;
    let mut fs = model_functions(&ing, &forms)?;
    choose_signs(&mut fs);
    fs.extend(kinematic_functions(&ing)?);
    Ok((fs, ing.free_names))
}

/// What every step of [`lower`] reads: the description, its leaves (inputs, constants and
/// `Params` fields), the regressor with the base parameters, and the closed forms where they
/// are derived.
struct Ingredients<'a> {
    robot: &'a Robot,
    /// Coupled joints: the reduced closed forms only (the graphs run over every link's joint).
    coupled: bool,
    values: std::collections::HashMap<Var, f64>,
    /// The parameters without a value (`Params` fields, in order), and their names.
    free_vars: Vec<Var>,
    free_names: Vec<String>,
    reg: Regressor,
    bp: BaseParams,
    leaves: Leaves,
    closed_forms: Option<ClosedForms>,
}

/// The robot forms the graphs run on besides the description: its base-parameter form, the
/// modified-DH equivalent and that one's base-parameter form.
struct Forms {
    base: Option<Robot>,
    equiv: Option<Robot>,
    equiv_base: Option<Robot>,
}

/// The ingredients and the other forms.
fn ingredients(robot: &Robot) -> Result<(Ingredients<'_>, Forms)> {
    robot.fixed_base_only("code generation")?;
    // Coupled joints: the reduced closed forms only (the graphs run over every link's joint).
    let coupled = !robot.coupled.is_empty();
    let values = robot.param_values(&[])?;
    let free: Vec<(String, Var)> = robot
        .params
        .iter()
        .filter(|p| !p.substituted && !values.contains_key(&p.var))
        .map(|p| (p.name.clone(), p.var))
        .collect();
    let free_vars: Vec<Var> = free.iter().map(|f| f.1).collect();
    // The symbolic steps, three at a time: the regressor and base parameters of the
    // description, its closed forms, and the modified-DH equivalent with its base-parameter
    // form.
    let ((reg, bp), closed_forms, (equiv, equiv_base)) = std::thread::scope(|s| {
        // A standard-DH robot also runs in the equivalent modified-DH frames (joint axes along
        // the frames' z axes through their origins), which saves the axis-offset terms.
        let equivalent = s.spawn(|| {
            let equiv = (!coupled).then(|| robot.modified_equivalent()).flatten();
            let equiv_base = equiv.as_ref().and_then(|e| {
                let (reg, bp) = regressor_and_base(e);
                bp.robot(e, &reg)
            });
            (equiv, equiv_base)
        });
        let closed = s.spawn(|| {
            (!graph_only(robot)).then(|| {
                let model = SymbolicModel::new(robot);
                let tau = model.tau(robot, true);
                ClosedForms { model, tau }
            })
        });
        let rb = regressor_and_base(robot);
        (rb, crate::par::join(closed), crate::par::join(equivalent))
    });
    let leaves = Leaves::new(&reg.robot, &values, &free_vars)?;
    // Newton–Euler runs on the description's own inertial data and, where the base parameters
    // are polynomial, on the base-parameter form: the base standard parameters replaced by
    // π_b and the regrouped ones by zero (Y π' = Y_b π_b = Y π exactly), which folds away
    // whatever the regrouping made redundant. (None of the graphs for a robot with coupled
    // joints: they run over every link's joint.)
    let base = (!coupled).then(|| bp.robot(robot, &reg)).flatten();
    let ing = Ingredients {
        robot,
        coupled,
        values,
        free_vars,
        free_names: free.into_iter().map(|f| f.0).collect(),
        reg,
        bp,
        leaves,
        closed_forms,
    };
    Ok((
        ing,
        Forms {
            base,
            equiv,
            equiv_base,
        },
    ))
}

/// ∂τ/∂q and ∂τ/∂q̇, B⁻¹, the forward dynamics' derivatives and ∂g/∂q, from the chosen
/// functions `fs`.
fn derivative_functions(fs: &[Function], n: usize, tree: bool) -> Vec<Function> {
    let get = |func: Func| {
        fs.iter()
            .find(|f| f.func == func)
            .expect("the dynamics functions are lowered first")
    };
    let (tau, inertia) = (get(Func::InverseDynamics), get(Func::Inertia));
    let dtau =
        derivatives::inverse_dynamics_derivatives(tau, get(Func::Coriolis), get(Func::Friction), n);
    let minv = derivatives::inertia_inverse(inertia, n, tree);
    let dfd = derivatives::forward_dynamics_derivatives(inertia, tau, &dtau, n, tree);
    let dg = derivatives::gravity_jacobian(get(Func::Gravity), n);
    vec![dtau, minv, dfd, dg]
}

/// h(q, q̇) = τ(q, q̇, 0) from the chosen τ.
fn nonlinear_effects(fs: &[Function]) -> Function {
    let tau = fs
        .iter()
        .find(|f| f.func == Func::InverseDynamics)
        .expect("the dynamics functions are lowered first");
    let (g, outs) = tau
        .graph
        .substitute(&tau.outputs, |i| matches!(i, Input::Qdd(_)).then_some(0.0));
    let (graph, outputs) = linear::share_linear_forms(&g, &outs);
    Function {
        func: Func::NonlinearEffects,
        doc: format!(
            "{}: the graph of `inverse_dynamics` with q̈ = 0.",
            Func::NonlinearEffects.about()
        ),
        graph,
        outputs,
    }
}

/// F_v q̇ + F_s sgn(q̇), by Horner.
fn friction_function(ing: &Ingredients<'_>) -> Result<Function> {
    let Ingredients {
        robot,
        leaves,
        closed_forms,
        ..
    } = ing;
    build(
        leaves,
        Func::Friction,
        Func::Friction.about(),
        &match &closed_forms {
            Some(c) => c.model.friction.clone(),
            None => crate::model::lagrange::friction(robot),
        }
        .iter()
        .collect::<Vec<_>>(),
    )
}

/// Each value's sign chosen to need fewest negations (same + − × ÷).
fn choose_signs(fs: &mut [Function]) {
    // The functions are independent: searched on all cores.
    let chosen = crate::par::map(fs, |f| {
        let (g, outs) = f.graph.with_chosen_signs(&f.outputs);
        let (old, new) = (f.graph.count(&f.outputs), g.count(&outs));
        (new.neg < old.neg && new.arith() <= old.arith()).then_some((g, outs))
    });
    for (f, c) in fs.iter_mut().zip(chosen) {
        if let Some((g, outs)) = c {
            f.graph = g;
            f.outputs = outs;
        }
    }
}

/// The last pass on every function: sums re-associated for the shortest critical path
/// ([`Graph::balanced`]), kept where it adds no operation and no negation. After the
/// derivatives are taken (forward mode over a balanced τ gives more operations than over the
/// recursion's own order: PUMA 560's ∂q̈ 2,886 → 2,969).
fn balance(fs: &mut [Function]) {
    let balanced = crate::par::map(fs, |f| balanced(&f.graph, &f.outputs));
    for (f, b) in fs.iter_mut().zip(balanced) {
        if let Some((g, outs)) = b {
            f.graph = g;
            f.outputs = outs;
        }
    }
}

/// [`Graph::balanced`] where it shortens the critical path without adding an operation or a
/// negation.
fn balanced(graph: &Graph, outputs: &[Id]) -> Option<(Graph, Vec<Id>)> {
    let (g, outs) = graph.balanced(outputs);
    let (old, new) = (graph.count(outputs), g.count(&outs));
    let shorter = g.critical_path(&outs) < graph.critical_path(outputs);
    (shorter && new.arith() <= old.arith() && new.neg <= old.neg).then_some((g, outs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::EvalInput;
    use crate::Config;
    use forward::forward_dynamics_with;

    /// The forward dynamics of a long chain take B from the composite-rigid-body graph: on
    /// PUMA 560 that route equals the one the generator picks (Horner on the closed form).
    #[test]
    fn forward_dynamics_from_the_crba_graph_equals_the_chosen_one() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.yaml");
        let r = Robot::from_file(path, &Config::new()).expect("loads");
        let lowered = lower(&r).expect("lowers");
        let values = r.param_values(&[]).expect("values");
        let (reg, _) = regressor_and_base(&r);
        let leaves = Leaves::new(&reg.robot, &values, &[]).expect("leaves");
        let crba = forward_dynamics_with(&leaves, &r, None, true).expect("graph");
        let chosen = lowered.get(Func::ForwardDynamics).expect("emitted");
        let mut seed = 1u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..20 {
            let q: Vec<f64> = (0..6).map(|_| 2.0 * next()).collect();
            let qd: Vec<f64> = (0..6).map(|_| next()).collect();
            let tau: Vec<f64> = (0..6).map(|_| 10.0 * next()).collect();
            let x = EvalInput {
                q: &q,
                qd: &qd,
                qdd: &[],
                tau: &tau,
                pi: &[],
                params: &[],
            };
            let (a, b) = (crba.eval(&lowered, &x), chosen.eval(&lowered, &x));
            let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for (u, v) in a.iter().zip(&b) {
                assert!((u - v).abs() <= 1e-10 * scale, "{a:?} vs {b:?}");
            }
        }
    }
}
