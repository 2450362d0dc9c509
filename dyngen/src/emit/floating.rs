//! The module of a floating-base robot ([`crate::lower::floating`]), in Pinocchio's free-flyer
//! conventions: constants `N` (joints), `NQ = 7 + N`, `NV = 6 + N` and `JOINTS`; a `Trig`
//! table of the joint angles q[7 + i]; and `inverse_dynamics(q, qd, qdd)`, `inertia(q)`,
//! `gravity(q)`, `nonlinear_effects(q, qd)`, `forward_dynamics(q, qd, tau)`,
//! `inertia_inverse(q)` and the derivatives `inverse_dynamics_derivatives(q, qd, qdd)`,
//! `forward_dynamics_derivatives(q, qd, tau)`, each with its `*_with(t, …)` form,
//! `q: &[T; NQ]` and the others `&[T; NV]`; the regressor items `P`, `PB`, `PI`, `PIB`,
//! `regressor`, `base_regressor`, `base_parameters` (`regressor.rs`).
//!
//! The bodies are the fixed-base emitter's ([`Emitter::body`]); each function borrows the
//! [`Func`] of its shape (a vector or an NV × NV matrix) for the result's layout.

use super::{allow_attribute, Emitter};
use crate::codegen::Scalar;
use crate::config::Config;
use crate::error::Result;
use crate::ir::graph::{Graph, Id};
use crate::ir::{Func, Function, Lowered};
use crate::lower::floating::FloatingModel;
use crate::lower::Leaves;
use crate::robot::{JointKind, Robot};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

mod regressor;

