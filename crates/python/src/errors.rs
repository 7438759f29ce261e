//! The library's errors as Python exceptions: `InputError` for what the command-line
//! tools exit 2 on (a bad config, table or argument), `SolveError` for what they exit 1 on
//! (a state the solver cannot find), both `SidenotchError`; the message is the same one
//! line. A solver failure carries the chain's state as the exception's `state` (a dict).

use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::{PyErr, create_exception};

create_exception!(
    sidenotch,
    SidenotchError,
    PyException,
    "An error of sidenotch."
);
create_exception!(
    sidenotch,
    InputError,
    SidenotchError,
    "Bad input: a config, a table or an argument that cannot be used (exit code 2 of the command-line tools)."
);
create_exception!(
    sidenotch,
    SolveError,
    SidenotchError,
    "The model has no answer: a state the solver cannot find (exit code 1 of the command-line tools)."
);

/// `e` as the Python exception of its kind, with the failed state attached when there is one.
pub fn to_py(e: sidenotch::Error) -> PyErr {
    let message = e.to_string();
    let state = match &e {
        sidenotch::Error::Model(m) => m.failed_state().cloned(),
        sidenotch::Error::Measure(sidenotch::measure::MeasureError::Model(m)) => {
            m.failed_state().cloned()
        }
        _ => None,
    };
    let err = if e.is_input_error() {
        InputError::new_err(message)
    } else {
        SolveError::new_err(message)
    };
    if let Some(state) = state {
        Python::attach(|py| {
            if let Ok(text) = serde_json::to_string(&state)
                && let Ok(json) = py.import("json")
                && let Ok(dict) = json.call_method1("loads", (text,))
            {
                let _ = err.value(py).setattr("state", dict);
            }
        });
    }
    err
}

/// Any library error as the Python exception of its kind.
pub fn py_err(e: impl Into<sidenotch::Error>) -> PyErr {
    to_py(e.into())
}

/// A bad argument of a Python call: `InputError("field: message")`.
pub fn input(field: &str, message: impl std::fmt::Display) -> PyErr {
    InputError::new_err(format!("{field}: {message}"))
}
