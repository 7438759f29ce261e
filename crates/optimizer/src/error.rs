//! The one error type of the design crate.

/// What can go wrong stating or solving a design problem.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// An input of the problem is out of its range (field, value, rule).
    #[error("{field}: {message}")]
    Input {
        /// The option or field, as the user wrote it (e.g. `--lumen`).
        field: String,
        /// The rule that was broken, with the value.
        message: String,
    },
    /// No design meets a constraint: which one and by how much (best design found).
    #[error("infeasible: {constraint}: {message}")]
    Infeasible {
        /// The constraint's name (as in `summary.json`).
        constraint: String,
        /// What the closest design reaches, against the limit.
        message: String,
    },
    /// The model refused a config (e.g. a base config with a bad field).
    #[error(transparent)]
    Model(#[from] sidenotch_model::ModelError),
    /// A subproblem solver failed in a way the search cannot recover from.
    #[error("design search: {0}")]
    Search(String),
}

impl DesignError {
    /// True for requests the user must change (exit code 2): bad inputs and infeasible
    /// problems.
    pub fn is_input_error(&self) -> bool {
        match self {
            DesignError::Input { .. } | DesignError::Infeasible { .. } => true,
            DesignError::Model(m) => m.is_input_error(),
            DesignError::Search(_) => false,
        }
    }

    pub(crate) fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        DesignError::Input {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Result of the design crate.
pub type Result<T> = std::result::Result<T, DesignError>;
