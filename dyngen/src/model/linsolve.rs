//! Exact linear algebra over rational functions of the model's symbols: the column
//! dependencies of a sparse matrix, found by Gaussian elimination with exact arithmetic.

use crate::poly::{Poly, Var, VarKind, Q};
use std::collections::BTreeMap;

/// A rational function num/den of polynomials (den ≠ 0), kept with den = 1 whenever the
/// division is exact.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frac {
    /// Numerator.
    pub num: Poly,
    /// Denominator (never zero).
    pub den: Poly,
}

impl From<Poly> for Frac {
    fn from(p: Poly) -> Frac {
        Frac {
            num: p,
            den: Poly::one(),
        }
    }
}

impl Frac {
    /// Zero.
    pub fn zero() -> Frac {
        Frac::from(Poly::zero())
    }
    /// One.
    pub fn one() -> Frac {
        Frac::from(Poly::one())
    }
    /// Is this zero?
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }
    fn norm(num: Poly, den: Poly) -> Frac {
        if num.is_zero() {
            return Frac::zero();
        }
        if let Some(c) = den.as_constant() {
            let inv = c.recip().expect("non-zero denominator");
            return Frac::from(num.scale(&inv));
        }
        if let Some(q) = div_exact(&num, &den) {
            return Frac::from(q);
        }
        // Make the denominator's leading coefficient 1 so that equal fractions look alike.
        let lc = den.terms().last().map(|t| t.1.clone()).expect("non-zero");
        let inv = lc.recip().expect("non-zero");
        Frac {
            num: num.scale(&inv),
            den: den.scale(&inv),
        }
    }
    /// `self + o`.
    pub fn add(&self, o: &Frac) -> Frac {
        if self.den == o.den {
            return Frac::norm(&self.num + &o.num, self.den.clone());
        }
        Frac::norm(
            &(&self.num * &o.den) + &(&o.num * &self.den),
            &self.den * &o.den,
        )
    }
    /// `self − o`.
    pub fn sub(&self, o: &Frac) -> Frac {
        self.add(&o.neg())
    }
    /// `−self`.
    pub fn neg(&self) -> Frac {
        Frac {
            num: -&self.num,
            den: self.den.clone(),
        }
    }
    /// `self · o`.
    pub fn mul(&self, o: &Frac) -> Frac {
        Frac::norm(&self.num * &o.num, &self.den * &o.den)
    }
    /// `self / o` (o ≠ 0).
    pub fn div(&self, o: &Frac) -> Frac {
        Frac::norm(&self.num * &o.den, &self.den * &o.num)
    }
    /// The polynomial, if the denominator is 1.
    pub fn to_poly(&self) -> Option<Poly> {
        if self.den == Poly::one() {
            Some(self.num.clone())
        } else {
            None
        }
    }
    /// Numeric value.
    pub fn eval(&self, value: &mut impl FnMut(Var) -> f64) -> f64 {
        let n = self.num.eval(value);
        if self.den == Poly::one() {
            n
        } else {
            n / self.den.eval(value)
        }
    }
    /// A measure of size, to prefer simple pivots.
    /// |value| of a constant known by its residue (see [`crate::Q::residue`]).
    fn residue_magnitude(&self) -> Option<f64> {
        let n = self.num.as_constant()?;
        let d = self.den.as_constant()?;
        (n.is_residue() || d.is_residue()).then(|| (&n / &d).to_f64().abs())
    }

    fn weight(&self) -> usize {
        let c = if self.num.as_constant().is_some() && self.den == Poly::one() {
            0
        } else {
            1
        };
        c * 1000 + self.num.len() + self.den.len()
    }
}

/// `a / d` when `d` divides `a` exactly (lexicographic division; without sines, whose
/// `s² → 1 − c²` rewrite the division does not model).
pub fn div_exact(a: &Poly, d: &Poly) -> Option<Poly> {
    if d.is_zero() {
        return None;
    }
    let has_sin = |p: &Poly| p.vars().iter().any(|v| v.kind() == VarKind::Sin);
    if has_sin(a) || has_sin(d) {
        return None;
    }
    let lead = |p: &Poly| -> (crate::poly::Monomial, crate::poly::Q) {
        let t = p
            .terms()
            .iter()
            .max_by(|x, y| lex(&x.0, &y.0))
            .expect("non-zero");
        (t.0.clone(), t.1.clone())
    };
    let (ld, lc) = lead(d);
    let mut r = a.clone();
    let mut q = Poly::zero();
    let mut steps = 0;
    while !r.is_zero() {
        steps += 1;
        if steps > 10_000 {
            return None;
        }
        let (lr, rc) = lead(&r);
        let mut quo = crate::poly::Monomial::one();
        for (v, e) in lr.factors() {
            let de = ld.exp(v);
            if de > e {
                return None;
            }
            if e > de {
                quo = quo.with_exp(v, e - de);
            }
        }
        if ld.factors().any(|(v, e)| lr.exp(v) < e) {
            return None;
        }
        let t = Poly::term(quo, &rc / &lc);
        r = &r - &(&t * d);
        q += &t;
    }
    Some(q)
}

