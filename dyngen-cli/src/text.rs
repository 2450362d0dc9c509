//! Numbers and echoed values in the command line's messages: short whatever the input.
//!
//! Every number a message prints goes through [`num`] (`1e300`, `1.5e-7`, never 300 digits),
//! every value it echoes from the command line or a file through [`clip`] or [`clip_path`],
//! and every line printed on stderr through [`bounded`], which also shortens what other code
//! (the library, clap) wrote: long digit runs become short numbers, long quoted spans and
//! long lines are cut with `…`.

use std::path::Path;

/// The most characters of an echoed value ([`clip`]); longer ones are cut with `…`.
pub const ECHO_CHARS: usize = 40;

/// The most characters of an echoed path ([`clip_path`]); its end, the file name, is kept.
pub const PATH_CHARS: usize = 160;

/// A quoted span (between backticks, or quotes in clap's messages) longer than this many
/// characters is cut by [`bounded`] to [`ECHO_CHARS`].
pub const SPAN_CHARS: usize = 64;

/// The most bytes of one line of a message ([`bounded`]); the rest is cut with `…`.
pub const LINE_BYTES: usize = 1000;

/// A number for a message: the shortest text that reads back to `x`, in exponent form when
/// small or large (`1e300`, `1.5e-7`, `1.2e12`); `0.001`, `12.5` and `250000` as they are. At
/// most 24 characters.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e7).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The first `n` characters of `s`, with `…` when something was cut.
fn head(s: &str, n: usize) -> String {
    match s.char_indices().nth(n) {
        None => s.to_string(),
        Some((at, _)) => format!("{}…", &s[..at]),
    }
}

/// An echoed value: `s` cut to [`ECHO_CHARS`] characters, with `…` when cut.
pub fn clip(s: &str) -> String {
    head(s, ECHO_CHARS)
}

/// An echoed path: its last [`PATH_CHARS`] characters, with `…` in front when cut.
pub fn clip_path(p: &Path) -> String {
    let s = p.display().to_string();
    let n = s.chars().count();
    if n <= PATH_CHARS {
        return s;
    }
    let skip = n - (PATH_CHARS - 1);
    let at = s.char_indices().nth(skip).map_or(s.len(), |(i, _)| i);
    format!("…{}", &s[at..])
}

/// Is `c` part of a word (a name, a path) a digit run next to it belongs to?
fn wordish(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '/' | '\\' | '.')
}

/// Rewrites every decimal number of more than 24 characters that stands alone (not part of
/// a name or a path) in short form ([`num`]).
fn short_numbers(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = String::with_capacity(s.len().min(4096));
    let (mut i, mut copied) = (0, 0);
    while i < b.len() {
        if !b[i].is_ascii_digit() {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
            i += 1;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
        }
        let before = s[..start].chars().next_back();
        let after = s[i..].chars().next();
        let alone = !before.is_some_and(wordish) && !after.is_some_and(|c| c != '.' && wordish(c));
        if alone && i - start > 24 {
            let text = &s[start..i];
            out.push_str(&s[copied..start]);
            match text.parse::<f64>() {
                Ok(x) if x.is_finite() => out.push_str(&num(x)),
                _ => out.push_str(&head(text, ECHO_CHARS)),
            }
            copied = i;
        }
    }
    out.push_str(&s[copied..]);
    out
}

/// Cuts every span between two `quote` characters on one line that is longer than
/// [`SPAN_CHARS`] to [`ECHO_CHARS`] characters (`…` marks the cut).
pub fn short_spans(line: &str, quote: char) -> String {
    let mut out = String::new();
    let mut rest = line;
    while let Some(open) = rest.find(quote) {
        let after = &rest[open + quote.len_utf8()..];
        let Some(close) = after.find(quote) else {
            break;
        };
        let inner = &after[..close];
        out.push_str(&rest[..open + quote.len_utf8()]);
        if inner.chars().count() > SPAN_CHARS {
            out.push_str(&head(inner, ECHO_CHARS));
        } else {
            out.push_str(inner);
        }
        out.push(quote);
        rest = &after[close + quote.len_utf8()..];
    }
    out.push_str(rest);
    out
}

/// The first [`LINE_BYTES`] bytes of `line` (on a character boundary), with `…` when cut.
fn short_line(line: &str) -> String {
    if line.len() <= LINE_BYTES {
        return line.to_string();
    }
    let mut at = LINE_BYTES;
    while !line.is_char_boundary(at) {
        at -= 1;
    }
    format!("{}…", &line[..at])
}

/// A message made short enough to print, whoever wrote it: long numbers in short form,
/// backtick-quoted spans (and, with `quotes`, `'…'` spans as clap writes them) longer than
/// [`SPAN_CHARS`] cut, and lines cut at [`LINE_BYTES`]. A short message is unchanged.
pub fn bounded(msg: &str, quotes: bool) -> String {
    let msg = short_numbers(msg);
    msg.split('\n')
        .map(|line| {
            let l = short_spans(line, '`');
            let l = if quotes { short_spans(&l, '\'') } else { l };
            short_line(&l)
        })
        .collect::<Vec<_>>()
        .join("\n")
}
