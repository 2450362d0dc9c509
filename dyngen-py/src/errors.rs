//! The library's errors as Python exceptions, with the library's messages.

use dyngen::Error;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

pyo3::create_exception!(
    _dyngen,
    DescriptionError,
    pyo3::exceptions::PyValueError,
    "A robot description that cannot be read, or a setting that does not fit it: the message \
     gives file:line:col and a hint (a `ValueError`)."
);

/// `e` as the Python exception a user should catch: [`DescriptionError`] for a description
/// that cannot be read, `FileNotFoundError`/`OSError` for a file, `ValueError` for a request,
/// a setting, a symbol without a value, a value out of range or data that cannot identify the
/// model, `RuntimeError` for the rest (code generation, a bug).
pub(crate) fn py_err(e: Error) -> PyErr {
    match e {
        Error::Input(_) => DescriptionError::new_err(e.to_string()),
        Error::Io { ref source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        Error::Io { .. } | Error::Write { .. } => PyOSError::new_err(e.to_string()),
        Error::Unbound(s) => PyValueError::new_err(format!(
            "symbol `{s}` has no value; give it one in the description's `params:` or with \
             `dyngen.Model(..., params={{\"{s}\": VALUE}})`"
        )),
        Error::Settings(_) | Error::Request(_) | Error::Numeric(_) | Error::Identification(_) => {
            PyValueError::new_err(e.to_string())
        }
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}
