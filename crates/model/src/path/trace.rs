//! Tracing the path: predictor–corrector steps on arclength with step control, contact
//! events (a notch closes or reopens) and folds located inside the steps.

use crate::error::{ModelError, Result};

use super::events::Events;
use super::retrace::{RETRACE_STEP_MAX, after_retry, met_before, turned_back};
use super::step::{chord_excess, fold_pair_inside};
use super::system::{Constraint, Continuation};
use super::{Path, PointData, PointKind, SegData};
use crate::unconverged::Stop;

/// Steps at or below this (scaled arclength) cross a corner of the path whatever its
/// turn: a kink of a beam law (a strain crossing ε_bu, a wrap angle leaving zero).
pub(super) const CORNER_STEP: f64 = 1e-6;

/// Contact moments below this are numerical noise at an event point, absolute floor
/// \[N·mm\]; the noise is ten times the corrector's (scaled) moment tolerance where that
/// is larger (see [`Continuation::contact_noise`]).
const CONTACT_NOISE_NMM: f64 = 1e-10;

/// The end reason of a trace that a watching caller ended ([`Continuation::trace_watching`]).
pub(crate) const ANSWERED: &str = "the force query it was traced for is answered";

/// Contact noise in units of the corrector's moment tolerance at the point.
const CONTACT_NOISE_PER_TOL: f64 = 10.0;

/// A tension counts as a new record (for the angle ceiling) when it exceeds every earlier
/// one by this fraction.
const RECORD_MARGIN: f64 = 1e-6;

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
pub(super) struct Here {
    /// Tension \[N\].
    pub f_t: f64,
    /// dF_t/ds along the outgoing tangent.
    pub rate: f64,
    /// Contact moment λ_j of every notch (0 for open ones) \[N·mm\].
    pub lam: Vec<f64>,
    /// dλ_j/ds along the outgoing tangent (0 for open notches).
    pub lam_rate: Vec<f64>,
    /// Contact moments within this of zero are zero here \[N·mm\].
    pub noise: f64,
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
    /// loads), or that goes round a loop (it meets a contact event again at the state where
    /// it met it before), is traced once more with steps of at most [`RETRACE_STEP_MAX`]; if
    /// that one turns back or loops too, the first is kept, cut, and marked
    /// [stopped](Path::stopped) (`path/retrace.rs`).
    pub fn trace(&mut self) -> Result<Path> {
        self.trace_watching(&mut |_| false)
    }

    /// [`Continuation::trace`] that shows the path to `watch` after every step: where
    /// `watch` returns true the trace ends there, its path marked
    /// [ended](Path::ended) and not complete (a single force query answered before the
    /// path closes: docs/model.md §5). `watch` may [finish](Path::finish) the path it is
    /// shown, to query it; the trace goes on appending to it and finishes it again at
    /// its end. A path that turns back or loops is traced again without `watch`.
    pub(crate) fn trace_watching(
        &mut self,
        watch: &mut dyn FnMut(&mut Path) -> bool,
    ) -> Result<Path> {
        let first = self.trace_once(watch)?;
        if first.ended.as_deref() == Some(ANSWERED) {
            return Ok(first);
        }
        // A bent state may hold at zero tension under an external load, or under an
        // unloading law (one read from a table may be negative near rest).
        let bent_at_zero =
            !self.chain.model.spec.loads.is_empty() || self.chain.phase != crate::Phase::Load;
        if !turned_back(&first, bent_at_zero) && first.looped.is_none() {
            return Ok(first);
        }
        let saved = self.settings;
        self.settings.step_max = saved.step_max.min(RETRACE_STEP_MAX);
        self.settings.step_initial = saved.step_initial.min(RETRACE_STEP_MAX);
        let retry = self.trace_once(&mut |_| false);
        self.settings = saved;
        Ok(after_retry(first, retry, bent_at_zero, self.ev.evaluations))
    }