/// The module's tokens for the floating robot `robot`.
///
/// # Errors
/// [`Error::Generation`] for a parameter without a value; as [`FloatingModel::new`].
pub fn tokens(robot: &Robot, opts: &Config) -> Result<TokenStream> {
    let module = super::module_ident(robot, opts)?;
    let values = robot.param_values(&[])?;
    let leaves = Leaves::new(robot, &values, &[])?;
    let fm = FloatingModel::new(&leaves, robot)?;
    // The coordinates (the leaders of coupled joints, not their followers).
    let coords = robot.coordinates();
    let n = coords.len();
    let offsets = coords
        .iter()
        .map(|&i| crate::lower::offset_value(robot, i, &values))
        .collect::<Result<Vec<f64>>>()?;
    let function = |func: Func, (graph, outputs): &(Graph, Vec<Id>)| Function {
        func,
        doc: String::new(),
        graph: graph.clone(),
        outputs: outputs.clone(),
    };
    let empty = |func: Func| Function {
        func,
        doc: String::new(),
        graph: Graph::new(),
        outputs: Vec::new(),
    };
    // The emitter's table: N is NV here (the results' size), the trig table the joints'.
    let lowered = Lowered {
        name: robot.name.clone(),
        n: fm.nv,
        p: 0,
        pb: 0,
        revolute: coords
            .iter()
            .map(|&l| robot.links[l].joint == JointKind::Revolute)
            .collect(),
        offsets: offsets.clone(),
        params: Vec::new(),
        std_names: Vec::new(),
        base_names: Vec::new(),
        functions: Vec::new(),
        pi: empty(Func::StandardParameters),
        pib: empty(Func::BaseParameterValues),
    };
    let e = Emitter {
        lowered: &lowered,
        ty: match opts.scalar {
            Scalar::F32 => quote!(f32),
            Scalar::F64 => quote!(f64),
            Scalar::Generic => quote!(T),
        },
        scalar: opts.scalar,
        math: opts.math,
        fma: opts.fused() != crate::config::Fused::Never,
    };
    let (dtau, minv, dfd) = (
        fm.inverse_dynamics_derivatives(),
        fm.inertia_inverse(),
        fm.forward_dynamics_derivatives(),
    );
    // Each function: its name, doc, graph, arguments after q and how many NV × NV matrices
    // it returns (0: an NV vector).
    let fns = [
        (
            "inverse_dynamics",
            " τ = B(q) v̇ + h(q, v): [the base wrench (force, moment about the base origin, \
             base frame), joint torques] for the configuration q (base position, unit \
             quaternion qx, qy, qz, qw, joints), the velocity `qd` and the acceleration `qdd` \
             (base linear and angular in the base frame, then joint rates).",
            function(Func::InverseDynamics, &fm.tau),
            &["qd", "qdd"][..],
            0,
        ),
        (
            "inertia",
            " The mass matrix B(q), NV × NV (it depends on the joint coordinates only).",
            function(Func::Inertia, &fm.inertia),
            &[][..],
            1,
        ),
        (
            "gravity",
            " The generalized gravity g(q): the base's rows hold the weight in the base frame.",
            function(Func::Gravity, &fm.gravity),
            &[][..],
            0,
        ),
        (
            "nonlinear_effects",
            " h(q, v) = C(q, v) v + g(q) (+ the description's joint friction).",
            function(Func::Gravity, &fm.nonlinear_effects),
            &["qd"][..],
            0,
        ),
        (
            "forward_dynamics",
            " The acceleration v̇ = B⁻¹ (τ − h) for the generalized force `tau` (B factored \
             leaves first, the base last).",
            function(Func::Gravity, &fm.forward_dynamics),
            &["qd", "tau"][..],
            0,
        ),
        (
            "inertia_inverse",
            " B(q)⁻¹, NV × NV, as L⁻ᵀ D⁻¹ L⁻¹ from B factored leaves first, the base last.",
            function(Func::InertiaInverse, &minv),
            &[][..],
            1,
        ),
        (
            "inverse_dynamics_derivatives",
            " (∂τ/∂q, ∂τ/∂v), `d[i][j] = ∂τ_i/∂x_j` (∂τ/∂v̇ = B is `inertia`): the \
             q-derivatives in the tangent space, as Pinocchio's computeRNEADerivatives (the \
             base moved by q ⊕ δ: δ = [position, rotation] in the base frame, v held in the \
             base frame); friction's sgn(v) taken as constant. Forward-mode derivatives of \
             the graph of `inverse_dynamics`.",
            function(Func::InverseDynamicsDerivatives, &dtau),
            &["qd", "qdd"][..],
            2,
        ),
        (
            "forward_dynamics_derivatives",
            " (∂v̇/∂q, ∂v̇/∂v, ∂v̇/∂τ = B⁻¹) of the forward dynamics at v̇ = FD(q, v, τ), \
             `d[i][j] = ∂v̇_i/∂x_j`, q in the tangent space as Pinocchio's \
             computeABADerivatives: −B⁻¹ ∂τ/∂x at that v̇, from one factorisation of B.",
            function(Func::ForwardDynamicsDerivatives, &dfd),
            &["qd", "tau"][..],
            3,
        ),
    ];
    let (list, rows) = (
        |x: &[String]| format!("[{}]", x.join(", ")),
        |x: &[String]| {
            let r: Vec<String> = x
                .chunks(fm.nv)
                .map(|r| format!("[{}]", r.join(", ")))
                .collect();
            format!("[{}]", r.join(", "))
        },
    );
    let ty = e.ty.clone();
    let items = fns.iter().map(|(name, doc, f, args, matrices)| {
        let one = quote!([[#ty; NV]; NV]);
        let ret = match matrices {
            0 => quote!([#ty; NV]),
            1 => one,
            k => {
                let all = std::iter::repeat_n(one, *k);
                quote!((#(#all),*))
            }
        };
        let nn = fm.nv * fm.nv;
        let tuple = |x: &[String]| -> String {
            let m: Vec<String> = x.chunks(nn.max(1)).map(rows).collect();
            format!("({})", m.join(", "))
        };
        let layout: &dyn Fn(&[String]) -> String = match matrices {
            0 => &list,
            1 => &rows,
            _ => &tuple,
        };
        let nq = quote!(NQ);
        graph_function(&e, name, doc, f, args, &ret, &nq, &quote!(NV), layout)
    });
    let mut items: Vec<TokenStream> = items.collect();
    let fr = if robot.frames.is_empty() {
        None
    } else {
        let fr = crate::lower::named_frames::named_frames(&leaves, robot)?;
        items.extend(frame_items(&e, robot, &fr, &quote!(NQ), &quote!(NV), fm.nv));
        Some(fr)
    };
    let cg = crate::lower::named_frames::centroidal(&leaves, robot)?;
    items.extend(centroidal_items(&e, &cg, &quote!(NQ), &quote!(NV), fm.nv));
    // P, PB, PI, PIB, the regressors and the base-parameter map.
    if crate::lower::floating_regressor::FloatingRegressor::supported(robot) {
        let fr = crate::lower::floating_regressor::FloatingRegressor::new(robot, &values)?;
        items.extend(regressor::regressor_items(&e, &fr)?);
    }
    // (Contacts are frames too: `fr` is there.)
    if let (false, Some(fr)) = (robot.contacts.is_empty(), &fr) {
        let cd = crate::lower::contacts::contact_dynamics(robot, &fm, fr);
        items.extend(contact_items(
            &e,
            robot,
            &cd,
            &quote!(NQ),
            &quote!(NV),
            fm.nv,
        ));
    }
    // The configuration space's maps branch on the rotation angle: f64 in a generic module.
    items.push(match opts.scalar {
        Scalar::Generic => configuration_space(
            &Emitter {
                ty: quote!(f64),
                scalar: Scalar::F64,
                ..e
            },
            opts.math,
        ),
        _ => configuration_space(&e, opts.math),
    });
    if opts.runtime {
        items.push(floating_base_impl());
    }
    // The trig table: the joint angles are q[7 + i].
    let (lets, c, s) = e.trig_lets(7);
    // (`T::from_f64(- x)` of a generic module's offsets reads as a missing comma to clippy.)
    let generic_allow = e
        .generic()
        .then(|| quote!(#[allow(clippy::possible_missing_comma)]));
    let (def, imp, trig) = e.trig_decl();
    let joints = robot.joint_names();
    let fma = super::module::fma_helper(&e.ty, opts.fused());
    let nlit = Literal::usize_unsuffixed(n);
    let source = if opts.source.is_empty() {
        robot.file.clone()
    } else {
        opts.source.clone()
    };
    let mdoc = format!(
        " Floating-base dynamics of `{}` generated by dyngen from `{}`: a free-flyer and {n} \
         joints, in Pinocchio's conventions (q = [x, y, z, qx, qy, qz, qw, joints], v = [base \
         linear, angular velocity in the base frame, joint rates], τ = [base wrench in the \
         base frame, joint torques]).",
        robot.name,
        super::comment_text(&source),
    );
    Ok(quote! {
        #[doc = #mdoc]
        pub mod #module {
            /// Number of joints (the free-flyer not counted).
            pub const N: usize = #nlit;
            /// Size of q: the base position and unit quaternion, then the joints.
            pub const NQ: usize = 7 + N;
            /// Size of v, v̇ and τ: the base's six, then the joints.
            pub const NV: usize = 6 + N;
            /// The joints' names, in the order of q and v after the base (depth first from
            /// the root).
            pub const JOINTS: [&str; N] = [#(#joints),*];
            /// The configuration with the cosines and sines of the joint angles q[7 + i]
            /// (1 and 0 for prismatic joints), computed once and shared by the `*_with`
            /// functions.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct #def {
                /// The configuration q.
                pub q: [#ty; NQ],
                /// cos of each joint angle.
                pub c: [#ty; N],
                /// sin of each joint angle.
                pub s: [#ty; N],
            }
            #imp {
                /// Computes the table for the configuration `q`.
                #[allow(unused_parens, clippy::excessive_precision, clippy::approx_constant, clippy::unreadable_literal)]
                #generic_allow
                #[must_use]
                pub fn new(q: &[#ty; NQ]) -> #trig {
                    #(#lets)*
                    Trig { q: *q, c: [#(#c),*], s: [#(#s),*] }
                }
            }
            #fma
            #(#items)*
        }
    })
}

/// `impl ::dyngen_rt::FloatingBase<NQ, NV>` on a unit struct `Robot` by calls to the
/// generated functions of the same names (`runtime = true`; f64, or a generic module at f64).
fn floating_base_impl() -> TokenStream {
    let m = |name: &str, args: &[(&str, TokenStream)], ret: TokenStream| {
        let id = format_ident!("{}", name);
        let (decl, pass): (Vec<_>, Vec<_>) = args
            .iter()
            .map(|(a, ty)| {
                let a = format_ident!("{}", a);
                (quote!(#a: #ty), quote!(#a))
            })
            .unzip();
        quote! {
            #[inline]
            fn #id(&self, #(#decl),*) -> #ret {
                #id(#(#pass),*)
            }
        }
    };
    let (q, v) = (quote!(&[f64; NQ]), quote!(&[f64; NV]));
    let (vec, mat) = (quote!([f64; NV]), quote!([[f64; NV]; NV]));
    let methods = [
        m(
            "inverse_dynamics",
            &[("q", q.clone()), ("qd", v.clone()), ("qdd", v.clone())],
            vec.clone(),
        ),
        m("inertia", &[("q", q.clone())], mat.clone()),
        m("gravity", &[("q", q.clone())], vec.clone()),
        m(
            "nonlinear_effects",
            &[("q", q.clone()), ("qd", v.clone())],
            vec.clone(),
        ),
        m(
            "forward_dynamics",
            &[("q", q.clone()), ("qd", v.clone()), ("tau", v.clone())],
            vec.clone(),
        ),
        m("inertia_inverse", &[("q", q.clone())], mat.clone()),
        m(
            "inverse_dynamics_derivatives",
            &[("q", q.clone()), ("qd", v.clone()), ("qdd", v.clone())],
            quote!((#mat, #mat)),
        ),
        m(
            "forward_dynamics_derivatives",
            &[("q", q.clone()), ("qd", v.clone()), ("tau", v.clone())],
            quote!((#mat, #mat, #mat)),
        ),
        m("center_of_mass", &[("q", q.clone())], quote!([f64; 3])),
        m("com_jacobian", &[("q", q.clone())], quote!([[f64; NV]; 3])),
        m(
            "centroidal_momentum_matrix",
            &[("q", q.clone())],
            quote!([[f64; NV]; 6]),
        ),
        m(
            "centroidal_drift",
            &[("q", q.clone()), ("qd", v.clone())],
            quote!([f64; 6]),
        ),
        m(
            "integrate",
            &[("q", q.clone()), ("v", v.clone()), ("dt", quote!(f64))],
            quote!([f64; NQ]),
        ),
        m(
            "difference",
            &[("q0", q.clone()), ("q1", q)],
            quote!([f64; NV]),
        ),
    ];
    quote! {
        /// The robot as a value implementing `dyngen_rt::FloatingBase`.
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct Robot;
        #[allow(clippy::type_complexity)]
        impl ::dyngen_rt::FloatingBase<NQ, NV> for Robot {
            #(#methods)*
        }
    }
}

/// The named frames' items of a module ([`crate::lower::named_frames`]): `NF`, `FRAMES`,
/// `frame_placements` (world ← frame, 4 × 4 each), `frame_jacobians` (6 × `v`, linear rows
/// first, world-aligned at the frame's origin) and `frame_drifts` (J̇ v: the classical
/// acceleration of the origin and the angular acceleration at v̇ = 0), each with its `*_with`
/// form. `q` and `v` are the sizes' constant names (`NQ`/`NV`, or `N` for a fixed base).
pub(super) fn frame_items(
    e: &Emitter,
    robot: &Robot,
    (graph, outs): &(Graph, Vec<Id>),
    q: &TokenStream,
    v: &TokenStream,
    nv: usize,
) -> Vec<TokenStream> {
    let nf = robot.frames.len();
    let per = crate::lower::named_frames::per_frame(nv);
    let ty = &e.ty;
    let pick = |range: std::ops::Range<usize>| -> Function {
        let sel: Vec<Id> = (0..nf)
            .flat_map(|k| range.clone().map(move |i| outs[k * per + i]))
            .collect();
        let (g, o) = graph.substitute(&sel, |_| None);
        Function {
            func: Func::Jacobian,
            doc: String::new(),
            graph: g,
            outputs: o,
        }
    };
    let names: Vec<&str> = robot.frames.iter().map(|f| f.name.as_str()).collect();
    let nfl = Literal::usize_unsuffixed(nf);
    let list = |items: Vec<String>| format!("[{}]", items.join(", "));
    let (zero, one) = (e.lit_text(0.0), e.lit_text(1.0));
    let place = pick(0..12);
    let place_shape = |x: &[String]| {
        let row = |i: usize| {
            list(vec![
                x[3 + 3 * i].clone(),
                x[4 + 3 * i].clone(),
                x[5 + 3 * i].clone(),
                x[i].clone(),
            ])
        };
        list(vec![
            row(0),
            row(1),
            row(2),
            list(vec![zero.clone(), zero.clone(), zero.clone(), one.clone()]),
        ])
    };
    let jac = pick(12..12 + 6 * nv);
    let jac_shape = |x: &[String]| list(x.chunks(nv.max(1)).map(|r| list(r.to_vec())).collect());
    let drift = pick(12 + 6 * nv..per);
    let drift_shape = |x: &[String]| list(x.to_vec());
    let fns: [(&str, &str, &Function, bool, TokenStream); 3] = [
        (
            "frame_placements",
            " World ← each frame of `FRAMES` (4 × 4 homogeneous transforms).",
            &place,
            false,
            quote!([[[#ty; 4]; 4]; NF]),
        ),
        (
            "frame_jacobians",
            " Each frame's Jacobian: rows v (of its origin) then ω, world-aligned axes at the \
             frame's origin (Pinocchio's LOCAL_WORLD_ALIGNED), columns those of v.",
            &jac,
            false,
            quote!([[[#ty; #v]; 6]; NF]),
        ),
        (
            "frame_drifts",
            " Each frame's J̇ v: the classical acceleration of its origin and its angular \
             acceleration at v̇ = 0, world-aligned axes.",
            &drift,
            true,
            quote!([[#ty; 6]; NF]),
        ),
    ];
    let mut items = vec![quote! {
        /// Number of named frames.
        pub const NF: usize = #nfl;
        /// The named frames (URDF links), in the order of the frame functions' results.
        pub const FRAMES: [&str; NF] = [#(#names),*];
    }];
    for (k, (name, doc, f, takes_v, ret)) in fns.iter().enumerate() {
        let layout = |texts: &[String]| -> String {
            let frames: Vec<String> = match k {
                0 => texts.chunks(12).map(place_shape).collect(),
                1 => texts.chunks((6 * nv).max(1)).map(jac_shape).collect(),
                _ => texts.chunks(6).map(drift_shape).collect(),
            };
            list(frames)
        };
        let args: &[&str] = if *takes_v { &["qd"] } else { &[] };
        items.push(graph_function(e, name, doc, f, args, ret, q, v, &layout));
    }
    items
}

/// The contact items of a module ([`crate::lower::contacts`]): `NC`, `CONTACTS` and
/// `contact_dynamics(q, qd, tau) -> (v̇, λ)` with its `*_with` form.
pub(super) fn contact_items(
    e: &Emitter,
    robot: &Robot,
    (graph, outputs): &(Graph, Vec<Id>),
    q: &TokenStream,
    v: &TokenStream,
    nv: usize,
) -> Vec<TokenStream> {
    let ty = &e.ty;
    let names: Vec<&str> = robot
        .contacts
        .iter()
        .map(|&c| robot.frames[c].name.as_str())
        .collect();
    let nc = Literal::usize_unsuffixed(names.len());
    let f = Function {
        func: Func::ForwardDynamics,
        doc: String::new(),
        graph: graph.clone(),
        outputs: outputs.clone(),
    };
    let list = |items: Vec<String>| format!("[{}]", items.join(", "));
    let layout = |x: &[String]| -> String {
        let (a, l) = x.split_at(nv);
        let forces = l.chunks(3).map(|c| list(c.to_vec())).collect();
        format!("({}, {})", list(a.to_vec()), list(forces))
    };
    let doc = " The contact dynamics of the point contacts `CONTACTS`: (v̇, λ) with \
               B v̇ + h = τ + J_cᵀ λ and J_c v̇ + J̇_c v = 0 (each contact point does not \
               accelerate), J_c the contacts' linear Jacobian rows (world-aligned, at each \
               point) and λ the force on the robot at each point (world axes). By the Schur \
               complement of the KKT system on B's factorisation; not finite for redundant \
               contacts.";
    let ret = quote!(([#ty; #v], [[#ty; 3]; NC]));
    vec![
        quote! {
            /// Number of point contacts.
            pub const NC: usize = #nc;
            /// The point contacts (URDF links, also in `FRAMES`), in the order of the forces.
            pub const CONTACTS: [&str; NC] = [#(#names),*];
        },
        graph_function(
            e,
            "contact_dynamics",
            doc,
            &f,
            &["qd", "tau"],
            &ret,
            q,
            v,
            &layout,
        ),
    ]
}

/// A generated function (and its `*_with` form) of the graph `f`, its outputs laid out by
/// `layout` (their texts in order → the result expression), taking `q: &[T; q]` and the
/// arguments `args` (each `&[T; v]`: `qd`, `qdd`, `tau`).
#[allow(clippy::too_many_arguments)]
fn graph_function(
    e: &Emitter,
    name: &str,
    doc: &str,
    f: &Function,
    args: &[&str],
    ret: &TokenStream,
    q: &TokenStream,
    v: &TokenStream,
    layout: &dyn Fn(&[String]) -> String,
) -> TokenStream {
    let ty = &e.ty;
    let (decl, pass): (Vec<_>, Vec<_>) = args
        .iter()
        .map(|a| {
            let id = format_ident!("{}", a);
            (quote!(#id: &[#ty; #v]), quote!(#id))
        })
        .unzip();
    let result = |s: &crate::ir::text::Slots| -> TokenStream {
        let texts: Vec<String> = f
            .outputs
            .iter()
            .map(|&o| e.render(&f.graph, s, o, false).0)
            .collect();
        super::text_tokens(&layout(&texts))
    };
    let (tp, trig) = (e.tparam(), e.trig_ty());
    let body = e.body_with(
        f,
        &quote!(t: &#trig, #(#decl),*),
        &quote!(t, #(#pass),*),
        &result,
    );
    let (name, with) = (format_ident!("{}", name), format_ident!("{}_with", name));
    let allow = allow_attribute();
    let (ops, ops_trig) = (e.ops_doc(f, false), e.ops_doc(f, true));
    let doc_with = format!("{doc} With the trig table `t` of `Trig::new`.");
    let tuple = ret.to_string().starts_with('(');
    let complex = tuple.then(|| quote!(#[allow(clippy::type_complexity)]));
    quote! {
        #[doc = #doc_with]
        #[doc = ""]
        #[doc = #ops]
        #allow
        #complex
        #[must_use]
        pub fn #with #tp(t: &#trig, #(#decl),*) -> #ret {
            #body
        }
        #[doc = #doc]
        #[doc = ""]
        #[doc = #ops_trig]
        #complex
        #[must_use]
        pub fn #name #tp(q: &[#ty; #q], #(#decl),*) -> #ret {
            #with(&Trig::new(q), #(#pass),*)
        }
    }
}

/// The centroidal functions ([`crate::lower::named_frames::centroidal`]): `center_of_mass`
/// (world), `com_jacobian` (3 × `v`), `centroidal_momentum_matrix` (A_G, 6 × `v`, linear
/// rows first) and `centroidal_drift` (Ȧ_G v).
pub(super) fn centroidal_items(
    e: &Emitter,
    (graph, outs): &(Graph, Vec<Id>),
    q: &TokenStream,
    v: &TokenStream,
    nv: usize,
) -> Vec<TokenStream> {
    let ty = &e.ty;
    let pick = |range: std::ops::Range<usize>| -> Function {
        let (g, o) = graph.substitute(&outs[range], |_| None);
        Function {
            func: Func::Jacobian,
            doc: String::new(),
            graph: g,
            outputs: o,
        }
    };
    let list = |items: Vec<String>| format!("[{}]", items.join(", "));
    let rows = |x: &[String]| list(x.chunks(nv.max(1)).map(|r| list(r.to_vec())).collect());
    let flat = |x: &[String]| list(x.to_vec());
    /// One centroidal function: its name, doc, outputs, whether it takes v, its result type,
    /// and whether the result is a matrix (rows of `nv`).
    struct Spec<'a> {
        name: &'a str,
        doc: &'a str,
        outputs: std::ops::Range<usize>,
        takes_v: bool,
        ret: TokenStream,
        matrix: bool,
    }
    let specs = [
        Spec {
            name: "center_of_mass",
            doc: " The centre of mass of the moving bodies (world frame).",
            outputs: 0..3,
            takes_v: false,
            ret: quote!([#ty; 3]),
            matrix: false,
        },
        Spec {
            name: "com_jacobian",
            doc: " The Jacobian of the centre of mass (3 × NV, world axes).",
            outputs: 3..3 + 3 * nv,
            takes_v: false,
            ret: quote!([[#ty; #v]; 3]),
            matrix: true,
        },
        Spec {
            name: "centroidal_momentum_matrix",
            doc: " The centroidal momentum matrix A_G (6 × NV: linear momentum rows, then the \
                  angular momentum about the centre of mass; world axes).",
            outputs: 3 + 3 * nv..3 + 9 * nv,
            takes_v: false,
            ret: quote!([[#ty; #v]; 6]),
            matrix: true,
        },
        Spec {
            name: "centroidal_drift",
            doc: " Ȧ_G v, the rate of the centroidal momentum at v̇ = 0 (linear first).",
            outputs: 3 + 9 * nv..3 + 9 * nv + 6,
            takes_v: true,
            ret: quote!([#ty; 6]),
            matrix: false,
        },
    ];
    specs
        .iter()
        .map(|s| {
            let f = pick(s.outputs.clone());
            let layout: &dyn Fn(&[String]) -> String = if s.matrix { &rows } else { &flat };
            let args: &[&str] = if s.takes_v { &["qd"] } else { &[] };
            graph_function(e, s.name, s.doc, &f, args, &s.ret, q, v, layout)
        })
        .collect()
}

/// `integrate(q, v, dt)` and `difference(q0, q1)` on the free-flyer's configuration space, as
/// Pinocchio's: the base moves by the SE(3) exponential of the body twist v·dt (the
/// quaternion renormalised), the joints by q̇·dt; `difference` is the inverse (the SE(3)
/// logarithm of M0⁻¹ M1), joints q1 − q0. Series below 0.01 rad, where the closed forms of
/// V(ω) and its inverse cancel.
fn configuration_space(e: &Emitter, math: crate::codegen::Math) -> TokenStream {
    let ty = &e.ty;
    let f32 = e.scalar == Scalar::F32;
    let (sc, sq, at2) = match (math, f32) {
        (crate::codegen::Math::Std, _) => {
            (quote!(x.sin_cos()), quote!(x.sqrt()), quote!(y.atan2(x)))
        }
        (_, true) => (
            quote!(::libm::sincosf(x)),
            quote!(::libm::sqrtf(x)),
            quote!(::libm::atan2f(y, x)),
        ),
        _ => (
            quote!(::libm::sincos(x)),
            quote!(::libm::sqrt(x)),
            quote!(::libm::atan2(y, x)),
        ),
    };
    let small = if f32 { quote!(1e-3) } else { quote!(1e-6) };
    quote! {
        #[inline]
        #[allow(clippy::possible_missing_comma)]
        fn sin_cos(x: #ty) -> (#ty, #ty) {
            #sc
        }
        #[inline]
        #[allow(clippy::possible_missing_comma)]
        fn sqrt(x: #ty) -> #ty {
            #sq
        }
        #[inline]
        #[allow(clippy::possible_missing_comma)]
        fn atan2(y: #ty, x: #ty) -> #ty {
            #at2
        }
        #[inline]
        #[allow(clippy::possible_missing_comma)]
        fn cross3(a: [#ty; 3], b: [#ty; 3]) -> [#ty; 3] {
            [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        }
        /// a ⊗ b for quaternions (x, y, z, w).
        #[inline]
        #[allow(clippy::possible_missing_comma)]
        fn qmul(a: [#ty; 4], b: [#ty; 4]) -> [#ty; 4] {
            [
                a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
                a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
                a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
                a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
            ]
        }
        /// The quaternion rotating v: q v q*.
        #[inline]
        #[allow(clippy::possible_missing_comma)]
        fn qrot(q: [#ty; 4], v: [#ty; 3]) -> [#ty; 3] {
            let u = [q[0], q[1], q[2]];
            let t = cross3(u, v);
            let t = [2.0 * t[0], 2.0 * t[1], 2.0 * t[2]];
            let ut = cross3(u, t);
            [
                v[0] + q[3] * t[0] + ut[0],
                v[1] + q[3] * t[1] + ut[1],
                v[2] + q[3] * t[2] + ut[2],
            ]
        }
        /// The configuration reached from `q` by moving with `v` for `dt` (Pinocchio's
        /// `integrate(model, q, v * dt)`): the base by the SE(3) exponential of its body twist,
        /// the joints by q̇ dt.
        #[allow(clippy::possible_missing_comma)]
        #[must_use]
        pub fn integrate(q: &[#ty; NQ], v: &[#ty; NV], dt: #ty) -> [#ty; NQ] {
            let (lin, w) = (
                [v[0] * dt, v[1] * dt, v[2] * dt],
                [v[3] * dt, v[4] * dt, v[5] * dt],
            );
            let t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
            let t = sqrt(t2);
            // exp(ω) as a quaternion, and V(ω) = I + b [ω]× + c [ω]×² (series below 0.01 rad,
            // where the closed forms cancel).
            let (s, co) = sin_cos(0.5 * t);
            let k = if t < #small { 0.5 - t2 / 48.0 } else { s / t };
            let qe = [k * w[0], k * w[1], k * w[2], co];
            let (b, c) = if t < 0.01 {
                (
                    0.5 - t2 / 24.0 + t2 * t2 / 720.0,
                    1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0,
                )
            } else {
                let (st, ct) = sin_cos(t);
                ((1.0 - ct) / t2, (t - st) / (t2 * t))
            };
            let wl = cross3(w, lin);
            let wwl = cross3(w, wl);
            let p = [
                lin[0] + b * wl[0] + c * wwl[0],
                lin[1] + b * wl[1] + c * wwl[1],
                lin[2] + b * wl[2] + c * wwl[2],
            ];
            let q0 = [q[3], q[4], q[5], q[6]];
            let dp = qrot(q0, p);
            let mut r = qmul(q0, qe);
            let n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
            for x in &mut r {
                *x /= n;
            }
            let mut out = *q;
            for k in 0..3 {
                out[k] = q[k] + dp[k];
            }
            out[3..7].copy_from_slice(&r);
            for i in 0..N {
                out[7 + i] = q[7 + i] + v[6 + i] * dt;
            }
            out
        }
        /// The velocity that moves `q0` to `q1` in unit time (Pinocchio's
        /// `difference(model, q0, q1)`): the SE(3) logarithm of M0⁻¹ M1 for the base, q1 − q0
        /// for the joints.
        #[allow(clippy::possible_missing_comma)]
        #[must_use]
        pub fn difference(q0: &[#ty; NQ], q1: &[#ty; NQ]) -> [#ty; NV] {
            let a = [-q0[3], -q0[4], -q0[5], q0[6]];
            let mut r = qmul(a, [q1[3], q1[4], q1[5], q1[6]]);
            if r[3] < 0.0 {
                for x in &mut r {
                    *x = -*x;
                }
            }
            let p = qrot(a, [q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]]);
            let s = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
            let t = 2.0 * atan2(s, r[3]);
            let k = if s < #small { 2.0 / r[3] } else { t / s };
            let w = [k * r[0], k * r[1], k * r[2]];
            let t2 = t * t;
            // V⁻¹(ω) = I − ½ [ω]× + d [ω]×².
            let d = if t < 0.01 {
                1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
            } else {
                let (st, ct) = sin_cos(t);
                (1.0 - t * st / (2.0 * (1.0 - ct))) / t2
            };
            let wp = cross3(w, p);
            let wwp = cross3(w, wp);
            let mut out = [0.0; NV];
            for k in 0..3 {
                out[k] = p[k] - 0.5 * wp[k] + d * wwp[k];
                out[3 + k] = w[k];
            }
            for i in 0..N {
                out[6 + i] = q1[7 + i] - q0[7 + i];
            }
            out
        }
    }
}
