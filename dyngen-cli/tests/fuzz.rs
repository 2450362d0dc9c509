//! Fuzzing of the command line (issue 16): its subcommands on random descriptions (the
//! inputs of the library's fuzz tests, `dyngen/tests/support/fuzz_inputs.rs`, which fuzz the
//! library itself in `dyngen/tests/fuzz.rs`).
//!
//! The case count is kept small so that the suite runs in seconds in a debug build;
//! `PROPTEST_CASES=1000 cargo test -p dyngen-cli --test all fuzz::` fuzzes longer.

#[path = "../../dyngen/tests/support/fuzz_inputs.rs"]
mod inputs;

use inputs::{description, garbage, numeric_edit, runner, urdf};
use proptest::prelude::*;

/// The CLI's subcommands on random descriptions (YAML and URDF) written to a scratch
/// directory: each ends with status 0 or 1 and a message, never a panic (status 101) or a
/// signal.
#[test]
fn cli_subcommands_never_panic() {
    let dir = std::env::temp_dir().join(format!("dyngen-fuzz-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let strategy = prop_oneof![
        numeric_edit().prop_map(|t| ("r.yaml", t)),
        description().prop_map(|t| ("r.yaml", t)),
        garbage().prop_map(|t| ("r.yaml", t)),
        urdf().prop_map(|t| ("r.urdf", t)),
    ];
    runner(12)
        .run(&strategy, |(name, text)| {
            let path = dir.join(name);
            std::fs::write(&path, &text).expect("write");
            let path = path.to_str().expect("utf-8 path").to_string();
            let out_rs = dir.join("out.rs").to_str().expect("utf-8 path").to_string();
            let runs: [&[&str]; 4] = [
                &["print", &path],
                &["eval", &path, "--q", "0.1,0.2", "--qd", "1,-1"],
                &["generate", &path, "-o", &out_rs],
                &[
                    "print",
                    &path,
                    "--tip",
                    "l1",
                    "--lock",
                    "j0=0.1",
                    "--gravity",
                    "0,0,-1",
                ],
            ];
            for args in runs {
                let out = std::process::Command::new(env!("CARGO_BIN_EXE_dyngen"))
                    .args(args)
                    .output()
                    .expect("dyngen runs");
                let stderr = String::from_utf8_lossy(&out.stderr);
                prop_assert!(
                    matches!(out.status.code(), Some(0 | 1)) && !stderr.contains("panicked"),
                    "dyngen {args:?} ended with {:?}:\n{stderr}\non:\n{text}",
                    out.status
                );
            }
            Ok(())
        })
        .unwrap();
}
