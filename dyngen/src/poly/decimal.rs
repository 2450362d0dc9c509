//! Exact decimal numbers from text (`0.4318`, `-12`, `1.5e-3`), for the expression parser
//! and the description readers.

use super::Q;
use crate::error::truncate_text;

/// Most significant digits of a number.
pub const MAX_DIGITS: usize = 1000;
/// Largest decimal exponent of a number (`1e4000`), counting the position of its digits.
pub const MAX_DECIMAL_EXPONENT: i64 = 4000;

/// Why a decimal number was not accepted (see [`parse_number`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NumberError {
    /// Not a decimal number.
    Malformed,
    /// More significant digits than [`MAX_DIGITS`] (the count).
    TooManyDigits(usize),
    /// Magnitude beyond `10^±MAX_DECIMAL_EXPONENT`.
    ExponentOutOfRange,
}

impl NumberError {
    /// A message naming the number (truncated).
    pub fn message(&self, text: &str) -> String {
        let t = truncate_text(text.trim());
        match self {
            NumberError::Malformed => format!("malformed number `{t}`"),
            NumberError::TooManyDigits(n) => format!(
                "the number `{t}` has {n} significant digits, more than the {MAX_DIGITS} accepted"
            ),
            NumberError::ExponentOutOfRange => format!(
                "the number `{t}` is out of range (its magnitude must be between \
                 1e-{MAX_DECIMAL_EXPONENT} and 1e{MAX_DECIMAL_EXPONENT})"
            ),
        }
    }
}

/// Parses an exact decimal such as `0.4318`, `-12`, `1.5e-3`, `.5`, in time linear in the
/// text: at most [`MAX_DIGITS`] significant digits (leading zeros, and trailing zeros after
/// the point, do not count) and a magnitude within `10^±MAX_DECIMAL_EXPONENT`.
///
/// # Errors
/// A [`NumberError`] saying why the text is not accepted.
pub fn parse_number(s: &str) -> Result<Q, NumberError> {
    let s = s.trim();
    let (mant, exp) = match s.find(['e', 'E']) {
        Some(i) => {
            let e = &s[i + 1..];
            let digits = e.strip_prefix(['+', '-']).unwrap_or(e);
            if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
                return Err(NumberError::Malformed);
            }
            // An exponent with many digits is out of range whatever it says (unless zero).
            let value = digits.trim_start_matches('0');
            let v: i64 = if value.len() > 12 {
                return Err(NumberError::ExponentOutOfRange);
            } else if value.is_empty() {
                0
            } else {
                value.parse().map_err(|_| NumberError::Malformed)?
            };
            (&s[..i], if e.starts_with('-') { -v } else { v })
        }
        None => (s, 0),
    };
    let (neg, mant) = match mant.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mant.strip_prefix('+').unwrap_or(mant)),
    };
    let (ip, fp) = match mant.find('.') {
        Some(i) => (&mant[..i], &mant[i + 1..]),
        None => (mant, ""),
    };
    if ip.is_empty() && fp.is_empty() {
        return Err(NumberError::Malformed);
    }
    if !ip.bytes().all(|b| b.is_ascii_digit()) || !fp.bytes().all(|b| b.is_ascii_digit()) {
        return Err(NumberError::Malformed);
    }
    // The digits without leading zeros, and without trailing zeros of the fraction.
    let fp = fp.trim_end_matches('0');
    let ip_t = ip.trim_start_matches('0');
    let (digits, lead): (String, usize) = if ip_t.is_empty() {
        let f = fp.trim_start_matches('0');
        (f.to_string(), 0)
    } else {
        (format!("{ip_t}{fp}"), ip_t.len())
    };
    if digits.is_empty() {
        return Ok(Q::ZERO);
    }
    if digits.len() > MAX_DIGITS {
        return Err(NumberError::TooManyDigits(digits.len()));
    }
    // The decimal exponent of the leading digit: 1 for `12.5`, −3 for `0.00125`.
    let leading = if lead > 0 {
        lead as i64 - 1 + exp
    } else {
        exp - (fp.len() - digits.len()) as i64 - 1
    };
    if leading.abs() > MAX_DECIMAL_EXPONENT {
        return Err(NumberError::ExponentOutOfRange);
    }
    let scale = leading + 1 - digits.len() as i64;
    Ok(Q::from_decimal_digits(neg, &digits, scale))
}
