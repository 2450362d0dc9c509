//! Exact rational numbers with a small fast path: `i128` numerator/denominator with checked
//! arithmetic, falling back to big rationals only on overflow. The big ones are dashu's
//! `RBig`, whose Lehmer gcd keeps the long coefficients of numeric constant angles cheap
//! (15× num-rational's binary gcd on 1,000–2,000-bit sums of products, measured).
//!
//! One file: the small, big and residue forms of `Q` and their arithmetic are one number type
//! whose variants convert into each other at every operation.

use dashu_int::ops::{BitTest, UnsignedAbs};
use dashu_int::{IBig, UBig};
use dashu_ratio::RBig;
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// An exact rational number, or a number from a numeric angle known by its residue.
#[derive(Clone)]
pub enum Q {
    /// Fits in `i128 / i128` (always normalised, denominator > 0).
    Small(Small),
    /// Anything larger.
    Big(Box<RBig>),
    /// A rational whose digits are not kept, only its residue and its `f64` (see
    /// [`Q::residue`]).
    Residue(Residue),
}

/// A reduced fraction n/d of `i128`s with d > 0: the fast path of [`Q`]. Its arithmetic is
/// checked; [`Q`] falls back to big rationals when a result does not fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Small {
    n: i128,
    d: i128,
}