    fn trace_once(&mut self, watch: &mut dyn FnMut(&mut Path) -> bool) -> Result<Path> {
        let mut path = Path::with_capacity(self.n, 128);
        match self.trace_into(&mut path, watch) {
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

    fn trace_into(
        &mut self,
        path: &mut Path,
        watch: &mut dyn FnMut(&mut Path) -> bool,
    ) -> Result<()> {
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
        // The contact events met so far (points), to see the trace come back to one.
        let mut contacts: Vec<usize> = Vec::new();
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
            let mut evals_before = self.ev.evaluations;
            let prev = h_prev.map(|hp| (&t_prev[..], hp));
            // A closure the tangent predicts inside the step: the step ends on it.
            let mut aimed = None;
            let mut trial = None;
            let ahead = if s.aim_at_closures {
                self.closure_ahead(&y, &t, &theta_max, h)
            } else {
                None
            };
            if let Some((j, sigma)) = ahead {
                let tr = self.closure_step(
                    &y,
                    &t,
                    prev,
                    (j, sigma),
                    (&mut y_new, &mut y_pred, &mut t_new),
                );
                if tr.ok && tr.turn <= s.max_turn_rad {
                    aimed = Some(j);
                    trial = Some(tr);
                } else {
                    // Thrown away for an ordinary step from the same point.
                    path.counts.reject(self.ev.evaluations - evals_before);
                    path.steps += 1;
                    evals_before = self.ev.evaluations;
                }
            }
            let trial = match trial {
                Some(tr) => tr,
                None => self.trial_step(&y, &t, prev, h, (&mut y_new, &mut y_pred, &mut t_new)),
            };
            let h_step = trial.h;
            let (corrected, ok, turn) = (trial.corrected, trial.ok, trial.turn);
            let e_trial = self.ev.evaluations - evals_before;
            let corner = ok && h_step <= CORNER_STEP;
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
            // Two folds inside one step (the tension moved against its rates at both ends,
            // or its cubic from the ends has a maximum and a minimum inside), or a chord
            // off the arc of the end tangents (the corrector met another branch): refine.
            let two_folds = rate_a * next.rate > 0.0
                && ((next.f_t - here.f_t) * rate_a < 0.0
                    || (s.fold_pairs_from_cubic
                        && fold_pair_inside((here.f_t, rate_a), (next.f_t, next.rate), h_step)));
            if (two_folds || chord_excess(&y, &y_new, &t, &t_new) > s.max_chord_excess_rad)
                && h > 4.0 * s.step_min
            {
                path.counts.reject(self.ev.evaluations - evals_before);
                h *= 0.5;
                continue;
            }
            let step = Step {
                ya: &y,
                ta: &t,
                yb: &y_new,
                tb: &t_new,
                h: h_step,
            };
            let (mut best, mut tangent_ready) = match self.step_events(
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
            // A step that ended on the closure it aimed at: that closure is its event, with
            // the step's end tangent as the incoming one (the chain is evaluated there).
            if let (None, Some(j)) = (best, aimed) {
                best = Some((h_step, PointKind::Closure(j)));
                y_best.copy_from_slice(&y_new);
                t_ev.copy_from_slice(&t_new);
                tangent_ready = true;
            }
            after_fold = None;
            zero_events = 0;
            match best {
                None => {
                    path.counts.accept(e_trial);
                    // The chain is still evaluated at y_new, the new current point.
                    fresh = true;
                    self.push_segment(path, h_step, (&t, here.rate), (&t_new, next.rate));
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
                    // and an aimed closure's came with it).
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
                            if let Some(k) = met_before(path, &contacts, last) {
                                path.looped = Some(k);
                                break;
                            }
                            contacts.push(last);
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
            if watch(path) {
                path.ended = Some(ANSWERED.to_string());
                break;
            }
        }
        path.evaluations = self.ev.evaluations;
        path.finish();
        Ok(())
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
