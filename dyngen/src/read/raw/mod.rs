//! The raw layer of a robot description: the YAML file read into plain structs.
//!
//! Nothing is interpreted here beyond the shape of the document: every expression is kept as
//! the exact text the user wrote (numbers included, so `0.4318` stays `"0.4318"` and never goes
//! through `f64`), together with the position it comes from. Structural problems (YAML syntax,
//! unknown or missing keys, wrong types, wrong vector sizes, ...) are reported as a
//! [`Diagnostic`] with `file:line:col` and a hint.
//!
//! How exact number text is obtained: the document is deserialized with `serde-saphyr` into a
//! generic node tree in which every node is wrapped in [`serde_saphyr::Spanned`]. For a plain
//! scalar that YAML resolves to a number (or boolean) the visitor only sees the converted
//! value, so the text is instead sliced out of the source with the byte span of the node's
//! definition (for an alias or a merged value that is the anchored scalar). String scalars
//! (plain or quoted) keep their string value.

use crate::error::{Diagnostic, Pos};

/// An expression as written in the file: its exact text and where it starts.
///
/// A YAML number keeps its digits as written (`0.4318`, `1e-3`, `1.5707963267948966`); a YAML
/// string keeps its value (without the quotes, if it was quoted).
#[derive(Debug, Clone, PartialEq)]
pub struct RawScalar {
    /// The exact text of the expression.
    pub text: String,
    /// Where the scalar starts.
    pub pos: Pos,
}

/// One entry of `params:`, in declaration order.
#[derive(Debug, Clone, PartialEq)]
pub struct RawParam {
    /// The parameter name (an identifier).
    pub name: String,
    /// Its value, or `None` for `~` (a free symbol).
    pub value: Option<RawScalar>,
    /// Where the name is.
    pub pos: Pos,
}

/// The Denavit–Hartenberg convention of the `dh:` key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convention {
    /// Classic (distal) Denavit–Hartenberg parameters: `dh: standard`.
    Standard,
    /// Craig's modified (proximal) parameters: `dh: modified`.
    Modified,
}

/// The kind of a link's joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// A rotational joint: the joint variable is added to `theta`.
    Revolute,
    /// A sliding joint: the joint variable is added to `d`.
    Prismatic,
}

/// A fixed-size list of expressions (e.g. `com: [x, y, z]`).
#[derive(Debug, Clone, PartialEq)]
pub struct RawVec {
    /// The entries, in order.
    pub items: Vec<RawScalar>,
    /// Where the sequence starts.
    pub pos: Pos,
}

/// A matrix of expressions given as a list of rows (e.g. `base:`).
#[derive(Debug, Clone, PartialEq)]
pub struct RawMatrix {
    /// The rows, each with the same number of entries.
    pub rows: Vec<Vec<RawScalar>>,
    /// Where the outer sequence starts.
    pub pos: Pos,
}

/// A link's inertia tensor about its centre of mass, as written.
#[derive(Debug, Clone, PartialEq)]
pub enum RawInertia {
    /// Six entries: `Ixx, Iyy, Izz, Ixy, Iyz, Ixz`.
    Six(RawVec),
    /// A full 3×3 matrix.
    Matrix(RawMatrix),
}

/// A link's `friction:` mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct RawFriction {
    /// Viscous friction coefficient, if given.
    pub viscous: Option<RawScalar>,
    /// Coulomb friction coefficient, if given.
    pub coulomb: Option<RawScalar>,
    /// Where the mapping starts.
    pub pos: Pos,
}

/// A link's `motor:` mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct RawMotor {
    /// Rotor inertia.
    pub inertia: RawScalar,
    /// Gear ratio; `None` means 1.
    pub gear_ratio: Option<RawScalar>,
    /// Where the mapping starts.
    pub pos: Pos,
}

/// A link's `origin:` mapping (a general joint placement).
#[derive(Debug, Clone, PartialEq)]
pub struct RawOrigin {
    /// Translation of the joint frame in the previous link frame (default zero).
    pub xyz: Option<RawVec>,
    /// Roll, pitch, yaw of the joint frame: R = Rz(yaw) Ry(pitch) Rx(roll) (default zero).
    pub rpy: Option<RawVec>,
    /// Where the mapping starts.
    pub pos: Pos,
}

