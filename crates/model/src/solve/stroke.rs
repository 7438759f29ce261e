//! Stroke queries (docs/model.md §10 B5): the state of the traced loading path where the wire has
//! been pulled by a given stroke. The stroke is a function of arclength along the path, and
//! a stroke query is its first crossing, as a force query is of the tension; where the
//! stroke keeps rising through a fold of the tension, position control passes continuously
//! through what force control snaps over, and the tension falls there.

use crate::error::{ModelError, Result, short};
use crate::path::{Continuation, Crossing, Path, PathState};
use crate::state::State;
use crate::stroke::{stroke_mm, wire_path_mm};
use crate::unconverged::FailedState;

use super::{Solver, too_high, unsolved};

/// What to change when a stroke asked for cannot be solved.
const HINT_STROKES: &str = "ask for other strokes (a smaller range or another step: --stroke), or change the design ([material], [[notches]], [effects] or [wire] of the config)";

/// Samples of the stroke between two stored points of the path (exact equilibria).
const SAMPLES_PER_SEGMENT: usize = 8;

/// The state at one stroke.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokePoint {
    /// Stroke \[mm\].
    pub stroke_mm: f64,
    /// The equilibrium there (its `force_n` is the tension the stroke needs).
    pub state: State,
}

/// A limit point of the tension along the loading path, seen from the actuator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrokeFold {
    /// Stroke there \[mm\].
    pub stroke_mm: f64,
    /// Tension there \[N\].
    pub force_n: f64,
    /// Θ there \[rad\].
    pub theta_rad: f64,
    /// A maximum of the tension (force control snaps through ahead) or a minimum.
    pub maximum: bool,
}

/// The loading path seen from the actuator: stroke, tension and Θ along it.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokeProfile {
    /// Samples along the path, rest first: `(stroke mm, tension N, Θ rad)`.
    pub samples: Vec<(f64, f64, f64)>,
    /// The folds of the tension, in path order.
    pub folds: Vec<StrokeFold>,
    /// Wire compliance \[mm/N\] (the all-closed tail: `u = u_closed + c (F − F_closed)`).
    pub compliance_mm_per_n: f64,
    /// True when the path reaches full closure (strokes beyond it stretch the wire).
    pub complete: bool,
}

impl StrokeProfile {
    /// Largest stroke the traced path reaches (before the all-closed tail) \[mm\].
    pub fn max_stroke_mm(&self) -> f64 {
        self.samples.iter().map(|s| s.0).fold(0.0, f64::max)
    }

    /// Stretches of the path from a maximum of the tension to the next minimum where the
    /// stroke keeps rising, so that position control passes continuously through what
    /// force control snaps over: `(stroke at the maximum, stroke at the minimum, tension at
    /// the maximum, tension at the minimum)`.
    pub fn falling_tension(&self) -> Vec<(f64, f64, f64, f64)> {
        self.folds
            .windows(2)
            .filter(|w| w[0].maximum && !w[1].maximum && w[1].stroke_mm > w[0].stroke_mm)
            .map(|w| (w[0].stroke_mm, w[1].stroke_mm, w[0].force_n, w[1].force_n))
            .collect()
    }
}

/// One sample of the stroke along the path: the segment it lies in, where, and the stroke.
#[derive(Clone, Copy)]
struct Sample {
    segment: usize,
    w: f64,
    stroke: f64,
}

/// The samples of the stroke along the path, the `(stroke, tension, Θ)` profile at them,
/// and the wire's path length at rest.
type Sampled = (Vec<Sample>, Vec<(f64, f64, f64)>, f64);

