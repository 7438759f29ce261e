//! A traced path that turns back onto itself. Without external loads the only
//! equilibrium of the loading law at zero tension is rest, so a loading path that comes back to
//! `F_app1 < 0` has retraced its own branch: the tracer jumped between two close branches
//! (seen where a notch closes on a falling tension and reopens at once). Such a path is
//! traced once more with short steps ([`Continuation::trace`](super::Continuation::trace)).
//!
//! So is a path that goes round a loop: it meets a contact event again (the same notch
//! closing or reopening, the same notches closed after it) at the state where it met it
//! before. The equilibria of one set of closed notches form curves, and a curve from rest
//! that comes back to one of its own points in the same direction has jumped onto its own
//! branch somewhere past that point; traced on, it would go round until `max_steps`.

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

/// Largest difference between two passages of one contact event that are the same state:
/// of the angles relative to `1 + |θ|∞` \[rad\], of the tension at the tip relative to
/// it. Far above the located events' scatter (their correctors stop at 10⁻⁸ of the
/// moments at most), far below any two states a path passes in the same direction.
const SAME_STATE_REL: f64 = 1e-6;

/// The earlier point of `contacts` (the path's contact events so far) whose event the
/// one at point `last` repeats: the same kind, the same closed set after it, the same
/// state (tension at the tip and angles) to [`SAME_STATE_REL`].
pub(super) fn met_before(path: &Path, contacts: &[usize], last: usize) -> Option<usize> {
    let (p, theta) = (&path.points[last], path.theta(last));
    let tol = SAME_STATE_REL * (1.0 + theta.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    contacts.iter().copied().find(|&k| {
        let q = &path.points[k];
        q.kind == p.kind
            && q.closed == p.closed
            && (q.f_app1 - p.f_app1).abs() <= SAME_STATE_REL * p.f_app1.abs()
            && path
                .theta(k)
                .iter()
                .zip(theta)
                .all(|(a, b)| (a - b).abs() <= tol)
    })
}

/// The path to keep after `first` turned back or went round a loop: the retry when it
/// traced without either (a failure on its way included: its path up to there is exact).
/// Else `first`, marked stopped so that no tension beyond what is kept is answered, and
/// cut: after a turn back at its largest tension (the turn back lies beyond it: the part
/// traced back, whose crossings and folds are false, is dropped); after a loop at the
/// first passage of the event it met again (the jump lies beyond it). `evaluations`: both
/// traces'.
pub(super) fn after_retry(
    mut first: Path,
    retry: Result<Path>,
    bent_at_zero: bool,
    evaluations: usize,
) -> Path {
    match retry {
        Ok(mut short) if !turned_back(&short, bent_at_zero) && short.looped.is_none() => {
            short.counts.traced_twice = true;
            short
        }
        _ => {
            first.counts.traced_twice = true;
            let message = match first.looped {
                Some(k) => {
                    first.cut_after(k);
                    format!(
                        "the tracer went round a loop (it met the {:?} at F_t = {} N again), with steps of at most {RETRACE_STEP_MAX} too",
                        first.points[k].kind,
                        crate::error::number(first.points[k].f_t)
                    )
                }
                None => {
                    first.cut_at_record();
                    format!(
                        "the tracer turned back onto the path it had traced (F_app1 < 0 without external loads), with steps of at most {RETRACE_STEP_MAX} too"
                    )
                }
            };
            first.stopped = Some(Stop {
                message,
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

    /// A path whose points 1 and 3 are a notch closing at the same state.
    fn looping() -> Path {
        let mut p = path(&[0.0, 0.2, 0.25, 0.2, 0.1]);
        p.points[1].kind = PointKind::Closure(0);
        p.points[3].kind = PointKind::Closure(0);
        p.thetas[3] = p.thetas[1] * (1.0 + 1e-8);
        p
    }

    #[test]
    fn a_contact_event_met_again_at_the_same_state_is_a_loop() {
        let p = looping();
        assert_eq!(met_before(&p, &[1], 3), Some(1));
        // Another kind, another closed set, or another state: not the same passage.
        let mut reopen = looping();
        reopen.points[1].kind = PointKind::Reopen(0);
        assert_eq!(met_before(&reopen, &[1], 3), None);
        let mut closed = looping();
        closed.points[3].closed = 1;
        assert_eq!(met_before(&closed, &[1], 3), None);
        let mut moved = looping();
        moved.thetas[3] = 0.2 + 1e-5;
        assert_eq!(met_before(&moved, &[1], 3), None);
    }

    #[test]
    fn a_path_that_loops_on_its_retry_too_is_cut_at_the_first_passage() {
        let mut first = looping();
        first.looped = Some(1);
        let mut retry = looping();
        retry.looped = Some(1);
        let kept = after_retry(first, Ok(retry), false, 700);
        assert_eq!(kept.len(), 2, "rest and the first passage of the closure");
        let why = kept.stopped().expect("marked stopped");
        assert!(why.contains("loop") && why.contains("0.2 N"), "{why}");
        assert!(kept.counts().traced_twice && kept.evaluations() == 700);
        // A retry without the loop is kept.
        let mut first = looping();
        first.looped = Some(1);
        let kept = after_retry(first, Ok(path(&[0.0, 0.1, 0.2, 0.3])), false, 700);
        assert_eq!(kept.len(), 4);
        assert!(kept.stopped().is_none());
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
