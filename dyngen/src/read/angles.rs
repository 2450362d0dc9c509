//! Constant angles made exact: multiples of π/2 snapped, other numeric angles an exact
//! rational point of the unit circle, symbolic ones a (cos, sin) pair; and the exact
//! orthonormality conditions of a rotation.

use crate::poly::{Poly, Var, Q};
use crate::spatial::Mat4;

/// The cosine and sine of a constant angle (see [`classify_angle`]).
pub(crate) enum AngleTrig {
    /// A multiple of π/2: cosine and sine in {0, ±1}.
    Exact(i64, i64),
    /// A numeric angle: an exact rational point of the unit circle.
    Rational(Q, Q),
    /// An angle over free symbols: its own (cos, sin) pair, keyed by the angle.
    Pair(Poly),
}

/// How far (in radians) the rational point of a numeric constant angle may lie from the
/// angle: far below the 1e-12 relative agreement promised with an f64 evaluation of the
/// file's own angles, and small enough that the point's denominators stay near 1e15.
pub(crate) const ANGLE_TOLERANCE: f64 = 1e-15;

/// A condition for the rotation part of a homogeneous transform: `value` (the quantity minus
/// `want`) must vanish.
pub(crate) struct RotationCondition {
    /// The quantity, e.g. `(R Rᵀ)_12`.
    pub what: String,
    /// What it must equal.
    pub want: Q,
    /// The quantity minus `want`.
    pub value: Poly,
}

/// Most terms an entry of a symbolic rotation may have for the exact check (the products
/// grow with the square).
pub(crate) const MAX_ROTATION_TERMS: usize = 200;

/// The conditions `R Rᵀ = I` and `det R = 1` of a transform's rotation part that are not
/// identically true, as polynomials in its symbols. Empty when they hold identically; a
/// single unchecked condition when the entries are too large to multiply out.
pub(crate) fn rotation_conditions(m: &Mat4) -> Vec<RotationCondition> {
    let r = |i: usize, j: usize| &m[i][j];
    let mut out = Vec::new();
    if (0..3).any(|i| (0..3).any(|j| r(i, j).len() > MAX_ROTATION_TERMS)) {
        out.push(RotationCondition {
            what: format!(
                "R Rᵀ = I (not checked: an entry has more than {MAX_ROTATION_TERMS} terms)"
            ),
            want: Q::ZERO,
            value: Poly::var(Var::plain(0)),
        });
        return out;
    }
    for i in 0..3 {
        for j in i..3 {
            let mut v = Poly::zero();
            for k in 0..3 {
                v += &(r(i, k) * r(j, k));
            }
            let want = if i == j { Q::ONE } else { Q::ZERO };
            v -= &Poly::constant(want.clone());
            if !v.is_zero() {
                out.push(RotationCondition {
                    what: format!("(R Rᵀ)_{}{}", i + 1, j + 1),
                    want,
                    value: v,
                });
            }
        }
    }
    let minor =
        |a: usize, b: usize, c: usize, d: usize| &(r(1, a) * r(2, b)) - &(r(1, c) * r(2, d));
    let det = &(&(r(0, 0) * &minor(1, 2, 2, 1)) - &(r(0, 1) * &minor(0, 2, 2, 0)))
        + &(r(0, 2) * &minor(0, 1, 1, 0));
    let v = &det - &Poly::one();
    if !v.is_zero() {
        out.push(RotationCondition {
            what: "det R".to_string(),
            want: Q::ONE,
            value: v,
        });
    }
    out
}

/// Classifies a constant angle: exact cos/sin in {0, ±1} for multiples of π/2 (decimals within
/// 1e-12 of one included), an exact rational point of the unit circle for any other numeric
/// angle (see [`rational_point`]), otherwise (an angle over free symbols) a pair keyed by the
/// angle itself.
pub(crate) fn classify_angle(v: &Poly, pi: Var) -> AngleTrig {
    let v = reduce_turns(v, pi);
    if let Some(m) = quarter_turns(&v, pi) {
        let m = m.rem_euclid(4);
        let (c, s) = [(1, 0), (0, 1), (-1, 0), (0, -1)][m as usize];
        return AngleTrig::Exact(c, s);
    }
    if v.vars().iter().all(|&x| x == pi) {
        let x = v.eval(&mut |_| std::f64::consts::PI);
        if x.is_finite() {
            let (c, s) = rational_point(x);
            return AngleTrig::Rational(c, s);
        }
    }
    AngleTrig::Pair(v)
}

/// `k π + r` with the exact multiple k of π reduced modulo the full turn (k in [0, 2)), so
/// that `1e19*pi` or `7200000000000000000090deg` stay exact.
pub(crate) fn reduce_turns(v: &Poly, pi: Var) -> Poly {
    if v.vars().iter().any(|&x| x != pi) || v.degree_in(pi) != 1 {
        return v.clone();
    }
    let (Some(k), Some(r)) = (v.coeff(pi, 1).as_constant(), v.coeff(pi, 0).as_constant()) else {
        return v.clone();
    };
    let two = Q::int(2);
    let k = &k - &(&(&k / &two).floor() * &two);
    &Poly::var(pi).scale(&k) + &Poly::constant(r)
}

