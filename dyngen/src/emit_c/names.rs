//! Names and text in C: parameter fields that are not C or C++ keywords, comment text and
//! string literals.

use crate::emit::comment_text;
use crate::error::{Error, Result};

/// The keywords of C99, C11 and C++17, which a parameter name must not spell.
const KEYWORDS: &[&str] = &[
    "alignas",
    "alignof",
    "and",
    "and_eq",
    "asm",
    "auto",
    "bitand",
    "bitor",
    "bool",
    "break",
    "case",
    "catch",
    "char",
    "char16_t",
    "char32_t",
    "class",
    "compl",
    "const",
    "const_cast",
    "constexpr",
    "continue",
    "decltype",
    "default",
    "delete",
    "do",
    "double",
    "dynamic_cast",
    "else",
    "enum",
    "explicit",
    "export",
    "extern",
    "false",
    "float",
    "for",
    "friend",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "mutable",
    "namespace",
    "new",
    "noexcept",
    "not",
    "not_eq",
    "nullptr",
    "operator",
    "or",
    "or_eq",
    "private",
    "protected",
    "public",
    "register",
    "reinterpret_cast",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "static_assert",
    "static_cast",
    "struct",
    "switch",
    "template",
    "this",
    "thread_local",
    "throw",
    "true",
    "try",
    "typedef",
    "typeid",
    "typename",
    "union",
    "unsigned",
    "using",
    "virtual",
    "void",
    "volatile",
    "wchar_t",
    "while",
    "xor",
    "xor_eq",
];

/// The C field name of a parameter: the name itself, with `_` appended to a C or C++ keyword
/// (`int` → `int_`).
///
/// # Errors
/// [`Error::Generation`] for a name that is not ASCII letters, digits and `_`.
pub(super) fn field_name(name: &str) -> Result<String> {
    let ok = name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !name.starts_with(|c: char| c.is_ascii_digit())
        && !name.is_empty();
    if !ok {
        return Err(Error::generation(format!(
            "the parameter `{}` is not a C identifier (ASCII letters, digits and `_`); \
             help: rename it in the description for C output",
            comment_text(&crate::error::truncate_text(name))
        )));
    }
    Ok(if KEYWORDS.contains(&name) {
        format!("{name}_")
    } else {
        name.to_string()
    })
}

/// `text` as it may stand inside a `/* … */` comment (no `*/` or `/*`, no line break).
pub(super) fn c_comment(text: &str) -> String {
    comment_text(text).replace("*/", "* /").replace("/*", "/ *")
}

/// `text` as a C string literal: printable ASCII as it is (`"`, `\` and `?` escaped, the last
/// against trigraphs), every other byte of its UTF-8 as a three-digit octal escape.
pub(super) fn c_string(text: &str) -> String {
    let mut out = String::from("\"");
    for b in text.bytes() {
        match b {
            b'"' => out.push_str("\\\""),
            b'\\' => out.push_str("\\\\"),
            b'?' => out.push_str("\\?"),
            0x20..=0x7e => out.push(char::from(b)),
            _ => out.push_str(&format!("\\{b:03o}")),
        }
    }
    out.push('"');
    out
}
