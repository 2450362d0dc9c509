//! Compile-fail tests of `dynamics!`: every problem — a missing file, a YAML syntax error, an
//! unknown key, an unknown symbol, a bad or unknown setting, an internal panic — is a compile
//! error on the string literal (or the setting) whose message carries the description's
//! file:line:col and a hint. The expected messages are `tests/ui/*.stderr`
//! (`DYNGEN_BLESS=1 cargo test -p dyngen-macros --test compile_fail` rewrites them).
//!
//! Each case is compiled by rustc against the proc-macro library this test was itself built
//! with (found beside the test binary), with `CARGO_MANIFEST_DIR` set to `tests/`, so the
//! cases name their descriptions `"ui/x.yaml"` and the messages hold no machine-specific path.
//! (trybuild, used before, rebuilt dyngen and every dependency in its own target directory:
//! about 5 of CI's minutes on 2 cores.)

use std::path::{Path, PathBuf};
use std::process::Command;

/// The newest `dyngen_macros` proc-macro library in the directory of this test binary
/// (`target/<profile>/deps`), which cargo built for this test.
fn proc_macro_library(deps: &Path) -> PathBuf {
    let prefix = format!("{}dyngen_macros-", std::env::consts::DLL_PREFIX);
    std::fs::read_dir(deps)
        .expect("the deps directory")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                n.starts_with(&prefix) && n.ends_with(std::env::consts::DLL_SUFFIX)
            })
        })
        .max_by_key(|p| {
            std::fs::metadata(p)
                .and_then(|m| m.modified())
                .expect("modification time")
        })
        .expect("the dyngen_macros proc-macro library next to the test binary")
}

/// rustc's diagnostics without the summary lines that follow them.
fn normalized(stderr: &str) -> String {
    let mut lines: Vec<&str> = stderr
        .lines()
        .filter(|l| {
            !l.starts_with("error: aborting due to") && !l.starts_with("For more information about")
        })
        .collect();
    while lines.last().is_some_and(|l| l.trim().is_empty()) {
        lines.pop();
    }
    lines.join("\n") + "\n"
}

#[test]
fn problems_are_compile_errors_on_the_literal() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let deps = std::env::current_exe()
        .expect("the test binary")
        .parent()
        .expect("its directory")
        .to_path_buf();
    let library = proc_macro_library(&deps);
    let out = std::env::temp_dir().join(format!("dyngen-compile-fail-{}", std::process::id()));
    std::fs::create_dir_all(&out).expect("scratch directory");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    let bless = std::env::var_os("DYNGEN_BLESS").is_some();
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root.join("tests/ui"))
        .expect("tests/ui")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "rs"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 7, "the cases of tests/ui: {cases:?}");
    let mut failures = Vec::new();
    for case in &cases {
        let relative = case.strip_prefix(root).expect("under the crate");
        let output = Command::new(&rustc)
            .current_dir(root)
            .env("CARGO_MANIFEST_DIR", root.join("tests"))
            .args(["--edition=2021", "--crate-type=bin", "--emit=metadata"])
            .args(["--color=never", "--error-format=human"])
            .arg("-L")
            .arg(format!("dependency={}", deps.display()))
            .arg("--extern")
            .arg(format!("dyngen_macros={}", library.display()))
            .arg("--out-dir")
            .arg(&out)
            .arg(relative)
            .output()
            .expect("rustc runs");
        let got = normalized(&String::from_utf8_lossy(&output.stderr));
        let expected_path = case.with_extension("stderr");
        if output.status.success() {
            failures.push(format!("{}: compiled, but must not", relative.display()));
            continue;
        }
        if bless {
            std::fs::write(&expected_path, &got).expect("write the expected messages");
            continue;
        }
        let want = std::fs::read_to_string(&expected_path).unwrap_or_default();
        if got != want {
            failures.push(format!(
                "{}: messages differ\n--- expected ({})\n{want}--- got\n{got}",
                relative.display(),
                expected_path.display()
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}
