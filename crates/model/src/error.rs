//! The one error type of the model crate.

use std::path::PathBuf;

use crate::unconverged::FailedState;

/// Everything that can go wrong in the model crate.
///
/// Input problems (`Config`, `Spec`, `Curve`, `Io`, `File`, `Request`, `Unsolvable`) are the
/// user's to fix and map to exit code 2 in the binaries. `Unsolvable` is a valid config
/// the model cannot solve at a state the user asked for (a tension beyond what the traced
/// path answers, a corrector that does not converge there): the user changes the range,
/// the step or the design. `NonConvergence` is the numerics' own outcome inside the
/// solver (the tracer stops on it and keeps the path); the public solve methods of
/// [`crate::Solver`] turn it into `Unsolvable` naming the state asked for, so that only a
/// bug leaves the crate as a non-input error (exit code 1).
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
    /// A quantity of a [`crate::ModelSpec`] that [`crate::Model::new`] refuses, named by
    /// what it is; [`crate::InstrumentBuilder::build`] turns it into [`ModelError::Config`]
    /// naming the config key it came from.
    #[error("{file}: {field}: {message}")]
    Spec {
        /// The config file (or `<memory>`) the spec was made from.
        file: String,
        /// The quantity at fault.
        field: SpecField,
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
    /// An input file is not a regular file, too large, or not text.
    #[error(transparent)]
    File(#[from] sidenotch_files::FileError),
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
        /// Where and with which state, in words.
        context: String,
        /// The chain's state where it stopped, when the failure is one of the chain (the
        /// path's corrector, a state that misses its residual bounds); `None` for the
        /// scalar methods (a root bracket, the fibre law), whose numbers are in `context`.
        state: Option<Box<FailedState>>,
    },
    /// A valid config the model cannot solve at a state the user asked for: the numerics
    /// failed there, or the traced path does not reach it. An input error: the user asks
    /// for another range or step, or changes the design (`hint` says what).
    #[error("{file}: {at}: {reason}; {hint}")]
    Unsolvable {
        /// The config file (or `<memory>`), at most 80 characters of it (see [`echo`]).
        file: String,
        /// The state asked for, e.g. `F_t = 12 N (load phase)`.
        at: String,
        /// What failed, with the state where it failed.
        reason: String,
        /// What to change: the option or the config key.
        hint: String,
        /// The chain's state where the numerics stopped, when known.
        state: Option<Box<FailedState>>,
    },
}

/// A quantity of a [`crate::ModelSpec`], as [`crate::Model::new`] names the one it
/// refuses. Notch indices are 0-based (notch 1, the proximal one, is `0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpecField {
    /// The tube's outer diameter (the spec holds its radius).
    OuterDiameter,
    /// The tube's inner diameter.
    InnerDiameter,
    /// The list of notches (none, or too many).
    Notches,
    /// One notch as a whole (its rest angle cannot be found).
    Notch(usize),
    /// A notch's cut depth.
    Depth(usize),
    /// A notch's beam length.
    BeamLength(usize),
    /// A notch's tooth height.
    ToothHeight(usize),
    /// A notch's insert bending stiffness.
    InsertStiffness(usize),
    /// A notch's stress-free (rest) curvature.
    RestAngle(usize),
    /// The wire friction coefficient μ.
    Mu,
    /// The wire's offset from the lumen axis.
    WireOffset,
    /// Unloading along the material's unloading branch.
    Hysteresis,
    /// The solver chosen.
    Solver,
    /// The material law.
    Material,
}

impl std::fmt::Display for SpecField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SpecField::OuterDiameter => write!(f, "outer diameter"),
            SpecField::InnerDiameter => write!(f, "inner diameter"),
            SpecField::Notches => write!(f, "notches"),
            SpecField::Notch(j) => write!(f, "notch {}", j + 1),
            SpecField::Depth(j) => write!(f, "notch {} depth", j + 1),
            SpecField::BeamLength(j) => write!(f, "notch {} beam length", j + 1),
            SpecField::ToothHeight(j) => write!(f, "notch {} tooth height", j + 1),
            SpecField::InsertStiffness(j) => write!(f, "notch {} insert stiffness", j + 1),
            SpecField::RestAngle(j) => write!(f, "notch {} rest angle", j + 1),
            SpecField::Mu => write!(f, "friction coefficient"),
            SpecField::WireOffset => write!(f, "wire offset"),
            SpecField::Hysteresis => write!(f, "hysteresis"),
            SpecField::Solver => write!(f, "solver"),
            SpecField::Material => write!(f, "material"),
        }
    }
}

/// `text` (user input: a file name, a key, a name) for a message: at most
/// [`sidenotch_files::MAX_ECHO_CHARS`] = 80 characters, both ends kept, control
/// characters escaped (see [`sidenotch_files::quoted`]).
pub fn echo(text: &str) -> String {
    sidenotch_files::quoted(text)
}

