//! [`Config`]: every setting of a run, typed, in one place: how the description is read (the
//! URDF chain, locks, gravity, parameter values) and how its module is generated (name, scalar
//! type, math, runtime trait, FMA). The `dynamics!` macro fills one from its `key = value`
//! settings ([`Config::setting`]), a build script from its setters, the command line from its
//! flags; [`Config::validate`] checks the whole before any work and reports every problem,
//! each naming its [`Setting`].
//!
//! ```
//! use dyngen::codegen::Scalar;
//! use dyngen::{Config, Face, Setting};
//! let mut c = Config::new();
//! c.face(Face::Macro).setting("tip", "link6").unwrap();
//! c.scalar(Scalar::Generic).fma(true).runtime(true);
//! let e = c.setting("scalar", "f16").unwrap_err();
//! assert!(e.message.contains("`scalar = f16`"));
//! let dyngen::Error::Settings(list) = c.validate().unwrap_err() else { panic!() };
//! assert_eq!(list.len(), 1);
//! assert_eq!(list[0].setting, Some(Setting::Fma));
//! ```

mod face;

use crate::codegen::{Lang, Math, Scalar};
use crate::error::{Error, Result};
use crate::robot::Keep;
pub use face::Face;

/// How the generated Rust writes a product that feeds one sum ([`Config::fma`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Fused {
    /// `a * b + c`.
    Never,
    /// `fma(a, b, c)`: `mul_add` where the compiled target has FMA, `a * b + c` elsewhere.
    WhereFma,
    /// `fma(a, b, c)` = `mul_add` on every target.
    Always,
}
pub(crate) use face::Spell;

/// Every setting of a run, typed: the load and generation settings of the macro, a build
/// script and the command line. Private fields, `&mut self`
/// setters that chain, defaults that read any description as it is and generate `f64` code
/// with the std sin/cos.
#[derive(Clone, Debug, Default)]
pub struct Config {
    pub(crate) face: Face,
    pub(crate) keep: Keep,
    pub(crate) set: Vec<(String, String)>,
    pub(crate) tip: Option<String>,
    pub(crate) root: Option<String>,
    pub(crate) floating: bool,
    pub(crate) frames: Vec<String>,
    pub(crate) contacts: Vec<String>,
    pub(crate) lock: Vec<(String, String)>,
    pub(crate) gravity: Option<[String; 3]>,
    pub(crate) module: Option<String>,
    pub(crate) scalar: Scalar,
    pub(crate) math: Math,
    pub(crate) runtime: bool,
    /// `None`: fused where the target has FMA (see [`Fused`]); `Some(on)`: forced.
    pub(crate) fma: Option<bool>,
    pub(crate) lang: Lang,
    pub(crate) source: String,
}

/// A setting of [`Config`], named (without its value), as errors report it.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Setting {
    /// [`Config::module`].
    Module,
    /// [`Config::scalar`].
    Scalar,
    /// [`Config::math`].
    Math,
    /// [`Config::runtime`].
    Runtime,
    /// [`Config::fma`].
    Fma,
    /// [`Config::tip`].
    Tip,
    /// [`Config::root`].
    Root,
    /// [`Config::floating`].
    Floating,
    /// [`Config::frame`].
    Frames,
    /// [`Config::contact`].
    Contacts,
    /// [`Config::lock`].
    Lock,
    /// [`Config::gravity`].
    Gravity,
    /// [`Config::value`].
    Value,
    /// [`Config::lang`].
    Lang,
}

impl Setting {
    /// The setting's key as the macro writes it (`fma`, `lock`, …; `set` for a value).
    pub fn key(self) -> &'static str {
        match self {
            Setting::Module => "module",
            Setting::Scalar => "scalar",
            Setting::Math => "math",
            Setting::Runtime => "runtime",
            Setting::Fma => "fma",
            Setting::Tip => "tip",
            Setting::Root => "root",
            Setting::Floating => "floating",
            Setting::Frames => "frames",
            Setting::Contacts => "contacts",
            Setting::Lock => "lock",
            Setting::Gravity => "gravity",
            Setting::Value => "set",
            Setting::Lang => "lang",
        }
    }
}

/// A setting that cannot be used, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SettingError {
    /// The setting at fault; `None` for a key that names no setting.
    pub setting: Option<Setting>,
    /// What is wrong and what to change, the settings spelled as their face writes them.
    pub message: String,
}