/// The gcd of |a| and |b| (binary, Stein), 0 only for a = b = 0.
pub(crate) fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    if a == 0 {
        return b;
    }
    if b == 0 {
        return a;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

/// The gcd of `i128`s as an `i128` (`None` only for gcd 2¹²⁷, of i128::MIN with itself or 0).
fn gcd_i128(a: i128, b: i128) -> Option<i128> {
    i128::try_from(gcd_u128(a.unsigned_abs(), b.unsigned_abs())).ok()
}

impl Small {
    /// n/d reduced, with d > 0; `None` for d = 0 or when the reduced form does not fit.
    pub fn new(n: i128, d: i128) -> Option<Small> {
        if d == 0 {
            return None;
        }
        if n == 0 {
            return Some(Small { n: 0, d: 1 });
        }
        let g = gcd_i128(n, d)?;
        let (n, d) = (n / g, d / g);
        if d < 0 {
            Some(Small {
                n: n.checked_neg()?,
                d: d.checked_neg()?,
            })
        } else {
            Some(Small { n, d })
        }
    }

    /// An integer.
    pub const fn int(n: i128) -> Small {
        Small { n, d: 1 }
    }

    /// The numerator.
    pub fn numer(&self) -> i128 {
        self.n
    }

    /// The denominator (> 0).
    pub fn denom(&self) -> i128 {
        self.d
    }

    fn is_integer(&self) -> bool {
        self.d == 1
    }

    fn checked_add(&self, o: &Small) -> Option<Small> {
        if self.d == o.d {
            return Small::new(self.n.checked_add(o.n)?, self.d);
        }
        let g = gcd_i128(self.d, o.d)?;
        let (a, b) = (self.d / g, o.d / g);
        let n = self.n.checked_mul(b)?.checked_add(o.n.checked_mul(a)?)?;
        Small::new(n, self.d.checked_mul(b)?)
    }

    fn checked_sub(&self, o: &Small) -> Option<Small> {
        self.checked_add(&Small {
            n: o.n.checked_neg()?,
            d: o.d,
        })
    }

    fn checked_mul(&self, o: &Small) -> Option<Small> {
        // Cross-reduced first, so that the product is reduced and overflows only if it must.
        let g1 = gcd_i128(self.n, o.d)?.max(1);
        let g2 = gcd_i128(o.n, self.d)?.max(1);
        let n = (self.n / g1).checked_mul(o.n / g2)?;
        let d = (self.d / g2).checked_mul(o.d / g1)?;
        Some(if n == 0 {
            Small::int(0)
        } else {
            Small { n, d }
        })
    }

    fn checked_div(&self, o: &Small) -> Option<Small> {
        self.checked_mul(&o.recip()?)
    }

    /// 1/x (`None` for 0, or for i128::MIN's inverse).
    fn recip(&self) -> Option<Small> {
        match self.n.signum() {
            0 => None,
            1 => Some(Small {
                n: self.d,
                d: self.n,
            }),
            _ => Some(Small {
                n: self.d.checked_neg()?,
                d: self.n.checked_neg()?,
            }),
        }
    }
}

/// The longest numerator or denominator exact arithmetic takes (31 words of 64 bits: below
/// the length where dashu-int divides recursively); see [`Q::beyond_exact`].
pub const EXACT_BITS: usize = 31 * 64;

/// The prime 2⁶¹ − 1 that residues are taken modulo.
const P: u64 = (1 << 61) - 1;

/// A rational number x kept as its residue x mod p (p = 2⁶¹ − 1) and its nearest `f64`.
///
/// The cosines and sines of numeric angles are exact rational points of the unit circle, but
/// with denominators of 50–80 bits; exact sums of their products reach thousands of bits and
/// cost minutes on a published 7-joint arm. A residue keeps what the algebra needs exactly
/// for a fraction of the cost: x = y exactly iff their residues are equal (up to a chance of
/// about 2⁻⁶¹ per comparison of distinct numbers), so cancellations (c² + s² = 1, R Rᵀ = I)
/// and zero tests (base-parameter dependencies) stay exact, while the value is carried in
/// `f64` (the accuracy of the file's own decimals is far below it). Results that equal a
/// small integer or half-integer become exact rationals again.
#[derive(Clone, Copy, Debug)]
pub struct Residue {
    res: u64,
    val: f64,
}

fn add_mod(a: u64, b: u64) -> u64 {
    let r = a + b;
    if r >= P {
        r - P
    } else {
        r
    }
}

fn mul_mod(a: u64, b: u64) -> u64 {
    let x = u128::from(a) * u128::from(b);
    let r = (x as u64 & P) + (x >> 61) as u64;
    let r = if r >= P { r - P } else { r };
    if r >= P {
        r - P
    } else {
        r
    }
}

fn pow_mod(mut a: u64, mut e: u64) -> u64 {
    let mut acc = 1;
    while e > 0 {
        if e & 1 == 1 {
            acc = mul_mod(acc, a);
        }
        a = mul_mod(a, a);
        e >>= 1;
    }
    acc
}

/// The inverse of a non-zero residue (Fermat), cached: the denominators met are few.
fn inv_mod(a: u64) -> u64 {
    thread_local! {
        static CACHE: std::cell::RefCell<rustc_hash::FxHashMap<u64, u64>> = Default::default();
    }
    CACHE.with(|c| {
        if let Some(&x) = c.borrow().get(&a) {
            return x;
        }
        let x = pow_mod(a, P - 2);
        let mut c = c.borrow_mut();
        if c.len() > 4096 {
            c.clear();
        }
        c.insert(a, x);
        x
    })
}

fn i128_mod(x: i128) -> u64 {
    x.rem_euclid(i128::from(P)) as u64
}

impl Residue {
    /// The exact value's residue, `None` when its denominator is a multiple of p.
    fn of(q: &Q) -> Option<Residue> {
        let (n, d) = match q {
            Q::Residue(r) => return Some(*r),
            Q::Small(r) => (i128_mod(r.n), i128_mod(r.d)),
            Q::Big(b) => {
                let p = IBig::from(P);
                let n = i128::try_from(b.numerator() % &p).expect("below p");
                let d = i128::try_from(IBig::from(b.denominator().clone()) % &p).expect("below p");
                (i128_mod(n), i128_mod(d))
            }
        };
        (d != 0).then(|| Residue {
            res: if d == 1 { n } else { mul_mod(n, inv_mod(d)) },
            val: q.to_f64(),
        })
    }

    /// The number, exact again when it is zero or a small integer or half-integer.
    fn into_q(self) -> Q {
        if self.res == 0 {
            return Q::ZERO;
        }
        for d in [1i128, 2] {
            let x = self.val * d as f64;
            let k = x.round();
            // k = 0 cannot match: the residue is not zero.
            if k != 0.0 && (x - k).abs() <= 1e-9 * k.abs().max(1.0) && k.abs() < 1e15 {
                let e = Q::Small(Small::new(k as i128, d).expect("d > 0"));
                if Residue::of(&e).is_some_and(|r| r.res == self.res) {
                    return e;
                }
            }
        }
        Q::Residue(self)
    }

    fn binop(a: &Q, b: &Q, op: char) -> Q {
        let (Some(x), Some(y)) = (Residue::of(a), Residue::of(b)) else {
            // A denominator that is a multiple of p (chance 2⁻⁶¹): the nearest f64 is all
            // that is left.
            let (u, v) = (a.to_f64(), b.to_f64());
            return Q::from_f64(match op {
                '+' => u + v,
                '-' => u - v,
                '*' => u * v,
                _ => u / v,
            });
        };
        // A sum that cancels completely in f64 although it is not zero is below the
        // resolution of its terms: it keeps a magnitude there (2⁻⁶⁰ of theirs), so that it is
        // never divided by as an exact zero.
        let below = |v: f64| {
            if v == 0.0 {
                (x.val.abs() + y.val.abs()) * f64::powi(2.0, -60)
            } else {
                v
            }
        };
        let r = match op {
            '+' => Residue {
                res: add_mod(x.res, y.res),
                val: below(x.val + y.val),
            },
            '-' => Residue {
                res: add_mod(x.res, P - y.res),
                val: below(x.val - y.val),
            },
            '*' => Residue {
                res: mul_mod(x.res, y.res),
                val: x.val * y.val,
            },
            _ => {
                assert!(y.res != 0, "division by zero");
                Residue {
                    res: mul_mod(x.res, inv_mod(y.res)),
                    val: x.val / y.val,
                }
            }
        };
        r.into_q()
    }
}

impl Q {
    /// This exact number, from now on known by its residue and its `f64` value (see
    /// [`Residue`]); an exact number whose denominator is a multiple of p stays exact.
    pub fn residue(&self) -> Q {
        match Residue::of(self) {
            Some(r) => r.into_q(),
            None => self.clone(),
        }
    }

    /// Whether this exact number is too long to be computed with exactly: a numerator or
    /// denominator over [`EXACT_BITS`]. Arithmetic on it goes through its [`Residue`]
    /// instead, which keeps the value's f64 and its exact zero tests: no description's data
    /// come near (their numbers have tens of digits), and the big-integer crate's division
    /// of such numbers can fail (dashu-int 0.4.3 panics "not enough memory allocated" in the
    /// recursive division of a gcd, for example squaring (10¹⁷³⁵ − 1)/10²⁰³⁴).
    fn beyond_exact(&self) -> bool {
        match self {
            Q::Big(b) => {
                b.numerator().bit_len() > EXACT_BITS || b.denominator().bit_len() > EXACT_BITS
            }
            _ => false,
        }
    }

    /// Is this known by its residue only (not its digits)?
    pub fn is_residue(&self) -> bool {
        matches!(self, Q::Residue(_))
    }

    /// Zero.
    pub const ZERO: Q = Q::Small(Small::int(0));
    /// One.
    pub const ONE: Q = Q::Small(Small::int(1));

    /// An integer.
    pub fn int(n: i64) -> Q {
        Q::Small(Small::int(n.into()))
    }

    /// `num / den`; panics only if `den == 0` (callers check).
    pub fn frac(num: i64, den: i64) -> Q {
        Q::from_i128(num.into(), den.into())
    }

    /// From big integers (normalised); panics only if `den == 0`.
    pub fn from_big(num: IBig, den: IBig) -> Q {
        Self::from_rbig(RBig::from_parts_signed(num, den))
    }

    /// From a dashu big rational (reduced), small when it fits.
    pub(crate) fn from_rbig(b: RBig) -> Q {
        match (
            i128::try_from(b.numerator()),
            i128::try_from(b.denominator()),
        ) {
            (Ok(n), Ok(d)) => Q::Small(Small { n, d }),
            _ => Q::Big(Box::new(b)),
        }
    }

    fn rbig(&self) -> RBig {
        match self {
            Q::Small(r) => RBig::from_parts(IBig::from(r.n), UBig::from(r.d as u128)),
            Q::Big(b) => (**b).clone(),
            Q::Residue(r) => Self::from_f64(r.val).rbig(),
        }
    }

    /// The big value, borrowed when it is one.
    fn rb(&self) -> std::borrow::Cow<'_, RBig> {
        match self {
            Q::Big(b) => std::borrow::Cow::Borrowed(&**b),
            _ => std::borrow::Cow::Owned(self.rbig()),
        }
    }

    /// Parses an exact decimal such as `0.4318`, `-12`, `1.5e-3`, `.5` (see
    /// [`super::decimal::parse_number`] for the limits and the reason of a failure).
    pub fn parse_decimal(s: &str) -> Option<Q> {
        super::decimal::parse_number(s).ok()
    }

    /// `±digits · 10^scale`, for `digits` a non-empty string of ASCII digits.
    pub(crate) fn from_decimal_digits(neg: bool, digits: &str, scale: i64) -> Q {
        let mut num: IBig = digits.parse().unwrap_or(IBig::ZERO);
        if neg {
            num = -num;
        }
        let ten = IBig::from(10);
        if scale >= 0 {
            Self::from_rbig(RBig::from(num * ten.pow(scale as usize)))
        } else {
            Self::from_big(num, ten.pow(scale.unsigned_abs() as usize))
        }
    }

    /// The size in bits: those of the numerator plus those of the denominator.
    pub fn bits(&self) -> u64 {
        match self {
            Q::Small(r) => {
                let b = |x: u128| u64::from(128 - x.leading_zeros());
                b(r.n.unsigned_abs()) + b(r.d.unsigned_abs())
            }
            Q::Big(b) => (b.numerator().bit_len() + b.denominator().bit_len()) as u64,
            Q::Residue(_) => 64,
        }
    }

    /// Is this zero?
    pub fn is_zero(&self) -> bool {
        match self {
            Q::Small(r) => r.n == 0,
            Q::Big(b) => b.is_zero(),
            Q::Residue(_) => false,
        }
    }

    /// Is this one?
    pub fn is_one(&self) -> bool {
        match self {
            Q::Small(r) => r.n == 1 && r.d == 1,
            Q::Big(b) => b.is_one(),
            Q::Residue(_) => false,
        }
    }

    /// Is this negative?
    pub fn is_negative(&self) -> bool {
        match self {
            Q::Small(r) => r.n < 0,
            Q::Big(b) => b.sign() == dashu_int::Sign::Negative,
            Q::Residue(r) => r.val < 0.0,
        }
    }

    /// Is this an integer?
    pub fn is_integer(&self) -> bool {
        match self {
            Q::Small(r) => r.is_integer(),
            Q::Big(b) => b.is_int(),
            Q::Residue(_) => false,
        }
    }

    /// Absolute value.
    pub fn abs(&self) -> Q {
        if self.is_negative() {
            -self.clone()
        } else {
            self.clone()
        }
    }

    /// Nearest `f64`.
    pub fn to_f64(&self) -> f64 {
        match self {
            Q::Small(r) => {
                let (n, d) = (r.n, r.d);
                if n.unsigned_abs() < (1u128 << 53) && d < (1i128 << 53) {
                    n as f64 / d as f64
                } else {
                    self.rbig().to_f64().value()
                }
            }
            Q::Big(b) => b.to_f64().value(),
            Q::Residue(r) => r.val,
        }
    }

    /// The integer value, if this is a small integer.
    pub fn to_i64(&self) -> Option<i64> {
        match self {
            Q::Small(r) if r.is_integer() => i64::try_from(r.n).ok(),
            _ => None,
        }
    }

    /// The largest integer not above this value.
    pub fn floor(&self) -> Q {
        match self {
            Q::Small(r) => Q::Small(Small::int(r.n.div_euclid(r.d))),
            Q::Big(b) => Self::from_rbig(RBig::from(b.floor())),
            Q::Residue(r) => Self::from_f64(r.val.floor()),
        }
    }

    /// The exact value of a finite `f64` (zero for NaN or infinities).
    pub fn from_f64(x: f64) -> Q {
        RBig::try_from(x).map_or(Q::ZERO, Self::from_rbig)
    }

    /// From numerator and denominator, normalised; panics only if `den == 0`.
    pub fn from_i128(num: i128, den: i128) -> Q {
        assert!(den != 0, "zero denominator");
        match Small::new(num, den) {
            Some(r) => Q::Small(r),
            None => Self::from_big(num.into(), den.into()),
        }
    }

    /// Multiplicative inverse (`None` for zero).
    pub fn recip(&self) -> Option<Q> {
        if self.is_zero() {
            return None;
        }
        Some(match self {
            Q::Small(r) => match r.recip() {
                Some(r) => Q::Small(r),
                None => Self::from_rbig(RBig::ONE / self.rbig()),
            },
            Q::Big(b) => Self::from_rbig(RBig::ONE / &**b),
            Q::Residue(_) => Residue::binop(&Q::ONE, self, '/'),
        })
    }

    /// Integer power (negative exponents allowed for non-zero values).
    pub fn pow(&self, e: i32) -> Option<Q> {
        if e < 0 {
            return self.recip()?.pow(-e);
        }
        let mut acc = Q::ONE;
        for _ in 0..e {
            acc = &acc * self;
        }
        Some(acc)
    }

    /// Numerator and denominator as decimal strings.
    pub fn parts(&self) -> (String, String) {
        match self {
            Q::Small(r) => (r.n.to_string(), r.d.to_string()),
            Q::Big(b) => (b.numerator().to_string(), b.denominator().to_string()),
            Q::Residue(r) => (format!("{:e}", r.val), "1".into()),
        }
    }

    /// The value in decimal scientific form from the exact digits, for values that f64
    /// cannot hold: (negative, mantissa in [1, 10) to about 15 digits, exponent). A residue
    /// is known by its f64 alone: one beyond f64's range has the mantissa +∞.
    pub(crate) fn decimal_parts(&self) -> (bool, f64, i64) {
        if let Q::Residue(r) = self {
            if !r.val.is_finite() {
                return (r.val < 0.0, f64::INFINITY, 0);
            }
        }
        let (n, d) = self.parts();
        let (neg, n) = match n.strip_prefix('-') {
            Some(m) => (true, m.to_string()),
            None => (false, n),
        };
        // value = (n₀.n₁… × 10^(len n − 1)) / (d₀.d₁… × 10^(len d − 1)), leading digits as f64.
        let lead = |s: &str| {
            let k = s.len().min(15);
            s[..k].parse::<f64>().unwrap_or(1.0) / 10f64.powi(k as i32 - 1)
        };
        let mut m = lead(&n) / lead(&d);
        let mut e = n.len() as i64 - d.len() as i64;
        if !m.is_finite() {
            return (neg, f64::INFINITY, 0);
        }
        while m < 1.0 && m > 0.0 {
            m *= 10.0;
            e -= 1;
        }
        while m >= 10.0 {
            m /= 10.0;
            e += 1;
        }
        (neg, m, e)
    }

    /// Exact decimal text if the denominator is of the form 2^a 5^b, e.g. `0.18645124`.
    pub fn to_decimal_string(&self) -> Option<String> {
        match self {
            Q::Residue(_) => return None,
            // Most long coefficients are not decimals: decide that without big integers.
            Q::Small(r) => {
                let mut den = r.d.unsigned_abs();
                let (mut a2, mut a5) = (0u32, 0u32);
                while den % 2 == 0 {
                    den /= 2;
                    a2 += 1;
                }
                while den % 5 == 0 {
                    den /= 5;
                    a5 += 1;
                }
                if den != 1 {
                    return None;
                }
                // numer · 10^k / denom = numer · 2^(k−a2) · 5^(k−a5), when it fits.
                let k = a2.max(a5);
                let scaled = 2i128
                    .checked_pow(k - a2)
                    .and_then(|f| 5i128.checked_pow(k - a5).and_then(|g| f.checked_mul(g)))
                    .and_then(|f| r.n.checked_mul(f));
                if let Some(scaled) = scaled {
                    return Some(decimal_point(
                        scaled < 0,
                        scaled.unsigned_abs().to_string(),
                        k as usize,
                    ));
                }
            }
            Q::Big(_) => {}
        }
        let b = self.rbig();
        let mut den = b.denominator().clone();
        let a2 = den.trailing_zeros().unwrap_or(0);
        den >>= a2;
        let five = UBig::from(5u8);
        let mut a5 = 0usize;
        while (&den % &five).is_zero() {
            den /= &five;
            a5 += 1;
        }
        if !den.is_one() {
            return None;
        }
        let k = a2.max(a5);
        let scaled = b.numerator() * IBig::from(10).pow(k) / IBig::from(b.denominator().clone());
        Some(decimal_point(
            scaled < IBig::ZERO,
            (&scaled).unsigned_abs().to_string(),
            k,
        ))
    }
}

