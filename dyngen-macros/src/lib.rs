//! Proc-macro face of dyngen: `dynamics!("robots/x.yaml")` expands to the generated module
//! of the robot (see `dyngen::codegen`). The path is resolved against the calling crate's
//! `CARGO_MANIFEST_DIR`; settings follow the path: `module = NAME`, `scalar = f64|f32`,
//! `math = std|libm`, `runtime = true|false`, `fma = true|false`, `gravity = "[gx, gy, gz]"`
//! and, for URDF, `tip = "LINK"`, `root = "LINK"`, `lock = "JOINT=VALUE, …"`. Every problem is
//! a compile error on the string literal that carries the description's file:line:col.
//!
//! ```
//! dyngen_macros::dynamics!("../robots/puma560.yaml");
//! let q = [0.0, -0.5, 0.3, 0.0, 0.2, 0.0];
//! let (dq, dqd) = puma560::inverse_dynamics_derivatives(&q, &[0.0; 6], &[0.0; 6]);
//! // At rest with q̈ = 0, ∂τ/∂q is the gravity stiffness ∂g/∂q, and ∂τ/∂q̇ = 2C + F_v is the
//! // viscous friction (C vanishes with q̇).
//! let dg = puma560::gravity_jacobian(&q);
//! let fv = puma560::friction(&[1.0; 6]); // F_v + F_s at q̇ = 1; sgn(0) = 0 at rest
//! let fs = puma560::friction(&[1e-300; 6]); // F_s alone
//! for i in 0..6 {
//!     for j in 0..6 {
//!         assert!((dq[i][j] - dg[i][j]).abs() <= 1e-9 * (1.0 + dg[i][j].abs()));
//!         let viscous = if i == j { fv[i] - fs[i] } else { 0.0 };
//!         assert!((dqd[i][j] - viscous).abs() <= 1e-9 * (1.0 + viscous.abs()));
//!     }
//! }
//! ```
//!
//! The expansion never panics by design; should a bug make it panic anyway, the panic is
//! caught here, at the macro boundary, and becomes a `compile_error!` naming the description
//! (instead of rustc's "proc macro panicked" with no context).

#![warn(missing_docs)]

use proc_macro::{TokenStream, TokenTree};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `dynamics!("robots/puma560.yaml")` → `pub mod puma560 { … }`.
#[proc_macro]
pub fn dynamics(input: TokenStream) -> TokenStream {
    let dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".to_string());
    // The first token is the description's path, as written (a string literal).
    let file = input
        .clone()
        .into_iter()
        .next()
        .map_or_else(|| "?".to_string(), |t| t.to_string());
    let expanded = catch_unwind(AssertUnwindSafe(|| {
        TokenStream::from(dyngen::codegen::expand(input.into(), &dir))
    }));
    match expanded {
        Ok(tokens) => tokens,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".to_string());
            let message = format!(
                "dynamics!({file}): internal error in dyngen while expanding the description: \
                 {what}; this is a bug in dyngen: please report it with the description"
            );
            compile_error(&message)
        }
    }
}

/// `::core::compile_error!("message");`
fn compile_error(message: &str) -> TokenStream {
    let lit = TokenTree::Literal(proc_macro::Literal::string(message));
    let mut out: TokenStream = "::core::compile_error!".parse().unwrap_or_default();
    out.extend([TokenTree::Group(proc_macro::Group::new(
        proc_macro::Delimiter::Parenthesis,
        lit.into(),
    ))]);
    out.extend("; ".parse::<TokenStream>().unwrap_or_default());
    out
}
