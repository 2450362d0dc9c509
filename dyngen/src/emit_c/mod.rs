//! The C emitter: a [`Lowered`] model as a C99 header `NAME.h` and source `NAME.c` (and, for
//! `Lang::Cpp`, a header-only C++ convenience header `NAME.hpp` over them, `cpp.rs`).
//!
//! The same functions as the Rust module, from the same graphs, with the same names prefixed
//! by the module name (`puma560_inverse_dynamics`), the same argument order and the same
//! operations in the same order ([`crate::ir::text`]): inputs `const double q[N]` first
//! (`const NAME_params *p` in front when the model has run-time parameters), the
//! caller-provided outputs last, one array per result (`double y[N]`, `double Y[N][M]`,
//! row-major as the Rust module's arrays). No allocation, no mutable globals, no recursion,
//! `<math.h>` only. The joint trig table is `NAME_trig`, computed by `NAME_trig_new` with
//! libm's `sin`/`cos`, or, with `DYNGEN_RUST_TRIG` defined, with the C twin of the Rust
//! module's `sin_cos_all` (f64), so that a C function and its Rust twin agree to the last bit
//! when the C compiler does not contract `a * b + c` into fused multiply-adds
//! (`-ffp-contract=off`, the default of gcc in `-std=c99`).

mod cpp;
mod floating;
mod items;
mod names;
mod trig;

use crate::codegen::{File, Lang, Scalar};
use crate::config::Config;
use crate::emit::{check_constants, comment_text, limits::limit_values};
use crate::error::{Error, Result};
use crate::ir::graph::Id;
use crate::ir::graph::Input;
use crate::ir::text::{part_slots, render, slots_read, Slots, Spelling};
use crate::ir::{Arg, Dim, Func, Function, Lowered, Shape};
use crate::robot::Robot;
use names::{c_comment, c_string, field_name};
use std::fmt::Write as _;
use trig::sin_cos_all;

pub(crate) use floating::files as floating_files;

struct CEmitter<'a> {
    lowered: &'a Lowered,
    scalar: Scalar,
    /// The module name, the prefix of every global name.
    prefix: String,
    /// The C field name of each parameter.
    fields: Vec<String>,
    /// The length of q in the trig table (`N`, or a free-flyer's `7 + N`).
    nq: usize,
    /// Where joint i's coordinate sits in q (`q[qoff + i]`: 0, or 7 for a free-flyer).
    qoff: usize,
}

impl Spelling for CEmitter<'_> {
    fn lit(&self, x: f64) -> String {
        self.lit(x)
    }

    fn input(&self, i: Input) -> String {
        match i {
            Input::Cos(k) => format!("t->c[{k}]"),
            Input::Sin(k) => format!("t->s[{k}]"),
            Input::Q(k) => format!("t->q[{k}]"),
            Input::Qd(k) => format!("qd[{k}]"),
            Input::Qdd(k) => format!("qdd[{k}]"),
            Input::Tau(k) => format!("tau[{k}]"),
            Input::Pi(k) => format!("pi[{k}]"),
            Input::Sgn(k) => format!("{}_sgn(qd[{k}])", self.prefix),
            Input::Param(k) => format!("p->{}", self.fields[k as usize]),
        }
    }

    fn sqrt(&self, arg: &dyn Fn(u8) -> String) -> String {
        format!("{}({})", self.math("sqrt"), arg(0))
    }
}

/// The spelling of one function's body: the module's, a slot computed and read within one
/// part written as the local `vK`, the others as the shared array's `v[K]`.
struct BodySpelling<'a> {
    e: &'a CEmitter<'a>,
    local: Vec<bool>,
}

impl Spelling for BodySpelling<'_> {
    fn lit(&self, x: f64) -> String {
        self.e.lit(x)
    }

    fn input(&self, i: Input) -> String {
        Spelling::input(self.e, i)
    }

    fn sqrt(&self, arg: &dyn Fn(u8) -> String) -> String {
        Spelling::sqrt(self.e, arg)
    }

    fn slot(&self, k: usize) -> String {
        if self.local[k] {
            format!("v{k}")
        } else {
            format!("v[{k}]")
        }
    }
}