/// `digits` (an integer's decimal digits) divided by 10^k, as a decimal, negated if `neg`.
fn decimal_point(neg: bool, digits: String, k: usize) -> String {
    let s = if k == 0 {
        digits
    } else if digits.len() > k {
        format!(
            "{}.{}",
            &digits[..digits.len() - k],
            &digits[digits.len() - k..]
        )
    } else {
        format!("0.{}{}", "0".repeat(k - digits.len()), digits)
    };
    if neg {
        format!("-{s}")
    } else {
        s
    }
}

impl Default for Q {
    fn default() -> Self {
        Q::ZERO
    }
}

impl PartialEq for Q {
    fn eq(&self, other: &Q) -> bool {
        match (self, other) {
            (Q::Small(a), Q::Small(b)) => a == b,
            // Normalisation guarantees a Big never equals a Small.
            (Q::Big(a), Q::Big(b)) => a == b,
            (Q::Residue(_), _) | (_, Q::Residue(_)) => {
                match (Residue::of(self), Residue::of(other)) {
                    (Some(a), Some(b)) => a.res == b.res,
                    _ => false,
                }
            }
            _ => false,
        }
    }
}
impl Eq for Q {}

impl std::hash::Hash for Q {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        match self {
            Q::Small(r) => {
                0u8.hash(state);
                r.hash(state)
            }
            Q::Big(b) => {
                1u8.hash(state);
                b.hash(state)
            }
            Q::Residue(r) => {
                2u8.hash(state);
                r.res.hash(state)
            }
        }
    }
}

