//! The one error type of the measurements crate.

/// What can go wrong reading measurements, comparing, fitting or diagnosing.
#[derive(Debug, thiserror::Error)]
pub enum MeasureError {
    /// A measurement file is malformed (file, line, column).
    #[error("{}: line {line}{}: {message}", crate::quote::file_name(file), column.as_ref().map(|c| format!(", column {c}")).unwrap_or_default())]
    Data {
        /// The file.
        file: String,
        /// 1-based line (0: the whole file).
        line: u64,
        /// The column concerned.
        column: Option<String>,
        /// The problem.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {cause}", crate::quote::file_name(path))]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        cause: std::io::Error,
    },
    /// A request that cannot be carried out as asked (unknown parameter, empty data, …).
    #[error("{}: {message}", crate::quote::file_name(what))]
    Request {
        /// What was asked.
        what: String,
        /// Why it cannot be done.
        message: String,
    },
    /// An input file is not a regular file, too large, or not text.
    #[error(transparent)]
    File(#[from] sidenotch_files::FileError),
    /// The model refused or failed.
    #[error(transparent)]
    Model(#[from] sidenotch_model::ModelError),
    /// An optimiser failed.
    #[error("fit: {0}")]
    Fit(String),
}

impl MeasureError {
    /// True for mistakes in the user's input (exit code 2).
    pub fn is_input_error(&self) -> bool {
        match self {
            MeasureError::Data { .. } | MeasureError::Io { .. } | MeasureError::Request { .. } => {
                true
            }
            MeasureError::Model(m) => m.is_input_error(),
            MeasureError::File(f) => f.is_input_error(),
            MeasureError::Fit(_) => false,
        }
    }

    pub(crate) fn request(what: impl Into<String>, message: impl Into<String>) -> Self {
        MeasureError::Request {
            what: what.into(),
            message: message.into(),
        }
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, MeasureError>;