impl std::fmt::Display for SettingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl Config {
    /// The settings the macro takes, as it writes them.
    pub const KEYS: &'static str = "`module = NAME`, `scalar = f64|f32|generic`, `math = \
        std|libm`, `runtime = true|false`, `fma = true|false`, `gravity = \"[gx, gy, gz]\"` \
        and, for URDF, `tip = \"LINK\"`, `root = \"LINK\"`, `lock = \"JOINT=VALUE, …\"`, \
        `floating = true|false`, `frames = \"LINK, …\"`, `contacts = \"LINK, …\"`";

    /// The defaults (see [`Config`]).
    pub fn new() -> Config {
        Config::default()
    }

    /// Where these settings come from: messages spell the settings that way (`--lock` for
    /// the command line, `lock = "…"` for the macro, `Config::lock(…)` for the library).
    pub fn face(&mut self, face: Face) -> &mut Config {
        self.face = face;
        self
    }

    /// Which valued parameters stay symbolic (default: none).
    pub fn keep(&mut self, keep: Keep) -> &mut Config {
        self.keep = keep;
        self
    }

    /// Gives (or replaces) the value of the parameter `name`, as exact expression text
    /// (`("g", "9.81")`; the command line's `--set NAME=VALUE`).
    pub fn value(&mut self, name: impl Into<String>, text: impl Into<String>) -> &mut Config {
        self.set.push((name.into(), text.into()));
        self
    }

    /// URDF only: the link the chain ends at, for a tree that branches.
    pub fn tip(&mut self, link: impl Into<String>) -> &mut Config {
        self.tip = Some(link.into());
        self
    }

    /// URDF only: the root body moves freely (a free-flyer, Pinocchio's conventions: q =
    /// [x, y, z, qx, qy, qz, qw, joints], v = [base linear and angular velocity in the base
    /// frame, joint rates], τ = [the base wrench in the base frame, joint torques]). A URDF
    /// whose root joint is `type="floating"` is floating without it.
    pub fn floating(&mut self, on: bool) -> &mut Config {
        self.floating = on;
        self
    }

    /// URDF only: frames whose placement, Jacobian and drift are computed, by link name (the
    /// feet of a legged robot, the palm of a hand); repeatable.
    pub fn frame(&mut self, link: impl Into<String>) -> &mut Config {
        self.frames.push(link.into());
        self
    }

    /// URDF only: point contacts at the origins of these links (which become named frames
    /// too, see [`Config::frame`]): the generated `contact_dynamics` solves for the
    /// acceleration and the contact forces that keep each point's acceleration zero.
    pub fn contact(&mut self, link: impl Into<String>) -> &mut Config {
        self.contacts.push(link.into());
        self
    }

    /// URDF only: the link the chain starts at, held fixed as the base (default: the tree's
    /// root link).
    pub fn root(&mut self, link: impl Into<String>) -> &mut Config {
        self.root = Some(link.into());
        self
    }

    /// URDF only: locks a joint at a position (rad or m, exact expression text such as
    /// `"0.04"` or `"pi/2"`). Every moving joint off the chain is locked, at 0 unless given
    /// here; a chain joint named here leaves the chain.
    pub fn lock(&mut self, joint: impl Into<String>, value: impl Into<String>) -> &mut Config {
        self.lock.push((joint.into(), value.into()));
        self
    }

    /// The gravity vector g0 in the world frame (three exact expression texts over the
    /// description's parameters, e.g. `["0", "0", "-9.81"]`), replacing the description's.
    pub fn gravity<S: Into<String>>(&mut self, g: [S; 3]) -> &mut Config {
        self.gravity = Some(g.map(Into::into));
        self
    }

    /// The generated module's name (default: the robot's `name`).
    pub fn module(&mut self, name: impl Into<String>) -> &mut Config {
        self.module = Some(name.into());
        self
    }

    /// The scalar type of the generated code.
    pub fn scalar(&mut self, scalar: Scalar) -> &mut Config {
        self.scalar = scalar;
        self
    }

    /// Where the generated `Trig::new` takes sin/cos from.
    pub fn math(&mut self, math: Math) -> &mut Config {
        self.math = math;
        self
    }

