//! Sharing among the parameter-only linear combinations of a graph.
//!
//! With runtime inertial parameters the generated functions compute many linear forms of the
//! `Params` fields with constant coefficients (`p.M3 + p.M4 + p.M5 + p.M6`,
//! `p.M6 + (p.M4 + p.M5)`, `0.0203 · (…)`, …). They share sub-sums, but associated
//! differently, so hash-consing does not see it. This pass finds the maximal linear forms in
//! the parameter leaves (the inputs taken as parameters, and the nodes that depend on them
//! alone, such as products of kinematic symbols) that the rest of the graph reads, flattens
//! them with exact coefficients (every f64 is a dyadic rational m · 2^e, so sums and products
//! of the graph's constants are exact and need no gcd), extracts common pairs greedily
//! (Paar's algorithm, generalised to a pair of terms with a fixed coefficient ratio:
//! `t = x + r·y` replaces `c·x + c·r·y` in every form where it occurs), and emits each form
//! with the terms of equal |coefficient| summed before one multiplication. Every coefficient
//! is rounded to f64 once, where it is emitted. Three pair orders are tried; the rebuilt graph
//! is kept only if it evaluates fewer `+ − × ÷` than the input.
//!
//! One file: the sharing is one pass (collect the linear forms, factor them, rewrite the graph)
//! over private types that no other module needs.

use crate::ir::graph::{Graph, Id, Input, Node};
use dashu_int::ops::{Gcd, UnsignedAbs};
use dashu_int::IBig;
use dashu_ratio::RBig;
use std::collections::BTreeMap;

/// An exact dyadic rational m · 2^e, normalised (m odd, or m = 0 and e = 0) so that equal
/// values are equal structurally. Sums and products of f64 values stay dyadic.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
struct Coef {
    m: IBig,
    e: i64,
}

impl Coef {
    fn new(m: IBig, e: i64) -> Coef {
        match m.trailing_zeros() {
            None => Coef::default(),
            Some(z) => Coef {
                m: m >> z,
                e: e + z as i64,
            },
        }
    }

    fn of(x: f64) -> Option<Coef> {
        if !x.is_finite() {
            return None;
        }
        if x == 0.0 {
            return Some(Coef::default());
        }
        // x = ± mant · 2^exp with a 53-bit mant (subnormals: the stored bits).
        let bits = x.to_bits();
        let raw_exp = ((bits >> 52) & 0x7ff) as i64;
        let frac = bits & ((1 << 52) - 1);
        let (mant, exp) = if raw_exp == 0 {
            (frac, -1074)
        } else {
            (frac | (1 << 52), raw_exp - 1075)
        };
        let sign = if x < 0.0 { -1 } else { 1 };
        Some(Coef::new(IBig::from(mant) * sign, exp))
    }

    fn one() -> Coef {
        Coef { m: IBig::ONE, e: 0 }
    }

    fn is_zero(&self) -> bool {
        self.m.is_zero()
    }

    fn is_one(&self) -> bool {
        self.e == 0 && self.m.is_one()
    }

    fn is_negative(&self) -> bool {
        self.m < IBig::ZERO
    }

    fn abs(&self) -> Coef {
        Coef {
            m: IBig::from((&self.m).unsigned_abs()),
            e: self.e,
        }
    }

    fn neg(&self) -> Coef {
        Coef {
            m: -&self.m,
            e: self.e,
        }
    }

    fn mul(&self, o: &Coef) -> Coef {
        if self.is_zero() || o.is_zero() {
            return Coef::default();
        }
        // odd · odd is odd: already normal.
        Coef {
            m: &self.m * &o.m,
            e: self.e + o.e,
        }
    }

    fn add(&self, o: &Coef) -> Coef {
        if self.is_zero() {
            return o.clone();
        }
        if o.is_zero() {
            return self.clone();
        }
        let (lo, hi) = if self.e <= o.e { (self, o) } else { (o, self) };
        Coef::new(&lo.m + (&hi.m << (hi.e - lo.e) as usize), lo.e)
    }

