//! [`Options`]: every setting of a run, typed, shared by the macro, the build.rs
//! [`crate::codegen::Builder`] and the command line (`dyngen::Options`).

use crate::settings::Face;

/// Every setting of a run, typed: how the description is read (`load`) and how its module is
/// generated (`generate`). The `dynamics!` macro fills one from its `key = value` settings
/// ([`Options::set`]), the build.rs [`crate::codegen::Builder`] from its methods, and the
/// command line from its flags.
///
/// ```
/// use dyngen::{Face, Options};
/// let mut o = Options::new(Face::Macro);
/// o.set("scalar", "f32").unwrap();
/// o.set("tip", "link6").unwrap();
/// assert_eq!(o.generate.scalar, dyngen::codegen::Scalar::F32);
/// assert_eq!(o.load.tip.as_deref(), Some("link6"));
/// assert!(o.set("scalar", "f16").unwrap_err().to_string().contains("`scalar = f16`"));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Reading the description: the URDF chain, locks, gravity, parameter values.
    pub load: crate::LoadOptions,
    /// The generated module: name, scalar type, math, runtime trait, FMA.
    pub generate: crate::codegen::Options,
}

/// Why [`Options::set`] refused a setting.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SettingError {
    /// No setting has this name (the message lists the settings).
    Unknown(String),
    /// The value does not fit the setting (the message says what it expects).
    Value(String),
}

impl std::fmt::Display for SettingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SettingError::Unknown(m) | SettingError::Value(m) => f.write_str(m),
        }
    }
}

impl Options {
    /// The settings the macro takes, as it writes them.
    pub const KEYS: &'static str = "`module = NAME`, `scalar = f64|f32|generic`, `math = \
        std|libm`, `runtime = true|false`, `fma = true|false`, `gravity = \"[gx, gy, gz]\"` \
        and, for URDF, `tip = \"LINK\"`, `root = \"LINK\"`, `lock = \"JOINT=VALUE, …\"`";

    /// The defaults, with diagnostics spelled for `face`.
    pub fn new(face: Face) -> Options {
        let mut o = Options::default();
        o.load.face = face;
        o.generate.face = face;
        o
    }

    /// Applies `key = value` as the macro writes it (see [`Options::KEYS`]): `module`,
    /// `scalar`, `math`, `runtime`, `fma`, `gravity`, `tip`, `root`, `lock`.
    ///
    /// # Errors
    /// [`SettingError::Unknown`] for another key, [`SettingError::Value`] for a value the
    /// setting does not take (a module name that is not a Rust identifier, an unknown scalar,
    /// a flag other than `true`/`false`, a lock or gravity that does not parse).
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), SettingError> {
        let bad = |why: String| SettingError::Value(format!("`{key} = {value}`: {why}"));
        let flag = |meaning: &str| match value {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(bad(format!("expected `true` ({meaning}) or `false`"))),
        };
        let g = &mut self.generate;
        match key {
            "module" => match crate::emit::module_name_problem(value) {
                None => g.module = Some(value.to_string()),
                Some(why) => return Err(bad(format!("the name {why}"))),
            },
            "scalar" => g.scalar = value.parse().map_err(bad)?,
            "math" => g.math = value.parse().map_err(bad)?,
            "runtime" => g.runtime = flag("also implement dyngen_rt::Model")?,
            "fma" => g.fma = flag("fused multiply-adds where the target has FMA")?,
            "tip" => self.load.tip = Some(value.to_string()),
            "root" => self.load.root = Some(value.to_string()),
            "lock" => {
                self.load.lock = crate::LoadOptions::parse_locks(value)
                    .map_err(|e| SettingError::Value(format!("`lock = \"{value}\"`: {e}")))?
            }
            "gravity" => {
                self.load.gravity =
                    Some(crate::LoadOptions::parse_gravity(value).map_err(|e| {
                        SettingError::Value(format!("`gravity = \"{value}\"`: {e}"))
                    })?)
            }
            other => {
                return Err(SettingError::Unknown(format!(
                    "unknown setting `{other}`; the settings are {}",
                    Options::KEYS
                )))
            }
        }
        Ok(())
    }
}
