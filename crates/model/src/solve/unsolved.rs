//! What the solver says when it cannot answer a state the user asked for: the input
//! error [`ModelError::Unsolvable`] naming the config, the state and what to change.

use crate::error::{ModelError, echo, number, number_below};
use crate::friction::Phase;
use crate::model::Model;
use crate::path::Path;

/// The last resort of every hint: the parts of a config that change the design.
macro_rules! change_the_design {
    () => {
        "change the design ([material], [[notches]] or [effects] of the config)"
    };
}

/// What to change when a tension asked for cannot be solved.
const HINT_FORCES: &str = concat!(
    "ask for other tensions (a smaller range or another step: --forces), or ",
    change_the_design!()
);

/// What to change when the path cannot even start from rest.
pub(super) const HINT_REST: &str = concat!(
    "the solver finds no equilibrium path from zero tension: ",
    change_the_design!()
);

/// A non-convergence at the state `at` the user asked for, as the input error
/// [`ModelError::Unsolvable`] of the model's config (other errors unchanged); where an
/// external load failed meanwhile (a hook that raised), that load's config error instead.
pub(crate) fn unsolved<'a>(
    model: &'a Model,
    at: impl FnOnce() -> String + 'a,
) -> impl FnOnce(ModelError) -> ModelError + 'a {
    move |e| match model.spec.loads.take_failure(&model.spec.source) {
        Some(failure) => failure,
        None => e.unsolvable_at(&model.spec.source, at, || HINT_FORCES.to_string()),
    }
}

/// `F_t = 2.5 N (load phase)`: a state asked for, in messages.
pub(crate) fn at_force(force: f64, phase: Phase) -> String {
    format!("F_t = {} N ({} phase)", number(force), phase.as_str())
}

/// The sequential algorithm has no solution at `force` (F_t(F_app1) jumps over it).
pub(super) fn no_sequential_solution(model: &Model, force: f64, phase: Phase) -> ModelError {
    ModelError::Unsolvable {
        file: echo(&model.spec.source),
        at: at_force(force, phase),
        reason: "the sequential algorithm has no solution (F_t(F_app1) jumps over this tension)".into(),
        hint: "use the quasi-static path, which has a solution at every tension ([model] solver = \"path\", the default), or ask for other tensions (--forces)".into(),
        state: None,
    }
}

/// A tension beyond the traced part of the path: the path stopped (tracer failure, the
/// tension ceiling, the tip tension turning negative) before `force` was reached.
pub(crate) fn too_high(model: &Model, path: &Path, force: f64) -> ModelError {
    if let Some(failure) = model.spec.loads.take_failure(&model.spec.source) {
        return failure;
    }
    let top = number_below(path.max_tension());
    let why = match (path.stopped(), path.ended()) {
        (Some(why), _) => format!(
            "beyond the traced equilibrium path, which stops at {top} N: {}",
            why.trim_start_matches("solver did not converge: ")
        ),
        (None, Some(end)) => format!(
            "beyond the traced equilibrium path, which stops at {top} N before every notch is closed: {end}"
        ),
        (None, None) => format!(
            "beyond the traced equilibrium path, which stops at {top} N before every notch is closed"
        ),
    };
    ModelError::Unsolvable {
        file: echo(&model.spec.source),
        at: format!("F_t = {} N", number(force)),
        reason: why,
        hint: format!(
            "ask for tensions up to {top} N (--forces), or {}",
            change_the_design!()
        ),
        state: path.stopped_state().cloned().map(Box::new),
    }
}