/// A link's `limits:` mapping.
#[derive(Debug, Clone, PartialEq)]
pub struct RawLimits {
    /// Lower position limit.
    pub lower: Option<RawScalar>,
    /// Upper position limit.
    pub upper: Option<RawScalar>,
    /// Velocity limit.
    pub velocity: Option<RawScalar>,
    /// Effort limit.
    pub effort: Option<RawScalar>,
    /// Where the mapping starts.
    pub pos: Pos,
}

/// One entry of `links:`.
#[derive(Debug, Clone, PartialEq)]
pub struct RawLink {
    /// The joint kind.
    pub joint: JointKind,
    /// Where the joint kind is written.
    pub joint_pos: Pos,
    /// Optional name of the link.
    pub name: Option<String>,
    /// DH `a`.
    pub a: RawScalar,
    /// DH `alpha`.
    pub alpha: RawScalar,
    /// DH `d`.
    pub d: RawScalar,
    /// DH `theta`.
    pub theta: RawScalar,
    /// Link mass.
    pub mass: RawScalar,
    /// Centre of mass in the link frame (3 entries).
    pub com: RawVec,
    /// Inertia tensor about the centre of mass.
    pub inertia: RawInertia,
    /// Joint friction, if given.
    pub friction: Option<RawFriction>,
    /// Motor (rotor inertia and gear ratio), if given.
    pub motor: Option<RawMotor>,
    /// A general placement's origin (instead of a DH row), if given.
    pub origin: Option<RawOrigin>,
    /// A general placement's joint axis (instead of a DH row), if given.
    pub axis: Option<RawVec>,
    /// Joint limits, if given.
    pub limits: Option<RawLimits>,
    /// The name of the link this one hangs from (`parent: LINK`; default the link before),
    /// with where it is written.
    pub parent: Option<(String, Pos)>,
    /// Whether a numeric inertia tensor is checked for physical consistency (positive
    /// semi-definite, triangle inequality); `inertia_check: false` accepts published data that
    /// fail it, knowingly.
    pub inertia_check: bool,
    /// Where the link starts (its `- ` when written as a block sequence entry).
    pub pos: Pos,
}

/// A whole robot description as written.
#[derive(Debug, Clone, PartialEq)]
pub struct RawRobot {
    /// The robot's name (an identifier).
    pub name: String,
    /// Where the name is written.
    pub name_pos: Pos,
    /// Free-text description.
    pub description: Option<String>,
    /// Free-text source (where the parameters come from).
    pub source: Option<String>,
    /// DH convention.
    pub dh: Convention,
    /// Gravity vector in the base frame (3 entries).
    pub gravity: RawVec,
    /// Parameters in declaration order.
    pub params: Vec<RawParam>,
    /// The links, base to tip (at least one).
    pub links: Vec<RawLink>,
    /// Optional 4×4 base transform.
    pub base: Option<RawMatrix>,
    /// Optional 4×4 tool transform.
    pub tool: Option<RawMatrix>,
}

/// Reads a robot description from YAML text. `file` is only used in messages.
///
/// Returns the first problem found, with its position and a hint.
pub fn parse_raw(file: &str, text: &str) -> Result<RawRobot, Diagnostic> {
    let text = &*line_breaks(text);
    let root = load(file, text)?;
    Walker { file, src: text }.robot(&root)
}

/// The text with every lone `\r` (a line break to YAML, as `\n` and `\r\n` are) turned into
/// `\n`, so that lines are counted alike everywhere; byte offsets are unchanged.
pub(crate) fn line_breaks(text: &str) -> std::borrow::Cow<'_, str> {
    let b = text.as_bytes();
    let lone = |i: usize| b[i] == b'\r' && b.get(i + 1) != Some(&b'\n');
    if !(0..b.len()).any(lone) {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len());
    for (i, c) in text.char_indices() {
        out.push(if c == '\r' && lone(i) { '\n' } else { c });
    }
    std::borrow::Cow::Owned(out)
}

mod suggest;
#[cfg(test)]
mod tests;
mod tree;
mod walk;

use tree::load;
use walk::Walker;
