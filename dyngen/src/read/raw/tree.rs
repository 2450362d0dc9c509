//! The YAML document as a tree of nodes, each with its exact source text and position, and
//! the positions and messages of YAML's own errors.

use std::fmt;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::{Location, Spanned, Tagged};

use crate::error::{Diagnostic, Pos};

/// A YAML value as delivered by the deserializer (before the source text is consulted).
#[derive(Debug)]
pub(super) enum Tree {
    Null,
    Bool(bool),
    /// A number, with a fallback rendering used only when the source span is unavailable.
    Num(String),
    Str(String),
    Seq(Vec<Item>),
    Map(Vec<(Item, Item)>),
}

/// A node of the tree with its position and its YAML tag as resolved by the parser
/// (`tag:yaml.org,2002:str` for `!!str`), if it has one.
pub(super) type Item = Tagged<Spanned<Tree>>;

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

/// The node tree with every number's and boolean's source text, in document order; the first
/// tag that is not one of the YAML core tags is an error at the tag.
pub(super) fn resolve(file: &str, src: &str, item: Item) -> Result<Node, Diagnostic> {
    let Tagged(node, tag) = item;
    if let Some(tag) = tag {
        check_tag(file, src, &tag, &node.defined)?;
    }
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
        Tree::Seq(items) => Kind::Seq(
            items
                .into_iter()
                .map(|n| resolve(file, src, n))
                .collect::<Result<_, _>>()?,
        ),
        Tree::Map(entries) => Kind::Map(
            entries
                .into_iter()
                .map(|(k, v)| Ok((resolve(file, src, k)?, resolve(file, src, v)?)))
                .collect::<Result<_, Diagnostic>>()?,
        ),
    };
    Ok(Node { kind, pos, offset })
}

/// The tags a description may carry: the YAML core schema's, each on a value it fits (the
/// parser checks that).
const CORE_TAGS: [&str; 7] = ["str", "int", "float", "bool", "null", "seq", "map"];

const YAML_NAMESPACE: &str = "tag:yaml.org,2002:";

/// Refuses a resolved tag other than the core ones (`!!binary`, `!!timestamp`, `!!set`, the
/// non-specific `!`, ...) at the tag written before the node defined at `defined`.
fn check_tag(file: &str, src: &str, tag: &str, defined: &Location) -> Result<(), Diagnostic> {
    if tag
        .strip_prefix(YAML_NAMESPACE)
        .is_some_and(|t| CORE_TAGS.contains(&t))
    {
        return Ok(());
    }
    let node_at = defined
        .span()
        .byte_offset()
        .and_then(|o| usize::try_from(o).ok())
        .unwrap_or_else(|| offset_of(src, to_pos(defined)));
    let (pos, written) = match tag_before(src, node_at) {
        Some((at, text)) => (pos_at(src, at), text.to_owned()),
        None => (to_pos(defined), spell_tag(tag)),
    };
    Err(refused_tag(file, pos, &written, tag))
}

/// How a resolved tag is usually written: `!!binary` for `tag:yaml.org,2002:binary`.
fn spell_tag(tag: &str) -> String {
    tag.strip_prefix(YAML_NAMESPACE)
        .map_or_else(|| tag.to_owned(), |t| format!("!!{t}"))
}

/// The diagnostic for a tag a description may not carry, written `written` at `pos`.
fn refused_tag(file: &str, pos: Pos, written: &str, tag: &str) -> Diagnostic {
    let name = shorten(written);
    let hint = match tag.strip_prefix(YAML_NAMESPACE) {
        Some("binary") => format!(
            "`{name}` marks base64-encoded bytes, which are not a number or an expression: \
             write the value itself, without a tag"
        ),
        Some("timestamp") => format!(
            "`{name}` marks a date, which is not a number or an expression: write the value \
             itself, without a tag"
        ),
        _ if tag == "!" => "the non-specific tag `!` only makes the value a string, which a \
             description reads as an expression anyway: remove it"
            .to_owned(),
        _ => "a robot description uses no tags: remove it and write the plain value (a number, \
              an expression, a list or a mapping)"
            .to_owned(),
    };
    Diagnostic::at(file, pos, format!("unsupported YAML tag `{name}`")).with_hint(format!(
        "{hint}; only the YAML core tags `!!str`, `!!int`, `!!float`, `!!bool`, `!!null`, \
         `!!seq` and `!!map` are accepted, on values they fit"
    ))
}

/// The tag written before the node at byte `offset` (its properties may hold an anchor too, in
/// either order, and may be on an earlier line, comments and blank lines between): its byte
/// offset and text.
pub(super) fn tag_before(src: &str, offset: usize) -> Option<(usize, &str)> {
    let mut end = offset.min(src.len());
    for _ in 0..2 {
        let (start, token) = token_before(src, end)?;
        if token.starts_with('!') {
            return Some((start, token));
        }
        if !token.starts_with('&') {
            return None;
        }
        end = start;
    }
    None
}

