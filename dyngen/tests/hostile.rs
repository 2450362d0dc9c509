//! Regression tests of issue 16 for the library core and the macro's expansion: hostile or
//! unlucky descriptions end in an error with a position and a hint, never a panic, an abort
//! (stack overflow) or unbounded work.

use dyngen::codegen::{self, expand, Scalar};
use dyngen::{Config, Robot, SymbolicModel};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// A one-link arm; `{mass}`, `{a}`, `{com}`, `{friction}` and `{extra}` are filled in.
fn arm(mass: &str, a: &str, com: &str, friction: &str, extra: &str) -> String {
    format!(
        "name: arm
dh: standard
gravity: [0, -9.81, 0]
params:
{extra}  m1: {mass}
  a1: {a}
links:
  - joint: revolute
    a: a1
    alpha: 0
    d: 0
    theta: 0
    mass: m1
    com: [{com}, 0, 0]
    inertia: [0.1, 0.1, 0.1, 0, 0, 0]
{friction}"
    )
}

/// `file:line:` of the first line of `text` containing `needle`.
fn at_line(text: &str, needle: &str) -> String {
    let line = text
        .lines()
        .position(|l| l.contains(needle))
        .expect("needle")
        + 1;
    format!("arm.yaml:{line}:")
}

fn load(text: &str) -> dyngen::Result<Robot> {
    Robot::from_yaml("arm.yaml", text, &Config::new())
}

/// A fresh scratch directory under the system's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dyngen-hostile-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Runs `f`, failing the test (instead of aborting it) on a panic. (How long the hostile
/// inputs take is measured in the benches, not asserted here: a 2-core CI is too noisy.)
#[track_caller]
fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| panic!("{what}: panicked"))
}

/// Generation through every face — `generate` (f64, f32 and generic), `Config::source_text` and the macro's
/// `expand` — ends in an error containing all of `want`, without a panic.
#[track_caller]
fn generation_fails(text: &str, want: &[&str]) {
    let robot = load(text).expect("loads");
    for scalar in [Scalar::F64, Scalar::F32, Scalar::Generic] {
        let opts = {
            let mut conf = Config::new().clone();
            conf.scalar(scalar);
            conf
        };
        let e = no_panic("generate", || codegen::generate(&robot, &opts))
            .expect_err("generation must fail")
            .to_string();
        for w in want {
            assert!(e.contains(w), "`{w}` not in: {e}");
        }
    }
    let dir = scratch("gen");
    std::fs::write(dir.join("arm.yaml"), text).expect("write");
    let e = no_panic("Config::source_text", || {
        Config::new().source_text(dir.join("arm.yaml"))
    })
    .expect_err("Config::source_text must fail")
    .to_string();
    for w in want {
        assert!(e.contains(w), "`{w}` not in: {e}");
    }
    let out = no_panic("expand", || {
        expand(quote_path("arm.yaml"), dir.to_str().expect("utf-8 dir"))
    })
    .to_string();
    assert!(out.contains("compile_error"), "{out}");
    for w in want {
        assert!(out.contains(w), "`{w}` not in: {out}");
    }
}

fn quote_path(p: &str) -> proc_macro2::TokenStream {
    let lit = proc_macro2::Literal::string(p);
    proc_macro2::TokenTree::Literal(lit).into()
}

