//! Folding of joint-angle sums for display: `c1 c2 − s1 s2 → c12`, `s1 c2 + c1 s2 → s12`,
//! repeated until nothing folds any more (`c12 c3 − s12 s3 → c123`, …).
//!
//! The folded form is a list of [`FoldedTerm`]s whose sum equals the input polynomial exactly
//! ([`expand`] proves it by multiplying the sums back out).

use crate::poly::{Monomial, Poly, Var, VarKind, Q};
use crate::robot::{JointVar, Robot};
use rustc_hash::FxHashMap as HashMap;
use smallvec::SmallVec;
use std::collections::hash_map::Entry;

/// The cosine or sine of a sum of revolute joint angles θ_{j1} + θ_{j2} + ….
///
/// `joints` are 0-based joint indices, sorted and distinct; a single joint is the plain
/// `c_i`/`s_i`.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct SumTrig {
    /// The joints whose angles are summed (0-based, sorted, distinct, non-empty).
    pub joints: Vec<usize>,
    /// Sine (`true`) or cosine (`false`).
    pub sin: bool,
}

/// A factor of a displayed term: a model variable, or a (possibly folded) joint-angle
/// cosine/sine.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Atom {
    /// A variable of the symbol table other than a revolute joint's cosine/sine (parameters,
    /// constant-angle cosines/sines, `d_i`, `qd_i`, `qdd_i`, `sgn(qd_i)`, `h_k`).
    Var(Var),
    /// The cosine/sine of a sum of revolute joint angles.
    Trig(SumTrig),
}

/// One term `coef · Π atom^exp` of a folded polynomial.
#[derive(Clone, PartialEq, Debug)]
pub struct FoldedTerm {
    /// The rational coefficient (non-zero).
    pub coef: Q,
    /// Distinct atoms with positive exponents, in no particular display order.
    pub factors: Vec<(Atom, u32)>,
}

/// A joint-angle sum during folding: the joints as a bit mask.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
struct T {
    mask: u64,
    sin: bool,
}

impl T {
    fn flip(self) -> T {
        T {
            mask: self.mask,
            sin: !self.sin,
        }
    }
}

type Tv = SmallVec<[(T, u32); 4]>;

/// Joint masks of the angles that may be folded: revolute joint angles (by symbol index)
/// and the angle sums introduced by [`rebase`].
type Masks = HashMap<u32, u64>;

fn joint_masks(robot: &Robot) -> Masks {
    let mut m = Masks::default();
    if robot.n() <= 64 {
        for (j, l) in robot.links.iter().enumerate() {
            if let JointVar::Revolute { angle } = l.q {
                m.insert(angle, 1 << j);
            }
        }
    }
    m
}

/// Rewrites `p` over a basis of angle sums where that shortens it: joint by joint along the
/// chain, the angle θ_k is replaced by ψ_k − ψ_{k−1}, ψ_k = ψ_{k−1} + θ_k (a new angle whose
/// cosine/sine get a fresh symbol index), when the normal form over the new basis has fewer
/// terms. Over any such basis the normal form is again unique, so this is exact; the new
/// angles are recorded in `masks`.
fn rebase(robot: &Robot, p: &Poly, masks: &mut Masks) -> Poly {
    let mut chain: Vec<(u32, u64)> = robot
        .links
        .iter()
        .enumerate()
        .filter_map(|(j, l)| match l.q {
            JointVar::Revolute { angle } if masks.contains_key(&angle) => Some((angle, 1u64 << j)),
            _ => None,
        })
        .collect();
    let mut fresh = robot.symbols.len() as u32 + masks.len() as u32;
    let mut cur = p.clone();
    for t in 1..chain.len() {
        let ((ap, mp), (ak, mk)) = (chain[t - 1], chain[t]);
        let (ck, sk) = (Var::cos(ak), Var::sin(ak));
        // Only worth trying when most terms with θ_k also have ψ_{k−1} (the others grow).
        let (cpv, spv) = (Var::cos(ap), Var::sin(ap));
        let (mut with_k, mut with_both) = (0usize, 0usize);
        for (m, _) in cur.terms() {
            if m.exp(ck) + m.exp(sk) > 0 {
                with_k += 1;
                if m.exp(cpv) + m.exp(spv) > 0 {
                    with_both += 1;
                }
            }
        }
        if with_k == 0 || 2 * with_both < with_k {
            continue;
        }
        let new = fresh;
        fresh += 1;
        let (cp, sp) = (Poly::var(Var::cos(ap)), Poly::var(Var::sin(ap)));
        let (cn, sn) = (Poly::var(Var::cos(new)), Poly::var(Var::sin(new)));
        // θ_k = ψ − ψ_prev.
        let cth = &(&cn * &cp) + &(&sn * &sp);
        let sth = &(&sn * &cp) - &(&cn * &sp);
        let cand = cur.subs_simultaneous(&[(ck, cth), (sk, sth)]);
        if cand.len() < cur.len() {
            cur = cand;
            chain[t] = (new, mp | mk);
            masks.insert(new, mp | mk);
        }
    }
    cur
}

