//! The C++ convenience header `NAME.hpp` (`Lang::Cpp`): header-only wrappers over the C
//! functions in `namespace NAME`, taking and returning `std::array`s (matrices as arrays of
//! rows), and, where Eigen is included first (or `NAME_WITH_EIGEN` is defined), overloads
//! taking `Eigen::Ref` vectors and returning fixed-size Eigen matrices.

use super::items::Item;
use super::{c_comment, result_names, CEmitter};
use crate::ir::{Arg, Function, Lowered, Shape};
use std::fmt::Write as _;

/// A C function's signature for its wrappers: name, doc, inputs (name and size, `None` for a
/// scalar) and outputs (name and dimensions).
struct Sig {
    name: String,
    doc: String,
    inputs: Vec<(String, Option<usize>)>,
    outs: Vec<(String, Vec<usize>)>,
}

impl Sig {
    fn of(it: &Item, nq: usize, nv: usize) -> Sig {
        Sig {
            name: it.name.to_string(),
            doc: it.doc.clone(),
            inputs: [("q".to_string(), Some(nq))]
                .into_iter()
                .chain(it.args.iter().map(|a| (a.to_string(), Some(nv))))
                .collect(),
            outs: it
                .outs
                .iter()
                .map(|(n, d)| (n.to_string(), d.clone()))
                .collect(),
        }
    }
}

/// `std::array` nested as `dims`.
fn std_type(ty: &str, dims: &[usize]) -> String {
    dims.iter()
        .rev()
        .fold(ty.to_string(), |t, d| format!("std::array<{t}, {d}>"))
}

/// The Eigen type of an output: a vector, a matrix, or an array of matrices.
fn eigen_type(ty: &str, dims: &[usize]) -> String {
    match dims {
        [d] => format!("Eigen::Matrix<{ty}, {d}, 1>"),
        [r, c] => format!("Eigen::Matrix<{ty}, {r}, {c}>"),
        [k, r, c] => format!("std::array<Eigen::Matrix<{ty}, {r}, {c}>, {k}>"),
        _ => ty.to_string(),
    }
}

/// Nested loops copying the C array `from` of `dims` into `to` (indexed the same way).
fn copy_loops(dims: &[usize], from: &str, to: &str) -> String {
    let idx: String = (0..dims.len()).map(|i| format!("[i{i}]")).collect();
    let mut s = String::new();
    for (i, d) in dims.iter().enumerate() {
        let pad = "    ".repeat(i + 1);
        let _ = writeln!(s, "{pad}for (std::size_t i{i} = 0; i{i} < {d}; ++i{i}) {{");
    }
    let _ = writeln!(
        s,
        "{}{to}{idx} = {from}{idx};",
        "    ".repeat(dims.len() + 1)
    );
    for i in (0..dims.len()).rev() {
        let _ = writeln!(s, "{}}}", "    ".repeat(i + 1));
    }
    s
}

