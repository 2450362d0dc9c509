//! Linearity in the dynamic parameters: the standard parameter vector π, the regressor Y with
//! τ ≡ Y π, exact base (minimal) parameters π_b = K π with τ ≡ Y_b π_b, and the course's
//! grouping "by inspection" for descriptions whose dynamic parameters are symbols.
//!
//! One file: π, Y, the exact base parameters and their printed names share the one column order
//! of π; split, each part would re-derive it.

use crate::model::lagrange::SymbolicModel;
use crate::model::linsolve::{self, Frac};
use crate::poly::{Monomial, Poly, Var, VarKind, Q};
use crate::robot::{Robot, PARAM_KINDS};
use crate::symbols::Role;
use std::collections::BTreeMap;

pub use crate::robot::ParamKind;

/// One standard dynamic parameter.
#[derive(Clone, Debug)]
pub struct StdParam {
    /// Readable name, e.g. `XX1`, `MX2`, `IA3`, `FV1`.
    pub name: String,
    /// Link index (0-based).
    pub link: usize,
    /// What it is.
    pub kind: ParamKind,
    /// Its symbol in [`Regressor::robot`].
    pub var: Var,
    /// Its value from the description (exact; may contain the description's symbols).
    pub value: Poly,
}

/// The regressor of a robot.
#[derive(Clone, Debug)]
pub struct Regressor {
    /// The robot with every standard parameter replaced by its symbol.
    pub robot: Robot,
    /// Standard parameters, 10 per link plus IA/FV/FS where the link declares a motor or friction.
    pub params: Vec<StdParam>,
    /// Y(q, q̇, q̈), n × p.
    pub y: Vec<Vec<Poly>>,
}

/// A base parameter: a named linear combination of standard parameters.
#[derive(Clone, Debug)]
pub struct BaseParam {
    /// Name: the standard name, with `R` inserted (`ZZR1`, `MR2`) when others are regrouped into it.
    pub name: String,
    /// Index of the standard parameter it is built on.
    pub std: usize,
    /// `(index of a standard parameter, coefficient)`; the first entry is `(std, 1)`.
    pub combination: Vec<(usize, Frac)>,
}

/// The base (minimal) parameter set.
#[derive(Clone, Debug)]
pub struct BaseParams {
    /// The base parameters, in the order of the standard parameters they are built on.
    pub params: Vec<BaseParam>,
    /// Standard parameters whose regressor column is zero: they do not affect the dynamics.
    pub unidentifiable: Vec<usize>,
    /// Standard parameters regrouped into others: `(index, [(base index, coefficient)])`, i.e.
    /// column_p = Σ coefficient · column_base.
    pub regrouped: Vec<(usize, Vec<(usize, Frac)>)>,
    /// Y_b, n × p_b: the base columns of Y.
    pub yb: Vec<Vec<Poly>>,
}

/// The standard parameters of `robot` and the robot with each replaced by its symbol.
pub fn standard_params(robot: &Robot) -> (Robot, Vec<StdParam>) {
    let mut r = robot.clone();
    let mut params = Vec::new();
    for (i, l) in robot.links.iter().enumerate() {
        for kind in PARAM_KINDS {
            let Some(value) = l.standard_param(kind) else {
                continue;
            };
            let p = r.fresh_param(&format!("{}{}", kind.prefix(), i + 1));
            let var = p.vars()[0];
            params.push(StdParam {
                name: r.symbols.name(var).to_string(),
                link: i,
                kind,
                var,
                value,
            });
            r.links[i].set_standard_param(kind, p);
        }
    }
    (r, params)
}

impl Regressor {
    /// Builds the standard parameters and the regressor of `robot`.
    pub fn new(robot: &Robot) -> Regressor {
        let (r, params) = standard_params(robot);
        let model = SymbolicModel::new(&r);
        let tau = model.tau(&r, true);
        let y = tau
            .iter()
            .map(|t| params.iter().map(|p| t.coeff(p.var, 1)).collect())
            .collect();
        Regressor {
            robot: r,
            params,
            y,
        }
    }