    /// The exact ratio `self / o` (o ≠ 0) as a reduced `(numerator, odd denominator > 0,
    /// power of two)`.
    fn ratio(&self, o: &Coef) -> Ratio {
        let (mut n, mut d) = (self.m.clone(), o.m.clone());
        if d < IBig::ZERO {
            n = -n;
            d = -d;
        }
        if !d.is_one() {
            // Mantissas of f64 products: mostly small enough for a machine-word gcd.
            let g = match (i128::try_from(&n), i128::try_from(&d)) {
                (Ok(a), Ok(b)) => {
                    IBig::from(crate::poly::gcd_u128(a.unsigned_abs(), b.unsigned_abs()))
                }
                _ => IBig::from((&n).gcd(&d)),
            };
            if !g.is_one() {
                n /= &g;
                d /= &g;
            }
        }
        (n, d, self.e - o.e)
    }

    /// The nearest f64, if finite.
    fn float(&self) -> Option<f64> {
        float_of(&(self.m.clone(), IBig::ONE, self.e))
    }
}

/// n / d · 2^e.
type Ratio = (IBig, IBig, i64);

fn is_unit(r: &Ratio) -> bool {
    r.2 == 0 && r.1.is_one() && (&r.0).unsigned_abs().is_one()
}

/// The nearest f64 of a ratio, if finite.
fn float_of((n, d, e): &Ratio) -> Option<f64> {
    let (mut n, mut d) = (n.clone(), d.clone());
    if *e >= 0 {
        n <<= *e as usize;
    } else {
        d <<= (-*e) as usize;
    }
    Some(RBig::from_parts_signed(n, d).to_f64().value()).filter(|x| x.is_finite())
}

/// A term of a linear form: a leaf's node id in the input graph, or `base + k` for the `k`-th
/// extracted temporary.
type Term = u32;

/// An affine form Σ c_t · t + constant with exact coefficients (no zero coefficient stored).
#[derive(Clone, Debug, Default, PartialEq)]
struct Form {
    terms: BTreeMap<Term, Coef>,
    constant: Coef,
}

impl Form {
    fn leaf(t: Term) -> Form {
        Form {
            terms: BTreeMap::from([(t, Coef::one())]),
            constant: Coef::default(),
        }
    }

    fn constant(c: Coef) -> Form {
        Form {
            terms: BTreeMap::new(),
            constant: c,
        }
    }

    fn is_constant(&self) -> bool {
        self.terms.is_empty()
    }

    fn scaled(&self, c: &Coef) -> Form {
        if c.is_zero() {
            return Form::default();
        }
        Form {
            terms: self.terms.iter().map(|(&t, k)| (t, k.mul(c))).collect(),
            constant: self.constant.mul(c),
        }
    }

    /// `self + s · o` with `s = ±1`.
    fn plus(&self, o: &Form, negate: bool) -> Form {
        let mut f = self.clone();
        let signed = |k: &Coef| if negate { k.neg() } else { k.clone() };
        for (&t, k) in &o.terms {
            let e = f.terms.entry(t).or_default();
            *e = e.add(&signed(k));
            if e.is_zero() {
                f.terms.remove(&t);
            }
        }
        f.constant = f.constant.add(&signed(&o.constant));
        f
    }
}

/// An extracted temporary `x + r·y`.
#[derive(Clone, Debug)]
struct Temp {
    x: Term,
    y: Term,
    r: Ratio,
}

/// How pairs are chosen.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Extraction {
    /// Pairs whose coefficient ratio is ±1 only (a temporary costs one addition).
    Unit,
    /// Pairs with any fixed ratio (a temporary costs an addition and maybe a multiplication),
    /// the most frequent first.
    Any,
    /// Pairs with any fixed ratio, those with ratio ±1 first while one occurs twice.
    UnitFirst,
}