impl CEmitter<'_> {
    /// The scalar type.
    fn ty(&self) -> &'static str {
        match self.scalar {
            Scalar::F32 => "float",
            Scalar::F64 | Scalar::Generic => "double",
        }
    }

    /// A `<math.h>` function of the scalar type (`sinf` for `float`).
    fn math(&self, f: &str) -> String {
        match self.scalar {
            Scalar::F32 => format!("{f}f"),
            Scalar::F64 | Scalar::Generic => f.to_string(),
        }
    }

    /// A literal of the scalar type: the shortest digits that round-trip (`0.4318`, `1e-7`,
    /// `1.0`), `f`-suffixed for `float`, a negative one with a separate `-` in front.
    fn lit(&self, x: f64) -> String {
        let l = match self.scalar {
            Scalar::F64 | Scalar::Generic => format!("{:?}", x.abs()),
            Scalar::F32 => format!("{:?}f", x.abs() as f32),
        };
        if x < 0.0 {
            format!("- {l}")
        } else {
            l
        }
    }

    /// A constant of a table: a literal, or ±`HUGE_VAL` for an infinite limit.
    fn table_lit(&self, x: f64) -> String {
        let inf = match self.scalar {
            Scalar::F32 => "HUGE_VALF",
            Scalar::F64 | Scalar::Generic => "HUGE_VAL",
        };
        if x == f64::INFINITY {
            inf.to_string()
        } else if x == f64::NEG_INFINITY {
            format!("-{inf}")
        } else {
            self.lit(x).replace("- ", "-")
        }
    }

    fn len(&self, d: Dim) -> usize {
        self.lowered.len(d)
    }

    fn name(&self, f: Func) -> String {
        format!("{}_{}", self.prefix, f.name())
    }

    /// The declarations of a function's outputs: one array per result, `[rows][cols]` for a
    /// matrix, `restrict`ed through the header's macro.
    fn outputs(&self, f: Func) -> Vec<String> {
        let (ty, r) = (self.ty(), self.restrict());
        match f.shape() {
            Shape::Scalar => vec![format!("{ty} y[{r}1]")],
            Shape::Vector(d) => vec![format!("{ty} y[{r}{}]", self.len(d))],
            Shape::Matrix(a, b) => vec![format!("{ty} Y[{r}{}][{}]", self.len(a), self.len(b))],
            Shape::Matrices(k, a, b) => result_names(f, k)
                .iter()
                .map(|n| format!("{ty} {n}[{r}{}][{}]", self.len(a), self.len(b)))
                .collect(),
        }
    }

    /// The output arrays' names with the row-major writing of output `k` (`Y[1][2]`).
    fn output_entry(&self, f: Func, k: usize) -> String {
        match f.shape() {
            Shape::Scalar => "y[0]".to_string(),
            Shape::Vector(_) => format!("y[{k}]"),
            Shape::Matrix(_, c) => {
                let c = self.len(c).max(1);
                format!("Y[{}][{}]", k / c, k % c)
            }
            Shape::Matrices(n, r, c) => {
                let (size, c) = ((self.len(r) * self.len(c)).max(1), self.len(c).max(1));
                let (m, e) = (k / size, k % size);
                format!("{}[{}][{}]", result_names(f, n)[m], e / c, e % c)
            }
        }
    }

    /// `PREFIX_RESTRICT ` (restrict in C, nothing in C++).
    fn restrict(&self) -> String {
        format!("{}_RESTRICT ", self.prefix.to_uppercase())
    }

    /// An input argument's declaration.
    fn arg(&self, a: Arg) -> String {
        format!("const {} {}[{}]", self.ty(), a.name(), self.len(a.dim()))
    }

    /// The operation counts, as the Rust module's doc comment gives them.
    fn ops_doc(&self, f: &Function, with_trig: bool) -> String {
        let call = format!("{}_trig_new", self.prefix);
        f.ops_text(with_trig.then_some((self.lowered.sincos(), call.as_str())))
    }

    /// A function's signatures: `(with, plain)`, the first taking the trig table where the
    /// function reads `q` (`NAME_f_with(t, …)`), else `None` and the one signature.
    fn signatures(&self, f: &Function) -> (Option<String>, String) {
        let mut lead = Vec::new();
        if f.uses_params() {
            lead.push(format!("const {}_params *p", self.prefix));
        }
        let outs = self.outputs(f.func);
        let join = |mut v: Vec<String>| {
            v.extend(outs.iter().cloned());
            if v.is_empty() {
                "void".to_string()
            } else {
                v.join(", ")
            }
        };
        let all: Vec<String> = f.args().iter().map(|a| self.arg(*a)).collect();
        let plain = format!(
            "void {}({})",
            self.name(f.func),
            join(lead.iter().cloned().chain(all).collect())
        );
        if f.args().contains(&Arg::Q) {
            let rest = f
                .args()
                .iter()
                .filter(|a| **a != Arg::Q)
                .map(|a| self.arg(*a));
            let with = format!(
                "void {}_with({})",
                self.name(f.func),
                join(
                    lead.iter()
                        .cloned()
                        .chain([format!("const {}_trig *t", self.prefix)])
                        .chain(rest)
                        .collect()
                )
            );
            (Some(with), plain)
        } else {
            (None, plain)
        }
    }

    /// The names of a body's parameters (`p`, `t`, the inputs, the outputs), for `(void)x;`.
    fn param_names(f: &Function, with: bool) -> Vec<&'static str> {
        let mut v = Vec::new();
        if f.uses_params() {
            v.push("p");
        }
        if with {
            v.push("t");
        }
        for a in f.args() {
            if !(with && *a == Arg::Q) {
                v.push(a.name());
            }
        }
        v
    }

    /// Whether the live graph of `f` reads the argument `name`.
    fn reads(f: &Function, name: &str) -> bool {
        f.graph.uses(&f.outputs, |i| match name {
            "p" => matches!(i, Input::Param(_)),
            "t" => matches!(i, Input::Cos(_) | Input::Sin(_) | Input::Q(_)),
            "qd" => matches!(i, Input::Qd(_) | Input::Sgn(_)),
            "qdd" => matches!(i, Input::Qdd(_)),
            "tau" => matches!(i, Input::Tau(_)),
            "pi" => matches!(i, Input::Pi(_)),
            _ => false,
        })
    }

    /// The body of a function (its graph, `with` the trig table `t`): the shared values in
    /// the scratch array `v` (split into parts as [`part_slots`] says, as the Rust emitter splits them), then each output.
    /// Returns the parts (functions to define first) and the body.
    fn body(
        &self,
        f: &Function,
        fname: &str,
        names: &[&str],
        decl: &str,
        pass: &str,
        entry: &dyn Fn(usize) -> String,
    ) -> (String, String) {
        let s = Slots::of(f);
        let ty = self.ty();
        let mut parts = String::new();
        let mut body = String::new();
        for &n in names {
            if !Self::reads(f, n) {
                let _ = writeln!(body, "    (void){n};");
            }
        }
        // A slot read only in the part that computes it is a local `const` (the compilers'
        // alias analysis walks every store to an array: 27 of gcc's 99 s on a 20-joint
        // module); the others are entries of the array `v` that the parts share.
        let len = part_slots(s.count);
        let split = s.count > len;
        let mut local = vec![true; s.count];
        if split {
            let mut reads = Vec::new();
            for i in (0..s.slot.len()).filter(|&i| s.slot[i] != usize::MAX) {
                reads.clear();
                slots_read(&f.graph, &s, Id::from_index(i), true, &mut reads);
                for &k in &reads {
                    if k / len != s.slot[i] / len {
                        local[k] = false;
                    }
                }
            }
            for &o in &f.outputs {
                reads.clear();
                slots_read(&f.graph, &s, o, false, &mut reads);
                for &k in &reads {
                    local[k] = false;
                }
            }
        }
        let sp = BodySpelling { e: self, local };
        let assigns: Vec<String> = (0..s.slot.len())
            .filter(|&i| s.slot[i] != usize::MAX)
            .map(|i| {
                let (e, _) = render(&sp, &f.graph, &s, Id::from_index(i), true);
                let k = s.slot[i];
                if sp.local[k] {
                    format!("    const {ty} v{k} = {e};\n")
                } else {
                    format!("    v[{k}] = {e};\n")
                }
            })
            .collect();
        if split {
            let _ = writeln!(body, "    {ty} v[{}];", s.count);
            let upper = self.prefix.to_uppercase();
            for (k, part) in assigns.chunks(len).enumerate() {
                let name = format!("{fname}_part{k}");
                let voids: String = decl_names(decl)
                    .iter()
                    .map(|n| format!("    (void){n};\n"))
                    .collect();
                let _ = write!(
                    parts,
                    "{upper}_NOINLINE static void {name}({ty} v[{}], {decl})\n{{\n    (void)v;\n{voids}{}}}\n\n",
                    s.count,
                    part.concat()
                );
                let _ = writeln!(body, "    {name}(v, {pass});");
            }
        } else {
            body.push_str(&assigns.concat());
        }
        for (k, &o) in f.outputs.iter().enumerate() {
            let (e, _) = render(&sp, &f.graph, &s, o, false);
            let _ = writeln!(body, "    {} = {e};", entry(k));
        }
        (parts, body)
    }

    /// The doc comment of a function (`with`: its trig-table variant).
    fn doc(&self, f: &Function, with: bool) -> String {
        let mut d = format!("/* {}", c_comment(&f.doc));
        if with {
            let _ = write!(
                d,
                " With the joint trig table `t` computed once by `{}_trig_new`.",
                self.prefix
            );
        }
        let outs = match f.shape() {
            Shape::Matrices(k, ..) => format!(
                " Results: {}, each row-major.",
                result_names(f.func, k).join(", ")
            ),
            Shape::Matrix(..) => " Result: Y, row-major.".to_string(),
            Shape::Vector(_) | Shape::Scalar => " Result: y.".to_string(),
        };
        d.push_str(&outs);
        let _ = write!(
            d,
            "\n   {} */\n",
            self.ops_doc(f, !with && f.args().contains(&Arg::Q))
        );
        d
    }

    /// A function's declarations (header) and definitions (source).
    fn function(&self, f: &Function) -> (String, String) {
        let (with, plain) = self.signatures(f);
        let mut h = String::new();
        let mut c = String::new();
        let p_pass = if f.uses_params() { "p, " } else { "" };
        match with {
            Some(with) => {
                let inner: Vec<String> = f
                    .args()
                    .iter()
                    .filter(|a| **a != Arg::Q)
                    .map(|a| self.arg(*a))
                    .collect();
                let mut decl = Vec::new();
                if f.uses_params() {
                    decl.push(format!("const {}_params *p", self.prefix));
                }
                decl.push(format!("const {}_trig *t", self.prefix));
                decl.extend(inner);
                let decl = decl.join(", ");
                let pass = decl_names(&decl).join(", ");
                let names = Self::param_names(f, true);
                let entry = |k: usize| self.output_entry(f.func, k);
                let (parts, body) = self.body(f, &self.name(f.func), &names, &decl, &pass, &entry);
                let _ = writeln!(h, "{}{with};", self.doc(f, true));
                let _ = write!(h, "{}{plain};\n\n", self.doc(f, false));
                let rest: Vec<&str> = Self::param_names(f, false)
                    .into_iter()
                    .filter(|n| *n != "p" && *n != "q")
                    .collect();
                let outs: Vec<&str> = match f.shape() {
                    Shape::Matrices(k, ..) => result_names(f.func, k).to_vec(),
                    Shape::Matrix(..) => vec!["Y"],
                    _ => vec!["y"],
                };
                let args: Vec<&str> = rest.into_iter().chain(outs).collect();
                let _ = write!(c, "{parts}{with}\n{{\n{body}}}\n\n");
                let fill = self.plain_fill(f);
                let _ = write!(
                    c,
                    "{plain}\n{{\n    {}_trig t;\n{fill}    {}_with({p_pass}&t, {});\n}}\n\n",
                    self.prefix,
                    self.name(f.func),
                    args.join(", ")
                );
            }
            None => {
                let mut decl = Vec::new();
                if f.uses_params() {
                    decl.push(format!("const {}_params *p", self.prefix));
                }
                decl.extend(f.args().iter().map(|a| self.arg(*a)));
                let decl = decl.join(", ");
                let pass = decl_names(&decl).join(", ");
                let names = Self::param_names(f, false);
                let entry = |k: usize| self.output_entry(f.func, k);
                let (parts, body) = self.body(f, &self.name(f.func), &names, &decl, &pass, &entry);
                let _ = write!(h, "{}{plain};\n\n", self.doc(f, false));
                let _ = write!(c, "{parts}{plain}\n{{\n{body}}}\n\n");
            }
        }
        (h, c)
    }

    /// The statements of a plain variant that fill its local trig table `t` from `q`: only
    /// the entries that the function reads (the sines and cosines of the joints it depends
    /// on), as its `_with` body reads them; the whole table where it reads none, so that no
    /// compiler sees it unset.
    fn plain_fill(&self, f: &Function) -> String {
        let g = &f.graph;
        let trig = |i: usize| {
            let i = i as u32;
            g.uses(&f.outputs, |x| x == Input::Cos(i) || x == Input::Sin(i))
        };
        let qs = |i: usize| g.uses(&f.outputs, |x| x == Input::Q(i as u32));
        if (0..self.lowered.n).any(trig) || (0..self.nq).any(qs) {
            self.trig_fill("t.", &trig, &qs)
        } else {
            format!("    {}_trig_new(q, &t);\n", self.prefix)
        }
    }

    /// `NAME_trig_new`: q copied, the cosines and sines of θ_i = q_i + offset_i (1 and 0 for a
    /// prismatic joint). `double`: libm's `sin` and `cos` (which gcc pairs into `sincos`), or,
    /// where `DYNGEN_RUST_TRIG` is defined, all together by `NAME_sin_cos_all`, the Rust
    /// module's kernel, for the Rust module's bits; `float`: `sinf`/`cosf` per joint, as the
    /// Rust module's `f32::sin_cos`.
    fn trig_new(&self) -> String {
        let lw = self.lowered;
        let (ty, nq, p) = (self.ty(), self.nq, &self.prefix);
        let _ = lw;
        let body = self.trig_fill("t->", &|_| true, &|_| true);
        format!("void {p}_trig_new(const {ty} q[{nq}], {p}_trig *t)\n{{\n{body}}}\n\n")
    }

    /// The statements that fill the trig table `t` (`t->` or `t.` as `at`) from `q`: the
    /// positions `q_needed` picks, and the cosines and sines of the joints `needed` picks (all
    /// of them in `NAME_trig_new`; those a function reads in its plain variant, which leaves
    /// the others unset: its `_with` body does not read them).
    fn trig_fill(
        &self,
        at: &str,
        needed: &dyn Fn(usize) -> bool,
        q_needed: &dyn Fn(usize) -> bool,
    ) -> String {
        let lw = self.lowered;
        let p = &self.prefix;
        let mut body = String::new();
        let joints: Vec<usize> = (0..lw.n).filter(|&i| lw.revolute[i] && needed(i)).collect();
        let k = joints.len();
        let together = self.scalar != Scalar::F32 && k > 0;
        let all_q = (0..self.nq).all(q_needed);
        if all_q {
            let _ = writeln!(body, "    int i;");
        }
        if together {
            let _ = writeln!(body, "    double x[{k}], s[{k}], c[{k}];");
        }
        if all_q {
            let _ = writeln!(
                body,
                "    for (i = 0; i < {}; ++i) {{\n        {at}q[i] = q[i];\n    }}",
                self.nq
            );
        } else {
            for i in (0..self.nq).filter(|&i| q_needed(i)) {
                let _ = writeln!(body, "    {at}q[{i}] = q[{i}];");
            }
        }
        let mut assigns = String::new();
        for i in (0..lw.n).filter(|&i| !lw.revolute[i] && needed(i)) {
            let _ = writeln!(
                assigns,
                "    {at}c[{i}] = {};\n    {at}s[{i}] = {};",
                self.lit(1.0),
                self.lit(0.0)
            );
        }
        for (j, &i) in joints.iter().enumerate() {
            let off = lw.offsets[i];
            let qi = self.qoff + i;
            let arg = if off == 0.0 {
                format!("q[{qi}]")
            } else if off < 0.0 {
                format!("q[{qi}] - {}", self.lit(-off))
            } else {
                format!("q[{qi}] + {}", self.lit(off))
            };
            if together {
                let _ = writeln!(body, "    x[{j}] = {arg};");
                let _ = writeln!(
                    assigns,
                    "    {at}c[{i}] = c[{j}];\n    {at}s[{i}] = s[{j}];"
                );
            } else {
                let _ = writeln!(
                    assigns,
                    "    {at}c[{i}] = {}({arg});\n    {at}s[{i}] = {}({arg});",
                    self.math("cos"),
                    self.math("sin")
                );
            }
        }
        if together {
            let _ = writeln!(
                body,
                "#if defined(DYNGEN_RUST_TRIG)\n    {p}_sin_cos_all(x, s, c, {k});\n#else\n    {{\n        int j;\n        for (j = 0; j < {k}; ++j) {{\n            s[j] = sin(x[j]);\n            c[j] = cos(x[j]);\n        }}\n    }}\n#endif"
            );
        }
        body.push_str(&assigns);
        body
    }
}

