//! A free-flyer's regressor: τ = Y(q, v, v̇) π in Pinocchio's conventions (the layout of
//! [`super::floating`]), with π the standard parameters of every body, the floating root's
//! first, and its exact base parameters π_b = K π with τ = Y_b π_b.
//!
//! π is, per body, XX, XY, XZ, YY, YZ, ZZ (the inertia about the body frame's origin), MX,
//! MY, MZ (the first moment m·c), M, as a fixed chain's (`Regressor::params`), then the
//! joint's IA, FV, FS where it declares a rotor or friction. The root body is body 0
//! (`XX0` … `M0`), the links 1…n. Y is ∂τ/∂π of the free-flyer's Newton–Euler graph run with
//! the standard parameters as inputs (τ is linear in them); gravity enters through the base
//! orientation as in τ. The base parameters come from exact elimination of the columns of Y
//! evaluated in rationals at random states ([`crate::model::recursive::Recursion`]), the base
//! moving at random too: with the base free, gravity adds nothing the base's acceleration
//! does not, so the set is that of every state. The greedy order is π's: a column dependent
//! on earlier ones is regrouped into them, so the links' parameters regroup into the root's
//! (the total mass `MR0`, …) and into their parents' as on a fixed base.

use super::floating::inverse_dynamics;
use super::horner::Leaves;
use crate::error::{Error, Result};
use crate::ir::graph::{Graph, Id, Input};
use crate::model::linsolve::{Dependency, Frac};
use crate::model::recursive::{geometry_is_numeric, Recursion};
use crate::model::regressor::{standard_params, BaseParams, ParamKind, StdParam};
use crate::poly::{Poly, Var};
use crate::robot::Robot;
use crate::spatial::Inertial;
use std::collections::HashMap;

/// The root body's ten standard parameters, in π's order.
pub const ROOT_KINDS: [ParamKind; 10] = [
    ParamKind::XX,
    ParamKind::XY,
    ParamKind::XZ,
    ParamKind::YY,
    ParamKind::YZ,
    ParamKind::ZZ,
    ParamKind::MX,
    ParamKind::MY,
    ParamKind::MZ,
    ParamKind::M,
];

/// A free-flyer's regressor, parameters and base parameters.
#[derive(Clone, Debug)]
pub struct FloatingRegressor {
    /// NV = 6 + n (the rows of Y).
    pub nv: usize,
    /// The standard parameters: the root body's ten first (`XX0` … `M0`; their `link` field
    /// is 0 but they are the root's: tell them by position, [`ROOT_KINDS`]), then the links'
    /// (`link` their index) as a fixed chain's.
    pub params: Vec<StdParam>,
    /// The base parameters (their `yb` is empty: the base regressor is a graph here).
    pub base: BaseParams,
    /// π from the description.
    pub pi: Vec<f64>,
    /// π_b = K π from the description.
    pub pib: Vec<f64>,
    /// Y(q, v, v̇), NV × P row-major, on the inputs of [`super::floating::FloatingModel::tau`].
    pub regressor: (Graph, Vec<Id>),
    /// Y_b(q, v, v̇), NV × P_b row-major: the base parameters' columns of Y.
    pub base_regressor: (Graph, Vec<Id>),
    /// π_b = K π, P_b outputs, from the inputs `Pi(k)`.
    pub base_map: (Graph, Vec<Id>),
}

