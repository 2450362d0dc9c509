//! Lowering of canonical polynomials to the expression graph with a multivariate Horner
//! scheme: the variable occurring in the most terms is factored out, recursively, so that
//! `a·x·y + b·x·z + c` becomes `x·(a·y + b·z) + c`. Shared pieces across the entries of one
//! function are merged by the graph's hash-consing.

use crate::error::{Error, Result};
use crate::ir::graph::{Graph, Id, Input};
use crate::model::linsolve::Frac;
use crate::poly::{Poly, Var, Q};
use crate::robot::{JointVar, Robot};
use rustc_hash::FxHashMap;
use std::collections::HashMap;

/// What a polynomial variable becomes in generated code.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Leaf {
    /// A run-time input.
    Input(Input),
    /// A constant folded at emission.
    Const(f64),
    /// A prismatic displacement `q_i + offset`.
    Disp(u32, f64),
}

/// The `f64` of an exact coefficient of the model.
///
/// A coefficient beyond the range of `f64` (its nearest `f64` is infinite), or a non-zero one
/// that rounds to zero or to a subnormal `f64` (it would lose its term, or most of its
/// digits), is an error naming the value: the description's values are far outside SI
/// magnitudes.
///
/// # Errors
/// [`Error::Generation`] for such a coefficient.
pub fn coefficient(c: &Q) -> Result<f64> {
    let x = c.to_f64();
    let problem = if !x.is_finite() {
        "is too large for f64 (its magnitude must be below about 1.8e308)"
    } else if !c.is_zero() && !c.is_residue() && x.abs() < f64::MIN_POSITIVE {
        // (A residue's value is its f64: one that rounded to zero is a cancellation's
        // round-off, far below the file's own precision.)
        "is too small for f64 (it underflows: a non-zero magnitude must be above about 2.2e-308)"
    } else {
        return Ok(x);
    };
    Err(Error::generation(format!(
        "the constant {} of the model {problem}; help: give the description's values in SI \
         units, with magnitudes well inside the range of f64",
        scientific(c)
    )))
}

/// `≈2.5e308`: a rational in scientific notation with four significant digits, also beyond
/// the range of f64.
fn scientific(c: &Q) -> String {
    let (neg, m, e) = c.decimal_parts();
    let sign = if neg { "-" } else { "" };
    if m.is_finite() {
        format!("≈{sign}{m:.3}e{e}")
    } else {
        format!("{sign}beyond f64's range")
    }
}

/// The mapping of a robot's variables to graph leaves.
#[derive(Clone, Debug)]
pub struct Leaves {
    map: FxHashMap<Var, Leaf>,
    names: FxHashMap<Var, String>,
}

impl Leaves {
    /// Maps joint variables to inputs, variables with a numeric value (`values`, from
    /// [`Robot::param_values`]) to constants and `params` (free symbols, in field order) to
    /// `Params` fields.
    ///
    /// # Errors
    /// [`Error::Generation`] when a joint offset is not a number.
    pub fn new(robot: &Robot, values: &HashMap<Var, f64>, params: &[Var]) -> Result<Leaves> {
        let mut map: FxHashMap<Var, Leaf> =
            values.iter().map(|(v, x)| (*v, Leaf::Const(*x))).collect();
        for (k, v) in params.iter().enumerate() {
            map.insert(*v, Leaf::Input(Input::Param(k as u32)));
        }
        // Input i is coordinate i: with coupled joints the followers' variables have no leaf
        // (the reduced model is written in the leaders').
        for (i, &link) in robot.coordinates().iter().enumerate() {
            let l = &robot.links[link];
            let i = i as u32;
            match l.q {
                JointVar::Revolute { angle } => {
                    map.insert(Var::cos(angle), Leaf::Input(Input::Cos(i)));
                    map.insert(Var::sin(angle), Leaf::Input(Input::Sin(i)));
                }
                JointVar::Prismatic { d } => {
                    map.insert(d, Leaf::Disp(i, offset_value(robot, link, values)?));
                }
            }
            map.insert(l.qd, Leaf::Input(Input::Qd(i)));
            map.insert(l.qdd, Leaf::Input(Input::Qdd(i)));
            map.insert(l.sgn, Leaf::Input(Input::Sgn(i)));
        }
        let names = robot
            .symbols
            .vars()
            .map(|v| (v, robot.symbols.name(v).to_string()))
            .collect();
        Ok(Leaves { map, names })
    }

    /// A copy with every q̈_i bound to zero (for the bias torques n(q, q̇) = τ(q, q̇, 0)).
    pub fn without_qdd(&self) -> Leaves {
        let mut l = self.clone();
        for leaf in l.map.values_mut() {
            if matches!(leaf, Leaf::Input(Input::Qdd(_))) {
                *leaf = Leaf::Const(0.0);
            }
        }
        l
    }

