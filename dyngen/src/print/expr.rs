//! The readable expression tree: angle sums folded, terms grouped by their state part with the
//! parameter coefficients in parentheses, factors in a fixed order.
//!
//! One file: the readable expression tree and its ordering rules, which the text and LaTeX
//! renderers both read.

use super::fold::{Atom, FoldedTerm, Folds, SumTrig};
use super::Format;
use crate::poly::{gcd_u128, Monomial, Poly, Var, VarKind, Q};
use crate::robot::{JointVar, Robot};
use crate::symbols::Role;
use std::collections::{BTreeMap, HashMap};

/// A readable expression, as produced by [`expr`].
#[derive(Clone, PartialEq, Debug)]
pub enum Expr {
    /// A positive rational number.
    Num(Q),
    /// An atom to a positive power.
    Pow(Atom, u32),
    /// A product; a [`Expr::Sum`] factor is printed in parentheses.
    Product(Vec<Expr>),
    /// A sum of terms, each with its sign (`true`: subtracted). The empty sum is 0.
    Sum(Vec<(bool, Expr)>),
}

/// What an atom is, for grouping and factor order.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Class {
    /// Parameters and constants (including constant-angle cosines/sines).
    Param = 0,
    /// Joint-angle cosines/sines (possibly folded).
    Trig = 1,
    /// Prismatic joint displacements.
    Disp = 2,
    Qd = 3,
    Qdd = 4,
    Sgn = 5,
    Wrench = 6,
}

impl Class {
    fn is_config(self) -> bool {
        matches!(self, Class::Trig | Class::Disp)
    }
    fn is_motion(self) -> bool {
        self >= Class::Qd
    }
}

fn class(robot: &Robot, a: &Atom) -> (Class, usize) {
    match a {
        Atom::Trig(t) => (Class::Trig, t.joints[0]),
        Atom::Var(v) => match robot.symbols.role(*v) {
            Role::Param | Role::ConstAngle => (Class::Param, 0),
            // A joint-angle cosine/sine not folded into a SumTrig atom (not produced by
            // fold_angles, but handled for robustness).
            Role::JointAngle(i) => (Class::Trig, i),
            Role::JointDisp(i) => (Class::Disp, i),
            Role::Qd(i) => (Class::Qd, i),
            Role::Qdd(i) => (Class::Qdd, i),
            Role::SgnQd(i) => (Class::Sgn, i),
            Role::Wrench(k) => (Class::Wrench, k),
        },
    }
}

/// Text (or LaTeX) name of an atom.
pub fn atom_name(robot: &Robot, a: &Atom, format: Format) -> String {
    match a {
        Atom::Var(v) => match format {
            Format::Text => robot.symbols.name(*v).to_string(),
            Format::Latex => robot.symbols.latex(*v).to_string(),
        },
        Atom::Trig(t) => trig_name(robot, t, format),
    }
}

fn trig_name(robot: &Robot, t: &SumTrig, format: Format) -> String {
    if let [j] = t.joints[..] {
        if let JointVar::Revolute { angle } = robot.links[j].q {
            let v = if t.sin {
                crate::poly::Var::sin(angle)
            } else {
                crate::poly::Var::cos(angle)
            };
            return match format {
                Format::Text => robot.symbols.name(v).to_string(),
                Format::Latex => robot.symbols.latex(v).to_string(),
            };
        }
    }
    let letter = if t.sin { 's' } else { 'c' };
    // Numbered by coordinate (with coupled joints the links of followers have none).
    let coords = robot.coordinates();
    let number = |j: usize| coords.iter().position(|&c| c == j).unwrap_or(j) + 1;
    let (text, latex) = super::index_names(
        robot.dof(),
        &t.joints.iter().map(|&j| number(j)).collect::<Vec<_>>(),
    );
    match format {
        Format::Text => format!("{letter}{text}"),
        Format::Latex => format!("{letter}_{{{latex}}}"),
    }
}

/// A monomial as a list of (atom ordinal, exponent), sorted by ordinal.
type Mono = Vec<(u32, u32)>;

/// Sort key of a monomial in a sum (see [`degree_key`], [`motion_key`]).
type SortKey<T> = (T, Vec<u32>);

/// Terms grouped by a part of their monomial: sort key → (that part, the terms).
type Groups<K, T> = BTreeMap<SortKey<K>, (Mono, Vec<T>)>;

