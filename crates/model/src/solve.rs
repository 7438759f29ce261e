//! Solving a model at wire tensions: loading, unloading from a peak with reversed
//! friction, hysteresis and the static-friction stick rule, and whole load histories
//! (docs/model.md §5). Traced paths are cached per phase and material law.

use rayon::prelude::*;
use serde::Serialize;

use crate::chain::{Chain, ChainEval, Law};
use crate::error::{ModelError, Result, number};
use crate::friction::Phase;
use crate::model::{Model, SolverKind};
mod probe;
mod reach;
mod single;
mod stroke;
mod unsolved;
pub use probe::LoadingProbe;
pub use reach::Reach;
pub use stroke::{StrokeFold, StrokePoint, StrokeProfile};
use unsolved::{HINT_REST, no_sequential_solution};
pub(crate) use unsolved::{at_force, too_high, unsolved};

use crate::path::{Continuation, Crossing, Fold, Path, PathSettings, PathState, Spare};
use crate::sequential::{self, SequentialOutcome};
use crate::state::State;
use crate::unconverged::{FailedState, NoState};

/// Tensions from which a loading curve is solved on every core (four blocks: below, the
/// states cost less than handing blocks to other threads would save).
pub const PARALLEL_STATES: usize = 4 * PARALLEL_BLOCK;
/// Tensions solved together by one thread.
const PARALLEL_BLOCK: usize = 128;
/// Blocks solved in parallel before their states are handed over.
const PARALLEL_WINDOW: usize = 8;

/// One force of a load history and what the solver found there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadPoint {
    /// Loading or unloading.
    pub phase: Phase,
    /// Wire tension F_t \[N\].
    pub force_n: f64,
    /// The equilibrium; `None` only for the sequential solver where it has no solution.
    pub state: Option<State>,
    /// Why there is no state.
    pub note: Option<NoState>,
}

/// A snap-through under force control: a limit point of the loading path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SnapThrough {
    /// Tension at the limit point \[N\].
    pub force_n: f64,
    /// Θ just before the jump \[rad\].
    pub theta_before_rad: f64,
    /// Θ just after the jump \[rad\].
    pub theta_after_rad: f64,
}

struct Curve<'m> {
    chain: Chain<'m>,
    path: Option<Path>,
}

/// Solves one model at any sequence of tensions, reusing traced paths.
pub struct Solver<'m> {
    model: &'m Model,
    settings: PathSettings,
    load: Curve<'m>,
    unload: Vec<Curve<'m>>,
    /// Strains before unloading of the last peak asked for (bits of the peak, ε_bu).
    eps_cache: Option<(u64, Vec<f64>)>,
    /// A loading query was answered from a trace ended at it (`solve/single.rs`).
    answered_before_closure: bool,
}

/// The loading path of `chain` from rest, shown to `watch` after every step
/// ([`Continuation::trace_watching`]); a failure at rest names the config.
fn trace_loading(
    model: &Model,
    chain: &Chain<'_>,
    settings: PathSettings,
    watch: &mut dyn FnMut(&mut Path) -> bool,
) -> Result<Path> {
    Continuation::new(chain, settings)
        .trace_watching(watch)
        .map_err(|e| {
            e.unsolvable_at(
                &model.spec.source,
                || "the loading path from rest".into(),
                || HINT_REST.to_string(),
            )
        })
}

fn check_force(f: f64) -> Result<()> {
    if !f.is_finite() || f < 0.0 {
        return Err(ModelError::request(
            "force",
            format!(
                "{} N: a wire tension must be a finite number ≥ 0",
                number(f)
            ),
        ));
    }
    Ok(())
}

impl<'m> Solver<'m> {
    /// Solver of `model` with default path settings.
    pub fn new(model: &'m Model) -> Self {
        Self::checked(model, PathSettings::default())
    }