    fn leaf(&self, g: &mut Graph, v: Var) -> Result<Id> {
        match self.map.get(&v) {
            Some(Leaf::Input(i)) => Ok(g.input(*i)),
            Some(Leaf::Const(x)) => Ok(g.constant(*x)),
            Some(Leaf::Disp(i, off)) => {
                let q = g.input(Input::Q(*i));
                let c = g.constant(*off);
                Ok(g.add(q, c))
            }
            None => Err(Error::generation(format!(
                "the symbol `{}` has no value and cannot be an input of the generated code",
                self.names.get(&v).map(String::as_str).unwrap_or("?")
            ))),
        }
    }

    /// Lowers a polynomial.
    ///
    /// # Errors
    /// As [`Leaves::new`], for a variable with no leaf.
    pub fn lower(&self, g: &mut Graph, p: &Poly) -> Result<Id> {
        let mut h = Horner::new(self, &[p], None);
        let terms = h.terms(p)?;
        h.horner(g, terms)
    }

    /// Lowers several polynomials into one graph, choosing the Horner variables by their
    /// frequency over all of them, which makes the factorisations of different entries alike
    /// and so shares more of their pieces.
    ///
    /// # Errors
    /// As [`Leaves::lower`].
    pub fn lower_all(&self, g: &mut Graph, polys: &[&Poly], strategy: Strategy) -> Result<Vec<Id>> {
        let mut h = Horner::new(self, polys, Some(strategy));
        polys
            .iter()
            .map(|p| {
                let terms = h.terms(p)?;
                h.horner(g, terms)
            })
            .collect()
    }

    /// Lowers a rational function num/den.
    ///
    /// # Errors
    /// As [`Leaves::lower`].
    pub fn lower_frac(&self, g: &mut Graph, f: &Frac) -> Result<Id> {
        let n = self.lower(g, &f.num)?;
        if f.den == Poly::one() {
            return Ok(n);
        }
        let d = self.lower(g, &f.den)?;
        Ok(g.div(n, d))
    }
}

/// A term of the Horner scheme: its factors (slot of [`Horner::vars`], exponent) and its
/// coefficient.
type Term = (Vec<(u32, u32)>, f64);

/// The multivariate Horner scheme over the variables of some polynomials, each numbered by
/// its slot: the variables in ascending order, so that a scan of the slots visits them in
/// [`Var`] order (the order ties are broken in).
struct Horner<'a> {
    leaves: &'a Leaves,
    /// `vars[slot]`, ascending.
    vars: Vec<Var>,
    /// Whether the slot is a rate (q̇, q̈ or sgn q̇), for [`Strategy::RatesFirst`].
    rate: Vec<bool>,
    /// The number of terms of all the polynomials the slot is in (for the tie-breaking
    /// strategies).
    global: Vec<usize>,
    strategy: Option<Strategy>,
    /// Scratch: the terms each slot is in, zero between calls.
    count: Vec<usize>,
}

