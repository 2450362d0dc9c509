//! Diagnostics: every problem with user input is reported with the file, line and column it
//! comes from and a hint on what to change.

use std::fmt;

/// A position in a source file (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Pos {
    /// 1-based line number (0 when unknown).
    pub line: u32,
    /// 1-based column number (0 when unknown).
    pub col: u32,
}

impl Pos {
    /// A known position.
    pub fn new(line: u32, col: u32) -> Self {
        Pos { line, col }
    }
}

/// One problem in a user's input, with where it is and what to do about it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file the problem is in (as the user named it).
    pub file: String,
    /// Where in the file, if known.
    pub pos: Option<Pos>,
    /// What is wrong.
    pub message: String,
    /// What to change, if there is something useful to say.
    pub hint: Option<String>,
}

impl Diagnostic {
    /// A diagnostic at a position.
    pub fn at(file: impl Into<String>, pos: Pos, message: impl Into<String>) -> Self {
        Diagnostic {
            file: file.into(),
            pos: if pos.line == 0 { None } else { Some(pos) },
            message: message.into(),
            hint: None,
        }
    }

    /// A diagnostic about a whole file.
    pub fn file(file: impl Into<String>, message: impl Into<String>) -> Self {
        Diagnostic {
            file: file.into(),
            pos: None,
            message: message.into(),
            hint: None,
        }
    }

    /// Adds a hint on what to change.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    /// `file:line:col` (or just `file` when the position is unknown).
    pub fn location(&self) -> String {
        match self.pos {
            Some(p) => format!("{}:{}:{}", self.file, p.line, p.col),
            None => self.file.clone(),
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location(), self.message)?;
        if let Some(h) = &self.hint {
            write!(f, "\n  help: {h}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostic {}

/// Errors of the dyngen library, by what went wrong. Every variant's `Display` is the whole
/// message a user reads (with its hint where one helps).
#[derive(Debug)]
pub enum Error {
    /// A problem in a robot description or other user input, with its location.
    Input(Box<Diagnostic>),
    /// A file could not be read.
    Io {
        /// The path as given.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file could not be written.
    Write {
        /// The path as given.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A free symbol has no value where a number is needed.
    Unbound(String),
    /// Settings of a run that cannot be used: each names its setting, as the face that gave
    /// them spells it (see [`crate::Config::validate`]).
    Settings(Vec<crate::config::SettingError>),
    /// A request that does not fit the model or the tool: an option out of its range, a
    /// state or sample of the wrong length or not finite, outputs that clash with inputs.
    Request(String),
    /// A computation left the numbers: a value that does not fit in `f64` (the model's values
    /// at a state, along a trajectory, in the least-squares sums), or a simulation that meets a
    /// non-finite state or a singular inertia matrix.
    Numeric(String),
    /// The model cannot be generated as code (a constant the scalar type cannot hold, an
    /// input without a value); `function` names the generated function where one is known.
    Generation {
        /// The generated function, when the problem is in one.
        function: Option<String>,
        /// What is wrong and what to change.
        message: String,
    },
    /// The data cannot identify the parameters (too few samples, nothing identifiable, a
    /// decomposition that does not converge).
    Identification(String),
    /// A bug in dyngen: an internal invariant does not hold. Please report it with the
    /// description.
    Internal(String),
}

impl Error {
    /// A [`Error::Generation`] not yet tied to a function.
    pub fn generation(message: impl Into<String>) -> Error {
        Error::Generation {
            function: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(d) => d.fmt(f),
            Error::Io { path, source } => write!(f, "{path}: cannot read file: {source}"),
            Error::Write { path, source } => write!(f, "{path}: cannot write file: {source}"),
            Error::Unbound(s) => write!(
                f,
                "symbol `{s}` has no value; give it one in the description's `params:`"
            ),
            Error::Settings(list) => {
                for (k, e) in list.iter().enumerate() {
                    if k > 0 {
                        f.write_str("\n")?;
                    }
                    e.fmt(f)?;
                }
                Ok(())
            }
            Error::Generation {
                function: Some(name),
                message,
            } => write!(f, "code generation of `{name}`: {message}"),
            Error::Generation {
                function: None,
                message,
            } => write!(f, "code generation: {message}"),
            Error::Internal(m) => write!(
                f,
                "internal error: {m}; this is a bug in dyngen: please report it with the \
                 description"
            ),
            Error::Request(m) | Error::Numeric(m) | Error::Identification(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } | Error::Write { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl From<Diagnostic> for Error {
    fn from(d: Diagnostic) -> Self {
        Error::Input(Box::new(d))
    }
}

/// Result type of the dyngen library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// `text`, shortened to its first and last few characters when it is long (for messages).
pub fn truncate_text(text: &str) -> String {
    const KEEP: usize = 24;
    let n = text.chars().count();
    if n <= 2 * KEEP + 8 {
        return text.to_string();
    }
    let head: String = text.chars().take(KEEP).collect();
    let tail: String = text.chars().skip(n - KEEP).collect();
    format!("{head}…{tail} ({n} characters)")
}
