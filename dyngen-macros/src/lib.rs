//! Proc-macro face of dyngen: `dynamics!("robots/x.yaml")` expands to the generated module
//! of the robot (see `dyngen::codegen`). The path is resolved against the calling crate's
//! `CARGO_MANIFEST_DIR`; settings follow the path: `module = NAME`, `scalar = f64|f32`,
//! `math = std|libm`. Every problem is a compile error on the string literal that carries the
//! description's file:line:col.
//!
//! The expansion never panics by design; should a bug make it panic anyway, the panic is
//! caught here, at the macro boundary, and becomes a `compile_error!` naming the description
//! (instead of rustc's "proc macro panicked" with no context).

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
        TokenStream::from(dyngen::codegen::expand::expand(input.into(), &dir))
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