// Issue 16, defect 2: `generate` panicked with `assertion failed: f.is_finite()` (a
// proc-macro2 float literal) when a folded constant overflowed f64.
#[test]
fn overflowing_constants_are_errors_not_panics() {
    // 1e308 · 2² overflows while the graphs fold constants.
    generation_fails(
        &arm("1e308", "2", "0.5", "", ""),
        &["code generation", "1.8e308"],
    );
    generation_fails(
        &arm("1e308", "2", "0.5", "", ""),
        &["is too large for f64", "≈"],
    );
    // The constant is shown in scientific notation, with the function it is in.
    let e = codegen::generate(
        &load(&arm("1e308", "2", "0.5", "", "")).unwrap(),
        &Config::new(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("code generation of `"), "{e}");
    assert!(e.contains("e308") || e.contains("e309"), "{e}");
    assert!(e.len() < 600, "{e}");
    let e = codegen::generate(
        &load(&arm("1", "1e-200", "1e-200", "", "")).unwrap(),
        &Config::new(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("e-400"), "{e}");
}

#[test]
fn f32_range_is_checked_for_f32_output() {
    let robot = load(&arm("1e39", "1", "0.5", "", "")).expect("loads");
    // f64 is fine ...
    codegen::generate(&robot, &Config::new()).expect("f64 holds 1e39");
    // ... f32 is not: an error naming the function and the entry, not a panic.
    let opts = {
        let mut conf = Config::new().clone();
        conf.scalar(Scalar::F32);
        conf
    };
    let e = no_panic("generate f32", || codegen::generate(&robot, &opts))
        .expect_err("f32 cannot hold 1e39")
        .to_string();
    assert!(e.contains("f32 cannot hold"), "{e}");
    assert!(e.contains("entry"), "{e}");
}

// Issue 16, defect 2: `mass: 1e-330` (below the smallest normal f64) made `generate` panic;
// such a value is now an error where it is written (it would silently become 0).
#[test]
fn underflowing_values_are_errors() {
    for v in ["1e-330", "1e-310", "-3e-320"] {
        let e = load(&arm(v, "1", "0.5", "", "")).expect_err(v).to_string();
        assert!(e.contains("arm.yaml:5:7"), "{e}");
        assert!(e.contains("too small for a 64-bit float"), "{e}");
    }
    // Still fine: zero and the smallest normal magnitude.
    load(&arm("0", "1", "0.5", "", "")).expect("zero mass loads");
    load(&arm("2.3e-308", "1", "0.5", "", "")).expect("normal magnitude loads");
    // A product of tiny values that underflows in the model is an error of code
    // generation, naming the value, not a dropped term.
    let e = no_panic("generate", || {
        codegen::generate(
            &load(&arm("1e-200", "1e-200", "1e-200", "", "")).expect("loads"),
            &Config::new(),
        )
    })
    .expect_err("underflow")
    .to_string();
    assert!(e.contains("too small for f64"), "{e}");
}

// Issue 16, defect 2: a URDF `xyz="1e400 0 0"` made `generate` panic. The URDF reader may
// reject it; if it does not, code generation must.
#[test]
fn urdf_overflow_is_an_error() {
    let urdf = r#"<robot name="r">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0 0 0"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="1e400 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#;
    let r = no_panic("URDF load", || {
        Robot::from_text("r.urdf", urdf, &Config::new())
    });
    if let Ok(robot) = r {
        let e = no_panic("generate", || codegen::generate(&robot, &Config::new()));
        assert!(e.is_err(), "1e400 generated code");
    }
}

// Issue 16, defect 5: `(a2+b1+b2+b3+1)^60` with free symbols never finished (`^30`: 35 s,
// 803 MB). The budget is checked before the expansion.
#[test]
fn expansion_budget_names_the_term_count_and_the_value() {
    let extra = "  a2: ~\n  b1: ~\n  b2: ~\n  b3: ~\n";
    for (k, count) in [(60, "635376"), (30, "46376")] {
        let text = arm(&format!("\"(a2+b1+b2+b3+1)^{k}\""), "1", "0.5", "", extra);
        let e = no_panic("load", || load(&text))
            .expect_err("over budget")
            .to_string();
        assert!(e.contains(&format!("{count} terms")), "{e}");
        assert!(e.contains("the value of `m1`"), "{e}");
        assert!(e.contains(&at_line(&text, "m1:")), "{e}");
    }
}

// Issue 16, defects 5 and 9: decimals cost time quadratically in their digit count (10k
// digits: 6 s; a 10 MB number: no end), and the error echoed a 10,000-digit integer whole.
#[test]
fn long_numbers_are_rejected_quickly_with_a_truncated_echo() {
    for digits in [10_000, 1_000_000, 10_000_000] {
        let text = arm(&"7".repeat(digits), "1", "0.5", "", "");
        let e = no_panic("load", || load(&text))
            .expect_err("too many digits")
            .to_string();
        assert!(e.contains(&format!("{digits} significant digits")), "{e}");
        assert!(
            e.len() < 600,
            "the message echoes the number: {} bytes",
            e.len()
        );
        let text = arm(&format!("0.{}", "1".repeat(digits)), "1", "0.5", "", "");
        let e = no_panic("load", || load(&text)).expect_err("digits");
        assert!(e.to_string().len() < 600);
    }
    // A long number that is too large for f64 is echoed truncated too.
    let e = load(&arm(&"9".repeat(900), "1", "0.5", "", ""))
        .expect_err("too large")
        .to_string();
    assert!(e.contains("too large for a 64-bit float"), "{e}");
    assert!(e.len() < 600, "{e}");
}

// Issue 16, defect 1: deep nesting in any value overflowed the stack (an abort).
#[test]
fn deep_expressions_in_values_are_errors() {
    let cases = [
        format!("\"{}1{}\"", "(".repeat(7000), ")".repeat(7000)),
        format!("\"{}1\"", "-".repeat(100_000)),
        format!("\"2{}\"", "^1".repeat(30_000)),
    ];
    for (k, v) in cases.into_iter().enumerate() {
        let text = arm(&v, "1", "0.5", "", "");
        let r = std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn(move || load(&text).map(|r| r.name().to_string()))
            .expect("thread")
            .join()
            .expect("no panic");
        match (k, r) {
            // 100,000 minus signs are read in a loop: `-…-1` is -1 or 1, a fine mass... or a
            // negative one, which is an error at the value.
            (1, Ok(_)) => {}
            (_, Err(e)) => {
                let e = e.to_string();
                if k != 1 {
                    assert!(e.contains("nested too deeply"), "{e}");
                    assert!(e.contains("more than 64 levels"), "{e}");
                    assert!(e.contains("arm.yaml:5:"), "{e}");
                }
            }
            (k, Ok(_)) => panic!("case {k} loaded"),
        }
    }
}

// Issue 16, defect 9: a file that is not UTF-8 got no position.
#[test]
fn non_utf8_files_are_errors_at_the_first_invalid_byte() {
    let dir = scratch("utf8");
    let mut yaml = arm("1", "1", "0.5", "", "").into_bytes();
    // Line 2 is `dh: standard`: put a Latin-1 `é` (0xe9) at its column 5.
    let at = yaml.iter().position(|&b| b == b'\n').unwrap() + 1 + 4;
    yaml[at] = 0xe9;
    std::fs::write(dir.join("arm.yaml"), &yaml).expect("write");
    let e = Robot::from_file(dir.join("arm.yaml"), &Config::new())
        .expect_err("not UTF-8")
        .to_string();
    assert!(e.contains("arm.yaml:2:5"), "{e}");
    assert!(e.contains("not UTF-8"), "{e}");
    assert!(e.contains("0xe9"), "{e}");
    let urdf = b"<robot name=\"r\">\n  <link name=\"b\xc3\xa9\xff\"/>\n</robot>\n";
    std::fs::write(dir.join("r.urdf"), urdf).expect("write");
    let e = Robot::from_file(dir.join("r.urdf"), &Config::new())
        .expect_err("not UTF-8")
        .to_string();
    // Columns count characters: `  <link name="bé` is 16 characters.
    assert!(e.contains("r.urdf:2:17"), "{e}");
    // The macro reads the file itself.
    let out = expand(quote_path("arm.yaml"), dir.to_str().unwrap()).to_string();
    assert!(out.contains("arm.yaml:2:5"), "{out}");
    assert!(out.contains("compile_error"), "{out}");
}

// Issue 16, defect 10: negative viscous or Coulomb friction in YAML was accepted.
#[test]
fn negative_friction_is_an_error_at_the_value() {
    for (key, line_text) in [("viscous", "-0.5"), ("coulomb", "-2*0.25")] {
        let other = if key == "viscous" {
            "coulomb"
        } else {
            "viscous"
        };
        let text = arm(
            "1",
            "1",
            "0.5",
            &format!("    friction: {{{other}: 0.1, {key}: {line_text}}}\n"),
            "",
        );
        let e = load(&text).expect_err("negative friction").to_string();
        assert!(e.contains(&format!("negative {key} friction -0.5")), "{e}");
        assert!(e.contains(&at_line(&text, "friction:")), "{e}");
        assert!(e.contains("zero or positive"), "{e}");
    }
    load(&arm(
        "1",
        "1",
        "0.5",
        "    friction: {viscous: 0, coulomb: 0.2}\n",
        "",
    ))
    .expect("loads");
}

// Issue 16, defect 10: a symbolic `base` matrix skipped the orthonormality check.
#[test]
fn symbolic_base_is_checked_exactly() {
    let with_base = |base: &str| {
        format!(
            "{}base: {base}\n",
            arm("1", "1", "0.5", "", "  c: ~\n  s: ~\n  k: ~\n")
        )
    };
    // Not a rotation for any value of k: rows of length² 2.
    let e = load(&with_base(
        "[[1, k, 0, 0], [-k, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]",
    ));
    // (R Rᵀ)_11 = 1 + k² is not constant; (R Rᵀ)_12 = 0 identically; det = 1 + k². So this
    // one is only "unchecked"; a matrix with a constant defect is an error:
    if let Ok(r) = &e {
        assert!(!dyngen::print::unchecked_conditions(r).is_empty());
    }
    let e = load(&with_base(
        "[[k, 0, 0, 0], [0, 2, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]",
    ))
    .expect_err("row 2 has length 2")
    .to_string();
    assert!(e.contains("not a rotation"), "{e}");
    assert!(e.contains("(R Rᵀ)_22 is 4"), "{e}");
    // Rows orthogonal, but the third row has length² 4 whatever k is.
    let e = load(&with_base(
        "[[0, k, 0, 0], [k, 0, 0, 0], [0, 0, -2, 0], [0, 0, 0, 1]]",
    ))
    .expect_err("row 3 has length 2")
    .to_string();
    assert!(e.contains("(R Rᵀ)_33 is 4"), "{e}");
    assert!(e.contains(&at_line(&with_base("[[0"), "base:")), "{e}");
    // A rotation written with free c, s: c² + s² = 1 cannot be checked, and says so.
    let r = load(&with_base(
        "[[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]",
    ))
    .expect("a rotation for c² + s² = 1");
    let notes = dyngen::print::unchecked_conditions(&r);
    assert!(!notes.is_empty());
    assert!(
        notes
            .iter()
            .any(|n| n.contains("`base`") && n.contains("c^2 + s^2")),
        "{notes:?}"
    );
    // Exactly orthonormal symbolic entries are proven: nothing unchecked.
    let r = load(&with_base(
        "[[0, -1, 0, k], [1, 0, 0, 2*k], [0, 0, 1, 0], [0, 0, 0, 1]]",
    ))
    .expect("a rotation");
    assert!(dyngen::print::unchecked_conditions(&r).is_empty());
    // A numeric description has nothing unchecked.
    assert!(
        dyngen::print::unchecked_conditions(&load(&arm("1", "1", "0.5", "", "")).unwrap())
            .is_empty()
    );
}

// Model derivation on values at the edge of the budget stays fast.
#[test]
fn model_on_large_values_stays_bounded() {
    let extra = "  a2: ~\n  b1: ~\n";
    let text = arm("\"(a2+b1+1)^20\"", "1", "\"(a2 + b1)^10\"", "", extra);
    let r = no_panic("load", || load(&text)).expect("within budget");
    let m = no_panic("model", || SymbolicModel::new(&r));
    // b11 = I_zz + m1 (a1 + com)^2 with the symbolic mass and centre of mass: not zero, and
    // in the free symbols a2 and b1.
    assert!(!m.b[0][0].is_zero());
    assert!(m.b[0][0].len() > 10, "{} terms", m.b[0][0].len());
}

// Exponents of a symbol are bounded in every value (64), so the model's products stay below
// the monomial's exponent limit (an assertion at 256) on the largest values accepted.
#[test]
fn high_powers_in_values_do_not_overflow_the_model() {
    let extra = "  x: ~\n";
    let text = arm("\"x^64\"", "\"x^64\"", "\"x^64\"", "", extra).replace(
        "inertia: [0.1, 0.1, 0.1",
        "inertia: [\"x^64\", \"x^64\", \"x^64\"",
    );
    let r = load(&text).expect("loads");
    no_panic("model", || SymbolicModel::new(&r));
    // Generation either succeeds with code that parses, or refuses with a message (a
    // constant out of range): never a panic.
    match no_panic("generate", || codegen::generate(&r, &Config::new())) {
        Ok(code) => {
            syn::parse_file(&code).expect("generated code parses");
        }
        Err(e) => assert!(e.to_string().contains("code generation"), "{e}"),
    }
    // Two links: products of the first link's lengths with the second's.
    let two = text.replace(
        "links:\n",
        "links:\n  - {joint: revolute, a: \"x^64\", alpha: \"pi/2\", d: \"x^64\", theta: 0, mass: \"x^64\", com: [\"x^64\", \"x^64\", 0], inertia: [\"x^64\", \"x^64\", \"x^64\", 0, 0, 0]}\n",
    );
    let r = load(&two).expect("loads");
    no_panic("model", || SymbolicModel::new(&r));
}

// Issue 28, class 1: a parameter named `self` made `generate` panic in the identifier
// constructor (exit 101) while `print` and `eval` accepted the file. Each of the five names that
// cannot be a Rust identifier, not even a raw one, is an error where it is declared, on every
// face (reading, `generate`, `Config::source_text`, the macro).
#[test]
fn names_that_cannot_be_identifiers_are_errors_where_declared() {
    for name in ["self", "Self", "super", "crate", "_"] {
        let extra = format!("  {name}: ~\n");
        let text = arm(&format!("\"{name} + 1\""), "1", "0.5", "", &extra);
        let e = no_panic("load", || load(&text))
            .expect_err("must fail")
            .to_string();
        assert!(e.starts_with("arm.yaml:5:3:"), "{e}");
        assert!(e.contains(&format!("parameter name `{name}`")), "{e}");
        assert!(e.contains("not even raw ones"), "{e}");
        let dir = scratch(&format!("ident-{}", name.len()));
        let file = dir.join("arm.yaml");
        std::fs::write(&file, &text).expect("write");
        let b = no_panic("Config::source_text", || Config::new().source_text(&file))
            .expect_err("Config::source_text must fail")
            .to_string();
        assert!(b.contains(&format!("parameter name `{name}`")), "{b}");
        let out = no_panic("expand", || {
            expand(quote_path("arm.yaml"), dir.to_str().expect("utf-8 dir"))
        })
        .to_string();
        assert!(out.contains("compile_error"), "{out}");
        assert!(out.contains("not even raw ones"), "{out}");
    }
    // Keywords that are raw identifiers stay accepted, as `r#fn`, `r#match` fields.
    let text = arm("\"fn + match\"", "1", "0.5", "", "  fn: ~\n  match: ~\n");
    let code = codegen::generate(&load(&text).expect("loads"), &Config::new()).expect("generates");
    assert!(code.contains("pub r#fn: f64"), "{code}");
    syn::parse_file(&code).expect("parses");
}

// Issue 28, class 1: module names that would shadow the crates generated code names by path.
#[test]
fn module_names_that_shadow_crates_are_refused() {
    let robot = load(&arm("1", "1", "0.5", "", "")).expect("loads");
    for name in ["core", "std", "alloc", "dyngen_rt", "libm"] {
        let opts = {
            let mut conf = Config::new().clone();
            conf.module(name);
            conf
        };
        let e = codegen::generate(&robot, &opts)
            .expect_err("refused")
            .to_string();
        assert!(
            e.contains(&format!("`{name}` would shadow the crate")),
            "{e}"
        );
        let mut o = Config::new();
        o.face(dyngen::Face::Macro);
        let e = o.setting("module", name).expect_err("refused").to_string();
        assert!(
            e.contains(&format!("`module = {name}`")) && e.contains("shadow"),
            "{e}"
        );
    }
}

/// The items of a generated file, as `kind name` (`mod planar`, `const N`, …), outermost first.
fn item_names(code: &str) -> Vec<String> {
    let file = syn::parse_file(code).expect("generated code parses");
    let mut names = Vec::new();
    for item in &file.items {
        match item {
            syn::Item::Mod(m) => {
                names.push(format!("mod {}", m.ident));
                for inner in m.content.iter().flat_map(|c| &c.1) {
                    names.push(match inner {
                        syn::Item::Fn(f) => format!("fn {}", f.sig.ident),
                        syn::Item::Const(c) => format!("const {}", c.ident),
                        syn::Item::Struct(s) => format!("struct {}", s.ident),
                        syn::Item::Impl(_) => "impl".to_string(),
                        other => format!("{:?}", std::mem::discriminant(other)),
                    });
                }
            }
            _ => names.push("other top-level item".to_string()),
        }
    }
    names
}

// Issue 28, class 2: the `@generated` header took the file name raw, so a name holding a
// newline turned the rest of it into live Rust items. Every piece of outside text in the
// generated file (the path in the header and in the module's doc, the robot's name in the doc)
// is escaped or a string literal: the file parses to exactly the items of an ordinary name.
#[test]
fn outside_text_never_becomes_code() {
    let text = arm("1", "1", "0.5", "", "");
    let robot = load(&text).expect("loads");
    let plain = codegen::generate(&robot, &Config::new()).expect("generates");
    let expected = item_names(&plain);
    assert!(
        expected.contains(&"fn inverse_dynamics".to_string()),
        "{expected:?}"
    );
    let hostile = [
        "a\npub const INJECTED: u8 = 1;\n//",
        "a\r\npub fn injected() {}",
        "a */ pub fn injected() {} /*",
        "a\" ] pub fn injected() {} #[doc = \"",
        "a\\\npub fn injected() {}",
        "#[cfg(any())] a\u{2028}pub fn injected() {}",
        "a\u{202e}pub fn injected() {}",
        "x.yaml\n#![no_std]\nmod injected {}",
    ];
    for name in hostile {
        let opts = {
            let mut conf = Config::new().clone();
            conf.source(name.to_string());
            conf
        };
        let code = codegen::generate(&robot, &opts).expect("generates");
        let first = code.lines().next().expect("a header");
        assert!(
            first.starts_with("// @generated by dyngen from "),
            "{first}"
        );
        assert!(first.ends_with("— do not edit"), "{first:?}");
        assert_eq!(item_names(&code), expected, "{name:?}:\n{code}");
        // The same through a real file of that name, by `Config::source_text` (where the file system
        // allows the name).
        let dir = scratch("names");
        let file = dir.join(name.replace('/', "_"));
        if std::fs::write(&file, &text).is_ok() {
            let code = Config::new()
                .module("arm")
                .source_text(&file)
                .expect("generates");
            assert_eq!(item_names(&code), expected, "{name:?}");
            let _ = std::fs::remove_file(&file);
        }
    }
    // A URDF robot's name is any text: it is mangled to letters, digits and `_` when read,
    // and a module of that name holds exactly the ordinary items.
    let urdf = r#"<robot name="arm&#10;*/ pub fn injected() {} /*&#10;#[doc = &quot;">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0.5 0 0"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#;
    let r = Robot::from_text("arm.urdf", urdf, &Config::new()).expect("loads");
    assert!(
        r.name()
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_'),
        "{:?}",
        r.name()
    );
    let code = codegen::generate(&r, &Config::new()).expect("generates");
    let names = item_names(&code);
    assert_eq!(names.first(), Some(&format!("mod {}", r.name())));
    assert!(!names.iter().any(|n| n == "fn injected"), "{names:?}");
    let urdf_plain = Robot::from_text(
        "arm.urdf",
        &urdf.replacen(
            r#"name="arm&#10;*/ pub fn injected() {} /*&#10;#[doc = &quot;""#,
            r#"name="arm""#,
            1,
        ),
        &Config::new(),
    )
    .expect("loads");
    let plain_names =
        item_names(&codegen::generate(&urdf_plain, &Config::new()).expect("generates"));
    assert_eq!(names[1..], plain_names[1..]);
}

// Issue 28 item 7: `!!binary MSsx` was decoded and read as `1+1` (and `!!binary AAAA` put NUL
// bytes into the message); every tag but the YAML core ones is refused at the tag, on the
// library's and the macro's faces alike.
#[test]
fn non_core_yaml_tags_are_refused_on_every_face() {
    let dir = scratch("tags");
    for (mass, tag) in [
        ("!!binary MSsx", "!!binary"),
        ("!!binary AAAA", "!!binary"),
        ("!!timestamp 2001-12-14", "!!timestamp"),
    ] {
        let text = arm(mass, "1", "0.5", "", "");
        let want = format!(
            "{}7: unsupported YAML tag `{tag}`",
            at_line(&text, "m1: !!")
        );
        let e = load(&text).expect_err("a tag").to_string();
        assert!(e.contains(&want), "`{want}` not in: {e}");
        assert!(!e.contains('\0'), "{e:?}");
        std::fs::write(dir.join("arm.yaml"), &text).expect("write");
        let e = Robot::from_file(dir.join("arm.yaml"), &Config::new())
            .expect_err("a tag")
            .to_string();
        assert!(e.contains(&want), "`{want}` not in: {e}");
        let out = expand(quote_path("arm.yaml"), dir.to_str().unwrap()).to_string();
        assert!(out.contains("compile_error"), "{out}");
        assert!(out.contains(&want), "`{want}` not in: {out}");
    }
    // A core tag on a value it fits is accepted.
    load(&arm("!!float 1", "!!str 1", "0.5", "", "")).expect("core tags");
}

/// Found by the structured fuzzer (issue 28, class 12): a mass of 1e308 on a link with a
/// numeric twist (4.17 rad: its cosine and sine are residues) made `generate` loop forever
/// (the scientific form of a constant beyond f64 divided +∞ by 10 until it was below 10)
/// and `print` panic formatting such a coefficient. Both now end: `generate` with an error
/// naming the function, `print` with every number in scientific form.
#[test]
fn a_huge_mass_on_a_numeric_twist_neither_hangs_nor_panics() {
    let text = "name: two\ndh: standard\ngravity: [0, -9.81, 0]\nparams:\n  m1: 1e308\nlinks:\n  \
                - {joint: revolute, a: 2.51, alpha: 4.17, d: 0, theta: 0, mass: m1, com: [0.5, \
                0, 0], inertia: [0.1, 0.1, 0.1, 0, 0, 0]}\n  - {joint: revolute, a: 1, alpha: \
                0, d: 0, theta: 0, mass: 2, com: [0.5, 0, 0], inertia: [0.1, 0.2, 0.25, 0, 0, \
                0]}\n";
    let robot = Robot::from_yaml("two.yaml", text, &Config::new()).expect("loads");
    let e = no_panic("generate", || codegen::generate(&robot, &Config::new()))
        .expect_err("a constant beyond f64")
        .to_string();
    assert!(e.starts_with("code generation of `"), "{e}");
    assert!(e.contains("too large for f64"), "{e}");
    let model = SymbolicModel::new(&robot);
    let parts = dyngen::print::Part::MODEL;
    let e = no_panic("render", || {
        dyngen::print::render(&robot, &model, parts, dyngen::print::Format::Text)
    })
    .expect_err("coefficients beyond f64 known by their f64 value only")
    .to_string();
    assert!(e.contains("beyond f64's range"), "{e}");
}

/// Products of a numeric angle's cosine and sine are carried by their residue and `f64`
/// value: one that overflows has lost its digits, and `print` refuses it, naming the entry,
/// instead of writing `inf` as a coefficient.
#[test]
fn a_coefficient_overflowed_in_f64_is_refused_not_printed_as_inf() {
    let link = |m: &str| {
        format!(
            "  - {{joint: revolute, a: 1, alpha: 4.17, d: 0, theta: 0, mass: {m}, com: [0.5, \
             0.2, 0.1], inertia: [1, 1, 1, 0, 0, 0]}}\n"
        )
    };
    let text = |m: &str| {
        format!(
            "name: two\ndh: standard\ngravity: [0, -9.81, 0]\nlinks:\n{}{}",
            link(m),
            link(m)
        )
    };
    let print = |m: &str| {
        let robot = Robot::from_yaml("two.yaml", &text(m), &Config::new()).expect("loads");
        let model = SymbolicModel::new(&robot);
        let parts = dyngen::print::Part::MODEL;
        dyngen::print::render(&robot, &model, parts, dyngen::print::Format::Text)
    };
    let e = print("1e308")
        .expect_err("overflowed coefficients")
        .to_string();
    assert!(
        e.starts_with("`b11`: a coefficient is beyond f64's range"),
        "{e}"
    );
    assert!(e.len() < 400, "{e}");
    // The same arm at a mass f64 holds prints, and no coefficient is infinite.
    let out = print("1e3").expect("prints");
    assert!(!out.contains("inf"), "{out}");
    assert!(out.contains("b11 = "), "{out}");
    // Exact values beyond f64 (no numeric angle) keep their digits: scientific form.
    let exact = text("1e308").replace("alpha: 4.17", "alpha: 0");
    let robot = Robot::from_yaml("two.yaml", &exact, &Config::new()).expect("loads");
    let model = SymbolicModel::new(&robot);
    let parts = dyngen::print::Part::MODEL;
    let out = dyngen::print::render(&robot, &model, parts, dyngen::print::Format::Text)
        .expect("exact coefficients print");
    assert!(!out.contains("inf"), "{out}");
    assert!(out.contains("e308*"), "{out}");
}

/// Found by the long fuzz run: exact arithmetic on numbers of thousands of digits (here the
/// base rotation's orthogonality check squares (10¹⁷³⁵ − 1)/10²⁰³⁴) made the big-integer
/// crate panic in its recursive division. Numbers that long are carried by their residue
/// and f64 value instead: the description loads, or is refused with an error.
#[test]
fn numbers_of_thousands_of_digits_do_not_reach_the_big_integer_division() {
    let tiny = |zeros: usize| format!("0.{}1", "0".repeat(zeros));
    let entry = format!("(0.01)*(a1 + {}) + -1e-300 + {}", tiny(1226), tiny(2033));
    let text = format!(
        "name: fuzz\ndh: standard\ngravity: [0, 0, -9.81]\nparams:\n  a1: ~\nlinks:\n  - \
         {{joint: prismatic, a: 0, alpha: 0, d: 0, theta: 0, mass: 0, com: [0, 0, 0], \
         inertia: [0, 0, 0, 0, 0, 0]}}\nbase: [[\"0\", \"{entry}\", 0, \"0\"], [\"-({entry})\", \
         \"0\", 0, \"0\"], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
    );
    let r = no_panic("from_yaml", || {
        Robot::from_yaml("fuzz.yaml", &text, &Config::new())
    });
    if let Err(e) = r {
        let m = e.to_string();
        assert!(m.len() < 2000, "{m}");
        assert!(m.starts_with("fuzz.yaml:"), "{m}");
    }
}