/// Lexicographic monomial order (a proper monomial order, unlike the storage order).
fn lex(a: &crate::poly::Monomial, b: &crate::poly::Monomial) -> std::cmp::Ordering {
    let mut fa: Vec<(Var, u32)> = a.factors().collect();
    let mut fb: Vec<(Var, u32)> = b.factors().collect();
    fa.reverse();
    fb.reverse();
    loop {
        match (fa.pop(), fb.pop()) {
            (None, None) => return std::cmp::Ordering::Equal,
            (Some(_), None) => return std::cmp::Ordering::Greater,
            (None, Some(_)) => return std::cmp::Ordering::Less,
            (Some((va, ea)), Some((vb, eb))) => {
                if va != vb {
                    // The smaller variable is the more significant one.
                    return if va < vb {
                        std::cmp::Ordering::Greater
                    } else {
                        std::cmp::Ordering::Less
                    };
                }
                if ea != eb {
                    return ea.cmp(&eb);
                }
            }
        }
    }
}

/// How one column relates to the earlier ones: `None` if it is independent of them, or
/// `Some(list)` with column = Σ coefficient · column_j over earlier independent columns j
/// (an empty list for a zero column).
pub type Dependency = Option<Vec<(usize, Frac)>>;

/// For each column, in order: `None` if it is independent of the earlier independent columns,
/// or `Some(list)` with column_p = Σ coefficient · column_j over earlier independent columns j
/// (an empty list for a zero column). Exact Gaussian elimination.
pub fn column_dependencies<K: Ord + Clone>(cols: &[BTreeMap<K, Frac>]) -> Vec<Dependency> {
    let one = Poly::one();
    let constant = |x: &Frac| (x.den == one).then(|| x.num.as_constant()).flatten();
    if cols
        .iter()
        .flat_map(|c| c.values())
        .all(|x| constant(x).is_some())
    {
        return constant_elimination(cols, |x| constant(x).expect("a constant"));
    }
    eliminate(cols)
}

/// [`column_dependencies`] of columns whose entries are all rational constants (a numeric
/// geometry, or symbols evaluated at a point): the same elimination on the numbers, each
/// operation as [`Frac`] computes it on constant polynomials, so the same results without the
/// polynomial arithmetic.
pub fn constant_column_dependencies<K: Ord + Clone>(cols: &[BTreeMap<K, Q>]) -> Vec<Dependency> {
    constant_elimination(cols, Q::clone)
}

/// The elimination on [`Constant`]s of the entries' values (`value` of each entry), with the
/// coefficients back as fractions.
fn constant_elimination<K: Ord + Clone, E>(
    cols: &[BTreeMap<K, E>],
    value: impl Fn(&E) -> Q,
) -> Vec<Dependency> {
    let cols: Vec<BTreeMap<K, Constant>> = cols
        .iter()
        .map(|c| {
            c.iter()
                .map(|(k, x)| (k.clone(), Constant(value(x))))
                .collect()
        })
        .collect();
    eliminate(&cols)
        .into_iter()
        .map(|d| {
            d.map(|list| {
                list.into_iter()
                    .map(|(j, c)| (j, Frac::from(Poly::constant(c.0))))
                    .collect()
            })
        })
        .collect()
}

/// What the elimination computes with: [`Frac`], or [`Constant`] for a constant one.
trait Entry: Clone {
    fn one() -> Self;
    fn is_zero(&self) -> bool;
    fn neg(&self) -> Self;
    fn mul(&self, o: &Self) -> Self;
    fn div(&self, o: &Self) -> Self;
    /// `a − b`, an absent `a` as zero.
    fn sub_from(a: Option<&Self>, b: &Self) -> Self;
    /// The order of pivots: the simplest first; among constants known by their residues
    /// (whose f64 values carry the round-off of their derivation) the largest, as partial
    /// pivoting.
    fn pivot_order(&self, o: &Self) -> std::cmp::Ordering;
}

