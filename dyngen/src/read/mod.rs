//! Reading a description: the YAML file (its walker `raw/`, then the builder steps of
//! `yaml.rs`) or a URDF file (`urdf/`: chain selection, locking, mimic couplings), into the
//! exact [`Robot`]. Expressions are read by [`expr`]; what both readers share (the parse
//! context, vector and matrix readers, the order of the symbols they create) is
//! `context.rs`, constant angles are made exact in `angles.rs`, inertia tensors checked in
//! `checks.rs`. Every problem is a [`Diagnostic`] with file:line:col and
//! a hint; names that reach generated code are checked here.

mod angles;
pub(crate) mod budget;
mod checks;
mod context;
pub mod expr;
pub(crate) mod raw;
pub(crate) mod urdf;
mod yaml;

pub(crate) use angles::*;
pub(crate) use checks::*;
pub(crate) use context::*;

use crate::config::Config;
use crate::error::{Diagnostic, Error, Pos, Result};
use crate::robot::{
    ConstAngle, Convention, Coupled, JointKind, JointVar, Keep, Limits, Link, Param, Placement,
    Robot,
};

/// The text of a file's bytes, which must be UTF-8; `file` names it in messages.
///
/// # Errors
/// An [`Error::Input`] at the line and column (in characters, 1-based) of the first byte
/// that is not UTF-8, with the byte's value.
pub(crate) fn utf8_text(file: &str, bytes: Vec<u8>) -> Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let at = e.utf8_error().valid_up_to();
        // Everything before `at` is valid UTF-8.
        let before = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let line = before.matches('\n').count() + 1;
        let mut col = before[line_start..].chars().count() + 1;
        if line_start == 0 && before.starts_with('\u{feff}') {
            col -= 1;
        }
        let clamp = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        let hint = if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
            "the file looks like UTF-16: save it as UTF-8"
        } else {
            "save the file as UTF-8 (a Latin-1 `é`, `µ` or `°` is a single byte that UTF-8 does not allow); descriptions are UTF-8 text"
        };
        Error::Input(Box::new(
            Diagnostic::at(
                file,
                Pos::new(clamp(line), clamp(col)),
                format!(
                    "the file is not UTF-8 text: byte 0x{:02x} is not valid UTF-8 here",
                    bytes[at]
                ),
            )
            .with_hint(hint),
        ))
    })
}

/// Whether a description path names a URDF file (`.urdf`, `.xml`).
pub(crate) fn is_urdf_path(file: &str) -> bool {
    let lower = file.to_ascii_lowercase();
    lower.ends_with(".urdf") || lower.ends_with(".xml")
}

impl Robot {
    /// Reads a robot description from a file: URDF when its name ends in `.urdf` (or
    /// `.xml`), the YAML description otherwise.
    ///
    /// # Errors
    /// An [`Error::Io`] if the file cannot be read, an [`Error::Input`] with file:line:col for
    /// any problem in it.
    pub fn from_file(path: impl AsRef<std::path::Path>, opts: &Config) -> Result<Robot> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| Error::Io {
            path: label.clone(),
            source: e,
        })?;
        let text = utf8_text(&label, bytes)?;
        Self::from_text(&label, &text, opts)
    }

    /// Reads a description from its text, URDF or YAML by the extension of `file` (which also
    /// names it in messages).
    ///
    /// # Errors
    /// An [`Error::Input`] with file:line:col for any problem in the description.
    pub fn from_text(file: &str, text: &str, opts: &Config) -> Result<Robot> {
        if is_urdf_path(file) {
            Self::from_urdf(file, text, opts)
        } else {
            Self::from_yaml(file, text, opts)
        }
    }

    /// Reads a robot from URDF text; `file` names it in messages. See docs/urdf.md.
    ///
    /// # Errors
    /// An [`Error::Input`] with file:line:col for any problem in the file, or about the whole
    /// file when its model would be too large to derive (a budget on the products of its
    /// expressions, checked before any of the model is derived).
    pub fn from_urdf(file: &str, text: &str, opts: &Config) -> Result<Robot> {
        let robot = urdf::build(file, text, opts)?;
        budget::check(file, &robot, opts.face)?;
        Ok(robot)
    }

    /// Reads a robot description from YAML text; `file` names it in messages.
    ///
    /// # Errors
    /// An [`Error::Input`] with file:line:col for any problem in the description, or about
    /// the whole file when its model would be too large to derive (a budget on the products
    /// of its expressions, checked before any of the model is derived).
    pub fn from_yaml(file: &str, text: &str, opts: &Config) -> Result<Robot> {
        let raw = raw::parse_raw(file, text)?;
        let text = &*raw::line_breaks(text);
        let ctx = Ctx {
            file,
            lines: text
                .strip_prefix('\u{feff}')
                .unwrap_or(text)
                .lines()
                .collect(),
        };
        let robot = yaml::build(&ctx, raw, opts)?;
        budget::check(file, &robot, opts.face)?;
        Ok(robot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_moments_are_the_eigenvalues() {
        // R diag(λ) Rᵀ for rotations R about skew axes: the moments come back to round-off.
        for (lambda, (a, b)) in [
            ([1.0, 2.0, 3.0], (0.3, 1.1)),
            ([0.0, 0.0, 0.25], (-0.7, 0.4)),
            ([2.0, 2.0, 5.0], (1.3, -2.2)),
            ([-3.5e-8, 0.02, 0.021], (0.2, 0.9)),
            ([1e-35, 4e-30, 4e-30], (2.0, 0.1)),
        ] {
            let (ca, sa, cb, sb) = (f64::cos(a), f64::sin(a), f64::cos(b), f64::sin(b));
            // R = Rz(a) Rx(b)
            let r = [
                [ca, -sa * cb, sa * sb],
                [sa, ca * cb, -ca * sb],
                [0.0, sb, cb],
            ];
            let mut f = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    f[i][j] = (0..3).map(|k| r[i][k] * lambda[k] * r[j][k]).sum();
                }
            }
            let mut got = principal_moments(&f);
            got.sort_by(f64::total_cmp);
            let scale = lambda.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for k in 0..3 {
                assert!(
                    (got[k] - lambda[k]).abs() <= 1e-14 * scale,
                    "{lambda:?}: {got:?}"
                );
            }
        }
    }

    #[test]
    fn reserved_names() {
        for n in ["c1", "s12", "q3", "qd1", "qdd2", "h4", "pi", "sgn1", "c1_2"] {
            assert!(is_reserved(n), "{n}");
        }
        for n in ["a1", "m2", "cx", "I1", "d4", "l1", "g", "Fv1"] {
            assert!(!is_reserved(n), "{n}");
        }
    }

    #[test]
    fn latex_names() {
        assert_eq!(latex_name("m1"), "m_{1}");
        assert_eq!(latex_name("alpha2"), "\\alpha_{2}");
        assert_eq!(latex_name("g"), "g");
        assert_eq!(latex_name("Fv1"), "Fv_{1}");
    }
}
