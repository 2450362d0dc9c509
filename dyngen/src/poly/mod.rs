//! The canonical polynomial normal form.
//!
//! A [`Poly`] is a sorted list of monomials with exact rational coefficients. Variables are
//! plain symbols (parameters, q̇, q̈, prismatic d_i, …) or the cosine/sine of an angle. After
//! every product, `s² → 1 − c²` is applied, so the cosine/sine part of every monomial is
//! `c^k` or `c^k s`: the normal form of ℚ[c, s]/(c² + s² − 1) per angle. Two polynomials are
//! equal as functions iff their normal forms are identical, so `==` is a proof of equality.
//!
//! One file: the normal form's invariant (sorted monomials, s² → 1 − c² after every product) is
//! kept by the code that touches the private representation, all of it here.

pub mod decimal;
mod rational;

pub(crate) use rational::gcd_u128;
pub use rational::{Residue, Small, Q};

use smallvec::SmallVec;
use std::cmp::Ordering;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A variable: an index into a symbol table plus a kind (plain, cosine or sine of an angle).
///
/// The cosine and sine of one angle share the index, so the `s² → 1 − c²` rewrite needs no
/// table look-up.
#[derive(Copy, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Var(u32);

/// What a [`Var`] stands for.
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub enum VarKind {
    /// A plain symbol.
    Plain,
    /// The cosine of an angle.
    Cos,
    /// The sine of an angle.
    Sin,
}

impl Var {
    /// Largest index a variable may have.
    pub const MAX_INDEX: u32 = (1 << 22) - 1;

    fn make(index: u32, kind: u32) -> Var {
        assert!(index <= Self::MAX_INDEX, "too many symbols");
        Var((index << 2) | kind)
    }
    /// The plain symbol with this index.
    pub fn plain(index: u32) -> Var {
        Self::make(index, 0)
    }
    /// The cosine of angle `index`.
    pub fn cos(index: u32) -> Var {
        Self::make(index, 1)
    }
    /// The sine of angle `index`.
    pub fn sin(index: u32) -> Var {
        Self::make(index, 2)
    }
    /// The symbol-table index.
    pub fn index(self) -> u32 {
        self.0 >> 2
    }
    /// The kind.
    pub fn kind(self) -> VarKind {
        match self.0 & 3 {
            0 => VarKind::Plain,
            1 => VarKind::Cos,
            _ => VarKind::Sin,
        }
    }
}

/// A product of variables with positive exponents, kept sorted by variable.
///
/// Each entry packs `var << 8 | exponent`.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Debug)]
pub struct Monomial(SmallVec<[u32; 6]>);

impl Monomial {
    /// The empty product, 1.
    pub fn one() -> Monomial {
        Monomial(SmallVec::new())
    }

    /// A single variable to a power (`exp ≥ 1`).
    pub fn var(v: Var, exp: u32) -> Monomial {
        let mut m = Monomial::one();
        if exp > 0 {
            m.0.push(pack(v, exp));
        }
        m
    }