    /// Solver with explicit continuation settings, checked first
    /// ([`PathSettings::validate`]).
    pub fn with_settings(model: &'m Model, settings: PathSettings) -> Result<Self> {
        settings.validate()?;
        Ok(Self::checked(model, settings))
    }

    fn checked(model: &'m Model, settings: PathSettings) -> Self {
        // A failure of an external load left from an earlier solve is not this one's.
        let _ = model.spec.loads.take_failure("");
        Solver {
            model,
            settings,
            load: Curve {
                chain: Chain::loading(model, Phase::Load),
                path: None,
            },
            unload: Vec::new(),
            eps_cache: None,
            answered_before_closure: false,
        }
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// The loading path, traced on first use.
    ///
    /// A failure before the first step (at rest) is [`ModelError::Unsolvable`]; a failure
    /// further on keeps the path up to there ([`Path::stopped`]).
    pub fn loading_path(&mut self) -> Result<&Path> {
        self.traced_loading_path()
    }

    fn unload_curve(&mut self, law: Law) -> Result<usize> {
        if let Some(i) = self.unload.iter().position(|c| c.chain.law == law) {
            return Ok(i);
        }
        let chain = Chain::new(self.model, Phase::Unload, law)?;
        let path = Continuation::new(&chain, self.settings).trace()?;
        self.unload.push(Curve {
            chain,
            path: Some(path),
        });
        Ok(self.unload.len() - 1)
    }

    /// Equilibrium on a curve at a crossing, as a checked state.
    fn finish(
        chain: &Chain<'_>,
        settings: PathSettings,
        path: &Path,
        c: Crossing,
        target: f64,
    ) -> Result<State> {
        let mut cont = Continuation::new(chain, settings);
        let mut ev = ChainEval::new(chain.len());
        Self::finish_with(&mut cont, &mut ev, path, c, target)
    }

    /// [`Solver::finish`] in the workspace of `spare` (left there for the next query, with
    /// the queries it answered: a run of queries on one solver's paths, as a history's
    /// unloading points, allocates one workspace and guesses from the queries before).
    fn finish_reusing(
        chain: &Chain<'_>,
        settings: PathSettings,
        path: &Path,
        c: Crossing,
        target: f64,
        spare: &mut Option<Spare>,
    ) -> Result<State> {
        let (mut cont, mut ev) = Continuation::from_spare(chain, settings, spare.take());
        cont.remember_queries();
        let s = Self::finish_with(&mut cont, &mut ev, path, c, target);
        *spare = Some(cont.into_spare(ev));
        s
    }

    /// [`Solver::finish`] with a workspace reused across queries.
    fn finish_with(
        cont: &mut Continuation<'_, '_>,
        ev: &mut ChainEval,
        path: &Path,
        c: Crossing,
        target: f64,
    ) -> Result<State> {
        let chain = cont.chain();
        let ps: PathState = cont.state_at(path, c, target)?;
        let at = || FailedState::new(chain.phase, ps.f_app1_n, &ps.theta, ps.closed);
        // An open notch beyond its closure angle means a closure was missed.
        if let Some(j) = (0..chain.len()).find(|&j| {
            ps.closed >> j & 1 == 0
                && ps.theta[j]
                    > chain.model.notches[j].theta_max * (1.0 + crate::tolerance::ROUND_OFF_REL)
        }) {
            return Err(ModelError::unconverged_at(
                format!(
                    "the state found ({} phase) has notch {} open beyond its closure angle ({:.4}° > {:.4}°)",
                    chain.phase.as_str(),
                    j + 1,
                    ps.theta[j].to_degrees(),
                    chain.model.notches[j].theta_max.to_degrees()
                ),
                at(),
            ));
        }
        let mut s = cont.state(&ps, ev);
        s.residuals.force_n = (s.force_n - target).abs();
        s.residuals.force_scale_n = target;
        s.force_n = target;
        if let Some(what) = non_finite(&s) {
            return Err(ModelError::unconverged_at(
                format!(
                    "the {what} of the state found is not a finite number (the tension is too large for double precision)"
                ),
                at(),
            ));
        }
        if !s.residuals.ok() {
            let r = &s.residuals;
            return Err(ModelError::unconverged_at(
                format!(
                    "the state found ({} phase) misses the residual bounds: |ΔF_t| = {:.2e} N (bound {:.2e}), |ΔM| = {:.2e} N·mm (bound {:.2e}), contact = {:.2e} N·mm (bound {:.2e})",
                    chain.phase.as_str(),
                    r.force_n,
                    r.force_bound_n(),
                    r.moment_nmm,
                    r.moment_bound_nmm(),
                    r.contact_nmm,
                    r.contact_bound_nmm()
                ),
                at().with_residuals(*r),
            ));
        }
        Ok(s)
    }

    /// The loading path, traced on first use; a failure before the first step is an
    /// input error ([`ModelError::Unsolvable`]) naming the config.
    fn traced_loading_path(&mut self) -> Result<&Path> {
        let model = self.model;
        if self.load.path.is_none() {
            let p = trace_loading(model, &self.load.chain, self.settings, &mut |_| false)?;
            self.load.path = Some(p);
        }
        Ok(self.load.path.as_ref().expect("traced above"))
    }

    /// Loading state at tension `force` (first up-crossing of the path from rest).
    ///
    /// A valid config the solver cannot solve at `force` (a tension beyond the traced
    /// path, a corrector that does not converge there) is [`ModelError::Unsolvable`], an
    /// input error naming the config, the tension and what to change.
    pub fn loading(&mut self, force: f64) -> Result<State> {
        let model = self.model;
        self.loading_unwrapped(force)
            .map_err(unsolved(model, || at_force(force, Phase::Load)))
    }

    fn loading_unwrapped(&mut self, force: f64) -> Result<State> {
        check_force(force)?;
        if self.model.spec.options.solver == SolverKind::Sequential {
            return match self.sequential(Phase::Load, Law::Loading, force)? {
                Some(s) => Ok(s),
                None => Err(no_sequential_solution(self.model, force, Phase::Load)),
            };
        }
        if let Some(s) = self.loading_before_closure(force)? {
            return Ok(s);
        }
        self.traced_loading_path()?;
        let path = self.load.path.as_ref().expect("traced");
        let c = path
            .first_crossing(force)
            .ok_or_else(|| too_high(self.model, path, force))?;
        let mut s = Self::finish(&self.load.chain, self.settings, path, c, force)?;
        s.multiple_equilibria = path.crosses_again_after(c, force);
        Ok(s)
    }

    /// Loading states at every tension of `forces` (any order; one traced path, one
    /// workspace for every query).
    pub fn loading_curve(&mut self, forces: &[f64]) -> Result<Vec<State>> {
        let mut out = Vec::with_capacity(forces.len());
        self.loading_curve_each(forces, |s| out.push(s))?;
        Ok(out)
    }

    /// [`Solver::loading_curve`] handing each state to `visit` as it is solved, in the
    /// order of `forces`, instead of collecting them: a caller that turns states into
    /// other records (arrays, output rows) keeps none of them. On an error, `visit` has
    /// seen the states before the failing tension.
    pub fn loading_curve_each(
        &mut self,
        forces: &[f64],
        mut visit: impl FnMut(State),
    ) -> Result<()> {
        if self.model.spec.options.solver == SolverKind::Sequential {
            for &f in forces {
                visit(self.loading(f)?);
            }
            return Ok(());
        }
        for &f in forces {
            check_force(f)?;
        }
        // A curve of one tension is a single query (it may end its trace at the tension).
        if let [f] = forces
            && self.load.path.is_none()
        {
            visit(self.loading(*f)?);
            return Ok(());
        }
        let model = self.model;
        let settings = self.settings;
        self.traced_loading_path()?;
        let path = self.load.path.as_ref().expect("traced");
        let chain = &self.load.chain;
        // The states of a block of tensions, with one workspace, up to the first that
        // fails (and its error).
        let block = |fs: &[f64]| -> (Vec<State>, Option<ModelError>) {
            let mut cont = Continuation::new(chain, settings);
            cont.remember_queries();
            let mut ev = ChainEval::new(chain.len());
            let mut out = Vec::with_capacity(fs.len());
            for &f in fs {
                let solved = path
                    .first_crossing(f)
                    .ok_or_else(|| too_high(model, path, f))
                    .and_then(|c| {
                        let mut s = Self::finish_with(&mut cont, &mut ev, path, c, f)
                            .map_err(unsolved(model, || at_force(f, Phase::Load)))?;
                        s.multiple_equilibria = path.crosses_again_after(c, f);
                        Ok(s)
                    });
                match solved {
                    Ok(s) => out.push(s),
                    Err(e) => return (out, Some(e)),
                }
            }
            (out, None)
        };
        // Every state is solved on the traced path on its own: a long curve is solved in
        // blocks on every core, a window of blocks at a time, and handed over in order
        // (an external load runs the caller's code, so its curve stays on one thread,
        // handed over block by block).
        let mut hand_over = |(states, failed): (Vec<State>, Option<ModelError>)| {
            states.into_iter().for_each(&mut visit);
            failed.map_or(Ok(()), Err)
        };
        if forces.len() >= PARALLEL_STATES && model.spec.loads.is_empty() {
            for fs in forces.chunks(PARALLEL_BLOCK * PARALLEL_WINDOW) {
                let solved: Vec<_> = fs.par_chunks(PARALLEL_BLOCK).map(block).collect();
                solved.into_iter().try_for_each(&mut hand_over)?;
            }
        } else {
            forces
                .chunks(PARALLEL_BLOCK)
                .try_for_each(|fs| hand_over(block(fs)))?;
        }
        Ok(())
    }

    /// The limit points of the loading path that force control jumps over: local maxima
    /// of the tension that exceed every tension before them.
    ///
    /// A fold whose tension dips by no more than the force bound of docs/model.md §5 before it
    /// rises again is no snap-through (force control does not jump there).
    pub fn snap_throughs(&mut self) -> Result<Vec<SnapThrough>> {
        let model = self.model;
        let folds: Vec<Fold> = self.traced_loading_path()?.folds();
        let path = self.load.path.as_ref().expect("traced");
        let mut out = Vec::new();
        for fold in folds.iter().filter(|f| f.maximum) {
            let k = fold.point;
            if k > 0 && path.max_tension_before(k) > fold.force_n {
                continue;
            }
            // After the jump: the next crossing of the same tension.
            let Some(i) = (k + 1..path.len()).find(|&i| path.tension(i) >= fold.force_n) else {
                continue;
            };
            let dip = (k + 1..i)
                .map(|m| path.tension(m))
                .fold(fold.force_n, f64::min);
            if fold.force_n - dip <= crate::state::Residuals::force_bound(fold.force_n) {
                continue;
            }
            let after = Self::finish(
                &self.load.chain,
                self.settings,
                path,
                Crossing::Segment(i - 1),
                fold.force_n,
            )
            .map_err(unsolved(model, || {
                format!(
                    "the snap-through at F_t = {} N (load phase)",
                    number(fold.force_n)
                )
            }))?;
            out.push(SnapThrough {
                force_n: fold.force_n,
                theta_before_rad: fold.theta_rad,
                theta_after_rad: after.theta_rad,
            });
        }
        Ok(out)
    }

    /// Largest strain each notch reached on the way up to `peak` under force control:
    /// the strains of the path points visited (those at a record tension) and of the peak.
    pub fn strains_before_unloading(&mut self, peak: f64) -> Result<Vec<f64>> {
        if let Some((_, eps)) = self
            .eps_cache
            .as_ref()
            .filter(|(p, _)| *p == peak.to_bits())
        {
            return Ok(eps.clone());
        }
        let eps = self.strains_uncached(peak)?;
        self.eps_cache = Some((peak.to_bits(), eps.clone()));
        Ok(eps)
    }

    fn strains_uncached(&mut self, peak: f64) -> Result<Vec<f64>> {
        let peak_state = self.loading(peak)?;
        // The sequential solver does not trace the path: the strains on the way up are
        // those of the quasi-static path all the same.
        let model = self.model;
        let path = self.traced_loading_path()?;
        let mut eps: Vec<f64> = peak_state.notches.iter().map(|n| n.strain).collect();
        let last = match path.first_crossing(peak) {
            Some(Crossing::Point(k)) | Some(Crossing::Segment(k)) => k,
            _ => path.len() - 1,
        };
        let mut record = f64::NEG_INFINITY;
        for k in 0..=last {
            let f = path.tension(k);
            if f >= record {
                record = f;
                for (j, th) in path.theta(k).iter().enumerate() {
                    eps[j] = eps[j].max(model.notches[j].law.strain(*th));
                }
            }
        }
        Ok(eps)
    }

    fn unloading_law(&mut self, eps_bu: Vec<f64>) -> Law {
        if self.model.spec.hysteresis {
            Law::Unloading(eps_bu)
        } else {
            Law::Loading
        }
    }

    /// Unloading state at `force` after the wire was pulled to `peak` from rest.
    pub fn unloading(&mut self, peak: f64, force: f64) -> Result<State> {
        let model = self.model;
        self.unloading_unwrapped(peak, force)
            .map_err(unsolved(model, || {
                format!(
                    "{} after a peak of {} N",
                    at_force(force, Phase::Unload),
                    number(peak)
                )
            }))
    }

    fn unloading_unwrapped(&mut self, peak: f64, force: f64) -> Result<State> {
        check_force(peak)?;
        check_force(force)?;
        if force > peak {
            return Err(ModelError::request(
                "force",
                format!(
                    "{} N is above the peak {} N it unloads from",
                    number(force),
                    number(peak)
                ),
            ));
        }
        let peak_state = self.loading(peak)?;
        let eps = if self.model.spec.hysteresis {
            self.strains_before_unloading(peak)?
        } else {
            Vec::new()
        };
        self.unload_from(peak, &peak_state, force, eps, None)?
            .ok_or_else(|| no_sequential_solution(self.model, force, Phase::Unload))
    }

    /// Unloading on the s = −1 curve of law(eps_bu) from `peak` (state `peak_state`); in
    /// the workspace kept in `spare` when given (a run of unloading points).
    fn unload_from(
        &mut self,
        peak: f64,
        peak_state: &State,
        force: f64,
        eps_bu: Vec<f64>,
        spare: Option<&mut Option<Spare>>,
    ) -> Result<Option<State>> {
        let law = self.unloading_law(eps_bu);
        let mut state = if self.model.spec.options.solver == SolverKind::Sequential {
            match self.sequential(Phase::Unload, law, force)? {
                Some(s) => s,
                None => return Ok(None),
            }
        } else {
            let i = self.unload_curve(law)?;
            let curve = &self.unload[i];
            let path = curve.path.as_ref().expect("traced");
            let c_pk = path
                .first_crossing(peak)
                .ok_or_else(|| too_high(self.model, path, peak))?;
            let c = path.last_crossing_before(c_pk, force).ok_or_else(|| {
                ModelError::unconverged(format!(
                    "unloading path has no tension ≤ {} N before the peak {} N",
                    number(force),
                    number(peak)
                ))
            })?;
            let mut s = match spare {
                Some(sp) => Self::finish_reusing(&curve.chain, self.settings, path, c, force, sp)?,
                None => Self::finish(&curve.chain, self.settings, path, c, force)?,
            };
            s.multiple_equilibria = path.exceeds_before(c, force);
            s
        };
        // Static friction: the wire sticks while the released state would bend more.
        if state.theta_rad > peak_state.theta_rad {
            state = stuck_at(peak_state, Phase::Unload, force);
        }
        Ok(Some(state))
    }

    fn sequential(&mut self, phase: Phase, law: Law, force: f64) -> Result<Option<State>> {
        let chain = Chain::new(self.model, phase, law)?;
        match sequential::solve(&chain, force, self.model.spec.options.contact_moment)? {
            SequentialOutcome::Solved {
                f_app1_n,
                chain: ch,
            } => {
                let mut ev = ChainEval::new(chain.len());
                let mut s = chain.state(f_app1_n, &ch.theta, ch.closed, &mut ev);
                s.residuals.force_n = (s.force_n - force).abs();
                s.residuals.force_scale_n = force;
                s.force_n = force;
                Ok(Some(s))
            }
            SequentialOutcome::NoSolution { .. } => Ok(None),
        }
    }

    /// A load history solved in order (e.g. 0 → 2 N → 0): rising tensions load, falling
    /// ones unload; a repeated tension keeps the current phase. See [`Solver::history_phased`].
    pub fn history(&mut self, forces: &[f64]) -> Result<Vec<LoadPoint>> {
        let mut phased = Vec::with_capacity(forces.len());
        let mut phase = Phase::Load;
        for (i, &f) in forces.iter().enumerate() {
            if i > 0 {
                let prev = forces[i - 1];
                if f > prev {
                    phase = Phase::Load;
                } else if f < prev {
                    phase = Phase::Unload;
                }
            }
            phased.push((phase, f));
        }
        self.history_phased(&phased)
    }

    /// A load history with the phase of every tension given: `Load` tensions must not
    /// fall, `Unload` tensions must not rise (an `Unload` at the same tension as the last
    /// `Load` starts unloading there). Loading states lie on the loading path; reloading
    /// after an unloading sticks at the reversal state until the loading state bends more.
    /// Unloading states lie on the s = −1 curve with the strains reached so far, going back
    /// from the last peak, and stick at the peak while the released state would bend more.
    ///
    /// A state the solver cannot solve is [`ModelError::Unsolvable`] naming it.
    pub fn history_phased(&mut self, points: &[(Phase, f64)]) -> Result<Vec<LoadPoint>> {
        let model = self.model;
        let mut at: Option<(Phase, f64)> = None;
        self.history_unwrapped(points, &mut at)
            .map_err(unsolved(model, || match at {
                Some((phase, f)) => at_force(f, phase),
                None => "the load history".into(),
            }))
    }

    fn history_unwrapped(
        &mut self,
        points: &[(Phase, f64)],
        at: &mut Option<(Phase, f64)>,
    ) -> Result<Vec<LoadPoint>> {
        let mut out: Vec<LoadPoint> = Vec::with_capacity(points.len());
        let mut prev: Option<(Phase, f64)> = None;
        let mut f_max = 0.0f64;
        let mut peak = 0.0f64;
        let mut reversal: Option<State> = None;
        // The last solved state, as its index in `out` (cloned only where it is needed).
        let mut last: Option<usize> = None;
        let mut seq_eps: Vec<f64> = vec![f64::NEG_INFINITY; self.model.len()];
        let sequential = self.model.spec.options.solver == SolverKind::Sequential;
        // One workspace for the unloading points (made at the first).
        let mut spare: Option<Spare> = None;
        // The loading run before any unloading: solved along the one traced path with one
        // workspace (`loading_curve`), the same states as a `loading` per tension without
        // a workspace made for each. A run it cannot solve goes tension by tension, which
        // names the one that fails.
        let lead = points.iter().take_while(|p| p.0 == Phase::Load).count();
        let mut batch = Vec::new().into_iter();
        if !sequential && lead > 1 && points[..lead].windows(2).all(|w| w[1].1 >= w[0].1) {
            let forces: Vec<f64> = points[..lead].iter().map(|p| p.1).collect();
            batch = self.loading_curve(&forces).unwrap_or_default().into_iter();
        }
        for &(phase, f) in points {
            *at = Some((phase, f));
            check_force(f)?;
            if let Some((pp, pf)) = prev {
                let wrong = match phase {
                    Phase::Load => f < pf,
                    Phase::Unload => f > pf,
                };
                if wrong {
                    return Err(ModelError::request(
                        "force",
                        format!(
                            "{} at {} N after {} N: a {} series must not {}",
                            phase.as_str(),
                            number(f),
                            number(pf),
                            phase.as_str(),
                            if phase == Phase::Load { "fall" } else { "rise" }
                        ),
                    ));
                }
                if pp != phase {
                    reversal = last.and_then(|k| out[k].state.clone());
                    if phase == Phase::Unload {
                        peak = pf;
                    }
                }
            }
            let solved = match phase {
                Phase::Load => {
                    let solved = if sequential {
                        self.sequential(Phase::Load, Law::Loading, f)?
                    } else if let Some(s) = batch.next() {
                        Some(s)
                    } else {
                        Some(self.loading(f)?)
                    };
                    f_max = f_max.max(f);
                    solved.map(|mut s| {
                        if let Some(rev) = reversal
                            .as_ref()
                            .filter(|r| r.phase == Phase::Unload && s.theta_rad < r.theta_rad)
                        {
                            s = stuck_at(rev, Phase::Load, f);
                        }
                        for (j, n) in s.notches.iter().enumerate() {
                            seq_eps[j] = seq_eps[j].max(n.strain);
                        }
                        s
                    })
                }
                Phase::Unload => {
                    if prev.is_none() {
                        peak = f;
                    }
                    let peak_state = match reversal
                        .clone()
                        .or_else(|| last.and_then(|k| out[k].state.clone()))
                    {
                        Some(s) => s,
                        None => self.loading(peak)?,
                    };
                    let eps = if !self.model.spec.hysteresis {
                        Vec::new()
                    } else if sequential {
                        seq_eps.iter().map(|e| e.max(0.0)).collect()
                    } else {
                        self.strains_before_unloading(f_max.max(peak))?
                    };
                    self.unload_from(peak, &peak_state, f, eps, Some(&mut spare))?
                }
            };
            let point = LoadPoint {
                phase,
                force_n: f,
                note: solved
                    .is_none()
                    .then_some(NoState::SequentialJump { force_n: f }),
                state: solved,
            };
            if point.state.is_some() {
                last = Some(out.len());
            }
            out.push(point);
            prev = Some((phase, f));
        }
        Ok(out)
    }
}

/// The first quantity of a state that is not finite (a tension so large that the moments
/// overflow), if any.
fn non_finite(s: &State) -> Option<&'static str> {
    let top = [
        ("tension at the tip", s.f_app1_n),
        ("total angle", s.theta_rad),
    ];
    if let Some((what, _)) = top.iter().find(|(_, v)| !v.is_finite()) {
        return Some(what);
    }
    s.notches.iter().find_map(|n| {
        [
            ("moment", n.moment_nmm),
            ("beam moment", n.beam_moment_nmm),
            ("contact moment", n.contact_moment_nmm),
            ("wire tension", n.tension_n),
            ("normal force", n.normal_force_n),
            ("friction force", n.friction_force_n),
            ("strain", n.strain),
            ("equivalent modulus", n.e_eq_mpa),
            ("tooth position", n.o3[0] + n.o3[1] + n.o2[0] + n.o2[1]),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
        .map(|(what, _)| what)
    })
}

/// The state `s` held by static friction at tension `f` in `phase`.
fn stuck_at(s: &State, phase: Phase, f: f64) -> State {
    let mut s = s.clone();
    s.phase = phase;
    s.force_n = f;
    s.stuck = true;
    s.multiple_equilibria = false;
    s.residuals.force_n = 0.0;
    s.residuals.force_scale_n = f;
    s
}

#[cfg(test)]
mod tests;
