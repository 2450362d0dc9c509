//! Structure-aware fuzzing of the library's faces (issue 16): random robot descriptions —
//! chains of 1–4 joints whose values are random expressions with deep nesting and huge or
//! tiny numbers, random garbage, random URDF (`support/fuzz_inputs.rs`) — are fed to
//! `Robot::from_text`, and whatever loads to `SymbolicModel::new`, `codegen::generate` and the
//! macro's `expand` (small robots only). Every call must return (a result or an error)
//! without panicking, within its budget. The command line's subcommands on the same inputs
//! are fuzzed in `dyngen-cli/tests/fuzz.rs`.
//!
//! The case counts are kept small so that the suite runs in seconds in a debug build;
//! `PROPTEST_CASES=1000 cargo test -p dyngen --test fuzz` fuzzes longer, and
//! `DYNGEN_FUZZ_RANDOM=1` draws new cases each run instead of the fixed seed. The long run of
//! issue 28 (docs/cli.md, "Fuzzing") is `scripts/fuzz_long.sh`.

#[path = "support/fuzz_inputs.rs"]
mod inputs;

use dyngen::codegen::{self, expand};
use dyngen::{Config, Robot, SymbolicModel};
use inputs::{
    description, file_name, garbage, named_description, named_urdf, numeric_edit, runner, urdf,
};
use proptest::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// Runs `f`; a panic fails the property with `what` and the input, and so does a call that
/// takes longer than `budget`.
fn guarded<T>(what: &str, input: &str, budget: Duration, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let r = catch_unwind(AssertUnwindSafe(f));
    let elapsed = t.elapsed();
    let shown: String = input.chars().take(2000).collect();
    if std::env::var_os("DYNGEN_FUZZ_STATS").is_some() && elapsed > Duration::from_secs(2) {
        eprintln!("slow: {what} took {elapsed:?} on:\n{shown}");
    }
    match r {
        Ok(v) => {
            assert!(
                elapsed <= budget,
                "{what} took {elapsed:?} (budget {budget:?}) on:\n{shown}"
            );
            v
        }
        Err(p) => {
            let msg = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            panic!("{what} panicked (`{msg}`) on:\n{shown}")
        }
    }
}
/// Loads `text` as `file`; for what loads, derives the model and generates code when the
/// robot is small, and expands the macro on it from a scratch directory.
fn drive(file: &str, text: &str, deep: bool) {
    let opts = Config::new();
    let r = guarded("Robot::from_text", text, Duration::from_secs(10), || {
        Robot::from_text(file, text, &opts)
    });
    if std::env::var_os("DYNGEN_FUZZ_STATS").is_some() {
        eprintln!(
            "{file}: {}",
            r.as_ref().map_or_else(
                |e| e
                    .to_string()
                    .lines()
                    .next()
                    .unwrap_or("")
                    .chars()
                    .take(150)
                    .collect::<String>(),
                |r| format!("LOADED n={}", r.n())
            )
        );
    }
    let Ok(robot) = r else { return };
    let _ = guarded(
        "unchecked_conditions",
        text,
        Duration::from_secs(10),
        || dyngen::print::unchecked_conditions(&robot),
    );
    if !deep || robot.n() > 2 {
        return;
    }
    let small = robot
        .params()
        .iter()
        .all(|p| p.value.as_ref().is_none_or(|v| v.len() <= 4));
    if !small {
        return;
    }
    let model = guarded("SymbolicModel::new", text, Duration::from_secs(30), || {
        SymbolicModel::new(&robot)
    });
    // What `print` writes: an error, or text without a non-finite number.
    let printed = guarded("print::render", text, Duration::from_secs(30), || {
        let parts = dyngen::print::Part::MODEL;
        dyngen::print::render(&robot, &model, parts, dyngen::print::Format::Text)
    });
    if let Ok(out) = printed {
        let mut words = out.split(|c: char| !c.is_ascii_alphanumeric());
        let bad = words.any(|w| w == "inf" || w == "NaN");
        assert!(!bad, "print wrote a non-finite number:\n{out}\non:\n{text}");
    }
    let _ = guarded("codegen::generate", text, Duration::from_secs(60), || {
        codegen::generate(&robot, &Config::new())
    });
}
#[test]
fn random_descriptions_never_panic() {
    runner(128)
        .run(&description(), |text| {
            drive("fuzz.yaml", &text, false);
            Ok(())
        })
        .unwrap();
}

#[test]
fn numeric_edits_reach_the_model_and_codegen_without_panics() {
    runner(24)
        .run(&numeric_edit(), |text| {
            drive("two.yaml", &text, true);
            Ok(())
        })
        .unwrap();
}

#[test]
fn garbage_never_panics() {
    runner(128)
        .run(&garbage(), |text| {
            drive("junk.yaml", &text, false);
            Ok(())
        })
        .unwrap();
}

#[test]
fn random_urdf_never_panics() {
    runner(128)
        .run(&urdf(), |text| {
            drive("fuzz.urdf", &text, false);
            Ok(())
        })
        .unwrap();
}