/// The names of the parameters of a declaration list `const double *p, const double qd[6]`.
fn decl_names(decl: &str) -> Vec<String> {
    decl.split(", ")
        .map(|d| {
            let last = d.rsplit([' ', '*']).next().unwrap_or(d);
            last.split('[').next().unwrap_or(last).to_string()
        })
        .collect()
}

/// The output arrays of a function with several results, in the Rust tuple's order.
fn result_names(f: Func, k: usize) -> &'static [&'static str] {
    let names: &'static [&'static str] = match f {
        Func::InverseDynamicsDerivatives => &["dtau_dq", "dtau_dqd"],
        Func::ForwardDynamicsDerivatives => &["dqdd_dq", "dqdd_dqd", "dqdd_dtau"],
        _ => &["Y0", "Y1", "Y2", "Y3"],
    };
    &names[..k.min(names.len())]
}

/// The module's name, checked to be a C identifier.
fn c_module(robot: &Robot, opts: &Config) -> Result<String> {
    let module = crate::emit::module_ident(robot, opts)?.to_string();
    if !module.is_ascii() || module.starts_with("r#") {
        return Err(Error::generation(format!(
            "the module name `{}` is not a C identifier (ASCII letters, digits and `_`); \
             help: name the module with `--module NAME`",
            comment_text(&module)
        )));
    }
    Ok(module)
}