impl Entry for Frac {
    fn one() -> Self {
        Frac::one()
    }
    fn is_zero(&self) -> bool {
        Frac::is_zero(self)
    }
    fn neg(&self) -> Self {
        Frac::neg(self)
    }
    fn mul(&self, o: &Self) -> Self {
        Frac::mul(self, o)
    }
    fn div(&self, o: &Self) -> Self {
        Frac::div(self, o)
    }
    fn sub_from(a: Option<&Self>, b: &Self) -> Self {
        a.cloned().unwrap_or_else(Frac::zero).sub(b)
    }
    fn pivot_order(&self, o: &Self) -> std::cmp::Ordering {
        self.weight().cmp(&o.weight()).then_with(|| {
            match (self.residue_magnitude(), o.residue_magnitude()) {
                (Some(a), Some(b)) => b.total_cmp(&a),
                _ => std::cmp::Ordering::Equal,
            }
        })
    }
}

/// A rational standing for the constant fraction c/1: each operation is the one [`Frac`]
/// makes on constant polynomials (numerator and denominator as `Frac::norm` meets them, every
/// denominator one), so the elimination gives the same numbers to the bit, residues included.
#[derive(Clone)]
struct Constant(Q);

impl Constant {
    /// `Frac::norm(num, den)` of constants.
    fn norm(num: Q, den: &Q) -> Constant {
        if num.is_zero() {
            return Constant(Q::ZERO);
        }
        Constant(&num * &den.recip().expect("non-zero denominator"))
    }
}

impl Entry for Constant {
    fn one() -> Self {
        Constant(Q::ONE)
    }
    fn is_zero(&self) -> bool {
        self.0.is_zero()
    }
    fn neg(&self) -> Self {
        Constant(-self.0.clone())
    }
    fn mul(&self, o: &Self) -> Self {
        Constant::norm(&self.0 * &o.0, &(&Q::ONE * &Q::ONE))
    }
    fn div(&self, o: &Self) -> Self {
        Constant::norm(&self.0 * &Q::ONE, &(&Q::ONE * &o.0))
    }
    fn sub_from(a: Option<&Self>, b: &Self) -> Self {
        let nb = -b.0.clone();
        let sum = match a {
            Some(a) => &a.0 + &nb,
            None => nb,
        };
        Constant::norm(sum, &Q::ONE)
    }
    fn pivot_order(&self, o: &Self) -> std::cmp::Ordering {
        // Every constant weighs the same.
        let magnitude = |x: &Q| x.is_residue().then(|| (x / &Q::ONE).to_f64().abs());
        match (magnitude(&self.0), magnitude(&o.0)) {
            (Some(a), Some(b)) => b.total_cmp(&a),
            _ => std::cmp::Ordering::Equal,
        }
    }
}