/// Rewrites each form, greedily, as multiples of earlier forms plus a residual: while some
/// earlier form k and a power-of-two multiple α (±1 included) cancel more terms of the
/// residual than the one or two operations `α · form_k` costs, the residual becomes
/// `residual − α · form_k` and the form gets the term `α · (refs + k)`. The earlier forms are
/// taken as they were given (their own references expanded), so a form such as
/// `−(B + C)` costs one addition once B and C are computed.
///
/// Only forms without a constant (`usable`) are referenced.
fn reuse_earlier(forms: &mut [BTreeMap<Term, Coef>], usable: &[bool], refs: Term) {
    let original: Vec<BTreeMap<Term, Coef>> = forms.to_vec();
    for k in 1..forms.len() {
        let mut residual = original[k].clone();
        let mut uses: BTreeMap<Term, Coef> = BTreeMap::new();
        loop {
            // (gain, earlier form, α); the first best, so the result is deterministic.
            let mut best: Option<(i64, usize, Coef)> = None;
            for (j, earlier) in original[..k].iter().enumerate() {
                if !usable[j] || earlier.len() < 2 || uses.contains_key(&(refs + j as Term)) {
                    continue;
                }
                let mut tried: Vec<Coef> = Vec::new();
                for (t, c) in earlier {
                    let Some(r) = residual.get(t) else { continue };
                    let (n, d, e) = r.ratio(c);
                    if !d.is_one() {
                        continue;
                    }
                    let alpha = Coef::new(n, e);
                    if tried.contains(&alpha) {
                        continue;
                    }
                    let mut after = residual.len() as i64;
                    for (u, cu) in earlier {
                        match residual.get(u) {
                            Some(ru) if *ru == alpha.mul(cu) => after -= 1,
                            Some(_) => {}
                            None => after += 1,
                        }
                    }
                    let cost = 1 + i64::from(!alpha.abs().is_one());
                    let gain = residual.len() as i64 - after - cost;
                    if gain > 0 && best.as_ref().is_none_or(|b| gain > b.0) {
                        best = Some((gain, j, alpha.clone()));
                    }
                    tried.push(alpha);
                }
            }
            let Some((_, j, alpha)) = best else { break };
            for (u, cu) in &original[j] {
                let e = residual.entry(*u).or_default();
                *e = e.add(&alpha.mul(cu).neg());
                if e.is_zero() {
                    residual.remove(u);
                }
            }
            uses.insert(refs + j as Term, alpha);
        }
        if !uses.is_empty() {
            residual.extend(uses);
            forms[k] = residual;
        }
    }
}

/// The greedy pair extraction (Paar) over `forms`; temporaries are numbered from `base`.
fn extract(forms: &mut [BTreeMap<Term, Coef>], base: Term, mode: Extraction) -> Vec<Temp> {
    type Key = (Term, Term, Ratio);
    let mut temps = Vec::new();
    let pairs = |f: &BTreeMap<Term, Coef>| -> Vec<Key> {
        let terms: Vec<(&Term, &Coef)> = f.iter().collect();
        let mut out = Vec::new();
        for (i, &(&x, cx)) in terms.iter().enumerate() {
            for &(&y, cy) in &terms[i + 1..] {
                let r = cy.ratio(cx);
                if mode == Extraction::Unit && !is_unit(&r) {
                    continue;
                }
                out.push((x, y, r));
            }
        }
        out
    };
    let mut counts: BTreeMap<Key, usize> = BTreeMap::new();
    for f in forms.iter() {
        for k in pairs(f) {
            *counts.entry(k).or_insert(0) += 1;
        }
    }
    loop {
        // The pair in the most forms; on ties a unit ratio (no multiplication), then the
        // smallest key, so the result is deterministic.
        let mut best: Option<(&Key, (usize, usize))> = None;
        for (k, &c) in &counts {
            let unit = usize::from(is_unit(&k.2));
            let score = match mode {
                Extraction::UnitFirst if c >= 2 => (unit, c),
                Extraction::UnitFirst => (0, c),
                _ => (c, unit),
            };
            if best.as_ref().is_none_or(|b| score > b.1) {
                best = Some((k, score));
            }
        }
        let Some((key, _)) = best else { break };
        if counts[key] < 2 {
            break;
        }
        let key = key.clone();
        let (x, y, r) = key;
        let t = base + temps.len() as Term;
        for f in forms.iter_mut() {
            let (Some(cx), Some(cy)) = (f.get(&x), f.get(&y)) else {
                continue;
            };
            if cy.ratio(cx) != r {
                continue;
            }
            let cx = cx.clone();
            for k in pairs(f) {
                if let Some(c) = counts.get_mut(&k) {
                    *c -= 1;
                    if *c == 0 {
                        counts.remove(&k);
                    }
                }
            }
            f.remove(&x);
            f.remove(&y);
            f.insert(t, cx);
            for k in pairs(f) {
                *counts.entry(k).or_insert(0) += 1;
            }
        }
        temps.push(Temp { x, y, r });
    }
    temps
}

/// Builds the forms and temporaries in a new graph.
struct Emit<'a> {
    refs: Term,
    base: Term,
    temps: &'a [Temp],
    temp_ids: Vec<Option<Id>>,
    /// The emitted targets, for the references of later ones.
    target_ids: Vec<Option<Id>>,
}