    /// `(variable, exponent)` pairs in order.
    pub fn factors(&self) -> impl Iterator<Item = (Var, u32)> + '_ {
        self.0.iter().map(|&e| unpack(e))
    }

    /// The exponent of `v`.
    pub fn exp(&self, v: Var) -> u32 {
        match self.0.binary_search_by(|&e| (e >> 8).cmp(&v.0)) {
            Ok(i) => self.0[i] & 0xff,
            Err(_) => 0,
        }
    }

    /// Is this the empty product?
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    /// Total degree.
    pub fn degree(&self) -> u32 {
        self.0.iter().map(|&e| e & 0xff).sum()
    }

    /// The monomial with `v`'s exponent set to `exp` (0 removes it).
    pub fn with_exp(&self, v: Var, exp: u32) -> Monomial {
        let mut out = self.0.clone();
        match out.binary_search_by(|&e| (e >> 8).cmp(&v.0)) {
            Ok(i) => {
                if exp == 0 {
                    out.remove(i);
                } else {
                    out[i] = pack(v, exp);
                }
            }
            Err(i) => {
                if exp > 0 {
                    out.insert(i, pack(v, exp));
                }
            }
        }
        Monomial(out)
    }

    /// The product, without the `s²` rewrite.
    fn mul_raw(&self, other: &Monomial) -> Monomial {
        let (a, b) = (&self.0, &other.0);
        let mut out: SmallVec<[u32; 6]> = SmallVec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            let (va, vb) = (a[i] >> 8, b[j] >> 8);
            match va.cmp(&vb) {
                Ordering::Less => {
                    out.push(a[i]);
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(b[j]);
                    j += 1;
                }
                Ordering::Equal => {
                    let e = (a[i] & 0xff) + (b[j] & 0xff);
                    assert!(e < 256, "exponent overflow in monomial");
                    out.push((va << 8) | e);
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Monomial(out)
    }

    /// Does any sine appear squared (so the monomial is not in normal form)?
    fn needs_reduction(&self) -> bool {
        self.0.iter().any(|&e| (e >> 8) & 3 == 2 && (e & 0xff) >= 2)
    }
}

fn pack(v: Var, exp: u32) -> u32 {
    debug_assert!(exp > 0 && exp < 256);
    (v.0 << 8) | exp
}

fn unpack(e: u32) -> (Var, u32) {
    (Var(e >> 8), e & 0xff)
}

/// Pushes `coef · mono` in normal form (expanding `s^(2k+r) = s^r (1 − c²)^k`).
fn push_reduced(mono: Monomial, coef: Q, out: &mut Vec<(Monomial, Q)>) {
    if !mono.needs_reduction() {
        out.push((mono, coef));
        return;
    }
    let (sv, se) = mono
        .factors()
        .find(|(v, e)| v.kind() == VarKind::Sin && *e >= 2)
        .expect("needs_reduction found a sine");
    let cv = Var::cos(sv.index());
    // s^se = s^(se-2) * (1 - c^2)
    let base = mono.with_exp(sv, se - 2);
    let ce = base.exp(cv);
    push_reduced(base.clone(), coef.clone(), out);
    push_reduced(base.with_exp(cv, ce + 2), -coef, out);
}

/// A sum kept as a hash map from monomial to coefficient (zeros are dropped at the end).
type Accumulator = rustc_hash::FxHashMap<Monomial, Q>;

/// Adds `c · m` to a sum kept as a hash map.
fn accumulate(acc: &mut Accumulator, m: Monomial, c: Q) {
    match acc.entry(m) {
        std::collections::hash_map::Entry::Occupied(mut e) => {
            let v = e.get() + &c;
            *e.get_mut() = v;
        }
        std::collections::hash_map::Entry::Vacant(e) => {
            e.insert(c);
        }
    }
}

/// Adds `coef · mono` in normal form (see [`push_reduced`]); `scratch` is left empty.
fn accumulate_reduced(
    acc: &mut Accumulator,
    mono: Monomial,
    coef: Q,
    scratch: &mut Vec<(Monomial, Q)>,
) {
    push_reduced(mono, coef, scratch);
    for (m, c) in scratch.drain(..) {
        accumulate(acc, m, c);
    }
}

/// An exact multivariate polynomial in normal form.
#[derive(Clone, PartialEq, Eq, Hash, Default, Debug)]
pub struct Poly {
    terms: Vec<(Monomial, Q)>,
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly { terms: Vec::new() }
    }

    /// A rational constant.
    pub fn constant(q: Q) -> Poly {
        if q.is_zero() {
            Poly::zero()
        } else {
            Poly {
                terms: vec![(Monomial::one(), q)],
            }
        }
    }

    /// An integer constant.
    pub fn int(n: i64) -> Poly {
        Poly::constant(Q::int(n))
    }

    /// One.
    pub fn one() -> Poly {
        Poly::int(1)
    }

    /// A single variable.
    pub fn var(v: Var) -> Poly {
        Poly {
            terms: vec![(Monomial::var(v, 1), Q::ONE)],
        }
    }

    /// `coef · mono`, brought to normal form.
    pub fn term(mono: Monomial, coef: Q) -> Poly {
        let mut out = Vec::new();
        if !coef.is_zero() {
            push_reduced(mono, coef, &mut out);
        }
        Poly::from_unsorted(out)
    }

    /// The polynomial of an accumulated sum: its non-zero terms, sorted.
    fn from_accumulated(acc: Accumulator) -> Poly {
        let mut terms: Vec<(Monomial, Q)> = acc.into_iter().filter(|(_, c)| !c.is_zero()).collect();
        terms.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        Poly { terms }
    }

    /// Builds a polynomial from arbitrary (possibly repeated) normal-form terms.
    fn from_unsorted(mut terms: Vec<(Monomial, Q)>) -> Poly {
        terms.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        let mut out: Vec<(Monomial, Q)> = Vec::with_capacity(terms.len());
        for (m, c) in terms {
            match out.last_mut() {
                Some(last) if last.0 == m => last.1 = &last.1 + &c,
                _ => {
                    if let Some(last) = out.last() {
                        if last.1.is_zero() {
                            out.pop();
                        }
                    }
                    out.push((m, c));
                }
            }
        }
        if out.last().is_some_and(|l| l.1.is_zero()) {
            out.pop();
        }
        Poly { terms: out }
    }

    /// The terms, sorted by monomial.
    pub fn terms(&self) -> &[(Monomial, Q)] {
        &self.terms
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// No terms (the same as [`Poly::is_zero`]).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Is this the zero polynomial?
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value if this polynomial is a constant.
    pub fn as_constant(&self) -> Option<Q> {
        match self.terms.as_slice() {
            [] => Some(Q::ZERO),
            [(m, c)] if m.is_one() => Some(c.clone()),
            _ => None,
        }
    }

    /// Multiplies every coefficient by `q`.
    pub fn scale(&self, q: &Q) -> Poly {
        if q.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: self.terms.iter().map(|(m, c)| (m.clone(), c * q)).collect(),
        }
    }

    /// The exact quotient `self / d`: `Some(q)` with `q · d == self`, or `None`. Constant and
    /// one-term divisors divide term by term; others (free of angles) by long division on the
    /// graded leading term, bounded in steps, and the quotient is checked by multiplying back.
    /// So `Some` is always right; `None` means that `d` is zero, has an angle, does not divide
    /// `self`, or needs more steps than the bound (4 per term of `self`, plus 16).
    pub fn div_exact(&self, d: &Poly) -> Option<Poly> {
        if d.is_zero() {
            return None;
        }
        if let Some(c) = d.as_constant() {
            return Some(self.scale(&c.recip()?));
        }
        if self.is_zero() {
            return Some(Poly::zero());
        }
        if d.vars().iter().any(|v| v.kind() != VarKind::Plain) {
            return None;
        }
        // Long division by the leading term (highest degree, then the largest monomial).
        let lead = |p: &Poly| -> (Monomial, Q) {
            let (m, c) = p
                .terms
                .iter()
                .max_by(|a, b| (a.0.degree(), &a.0).cmp(&(b.0.degree(), &b.0)))
                .expect("non-zero");
            (m.clone(), c.clone())
        };
        let (dm, dc) = lead(d);
        let inv = dc.recip()?;
        let mut rest = self.clone();
        let mut quotient = Poly::zero();
        for _ in 0..4 * self.terms.len() + 16 {
            if rest.is_zero() {
                break;
            }
            let (rm, rc) = lead(&rest);
            let mut qm = Monomial::one();
            for (v, e) in rm.factors() {
                let de = dm.exp(v);
                if e > de {
                    qm = qm.with_exp(v, e - de);
                }
            }
            if dm.factors().any(|(v, e)| rm.exp(v) < e) {
                return None;
            }
            let t = Poly::term(qm, &rc * &inv);
            rest = &rest - &(&t * d);
            quotient += &t;
        }
        (rest.is_zero() && &quotient * d == *self).then_some(quotient)
    }

    /// `self^e`.
    pub fn pow(&self, e: u32) -> Poly {
        let mut acc = Poly::one();
        let mut base = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                acc = &acc * &base;
            }
            e >>= 1;
            if e > 0 {
                base = &base * &base;
            }
        }
        acc
    }

    fn merge(&self, other: &Poly, sign: bool) -> Poly {
        let (a, b) = (&self.terms, &other.terms);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    let c = if sign {
                        -b[j].1.clone()
                    } else {
                        b[j].1.clone()
                    };
                    out.push((b[j].0.clone(), c));
                    j += 1;
                }
                Ordering::Equal => {
                    let c = if sign {
                        &a[i].1 - &b[j].1
                    } else {
                        &a[i].1 + &b[j].1
                    };
                    if !c.is_zero() {
                        out.push((a[i].0.clone(), c));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        for t in &b[j..] {
            let c = if sign { -t.1.clone() } else { t.1.clone() };
            out.push((t.0.clone(), c));
        }
        Poly { terms: out }
    }

    /// Partial derivative with respect to one variable (treating all others as independent).
    pub fn diff_var(&self, v: Var) -> Poly {
        let mut out = Vec::new();
        for (m, c) in &self.terms {
            let e = m.exp(v);
            if e > 0 {
                out.push((m.with_exp(v, e - 1), c * &Q::int(e as i64)));
            }
        }
        // Lowering an exponent keeps normal form; order may change, so re-sort.
        Poly::from_unsorted(out)
    }

    /// Derivative with respect to the angle whose cosine/sine are `Var::cos(k)`/`Var::sin(k)`:
    /// `∂/∂θ = −s ∂/∂c + c ∂/∂s`.
    pub fn diff_angle(&self, k: u32) -> Poly {
        let (cv, sv) = (Var::cos(k), Var::sin(k));
        let dc = self.diff_var(cv);
        let ds = self.diff_var(sv);
        &(&Poly::var(cv) * &ds) - &(&Poly::var(sv) * &dc)
    }

    /// Substitutes `value` for variable `v`.
    pub fn subs(&self, v: Var, value: &Poly) -> Poly {
        if !self.terms.iter().any(|(m, _)| m.exp(v) > 0) {
            return self.clone();
        }
        let mut powers: Vec<Poly> = vec![Poly::one()];
        let mut keep = Vec::new();
        let mut acc = Poly::zero();
        let mut groups: std::collections::BTreeMap<u32, Vec<(Monomial, Q)>> = Default::default();
        for (m, c) in &self.terms {
            let e = m.exp(v);
            if e == 0 {
                keep.push((m.clone(), c.clone()));
            } else {
                groups
                    .entry(e)
                    .or_default()
                    .push((m.with_exp(v, 0), c.clone()));
            }
        }
        for (e, ts) in groups {
            while powers.len() <= e as usize {
                let next = &powers[powers.len() - 1] * value;
                powers.push(next);
            }
            let rest = Poly::from_unsorted(ts);
            acc += &(&rest * &powers[e as usize]);
        }
        &Poly::from_unsorted(keep) + &acc
    }

    /// Substitutes several variables simultaneously, in one pass over the terms: each term's
    /// substituted part (a product of powers of the values, computed once per exponent
    /// pattern) times its remaining monomial is accumulated in a hash map. A value may contain
    /// a substituted variable (it is not substituted again).
    pub fn subs_simultaneous(&self, values: &[(Var, Poly)]) -> Poly {
        type Exps = SmallVec<[u32; 4]>;
        let mut products: rustc_hash::FxHashMap<Exps, Poly> = Default::default();
        let mut acc = Accumulator::default();
        acc.reserve(self.terms.len());
        let mut reduced = Vec::new();
        for (m, c) in &self.terms {
            let exps: Exps = values.iter().map(|(v, _)| m.exp(*v)).collect();
            if exps.iter().all(|&e| e == 0) {
                accumulate(&mut acc, m.clone(), c.clone());
                continue;
            }
            let rest = values.iter().fold(m.clone(), |r, (v, _)| r.with_exp(*v, 0));
            let product = products.entry(exps).or_insert_with_key(|exps| {
                values
                    .iter()
                    .zip(exps)
                    .fold(Poly::one(), |p, ((_, value), &e)| &p * &value.pow(e))
            });
            for (fm, fc) in &product.terms {
                accumulate_reduced(&mut acc, rest.mul_raw(fm), c * fc, &mut reduced);
            }
        }
        Poly::from_accumulated(acc)
    }

    /// Substitutes several variables at once (values must not contain the substituted
    /// variables for the result to be independent of order).
    pub fn subs_all(&self, values: &[(Var, Poly)]) -> Poly {
        let mut p = self.clone();
        for (v, val) in values {
            p = p.subs(*v, val);
        }
        p
    }

    /// Evaluates numerically.
    pub fn eval(&self, value: &mut impl FnMut(Var) -> f64) -> f64 {
        let mut sum = 0.0;
        for (m, c) in &self.terms {
            let mut t = c.to_f64();
            for (v, e) in m.factors() {
                t *= value(v).powi(e as i32);
            }
            sum += t;
        }
        sum
    }

    /// Every variable that occurs, sorted, without repetition.
    pub fn vars(&self) -> Vec<Var> {
        let mut vs: Vec<Var> = self
            .terms
            .iter()
            .flat_map(|(m, _)| m.factors().map(|(v, _)| v))
            .collect();
        vs.sort_unstable();
        vs.dedup();
        vs
    }

    /// Does `v` occur?
    pub fn contains(&self, v: Var) -> bool {
        self.terms.iter().any(|(m, _)| m.exp(v) > 0)
    }

    /// Highest exponent of `v`.
    pub fn degree_in(&self, v: Var) -> u32 {
        self.terms.iter().map(|(m, _)| m.exp(v)).max().unwrap_or(0)
    }

    /// Splits `self = Σ_e coeff_e · v^e` and returns the coefficient of `v^e`.
    pub fn coeff(&self, v: Var, e: u32) -> Poly {
        let ts = self
            .terms
            .iter()
            .filter(|(m, _)| m.exp(v) == e)
            .map(|(m, c)| (m.with_exp(v, 0), c.clone()))
            .collect();
        Poly::from_unsorted(ts)
    }

    /// Groups the terms by the part of the monomial made of the variables selected by
    /// `is_key`: returns `(key monomial, coefficient polynomial)` pairs sorted by key.
    pub fn group_by(&self, is_key: impl Fn(Var) -> bool) -> Vec<(Monomial, Poly)> {
        let mut groups: std::collections::BTreeMap<Monomial, Vec<(Monomial, Q)>> =
            Default::default();
        for (m, c) in &self.terms {
            let mut key = Monomial::one();
            let mut rest = Monomial::one();
            for (v, e) in m.factors() {
                if is_key(v) {
                    key.0.push(pack(v, e));
                } else {
                    rest.0.push(pack(v, e));
                }
            }
            groups.entry(key).or_default().push((rest, c.clone()));
        }
        groups
            .into_iter()
            .map(|(k, ts)| (k, Poly::from_unsorted(ts)))
            .collect()
    }

    /// Applies `f` to every coefficient and monomial (the result is re-normalised).
    pub fn map_terms(&self, mut f: impl FnMut(&Monomial, &Q) -> Poly) -> Poly {
        let mut acc = Vec::new();
        for (m, c) in &self.terms {
            acc.extend(f(m, c).terms);
        }
        Poly::from_unsorted(acc)
    }
}