    /// Number of standard parameters p.
    pub fn p(&self) -> usize {
        self.params.len()
    }

    /// π: the standard parameters' values from the description.
    pub fn pi(&self) -> Vec<Poly> {
        self.params.iter().map(|p| p.value.clone()).collect()
    }

    /// Y π (with the description's values).
    pub fn y_times(&self, pi: &[Poly]) -> Vec<Poly> {
        self.y
            .iter()
            .map(|row| row.iter().zip(pi).map(|(y, p)| y * p).sum())
            .collect()
    }

    /// The exact base parameters: columns are taken in the order of the standard parameters
    /// (link 1 first; per link XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M, IA, FV, FS) and each one
    /// that is a combination of earlier kept columns is regrouped into them. Exact: rational
    /// elimination for numeric kinematics, rational functions of the kinematic symbols
    /// otherwise; no tolerance decides anything.
    pub fn base_params(&self) -> BaseParams {
        let columns: Vec<Vec<Poly>> = (0..self.p())
            .map(|p| self.y.iter().map(|row| row[p].clone()).collect())
            .collect();
        let dep = dependencies(&self.robot, &columns);
        let base_idx: Vec<usize> = (0..self.p()).filter(|p| dep[*p].is_none()).collect();
        let yb = self
            .y
            .iter()
            .map(|row| base_idx.iter().map(|&b| row[b].clone()).collect())
            .collect();
        BaseParams::from_dependencies(&self.params, &dep, yb)
    }
}

impl BaseParams {
    /// `robot` with its inertial data in base-parameter form: each base standard parameter
    /// set to its π_b value and each regrouped or unidentifiable one to zero, so that
    /// Y π' = Y_b π_b = Y π. `None` when a base parameter is not a polynomial of the
    /// description's symbols.
    pub fn robot(&self, robot: &Robot, reg: &Regressor) -> Option<Robot> {
        let values = self.values(&reg.pi())?;
        let mut pi = vec![Poly::zero(); reg.p()];
        for (b, v) in self.params.iter().zip(values) {
            pi[b.std] = v;
        }
        let params = reg.params.iter().zip(pi);
        Some(robot.with_standard_params(params.map(|(sp, v)| (sp.link, sp.kind, v))))
    }

    /// The base parameters from the dependencies of the regressor's columns (in the order of
    /// `params`), with the base regressor `yb`.
    pub fn from_dependencies(
        params: &[StdParam],
        dep: &[crate::model::linsolve::Dependency],
        yb: Vec<Vec<Poly>>,
    ) -> BaseParams {
        let mut regrouped = Vec::new();
        let mut unidentifiable = Vec::new();
        let mut absorbs: BTreeMap<usize, Vec<(usize, Frac)>> = BTreeMap::new();
        for (p, d) in dep.iter().enumerate() {
            match d {
                None => {}
                Some(list) if list.is_empty() => unidentifiable.push(p),
                Some(list) => {
                    regrouped.push((p, list.clone()));
                    for (b, k) in list {
                        absorbs.entry(*b).or_default().push((p, k.clone()));
                    }
                }
            }
        }
        let base_idx: Vec<usize> = (0..params.len()).filter(|p| dep[*p].is_none()).collect();
        let std_params = params;
        let params: Vec<BaseParam> = base_idx
            .iter()
            .map(|&b| {
                let mut combination = vec![(b, Frac::one())];
                combination.extend(absorbs.get(&b).cloned().unwrap_or_default());
                let sp = &std_params[b];
                let name = if combination.len() > 1 {
                    format!(
                        "{}R{}",
                        sp.kind.prefix(),
                        &sp.name[sp.kind.prefix().len()..]
                    )
                } else {
                    sp.name.clone()
                };
                BaseParam {
                    name,
                    std: b,
                    combination,
                }
            })
            .collect();
        BaseParams {
            params,
            unidentifiable,
            regrouped,
            yb,
        }
    }

    /// Number of base parameters.
    pub fn len(&self) -> usize {
        self.params.len()
    }

