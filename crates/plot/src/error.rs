//! The error of the crate: a figure that could not be drawn or written.

use std::path::{Path, PathBuf};

/// What can go wrong while drawing or writing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The drawing backend failed (message from plotters).
    #[error("plot {path}: {message}")]
    Draw {
        /// The file being written.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

impl PlotError {
    /// True when the operating system refused a write (a full disk, permissions): the
    /// user's to fix (exit code 2); any other drawing failure is a bug (exit code 1).
    pub fn is_input_error(&self) -> bool {
        let PlotError::Draw { message, .. } = self;
        message.contains("os error") || message.starts_with("cannot write")
    }

    /// The cause without the file (the caller names the file the user knows).
    pub fn cause(&self) -> &str {
        let PlotError::Draw { message, .. } = self;
        message
    }
}

/// The backend's error in one line (its `Display`, not a `Debug` dump), for `path`.
pub(crate) fn draw_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::Draw {
        path: path.to_path_buf(),
        message: e
            .to_string()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn os_refusals_are_the_users_to_fix() {
        let e = draw_err(Path::new("a.png"))("No space left on device (os error 28)\n");
        assert!(e.is_input_error());
        assert_eq!(e.cause(), "No space left on device (os error 28)");
        let e = draw_err(Path::new("a.png"))("font glyph missing");
        assert!(!e.is_input_error());
    }
}