/// The elimination of [`column_dependencies`] in `F`.
fn eliminate<K: Ord + Clone, F: Entry>(cols: &[BTreeMap<K, F>]) -> Vec<Option<Vec<(usize, F)>>> {
    struct Basis<K, F> {
        pivot: K,
        vec: BTreeMap<K, F>,
        combo: BTreeMap<usize, F>,
    }
    let mut basis: Vec<Basis<K, F>> = Vec::new();
    let mut out = Vec::with_capacity(cols.len());
    for (p, col) in cols.iter().enumerate() {
        let mut v: BTreeMap<K, F> = col
            .iter()
            .filter(|(_, x)| !x.is_zero())
            .map(|(k, x)| (k.clone(), x.clone()))
            .collect();
        let mut combo: BTreeMap<usize, F> = BTreeMap::from([(p, F::one())]);
        for b in &basis {
            let Some(x) = v.get(&b.pivot) else { continue };
            let f = x.div(&b.vec[&b.pivot]);
            for (k, y) in &b.vec {
                let nv = F::sub_from(v.get(k), &f.mul(y));
                if nv.is_zero() {
                    v.remove(k);
                } else {
                    v.insert(k.clone(), nv);
                }
            }
            for (j, c) in &b.combo {
                let nc = F::sub_from(combo.get(j), &f.mul(c));
                if nc.is_zero() {
                    combo.remove(j);
                } else {
                    combo.insert(*j, nc);
                }
            }
        }
        if v.is_empty() {
            let list = combo
                .into_iter()
                .filter(|(j, _)| *j != p)
                .map(|(j, c)| (j, c.neg()))
                .collect();
            out.push(Some(list));
        } else {
            let pivot = v
                .iter()
                .min_by(|(_, x), (_, y)| x.pivot_order(y))
                .map(|(k, _)| k.clone())
                .expect("non-empty");
            basis.push(Basis {
                pivot,
                vec: v,
                combo,
            });
            out.push(None);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Var;

    /// The elimination on numbers gives what the elimination on constant fractions gives
    /// (the same pivots, the same coefficients to the bit), on columns with dependent ones,
    /// zero ones and constants known by their residues.
    #[test]
    fn numbers_eliminate_as_constant_fractions() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move |k: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % k
        };
        let mut combinations = 0;
        for trial in 0..40 {
            let rows = 2 + next(5) as usize;
            let mut cols: Vec<BTreeMap<usize, Q>> = Vec::new();
            for _ in 0..2 + next(7) {
                let col: BTreeMap<usize, Q> = match next(4) {
                    // A combination of two earlier columns.
                    0 if cols.len() >= 2 => {
                        let (a, b) = (next(cols.len() as u64), next(cols.len() as u64));
                        let (ka, kb) = (
                            Q::frac(next(9) as i64 - 4, 3),
                            Q::frac(5, 1 + next(4) as i64),
                        );
                        (0..rows)
                            .filter_map(|r| {
                                let x = cols[a as usize].get(&r).map_or(Q::ZERO, |x| x * &ka);
                                let y = cols[b as usize].get(&r).map_or(Q::ZERO, |y| y * &kb);
                                let s = &x + &y;
                                (!s.is_zero()).then_some((r, s))
                            })
                            .collect()
                    }
                    1 => BTreeMap::new(),
                    _ => {
                        let mut col = BTreeMap::new();
                        for r in 0..rows {
                            if next(3) == 0 {
                                continue;
                            }
                            let x = if trial % 3 == 0 && next(4) == 0 {
                                Q::from_f64(0.1 * (1 + next(50)) as f64).residue()
                            } else {
                                Q::frac(next(21) as i64 - 10, 1 + next(6) as i64)
                            };
                            if !x.is_zero() {
                                col.insert(r, x);
                            }
                        }
                        col
                    }
                };
                cols.push(col);
            }
            let fracs: Vec<BTreeMap<usize, Frac>> = cols
                .iter()
                .map(|c| {
                    c.iter()
                        .map(|(k, x)| (*k, Frac::from(Poly::constant(x.clone()))))
                        .collect()
                })
                .collect();
            let want = eliminate(&fracs);
            assert_eq!(constant_column_dependencies(&cols), want, "trial {trial}");
            assert_eq!(column_dependencies(&fracs), want, "trial {trial}");
            combinations += want
                .iter()
                .filter(|d| d.as_ref().is_some_and(|l| !l.is_empty()))
                .count();
        }
        // The trials did meet columns that are combinations of others.
        assert!(combinations >= 10, "{combinations}");
    }

    #[test]
    fn dependencies_with_symbolic_coefficients() {
        // columns over keys 0, 1: c0 = [1, 0], c1 = [0, 1], c2 = [a^2, a], c3 = 0
        let a = Poly::var(Var::plain(0));
        let f = |p: Poly| Frac::from(p);
        let cols = vec![
            BTreeMap::from([(0, f(Poly::one()))]),
            BTreeMap::from([(1, f(Poly::one()))]),
            BTreeMap::from([(0, f(&a * &a)), (1, f(a.clone()))]),
            BTreeMap::new(),
        ];
        let d = column_dependencies(&cols);
        assert!(d[0].is_none() && d[1].is_none());
        assert_eq!(d[2], Some(vec![(0, f(&a * &a)), (1, f(a.clone()))]));
        assert_eq!(d[3], Some(vec![]));
    }

    #[test]
    fn exact_division() {
        let x = Poly::var(Var::plain(0));
        let y = Poly::var(Var::plain(1));
        let p = &(&x + &y) * &(&x - &y);
        assert_eq!(div_exact(&p, &(&x + &y)), Some(&x - &y));
        assert_eq!(div_exact(&(&x + &Poly::one()), &y), None);
    }
}
