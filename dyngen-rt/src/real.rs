//! [`Real`]: the number type of modules generated with `scalar = generic`.
//!
//! Such a module writes every function once, generic over `T: Real`, so that the same
//! straight-line code runs on `f64` and `f32`, on dual numbers (forward-mode automatic
//! differentiation), on SIMD lanes (with the feature `wide`: `wide::f64x4`, `wide::f32x8`,
//! four or eight states per call) or on interval types, as Pinocchio does with its `Scalar`
//! template. Generated code uses `+ − × ÷` and unary `−` of the operator traits, and the
//! four methods below; nothing else (no comparisons: the sign of q̇ in Coulomb friction is
//! [`Real::sgn`]).
//!
//! ```
//! use dyngen_rt::Real;
//! /// A forward-mode dual number a + b·ε (ε² = 0): the derivative rides along.
//! #[derive(Clone, Copy, Debug, PartialEq)]
//! struct Dual(f64, f64);
//! impl core::ops::Add for Dual { type Output = Dual; fn add(self, o: Dual) -> Dual { Dual(self.0 + o.0, self.1 + o.1) } }
//! impl core::ops::Sub for Dual { type Output = Dual; fn sub(self, o: Dual) -> Dual { Dual(self.0 - o.0, self.1 - o.1) } }
//! impl core::ops::Mul for Dual { type Output = Dual; fn mul(self, o: Dual) -> Dual { Dual(self.0 * o.0, self.0 * o.1 + self.1 * o.0) } }
//! impl core::ops::Div for Dual { type Output = Dual; fn div(self, o: Dual) -> Dual { Dual(self.0 / o.0, (self.1 * o.0 - self.0 * o.1) / (o.0 * o.0)) } }
//! impl core::ops::Neg for Dual { type Output = Dual; fn neg(self) -> Dual { Dual(-self.0, -self.1) } }
//! impl Real for Dual {
//!     fn from_f64(x: f64) -> Dual { Dual(x, 0.0) }
//!     fn sin_cos(self) -> (Dual, Dual) {
//!         let (s, c) = self.0.sin_cos();
//!         (Dual(s, c * self.1), Dual(c, -s * self.1))
//!     }
//!     fn sqrt(self) -> Dual { let r = self.0.sqrt(); Dual(r, self.1 / (2.0 * r)) }
//!     fn sgn(self) -> Dual { Dual(self.0.sgn(), 0.0) }
//! }
//! // d/dx (x sin x) at x = 1:
//! let x = Dual(1.0, 1.0);
//! let y = x * x.sin_cos().0;
//! assert!((y.1 - (1f64.sin() + 1f64.cos())).abs() < 1e-15);
//! ```

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real-number type for generated code (`scalar = generic`): arithmetic from the operator
/// traits, constants from `f64`, `sin_cos`, `sqrt` and the sign function.
///
/// The implementations for `f64` and `f32` take sin/cos and sqrt from `libm` (the crate is
/// `no_std`), as a module generated with `math = libm` does, so that a generic module run on
/// `f64` gives the same bits as that module.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The constant `x` (every literal of the generated code).
    fn from_f64(x: f64) -> Self;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// √x.
    fn sqrt(self) -> Self;
    /// The sign of x: 1 for x > 0, −1 for x < 0, and 0 otherwise (Coulomb friction
    /// F_s sgn(q̇)). Types that carry derivatives give it derivative zero.
    fn sgn(self) -> Self;
}

/// `Real` for a primitive float, with sin/cos and sqrt from libm.
macro_rules! float_real {
    ($t:ty, $sincos:path, $sqrt:path) => {
        impl Real for $t {
            /// Rounds to the nearest value of the type.
            #[inline(always)]
            #[allow(clippy::unnecessary_cast)]
            fn from_f64(x: f64) -> $t {
                x as $t
            }
            #[inline(always)]
            fn sin_cos(self) -> ($t, $t) {
                $sincos(self)
            }
            #[inline(always)]
            fn sqrt(self) -> $t {
                $sqrt(self)
            }
            #[inline(always)]
            fn sgn(self) -> $t {
                if self > 0.0 {
                    1.0
                } else if self < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
        }
    };
}

float_real!(f64, libm::sincos, libm::sqrt);
float_real!(f32, libm::sincosf, libm::sqrtf);

/// `Real` for a `wide` SIMD type of lane type `$lane`: every operation lane by lane.
#[cfg(feature = "wide")]
macro_rules! simd_real {
    ($t:ty, $lane:ty, $doc:literal) => {
        #[doc = $doc]
        impl Real for $t {
            /// Rounds to the nearest lane value, in every lane.
            #[inline(always)]
            #[allow(clippy::unnecessary_cast)]
            fn from_f64(x: f64) -> $t {
                <$t>::splat(x as $lane)
            }
            #[inline(always)]
            fn sin_cos(self) -> ($t, $t) {
                <$t>::sin_cos(self)
            }
            #[inline(always)]
            fn sqrt(self) -> $t {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn sgn(self) -> $t {
                use wide::{CmpGt, CmpLt};
                let (zero, one) = (<$t>::ZERO, <$t>::ONE);
                self.cmp_gt(zero).blend(one, zero) - self.cmp_lt(zero).blend(one, zero)
            }
        }
    };
}

#[cfg(feature = "wide")]
simd_real!(
    wide::f64x4,
    f64,
    "Four `f64` lanes: one call of a generic function evaluates four states."
);
#[cfg(feature = "wide")]
simd_real!(
    wide::f32x8,
    f32,
    "Eight `f32` lanes: one call of a generic function evaluates eight states."
);

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn sgn_is_zero_at_zero_and_the_sign_elsewhere() {
        for (x, s) in [(2.5, 1.0), (-1e-30, -1.0), (0.0, 0.0), (-0.0, 0.0)] {
            assert_eq!(Real::sgn(x), s, "f64 {x}");
            assert_eq!(Real::sgn(x as f32), s as f32, "f32 {x}");
        }
        assert!(Real::sgn(f64::NAN) == 0.0);
    }

    #[cfg(feature = "wide")]
    #[test]
    fn simd_lanes_are_the_scalar_functions() {
        let xs = [0.3, -2.0, 0.0, 7.5];
        let v = wide::f64x4::from(xs);
        let (s, c) = Real::sin_cos(v);
        let (sg, r) = (Real::sgn(v), Real::sqrt(v * v));
        for k in 0..4 {
            let (sk, ck) = libm::sincos(xs[k]);
            assert!((s.to_array()[k] - sk).abs() <= 1e-15 && (c.to_array()[k] - ck).abs() <= 1e-15);
            assert_eq!(sg.to_array()[k], Real::sgn(xs[k]));
            assert!((r.to_array()[k] - xs[k].abs()).abs() <= 1e-15);
        }
        let v8 = wide::f32x8::from([0.3, -2.0, 0.0, 7.5, -0.0, 1.0, -1.0, 3.0]);
        assert_eq!(
            Real::sgn(v8).to_array(),
            [1.0, -1.0, 0.0, 1.0, 0.0, 1.0, -1.0, 1.0]
        );
    }
}
