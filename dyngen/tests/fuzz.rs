//! Structure-aware fuzzing of the library's faces (issue 16): random robot descriptions —
//! chains of 1–4 joints whose values are random expressions with deep nesting and huge or
//! tiny numbers, random garbage, random URDF (`support/fuzz_inputs.rs`) — are fed to
//! `Robot::from_text`, and whatever loads to `SymbolicModel::new`, `codegen::generate` and the
//! macro's `expand` (small robots only). Every call must return (a result or an error)
//! without panicking, within its budget. The command line's subcommands on the same inputs
//! are fuzzed in `dyngen-cli/tests/fuzz.rs`.
//!
//! The case counts are kept small so that the suite runs in seconds in a debug build;
//! `PROPTEST_CASES=1000 cargo test -p dyngen --test fuzz` fuzzes longer.

#[path = "support/fuzz_inputs.rs"]
mod inputs;

use dyngen::codegen::{self, expand};
use dyngen::{Config, Robot, SymbolicModel};
use inputs::{description, garbage, numeric_edit, runner, urdf};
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
    guarded("SymbolicModel::new", text, Duration::from_secs(30), || {
        SymbolicModel::new(&robot);
    });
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
