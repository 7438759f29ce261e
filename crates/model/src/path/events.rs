//! Events inside a traced step, which of them comes first, and locating them: a notch
//! reaching θ_max (or its contact moment reaching zero) and a fold of the tension.

use crate::error::{ModelError, Result};
use crate::roots::{Bracket, brent};

use super::PointKind;
use super::locate::hermite_stationary;
use super::system::{Constraint, Continuation};
use super::trace::{CORNER_STEP, Here, Step};

/// Two events closer than this fraction of the step are the same point.
pub(super) const COINCIDENT: f64 = 1e-7;

/// What the events inside one trial step call for.
pub(super) enum Events {
    /// The first event along the step and its arclength, or none; `true` when the event is
    /// a contact whose incoming tangent is already in the step's tangent buffer, with the
    /// chain evaluated there.
    Found(Option<(f64, PointKind)>, bool),
    /// A contact moment rises and falls inside the step: a shorter step.
    Shorter,
    /// An event the step brackets but cannot locate: a shorter step, or the error when
    /// the step cannot shrink.
    Unlocated(ModelError),
}

impl Continuation<'_, '_> {
    /// Locate a contact event of notch j on the step: directly by Newton on
    /// `R = 0, θ_j = θ_max` from the linear estimate, by Brent's method on σ if that fails.
    /// Returns σ and the event state in `out`.
    pub(super) fn locate_contact(
        &mut self,
        st: Step<'_>,
        j: usize,
        ea: f64,
        eb: f64,
        out: &mut [f64],
    ) -> Result<f64> {
        let dim = self.n + 1;
        let (ya, ta, h) = (st.ya, st.ta, st.h);
        let theta_max = self.chain.model.notches[j].theta_max;
        let w = ea / (ea - eb);
        super::locate::hermite(ya, ta, st.yb, st.tb, h, w, out);
        self.pin_closed(out);
        let guess = out.to_vec();
        if self.snap(j, out).is_ok() {
            let sigma: f64 = (0..dim).map(|i| ta[i] * (out[i] - ya[i])).sum();
            let dist = (0..dim)
                .map(|i| (out[i] - guess[i]).powi(2))
                .sum::<f64>()
                .sqrt();
            if sigma >= -1e-9 * h && sigma <= h * (1.0 + 1e-9) && dist <= h {
                return Ok(sigma.clamp(0.0, h));
            }
        }
        // Fallback: bracketed root of the event function along the step, then snap.
        let closing = self.closed >> j & 1 == 0;
        let mut yy = vec![0.0; dim];
        let sigma = brent(
            |sig| {
                self.point_at(st, sig, &mut yy)?;
                Ok::<f64, ModelError>(if closing {
                    yy[1 + j] - theta_max
                } else {
                    self.contact(j)
                })
            },
            Bracket::new(0.0, ea, h, eb),
            1e-13 * h,
            100,
        )?;
        self.point_at(st, sigma, out)?;
        self.snap(j, out)?;
        Ok(sigma)
    }

    /// Put notch j exactly at θ_max with its beam in equilibrium (R = 0 with j open).
    fn snap(&mut self, j: usize, y: &mut [f64]) -> Result<()> {
        let saved = self.closed;
        self.set_closed(saved & !(1u64 << j));
        y[1 + j] = self.chain.model.notches[j].theta_max;
        let value = y[1 + j];
        let r = self.correct(y, Constraint::Theta { j, value });
        self.set_closed(saved);
        r.map(|_| ())
    }

