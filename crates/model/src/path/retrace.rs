//! A traced path that turns back onto itself. Without external loads the only
//! equilibrium of the loading law at zero tension is rest, so a loading path that comes back to
//! `F_app1 < 0` has retraced its own branch: the tracer jumped between two close branches
//! (seen where a notch closes on a falling tension and reopens at once). Such a path is
//! traced once more with short steps ([`Continuation::trace`](super::Continuation::trace)).

use crate::error::Result;
use crate::unconverged::Stop;

use super::Path;

/// Largest step (scaled arclength) of the second trace of a path that turned back.
pub(super) const RETRACE_STEP_MAX: f64 = 0.02;

/// The path came back to a negative tension at the tip after leaving rest, where only
/// rest holds at zero tension (`bent_at_zero`: a bent state may hold there, under an
/// external load or an unloading law, and then nothing is proven).
pub(super) fn turned_back(path: &Path, bent_at_zero: bool) -> bool {
    !bent_at_zero
        && path.stopped.is_none()
        && path.points.len() > 2
        && path.points.last().is_some_and(|p| p.f_app1 < 0.0)
}

/// The path to keep after `first` turned back: the retry when it traced without turning
/// back (a failure on its way included: its path up to there is exact), else `first` cut
/// at its largest tension (the turn back lies beyond it: the part traced back, whose
/// crossings and folds are false, is dropped) and marked stopped, so that no tension
/// beyond that record is answered. `evaluations`: both traces'.
pub(super) fn after_retry(
    mut first: Path,
    retry: Result<Path>,
    bent_at_zero: bool,
    evaluations: usize,
) -> Path {
    match retry {
        Ok(mut short) if !turned_back(&short, bent_at_zero) => {
            short.counts.traced_twice = true;
            short
        }
        _ => {
            first.counts.traced_twice = true;
            first.cut_at_record();
            first.stopped = Some(Stop {
                message: format!(
                    "the tracer turned back onto the path it had traced (F_app1 < 0 without external loads), with steps of at most {RETRACE_STEP_MAX} too"
                ),
                state: None,
            });
            first.evaluations = evaluations;
            first
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ModelError;
    use crate::path::{PointData, PointKind};

    /// A one-notch path through the tip tensions `f_app1` \[N\] (rest first).
    fn path(f_app1: &[f64]) -> Path {
        let mut p = Path::with_capacity(1, f_app1.len());
        for (k, &f) in f_app1.iter().enumerate() {
            p.points.push(PointData {
                f_app1: f,
                f_t: f,
                kind: if k == 0 {
                    PointKind::Rest
                } else {
                    PointKind::Step
                },
                closed: 0,
            });
            p.thetas.push(f);
        }
        p.finish();
        p
    }

    #[test]
    fn only_a_path_that_left_rest_and_came_back_below_zero_without_loads_turned_back() {
        assert!(turned_back(&path(&[0.0, 0.2, 0.1, -0.01]), false));
        // External loads can hold a bent state at zero tension.
        assert!(!turned_back(&path(&[0.0, 0.2, 0.1, -0.01]), true));
        // Ends at a positive tension (the ceiling, full closure).
        assert!(!turned_back(&path(&[0.0, 0.2, 0.3]), false));
        // The first step already below zero never left rest.
        assert!(!turned_back(&path(&[0.0, -0.01]), false));
        // A path stopped on a failure is not judged by its last point.
        let mut stopped = path(&[0.0, 0.2, -0.01]);
        stopped.stopped = Some(Stop {
            message: "corrector".into(),
            state: None,
        });
        assert!(!turned_back(&stopped, false));
    }

    #[test]
    fn the_retry_is_kept_only_when_it_does_not_turn_back_too() {
        let first = || path(&[0.0, 0.2, 0.1, -0.01]);
        let kept = after_retry(first(), Ok(path(&[0.0, 0.1, 0.2, 0.3, 0.4])), false, 900);
        assert_eq!(kept.len(), 5);
        assert!(kept.stopped.is_none() && kept.counts().traced_twice);
        for retry in [
            Ok(path(&[0.0, 0.1, 0.2, 0.1, -0.02])),
            Err(ModelError::unconverged(
                "corrector did not converge at rest",
            )),
        ] {
            let kept = after_retry(first(), retry, false, 900);
            // The first trace up to its largest tension, marked; the way back dropped.
            assert_eq!(kept.len(), 2, "the first trace up to its record");
            assert!(kept.ended().is_none() && !kept.is_complete());
            assert!((0..kept.len()).all(|k| kept.f_app1(k) >= 0.0));
            let why = kept.stopped().expect("marked stopped");
            assert!(why.contains("turned back"), "{why}");
            assert_eq!(kept.evaluations(), 900);
            assert!(kept.counts().traced_twice);
            // Nothing above its record is answered: the record is the largest tension.
            assert_eq!(kept.max_tension(), 0.2);
        }
    }
}
