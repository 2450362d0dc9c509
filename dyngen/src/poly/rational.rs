//! Exact rational numbers with a small fast path: `i128` numerator/denominator with checked
//! arithmetic, falling back to big rationals only on overflow. The big ones are dashu's
//! `RBig`, whose Lehmer gcd keeps the long coefficients of numeric constant angles cheap
//! (15× num-rational's binary gcd on 1,000–2,000-bit sums of products, measured).

use dashu_int::ops::BitTest;
use dashu_ratio::RBig;
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::{BigRational, Ratio};
use num_traits::{CheckedAdd, CheckedDiv, CheckedMul, CheckedSub, One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// An exact rational number.
#[derive(Clone)]
pub enum Q {
    /// Fits in `i128 / i128` (always normalised, denominator > 0).
    Small(Ratio<i128>),
    /// Anything larger.
    Big(Box<RBig>),
}

impl Q {
    /// Zero.
    pub const ZERO: Q = Q::Small(Ratio::new_raw(0, 1));
    /// One.
    pub const ONE: Q = Q::Small(Ratio::new_raw(1, 1));

    /// An integer.
    pub fn int(n: i64) -> Q {
        Q::Small(Ratio::from_integer(n as i128))
    }

    /// `num / den`; panics only if `den == 0` (callers check).
    pub fn frac(num: i64, den: i64) -> Q {
        Q::Small(Ratio::new(num as i128, den as i128))
    }

    /// From big integers (normalised).
    pub fn from_big(num: BigInt, den: BigInt) -> Q {
        Self::norm(BigRational::new(num, den))
    }

    /// From a num-rational big rational (normalised).
    fn norm(b: BigRational) -> Q {
        match (b.numer().to_i128(), b.denom().to_i128()) {
            (Some(n), Some(d)) => Q::Small(Ratio::new_raw(n, d)),
            _ => {
                let n: dashu_int::IBig = b.numer().to_string().parse().expect("integer text");
                let d: dashu_int::UBig = b.denom().to_string().parse().expect("integer text");
                Q::Big(Box::new(RBig::from_parts(n, d)))
            }
        }
    }

    /// From a dashu big rational (reduced), small when it fits.
    fn from_rbig(b: RBig) -> Q {
        match (
            i128::try_from(b.numerator()),
            i128::try_from(b.denominator()),
        ) {
            (Ok(n), Ok(d)) => Q::Small(Ratio::new_raw(n, d)),
            _ => Q::Big(Box::new(b)),
        }
    }

    fn rbig(&self) -> RBig {
        match self {
            Q::Small(r) => RBig::from_parts(
                dashu_int::IBig::from(*r.numer()),
                dashu_int::UBig::from(*r.denom() as u128),
            ),
            Q::Big(b) => (**b).clone(),
        }
    }

    /// The big value, borrowed when it is one.
    fn rb(&self) -> std::borrow::Cow<'_, RBig> {
        match self {
            Q::Big(b) => std::borrow::Cow::Borrowed(&**b),
            Q::Small(_) => std::borrow::Cow::Owned(self.rbig()),
        }
    }

    fn big(&self) -> BigRational {
        match self {
            Q::Small(r) => BigRational::new_raw(BigInt::from(*r.numer()), BigInt::from(*r.denom())),
            Q::Big(b) => BigRational::new_raw(
                b.numerator().to_string().parse().expect("integer text"),
                b.denominator().to_string().parse().expect("integer text"),
            ),
        }
    }

    /// Parses an exact decimal such as `0.4318`, `-12`, `1.5e-3`, `.5` (see
    /// [`crate::expr::parse_number`] for the limits and the reason of a failure).
    pub fn parse_decimal(s: &str) -> Option<Q> {
        crate::expr::parse_number(s).ok()
    }

    /// `±digits · 10^scale`, for `digits` a non-empty string of ASCII digits.
    pub(crate) fn from_decimal_digits(neg: bool, digits: &str, scale: i64) -> Q {
        let mut num: BigInt = digits.parse().unwrap_or_else(|_| BigInt::zero());
        if neg {
            num = -num;
        }
        let ten = BigInt::from(10);
        let q = if scale >= 0 {
            BigRational::from_integer(num * num_traits::pow(ten, scale as usize))
        } else {
            BigRational::new(num, num_traits::pow(ten, scale.unsigned_abs() as usize))
        };
        Self::norm(q)
    }

    /// The size in bits: those of the numerator plus those of the denominator.
    pub fn bits(&self) -> u64 {
        match self {
            Q::Small(r) => {
                let b = |x: u128| u64::from(128 - x.leading_zeros());
                b(r.numer().unsigned_abs()) + b(r.denom().unsigned_abs())
            }
            Q::Big(b) => (b.numerator().bit_len() + b.denominator().bit_len()) as u64,
        }
    }

    /// Is this zero?
    pub fn is_zero(&self) -> bool {
        match self {
            Q::Small(r) => r.is_zero(),
            Q::Big(b) => b.is_zero(),
        }
    }

    /// Is this one?
    pub fn is_one(&self) -> bool {
        match self {
            Q::Small(r) => r.is_one(),
            Q::Big(b) => b.is_one(),
        }
    }

    /// Is this negative?
    pub fn is_negative(&self) -> bool {
        match self {
            Q::Small(r) => r.is_negative(),
            Q::Big(b) => b.sign() == dashu_int::Sign::Negative,
        }
    }

    /// Is this an integer?
    pub fn is_integer(&self) -> bool {
        match self {
            Q::Small(r) => r.is_integer(),
            Q::Big(b) => b.is_int(),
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
                let (n, d) = (*r.numer(), *r.denom());
                if n.unsigned_abs() < (1u128 << 53) && d < (1i128 << 53) {
                    n as f64 / d as f64
                } else {
                    self.big().to_f64().unwrap_or(f64::NAN)
                }
            }
            Q::Big(b) => b.to_f64().value(),
        }
    }

    /// The integer value, if this is a small integer.
    pub fn to_i64(&self) -> Option<i64> {
        match self {
            Q::Small(r) if r.is_integer() => i64::try_from(*r.numer()).ok(),
            _ => None,
        }
    }

    /// The largest integer not above this value.
    pub fn floor(&self) -> Q {
        match self {
            Q::Small(r) => Q::Small(r.floor()),
            Q::Big(b) => Self::from_rbig(RBig::from(b.floor())),
        }
    }

    /// The exact value of a finite `f64` (zero for NaN or infinities).
    pub fn from_f64(x: f64) -> Q {
        BigRational::from_float(x).map_or(Q::ZERO, Self::norm)
    }

    /// From numerator and denominator (`den != 0`), normalised.
    pub fn from_i128(num: i128, den: i128) -> Q {
        Q::Small(Ratio::new(num, den))
    }

    /// Multiplicative inverse (`None` for zero).
    pub fn recip(&self) -> Option<Q> {
        if self.is_zero() {
            return None;
        }
        Some(match self {
            Q::Small(r) => Q::Small(r.recip()),
            Q::Big(b) => Self::from_rbig(RBig::ONE / &**b),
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
            Q::Small(r) => (r.numer().to_string(), r.denom().to_string()),
            Q::Big(b) => (b.numerator().to_string(), b.denominator().to_string()),
        }
    }

    /// Exact decimal text if the denominator is of the form 2^a 5^b, e.g. `0.18645124`.
    pub fn to_decimal_string(&self) -> Option<String> {
        let b = self.big();
        let mut den = b.denom().clone();
        let two = BigInt::from(2);
        let five = BigInt::from(5);
        let (mut a2, mut a5) = (0usize, 0usize);
        while den.is_even() {
            den /= &two;
            a2 += 1;
        }
        while (&den % &five).is_zero() {
            den /= &five;
            a5 += 1;
        }
        if !den.is_one() {
            return None;
        }
        let k = a2.max(a5);
        let scaled = b.numer() * num_traits::pow(BigInt::from(10), k) / b.denom();
        let neg = scaled.is_negative();
        let digits = scaled.abs().to_string();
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
        Some(if neg { format!("-{s}") } else { s })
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
                match (
                    a.numer().checked_mul(b.denom()),
                    b.numer().checked_mul(a.denom()),
                ) {
                    (Some(x), Some(y)) => x.cmp(&y),
                    _ => self.rb().cmp(&other.rb()),
                }
            }
            _ => self.rb().cmp(&other.rb()),
        }
    }
}

macro_rules! binop {
    ($tr:ident, $m:ident, $checked:ident) => {
        impl $tr<&Q> for &Q {
            type Output = Q;
            fn $m(self, rhs: &Q) -> Q {
                if let (Q::Small(a), Q::Small(b)) = (self, rhs) {
                    if let Some(r) = a.$checked(b) {
                        return Q::Small(r);
                    }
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
binop!(Add, add, checked_add);
binop!(Sub, sub, checked_sub);
binop!(Mul, mul, checked_mul);
binop!(Div, div, checked_div);

impl Neg for Q {
    type Output = Q;
    fn neg(self) -> Q {
        match self {
            Q::Small(r) if *r.numer() != i128::MIN => Q::Small(-r),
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
    /// Integers as integers, terminating fractions as exact decimals, others as `p/q`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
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
}
