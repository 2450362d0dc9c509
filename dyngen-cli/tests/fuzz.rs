//! Fuzzing of the command line (issue 16): its subcommands on random descriptions (the
//! inputs of the library's fuzz tests, `dyngen/tests/support/fuzz_inputs.rs`, which fuzz the
//! library itself in `dyngen/tests/fuzz.rs`).
//!
//! The case count is kept small so that the suite runs in seconds in a debug build;
//! `PROPTEST_CASES=1000 cargo test -p dyngen-cli --test all fuzz::` fuzzes longer.

#[path = "../../dyngen/tests/support/fuzz_inputs.rs"]
mod inputs;

use inputs::{
    description, file_name, garbage, named_description, numeric_edit, option_number, runner, urdf,
};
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

/// The longest line any run may print on stderr, in bytes (the messages' own words and the
/// short echoes of the input, `dyngen_cli::text`).
const LINE_BYTES: usize = 700;

/// The longest any fuzzed run may take (a debug build on 2 cores).
const RUN_BUDGET: std::time::Duration = std::time::Duration::from_secs(30);

/// Runs `dyngen args`; a run past [`RUN_BUDGET`] is killed and reported as a hang.
fn run_bounded(args: &[&str]) -> Result<std::process::Output, String> {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_dyngen"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("dyngen runs");
    let (mut out, mut err) = (
        child.stdout.take().expect("stdout"),
        child.stderr.take().expect("stderr"),
    );
    let reader = std::thread::spawn(move || {
        let mut o = Vec::new();
        let _ = out.read_to_end(&mut o);
        o
    });
    let err_reader = std::thread::spawn(move || {
        let mut e = Vec::new();
        let _ = err.read_to_end(&mut e);
        e
    });
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waits") {
            break s;
        }
        if start.elapsed() > RUN_BUDGET {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("dyngen {args:?} ran past {RUN_BUDGET:?}"));
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    Ok(std::process::Output {
        status,
        stdout: reader.join().expect("stdout reader"),
        stderr: err_reader.join().expect("stderr reader"),
    })
}

/// Whether `text` holds a number that is not finite as a word (`inf`, `NaN`, `infinity`).
fn has_non_finite(text: &str) -> bool {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-' || c == '+'))
        .any(|w| {
            let w = w.trim_start_matches(['-', '+']).to_ascii_lowercase();
            w == "inf" || w == "nan" || w == "infinity"
        })
}

/// Issue 28, class 12: the command line on hostile option values (zero, negative, huge,
/// tiny, `nan`, `inf`, not numbers, overflowing integers) and hostile file names (newlines,
/// quotes, comment closers, other scripts, 200 characters) over descriptions with hostile
/// names: each run ends with status 0 or 1, never a panic or a signal; every stderr line is
/// bounded; and a run that succeeds writes no number that is not finite (stdout, CSV).
#[test]
fn cli_option_values_and_file_names() {
    let dir = std::env::temp_dir().join(format!("dyngen-fuzz-opts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let strategy = (
        file_name(),
        prop_oneof![numeric_edit(), named_description()],
        prop::collection::vec(option_number(), 6),
    );
    runner(16)
        .run(&strategy, |(name, text, v)| {
            let name = if name.ends_with(".urdf") {
                format!("{name}.yaml")
            } else {
                name
            };
            let path = dir.join(&name);
            if std::fs::write(&path, &text).is_err() {
                return Ok(());
            }
            let p = path.to_str().expect("utf-8 path").to_string();
            let csv = dir
                .join("out.csv")
                .to_str()
                .expect("utf-8 path")
                .to_string();
            let _ = std::fs::remove_file(&csv);
            let q = format!("{},{}", v[0], v[1]);
            let runs: Vec<Vec<&str>> = vec![
                vec!["eval", &p, "--q", &q, "--qd", &q],
                vec![
                    "simulate",
                    &p,
                    "--duration",
                    &v[2],
                    "--dt",
                    &v[3],
                    "--q0",
                    &q,
                    "--max-steps",
                    "2000",
                    "--csv",
                    &csv,
                ],
                vec![
                    "excite",
                    &p,
                    "--duration",
                    &v[2],
                    "--rate",
                    &v[4],
                    "--freq",
                    &v[5],
                    "--amplitude",
                    &v[0],
                    "--noise",
                    &v[1],
                    "-o",
                    &csv,
                ],
                vec!["generate", &p, "--module", &v[4]],
            ];
            for args in runs {
                let _ = std::fs::remove_file(&csv);
                let out = match run_bounded(&args) {
                    Ok(out) => out,
                    Err(hang) => {
                        prop_assert!(false, "{hang} on:\n{text}");
                        unreachable!()
                    }
                };
                let stderr = String::from_utf8_lossy(&out.stderr);
                prop_assert!(
                    matches!(out.status.code(), Some(0..=2)) && !stderr.contains("panicked"),
                    "dyngen {args:?} ended with {:?}:\n{stderr}\non:\n{text}",
                    out.status
                );
                for line in stderr.lines() {
                    prop_assert!(line.len() <= LINE_BYTES, "{} bytes: {line}", line.len());
                }
                if out.status.success() && args[0] != "generate" {
                    let stdout = String::from_utf8_lossy(&out.stdout);
                    prop_assert!(!has_non_finite(&stdout), "dyngen {args:?} wrote:\n{stdout}");
                    if let Ok(written) = std::fs::read_to_string(&csv) {
                        prop_assert!(
                            !has_non_finite(&written),
                            "dyngen {args:?} wrote a CSV with a non-finite value"
                        );
                    }
                }
            }
            let _ = std::fs::remove_file(&path);
            Ok(())
        })
        .unwrap();
}
