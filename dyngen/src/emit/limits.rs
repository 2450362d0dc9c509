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
/// [`Error::Generation`] when a limit depends on a symbol without a value.
pub(super) fn limit_consts(
    robot: &Robot,
    ty: &TokenStream,
    lit: &dyn Fn(f64) -> TokenStream,
) -> Result<TokenStream> {
    let Some(rows) = limit_values(robot)? else {
        return Ok(quote!());
    };
    let constant = |x: &f64| match *x {
        x if x == f64::INFINITY => quote!(#ty::INFINITY),
        x if x == f64::NEG_INFINITY => quote!(#ty::NEG_INFINITY),
        x => lit(x),
    };
    let [lo, hi, vel, eff] = rows.map(|r| r.iter().map(constant).collect::<Vec<_>>());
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

/// The limits of each coordinate, `[Q_MIN, Q_MAX, QD_MAX, TAU_MAX]` (±∞ where a joint declares
/// none), or `None` when no joint declares a limit; every emitter writes these values.
///
/// # Errors
/// [`Error::Generation`] when a limit depends on a symbol without a value.
pub(crate) fn limit_values(robot: &Robot) -> Result<Option<[Vec<f64>; 4]>> {
    if !robot.links.iter().any(|l| l.limits.any()) {
        return Ok(None);
    }
    let values = robot.param_values(&[])?;
    let value = |p: &Option<crate::Poly>, i: usize| -> Result<Option<f64>> {
        let Some(p) = p else {
            return Ok(None);
        };
        let mut missing = false;
        let x = p.eval(&mut |v| {
            values.get(&v).copied().unwrap_or_else(|| {
                missing = true;
                f64::NAN
            })
        });
        if missing {
            return Err(Error::generation(format!(
                "a limit of joint {} depends on a symbol without a value (give it a value in \
                 {})",
                i + 1,
                robot.file
            )));
        }
        Ok(Some(x))
    };
    let mut rows: [Vec<f64>; 4] = Default::default();
    // Per coordinate: the leader's limits, narrowed by those of the joints that follow it
    // (q_f = k q_l + c within [lo_f, hi_f] and |k q̇_l| ≤ v_f). Effort stays the leader's: the
    // coordinate's force is the sum over the coupled joints, which the followers' own limits
    // do not bound.
    for (i, &link) in robot.coordinates().iter().enumerate() {
        let m = &robot.links[link].limits;
        let mut lo = value(&m.lower, i)?.unwrap_or(f64::NEG_INFINITY);
        let mut hi = value(&m.upper, i)?.unwrap_or(f64::INFINITY);
        let mut vel = value(&m.velocity, i)?.unwrap_or(f64::INFINITY);
        for c in robot.coupled.iter().filter(|c| c.leader == link) {
            let f = &robot.links[c.follower].limits;
            let (k, off) = (c.multiplier.to_f64(), c.offset.to_f64());
            // (±∞ − c)/k is the right infinity for either sign of k.
            let a = (value(&f.lower, i)?.unwrap_or(f64::NEG_INFINITY) - off) / k;
            let b = (value(&f.upper, i)?.unwrap_or(f64::INFINITY) - off) / k;
            lo = lo.max(a.min(b));
            hi = hi.min(a.max(b));
            if let Some(v) = value(&f.velocity, i)? {
                vel = vel.min(v / k.abs());
            }
        }
        rows[0].push(lo);
        rows[1].push(hi);
        rows[2].push(vel);
        rows[3].push(value(&m.effort, i)?.unwrap_or(f64::INFINITY));
    }
    Ok(Some(rows))
}