    /// Is the base set empty?
    pub fn is_empty(&self) -> bool {
        self.params.is_empty()
    }

    /// π_b = K π for given standard parameter values (exact). `None` if a coefficient is a
    /// rational function whose denominator does not divide exactly.
    pub fn values(&self, pi: &[Poly]) -> Option<Vec<Poly>> {
        self.params
            .iter()
            .map(|b| {
                let mut acc = Frac::zero();
                for (p, k) in &b.combination {
                    acc = acc.add(&k.mul(&Frac::from(pi[*p].clone())));
                }
                acc.to_poly()
            })
            .collect()
    }

    /// Numeric π_b = K π (the coefficients evaluated with `value` for their symbols).
    pub fn values_f64(&self, pi: &[f64], value: &mut impl FnMut(Var) -> f64) -> Vec<f64> {
        self.params
            .iter()
            .map(|b| {
                b.combination
                    .iter()
                    .map(|(p, k)| k.eval(value) * pi[*p])
                    .sum()
            })
            .collect()
    }
}

/// Is `v` a state variable (joint trig, displacement, q̇, q̈, sgn, contact wrench)?
pub fn is_state(robot: &Robot, v: Var) -> bool {
    matches!(
        robot.symbols.role(v),
        Role::JointAngle(_)
            | Role::JointDisp(_)
            | Role::Qd(_)
            | Role::Qdd(_)
            | Role::SgnQd(_)
            | Role::Wrench(_)
    )
}

/// The linear dependencies of regressor columns (each a vector over the joints) over the
/// field of rational functions of the non-state symbols, exactly: see
/// [`linsolve::column_dependencies`].
pub fn dependencies(
    robot: &Robot,
    columns: &[Vec<Poly>],
) -> Vec<crate::model::linsolve::Dependency> {
    let mut kinematic: Vec<Var> = columns
        .iter()
        .flatten()
        .flat_map(|e| e.vars())
        .filter(|v| !is_state(robot, *v))
        .collect();
    kinematic.sort_unstable();
    kinematic.dedup();
    if kinematic.is_empty() {
        return numeric_dependencies(columns);
    }
    if kinematic.iter().all(|v| v.kind() != VarKind::Plain)
        && kinematic.iter().any(|v| v.kind() == VarKind::Sin)
    {
        if let Some(dep) = angle_dependencies(robot, columns, &kinematic) {
            return dep;
        }
    }
    field_dependencies(robot, columns)
}