/// The wrappers of an item (or of `integrate`/`difference`): the `std::array` one and the
/// Eigen one.
fn sig_wrappers(e: &CEmitter<'_>, sig: &Sig) -> (String, String) {
    let ty = e.ty();
    let cname = format!("{}_{}", e.prefix, sig.name);
    let name = &sig.name;
    let (mut params, mut eparams, mut pass) = (Vec::new(), Vec::new(), Vec::new());
    for (n, d) in &sig.inputs {
        match d {
            Some(d) => {
                params.push(format!("const std::array<{ty}, {d}> &{n}"));
                eparams.push(format!(
                    "const Eigen::Ref<const Eigen::Matrix<{ty}, {d}, 1>> &{n}"
                ));
                pass.push(format!("{n}.data()"));
            }
            None => {
                params.push(format!("{ty} {n}"));
                eparams.push(format!("{ty} {n}"));
                pass.push(n.clone());
            }
        }
    }
    let doc = format!("/* {} */\n", c_comment(&sig.doc));
    let (params, eparams) = (params.join(", "), eparams.join(", "));
    let outs: Vec<String> = sig.outs.iter().map(|o| o.0.clone()).collect();
    let call = format!(
        "{cname}({});",
        pass.iter()
            .chain(&outs)
            .cloned()
            .collect::<Vec<_>>()
            .join(", ")
    );
    let decls: String = sig
        .outs
        .iter()
        .map(|(n, d)| {
            let dims: String = d.iter().map(|x| format!("[{x}]")).collect();
            format!("    {ty} {n}{dims};\n")
        })
        .collect();
    let same = sig.outs.windows(2).all(|w| w[0].1 == w[1].1);
    let k = sig.outs.len();
    // std::array: one result, an array of results of one shape, or a tuple.
    let types: Vec<String> = sig.outs.iter().map(|o| std_type(ty, &o.1)).collect();
    let ret = match (k, same) {
        (1, _) => types[0].clone(),
        (_, true) => format!("std::array<{}, {k}>", types[0]),
        _ => format!("std::tuple<{}>", types.join(", ")),
    };
    let mut copies = String::new();
    for (m, (n, d)) in sig.outs.iter().enumerate() {
        let to = match (k, same) {
            (1, _) => "out".to_string(),
            (_, true) => format!("out[{m}]"),
            _ => format!("std::get<{m}>(out)"),
        };
        copies.push_str(&copy_loops(d, n, &to));
    }
    let std_fn = format!(
        "{doc}inline {ret} {name}({params})\n{{\n{decls}    {ret} out;\n    {call}\n{copies}    return out;\n}}\n\n"
    );
    // Eigen: the same, each result an Eigen vector, matrix or array of matrices.
    let etypes: Vec<String> = sig.outs.iter().map(|o| eigen_type(ty, &o.1)).collect();
    let eret = match (k, same) {
        (1, _) => etypes[0].clone(),
        (_, true) => format!("std::array<{}, {k}>", etypes[0]),
        _ => format!("std::tuple<{}>", etypes.join(", ")),
    };
    let mut fill = String::new();
    for (m, (n, d)) in sig.outs.iter().enumerate() {
        let to = match (k, same) {
            (1, _) => "out".to_string(),
            (_, true) => format!("out[{m}]"),
            _ => format!("std::get<{m}>(out)"),
        };
        let map = |r: usize, c: usize, at: &str| {
            let order = if c > 1 { ", Eigen::RowMajor" } else { "" };
            format!("Eigen::Map<const Eigen::Matrix<{ty}, {r}, {c}{order}>>({at})")
        };
        let _ = match d.as_slice() {
            [r] => writeln!(fill, "    {to} = {};", map(*r, 1, n)),
            [r, c] => writeln!(fill, "    {to} = {};", map(*r, *c, &format!("&{n}[0][0]"))),
            [kk, r, c] => writeln!(
                fill,
                "    for (std::size_t i = 0; i < {kk}; ++i) {{\n        {to}[i] = {};\n    }}",
                map(*r, *c, &format!("&{n}[i][0][0]"))
            ),
            _ => Ok(()),
        };
    }
    let eigen_fn = format!(
        "{doc}inline {eret} {name}({eparams})\n{{\n{decls}    {eret} out;\n    {call}\n{fill}    return out;\n}}\n\n"
    );
    (std_fn, eigen_fn)
}

/// An input's name and size.
fn input(e: &CEmitter<'_>, a: Arg) -> (&'static str, usize) {
    (a.name(), e.len(a.dim()))
}

