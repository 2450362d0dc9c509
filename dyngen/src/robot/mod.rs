//! The robot description: read from YAML ([`raw`]), then turned into exact polynomials over
//! the model's symbols ([`Robot`]).

mod forms;
pub mod raw;
pub mod urdf;
mod yaml;

pub use raw::{Convention, JointKind};

use crate::error::{Diagnostic, Error, Pos, Result};
use crate::expr::{self, ParseError};
use crate::poly::{Poly, Var, Q};
use crate::settings::{Face, Setting};
use crate::spatial::Inertial;
pub use crate::spatial::Mat4;
use crate::symbols::{Role, Symbols};
pub use forms::{ParamKind, PARAM_KINDS};
use raw::{RawInertia, RawMatrix, RawScalar, RawVec};
use std::collections::{BTreeSet, HashMap};

/// Which parameters with a value stay symbols in the derived model.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum Keep {
    /// Every parameter with a value is substituted exactly (the default).
    #[default]
    None,
    /// Every parameter stays a symbol; values are used only for numbers.
    All,
    /// These parameters stay symbols.
    Names(BTreeSet<String>),
}

/// Where a joint sits and how it moves its link: frame i−1 ← frame i.
#[derive(Clone, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)] // one per link; boxing would only add indirection
pub enum Placement {
    /// A Denavit–Hartenberg row (the link's `a`, `alpha`, `d`, `theta`) in this convention:
    /// standard DH turns about z_{i−1} through O_{i−1}, modified DH about z_i through O_i.
    Dh(Convention),
    /// A general placement, as URDF writes it: frame i−1 ← frame i is
    /// `Trans(pos) · rot · Motion(axis, q)`, where the motion is a rotation by θ_i about the
    /// constant unit vector `axis` (revolute) or a translation by d_i along it (prismatic);
    /// the joint axis passes through O_i along `axis` (frame i).
    General {
        /// Constant rotation of the joint frame (frame i−1 axes ← joint frame axes).
        rot: [[Poly; 3]; 3],
        /// Constant origin of the joint frame in frame i−1.
        pos: [Poly; 3],
        /// Unit joint axis in frame i (exactly uᵀu = 1).
        axis: [Poly; 3],
    },
}

/// Declared limits of a joint (each optional; URDF's `<limit>`, YAML's `limits:`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Limits {
    /// Lower position limit (rad or m).
    pub lower: Option<Poly>,
    /// Upper position limit.
    pub upper: Option<Poly>,
    /// Velocity limit |q̇| ≤ velocity.
    pub velocity: Option<Poly>,
    /// Effort limit |τ| ≤ effort.
    pub effort: Option<Poly>,
}

impl Limits {
    /// Whether any limit is declared.
    pub fn any(&self) -> bool {
        self.lower.is_some()
            || self.upper.is_some()
            || self.velocity.is_some()
            || self.effort.is_some()
    }
}

/// Where joint i's axis is, for the recursions.
#[derive(Clone, Debug, PartialEq)]
pub enum JointAxis {
    /// z_{i−1} through O_{i−1} (a standard-DH row): the axis is fixed in frame i−1.
    Previous,
    /// This unit vector (in frame i) through O_i (modified DH: z_i; general placements).
    Own([Poly; 3]),
}

/// Options for loading a description.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// Which valued parameters stay symbolic.
    pub keep: Keep,
    /// Values that replace (or give) parameters' values, as exact expression text
    /// (`("g", "9.81")`): the command line's `--set NAME=VALUE`.
    pub set: Vec<(String, String)>,
    /// URDF only: the link the chain ends at (`--tip LINK`), for a tree that branches.
    pub tip: Option<String>,
    /// URDF only: the link the chain starts at, held fixed as the base (`--root LINK`;
    /// default: the tree's root link).
    pub root: Option<String>,
    /// URDF only: joints locked at a position, `(joint, value)` as exact expression text
    /// (`--lock JOINT=VALUE`). Every moving joint off the chain is locked, at 0 unless given
    /// here; a chain joint named here leaves the chain.
    pub lock: Vec<(String, String)>,
    /// The gravity vector g0 in the world frame, replacing the description's (`--gravity
    /// gx,gy,gz`; each component exact expression text over the description's parameters).
    pub gravity: Option<[String; 3]>,
    /// Where these settings come from: diagnostics spell the settings that way (`--lock`
    /// for the command line, `lock = "…"` for the macro).
    pub face: Face,
}

impl LoadOptions {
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

/// The text of a file's bytes, which must be UTF-8; `file` names it in messages.
///
/// # Errors
/// An [`Error::Input`] at the line and column (in characters, 1-based) of the first byte
/// that is not UTF-8, with the byte's value.
pub fn utf8_text(file: &str, bytes: Vec<u8>) -> Result<String> {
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
pub fn is_urdf_path(file: &str) -> bool {
    let lower = file.to_ascii_lowercase();
    lower.ends_with(".urdf") || lower.ends_with(".xml")
}

/// A named parameter of the description.
#[derive(Clone, Debug)]
pub struct Param {
    /// Its name.
    pub name: String,
    /// Its variable (it occurs in the model unless substituted).
    pub var: Var,
    /// Its value, if the description gives one (exact, over earlier parameters).
    pub value: Option<Poly>,
    /// Whether the value was substituted into the model.
    pub substituted: bool,
}

/// How the joint variable enters the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointVar {
    /// Revolute: the angle θ_i = q_i + offset, as the angle with this symbol index (c_i, s_i).
    Revolute {
        /// Symbol index of the angle.
        angle: u32,
    },
    /// Prismatic: the displacement d_i = q_i + offset.
    Prismatic {
        /// The variable d_i.
        d: Var,
    },
}

/// One link and the joint that moves it.
#[derive(Clone, Debug)]
pub struct Link {
    /// Optional name.
    pub(crate) name: Option<String>,
    /// The joint type.
    pub(crate) joint: JointKind,
    /// The joint variable.
    pub(crate) q: JointVar,
    /// q̇_i.
    pub(crate) qd: Var,
    /// q̈_i.
    pub(crate) qdd: Var,
    /// sgn(q̇_i).
    pub(crate) sgn: Var,
    /// Joint offset: θ for revolute, d for prismatic (exact; may contain π).
    pub(crate) offset: Poly,
    /// DH a.
    pub(crate) a: Poly,
    /// DH d (the joint variable for prismatic joints).
    pub(crate) d: Poly,
    /// cos θ (the joint variable's cosine for revolute joints).
    pub(crate) cos_theta: Poly,
    /// sin θ.
    pub(crate) sin_theta: Poly,
    /// cos α.
    pub(crate) cos_alpha: Poly,
    /// sin α.
    pub(crate) sin_alpha: Poly,
    /// Mass, first moment and inertia about the origin of link frame i, link-frame axes.
    pub(crate) inertial: Inertial,
    /// Viscous friction coefficient.
    pub(crate) viscous: Option<Poly>,
    /// Coulomb friction coefficient.
    pub(crate) coulomb: Option<Poly>,
    /// Rotor inertia and gear ratio.
    pub(crate) motor: Option<(Poly, Poly)>,
    /// How the joint places the link (a DH row or a general origin + axis).
    pub(crate) placement: Placement,
    /// Declared joint limits.
    pub(crate) limits: Limits,
}

impl Link {
    /// Optional name.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The joint type.
    pub fn joint(&self) -> JointKind {
        self.joint
    }