    /// Also implement `dyngen_rt::Model<N>` (f64 or generic): on a unit struct `Robot` when
    /// every parameter has a value, on `Params` otherwise; the downstream crate depends on
    /// `dyngen-rt`.
    pub fn runtime(&mut self, on: bool) -> &mut Config {
        self.runtime = on;
        self
    }

    /// Force the fused multiply-adds on or off. By default (this not called), each product
    /// that feeds one sum is written `fma(a, b, c)`, which is `a.mul_add(b, c)` (one rounding)
    /// on targets compiled with the `fma` feature (x86-64 with `-C target-cpu=native` since
    /// Haswell, aarch64) and `a * b + c` elsewhere, chosen by `cfg!` inside the generated code:
    /// one module for every target, no run-time test, no slow software fma. `fma(true)` writes
    /// `mul_add` on every target (the same bits everywhere, slow where the hardware has no
    /// FMA: a correctly rounded library call); `fma(false)` writes `a * b + c` everywhere. The
    /// default applies to `f64` and `f32` with the std sin/cos in Rust; a generic scalar,
    /// `libm` (core has no fused multiply-add on stable Rust) and C (whose compilers contract
    /// by themselves) get plain products and sums, and refuse `fma(true)`.
    pub fn fma(&mut self, on: bool) -> &mut Config {
        self.fma = Some(on);
        self
    }

    /// How the generated code writes a product that feeds one sum (see [`Config::fma`]).
    pub(crate) fn fused(&self) -> Fused {
        match self.fma {
            Some(true) => Fused::Always,
            Some(false) => Fused::Never,
            None if self.lang == Lang::Rust
                && self.math == Math::Std
                && self.scalar != Scalar::Generic =>
            {
                Fused::WhereFma
            }
            None => Fused::Never,
        }
    }

    /// The language of the generated code (default: Rust): [`Lang::C`] writes `NAME.h` and
    /// `NAME.c` ([`crate::codegen::generate_c`], [`Config::write_files_to`]), [`Lang::Cpp`]
    /// also the C++ header `NAME.hpp`. C takes `f64` or `f32`, without FMA, libm or the
    /// runtime trait; the `dynamics!` macro writes Rust only.
    pub fn lang(&mut self, lang: Lang) -> &mut Config {
        self.lang = lang;
        self
    }

    /// The path shown in the generated file's `@generated` header and module doc (default:
    /// the description's file as it was named).
    pub fn source(&mut self, label: impl Into<String>) -> &mut Config {
        self.source = label.into();
        self
    }

    /// Applies `key = value` as the macro writes it (see [`Config::KEYS`]): `module`,
    /// `scalar`, `math`, `runtime`, `fma`, `gravity`, `tip`, `root`, `lock`.
    ///
    /// # Errors
    /// A [`SettingError`] without a setting for another key; one naming the setting for a
    /// value it does not take (a module name that is not a Rust identifier, an unknown
    /// scalar, a flag other than `true`/`false`, a lock or gravity that does not parse).
    pub fn setting(
        &mut self,
        key: &str,
        value: &str,
    ) -> std::result::Result<&mut Config, SettingError> {
        let at = |s: Setting, message: String| SettingError {
            setting: Some(s),
            message,
        };
        let bad = |s: Setting, why: String| at(s, format!("`{key} = {value}`: {why}"));
        let flag = |s: Setting, meaning: &str| match value {
            "true" => Ok(true),
            "false" => Ok(false),
            _ => Err(bad(s, format!("expected `true` ({meaning}) or `false`"))),
        };
        match key {
            "module" => match crate::emit::module_name_problem(value) {
                None => self.module = Some(value.to_string()),
                Some(why) => return Err(bad(Setting::Module, format!("the name {why}"))),
            },
            "scalar" => self.scalar = value.parse().map_err(|e| bad(Setting::Scalar, e))?,
            "math" => self.math = value.parse().map_err(|e| bad(Setting::Math, e))?,
            "runtime" => self.runtime = flag(Setting::Runtime, "also implement dyngen_rt::Model")?,
            "fma" => self.fma = Some(flag(Setting::Fma, "fused multiply-adds on every target")?),
            "tip" => self.tip = Some(value.to_string()),
            "root" => self.root = Some(value.to_string()),
            "frames" => self.frames.extend(
                value
                    .split(',')
                    .map(str::trim)
                    .filter(|f| !f.is_empty())
                    .map(str::to_string),
            ),
            "contacts" => self.contacts.extend(
                value
                    .split(',')
                    .map(str::trim)
                    .filter(|f| !f.is_empty())
                    .map(str::to_string),
            ),
            "floating" => {
                self.floating = flag(Setting::Floating, "a free-flying root body (URDF)")?
            }
            "lock" => self.lock.extend(
                Config::parse_locks(value)
                    .map_err(|e| at(Setting::Lock, format!("`lock = \"{value}\"`: {e}")))?,
            ),
            "gravity" => {
                self.gravity =
                    Some(Config::parse_gravity(value).map_err(|e| {
                        at(Setting::Gravity, format!("`gravity = \"{value}\"`: {e}"))
                    })?)
            }
            other => {
                return Err(SettingError {
                    setting: None,
                    message: format!(
                        "unknown setting `{other}`; the settings are {}",
                        Config::KEYS
                    ),
                })
            }
        }
        Ok(self)
    }