impl<'a> Horner<'a> {
    fn new(leaves: &'a Leaves, polys: &[&Poly], strategy: Option<Strategy>) -> Horner<'a> {
        let mut vars: Vec<Var> = polys
            .iter()
            .flat_map(|p| p.terms().iter().flat_map(|(m, _)| m.factors().map(|f| f.0)))
            .collect();
        vars.sort_unstable();
        vars.dedup();
        let rate = vars
            .iter()
            .map(|v| {
                matches!(
                    leaves.map.get(v),
                    Some(Leaf::Input(Input::Qd(_) | Input::Qdd(_) | Input::Sgn(_)))
                )
            })
            .collect();
        let mut global = vec![0; vars.len()];
        if strategy.is_some() {
            for p in polys {
                for (m, _) in p.terms() {
                    for (v, _) in m.factors() {
                        global[Self::slot_in(&vars, v)] += 1;
                    }
                }
            }
        }
        let count = vec![0; vars.len()];
        Horner {
            leaves,
            vars,
            rate,
            global,
            strategy,
            count,
        }
    }

    fn slot_in(vars: &[Var], v: Var) -> usize {
        vars.binary_search(&v)
            .expect("a variable of the polynomials")
    }

    /// The terms of `p` (one of the polynomials).
    fn terms(&self, p: &Poly) -> Result<Vec<Term>> {
        p.terms()
            .iter()
            .map(|(m, c)| {
                let f = m
                    .factors()
                    .map(|(v, e)| (Self::slot_in(&self.vars, v) as u32, e))
                    .collect();
                Ok((f, coefficient(c)?))
            })
            .collect()
    }

    fn leaf(&self, g: &mut Graph, slot: u32) -> Result<Id> {
        self.leaves.leaf(g, self.vars[slot as usize])
    }

    fn horner(&mut self, g: &mut Graph, terms: Vec<Term>) -> Result<Id> {
        if terms.is_empty() {
            return Ok(g.constant(0.0));
        }
        // A coefficient common to every term (up to sign) is multiplied once.
        let c0 = terms[0].1.abs();
        if terms.len() > 1 && c0 != 1.0 && terms.iter().all(|t| t.1.abs() == c0) {
            let scaled = terms.into_iter().map(|(f, c)| (f, c / c0)).collect();
            let inner = self.horner(g, scaled)?;
            let c = g.constant(c0);
            return Ok(g.mul(c, inner));
        }
        let mut touched: Vec<u32> = Vec::new();
        for t in &terms {
            for &(s, _) in &t.0 {
                let c = &mut self.count[s as usize];
                if *c == 0 {
                    touched.push(s);
                }
                *c += 1;
            }
        }
        touched.sort_unstable();
        let mut best: Option<(u32, usize)> = None;
        let mut best_key = (0usize, 0usize, 0usize);
        for s in touched {
            let c = std::mem::take(&mut self.count[s as usize]);
            let (rate, global) = (usize::from(self.rate[s as usize]), self.global[s as usize]);
            let key = match self.strategy {
                _ if c < 2 => (0, c, 0),
                None | Some(Strategy::Greedy) => (0, c, 0),
                Some(Strategy::GlobalTie) => (0, c, global),
                Some(Strategy::RatesFirst) => (rate, c, global),
            };
            if best.is_none() || key > best_key {
                best = Some((s, c));
                best_key = key;
            }
        }
        match best {
            Some((v, c)) if c >= 2 => {
                let mut with = Vec::new();
                let mut without = Vec::new();
                for t in terms {
                    if let Some(pos) = t.0.iter().position(|(w, _)| *w == v) {
                        let mut f = t.0;
                        if f[pos].1 > 1 {
                            f[pos].1 -= 1;
                        } else {
                            f.remove(pos);
                        }
                        with.push((f, t.1));
                    } else {
                        without.push(t);
                    }
                }
                let inner = self.horner(g, with)?;
                let x = self.leaf(g, v)?;
                let f = g.mul(inner, x);
                let rest = self.horner(g, without)?;
                Ok(g.add(rest, f))
            }
            _ => {
                // No variable is shared: group the products by coefficient magnitude, so each
                // distinct coefficient is multiplied once.
                let mut groups: Vec<(f64, Vec<Term>)> = Vec::new();
                for t in terms {
                    let c = t.1.abs();
                    match groups.iter_mut().find(|(k, _)| *k == c) {
                        Some((_, v)) => v.push((t.0, t.1 / c)),
                        None => groups.push((c, vec![(t.0, t.1 / c)])),
                    }
                }
                let mut acc = g.constant(0.0);
                for (c, ts) in groups {
                    let mut inner = g.constant(0.0);
                    for t in &ts {
                        let p = self.product(g, t)?;
                        inner = g.add(inner, p);
                    }
                    let k = g.constant(c);
                    let p = g.mul(k, inner);
                    acc = g.add(acc, p);
                }
                Ok(acc)
            }
        }
    }

    fn product(&self, g: &mut Graph, t: &Term) -> Result<Id> {
        let mut acc = g.constant(1.0);
        for &(v, e) in &t.0 {
            let x = self.leaf(g, v)?;
            for _ in 0..e {
                acc = g.mul(acc, x);
            }
        }
        let c = g.constant(t.1);
        Ok(g.mul(c, acc))
    }
}

/// How the Horner scheme picks the variable to factor out.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// The variable in the most terms (ties: the first variable).
    Greedy,
    /// The variable in the most terms (ties: the most frequent over the whole function).
    GlobalTie,
    /// q̇, q̈ and sgn(q̇) before anything else, then as `GlobalTie`.
    RatesFirst,
}

impl Strategy {
    /// Every strategy, in the order they are tried.
    pub const ALL: [Strategy; 3] = [Strategy::Greedy, Strategy::GlobalTie, Strategy::RatesFirst];
}

/// The numeric offset of joint `i`.
///
/// # Errors
/// [`Error::Generation`] when it depends on a symbol without a value.
pub fn offset_value(robot: &Robot, i: usize, values: &HashMap<Var, f64>) -> Result<f64> {
    let mut missing = false;
    let x = robot.links[i].offset.eval(&mut |v| match values.get(&v) {
        Some(x) => *x,
        None => {
            missing = true;
            f64::NAN
        }
    });
    if missing {
        return Err(Error::generation(format!(
            "the offset of joint {} depends on a symbol without a value (give it a value in {})",
            i + 1,
            robot.file
        )));
    }
    Ok(x)
}
