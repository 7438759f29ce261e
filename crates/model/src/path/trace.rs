//! Tracing the path: predictor–corrector steps on arclength with step control, contact
//! events (a notch closes or reopens) and folds located inside the steps.

use crate::error::{ModelError, Result};

use super::events::fold_first_trial;
use super::retrace::{RETRACE_STEP_MAX, after_retry, turned_back};
use super::system::{Constraint, Continuation};
use super::{Path, PointData, PointKind, SegData};
use crate::unconverged::Stop;

/// Steps at or below this (scaled arclength) cross a corner of the path whatever its
/// turn: a kink of a beam law (a strain crossing ε_bu, a wrap angle leaving zero).
pub(super) const CORNER_STEP: f64 = 1e-6;

/// Largest distance of the corrected point from the predicted one, per unit step.
const MAX_CORRECTION: f64 = 0.2;

/// The corrector of a trial step gives up as soon as an iterate lies farther than this
/// many times [`MAX_CORRECTION`] · h from the prediction (an iterate that far out rarely
/// comes back within the reach; where it would have, the step is halved instead).
const REACH_ABORT: f64 = 1.5;

/// Contact moments below this are numerical noise at an event point, absolute floor
/// \[N·mm\]; the noise is ten times the corrector's (scaled) moment tolerance where that
/// is larger (see [`Continuation::contact_noise`]).
const CONTACT_NOISE_NMM: f64 = 1e-10;

/// Contact noise in units of the corrector's moment tolerance at the point.
const CONTACT_NOISE_PER_TOL: f64 = 10.0;

/// A tension counts as a new record (for the angle ceiling) when it exceeds every earlier
/// one by this fraction.
const RECORD_MARGIN: f64 = 1e-6;

/// Two events closer than this fraction of the step are the same point.
const COINCIDENT: f64 = 1e-7;

/// The outcome of one trial step.
struct Trial {
    /// The corrector's outcome.
    corrected: Result<()>,
    /// Corrected, near the prediction, and with a tangent there.
    ok: bool,
    /// Angle between the start and end tangents \[rad\] (∞ when not `ok`).
    turn: f64,
}

/// What the events inside one trial step call for.
enum Events {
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

/// One trial step: from `ya` (tangent `ta`) to `yb` (tangent `tb`) at arclength `h`.
#[derive(Clone, Copy)]
pub(super) struct Step<'a> {
    pub ya: &'a [f64],
    pub ta: &'a [f64],
    pub yb: &'a [f64],
    pub tb: &'a [f64],
    pub h: f64,
}

/// What the tracer knows at a point (from the evaluation there).
struct Here {
    /// Tension \[N\].
    f_t: f64,
    /// dF_t/ds along the outgoing tangent.
    rate: f64,
    /// Contact moment λ_j of every notch (0 for open ones) \[N·mm\].
    lam: Vec<f64>,
    /// dλ_j/ds along the outgoing tangent (0 for open notches).
    lam_rate: Vec<f64>,
    /// Contact moments within this of zero are zero here \[N·mm\].
    noise: f64,
}

impl Continuation<'_, '_> {
    /// What the tracer knows at the loaded point, along the tangent `t`, into `out` (its
    /// vectors reused: the tracer does this at every step).
    fn here_into(&self, t: &[f64], out: &mut Here) {
        out.f_t = self.ev.tension();
        out.rate = self.tension_rate(t);
        out.lam.clear();
        out.lam_rate.clear();
        for j in 0..self.n {
            let closed = self.closed >> j & 1 == 1;
            out.lam.push(if closed { self.contact(j) } else { 0.0 });
            out.lam_rate
                .push(if closed { self.contact_rate(j, t) } else { 0.0 });
        }
        out.noise = self.contact_noise();
    }

    /// Contact moments within this of zero are zero to the corrector at the loaded point
    /// \[N·mm\]: ten times its moment tolerance there (which scales with the moments
    /// present), at least [`CONTACT_NOISE_NMM`].
    fn contact_noise(&self) -> f64 {
        CONTACT_NOISE_NMM.max(CONTACT_NOISE_PER_TOL * self.moment_tol())
    }

    /// The tension above which the trace stops with notches still open \[N\]:
    /// `min(force_ceiling_n, max(FORCE_CEILING_FLOOR_N, force_ceiling_rel · F_ref))`.
    pub(super) fn force_ceiling(&self) -> f64 {
        let scaled =
            super::FORCE_CEILING_FLOOR_N.max(self.settings.force_ceiling_rel * self.f_scale);
        self.settings.force_ceiling_n.min(scaled)
    }