/// Display order of the atoms that occur, and their classes.
struct Atoms {
    atoms: Vec<Atom>,
    class: Vec<Class>,
}

impl Atoms {
    fn new(robot: &Robot, terms: &[FoldedTerm]) -> (Atoms, HashMap<Atom, u32>) {
        let mut seen: Vec<Atom> = terms
            .iter()
            .flat_map(|t| t.factors.iter().map(|(a, _)| a.clone()))
            .collect();
        seen.sort();
        seen.dedup();
        // Factor order: parameters alphabetically (case-insensitive), then trig by joints,
        // d, qd, qdd, sgn, h by joint.
        let key = |a: &Atom| {
            let (c, j) = class(robot, a);
            let name = atom_name(robot, a, Format::Text);
            let joints = match a {
                Atom::Trig(t) => t.joints.clone(),
                _ => vec![j],
            };
            let sin = matches!(a, Atom::Trig(SumTrig { sin: true, .. }))
                || matches!(a, Atom::Var(v) if v.kind() == VarKind::Sin);
            (
                c,
                if c == Class::Param {
                    Vec::new()
                } else {
                    joints
                },
                name.to_lowercase(),
                sin,
                name,
            )
        };
        let mut keyed: Vec<_> = seen.into_iter().map(|a| (key(&a), a)).collect();
        keyed.sort_by(|x, y| x.0.cmp(&y.0));
        let mut index = HashMap::new();
        let mut atoms = Vec::new();
        let mut class = Vec::new();
        for (i, (k, a)) in keyed.into_iter().enumerate() {
            index.insert(a.clone(), i as u32);
            atoms.push(a);
            class.push(k.0);
        }
        (Atoms { atoms, class }, index)
    }

    fn pows(&self, m: &Mono) -> Vec<Expr> {
        m.iter()
            .map(|&(o, e)| Expr::Pow(self.atoms[o as usize].clone(), e))
            .collect()
    }
}

/// Sort key of a monomial inside a sum: degree, then the ordinals with repetition.
fn degree_key(m: &Mono) -> SortKey<u32> {
    let deg = m.iter().map(|&(_, e)| e).sum();
    (
        deg,
        m.iter()
            .flat_map(|&(o, e)| std::iter::repeat_n(o, e as usize))
            .collect(),
    )
}

/// Sort key of a motion monomial: q̈ terms, then quadratic q̇ terms, linear q̇ terms,
/// sgn(q̇), h, and the motion-free part last (the order of B q̈ + C q̇ + friction + g).
fn motion_key(atoms: &Atoms, m: &Mono) -> SortKey<u8> {
    let has = |c: Class| m.iter().any(|&(o, _)| atoms.class[o as usize] == c);
    let qd_deg: u32 = m
        .iter()
        .filter(|&&(o, _)| atoms.class[o as usize] == Class::Qd)
        .map(|&(_, e)| e)
        .sum();
    let cat = if m.is_empty() {
        9
    } else if has(Class::Qdd) {
        0
    } else if qd_deg >= 2 {
        1
    } else if qd_deg == 1 {
        2
    } else if has(Class::Sgn) {
        3
    } else {
        4
    };
    (cat, degree_key(m).1)
}

/// Length of a coefficient when printed (1 is not printed).
fn coef_cost(q: &Q) -> usize {
    let a = q.abs();
    if a.is_one() {
        0
    } else {
        number(&a, Format::Text).len()
    }
}

/// The positive gcd of rationals (`None` if any is big or on overflow).
fn gcd(qs: &[&Q]) -> Option<Q> {
    let mut num: u128 = 0;
    let mut den: u128 = 1;
    for q in qs {
        let Q::Small(r) = q else { return None };
        num = gcd_u128(num, r.numer().unsigned_abs());
        let d = r.denom().unsigned_abs();
        den = (den / gcd_u128(den, d)).checked_mul(d)?;
    }
    if num == 0 {
        return None;
    }
    Some(Q::from_i128(num.try_into().ok()?, den.try_into().ok()?))
}