    /// The joint variable.
    pub fn q(&self) -> JointVar {
        self.q
    }

    /// q̇_i.
    pub fn qd(&self) -> Var {
        self.qd
    }

    /// q̈_i.
    pub fn qdd(&self) -> Var {
        self.qdd
    }

    /// sgn(q̇_i).
    pub fn sgn(&self) -> Var {
        self.sgn
    }

    /// Joint offset: θ for revolute, d for prismatic (exact; may contain π).
    pub fn offset(&self) -> &Poly {
        &self.offset
    }

    /// DH a.
    pub fn a(&self) -> &Poly {
        &self.a
    }

    /// DH d (the joint variable for prismatic joints).
    pub fn d(&self) -> &Poly {
        &self.d
    }

    /// cos θ (the joint variable's cosine for revolute joints).
    pub fn cos_theta(&self) -> &Poly {
        &self.cos_theta
    }

    /// sin θ.
    pub fn sin_theta(&self) -> &Poly {
        &self.sin_theta
    }

    /// cos α.
    pub fn cos_alpha(&self) -> &Poly {
        &self.cos_alpha
    }

    /// sin α.
    pub fn sin_alpha(&self) -> &Poly {
        &self.sin_alpha
    }

    /// Viscous friction coefficient.
    pub fn viscous(&self) -> Option<&Poly> {
        self.viscous.as_ref()
    }

    /// Coulomb friction coefficient.
    pub fn coulomb(&self) -> Option<&Poly> {
        self.coulomb.as_ref()
    }

    /// Rotor inertia and gear ratio.
    pub fn motor(&self) -> Option<&(Poly, Poly)> {
        self.motor.as_ref()
    }

    /// How the joint places the link (a DH row or a general origin + axis).
    pub fn placement(&self) -> &Placement {
        &self.placement
    }

    /// Declared joint limits.
    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// The link's inertial data: mass, first moment, inertia about the frame origin.
    pub fn inertial(&self) -> &Inertial {
        &self.inertial
    }

    /// The mass.
    pub fn mass(&self) -> &Poly {
        self.inertial.mass()
    }

    /// The first moment m·r about the frame origin, link-frame axes.
    pub fn first_moment(&self) -> &[Poly; 3] {
        self.inertial.first_moment()
    }

    /// The inertia tensor about the origin of link frame i, link-frame axes.
    pub fn inertia_origin(&self) -> &[[Poly; 3]; 3] {
        self.inertial.inertia_origin()
    }

    /// The centre of mass in link frame i, derived: `None` where it is not a polynomial (a
    /// massless link, or a symbolic mass that does not divide the first moment).
    pub fn com(&self) -> Option<[Poly; 3]> {
        self.inertial.com()
    }

    /// The inertia tensor about the centre of mass, link-frame axes, derived (see
    /// [`Link::com`]).
    pub fn inertia_com(&self) -> Option<[[Poly; 3]; 3]> {
        self.inertial.inertia_com()
    }

    /// Where the joint's axis is (see [`JointAxis`]).
    pub fn axis(&self) -> JointAxis {
        match &self.placement {
            Placement::Dh(Convention::Standard) => JointAxis::Previous,
            Placement::Dh(Convention::Modified) => {
                JointAxis::Own([Poly::zero(), Poly::zero(), Poly::one()])
            }
            Placement::General { axis, .. } => JointAxis::Own(axis.clone()),
        }
    }
}

/// A constant angle over free symbols (an angle left symbolic with `~`), with its own (cos,
/// sin) symbol pair. Numeric angles are exact rational points instead and need no symbol.
#[derive(Clone, Debug)]
pub struct ConstAngle {
    /// Symbol index of the pair.
    pub index: u32,
    /// The angle in radians (exact; may contain π and parameters).
    pub value: Poly,
}

/// A robot: its symbols and exact description.
#[derive(Clone, Debug)]
pub struct Robot {
    /// The robot's name (a Rust identifier).
    pub(crate) name: String,
    /// The file it was read from, as given.
    pub(crate) file: String,
    /// Free-text description.
    pub(crate) description: Option<String>,
    /// Where the data come from.
    pub(crate) source: Option<String>,
    /// DH convention.
    pub(crate) convention: Convention,
    /// Symbol table.
    pub(crate) symbols: Symbols,
    /// Declared parameters, in order.
    pub(crate) params: Vec<Param>,
    /// Links 1..n.
    pub(crate) links: Vec<Link>,
    /// g0 in the world frame.
    pub(crate) gravity: [Poly; 3],
    /// What the reader accepted but a user should hear of (a massless link, a clamped
    /// round-off inertia, a tensor breaking the triangle inequality), one line each; the CLI
    /// prints them to stderr.
    pub(crate) warnings: Vec<String>,
    /// World ← frame 0.
    pub(crate) base: Option<Mat4>,
    /// Frame n ← end effector.
    pub(crate) tool: Option<Mat4>,
    /// Constant angles with symbol pairs.
    pub(crate) const_angles: Vec<ConstAngle>,
    /// The symbol π.
    pub(crate) pi: Var,
    /// Contact wrench h = (f, μ) the end effector exerts on the environment.
    pub(crate) wrench: [Var; 6],
    /// Joints of the chain that follow another (URDF `<mimic>`), in chain order: each of their
    /// links is derived as a free joint, and the model then keeps only the leaders'
    /// coordinates (see [`crate::model::coupling`]). Empty for every other robot.
    pub(crate) coupled: Vec<Coupled>,
}

/// A chain joint that follows another: q_follower = multiplier · q_leader + offset (a URDF
/// `<mimic>` whose leader is a coordinate of the chain). Both are links of [`Robot::links`]
/// of the same kind; a revolute follower has multiplier ±1, so that its cos and sin stay
/// polynomial in the leader's.
#[derive(Clone, Debug, PartialEq)]
pub struct Coupled {
    /// Index of the follower's link.
    pub follower: usize,
    /// Index of the leader's link (itself not a follower).
    pub leader: usize,
    /// The multiplier k.
    pub multiplier: Q,
    /// The offset c (rad or m).
    pub offset: Q,
    /// (cos c, sin c), exact, for a revolute follower; (1, 0) for a prismatic one.
    pub offset_trig: (Q, Q),
}

struct Ctx<'a> {
    file: &'a str,
    lines: Vec<&'a str>,
}