impl Add<&Poly> for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        self.merge(rhs, false)
    }
}
impl Sub<&Poly> for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        self.merge(rhs, true)
    }
}
impl Mul<&Poly> for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        if self.is_zero() || rhs.is_zero() {
            return Poly::zero();
        }
        if let Some(c) = rhs.as_constant() {
            return self.scale(&c);
        }
        if let Some(c) = self.as_constant() {
            return rhs.scale(&c);
        }
        if rhs.terms.len() == 1 || self.terms.len() == 1 {
            let (many, one) = if rhs.terms.len() == 1 {
                (self, &rhs.terms[0])
            } else {
                (rhs, &self.terms[0])
            };
            let mut out = Vec::with_capacity(many.terms.len());
            for (m, c) in &many.terms {
                push_reduced(m.mul_raw(&one.0), c * &one.1, &mut out);
            }
            return Poly::from_unsorted(out);
        }
        let count = self.terms.len() * rhs.terms.len();
        let mut out = Vec::with_capacity(count.min(1 << 16));
        if count <= 64 {
            for (ma, ca) in &self.terms {
                for (mb, cb) in &rhs.terms {
                    push_reduced(ma.mul_raw(mb), ca * cb, &mut out);
                }
            }
            return Poly::from_unsorted(out);
        }
        // Many products usually collapse onto few monomials: accumulate in a hash map, then
        // sort only the distinct monomials.
        let mut acc = Accumulator::default();
        acc.reserve(self.terms.len() + rhs.terms.len());
        for (ma, ca) in &self.terms {
            for (mb, cb) in &rhs.terms {
                out.clear();
                accumulate_reduced(&mut acc, ma.mul_raw(mb), ca * cb, &mut out);
            }
        }
        Poly::from_accumulated(acc)
    }
}
impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(m, c)| (m.clone(), -c.clone()))
                .collect(),
        }
    }
}
impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        -&self
    }
}
impl AddAssign<&Poly> for Poly {
    fn add_assign(&mut self, rhs: &Poly) {
        if self.is_zero() {
            *self = rhs.clone();
        } else if !rhs.is_zero() {
            *self = self.merge(rhs, false);
        }
    }
}
impl SubAssign<&Poly> for Poly {
    fn sub_assign(&mut self, rhs: &Poly) {
        if !rhs.is_zero() {
            *self = self.merge(rhs, true);
        }
    }
}
macro_rules! owned_ops {
    ($tr:ident, $m:ident) => {
        impl $tr<Poly> for Poly {
            type Output = Poly;
            fn $m(self, rhs: Poly) -> Poly {
                (&self).$m(&rhs)
            }
        }
        impl $tr<&Poly> for Poly {
            type Output = Poly;
            fn $m(self, rhs: &Poly) -> Poly {
                (&self).$m(rhs)
            }
        }
        impl $tr<Poly> for &Poly {
            type Output = Poly;
            fn $m(self, rhs: Poly) -> Poly {
                self.$m(&rhs)
            }
        }
    };
}
owned_ops!(Add, add);
owned_ops!(Sub, sub);
owned_ops!(Mul, mul);