/// Splits `Σ c_i m_i` into `content · common · Σ (c_i / content) (m_i / common)`: `common` is
/// the gcd of the monomials restricted to `eligible` atoms, `content` is the sign when all
/// coefficients are negative, times their gcd when that shortens the printed numbers.
fn extract<T: Clone>(
    items: &[(Mono, Q, T)],
    eligible: impl Fn(u32) -> bool,
) -> (Q, Mono, Vec<(Mono, Q, T)>) {
    let mut common: Mono = items[0]
        .0
        .iter()
        .filter(|&&(o, _)| eligible(o))
        .copied()
        .collect();
    for (m, _, _) in &items[1..] {
        common.retain_mut(|(o, e)| match m.iter().find(|(p, _)| p == o) {
            Some(&(_, f)) => {
                *e = (*e).min(f);
                true
            }
            None => false,
        });
    }
    let sign = if items.iter().all(|(_, c, _)| c.is_negative()) {
        -Q::ONE
    } else {
        Q::ONE
    };
    let coefs: Vec<&Q> = items.iter().map(|(_, c, _)| c).collect();
    let mut content = sign.clone();
    // Only an integer or a unit fraction 1/d (d ≤ 12) is pulled out, and only if that
    // shortens the printed coefficients.
    if let Some(g) = gcd(&coefs).filter(|g| {
        !g.is_one() && (g.is_integer() || small_fraction(g).is_some_and(|(n, _)| n == 1))
    }) {
        let before: usize = coefs.iter().map(|c| coef_cost(c)).sum();
        let after: usize =
            coef_cost(&g) + coefs.iter().map(|c| coef_cost(&(*c / &g))).sum::<usize>();
        if after < before {
            content = &sign * &g;
        }
    }
    let reduced = items
        .iter()
        .map(|(m, c, t)| {
            let m: Mono = m
                .iter()
                .filter_map(|&(o, e)| {
                    let f = common.iter().find(|(p, _)| *p == o).map_or(0, |&(_, f)| f);
                    (e > f).then_some((o, e - f))
                })
                .collect();
            (m, c / &content, t.clone())
        })
        .collect();
    (content, common, reduced)
}

/// A product `|coef| · factors…` (numbers merged, 1 omitted, a lone factor unwrapped).
fn product(coef: &Q, factors: Vec<Expr>) -> Expr {
    let mut num = coef.abs();
    let mut out = Vec::new();
    for f in factors {
        match f {
            Expr::Num(q) => num = &num * &q,
            Expr::Product(fs) => {
                for g in fs {
                    match g {
                        Expr::Num(q) => num = &num * &q,
                        g => out.push(g),
                    }
                }
            }
            f => out.push(f),
        }
    }
    if !num.is_one() || out.is_empty() {
        out.insert(0, Expr::Num(num));
    }
    if out.len() == 1 {
        out.pop().expect("one factor")
    } else {
        Expr::Product(out)
    }
}

struct Builder<'a> {
    atoms: &'a Atoms,
}

