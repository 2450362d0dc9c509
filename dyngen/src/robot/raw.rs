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

use std::fmt;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::{Location, Spanned};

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

// ---------------------------------------------------------------------------------------------
// Generic node tree
// ---------------------------------------------------------------------------------------------

/// A YAML value as delivered by the deserializer (before the source text is consulted).
#[derive(Debug)]
enum Tree {
    Null,
    Bool(bool),
    /// A number, with a fallback rendering used only when the source span is unavailable.
    Num(String),
    Str(String),
    Seq(Vec<Spanned<Tree>>),
    Map(Vec<(Spanned<Tree>, Spanned<Tree>)>),
}

struct TreeVisitor;

impl<'de> Visitor<'de> for TreeVisitor {
    type Value = Tree;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a YAML value")
    }

    fn visit_unit<E: de::Error>(self) -> Result<Tree, E> {
        Ok(Tree::Null)
    }

    fn visit_none<E: de::Error>(self) -> Result<Tree, E> {
        Ok(Tree::Null)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Tree, D::Error> {
        d.deserialize_any(TreeVisitor)
    }

    fn visit_newtype_struct<D: Deserializer<'de>>(self, d: D) -> Result<Tree, D::Error> {
        d.deserialize_any(TreeVisitor)
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Tree, E> {
        Ok(Tree::Bool(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Tree, E> {
        Ok(Tree::Num(v.to_string()))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Tree, E> {
        Ok(Tree::Num(v.to_string()))
    }

    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Tree, E> {
        Ok(Tree::Num(v.to_string()))
    }

    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Tree, E> {
        Ok(Tree::Num(v.to_string()))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Tree, E> {
        Ok(Tree::Num(v.to_string()))
    }

    fn visit_char<E: de::Error>(self, v: char) -> Result<Tree, E> {
        Ok(Tree::Str(v.to_string()))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Tree, E> {
        Ok(Tree::Str(v.to_owned()))
    }

    fn visit_string<E: de::Error>(self, v: String) -> Result<Tree, E> {
        Ok(Tree::Str(v))
    }

    fn visit_bytes<E: de::Error>(self, v: &[u8]) -> Result<Tree, E> {
        Ok(Tree::Str(String::from_utf8_lossy(v).into_owned()))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Tree, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        Ok(Tree::Seq(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Tree, A::Error> {
        let mut entries = Vec::new();
        while let Some(entry) = map.next_entry()? {
            entries.push(entry);
        }
        Ok(Tree::Map(entries))
    }
}

impl<'de> Deserialize<'de> for Tree {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Tree, D::Error> {
        d.deserialize_any(TreeVisitor)
    }
}

/// A YAML node with its source text resolved.
#[derive(Debug)]
struct Node {
    kind: Kind,
    /// Where the node is used (for an alias: the alias).
    pos: Pos,
    /// Byte offset of the node in the source, if known.
    offset: Option<usize>,
}

#[derive(Debug)]
enum Kind {
    Null,
    /// A boolean, with its text.
    Bool(String),
    /// A number, with its exact source text.
    Num(String),
    Str(String),
    Seq(Vec<Node>),
    Map(Vec<(Node, Node)>),
}

fn to_pos(loc: &Location) -> Pos {
    let clamp = |v: u64| u32::try_from(v).unwrap_or(u32::MAX);
    Pos::new(clamp(loc.line()), clamp(loc.column()))
}

/// The trimmed source text of the node defined at `loc`, if the span is available.
fn source_text<'a>(src: &'a str, loc: &Location) -> Option<&'a str> {
    let span = loc.span();
    let start = usize::try_from(span.byte_offset()?).ok()?;
    let len = usize::try_from(span.byte_len()?).ok()?;
    let text = src.get(start..start.checked_add(len)?)?.trim();
    (!text.is_empty()).then_some(text)
}

fn resolve(src: &str, node: Spanned<Tree>) -> Node {
    let pos = to_pos(&node.referenced);
    let offset = node
        .referenced
        .span()
        .byte_offset()
        .and_then(|o| usize::try_from(o).ok());
    let defined = node.defined;
    let kind = match node.value {
        Tree::Null => Kind::Null,
        Tree::Bool(b) => {
            Kind::Bool(source_text(src, &defined).map_or_else(|| b.to_string(), str::to_owned))
        }
        Tree::Num(fallback) => {
            Kind::Num(source_text(src, &defined).map_or(fallback, str::to_owned))
        }
        Tree::Str(s) => Kind::Str(s),
        Tree::Seq(items) => Kind::Seq(items.into_iter().map(|n| resolve(src, n)).collect()),
        Tree::Map(entries) => Kind::Map(
            entries
                .into_iter()
                .map(|(k, v)| (resolve(src, k), resolve(src, v)))
                .collect(),
        ),
    };
    Node { kind, pos, offset }
}

/// Deepest nesting of YAML collections accepted.
const MAX_DEPTH: usize = 16;

fn yaml_options() -> serde_saphyr::Options {
    let mut o = serde_saphyr::Options::default();
    // A robot description nests about six levels deep. Each level costs tens of kilobytes of
    // stack in an unoptimised build of the deserializer, so keep the limit well below the
    // default of 64 to stay clear of a stack overflow on hostile input.
    let mut budget = serde_saphyr::Budget::default();
    budget.max_depth = MAX_DEPTH;
    o.budget = Some(budget);
    // Only `true`/`false` are booleans: `y`, `n`, `on`, `off` stay symbols.
    o.strict_booleans = true;
    // Duplicate keys reach the walker, which reports them with both positions.
    o.duplicate_keys = serde_saphyr::DuplicateKeyPolicy::PassThrough;
    // `.inf`, `1e999`: hand the value on; the text comes from the source anyway.
    o.non_finite_float_policy = serde_saphyr::NonFiniteFloatPolicy::PassThrough;
    o.with_snippet = false;
    // `!python/object 1.5` and other application tags were ignored silently: reject them
    // (the YAML core tags `!!float`, `!!int`, `!!str`, … stay accepted).
    o.reject_unsupported_tags = true;
    o
}

/// Parses the YAML text into a node tree, turning YAML errors into diagnostics.
fn load(file: &str, text: &str) -> Result<Node, Diagnostic> {
    match serde_saphyr::from_str_with_options::<Spanned<Tree>>(text, yaml_options()) {
        Ok(tree) => Ok(resolve(text, tree)),
        Err(e) => {
            let mut d = yaml_error(file, &e);
            // A tab error is reported at the start of the token being scanned, which may be
            // lines before the tab itself: point at the tab.
            if d.message.contains("tab") {
                if let Some(p) = d.pos {
                    let from = offset_of(text, p);
                    if let Some(i) = text.get(from..).and_then(|rest| rest.find('\t')) {
                        d.pos = Some(pos_at(text, from + i));
                    }
                }
            }
            // An unsupported tag is reported at the node it is on: point at the tag.
            if let (serde_saphyr::Error::UnsupportedTag { tag, .. }, Some(p)) =
                (e.without_snippet(), d.pos)
            {
                let from = offset_of(text, p);
                let shown = tag
                    .strip_prefix("tag:yaml.org,2002:")
                    .map_or(tag.clone(), |t| format!("!!{t}"));
                if let Some(i) = text
                    .get(..from)
                    .and_then(|before| before.rfind(shown.as_str()))
                {
                    d.pos = Some(pos_at(text, i));
                }
            }
            Err(d)
        }
    }
}

/// Byte offset of a 1-based position (columns in characters), clamped to the text.
fn offset_of(src: &str, p: Pos) -> usize {
    let mut offset = 0;
    for (i, line) in src.split_inclusive('\n').enumerate() {
        if i + 1 == p.line as usize {
            let skip = usize::from(i == 0 && line.starts_with('\u{feff}'));
            let col = (p.col as usize).saturating_sub(1) + skip;
            return offset + line.char_indices().nth(col).map_or(line.len(), |(b, _)| b);
        }
        offset += line.len();
    }
    src.len()
}

fn yaml_error(file: &str, e: &serde_saphyr::Error) -> Diagnostic {
    use serde_saphyr::{DefaultMessageFormatter, Error, MessageFormatter};
    let pos = e.location().map_or(Pos::default(), |l| to_pos(&l));
    let inner = e.without_snippet();
    let raw = DefaultMessageFormatter.format_message(inner);
    let msg: String = raw
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    match inner {
        Error::ExternalMessage { .. } => {
            let hint = if msg.contains("tab") {
                "YAML does not allow tabs for indentation: use spaces"
            } else {
                "check the indentation, the `:` after each key, and that every bracket and \
                 quote is closed"
            };
            Diagnostic::at(file, pos, format!("YAML syntax error: {msg}")).with_hint(hint)
        }
        Error::MultipleDocuments { .. } => {
            Diagnostic::at(file, pos, "the file holds more than one YAML document")
                .with_hint("a robot description is a single document: remove the extra `---`")
        }
        Error::Budget { .. } => Diagnostic::at(
            file,
            pos,
            format!("YAML document too large or too deeply nested ({msg})"),
        )
        .with_hint("a robot description needs no more than a few levels of nesting"),
        Error::UnsupportedTag { tag, .. } => Diagnostic::at(
            file,
            pos,
            format!("unsupported YAML tag `{}`", shorten(tag)),
        )
        .with_hint(
            "a robot description uses no tags: remove it and write the plain value (a \
             number, an expression, a list or a mapping); only the YAML core tags such as \
             `!!float` and `!!str` are accepted",
        ),
        Error::Eof { .. } => Diagnostic::at(file, pos, "YAML syntax error: unexpected end of file")
            .with_hint("the document is cut short; check that every bracket and quote is closed"),
        _ => Diagnostic::at(file, pos, format!("invalid YAML: {msg}")).with_hint(
            "check the YAML near this point: anchors (`&name`) must come before their aliases \
             (`*name`), and a value is a number, a string, a list or a mapping",
        ),
    }
}

// ---------------------------------------------------------------------------------------------
// Helpers on the node tree
// ---------------------------------------------------------------------------------------------

/// Short text shown for a value in messages.
fn shorten(s: &str) -> String {
    let one_line: String = s
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    let one_line = one_line.trim();
    if one_line.chars().count() > 40 {
        let cut: String = one_line.chars().take(37).collect();
        format!("{cut}...")
    } else {
        one_line.to_owned()
    }
}

impl Node {
    /// What the node is, for "found ..." in messages.
    fn describe(&self) -> String {
        match &self.kind {
            Kind::Null => "no value".to_owned(),
            Kind::Bool(t) => format!("the boolean `{}`", shorten(t)),
            Kind::Num(t) => format!("the number `{}`", shorten(t)),
            Kind::Str(s) if s.trim().is_empty() => "an empty string".to_owned(),
            Kind::Str(s) => format!("the string `{}`", shorten(s)),
            Kind::Seq(_) => "a list".to_owned(),
            Kind::Map(_) => "a mapping".to_owned(),
        }
    }

    /// The text of a scalar that is a number, string or boolean.
    fn scalar_text(&self) -> Option<&str> {
        match &self.kind {
            Kind::Bool(t) | Kind::Num(t) | Kind::Str(t) => Some(t),
            _ => None,
        }
    }
}

/// Byte offset → 1-based position, counting columns in characters like the YAML parser does.
fn pos_at(src: &str, offset: usize) -> Pos {
    let before = src.get(..offset).unwrap_or("");
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = before.matches('\n').count() + 1;
    let mut col = before[line_start..].chars().count() + 1;
    if line_start == 0 && before.starts_with('\u{feff}') {
        col -= 1;
    }
    Pos::new(
        u32::try_from(line).unwrap_or(u32::MAX),
        u32::try_from(col).unwrap_or(u32::MAX),
    )
}

/// Byte index of a YAML comment start in `line`, if any.
fn comment_start(line: &str) -> Option<usize> {
    let bytes = line.as_bytes();
    (0..bytes.len()).find(|&i| bytes[i] == b'#' && (i == 0 || matches!(bytes[i - 1], b' ' | b'\t')))
}

/// The position of the `-` that introduces the node at byte `offset`, if there is one (the
/// node is a block sequence entry). Blank and comment-only lines in between are skipped.
fn dash_before(src: &str, offset: usize) -> Option<Pos> {
    let before = src.get(..offset)?;
    let mut end = before.len();
    let mut first = true;
    loop {
        let line_start = before[..end].rfind('\n').map_or(0, |i| i + 1);
        let mut line = &before[line_start..end];
        if !first {
            if let Some(c) = comment_start(line) {
                line = &line[..c];
            }
        }
        first = false;
        let trimmed = line.trim_end_matches([' ', '\t', '\r']);
        if trimmed.is_empty() {
            if line_start == 0 {
                return None;
            }
            end = line_start - 1;
            continue;
        }
        let dash = line_start + trimmed.len() - 1;
        let lone = trimmed.len() == 1
            || matches!(trimmed.as_bytes()[trimmed.len() - 2], b' ' | b'\t' | b'\r');
        return (trimmed.ends_with('-') && lone).then(|| pos_at(src, dash));
    }
}

/// Optimal string alignment distance (edit distance counting a swap of neighbours as one).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    d[0] = (0..=b.len()).collect();
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

/// A valid key close to `key`, if there is one.
fn suggest<'k>(key: &str, valid: &[&'k str], synonyms: &[(&str, &'k str)]) -> Option<&'k str> {
    let lower = key.to_lowercase();
    if let Some(&v) = valid.iter().find(|v| **v == lower) {
        return Some(v);
    }
    if let Some(&(_, v)) = synonyms.iter().find(|(s, _)| *s == lower) {
        return Some(v);
    }
    valid
        .iter()
        .map(|v| (edit_distance(&lower, v), *v))
        .filter(|(d, v)| *d <= 2 && 2 * d <= v.chars().count())
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

/// Whether `s` is an identifier `[A-Za-z_][A-Za-z0-9_]*`.
fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "source",
    "dh",
    "gravity",
    "params",
    "links",
    "base",
    "tool",
];
const TOP_SYNONYMS: &[(&str, &str)] = &[
    ("joints", "links"),
    ("convention", "dh"),
    ("dh_convention", "dh"),
    ("parameters", "params"),
    ("constants", "params"),
    ("g", "gravity"),
];
const LINK_KEYS: &[&str] = &[
    "joint",
    "name",
    "a",
    "alpha",
    "d",
    "theta",
    "mass",
    "com",
    "inertia",
    "friction",
    "motor",
    "inertia_check",
    "origin",
    "axis",
    "limits",
];
const LINK_SYNONYMS: &[(&str, &str)] = &[
    ("type", "joint"),
    ("kind", "joint"),
    ("m", "mass"),
    ("cm", "com"),
    ("cog", "com"),
    ("center_of_mass", "com"),
    ("centre_of_mass", "com"),
    ("i", "inertia"),
    ("inertia_tensor", "inertia"),
];
const FRICTION_KEYS: &[&str] = &["viscous", "coulomb"];
const FRICTION_SYNONYMS: &[(&str, &str)] =
    &[("fv", "viscous"), ("fc", "coulomb"), ("fs", "coulomb")];
const MOTOR_KEYS: &[&str] = &["inertia", "gear_ratio"];
const ORIGIN_KEYS: &[&str] = &["xyz", "rpy"];
const LIMIT_KEYS: &[&str] = &["lower", "upper", "velocity", "effort"];
const MOTOR_SYNONYMS: &[(&str, &str)] = &[
    ("im", "inertia"),
    ("jm", "inertia"),
    ("ratio", "gear_ratio"),
    ("gear", "gear_ratio"),
    ("kr", "gear_ratio"),
];

const EXPR_HINT: &str = "write a number such as `0.5` or an expression such as `l1/2`; quote an \
                         expression that YAML would misread (for example one containing `: `)";

/// A mapping being read: its entries, checked for unknown and duplicate keys.
struct Fields<'n> {
    entries: Vec<(String, &'n Node, &'n Node)>,
}

impl Fields<'_> {
    fn get(&self, key: &str) -> Option<&Node> {
        self.entries
            .iter()
            .find(|(k, _, _)| k == key)
            .map(|(_, _, v)| *v)
    }
}

/// Walks the node tree and builds the raw structs.
struct Walker<'f> {
    file: &'f str,
    src: &'f str,
}

impl Walker<'_> {
    fn err(&self, pos: Pos, msg: impl Into<String>) -> Diagnostic {
        Diagnostic::at(self.file, pos, msg)
    }

    /// The name of a mapping key.
    fn key_name(&self, key: &Node, ctx: &str) -> Result<String, Diagnostic> {
        match &key.kind {
            Kind::Str(s) | Kind::Num(s) | Kind::Bool(s) => Ok(s.clone()),
            Kind::Null => Err(self
                .err(key.pos, format!("empty key {ctx}"))
                .with_hint("every entry needs a name before its `:`")),
            Kind::Seq(_) | Kind::Map(_) => Err(self
                .err(
                    key.pos,
                    format!("a {} used as a key {ctx}", describe_kind(key)),
                )
                .with_hint("keys must be plain names such as `mass`")),
        }
    }

    /// Reads a mapping's keys: rejects unknown and duplicate keys (in document order).
    fn fields<'n>(
        &self,
        map: &'n [(Node, Node)],
        valid: &[&str],
        synonyms: &[(&str, &str)],
        ctx: &str,
    ) -> Result<Fields<'n>, Diagnostic> {
        let mut entries: Vec<(String, &Node, &Node)> = Vec::with_capacity(map.len());
        for (k, v) in map {
            let name = self.key_name(k, ctx)?;
            if !valid.contains(&name.as_str()) {
                let list = valid
                    .iter()
                    .map(|v| format!("`{v}`"))
                    .collect::<Vec<_>>()
                    .join(", ");
                let mut hint = format!("valid keys {ctx}: {list}");
                if let Some(s) = suggest(&name, valid, synonyms) {
                    hint.push_str(&format!("; did you mean `{s}`?"));
                }
                return Err(self
                    .err(k.pos, format!("unknown key `{}` {ctx}", shorten(&name)))
                    .with_hint(hint));
            }
            if let Some((_, first, _)) = entries.iter().find(|(n, _, _)| *n == name) {
                return Err(self
                    .err(k.pos, format!("duplicate key `{name}` {ctx}"))
                    .with_hint(format!(
                        "`{name}` is already given at line {}; keep only one",
                        first.pos.line
                    )));
            }
            entries.push((name, k, v));
        }
        Ok(Fields { entries })
    }

    fn missing(&self, pos: Pos, key: &str, ctx: &str, example: &str) -> Diagnostic {
        self.err(pos, format!("missing key `{key}` {ctx}"))
            .with_hint(format!("add a line such as `{example}`"))
    }

    fn wrong_type(&self, node: &Node, expected: &str, what: &str, hint: &str) -> Diagnostic {
        self.err(
            node.pos,
            format!("expected {expected} for {what}, found {}", node.describe()),
        )
        .with_hint(hint)
    }

    /// An expression: a number or a non-empty string.
    fn expr(&self, node: &Node, what: &str) -> Result<RawScalar, Diagnostic> {
        match &node.kind {
            Kind::Num(t) => Ok(RawScalar {
                text: t.clone(),
                pos: node.pos,
            }),
            Kind::Str(s) if !s.trim().is_empty() => Ok(RawScalar {
                text: s.clone(),
                pos: node.pos,
            }),
            Kind::Str(_) => Err(self
                .err(node.pos, format!("empty expression for {what}"))
                .with_hint(EXPR_HINT)),
            _ => Err(self.wrong_type(
                node,
                "an expression (a number or a string)",
                what,
                EXPR_HINT,
            )),
        }
    }

    /// Free text (description, names): any scalar but null, a list or a mapping.
    fn text(&self, node: &Node, what: &str) -> Result<Option<String>, Diagnostic> {
        match &node.kind {
            Kind::Null => Ok(None),
            Kind::Str(s) | Kind::Num(s) | Kind::Bool(s) => Ok(Some(s.clone())),
            _ => Err(self.wrong_type(node, "text", what, "write it on one line, quoted if needed")),
        }
    }

    /// A list of exactly `n` expressions.
    fn vector(
        &self,
        node: &Node,
        n: usize,
        what: &str,
        example: &str,
    ) -> Result<RawVec, Diagnostic> {
        let Kind::Seq(items) = &node.kind else {
            return Err(self.wrong_type(
                node,
                &format!("a list of {n} expressions"),
                what,
                &format!("write it as `{example}`"),
            ));
        };
        if items.len() != n {
            return Err(self
                .err(
                    node.pos,
                    format!(
                        "{what} has {} {}, expected {n}",
                        items.len(),
                        entries(items.len())
                    ),
                )
                .with_hint(format!("write it as `{example}`")));
        }
        let items = items
            .iter()
            .enumerate()
            .map(|(i, item)| self.expr(item, &format!("entry {} of {what}", i + 1)))
            .collect::<Result<_, _>>()?;
        Ok(RawVec {
            items,
            pos: node.pos,
        })
    }

    /// A list of `rows` lists of `cols` expressions each.
    fn matrix(
        &self,
        node: &Node,
        rows: usize,
        cols: usize,
        what: &str,
        example: &str,
    ) -> Result<RawMatrix, Diagnostic> {
        let hint = format!("write it as {rows} rows of {cols}, e.g. `{example}`");
        let Kind::Seq(items) = &node.kind else {
            return Err(self.wrong_type(
                node,
                &format!("a {rows}x{cols} matrix (a list of {rows} rows)"),
                what,
                &hint,
            ));
        };
        if items.len() != rows {
            let found = items.len();
            let row_word = if found == 1 { "row" } else { "rows" };
            return Err(self
                .err(
                    node.pos,
                    format!("{what} has {found} {row_word}, expected {rows}"),
                )
                .with_hint(hint));
        }
        let mut out = Vec::with_capacity(rows);
        for (r, row) in items.iter().enumerate() {
            let row_what = format!("row {} of {what}", r + 1);
            let Kind::Seq(entries_) = &row.kind else {
                return Err(self.wrong_type(
                    row,
                    &format!("a list of {cols} expressions"),
                    &row_what,
                    &hint,
                ));
            };
            if entries_.len() != cols {
                return Err(self
                    .err(
                        row.pos,
                        format!(
                            "{row_what} has {} {}, expected {cols}",
                            entries_.len(),
                            entries(entries_.len())
                        ),
                    )
                    .with_hint(hint));
            }
            let row_items = entries_
                .iter()
                .enumerate()
                .map(|(c, e)| self.expr(e, &format!("row {}, column {} of {what}", r + 1, c + 1)))
                .collect::<Result<Vec<_>, _>>()?;
            out.push(row_items);
        }
        Ok(RawMatrix {
            rows: out,
            pos: node.pos,
        })
    }

    fn robot(&self, root: &Node) -> Result<RawRobot, Diagnostic> {
        let map = match &root.kind {
            Kind::Map(m) => m,
            Kind::Null => {
                return Err(self
                    .err(Pos::new(1, 1), "the robot description is empty")
                    .with_hint(
                        "start with `name:`, `dh:`, `gravity:` and `links:`; see the examples in \
                         `robots/`",
                    ))
            }
            _ => {
                return Err(self
                    .err(
                        root.pos,
                        format!(
                            "expected a mapping of keys (`name:`, `dh:`, `links:`, ...) at the \
                             top level, found {}",
                            root.describe()
                        ),
                    )
                    .with_hint("a robot description starts with lines such as `name: planar2`"))
            }
        };
        let ctx = "at the top level";
        let fields = self.fields(map, TOP_KEYS, TOP_SYNONYMS, ctx)?;

        let mut name = None;
        let mut description = None;
        let mut source = None;
        let mut dh = None;
        let mut gravity = None;
        let mut params = Vec::new();
        let mut links = None;
        let mut base = None;
        let mut tool = None;
        for (key, _, value) in &fields.entries {
            match key.as_str() {
                "name" => name = Some(self.robot_name(value)?),
                "description" => description = self.text(value, "`description`")?,
                "source" => source = self.text(value, "`source`")?,
                "dh" => dh = Some(self.convention(value)?),
                "gravity" => gravity = Some(self.vector(value, 3, "`gravity`", "[0, 0, -g]")?),
                "params" => params = self.params(value)?,
                "links" => links = Some(self.links(value)?),
                "base" => base = self.transform(value, "`base`")?,
                "tool" => tool = self.transform(value, "`tool`")?,
                _ => unreachable!("keys are checked by `fields`"),
            }
        }
        let at = root.pos;
        let (name, name_pos) =
            name.ok_or_else(|| self.missing(at, "name", ctx, "name: planar2"))?;
        let gravity =
            gravity.ok_or_else(|| self.missing(at, "gravity", ctx, "gravity: [0, 0, -9.81]"))?;
        let links: Vec<RawLink> = links.ok_or_else(|| {
            self.missing(at, "links", ctx, "links:")
                .with_hint("add a `links:` list with one entry per joint, from the base out")
        })?;
        // `dh:` is needed only by links given as DH rows.
        let all_general = links.iter().all(|l| l.origin.is_some() || l.axis.is_some());
        let dh = match dh {
            Some(d) => d,
            None if all_general => Convention::Modified,
            None => {
                return Err(self
                    .missing(at, "dh", ctx, "dh: standard")
                    .with_hint("add `dh: standard` (classic DH) or `dh: modified` (Craig's)"))
            }
        };
        Ok(RawRobot {
            name,
            name_pos,
            description,
            source,
            dh,
            gravity,
            params,
            links,
            base,
            tool,
        })
    }

    fn robot_name(&self, node: &Node) -> Result<(String, Pos), Diagnostic> {
        let hint = "use letters, digits and `_`, not starting with a digit, e.g. `puma560`";
        let Some(text) = node.scalar_text() else {
            return Err(self.wrong_type(node, "a name", "`name`", hint));
        };
        if !is_identifier(text) {
            return Err(self
                .err(
                    node.pos,
                    format!("robot name `{}` is not an identifier", shorten(text)),
                )
                .with_hint(hint));
        }
        Ok((text.to_owned(), node.pos))
    }

    fn convention(&self, node: &Node) -> Result<Convention, Diagnostic> {
        let hint = "use `dh: standard` (classic Denavit-Hartenberg, frame i at the distal end of \
                    link i) or `dh: modified` (Craig's convention, frame i at the proximal end)";
        match node.scalar_text() {
            Some("standard") => Ok(Convention::Standard),
            Some("modified") => Ok(Convention::Modified),
            Some(other) => Err(self
                .err(
                    node.pos,
                    format!("unknown DH convention `{}` for `dh`", shorten(other)),
                )
                .with_hint(hint)),
            None => Err(self.wrong_type(node, "`standard` or `modified`", "`dh`", hint)),
        }
    }

    fn params(&self, node: &Node) -> Result<Vec<RawParam>, Diagnostic> {
        let map =
            match &node.kind {
                Kind::Null => return Ok(Vec::new()),
                Kind::Map(m) => m,
                _ => return Err(self.wrong_type(
                    node,
                    "a mapping of parameter names to values",
                    "`params`",
                    "write one parameter per line, e.g. `g: 9.81`, or `m1: ~` for a free symbol",
                )),
            };
        let mut out: Vec<RawParam> = Vec::with_capacity(map.len());
        for (k, v) in map {
            let name = self.key_name(k, "in `params`")?;
            if !is_identifier(&name) {
                return Err(self
                    .err(
                        k.pos,
                        format!("parameter name `{}` is not an identifier", shorten(&name)),
                    )
                    .with_hint("use letters, digits and `_`, not starting with a digit"));
            }
            if let Some(first) = out.iter().find(|p| p.name == name) {
                return Err(self
                    .err(k.pos, format!("duplicate parameter `{name}`"))
                    .with_hint(format!(
                        "`{name}` is already declared at line {}; keep only one",
                        first.pos.line
                    )));
            }
            let value = match v.kind {
                Kind::Null => None,
                _ => Some(self.expr(v, &format!("parameter `{name}`")).map_err(|d| {
                    d.with_hint("give a number, an expression of other parameters, or `~` to leave it a free symbol")
                })?),
            };
            out.push(RawParam {
                name,
                value,
                pos: k.pos,
            });
        }
        Ok(out)
    }

    fn transform(&self, node: &Node, what: &str) -> Result<Option<RawMatrix>, Diagnostic> {
        if let Kind::Null = node.kind {
            return Ok(None);
        }
        let example = "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]";
        self.matrix(node, 4, 4, what, example).map(Some)
    }

    fn links(&self, node: &Node) -> Result<Vec<RawLink>, Diagnostic> {
        let hint = "give one entry per joint, from the base out, e.g. `- {joint: revolute, a: a1, \
                    alpha: 0, d: 0, theta: 0, mass: m1, com: [0, 0, 0], inertia: [0, 0, I1, 0, \
                    0, 0]}`";
        let items = match &node.kind {
            Kind::Seq(items) => items,
            Kind::Null => return Err(self.err(node.pos, "`links` is empty").with_hint(hint)),
            _ => return Err(self.wrong_type(node, "a list of links", "`links`", hint)),
        };
        if items.is_empty() {
            return Err(self.err(node.pos, "`links` is empty").with_hint(hint));
        }
        items
            .iter()
            .enumerate()
            .map(|(i, item)| self.link(item, i + 1))
            .collect()
    }

    fn link(&self, node: &Node, number: usize) -> Result<RawLink, Diagnostic> {
        let Kind::Map(map) = &node.kind else {
            return Err(self.wrong_type(
                node,
                "a mapping of link keys",
                &format!("link {number}"),
                "each link is a mapping such as `- {joint: revolute, a: 0, alpha: 0, d: 0, \
                 theta: 0, mass: m1, com: [0, 0, 0], inertia: [0, 0, I1, 0, 0, 0]}`",
            ));
        };
        let pos = node
            .offset
            .and_then(|o| dash_before(self.src, o))
            .unwrap_or(node.pos);
        let ctx = format!("in link {number}");
        let fields = self.fields(map, LINK_KEYS, LINK_SYNONYMS, &ctx)?;

        let mut joint = None;
        let mut name = None;
        let mut dh: [Option<RawScalar>; 5] = Default::default();
        let mut com = None;
        let mut inertia = None;
        let mut friction = None;
        let mut motor = None;
        let mut inertia_check = true;
        let mut origin = None;
        let mut axis = None;
        let mut limits = None;
        for (key, _, value) in &fields.entries {
            let what = format!("`{key}` in link {number}");
            match key.as_str() {
                "joint" => joint = Some((self.joint(value, number)?, value.pos)),
                "name" => name = self.text(value, &what)?,
                "a" => dh[0] = Some(self.expr(value, &what)?),
                "alpha" => dh[1] = Some(self.expr(value, &what)?),
                "d" => dh[2] = Some(self.expr(value, &what)?),
                "theta" => dh[3] = Some(self.expr(value, &what)?),
                "mass" => dh[4] = Some(self.expr(value, &what)?),
                "com" => com = Some(self.vector(value, 3, &what, "[x, y, z]")?),
                "inertia" => inertia = Some(self.inertia(value, &what)?),
                "friction" => friction = self.friction(value, number)?,
                "motor" => motor = self.motor(value, number)?,
                "origin" => origin = self.origin(value, number)?,
                "axis" => axis = Some(self.vector(value, 3, &what, "[0, 0, 1]")?),
                "limits" => limits = self.limits(value, number)?,
                "inertia_check" => match &value.kind {
                    Kind::Bool(t) if t == "true" || t == "false" => inertia_check = t == "true",
                    _ => {
                        return Err(Diagnostic::at(self.file, value.pos, format!("expected `true` or `false` for {what}"))
                            .with_hint("write `inertia_check: false` to accept a tensor that fails the physical check"))
                    }
                },
                _ => unreachable!("keys are checked by `fields`"),
            }
        }
        let missing = |key: &str, example: &str| self.missing(pos, key, &ctx, example);
        let (joint, joint_pos) = joint.ok_or_else(|| {
            missing("joint", "joint: revolute")
                .with_hint("add `joint: revolute` or `joint: prismatic`")
        })?;
        let [a, alpha, d, theta, mass] = dh;
        let num = number;
        let general = origin.is_some() || axis.is_some();
        let zero = || RawScalar {
            text: "0".to_string(),
            pos,
        };
        if general {
            if let Some((key, s)) = [("a", &a), ("alpha", &alpha), ("d", &d), ("theta", &theta)]
                .into_iter()
                .find_map(|(k, s)| s.as_ref().map(|s| (k, s)))
            {
                return Err(self
                    .err(s.pos, format!("link {number} has both a DH row (`{key}`) and a general placement (`origin`/`axis`)"))
                    .with_hint("give either the DH row `a`, `alpha`, `d`, `theta` or `origin: {xyz: [x, y, z], rpy: [roll, pitch, yaw]}` with `axis: [ux, uy, uz]`, not both"));
            }
        }
        let dh_or = |s: Option<RawScalar>,
                     key: &str,
                     example: &str|
         -> Result<RawScalar, Diagnostic> {
            match s {
                Some(s) => Ok(s),
                None if general => Ok(zero()),
                None => Err(missing(key, example).with_hint(format!(
                    "add `{example}` (a DH row: `a`, `alpha`, `d`, `theta`), or place the joint with `origin: {{xyz: [...], rpy: [...]}}` and `axis: [...]`"
                ))),
            }
        };
        Ok(RawLink {
            joint,
            joint_pos,
            name,
            a: dh_or(a, "a", "a: 0")?,
            alpha: dh_or(alpha, "alpha", "alpha: 0")?,
            d: dh_or(d, "d", "d: 0")?,
            theta: dh_or(theta, "theta", "theta: 0")?,
            mass: mass.ok_or_else(|| missing("mass", &format!("mass: m{num}")))?,
            com: com.ok_or_else(|| missing("com", &format!("com: [c{num}x, 0, 0]")))?,
            inertia: inertia.ok_or_else(|| {
                missing("inertia", &format!("inertia: [0, 0, I{num}, 0, 0, 0]")).with_hint(format!(
                    "add a line such as `inertia: [0, 0, I{num}, 0, 0, 0]` (Ixx, Iyy, Izz, \
                         Ixy, Iyz, Ixz about the centre of mass) or a 3x3 matrix"
                ))
            })?,
            friction,
            motor,
            origin,
            axis,
            limits,
            inertia_check,
            pos,
        })
    }

    fn origin(&self, node: &Node, number: usize) -> Result<Option<RawOrigin>, Diagnostic> {
        let hint =
            "write it as `origin: {xyz: [x, y, z], rpy: [roll, pitch, yaw]}` (each key optional)";
        let map = match &node.kind {
            Kind::Null => return Ok(None),
            Kind::Map(m) => m,
            _ => {
                return Err(self.wrong_type(
                    node,
                    "a mapping",
                    &format!("`origin` in link {number}"),
                    hint,
                ))
            }
        };
        let ctx = format!("in `origin` of link {number}");
        let fields = self.fields(
            map,
            ORIGIN_KEYS,
            &[("translation", "xyz"), ("rotation", "rpy")],
            &ctx,
        )?;
        let get = |key: &str, example: &str| {
            fields
                .get(key)
                .map(|v| {
                    self.vector(
                        v,
                        3,
                        &format!("`{key}` in `origin` of link {number}"),
                        example,
                    )
                })
                .transpose()
        };
        Ok(Some(RawOrigin {
            xyz: get("xyz", "[x, y, z]")?,
            rpy: get("rpy", "[roll, pitch, yaw]")?,
            pos: node.pos,
        }))
    }

    fn limits(&self, node: &Node, number: usize) -> Result<Option<RawLimits>, Diagnostic> {
        let hint = "write it as `limits: {lower: -2.9, upper: 2.9, velocity: 2.1, effort: 87}` (each key optional)";
        let map = match &node.kind {
            Kind::Null => return Ok(None),
            Kind::Map(m) => m,
            _ => {
                return Err(self.wrong_type(
                    node,
                    "a mapping",
                    &format!("`limits` in link {number}"),
                    hint,
                ))
            }
        };
        let ctx = format!("in `limits` of link {number}");
        let fields = self.fields(map, LIMIT_KEYS, &[("min", "lower"), ("max", "upper")], &ctx)?;
        let get = |key: &str| {
            fields
                .get(key)
                .map(|v| self.expr(v, &format!("`{key}` in `limits` of link {number}")))
                .transpose()
        };
        Ok(Some(RawLimits {
            lower: get("lower")?,
            upper: get("upper")?,
            velocity: get("velocity")?,
            effort: get("effort")?,
            pos: node.pos,
        }))
    }

    fn joint(&self, node: &Node, number: usize) -> Result<JointKind, Diagnostic> {
        let hint = "supported joint types: `revolute`, `prismatic`";
        match node.scalar_text() {
            Some("revolute") => Ok(JointKind::Revolute),
            Some("prismatic") => Ok(JointKind::Prismatic),
            Some(other) => Err(self
                .err(
                    node.pos,
                    format!(
                        "unsupported joint type `{}` in link {number}",
                        shorten(other)
                    ),
                )
                .with_hint(hint)),
            None => Err(self.wrong_type(
                node,
                "a joint type",
                &format!("`joint` in link {number}"),
                hint,
            )),
        }
    }

    fn inertia(&self, node: &Node, what: &str) -> Result<RawInertia, Diagnostic> {
        let hint = "write `[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]` (about the centre of mass, in the link \
                    frame) or a 3x3 matrix `[[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]`";
        let Kind::Seq(items) = &node.kind else {
            return Err(self.wrong_type(
                node,
                "a list of 6 expressions or a 3x3 matrix",
                what,
                hint,
            ));
        };
        if matches!(
            items.first(),
            Some(Node {
                kind: Kind::Seq(_),
                ..
            })
        ) {
            let example = "[[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]";
            return self
                .matrix(node, 3, 3, what, example)
                .map(RawInertia::Matrix);
        }
        if items.len() != 6 {
            return Err(self
                .err(
                    node.pos,
                    format!(
                        "{what} has {} {}, expected 6 (Ixx, Iyy, Izz, Ixy, Iyz, Ixz) or a 3x3 \
                         matrix",
                        items.len(),
                        entries(items.len())
                    ),
                )
                .with_hint(hint));
        }
        self.vector(node, 6, what, "[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]")
            .map(RawInertia::Six)
    }

    fn friction(&self, node: &Node, number: usize) -> Result<Option<RawFriction>, Diagnostic> {
        let hint = "write it as `friction: {viscous: Fv1, coulomb: Fs1}` (each key optional)";
        let map = match &node.kind {
            Kind::Null => return Ok(None),
            Kind::Map(m) => m,
            _ => {
                return Err(self.wrong_type(
                    node,
                    "a mapping",
                    &format!("`friction` in link {number}"),
                    hint,
                ))
            }
        };
        let ctx = format!("in `friction` of link {number}");
        let fields = self.fields(map, FRICTION_KEYS, FRICTION_SYNONYMS, &ctx)?;
        let get = |key: &str| {
            fields
                .get(key)
                .map(|v| self.expr(v, &format!("`{key}` in `friction` of link {number}")))
                .transpose()
        };
        Ok(Some(RawFriction {
            viscous: get("viscous")?,
            coulomb: get("coulomb")?,
            pos: node.pos,
        }))
    }

    fn motor(&self, node: &Node, number: usize) -> Result<Option<RawMotor>, Diagnostic> {
        let hint = "write it as `motor: {inertia: Im1, gear_ratio: kr1}` (gear_ratio optional)";
        let map = match &node.kind {
            Kind::Null => return Ok(None),
            Kind::Map(m) => m,
            _ => {
                return Err(self.wrong_type(
                    node,
                    "a mapping",
                    &format!("`motor` in link {number}"),
                    hint,
                ))
            }
        };
        let ctx = format!("in `motor` of link {number}");
        let fields = self.fields(map, MOTOR_KEYS, MOTOR_SYNONYMS, &ctx)?;
        let get = |key: &str| {
            fields
                .get(key)
                .map(|v| self.expr(v, &format!("`{key}` in `motor` of link {number}")))
                .transpose()
        };
        let inertia = get("inertia")?;
        let gear_ratio = get("gear_ratio")?;
        let inertia = inertia.ok_or_else(|| {
            self.err(node.pos, format!("missing key `inertia` {ctx}"))
                .with_hint(format!("add the rotor inertia, e.g. `motor: {{inertia: Im{number}, gear_ratio: kr{number}}}`"))
        })?;
        Ok(Some(RawMotor {
            inertia,
            gear_ratio,
            pos: node.pos,
        }))
    }
}

fn describe_kind(node: &Node) -> &'static str {
    match node.kind {
        Kind::Seq(_) => "list",
        Kind::Map(_) => "mapping",
        _ => "scalar",
    }
}

fn entries(n: usize) -> &'static str {
    if n == 1 {
        "entry"
    } else {
        "entries"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A valid description; tests edit it and know its line numbers.
    const VALID: &str = r#"name: planar2
description: "Two-link planar arm"
dh: standard
gravity: [0, -g, 0]
params:
  g: 9.81
  a1: ~
  l1: 0.4318
links:
  - joint: revolute
    name: shoulder
    a: a1
    alpha: 0
    d: 0
    theta: 0
    mass: m1
    com: [l1 - a1, 0, 0]
    inertia: [0, 0, I1, 0, 0, 0]
    friction: {viscous: Fv1, coulomb: Fs1}
    motor: {inertia: Im1, gear_ratio: kr1}
  - joint: prismatic
    a: 0
    alpha: -90deg
    d: q0
    theta: "pi/2"
    mass: 2*pi/3
    com: [0, 0, 1e-3]
    inertia:
      - [1, 0, 0]
      - [0, 1, 0]
      - [0, 0, 1]
base: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
"#;

    fn edit(from: &str, to: &str) -> String {
        assert!(VALID.contains(from), "test edit `{from}` not in VALID");
        VALID.replacen(from, to, 1)
    }

    fn parse_err(text: &str) -> Diagnostic {
        match parse_raw("robot.yaml", text) {
            Ok(r) => panic!("expected an error, got {r:#?}"),
            Err(d) => d,
        }
    }

    /// Asserts the diagnostic's position and that its message contains `msg`.
    #[track_caller]
    fn check(d: &Diagnostic, line: u32, col: u32, msg: &str) {
        assert_eq!(d.pos, Some(Pos::new(line, col)), "wrong position for: {d}");
        assert!(
            d.message.contains(msg),
            "message `{}` lacks `{msg}`",
            d.message
        );
        assert_eq!(d.file, "robot.yaml");
        let first = d.message.chars().next().unwrap();
        assert!(
            !first.is_uppercase() || d.message.starts_with("YAML"),
            "message should start in lower case: {}",
            d.message
        );
    }

    #[track_caller]
    fn hint(d: &Diagnostic) -> &str {
        d.hint
            .as_deref()
            .unwrap_or_else(|| panic!("no hint in {d}"))
    }

    fn s(text: &str, line: u32, col: u32) -> RawScalar {
        RawScalar {
            text: text.to_owned(),
            pos: Pos::new(line, col),
        }
    }

    #[test]
    fn parses_the_valid_document() {
        let r = parse_raw("robot.yaml", VALID).unwrap();
        assert_eq!(r.name, "planar2");
        assert_eq!(r.name_pos, Pos::new(1, 7));
        assert_eq!(r.description.as_deref(), Some("Two-link planar arm"));
        assert_eq!(r.source, None);
        assert_eq!(r.dh, Convention::Standard);
        assert_eq!(
            r.gravity,
            RawVec {
                items: vec![s("0", 4, 11), s("-g", 4, 14), s("0", 4, 18)],
                pos: Pos::new(4, 10)
            }
        );
        assert_eq!(
            r.params,
            vec![
                RawParam {
                    name: "g".into(),
                    value: Some(s("9.81", 6, 6)),
                    pos: Pos::new(6, 3)
                },
                RawParam {
                    name: "a1".into(),
                    value: None,
                    pos: Pos::new(7, 3)
                },
                RawParam {
                    name: "l1".into(),
                    value: Some(s("0.4318", 8, 7)),
                    pos: Pos::new(8, 3)
                },
            ]
        );
        assert_eq!(r.links.len(), 2);
        let l1 = &r.links[0];
        assert_eq!(l1.joint, JointKind::Revolute);
        assert_eq!(l1.joint_pos, Pos::new(10, 12));
        assert_eq!(l1.pos, Pos::new(10, 3));
        assert_eq!(l1.name.as_deref(), Some("shoulder"));
        assert_eq!(l1.a, s("a1", 12, 8));
        assert_eq!(l1.alpha, s("0", 13, 12));
        assert_eq!(l1.mass, s("m1", 16, 11));
        assert_eq!(l1.com.items[0], s("l1 - a1", 17, 11));
        assert_eq!(l1.com.pos, Pos::new(17, 10));
        match &l1.inertia {
            RawInertia::Six(v) => {
                let texts: Vec<_> = v.items.iter().map(|x| x.text.as_str()).collect();
                assert_eq!(texts, ["0", "0", "I1", "0", "0", "0"]);
            }
            other => panic!("expected six entries, got {other:?}"),
        }
        assert_eq!(
            l1.friction,
            Some(RawFriction {
                viscous: Some(s("Fv1", 19, 25)),
                coulomb: Some(s("Fs1", 19, 39)),
                pos: Pos::new(19, 15)
            })
        );
        assert_eq!(
            l1.motor,
            Some(RawMotor {
                inertia: s("Im1", 20, 22),
                gear_ratio: Some(s("kr1", 20, 39)),
                pos: Pos::new(20, 12)
            })
        );
        let l2 = &r.links[1];
        assert_eq!(l2.joint, JointKind::Prismatic);
        assert_eq!(l2.pos, Pos::new(21, 3));
        assert_eq!(l2.name, None);
        assert_eq!(l2.alpha.text, "-90deg");
        assert_eq!(l2.theta, s("pi/2", 25, 12));
        assert_eq!(l2.mass.text, "2*pi/3");
        assert_eq!(l2.com.items[2].text, "1e-3");
        assert_eq!((l2.friction.clone(), l2.motor.clone()), (None, None));
        match &l2.inertia {
            RawInertia::Matrix(m) => {
                assert_eq!(m.pos, Pos::new(29, 7));
                assert_eq!(m.rows.len(), 3);
                assert_eq!(m.rows[1][1], s("1", 30, 13));
            }
            other => panic!("expected a matrix, got {other:?}"),
        }
        let base = r.base.unwrap();
        assert_eq!(base.pos, Pos::new(32, 7));
        assert_eq!(base.rows[3][3], s("1", 32, 60));
        assert_eq!(r.tool, None);
    }

    #[test]
    fn number_text_is_kept_exactly() {
        let doc = "name: n\ndh: modified\ngravity: [0, 0, -9.80665]\nparams:\n\
                   \x20 a: 0.4318\n  b: 1.5707963267948966\n  c: 1e-3\n  d: -1\n  e: 0.43180\n\
                   \x20 f: 1_000\n  g: 0x1F\n  h: .5\n  i: 1e999\n  j: 123456789012345678901234567890\n\
                   \x20 k: &K 0.10\n  l: *K\n  m: \"0.4318\"\n  n: '2*pi/3'\n  o: -90deg\n\
                   \x20 p: 1.\n  q: +2.50   # comment\n  r: !!float 3\n  s: 0.1e+01\n  t: -.inf\n\
                   \x20 u: y\n  v: on\n  w: |\n    l1 + l2\n\
                   links: [{joint: revolute, a: 0.1000, alpha: 0, d: 0, theta: 0, mass: 1, \
                   com: [0, 0, 0], inertia: [0, 0, 0.00100, 0, 0, 0]}]\n";
        let r = parse_raw("robot.yaml", doc).unwrap();
        assert_eq!(r.dh, Convention::Modified);
        assert_eq!(r.gravity.items[2].text, "-9.80665");
        let texts: Vec<(&str, &str)> = r
            .params
            .iter()
            .map(|p| (p.name.as_str(), p.value.as_ref().unwrap().text.as_str()))
            .collect();
        assert_eq!(
            texts,
            [
                ("a", "0.4318"),
                ("b", "1.5707963267948966"),
                ("c", "1e-3"),
                ("d", "-1"),
                ("e", "0.43180"),
                ("f", "1_000"),
                ("g", "0x1F"),
                ("h", ".5"),
                ("i", "1e999"),
                ("j", "123456789012345678901234567890"),
                ("k", "0.10"),
                ("l", "0.10"),
                ("m", "0.4318"),
                ("n", "2*pi/3"),
                ("o", "-90deg"),
                ("p", "1."),
                ("q", "+2.50"),
                ("r", "3"),
                ("s", "0.1e+01"),
                ("t", "-.inf"),
                ("u", "y"),
                ("v", "on"),
                ("w", "l1 + l2\n"),
            ]
        );
        // An alias is positioned where it is used; its text comes from the anchor.
        assert_eq!(r.params[11].value.as_ref().unwrap().pos, Pos::new(16, 6));
        assert_eq!(r.links[0].a.text, "0.1000");
        match &r.links[0].inertia {
            RawInertia::Six(v) => assert_eq!(v.items[2].text, "0.00100"),
            other => panic!("{other:?}"),
        }
        // Flow-sequence links have no `-`: the link is positioned at its `{`.
        assert_eq!(r.links[0].pos, Pos::new(29, 9));
    }

    #[test]
    fn merged_values_keep_their_text() {
        let doc = "name: n\ndh: standard\ngravity: [0, 0, -g]\nlinks:\n\
                   \x20 - &L {joint: revolute, a: 0.250, alpha: 0, d: 0, theta: 0, mass: 1.0,\n\
                   \x20      com: [0, 0, 0], inertia: [0, 0, 0, 0, 0, 0]}\n\
                   \x20 - <<: *L\n    a: 0.5\n";
        let r = parse_raw("robot.yaml", doc).unwrap();
        assert_eq!(r.links[1].a.text, "0.5");
        assert_eq!(r.links[1].mass.text, "1.0");
        assert_eq!(r.links[1].pos, Pos::new(7, 3));
    }

    #[test]
    fn yaml_syntax_error() {
        // The unclosed flow list runs on into the next line, where the parser notices.
        let d = parse_err(&edit("com: [l1 - a1, 0, 0]", "com: [l1 - a1, 0, 0"));
        check(&d, 18, 12, "YAML syntax error");
        let d = parse_err(&edit("    name: shoulder", "   name: shoulder"));
        assert!(d.message.starts_with("YAML syntax error"), "{d}");
        assert_eq!(d.pos.map(|p| p.line), Some(11), "{d}");
        let d = parse_err(&edit("  a1: ~", "  a1: 'x"));
        check(&d, 7, 7, "YAML syntax error: unclosed quote");
        let d = parse_err("name: a\n\tdh: standard\n");
        assert!(d.message.starts_with("YAML syntax error"), "{d}");
        assert!(hint(&d).contains("tabs"));
    }

    #[test]
    fn other_yaml_errors() {
        let d = parse_err(&format!("{VALID}---\nname: b\n"));
        check(&d, 34, 1, "more than one YAML document");
        let d = parse_err(&edit("  a1: ~", "  a1: *nope"));
        check(&d, 7, 7, "invalid YAML");
        let deep = format!("name: {}{}", "[".repeat(200), "]".repeat(200));
        let d = parse_err(&deep);
        assert!(d.message.contains("too deeply nested"), "{d}");
    }

    // Issue 16: 100,000-deep YAML sequences and mappings are stopped by the depth budget, on a
    // small stack, without recursing once per level.
    #[test]
    fn very_deep_yaml_is_an_error_not_a_stack_overflow() {
        let texts = [
            format!("name: {}{}", "[".repeat(100_000), "]".repeat(100_000)),
            format!("name: {}1{}", "{a: ".repeat(100_000), "}".repeat(100_000)),
            format!("name: {}", "- ".repeat(100_000)),
        ];
        for text in texts {
            let d = std::thread::Builder::new()
                .stack_size(1 << 20)
                .spawn(move || parse_err(&text))
                .expect("thread")
                .join()
                .expect("no panic");
            assert!(d.pos.is_some(), "{d}");
            assert!(
                d.message.contains("too deeply nested") || d.message.contains("YAML"),
                "{d}"
            );
        }
    }

    // Issue 16: an unknown YAML tag (`!python/object 1.5`) was ignored silently.
    #[test]
    fn unknown_tags_are_errors() {
        let d = parse_err(&edit("  l1: 0.4318", "  l1: !python/object 0.4318"));
        check(&d, 8, 7, "unsupported YAML tag `!python/object`");
        assert!(hint(&d).contains("uses no tags"), "{d}");
        let d = parse_err(&edit("    mass: m1", "    mass: !custom m1"));
        check(&d, 16, 11, "unsupported YAML tag");
        let d = parse_err(&edit(
            "    com: [l1 - a1, 0, 0]",
            "    com: !!python/tuple [l1 - a1, 0, 0]",
        ));
        assert!(d.message.contains("unsupported YAML tag"), "{d}");
        // The YAML core tags are fine.
        let r = parse_raw("robot.yaml", &edit("  l1: 0.4318", "  l1: !!float 0.4318")).unwrap();
        assert_eq!(r.params[2].value.as_ref().unwrap().text, "0.4318");
        parse_raw("robot.yaml", &edit("    mass: m1", "    mass: !!str m1")).unwrap();
    }

    #[test]
    fn unknown_keys() {
        let d = parse_err(&edit("    inertia: [0, 0, I1", "    inertai: [0, 0, I1"));
        check(&d, 18, 5, "unknown key `inertai` in link 1");
        assert!(hint(&d).contains("did you mean `inertia`?"), "{d}");
        assert!(hint(&d).contains("`joint`, `name`, `a`, `alpha`"), "{d}");

        let d = parse_err(&edit("    d: q0", "    offset: q0"));
        check(&d, 24, 5, "unknown key `offset` in link 2");
        assert!(!hint(&d).contains("did you mean"), "{d}");

        let d = parse_err(&edit("gravity:", "gravty:"));
        check(&d, 4, 1, "unknown key `gravty` at the top level");
        assert!(hint(&d).contains("did you mean `gravity`?"), "{d}");

        let d = parse_err(&edit("links:", "joints:"));
        check(&d, 9, 1, "unknown key `joints`");
        assert!(hint(&d).contains("did you mean `links`?"), "{d}");

        let d = parse_err(&edit("coulomb: Fs1", "colomb: Fs1"));
        check(&d, 19, 30, "unknown key `colomb` in `friction` of link 1");
        assert!(hint(&d).contains("did you mean `coulomb`?"), "{d}");

        let d = parse_err(&edit("gear_ratio: kr1", "gearratio: kr1"));
        check(&d, 20, 27, "unknown key `gearratio` in `motor` of link 1");
        assert!(hint(&d).contains("did you mean `gear_ratio`?"), "{d}");

        let d = parse_err(&edit("    mass: m1", "    Mass: m1"));
        check(&d, 16, 5, "unknown key `Mass`");
        assert!(hint(&d).contains("did you mean `mass`?"), "{d}");
    }

    #[test]
    fn duplicate_keys() {
        let d = parse_err(&edit("    d: 0\n", "    d: 0\n    d: 1\n"));
        check(&d, 15, 5, "duplicate key `d` in link 1");
        assert!(hint(&d).contains("line 14"), "{d}");
        let d = parse_err(&format!("{VALID}dh: modified\n"));
        check(&d, 33, 1, "duplicate key `dh` at the top level");
    }

    #[test]
    fn missing_keys() {
        let d = parse_err(&edit("    mass: m1\n", ""));
        check(&d, 10, 3, "missing key `mass` in link 1");
        assert!(hint(&d).contains("mass: m1"), "{d}");

        let d = parse_err(&edit("    d: q0\n", ""));
        check(&d, 21, 3, "missing key `d` in link 2");

        let d = parse_err(&edit("  - joint: prismatic\n", "  - \n"));
        check(&d, 21, 3, "missing key `joint` in link 2");
        assert!(hint(&d).contains("revolute"), "{d}");

        let d = parse_err(&edit(
            "    inertia:\n      - [1, 0, 0]\n      - [0, 1, 0]\n      - [0, 0, 1]\n",
            "",
        ));
        check(&d, 21, 3, "missing key `inertia` in link 2");

        let d = parse_err(&edit("dh: standard\n", ""));
        check(&d, 1, 1, "missing key `dh` at the top level");
        assert!(hint(&d).contains("dh: standard"), "{d}");

        let d = parse_err(&edit("name: planar2\n", ""));
        check(&d, 1, 1, "missing key `name`");

        let d = parse_err(&edit(
            "{inertia: Im1, gear_ratio: kr1}",
            "{gear_ratio: kr1}",
        ));
        check(&d, 20, 12, "missing key `inertia` in `motor` of link 1");

        // A `-` followed by comment lines still positions the link at the `-`.
        let d = parse_err(
            &edit(
                "  - joint: prismatic\n",
                "  -   # second\n\n    # joint\n    joint: prismatic\n",
            )
            .replace("    d: q0\n", ""),
        );
        check(&d, 21, 3, "missing key `d` in link 2");
    }

    #[test]
    fn wrong_types() {
        let d = parse_err(&edit("mass: m1", "mass: [1, 2]"));
        check(
            &d,
            16,
            11,
            "expected an expression (a number or a string) for `mass` in link 1, found a list",
        );

        let d = parse_err(&edit("com: [l1 - a1, 0, 0]", "com: \"abc\""));
        check(
            &d,
            17,
            10,
            "expected a list of 3 expressions for `com` in link 1, found the string `abc`",
        );

        let d = parse_err(&edit("    a: a1", "    a: {x: 1}"));
        check(&d, 12, 8, "for `a` in link 1, found a mapping");

        let d = parse_err(&edit("    a: a1", "    a:"));
        check(&d, 12, 6, "for `a` in link 1, found no value");

        let d = parse_err(&edit("    a: a1", "    a: true"));
        check(&d, 12, 8, "found the boolean `true`");

        let d = parse_err(&edit("    a: a1", "    a: ''"));
        check(&d, 12, 8, "empty expression for `a` in link 1");

        let d = parse_err("name: x\ndh: standard\ngravity: [0, 0, 0]\nlinks: 3\n");
        check(
            &d,
            4,
            8,
            "expected a list of links for `links`, found the number `3`",
        );

        let d = parse_err(&edit("  - joint: prismatic", "  - 7\n  - joint: prismatic"));
        check(
            &d,
            21,
            5,
            "expected a mapping of link keys for link 2, found the number `7`",
        );

        let d = parse_err(&edit("gravity: [0, -g, 0]", "gravity: [0, [g], 0]"));
        check(&d, 4, 14, "for entry 2 of `gravity`, found a list");

        let d = parse_err(&edit("  a1: ~", "  a1: [1]"));
        check(&d, 7, 7, "for parameter `a1`, found a list");

        let d = parse_err(&edit("  a1: ~", "  2a: 1"));
        check(&d, 7, 3, "parameter name `2a` is not an identifier");

        let d = parse_err(&edit(
            "params:\n  g: 9.81\n  a1: ~\n  l1: 0.4318\n",
            "params: 5\n",
        ));
        check(&d, 5, 9, "for `params`");

        let d = parse_err(&edit("{viscous: Fv1, coulomb: Fs1}", "[Fv1, Fs1]"));
        check(
            &d,
            19,
            15,
            "expected a mapping for `friction` in link 1, found a list",
        );

        let d = parse_err(&edit("{inertia: Im1, gear_ratio: kr1}", "Im1"));
        check(&d, 20, 12, "expected a mapping for `motor` in link 1");

        let d = parse_err(&edit("coulomb: Fs1", "coulomb: [1]"));
        check(&d, 19, 39, "`coulomb` in `friction` of link 1");

        let d = parse_err(&edit("      - [0, 1, 0]", "      - 5"));
        check(&d, 30, 9, "expected a list of 3 expressions for row 2 of `inertia` in link 2, found the number `5`");

        let d = parse_err(&edit("base: [[1, 0, 0, 0]", "base: [[1, {a: b}, 0, 0]"));
        check(&d, 32, 12, "for row 1, column 2 of `base`, found a mapping");

        let d = parse_err("- 1\n- 2\n");
        check(&d, 1, 1, "at the top level, found a list");

        let d = parse_err(&edit(
            "description: \"Two-link planar arm\"",
            "description: [a]",
        ));
        check(&d, 2, 14, "expected text for `description`");

        let d = parse_err(&edit("  - joint: revolute", "  - joint: [revolute]"));
        check(&d, 10, 12, "expected a joint type for `joint` in link 1");

        let d = parse_err(&edit("  g: 9.81", "  [g]: 9.81"));
        check(&d, 6, 3, "a list used as a key in `params`");
    }

    #[test]
    fn unsupported_joint() {
        let d = parse_err(&edit("joint: prismatic", "joint: spherical"));
        check(&d, 21, 12, "unsupported joint type `spherical` in link 2");
        assert!(hint(&d).contains("`revolute`, `prismatic`"), "{d}");
    }

    #[test]
    fn bad_dh_and_name() {
        let d = parse_err(&edit("dh: standard", "dh: distal"));
        check(&d, 3, 5, "unknown DH convention `distal`");
        assert!(hint(&d).contains("modified"), "{d}");

        let d = parse_err(&edit("dh: standard", "dh: [standard]"));
        check(
            &d,
            3,
            5,
            "expected `standard` or `modified` for `dh`, found a list",
        );

        let d = parse_err(&edit("name: planar2", "name: 2link"));
        check(&d, 1, 7, "robot name `2link` is not an identifier");

        let d = parse_err(&edit("name: planar2", "name: \"my robot\""));
        check(&d, 1, 7, "robot name `my robot` is not an identifier");

        let d = parse_err(&edit("name: planar2", "name:"));
        check(&d, 1, 5, "expected a name for `name`, found no value");
    }

    #[test]
    fn wrong_sizes() {
        let d = parse_err(&edit("com: [l1 - a1, 0, 0]", "com: [l1 - a1, 0]"));
        check(&d, 17, 10, "`com` in link 1 has 2 entries, expected 3");

        let d = parse_err(&edit(
            "inertia: [0, 0, I1, 0, 0, 0]",
            "inertia: [0, 0, I1, 0, 0]",
        ));
        check(&d, 18, 14, "`inertia` in link 1 has 5 entries, expected 6");

        let d = parse_err(&edit("gravity: [0, -g, 0]", "gravity: [-g]"));
        check(&d, 4, 10, "`gravity` has 1 entry, expected 3");

        let d = parse_err(&edit(", [0, 0, 0, 1]]", "]"));
        check(&d, 32, 7, "`base` has 3 rows, expected 4");

        let d = parse_err(&edit("[0, 1, 0, 0]", "[0, 1, 0]"));
        check(&d, 32, 22, "row 2 of `base` has 3 entries, expected 4");

        let d = parse_err(&edit("      - [0, 1, 0]", "      - [0, 1]"));
        check(
            &d,
            30,
            9,
            "row 2 of `inertia` in link 2 has 2 entries, expected 3",
        );

        let d = parse_err(&edit("      - [0, 0, 1]\n", ""));
        check(&d, 29, 7, "`inertia` in link 2 has 2 rows, expected 3");

        let d = parse_err(&format!("{VALID}tool: []\n"));
        check(&d, 33, 7, "`tool` has 0 rows, expected 4");
    }

    #[test]
    fn duplicate_param() {
        let d = parse_err(&edit("  a1: ~\n", "  a1: ~\n  g: 2\n"));
        check(&d, 8, 3, "duplicate parameter `g`");
        assert!(hint(&d).contains("line 6"), "{d}");
    }

    #[test]
    fn empty_links_and_files() {
        let head = "name: x\ndh: standard\ngravity: [0, 0, 0]\n";
        let d = parse_err(&format!("{head}links: []\n"));
        check(&d, 4, 8, "`links` is empty");
        let d = parse_err(&format!("{head}links:\n"));
        check(&d, 4, 6, "`links` is empty");
        let d = parse_err(head);
        check(&d, 1, 1, "missing key `links`");
        let d = parse_err("");
        check(&d, 1, 1, "the robot description is empty");
        let d = parse_err("# only a comment\n");
        check(&d, 1, 1, "the robot description is empty");
    }

    #[test]
    fn optional_parts_may_be_null() {
        let text = VALID
            .replace("{viscous: Fv1, coulomb: Fs1}", "~")
            .replace("{inertia: Im1, gear_ratio: kr1}", "{inertia: Im1}")
            .replace(
                "description: \"Two-link planar arm\"",
                "description:\nsource: Craig 2005, table 3.1",
            );
        let r = parse_raw("robot.yaml", &text).unwrap();
        assert_eq!(r.description, None);
        assert_eq!(r.source.as_deref(), Some("Craig 2005, table 3.1"));
        assert_eq!(r.links[0].friction, None);
        assert_eq!(r.links[0].motor.as_ref().unwrap().gear_ratio, None);
        let r = parse_raw(
            "robot.yaml",
            &text.replace("params:\n  g: 9.81\n  a1: ~\n  l1: 0.4318\n", "params:\n"),
        )
        .unwrap();
        assert!(r.params.is_empty());
    }

    #[test]
    fn crlf_and_bom() {
        let text = format!("\u{feff}{}", VALID.replace('\n', "\r\n"));
        let r = parse_raw("robot.yaml", &text).unwrap();
        assert_eq!(r.params[2].value.as_ref().unwrap().text, "0.4318");
        assert_eq!(r.links[1].pos, Pos::new(21, 3));
        let d = parse_err(&text.replacen("    d: q0\r\n", "", 1));
        check(&d, 21, 3, "missing key `d` in link 2");
    }

    #[test]
    fn display_has_location_and_hint() {
        let d = parse_err(&edit("joint: prismatic", "joint: spherical"));
        let shown = d.to_string();
        assert!(
            shown.starts_with("robot.yaml:21:12: unsupported joint type"),
            "{shown}"
        );
        assert!(shown.contains("\n  help: supported joint types"), "{shown}");
    }

    #[test]
    fn edit_distance_and_suggestions() {
        assert_eq!(edit_distance("inertai", "inertia"), 1);
        assert_eq!(edit_distance("mas", "mass"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(suggest("thta", LINK_KEYS, LINK_SYNONYMS), Some("theta"));
        assert_eq!(suggest("x", LINK_KEYS, LINK_SYNONYMS), None);
        assert_eq!(suggest("zzzzzz", LINK_KEYS, LINK_SYNONYMS), None);
        assert!(
            is_identifier("_a1")
                && !is_identifier("1a")
                && !is_identifier("")
                && !is_identifier("a-b")
        );
    }

    /// Small deterministic generator for the fuzz test.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }

        fn below(&mut self, n: usize) -> usize {
            if n == 0 {
                0
            } else {
                (self.next() % n as u64) as usize
            }
        }
    }

    fn mutate(rng: &mut Rng, text: &str) -> String {
        const INSERTS: &[char] = &[
            ':', '-', '[', ']', '{', '}', ',', '#', '&', '*', '!', '|', '>', '\'', '"', '\t', '\n',
            ' ', '~', '?', '%', '@', '`', '\\', 'é', '\u{feff}', '0', '.', 'e',
        ];
        let chars: Vec<char> = text.chars().collect();
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        match rng.below(7) {
            0 => {
                let i = rng.below(chars.len());
                chars
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, c)| c)
                    .collect()
            }
            1 => {
                let i = rng.below(chars.len());
                let mut out = chars.clone();
                if let Some(&c) = chars.get(i) {
                    out.insert(i, c);
                }
                out.into_iter().collect()
            }
            2 => {
                let i = rng.below(chars.len() + 1);
                let mut out = chars.clone();
                out.insert(i.min(out.len()), INSERTS[rng.below(INSERTS.len())]);
                out.into_iter().collect()
            }
            3 => {
                let i = rng.below(lines.len());
                lines
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, l)| *l)
                    .collect()
            }
            4 => {
                let i = rng.below(lines.len());
                let mut out = lines.clone();
                if let Some(&l) = lines.get(i) {
                    out.insert(i, l);
                }
                out.concat()
            }
            5 => {
                let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
                let mut out = lines.clone();
                if i < out.len() && j < out.len() {
                    out.swap(i, j);
                }
                out.concat()
            }
            _ => chars[..rng.below(chars.len() + 1)].iter().collect(),
        }
    }

    #[test]
    fn fuzz_never_panics() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut ok, mut err) = (0, 0);
        for round in 0..3000 {
            let mut text = VALID.to_owned();
            for _ in 0..=rng.below(4) {
                text = mutate(&mut rng, &text);
            }
            match parse_raw("fuzz.yaml", &text) {
                Ok(_) => ok += 1,
                Err(d) => {
                    err += 1;
                    assert!(!d.message.is_empty(), "round {round}: empty message");
                    if let Some(p) = d.pos {
                        let lines = text.split('\n').count() as u32;
                        assert!(
                            p.line >= 1 && p.line <= lines + 1 && p.col >= 1,
                            "round {round}: position {p:?} outside the text:\n{text}\n{d}"
                        );
                    }
                }
            }
        }
        assert!(ok > 0 && err > 0, "ok {ok}, err {err}");
    }
}