/// [`dependencies`] when the only non-state symbols are the (cos, sin) pairs of generic
/// constant angles. Gaussian elimination over rational functions of such pairs swells past
/// any bound (no gcd exists in their ring: s² = (1 − c)(1 + c)), so instead:
///
/// 1. the columns are evaluated exactly at rational points of the unit circle for every
///    pair, c = (1 − t²)/(1 + t²), s = 2t/(1 + t²), and eliminated over the rationals. A
///    column independent of the earlier kept ones at a point is independent generically
///    (a non-zero minor), so every "independent" is certain; a "dependent" names the kept
///    columns it may involve;
/// 2. for each dependent column the coefficients are found as exact polynomials in the
///    pairs, or quotients N_j / D of such polynomials where none exist (an ansatz over the
///    normal-form monomials of growing degree, solved over the rationals), so
///    column_p · D = Σ N_j column_j holds as an identity.
///
/// `None` when a point was special or no such coefficients of bounded degree exist
/// (the caller then eliminates over the rational functions).
fn angle_dependencies(
    robot: &Robot,
    columns: &[Vec<Poly>],
    kinematic: &[Var],
) -> Option<Vec<crate::model::linsolve::Dependency>> {
    const T: [(i64, i64); 12] = [
        (3, 7),
        (5, 11),
        (2, 13),
        (7, 17),
        (4, 19),
        (9, 23),
        (6, 29),
        (11, 31),
        (8, 37),
        (13, 41),
        (10, 43),
        (15, 47),
    ];
    let mut angles: Vec<u32> = kinematic.iter().map(|v| v.index()).collect();
    angles.dedup();
    let point = |shift: usize| -> Vec<(Var, Poly)> {
        let mut out = Vec::new();
        for (n, &k) in angles.iter().enumerate() {
            let (a, b) = T[(n + shift) % T.len()];
            let (a, b) = (Q::int(a), Q::int(b));
            let den = &(&b * &b) + &(&a * &a);
            let c = &(&(&b * &b) - &(&a * &a)) / &den;
            let s = &(&Q::int(2) * &(&a * &b)) / &den;
            out.push((Var::cos(k), Poly::constant(c)));
            out.push((Var::sin(k), Poly::constant(s)));
        }
        out
    };
    let at = |values: &[(Var, Poly)]| -> Vec<BTreeMap<(usize, Monomial), Frac>> {
        columns
            .iter()
            .map(|col| {
                let mut out = BTreeMap::new();
                for (i, entry) in col.iter().enumerate() {
                    for (m, c) in entry.subs_all(values).group_by(|v| is_state(robot, v)) {
                        out.insert((i, m), Frac::from(c));
                    }
                }
                out
            })
            .collect()
    };
    let first = linsolve::column_dependencies(&at(&point(0)));
    let second = linsolve::column_dependencies(&at(&point(5)));
    let mut out = Vec::with_capacity(columns.len());
    for (p, (d1, d2)) in first.iter().zip(&second).enumerate() {
        let (Some(l1), Some(l2)) = (d1, d2) else {
            if d1.is_some() != d2.is_some() {
                return None;
            }
            out.push(None);
            continue;
        };
        let mut cand: Vec<usize> = l1.iter().chain(l2).map(|(j, _)| *j).collect();
        cand.sort_unstable();
        cand.dedup();
        out.push(Some(polynomial_combination(
            &columns[p],
            &cand,
            columns,
            kinematic,
        )?));
    }
    Some(out)
}

/// column = Σ_{j ∈ cand} k_j columns[j] exactly, with k_j = N_j / D, N_j and D polynomials
/// in the `kinematic` symbols (of total degree up to 8, sines to the first power as in the
/// normal form; D = 1 whenever polynomial k_j of that degree exist); `None` if there are
/// none.
fn polynomial_combination(
    column: &[Poly],
    cand: &[usize],
    columns: &[Vec<Poly>],
    kinematic: &[Var],
) -> Option<Vec<(usize, Frac)>> {
    let vector = |col: &[Poly]| -> BTreeMap<(usize, Monomial), Frac> {
        let mut out = BTreeMap::new();
        for (i, e) in col.iter().enumerate() {
            for (m, c) in e.terms() {
                out.insert((i, m.clone()), Frac::from(Poly::constant(c.clone())));
            }
        }
        out
    };
    if column.iter().all(Poly::is_zero) {
        return Some(Vec::new());
    }
    if cand.is_empty() {
        return None;
    }
    // Monomials of degree exactly d, built from those of degree d − 1.
    let mut level: Vec<Monomial> = vec![Monomial::one()];
    let mut monos: Vec<Monomial> = level.clone();
    for _degree in 0..=8 {
        // Unknowns: N_j = Σ_μ α_jμ μ for j ∈ cand, then D = Σ_μ β_μ μ; the first product
        // μ·column that depends on the earlier ones gives column·D = Σ_j N_j columns[j]
        // with D ≠ 0 (μ is a normal-form monomial the earlier ones do not contain). With
        // μ = 1 first, a polynomial solution is found as D = 1 whenever one exists.
        let mut cols = Vec::new();
        let mut items = Vec::new();
        for &j in cand {
            for m in &monos {
                let mp = Poly::term(m.clone(), Q::int(1));
                let col: Vec<Poly> = columns[j].iter().map(|e| &mp * e).collect();
                cols.push(vector(&col));
                items.push((Some(j), m.clone()));
            }
        }
        for m in &monos {
            let mp = Poly::term(m.clone(), Q::int(1));
            let col: Vec<Poly> = column.iter().map(|e| &mp * e).collect();
            cols.push(vector(&col));
            items.push((None, m.clone()));
        }
        let deps = linsolve::column_dependencies(&cols);
        let found = deps
            .iter()
            .enumerate()
            .skip(cand.len() * monos.len())
            .find_map(|(idx, d)| d.as_ref().map(|list| (idx, list)));
        if let Some((idx, list)) = found {
            let mut den = Poly::term(items[idx].1.clone(), Q::int(1));
            let mut k: BTreeMap<usize, Poly> = BTreeMap::new();
            for (i, coef) in list {
                let (j, m) = &items[*i];
                let c = coef.to_poly()?.as_constant()?;
                let t = Poly::term(m.clone(), c);
                match j {
                    Some(j) => *k.entry(*j).or_insert_with(Poly::zero) += &t,
                    None => den = &den - &t,
                }
            }
            let den = Frac::from(den);
            return Some(
                k.into_iter()
                    .filter(|(_, p)| !p.is_zero())
                    .map(|(j, p)| (j, Frac::from(p).div(&den)))
                    .collect(),
            );
        }
        let mut next: Vec<Monomial> = Vec::new();
        for m in &level {
            for &v in kinematic {
                if v.kind() == VarKind::Sin && m.exp(v) > 0 {
                    continue;
                }
                let n = m.with_exp(v, m.exp(v) + 1);
                if !next.contains(&n) {
                    next.push(n);
                }
            }
        }
        monos.extend(next.iter().cloned());
        level = next;
    }
    None
}