impl FloatingRegressor {
    /// The regressor of the free-flyer `robot` (its parameters with the values `values`, from
    /// [`Robot::param_values`]).
    ///
    /// # Errors
    /// [`Error::Request`] for a fixed base, coupled (mimic) joints, or kinematics that are not
    /// numbers; as [`Leaves::new`] for a constant without a value.
    pub fn new(robot: &Robot, values: &HashMap<Var, f64>) -> Result<FloatingRegressor> {
        let Some(root) = robot.floating() else {
            return Err(Error::Request(format!(
                "`{}` has a fixed base: its regressor is the fixed-base one",
                robot.name()
            )));
        };
        if !robot.coupled.is_empty() {
            return Err(Error::Request(format!(
                "`{}` has coupled (mimic) joints: a free-flyer's regressor is built for free \
                 joints only; lock the followers with `--lock`",
                robot.name()
            )));
        }
        if !geometry_is_numeric(robot) {
            return Err(Error::Request(format!(
                "`{}` has symbolic kinematics: a free-flyer's base parameters are computed for \
                 numeric kinematics (give the symbols values)",
                robot.name()
            )));
        }
        let (r, params, links) = symbolic(robot, root);
        let nv = 6 + robot.n();
        let p = params.len();
        let (dg, cols) = derivative_columns(&r, &params, values, None)?;
        let entries = |columns: &[usize]| -> Vec<Id> { entries(nv, &cols, columns) };
        let all: Vec<usize> = (0..p).collect();
        let regressor = dg.substitute(&entries(&all), |_| None);
        // The exact base parameters.
        let rec = Recursion::new(robot, &links);
        let dep: Vec<Dependency> = rec
            .floating_dependencies(&params[..10])
            .into_iter()
            .map(|d| {
                d.map(|list| {
                    list.into_iter()
                        .map(|(j, k)| (j, Frac::from(Poly::constant(k))))
                        .collect()
                })
            })
            .collect();
        let base = BaseParams::from_dependencies(&params, &dep, Vec::new());
        let kept: Vec<usize> = base.params.iter().map(|b| b.std).collect();
        let base_regressor = dg.substitute(&entries(&kept), |_| None);
        let mut value = |v: Var| values.get(&v).copied().unwrap_or(f64::NAN);
        let pi: Vec<f64> = params.iter().map(|p| p.value.eval(&mut value)).collect();
        let pib = base.values_f64(&pi, &mut value);
        let mut bg = Graph::new();
        let outs: Vec<Id> = base
            .params
            .iter()
            .map(|b| {
                let terms: Vec<Id> = b
                    .combination
                    .iter()
                    .map(|(j, k)| {
                        let x = bg.input(Input::Pi(*j as u32));
                        let c = bg.constant(k.eval(&mut value));
                        bg.mul(c, x)
                    })
                    .collect();
                bg.sum(terms)
            })
            .collect();
        Ok(FloatingRegressor {
            nv,
            params,
            base,
            pi,
            pib,
            regressor,
            base_regressor,
            base_map: (bg, outs),
        })
    }

    /// The base regressor Y_b as `print` writes it: gravity as the vector g_b = Rᵀ g0 in the
    /// base frame, the inputs `Param(gb)`, `Param(gb + 1)`, `Param(gb + 2)` in place of the
    /// base orientation (as [`super::floating::FloatingModel::printed`]), NV × P_b row-major,
    /// signs chosen; with the regressor it is built from.
    ///
    /// # Errors
    /// As [`FloatingRegressor::new`].
    pub fn printed(
        robot: &Robot,
        values: &HashMap<Var, f64>,
        gb: u32,
    ) -> Result<(FloatingRegressor, crate::ir::Function)> {
        let fr = Self::new(robot, values)?;
        let root = robot.floating().expect("a free-flyer: new checked it");
        let (r, params, _) = symbolic(robot, root);
        let (dg, cols) = derivative_columns(&r, &params, values, Some(gb))?;
        let kept: Vec<usize> = fr.base.params.iter().map(|b| b.std).collect();
        let (g, outs) = dg.substitute(&entries(fr.nv, &cols, &kept), |_| None);
        let (graph, outputs) = g.with_chosen_signs(&outs);
        let f = crate::ir::Function {
            func: crate::ir::Func::BaseRegressor,
            doc: String::new(),
            graph,
            outputs,
        };
        Ok((fr, f))
    }

    /// Whether [`FloatingRegressor::new`] builds the regressor of `robot`: a free-flyer
    /// without coupled joints, its kinematics numbers.
    pub fn supported(robot: &Robot) -> bool {
        robot.floating().is_some() && robot.coupled.is_empty() && geometry_is_numeric(robot)
    }

    /// Number of standard parameters P.
    pub fn p(&self) -> usize {
        self.params.len()
    }

    /// Number of base parameters P_b.
    pub fn pb(&self) -> usize {
        self.base.len()
    }

    /// The standard parameters' names, in π's order.
    pub fn names(&self) -> Vec<String> {
        self.params.iter().map(|p| p.name.clone()).collect()
    }

    /// The base parameters' names, in π_b's order.
    pub fn base_names(&self) -> Vec<String> {
        self.base.params.iter().map(|b| b.name.clone()).collect()
    }
}

