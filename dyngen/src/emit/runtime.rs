//! `impl dyngen_rt::Model<N>` for a generated module (`runtime = true`).

use crate::ir::{Arg, Dim, Func, Function, Lowered, Shape};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// A dimension of a `dyngen_rt::Model<N>` method's result (`N` or a literal).
pub(super) fn runtime_dim(d: Dim) -> TokenStream {
    match d {
        Dim::N => quote!(N),
        Dim::P => quote!(P),
        Dim::Pb => quote!(PB),
        Dim::Lit(k) => {
            let k = proc_macro2::Literal::usize_unsuffixed(k);
            quote!(#k)
        }
    }
}

/// `impl ::dyngen_rt::Model<N>` by calls to the generated functions of the same names.
pub(super) fn runtime_impl(lowered: &Lowered) -> TokenStream {
    let symbolic = !lowered.params.is_empty();
    let methods = Func::MODEL.iter().map(|&func| {
        let id = format_ident!("{}", func.name());
        let args = func.args();
        let ret = match func.shape() {
            Shape::Scalar => quote!(f64),
            Shape::Vector(d) => {
                let d = runtime_dim(d);
                quote!([f64; #d])
            }
            Shape::Matrix(r, c) => {
                let (r, c) = (runtime_dim(r), runtime_dim(c));
                quote!([[f64; #c]; #r])
            }
            Shape::Matrices(k, r, c) => {
                let (r, c) = (runtime_dim(r), runtime_dim(c));
                let ms = (0..k).map(|_| quote!([[f64; #c]; #r]));
                quote!((#(#ms),*))
            }
        };
        let names: Vec<Ident> = args
            .iter()
            .map(|a| {
                format_ident!(
                    "{}",
                    match a {
                        Arg::Q => "q",
                        Arg::Qd => "qd",
                        Arg::Qdd => "qdd",
                        Arg::Tau => "tau",
                        Arg::Pi => "pi",
                    }
                )
            })
            .collect();
        let pass_p = lowered
            .get(func)
            .is_some_and(Function::uses_params)
            .then(|| quote!(self,));
        quote! {
            #[inline]
            fn #id(&self, #(#names: &[f64; N]),*) -> #ret {
                #id(#pass_p #(#names),*)
            }
        }
    });
    let (target, unit) = if symbolic {
        (quote!(Params), quote!())
    } else {
        (
            quote!(Robot),
            quote! {
                /// The robot as a value implementing `dyngen_rt::Model` (all parameters folded in).
                #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
                pub struct Robot;
            },
        )
    };
    quote! {
        #unit
        impl ::dyngen_rt::Model<N> for #target {
            #(#methods)*
        }
    }
}
