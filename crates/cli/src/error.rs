//! Exit codes and the one-line error message of the binaries.

use std::fmt;

/// A mistake in the user's input that is not a library error (arguments, output paths).
#[derive(Debug)]
pub struct InputError(pub String);

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// Build an input error (exit code 2).
pub fn input(message: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(InputError(message.into()))
}

/// 2 for the user's input, 1 for everything else.
pub fn exit_code(err: &anyhow::Error) -> i32 {
    for cause in err.chain() {
        if cause.downcast_ref::<InputError>().is_some() {
            return 2;
        }
        if let Some(f) = cause.downcast_ref::<crate::files::FigureError>() {
            return if f.input { 2 } else { 1 };
        }
        if let Some(m) = cause.downcast_ref::<sidenotch_files::FileError>() {
            return if m.is_input_error() { 2 } else { 1 };
        }
        if let Some(m) = cause.downcast_ref::<sidenotch_model::ModelError>() {
            return if m.is_input_error() { 2 } else { 1 };
        }
        if let Some(m) = cause.downcast_ref::<sidenotch_measure::MeasureError>() {
            return if m.is_input_error() { 2 } else { 1 };
        }
        if let Some(m) = cause.downcast_ref::<sidenotch_optimizer::DesignError>() {
            return if m.is_input_error() { 2 } else { 1 };
        }
        if let Some(m) = cause.downcast_ref::<sidenotch_export::ExportError>() {
            return if m.is_input_error() { 2 } else { 1 };
        }
        if let Some(m) = cause.downcast_ref::<sidenotch::Error>() {
            return if m.is_input_error() { 2 } else { 1 };
        }
    }
    1
}

/// Run `f`, print an error once as `<prog>: cause` on one line, return the exit code.
/// A panic (a bug) is reported the same way, without a backtrace, with exit code 1.
pub fn main_with_exit_code(prog: &'static str, f: fn() -> anyhow::Result<()>) -> i32 {
    std::panic::set_hook(Box::new(move |info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "{prog}: internal error: {}{at} (please report this)",
            one_line(&msg)
        );
    }));
    match std::panic::catch_unwind(f) {
        Ok(Ok(())) => 0,
        Ok(Err(e)) => {
            eprintln!("{prog}: {}", one_line(&format!("{e:#}")));
            exit_code(&e)
        }
        Err(_) => 1,
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::ModelError;

    #[test]
    fn a_workflow_error_keeps_the_exit_code_of_its_cause() {
        let input = sidenotch::Error::Model(ModelError::Config {
            file: "w.toml".into(),
            field: "effects.friction.mu".into(),
            message: "-1 must be ≥ 0".into(),
        });
        assert_eq!(exit_code(&anyhow::Error::new(input)), 2);
        let bug = sidenotch::Error::Model(ModelError::NonConvergence {
            context: "corrector".into(),
            state: None,
        });
        assert_eq!(exit_code(&anyhow::Error::new(bug)), 1);
    }
}