impl ModelError {
    /// True for errors caused by the user's input (exit code 2), false for internal failures.
    pub fn is_input_error(&self) -> bool {
        !matches!(self, ModelError::NonConvergence { .. })
    }

    /// True for an outcome of the numerics: a raw non-convergence inside the solver, or
    /// a valid config the model cannot solve at the state asked for ([`ModelError::Unsolvable`]).
    pub fn is_unsolved(&self) -> bool {
        matches!(
            self,
            ModelError::NonConvergence { .. } | ModelError::Unsolvable { .. }
        )
    }

    /// The chain's state where the numerics stopped, for a non-convergence or an
    /// unsolvable state that has one.
    pub fn failed_state(&self) -> Option<&FailedState> {
        match self {
            ModelError::NonConvergence { state, .. } | ModelError::Unsolvable { state, .. } => {
                state.as_deref()
            }
            _ => None,
        }
    }

    /// A non-convergence without a chain state (a scalar method; its numbers are in
    /// `context`).
    pub(crate) fn unconverged(context: impl Into<String>) -> Self {
        ModelError::NonConvergence {
            context: context.into(),
            state: None,
        }
    }

    /// A non-convergence at the chain state `state`.
    pub(crate) fn unconverged_at(context: impl Into<String>, state: FailedState) -> Self {
        ModelError::NonConvergence {
            context: context.into(),
            state: Some(Box::new(state)),
        }
    }

    /// A non-convergence at the state `at` the user asked for, as an input error of the
    /// config `file` with `hint`; every other error unchanged.
    pub(crate) fn unsolvable_at(
        self,
        file: &str,
        at: impl FnOnce() -> String,
        hint: impl FnOnce() -> String,
    ) -> Self {
        match self {
            ModelError::NonConvergence { context, state } => ModelError::Unsolvable {
                file: echo(file),
                at: at(),
                reason: format!("the solver did not converge: {context}"),
                hint: hint(),
                state,
            },
            other => other,
        }
    }

    pub(crate) fn config(file: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        ModelError::Config {
            file: echo(file),
            field: echo(&field.into()),
            message: message.into(),
        }
    }

    pub(crate) fn spec(file: &str, field: SpecField, message: impl Into<String>) -> Self {
        ModelError::Spec {
            file: echo(file),
            field,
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

/// A tension (or any number a user gave) for messages, compact at any size: the shortest
/// form that reads back to the same number, in exponent form outside 1e-4 … 1e7
/// (`2.5`, `0.1`, `1e15`, `1.25e-9`), so that a message never spells out 300 digits.
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `x` rounded down to 6 significant digits, for a bound a message tells the user to stay
/// within (`27.325988403…` → `27.3259`): the number printed never exceeds `x`.
pub fn number_below(x: f64) -> String {
    if !(x.is_finite() && x > 0.0) {
        return number(x);
    }
    let e = x.log10().floor() as i32;
    let p = 10f64.powi(e - 5);
    let trim = |m: &str| {
        if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            m.to_string()
        }
    };
    let show = |k: f64| {
        let v = k * p;
        if (1e-4..1e7).contains(&v) {
            let decimals = (5 - e).max(0) as usize;
            trim(&format!("{v:.decimals$}"))
        } else {
            let s = format!("{v:.5e}");
            let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
            format!("{}e{exponent}", trim(mantissa))
        }
    };
    // The quotient x/p is rounded: of k+1, k, k−1 the largest whose text is ≤ x.
    let k = (x / p).floor();
    [k + 1.0, k, k - 1.0]
        .into_iter()
        .map(show)
        .find(|s| s.parse::<f64>().is_ok_and(|v| v <= x))
        .unwrap_or_else(|| number(x))
}

/// Result alias of the model crate.
pub type Result<T> = std::result::Result<T, ModelError>;

#[cfg(test)]
mod tests {
    use super::{number, number_below};

    #[test]
    fn numbers_in_messages_are_compact_and_bounds_never_round_up() {
        assert_eq!(number(2.5), "2.5");
        assert_eq!(number(1e15), "1e15");
        assert_eq!(number(1.25e-9), "1.25e-9");
        assert_eq!(number(0.0), "0");
        assert!(number(1e308).len() < 12);
        assert_eq!(number_below(27.325988403294588), "27.3259");
        assert_eq!(number_below(12648.919718), "12648.9");
        assert_eq!(number_below(2.0), "2");
        assert_eq!(number_below(3.5e12), "3.5e12");
        for x in [27.325988403294588, 0.000123456789, 987654321.0, 4.2e-7, 1e4] {
            let v: f64 = number_below(x).parse().unwrap();
            assert!(v <= x && v > x * (1.0 - 1e-5), "{x} → {v}");
        }
    }
}