/// The source path the comments name.
fn source_name(robot: &Robot, opts: &Config) -> String {
    if opts.source.is_empty() {
        robot.file.clone()
    } else {
        opts.source.clone()
    }
}

/// `check_constants` over the items' graphs too.
fn check_items(lowered: &Lowered, items: &[items::Item], opts: &Config) -> Result<()> {
    let mut all = lowered.clone();
    all.functions = items.iter().map(|i| i.f.clone()).collect();
    check_constants(&all, opts.scalar, opts.face)
}

impl CEmitter<'_> {
    /// The header's guard, include and `extern "C"` opening, after its doc comment.
    fn header_open(&self) -> String {
        let upper = self.prefix.to_uppercase();
        format!(
            "#ifndef {upper}_H
#define {upper}_H

#include <math.h>

#ifdef __cplusplus
#define {upper}_RESTRICT
extern \"C\" {{
#else
#define {upper}_RESTRICT restrict
#endif

"
        )
    }

    /// The header's end.
    fn header_close(&self) -> String {
        let upper = self.prefix.to_uppercase();
        format!("#ifdef __cplusplus\n}} /* extern \"C\" */\n#endif\n\n#endif /* {upper}_H */\n")
    }

    /// The joints' names as a table, `doc` its comment.
    fn joints_table(&self, robot: &Robot, doc: &str) -> String {
        let joints: Vec<String> = robot
            .joint_names()
            .iter()
            .map(|j| c_string(&j.to_string()))
            .collect();
        format!(
            "/* {doc} */\nstatic const char *const {}_JOINTS[{}] = {{{}}};\n\n",
            self.prefix,
            self.lowered.n,
            joints.join(", ")
        )
    }

    /// The trig table's type and `NAME_trig_new`'s declaration.
    fn trig_decl(&self) -> String {
        let (module, ty, n, nq) = (&self.prefix, self.ty(), self.lowered.n, self.nq);
        let (angles, qdoc) = if self.qoff == 0 {
            ("theta_i = q_i + offset_i", "Joint positions q.")
        } else {
            (
                "theta_i = q[7 + i] + offset_i",
                "The configuration q (base position, quaternion, joints).",
            )
        };
        format!(
            "/* Joint positions with the cosines and sines of the joint angles {angles}
   ({} sin_cos; entries of prismatic joints are 1 and 0), computed once by `{module}_trig_new`
   and shared by the `*_with` functions. */
typedef struct {module}_trig {{
    {ty} q[{nq}]; /* {qdoc} */
    {ty} c[{}]; /* cos theta_i. */
    {ty} s[{}]; /* sin theta_i. */
}} {module}_trig;

/* Computes the trig table `t` for joint positions `q`. */
void {module}_trig_new(const {ty} q[{nq}], {module}_trig *t);

",
            self.lowered.sincos(),
            n.max(1),
            n.max(1)
        )
    }

    /// The source's opening: the include, the no-inline macro, `NAME_sgn` where `funcs` read
    /// sgn(qd), the trig kernel and `NAME_trig_new`.
    fn source_open(&self, banner: &str, funcs: &[&Function]) -> String {
        let (module, upper, ty) = (&self.prefix, self.prefix.to_uppercase(), self.ty());
        let mut c = banner.to_string();
        let _ = write!(
            c,
            "#include \"{module}.h\"

#if defined(__GNUC__)
#define {upper}_NOINLINE __attribute__((noinline))
#else
#define {upper}_NOINLINE
#endif

"
        );
        let uses_sgn = funcs
            .iter()
            .any(|f| f.graph.uses(&f.outputs, |i| matches!(i, Input::Sgn(_))));
        if uses_sgn {
            let (one, zero) = (self.lit(1.0), self.lit(0.0));
            let _ = write!(
                c,
                "/* sgn(x): 1, -1, or 0 at 0 (and for NaN). */\nstatic {ty} {module}_sgn({ty} x)\n{{\n    return x > {zero} ? {one} : (x < {zero} ? -{one} : {zero});\n}}\n\n"
            );
        }
        if self.scalar != Scalar::F32 && self.lowered.sincos() > 0 {
            c.push_str(&sin_cos_all(module));
        }
        c.push_str(&self.trig_new());
        c
    }
}

