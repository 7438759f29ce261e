//! The one error type of the export crate.

/// What can go wrong turning an instrument into cut files, or reading one back.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// A cut setting or a dimension of the instrument that cannot be cut as asked
    /// (field or option, the rule that was broken, with the values).
    #[error("{field}: {message}")]
    Input {
        /// The option or config field, as the user wrote it (e.g. `--wire`, `notches[3].beam_length_mm`).
        field: String,
        /// The rule that was broken, with the values.
        message: String,
    },
    /// A G-code program that the reader cannot execute (line number, cause).
    #[error("G-code line {line}: {message}")]
    Program {
        /// 1-based line of the program.
        line: usize,
        /// What is wrong there.
        message: String,
    },
    /// A DXF file that cannot be read or written.
    #[error("DXF: {0}")]
    Dxf(String),
    /// A program written by this crate that fails its own inspection (a bug).
    #[error("inspection of the written program failed: {0}")]
    Inspection(String),
}

impl ExportError {
    /// True for requests the user must change (exit code 2).
    pub fn is_input_error(&self) -> bool {
        matches!(
            self,
            ExportError::Input { .. } | ExportError::Program { .. }
        )
    }

    pub(crate) fn input(field: impl Into<String>, message: impl Into<String>) -> Self {
        ExportError::Input {
            field: field.into(),
            message: message.into(),
        }
    }

    pub(crate) fn program(line: usize, message: impl Into<String>) -> Self {
        ExportError::Program {
            line,
            message: message.into(),
        }
    }
}

/// Result of the export crate.
pub type Result<T> = std::result::Result<T, ExportError>;