/// The wrappers of one function: the `std::array` one, and the Eigen one (separately).
fn wrappers(e: &CEmitter<'_>, f: &Function) -> (String, String) {
    let ty = e.ty();
    let cname = e.name(f.func);
    let name = f.name();
    let mut params = Vec::new();
    let mut eparams = Vec::new();
    let mut pass = Vec::new();
    if f.uses_params() {
        params.push(format!("const {}_params &p", e.prefix));
        eparams.push(format!("const {}_params &p", e.prefix));
        pass.push("&p".to_string());
    }
    for &a in f.args() {
        let (n, d) = input(e, a);
        params.push(format!("const std::array<{ty}, {d}> &{n}"));
        eparams.push(format!(
            "const Eigen::Ref<const Eigen::Matrix<{ty}, {d}, 1>> &{n}"
        ));
        pass.push(format!("{n}.data()"));
    }
    let doc = format!("/* {} */\n", c_comment(&f.doc));
    let (rows, cols, count) = match f.shape() {
        Shape::Scalar => (1, 1, 0),
        Shape::Vector(d) => (e.len(d), 1, 0),
        Shape::Matrix(r, c) => (e.len(r), e.len(c), 1),
        Shape::Matrices(k, r, c) => (e.len(r), e.len(c), k),
    };
    let (params, eparams) = (params.join(", "), eparams.join(", "));
    let call = |outs: &[String]| {
        let mut all = pass.clone();
        all.extend(outs.iter().cloned());
        format!("{cname}({});", all.join(", "))
    };
    let std_fn;
    let eigen_fn;
    // An Eigen matrix of the result's shape (row-major storage is not allowed for one column).
    let emat = format!("Eigen::Matrix<{ty}, {rows}, {cols}>");
    let emap = |v: &str| {
        let order = if cols > 1 { ", Eigen::RowMajor" } else { "" };
        format!("Eigen::Map<const Eigen::Matrix<{ty}, {rows}, {cols}{order}>>(&{v}[0][0])")
    };
    match (f.shape(), count) {
        (Shape::Scalar, _) => {
            std_fn = format!(
                "{doc}inline {ty} {name}({params})\n{{\n    {ty} y[1];\n    {}\n    return y[0];\n}}\n\n",
                call(&["y".to_string()])
            );
            eigen_fn = format!(
                "{doc}inline {ty} {name}({eparams})\n{{\n    {ty} y[1];\n    {}\n    return y[0];\n}}\n\n",
                call(&["y".to_string()])
            );
        }
        (Shape::Vector(_), _) => {
            std_fn = format!(
                "{doc}inline std::array<{ty}, {rows}> {name}({params})\n{{\n    std::array<{ty}, {rows}> y;\n    {}\n    return y;\n}}\n\n",
                call(&["y.data()".to_string()])
            );
            eigen_fn = format!(
                "{doc}inline {emat} {name}({eparams})\n{{\n    {emat} y;\n    {}\n    return y;\n}}\n\n",
                call(&["y.data()".to_string()])
            );
        }
        (_, 1) => {
            let m = format!("std::array<std::array<{ty}, {cols}>, {rows}>");
            std_fn = format!(
                "{doc}inline {m} {name}({params})\n{{\n    {ty} Y[{rows}][{cols}];\n    {m} out;\n    {}\n    for (std::size_t i = 0; i < {rows}; ++i) {{\n        for (std::size_t j = 0; j < {cols}; ++j) {{\n            out[i][j] = Y[i][j];\n        }}\n    }}\n    return out;\n}}\n\n",
                call(&["Y".to_string()])
            );
            eigen_fn = format!(
                "{doc}inline {emat} {name}({eparams})\n{{\n    {ty} Y[{rows}][{cols}];\n    {}\n    return {};\n}}\n\n",
                call(&["Y".to_string()]),
                emap("Y")
            );
        }
        (_, k) => {
            let names = result_names(f.func, k);
            let m = format!("std::array<std::array<{ty}, {cols}>, {rows}>");
            let decls: String = names
                .iter()
                .map(|n| format!("    {ty} {n}[{rows}][{cols}];\n"))
                .collect();
            let outs: Vec<String> = names.iter().map(|n| n.to_string()).collect();
            let copies: String = names
                .iter()
                .enumerate()
                .map(|(r, n)| {
                    format!(
                        "    for (std::size_t i = 0; i < {rows}; ++i) {{\n        for (std::size_t j = 0; j < {cols}; ++j) {{\n            out[{r}][i][j] = {n}[i][j];\n        }}\n    }}\n"
                    )
                })
                .collect();
            std_fn = format!(
                "{doc}inline std::array<{m}, {k}> {name}({params})\n{{\n{decls}    std::array<{m}, {k}> out;\n    {}\n{copies}    return out;\n}}\n\n",
                call(&outs)
            );
            let maps: Vec<String> = names.iter().map(|n| emap(n)).collect();
            eigen_fn = format!(
                "{doc}inline std::array<{emat}, {k}> {name}({eparams})\n{{\n{decls}    {}\n    return {{{{{}}}}};\n}}\n\n",
                call(&outs),
                maps.join(", ")
            );
        }
    }
    (std_fn, eigen_fn)
}

