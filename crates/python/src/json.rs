//! Library records as Python values: serialized as the command-line tools' JSON, read by
//! Python's `json` (the same fields, the same numbers).

use pyo3::prelude::*;
use serde::Serialize;

use crate::errors::SolveError;

/// `value` as Python dicts, lists, floats, strings.
pub fn to_python<'py>(py: Python<'py>, value: &impl Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| SolveError::new_err(format!("a record could not be serialized: {e}")))?;
    loads(py, &text)
}

/// JSON text as Python values.
pub fn loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}