/// The named frames', centroidal and contact items of a fixed tree (in the fixed-base layout:
/// q, qd of N), none without named frames.
fn fixed_items(robot: &Robot, n: usize) -> Result<Vec<items::Item>> {
    if robot.frames.is_empty() {
        return Ok(Vec::new());
    }
    let values = robot.param_values(&[])?;
    let leaves = crate::lower::Leaves::new(robot, &values, &[])?;
    let fr = crate::lower::named_frames::named_frames(&leaves, robot)?;
    let cg = crate::lower::named_frames::centroidal(&leaves, robot)?;
    let mut out = items::frame_items(robot, &fr, n);
    out.extend(items::centroidal_items(&cg, n));
    if !robot.contacts.is_empty() {
        let fm = crate::lower::floating::FloatingModel::new(&leaves, robot)?;
        let cd = crate::lower::contacts::contact_dynamics(robot, &fm, &fr);
        out.push(items::contact_item(robot, cd, n));
    }
    Ok(out)
}

/// The C files of an already lowered fixed-base model: `NAME.h` and `NAME.c`, and `NAME.hpp`
/// for [`Lang::Cpp`]; a tree's named frames, centroidal quantities and contacts included.
///
/// # Errors
/// [`Config::validate`]'s (a generic scalar, `fma`, libm or the runtime trait with C), and
/// [`Error::Generation`] for a module name or a parameter name that C cannot spell, and a
/// constant that the scalar type cannot hold.
pub(crate) fn files(lowered: &Lowered, robot: &Robot, opts: &Config) -> Result<Vec<File>> {
    opts.validate()?;
    let module = c_module(robot, opts)?;
    check_constants(lowered, opts.scalar, opts.face)?;
    let extra = fixed_items(robot, lowered.n)?;
    check_items(lowered, &extra, opts)?;
    let fields = lowered
        .params
        .iter()
        .map(|p| field_name(p))
        .collect::<Result<Vec<_>>>()?;
    let e = CEmitter {
        lowered,
        scalar: opts.scalar,
        prefix: module.clone(),
        fields,
        nq: lowered.n,
        qoff: 0,
    };
    let source = source_name(robot, opts);
    let upper = module.to_uppercase();
    let (ty, n) = (e.ty(), lowered.n);
    let banner = format!(
        "/* @generated by dyngen from {} — do not edit */\n",
        c_comment(&source)
    );
    let mut h = banner.clone();
    let _ = write!(
        h,
        "/* Dynamics of `{}` generated by dyngen from `{}`: {} joints, {} standard and {} base
   parameters, as C99 ({ty}). Every function writes its results into the caller's arrays
   (row-major, the Rust module's shapes), allocates nothing and keeps no state; SI units
   (rad, m, N·m, N, kg). */
{}/* Number of joints, of standard and of base parameters. */
#define {upper}_N {n}
#define {upper}_P {}
#define {upper}_PB {}

/* Sizes of q and of v (a fixed base: N, as a floating base's header spells 7 + N and 6 + N). */
#define {upper}_NQ {n}
#define {upper}_NV {n}

",
        c_comment(&robot.name),
        c_comment(&source),
        lowered.n,
        lowered.p,
        lowered.pb,
        e.header_open(),
        lowered.p,
        lowered.pb,
    );
    h.push_str(&e.joints_table(robot, "The joints' names, in the order of q."));
    h.push_str(&items::frame_tables(&module, robot));
    let table = |name: &str, doc: &str, values: &[f64]| -> String {
        let items: Vec<String> = values.iter().map(|&x| e.table_lit(x)).collect();
        format!(
            "/* {doc} */\nstatic const {ty} {module}_{name}[{}] = {{{}}};\n\n",
            values.len(),
            items.join(", ")
        )
    };
    if let Some(rows) = limit_values(robot)? {
        let docs = [
            (
                "Q_MIN",
                "Lower joint position limits (rad or m; -HUGE_VAL where none is declared).",
            ),
            (
                "Q_MAX",
                "Upper joint position limits (rad or m; HUGE_VAL where none is declared).",
            ),
            (
                "QD_MAX",
                "Joint velocity limits, |qd[i]| <= QD_MAX[i] (HUGE_VAL where none is declared).",
            ),
            (
                "TAU_MAX",
                "Joint effort limits, |tau[i]| <= TAU_MAX[i] (HUGE_VAL where none is declared).",
            ),
        ];
        for ((name, doc), values) in docs.iter().zip(&rows) {
            h.push_str(&table(name, doc, values));
        }
    }
    if !lowered.params.is_empty() {
        let _ = writeln!(
            h,
            "/* Symbols of the description without a value, supplied at run time. */\ntypedef struct {module}_params {{"
        );
        for (name, field) in lowered.params.iter().zip(&e.fields) {
            let _ = writeln!(
                h,
                "    {ty} {field}; /* The symbol `{}` of the description. */",
                c_comment(name)
            );
        }
        let _ = write!(h, "}} {module}_params;\n\n");
    }
    h.push_str(&e.trig_decl());
    let funcs: Vec<&Function> = lowered
        .functions
        .iter()
        .chain(extra.iter().map(|i| &i.f))
        .collect();
    let mut c = e.source_open(&banner, &funcs);
    // π and π_b: tables of constants, or functions of the run-time parameters.
    for (f, name, doc, names) in [
        (
            &lowered.pi,
            "PI",
            "The standard parameters pi from the description.",
            &lowered.std_names,
        ),
        (
            &lowered.pib,
            "PIB",
            "The base parameters pi_b from the description.",
            &lowered.base_names,
        ),
    ] {
        let doc = format!("{doc} Order: {}.", names.join(", "));
        if f.uses_params() {
            let (hh, cc) = e.function(f);
            let _ = write!(h, "/* {} */\n{hh}", c_comment(&doc));
            c.push_str(&cc);
        } else {
            let values: Vec<f64> = f
                .outputs
                .iter()
                .map(|&o| f.graph.as_const(o).unwrap_or(f64::NAN))
                .collect();
            if !values.is_empty() {
                h.push_str(&table(name, &c_comment(&doc), &values));
            }
        }
    }
    for f in &lowered.functions {
        let (hh, cc) = e.function(f);
        h.push_str(&hh);
        c.push_str(&cc);
    }
    for it in &extra {
        let (hh, cc) = e.item(it, n);
        h.push_str(&hh);
        c.push_str(&cc);
    }
    h.push_str(&e.header_close());
    let c = c.trim_end().to_string() + "\n";
    let mut out = vec![
        File {
            name: format!("{module}.h"),
            text: h,
        },
        File {
            name: format!("{module}.c"),
            text: c,
        },
    ];
    if opts.lang == Lang::Cpp {
        out.push(File {
            name: format!("{module}.hpp"),
            text: cpp::header(&e, lowered, &source, &extra, None),
        });
    }
    Ok(out)
}
