//! The generated module assembled: its name, constants, `Params`, `Trig`, functions, limits
//! and `Model` implementation, after the checks of the settings and of every constant.

use super::limits;
use super::runtime::runtime_impl;
use super::{ident, Emitter};
use crate::codegen::Scalar;
use crate::config::{Config, Face, Fused, Spell};
use crate::error::{Error, Result};
use crate::ir::graph::Node;
use crate::ir::{Dim, Lowered, Shape};
use crate::robot::Robot;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// Checks that every constant the emitter writes is a literal of the scalar type.
///
/// The graphs fold constants in `f64`, so a product of large values (a mass of `1e308` and a
/// length of `2`) may become infinite, and a value that `f64` holds may overflow `f32`, or
/// underflow it to zero. Such a constant is an error naming the function, the entry and the
/// value, instead of an invalid literal (or a silently wrong one). Subnormal constants are
/// accepted: they are what the same arithmetic in floating point gives. (Exact constants of
/// the model that round to zero or to a subnormal are caught earlier, where the exact value
/// is converted: see `lower::Leaves::lower`.)
///
/// # Errors
/// [`Error::Generation`] naming the function, the output entry and the value.
pub fn check_constants(lowered: &Lowered, scalar: Scalar, face: Face) -> Result<()> {
    let bad = |x: f64| match scalar {
        Scalar::F64 | Scalar::Generic => !x.is_finite(),
        Scalar::F32 => {
            let y = x as f32;
            !y.is_finite() || (x != 0.0 && y == 0.0)
        }
    };
    let ty = match scalar {
        Scalar::F64 | Scalar::Generic => "f64",
        Scalar::F32 => "f32",
    };
    let help = format!(
        "help: give the description's values in SI units, with magnitudes well inside the \
         range of the scalar type (f64: about 1e-308 to 1e308; f32: 1e-38 to 1e38); {} holds \
         far larger values than f32",
        face.spell(Spell::Scalar("f64"))
    );
    for (i, &off) in lowered.offsets.iter().enumerate() {
        if bad(off) {
            return Err(Error::generation(format!(
                "the offset of joint {} ({off:e}) is not a finite {ty}; {help}",
                i + 1
            )));
        }
    }
    for f in lowered.functions.iter().chain([&lowered.pi, &lowered.pib]) {
        let g = &f.graph;
        let live = g.live(&f.outputs);
        let Some((_, x)) = g.nodes().iter().enumerate().find_map(|(k, n)| match *n {
            Node::Const(b) if live[k] && bad(f64::from_bits(b)) => Some((k, f64::from_bits(b))),
            _ => None,
        }) else {
            // π and π_b without run-time parameters are emitted as arrays of literals.
            let values = std::ptr::eq(f, &lowered.pi) || std::ptr::eq(f, &lowered.pib);
            if values && !f.uses_params() {
                for (k, &o) in f.outputs.iter().enumerate() {
                    if g.as_const(o).is_none() {
                        return Err(Error::Internal(format!(
                            "code generation: entry {} of `{}` is not a constant",
                            entry_name(lowered, f.shape(), k),
                            f.name()
                        )));
                    }
                }
            }
            continue;
        };
        // The first entry whose expression uses such a constant.
        let entry =
            f.outputs
                .iter()
                .position(|&o| {
                    let l = g.live(&[o]);
                    g.nodes().iter().enumerate().any(|(k, n)| {
                        l[k] && matches!(*n, Node::Const(b) if bad(f64::from_bits(b)))
                    })
                })
                .unwrap_or(0);
        let what = if x.is_finite() {
            format!("{x:e}, which {ty} cannot hold (it overflows or underflows to zero)")
        } else {
            format!("{x} (a folded constant overflowed the range of f64)")
        };
        return Err(Error::generation(format!(
            "entry {} of `{}` has the constant {what}; {help}",
            entry_name(lowered, f.shape(), entry),
            f.name()
        )));
    }
    Ok(())
}

/// `(i, j)` (1-based) of the `k`-th output of a matrix-valued function, or `i` of a vector.
pub(super) fn entry_name(lowered: &Lowered, shape: Shape, k: usize) -> String {
    let len = |d: Dim| lowered.len(d);
    match shape {
        Shape::Scalar => "1".to_string(),
        Shape::Vector(_) => format!("{}", k + 1),
        Shape::Matrix(_, c) => {
            let c = len(c).max(1);
            format!("({}, {})", k / c + 1, k % c + 1)
        }
        Shape::Matrices(_, r, c) => {
            let (size, c) = ((len(r) * len(c)).max(1), len(c).max(1));
            let e = k % size;
            format!(
                "{} of the result, ({}, {})",
                k / size + 1,
                e / c + 1,
                e % c + 1
            )
        }
    }
}

