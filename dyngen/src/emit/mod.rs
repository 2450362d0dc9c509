//! The Rust emitter: a [`Lowered`] model as a self-contained, allocation-free,
//! `#![no_std]`-compatible Rust module (constants, `Trig`, every function with its `*_with`
//! variant, limits, optionally `impl dyngen_rt::Model<N>`), rendered as text and lexed once
//! per part, laid out by prettyplease for files.
//!
//! The function bodies are here ([`Emitter`]); the module's assembly and its checks are
//! `module.rs`, the `Model` implementation `runtime.rs`, the limits `limits.rs`. A second
//! emitter is a folder beside this one reading the same IR.

pub(crate) mod floating;
pub(crate) mod limits;
mod module;
mod runtime;

pub use module::{check_constants, source_of, tokens_of};
pub(crate) use module::{comment_text, layout, module_ident, module_name_problem};

use crate::codegen::{Math, Scalar};
use crate::ir::graph::{Graph, Id, Input, Node};
use crate::ir::text::{part_slots, render, Slots, Spelling};
use crate::ir::{Arg, Dim, Function, Lowered, Shape};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

// ---------------------------------------------------------------------------------------------
// Emission.

/// The lints the generated functions allow.
fn allow_attribute() -> TokenStream {
    quote! {
        #[allow(unused_variables, clippy::too_many_lines, clippy::excessive_precision, clippy::approx_constant, clippy::unreadable_literal, clippy::possible_missing_comma, clippy::similar_names)]
    }
}

struct Emitter<'a> {
    lowered: &'a Lowered,
    ty: TokenStream,
    scalar: Scalar,
    math: Math,
    fma: bool,
}

fn ident(name: &str) -> Ident {
    if syn::parse_str::<Ident>(name).is_ok() {
        Ident::new(name, Span::call_site())
    } else {
        Ident::new_raw(name, Span::call_site())
    }
}

/// Rust source text of the emitter's own making as tokens.
///
/// Inside the proc macro the compiler lexes it directly: proc-macro2's own `parse` first lexes
/// every text a second time with its own lexer, to reject what the compiler cannot recover
/// from, and that check was a sixth of the expansion. The emitter's text always lexes (the
/// CLI, with proc-macro2's lexer, writes every generated file from the same text).
fn text_tokens(text: &str) -> TokenStream {
    const LEXES: &str = "the emitter writes tokens that lex";
    if proc_macro::is_available() {
        return text.parse::<proc_macro::TokenStream>().expect(LEXES).into();
    }
    text.parse().expect(LEXES)
}

impl Spelling for Emitter<'_> {
    fn lit(&self, x: f64) -> String {
        self.lit_text(x)
    }

    fn input(&self, i: Input) -> String {
        Emitter::input(self, i)
    }

    fn fma(&self) -> bool {
        self.fma
    }

    fn sqrt(&self, arg: &dyn Fn(u8) -> String) -> String {
        match (self.math, self.scalar) {
            (Math::Std, _) | (_, Scalar::Generic) => format!("{}.sqrt()", arg(4)),
            (Math::Libm, Scalar::F64) => format!("::libm::sqrt({})", arg(0)),
            (Math::Libm, Scalar::F32) => format!("::libm::sqrtf({})", arg(0)),
        }
    }
}