/// If `v` is (within 1e-12, for decimals) an integer multiple m of π/2, returns m.
pub(crate) fn quarter_turns(v: &Poly, pi: Var) -> Option<i64> {
    if v.vars().iter().any(|&x| x != pi) || v.degree_in(pi) > 1 {
        return None;
    }
    let k = v.coeff(pi, 1).as_constant()?;
    let r = v.coeff(pi, 0).as_constant()?;
    if r.is_zero() {
        // Exact multiple of π: k·π = m·π/2 iff 2k is an integer.
        let two_k = &k * &Q::int(2);
        return if two_k.is_integer() {
            two_k.to_i64()
        } else {
            None
        };
    }
    let x = k.to_f64() * std::f64::consts::PI + r.to_f64();
    let m = (x / std::f64::consts::FRAC_PI_2).round();
    if (x - m * std::f64::consts::FRAC_PI_2).abs() < 1e-12 && m.abs() < 1e9 {
        Some(m as i64)
    } else {
        None
    }
}

/// A revolute offset that is a decimal within 1e-12 of a multiple of π/2 becomes that multiple
/// (exact multiples of π are reduced modulo the full turn).
pub(crate) fn snap_angle(v: &Poly, pi: Var) -> Poly {
    let v = reduce_turns(v, pi);
    match quarter_turns(&v, pi) {
        Some(m) => Poly::var(pi).scale(&Q::frac(m, 2)),
        None => v,
    }
}

/// Rational points whose denominator has more bits than this are kept by their residues (see
/// [`Q::residue`]); shorter ones (3/5, 4/5, 5/13…) stay exact fractions.
pub(crate) const EXACT_POINT_BITS: u64 = 32;

/// The exact rational point (c, s) of the unit circle, c² + s² = 1, nearest the angle `x`
/// within [`ANGLE_TOLERANCE`]: x = m π/2 + φ with |φ| ≤ π/4, t = p/q a continued-fraction
/// convergent of tan(φ/2), c = (q² − p²)/(q² + p²), s = 2pq/(q² + p²), turned by m quarter
/// turns exactly. A rotation built from such points is exactly orthonormal and folds into
/// plain numbers: a numeric angle adds no symbol to the model. Points with long
/// denominators are kept by their residues ([`Q::residue`]), which keep every identity and
/// zero test exact at the cost of small-rational arithmetic.
pub(crate) fn rational_point(x: f64) -> (Q, Q) {
    use dashu_int::ops::{Abs, BitTest, UnsignedAbs};
    use dashu_int::IBig;
    use dashu_ratio::RBig;
    use std::f64::consts::FRAC_PI_2;
    // Large angles: reduce through the accurately reduced sin and cos.
    let x = if x.abs() > 1e6 {
        x.sin().atan2(x.cos())
    } else {
        x
    };
    let m = (x / FRAC_PI_2).round();
    let phi = x - m * FRAC_PI_2;
    let t = RBig::try_from((phi / 2.0).tan()).unwrap_or(RBig::ZERO);
    let tol = RBig::try_from(ANGLE_TOLERANCE / 2.0).expect("finite");
    // Convergents h/k of the continued fraction of t, until |t − h/k| ≤ tol.
    let (mut h0, mut k0, mut h1, mut k1) = (IBig::ZERO, IBig::ONE, IBig::ONE, IBig::ZERO);
    let mut rest = t.clone();
    loop {
        let a = rest.floor();
        let (h2, k2) = (&a * &h1 + &h0, &a * &k1 + &k0);
        (h0, k0, h1, k1) = (h1, k1, h2, k2);
        let err = (&t - RBig::from_parts_signed(h1.clone(), k1.clone())).abs();
        let frac = &rest - RBig::from(a);
        if err <= tol || frac.is_zero() {
            break;
        }
        rest = RBig::ONE / frac;
    }
    let (p, q) = (h1, k1);
    let d = &q * &q + &p * &p;
    let c = Q::from_big(&q * &q - &p * &p, d.clone());
    let s = Q::from_big(IBig::from(2) * &p * &q, d.clone());
    // Long denominators would make the closed forms' coefficients thousands of bits long:
    // such points are kept by their residues (exact identities, f64 values).
    let (c, s) = if d.unsigned_abs().bit_len() as u64 > EXACT_POINT_BITS {
        (c.residue(), s.residue())
    } else {
        (c, s)
    };
    match (m as i64).rem_euclid(4) {
        0 => (c, s),
        1 => (-s, c),
        2 => (-c, -s),
        _ => (s, -c),
    }
}

/// Normalises the key of an angle pair so that θ and −θ share one pair: returns the key and
/// whether the sine must be negated.
pub(crate) fn normalise_angle_key(key: Poly) -> (Poly, bool) {
    match key.terms().last() {
        Some((_, c)) if c.is_negative() => (-key, true),
        _ => (key, false),
    }
}
