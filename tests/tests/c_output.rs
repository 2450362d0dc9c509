//! C output (`Lang::C`, issue 31): the generated `NAME.h`/`NAME.c` compile cleanly under gcc,
//! clang (where installed; CI installs it and sets `DYNGEN_REQUIRE_CLANG`) and g++ as C++17 with
//! strict warnings, for every robot in robots/ and chains of ../shared/urdf/; a harness built
//! from them and driven over a pipe computes every function, which agrees with the
//! independent reference at the Rust module's tolerances (`codegen.rs`), with the graphs
//! (`Function::eval`, which the Rust module computes operation for operation) to the last bit,
//! and with the checked-in Rust module of PUMA 560 to the last bit (trig table included).
//! The compilers' commands are configured by the `cc` crate for this build's target
//! ([`cc_command`]: `CFLAGS`/`CXXFLAGS` hold), with the exact flags of the contract after its
//! own.

use super::codegen::{check_against_reference_with, check_derivatives_with};
use dyngen::codegen::{self, File, Lang, Scalar};
use dyngen::ir::{Arg, EvalInput, Lowered, Shape};
use dyngen::{Config, Error, Robot, Setting};
use rand::{Rng, SeedableRng};
use std::cell::RefCell;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

/// The warnings of the contract, with `-Werror`.
const STRICT: [&str; 7] = [
    "-Wall",
    "-Wextra",
    "-Wpedantic",
    "-Wconversion",
    "-Wshadow",
    "-Werror",
    "-fdiagnostics-color=never",
];

/// A compiler's command as the `cc` crate configures it for this build's target (the target
/// triple from tests/build.rs; `CFLAGS`, `CXXFLAGS` and their target forms hold) at
/// `-O{opt}`, with its `-Wall -Wextra` (the callers add the rest of the contract's flags; cc's
/// `warnings(false)` would add `-w`, which silences every warning, `-Werror`'s too).
pub(crate) fn cc_command(compiler: &str, cpp: bool, opt: u32) -> Command {
    let target = env!("DYNGEN_TESTS_TARGET");
    let tool = cc::Build::new()
        .compiler(compiler)
        .cpp(cpp)
        .cargo_metadata(false)
        .cargo_warnings(false)
        .opt_level(opt)
        .debug(false)
        .target(target)
        .host(target)
        .warnings(true)
        .extra_warnings(true)
        .try_get_compiler()
        .unwrap_or_else(|e| panic!("cc cannot configure {compiler}: {e}"));
    let cmd = tool.to_command();
    assert!(
        !cmd.get_args().any(|a| a == "-w"),
        "cc's command for {compiler} silences warnings: {cmd:?}"
    );
    cmd
}