impl Emitter<'_> {
    fn lit(&self, x: f64) -> TokenStream {
        text_tokens(&self.lit_text(x))
    }

    /// [`Emitter::lit`] as text: the literal as proc-macro2 writes an unsuffixed one (the
    /// shortest digits that round-trip, with `.0` where there is no point), negated by a
    /// separate `-`.
    fn lit_text(&self, x: f64) -> String {
        let mut l = match self.scalar {
            Scalar::F64 | Scalar::Generic => x.abs().to_string(),
            Scalar::F32 => (x.abs() as f32).to_string(),
        };
        if !l.contains('.') {
            l.push_str(".0");
        }
        let sign = if x < 0.0 { "- " } else { "" };
        match self.generic() {
            true => format!("T::from_f64({sign}{l})"),
            false => format!("{sign}{l}"),
        }
    }

    /// Whether every function is generic over `T: dyngen_rt::Real`.
    fn generic(&self) -> bool {
        self.scalar == Scalar::Generic
    }

    /// The generic parameter list of every function (empty for f64 and f32).
    fn tparam(&self) -> TokenStream {
        if self.generic() {
            quote!(<T: ::dyngen_rt::Real>)
        } else {
            quote!()
        }
    }

    /// The trig table's type in signatures.
    fn trig_ty(&self) -> TokenStream {
        if self.generic() {
            quote!(Trig<T>)
        } else {
            quote!(Trig)
        }
    }

    /// The run-time parameters' type in signatures.
    fn params_ty(&self) -> TokenStream {
        if self.generic() {
            quote!(Params<T>)
        } else {
            quote!(Params)
        }
    }

    /// The type of the module's constants (`PI`, `PIB`, limits): `f64` in a generic module.
    fn data_ty(&self) -> TokenStream {
        if self.generic() {
            quote!(f64)
        } else {
            self.ty.clone()
        }
    }

    /// A literal of [`Emitter::data_ty`].
    fn data_lit(&self, x: f64) -> TokenStream {
        if self.generic() {
            let l = Literal::f64_unsuffixed(x.abs());
            if x < 0.0 {
                quote!(-#l)
            } else {
                quote!(#l)
            }
        } else {
            self.lit(x)
        }
    }

    fn dim(&self, d: Dim) -> TokenStream {
        match d {
            Dim::N => quote!(N),
            Dim::P => quote!(P),
            Dim::Pb => quote!(PB),
            Dim::Lit(k) => {
                let l = Literal::usize_unsuffixed(k);
                quote!(#l)
            }
        }
    }

    fn ret_type(&self, s: Shape) -> TokenStream {
        let ty = &self.ty;
        match s {
            Shape::Scalar => quote!(#ty),
            Shape::Vector(d) => {
                let d = self.dim(d);
                quote!([#ty; #d])
            }
            Shape::Matrix(r, c) => {
                let (r, c) = (self.dim(r), self.dim(c));
                quote!([[#ty; #c]; #r])
            }
            Shape::Matrices(k, r, c) => {
                let m = self.ret_type(Shape::Matrix(r, c));
                let ms = (0..k).map(|_| &m);
                quote!((#(#ms),*))
            }
        }
    }

    fn len(&self, d: Dim) -> usize {
        self.lowered.len(d)
    }

    /// An input as text, for [`Emitter::render`].
    fn input(&self, i: Input) -> String {
        match i {
            Input::Cos(k) => format!("t.c[{k}]"),
            Input::Sin(k) => format!("t.s[{k}]"),
            Input::Q(k) => format!("t.q[{k}]"),
            Input::Qd(k) => format!("qd[{k}]"),
            Input::Qdd(k) => format!("qdd[{k}]"),
            Input::Tau(k) => format!("tau[{k}]"),
            Input::Pi(k) => format!("pi[{k}]"),
            Input::Sgn(k) => format!("sgn{k}"),
            Input::Param(k) => format!("p.{}", ident(&self.lowered.params[k as usize])),
        }
    }

    /// The body of a function: shared intermediate results go to a scratch array `v` (flat,
    /// so that even functions with thousands of them compile in debug builds: one `let` per
    /// value would nest thousands of debug-info scopes), nodes used once are inlined into
    /// their user up to a small depth, then the result expression.
    ///
    /// A function with more than [`crate::ir::text::PART_SLOTS`] shared values is split into parts of that many
    /// assignments ([`crate::ir::text::SMALL_PART_SLOTS`] above [`crate::ir::text::LARGE_SLOTS`]), each an `#[inline(never)]` inner function of the same arguments (`decl`,
    /// called with `pass`) writing into `v`: the optimiser's cost grows faster than the length
    /// of a function (a 20-joint module took 12 minutes in release as one piece per function).
    fn body(&self, f: &Function, decl: &TokenStream, pass: &TokenStream) -> TokenStream {
        self.body_with(f, decl, pass, &|s| self.result(f, s))
    }

    /// [`Emitter::body`] with the result expression `result` builds from the slots.
    fn body_with(
        &self,
        f: &Function,
        decl: &TokenStream,
        pass: &TokenStream,
        result: &dyn Fn(&Slots) -> TokenStream,
    ) -> TokenStream {
        let s = Slots::of(f);
        let sgns = self.sign_lets(f, &s);
        let ty = &self.ty;
        let zero = self.lit(0.0);
        let mut stmts = Vec::new();
        let slots = s.count;
        let size = Literal::usize_unsuffixed(slots);
        let assigns: Vec<String> = (0..s.slot.len())
            .filter(|&i| s.slot[i] != usize::MAX)
            .map(|i| {
                let (e, _) = self.render(&f.graph, &s, Id::from_index(i), true);
                format!("v[{}] = {e};", s.slot[i])
            })
            .collect();
        let len = part_slots(slots);
        if slots > len {
            let allow = allow_attribute();
            let tp = self.tparam();
            for (k, part) in assigns.chunks(len).enumerate() {
                let name = format_ident!("part{}", k);
                let part = text_tokens(&part.concat());
                stmts.push(quote! {
                    #allow
                    #[inline(never)]
                    fn #name #tp(v: &mut [#ty; #size], #decl) {
                        #(#sgns)*
                        #part
                    }
                });
            }
        }
        stmts.extend(sgns);
        if slots > 0 {
            stmts.push(quote!(let mut v: [#ty; #size] = [#zero; #size];));
        }
        if slots > len {
            for k in 0..assigns.len().div_ceil(len) {
                let name = format_ident!("part{}", k);
                stmts.push(quote!(#name(&mut v, #pass);));
            }
        } else {
            stmts.push(text_tokens(&assigns.concat()));
        }
        let result = result(&s);
        quote! { #(#stmts)* #result }
    }

    /// The expression of node `id` (of a stored node: its slot `v[k]`, unless `top`), with
    /// its precedence ([`crate::ir::text::render`]).
    ///
    /// As text, lexed once per statement ([`text_tokens`]): inside the proc macro every token
    /// built one by one is a call into the compiler, and the bodies are most of the module's
    /// tokens. Each operator stands apart from its neighbours, so the tokens are those
    /// `quote!` would make.
    fn render(&self, g: &Graph, s: &Slots, id: Id, top: bool) -> (String, u8) {
        render(self, g, s, id, top)
    }

    /// `let sgnK = sgn(q̇_K);` for each sign the function reads.
    fn sign_lets(&self, f: &Function, s: &Slots) -> Vec<TokenStream> {
        let mut sgns = Vec::new();
        let ty = &self.ty;
        let (one, zero) = (self.lit(1.0), self.lit(0.0));
        for (i, n) in f.graph.nodes().iter().enumerate() {
            if s.live[i] {
                if let Node::Input(Input::Sgn(k)) = n {
                    let v = format_ident!("sgn{}", *k as usize);
                    let kk = Literal::usize_unsuffixed(*k as usize);
                    sgns.push(if self.generic() {
                        quote!(let #v: #ty = qd[#kk].sgn();)
                    } else {
                        quote! {
                            let #v: #ty = if qd[#kk] > #zero { #one } else if qd[#kk] < #zero { -#one } else { #zero };
                        }
                    });
                }
            }
        }
        sgns
    }

    /// The result expression: the outputs as a value of the function's shape, as text lexed
    /// once (see [`Emitter::render`]).
    fn result(&self, f: &Function, s: &Slots) -> TokenStream {
        let g = &f.graph;
        let out = |id: Id| -> String { self.render(g, s, id, false).0 };
        let list = |items: Vec<String>, open: char, close: char| -> String {
            format!("{open}{}{close}", items.join(", "))
        };
        // Row-major outputs as `[[…], …]` with `cols` per row.
        let matrix = |outs: &[Id], cols: usize| -> String {
            let rows = outs
                .chunks(cols.max(1))
                .map(|row| list(row.iter().map(|&o| out(o)).collect(), '[', ']'));
            list(rows.collect(), '[', ']')
        };
        let result = match f.shape() {
            Shape::Scalar => out(f.outputs[0]),
            Shape::Vector(_) => list(f.outputs.iter().map(|&o| out(o)).collect(), '[', ']'),
            Shape::Matrix(_, c) => matrix(&f.outputs, self.len(c)),
            Shape::Matrices(_, r, c) => {
                let size = (self.len(r) * self.len(c)).max(1);
                let mats = f.outputs.chunks(size).map(|m| matrix(m, self.len(c)));
                list(mats.collect(), '(', ')')
            }
        };
        text_tokens(&result)
    }

    fn ops_doc(&self, f: &Function, with_trig: bool) -> String {
        let trig = with_trig.then(|| (self.lowered.sincos(), "Trig::new"));
        format!(" {}", f.ops_text(trig))
    }

    fn function(&self, f: &Function) -> TokenStream {
        let ty = &self.ty;
        let (tp, trig, params) = (self.tparam(), self.trig_ty(), self.params_ty());
        let name = format_ident!("{}", f.name());
        let ret = self.ret_type(f.shape());
        let p_arg = if f.uses_params() {
            quote!(p: &#params,)
        } else {
            quote!()
        };
        let p_pass = if f.uses_params() {
            quote!(p,)
        } else {
            quote!()
        };
        let arg = |a: Arg| -> (TokenStream, TokenStream) {
            let (n, d) = (a.name(), a.dim());
            let id = format_ident!("{}", n);
            let d = self.dim(d);
            (quote!(#id: &[#ty; #d]), quote!(#id))
        };
        let mut allow = allow_attribute();
        // A tuple of three N×N matrices is clippy::type_complexity.
        let tuple = matches!(f.shape(), Shape::Matrices(..))
            .then(|| quote!(#[allow(clippy::type_complexity)]));
        allow.extend(tuple.clone());
        let doc1 = format!(" {}", f.doc);
        if f.args().contains(&Arg::Q) {
            let rest: Vec<Arg> = f.args().iter().copied().filter(|a| *a != Arg::Q).collect();
            let (decl, pass): (Vec<_>, Vec<_>) = rest.iter().map(|a| arg(*a)).unzip();
            let body = self.body(
                f,
                &quote!(#p_arg t: &#trig, #(#decl),*),
                &quote!(#p_pass t, #(#pass),*),
            );
            let all: Vec<_> = f.args().iter().map(|a| arg(*a).0).collect();
            let with = format_ident!("{}_with", f.name());
            let doc_with =
                format!("{doc1} With the joint trig table `t` computed once by `Trig::new`.");
            let ops_with = self.ops_doc(f, false);
            let ops_plain = self.ops_doc(f, true);
            quote! {
                #[doc = #doc_with]
                #[doc = ""]
                #[doc = #ops_with]
                #allow
                #[must_use]
                pub fn #with #tp(#p_arg t: &#trig, #(#decl),*) -> #ret {
                    #body
                }
                #[doc = #doc1]
                #[doc = ""]
                #[doc = #ops_plain]
                #tuple
                #[must_use]
                pub fn #name #tp(#p_arg #(#all),*) -> #ret {
                    #with(#p_pass &Trig::new(q), #(#pass),*)
                }
            }
        } else {
            let (decl, pass): (Vec<_>, Vec<_>) = f.args().iter().map(|a| arg(*a)).unzip();
            let body = self.body(f, &quote!(#p_arg #(#decl),*), &quote!(#p_pass #(#pass),*));
            let ops = self.ops_doc(f, false);
            quote! {
                #[doc = #doc1]
                #[doc = ""]
                #[doc = #ops]
                #allow
                #[must_use]
                pub fn #name #tp(#p_arg #(#decl),*) -> #ret {
                    #body
                }
            }
        }
    }

    /// The trig table's definition, its `impl` line and its type in `Trig::new`'s signature:
    /// `Trig<T = f64>`, `impl<T: Real> Trig<T>`, `Trig<T>` in a generic module.
    fn trig_decl(&self) -> (TokenStream, TokenStream, TokenStream) {
        if self.generic() {
            (
                quote!(Trig<T = f64>),
                quote!(impl<T: ::dyngen_rt::Real> Trig<T>),
                quote!(Trig<T>),
            )
        } else {
            (quote!(Trig), quote!(impl Trig), quote!(Trig))
        }
    }

    fn trig(&self) -> TokenStream {
        let ty = &self.ty;
        let lw = self.lowered;
        let (lets, c, s) = self.trig_lets(0);
        let doc = format!(
            " Joint positions with the cosines and sines of the joint angles θ_i = q_i + offset_i \
             ({} sin_cos; entries of prismatic joints are 1 and 0), computed once and shared \
             by the `*_with` functions.",
            lw.sincos()
        );
        let (def, imp, trig) = self.trig_decl();
        quote! {
            #[doc = #doc]
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct #def {
                /// Joint positions q.
                pub q: [#ty; N],
                /// cos θ_i.
                pub c: [#ty; N],
                /// sin θ_i.
                pub s: [#ty; N],
            }
            #imp {
                /// Computes the table for joint positions `q`.
                #[allow(unused_parens, clippy::excessive_precision, clippy::approx_constant, clippy::unreadable_literal, clippy::possible_missing_comma)]
                #[must_use]
                pub fn new(q: &[#ty; N]) -> #trig {
                    #(#lets)*
                    Trig { q: *q, c: [#(#c),*], s: [#(#s),*] }
                }
            }
        }
    }

    /// The `let`s computing the sines and cosines of the revolute joints' angles θ_i =
    /// q[first + i] + offset_i, with the cos and sin entries of the table (1 and 0 for
    /// prismatic joints); `first` is 7 for a free-flyer's q. An `f64` module on std computes
    /// them all together ([`sin_cos_all`]: one branch-free loop the compiler vectorises, std's
    /// `sin_cos` only for |θ| ≥ 1e5), which saves the calls into the platform's libm; the
    /// others call `sin_cos` per joint (libm's sincos/sincosf, inlined Rust that is as fast
    /// on a few joints, f32::sin_cos, or `Real::sin_cos`).
    fn trig_lets(&self, first: usize) -> (Vec<TokenStream>, Vec<TokenStream>, Vec<TokenStream>) {
        let lw = self.lowered;
        let mut lets = Vec::new();
        let (mut c, mut s) = (Vec::new(), Vec::new());
        let together = self.scalar == Scalar::F64 && self.math == Math::Std;
        let mut args = Vec::new();
        for (i, r) in lw.revolute.iter().enumerate() {
            if !*r {
                c.push(self.lit(1.0));
                s.push(self.lit(0.0));
                continue;
            }
            let k = Literal::usize_unsuffixed(first + i);
            let off = lw.offsets[i];
            // θ_i = q_i + offset_i, parenthesised only as a method receiver (a function
            // argument in parentheses is clippy::double_parens in build.rs/CLI output).
            let arg = if off == 0.0 {
                quote!(q[#k])
            } else if off < 0.0 {
                let o = self.lit(-off);
                quote!(q[#k] - #o)
            } else {
                let o = self.lit(off);
                quote!(q[#k] + #o)
            };
            if together {
                let j = Literal::usize_unsuffixed(args.len());
                args.push(arg);
                c.push(quote!(cv[#j]));
                s.push(quote!(sv[#j]));
                continue;
            }
            let method = self.math == Math::Std || self.generic();
            let call = match self.scalar {
                _ if method && off == 0.0 => quote!(#arg.sin_cos()),
                _ if method => quote!((#arg).sin_cos()),
                Scalar::F32 => quote!(::libm::sincosf(#arg)),
                Scalar::F64 | Scalar::Generic => quote!(::libm::sincos(#arg)),
            };
            let (si, ci) = (format_ident!("s{}", i), format_ident!("c{}", i));
            lets.push(quote!(let (#si, #ci) = #call;));
            c.push(quote!(#ci));
            s.push(quote!(#si));
        }
        if !args.is_empty() {
            lets.push(sin_cos_all(&quote!(x.sin_cos())));
            lets.push(quote!(let (sv, cv) = sin_cos_all([#(#args),*]);));
        }
        (lets, c, s)
    }

    fn values(&self, f: &Function, cname: &str, doc: &str, names: &[String]) -> TokenStream {
        let ty = &self.ty;
        let d = self.dim(match f.shape() {
            Shape::Vector(d) => d,
            _ => Dim::Lit(0),
        });
        let names_doc = format!(" {doc} Order: {}.", names.join(", "));
        if f.uses_params() {
            let name = format_ident!("{}", f.name());
            let (tp, params) = (self.tparam(), self.params_ty());
            let body = self.body(f, &quote!(p: &#params), &quote!(p));
            let ops = self.ops_doc(f, false);
            quote! {
                #[doc = #names_doc]
                #[doc = ""]
                #[doc = #ops]
                #[allow(unused_variables, clippy::too_many_lines, clippy::excessive_precision, clippy::approx_constant, clippy::unreadable_literal, clippy::possible_missing_comma)]
                #[must_use]
                pub fn #name #tp(p: &#params) -> [#ty; #d] {
                    #body
                }
            }
        } else {
            let c = format_ident!("{}", cname);
            let items = f
                .outputs
                .iter()
                .map(|&o| self.data_lit(f.graph.as_const(o).unwrap_or(f64::NAN)));
            let data = self.data_ty();
            quote! {
                #[doc = #names_doc]
                #[allow(clippy::excessive_precision, clippy::approx_constant, clippy::unreadable_literal, clippy::possible_missing_comma)]
                pub const #c: [#data; #d] = [#(#items),*];
            }
        }
    }
}

/// The generated `sin_cos_all(x: [f64; K]) -> (sin, cos)`: fdlibm's argument reduction by
/// π/2 (n = round(2x/π) by the 1.5·2⁵² shift, x − n·π/2 with π/2 in three parts, the second
/// iteration of `__rem_pio2` always taken: no branch) and its `__kernel_sin`/`__kernel_cos`
/// polynomials on [−π/4, π/4] with the reduction's tail, the quadrant chosen by selects. The
/// loop has no branch and no call, so the compiler vectorises it; an angle with |x| ≥ 1e5 (or
/// not finite) is recomputed after it by `fallback` (`x.sin_cos()`).
/// Within 1 ulp of std's `sin_cos` (`checked_in_trig_is_within_one_ulp` in
/// tests/tests/checked_in.rs measures it over the whole range).
fn sin_cos_all(fallback: &TokenStream) -> TokenStream {
    quote! {
        #[inline]
        #[allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]
        fn sin_cos_all<const K: usize>(x: [f64; K]) -> ([f64; K], [f64; K]) {
            const INV_PIO2: f64 = 6.36619772367581382433e-01;
            const SHIFT: f64 = 6755399441055744.0;
            const PIO2_1: f64 = 1.57079632673412561417e+00;
            const PIO2_2: f64 = 6.07710050630396597660e-11;
            const PIO2_2T: f64 = 2.02226624879595063154e-21;
            const S1: f64 = -1.66666666666666324348e-01;
            const S2: f64 = 8.33333333332248946124e-03;
            const S3: f64 = -1.98412698298579493134e-04;
            const S4: f64 = 2.75573137070700676789e-06;
            const S5: f64 = -2.50507602534068634195e-08;
            const S6: f64 = 1.58969099521155010221e-10;
            const C1: f64 = 4.16666666666666019037e-02;
            const C2: f64 = -1.38888888888741095749e-03;
            const C3: f64 = 2.48015872894767294178e-05;
            const C4: f64 = -2.75573143513906633035e-07;
            const C5: f64 = 2.08757232129817482790e-09;
            const C6: f64 = -1.13596475577881948265e-11;
            let (mut s, mut c) = ([0.0; K], [0.0; K]);
            for i in 0..K {
                let t = x[i] * INV_PIO2 + SHIFT;
                let n = t - SHIFT;
                let quadrant = t.to_bits() & 3;
                let r1 = x[i] - n * PIO2_1;
                let w1 = n * PIO2_2;
                let r2 = r1 - w1;
                let w2 = n * PIO2_2T - ((r1 - r2) - w1);
                let y0 = r2 - w2;
                let y1 = (r2 - y0) - w2;
                let z = y0 * y0;
                let v = z * y0;
                let rs = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
                let ks = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * S1);
                let rc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
                let hz = 0.5 * z;
                let w = 1.0 - hz;
                let kc = w + (((1.0 - w) - hz) + (z * rc - y0 * y1));
                let (a, b) = if quadrant & 1 == 0 { (ks, kc) } else { (kc, ks) };
                s[i] = if quadrant & 2 == 0 { a } else { -a };
                c[i] = if (quadrant + 1) & 2 == 0 { b } else { -b };
            }
            for i in 0..K {
                if !(x[i] > -1e5 && x[i] < 1e5) {
                    let x = x[i];
                    (s[i], c[i]) = #fallback;
                }
            }
            (s, c)
        }
    }
}