    /// Trace the path from rest to full closure (or to the force ceiling). If the tracer
    /// fails on the way (a corrector that does not converge at some state), the path up
    /// to there is kept with the reason ([`Path::stopped`]): every tension below the
    /// furthest one reached is still answered exactly, and a query beyond it reports the
    /// failure. A failure before the first step is an error.
    ///
    /// A loading path that turns back onto itself (back to `F_app1 < 0` without external
    /// loads) is traced once more with steps of at most [`RETRACE_STEP_MAX`]; if that one turns back
    /// too, the first is kept and marked [stopped](Path::stopped) (`path/retrace.rs`).
    pub fn trace(&mut self) -> Result<Path> {
        let first = self.trace_once()?;
        // A bent state may hold at zero tension under an external load, or under an
        // unloading law (one read from a table may be negative near rest).
        let bent_at_zero =
            !self.chain.model.spec.loads.is_empty() || self.chain.phase != crate::Phase::Load;
        if !turned_back(&first, bent_at_zero) {
            return Ok(first);
        }
        let saved = self.settings;
        self.settings.step_max = saved.step_max.min(RETRACE_STEP_MAX);
        self.settings.step_initial = saved.step_initial.min(RETRACE_STEP_MAX);
        let retry = self.trace_once();
        self.settings = saved;
        Ok(after_retry(first, retry, bent_at_zero, self.ev.evaluations))
    }

    fn trace_once(&mut self) -> Result<Path> {
        let mut path = Path::with_capacity(self.n, 128);
        match self.trace_into(&mut path) {
            Ok(()) => Ok(path),
            Err(e @ ModelError::NonConvergence { .. }) if path.len() >= 2 => {
                path.stopped = Some(Stop {
                    message: e.to_string(),
                    state: e.failed_state().cloned().map(Box::new),
                });
                path.evaluations = self.ev.evaluations;
                path.finish();
                Ok(path)
            }
            Err(e) => Err(e),
        }
    }

