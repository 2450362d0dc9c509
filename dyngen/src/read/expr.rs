//! Parser for expression strings: `m2*(l2^2 + a1*l2*c2) + I2`, `pi/2`, `-90deg`, `1.5e-3`.
//!
//! Numbers are exact rationals; identifiers are resolved by the caller (parameters, joint
//! shorthands such as `c12`, …). Division is allowed by non-zero constants only, powers by
//! integer constants, so every expression is a polynomial.
//!
//! The parser is safe on hostile text: unary signs are read in a loop, nesting of parentheses
//! and `^` is limited to [`MAX_DEPTH`] levels, and every expansion (sum, product, power) is
//! checked against a budget *before* it is done — at most [`MAX_TERMS`] terms, [`MAX_WORK`]
//! term-by-term products for one product or power, exponents of a symbol up to
//! [`MAX_EXPONENT`], coefficients of at most [`MAX_BITS`] bits — and long sums are added
//! pairwise, so that parsing takes time and memory near-linear in the text, up to those
//! constants. Numbers have at most [`MAX_DIGITS`] significant digits.
//!
//! One file: one recursive-descent parser with its budgets (depth, terms, work, exponent,
//! bits).

pub use crate::error::truncate_text;
pub use crate::poly::decimal::{parse_number, NumberError, MAX_DECIMAL_EXPONENT, MAX_DIGITS};
use crate::poly::{Poly, Q};

/// Deepest nesting of parentheses and powers (`^`) in an expression. Each level is a few
/// recursive calls: an unoptimised build of the parser takes about 8 KiB of stack per level,
/// so 64 levels fit four times over in the 2 MiB of a spawned thread (256 overflowed a 1 MiB
/// stack at opt-level 0, an abort instead of this limit's error).
pub const MAX_DEPTH: usize = 64;
/// Most terms an expression (or any sum, product or power inside it) may expand to.
pub const MAX_TERMS: usize = 100_000;
/// Most term-by-term products one product or power may take (the work of expanding it).
pub const MAX_WORK: u128 = 1_000_000;
/// Highest exponent of one symbol in an expression.
pub const MAX_EXPONENT: u32 = 64;
/// Most bits (numerator plus denominator) of a coefficient in an expression: about 6,000
/// decimal digits, far beyond the range of an `f64`.
pub const MAX_BITS: u64 = 20_000;
/// A parse error at a byte offset of the expression text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// Byte offset into the expression text.
    pub offset: usize,
    /// What is wrong.
    pub message: String,
    /// What to change.
    pub hint: Option<String>,
}

impl ParseError {
    fn new(offset: usize, message: impl Into<String>) -> Self {
        ParseError {
            offset,
            message: message.into(),
            hint: None,
        }
    }
    fn hint(mut self, h: impl Into<String>) -> Self {
        self.hint = Some(h.into());
        self
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(Q, bool), // value, has "deg" suffix
    Ident(String),
    Op(char),
    LParen,
    RParen,
}

fn lex(s: &str) -> Result<Vec<(usize, Tok)>, ParseError> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let ch = b[i];
        if ch.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        if ch.is_ascii_digit() || (ch == b'.' && i + 1 < b.len() && b[i + 1].is_ascii_digit()) {
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let mut j = i + 1;
                if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
                    j += 1;
                }
                if j < b.len() && b[j].is_ascii_digit() {
                    while j < b.len() && b[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let text = &s[start..i];
            let q = parse_number(text).map_err(|e| {
                let err = ParseError::new(start, e.message(text));
                match e {
                    NumberError::Malformed => err,
                    _ => err.hint(
                        "give the value in SI units with a reasonable precision, e.g. `0.4318` \
                         or `1.5e-3`",
                    ),
                }
            })?;
            let mut deg = false;
            if s[i..].starts_with("deg")
                && !s[i + 3..].starts_with(|c: char| c.is_alphanumeric() || c == '_')
            {
                deg = true;
                i += 3;
            } else if i < b.len() && (b[i].is_ascii_alphabetic() || b[i] == b'_') {
                return Err(
                    ParseError::new(i, "a number is directly followed by a name")
                        .hint("write the product explicitly, e.g. `2*pi` instead of `2pi`"),
                );
            }
            out.push((start, Tok::Num(q, deg)));
            continue;
        }
        if ch.is_ascii_alphabetic() || ch == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((start, Tok::Ident(s[start..i].to_string())));
            continue;
        }
        let tok = match ch {
            b'+' | b'-' | b'/' | b'^' => Tok::Op(ch as char),
            b'*' => {
                if i + 1 < b.len() && b[i + 1] == b'*' {
                    i += 1;
                    Tok::Op('^')
                } else {
                    Tok::Op('*')
                }
            }
            b'(' => Tok::LParen,
            b')' => Tok::RParen,
            _ => {
                let c = s[i..].chars().next().unwrap_or('?');
                return Err(ParseError::new(i, format!("unexpected character `{c}`"))
                    .hint("expressions use numbers, names, + - * / ^ and parentheses"));
            }
        };
        i += 1;
        out.push((start, tok));
    }
    Ok(out)
}