impl Ctx<'_> {
    /// Position of byte `offset` of a scalar's value in the source.
    ///
    /// Walks the source from the scalar's start alongside the value, so that a leading quote,
    /// escape sequences (`\t`, `\x41`), doubled single quotes and line breaks folded into the
    /// value (an expression continued on the next line) are accounted for. Where the two do not
    /// line up (e.g. an alias, whose value is written elsewhere) the scalar's start is returned.
    fn pos_in(&self, s: &RawScalar, offset: usize) -> Pos {
        let start = s.pos;
        let chars_of = |li: usize| self.lines.get(li).map(|l| l.chars().collect::<Vec<char>>());
        let (Some(mut li), Some(mut ci)) = (
            (start.line as usize).checked_sub(1),
            (start.col as usize).checked_sub(1),
        ) else {
            return start;
        };
        let Some(mut line) = chars_of(li) else {
            return start;
        };
        let quote = match line.get(ci) {
            Some(&q @ ('"' | '\'')) => {
                ci += 1;
                Some(q)
            }
            _ => None,
        };
        // The value's characters up to the one at `offset`, whose source position is wanted.
        let mut value = s
            .text
            .char_indices()
            .take_while(|&(b, _)| b <= offset)
            .peekable();
        while let Some(&(b, c)) = value.peek() {
            let here = Pos::new((li + 1) as u32, (ci + 1) as u32);
            // How many source characters the value's character `c` takes, once found.
            let width = match line.get(ci).copied() {
                Some('\\') if quote == Some('"') => match line.get(ci + 1) {
                    // An escaped line break adds nothing to the value.
                    None => {
                        li += 1;
                        let Some(next) = chars_of(li) else {
                            return start;
                        };
                        line = next;
                        ci = line.iter().take_while(|x| matches!(x, ' ' | '\t')).count();
                        continue;
                    }
                    Some('x') => 4,
                    Some('u') => 6,
                    Some('U') => 10,
                    Some(_) => 2,
                },
                Some('\'') if quote == Some('\'') && line.get(ci + 1) == Some(&'\'') => 2,
                Some(x) if x == c => 1,
                None | Some(' ' | '\t') => {
                    // A line break, with the blanks around it, folded into the value.
                    loop {
                        ci += line[ci.min(line.len())..]
                            .iter()
                            .take_while(|x| matches!(x, ' ' | '\t'))
                            .count();
                        if ci < line.len() {
                            break;
                        }
                        li += 1;
                        let Some(next) = chars_of(li) else {
                            return start;
                        };
                        line = next;
                        ci = 0;
                    }
                    if !c.is_whitespace() {
                        continue;
                    }
                    0
                }
                Some(_) if c.is_whitespace() => 0,
                Some(_) => return start,
            };
            if b == offset {
                return here;
            }
            ci += width;
            value.next();
        }
        Pos::new((li + 1) as u32, (ci + 1) as u32)
    }

    fn diag(&self, pos: Pos, msg: impl Into<String>) -> Diagnostic {
        Diagnostic::at(self.file, pos, msg)
    }

    fn parse_err(&self, s: &RawScalar, what: &str, e: ParseError) -> Diagnostic {
        let mut d = self.diag(self.pos_in(s, e.offset), format!("{} in {what}", e.message));
        if e.message.starts_with("unknown symbol") {
            let name = e
                .message
                .trim_start_matches("unknown symbol `")
                .trim_end_matches('`');
            d = d.with_hint(if is_reserved(name) {
                format!("`{name}` names a model variable (joint angle, velocity, sign, wrench), which a description cannot use; the joint variable is added to `theta` (revolute) or `d` (prismatic) by itself")
            } else {
                format!("declare it under `params:` (`{name}: ~` for a free symbol, or `{name}: VALUE`)")
            });
        } else {
            d = d.with_hint(e.hint.unwrap_or_else(|| {
                "expressions are polynomials: numbers, parameters, `pi`, + - *, / by a non-zero number, ^ by a whole number, and parentheses".to_string()
            }));
        }
        d
    }
}

fn is_reserved(name: &str) -> bool {
    let digits_after = |p: &str| {
        name.strip_prefix(p)
            .is_some_and(|r| !r.is_empty() && r.bytes().all(|b| b.is_ascii_digit() || b == b'_'))
    };
    name == "pi"
        || name == "deg"
        || digits_after("c")
        || digits_after("s")
        || digits_after("q")
        || digits_after("qd")
        || digits_after("qdd")
        || digits_after("h")
        || name.starts_with("sgn")
}

/// The cosine and sine of a constant angle (see [`classify_angle`]).
pub(crate) enum AngleTrig {
    /// A multiple of π/2: cosine and sine in {0, ±1}.
    Exact(i64, i64),
    /// A numeric angle: an exact rational point of the unit circle.
    Rational(Q, Q),
    /// An angle over free symbols: its own (cos, sin) pair, keyed by the angle.
    Pair(Poly),
}

impl Robot {
    /// Joints of the chain that follow another (URDF `<mimic>`), in chain order: each is
    /// derived as a free joint, and the model keeps only the leaders' coordinates (see
    /// [`crate::model::coupling`]). Empty for every other robot.
    pub fn coupled(&self) -> &[Coupled] {
        &self.coupled
    }

    /// The robot's name (a Rust identifier).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file it was read from, as given.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Free-text description.
    pub fn description(&self) -> Option<&str> {
        self.description.as_deref()
    }

    /// Where the data come from.
    pub fn source(&self) -> Option<&str> {
        self.source.as_deref()
    }

    /// DH convention.
    pub fn convention(&self) -> Convention {
        self.convention
    }

    /// Symbol table.
    pub fn symbols(&self) -> &Symbols {
        &self.symbols
    }

    /// Declared parameters, in order.
    pub fn params(&self) -> &[Param] {
        &self.params
    }

    /// Links 1..n.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// g0 in the world frame.
    pub fn gravity(&self) -> &[Poly; 3] {
        &self.gravity
    }

    /// What the reader accepted but a user should hear of (a massless link, a clamped
    /// round-off inertia, a tensor breaking the triangle inequality), one line each; the CLI
    /// prints them to stderr.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// World ← frame 0.
    pub fn base(&self) -> Option<&Mat4> {
        self.base.as_ref()
    }

    /// Frame n ← end effector.
    pub fn tool(&self) -> Option<&Mat4> {
        self.tool.as_ref()
    }

    /// Constant angles with symbol pairs.
    pub fn const_angles(&self) -> &[ConstAngle] {
        &self.const_angles
    }