/// [`dependencies`] when the entries hold no symbol but the state's (a numeric geometry): every
/// coefficient of a state monomial is a number.
fn numeric_dependencies(columns: &[Vec<Poly>]) -> Vec<crate::model::linsolve::Dependency> {
    let cols: Vec<BTreeMap<(usize, Monomial), Q>> = columns
        .iter()
        .map(|col| {
            let terms = col.iter().enumerate().flat_map(|(i, entry)| {
                entry
                    .terms()
                    .iter()
                    .map(move |(m, c)| ((i, m.clone()), c.clone()))
            });
            terms.collect()
        })
        .collect();
    linsolve::constant_column_dependencies(&cols)
}

/// [`dependencies`] by elimination over the field of rational functions of the non-state
/// symbols.
fn field_dependencies(
    robot: &Robot,
    columns: &[Vec<Poly>],
) -> Vec<crate::model::linsolve::Dependency> {
    let cols: Vec<BTreeMap<(usize, Monomial), Frac>> = columns
        .iter()
        .map(|col| {
            let mut out = BTreeMap::new();
            for (i, entry) in col.iter().enumerate() {
                for (m, c) in entry.group_by(|v| is_state(robot, v)) {
                    out.insert((i, m), Frac::from(c));
                }
            }
            out
        })
        .collect();
    linsolve::column_dependencies(&cols)
}

/// A group of the course's parameter vector found "by inspection": monomials of the dynamic
/// symbols whose regressor columns are proportional.
#[derive(Clone, Debug)]
pub struct InspectionParam {
    /// π_k as a polynomial in the description's dynamic symbols (e.g. `I1 + m1*l1^2`).
    pub value: Poly,
    /// Its column of Y (one entry per joint).
    pub column: Vec<Poly>,
}

