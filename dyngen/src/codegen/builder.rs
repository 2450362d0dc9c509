//! The build-script face: a [`Config`] writes a description's module into `OUT_DIR` and tells
//! Cargo to rerun when the description changes.

use super::driver::{generate, generate_files, Source};
use super::{File, Lang};
use crate::config::Config;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

impl Config {
    /// The generated module of the description at `path`, as source text: the driver
    /// [`crate::generate`] with this configuration (the description's warnings are not
    /// reported: [`crate::generate`] takes them).
    ///
    /// # Errors
    /// As [`crate::generate`]; [`Error::Request`] for another language than Rust (see
    /// [`Config::write_files_to`]).
    pub fn source_text(&self, path: impl AsRef<Path>) -> Result<String> {
        let path = path.as_ref();
        self.rust_only("Config::source_text")?;
        let mut config = self.clone();
        if config.source.is_empty() {
            config.source = path.display().to_string();
        }
        generate(Source::File(path), &config, &mut |_| {})?.text()
    }

    /// Writes the module of the description at `path` to `file`.
    ///
    /// # Errors
    /// As [`Config::source_text`], and [`Error::Write`] when the file cannot be written.
    pub fn write_to(&self, path: impl AsRef<Path>, file: impl AsRef<Path>) -> Result<()> {
        let file = file.as_ref();
        let text = self.source_text(path)?;
        std::fs::write(file, text).map_err(|source| Error::Write {
            path: file.display().to_string(),
            source,
        })
    }

    /// Writes the files of the description at `path` in this configuration's language
    /// ([`Config::lang`]) into the directory `dir` (created if missing): `NAME.rs`, or
    /// `NAME.h` and `NAME.c` (and `NAME.hpp` for C++). Returns the files written.
    ///
    /// # Errors
    /// As [`crate::codegen::generate_files`], and [`Error::Write`] when a file cannot be
    /// written.
    pub fn write_files_to(
        &self,
        path: impl AsRef<Path>,
        dir: impl AsRef<Path>,
    ) -> Result<Vec<PathBuf>> {
        let path = path.as_ref();
        let mut config = self.clone();
        if config.source.is_empty() {
            config.source = path.display().to_string();
        }
        let (_, files) = generate_files(Source::File(path), &config, &mut |_| {})?;
        write_all(dir.as_ref(), &files)
    }

    /// [`Error::Request`] naming `what` when the language is not Rust.
    fn rust_only(&self, what: &str) -> Result<()> {
        if self.lang == Lang::Rust {
            return Ok(());
        }
        Err(Error::Request(format!(
            "`{what}` writes one Rust module; C output is two files: use \
             `Config::write_files_to(path, dir)` or `Config::write_to_out_dir`"
        )))
    }

    /// From a build script: writes `$OUT_DIR/MODULE.rs` for the description at `path`
    /// (relative to the crate's directory, where Cargo runs build scripts) and prints
    /// `cargo:rerun-if-changed=PATH`; the description's warnings are printed as
    /// `cargo:warning=` lines, which Cargo shows. Returns the file written. With
    /// [`Lang::C`] (or `Cpp`), writes `MODULE.h` and `MODULE.c` (and `MODULE.hpp`) there and
    /// returns the `.c` file, for the `cc` crate to compile.
    ///
    /// ```no_run
    /// // build.rs
    /// dyngen::Config::new()
    ///     .scalar(dyngen::codegen::Scalar::F32)
    ///     .write_to_out_dir("robots/puma560.yaml")
    ///     .unwrap();
    /// // src/lib.rs: include!(concat!(env!("OUT_DIR"), "/puma560.rs"));
    /// ```
    ///
    /// # Errors
    /// As [`Config::write_to`], and [`Error::Request`] outside a build script (no
    /// `OUT_DIR`).
    pub fn write_to_out_dir(&self, path: impl AsRef<Path>) -> Result<PathBuf> {
        let path = path.as_ref();
        let out = std::env::var_os("OUT_DIR").ok_or_else(|| {
            Error::Request("OUT_DIR is not set: call this from a build script".to_string())
        })?;
        let mut config = self.clone();
        if config.source.is_empty() {
            config.source = path.display().to_string();
        }
        if config.lang != Lang::Rust {
            let (_, files) = generate_files(Source::File(path), &config, &mut |w| {
                println!("cargo:warning={}", w.replace('\n', " "));
            })?;
            let written = write_all(Path::new(&out), &files)?;
            println!("cargo:rerun-if-changed={}", path.display());
            return Ok(written
                .into_iter()
                .find(|p| p.extension().is_some_and(|e| e == "c"))
                .unwrap_or_default());
        }
        let generated = generate(Source::File(path), &config, &mut |w| {
            println!("cargo:warning={}", w.replace('\n', " "));
        })?;
        let name = config
            .module
            .clone()
            .unwrap_or_else(|| generated.robot.name.clone());
        let file = Path::new(&out).join(format!("{name}.rs"));
        std::fs::write(&file, generated.text()?).map_err(|source| Error::Write {
            path: file.display().to_string(),
            source,
        })?;
        println!("cargo:rerun-if-changed={}", path.display());
        Ok(file)
    }
}

/// Writes `files` into `dir` (created if missing); the paths written.
fn write_all(dir: &Path, files: &[File]) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.display().to_string(),
        source,
    })?;
    files
        .iter()
        .map(|f| {
            let p = dir.join(&f.name);
            std::fs::write(&p, &f.text).map_err(|source| Error::Write {
                path: p.display().to_string(),
                source,
            })?;
            Ok(p)
        })
        .collect()
}