impl PartialOrd for Q {
    fn partial_cmp(&self, other: &Q) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Q {
    fn cmp(&self, other: &Q) -> Ordering {
        match (self, other) {
            (Q::Small(a), Q::Small(b)) => {
                // Cross-multiplication may overflow; fall back to big when it does.
                match (a.n.checked_mul(b.d), b.n.checked_mul(a.d)) {
                    (Some(x), Some(y)) => x.cmp(&y),
                    _ => self.rb().cmp(&other.rb()),
                }
            }
            (Q::Residue(_), _) | (_, Q::Residue(_)) => {
                if self == other {
                    Ordering::Equal
                } else {
                    self.to_f64().total_cmp(&other.to_f64()).then_with(|| {
                        let r = |q: &Q| Residue::of(q).map_or(0, |r| r.res);
                        r(self).cmp(&r(other))
                    })
                }
            }
            _ => self.rb().cmp(&other.rb()),
        }
    }
}

macro_rules! binop {
    ($tr:ident, $m:ident, $checked:ident, $op:literal) => {
        impl $tr<&Q> for &Q {
            type Output = Q;
            fn $m(self, rhs: &Q) -> Q {
                match (self, rhs) {
                    (Q::Small(a), Q::Small(b)) => {
                        if let Some(r) = a.$checked(b) {
                            return Q::Small(r);
                        }
                    }
                    (Q::Residue(_), _) | (_, Q::Residue(_)) => {
                        return Residue::binop(self, rhs, $op);
                    }
                    _ => {}
                }
                if self.beyond_exact() || rhs.beyond_exact() {
                    return Residue::binop(&self.residue(), &rhs.residue(), $op);
                }
                Q::from_rbig((&*self.rb()).$m(&*rhs.rb()))
            }
        }
        impl $tr<Q> for Q {
            type Output = Q;
            fn $m(self, rhs: Q) -> Q {
                (&self).$m(&rhs)
            }
        }
    };
}
binop!(Add, add, checked_add, '+');
binop!(Sub, sub, checked_sub, '-');
binop!(Mul, mul, checked_mul, '*');
binop!(Div, div, checked_div, '/');

impl Neg for Q {
    type Output = Q;
    fn neg(self) -> Q {
        match self {
            Q::Small(r) if r.n != i128::MIN => Q::Small(Small { n: -r.n, d: r.d }),
            Q::Residue(r) => Q::Residue(Residue {
                res: if r.res == 0 { 0 } else { P - r.res },
                val: -r.val,
            }),
            other => Q::from_rbig(-other.rbig()),
        }
    }
}

impl fmt::Debug for Q {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl fmt::Display for Q {
    /// Integers as integers, terminating fractions as exact decimals, others as `p/q`; a
    /// [`Residue`] as its `f64` value.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Q::Residue(r) = self {
            return write!(f, "{}", r.val);
        }
        if self.is_integer() {
            let (n, _) = self.parts();
            return f.write_str(&n);
        }
        if let Some(d) = self.to_decimal_string() {
            if d.len() <= 24 {
                return f.write_str(&d);
            }
        }
        let (n, d) = self.parts();
        write!(f, "{n}/{d}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(Q::parse_decimal("0.4318").unwrap(), Q::frac(2159, 5000));
        assert_eq!(Q::parse_decimal("-1.5e-3").unwrap(), Q::frac(-3, 2000));
        assert_eq!(Q::parse_decimal("12").unwrap(), Q::int(12));
        assert_eq!(Q::parse_decimal(".5").unwrap(), Q::frac(1, 2));
        assert!(Q::parse_decimal("1.2.3").is_none());
        assert!(Q::parse_decimal("abc").is_none());
        assert_eq!(Q::frac(2159, 5000).to_string(), "0.4318");
        assert_eq!(Q::frac(1, 3).to_string(), "1/3");
    }

