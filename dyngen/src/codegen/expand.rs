//! The expansion of `dynamics!("robots/x.yaml", setting = value, …)`, as a library function
//! on `proc_macro2` tokens so that the proc-macro crate is a one-line shim. Every problem
//! becomes a `compile_error!` on the string literal (or on the offending setting), never a
//! panic.

use super::driver::{generate, Source};
use crate::config::{Config, Face};
use crate::error::Error;
use proc_macro2::TokenStream;
use quote::quote;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitBool, LitStr, Token};

/// The parsed macro input.
struct Input {
    path: LitStr,
    settings: Vec<(Ident, Value)>,
}

enum Value {
    Ident(Ident),
    Str(LitStr),
    Bool(LitBool),
}

impl Value {
    fn text(&self) -> String {
        match self {
            Value::Ident(i) => i.to_string(),
            Value::Str(s) => s.value(),
            Value::Bool(b) => b.value.to_string(),
        }
    }
    fn span(&self) -> proc_macro2::Span {
        match self {
            Value::Ident(i) => i.span(),
            Value::Str(s) => s.span(),
            Value::Bool(b) => b.span,
        }
    }
}

impl Parse for Input {
    fn parse(input: ParseStream<'_>) -> syn::Result<Self> {
        let path: LitStr = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected the path of a robot description as a string literal, e.g. \
                 `dynamics!(\"robots/puma560.yaml\")`",
            )
        })?;
        let mut settings = Vec::new();
        while !input.is_empty() {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            let value = if input.peek(LitStr) {
                Value::Str(input.parse()?)
            } else if input.peek(LitBool) {
                Value::Bool(input.parse()?)
            } else {
                Value::Ident(input.parse()?)
            };
            settings.push((key, value));
        }
        Ok(Input { path, settings })
    }
}

/// The hidden, test-only setting `dynamics!("…", __dyngen_test_panic = "message")`, which
/// makes the expansion panic with `message` (see the proc-macro crate's compile-fail tests).
pub(crate) const TEST_PANIC_SETTING: &str = "__dyngen_test_panic";

/// Expands `dynamics!(…)`: `input` is the macro's argument tokens, `manifest_dir` the
/// calling crate's `CARGO_MANIFEST_DIR` against which the path is resolved. The expansion is
/// the generated module plus an `include_str!` of the description, so that Cargo rebuilds
/// when it changes; on any problem it is a `compile_error!` carrying the description's
/// file:line:col and a hint.
pub fn expand(input: TokenStream, manifest_dir: &str) -> TokenStream {
    match expand_inner(input, manifest_dir) {
        Ok(t) => t,
        Err(e) => e.into_compile_error(),
    }
}

