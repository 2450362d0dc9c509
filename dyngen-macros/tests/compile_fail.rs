//! Compile-fail tests of `dynamics!` (trybuild): every problem — a missing file, a YAML
//! syntax error, an unknown key, an unknown symbol, a bad or unknown setting — is a compile
//! error on the string literal (or the setting) whose message carries the description's
//! file:line:col and a hint. The expected messages are `tests/ui/*.stderr`
//! (`TRYBUILD=overwrite cargo test -p dyngen-macros --test compile_fail` rewrites them).
//!
//! trybuild compiles the cases as binaries of a scratch crate in
//! `<target>/tests/trybuild/dyngen-macros`, which is the `CARGO_MANIFEST_DIR` the macro
//! resolves paths against; the small YAML files next to the cases are copied to `ui/` there,
//! so the cases name them `"ui/x.yaml"` and the messages hold no machine-specific path.

use std::path::PathBuf;

/// Cargo's target directory, as trybuild finds it (`cargo metadata`).
fn target_dir() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let out = std::process::Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    let json = String::from_utf8(out.stdout).expect("utf-8 metadata");
    let key = "\"target_directory\":\"";
    let start = json.find(key).expect("metadata has target_directory") + key.len();
    let end = start + json[start..].find('"').expect("closing quote");
    PathBuf::from(json[start..end].replace("\\\\", "\\"))
}

#[test]
fn problems_are_compile_errors_on_the_literal() {
    let ui = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/ui");
    let scratch = target_dir().join("tests/trybuild/dyngen-macros/ui");
    std::fs::create_dir_all(&scratch).expect("scratch dir");
    for entry in std::fs::read_dir(ui).expect("tests/ui") {
        let path = entry.expect("dir entry").path();
        if path.extension().is_some_and(|e| e == "yaml") {
            let name = path.file_name().expect("file name");
            std::fs::copy(&path, scratch.join(name)).expect("copy fixture");
        }
    }
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