    fn trace_into(&mut self, path: &mut Path) -> Result<()> {
        let n = self.n;
        let dim = n + 1;
        let s = self.settings;
        let chain = self.chain;
        let theta_max: Vec<f64> = chain.model.notches.iter().map(|nm| nm.theta_max).collect();
        self.set_closed(0);
        let mut y = vec![0.0; dim];
        for j in 0..n {
            y[1 + j] = chain.model.notches[j].theta_rest;
        }
        if !chain.model.spec.loads.is_empty() {
            self.rest_under_loads(&mut y)?;
        }
        let mut e0 = vec![0.0; dim];
        e0[0] = 1.0;
        let mut t = vec![0.0; dim];
        self.tangent(&y, &e0, &mut t)?;
        let mut here = Here {
            f_t: 0.0,
            rate: 0.0,
            lam: Vec::with_capacity(n),
            lam_rate: Vec::with_capacity(n),
            noise: 0.0,
        };
        self.here_into(&t, &mut here);
        let mut next = Here {
            lam: Vec::with_capacity(n),
            lam_rate: Vec::with_capacity(n),
            ..here
        };
        self.push_point(path, &y, here.f_t, PointKind::Rest);
        let mut h = s.step_initial;
        let mut y_new = vec![0.0; dim];
        let mut y_pred = vec![0.0; dim];
        let mut t_new = vec![0.0; dim];
        let mut y_ev = vec![0.0; dim];
        let mut t_ev = vec![0.0; dim];
        let mut y_best = vec![0.0; dim];
        let mut after_fold: Option<f64> = None;
        let mut t_prev = vec![0.0; dim];
        let mut h_prev: Option<f64> = None;
        let mut zero_events = 0usize;
        // Largest tension of the points before `record_upto` (for the angle ceiling).
        let (mut record, mut record_upto) = (f64::NEG_INFINITY, 0usize);
        // Invariant at the top of the loop: when `fresh`, the chain is evaluated at y.
        let mut fresh = true;
        loop {
            if path.steps >= s.max_steps {
                return Err(self.fail(
                    &format!("no full closure after {} continuation steps", s.max_steps),
                    &y,
                ));
            }
            if !fresh {
                self.load(&y);
                fresh = true;
            }
            // All closed and every contact moment growing with the force: done.
            if self.open.is_empty() && (0..n).all(|j| self.ev.lever[j] > 0.0) {
                path.complete = true;
                break;
            }
            // Events at the current point itself (coincident with the previous event).
            if let Some(kind) = self.immediate_event(&y, &t, &theta_max) {
                zero_events += 1;
                if zero_events > 4 * n + 4 {
                    return Err(self.fail("notches chatter between open and closed", &y));
                }
                let last = path.points.len() - 1;
                if path.points[last].kind == PointKind::Step {
                    path.points[last].kind = kind;
                }
                self.switch(kind, &y, &mut t)?;
                path.points[last].closed = self.closed;
                self.here_into(&t, &mut here);
                h_prev = None;
                continue;
            }
            path.steps += 1;
            let evals_before = self.ev.evaluations;
            let trial = self.trial_step(
                &y,
                &t,
                h_prev.map(|hp| (&t_prev[..], hp)),
                h,
                (&mut y_new, &mut y_pred, &mut t_new),
            );
            let (corrected, ok, turn) = (trial.corrected, trial.ok, trial.turn);
            let e_trial = self.ev.evaluations - evals_before;
            let corner = ok && h <= CORNER_STEP;
            fresh = false;
            if !ok || (turn > s.max_turn_rad && !corner) {
                path.counts.reject(self.ev.evaluations - evals_before);
                h *= 0.5;
                if h < s.step_min {
                    return Err(match corrected {
                        Err(e) => e,
                        Ok(_) => self.fail("step size underflow", &y),
                    });
                }
                continue;
            }
            // The chain is evaluated at y_new: tension, its rate, contact moments there.
            self.here_into(&t_new, &mut next);
            let rate_a = match after_fold {
                Some(sign) => sign * f64::MIN_POSITIVE,
                None => here.rate,
            };
            if rate_a * next.rate > 0.0
                && (next.f_t - here.f_t) * rate_a < 0.0
                && h > 4.0 * s.step_min
            {
                // Two folds inside one step: refine.
                path.counts.reject(self.ev.evaluations - evals_before);
                h *= 0.5;
                continue;
            }
            let step = Step {
                ya: &y,
                ta: &t,
                yb: &y_new,
                tb: &t_new,
                h,
            };
            let (best, tangent_ready) = match self.step_events(
                step,
                &here,
                &next,
                rate_a,
                &theta_max,
                &mut y_ev,
                (&mut y_best, &mut t_ev),
            ) {
                Events::Found(best, ready) => (best, ready),
                Events::Shorter => {
                    path.counts.reject(self.ev.evaluations - evals_before);
                    h *= 0.5;
                    continue;
                }
                // An event the step brackets but cannot locate: a shorter step.
                Events::Unlocated(e) => {
                    path.counts.reject(self.ev.evaluations - evals_before);
                    h *= 0.5;
                    if h < s.step_min {
                        return Err(e);
                    }
                    continue;
                }
            };
            after_fold = None;
            zero_events = 0;
            match best {
                None => {
                    path.counts.accept(e_trial);
                    // The chain is still evaluated at y_new, the new current point.
                    fresh = true;
                    self.push_segment(path, h, (&t, here.rate), (&t_new, next.rate));
                    self.push_point(path, &y_new, next.f_t, PointKind::Step);
                    std::mem::swap(&mut y, &mut y_new);
                    t_prev.copy_from_slice(&t);
                    h_prev = Some(h);
                    std::mem::swap(&mut t, &mut t_new);
                    std::mem::swap(&mut here, &mut next);
                    if turn < 0.5 * s.max_turn_rad {
                        h = (1.5 * h).min(s.step_max);
                    }
                }
                Some((_, kind)) => {
                    // Incoming tangent at the event, in the current system (a contact's
                    // was found with it).
                    if !tangent_ready {
                        self.tangent(&y_best, &t, &mut t_ev)?;
                    }
                    // A closed notch whose contact moment is negative at the event has
                    // reopened before it, inside the step, though the step's end (past
                    // the event) shows no reopening: a shorter step finds it first.
                    let noise = self.contact_noise();
                    if (0..self.n).any(|j| self.closed >> j & 1 == 1 && self.contact(j) < -noise)
                        && h > 4.0 * s.step_min
                    {
                        path.counts.reject(self.ev.evaluations - evals_before);
                        h *= 0.5;
                        continue;
                    }
                    path.counts.accept(e_trial);
                    h_prev = None;
                    let h_ev: f64 = (0..dim).map(|i| t[i] * (y_best[i] - y[i])).sum();
                    let f_t = self.ev.tension();
                    // The chain is evaluated at the event by its tangent.
                    let rate_ev = self.tension_rate(&t_ev);
                    self.push_segment(path, h_ev.max(0.0), (&t, here.rate), (&t_ev, rate_ev));
                    self.push_point(path, &y_best, f_t, kind);
                    y.copy_from_slice(&y_best);
                    match kind {
                        PointKind::Closure(_) | PointKind::Reopen(_) => {
                            self.switch(kind, &y, &mut t_ev)?;
                            let last = path.points.len() - 1;
                            path.points[last].closed = self.closed;
                        }
                        _ => {
                            after_fold = Some(if kind == PointKind::FoldMax {
                                -1.0
                            } else {
                                1.0
                            });
                        }
                    }
                    std::mem::swap(&mut t, &mut t_ev);
                    // Evaluated at y by the tangent (fold) or by the switch (contact).
                    fresh = true;
                    self.here_into(&t, &mut here);
                    // Locating the event, its tangent and the switch.
                    path.counts
                        .event(self.ev.evaluations - evals_before - e_trial);
                }
            }
            if let Some(why) = self.end_reason(path, &mut record, &mut record_upto) {
                path.ended = Some(why);
                break;
            }
        }
        path.evaluations = self.ev.evaluations;
        path.finish();
        Ok(())
    }

