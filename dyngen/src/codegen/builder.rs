//! The build.rs face: [`Builder`].

use super::{generate, Math, Scalar};
use crate::error::{Error, Result};
use crate::robot::Robot;
use crate::settings::Face;

/// The build.rs face: generates a robot's module into `OUT_DIR` and tells Cargo to rerun when
/// the description changes.
///
/// ```no_run
/// // build.rs
/// dyngen::codegen::Builder::new("robots/puma560.yaml")
///     .scalar(dyngen::codegen::Scalar::F32)
///     .write_to_out_dir()
///     .unwrap();
/// // src/lib.rs: include!(concat!(env!("OUT_DIR"), "/puma560.rs"));
/// ```
#[derive(Clone, Debug)]
pub struct Builder {
    path: std::path::PathBuf,
    opts: crate::Options,
}

impl Builder {
    /// A builder for the description at `path` (relative to the crate's directory, as Cargo
    /// runs build scripts there).
    pub fn new(path: impl Into<std::path::PathBuf>) -> Builder {
        let path = path.into();
        let mut opts = crate::Options::new(Face::Library);
        opts.generate.source = path.display().to_string();
        Builder { path, opts }
    }

    /// URDF only: end the chain at this link (for a URDF whose joints branch).
    pub fn tip(mut self, link: impl Into<String>) -> Builder {
        self.opts.load.tip = Some(link.into());
        self
    }

    /// URDF only: start the chain at this link, held fixed as the base.
    pub fn root(mut self, link: impl Into<String>) -> Builder {
        self.opts.load.root = Some(link.into());
        self
    }

    /// URDF only: lock a joint at a position (rad or m, exact expression text such as
    /// `"0.04"` or `"pi/2"`); every moving joint off the chain is locked, at 0 unless given
    /// here.
    pub fn lock(mut self, joint: impl Into<String>, value: impl Into<String>) -> Builder {
        self.opts.load.lock.push((joint.into(), value.into()));
        self
    }

    /// The gravity vector g0 in the world frame (three exact expression texts, e.g.
    /// `["0", "0", "-9.81"]`), replacing the description's.
    pub fn gravity(mut self, g: [&str; 3]) -> Builder {
        self.opts.load.gravity = Some(g.map(str::to_string));
        self
    }

    /// Scalar type.
    pub fn scalar(mut self, s: Scalar) -> Builder {
        self.opts.generate.scalar = s;
        self
    }

    /// Source of sin/cos.
    pub fn math(mut self, m: Math) -> Builder {
        self.opts.generate.math = m;
        self
    }

    /// Also implement `dyngen_rt::Model<N>` (f64 only; the crate depends on `dyngen-rt`).
    pub fn runtime(mut self, on: bool) -> Builder {
        self.opts.generate.runtime = on;
        self
    }

    /// Fused multiply-adds where the target has FMA (see [`super::Options::fma`]).
    pub fn fma(mut self, on: bool) -> Builder {
        self.opts.generate.fma = on;
        self
    }

    /// Module name (default: the robot's name).
    pub fn module(mut self, name: impl Into<String>) -> Builder {
        self.opts.generate.module = Some(name.into());
        self
    }

    /// The generated source text.
    ///
    /// # Errors
    /// Reading or parsing the description, or [`generate`]'s errors.
    pub fn source(&self) -> Result<String> {
        let robot = Robot::from_file(&self.path, &self.opts.load)?;
        generate(&robot, &self.opts.generate)
    }

    /// Writes the module to `file`.
    ///
    /// # Errors
    /// As [`Builder::source`], and [`Error::Invalid`] when the file cannot be written.
    pub fn write_to(&self, file: impl AsRef<std::path::Path>) -> Result<()> {
        let file = file.as_ref();
        let text = self.source()?;
        std::fs::write(file, text)
            .map_err(|e| Error::Invalid(format!("{}: cannot write file: {e}", file.display())))
    }

    /// Writes `$OUT_DIR/MODULE.rs` and prints `cargo:rerun-if-changed=PATH`; returns the
    /// file written.
    ///
    /// # Errors
    /// As [`Builder::write_to`], and [`Error::Invalid`] outside a build script (no `OUT_DIR`).
    pub fn write_to_out_dir(&self) -> Result<std::path::PathBuf> {
        let out = std::env::var_os("OUT_DIR").ok_or_else(|| {
            Error::Invalid("OUT_DIR is not set: call this from a build script".to_string())
        })?;
        let robot = Robot::from_file(&self.path, &self.opts.load)?;
        let name = self
            .opts
            .generate
            .module
            .clone()
            .unwrap_or_else(|| robot.name.clone());
        let file = std::path::Path::new(&out).join(format!("{name}.rs"));
        let text = generate(&robot, &self.opts.generate)?;
        std::fs::write(&file, text)
            .map_err(|e| Error::Invalid(format!("{}: cannot write file: {e}", file.display())))?;
        println!("cargo:rerun-if-changed={}", self.path.display());
        Ok(file)
    }
}
