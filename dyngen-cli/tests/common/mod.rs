//! What the CLI's test files share: the workspace root and a `dyngen` run from it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root, where `robots/` is.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// Runs `dyngen` from the workspace root.
pub fn dyngen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dyngen"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("dyngen runs")
}
