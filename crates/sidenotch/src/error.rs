//! The one error type of the workflows.

/// What can go wrong in a workflow: the error of the crate where it happened.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The model (an instrument, a config, a state the solver cannot answer).
    #[error(transparent)]
    Model(#[from] sidenotch_model::ModelError),
    /// Measurements and what they say (a table, a fit, a diagnosis, a calibration).
    #[error(transparent)]
    Measure(#[from] sidenotch_measure::MeasureError),
    /// The design search (a problem out of range, no feasible design).
    #[error(transparent)]
    Design(#[from] sidenotch_optimizer::DesignError),
    /// The cut files (a profile the wire cannot cut, a machine dialect).
    #[error(transparent)]
    Export(#[from] sidenotch_export::ExportError),
    /// An argument of a workflow that cannot be used, e.g. `--params: x.y is given twice`.
    #[error("{field}: {message}")]
    Request {
        /// The argument, as the caller names it.
        field: String,
        /// Why it cannot be used.
        message: String,
    },
    /// A file that cannot be read or written.
    #[error(transparent)]
    File(#[from] sidenotch_files::FileError),
    /// A table could not be laid out.
    #[error("{table}: {cause}")]
    Table {
        /// The table, e.g. `evaluations.csv`.
        table: &'static str,
        /// What failed.
        cause: String,
    },
}

impl Error {
    /// True for errors caused by the user's input (exit code 2 of the binaries).
    pub fn is_input_error(&self) -> bool {
        match self {
            Error::Model(e) => e.is_input_error(),
            Error::Measure(e) => e.is_input_error(),
            Error::Request { .. } => true,
            Error::File(e) => e.is_input_error(),
            Error::Design(e) => e.is_input_error(),
            Error::Export(e) => e.is_input_error(),
            Error::Table { .. } => false,
        }
    }

    pub(crate) fn request(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Request {
            field: field.into(),
            message: message.into(),
        }
    }

    pub(crate) fn table(table: &'static str, cause: impl std::fmt::Display) -> Self {
        Error::Table {
            table,
            cause: cause.to_string(),
        }
    }
}

/// The workflows' result.
pub type Result<T> = std::result::Result<T, Error>;