/// The generated module's name (the setting, else the robot's `name`), checked before any
/// work is done.
pub(crate) fn module_ident(robot: &Robot, opts: &Config) -> Result<Ident> {
    let (module, from) = match &opts.module {
        Some(m) => (m.as_str(), "the module name"),
        None => (
            robot.name.as_str(),
            "the robot's `name`, the default module name,",
        ),
    };
    match module_name_problem(module) {
        None => Ok(Ident::new(module, Span::call_site())),
        Some(why) => Err(Error::generation(format!(
            "{from} `{}` {why}; help: name the module with {}, using letters, digits and `_`",
            comment_text(&crate::error::truncate_text(module)),
            opts.face.spell(Spell::Module("NAME"))
        ))),
    }
}

/// Crates that generated code (`::core`, `::libm`, `dyngen_rt`) or the crates around it
/// (`std`, `alloc`) name by path: a module of one of these names would shadow them in the
/// downstream crate.
const SHADOWED_CRATES: [&str; 5] = ["core", "std", "alloc", "dyngen_rt", "libm"];

/// Why `name` cannot name the generated module, if it cannot: it is not a Rust identifier
/// (a keyword, or not letters, digits and `_`), or it would shadow a crate the code names.
pub(crate) fn module_name_problem(name: &str) -> Option<&'static str> {
    if syn::parse_str::<Ident>(name).is_err() {
        Some("is not a Rust identifier (or is a keyword)")
    } else if SHADOWED_CRATES.contains(&name) {
        Some(
            "would shadow the crate of that name, which generated code and the crates around \
             it name by path",
        )
    } else {
        None
    }
}