    /// Checks the settings together, before any work: a module name that cannot name a
    /// module, and the combinations that cannot be generated (a generic scalar with `fma` or
    /// libm, `fma` with libm, the runtime trait in `f32`).
    ///
    /// # Errors
    /// [`Error::Settings`] with every problem found, each naming its setting.
    pub fn validate(&self) -> Result<()> {
        let spell = |s| self.face.spell(s);
        let mut errors = Vec::new();
        let mut push = |setting, message| {
            errors.push(SettingError {
                setting: Some(setting),
                message,
            })
        };
        if let Some(m) = &self.module {
            if let Some(why) = crate::emit::module_name_problem(m) {
                push(
                    Setting::Module,
                    format!(
                        "the module name `{}` {why}; help: name the module with {}, using \
                         letters, digits and `_`",
                        crate::emit::comment_text(&crate::error::truncate_text(m)),
                        spell(Spell::Module("NAME"))
                    ),
                );
            }
        }
        if self.scalar == Scalar::Generic {
            for (on, setting, spelled, what) in [
                (
                    self.fma == Some(true),
                    Setting::Fma,
                    Spell::Fma,
                    "a product and a sum are `T`'s operators",
                ),
                (
                    self.math == Math::Libm,
                    Setting::Math,
                    Spell::Libm,
                    "sin/cos and sqrt are `T`'s `dyngen_rt::Real` methods",
                ),
            ] {
                if on {
                    push(
                        setting,
                        format!(
                            "{} applies to {} and `f32`; with {}, {what}: drop one of the two \
                             settings",
                            spell(spelled),
                            spell(Spell::Scalar("f64")),
                            spell(Spell::Scalar("generic")),
                        ),
                    );
                }
            }
        }
        if self.lang != Lang::Rust {
            let lang = if self.lang == Lang::C { "c" } else { "cpp" };
            let lang_s = spell(Spell::Lang(lang));
            if self.face == Face::Macro {
                push(
                    Setting::Lang,
                    format!(
                        "{lang_s}: the `dynamics!` macro expands to Rust only; help: write the C \
                         files with `dyngen generate ROBOT --lang {lang} -o DIR` or a build \
                         script's `Config::lang`"
                    ),
                );
            }
            for (on, setting, spelled, what) in [
                (
                    self.scalar == Scalar::Generic,
                    Setting::Scalar,
                    Spell::Scalar("generic"),
                    "C has no generics: choose `f64` or `f32`",
                ),
                (
                    self.fma == Some(true),
                    Setting::Fma,
                    Spell::Fma,
                    "C compilers contract products and sums themselves: compile the C with \
                     `-ffp-contract=fast` (and an FMA target such as `-march=native`) instead",
                ),
                (
                    self.math == Math::Libm,
                    Setting::Math,
                    Spell::Libm,
                    "C takes sin, cos and sqrt from <math.h>",
                ),
                (
                    self.runtime,
                    Setting::Runtime,
                    Spell::Runtime,
                    "the runtime trait is Rust's",
                ),
            ] {
                if on {
                    push(
                        setting,
                        format!("{} does not apply to {lang_s}: {what}", spell(spelled)),
                    );
                }
            }
        }
        if self.fma == Some(true) && self.math == Math::Libm {
            push(
                Setting::Fma,
                format!(
                    "{} needs the std sin/cos (not {}): core has no fused multiply-add on \
                     stable Rust; drop one of the two settings",
                    spell(Spell::Fma),
                    spell(Spell::Libm),
                ),
            );
        }
        if self.runtime && self.scalar == Scalar::F32 {
            push(
                Setting::Runtime,
                format!(
                    "{} implements dyngen_rt::Model, which is f64 (or generic) only; drop {} \
                     or the runtime setting",
                    spell(Spell::Runtime),
                    spell(Spell::Scalar("f32")),
                ),
            );
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(Error::Settings(errors))
        }
    }