impl Emit<'_> {
    fn term(&mut self, g: &mut Graph, map: &[Id], t: Term) -> Option<Id> {
        if t < self.refs {
            return Some(map[t as usize]);
        }
        if t < self.base {
            return self.target_ids[(t - self.refs) as usize];
        }
        let k = (t - self.base) as usize;
        if let Some(id) = self.temp_ids[k] {
            return Some(id);
        }
        let Temp { x, y, ref r } = self.temps[k];
        let r = float_of(r)?;
        let (a, b) = (self.term(g, map, x)?, self.term(g, map, y)?);
        let c = g.constant(r);
        let m = g.mul(c, b);
        let id = g.add(a, m);
        self.temp_ids[k] = Some(id);
        Some(id)
    }

    /// Σ c_t t + c₀, the terms of equal |c| summed before one multiplication.
    fn form(
        &mut self,
        g: &mut Graph,
        map: &[Id],
        terms: &BTreeMap<Term, Coef>,
        constant: &Coef,
    ) -> Option<Id> {
        // Groups in order of their first term.
        let mut groups: Vec<(Coef, Vec<(Term, bool)>)> = Vec::new();
        for (&t, c) in terms {
            let a = c.abs();
            let neg = c.is_negative();
            match groups.iter_mut().find(|(k, _)| *k == a) {
                Some((_, v)) => v.push((t, neg)),
                None => groups.push((a, vec![(t, neg)])),
            }
        }
        let mut total: Option<Id> = None;
        for (a, mut members) in groups {
            let flip = members.iter().all(|m| m.1);
            if flip {
                for m in &mut members {
                    m.1 = false;
                }
            }
            // Positive terms first, so the sum starts without a negation.
            members.sort_by_key(|m| m.1);
            let mut acc: Option<Id> = None;
            for (t, neg) in members {
                let x = self.term(g, map, t)?;
                acc = Some(match acc {
                    None => x,
                    Some(s) if neg => g.sub(s, x),
                    Some(s) => g.add(s, x),
                });
            }
            let mut v = acc?;
            if !a.is_one() {
                let c = g.constant(a.float()?);
                v = g.mul(c, v);
            }
            if flip {
                v = g.neg(v);
            }
            total = Some(match total {
                None => v,
                Some(s) => g.add(s, v),
            });
        }
        let c = constant.float()?;
        Some(match total {
            None => g.constant(c),
            Some(s) if c != 0.0 => {
                let k = g.constant(c);
                g.add(s, k)
            }
            Some(s) => s,
        })
    }
}

/// The linear forms of the nodes needed for `outputs`: `Some` for a constant, a leaf, or a
/// sum, difference, negation, constant multiple or constant quotient of such. The leaves are
/// the inputs matching `is_param` and the other nodes that depend on them alone (products of
/// parameters, …: the atoms, marked `true`).
fn classify(
    g: &Graph,
    live: &[bool],
    is_param: &impl Fn(Input) -> bool,
) -> (Vec<Option<Form>>, Vec<bool>) {
    let mut lin: Vec<Option<Form>> = vec![None; g.nodes().len()];
    let mut atom = vec![false; g.nodes().len()];
    for (i, n) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        let f = |k: Id| lin[k.index()].as_ref();
        let mut form = match *n {
            Node::Const(b) => Coef::of(f64::from_bits(b)).map(Form::constant),
            Node::Input(x) if is_param(x) => Some(Form::leaf(i as Term)),
            Node::Input(_) | Node::Sqrt(_) => None,
            Node::Add(a, b) => f(a).zip(f(b)).map(|(a, b)| a.plus(b, false)),
            Node::Sub(a, b) => f(a).zip(f(b)).map(|(a, b)| a.plus(b, true)),
            Node::Neg(a) => f(a).map(|a| a.scaled(&Coef::one().neg())),
            Node::Mul(a, b) => match (f(a), f(b)) {
                (Some(a), Some(b)) if a.is_constant() => Some(b.scaled(&a.constant)),
                (Some(a), Some(b)) if b.is_constant() => Some(a.scaled(&b.constant)),
                _ => None,
            },
            Node::Div(a, b) => match (f(a), f(b)) {
                // Division by a power of two (other constant divisors are folded into
                // multiplications when the graph is built).
                (Some(a), Some(b))
                    if b.is_constant() && (&b.constant.m).unsigned_abs().is_one() =>
                {
                    Some(a.scaled(&Coef {
                        m: b.constant.m.clone(),
                        e: -b.constant.e,
                    }))
                }
                _ => None,
            },
        };
        if form.is_none() {
            let param_only = !matches!(*n, Node::Const(_) | Node::Input(_))
                && n.children().all(|c| f(c).is_some());
            if param_only {
                form = Some(Form::leaf(i as Term));
                atom[i] = true;
            }
        }
        lin[i] = form;
    }
    (lin, atom)
}