/// The course's "by inspection" grouping (§20.8): for a description whose dynamic parameters
/// (symbols that occur only in masses, centres of mass, inertias, friction and motors) are
/// symbols, writes τ = Σ_k y_k π_k by grouping the monomials of the dynamic symbols whose
/// columns are proportional. Ordered by link, then by degree.
pub fn by_inspection(robot: &Robot, model: &SymbolicModel) -> Vec<InspectionParam> {
    let dynamic = dynamic_symbols(robot);
    let tau = model.tau(robot, true);
    let is_dyn = |v: Var| dynamic.contains_key(&v);
    // monomial of dynamic symbols -> column
    let mut cols: BTreeMap<Monomial, Vec<Poly>> = BTreeMap::new();
    for (i, t) in tau.iter().enumerate() {
        for (m, c) in t.group_by(is_dyn) {
            cols.entry(m)
                .or_insert_with(|| vec![Poly::zero(); tau.len()])[i] = c;
        }
    }
    cols.remove(&Monomial::one()); // terms free of dynamic symbols (none for rigid bodies)
                                   // (members with their factors, representative column)
    type Group = (Vec<(Monomial, Q)>, Vec<Poly>);
    let mut groups: Vec<Group> = Vec::new();
    'mono: for (m, col) in cols {
        for (members, rep) in groups.iter_mut() {
            if let Some(f) = proportional(&col, rep) {
                members.push((m, f));
                continue 'mono;
            }
        }
        groups.push((vec![(m, Q::ONE)], col));
    }
    let link_of = |m: &Monomial| {
        m.factors()
            .map(|(v, _)| dynamic.get(&v).copied().unwrap_or(0))
            .max()
            .unwrap_or(0)
    };
    let mut out: Vec<(usize, u32, InspectionParam)> = groups
        .into_iter()
        .map(|(members, column)| {
            let link = members.iter().map(|(m, _)| link_of(m)).max().unwrap_or(0);
            let deg = members.iter().map(|(m, _)| m.degree()).max().unwrap_or(0);
            let value = members
                .iter()
                .map(|(m, f)| Poly::term(m.clone(), f.clone()))
                .sum();
            (link, deg, InspectionParam { value, column })
        })
        .collect();
    out.sort_by_key(|a| (a.0, a.1));
    out.into_iter().map(|(_, _, p)| p).collect()
}

/// `Some(f)` with a = f·b for a rational constant f ≠ 0.
fn proportional(a: &[Poly], b: &[Poly]) -> Option<Q> {
    let mut f: Option<Q> = None;
    for (x, y) in a.iter().zip(b) {
        match (x.is_zero(), y.is_zero()) {
            (true, true) => continue,
            (true, false) | (false, true) => return None,
            _ => {}
        }
        let (mx, cx) = x.terms().last()?;
        let (my, cy) = y.terms().last()?;
        if mx != my {
            return None;
        }
        let ratio = cx / cy;
        match &f {
            None => f = Some(ratio),
            Some(g) if *g != ratio => return None,
            _ => {}
        }
        if *x != y.scale(f.as_ref()?) {
            return None;
        }
    }
    f
}

/// Symbols that occur only in inertial, friction and motor data, with the (1-based) link
/// they first occur in.
pub fn dynamic_symbols(robot: &Robot) -> BTreeMap<Var, usize> {
    let mut kinematic: Vec<Var> = robot.gravity.iter().flat_map(|p| p.vars()).collect();
    for l in &robot.links {
        for p in [
            &l.a,
            &l.d,
            &l.offset,
            &l.cos_alpha,
            &l.sin_alpha,
            &l.cos_theta,
            &l.sin_theta,
        ] {
            kinematic.extend(p.vars());
        }
        if let crate::robot::Placement::General { rot, pos, axis } = &l.placement {
            for p in rot.iter().flatten().chain(pos).chain(axis) {
                kinematic.extend(p.vars());
            }
        }
    }
    for m in robot.base.iter().chain(robot.tool.iter()) {
        kinematic.extend(m.iter().flatten().flat_map(|p| p.vars()));
    }
    let mut out = BTreeMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        let mut polys: Vec<&Poly> = l.inertial.polys().collect();
        polys.extend(l.viscous.iter());
        polys.extend(l.coulomb.iter());
        if let Some((a, b)) = &l.motor {
            polys.push(a);
            polys.push(b);
        }
        for p in polys {
            for v in p.vars() {
                if robot.symbols.role(v) == Role::Param && !kinematic.contains(&v) {
                    out.entry(v).or_insert(i + 1);
                }
            }
        }
    }
    out
}