struct Parser<'a> {
    toks: Vec<(usize, Tok)>,
    pos: usize,
    len: usize,
    /// Current nesting of parentheses and exponents.
    depth: usize,
    resolve: &'a mut dyn FnMut(&str) -> Option<Poly>,
}

/// The size of a polynomial as the budget sees it.
#[derive(Clone, Copy)]
struct Size {
    terms: usize,
    /// Highest exponent of any one variable.
    exp: u32,
    /// Most bits of a coefficient.
    bits: u64,
}

/// The highest exponent of any one variable in a product of `a` and `b`.
fn product_exponent(a: &Poly, b: &Poly) -> u64 {
    let highest = |p: &Poly| {
        let mut m: std::collections::BTreeMap<crate::poly::Var, u32> = Default::default();
        for (mono, _) in p.terms() {
            for (v, e) in mono.factors() {
                let x = m.entry(v).or_default();
                *x = (*x).max(e);
            }
        }
        m
    };
    let (ha, hb) = (highest(a), highest(b));
    ha.iter()
        .map(|(v, e)| u64::from(*e) + u64::from(hb.get(v).copied().unwrap_or(0)))
        .chain(hb.values().map(|e| u64::from(*e)))
        .max()
        .unwrap_or(0)
}

fn size(p: &Poly) -> Size {
    let mut s = Size {
        terms: p.len(),
        exp: 0,
        bits: 0,
    };
    for (m, c) in p.terms() {
        for (_, e) in m.factors() {
            s.exp = s.exp.max(e);
        }
        s.bits = s.bits.max(c.bits());
    }
    s
}

/// C(n + k − 1, k), the number of monomials of degree k in n variables (`u128::MAX` when
/// it does not fit).
fn multinomial_count(n: usize, k: u64) -> u128 {
    if n <= 1 || k == 0 {
        return 1;
    }
    // C(n−1+i, i) = C(n−2+i, i−1) · (n−1+i)/i, exact at every step.
    let mut c: u128 = 1;
    for i in 1..=u128::from(k) {
        match c.checked_mul(n as u128 - 1 + i) {
            Some(x) => c = x / i,
            None => return u128::MAX,
        }
    }
    c
}