/// [`share_linear_forms_of`] with `Input::Param` and `Input::Pi` as the parameters.
pub fn share_linear_forms(g: &Graph, outputs: &[Id]) -> (Graph, Vec<Id>) {
    share_linear_forms_of(g, outputs, |i| matches!(i, Input::Param(_) | Input::Pi(_)))
}

/// Computes the linear forms in the inputs matching `is_param` (with constant coefficients)
/// that the rest of the graph consumes, or that are outputs, together with shared
/// temporaries; everything else is rebuilt unchanged. Returns the rebuilt graph and its
/// outputs if it evaluates fewer `+ − × ÷` than `g`, else a copy of `g` and `outputs`.
pub fn share_linear_forms_of(
    g: &Graph,
    outputs: &[Id],
    is_param: impl Fn(Input) -> bool,
) -> (Graph, Vec<Id>) {
    let original = || (g.clone(), outputs.to_vec());
    let live = g.live(outputs);
    let reads_params = g
        .nodes()
        .iter()
        .zip(&live)
        .any(|(n, l)| *l && matches!(*n, Node::Input(i) if is_param(i)));
    if !reads_params {
        return original();
    }
    let (lin, atom) = classify(g, &live, &is_param);
    // The forms to compute: linear nodes that are outputs or read by a non-linear node.
    let mut needed = vec![false; lin.len()];
    for &o in outputs {
        needed[o.index()] = lin[o.index()].is_some();
    }
    for (i, n) in g.nodes().iter().enumerate() {
        if !live[i] || (lin[i].is_some() && !atom[i]) {
            continue;
        }
        let mut mark = |k: Id| {
            if lin[k.index()].is_some() {
                needed[k.index()] = true;
            }
        };
        n.children().for_each(&mut mark);
    }
    let targets: Vec<usize> = (0..lin.len())
        .filter(|&i| needed[i] && lin[i].as_ref().is_some_and(|f| f.terms.len() >= 2))
        .collect();
    if targets.is_empty() {
        return original();
    }
    // Terms: the input graph's leaves, then references to earlier targets, then temporaries.
    let refs = g.nodes().len() as Term;
    let base = refs + targets.len() as Term;
    let mut best = original();
    let mut best_ops = g.count(outputs).arith();
    for (mode, reuse) in [
        (Extraction::Unit, false),
        (Extraction::Any, false),
        (Extraction::UnitFirst, false),
        (Extraction::Unit, true),
        (Extraction::Any, true),
        (Extraction::UnitFirst, true),
    ] {
        let mut forms: Vec<BTreeMap<Term, Coef>> = targets
            .iter()
            .map(|&i| lin[i].as_ref().map(|f| f.terms.clone()).unwrap_or_default())
            .collect();
        if reuse {
            let usable: Vec<bool> = targets
                .iter()
                .map(|&i| lin[i].as_ref().is_some_and(|f| f.constant.is_zero()))
                .collect();
            reuse_earlier(&mut forms, &usable, refs);
        }
        let temps = extract(&mut forms, base, mode);
        let parts = Parts {
            live: &live,
            lin: &lin,
            atom: &atom,
            needed: &needed,
            targets: &targets,
        };
        let Some(built) = rebuild(g, outputs, &parts, &forms, &temps) else {
            continue;
        };
        let ops = built.0.count(&built.1).arith();
        if ops < best_ops {
            best_ops = ops;
            best = built;
        }
    }
    best
}

/// What [`classify`] found, per node of the input graph.
struct Parts<'a> {
    live: &'a [bool],
    lin: &'a [Option<Form>],
    atom: &'a [bool],
    /// Linear nodes that are outputs or read by non-linear nodes or atoms.
    needed: &'a [bool],
    /// The needed nodes with two terms or more, in order (the forms extraction works on).
    targets: &'a [usize],
}