impl Builder<'_> {
    /// A sum of parameter monomials, lowest degree first.
    fn param_sum(&self, mut ps: Vec<(Mono, Q, ())>) -> Vec<(bool, Expr)> {
        ps.sort_by_cached_key(|(m, _, _)| degree_key(m));
        ps.into_iter()
            .map(|(m, c, ())| (c.is_negative(), product(&c, self.atoms.pows(&m))))
            .collect()
    }

    /// Terms `(param monomial, coef, config monomial)` grouped by configuration part.
    fn config_level(&self, items: Vec<(Mono, Q, Mono)>) -> Vec<(bool, Expr)> {
        let mut groups: Groups<u32, (Mono, Q, ())> = BTreeMap::new();
        for (p, c, cfg) in items {
            groups
                .entry(degree_key(&cfg))
                .or_insert_with(|| (cfg.clone(), Vec::new()))
                .1
                .push((p, c, ()));
        }
        let mut out = Vec::new();
        for (_, (cfg, ps)) in groups {
            if ps.len() == 1 {
                let (p, c, ()) = &ps[0];
                let mut fs = self.atoms.pows(p);
                fs.extend(self.atoms.pows(&cfg));
                out.push((c.is_negative(), product(c, fs)));
                continue;
            }
            let (content, common, reduced) = extract(&ps, |_| true);
            if cfg.is_empty() && content.is_one() && common.is_empty() {
                out.extend(self.param_sum(reduced));
                continue;
            }
            let mut fs = self.atoms.pows(&common);
            fs.push(Expr::Sum(self.param_sum(reduced)));
            fs.extend(self.atoms.pows(&cfg));
            out.push((content.is_negative(), product(&content, fs)));
        }
        out
    }

    fn top(&self, terms: Vec<(Mono, Q)>) -> Vec<(bool, Expr)> {
        let cls = |o: u32| self.atoms.class[o as usize];
        // motion key → [(param, coef, config)]
        let mut groups: Groups<u8, (Mono, Q, Mono)> = BTreeMap::new();
        for (m, c) in terms {
            let part = |f: &dyn Fn(Class) -> bool| -> Mono {
                m.iter().filter(|&&(o, _)| f(cls(o))).copied().collect()
            };
            let motion = part(&|c| c.is_motion());
            let config = part(&|c| c.is_config());
            let param = part(&|c| c == Class::Param);
            groups
                .entry(motion_key(self.atoms, &motion))
                .or_insert_with(|| (motion.clone(), Vec::new()))
                .1
                .push((param, c, config));
        }
        // Motion groups with the same coefficient (up to sign) and category are merged:
        // `-h*qd1 - h*qd2` → `-h*(qd1 + qd2)`.
        struct Merged {
            cat: u8,
            items: Vec<(Mono, Q, Mono)>,
            motions: Vec<(bool, Mono)>,
        }
        let mut merged: Vec<Merged> = Vec::new();
        let mut rest = Vec::new();
        for ((cat, _), (motion, mut items)) in groups {
            if motion.is_empty() {
                rest = items;
                continue;
            }
            items.sort_unstable_by(|a, b| (&a.0, &a.2).cmp(&(&b.0, &b.2)));
            let neg = items[0].1.is_negative();
            if neg {
                for it in &mut items {
                    it.1 = -it.1.clone();
                }
            }
            match merged.iter_mut().find(|m| m.cat == cat && m.items == items) {
                Some(m) => m.motions.push((neg, motion)),
                None => merged.push(Merged {
                    cat,
                    items,
                    motions: vec![(neg, motion)],
                }),
            }
        }
        let mut out = Vec::new();
        for Merged {
            items, mut motions, ..
        } in merged
        {
            let (mut neg, mut fs, content) = if items.len() == 1 {
                let (p, c, cfg) = &items[0];
                let mut fs = self.atoms.pows(p);
                fs.extend(self.atoms.pows(cfg));
                (c.is_negative(), fs, c.clone())
            } else {
                let (content, common, reduced) = extract(&items, |o| cls(o) == Class::Param);
                let mut inner = self.config_level(reduced);
                let mut fs = self.atoms.pows(&common);
                let mut neg = content.is_negative();
                if inner.len() == 1 {
                    let (n, e) = inner.pop().expect("one term");
                    neg ^= n;
                    fs.push(e);
                } else {
                    fs.push(Expr::Sum(inner));
                }
                (neg, fs, content)
            };
            if motions[0].0 {
                neg = !neg;
                for m in &mut motions {
                    m.0 = !m.0;
                }
            }
            // -(-a + b)*m reads better as (a - b)*m.
            if let (true, Some(Expr::Sum(ts))) = (neg, fs.last_mut()) {
                if ts[0].0 {
                    for t in ts.iter_mut() {
                        t.0 = !t.0;
                    }
                    neg = false;
                }
            }
            if motions.len() == 1 {
                fs.extend(self.atoms.pows(&motions[0].1));
            } else {
                fs.push(Expr::Sum(
                    motions
                        .iter()
                        .map(|(n, m)| (*n, product(&Q::ONE, self.atoms.pows(m))))
                        .collect(),
                ));
            }
            out.push((neg, product(&content, fs)));
        }
        out.extend(self.config_level(rest));
        out
    }
}

/// Folds the angle sums of `p` and groups its terms for display.
///
/// The coefficient of each motion monomial (q̈, q̇, sgn(q̇), h) is folded separately
/// ([`fold_angles`](super::fold_angles)). The result is a [`Expr::Sum`]: terms grouped by their motion part (q̈, q̇, sgn(q̇), h; in
/// the order of B q̈ + C q̇ + friction + g, motion-free terms last), each coefficient grouped
/// by its configuration part (joint cosines/sines and displacements, constant part first,
/// then by degree and joint), parameter coefficients in parentheses when they have several
/// terms, common factors (a parameter monomial, the sign, a shortening numeric content)
/// pulled out in front.
pub fn expr(robot: &Robot, p: &Poly) -> Expr {
    expr_with(robot, p, &Folds::default())
}