    /// The i128 fast path agrees with exact big-rational arithmetic, on small values and on
    /// values near the i128 limits (where it overflows and falls back), and a result is
    /// `Small` exactly when it fits.
    #[test]
    fn small_arithmetic_is_exact() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let edges = [i128::MIN, i128::MIN + 1, i128::MAX, i128::MAX - 1, 1, -1, 0];
        let mut pick = |big: bool| -> i128 {
            match next() % 4 {
                0 => edges[(next() % edges.len() as u64) as usize],
                1 if big => (i128::from(next()) << 64 | i128::from(next())) >> (next() % 120),
                _ => (next() % 2000) as i128 - 1000,
            }
        };
        for k in 0..20_000 {
            let big = k % 2 == 0;
            let (n1, d1, n2, d2) = (pick(big), pick(big), pick(big), pick(big));
            if d1 == 0 || d2 == 0 {
                continue;
            }
            let (a, b) = (Q::from_i128(n1, d1), Q::from_i128(n2, d2));
            let exact = |x: i128, y: i128| RBig::from_parts_signed(IBig::from(x), IBig::from(y));
            assert_eq!(a.rbig(), exact(n1, d1), "{n1}/{d1}");
            let (ra, rb) = (a.rbig(), b.rbig());
            let mut results = vec![
                (&a + &b, &ra + &rb),
                (&a - &b, &ra - &rb),
                (&a * &b, &ra * &rb),
            ];
            if !b.is_zero() {
                results.push((&a / &b, &ra / &rb));
            }
            for (got, want) in results {
                assert_eq!(got.rbig(), want, "{n1}/{d1} and {n2}/{d2}");
                let fits = i128::try_from(want.numerator()).is_ok()
                    && i128::try_from(want.denominator()).is_ok();
                assert_eq!(matches!(got, Q::Small(_)), fits, "{want}");
            }
            assert_eq!(a.cmp(&b), ra.cmp(&rb));
        }
    }

