//! Joint limits as constants of the generated module (`Q_MIN`, `Q_MAX`, `QD_MAX`, `TAU_MAX`),
//! emitted only for a description that declares limits (URDF `<limit>`, YAML `limits:`); a
//! limit a joint does not declare is ±∞ (a `continuous` joint has no position limits).

use crate::error::{Error, Result};
use crate::robot::Robot;
use proc_macro2::TokenStream;
use quote::quote;

/// The four constant arrays, or nothing when no joint declares a limit.
///
/// # Errors
/// [`Error::Invalid`] when a limit depends on a symbol without a value.
pub(super) fn limit_consts(
    robot: &Robot,
    ty: &TokenStream,
    lit: &dyn Fn(f64) -> TokenStream,
) -> Result<TokenStream> {
    if !robot.links.iter().any(|l| l.limits.any()) {
        return Ok(quote!());
    }
    let values = robot.param_values(&[])?;
    let num = |p: &Option<crate::Poly>, default: TokenStream, i: usize| -> Result<TokenStream> {
        let Some(p) = p else {
            return Ok(default);
        };
        let mut missing = false;
        let x = p.eval(&mut |v| {
            values.get(&v).copied().unwrap_or_else(|| {
                missing = true;
                f64::NAN
            })
        });
        if missing {
            return Err(Error::Invalid(format!(
                "code generation: a limit of joint {} depends on a symbol without a value \
                 (give it a value in {})",
                i + 1,
                robot.file
            )));
        }
        Ok(lit(x))
    };
    let (inf, ninf) = (quote!(#ty::INFINITY), quote!(#ty::NEG_INFINITY));
    let mut rows: [Vec<TokenStream>; 4] = Default::default();
    // Per coordinate: a coupled joint's follower adds no entry (the leader's limits are the
    // coordinate's).
    for (i, &link) in robot.coordinates().iter().enumerate() {
        let m = &robot.links[link].limits;
        rows[0].push(num(&m.lower, ninf.clone(), i)?);
        rows[1].push(num(&m.upper, inf.clone(), i)?);
        rows[2].push(num(&m.velocity, inf.clone(), i)?);
        rows[3].push(num(&m.effort, inf.clone(), i)?);
    }
    let [lo, hi, vel, eff] = rows;
    Ok(quote! {
        /// Lower joint position limits (rad or m; −∞ where none is declared).
        #[allow(clippy::possible_missing_comma, clippy::excessive_precision, clippy::unreadable_literal, clippy::approx_constant)]
        pub const Q_MIN: [#ty; N] = [#(#lo),*];
        /// Upper joint position limits (rad or m; +∞ where none is declared).
        #[allow(clippy::possible_missing_comma, clippy::excessive_precision, clippy::unreadable_literal, clippy::approx_constant)]
        pub const Q_MAX: [#ty; N] = [#(#hi),*];
        /// Joint velocity limits, |q̇_i| ≤ QD_MAX[i] (+∞ where none is declared).
        #[allow(clippy::possible_missing_comma, clippy::excessive_precision, clippy::unreadable_literal, clippy::approx_constant)]
        pub const QD_MAX: [#ty; N] = [#(#vel),*];
        /// Joint effort limits, |τ_i| ≤ TAU_MAX[i] (+∞ where none is declared).
        #[allow(clippy::possible_missing_comma, clippy::excessive_precision, clippy::unreadable_literal, clippy::approx_constant)]
        pub const TAU_MAX: [#ty; N] = [#(#eff),*];
    })
}