    /// Fold: root of dF_t/ds along the step, from the step's ends `(F_t, dF_t/ds)`. The
    /// state in `out`.
    ///
    /// The first trial is the extremum of the cubic Hermite of F_t(σ) through the ends'
    /// tensions and rates; then the secant through the last two trials on the rate, kept
    /// inside the bracket (regula falsi with the Illinois modification where it would
    /// leave it), until the next trial would move by at most 1e-6 of the step (the tension is then
    /// within ~1e-12·|F''|·h² of the true extremum, far below the force resolution).
    pub(super) fn locate_fold(
        &mut self,
        st: Step<'_>,
        (f_a, ra): (f64, f64),
        (f_b, rb): (f64, f64),
        out: &mut [f64],
    ) -> Result<f64> {
        let dim = self.n + 1;
        let h = st.h;
        let mut tt = vec![0.0; dim];
        // Regula falsi with the Illinois modification on the rate dF_t/ds(σ); every trial
        // point starts from the last one moved along its tangent (warm start), and the
        // state at the returned σ is the last one corrected.
        let (mut a, mut fa, mut b, mut fb) = (0.0, ra, h, rb);
        let mut last: Option<(f64, Vec<f64>, Vec<f64>)> = None;
        let mut side = 0i8;
        let mut trial: Option<(f64, f64)> = None;
        let ftol = 1e-12 * ra.abs().max(rb.abs());
        let mut sigma = fold_first_trial((f_a, ra), (f_b, rb), h);
        for _ in 0..60 {
            match &last {
                None => super::locate::hermite(st.ya, st.ta, st.yb, st.tb, h, sigma / h, out),
                Some((s0, y0, t0)) => {
                    let along: f64 = st.ta.iter().zip(t0.iter()).map(|(p, q)| p * q).sum();
                    let step = if along.abs() > 1e-3 {
                        (sigma - s0) / along
                    } else {
                        0.0
                    };
                    for i in 0..dim {
                        out[i] = y0[i] + step * t0[i];
                    }
                }
            }
            self.correct_on_step(st, sigma, out)?;
            self.tangent_here(st.ta, &mut tt, st.ya)?;
            // A trial whose tangent has turned from the step's start by more than the step
            // may turn in all: the path bends inside the step more than its ends show, and
            // the orientation there is not to be trusted. A shorter step (not across a
            // corner, which turns whatever its length).
            let along: f64 = st.ta.iter().zip(&tt).map(|(p, q)| p * q).sum();
            if along < self.settings.max_turn_rad.cos() && h > CORNER_STEP {
                return Err(self.fail("the path turns inside the step more than at its ends", out));
            }
            let r = self.tension_rate(&tt);
            if r.abs() <= ftol {
                return Ok(sigma);
            }
            let here = sigma;
            if (r > 0.0) == (fa > 0.0) {
                a = sigma;
                fa = r;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                b = sigma;
                fb = r;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
            // The secant through the last two trials where it stays inside the bracket
            // (it converges faster than the bracket's far end allows), else the bracket's.
            let secant = trial.and_then(|(sp, rp): (f64, f64)| {
                let next = here - r * (here - sp) / (r - rp);
                (next > a.min(b) && next < a.max(b)).then_some(next)
            });
            trial = Some((here, r));
            sigma = secant.unwrap_or((a * fb - b * fa) / (fb - fa));
            if !(sigma > a.min(b) && sigma < a.max(b)) {
                sigma = 0.5 * (a + b);
            }
            // The next trial would move by at most 1e-6 of the step: this point is the fold.
            if (sigma - here).abs() <= 1e-6 * h {
                return Ok(here);
            }
            match &mut last {
                Some((s0, y0, t0)) => {
                    *s0 = here;
                    y0.copy_from_slice(out);
                    t0.copy_from_slice(&tt);
                }
                None => last = Some((here, out.to_vec(), tt.clone())),
            }
        }
        Err(self.fail("fold not located along the step", st.ya))
    }

    /// The events inside one accepted step, from its start `here` to its end `next`
    /// (where the chain is evaluated): notches that close, notches that reopen, a fold of
    /// the tension; the first of them along the step (a contact event before a fold at the
    /// same point), its point in `y_best`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn step_events(
        &mut self,
        step: Step<'_>,
        here: &Here,
        next: &Here,
        rate_a: f64,
        theta_max: &[f64],
        y_ev: &mut [f64],
        (y_best, t_best): (&mut Vec<f64>, &mut [f64]),
    ) -> Events {
        let n = self.n;
        let h = step.h;
        let (y, y_new, t_new) = (step.ya, step.yb, step.tb);
        let step_min = self.settings.step_min;
        // Contact moments at the step's end and their rates along the path there.
        let lam_new: Vec<(usize, f64, f64)> = (0..n)
            .filter(|j| self.closed >> j & 1 == 1)
            .map(|j| (j, self.contact(j), self.contact_rate(j, t_new)))
            .collect();
        // Candidate events on this step: the first along it (a contact before a fold within
        // `COINCIDENT` of the step).
        let mut best: Option<(f64, PointKind)> = None;
        let mut best_is_contact = false;
        let mut offer = |best: &mut Option<(f64, PointKind)>,
                         sigma: f64,
                         kind: PointKind,
                         contact: bool,
                         y_cand: &[f64],
                         y_best: &mut Vec<f64>| {
            let better = match *best {
                None => true,
                Some((b, _)) => {
                    if contact && !best_is_contact {
                        sigma < b + COINCIDENT * h
                    } else if !contact && best_is_contact {
                        sigma < b - COINCIDENT * h
                    } else {
                        sigma < b
                    }
                }
            };
            if better {
                *best = Some((sigma, kind));
                best_is_contact = contact;
                y_best.copy_from_slice(y_cand);
            }
        };
        let mut event_error: Option<crate::error::ModelError> = None;
        for &j in &self.open.clone() {
            let ea = y[1 + j] - theta_max[j];
            let eb = y_new[1 + j] - theta_max[j];
            if ea < 0.0 && eb > 0.0 {
                match self.locate_contact(step, j, ea, eb, y_ev) {
                    Ok(sig) => offer(&mut best, sig, PointKind::Closure(j), true, y_ev, y_best),
                    Err(e) => {
                        event_error = Some(e);
                        break;
                    }
                }
            }
        }
        // A contact moment that starts at zero rising (a notch that has just closed)
        // and ends the step negative has risen and fallen inside it: the reopening is
        // interior, and its bracket [0, h] would return the start. A shorter step.
        if lam_new
            .iter()
            .any(|&(j, lb, _)| here.lam[j] <= here.noise && here.lam_rate[j] > 0.0 && lb < 0.0)
            && h > 4.0 * step_min
        {
            return Events::Shorter;
        }
        // A contact moment above zero at both ends of the step that falls at its start
        // and rises at its end has a minimum inside: where the cubic through the ends'
        // values and rates dips below the noise, the notch reopened and closed again
        // inside the step, which neither end shows. A shorter step.
        let floor = -here.noise.max(next.noise);
        if h > 4.0 * step_min
            && lam_new.iter().any(|&(j, lb, rate_b)| {
                let (la, rate_a) = (here.lam[j], here.lam_rate[j]);
                la >= 0.0 && lb >= 0.0 && rate_a < 0.0 && rate_b > 0.0 && {
                    let scale_b = super::locate::end_slope_scale(step.ta, step.tb);
                    cubic_minimum(la, rate_a * h, lb, rate_b * h * scale_b) < floor
                }
            })
        {
            return Events::Shorter;
        }
        if !lam_new.is_empty() {
            for &(j, lb, rate_b) in &lam_new {
                let la = here.lam[j];
                // A notch reopens when its contact moment falls through zero; a value
                // within the corrector's noise of zero that is still rising is not one.
                // A clearly negative end is a reopening even from a start within the
                // noise; a start above the noise needs the moment to be falling.
                if event_error.is_none()
                    && la >= 0.0
                    && lb < 0.0
                    && (lb < -next.noise || (la > here.noise && rate_b < 0.0))
                {
                    match self.locate_contact(step, j, la, lb, y_ev) {
                        Ok(sig) => offer(&mut best, sig, PointKind::Reopen(j), true, y_ev, y_best),
                        Err(e) => {
                            event_error = Some(e);
                            break;
                        }
                    }
                }
            }
        }
        let mut fold_in_step = rate_a * next.rate < 0.0;
        let mut tangent_ready = false;
        // Where the fold of a step that brackets one is first looked for.
        let fold_guess = || fold_first_trial((here.f_t, rate_a), (next.f_t, next.rate), h);
        if let (None, Some((sigma_c, _))) = (&event_error, best)
            && (!fold_in_step || fold_guess() > sigma_c)
        {
            // The first contact's incoming tangent (the event's, if it stays first): where
            // the tension's rate has the sign of the step's start there, a fold the step
            // brackets lies beyond the contact, on a branch the path leaves at it, and
            // is not located. (Where the fold is expected before the contact, it is
            // located first, as the event to take.)
            if let Err(e) = self.tangent(y_best, step.ta, t_best) {
                return Events::Unlocated(e);
            }
            tangent_ready = true;
            let (f_c, rate_c) = (self.ev.tension(), self.tension_rate(t_best));
            if rate_a * rate_c < 0.0 {
                // A fold before the contact that the step's ends do not show: a shorter
                // step separates them.
                if !fold_in_step && h > 4.0 * step_min && sigma_c > 0.0 {
                    return Events::Shorter;
                }
            } else {
                // Two folds before the contact: a shorter step.
                if (f_c - here.f_t) * rate_a < 0.0 && h > 4.0 * step_min && sigma_c > 0.0 {
                    return Events::Shorter;
                }
                fold_in_step = false;
            }
        }
        if fold_in_step {
            let kind = if rate_a > 0.0 {
                PointKind::FoldMax
            } else {
                PointKind::FoldMin
            };
            if event_error.is_none() {
                match self.locate_fold(step, (here.f_t, rate_a), (next.f_t, next.rate), y_ev) {
                    Ok(sig) => {
                        tangent_ready = false;
                        offer(&mut best, sig, kind, false, y_ev, y_best);
                    }
                    Err(e) => event_error = Some(e),
                }
            }
        }
        match event_error {
            Some(e) => Events::Unlocated(e),
            None => Events::Found(best, tangent_ready),
        }
    }
}

