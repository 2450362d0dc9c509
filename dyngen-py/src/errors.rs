//! The library's errors as Python exceptions, with the library's messages.

use dyngen::Error;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

pyo3::create_exception!(
    _dyngen,
    DescriptionError,
    pyo3::exceptions::PyException,
    "A robot description that cannot be read: the message gives file:line:col and a hint."
);

/// `e` as the Python exception a user should catch: [`DescriptionError`] for a description
/// that cannot be read, `FileNotFoundError`/`OSError` for a file, `ValueError` for a request,
/// a setting, a symbol without a value or a value out of range, `RuntimeError` for the rest.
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
        Error::Settings(_) | Error::Request(_) | Error::Numeric(_) => {
            PyValueError::new_err(e.to_string())
        }
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}
