//! The one error type of the model crate.

use std::path::PathBuf;

/// Everything that can go wrong in the model crate.
///
/// Input problems (`Config`, `Curve`, `Io`, `Request`) are the user's to fix and map to
/// exit code 2 in the binaries; `NonConvergence` and `NoSolution` are outcomes of the
/// numerics and carry the state that caused them.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A field of an instrument config is missing, malformed or out of range.
    #[error("{file}: {field}: {message}")]
    Config {
        /// The config file (or `<memory>`).
        file: String,
        /// Dotted path of the field, e.g. `notches[2].depth_mm`.
        field: String,
        /// What rule was broken, with the value and the allowed range.
        message: String,
    },
    /// A stress–strain curve file is malformed.
    #[error("{file}: line {line}{}: {message}", column.as_ref().map(|c| format!(", column {c}")).unwrap_or_default())]
    Curve {
        /// The CSV file.
        file: String,
        /// 1-based line number (0 when the whole file is concerned).
        line: u64,
        /// Column name, when one is concerned.
        column: Option<String>,
        /// The problem.
        message: String,
    },
    /// A file could not be read.
    #[error("{}: {cause}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        cause: std::io::Error,
    },
    /// A request to the solver is out of its domain (e.g. a negative force).
    #[error("{what}: {message}")]
    Request {
        /// The argument.
        what: String,
        /// The rule that was broken.
        message: String,
    },
    /// A numerical method did not converge; the message names the state.
    #[error("solver did not converge: {context}")]
    NonConvergence {
        /// Where and with which state.
        context: String,
    },
}

impl ModelError {
    /// True for errors caused by the user's input (exit code 2), false for internal failures.
    pub fn is_input_error(&self) -> bool {
        !matches!(self, ModelError::NonConvergence { .. })
    }

    pub(crate) fn config(file: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        ModelError::Config {
            file: file.to_string(),
            field: field.into(),
            message: message.into(),
        }
    }

    pub(crate) fn request(what: impl Into<String>, message: impl Into<String>) -> Self {
        ModelError::Request {
            what: what.into(),
            message: message.into(),
        }
    }
}

/// A length, angle or force for messages: at most 6 decimals, trailing zeros trimmed.
pub(crate) fn short(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Result alias of the model crate.
pub type Result<T> = std::result::Result<T, ModelError>;