/// Emits the module for an already lowered model.
///
/// # Errors
/// [`Config::validate`]'s, and [`Error::Generation`] for a module name that is not an
/// identifier and for a constant that the scalar type cannot hold (see [`check_constants`]).
pub fn tokens_of(lowered: &Lowered, robot: &Robot, opts: &Config) -> Result<TokenStream> {
    opts.validate()?;
    let module = module_ident(robot, opts)?;
    check_constants(lowered, opts.scalar, opts.face)?;
    let e = Emitter {
        lowered,
        ty: match opts.scalar {
            Scalar::F64 => quote!(f64),
            Scalar::F32 => quote!(f32),
            Scalar::Generic => quote!(T),
        },
        scalar: opts.scalar,
        math: opts.math,
        fma: opts.fused() != Fused::Never,
    };
    let ty = &e.ty;
    let (n, p, pb) = (
        Literal::usize_unsuffixed(lowered.n),
        Literal::usize_unsuffixed(lowered.p),
        Literal::usize_unsuffixed(lowered.pb),
    );
    let params = if lowered.params.is_empty() {
        quote!()
    } else {
        let fields = lowered.params.iter().map(|name| {
            let f = ident(name);
            let doc = format!(" The symbol `{name}` of the description.");
            quote!(#[doc = #doc] pub #f: #ty)
        });
        let def = if e.generic() {
            quote!(Params<T = f64>)
        } else {
            quote!(Params)
        };
        quote! {
            /// Symbols of the description without a value, supplied at run time.
            #[derive(Clone, Copy, Debug, Default, PartialEq)]
            #[allow(non_snake_case)]
            pub struct #def { #(#fields),* }
        }
    };
    let source = if opts.source.is_empty() {
        robot.file.clone()
    } else {
        opts.source.clone()
    };
    let mut mdoc = format!(
        " Dynamics of `{}` generated by dyngen from `{}`: {} joints, {} standard and {} base \
         parameters.",
        robot.name,
        comment_text(&source),
        lowered.n,
        lowered.p,
        lowered.pb
    );
    if e.generic() {
        mdoc.push_str(
            " Every function is generic over its number type `T: dyngen_rt::Real` (f64, f32, \
             dual numbers, SIMD lanes, …); the constants are f64.",
        );
    }
    let trig = e.trig();
    let fma = fma_helper(&e.ty, opts.fused());
    let pi = e.values(
        &lowered.pi,
        "PI",
        "The standard parameters π from the description.",
        &lowered.std_names,
    );
    let pib = e.values(
        &lowered.pib,
        "PIB",
        "The base parameters π_b from the description.",
        &lowered.base_names,
    );
    let funcs = lowered.functions.iter().map(|f| e.function(f));
    let joints = robot.joint_names();
    let limits = limits::limit_consts(robot, &e.data_ty(), &|x| e.data_lit(x))?;
    let runtime = if opts.runtime {
        runtime_impl(lowered)
    } else {
        quote!()
    };
    let frames = if robot.frames.is_empty() {
        Vec::new()
    } else {
        let values = robot.param_values(&[])?;
        let leaves = crate::lower::Leaves::new(robot, &values, &[])?;
        let fr = crate::lower::named_frames::named_frames(&leaves, robot)?;
        let cg = crate::lower::named_frames::centroidal(&leaves, robot)?;
        let mut items =
            super::floating::frame_items(&e, robot, &fr, &quote!(N), &quote!(N), robot.dof());
        items.extend(super::floating::centroidal_items(
            &e,
            &cg,
            &quote!(N),
            &quote!(N),
            robot.dof(),
        ));
        if !robot.contacts.is_empty() {
            let fm = crate::lower::floating::FloatingModel::new(&leaves, robot)?;
            let cd = crate::lower::contacts::contact_dynamics(robot, &fm, &fr);
            items.extend(super::floating::contact_items(
                &e,
                robot,
                &cd,
                &quote!(N),
                &quote!(N),
                robot.dof(),
            ));
        }
        items
    };
    Ok(quote! {
        #[doc = #mdoc]
                pub mod #module {
            /// Number of joints.
            pub const N: usize = #n;
            /// Size of q (a fixed base: N, as a floating base's module spells its 7 + N).
            pub const NQ: usize = N;
            /// Size of q̇, q̈ and τ (a fixed base: N; a floating base's is 6 + N).
            pub const NV: usize = N;
            /// Number of standard parameters.
            pub const P: usize = #p;
            /// Number of base parameters.
            pub const PB: usize = #pb;
            /// The joints' names, in the order of `q` (a tree's depth first from its root).
            pub const JOINTS: [&str; N] = [#(#joints),*];
            #params
            #trig
            #fma
            #pi
            #pib
            #limits
            #(#funcs)*
            #(#frames)*
            #runtime
        }
    })
}

/// The module's `fma(a, b, c)` (see [`crate::Config::fma`]), for the scalar type `ty`: a·b + c
/// with one rounding where the target has fused multiply-add instructions and a·b + c
/// elsewhere ([`Fused::WhereFma`]), or `mul_add` on every target ([`Fused::Always`]).
pub(super) fn fma_helper(ty: &TokenStream, fused: Fused) -> TokenStream {
    match fused {
        Fused::Never => quote!(),
        Fused::WhereFma => quote! {
            /// a·b + c with one rounding where the target has fused multiply-add instructions
            /// (chosen at compile time), else a·b + c.
            #[inline(always)]
            fn fma(a: #ty, b: #ty, c: #ty) -> #ty {
                if cfg!(target_feature = "fma") {
                    a.mul_add(b, c)
                } else {
                    a * b + c
                }
            }
        },
        Fused::Always => quote! {
            /// a·b + c with one rounding, on every target.
            #[inline(always)]
            fn fma(a: #ty, b: #ty, c: #ty) -> #ty {
                a.mul_add(b, c)
            }
        },
    }
}

/// Formats the module for an already lowered model.
///
/// # Errors
/// As [`tokens_of`].
pub fn source_of(lowered: &Lowered, robot: &Robot, opts: &Config) -> Result<String> {
    let tokens = tokens_of(lowered, robot, opts)?;
    let source = if opts.source.is_empty() {
        robot.file.clone()
    } else {
        opts.source.clone()
    };
    Ok(format!(
        "// @generated by dyngen from {} — do not edit\n{}",
        comment_text(&source),
        layout(tokens)?
    ))
}

/// `text` as it may stand in a `//` comment: every character that would end the comment
/// (a line break of any kind) or hide what follows (any other control character, a
/// bidirectional override) is written as its escape (`\n`, `\u{202e}`); other text is
/// kept, so an ordinary path reads as it is.
pub(crate) fn comment_text(text: &str) -> String {
    let hidden = |c: char| {
        c.is_control()
            || matches!(c, '\u{2028}' | '\u{2029}' | '\u{200e}' | '\u{200f}')
            || ('\u{202a}'..='\u{202e}').contains(&c)
            || ('\u{2066}'..='\u{2069}').contains(&c)
    };
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if hidden(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// The source text of a module's tokens: parsed and laid out by prettyplease with the `pretty`
/// feature (the default), else on one line as the token stream prints.
pub(crate) fn layout(tokens: TokenStream) -> Result<String> {
    #[cfg(feature = "pretty")]
    {
        let file: syn::File = syn::parse2(tokens)
            .map_err(|e| Error::Internal(format!("code generation produced invalid Rust: {e}")))?;
        Ok(prettyplease::unparse(&file))
    }
    #[cfg(not(feature = "pretty"))]
    Ok(tokens.to_string())
}