    /// Parses a gravity vector written `gx,gy,gz` or `[gx, gy, gz]` into its three
    /// components (exact expression text, checked when the description is loaded).
    ///
    /// # Errors
    /// A message when there are not three comma-separated components.
    pub fn parse_gravity(text: &str) -> std::result::Result<[String; 3], String> {
        let t = text.trim();
        let t = t
            .strip_prefix('[')
            .and_then(|t| t.strip_suffix(']'))
            .unwrap_or(t);
        let parts: Vec<String> = t.split(',').map(|p| p.trim().to_string()).collect();
        match <[String; 3]>::try_from(parts) {
            Ok(g) if g.iter().all(|p| !p.is_empty()) => Ok(g),
            _ => Err(format!(
                "gravity `{text}`: expected three components `gx,gy,gz`, e.g. `0,0,-9.81`"
            )),
        }
    }

    /// Parses `JOINT=VALUE` pairs separated by commas (`"j1=0.04, j2=0"`, the macro's `lock`
    /// setting) or a single one (`--lock JOINT=VALUE`).
    ///
    /// # Errors
    /// A message naming the item that is not `JOINT=VALUE`.
    pub fn parse_locks(text: &str) -> std::result::Result<Vec<(String, String)>, String> {
        text.split(',')
            .filter(|s| !s.trim().is_empty())
            .map(|item| match item.split_once('=') {
                Some((j, v)) if !j.trim().is_empty() && !v.trim().is_empty() => {
                    Ok((j.trim().to_string(), v.trim().to_string()))
                }
                _ => Err(format!(
                    "lock `{}`: expected JOINT=VALUE, e.g. `panda_finger_joint1=0.04`",
                    item.trim()
                )),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_reports_every_problem_with_its_setting() {
        let mut c = Config::new();
        c.face(Face::Cli)
            .module("self")
            .scalar(Scalar::Generic)
            .fma(true)
            .math(Math::Libm);
        let Err(Error::Settings(list)) = c.validate() else {
            panic!("expected setting errors")
        };
        let named: Vec<_> = list.iter().map(|e| e.setting).collect();
        assert_eq!(
            named,
            [
                Some(Setting::Module),
                Some(Setting::Fma),
                Some(Setting::Math),
                Some(Setting::Fma)
            ]
        );
        assert!(list[0].message.contains("`--module NAME`"), "{}", list[0]);
        assert!(list[3]
            .message
            .contains("`--fma` needs the std sin/cos (not `--libm`)"));
        let mut ok = Config::new();
        ok.scalar(Scalar::F32).fma(true);
        assert!(ok.validate().is_ok());
        ok.runtime(true);
        let Err(Error::Settings(list)) = ok.validate() else {
            panic!("runtime in f32")
        };
        assert_eq!(list[0].setting, Some(Setting::Runtime));
        assert!(
            list[0].message.contains("`Config::runtime(true)`"),
            "{}",
            list[0]
        );
    }

    #[test]
    fn text_settings_name_their_setting() {
        let mut c = Config::new();
        c.face(Face::Macro);
        let e = c.setting("colour", "red").unwrap_err();
        assert_eq!(e.setting, None);
        assert!(e.message.starts_with("unknown setting `colour`"));
        let e = c.setting("lock", "j1").unwrap_err();
        assert_eq!(e.setting, Some(Setting::Lock));
        assert!(e.message.contains("JOINT=VALUE"));
        c.setting("lock", "a=1, b=pi/2").unwrap();
        assert_eq!(
            c.lock,
            [("a".into(), "1".into()), ("b".into(), "pi/2".into())]
        );
        c.setting("gravity", "[0, 0, -1.62]").unwrap();
        assert_eq!(c.gravity.as_ref().unwrap()[2], "-1.62");
        assert_eq!(
            c.setting("module", "std").unwrap_err().setting,
            Some(Setting::Module)
        );
    }
}