fn add_trig(mut trig: Tv, t: T) -> Tv {
    match trig.binary_search_by(|(x, _)| x.cmp(&t)) {
        Ok(i) => trig[i].1 += 1,
        Err(i) => trig.insert(i, (t, 1)),
    }
    trig
}

fn remove_trig(trig: &[(T, u32)], t: T) -> Tv {
    let mut out = Tv::with_capacity(trig.len());
    for &(x, e) in trig {
        if x != t {
            out.push((x, e));
        } else if e > 1 {
            out.push((x, e - 1));
        }
    }
    out
}

fn add_to(map: &mut HashMap<Tv, Q>, key: Tv, q: &Q) {
    if q.is_zero() {
        return;
    }
    match map.entry(key) {
        Entry::Occupied(mut o) => {
            let c = o.get() + q;
            if c.is_zero() {
                o.remove();
            } else {
                *o.get_mut() = c;
            }
        }
        Entry::Vacant(v) => {
            v.insert(q.clone());
        }
    }
}

/// Tries one fold with `key` as the `c_A c_B` (cosine) or `s_A c_B` (sine) side, among the
/// terms of one non-trigonometric monomial (folds never change it). With `exact`, only
/// folds that consume both terms entirely are made.
fn try_fold(map: &mut HashMap<Tv, Q>, key: &Tv, exact: bool) -> bool {
    let Some(k) = map.get(key).cloned() else {
        return false;
    };
    for a in 0..key.len() {
        for b in 0..key.len() {
            let (ta, tb) = (key[a].0, key[b].0);
            // B is a cosine; A is a sine (sine fold) or a cosine (cosine fold, unordered).
            if a == b || tb.sin || (!ta.sin && a > b) || ta.mask & tb.mask != 0 {
                continue;
            }
            let base = remove_trig(&remove_trig(key, ta), tb);
            let pkey = add_trig(add_trig(base.clone(), ta.flip()), tb.flip());
            let Some(p) = map.get(&pkey) else { continue };
            // cos(A+B) = cA cB − sA sB: k cA cB + p sA sB needs p = −k.
            // sin(A+B) = sA cB + cA sB: k sA cB + p cA sB needs p = k.
            let target = if ta.sin { p.clone() } else { -p.clone() };
            let t = if target == k {
                k.clone()
            } else if exact || target.is_negative() != k.is_negative() {
                continue;
            } else if target.abs() < k.abs() {
                target
            } else {
                k.clone()
            };
            add_to(map, key.clone(), &-t.clone());
            if ta.sin {
                add_to(map, pkey, &-t.clone());
            } else {
                add_to(map, pkey, &t);
            }
            let sum = T {
                mask: ta.mask | tb.mask,
                sin: ta.sin,
            };
            add_to(map, add_trig(base, sum), &t);
            return true;
        }
    }
    false
}

/// One sweep over all terms (in key order); returns whether anything folded.
fn sweep(map: &mut HashMap<Tv, Q>, exact: bool) -> bool {
    let mut keys: Vec<Tv> = map.keys().filter(|k| k.len() >= 2).cloned().collect();
    keys.sort_unstable();
    let mut any = false;
    for key in &keys {
        // A key may be folded more than once (e.g. c1 c2 c3 on two different pairs).
        while try_fold(map, key, exact) {
            any = true;
        }
    }
    any
}

/// Folds the terms of one non-trigonometric monomial: folds that consume both terms first,
/// until none is left; then one pass of partial folds; repeated until nothing changes.
fn fold_group(map: &mut HashMap<Tv, Q>) {
    loop {
        while sweep(map, true) {}
        if !sweep(map, false) {
            break;
        }
    }
}

/// Folds the sums of revolute joint angles in `p`.
///
/// First the polynomial is rewritten over a basis of partial angle sums where that shortens
/// it (θ3 → θ23 − θ2 turns `c2² c3² − 2 c2 c3 s2 s3 + …` into `c23²`). Then pairwise folds:
/// folds that consume both terms are made first, until none is left; then one pass of
/// partial folds (`3 c1 c2 − 2 s1 s2 → 2 c12 + c1 c2`) follows, and the cycle repeats until
/// nothing changes. Every fold removes at least one factor, so this terminates; the result is
/// deterministic (terms sorted). Robots with more than 64 joints are not folded.
pub fn fold_angles(robot: &Robot, p: &Poly) -> Vec<FoldedTerm> {
    let mut masks = joint_masks(robot);
    let p = rebase(robot, p, &mut masks);
    // Folds never change the non-trigonometric part of a term: each part's terms are folded
    // on their own (the same folds, in the same order, as over all terms at once).
    let mut groups: HashMap<Monomial, HashMap<Tv, Q>> = HashMap::default();
    for (m, c) in p.terms() {
        let mut rest = Monomial::one();
        let mut trig = Tv::new();
        for (v, e) in m.factors() {
            match masks.get(&v.index()).filter(|_| v.kind() != VarKind::Plain) {
                Some(&mask) => trig.push((
                    T {
                        mask,
                        sin: v.kind() == VarKind::Sin,
                    },
                    e,
                )),
                None => rest = rest.with_exp(v, e),
            }
        }
        trig.sort_unstable();
        add_to(groups.entry(rest).or_default(), trig, c);
    }
    let mut groups: Vec<(Monomial, HashMap<Tv, Q>)> = groups.into_iter().collect();
    groups.sort_unstable_by(|a, b| a.0.cmp(&b.0));
    let mut out = Vec::new();
    for (rest, mut map) in groups {
        fold_group(&mut map);
        let mut terms: Vec<(Tv, Q)> = map.into_iter().collect();
        terms.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        out.extend(terms.into_iter().map(|(trig, coef)| {
            let mut factors: Vec<(Atom, u32)> =
                rest.factors().map(|(v, e)| (Atom::Var(v), e)).collect();
            for (t, e) in trig {
                let joints = (0..64).filter(|j| t.mask >> j & 1 == 1).collect();
                factors.push((Atom::Trig(SumTrig { joints, sin: t.sin }), e));
            }
            FoldedTerm { coef, factors }
        }));
    }
    out
}