/// The coefficients of `p`'s motion monomials (q̈, q̇, sgn(q̇), h), each folded on its own so
/// that each may use the angle basis that suits it (the q̇1² coefficient of T in c23, the
/// q̇2² one in c3).
fn motion_groups(robot: &Robot, p: &Poly) -> Vec<(Monomial, Poly)> {
    p.group_by(|v: Var| {
        v.kind() == VarKind::Plain
            && matches!(
                robot.symbols.role(v),
                Role::Qd(_) | Role::Qdd(_) | Role::SgnQd(_) | Role::Wrench(_)
            )
    })
}

/// The folds of every polynomial that [`expr_with`] will meet in `polys`, computed in
/// parallel.
pub fn folds<'a>(robot: &Robot, polys: impl IntoIterator<Item = &'a Poly>) -> Folds {
    let coefs: Vec<Poly> = polys
        .into_iter()
        .flat_map(|p| motion_groups(robot, p).into_iter().map(|(_, c)| c))
        .collect();
    Folds::new(robot, coefs)
}

/// [`expr`], folding through `folds` (computed once for the entries of one printout).
pub fn expr_with(robot: &Robot, p: &Poly, folds: &Folds) -> Expr {
    let mut folded = Vec::new();
    for (key, coef) in motion_groups(robot, p) {
        for mut t in folds.fold(robot, &coef) {
            t.factors
                .extend(key.factors().map(|(v, e)| (Atom::Var(v), e)));
            folded.push(t);
        }
    }
    let (atoms, index) = Atoms::new(robot, &folded);
    let terms: Vec<(Mono, Q)> = folded
        .into_iter()
        .map(|t| {
            let mut m: Mono = t.factors.iter().map(|(a, e)| (index[a], *e)).collect();
            m.sort_unstable();
            (m, t.coef)
        })
        .collect();
    Expr::Sum(Builder { atoms: &atoms }.top(terms))
}

/// A piece of rendered output: text, or a place where a term starts and a line may break.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Piece {
    /// Literal text.
    Text(String),
    /// An opening parenthesis (text).
    Open(String),
    /// A closing parenthesis (text).
    Close(String),
    /// ` + ` or ` - ` between two terms (`true`: minus).
    Op(bool),
}

impl Piece {
    /// An opening parenthesis in `format` (`\left(` in LaTeX).
    pub(crate) fn open(format: Format) -> Piece {
        Piece::Open(
            match format {
                Format::Latex => "\\left(",
                Format::Text => "(",
            }
            .to_string(),
        )
    }

    /// A closing parenthesis in `format` (`\right)` in LaTeX).
    pub(crate) fn close(format: Format) -> Piece {
        Piece::Close(
            match format {
                Format::Latex => "\\right)",
                Format::Text => ")",
            }
            .to_string(),
        )
    }
}

/// `q` to [`ROUNDED_DIGITS`] significant digits ([`rounded`]), from its exact digits when f64
/// cannot hold it (a product of huge values: `1.5e400`).
fn rounded_q(q: &Q) -> String {
    let x = q.to_f64();
    if x.is_finite() && (x != 0.0 || q.is_zero()) {
        return rounded(x);
    }
    let (neg, m, e) = q.decimal_parts();
    if !m.is_finite() {
        return if neg { "-inf" } else { "inf" }.to_string();
    }
    let mant = rounded(m);
    let mant = mant.split_once('e').map_or(mant.as_str(), |(m, _)| m);
    format!("{}{mant}e{e}", if neg { "-" } else { "" })
}

/// `x` to [`ROUNDED_DIGITS`] significant digits, without trailing zeros (`0.785398163397`,
/// `1.23456789012e-7`).
fn rounded(x: f64) -> String {
    let e = format!("{:.*e}", ROUNDED_DIGITS - 1, x);
    // (Finite x only, from `rounded_q`: its form always has an exponent.)
    let Some((mant, exp)) = e.split_once('e') else {
        return e;
    };
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-4..12).contains(&exp) {
        let decimals = (ROUNDED_DIGITS as i32 - 1 - exp).max(0) as usize;
        let s = format!("{x:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        return s;
    }
    let mant = if mant.contains('.') {
        mant.trim_end_matches('0').trim_end_matches('.')
    } else {
        mant
    };
    format!("{mant}e{exp}")
}