impl Solver<'_> {
    fn stroke_samples(&mut self) -> Result<Sampled> {
        self.loading_path()?;
        let path: &Path = self.load.path.as_ref().expect("traced above");
        let model = self.model;
        let rest = wire_path_mm(model, path.theta(0));
        let mut cont = Continuation::new(&self.load.chain, self.settings);
        let mut samples = Vec::with_capacity(path.len() * SAMPLES_PER_SEGMENT);
        let mut profile = Vec::with_capacity(samples.capacity());
        let at = |theta: &[f64], f: f64| stroke_mm(model, rest, theta, f);
        samples.push(Sample {
            segment: 0,
            w: 0.0,
            stroke: at(path.theta(0), path.tension(0)),
        });
        profile.push((samples[0].stroke, path.tension(0), path.total_angle(0)));
        for k in 0..path.len().saturating_sub(1) {
            for i in 1..=SAMPLES_PER_SEGMENT {
                let w = i as f64 / SAMPLES_PER_SEGMENT as f64;
                let (theta, f) = if i == SAMPLES_PER_SEGMENT {
                    (path.theta(k + 1).to_vec(), path.tension(k + 1))
                } else {
                    // An interior sample the corrector cannot reach is left out: the
                    // samples only bracket the crossings, which are then solved exactly.
                    let Ok(s) = cont.point_on_segment(path, k, w) else {
                        continue;
                    };
                    let f = cont.tension_of(&s);
                    (s.theta, f)
                };
                let u = at(&theta, f);
                samples.push(Sample {
                    segment: k,
                    w,
                    stroke: u,
                });
                profile.push((u, f, theta.iter().sum()));
            }
        }
        // The stroke can peak between two samples: refine every local maximum of the
        // samples on its segment (golden section on w), so that every stroke the path
        // reaches lies below some sample.
        let mut i = 1;
        while i + 1 < samples.len() {
            let (a, m, b) = (samples[i - 1], samples[i], samples[i + 1]);
            if m.stroke >= a.stroke && m.stroke >= b.stroke && m.stroke > a.stroke.min(b.stroke) {
                let mut best = m;
                for (seg, lo, hi) in [
                    (
                        m.segment,
                        if a.segment == m.segment { a.w } else { 0.0 },
                        m.w,
                    ),
                    (
                        b.segment,
                        if b.segment == m.segment { m.w } else { 0.0 },
                        b.w,
                    ),
                ] {
                    if let Some(peak) = refine_peak(&mut cont, path, model, rest, seg, lo, hi)
                        && peak.stroke > best.stroke
                    {
                        best = peak;
                    }
                }
                if best.stroke > m.stroke {
                    // Insert it in path order, before or after m.
                    let after = (best.segment, best.w) > (m.segment, m.w);
                    let at_index = if after { i + 1 } else { i };
                    samples.insert(at_index, best);
                    i += 1;
                }
            }
            i += 1;
        }
        Ok((samples, profile, rest))
    }

    /// The loading path as the actuator sees it (stroke, tension, Θ).
    pub fn stroke_profile(&mut self) -> Result<StrokeProfile> {
        let model = self.model;
        let (_, profile, rest) = self.stroke_samples().map_err(|e| {
            e.unsolvable_at(
                &model.spec.source,
                || "the stroke profile of the loading path".into(),
                || HINT_STROKES.to_string(),
            )
        })?;
        let model = self.model;
        let path = self.loading_path()?;
        let complete = path.is_complete();
        let folds = path
            .folds()
            .iter()
            .map(|f| StrokeFold {
                stroke_mm: stroke_mm(model, rest, path.theta(f.point), f.force_n),
                force_n: f.force_n,
                theta_rad: f.theta_rad,
                maximum: f.maximum,
            })
            .collect();
        Ok(StrokeProfile {
            samples: profile,
            folds,
            compliance_mm_per_n: self.model.wire_compliance_mm_per_n(),
            complete,
        })
    }

    /// The loading states at every stroke of `strokes` \[mm\] (any order): the first
    /// crossing of each along the traced path; beyond full closure the stroke only
    /// stretches the wire (refused for an inextensible one).
    ///
    /// A stroke the solver cannot solve is [`ModelError::Unsolvable`] naming it.
    pub fn stroke_curve(&mut self, strokes: &[f64]) -> Result<Vec<StrokePoint>> {
        let model = self.model;
        let mut at: Option<f64> = None;
        self.stroke_curve_unwrapped(strokes, &mut at)
            .map_err(|e| match at {
                Some(u) => e.unsolvable_at(
                    &model.spec.source,
                    || format!("a stroke of {} mm", crate::error::number(u)),
                    || HINT_STROKES.to_string(),
                ),
                None => e,
            })
            .map_err(unsolved(model, || "the loading path from rest".into()))
    }

    fn stroke_curve_unwrapped(
        &mut self,
        strokes: &[f64],
        at: &mut Option<f64>,
    ) -> Result<Vec<StrokePoint>> {
        for &u in strokes {
            if !(u.is_finite() && u >= 0.0) {
                return Err(ModelError::request(
                    "--stroke",
                    format!(
                        "{} mm: a stroke must be a finite number ≥ 0",
                        crate::error::number(u)
                    ),
                ));
            }
        }
        let (samples, _, rest) = self.stroke_samples()?;
        let model = self.model;
        let path: &Path = self.load.path.as_ref().expect("traced above");
        let chain = &self.load.chain;
        let compliance = model.wire_compliance_mm_per_n();
        // Running maximum and suffix minimum of the sampled strokes.
        let mut runmax = Vec::with_capacity(samples.len());
        let mut m = f64::NEG_INFINITY;
        for s in &samples {
            m = m.max(s.stroke);
            runmax.push(m);
        }
        let mut sufmin = vec![0.0; samples.len()];
        let mut m = f64::INFINITY;
        for i in (0..samples.len()).rev() {
            m = m.min(samples[i].stroke);
            sufmin[i] = m;
        }
        let top = *runmax.last().unwrap_or(&0.0);
        let mut cont = Continuation::new(chain, self.settings);
        let mut ev = crate::chain::ChainEval::new(model.len());
        let mut out = Vec::with_capacity(strokes.len());
        for &u in strokes {
            *at = Some(u);
            let (ps, again): (PathState, bool) = if u <= samples[0].stroke {
                (
                    cont.state_at(path, Crossing::Point(0), path.tension(0))?,
                    false,
                )
            } else if u <= top + 1e-12 * top.max(1.0) {
                let i = runmax.partition_point(|&x| x < u).min(samples.len() - 1);
                let (a, b) = (samples[i - 1], samples[i]);
                // The sample before may be the end of the previous segment (w = 1), which
                // is the start (w = 0) of this one.
                let wa = if a.segment == b.segment { a.w } else { 0.0 };
                let ps = locate(
                    &mut cont, path, model, rest, b.segment, wa, b.w, a.stroke, b.stroke, u,
                )?;
                (ps, i + 1 < samples.len() && sufmin[i + 1] < u)
            } else if path.is_complete() && compliance > 0.0 {
                // All closed: only the wire stretches, F_t = F_closed + (u − u_closed)/c.
                let last = path.len() - 1;
                let u_last = samples[samples.len() - 1].stroke;
                let f = path.tension(last) + (u - u_last) / compliance;
                let c = path
                    .first_crossing(f)
                    .ok_or_else(|| too_high(model, path, f))?;
                (cont.state_at(path, c, f)?, false)
            } else {
                return Err(ModelError::request(
                    "--stroke",
                    if path.is_complete() {
                        format!(
                            "{} mm is beyond full closure: the wire path shortens by at most {} mm, and an inextensible wire ([wire] length_mm = 0) cannot be pulled further",
                            short(u),
                            short(top)
                        )
                    } else {
                        format!(
                            "{} mm is beyond the traced path, which reaches {} mm of stroke",
                            short(u),
                            short(top)
                        )
                    },
                ));
            };
            let mut state = chain.state(ps.f_app1_n, &ps.theta, ps.closed, &mut ev);
            state.multiple_equilibria = again;
            if !state.residuals.ok() {
                return Err(ModelError::unconverged_at(
                    format!(
                        "the state found misses the residual bounds: |ΔM| = {:.2e} N·mm (bound {:.2e}), contact = {:.2e} N·mm (bound {:.2e})",
                        state.residuals.moment_nmm,
                        state.residuals.moment_bound_nmm(),
                        state.residuals.contact_nmm,
                        state.residuals.contact_bound_nmm()
                    ),
                    FailedState::new(chain.phase, ps.f_app1_n, &ps.theta, ps.closed)
                        .with_residuals(state.residuals),
                ));
            }
            out.push(StrokePoint {
                stroke_mm: u,
                state,
            });
        }
        Ok(out)
    }
}

