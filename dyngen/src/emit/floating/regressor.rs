//! A free-flyer module's regressor items ([`crate::lower::floating_regressor`]): the numbers of
//! standard and base parameters `P`, `PB`, their values `PI`, `PIB` (their names in the
//! docs, as a fixed module's), `regressor(q, qd, qdd)` (NV × P) and
//! `base_regressor(q, qd, qdd)` (NV × PB), each with its `*_with(t, …)` form, and
//! `base_parameters(pi)` (π_b = K π): the fixed module's names, NV rows.

use super::{graph_function, Emitter};
use crate::error::Result;
use crate::ir::graph::Graph;
use crate::ir::{Func, Function, Lowered};
use crate::lower::floating_regressor::FloatingRegressor;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The items of `fr` in the floating module of emitter `e` (its `Trig`, `NQ`, `NV`).
pub(super) fn regressor_items(e: &Emitter, fr: &FloatingRegressor) -> Result<Vec<TokenStream>> {
    let (p, pb) = (fr.p(), fr.pb());
    let (names, base_names) = (fr.names(), fr.base_names());
    let constants = |func: Func, values: &[f64]| {
        let mut graph = Graph::new();
        let outputs = values.iter().map(|&x| graph.constant(x)).collect();
        Function {
            func,
            doc: String::new(),
            graph,
            outputs,
        }
    };
    let lowered = Lowered {
        p,
        pb,
        ..e.lowered.clone()
    };
    let e = Emitter {
        lowered: &lowered,
        ty: e.ty.clone(),
        scalar: e.scalar,
        math: e.math,
        fma: e.fma,
    };
    let pi = e.values(
        &constants(Func::StandardParameters, &fr.pi),
        "PI",
        "The standard parameters π from the description: per body XX, XY, XZ, YY, YZ, ZZ \
         (the inertia about the body frame's origin), MX, MY, MZ (the first moment m·c), M, \
         the floating root body's first (`…0`), then each joint's body (and its IA, FV, FS \
         where the description has a rotor or friction).",
        &names,
    );
    let pib = e.values(
        &constants(Func::BaseParameterValues, &fr.pib),
        "PIB",
        "The base parameters π_b = K π from the description (a name with `R` holds others \
         regrouped into it).",
        &base_names,
    );
    let (pl, pbl) = (Literal::usize_unsuffixed(p), Literal::usize_unsuffixed(pb));
    let ty = e.ty.clone();
    let rows = |cols: usize| {
        move |x: &[String]| -> String {
            let r: Vec<String> = x
                .chunks(cols.max(1))
                .map(|r| format!("[{}]", r.join(", ")))
                .collect();
            format!("[{}]", r.join(", "))
        }
    };
    let function = |func: Func, (graph, outputs): &(Graph, Vec<crate::ir::graph::Id>)| Function {
        func,
        doc: String::new(),
        graph: graph.clone(),
        outputs: outputs.clone(),
    };
    let (yf, ybf) = (
        function(Func::Regressor, &fr.regressor),
        function(Func::BaseRegressor, &fr.base_regressor),
    );
    let (yf, ybf) = {
        let signed = |f: Function| {
            let (graph, outputs) = f.graph.with_chosen_signs(&f.outputs);
            Function {
                graph,
                outputs,
                ..f
            }
        };
        (signed(yf), signed(ybf))
    };
    let regressor = graph_function(
        &e,
        "regressor",
        " The regressor Y(q, v, v̇) with τ = Y π (standard parameters, order of `PI`): NV rows \
         (the base wrench in the base frame, force then moment, then the joints), gravity \
         through the base orientation; ∂τ/∂π of the Newton–Euler graph of \
         `inverse_dynamics`.",
        &yf,
        &["qd", "qdd"],
        &quote!([[#ty; P]; NV]),
        &quote!(NQ),
        &quote!(NV),
        &rows(p),
    );
    let base_regressor = graph_function(
        &e,
        "base_regressor",
        " The base regressor Y_b(q, v, v̇) with τ = Y_b π_b (base parameters, order of \
         `PIB`): the base parameters' columns of `regressor`.",
        &ybf,
        &["qd", "qdd"],
        &quote!([[#ty; PB]; NV]),
        &quote!(NQ),
        &quote!(NV),
        &rows(pb),
    );
    let mut bmap = function(Func::BaseParameters, &fr.base_map);
    bmap.doc = "The base parameters π_b = K π of standard parameters π (order of `PI`).".into();
    let base_parameters = e.function(&bmap);
    Ok(vec![
        quote! {
            /// Number of standard parameters (ten per body, the floating root's included).
            pub const P: usize = #pl;
            /// Number of base parameters.
            pub const PB: usize = #pbl;
        },
        pi,
        pib,
        regressor,
        base_regressor,
        base_parameters,
    ])
}