/// `(numerator, denominator)` of a non-integer with denominator ≤ 12 and |numerator| ≤ 100.
fn small_fraction(q: &Q) -> Option<(i128, i128)> {
    match q {
        Q::Small(r) if r.denom() != 1 && r.denom() <= 12 && r.numer().abs() <= 100 => {
            Some((r.numer(), r.denom()))
        }
        _ => None,
    }
}

/// The longest `p/q` printed as a fraction; longer ones (the coefficients that numeric
/// constant angles, exact rational points of the unit circle, bring in) are printed rounded
/// to [`ROUNDED_DIGITS`] significant digits.
const LONGEST_FRACTION: usize = 24;
/// Significant digits of a rounded long fraction.
pub const ROUNDED_DIGITS: usize = 12;

/// A number in the given format: fractions with a small denominator as `p/q` (LaTeX
/// `\frac{p}{q}`), integers and exact decimals as [`Q`]'s `Display`, other short fractions as
/// `p/q`, and long ones rounded to `ROUNDED_DIGITS` significant digits.
pub fn number(q: &Q, format: Format) -> String {
    if q.is_residue() {
        return rounded_q(q);
    }
    let (n, d) = match small_fraction(q) {
        Some((n, d)) => (n.to_string(), d.to_string()),
        None => {
            let s = q.to_string();
            match s.split_once('/') {
                Some(_) if s.len() > LONGEST_FRACTION => return rounded_q(q),
                Some((n, d)) => (n.to_string(), d.to_string()),
                None => return s,
            }
        }
    };
    match format {
        Format::Text => format!("{n}/{d}"),
        Format::Latex => match n.strip_prefix('-') {
            Some(n) => format!("-\\frac{{{n}}}{{{d}}}"),
            None => format!("\\frac{{{n}}}{{{d}}}"),
        },
    }
}

impl Expr {
    /// Is this the empty sum (zero)?
    pub fn is_zero(&self) -> bool {
        matches!(self, Expr::Sum(ts) if ts.is_empty())
    }

    /// Renders on one line.
    pub fn render(&self, robot: &Robot, format: Format) -> String {
        let mut out = String::new();
        for p in self.pieces(robot, format) {
            match p {
                Piece::Text(s) | Piece::Open(s) | Piece::Close(s) => out.push_str(&s),
                Piece::Op(minus) => out.push_str(if minus { " - " } else { " + " }),
            }
        }
        out
    }

    pub(crate) fn pieces(&self, robot: &Robot, format: Format) -> Vec<Piece> {
        let mut out = Vec::new();
        self.write(robot, format, &mut out, true);
        out
    }

    fn write(&self, robot: &Robot, format: Format, out: &mut Vec<Piece>, top: bool) {
        match self {
            Expr::Num(q) => out.push(Piece::Text(number(q, format))),
            Expr::Pow(a, e) => {
                let name = atom_name(robot, a, format);
                out.push(Piece::Text(match (e, format) {
                    (1, _) => name,
                    (e, Format::Text) => format!("{name}^{e}"),
                    (e, Format::Latex) => format!("{name}^{{{e}}}"),
                }));
            }
            Expr::Product(fs) => {
                for (i, f) in fs.iter().enumerate() {
                    if i > 0 {
                        let sep = match format {
                            Format::Text => "*",
                            Format::Latex if matches!(fs[i - 1], Expr::Num(_)) => "\\,",
                            Format::Latex => " ",
                        };
                        out.push(Piece::Text(sep.to_string()));
                    }
                    f.write(robot, format, out, false);
                }
            }
            Expr::Sum(ts) => {
                if ts.is_empty() {
                    out.push(Piece::Text("0".to_string()));
                    return;
                }
                let paren = !top && ts.len() > 1;
                if paren {
                    out.push(Piece::open(format));
                }
                for (i, (neg, t)) in ts.iter().enumerate() {
                    if i == 0 {
                        if *neg {
                            out.push(Piece::Text("-".to_string()));
                        }
                    } else {
                        out.push(Piece::Op(*neg));
                    }
                    t.write(robot, format, out, false);
                }
                if paren {
                    out.push(Piece::close(format));
                }
            }
        }
    }
}