    #[test]
    fn overflow_falls_back_to_big_and_back() {
        let big = Q::int(i64::MAX);
        let sq = &big * &big;
        let sq4 = &sq * &sq;
        assert!(matches!(sq4, Q::Big(_)));
        let back = &(&sq4 / &sq) / &sq;
        assert_eq!(back, Q::ONE);
        assert!(matches!(back, Q::Small(_)));
    }

    #[test]
    fn residues_decide_identities_exactly() {
        // An exact rational point with a 79-bit denominator, kept by its residue.
        let (p, q) = (IBig::from(1), IBig::from(408_163_265_306i64));
        let d = &q * &q + &p * &p;
        let c_exact = Q::from_big(&q * &q - &p * &p, d.clone());
        let s_exact = Q::from_big(IBig::from(2) * &p * &q, d);
        let (c, s) = (c_exact.residue(), s_exact.residue());
        assert!(c.is_residue() && s.is_residue());
        assert_eq!(
            c, c_exact,
            "a residue equals the exact number it stands for"
        );
        assert_ne!(c, Q::ONE, "even when its f64 is 1");
        assert_eq!(c.to_f64(), c_exact.to_f64());
        // c² + s² is exactly 1, and comes back as the exact integer.
        let one = &(&c * &c) + &(&s * &s);
        assert!(!one.is_residue());
        assert!(one.is_one());
        // Exact cancellation to zero, although the f64 values differ in the last bits.
        let x = &(&c * &Q::frac(3, 7)) + &(&s * &Q::frac(1, 10));
        let y = &(&s * &Q::frac(1, 10)) + &(&Q::frac(3, 7) * &c);
        assert!((&x - &y).is_zero());
        assert_eq!(x, y);
        // A difference below f64's resolution is still non-zero (its value is the f64
        // round-off of its operands': accurate relative to them, not to itself).
        let tiny = &(&c - &Q::ONE) * &(&c - &Q::ONE);
        assert!(!tiny.is_zero());
        assert!(tiny.to_f64().abs() < 1e-30);
        // Division and the inverse are exact.
        assert_eq!(&(&x / &c) * &c, x);
        assert_eq!(&c.recip().unwrap() * &c, Q::ONE);
        // 2 s · (1/2) / s is exactly 1 and exact.
        let half = &(&s * &Q::int(2)) * &Q::frac(1, 2);
        assert!((&half / &s).is_one());
        assert_eq!(-(-c.clone()), c);
        assert!((&c + &(-c.clone())).is_zero());
    }
}
