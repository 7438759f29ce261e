//! Trial steps of the tracer: on arclength from the tangent and the turn over the last
//! step, or onto a closure the tangent predicts inside the step.

use crate::error::Result;

use super::locate::distance;
use super::system::{Constraint, Continuation};
use super::trace::CORNER_STEP;

/// Largest distance of the corrected point from the predicted one, per unit step.
const MAX_CORRECTION: f64 = 0.2;

/// The corrector of a trial step gives up as soon as an iterate lies farther than this
/// many times [`MAX_CORRECTION`] · h from the prediction (an iterate that far out rarely
/// comes back within the reach; where it would have, the step is halved instead).
const REACH_ABORT: f64 = 1.5;

/// The outcome of one trial step.
pub(super) struct Trial {
    /// The corrector's outcome.
    pub corrected: Result<()>,
    /// Corrected, near the prediction, and with a tangent there.
    pub ok: bool,
    /// Angle between the start and end tangents \[rad\] (∞ when not `ok`).
    pub turn: f64,
    /// Arclength of the step along the start tangent.
    pub h: f64,
}

impl Continuation<'_, '_> {
    /// The first open notch that the tangent `t` at `y` brings to its closure angle
    /// within arclength `h`, and that arclength (to first order).
    pub(super) fn closure_ahead(
        &self,
        y: &[f64],
        t: &[f64],
        theta_max: &[f64],
        h: f64,
    ) -> Option<(usize, f64)> {
        self.open
            .iter()
            .filter(|&&j| t[1 + j] > 0.0)
            .map(|&j| (j, (theta_max[j] - y[1 + j]) / t[1 + j]))
            .filter(|&(_, sigma)| sigma > CORNER_STEP && sigma < h)
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// A trial step that ends where notch j reaches θ_max (predicted at arclength
    /// `sigma`): the predictor of [`Continuation::trial_step`] with θ_j set to θ_max,
    /// corrected with θ_j fixed (notch j still open), held to the same reach and
    /// contraction; its arclength is the corrected point's along `t`.
    pub(super) fn closure_step(
        &mut self,
        y: &[f64],
        t: &[f64],
        prev: Option<(&[f64], f64)>,
        (j, sigma): (usize, f64),
        out: (&mut [f64], &mut [f64], &mut [f64]),
    ) -> Trial {
        let (y_new, y_pred, t_new) = out;
        let value = self.chain.model.notches[j].theta_max;
        predict(y, t, prev, sigma, y_new);
        y_new[1 + j] = value;
        y_pred.copy_from_slice(y_new);
        let reach = Some((&y_pred[..], REACH_ABORT * MAX_CORRECTION * sigma));
        let corrected = self.correct_within(y_new, Constraint::Theta { j, value }, reach);
        let contracted = match corrected {
            Ok(Some(c)) => c.updates[1] <= self.settings.max_contraction * c.updates[0],
            _ => false,
        };
        let corrected = corrected.map(|_| ());
        let h: f64 = t
            .iter()
            .zip(y_new.iter().zip(y))
            .map(|(ti, (a, b))| ti * (a - b))
            .sum();
        let ok = corrected.is_ok()
            && contracted
            && distance(y_new, y_pred) <= MAX_CORRECTION * sigma
            && h > CORNER_STEP
            && self.tangent_here(t, t_new, y_new).is_ok();
        Trial {
            corrected,
            ok,
            turn: if ok { turn(t, t_new) } else { f64::INFINITY },
            h,
        }
    }

    /// One trial step of arclength `h` from `y` (tangent `t`): a second-order predictor
    /// from the turn of the tangent over the last step (`prev`: its start tangent and
    /// length), the corrector on the arc, the tangent at the corrected point. Into `out`:
    /// the corrected point, the predicted point, the new tangent.
    pub(super) fn trial_step(
        &mut self,
        y: &[f64],
        t: &[f64],
        prev: Option<(&[f64], f64)>,
        h: f64,
        out: (&mut [f64], &mut [f64], &mut [f64]),
    ) -> Trial {
        let (y_new, y_pred, t_new) = out;
        predict(y, t, prev, h, y_new);
        y_pred.copy_from_slice(y_new);
        // A correction that leaves the step's reach is thrown away: stop it there.
        let reach = (h > CORNER_STEP).then_some((&y_pred[..], REACH_ABORT * MAX_CORRECTION * h));
        // (A correction stopped there lies beyond 0.3 h: not `near` below.)
        let corrected = self.correct_within(y_new, Constraint::Arc { t, y0: y, sigma: h }, reach);
        // It must contract fast (a correction stopped or failed is not `ok` anyway).
        let contracted = match corrected {
            Ok(Some(c)) => c.updates[1] <= self.settings.max_contraction * c.updates[0],
            _ => true,
        };
        let corrected = corrected.map(|_| ());
        // The corrector must stay close to the prediction: a long way means the path
        // bends within the step more than its end tangents show.
        let near =
            h <= CORNER_STEP || (distance(y_new, y_pred) <= MAX_CORRECTION * h && contracted);
        let ok = corrected.is_ok() && near && self.tangent_here(t, t_new, y_new).is_ok();
        Trial {
            corrected,
            ok,
            turn: if ok { turn(t, t_new) } else { f64::INFINITY },
            h,
        }
    }
}

/// The predictor at arclength `sigma` from `y`: along the tangent `t`, bent by the turn of
/// the tangent over the last step (`prev`: its start tangent and length), into `out`.
fn predict(y: &[f64], t: &[f64], prev: Option<(&[f64], f64)>, sigma: f64, out: &mut [f64]) {
    for i in 0..y.len() {
        let bend = prev.map_or(0.0, |(t_prev, hp)| {
            0.5 * sigma * sigma * (t[i] - t_prev[i]) / hp
        });
        out[i] = y[i] + sigma * t[i] + bend;
    }
}

/// Angle between two unit tangents \[rad\].
fn turn(a: &[f64], b: &[f64]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(p, q)| p * q).sum();
    dot.clamp(-1.0, 1.0).acos()
}