/// The macro's expansion on random descriptions written to a scratch directory: always
/// tokens (a module, or a `compile_error!`), never a panic.
#[test]
fn macro_expansion_never_panics() {
    let dir = std::env::temp_dir().join(format!("dyngen-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let d = dir.to_str().expect("utf-8 path").to_string();
    let strategy = prop_oneof![numeric_edit(), description(), garbage()];
    runner(12)
        .run(&strategy, |text| {
            std::fs::write(dir.join("r.yaml"), &text).expect("write");
            let lit = proc_macro2::TokenTree::Literal(proc_macro2::Literal::string("r.yaml"));
            let out = guarded("expand", &text, Duration::from_secs(60), || {
                expand(lit.into(), &d).to_string()
            });
            prop_assert!(
                out.contains("pub mod") || out.contains("compile_error"),
                "{out}"
            );
            Ok(())
        })
        .unwrap();
}

/// The longest message a library error may have: its own words and the truncated echoes of
/// the input (a 5,000-character name is echoed in its first and last few characters).
const MESSAGE_BYTES: usize = 2000;

/// Every float literal of `tokens` (outside strings) is finite.
fn literals_are_finite(tokens: proc_macro2::TokenStream) -> Result<(), String> {
    for t in tokens {
        match t {
            proc_macro2::TokenTree::Group(g) => literals_are_finite(g.stream())?,
            proc_macro2::TokenTree::Literal(l) => {
                let text = l.to_string();
                if text.starts_with('"') || text.starts_with('\'') || text.starts_with('r') {
                    continue;
                }
                let digits = text.trim_end_matches("f64").trim_end_matches("f32");
                if let Ok(x) = digits.replace('_', "").parse::<f64>() {
                    if !x.is_finite() {
                        return Err(text);
                    }
                }
            }
            proc_macro2::TokenTree::Ident(i) => {
                let i = i.to_string();
                if i == "INFINITY" || i == "NEG_INFINITY" || i == "NAN" {
                    return Err(i);
                }
            }
            proc_macro2::TokenTree::Punct(_) => {}
        }
    }
    Ok(())
}

/// Generated source: it parses as Rust, holds exactly one item (the module: nothing of the
/// outside text became an item) and no literal that is not finite.
fn check_code(code: &str) -> Result<(), String> {
    let file = syn::parse_file(code).map_err(|e| format!("does not parse: {e}"))?;
    if file.items.len() != 1 || !matches!(file.items[0], syn::Item::Mod(_)) {
        return Err(format!("{} items, not one module", file.items.len()));
    }
    let tokens: proc_macro2::TokenStream = code.parse().map_err(|e| format!("{e:?}"))?;
    literals_are_finite(tokens).map_err(|l| format!("a literal that is not finite: {l}"))
}

/// Issue 28, class 12: descriptions whose robot, link, joint and parameter names are hostile
/// (keywords, the generated code's own words, the model's symbols, comment closers, newlines,
/// quotes, other scripts, very long names), YAML and URDF, through loading, `generate` and
/// the macro's expansion: every error message is bounded, and every generated module parses
/// as exactly one module with finite literals.
#[test]
fn hostile_names_are_bounded_errors_or_code_that_parses() {
    let dir = std::env::temp_dir().join(format!("dyngen-fuzz-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let d = dir.to_str().expect("utf-8 path").to_string();
    let strategy = prop_oneof![
        named_description().prop_map(|t| ("n.yaml", t)),
        named_urdf().prop_map(|t| ("n.urdf", t)),
    ];
    runner(48)
        .run(&strategy, |(file, text)| {
            let loaded = guarded("Robot::from_text", &text, Duration::from_secs(10), || {
                Robot::from_text(file, &text, &Config::new())
            });
            let code = loaded.and_then(|robot| {
                guarded("codegen::generate", &text, Duration::from_secs(60), || {
                    codegen::generate(&robot, &Config::new())
                })
            });
            match code {
                Err(e) => {
                    let m = e.to_string();
                    prop_assert!(m.len() <= MESSAGE_BYTES, "{} bytes: {m}", m.len());
                }
                Ok(code) => {
                    if let Err(why) = check_code(&code) {
                        prop_assert!(false, "generated code {why}:\n{code}\non:\n{text}");
                    }
                }
            }
            // The macro on the same description: a module that parses, or a bounded error.
            std::fs::write(dir.join(file), &text).expect("write");
            let lit = proc_macro2::TokenTree::Literal(proc_macro2::Literal::string(file));
            let out = guarded("expand", &text, Duration::from_secs(60), || {
                expand(lit.into(), &d)
            });
            let shown = out.to_string();
            if shown.contains("compile_error") {
                prop_assert!(shown.len() <= MESSAGE_BYTES + 100, "{shown}");
            } else {
                let parsed = syn::parse2::<syn::File>(out);
                prop_assert!(parsed.is_ok(), "expansion does not parse: {shown}");
            }
            Ok(())
        })
        .unwrap();
}

/// Class 12: hostile file names (newlines, comment closers, quotes, `#[`, other scripts,
/// 200 characters) through `Robot::from_file` and `generate`: the name reaches the generated
/// file's header and module doc, and the code still parses as exactly one module.
#[test]
fn hostile_file_names_never_become_code() {
    let dir = std::env::temp_dir().join(format!("dyngen-fuzz-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let text = "name: arm\ndh: standard\ngravity: [0, 0, -9.81]\nlinks:\n  - {joint: revolute, \
                a: 1, alpha: 0, d: 0, theta: 0, mass: 1, com: [0.5, 0, 0], inertia: [0.1, 0.1, \
                0.1, 0, 0, 0]}\n";
    runner(32)
        .run(&file_name(), |name| {
            let path = dir.join(&name);
            if std::fs::write(&path, text).is_err() {
                return Ok(()); // a name this file system refuses
            }
            let r = guarded("from_file", &name, Duration::from_secs(10), || {
                Robot::from_file(&path, &Config::new())
            });
            let _ = std::fs::remove_file(&path);
            match r {
                Err(e) => {
                    let m = e.to_string();
                    prop_assert!(m.len() <= MESSAGE_BYTES, "{} bytes: {m}", m.len());
                }
                Ok(robot) => {
                    let code = codegen::generate(&robot, &Config::new()).expect("generates");
                    if let Err(why) = check_code(&code) {
                        prop_assert!(false, "generated code {why} for {name:?}:\n{code}");
                    }
                }
            }
            Ok(())
        })
        .unwrap();
}