fn expand_inner(input: TokenStream, manifest_dir: &str) -> syn::Result<TokenStream> {
    let input: Input = syn::parse2(input)?;
    let lit = &input.path;
    let rel = lit.value();
    let mut config = Config::new();
    config.face(Face::Macro).source(rel.clone());
    for (n, (key, value)) in input.settings.iter().enumerate() {
        if input.settings[..n].iter().any(|(k, _)| k == key) {
            return Err(syn::Error::new(
                key.span(),
                format!("setting `{key}` is given twice; keep only one"),
            ));
        }
        let (key_text, v) = (key.to_string(), value.text());
        // Hidden and for tests only: panics with the given message, so that the proc-macro
        // crate's test can show that a panic inside the expansion becomes a `compile_error!`
        // at the macro boundary (`catch_unwind` in `dyngen-macros`) rather than an internal
        // compiler error. Not a setting for users.
        if key_text == TEST_PANIC_SETTING {
            panic!("{v}");
        }
        config.setting(&key_text, &v).map_err(|e| match e.setting {
            None => syn::Error::new(key.span(), e.message),
            Some(_) => syn::Error::new(value.span(), e.message),
        })?;
    }
    // Every problem of the settings together, each on its own setting.
    if let Err(Error::Settings(list)) = config.validate() {
        let span_of = |key: &str| {
            input
                .settings
                .iter()
                .find(|(k, _)| k == key)
                .map_or(lit.span(), |(_, v)| v.span())
        };
        let all = list
            .into_iter()
            .map(|e| syn::Error::new(span_of(e.setting.map_or("", |s| s.key())), e.message))
            .reduce(|mut all, e| {
                all.combine(e);
                all
            });
        if let Some(all) = all {
            return Err(all);
        }
    }
    let full = std::path::Path::new(manifest_dir).join(&rel);
    let bytes = std::fs::read(&full).map_err(|e| {
        syn::Error::new(
            lit.span(),
            format!(
                "{rel}: cannot read the robot description ({e}); help: the path is relative \
                 to the crate's directory (CARGO_MANIFEST_DIR, where its Cargo.toml is): check \
                 the spelling, or start it with `../` for a file outside the crate"
            ),
        )
    })?;
    let text = crate::read::utf8_text(&rel, bytes)
        .map_err(|e| syn::Error::new(lit.span(), e.to_string()))?;
    let source = Source::Text {
        label: &rel,
        text: &text,
    };
    // (A proc macro cannot warn on stable Rust: the description's warnings are dropped.)
    let module = generate(source, &config, &mut |_| {})
        .map_err(|e| match e {
            Error::Input(_) | Error::Io { .. } => syn::Error::new(lit.span(), e.to_string()),
            e => syn::Error::new(lit.span(), format!("{rel}: {e}")),
        })?
        .module;
    let abs = full.to_string_lossy().into_owned();
    Ok(quote! {
        #module
        const _: &str = ::core::include_str!(#abs);
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> String {
        concat!(env!("CARGO_MANIFEST_DIR"), "/..").to_string()
    }

    #[test]
    fn problems_are_compile_errors() {
        let cases = [
            (quote!("robots/nope.yaml"), "cannot read"),
            (quote!(42), "string literal"),
            (
                quote!("robots/planar2.yaml", colour = red),
                "unknown setting `colour`",
            ),
            (
                quote!("robots/planar2.yaml", scalar = f16),
                "`scalar = f16`: expected `f64`, `f32` or `generic`",
            ),
            (
                quote!("robots/planar2.yaml", math = fast),
                "`math = fast`: expected `std`",
            ),
            (
                quote!("robots/planar2.yaml", scalar = generic, fma = true),
                "`fma = true` applies to `scalar = f64` and `f32`",
            ),
            (
                quote!("robots/planar2.yaml", scalar = generic, math = libm),
                "`math = libm` applies to `scalar = f64` and `f32`",
            ),
            (
                quote!("robots/planar2.yaml", fma = maybe),
                "`fma = maybe`: expected `true`",
            ),
            (
                quote!("robots/planar2.yaml", fma = true, math = libm),
                "`fma = true` needs the std sin/cos (not `math = libm`)",
            ),
            // A repeated setting was accepted silently (the last one won).
            (
                quote!("robots/planar2.yaml", module = a, module = b),
                "setting `module` is given twice",
            ),
        ];
        for (input, want) in cases {
            let out = expand(input, &dir()).to_string();
            assert!(out.contains("compile_error"), "{out}");
            assert!(out.contains(want), "{out}");
        }
    }

    #[test]
    fn the_hidden_test_setting_panics() {
        let r = std::panic::catch_unwind(|| {
            expand(
                quote!("robots/planar2.yaml", __dyngen_test_panic = "boom"),
                &dir(),
            )
        });
        let p = r.expect_err("panics");
        assert_eq!(p.downcast_ref::<String>().map(String::as_str), Some("boom"));
    }

    #[test]
    fn expands_a_urdf_with_a_tip() {
        let out = expand(quote!("robots/rx90.urdf", tip = "link6"), &dir()).to_string();
        assert!(out.contains("pub mod rx90"), "{out}");
        let out = expand(quote!("robots/rx90.urdf", tip = "nope"), &dir()).to_string();
        assert!(out.contains("compile_error"), "{out}");
        assert!(out.contains("tip link `nope`"), "{out}");
    }

    #[test]
    fn expands_a_urdf_with_root_lock_and_gravity() {
        // RX-90 with joint 5 locked: 5 joints, on the Moon.
        let out = expand(
            quote!(
                "robots/rx90.urdf",
                tip = "link6",
                lock = "joint5=0.5",
                gravity = "[0, 0, -1.62]"
            ),
            &dir(),
        )
        .to_string();
        assert!(out.contains("pub const N : usize = 5"), "{out}");
        let out = expand(quote!("robots/rx90.urdf", lock = "joint5"), &dir()).to_string();
        assert!(
            out.contains("compile_error") && out.contains("JOINT=VALUE"),
            "{out}"
        );
        let out = expand(quote!("robots/rx90.urdf", root = "link9"), &dir()).to_string();
        assert!(out.contains("root link `link9`"), "{out}");
    }

    #[test]
    fn expands_to_a_module_with_include_str() {
        let out = expand(quote!("robots/planar2.yaml", module = two), &dir()).to_string();
        assert!(out.contains("pub mod two"));
        assert!(out.contains("include_str"));
    }
}