/// The C++ header over `NAME.h`: the wrappers of the [`Func`](crate::ir::Func) table's
/// functions and of `extra` (the frames', centroidal and contact items); a free-flyer's
/// (`floating`: NQ, NV) has no table but items, `integrate` and `difference`.
pub(super) fn header(
    e: &CEmitter<'_>,
    lowered: &Lowered,
    source: &str,
    extra: &[Item],
    floating: Option<(usize, usize)>,
) -> String {
    let (m, upper) = (&e.prefix, e.prefix.to_uppercase());
    let (nq, nv) = floating.unwrap_or((lowered.n, lowered.n));
    let mixed = extra
        .iter()
        .any(|it| it.outs.windows(2).any(|w| w[0].1 != w[1].1));
    let tuple = if mixed { "#include <tuple>\n" } else { "" };
    let mut h = format!(
        "/* @generated by dyngen from {} — do not edit */
/* C++ convenience wrappers over the C functions of `{m}.h` (compile and link `{m}.c`):
   `{m}::inverse_dynamics(q, qd, qdd)` and the others take and return std::array (a matrix as
   an array of rows); with Eigen included first (or {upper}_WITH_EIGEN defined), overloads take
   Eigen vectors (`Eigen::Ref`) and return fixed-size Eigen matrices. */
#ifndef {upper}_HPP
#define {upper}_HPP

#include <array>
#include <cstddef>
{tuple}
#if defined({upper}_WITH_EIGEN) && !defined(EIGEN_WORLD_VERSION)
#include <Eigen/Core>
#endif

#include \"{m}.h\"

namespace {m} {{

",
        c_comment(source),
    );
    if floating.is_some() {
        let _ = write!(
            h,
            "/* Number of joints (the free-flyer not counted), sizes of q and of v. */
constexpr std::size_t N = {};
constexpr std::size_t NQ = {nq};
constexpr std::size_t NV = {nv};

",
            lowered.n
        );
    } else {
        let _ = write!(
            h,
            "/* Number of joints, of standard and of base parameters. */
constexpr std::size_t N = {};
constexpr std::size_t P = {};
constexpr std::size_t PB = {};

",
            lowered.n, lowered.p, lowered.pb
        );
        if !extra.is_empty() {
            let _ = write!(
                h,
                "/* Sizes of q and of v (a fixed base: N). */
constexpr std::size_t NQ = N;
constexpr std::size_t NV = N;

"
            );
        }
    }
    let mut eigen = String::new();
    let funcs = lowered.functions.iter().chain(
        [&lowered.pi, &lowered.pib]
            .into_iter()
            .filter(|f| f.uses_params()),
    );
    for f in funcs {
        let (s, eg) = wrappers(e, f);
        h.push_str(&s);
        // Without an array argument the two overloads would be one signature.
        if !f.args().is_empty() {
            eigen.push_str(&eg);
        }
    }
    let mut sigs: Vec<Sig> = extra.iter().map(|it| Sig::of(it, nq, nv)).collect();
    if floating.is_some() {
        sigs.push(Sig {
            name: "integrate".to_string(),
            doc: "The configuration reached from `q` by moving with `v` for `dt`.".to_string(),
            inputs: vec![
                ("q".to_string(), Some(nq)),
                ("v".to_string(), Some(nv)),
                ("dt".to_string(), None),
            ],
            outs: vec![("y".to_string(), vec![nq])],
        });
        sigs.push(Sig {
            name: "difference".to_string(),
            doc: "The velocity that moves `q0` to `q1` in unit time.".to_string(),
            inputs: vec![("q0".to_string(), Some(nq)), ("q1".to_string(), Some(nq))],
            outs: vec![("y".to_string(), vec![nv])],
        });
    }
    for sig in &sigs {
        let (s, eg) = sig_wrappers(e, sig);
        h.push_str(&s);
        eigen.push_str(&eg);
    }
    let _ = write!(
        h,
        "#if defined(EIGEN_WORLD_VERSION)\n\n{eigen}#endif /* EIGEN_WORLD_VERSION */\n\n}} /* namespace {m} */\n\n#endif /* {upper}_HPP */\n"
    );
    h
}
