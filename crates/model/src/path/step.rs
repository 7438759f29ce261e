//! Trial steps of the tracer: on arclength from the tangent and the turn over the last
//! step, or onto a closure the tangent predicts inside the step.

use crate::error::Result;

use super::events::COINCIDENT;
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

/// How far the chord from `y` to `y_new` lies off the arc between the step's end tangents
/// `t`, `t_new`: the chord's angles to each, summed, minus the angle between them \[rad\]
/// (≥ 0; 0 for a plane arc whose chord lies between its end tangents). On the design
/// candidates' steps at 0.45 rad it stayed below 0.017 for 99.9 % of them and below 0.07
/// for all (a log of `pathcount`'s steps, kept only for that count); two
/// steps that converged onto another branch showed 0.09 and 0.21
/// (`PathSettings::max_chord_excess_rad`).
pub(super) fn chord_excess(y: &[f64], y_new: &[f64], t: &[f64], t_new: &[f64]) -> f64 {
    // The chord's length and its dot products with the two tangents, in one pass.
    let (mut length2, mut along_t, mut along_new) = (0.0, 0.0, 0.0);
    for i in 0..y.len() {
        let c = y_new[i] - y[i];
        length2 += c * c;
        along_t += c * t[i];
        along_new += c * t_new[i];
    }
    let length = f64::sqrt(length2);
    if !(length > 0.0) {
        return 0.0;
    }
    let angle = |dot: f64| (dot / length).clamp(-1.0, 1.0).acos();
    angle(along_t) + angle(along_new) - turn(t, t_new)
}

/// The cubic Hermite of the tension along a step of arclength `h`, from its ends'
/// tensions and rates `(F_t, dF_t/ds)`, has a maximum and a minimum inside the step: a
/// fold pair (a snap-through) that the ends' rates, of one sign, do not show.
pub(super) fn fold_pair_inside((fa, ra): (f64, f64), (fb, rb): (f64, f64), h: f64) -> bool {
    // A stationary point within `COINCIDENT` of an end is that end (after a fold the
    // start's rate is ±f64::MIN_POSITIVE, and the derivative vanishes there).
    let strictly = |w: Option<f64>| w.is_some_and(|w| w > COINCIDENT && w < 1.0 - COINCIDENT);
    let [first, second] = super::locate::hermite_stationary(fa, ra * h, fb, rb * h);
    strictly(first) && strictly(second)
}

/// Angle between two unit tangents \[rad\].
fn turn(a: &[f64], b: &[f64]) -> f64 {
    let dot: f64 = a.iter().zip(b).map(|(p, q)| p * q).sum();
    dot.clamp(-1.0, 1.0).acos()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chord between the end tangents of a plane arc has no excess; one off that arc
    /// (the end tangent of another branch) has, by the angle it lies off.
    #[test]
    fn the_chord_of_a_plane_arc_lies_between_its_end_tangents() {
        let (a, b) = (0.3f64, -0.2f64);
        let (t, t_new) = ([a.cos(), a.sin(), 0.0], [b.cos(), b.sin(), 0.0]);
        let y = [0.0, 0.0, 0.0];
        // The chord of the circular arc from direction a to b bisects them.
        let m = 0.5 * (a + b);
        let y_new = [2.0 * m.cos(), 2.0 * m.sin(), 0.0];
        assert!(chord_excess(&y, &y_new, &t, &t_new).abs() < 1e-12);
        // A chord along the start tangent with an end tangent turned out of its plane.
        let c = 0.25f64;
        let out = [c.cos(), 0.0, c.sin()];
        let along = [1.0, 0.0, 0.0];
        let e = chord_excess(&y, &along, &along, &out);
        assert!(e.abs() < 1e-12, "the chord is the start tangent: {e}");
        let tilted = [a.cos(), a.sin(), 0.0];
        let e = chord_excess(&y, &along, &tilted, &out);
        assert!(
            (e - (a + c - turn(&tilted, &out))).abs() < 1e-12 && e > 0.1,
            "{e}"
        );
    }

    /// The tension's cubic shows a fold pair where it rises, falls and rises again inside
    /// the step, not where it only rises or has one fold.
    #[test]
    fn a_fold_pair_is_a_maximum_and_a_minimum_of_the_cubic_inside_the_step() {
        // F(w) = w³ − 1.5 w² + 0.56 w: F' = 3 w² − 3 w + 0.56 vanishes at w ≈ 0.25 and 0.75,
        // and F rises at both ends.
        let f = |w: f64| w * w * w - 1.5 * w * w + 0.56 * w;
        let df = |w: f64| 3.0 * w * w - 3.0 * w + 0.56;
        let h = 0.5;
        assert!(fold_pair_inside(
            (f(0.0), df(0.0) / h),
            (f(1.0), df(1.0) / h),
            h
        ));
        // Monotone: F = w.
        assert!(!fold_pair_inside((0.0, 1.0 / h), (1.0, 1.0 / h), h));
        // One fold (a maximum): rates of opposite signs.
        assert!(!fold_pair_inside((0.0, 1.0 / h), (0.2, -1.0 / h), h));
        // After a fold the start's rate is f64::MIN_POSITIVE: F = w³ − 0.75 w² is
        // stationary at the start itself and at w = 0.5, one fold inside, not a pair.
        assert!(!fold_pair_inside(
            (0.0, f64::MIN_POSITIVE),
            (0.25, 1.5 / h),
            h
        ));
        // Extrema outside the step: F' roots at w = −0.5 and 1.5.
        let g = |w: f64| w * w * w - 1.5 * w * w - 2.25 * w;
        let dg = |w: f64| 3.0 * w * w - 3.0 * w - 2.25;
        assert!(!fold_pair_inside(
            (g(0.0), dg(0.0) / h),
            (g(1.0), dg(1.0) / h),
            h
        ));
    }
}
