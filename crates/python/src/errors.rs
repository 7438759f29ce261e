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

/// The command-line flags the library's messages name, and the Python argument that
/// states the same thing: a message read from Python names what the caller can change.
const PYTHON_NAMES: [(&str, &str); 44] = [
    ("clamp", "clamp_length_mm"),
    ("compensation", "compensation"),
    ("corner-radius", "corner_radius_mm"),
    ("cut-tolerance", "tolerance_mm"),
    ("dialect", "dialect"),
    ("each", "each"),
    ("exclude", "exclude"),
    ("finalists", "finalists"),
    ("force", "force=True"),
    ("forces", "forces"),
    ("format", "format"),
    ("greedy", "greedy"),
    ("lead-in", "lead_in_mm"),
    ("lead-out", "lead_out_mm"),
    ("leave-one-out", "leave_one_out"),
    ("like", "like"),
    ("lumen", "lumen_mm"),
    ("max-force", "max_force_n"),
    ("max-length", "max_length_mm"),
    ("max-opening", "max_opening_mm"),
    ("max-overbend", "max_overbend_deg"),
    ("max-tooth", "max_tooth_mm"),
    ("min-beam", "min_beam_mm"),
    ("min-tooth", "min_tooth_mm"),
    ("min-yield", "min_yield"),
    ("mu", "mu"),
    ("notches", "notches"),
    ("out", "out_dir"),
    ("params", "params"),
    ("predict", "predict"),
    ("refit", "refit"),
    ("samples", "samples"),
    ("set", "sets"),
    ("shared", "shared"),
    ("spark-gap", "spark_gap_mm"),
    ("strain-limit", "strain_limit"),
    ("stroke", "stroke_mm"),
    ("target", "target_deg"),
    ("tolerance", "tolerance_mm"),
    ("tube", "tube"),
    ("unload", "unload=True"),
    ("vary", "vary"),
    ("wire", "wire_diameter_mm"),
    ("yield-samples", "yield_samples"),
];

/// Phrases about command-line flags that read differently as Python arguments.
const PYTHON_PHRASES: [(&str, &str); 3] = [
    ("(or --out another folder)", "(or another out_dir)"),
    ("an empty --out folder", "an empty out_dir"),
    ("use --force to", "pass force=True to"),
];

/// `message` with every command-line flag of [`PYTHON_NAMES`] (`--params`, `--forces`,
/// `--spark-gap`, …) named as the Python argument (`params`, `forces`, `spark_gap_mm`);
/// other text, and flags Python has no argument for, unchanged.
pub fn python_names(message: &str) -> String {
    let mut text = message.to_string();
    for (cli, py) in PYTHON_PHRASES {
        text = text.replace(cli, py);
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(k) = rest.find("--") {
        out.push_str(&rest[..k]);
        let after = &rest[k + 2..];
        let len = after
            .find(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'))
            .unwrap_or(after.len());
        match PYTHON_NAMES.iter().find(|(cli, _)| *cli == &after[..len]) {
            Some((_, py)) => out.push_str(py),
            None => out.push_str(&rest[k..k + 2 + len]),
        }
        rest = &after[len..];
    }
    out.push_str(rest);
    out
}

/// `e` as the Python exception of its kind, with the failed state attached when there is
/// one; the message names Python arguments where the command-line tool's names flags.
pub fn to_py(e: sidenotch::Error) -> PyErr {
    let message = python_names(&e.to_string());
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