    /// The symbol π.
    pub fn pi(&self) -> Var {
        self.pi
    }

    /// Contact wrench h = (f, μ) the end effector exerts on the environment.
    pub fn wrench(&self) -> [Var; 6] {
        self.wrench
    }

    /// Reads a robot description from a file: URDF when its name ends in `.urdf` (or
    /// `.xml`), the YAML description otherwise.
    ///
    /// # Errors
    /// An [`Error::Io`] if the file cannot be read, an [`Error::Input`] with file:line:col for
    /// any problem in it.
    pub fn from_file(path: impl AsRef<std::path::Path>, opts: &LoadOptions) -> Result<Robot> {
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
    pub fn from_text(file: &str, text: &str, opts: &LoadOptions) -> Result<Robot> {
        if is_urdf_path(file) {
            Self::from_urdf(file, text, opts)
        } else {
            Self::from_yaml(file, text, opts)
        }
    }

    /// Reads a robot from URDF text; `file` names it in messages. See [`urdf`].
    ///
    /// # Errors
    /// An [`Error::Input`] with file:line:col for any problem in the file.
    pub fn from_urdf(file: &str, text: &str, opts: &LoadOptions) -> Result<Robot> {
        Ok(urdf::build(file, text, opts)?)
    }

    /// Reads a robot description from YAML text; `file` names it in messages.
    ///
    /// # Errors
    /// An [`Error::Input`] with file:line:col for any problem in the description.
    pub fn from_yaml(file: &str, text: &str, opts: &LoadOptions) -> Result<Robot> {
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
        Ok(yaml::build(&ctx, raw, opts)?)
    }

    /// The links that are coordinates of the model, in order: every link but the followers of
    /// [`Robot::coupled`] (all of them for a robot without couplings).
    pub fn coordinates(&self) -> Vec<usize> {
        (0..self.n())
            .filter(|i| self.coupled.iter().all(|c| c.follower != *i))
            .collect()
    }

    /// Number of coordinates of the model (degrees of freedom): [`Robot::n`] less the
    /// followers of [`Robot::coupled`].
    pub fn dof(&self) -> usize {
        self.n() - self.coupled.len()
    }

    /// Number of joints (links), followers of [`Robot::coupled`] included.
    pub fn n(&self) -> usize {
        self.links.len()
    }

    /// ∂p/∂q_k (k 0-based).
    pub fn diff_q(&self, p: &Poly, k: usize) -> Poly {
        match self.links[k].q {
            JointVar::Revolute { angle } => p.diff_angle(angle),
            JointVar::Prismatic { d } => p.diff_var(d),
        }
    }

    /// The time derivative d/dt along q̇, q̈: Σ_k q̇_k ∂/∂q_k + q̈_k ∂/∂q̇_k.
    pub fn dt(&self, p: &Poly) -> Poly {
        let mut acc = Poly::zero();
        for (k, l) in self.links.iter().enumerate() {
            let dq = self.diff_q(p, k);
            if !dq.is_zero() {
                acc += &(&dq * &Poly::var(l.qd));
            }
            let dqd = p.diff_var(l.qd);
            if !dqd.is_zero() {
                acc += &(&dqd * &Poly::var(l.qdd));
            }
        }
        acc
    }

    /// Parses a formula over the model's symbols: parameters, `c1`, `s2`, `d3`, `qd1`, `qdd2`,
    /// `h1`…`h6`, `pi`, and the shorthands `c12`, `s123` for sums of revolute joint angles.
    /// Parameters whose value was substituted are replaced by it.
    ///
    /// # Errors
    /// A [`ParseError`] for syntax errors and unknown names.
    pub fn formula(&self, text: &str) -> std::result::Result<Poly, ParseError> {
        let mut resolve = |name: &str| -> Option<Poly> {
            if let Some(p) = self.params.iter().find(|p| p.name == name) {
                if p.substituted {
                    return p.value.clone();
                }
                return Some(Poly::var(p.var));
            }
            self.symbols.formula_name(name)
        };
        expr::parse(text, &mut resolve)
    }

    /// Numeric values of the parameters and constants (π, parameter values), with overrides
    /// `name → value`. Free symbols without a value are absent.
    ///
    /// # Errors
    /// An [`Error::Invalid`] when an override names no parameter.
    pub fn param_values(&self, overrides: &[(String, f64)]) -> Result<HashMap<Var, f64>> {
        let mut vals: HashMap<Var, f64> = HashMap::new();
        vals.insert(self.pi, std::f64::consts::PI);
        for (name, _) in overrides {
            if !self.params.iter().any(|p| &p.name == name) {
                return Err(Error::Invalid(format!(
                    "a value for `{name}`: {} has no parameter `{name}` (parameters: {})",
                    self.file,
                    self.params
                        .iter()
                        .map(|p| p.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        }
        for p in &self.params {
            if let Some((_, v)) = overrides.iter().find(|(n, _)| n == &p.name) {
                vals.insert(p.var, *v);
            } else if let Some(val) = &p.value {
                let mut missing = None;
                let x = val.eval(&mut |v| match vals.get(&v) {
                    Some(x) => *x,
                    None => {
                        missing = Some(v);
                        f64::NAN
                    }
                });
                if missing.is_none() {
                    vals.insert(p.var, x);
                }
            }
        }
        for ca in &self.const_angles {
            let mut ok = true;
            let x = ca.value.eval(&mut |v| match vals.get(&v) {
                Some(x) => *x,
                None => {
                    ok = false;
                    f64::NAN
                }
            });
            if ok {
                vals.insert(Var::cos(ca.index), x.cos());
                vals.insert(Var::sin(ca.index), x.sin());
            }
        }
        Ok(vals)
    }

    /// A copy of the robot whose inertial data are all free symbols, the standard parameters
    /// of each link i (frame i, about its origin): `XX{i}`, `XY{i}`, `XZ{i}`, `YY{i}`, `YZ{i}`,
    /// `ZZ{i}`, `MX{i}`, `MY{i}`, `MZ{i}`, `M{i}` (a trailing `_` is added where a name is
    /// taken). The model is then linear in them. Kinematics, gravity, friction and motors are
    /// unchanged.
    pub fn with_symbolic_inertials(&self) -> Robot {
        let mut r = self.clone();
        for i in 0..r.links.len() {
            for kind in &PARAM_KINDS[..10] {
                let v = r.fresh_param(&format!("{}{}", kind.prefix(), i + 1));
                r.links[i].set_standard_param(*kind, v);
            }
        }
        r
    }

    /// Adds a free parameter named `base` (or `base_`, `base__`, … if taken).
    pub fn fresh_param(&mut self, base: &str) -> Poly {
        let mut name = base.to_string();
        while self.symbols.lookup(&name).is_some() {
            name.push('_');
        }
        let var = self
            .symbols
            .add_plain(&name, &latex_name(&name), Role::Param);
        self.params.push(Param {
            name,
            var,
            value: None,
            substituted: false,
        });
        Poly::var(var)
    }

    /// The names of the free symbols (parameters without a value) that occur in `p`.
    pub fn free_symbols(&self, p: &Poly) -> Vec<String> {
        p.vars()
            .into_iter()
            .filter(|v| {
                self.symbols.role(*v) == Role::Param && self.params.iter().any(|q| q.var == *v)
            })
            .map(|v| self.symbols.name(v).to_string())
            .collect()
    }
}

/// The symbols of a robot being read, created in the one order both readers follow (so that
/// the same chain gets the same symbols from YAML and URDF): π ([`SymbolOrder::new`]), the
/// parameters, the joint variables ([`SymbolOrder::joint_variables`]), per link q̇, q̈ and
/// sgn q̇ as the links are read, and the contact wrench last ([`SymbolOrder::finish`]).
pub(crate) struct SymbolOrder {
    /// The table so far.
    pub symbols: Symbols,
    /// The symbol π.
    pub pi: Var,
}

impl SymbolOrder {
    /// A table holding π.
    pub fn new() -> SymbolOrder {
        let mut symbols = Symbols::new();
        let pi = symbols.add_plain("pi", "\\pi", Role::Param);
        SymbolOrder { symbols, pi }
    }

    /// The joint variables of a chain, in chain order: for joint i labelled k, the angle
    /// `c{k}`, `s{k}` of a revolute joint or the displacement `d{k}` of a prismatic one.
    pub fn joint_variables(&mut self, joints: &[(JointKind, String)]) -> Vec<JointVar> {
        let symbols = &mut self.symbols;
        joints
            .iter()
            .enumerate()
            .map(|(i, (kind, k))| match kind {
                JointKind::Revolute => JointVar::Revolute {
                    angle: symbols.add_angle(
                        (&format!("c{k}"), &format!("c_{{{k}}}")),
                        (&format!("s{k}"), &format!("s_{{{k}}}")),
                        Role::JointAngle(i),
                    ),
                },
                JointKind::Prismatic => JointVar::Prismatic {
                    d: symbols.add_plain(
                        &format!("d{k}"),
                        &format!("d_{{{k}}}"),
                        Role::JointDisp(i),
                    ),
                },
            })
            .collect()
    }

    /// The finished table, with the contact wrench h = (f, μ) added last.
    pub fn finish(mut self) -> (Symbols, [Var; 6]) {
        let wrench = self.symbols.add_wrench();
        (self.symbols, wrench)
    }
}

/// The principal moments (eigenvalues) of a symmetric 3×3 tensor.
///
/// Cyclic Jacobi rotations (Golub & Van Loan, §8.5): each zeroes one off-diagonal entry; the
/// sweeps converge quadratically and stop when the off-diagonal part is below round-off of
/// the diagonal. Accurate to round-off of the largest moment, as the checks need.
pub(crate) fn principal_moments(f: &[[f64; 3]; 3]) -> [f64; 3] {
    let mut a = *f;
    for _sweep in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let diag = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= f64::EPSILON * 1e-3 * diag || off == 0.0 || !off.is_finite() {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // The rotation (c, s) that zeroes a[p][q], with |θ| ≤ π/4.
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A ← Jᵀ A J, with J the rotation in the (p, q) plane.
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
        }
    }
    [a[0][0], a[1][1], a[2][2]]
}

/// A numeric inertia tensor as both readers check it (YAML and URDF alike).
pub(crate) struct TensorCheck {
    /// The principal moments, ascending.
    pub moments: [f64; 3],
    /// A negative principal moment within round-off (1e-9 of the largest, or the moment of
    /// the body's mass at 1 µm, m · 1e-12 kg m², for the near-zero tensors published files
    /// round to ±1e-20), clamped to 0 by raising the diagonal by its magnitude; 0 if none.
    pub clamp: f64,
}

impl TensorCheck {
    /// Checks the tensor `f` of a body of mass `mass`: `Err` with the principal moments
    /// (ascending) when it is not positive semi-definite beyond round-off.
    pub fn of(f: &[[f64; 3]; 3], mass: f64) -> std::result::Result<TensorCheck, [f64; 3]> {
        let mut moments = principal_moments(f);
        moments.sort_by(|a, b| a.total_cmp(b));
        let scale = moments.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let tol = (1e-9 * scale).max(1e-12 * mass.abs());
        match moments[0] {
            least if least < -tol => Err(moments),
            least if least < 0.0 => Ok(TensorCheck {
                moments,
                clamp: -least,
            }),
            _ => Ok(TensorCheck {
                moments,
                clamp: 0.0,
            }),
        }
    }

    /// Whether the moments break the triangle inequality I1 + I2 ≥ I3 by more than 1e-9 of the
    /// largest (no rigid body has such moments, but the course's planar links and much
    /// published data do).
    pub fn breaks_triangle(&self) -> bool {
        let ev = &self.moments;
        let scale = ev.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        ev[0] + ev[1] < ev[2] - 1e-9 * scale
    }

    /// The warning line for a clamped tensor, `at` its position.
    pub fn clamp_warning(&self, at: &str, what: &str) -> String {
        format!(
            "{at}: the inertia tensor in {what} has a round-off principal moment {:.3e}: clamped to 0 (diagonal raised by {:.3e})",
            -self.clamp, self.clamp
        )
    }
}

/// The gravity vector of `LoadOptions::gravity`, each component parsed over `resolve`.
pub(crate) fn parse_gravity_override(
    gv: &[String; 3],
    face: Face,
    resolve: &mut dyn FnMut(&str) -> Option<Poly>,
) -> std::result::Result<[Poly; 3], Diagnostic> {
    let mut out: [Poly; 3] = Default::default();
    for (k, text) in gv.iter().enumerate() {
        out[k] = expr::parse(text, resolve).map_err(|e| {
            Diagnostic::file(
                face.origin(Setting::Gravity("")),
                format!(
                    "gravity component {} `{text}`: {}",
                    ["x", "y", "z"][k],
                    e.message
                ),
            )
            .with_hint(format!("give g0 in the world frame as three numbers or expressions over the description's parameters, e.g. {}", face.spell(Setting::Gravity("0, 0, -9.81"))))
        })?;
    }
    Ok(out)
}

/// m·r and the inertia about the frame origin, I_O = I_C + m (rᵀr 1 − r rᵀ).
pub(crate) fn latex_name(name: &str) -> String {
    // m1 → m_{1}, I2 → I_{2}, l1 → l_{1}; keep anything else verbatim (underscores escaped).
    let split = name
        .find(|c: char| c.is_ascii_digit())
        .unwrap_or(name.len());
    let (head, tail) = name.split_at(split);
    let head = head.replace('_', "\\_");
    if !tail.is_empty() && tail.bytes().all(|b| b.is_ascii_digit()) && !head.is_empty() {
        let greek = [
            "alpha", "beta", "gamma", "delta", "theta", "mu", "rho", "tau", "omega", "lambda",
        ];
        let h = if greek.contains(&head.as_str()) {
            format!("\\{head}")
        } else {
            head
        };
        format!("{h}_{{{tail}}}")
    } else {
        let t = format!("{head}{}", tail.replace('_', "\\_"));
        if t.chars().count() > 1 {
            format!("\\mathit{{{t}}}")
        } else {
            t
        }
    }
}

fn parse_with(
    ctx: &Ctx,
    s: &RawScalar,
    what: &str,
    symbols: &Symbols,
    params: &[Param],
) -> std::result::Result<Poly, Diagnostic> {
    let mut resolve = |name: &str| -> Option<Poly> {
        if name == "pi" {
            return symbols.lookup("pi").map(Poly::var);
        }
        let p = params.iter().find(|p| p.name == name)?;
        if p.substituted {
            p.value.clone()
        } else {
            Some(Poly::var(p.var))
        }
    };
    let v = expr::parse(&s.text, &mut resolve).map_err(|e| ctx.parse_err(s, what, e))?;
    // Exact values are folded to the scalar type for evaluation and code generation; one
    // that has no finite f64 would become inf/NaN there (or an invalid literal).
    if v.terms().iter().any(|(_, c)| !c.to_f64().is_finite()) {
        return Err(ctx
            .diag(
                ctx.pos_in(s, 0),
                format!(
                    "{what}: `{}` is too large for a 64-bit float",
                    expr::truncate_text(s.text.trim())
                ),
            )
            .with_hint("give the value in SI units (kg, m, kg·m², N·m·s/rad); its magnitude must be below about 1.8e308"));
    }
    // A non-zero value that rounds to zero (or to a subnormal, losing its digits) would
    // silently drop out of the numeric model.
    if v.terms()
        .iter()
        .any(|(_, c)| !c.is_zero() && c.to_f64().abs() < f64::MIN_POSITIVE)
    {
        return Err(ctx
            .diag(
                ctx.pos_in(s, 0),
                format!(
                    "{what}: `{}` is too small for a 64-bit float (it would be rounded to zero)",
                    expr::truncate_text(s.text.trim())
                ),
            )
            .with_hint("give the value in SI units (kg, m, kg·m², N·m·s/rad); a non-zero magnitude must be above about 2.2e-308, or write 0"));
    }
    Ok(v)
}

fn vec3(
    ctx: &Ctx,
    v: &RawVec,
    what: &str,
    symbols: &Symbols,
    params: &[Param],
) -> std::result::Result<[Poly; 3], Diagnostic> {
    if v.items.len() != 3 {
        return Err(ctx
            .diag(
                v.pos,
                format!("{what} has {} entries, expected 3", v.items.len()),
            )
            .with_hint("write a vector of three values, e.g. `[0, 0, 0]`"));
    }
    let mut out: [Poly; 3] = Default::default();
    for (o, s) in out.iter_mut().zip(&v.items) {
        *o = parse_with(ctx, s, what, symbols, params)?;
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn inertia(
    ctx: &Ctx,
    ri: &RawInertia,
    lname: &str,
    check: bool,
    mass: Option<f64>,
    symbols: &Symbols,
    params: &[Param],
    warnings: &mut Vec<String>,
) -> std::result::Result<[[Poly; 3]; 3], Diagnostic> {
    let what = format!("`inertia` of {lname}");
    let (mut m, pos): ([[Poly; 3]; 3], Pos) = match ri {
        RawInertia::Six(v) => {
            if v.items.len() != 6 {
                return Err(ctx
                    .diag(
                        v.pos,
                        format!("{what} has {} entries, expected 6", v.items.len()),
                    )
                    .with_hint("write [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or a 3x3 matrix"));
            }
            let e: Vec<Poly> = v
                .items
                .iter()
                .map(|s| parse_with(ctx, s, &what, symbols, params))
                .collect::<std::result::Result<_, _>>()?;
            let [xx, yy, zz, xy, yz, xz] = <[Poly; 6]>::try_from(e).expect("six entries");
            (
                [
                    [xx, xy.clone(), xz.clone()],
                    [xy, yy, yz.clone()],
                    [xz, yz, zz],
                ],
                v.pos,
            )
        }
        RawInertia::Matrix(mt) => {
            let m = mat3(ctx, mt, &what, symbols, params)?;
            for i in 0..3 {
                for j in 0..i {
                    if m[i][j] != m[j][i] {
                        return Err(ctx
                            .diag(
                                mt.rows[i][j].pos,
                                format!(
                                    "{what} is not symmetric (entry {},{} differs from {},{})",
                                    i + 1,
                                    j + 1,
                                    j + 1,
                                    i + 1
                                ),
                            )
                            .with_hint("an inertia tensor is symmetric"));
                    }
                }
            }
            (m, mt.pos)
        }
    };
    // Numeric tensors must be physically valid: positive semi-definite up to round-off (an
    // error otherwise); a tensor breaking the triangle inequality is only a warning, since
    // the course's planar links and much published data are such tensors.
    let num: Option<Vec<f64>> = m
        .iter()
        .flatten()
        .map(|p| p.as_constant().map(|q| q.to_f64()))
        .collect();
    if let Some(v) = num.filter(|_| check) {
        let f: [[f64; 3]; 3] = std::array::from_fn(|a| std::array::from_fn(|b| v[3 * a + b]));
        let checked = TensorCheck::of(&f, mass.unwrap_or(0.0)).map_err(|ev| {
            ctx.diag(pos, format!("{what} is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})", ev[0], ev[1], ev[2]))
                .with_hint("check the signs of the products of inertia: the entries are the tensor's (Ixy = −∫xy dm); `inertia_check: false` on the link accepts published data as they are")
        })?;
        let at = format!("{}:{}:{}", ctx.file, pos.line, pos.col);
        if checked.clamp > 0.0 {
            let shift = Poly::constant(Q::from_f64(checked.clamp));
            for (k, row) in m.iter_mut().enumerate() {
                row[k] = &row[k] + &shift;
            }
            warnings.push(checked.clamp_warning(&at, &what));
        }
        if checked.breaks_triangle() {
            let ev = checked.moments;
            warnings.push(format!(
                "{at}: {what} breaks the triangle inequality: principal moments {:.6e} + {:.6e} < {:.6e} (no rigid body has these moments; accepted as given; check the values, which are about the centre of mass, or add `inertia_check: false` to the link to silence this)",
                ev[0], ev[1], ev[2]
            ));
        }
    }
    Ok(m)
}

fn mat3(
    ctx: &Ctx,
    m: &RawMatrix,
    what: &str,
    symbols: &Symbols,
    params: &[Param],
) -> std::result::Result<[[Poly; 3]; 3], Diagnostic> {
    if m.rows.len() != 3 || m.rows.iter().any(|r| r.len() != 3) {
        return Err(ctx
            .diag(m.pos, format!("{what} is {}, expected 3x3", shape(m)))
            .with_hint("write three rows of three values"));
    }
    let mut out: [[Poly; 3]; 3] = Default::default();
    for (i, row) in m.rows.iter().enumerate() {
        for (j, s) in row.iter().enumerate() {
            out[i][j] = parse_with(ctx, s, what, symbols, params)?;
        }
    }
    Ok(out)
}

fn shape(m: &RawMatrix) -> String {
    let cols: BTreeSet<usize> = m.rows.iter().map(|r| r.len()).collect();
    match cols.len() {
        1 => format!(
            "{}x{}",
            m.rows.len(),
            cols.iter().next().copied().unwrap_or(0)
        ),
        _ => format!("{} rows of unequal length", m.rows.len()),
    }
}

fn mat4(
    ctx: &Ctx,
    m: &RawMatrix,
    what: &str,
    symbols: &Symbols,
    params: &[Param],
) -> std::result::Result<Mat4, Diagnostic> {
    if m.rows.len() != 4 || m.rows.iter().any(|r| r.len() != 4) {
        return Err(ctx
            .diag(m.pos, format!("{what} is {}, expected 4x4", shape(m)))
            .with_hint("write a homogeneous transform: four rows of four values, the last row [0, 0, 0, 1]"));
    }
    let mut out: Mat4 = Default::default();
    for (i, row) in m.rows.iter().enumerate() {
        for (j, s) in row.iter().enumerate() {
            out[i][j] = parse_with(ctx, s, what, symbols, params)?;
        }
    }
    let last = [Poly::zero(), Poly::zero(), Poly::zero(), Poly::one()];
    if out[3] != last {
        return Err(ctx
            .diag(
                m.rows[3][0].pos,
                format!("the last row of {what} is not [0, 0, 0, 1]"),
            )
            .with_hint("a homogeneous transform ends with the row [0, 0, 0, 1]"));
    }
    // A numeric rotation part must be orthonormal.
    let num: Option<Vec<f64>> = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| out[i][j].as_constant().map(|q| q.to_f64()))
        .collect();
    if let Some(v) = num {
        let r = |i: usize, j: usize| v[3 * i + j];
        // The largest entry of |R Rᵀ − I|, and det R.
        let err = (0..9)
            .map(|k| {
                let (i, j) = (k / 3, k % 3);
                let dot: f64 = (0..3).map(|l| r(i, l) * r(j, l)).sum();
                (dot - if i == j { 1.0 } else { 0.0 }).abs()
            })
            .fold(0.0, f64::max);
        let det = r(0, 0) * (r(1, 1) * r(2, 2) - r(1, 2) * r(2, 1))
            - r(0, 1) * (r(1, 0) * r(2, 2) - r(1, 2) * r(2, 0))
            + r(0, 2) * (r(1, 0) * r(2, 1) - r(1, 1) * r(2, 0));
        if err > 1e-6 || det < 0.0 {
            return Err(ctx
                .diag(m.pos, format!("the rotation part of {what} is not a rotation (|R Rᵀ − I| = {err:.2e}, det R = {det:.4})"))
                .with_hint("the upper-left 3x3 block must be orthonormal with determinant +1"));
        }
    } else {
        // Symbolic entries: R Rᵀ = I and det R = 1 are checked exactly, as polynomials. One
        // that fails whatever the symbols' values (a non-zero constant) is an error; one
        // that holds only for some values cannot be decided here and is returned by
        // `Robot::unchecked_conditions`, for the caller to show.
        for c in rotation_conditions(&out) {
            if let Some(v) = c.value.as_constant() {
                return Err(ctx
                    .diag(
                        m.pos,
                        format!(
                            "the rotation part of {what} is not a rotation: {} is {} (it must be {}) whatever the values of its symbols",
                            c.what,
                            expr::truncate_text(&(&v + &c.want).to_string()),
                            c.want
                        ),
                    )
                    .with_hint("the upper-left 3x3 block must be orthonormal with determinant +1: every row of unit length, the rows orthogonal"));
            }
        }
    }
    Ok(out)
}

/// How far (in radians) the rational point of a numeric constant angle may lie from the
/// angle: far below the 1e-12 relative agreement promised with an f64 evaluation of the
/// file's own angles, and small enough that the point's denominators stay near 1e15.
pub(crate) const ANGLE_TOLERANCE: f64 = 1e-15;

/// A condition for the rotation part of a homogeneous transform: `value` (the quantity minus
/// `want`) must vanish.
pub(crate) struct RotationCondition {
    /// The quantity, e.g. `(R Rᵀ)_12`.
    pub what: String,
    /// What it must equal.
    pub want: Q,
    /// The quantity minus `want`.
    pub value: Poly,
}

/// Most terms an entry of a symbolic rotation may have for the exact check (the products
/// grow with the square).
const MAX_ROTATION_TERMS: usize = 200;

/// The conditions `R Rᵀ = I` and `det R = 1` of a transform's rotation part that are not
/// identically true, as polynomials in its symbols. Empty when they hold identically; a
/// single unchecked condition when the entries are too large to multiply out.
pub(crate) fn rotation_conditions(m: &Mat4) -> Vec<RotationCondition> {
    let r = |i: usize, j: usize| &m[i][j];
    let mut out = Vec::new();
    if (0..3).any(|i| (0..3).any(|j| r(i, j).len() > MAX_ROTATION_TERMS)) {
        out.push(RotationCondition {
            what: format!(
                "R Rᵀ = I (not checked: an entry has more than {MAX_ROTATION_TERMS} terms)"
            ),
            want: Q::ZERO,
            value: Poly::var(Var::plain(0)),
        });
        return out;
    }
    for i in 0..3 {
        for j in i..3 {
            let mut v = Poly::zero();
            for k in 0..3 {
                v += &(r(i, k) * r(j, k));
            }
            let want = if i == j { Q::ONE } else { Q::ZERO };
            v -= &Poly::constant(want.clone());
            if !v.is_zero() {
                out.push(RotationCondition {
                    what: format!("(R Rᵀ)_{}{}", i + 1, j + 1),
                    want,
                    value: v,
                });
            }
        }
    }
    let minor =
        |a: usize, b: usize, c: usize, d: usize| &(r(1, a) * r(2, b)) - &(r(1, c) * r(2, d));
    let det = &(&(r(0, 0) * &minor(1, 2, 2, 1)) - &(r(0, 1) * &minor(0, 2, 2, 0)))
        + &(r(0, 2) * &minor(0, 1, 1, 0));
    let v = &det - &Poly::one();
    if !v.is_zero() {
        out.push(RotationCondition {
            what: "det R".to_string(),
            want: Q::ONE,
            value: v,
        });
    }
    out
}

/// Classifies a constant angle: exact cos/sin in {0, ±1} for multiples of π/2 (decimals within
/// 1e-12 of one included), an exact rational point of the unit circle for any other numeric
/// angle (see [`rational_point`]), otherwise (an angle over free symbols) a pair keyed by the
/// angle itself.
pub(crate) fn classify_angle(v: &Poly, pi: Var) -> AngleTrig {
    let v = reduce_turns(v, pi);
    if let Some(m) = quarter_turns(&v, pi) {
        let m = m.rem_euclid(4);
        let (c, s) = [(1, 0), (0, 1), (-1, 0), (0, -1)][m as usize];
        return AngleTrig::Exact(c, s);
    }
    if v.vars().iter().all(|&x| x == pi) {
        let x = v.eval(&mut |_| std::f64::consts::PI);
        if x.is_finite() {
            let (c, s) = rational_point(x);
            return AngleTrig::Rational(c, s);
        }
    }
    AngleTrig::Pair(v)
}

/// `k π + r` with the exact multiple k of π reduced modulo the full turn (k in [0, 2)), so
/// that `1e19*pi` or `7200000000000000000090deg` stay exact.
fn reduce_turns(v: &Poly, pi: Var) -> Poly {
    if v.vars().iter().any(|&x| x != pi) || v.degree_in(pi) != 1 {
        return v.clone();
    }
    let (Some(k), Some(r)) = (v.coeff(pi, 1).as_constant(), v.coeff(pi, 0).as_constant()) else {
        return v.clone();
    };
    let two = Q::int(2);
    let k = &k - &(&(&k / &two).floor() * &two);
    &Poly::var(pi).scale(&k) + &Poly::constant(r)
}

/// If `v` is (within 1e-12, for decimals) an integer multiple m of π/2, returns m.
fn quarter_turns(v: &Poly, pi: Var) -> Option<i64> {
    if v.vars().iter().any(|&x| x != pi) || v.degree_in(pi) > 1 {
        return None;
    }
    let k = v.coeff(pi, 1).as_constant()?;
    let r = v.coeff(pi, 0).as_constant()?;
    if r.is_zero() {
        // Exact multiple of π: k·π = m·π/2 iff 2k is an integer.
        let two_k = &k * &Q::int(2);
        return if two_k.is_integer() {
            two_k.to_i64()
        } else {
            None
        };
    }
    let x = k.to_f64() * std::f64::consts::PI + r.to_f64();
    let m = (x / std::f64::consts::FRAC_PI_2).round();
    if (x - m * std::f64::consts::FRAC_PI_2).abs() < 1e-12 && m.abs() < 1e9 {
        Some(m as i64)
    } else {
        None
    }
}

/// A revolute offset that is a decimal within 1e-12 of a multiple of π/2 becomes that multiple
/// (exact multiples of π are reduced modulo the full turn).
fn snap_angle(v: &Poly, pi: Var) -> Poly {
    let v = reduce_turns(v, pi);
    match quarter_turns(&v, pi) {
        Some(m) => Poly::var(pi).scale(&Q::frac(m, 2)),
        None => v,
    }
}

/// Rational points whose denominator has more bits than this are kept by their residues (see
/// [`Q::residue`]); shorter ones (3/5, 4/5, 5/13…) stay exact fractions.
const EXACT_POINT_BITS: u64 = 32;

/// The exact rational point (c, s) of the unit circle, c² + s² = 1, nearest the angle `x`
/// within [`ANGLE_TOLERANCE`]: x = m π/2 + φ with |φ| ≤ π/4, t = p/q a continued-fraction
/// convergent of tan(φ/2), c = (q² − p²)/(q² + p²), s = 2pq/(q² + p²), turned by m quarter
/// turns exactly. A rotation built from such points is exactly orthonormal and folds into
/// plain numbers: a numeric angle adds no symbol to the model. Points with long
/// denominators are kept by their residues ([`Q::residue`]), which keep every identity and
/// zero test exact at the cost of small-rational arithmetic.
pub(crate) fn rational_point(x: f64) -> (Q, Q) {
    use dashu_int::ops::{Abs, BitTest, UnsignedAbs};
    use dashu_int::IBig;
    use dashu_ratio::RBig;
    use std::f64::consts::FRAC_PI_2;
    // Large angles: reduce through the accurately reduced sin and cos.
    let x = if x.abs() > 1e6 {
        x.sin().atan2(x.cos())
    } else {
        x
    };
    let m = (x / FRAC_PI_2).round();
    let phi = x - m * FRAC_PI_2;
    let t = RBig::try_from((phi / 2.0).tan()).unwrap_or(RBig::ZERO);
    let tol = RBig::try_from(ANGLE_TOLERANCE / 2.0).expect("finite");
    // Convergents h/k of the continued fraction of t, until |t − h/k| ≤ tol.
    let (mut h0, mut k0, mut h1, mut k1) = (IBig::ZERO, IBig::ONE, IBig::ONE, IBig::ZERO);
    let mut rest = t.clone();
    loop {
        let a = rest.floor();
        let (h2, k2) = (&a * &h1 + &h0, &a * &k1 + &k0);
        (h0, k0, h1, k1) = (h1, k1, h2, k2);
        let err = (&t - RBig::from_parts_signed(h1.clone(), k1.clone())).abs();
        let frac = &rest - RBig::from(a);
        if err <= tol || frac.is_zero() {
            break;
        }
        rest = RBig::ONE / frac;
    }
    let (p, q) = (h1, k1);
    let d = &q * &q + &p * &p;
    let c = Q::from_big(&q * &q - &p * &p, d.clone());
    let s = Q::from_big(IBig::from(2) * &p * &q, d.clone());
    // Long denominators would make the closed forms' coefficients thousands of bits long:
    // such points are kept by their residues (exact identities, f64 values).
    let (c, s) = if d.unsigned_abs().bit_len() as u64 > EXACT_POINT_BITS {
        (c.residue(), s.residue())
    } else {
        (c, s)
    };
    match (m as i64).rem_euclid(4) {
        0 => (c, s),
        1 => (-s, c),
        2 => (-c, -s),
        _ => (s, -c),
    }
}

/// Normalises the key of an angle pair so that θ and −θ share one pair: returns the key and
/// whether the sine must be negated.
pub(crate) fn normalise_angle_key(key: Poly) -> (Poly, bool) {
    match key.terms().last() {
        Some((_, c)) if c.is_negative() => (-key, true),
        _ => (key, false),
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