/// The whitespace-separated token that ends before byte `end` (skipping blank lines and the
/// comments of earlier lines), with its byte offset; a flow indicator `[`, `{` or `,` ends it
/// except inside a verbatim tag `!<…>`.
fn token_before(src: &str, end: usize) -> Option<(usize, &str)> {
    let (line_start, trimmed) = text_before(src, end)?;
    let cut = if trimmed.ends_with('>') {
        trimmed.rfind("!<")
    } else {
        trimmed
            .rfind([' ', '\t', '[', '{', ','])
            .map(|i| i + 1)
            .or(Some(0))
    }?;
    Some((line_start + cut, &trimmed[cut..]))
}

/// The text that ends before byte `end` on its line, trailing blanks cut, with the byte
/// offset of that line's start; blank lines, and the comments of lines before `end`'s own,
/// are skipped.
fn text_before(src: &str, mut end: usize) -> Option<(usize, &str)> {
    let before = src.get(..end)?;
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
        if !trimmed.is_empty() {
            return Some((line_start, trimmed));
        }
        if line_start == 0 {
            return None;
        }
        end = line_start - 1;
    }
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
    // (the YAML core tags `!!float`, `!!int`, `!!str`, … stay accepted; `resolve` refuses
    // the other tags the parser knows, such as `!!binary` and `!!timestamp`).
    o.reject_unsupported_tags = true;
    // A `!!binary` value reaches `resolve` as its text, to be refused there, never decoded.
    o.ignore_binary_tag_for_string = true;
    o
}

/// Parses the YAML text into a node tree, turning YAML errors into diagnostics.
pub(super) fn load(file: &str, text: &str) -> Result<Node, Diagnostic> {
    match serde_saphyr::from_str_with_options::<Item>(text, yaml_options()) {
        Ok(tree) => resolve(file, text, tree),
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
            if let Some(t) = tag_error(file, text, &e, d.pos) {
                return Err(t);
            }
            Err(d)
        }
    }
}

/// A YAML error about a tagged node: the tag refused, or a core tag that does not fit its
/// value (`!!int abc`, `!!seq {a: 1}`), at the tag.
fn tag_error(
    file: &str,
    text: &str,
    e: &serde_saphyr::Error,
    pos: Option<Pos>,
) -> Option<Diagnostic> {
    use serde_saphyr::Error;
    let inner = e.without_snippet();
    if matches!(
        inner,
        Error::ExternalMessage { .. }
            | Error::MultipleDocuments { .. }
            | Error::Budget { .. }
            | Error::Eof { .. }
    ) {
        return None;
    }
    let from = offset_of(text, pos?);
    let (at, written) = match inner {
        // An unsupported tag is reported at the node it is on: point at the tag.
        Error::UnsupportedTag { tag, .. } => {
            let shown = spell_tag(tag);
            match text
                .get(..from)
                .and_then(|before| before.rfind(shown.as_str()))
            {
                Some(i) => (i, shown),
                None => tag_before(text, from).map(|(i, t)| (i, t.to_owned()))?,
            }
        }
        _ => tag_before(text, from).map(|(i, t)| (i, t.to_owned()))?,
    };
    let tag_pos = pos_at(text, at);
    let core = written
        .strip_prefix("!!")
        .or_else(|| {
            written
                .strip_prefix("!<tag:yaml.org,2002:")?
                .strip_suffix('>')
        })
        .filter(|t| CORE_TAGS.contains(t));
    let Some(core) = core else {
        let resolved = written
            .strip_prefix("!!")
            .map_or_else(|| written.clone(), |t| format!("{YAML_NAMESPACE}{t}"));
        return Some(refused_tag(file, tag_pos, &written, &resolved));
    };
    let value_at = from.max(at + written.len());
    let line = text
        .get(value_at..)
        .and_then(|rest| rest.lines().next())
        .unwrap_or("");
    let line = &line[..comment_start(line).unwrap_or(line.len())];
    // A scalar in a flow collection ends at the next indicator.
    let value = if line.trim_start().starts_with(['[', '{']) {
        line.trim()
    } else {
        line.split([',', ']', '}']).next().unwrap_or("").trim()
    };
    let fits = match core {
        "str" => "any text",
        "int" => "a whole number",
        "float" => "a number",
        "bool" => "`true` or `false`",
        "null" => "no value (`~`)",
        "seq" => "a list",
        _ => "a mapping",
    };
    let found = if value.is_empty() {
        "its value".to_owned()
    } else {
        format!("the value `{}`", shorten(value))
    };
    Some(
        Diagnostic::at(
            file,
            tag_pos,
            format!("the YAML tag `{}` does not fit {found}", shorten(&written)),
        )
        .with_hint(format!(
            "`{}` marks {fits}: remove the tag (a robot description needs none) or correct \
             the value",
            shorten(&written)
        )),
    )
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
             number, an expression, a list or a mapping); only the YAML core tags `!!str`, \
             `!!int`, `!!float`, `!!bool`, `!!null`, `!!seq` and `!!map` are accepted",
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
    let (line_start, trimmed) = text_before(src, offset)?;
    let dash = line_start + trimmed.len() - 1;
    let lone =
        trimmed.len() == 1 || matches!(trimmed.as_bytes()[trimmed.len() - 2], b' ' | b'\t' | b'\r');
    (trimmed.ends_with('-') && lone).then(|| pos_at(src, dash))
}