/// One link's data as the description writes them (mass, centre of mass, inertia about the
/// centre of mass in link-frame axes, rotor and friction), recovered from standard parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkData<T> {
    /// Mass m = M.
    pub mass: T,
    /// Centre of mass r = (MX, MY, MZ) / M (zero when M = 0).
    pub com: [T; 3],
    /// Inertia about the centre of mass: I_C = I_O − m (rᵀr 1 − r rᵀ) (tensor entries).
    pub inertia: [[T; 3]; 3],
    /// Reflected rotor inertia k_r² I_m (IA), if the link has one.
    pub rotor: Option<T>,
    /// Viscous friction (FV), if declared.
    pub viscous: Option<T>,
    /// Coulomb friction (FS), if declared.
    pub coulomb: Option<T>,
}

impl Regressor {
    /// The inverse of π: per-link description data from standard-parameter values (e.g. the
    /// identified ones, or π itself), generic over exact rationals and `f64`.
    ///
    /// # Errors
    /// A message if `pi` has the wrong length.
    pub fn link_data<T: Scalar>(&self, pi: &[T]) -> std::result::Result<Vec<LinkData<T>>, String> {
        if pi.len() != self.p() {
            return Err(format!(
                "π has {} values, the robot has {} standard parameters",
                pi.len(),
                self.p()
            ));
        }
        let mut out = Vec::new();
        for link in 0..self.robot.n() {
            let get = |k: ParamKind| {
                self.params
                    .iter()
                    .position(|p| p.link == link && p.kind == k)
                    .map(|i| pi[i].clone())
            };
            let z = T::zero();
            let v = |k| get(k).unwrap_or_else(|| z.clone());
            let m = v(ParamKind::M);
            let mr = [v(ParamKind::MX), v(ParamKind::MY), v(ParamKind::MZ)];
            let com: [T; 3] = if m.is_zero() {
                [z.clone(), z.clone(), z.clone()]
            } else {
                mr.map(|x| x.div(&m))
            };
            let io = [
                [v(ParamKind::XX), v(ParamKind::XY), v(ParamKind::XZ)],
                [v(ParamKind::XY), v(ParamKind::YY), v(ParamKind::YZ)],
                [v(ParamKind::XZ), v(ParamKind::YZ), v(ParamKind::ZZ)],
            ];
            let rr = com.iter().fold(z.clone(), |acc, x| acc.add(&x.mul(x)));
            let inertia = std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    let rij = com[i].mul(&com[j]);
                    let shift = if i == j { rr.sub(&rij) } else { z.sub(&rij) };
                    io[i][j].sub(&m.mul(&shift))
                })
            });
            out.push(LinkData {
                mass: m,
                com,
                inertia,
                rotor: get(ParamKind::IA),
                viscous: get(ParamKind::FV),
                coulomb: get(ParamKind::FS),
            });
        }
        Ok(out)
    }
}

/// The arithmetic [`Regressor::link_data`] needs: implemented for exact [`Q`] and `f64`.
pub trait Scalar: Clone {
    /// Zero.
    fn zero() -> Self;
    /// Is this zero?
    fn is_zero(&self) -> bool;
    /// `self + o`.
    fn add(&self, o: &Self) -> Self;
    /// `self − o`.
    fn sub(&self, o: &Self) -> Self;
    /// `self · o`.
    fn mul(&self, o: &Self) -> Self;
    /// `self / o` (o ≠ 0).
    fn div(&self, o: &Self) -> Self;
}

impl Scalar for Q {
    fn zero() -> Self {
        Q::ZERO
    }
    fn is_zero(&self) -> bool {
        Q::is_zero(self)
    }
    fn add(&self, o: &Self) -> Self {
        self + o
    }
    fn sub(&self, o: &Self) -> Self {
        self - o
    }
    fn mul(&self, o: &Self) -> Self {
        self * o
    }
    fn div(&self, o: &Self) -> Self {
        self / o
    }
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn is_zero(&self) -> bool {
        *self == 0.0
    }
    fn add(&self, o: &Self) -> Self {
        self + o
    }
    fn sub(&self, o: &Self) -> Self {
        self - o
    }
    fn mul(&self, o: &Self) -> Self {
        self * o
    }
    fn div(&self, o: &Self) -> Self {
        self / o
    }
}