impl From<Q> for Poly {
    fn from(q: Q) -> Poly {
        Poly::constant(q)
    }
}

impl std::iter::Sum for Poly {
    fn sum<I: Iterator<Item = Poly>>(iter: I) -> Poly {
        let mut terms = Vec::new();
        for p in iter {
            terms.extend(p.terms);
        }
        Poly::from_unsorted(terms)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(k: u32) -> Poly {
        Poly::var(Var::cos(k))
    }
    fn s(k: u32) -> Poly {
        Poly::var(Var::sin(k))
    }
    fn x(k: u32) -> Poly {
        Poly::var(Var::plain(k))
    }

    #[test]
    fn exact_division_is_checked_and_refuses_what_does_not_divide() {
        let (m1, m2, a, b) = (x(1), x(2), x(3), x(4));
        let h = &(&m1 * &a) + &(&m1 * &b);
        assert_eq!(h.div_exact(&m1), Some(&a + &b));
        let m = &m1 + &m2;
        let mr = &(&m * &a) + &(&m * &(&b * &b));
        assert_eq!(mr.div_exact(&m), Some(&a + &(&b * &b)));
        assert_eq!(mr.div_exact(&Poly::int(2)), Some(mr.scale(&Q::frac(1, 2))));
        assert_eq!(a.div_exact(&m1), None);
        assert_eq!((&a + &Poly::one()).div_exact(&m), None);
        assert_eq!(a.div_exact(&Poly::zero()), None);
        assert_eq!(a.div_exact(&c(1)), None, "no division by angles");
        assert_eq!(Poly::zero().div_exact(&m), Some(Poly::zero()));
    }

    /// One simultaneous pass equals the two substitutions in turn (the values do not contain
    /// the substituted variables), including the s² → 1 − c² rewrite of the products; and it
    /// is simultaneous where they would differ (swapping x1 and x2).
    #[test]
    fn simultaneous_substitution_equals_sequential() {
        let p = &(&(&c(1) * &c(1)) * &x(3)) + &(&(&s(1) * &c(1)) * &s(2)) - &(&s(1) * &x(3)).pow(3)
            + Poly::int(2);
        let (cv, sv) = (
            &(&c(4) * &c(2)) + &(&s(4) * &s(2)),
            &(&s(4) * &c(2)) - &(&c(4) * &s(2)),
        );
        let seq = p.subs(Var::cos(1), &cv).subs(Var::sin(1), &sv);
        let sim = p.subs_simultaneous(&[(Var::cos(1), cv), (Var::sin(1), sv)]);
        assert_eq!(sim, seq);
        assert!(!sim.contains(Var::cos(1)) && !sim.contains(Var::sin(1)));
        let q = &(&x(1) * &x(1)) - &x(2);
        let swapped = q.subs_simultaneous(&[(Var::plain(1), x(2)), (Var::plain(2), x(1))]);
        assert_eq!(swapped, &(&x(2) * &x(2)) - &x(1));
    }

    #[test]
    fn pythagoras_cancels() {
        let one = &(&c(1) * &c(1)) + &(&s(1) * &s(1));
        assert_eq!(one, Poly::one());
    }

    #[test]
    fn angle_sum_identity() {
        // cos(a+b)^2 + sin(a+b)^2 = 1 with cos(a+b) = c1c2 - s1s2, sin(a+b) = s1c2 + c1s2
        let c12 = &(&c(1) * &c(2)) - &(&s(1) * &s(2));
        let s12 = &(&s(1) * &c(2)) + &(&c(1) * &s(2));
        assert_eq!(&c12.pow(2) + &s12.pow(2), Poly::one());
    }

    #[test]
    fn derivative_of_angle() {
        // d/dθ (c s) = c^2 - s^2 = 2c^2 - 1
        let p = &c(3) * &s(3);
        assert_eq!(p.diff_angle(3), &Poly::int(2) * &c(3).pow(2) - Poly::one());
    }

    #[test]
    fn subs_and_zero() {
        let p = &x(0).pow(2) - &x(1);
        let q = p.subs(Var::plain(1), &x(0).pow(2));
        assert!(q.is_zero());
        assert_eq!(p.degree_in(Var::plain(0)), 2);
    }
}