/// The fold locator's first trial on a step of length `h` whose ends have tensions and
/// rates `(f, dF_t/ds)` of opposite rates: the extremum of their cubic Hermite, else
/// where the rate's line crosses zero.
fn fold_first_trial((f_a, ra): (f64, f64), (f_b, rb): (f64, f64), h: f64) -> f64 {
    h * hermite_extremum(f_a, h * ra, f_b, h * rb).unwrap_or(ra / (ra - rb))
}

/// The extremum inside (0, 1) of the cubic Hermite polynomial with end values `a`, `b`
/// and end slopes (per unit of the interval) `da`, `db` of opposite signs (None where
/// there is none inside): the derivative changes sign between the ends, so exactly one of
/// its roots lies inside ([`hermite_stationary`]).
fn hermite_extremum(a: f64, da: f64, b: f64, db: f64) -> Option<f64> {
    hermite_stationary(a, da, b, db)
        .into_iter()
        .flatten()
        .next()
}

/// Smallest value on [0, 1] of the cubic Hermite polynomial with end values `a`, `b` and
/// end slopes (per unit of the interval) `da`, `db`, sampled at 33 points.
fn cubic_minimum(a: f64, da: f64, b: f64, db: f64) -> f64 {
    (0..=32)
        .map(|k| super::locate::hermite_cubic(a, da, b, db, k as f64 / 32.0))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::locate::{
        hermite_cubic as cubic, hermite_slope, hermite_slope_at, tension_inverse,
    };

    #[test]
    fn the_hermite_extremum_is_where_the_cubic_turns() {
        // w − w²: symmetric, its maximum at one half.
        assert!((hermite_extremum(0.0, 1.0, 0.0, -1.0).unwrap() - 0.5).abs() < 1e-15);
        for &(a, da, b, db) in &[
            (0.0, 1.0, 0.2, -0.5),
            (1.0, 0.3, 1.05, -2.0),
            (0.0, -0.4, -0.1, 0.9),
            (0.0, 1e-3, 0.0005, -1e-3),
            // A quadratic (A = 0): the extremum at 2/3.
            (0.0, 1.0, 0.25, -0.5),
        ] {
            let w = hermite_extremum(a, da, b, db)
                .unwrap_or_else(|| panic!("no extremum for {a} {da} {b} {db}"));
            assert!(w > 0.0 && w < 1.0, "{w}");
            let e = 1e-6;
            let slope = (cubic(a, da, b, db, w + e) - cubic(a, da, b, db, w - e)) / (2.0 * e);
            assert!(
                slope.abs() <= 1e-8 * (da.abs() + db.abs()),
                "{a} {da} {b} {db}: slope {slope:e} at {w}"
            );
        }
        assert!((hermite_extremum(0.0, 1.0, 0.25, -0.5).unwrap() - 2.0 / 3.0).abs() < 1e-15);
        // Slopes of one sign: no extremum inside.
        assert_eq!(hermite_extremum(0.0, 1.0, 1.0, 1.0), None);
    }

    #[test]
    fn the_cubic_s_slope_is_one_polynomial_in_both_forms_and_its_derivative() {
        for &(a, da, b, db) in &[
            (0.0, 1.0, 0.2, -0.5),
            (2.0, -0.1, 1.0, -3.0),
            (0.1, 0.05, 0.3, 0.6),
        ] {
            let [qa, qb, qc] = hermite_slope(a, da, b, db);
            for k in 0..=8 {
                let w = k as f64 / 8.0;
                let at = hermite_slope_at(a, da, b, db, w);
                assert!((at - ((qa * w + qb) * w + qc)).abs() <= 1e-14, "{w}");
                let e = 1e-6;
                let fd = (cubic(a, da, b, db, w + e) - cubic(a, da, b, db, w - e)) / (2.0 * e);
                assert!((at - fd).abs() <= 1e-8, "{w}: {at} vs {fd}");
            }
        }
    }

    #[test]
    fn the_tension_inverse_meets_the_target_on_the_cubic() {
        for &(a, da, b, db) in &[
            (0.0, 1.0, 1.0, 1.0),
            (0.1, 0.05, 0.3, 0.6),
            (2.0, -0.1, 1.0, -3.0),
            (0.0, 3.0, 1.0, 0.0),
        ] {
            for k in 0..=10 {
                let target = a + (b - a) * k as f64 / 10.0;
                let w = tension_inverse((a, da), (b, db), target);
                assert!((0.0..=1.0).contains(&w), "{w}");
                let got = cubic(a, da, b, db, w);
                assert!(
                    (got - target).abs() <= 1e-12 * (a.abs() + b.abs()),
                    "{a} {da} {b} {db}: F({w}) = {got} for {target}"
                );
            }
        }
        // Slopes of no use: the linear inverse interpolation.
        assert_eq!(tension_inverse((0.0, f64::NAN), (2.0, 1.0), 0.5), 0.25);
    }
}