/// [`fold_angles`] of many polynomials of one robot, computed once each and in parallel.
///
/// Folding commutes with scaling (`fold(λp) = λ·fold(p)`: which folds are made depends on
/// the terms present, on equalities and ratios of coefficients and on their signs relative to
/// each other), so each polynomial is folded divided by its first exact coefficient. The
/// printed model meets the same polynomials many times: C's coefficient of q̇_k is c_ijk, and
/// the equations of motion repeat the entries of B and the Christoffel symbols (doubled).
///
/// Residues compare by their exact value, not by their `f64`: a polynomial may be printed
/// with the digits of an earlier, equal one reached by another rounding path. Which one is
/// "earlier" is the order given to [`Folds::new`], so the output stays deterministic.
#[derive(Default)]
pub struct Folds {
    index: HashMap<Poly, usize>,
    folded: Vec<Vec<FoldedTerm>>,
}

/// `p` as λ·u, λ its first exact coefficient (1 if it has none), so that exact coefficients
/// stay exact (a residue's quotient would be a residue).
fn normalized(p: &Poly) -> (Q, Poly) {
    let lead = p
        .terms()
        .iter()
        .map(|(_, c)| c)
        .find(|c| !c.is_residue())
        .cloned()
        .unwrap_or(Q::ONE);
    let unit = p.scale(&(&Q::ONE / &lead));
    (lead, unit)
}

impl Folds {
    /// Folds `polys`, each distinct one (up to a rational factor) once, on all cores.
    pub fn new(robot: &Robot, polys: impl IntoIterator<Item = Poly>) -> Folds {
        let mut index: HashMap<Poly, usize> = HashMap::default();
        for p in polys.into_iter().filter(|p| !p.is_zero()) {
            let next = index.len();
            index.entry(normalized(&p).1).or_insert(next);
        }
        // In order of first appearance (which one of equal residue polynomials is folded).
        let mut units: Vec<(&Poly, usize)> = index.iter().map(|(u, &i)| (u, i)).collect();
        units.sort_unstable_by_key(|&(_, i)| i);
        let folded = crate::par::map(&units, |&(u, _)| fold_angles(robot, u));
        Folds { index, folded }
    }

    /// The folded form of `p`, equal to [`fold_angles`]`(robot, p)` for a polynomial that
    /// [`Folds::new`] did not see.
    pub fn fold(&self, robot: &Robot, p: &Poly) -> Vec<FoldedTerm> {
        if self.index.is_empty() {
            return fold_angles(robot, p);
        }
        if p.is_zero() {
            return Vec::new();
        }
        let (lead, unit) = normalized(p);
        let Some(&i) = self.index.get(&unit) else {
            return fold_angles(robot, p);
        };
        self.folded[i]
            .iter()
            .map(|t| FoldedTerm {
                coef: &t.coef * &lead,
                factors: t.factors.clone(),
            })
            .collect()
    }
}

/// The cosine and sine of the angle sum of `t`, expanded exactly.
pub fn expand_trig(robot: &Robot, t: &SumTrig) -> Poly {
    let (mut c, mut s) = (Poly::one(), Poly::zero());
    for &j in &t.joints {
        let JointVar::Revolute { angle } = robot.links[j].q else {
            panic!("joint {} is not revolute", j + 1)
        };
        let (cj, sj) = (Poly::var(Var::cos(angle)), Poly::var(Var::sin(angle)));
        let nc = &(&c * &cj) - &(&s * &sj);
        let ns = &(&s * &cj) + &(&c * &sj);
        c = nc;
        s = ns;
    }
    if t.sin {
        s
    } else {
        c
    }
}

/// Multiplies a folded polynomial back out (the inverse of [`fold_angles`]).
pub fn expand(robot: &Robot, terms: &[FoldedTerm]) -> Poly {
    terms
        .iter()
        .map(|t| {
            let mut p = Poly::constant(t.coef.clone());
            for (a, e) in &t.factors {
                let f = match a {
                    Atom::Var(v) => Poly::var(*v),
                    Atom::Trig(tr) => expand_trig(robot, tr),
                };
                p = &p * &f.pow(*e);
            }
            p
        })
        .sum()
}