/// `robot` with every standard parameter a symbol, the root body's too; its standard
/// parameters (the root's ten first) and the links' alone.
fn symbolic(robot: &Robot, root: &Inertial) -> (Robot, Vec<StdParam>, Vec<StdParam>) {
    let (mut r, links) = standard_params(robot);
    let mut params: Vec<StdParam> = Vec::with_capacity(10 + links.len());
    let mut sym = |r: &mut Robot, kind: ParamKind| {
        let p = r.fresh_param(&format!("{}0", kind.prefix()));
        let var = p.vars()[0];
        params.push(StdParam {
            name: r.symbols.name(var).to_string(),
            link: 0,
            kind,
            var,
            value: root_value(root, kind),
        });
        p
    };
    let [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = ROOT_KINDS.map(|k| sym(&mut r, k));
    r.floating = Some(Inertial::new(
        m,
        [mx, my, mz],
        [
            [xx, xy.clone(), xz.clone()],
            [xy, yy, yz.clone()],
            [xz, yz, zz],
        ],
    ));
    params.extend(links.iter().cloned());
    (r, params, links)
}

/// The columns ∂τ/∂π_k of the free-flyer's Newton–Euler graph run with π (`params`, symbols
/// of `r`) as the inputs `Param(k)`: `cols[k][i]`. Gravity through the base orientation, or
/// with `printed` as the inputs `Param(printed + k)`, g_b = Rᵀ g0 in the base frame (the
/// base's classical acceleration v̇ − g_b, as `FloatingModel::printed`'s τ).
fn derivative_columns(
    r: &Robot,
    params: &[StdParam],
    values: &HashMap<Var, f64>,
    printed: Option<u32>,
) -> Result<(Graph, Vec<Vec<Id>>)> {
    let vars: Vec<Var> = params.iter().map(|p| p.var).collect();
    let leaves = Leaves::new(r, values, &vars)?;
    let wrt: Vec<Input> = (0..params.len() as u32).map(Input::Param).collect();
    let Some(gb) = printed else {
        let (tg, touts) = inverse_dynamics(&leaves, r, true, true)?;
        return Ok(tg.derivatives(&touts, &wrt));
    };
    let (tg, touts) = inverse_dynamics(&leaves, r, false, true)?;
    let mut t = Graph::new();
    let p = params.len() as u32;
    let tau = t.import(&tg, &touts, |o, x| match x {
        Input::Qdd(k) if k < 3 => {
            let a = o.input(x);
            let g = o.input(Input::Param(p + k));
            o.sub(a, g)
        }
        x => o.input(x),
    });
    let (dg, cols) = t.derivatives(&tau, &wrt);
    // g_b's inputs after the free symbols of the printout.
    let outs: Vec<Id> = cols.iter().flatten().copied().collect();
    let mut g2 = Graph::new();
    let ids = g2.import(&dg, &outs, |o, x| match x {
        Input::Param(k) if k >= p => o.input(Input::Param(gb + k - p)),
        x => o.input(x),
    });
    let nv = touts.len();
    Ok((g2, ids.chunks(nv).map(<[Id]>::to_vec).collect()))
}

/// Row-major NV × |columns| entries `cols[k][i]` of the columns `columns`.
fn entries(nv: usize, cols: &[Vec<Id>], columns: &[usize]) -> Vec<Id> {
    (0..nv)
        .flat_map(|i| columns.iter().map(move |&k| cols[k][i]))
        .collect()
}

/// The root body's standard parameter `kind` (about the base frame's origin, its axes).
fn root_value(b: &Inertial, kind: ParamKind) -> Poly {
    let (io, mr) = (b.inertia_origin(), b.first_moment());
    match kind {
        ParamKind::XX => io[0][0].clone(),
        ParamKind::XY => io[0][1].clone(),
        ParamKind::XZ => io[0][2].clone(),
        ParamKind::YY => io[1][1].clone(),
        ParamKind::YZ => io[1][2].clone(),
        ParamKind::ZZ => io[2][2].clone(),
        ParamKind::MX => mr[0].clone(),
        ParamKind::MY => mr[1].clone(),
        ParamKind::MZ => mr[2].clone(),
        ParamKind::M => b.mass().clone(),
        ParamKind::IA | ParamKind::FV | ParamKind::FS => Poly::zero(),
    }
}