/// The stroke of the exact equilibrium at `w` of segment `seg` \[mm\].
fn stroke_on_segment(
    cont: &mut Continuation<'_, '_>,
    path: &Path,
    model: &crate::Model,
    rest: f64,
    seg: usize,
    w: f64,
) -> Result<f64> {
    let s = cont.point_on_segment(path, seg, w)?;
    let f = cont.tension_of(&s);
    Ok(stroke_mm(model, rest, &s.theta, f))
}

/// The largest stroke on segment `seg` between `lo` and `hi` of its arclength parameter,
/// by golden-section search (None when the interval is empty or a corrector fails).
#[allow(clippy::too_many_arguments)]
fn refine_peak(
    cont: &mut Continuation<'_, '_>,
    path: &Path,
    model: &crate::Model,
    rest: f64,
    seg: usize,
    lo: f64,
    hi: f64,
) -> Option<Sample> {
    if !(hi > lo) {
        return None;
    }
    let (w, u) = crate::roots::golden_max(
        |w| stroke_on_segment(cont, path, model, rest, seg, w),
        (lo, hi),
        crate::tolerance::SEGMENT_SEARCH,
        |_| false,
    )
    .ok()?;
    Some(Sample {
        segment: seg,
        w,
        stroke: u,
    })
}

/// The equilibrium of segment `seg` whose stroke is `target`, between `w_a` (stroke `ua`)
/// and `w_b` (stroke `ub`): Brent's method on w with the exact corrector at each trial.
#[allow(clippy::too_many_arguments)]
fn locate(
    cont: &mut Continuation<'_, '_>,
    path: &Path,
    model: &crate::Model,
    rest: f64,
    seg: usize,
    w_a: f64,
    w_b: f64,
    ua: f64,
    ub: f64,
    target: f64,
) -> Result<PathState> {
    let mut stroke_at = |w: f64| -> Result<f64> {
        Ok(stroke_on_segment(cont, path, model, rest, seg, w)? - target)
    };
    if ub <= target {
        // At the top of the stroke (within the refinement's rounding).
        return cont.point_on_segment(path, seg, w_b);
    }
    let w = crate::roots::brent(
        &mut stroke_at,
        crate::roots::Bracket::new(w_a, ua - target, w_b, ub - target),
        crate::tolerance::SEGMENT_ROOT,
        200,
    )?;
    cont.point_on_segment(path, seg, w)
}