/// The graph with the needed linear nodes replaced by the extracted forms.
fn rebuild(
    g: &Graph,
    outputs: &[Id],
    parts: &Parts<'_>,
    forms: &[BTreeMap<Term, Coef>],
    temps: &[Temp],
) -> Option<(Graph, Vec<Id>)> {
    let Parts {
        live,
        lin,
        atom,
        needed,
        targets,
    } = *parts;
    let mut out = Graph::new();
    let mut map: Vec<Id> = vec![Id::UNSET; g.nodes().len()];
    let refs = g.nodes().len() as Term;
    let mut emit = Emit {
        refs,
        base: refs + targets.len() as Term,
        temps,
        temp_ids: vec![None; temps.len()],
        target_ids: vec![None; targets.len()],
    };
    let mut next = 0usize;
    for (i, n) in g.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        let m = |k: Id| map[k.index()];
        map[i] = match *n {
            leaf @ (Node::Const(_) | Node::Input(_)) => out.fold(leaf),
            // A linear node read only by linear nodes is part of their forms.
            _ if lin[i].is_some() && !atom[i] && !needed[i] => continue,
            _ if lin[i].is_some() && !atom[i] => {
                let f = lin[i].as_ref()?;
                if targets.get(next) == Some(&i) {
                    next += 1;
                    let id = emit.form(&mut out, &map, &forms[next - 1], &f.constant)?;
                    emit.target_ids[next - 1] = Some(id);
                    id
                } else {
                    emit.form(&mut out, &map, &f.terms, &f.constant)?
                }
            }
            n => out.fold(n.map_children(m)),
        };
    }
    let outs = outputs.iter().map(|&o| map[o.index()]).collect();
    Some((out, outs))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift64*).
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
        }
        fn below(&mut self, n: usize) -> usize {
            (self.next() % n as u64) as usize
        }
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn values(g: &Graph, outs: &[Id], seed: u64) -> Vec<f64> {
        let mut r = Rng(seed);
        let vals: Vec<f64> = (0..64).map(|_| r.unit() * 4.0 - 2.0).collect();
        g.eval(outs, &mut |i| match i {
            Input::Param(k) | Input::Pi(k) => vals[k as usize],
            Input::Qd(k) => vals[32 + k as usize],
            _ => 0.5,
        })
    }

    /// Random linear forms over a few parameters, associated at random, each consumed by a
    /// multiplication with a joint velocity.
    fn random_graph(seed: u64) -> (Graph, Vec<Id>) {
        let mut r = Rng(seed);
        let mut g = Graph::new();
        let params: Vec<Id> = (0..8).map(|k| g.input(Input::Param(k))).collect();
        let coefs = [1.0, 1.0, 1.0, -1.0, 0.5, 0.0203, 0.8636, 2.0, 0.15];
        let mut outs = Vec::new();
        for f in 0..24 {
            let k = 2 + r.below(5);
            let mut terms: Vec<Id> = Vec::new();
            for _ in 0..k {
                let p = params[r.below(params.len())];
                let c = g.constant(coefs[r.below(coefs.len())]);
                terms.push(g.mul(c, p));
            }
            while terms.len() > 1 {
                let a = terms.swap_remove(r.below(terms.len()));
                let b = terms.swap_remove(r.below(terms.len()));
                let s = if r.below(4) == 0 {
                    g.sub(a, b)
                } else {
                    g.add(a, b)
                };
                let s = if r.below(5) == 0 {
                    let c = g.constant(coefs[r.below(coefs.len())]);
                    g.mul(c, s)
                } else {
                    s
                };
                terms.push(s);
            }
            let q = g.input(Input::Qd(f % 4));
            outs.push(g.mul(q, terms[0]));
        }
        (g, outs)
    }

    #[test]
    fn random_forms_keep_their_values_with_fewer_operations() {
        for seed in 1..20u64 {
            let (g, outs) = random_graph(seed * 7919);
            let (h, houts) = share_linear_forms(&g, &outs);
            let (a, b) = (g.count(&outs).arith(), h.count(&houts).arith());
            assert!(b < a, "seed {seed}: {b} ops, not fewer than {a}");
            for s in 1..4 {
                let (x, y) = (values(&g, &outs, s), values(&h, &houts, s));
                for (x, y) in x.iter().zip(&y) {
                    let scale = x.abs().max(1.0);
                    assert!((x - y).abs() <= 1e-12 * scale, "seed {seed}: {x} vs {y}");
                }
            }
            // Deterministic: the same graph again.
            let (h2, houts2) = share_linear_forms(&g, &outs);
            assert_eq!(h.nodes(), h2.nodes());
            assert_eq!(houts, houts2);
        }
    }

    #[test]
    fn shares_differently_associated_sums() {
        let mut g = Graph::new();
        let m: Vec<Id> = (0..5).map(|k| g.input(Input::Pi(k))).collect();
        // M3 + M4 + M5 + M6, M6 + (M4 + M5), M6 + (M5 + (M4 + (M3 + M2))), 0.0203 (M4 + M5 + M6)
        let a = g.sum([m[1], m[2], m[3], m[4]]);
        let s = g.add(m[2], m[3]);
        let b = g.add(m[4], s);
        let t = g.add(m[1], m[0]);
        let t = g.add(m[2], t);
        let t = g.add(m[3], t);
        let c = g.add(m[4], t);
        let k = g.constant(0.0203);
        let d = g.mul(k, b);
        let outs = [a, b, c, d];
        let (h, houts) = share_linear_forms(&g, &outs);
        // M4 + M5 + M6 once (2), + M3 (1), + M2 (1), × 0.0203 (1).
        assert_eq!(h.count(&houts).arith(), 5);
        assert!(g.count(&outs).arith() > 5);
        let (x, y) = (values(&g, &outs, 3), values(&h, &houts, 3));
        for (x, y) in x.iter().zip(&y) {
            assert!((x - y).abs() <= 1e-15 * x.abs().max(1.0));
        }
    }

    /// A form that is a combination of earlier ones, `D = −(B + C)` with B and C sharing no
    /// pair with it that pays, costs one addition once B and C are computed.
    #[test]
    fn reuses_earlier_forms() {
        let build = |with_d: bool| {
            let mut g = Graph::new();
            let p: Vec<Id> = (0..6).map(|k| g.input(Input::Param(k))).collect();
            let k = |g: &mut Graph, c: f64, x: Id| {
                let c = g.constant(c);
                g.mul(c, x)
            };
            let q = g.input(Input::Qd(0));
            // B = 0.3 p0 + 0.7 p1 + p2, C = 0.3 p0 + 0.7 p1 − p3 + 0.9 p4.
            let (a, b) = (k(&mut g, 0.3, p[0]), k(&mut g, 0.7, p[1]));
            let ab = g.add(a, b);
            let bb = g.add(ab, p[2]);
            let c4 = k(&mut g, 0.9, p[4]);
            let t = g.sub(c4, p[3]);
            let cc = g.add(ab, t);
            let mut outs = vec![g.mul(q, bb), g.mul(q, cc)];
            if with_d {
                // D expanded: −0.6 p0 − 1.4 p1 − p2 + p3 − 0.9 p4, built term by term.
                let terms = [
                    k(&mut g, -0.6, p[0]),
                    k(&mut g, -1.4, p[1]),
                    g.neg(p[2]),
                    p[3],
                    k(&mut g, -0.9, p[4]),
                ];
                let d = g.sum(terms);
                outs.push(g.mul(q, d));
            }
            let (h, houts) = share_linear_forms(&g, &outs);
            let (x, y) = (values(&g, &outs, 5), values(&h, &houts, 5));
            for (x, y) in x.iter().zip(&y) {
                assert!((x - y).abs() <= 1e-12 * x.abs().max(1.0), "{x} vs {y}");
            }
            h.count(&houts).arith()
        };
        let (two, three) = (build(false), build(true));
        assert!(three <= two + 2, "D costs {} operations", three - two);
    }

    #[test]
    fn nothing_to_share_is_a_no_op() {
        let mut g = Graph::new();
        let q = g.input(Input::Qd(0));
        let p = g.input(Input::Param(0));
        let p1 = g.input(Input::Param(1));
        let s = g.add(p, p1);
        let x = g.mul(q, s);
        let c = g.input(Input::Cos(0));
        let y = g.add(x, c);
        let (h, houts) = share_linear_forms(&g, &[y]);
        assert_eq!(h.nodes(), g.nodes());
        assert_eq!(houts, vec![y]);
        // No parameters at all.
        let mut g = Graph::new();
        let a = g.input(Input::Qd(0));
        let b = g.input(Input::Qd(1));
        let s = g.add(a, b);
        let (h, houts) = share_linear_forms(&g, &[s]);
        assert_eq!(h.nodes(), g.nodes());
        assert_eq!(houts, vec![s]);
    }
}
