//! The C++ convenience header `NAME.hpp` (`Lang::Cpp`): header-only wrappers over the C
//! functions in `namespace NAME`, taking and returning `std::array`s (matrices as arrays of
//! rows), and, where Eigen is included first (or `NAME_WITH_EIGEN` is defined), overloads
//! taking `Eigen::Ref` vectors and returning fixed-size Eigen matrices.

use super::{c_comment, result_names, CEmitter};
use crate::ir::{Arg, Function, Lowered, Shape};
use std::fmt::Write as _;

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

/// The C++ header over `NAME.h`.
pub(super) fn header(e: &CEmitter<'_>, lowered: &Lowered, source: &str) -> String {
    let (m, upper) = (&e.prefix, e.prefix.to_uppercase());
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

#if defined({upper}_WITH_EIGEN) && !defined(EIGEN_WORLD_VERSION)
#include <Eigen/Core>
#endif

#include \"{m}.h\"

namespace {m} {{

/* Number of joints, of standard and of base parameters. */
constexpr std::size_t N = {};
constexpr std::size_t P = {};
constexpr std::size_t PB = {};

",
        c_comment(source),
        lowered.n,
        lowered.p,
        lowered.pb
    );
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
    let _ = write!(
        h,
        "#if defined(EIGEN_WORLD_VERSION)\n\n{eigen}#endif /* EIGEN_WORLD_VERSION */\n\n}} /* namespace {m} */\n\n#endif /* {upper}_HPP */\n"
    );
    h
}