fn has(compiler: &str) -> bool {
    Command::new(compiler)
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The C compilers to check with: gcc, and clang where installed (required where
/// `DYNGEN_REQUIRE_CLANG` is set, as CI sets it).
pub(crate) fn c_compilers() -> Vec<&'static str> {
    let mut v = vec!["gcc"];
    if has("clang") {
        v.push("clang");
    } else if std::env::var_os("DYNGEN_REQUIRE_CLANG").is_some() {
        panic!("clang is not installed, and DYNGEN_REQUIRE_CLANG is set");
    } else {
        eprintln!("clang is not installed: C output checked with gcc and g++ only");
    }
    v
}

/// A fresh directory for one test's files.
pub(crate) fn scratch(what: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dyngen-c-{}-{what}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

pub(crate) fn write(dir: &Path, files: &[File]) {
    for f in files {
        std::fs::write(dir.join(&f.name), &f.text).expect("writes");
    }
}

/// Runs a compiler; panics with its output when it fails.
pub(crate) fn run(what: &str, cmd: &mut Command) {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run: {e}"));
    assert!(
        out.status.success(),
        "{what}: {cmd:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

pub(crate) fn c_config(scalar: Scalar) -> Config {
    let mut c = Config::new();
    c.lang(Lang::Cpp).scalar(scalar);
    c
}

/// Compiles `dir/NAME.c` with every compiler and strict warnings (C99, and C++17 with g++),
/// and, where there is one, a C++ file including `NAME.hpp` (with Eigen too where its headers
/// are in `$EIGEN3_INCLUDE_DIR` or `/usr/include/eigen3`).
pub(crate) fn compile_strictly(what: &str, dir: &Path, name: &str) {
    let c = dir.join(format!("{name}.c"));
    let obj = dir.join(format!("{name}.o"));
    for cc in c_compilers() {
        for trig in [None, Some("-DDYNGEN_RUST_TRIG")] {
            run(
                &format!("{what}: {cc} -std=c99 {trig:?}"),
                cc_command(cc, false, 0)
                    .args(["-std=c99", "-c"])
                    .args(STRICT)
                    .args(trig)
                    .arg(&c)
                    .arg("-o")
                    .arg(&obj),
            );
        }
    }
    run(
        &format!("{what}: g++ -x c++ -std=c++17"),
        cc_command("g++", true, 0)
            .args(["-x", "c++", "-std=c++17", "-c"])
            .args(STRICT)
            .arg(&c)
            .arg("-o")
            .arg(&obj),
    );
    if dir.join(format!("{name}.hpp")).exists() {
        let main = dir.join("use_hpp.cpp");
        std::fs::write(
            &main,
            format!("#include \"{name}.hpp\"\nint main() {{ return {name}::N > 0 ? 0 : 1; }}\n"),
        )
        .expect("writes");
        let mut eigen = vec![None];
        let dirs = [
            std::env::var("EIGEN3_INCLUDE_DIR").unwrap_or_default(),
            "/usr/include/eigen3".to_string(),
        ];
        if let Some(d) = dirs
            .iter()
            .find(|d| !d.is_empty() && Path::new(d).join("Eigen/Core").exists())
        {
            eigen.push(Some(d.as_str()));
        } else {
            eprintln!("Eigen's headers are not here (EIGEN3_INCLUDE_DIR, /usr/include/eigen3): NAME.hpp checked without Eigen");
        }
        for e in eigen {
            let mut cmd = cc_command("g++", true, 0);
            cmd.args(["-std=c++17", "-c"])
                .args(STRICT)
                .arg("-I")
                .arg(dir);
            if let Some(e) = e {
                cmd.arg("-isystem").arg(e).args(["-include", "Eigen/Core"]);
            }
            run(
                &format!("{what}: {name}.hpp (Eigen: {})", e.is_some()),
                cmd.arg(&main).arg("-o").arg(dir.join("use_hpp.o")),
            );
        }
    }
}

/// The C harness of a lowered model: reads `NAME x…` lines (q, q̇, q̈, τ, π and the parameter
/// values, each in full), answers with the function's outputs on one line (`%.17g`, which
/// round-trips). `NAME_with` calls the trig-table variant with the table computed by libm's
/// `cos`/`sin` of q + offset, as `Function::eval` does; `trig` prints `NAME_trig_new`'s cosines
/// then sines; `PI`/`PIB` print the tables.
fn harness_source(lw: &Lowered, m: &str) -> String {
    let (n, p, k) = (lw.n, lw.p, lw.params.len());
    let mut s = format!(
        "#include <stdio.h>\n#include <string.h>\n#include <math.h>\n#include \"{m}.h\"\n\
         static int get(double *x, int n) {{ int i; for (i = 0; i < n; ++i) if (scanf(\"%lf\", &x[i]) != 1) return 0; return 1; }}\n\
         static void put(const double *x, int n) {{ int i; for (i = 0; i < n; ++i) printf(i ? \" %.17g\" : \"%.17g\", x[i]); printf(\"\\n\"); fflush(stdout); }}\n\
         int main(void) {{\n char name[64];\n double q[{n}], qd[{n}], qdd[{n}], tau[{n}], pi[{}], par[{}];\n static double out[65536];\n {m}_trig t;\n",
        p.max(1),
        k.max(1)
    );
    if k > 0 {
        s += &format!(" {m}_params p;\n");
    }
    s += &format!(
        " while (scanf(\"%63s\", name) == 1) {{\n  if (!(get(q, {n}) && get(qd, {n}) && get(qdd, {n}) && get(tau, {n}) && get(pi, {p}) && get(par, {k}))) return 1;\n"
    );
    // The fields in declaration order: the header's struct, read back from the names.
    for (i, name) in lw.params.iter().enumerate() {
        s += &format!("  p.{} = par[{i}];\n", c_field(name));
    }
    for i in 0..n {
        if lw.revolute[i] {
            let off = lw.offsets[i];
            s += &format!(
                "  t.q[{i}] = q[{i}]; t.c[{i}] = cos(q[{i}] + ({off:?})); t.s[{i}] = sin(q[{i}] + ({off:?}));\n"
            );
        } else {
            s += &format!("  t.q[{i}] = q[{i}]; t.c[{i}] = 1.0; t.s[{i}] = 0.0;\n");
        }
    }
    s += &format!(
        "  if (!strcmp(name, \"trig\")) {{ {m}_trig u; {m}_trig_new(q, &u); memcpy(out, u.c, sizeof u.c); memcpy(out + {n}, u.s, sizeof u.s); put(out, {}); }}\n",
        2 * n
    );
    let funcs = lw
        .functions
        .iter()
        .chain([&lw.pi, &lw.pib].into_iter().filter(|f| f.uses_params()));
    for f in funcs {
        let (len, cols, count) = match f.shape() {
            Shape::Scalar => (1, 0, 0),
            Shape::Vector(d) => (lw.len(d), 0, 0),
            Shape::Matrix(r, c) => (lw.len(r) * lw.len(c), lw.len(c), 1),
            Shape::Matrices(k, r, c) => (lw.len(r) * lw.len(c), lw.len(c), k),
        };
        let outs: Vec<String> = if count == 0 {
            vec!["out".to_string()]
        } else {
            (0..count)
                .map(|j| format!("(double (*)[{cols}])(out + {})", j * len))
                .collect()
        };
        let total = len * count.max(1);
        let lead = if f.uses_params() { "&p, " } else { "" };
        let name = format!("{m}_{}", f.name());
        let arg = |a: &Arg| match a {
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::Tau => "tau",
            Arg::Pi => "pi",
        };
        let all: Vec<&str> = f.args().iter().map(arg).collect();
        let plain: Vec<String> = all
            .iter()
            .map(|a| a.to_string())
            .chain(outs.clone())
            .collect();
        s += &format!(
            "  else if (!strcmp(name, \"{}\")) {{ {name}({lead}{}); put(out, {total}); }}\n",
            f.name(),
            plain.join(", ")
        );
        if f.args().contains(&Arg::Q) {
            let with: Vec<String> = ["&t".to_string()]
                .into_iter()
                .chain(
                    f.args()
                        .iter()
                        .filter(|a| **a != Arg::Q)
                        .map(|a| arg(a).to_string()),
                )
                .chain(outs)
                .collect();
            s += &format!(
                "  else if (!strcmp(name, \"{}_with\")) {{ {name}_with({lead}{}); put(out, {total}); }}\n",
                f.name(),
                with.join(", ")
            );
        }
    }
    for (t, f, len) in [("PI", &lw.pi, lw.p), ("PIB", &lw.pib, lw.pb)] {
        if !f.uses_params() && len > 0 {
            s += &format!("  else if (!strcmp(name, \"{t}\")) {{ put({m}_{t}, {len}); }}\n");
        }
    }
    s += "  else { printf(\"unknown\\n\"); fflush(stdout); }\n }\n return 0;\n}\n";
    s
}

/// A parameter's C field name (the emitter's: `_` after a C or C++ keyword; the robots here
/// have none).
fn c_field(name: &str) -> String {
    name.to_string()
}

/// A running harness, answering one request at a time over its pipes.
struct Harness {
    child: Child,
    input: ChildStdin,
    output: BufReader<ChildStdout>,
}

impl Harness {
    /// Generates the C of `r` (f64), compiles the harness with `cc -O1 -ffp-contract=off` and
    /// starts it.
    /// With `rust_trig`, `NAME_trig_new` is the Rust module's kernel (`-DDYNGEN_RUST_TRIG`),
    /// else libm's `sin`/`cos`.
    fn start(what: &str, r: &Robot, lw: &Lowered, cc: &str, rust_trig: bool) -> Harness {
        let files = codegen::generate_c(r, &c_config(Scalar::F64)).expect("C generates");
        let m = files[0].name.trim_end_matches(".h").to_string();
        let dir = scratch(&format!("{what}-{cc}"));
        write(&dir, &files);
        std::fs::write(dir.join("harness.c"), harness_source(lw, &m)).expect("writes");
        let exe = dir.join("harness");
        run(
            &format!("{what}: harness ({cc})"),
            cc_command(cc, false, 1)
                .args(["-std=c99", "-ffp-contract=off"])
                .args(rust_trig.then_some("-DDYNGEN_RUST_TRIG"))
                .arg("-o")
                .arg(&exe)
                .arg(dir.join("harness.c"))
                .arg(dir.join(format!("{m}.c")))
                .arg("-lm"),
        );
        let mut child = Command::new(&exe)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("harness starts");
        let input = child.stdin.take().expect("stdin");
        let output = BufReader::new(child.stdout.take().expect("stdout"));
        Harness {
            child,
            input,
            output,
        }
    }

    /// The outputs of `name` at `x` (missing inputs are zeros, as `Function::eval` reads them).
    fn call(&mut self, lw: &Lowered, name: &str, x: &EvalInput<'_>) -> Vec<f64> {
        let mut line = name.to_string();
        let mut push = |v: &[f64], len: usize| {
            for i in 0..len {
                line += &format!(" {:?}", v.get(i).copied().unwrap_or(0.0));
            }
        };
        let n = lw.n;
        push(x.q, n);
        push(x.qd, n);
        push(x.qdd, n);
        push(x.tau, n);
        push(x.pi, lw.p);
        push(x.params, lw.params.len());
        writeln!(self.input, "{line}").expect("harness reads");
        self.input.flush().expect("flush");
        let mut answer = String::new();
        self.output.read_line(&mut answer).expect("harness answers");
        assert!(
            answer != "unknown\n" && !answer.is_empty(),
            "harness: no function {name}"
        );
        answer
            .split_whitespace()
            .map(|t| {
                t.parse::<f64>()
                    .unwrap_or_else(|_| panic!("{name}: not a number {t}"))
            })
            .collect()
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn load(path: &Path) -> Robot {
    Robot::from_file(path, &Config::new()).expect("loads")
}

pub(crate) fn urdf_dir() -> Option<PathBuf> {
    let d = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/urdf"));
    d.is_dir().then(|| d.to_path_buf())
}

/// Chains of ../shared/urdf (file, tip, root): an arm from a torso, a finger, an arm with a
/// gripper frame, an arm whose angles are written 3.14159 and 1.57.
const URDF_CHAINS: [(&str, &str, Option<&str>); 4] = [
    ("pr2.urdf", "r_gripper_palm_link", Some("torso_lift_link")),
    ("allegro_right_hand.urdf", "link_3.0_tip", None),
    ("ur5_gripper.urdf", "tool0", None),
    (
        "bluevolta_bravo7_gripper.urdf",
        "bravo_finger_jaws_base_link",
        None,
    ),
];

fn urdf_chains() -> Vec<(String, Robot)> {
    let Some(dir) = urdf_dir() else {
        eprintln!("../shared/urdf is not here: skipped");
        return Vec::new();
    };
    URDF_CHAINS
        .iter()
        .map(|(file, tip, root)| {
            let mut conf = Config::new();
            conf.tip(*tip);
            if let Some(r) = root {
                conf.root(*r);
            }
            let r = Robot::from_file(dir.join(file), &conf)
                .unwrap_or_else(|e| panic!("{file} --tip {tip}: {e}"));
            (format!("{file} --tip {tip}"), r)
        })
        .collect()
}

/// A 10-joint numeric chain, whose derivatives are split into parts (more than 2048 shared
/// values each).
fn chain10() -> Robot {
    Robot::from_text(
        "chain10.yaml",
        &dyngen_tests::chain_yaml(10),
        &Config::new(),
    )
    .expect("loads")
}

/// Strict C99 and C++17 under gcc, clang and g++: every robot in robots/ (f64; PUMA 560 and
/// the planar arm in f32 too), the chains of ../shared/urdf and a 10-joint chain (functions in
/// parts); the C++ header with and without Eigen; the bytes the same at every generation.
#[test]
fn c_output_compiles_strictly_everywhere() {
    let mut cases: Vec<(String, Robot, Scalar)> = Vec::new();
    for path in dyngen_tests::robot_paths() {
        let r = load(&path);
        let name = r.name().to_string();
        if ["puma560", "planar2"].contains(&name.as_str()) {
            cases.push((format!("{name} f32"), r.clone(), Scalar::F32));
        }
        cases.push((name, r, Scalar::F64));
    }
    for (what, r) in urdf_chains() {
        cases.push((what, r, Scalar::F64));
    }
    // Functions of more than 2048 shared values, split into parts.
    cases.push(("chain10".to_string(), chain10(), Scalar::F64));
    for (k, (what, r, scalar)) in cases.iter().enumerate() {
        let mut conf = c_config(*scalar);
        if k == 0 {
            // Outside text that would end a comment, start one, or be a trigraph.
            conf.source("robots/a */ b /* c\n??= \"d\\.yaml");
        }
        let files = codegen::generate_c(r, &conf).expect("C generates");
        let again = codegen::generate_c(r, &conf).expect("C generates");
        assert!(files == again, "{what}: two generations differ");
        let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
        let m = names[0].trim_end_matches(".h").to_string();
        assert_eq!(
            names,
            [format!("{m}.h"), format!("{m}.c"), format!("{m}.hpp")]
        );
        // <math.h> only, no allocation, no mutable globals.
        let c = &files[1].text;
        let includes: Vec<&str> = c.lines().filter(|l| l.starts_with("#include")).collect();
        assert_eq!(includes, [format!("#include \"{m}.h\"")], "{what}");
        let h_includes: Vec<&str> = files[0]
            .text
            .lines()
            .filter(|l| l.starts_with("#include"))
            .collect();
        assert_eq!(h_includes, ["#include <math.h>"], "{what}");
        // Every file-scope line of the source is a function's head: no global data at all.
        assert!(!c.contains("malloc"), "{what}");
        for line in c
            .lines()
            .filter(|l| l.starts_with(|c: char| c.is_ascii_alphabetic()))
        {
            assert!(line.ends_with(')'), "{what}: file-scope line `{line}`");
        }
        if *scalar == Scalar::F32 {
            assert!(
                c.contains("sinf(") && !c.contains("double"),
                "{what}: float only"
            );
        }
        let dir = scratch(&format!("strict{k}"));
        write(&dir, &files);
        compile_strictly(what, &dir, &m);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The C header's contract for PUMA 560: the names, argument order, output arrays and op
/// counts of the Rust module.
#[test]
fn c_header_has_the_rust_modules_functions() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.yaml");
    let r = load(Path::new(path));
    let lw = dyngen::lower::lower(&r).expect("lowers");
    let files = codegen::generate_c(&r, &c_config(Scalar::F64)).expect("C generates");
    let h = &files[0].text;
    let rust = codegen::source_of(&lw, &r, &Config::new()).expect("Rust");
    for f in &lw.functions {
        assert!(
            h.contains(&format!("void puma560_{}(", f.name())),
            "{}",
            f.name()
        );
        let o = f.ops();
        let ops = format!(
            "Operations: {} mul, {} add/sub, {} neg, {} div",
            o.mul, o.add, o.neg, o.div
        );
        assert!(
            h.contains(&ops) && rust.contains(&ops),
            "{}: {ops}",
            f.name()
        );
    }
    for decl in [
        "void puma560_inverse_dynamics(const double q[6], const double qd[6], const double qdd[6], double y[PUMA560_RESTRICT 6]);",
        "void puma560_inertia(const double q[6], double Y[PUMA560_RESTRICT 6][6]);",
        "void puma560_inverse_dynamics_derivatives(const double q[6], const double qd[6], const double qdd[6], double dtau_dq[PUMA560_RESTRICT 6][6], double dtau_dqd[PUMA560_RESTRICT 6][6]);",
        "void puma560_forward_dynamics_derivatives(const double q[6], const double qd[6], const double tau[6], double dqdd_dq[PUMA560_RESTRICT 6][6], double dqdd_dqd[PUMA560_RESTRICT 6][6], double dqdd_dtau[PUMA560_RESTRICT 6][6]);",
        "void puma560_regressor(const double q[6], const double qd[6], const double qdd[6], double Y[PUMA560_RESTRICT 6][78]);",
        "void puma560_kinetic_energy(const double q[6], const double qd[6], double y[PUMA560_RESTRICT 1]);",
        "void puma560_base_parameters(const double pi[78], double y[PUMA560_RESTRICT 52]);",
        "static const double puma560_PI[78] = {",
        "static const char *const puma560_JOINTS[6] = {\"joint1\", ",
        "extern \"C\" {",
    ] {
        assert!(h.contains(decl), "missing: {decl}");
    }
    // The planar arm's symbols are a parameter struct, taken first.
    let planar = load(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../robots/planar2.yaml"
    )));
    let h2 = &codegen::generate_c(&planar, &c_config(Scalar::F64)).expect("C")[0].text;
    assert!(h2.contains("typedef struct planar2_params {"));
    assert!(h2.contains("void planar2_inertia(const planar2_params *p, const double q[2], double Y[PLANAR2_RESTRICT 2][2]);"), "{h2}");
}

/// Settings C cannot take are errors naming the setting, never a panic; so is the macro's
/// face.
#[test]
fn c_output_refuses_what_it_cannot_write() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.yaml");
    let r = load(Path::new(path));
    type Case = (fn(&mut Config), Setting, &'static str);
    let cases: [Case; 4] = [
        (
            |c| {
                c.scalar(Scalar::Generic);
            },
            Setting::Scalar,
            "C has no generics",
        ),
        (
            |c| {
                c.fma(true);
            },
            Setting::Fma,
            "-ffp-contract=fast",
        ),
        (
            |c| {
                c.runtime(true);
            },
            Setting::Runtime,
            "runtime trait is Rust's",
        ),
        (
            |c| {
                c.face(dyngen::Face::Macro);
            },
            Setting::Lang,
            "Rust only",
        ),
    ];
    for (set, setting, text) in cases {
        let mut c = c_config(Scalar::F64);
        c.lang(Lang::C);
        set(&mut c);
        match codegen::generate_c(&r, &c) {
            Err(Error::Settings(list)) => {
                assert!(
                    list.iter()
                        .any(|e| e.setting == Some(setting) && e.message.contains(text)),
                    "{setting:?}: {list:?}"
                );
            }
            other => panic!("{setting:?}: expected a setting error, got {other:?}"),
        }
    }
    let mut rust_only = Config::new();
    rust_only.lang(Lang::C);
    let e = rust_only.source_text(path).expect_err("one Rust module");
    assert!(e.to_string().contains("write_files_to"), "{e}");
}

/// `Config::write_files_to` writes the files `generate_c` returns (and the Rust module for
/// Rust).
#[test]
fn write_files_to_writes_the_c_files() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/planar2.yaml");
    let dir = scratch("write-files");
    let mut c = Config::new();
    c.lang(Lang::C).module("arm");
    let written = c.write_files_to(path, &dir).expect("writes");
    assert_eq!(written, [dir.join("arm.h"), dir.join("arm.c")]);
    let files = codegen::generate_c(&load(Path::new(path)), c.clone().source(path)).expect("C");
    for (p, f) in written.iter().zip(&files) {
        assert_eq!(std::fs::read_to_string(p).expect("reads"), f.text);
    }
    assert!(files[0]
        .text
        .contains("void arm_gravity(const arm_params *p, const double q[2]"));
    let rust = Config::new().write_files_to(path, &dir).expect("writes");
    assert_eq!(rust, [dir.join("planar2.rs")]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every C function of every robot in robots/ against the independent reference, at the
/// tolerances of the Rust module's tests (`codegen.rs`: the values to 1e-9, the derivatives
/// to Richardson differences to 1e-7), with gcc and with clang.
#[test]
fn c_functions_agree_with_the_reference() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(31);
    for cc in c_compilers() {
        for path in dyngen_tests::robot_paths() {
            let r = load(&path);
            let lw = dyngen::lower::lower(&r).expect("lowers");
            let h = RefCell::new(Harness::start(r.name(), &r, &lw, cc, false));
            let ev = |name: &str, x: &EvalInput<'_>| h.borrow_mut().call(&lw, name, x);
            check_against_reference_with(&r, &lw, &mut rng, 3, &ev);
            check_derivatives_with(&r, &lw, &mut rng, 2, &ev);
        }
    }
}

/// Bits equal: `NAME_f_with` on the trig table libm gives (as `Function::eval` computes it)
/// and the functions without q return exactly what the graphs evaluate, for every function
/// of every robot in robots/, of the ../shared/urdf chains and of a 10-joint chain (functions
/// in parts); so the C and the Rust module
/// (which computes the graphs operation for operation) agree to the last bit with
/// `-ffp-contract=off`. Returns nothing; counts what it compared.
#[test]
fn c_agrees_with_the_graphs_to_the_last_bit() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(32);
    let mut robots: Vec<(String, Robot)> = dyngen_tests::robot_paths()
        .iter()
        .map(|p| {
            let r = load(p);
            (r.name().to_string(), r)
        })
        .collect();
    robots.extend(urdf_chains());
    robots.push(("chain10".to_string(), chain10()));
    let mut compared = 0usize;
    for (what, r) in &robots {
        let lw = dyngen::lower::lower(r).expect("lowers");
        let mut h = Harness::start(&format!("bits-{}", compared), r, &lw, "gcc", true);
        let n = lw.n;
        for _ in 0..3 {
            let mut v = |s: f64| (0..n).map(|_| rng.gen_range(-s..s)).collect::<Vec<f64>>();
            let (q, qd, qdd, tau) = (v(3.0), v(2.0), v(2.0), v(5.0));
            let pi: Vec<f64> = (0..lw.p).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let params: Vec<f64> = (0..lw.params.len())
                .map(|_| rng.gen_range(0.5..2.0))
                .collect();
            let x = EvalInput {
                q: &q,
                qd: &qd,
                qdd: &qdd,
                tau: &tau,
                pi: &pi,
                params: &params,
            };
            let funcs = lw
                .functions
                .iter()
                .chain([&lw.pi, &lw.pib].into_iter().filter(|f| f.uses_params()));
            for f in funcs {
                let want = f.eval(&lw, &x);
                let name = if f.args().contains(&Arg::Q) {
                    format!("{}_with", f.name())
                } else {
                    f.name().to_string()
                };
                let got = h.call(&lw, &name, &x);
                assert_eq!(got.len(), want.len(), "{what}: {name}");
                for (i, (a, b)) in got.iter().zip(&want).enumerate() {
                    assert!(
                        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                        "{what}: {name}[{i}] = {a:e} in C, {b:e} from the graph"
                    );
                }
                compared += got.len();
            }
            for (t, f, len) in [("PI", &lw.pi, lw.p), ("PIB", &lw.pib, lw.pb)] {
                if !f.uses_params() && len > 0 {
                    let want = f.eval(&lw, &x);
                    let got = h.call(&lw, t, &x);
                    let same = got
                        .iter()
                        .zip(&want)
                        .all(|(a, b)| a.to_bits() == b.to_bits());
                    assert!(same && got.len() == len, "{what}: {t} table");
                }
            }
        }
    }
    eprintln!(
        "C = graphs, bit for bit: {compared} outputs of {} models",
        robots.len()
    );
    assert!(compared > 10_000, "{compared} outputs compared");
}

/// The C of PUMA 560 against the checked-in Rust module (tests/tests/checked_in.rs includes
/// it), to the last bit, on 200 random states, `NAME_trig_new` (the C port of `sin_cos_all`,
/// with `DYNGEN_RUST_TRIG`) included, and over angles far beyond ±1e5 where both fall back to libm.
#[test]
fn c_and_the_checked_in_rust_module_agree_to_the_last_bit() {
    use super::checked_in::puma560 as rs;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/puma560.yaml");
    let r = load(Path::new(path));
    let lw = dyngen::lower::lower(&r).expect("lowers");
    let mut h = Harness::start("checked-in", &r, &lw, "gcc", true);
    let mut rng = rand::rngs::StdRng::seed_from_u64(33);
    let flat = |m: &[[f64; 6]]| m.iter().flatten().copied().collect::<Vec<f64>>();
    let same = |what: &str, a: &[f64], b: &[f64]| {
        assert_eq!(a.len(), b.len(), "{what}");
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!(
                x.to_bits() == y.to_bits(),
                "{what}[{i}]: C {x:e}, Rust {y:e}"
            );
        }
    };
    for k in 0..200 {
        let scale = if k % 50 == 49 { 1e7 } else { 4.0 };
        let mut v = |s: f64| -> [f64; 6] { core::array::from_fn(|_| rng.gen_range(-s..s)) };
        let (q, qd, qdd, tau) = (v(scale), v(2.0), v(2.0), v(20.0));
        let x = EvalInput {
            q: &q,
            qd: &qd,
            qdd: &qdd,
            tau: &tau,
            ..Default::default()
        };
        let t = rs::Trig::new(&q);
        let rust_trig: Vec<f64> = t.c.iter().chain(&t.s).copied().collect();
        same("trig", &h.call(&lw, "trig", &x), &rust_trig);
        same(
            "inverse_dynamics",
            &h.call(&lw, "inverse_dynamics", &x),
            &rs::inverse_dynamics(&q, &qd, &qdd),
        );
        same(
            "inertia",
            &h.call(&lw, "inertia", &x),
            &flat(&rs::inertia(&q)),
        );
        same(
            "coriolis",
            &h.call(&lw, "coriolis", &x),
            &flat(&rs::coriolis(&q, &qd)),
        );
        same("gravity", &h.call(&lw, "gravity", &x), &rs::gravity(&q));
        same(
            "forward_dynamics",
            &h.call(&lw, "forward_dynamics", &x),
            &rs::forward_dynamics(&q, &qd, &tau),
        );
        same(
            "jacobian",
            &h.call(&lw, "jacobian", &x),
            &flat(&rs::jacobian(&q)),
        );
        let (a, b) = rs::inverse_dynamics_derivatives(&q, &qd, &qdd);
        same(
            "inverse_dynamics_derivatives",
            &h.call(&lw, "inverse_dynamics_derivatives", &x),
            &[flat(&a), flat(&b)].concat(),
        );
        let (a, b, c) = rs::forward_dynamics_derivatives(&q, &qd, &tau);
        same(
            "forward_dynamics_derivatives",
            &h.call(&lw, "forward_dynamics_derivatives", &x),
            &[flat(&a), flat(&b), flat(&c)].concat(),
        );
        same(
            "kinetic_energy",
            &h.call(&lw, "kinetic_energy", &x),
            &[rs::kinetic_energy(&q, &qd)],
        );
    }
}