    /// One trial step of arclength `h` from `y` (tangent `t`): a second-order predictor
    /// from the turn of the tangent over the last step (`prev`: its start tangent and
    /// length), the corrector on the arc, the tangent at the corrected point. Into `out`:
    /// the corrected point, the predicted point, the new tangent.
    fn trial_step(
        &mut self,
        y: &[f64],
        t: &[f64],
        prev: Option<(&[f64], f64)>,
        h: f64,
        out: (&mut [f64], &mut [f64], &mut [f64]),
    ) -> Trial {
        let (y_new, y_pred, t_new) = out;
        let dim = y.len();
        for i in 0..dim {
            let bend = prev.map_or(0.0, |(t_prev, hp)| 0.5 * h * h * (t[i] - t_prev[i]) / hp);
            y_new[i] = y[i] + h * t[i] + bend;
        }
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
        let moved = (0..dim)
            .map(|i| (y_new[i] - y_pred[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let near = h <= CORNER_STEP || (moved <= MAX_CORRECTION * h && contracted);
        let ok = corrected.is_ok() && near && self.tangent_here(t, t_new, y_new).is_ok();
        let turn = if ok {
            let dot: f64 = t.iter().zip(t_new.iter()).map(|(a, b)| a * b).sum();
            dot.clamp(-1.0, 1.0).acos()
        } else {
            f64::INFINITY
        };
        Trial {
            corrected,
            ok,
            turn,
        }
    }

    /// The events inside one accepted step, from its start `here` to its end `next`
    /// (where the chain is evaluated): notches that close, notches that reopen, a fold of
    /// the tension; the first of them along the step (a contact event before a fold at the
    /// same point), its point in `y_best`.
    #[allow(clippy::too_many_arguments)]
    fn step_events(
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

    /// Why the trace ends at its last point without a failure, if it does: the tension at
    /// the tip turns negative, the tension ceiling is passed, or the angle ceiling of the
    /// settings is reached at a new record tension (`record` is the largest tension of
    /// the points before `record_upto`, advanced here).
    fn end_reason(&self, path: &Path, record: &mut f64, record_upto: &mut usize) -> Option<String> {
        let s = self.settings;
        let last = &path.points[path.points.len() - 1];
        if last.f_app1 < 0.0 || last.f_t > self.force_ceiling() {
            // Leaves the physical domain, or beyond any force of interest.
            return Some(if last.f_app1 < 0.0 {
                "the tension at the tip (F_app1) turns negative there".to_string()
            } else {
                format!(
                    "the tension ceiling of the tracer, {} N = min(the cap of the settings, max({} N, {} × the force scale {} N)), is passed with notches {:?} open",
                    crate::error::number(self.force_ceiling()),
                    crate::error::number(super::FORCE_CEILING_FLOOR_N),
                    crate::error::number(s.force_ceiling_rel),
                    crate::error::short(self.f_scale),
                    self.open.iter().map(|j| j + 1).collect::<Vec<_>>()
                )
            });
        }
        if s.angle_ceiling_rad.is_finite() {
            let k = path.points.len() - 1;
            while *record_upto < k {
                *record = record.max(path.points[*record_upto].f_t);
                *record_upto += 1;
            }
            if path.points[k].f_t > *record * (1.0 + RECORD_MARGIN)
                && path.total_angle(k) >= s.angle_ceiling_rad
            {
                return Some(format!(
                    "the angle ceiling of the settings, {} rad, is reached",
                    s.angle_ceiling_rad
                ));
            }
        }
        None
    }

    /// An event due at the current point: an open notch at θ_max moving up, or a closed
    /// one without contact moment moving down.
    fn immediate_event(&self, y: &[f64], t: &[f64], theta_max: &[f64]) -> Option<PointKind> {
        for &j in &self.open {
            if y[1 + j] >= theta_max[j] && t[1 + j] > 0.0 {
                return Some(PointKind::Closure(j));
            }
        }
        for j in 0..self.n {
            if self.closed >> j & 1 == 1
                && self.contact(j) <= self.contact_noise()
                && self.contact_rate(j, t) < 0.0
            {
                return Some(PointKind::Reopen(j));
            }
        }
        None
    }

    /// Switch the active set at a contact event and orient the new tangent: a closing
    /// notch's contact moment must grow, a reopening notch's angle must decrease
    /// (the only feasible continuation of the complementarity path).
    fn switch(&mut self, kind: PointKind, y: &[f64], t: &mut [f64]) -> Result<()> {
        let prev = t.to_vec();
        match kind {
            PointKind::Closure(j) => {
                self.set_closed(self.closed | 1 << j);
                let mut proj = prev.clone();
                proj[1 + j] = 0.0;
                if proj.iter().all(|v| *v == 0.0) {
                    proj[0] = 1.0;
                }
                self.tangent(y, &proj, t)?;
                if self.contact_rate(j, t) < 0.0 {
                    t.iter_mut().for_each(|v| *v = -*v);
                }
            }
            PointKind::Reopen(j) => {
                self.set_closed(self.closed & !(1u64 << j));
                let mut guide = prev.clone();
                guide[1 + j] = -1.0;
                self.tangent(y, &guide, t)?;
                if t[1 + j] > 0.0 {
                    t.iter_mut().for_each(|v| *v = -*v);
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The corrected point at arclength σ of a step, guessed by Hermite interpolation.
    pub(super) fn point_at(&mut self, st: Step<'_>, sigma: f64, out: &mut [f64]) -> Result<()> {
        super::locate::hermite(st.ya, st.ta, st.yb, st.tb, st.h, sigma / st.h, out);
        self.correct_on_step(st, sigma, out)
    }

    /// Correct the guess in `out` onto the curve at arclength σ of the step.
    pub(super) fn correct_on_step(
        &mut self,
        st: Step<'_>,
        sigma: f64,
        out: &mut [f64],
    ) -> Result<()> {
        self.pin_closed(out);
        self.correct(
            out,
            Constraint::Arc {
                t: st.ta,
                y0: st.ya,
                sigma,
            },
        )?;
        Ok(())
    }

    fn push_point(&self, path: &mut Path, y: &[f64], f_t: f64, kind: PointKind) {
        path.points.push(PointData {
            f_app1: y[0] * self.f_scale,
            f_t,
            kind,
            closed: self.closed,
        });
        path.thetas.extend_from_slice(&y[1..=self.n]);
    }

    /// A segment of arclength `h` with its end tangents and the tension's rates along them.
    fn push_segment(
        &self,
        path: &mut Path,
        h: f64,
        (ta, ra): (&[f64], f64),
        (tb, rb): (&[f64], f64),
    ) {
        path.segs.push(SegData {
            closed: self.closed,
            h,
            rates: [ra, rb],
        });
        path.tan_a.extend_from_slice(ta);
        path.tan_b.extend_from_slice(tb);
    }
}

/// Smallest value on [0, 1] of the cubic Hermite polynomial with end values `a`, `b` and
/// end slopes (per unit of the interval) `da`, `db`, sampled at 33 points.
fn cubic_minimum(a: f64, da: f64, b: f64, db: f64) -> f64 {
    (0..=32)
        .map(|k| super::locate::hermite_cubic(a, da, b, db, k as f64 / 32.0))
        .fold(f64::INFINITY, f64::min)
}
