//! The YAML document as a tree of nodes, each with its exact source text and position, and
//! the positions and messages of YAML's own errors.

use std::fmt;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::{Location, Spanned};

use crate::error::{Diagnostic, Pos};

/// A YAML value as delivered by the deserializer (before the source text is consulted).
#[derive(Debug)]
pub(super) enum Tree {
    Null,
    Bool(bool),
    /// A number, with a fallback rendering used only when the source span is unavailable.
    Num(String),
    Str(String),
    Seq(Vec<Spanned<Tree>>),
    Map(Vec<(Spanned<Tree>, Spanned<Tree>)>),
}

pub(super) struct TreeVisitor;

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
pub(super) struct Node {
    pub(super) kind: Kind,
    /// Where the node is used (for an alias: the alias).
    pub(super) pos: Pos,
    /// Byte offset of the node in the source, if known.
    pub(super) offset: Option<usize>,
}

#[derive(Debug)]
pub(super) enum Kind {
    Null,
    /// A boolean, with its text.
    Bool(String),
    /// A number, with its exact source text.
    Num(String),
    Str(String),
    Seq(Vec<Node>),
    Map(Vec<(Node, Node)>),
}

pub(super) fn to_pos(loc: &Location) -> Pos {
    let clamp = |v: u64| u32::try_from(v).unwrap_or(u32::MAX);
    Pos::new(clamp(loc.line()), clamp(loc.column()))
}

/// The trimmed source text of the node defined at `loc`, if the span is available.
pub(super) fn source_text<'a>(src: &'a str, loc: &Location) -> Option<&'a str> {
    let span = loc.span();
    let start = usize::try_from(span.byte_offset()?).ok()?;
    let len = usize::try_from(span.byte_len()?).ok()?;
    let text = src.get(start..start.checked_add(len)?)?.trim();
    (!text.is_empty()).then_some(text)
}

pub(super) fn resolve(src: &str, node: Spanned<Tree>) -> Node {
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
pub(super) const MAX_DEPTH: usize = 16;

pub(super) fn yaml_options() -> serde_saphyr::Options {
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
pub(super) fn load(file: &str, text: &str) -> Result<Node, Diagnostic> {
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
pub(super) fn offset_of(src: &str, p: Pos) -> usize {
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

pub(super) fn yaml_error(file: &str, e: &serde_saphyr::Error) -> Diagnostic {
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
pub(super) fn shorten(s: &str) -> String {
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
    pub(super) fn describe(&self) -> String {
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
    pub(super) fn scalar_text(&self) -> Option<&str> {
        match &self.kind {
            Kind::Bool(t) | Kind::Num(t) | Kind::Str(t) => Some(t),
            _ => None,
        }
    }
}

/// Byte offset → 1-based position, counting columns in characters like the YAML parser does.
pub(super) fn pos_at(src: &str, offset: usize) -> Pos {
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
pub(super) fn comment_start(line: &str) -> Option<usize> {
    let bytes = line.as_bytes();
    (0..bytes.len()).find(|&i| bytes[i] == b'#' && (i == 0 || matches!(bytes[i - 1], b' ' | b'\t')))
}

/// The position of the `-` that introduces the node at byte `offset`, if there is one (the
/// node is a block sequence entry). Blank and comment-only lines in between are skipped.
pub(super) fn dash_before(src: &str, offset: usize) -> Option<Pos> {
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