/// The term-by-term products [`Poly::pow`] takes for the k-th power of an n-term sum
/// (binary powering), each partial power estimated by its multinomial count.
fn power_work(n: usize, k: u64) -> u128 {
    let t = |j: u64| multinomial_count(n, j);
    let (mut work, mut acc, mut base, mut e) = (0u128, 0u64, 1u64, k);
    while e > 0 {
        if e & 1 == 1 {
            if acc > 0 {
                work = work.saturating_add(t(acc).saturating_mul(t(base)));
            }
            acc += base;
        }
        e >>= 1;
        if e > 0 {
            work = work.saturating_add(t(base).saturating_mul(t(base)));
            base *= 2;
        }
    }
    work
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.1)
    }
    fn offset(&self) -> usize {
        self.toks.get(self.pos).map(|t| t.0).unwrap_or(self.len)
    }

    /// Checks an operation against the budget before it is computed: `terms` is (a bound
    /// on) the number of terms of its result, `work` the term-by-term products it takes.
    fn budget(
        &self,
        at: usize,
        what: &str,
        terms: u128,
        work: u128,
        exp: u64,
        bits: u64,
    ) -> Result<(), ParseError> {
        let count = |n: u128| {
            if n == u128::MAX {
                "more than 10^38".to_string()
            } else {
                format!("{n}")
            }
        };
        let hint = "a robot description needs short expressions: declare a parameter for the \
                    repeated part (`name: ~`) instead of expanding it";
        if terms > MAX_TERMS as u128 {
            return Err(ParseError::new(
                at,
                format!(
                    "{what} would expand to {} terms, more than the budget of {MAX_TERMS} terms",
                    count(terms)
                ),
            )
            .hint(hint));
        }
        if work > MAX_WORK {
            return Err(ParseError::new(
                at,
                format!(
                    "{what} would expand to {} terms, but computing them takes {} products of \
                     terms, more than the budget of {MAX_WORK}",
                    count(terms),
                    count(work)
                ),
            )
            .hint(hint));
        }
        if exp > u64::from(MAX_EXPONENT) {
            return Err(ParseError::new(
                at,
                format!(
                    "{what} would raise a symbol to the power {exp}, more than the {MAX_EXPONENT} \
                     accepted"
                ),
            )
            .hint("use a lower power"));
        }
        if bits > MAX_BITS {
            return Err(ParseError::new(
                at,
                format!(
                    "{what} would give a number of about {} decimal digits, more than the \
                     budget of {} digits",
                    bits * 3 / 10,
                    MAX_BITS * 3 / 10
                ),
            )
            .hint(
                "give the value in SI units; its magnitude must be within the range of a \
                   64-bit float (about 1e-308 to 1e308)",
            ));
        }
        Ok(())
    }

    /// A sum of terms. The summands are added pairwise (a binary counter of partial sums), so
    /// that a sum of N terms costs O(N log N), not O(N²) as adding each to the growing total
    /// would.
    fn expr(&mut self) -> Result<Poly, ParseError> {
        let first = self.term()?;
        let mut total = first.len();
        // Partial sums with the number of summands in each (powers of two, decreasing).
        let mut stack: Vec<(Poly, usize)> = vec![(first, 1)];
        while let Some(Tok::Op(op @ ('+' | '-'))) = self.peek().cloned() {
            let at = self.offset();
            self.pos += 1;
            let rhs = self.term()?;
            total += rhs.len();
            self.budget(at, "this sum", total as u128, 0, 0, 0)?;
            let mut item = (if op == '+' { rhs } else { -rhs }, 1);
            while stack.last().is_some_and(|top| top.1 == item.1) {
                let (top, k) = stack.pop().unwrap_or_default();
                item = (self.add(at, &top, &item.0)?, k + item.1);
            }
            stack.push(item);
        }
        let mut acc = Poly::zero();
        while let Some((p, _)) = stack.pop() {
            acc = if acc.is_zero() {
                p
            } else {
                let at = self.offset();
                self.add(at, &p, &acc)?
            };
        }
        Ok(acc)
    }

    /// `a + b`, whose coefficients must stay within [`MAX_BITS`]: the summands' are, so the
    /// addition is cheap (a/b + c/d has at most the bits of both, plus a carry), and the check
    /// of the result comes after it.
    fn add(&self, at: usize, a: &Poly, b: &Poly) -> Result<Poly, ParseError> {
        let v = a + b;
        let s = size(&v);
        self.budget(at, "this sum", 0, 0, 0, s.bits)?;
        Ok(v)
    }

    fn term(&mut self) -> Result<Poly, ParseError> {
        let mut acc = self.unary()?;
        loop {
            match self.peek().cloned() {
                Some(Tok::Op('*')) => {
                    let at = self.offset();
                    self.pos += 1;
                    let rhs = self.unary()?;
                    let (a, b) = (size(&acc), size(&rhs));
                    let what = format!("this product (of {} by {} terms)", a.terms, b.terms);
                    let pairs = a.terms as u128 * b.terms as u128;
                    self.budget(
                        at,
                        &what,
                        0,
                        pairs,
                        product_exponent(&acc, &rhs),
                        a.bits + b.bits,
                    )?;
                    acc = &acc * &rhs;
                    // The result has at most `pairs` terms, usually far fewer.
                    self.budget(at, &what, acc.len() as u128, 0, 0, 0)?;
                }
                Some(Tok::Op('/')) => {
                    self.pos += 1;
                    let at = self.offset();
                    let rhs = self.unary()?;
                    let q = rhs.as_constant().ok_or_else(|| {
                        ParseError::new(at, "division by an expression that is not a number").hint(
                            "only division by constants is supported; multiply through instead",
                        )
                    })?;
                    let inv = q
                        .recip()
                        .ok_or_else(|| ParseError::new(at, "division by zero"))?;
                    let a = size(&acc);
                    self.budget(
                        at,
                        "this quotient",
                        a.terms as u128,
                        0,
                        u64::from(a.exp),
                        a.bits + inv.bits(),
                    )?;
                    acc = acc.scale(&inv);
                }
                Some(Tok::Ident(_)) | Some(Tok::Num(..)) | Some(Tok::LParen) => {
                    return Err(ParseError::new(
                        self.offset(),
                        "missing operator between two operands",
                    )
                    .hint("write products with `*`, e.g. `m2*l2`"));
                }
                _ => return Ok(acc),
            }
        }
    }

    /// Signs in front of a power, read in a loop (any number of them).
    fn unary(&mut self) -> Result<Poly, ParseError> {
        let mut negate = false;
        while let Some(Tok::Op(op @ ('-' | '+'))) = self.peek() {
            negate ^= *op == '-';
            self.pos += 1;
        }
        let v = self.power()?;
        Ok(if negate { -v } else { v })
    }

    /// One more level of parentheses or `^`, limited to [`MAX_DEPTH`].
    fn enter(&mut self, at: usize) -> Result<(), ParseError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ParseError::new(
                at,
                format!(
                    "expression nested too deeply (more than {MAX_DEPTH} levels of parentheses \
                     and powers)"
                ),
            )
            .hint("simplify the expression, or declare parameters for its parts"));
        }
        Ok(())
    }

    fn power(&mut self) -> Result<Poly, ParseError> {
        let base = self.atom()?;
        if let Some(Tok::Op('^')) = self.peek() {
            self.pos += 1;
            let at = self.offset();
            self.enter(at)?;
            let e = self.unary()?;
            self.depth -= 1;
            let q = e
                .as_constant()
                .filter(|q| q.is_integer())
                .and_then(|q| q.to_i64())
                .ok_or_else(|| {
                    ParseError::new(at, "exponent is not an integer constant")
                        .hint("use a whole number such as `^2`")
                })?;
            if let Some(c) = base.as_constant() {
                // A number: ±1 and 0 to any power are trivial; otherwise the size grows with
                // every factor, which the budget bounds.
                if c.is_zero() && q < 0 {
                    return Err(ParseError::new(at, "zero to a negative power"));
                }
                if c.is_zero() || c.abs().is_one() {
                    let odd = q % 2 != 0;
                    return Ok(Poly::constant(if q == 0 {
                        Q::ONE
                    } else if odd || c.is_zero() {
                        c
                    } else {
                        Q::ONE
                    }));
                }
                let bits = c.bits().saturating_mul(q.unsigned_abs());
                self.budget(at, &format!("this power (`^{q}`)"), 1, 0, 0, bits)?;
                let v = c
                    .pow(q as i32)
                    .ok_or_else(|| ParseError::new(at, "zero to a negative power"))?;
                return Ok(Poly::constant(v));
            }
            if q < 0 {
                return Err(ParseError::new(
                    at,
                    "negative power of an expression that is not a number",
                )
                .hint("expressions must be polynomials in the symbols"));
            }
            if q > i64::from(MAX_EXPONENT) {
                return Err(ParseError::new(
                    at,
                    format!("exponent is too large (at most {MAX_EXPONENT})"),
                ));
            }
            let b = size(&base);
            let k = q as u64;
            self.budget(
                at,
                &format!("this power (`^{q}` of {} terms)", b.terms),
                multinomial_count(b.terms, k),
                power_work(b.terms, k),
                u64::from(b.exp) * k,
                b.bits.saturating_mul(k),
            )?;
            return Ok(base.pow(q as u32));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Poly, ParseError> {
        let at = self.offset();
        match self.toks.get(self.pos).map(|t| t.1.clone()) {
            Some(Tok::Num(q, deg)) => {
                self.pos += 1;
                let v = Poly::constant(q);
                if deg {
                    let pi = (self.resolve)("pi").ok_or_else(|| {
                        ParseError::new(at, "angles in degrees are not allowed here")
                    })?;
                    Ok(&v * &pi.scale(&Q::frac(1, 180)))
                } else {
                    Ok(v)
                }
            }
            Some(Tok::Ident(name)) => {
                self.pos += 1;
                if let Some(Tok::LParen) = self.peek() {
                    // sgn(qdK) names the model variable sgn(q̇_K).
                    if name == "sgn" {
                        if let (Some(Tok::Ident(arg)), Some(Tok::RParen)) = (
                            self.toks.get(self.pos + 1).map(|t| &t.1),
                            self.toks.get(self.pos + 2).map(|t| &t.1),
                        ) {
                            let full = format!("sgn({arg})");
                            self.pos += 3;
                            return (self.resolve)(&full).ok_or_else(|| {
                                ParseError::new(at, format!("unknown symbol `{full}`"))
                            });
                        }
                    }
                    return Err(ParseError::new(
                        at,
                        format!("function `{name}(…)` is not supported"),
                    )
                    .hint("expressions are polynomials: numbers, symbols, + - * / ^"));
                }
                (self.resolve)(&name)
                    .ok_or_else(|| ParseError::new(at, format!("unknown symbol `{name}`")))
            }
            Some(Tok::LParen) => {
                self.pos += 1;
                self.enter(at)?;
                let v = self.expr()?;
                self.depth -= 1;
                match self.peek() {
                    Some(Tok::RParen) => {
                        self.pos += 1;
                        Ok(v)
                    }
                    _ => Err(ParseError::new(self.offset(), "missing `)`")
                        .hint(format!("the `(` at offset {at} is not closed"))),
                }
            }
            Some(Tok::RParen) => Err(ParseError::new(at, "unexpected `)`")),
            Some(Tok::Op(c)) => Err(ParseError::new(at, format!("unexpected `{c}`"))
                .hint("an operand (number or name) is missing")),
            None => Err(ParseError::new(at, "unexpected end of expression")
                .hint("an operand (number or name) is missing")),
        }
    }
}

/// Parses `text` into a polynomial, resolving identifiers with `resolve`.
///
/// # Errors
/// A [`ParseError`] at the offending byte offset: syntax errors, unknown symbols, division by
/// a non-constant, non-integer exponents.
pub fn parse(
    text: &str,
    resolve: &mut dyn FnMut(&str) -> Option<Poly>,
) -> Result<Poly, ParseError> {
    let toks = lex(text)?;
    if toks.is_empty() {
        return Err(ParseError::new(0, "empty expression").hint("write a number or an expression"));
    }
    let mut p = Parser {
        toks,
        pos: 0,
        len: text.len(),
        depth: 0,
        resolve,
    };
    let v = p.expr()?;
    if p.pos < p.toks.len() {
        let off = p.offset();
        let msg = match &p.toks[p.pos].1 {
            Tok::RParen => "unexpected `)`".to_string(),
            _ => "unexpected token".to_string(),
        };
        return Err(ParseError::new(off, msg));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::poly::Var;

    fn resolver(name: &str) -> Option<Poly> {
        match name {
            "x" => Some(Poly::var(Var::plain(0))),
            "y" => Some(Poly::var(Var::plain(1))),
            "pi" => Some(Poly::var(Var::plain(2))),
            _ => None,
        }
    }

    fn p(s: &str) -> Result<Poly, ParseError> {
        parse(s, &mut resolver)
    }

    #[test]
    fn arithmetic() {
        let x = Poly::var(Var::plain(0));
        let y = Poly::var(Var::plain(1));
        assert_eq!(
            p("(x + y)^2").unwrap(),
            &(&x * &x) + &(&(&Poly::int(2) * &x) * &y) + &(&y * &y)
        );
        assert_eq!(p("x/2 - 0.5*x").unwrap(), Poly::zero());
        assert_eq!(p("2^-1").unwrap(), Poly::constant(Q::frac(1, 2)));
        assert_eq!(p("x**2").unwrap(), p("x*x").unwrap());
        assert_eq!(p("-x^2").unwrap(), -p("x^2").unwrap());
        assert_eq!(p("90deg").unwrap(), p("pi/2").unwrap());
        assert_eq!(p("1e-3").unwrap(), Poly::constant(Q::frac(1, 1000)));
    }

    #[test]
    fn errors_have_offsets() {
        assert_eq!(p("x + z").unwrap_err().offset, 4);
        assert_eq!(p("x / y").unwrap_err().offset, 4);
        assert!(p("x +").is_err());
        assert!(p("(x").is_err());
        assert!(p("x)").is_err());
        assert!(p("2x").is_err());
        assert!(p("x y").is_err());
        assert!(p("x ^ 0.5").is_err());
        assert!(p("sin(x)").is_err());
        assert!(p("").is_err());
        assert!(p("1/0").is_err());
        assert!(p("x $ y").is_err());
    }

    /// Parses on a thread with a small stack, as a test thread of a debug build has at most:
    /// nesting that recursed once per level overflowed it (an abort, not a panic).
    fn p_small_stack(s: String) -> Result<Poly, ParseError> {
        std::thread::Builder::new()
            .stack_size(1 << 20)
            .spawn(move || p(&s))
            .expect("thread")
            .join()
            .expect("no panic")
    }

    // Issue 16: 7,000 nested parentheses, 100,000 unary minuses and 30,000 chained `^`
    // overflowed the stack.
    #[test]
    fn deep_nesting_is_limited_not_a_stack_overflow() {
        let deep = format!("{}x{}", "(".repeat(7000), ")".repeat(7000));
        let e = p_small_stack(deep).unwrap_err();
        assert!(e.message.contains("nested too deeply"), "{e:?}");
        assert!(e.message.contains(&MAX_DEPTH.to_string()), "{e:?}");
        assert_eq!(e.offset, MAX_DEPTH);
        // Exactly the limit is fine.
        let ok = format!("{}x{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
        assert_eq!(p_small_stack(ok).unwrap(), p("x").unwrap());

        // Unary signs are read in a loop: any number of them is fine.
        let minus = format!("{}x", "-".repeat(100_000));
        assert_eq!(p_small_stack(minus).unwrap(), p("x").unwrap());
        let minus = format!("{}x", "-".repeat(100_001));
        assert_eq!(p_small_stack(minus).unwrap(), p("-x").unwrap());
        assert_eq!(p("- + - 2").unwrap(), p("2").unwrap());
        assert_eq!(p("2^-+-1").unwrap(), p("2").unwrap());

        let chain = format!("x{}", "^1".repeat(30_000));
        let e = p_small_stack(chain).unwrap_err();
        assert!(e.message.contains("nested too deeply"), "{e:?}");
        let chain = format!("2{}", "^-1".repeat(30_000));
        assert!(p_small_stack(chain).is_err());
    }

    // Issue 16: `(a2+b1+b2+b3+1)^60` never finished (`^30`: 35 s, 803 MB).
    #[test]
    fn expansions_have_a_budget_checked_before_the_work() {
        let mut names = |n: &str| -> Option<Poly> {
            let i = ["a2", "b1", "b2", "b3", "x"].iter().position(|k| *k == n)?;
            Some(Poly::var(Var::plain(i as u32)))
        };
        let e = parse("(a2+b1+b2+b3+1)^60", &mut names).unwrap_err();
        assert!(e.message.contains("635376 terms"), "{e:?}");
        assert!(e.message.contains("budget of 100000"), "{e:?}");
        assert!(e.message.contains("`^60` of 5 terms"), "{e:?}");
        assert_eq!(e.offset, 16);
        // 46376 terms, within the term budget, but 15 million products of terms to get them.
        let e = parse("(a2+b1+b2+b3+1)^30", &mut names).unwrap_err();
        assert!(e.message.contains("46376 terms"), "{e:?}");
        assert!(e.message.contains("products of terms"), "{e:?}");
        assert_eq!(power_work(5, 19), 25 + 75 + 225 + 4900 + 245_025 + 169_575);
        // Within the budget: C(23, 4) = 8855 terms.
        assert_eq!(parse("(a2+b1+b2+b3+1)^19", &mut names).unwrap().len(), 8855);
        // A long sum is added pairwise: 50,000 distinct terms in well under a second.
        let long: Vec<String> = (0..50_000)
            .map(|i| format!("x^{}*a2^{}*b1^{}", i % 50, (i / 50) % 50, i / 2500))
            .collect();
        assert_eq!(parse(&long.join(" + "), &mut names).unwrap().len(), 50_000);
        let e = parse(&format!("{0} + {0} + {0}", long.join(" + ")), &mut names).unwrap_err();
        assert!(
            e.message.contains("this sum would expand to 100001 terms"),
            "{e:?}"
        );
        // Products of sums: the product of the term counts.
        let e = parse("(a2+b1+b2+b3+1)^10*(a2+b1+b2+b3+1)^10", &mut names).unwrap_err();
        assert!(
            e.message.contains("product (of 1001 by 1001 terms)"),
            "{e:?}"
        );
        // Powers of a symbol beyond 64, also through products (the monomial exponent
        // overflowed an assertion at 256).
        let e = parse("x^64*x^64*x^64*x^64", &mut names).unwrap_err();
        assert!(e.message.contains("power 128"), "{e:?}");
        assert!(parse("x^65", &mut names).is_err());
        assert!(parse("x^64", &mut names).is_ok());
        // Numbers: the coefficient size is bounded (these looped or grew without end).
        let e = p("2^-1000000000").unwrap_err();
        assert!(e.message.contains("decimal digits"), "{e:?}");
        assert!(p("(1e4000)^64").is_err());
        assert!(p("1e4000*".repeat(1000).trim_end_matches('*')).is_err());
        assert_eq!(p("1^1000000000").unwrap(), Poly::one());
        assert_eq!(p("(-1)^1000000001").unwrap(), Poly::int(-1));
        assert_eq!(p("0^1000000000").unwrap(), Poly::zero());
        assert!(p("0^-3").is_err());
        assert_eq!(p("10^-3").unwrap(), Poly::constant(Q::frac(1, 1000)));
        // A long sum of distinct fractions grows its denominator: past `EXACT_BITS` it is
        // carried by its residue and f64 value, in bounded time and size.
        let primes: Vec<u32> = (2..40000u32)
            .filter(|n| (2..*n).take_while(|d| d * d <= *n).all(|d| n % d != 0))
            .collect();
        let text: Vec<String> = primes.iter().map(|n| format!("1/{n}")).collect();
        let v = p(&text.join("+")).unwrap().as_constant().expect("a number");
        assert!(v.is_residue());
        let want: f64 = primes.iter().map(|&n| 1.0 / f64::from(n)).sum();
        assert!(
            (v.to_f64() - want).abs() < 1e-12,
            "{} vs {want}",
            v.to_f64()
        );
    }

    // Issue 16: decimals cost time quadratically in their digit count (10k digits: 6 s, a
    // 10 MB number: no end), and the error echoed the whole number.
    #[test]
    fn long_numbers_are_rejected_quickly_with_a_short_message() {
        let long = "7".repeat(10_000_000);
        let e = p(&long).unwrap_err();
        assert!(e.message.contains("10000000 significant digits"), "{e:?}");
        assert!(e.message.contains("more than the 1000 accepted"), "{e:?}");
        assert!(e.message.len() < 200, "{}", e.message.len());
        assert!(e.hint.is_some());
        let e = p(&format!("0.{}", "3".repeat(10_000))).unwrap_err();
        assert!(e.message.contains("10000 significant digits"), "{e:?}");
        // Leading zeros, and trailing zeros after the point, are not significant.
        let zeros = format!("{}1.5{}", "0".repeat(100_000), "0".repeat(100_000));
        assert_eq!(p(&zeros).unwrap(), Poly::constant(Q::frac(3, 2)));
        let small = format!("0.{}1", "0".repeat(3000));
        assert_eq!(
            p(&small).unwrap(),
            Poly::constant(Q::from_decimal_digits(false, "1", -3001))
        );
        assert!(p(&format!("0.{}1", "0".repeat(5000))).is_err());
        assert!(p(&format!("1{}", "0".repeat(5000))).is_err());
        // 1000 digits is fine.
        let ok = "9".repeat(MAX_DIGITS);
        assert!(p(&ok).is_ok());
        assert!(p(&"9".repeat(MAX_DIGITS + 1)).is_err());
        assert!(p("1e4000").is_ok());
        assert!(p("1e-4000").is_ok());
        assert!(p("1e4001").is_err());
        assert!(p("1e99999999999999999999").is_err());
        assert!(p("1e-000000000000000000000003").is_ok());
        assert_eq!(parse_number("-1.5e-3"), Ok(Q::frac(-3, 2000)));
        assert_eq!(parse_number("000"), Ok(Q::ZERO));
        assert_eq!(parse_number("0.000e-99999"), Ok(Q::ZERO));
        assert_eq!(parse_number("1.e"), Err(NumberError::Malformed));
        assert_eq!(parse_number("."), Err(NumberError::Malformed));
    }

    #[test]
    fn truncation_keeps_both_ends() {
        assert_eq!(truncate_text("12345"), "12345");
        let t = truncate_text(&"1".repeat(10_000));
        assert!(t.ends_with("(10000 characters)"), "{t}");
        assert!(t.len() < 80);
    }
}
