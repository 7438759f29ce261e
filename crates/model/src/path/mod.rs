//! The quasi-static equilibrium path: pseudo-arclength continuation from rest through
//! folds, with notches closing and reopening as events (docs/model.md §5, Decision
//! "Which equilibrium").
//!
//! Unknowns `y = (F_app1 / F_ref, θ_1, …, θ_n)`; the closed notches' angles are held at
//! θ_max and drop out of the system. For every open notch the residual is
//! `R_j = M_beam,j(θ_j) − M_j(F_app1, θ_1..θ_j)`, whose Jacobian in θ is lower triangular;
//! the continuation solves the bordered `(m+1) × (m+1)` systems densely.
//!
//! The traced path is stored as points joined by segments along which the tension `F_t`
//! is monotone: folds (extrema of `F_t`) and contact events are points of their own. A
//! force query is then a search over the points and one bracketed solve in a segment.
//!
//! ## References
//! H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue problems",
//! in *Applications of Bifurcation Theory*, Academic Press, 1977, pp. 359–384.
//! E. L. Allgower, K. Georg, *Introduction to Numerical Continuation Methods*, SIAM, 2003.

use crate::unconverged::{FailedState, Stop};
use serde::Serialize;

mod events;
mod guess;
mod locate;
mod rest;
mod retrace;
mod spare;
mod step;
mod system;
mod trace;

pub use spare::Spare;
pub use system::Continuation;

/// Floor of the tension ceiling of the trace \[N\] (the fixed ceiling of earlier versions):
/// a tube whose force scale is small is still traced up to here.
pub const FORCE_CEILING_FLOOR_N: f64 = 1e4;

/// Settings of the continuation (defaults documented on each field).
///
/// Tolerances come in pairs, an absolute floor (`*_nmm`, `*_n`) and a part relative to
/// the problem (`*_rel`), so that a solve at 10¹⁵ N asks no more digits than one at 1 N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSettings {
    /// First arclength step (scaled units: F/F_ref and rad). Default 0.02.
    pub step_initial: f64,
    /// Largest step. Default 0.5.
    pub step_max: f64,
    /// Smallest step before giving up. Default 1e-9.
    pub step_min: f64,
    /// Largest turn of the tangent per step \[rad\]. Default 0.4.
    pub max_turn_rad: f64,
    /// Largest ratio of a trial step's second Newton update to its first; a step whose
    /// corrector contracts more slowly is halved (it started outside the quadratic basin
    /// of the point it converged to, which may lie on a neighbouring branch closer than
    /// the step's reach: docs/model.md §5). Default 0.2; ∞ turns the test off.
    pub max_contraction: f64,
    /// A step whose tangent brings an open notch to its closure angle inside it ends on
    /// the closure (corrected with θ_j = θ_max) instead of stepping past it and locating
    /// the closure inside (docs/model.md §5). Default true; false steps past, as the
    /// tracer did before.
    pub aim_at_closures: bool,
    /// Largest excess of a trial step's chord angles to its end tangents over the angle
    /// between them \[rad\]: on an arc the chord lies between its end tangents, and a step
    /// whose chord does not (the corrector met another branch at nearly the same tension)
    /// is halved (docs/model.md §5). Default 0.04; ∞ turns the test off.
    pub max_chord_excess_rad: f64,
    /// A step whose cubic of the tension, from its ends' tensions and rates, has a
    /// maximum and a minimum inside (a snap-through the ends' rates do not show) is
    /// halved (docs/model.md §5). Default true; false halves only a step whose tension
    /// moved against its rates at both ends, as the tracer did before.
    pub fold_pairs_from_cubic: bool,
    /// A force query along a curve starts from its Hermite guess corrected by the errors
    /// of the queries before it on the same segment (extrapolated: docs/model.md §5), so
    /// that Newton converges in one update where it needed two. Default true; false
    /// starts every query from the plain guess, as before. The states found agree to the
    /// corrector's tolerance either way.
    pub guess_from_recent_queries: bool,
    /// A single loading query on a solver that has not traced its loading path
    /// ([`crate::Solver::loading`]) ends the trace at the query's tension when the state
    /// found there is proven the only equilibrium at that tension (docs/model.md §5):
    /// the same state, bit for bit, and no multiple equilibria, without the rest of the
    /// path. Default true; false always traces to full closure first.
    pub prove_single_queries: bool,
    /// Newton iterations per corrector. Default 10.
    pub newton_max_iter: usize,
    /// Moment residual the corrector reaches, absolute floor \[N·mm\]. Default 1e-11.
    /// The corrector stops at `max(tol_moment_nmm, tol_moment_rel · M_scale)`, with
    /// `M_scale` the moments present (see [`crate::Residuals`]): 100 times inside the
    /// acceptance bounds of docs/model.md §5.
    pub tol_moment_nmm: f64,
    /// Moment residual the corrector reaches, relative to the moments present. Default
    /// 1e-13 (≈ 450 ε: reachable in double precision at any load).
    pub tol_moment_rel: f64,
    /// Tension residual of a force query, absolute floor \[N\]. Default 1e-11. The
    /// query stops at `max(tol_force_n, tol_force_rel · |target|)`.
    pub tol_force_n: f64,
    /// Tension residual of a force query relative to the tension. Default 1e-13.
    pub tol_force_rel: f64,
    /// Steps before the trace is declared runaway. Default 50 000.
    pub max_steps: usize,
    /// A cap on the tension of the trace set by the caller \[N\] (e.g. a design search
    /// that needs no tension above its force limit). Default ∞. The trace stops, with
    /// notches still open, above `min(force_ceiling_n, max(FORCE_CEILING_FLOOR_N,
    /// force_ceiling_rel · F_ref))`, F_ref the model's force scale (the largest
    /// frictionless tension that closes one notch alone, [`crate::Model::force_scale_n`]).
    pub force_ceiling_n: f64,
    /// The tension ceiling in units of the force scale F_ref. Default 1e3: with friction
    /// (μ ≤ 1, wrap angles below Θ_max) full closure needs far less, so a path still open
    /// there does not close; the steps to reach it stay well below `max_steps`.
    pub force_ceiling_rel: f64,
    /// Total angle \[rad\] at which the trace stops once the tension exceeds every
    /// tension before it (so every force query up to there is answered). Default ∞.
    pub angle_ceiling_rad: f64,
}

impl Default for PathSettings {
    fn default() -> Self {
        PathSettings {
            step_initial: 0.02,
            step_max: 0.5,
            step_min: 1e-9,
            max_turn_rad: 0.4,
            max_contraction: 0.2,
            aim_at_closures: true,
            max_chord_excess_rad: 0.04,
            fold_pairs_from_cubic: true,
            guess_from_recent_queries: true,
            prove_single_queries: true,
            newton_max_iter: 10,
            tol_moment_nmm: 1e-11,
            tol_moment_rel: 1e-13,
            tol_force_n: 1e-11,
            tol_force_rel: 1e-13,
            max_steps: 50_000,
            force_ceiling_n: f64::INFINITY,
            force_ceiling_rel: 1e3,
            angle_ceiling_rad: f64::INFINITY,
        }
    }
}

impl PathSettings {
    /// Check every setting, naming the first one out of range
    /// (`ModelError::Request` with `what` = `PathSettings.<field>`).
    pub fn validate(&self) -> crate::Result<()> {
        let bad = |field: &str, value: String, rule: &str| {
            Err(crate::ModelError::request(
                format!("PathSettings.{field}"),
                format!("{value} {rule}"),
            ))
        };
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(self.step_max) {
            return bad(
                "step_max",
                self.step_max.to_string(),
                "must be a positive number",
            );
        }
        if !(positive(self.step_initial) && self.step_initial <= self.step_max) {
            return bad(
                "step_initial",
                self.step_initial.to_string(),
                "must be positive and at most step_max",
            );
        }
        if !(positive(self.step_min) && self.step_min <= self.step_initial) {
            return bad(
                "step_min",
                self.step_min.to_string(),
                "must be positive and at most step_initial",
            );
        }
        if !(positive(self.max_turn_rad) && self.max_turn_rad <= std::f64::consts::FRAC_PI_2) {
            return bad(
                "max_turn_rad",
                self.max_turn_rad.to_string(),
                "must lie in (0, π/2] rad",
            );
        }
        if !(1..=100).contains(&self.newton_max_iter) {
            return bad(
                "newton_max_iter",
                self.newton_max_iter.to_string(),
                "must lie in 1..=100",
            );
        }
        for (field, v) in [
            ("tol_moment_nmm", self.tol_moment_nmm),
            ("tol_moment_rel", self.tol_moment_rel),
            ("tol_force_n", self.tol_force_n),
            ("tol_force_rel", self.tol_force_rel),
            ("force_ceiling_rel", self.force_ceiling_rel),
        ] {
            if !positive(v) {
                return bad(field, v.to_string(), "must be a positive number");
            }
        }
        if !(1..=10_000_000).contains(&self.max_steps) {
            return bad(
                "max_steps",
                self.max_steps.to_string(),
                "must lie in 1..=10000000",
            );
        }
        for (field, v) in [
            ("max_contraction", self.max_contraction),
            ("max_chord_excess_rad", self.max_chord_excess_rad),
            ("force_ceiling_n", self.force_ceiling_n),
            ("angle_ceiling_rad", self.angle_ceiling_rad),
        ] {
            if !(v > 0.0) {
                return bad(field, v.to_string(), "must be positive (∞ for none)");
            }
        }
        Ok(())
    }
}

/// What happens at a stored point of the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", content = "notch", rename_all = "snake_case")]
pub enum PointKind {
    /// Zero force.
    Rest,
    /// A regular continuation step.
    Step,
    /// Notch j (0-based) closes here.
    Closure(usize),
    /// Notch j (0-based) reopens here.
    Reopen(usize),
    /// Local maximum of the tension (a limit point: snap-through under force control).
    FoldMax,
    /// Local minimum of the tension.
    FoldMin,
}

#[derive(Debug, Clone, Copy)]
struct PointData {
    f_app1: f64,
    f_t: f64,
    kind: PointKind,
    /// Closed notches leaving the point (bit j).
    closed: u64,
}

#[derive(Debug, Clone, Copy)]
struct SegData {
    /// Closed notches along the segment (bit j).
    closed: u64,
    /// Arclength parameter range `σ ∈ [0, h]`, `σ = t_a · (y − y_a)`.
    h: f64,
    /// dF_t/ds at the start along `t_a` and at the end along `t_b` \[N per unit
    /// arclength\]: with the end tensions, the cubic of F_t(σ) a force query inverts for
    /// its first guess.
    rates: [f64; 2],
}

/// Where a trace's continuation steps and chain evaluations went (one evaluation:
/// residuals and Jacobian of the chain at one configuration). docs/performance.md counts
/// the design search's paths with these.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TraceCounts {
    /// Steps accepted (whole, or up to an event inside them).
    pub accepted_steps: usize,
    /// Their evaluations: predictor, corrector, tangent.
    pub accepted_evaluations: usize,
    /// Steps tried and halved: the tangent turned too far, the correction left its reach
    /// or failed, two folds inside, a contact moment that rises and falls (or a notch
    /// found reopened) inside, an event that could not be located.
    pub rejected_steps: usize,
    /// Their evaluations, thrown away.
    pub rejected_evaluations: usize,
    /// Events stored: closures, reopenings, folds.
    pub events: usize,
    /// Evaluations of locating the events, their tangents and the switches there.
    pub event_evaluations: usize,
    /// The first trace turned back onto itself and the path was traced again with short
    /// steps (the counts are those of the trace kept; [`Path::evaluations`] has both).
    pub traced_twice: bool,
}

impl TraceCounts {
    fn accept(&mut self, evaluations: usize) {
        self.accepted_steps += 1;
        self.accepted_evaluations += evaluations;
    }

    fn reject(&mut self, evaluations: usize) {
        self.rejected_steps += 1;
        self.rejected_evaluations += evaluations;
    }

    fn event(&mut self, evaluations: usize) {
        self.events += 1;
        self.event_evaluations += evaluations;
    }
}

/// A traced equilibrium path of one chain (phase and material law).
#[derive(Debug, Clone)]
pub struct Path {
    n: usize,
    points: Vec<PointData>,
    thetas: Vec<f64>,
    segs: Vec<SegData>,
    tan_a: Vec<f64>,
    tan_b: Vec<f64>,
    runmax: Vec<f64>,
    sufmin: Vec<f64>,
    complete: bool,
    /// Why the tracer stopped before closure, if it failed on the way.
    pub(crate) stopped: Option<Stop>,
    /// Why the trace ended before closure without a failure (the tension ceiling, the
    /// tip tension turning negative, the angle ceiling).
    pub(crate) ended: Option<String>,
    /// The earlier point whose contact event the trace met again at the same state (the
    /// tracer went round a loop: `path/retrace.rs`); the trace ended there.
    pub(crate) looped: Option<usize>,
    steps: usize,
    evaluations: usize,
    counts: TraceCounts,
    /// Which finished path this is (each `finish` draws a new one; a clone keeps it): the
    /// force queries' stored guesses ([`guess`]) belong to one path.
    id: u64,
}

/// The last path id drawn ([`Path::id`]).
static PATH_IDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// Where the tension first reaches a target along the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Crossing {
    /// At stored point k.
    Point(usize),
    /// Inside segment k (between points k and k+1).
    Segment(usize),
    /// Beyond the last point, on the all-closed tail.
    Tail,
}

/// A located equilibrium: `F_app1`, every θ_j and the closed set.
#[derive(Debug, Clone, PartialEq)]
pub struct PathState {
    /// Tension at the tip \[N\].
    pub f_app1_n: f64,
    /// Angles θ_j \[rad\].
    pub theta: Vec<f64>,
    /// Closed notches (bit j).
    pub closed: u64,
}

/// A limit point of the tension along the path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fold {
    /// Tension at the fold \[N\].
    pub force_n: f64,
    /// Total angle there \[rad\].
    pub theta_rad: f64,
    /// Maximum (snap-through ahead under rising force) or minimum.
    pub maximum: bool,
    /// Index of the stored point.
    pub point: usize,
}

impl Path {
    fn with_capacity(n: usize, points: usize) -> Path {
        Path {
            n,
            points: Vec::with_capacity(points),
            thetas: Vec::with_capacity(points * n),
            segs: Vec::with_capacity(points),
            tan_a: Vec::with_capacity(points * (n + 1)),
            tan_b: Vec::with_capacity(points * (n + 1)),
            runmax: Vec::new(),
            sufmin: Vec::new(),
            complete: false,
            stopped: None,
            ended: None,
            looped: None,
            steps: 0,
            evaluations: 0,
            counts: TraceCounts::default(),
            id: 0,
        }
    }

    /// Drop every point after the first of largest tension (and the segments past it):
    /// the part of a path that turned back (`path/retrace.rs`); the end reason goes with it.
    fn cut_at_record(&mut self) {
        let top = self.max_tension();
        if let Some(k) = self.points.iter().position(|p| p.f_t >= top) {
            self.cut_after(k);
        }
    }

    /// Keep the points up to `k` (not complete, not ended: the caller says why).
    fn cut_after(&mut self, k: usize) {
        let n = self.n;
        self.points.truncate(k + 1);
        self.thetas.truncate((k + 1) * n);
        self.segs.truncate(k);
        self.tan_a.truncate(k * (n + 1));
        self.tan_b.truncate(k * (n + 1));
        self.ended = None;
        self.complete = false;
        self.finish();
    }

    /// Running maximum and suffix minimum of the tension over the points.
    pub(crate) fn finish(&mut self) {
        self.id = PATH_IDS.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        let np = self.points.len();
        self.runmax = Vec::with_capacity(np);
        let mut m = f64::NEG_INFINITY;
        for p in &self.points {
            m = m.max(p.f_t);
            self.runmax.push(m);
        }
        self.sufmin = vec![0.0; np];
        let mut m = f64::INFINITY;
        for k in (0..np).rev() {
            m = m.min(self.points[k].f_t);
            self.sufmin[k] = m;
        }
    }

    /// Number of stored points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Never empty: the rest point is always stored.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Chain evaluations the trace needed.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// Where the trace's steps and chain evaluations went (the rest of
    /// [`Path::evaluations`]: the start, reloads after rejected steps, switches at events
    /// due at the current point, and a first trace that turned back; a trace stopped on a
    /// failure counts up to its last whole step).
    pub fn counts(&self) -> TraceCounts {
        self.counts
    }

    /// Continuation steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// True when traced up to the all-closed tail (every later tension is reached once).
    pub fn is_complete(&self) -> bool {
        self.complete
    }

    /// Why the trace stopped early, when the tracer failed on the way (the path up to
    /// there is valid; `multiple_equilibria` and snap-throughs cover that part only).
    pub fn stopped(&self) -> Option<&str> {
        self.stopped.as_ref().map(|s| s.message.as_str())
    }

    /// The chain's state where the trace stopped on a failure, when the failure had one.
    pub fn stopped_state(&self) -> Option<&FailedState> {
        self.stopped.as_ref().and_then(|s| s.state.as_deref())
    }

    /// Why the trace ended before full closure without a failure (the tension ceiling of
    /// the settings, the tip tension turning negative, the angle ceiling); `None` for a
    /// complete path or one that [stopped](Path::stopped) on a failure.
    pub fn ended(&self) -> Option<&str> {
        self.ended.as_deref()
    }

    /// Tension at point k \[N\].
    pub fn tension(&self, k: usize) -> f64 {
        self.points[k].f_t
    }

    /// `F_app1` at point k \[N\].
    pub fn f_app1(&self, k: usize) -> f64 {
        self.points[k].f_app1
    }

    /// Kind of point k.
    pub fn kind(&self, k: usize) -> PointKind {
        self.points[k].kind
    }

    /// Angles at point k.
    pub fn theta(&self, k: usize) -> &[f64] {
        &self.thetas[k * self.n..(k + 1) * self.n]
    }

    /// The cubic Hermite interpolation of the angles θ_j \[rad\] of segment `k` (between
    /// stored points k and k+1) at `w ∈ [0, 1]` of its arclength, from its end points and
    /// tangents, into `out`: an estimate between two stored points, not an equilibrium
    /// (for choosing where to search the path; [`crate::LoadingProbe::on_segment`] gives
    /// the exact state).
    pub fn interpolated_theta(&self, k: usize, w: f64, out: &mut [f64]) {
        let (n, dim) = (self.n, self.n + 1);
        let (ta, tb) = (
            &self.tan_a[k * dim..(k + 1) * dim],
            &self.tan_b[k * dim..(k + 1) * dim],
        );
        let h = self.segs[k].h;
        let scale_b = locate::end_slope_scale(ta, tb);
        let [h00, h10, h01, h11] = locate::hermite_weights(w.clamp(0.0, 1.0));
        let (a, b) = (self.theta(k), self.theta(k + 1));
        for i in 0..n {
            out[i] = h00 * a[i] + h10 * h * ta[1 + i] + h01 * b[i] + h11 * h * tb[1 + i] * scale_b;
        }
    }

    /// Closed set leaving point k (that of segment k).
    pub fn closed_after(&self, k: usize) -> u64 {
        self.points[k].closed
    }

    /// Closed set at point k itself: a closure point already counts its notch as closed.
    pub fn closed_at(&self, k: usize) -> u64 {
        match self.points[k].kind {
            PointKind::Reopen(j) => self.closed_after(k) | 1 << j,
            _ => self.closed_after(k),
        }
    }

    /// Every limit point of the tension, in path order: the stored local extrema of F_t
    /// (smooth folds and corners at contact events alike; segments are monotone).
    pub fn folds(&self) -> Vec<Fold> {
        let np = self.points.len();
        (1..np)
            .filter_map(|k| {
                let f = self.points[k].f_t;
                let before = self.points[k - 1].f_t;
                let after = if k + 1 < np {
                    self.points[k + 1].f_t
                } else if self.complete {
                    f64::INFINITY
                } else {
                    return None;
                };
                let maximum = f > before && f > after;
                let minimum = f < before && f < after;
                (maximum || minimum).then(|| Fold {
                    force_n: f,
                    theta_rad: self.theta(k).iter().sum(),
                    maximum,
                    point: k,
                })
            })
            .collect()
    }

    /// Total angle `Θ = Σ θ_j` at point k \[rad\].
    pub fn total_angle(&self, k: usize) -> f64 {
        self.theta(k).iter().sum()
    }

    /// First point whose total angle reaches `target_rad`, if any.
    pub fn first_point_reaching(&self, target_rad: f64) -> Option<usize> {
        (0..self.points.len()).find(|&k| self.total_angle(k) >= target_rad)
    }

    /// Angles inside segment k (between points k and k+1) at `w ∈ [0, 1]` by the cubic
    /// Hermite interpolation of the segment (no solve: for dense sampling along the path,
    /// e.g. envelope checks), written into `theta` (length n).
    pub fn interpolate_theta(&self, k: usize, w: f64, theta: &mut [f64]) {
        let n = self.n;
        let dim = n + 1;
        let ta = &self.tan_a[k * dim..(k + 1) * dim];
        let tb = &self.tan_b[k * dim..(k + 1) * dim];
        let dot: f64 = ta.iter().zip(tb).map(|(a, b)| a * b).sum();
        let scale_b = if dot.abs() > 1e-3 { 1.0 / dot } else { 0.0 };
        let h = self.segs[k].h;
        let (w2, w3) = (w * w, w * w * w);
        let h00 = 2.0 * w3 - 3.0 * w2 + 1.0;
        let h10 = w3 - 2.0 * w2 + w;
        let h01 = -2.0 * w3 + 3.0 * w2;
        let h11 = w3 - w2;
        let (a, b) = (self.theta(k), self.theta(k + 1));
        let closed = self.segs[k].closed;
        for j in 0..n {
            theta[j] = if closed >> j & 1 == 1 {
                a[j]
            } else {
                h00 * a[j] + h10 * h * ta[1 + j] + h01 * b[j] + h11 * h * tb[1 + j] * scale_b
            };
        }
    }

    /// Largest tension at the points before point k \[N\].
    pub fn max_tension_before(&self, k: usize) -> f64 {
        if k == 0 {
            f64::NEG_INFINITY
        } else {
            self.runmax[k - 1]
        }
    }

    /// Largest tension on the traced part \[N\].
    pub fn max_tension(&self) -> f64 {
        *self.runmax.last().unwrap_or(&0.0)
    }

    /// First up-crossing of `target` along the path from rest (force control).
    pub fn first_crossing(&self, target: f64) -> Option<Crossing> {
        if target <= self.points[0].f_t {
            return Some(Crossing::Point(0));
        }
        // runmax is non-decreasing: the first point at or above the target.
        let k = self.runmax.partition_point(|&m| m < target);
        if k >= self.points.len() {
            return if self.complete {
                Some(Crossing::Tail)
            } else {
                None
            };
        }
        if self.points[k].f_t == target {
            Some(Crossing::Point(k))
        } else {
            Some(Crossing::Segment(k - 1))
        }
    }

    /// True when the tension returns below `target` after the crossing (several equilibria).
    pub fn crosses_again_after(&self, c: Crossing, target: f64) -> bool {
        let next = match c {
            Crossing::Point(k) => k + 1,
            Crossing::Segment(k) => k + 1,
            Crossing::Tail => return false,
        };
        next < self.sufmin.len() && self.sufmin[next] < target
    }

    /// Going back from a state in segment/point `from` towards rest, the last crossing of
    /// `target`: the largest point index k ≤ `from_point` with `F_t ≤ target`
    /// and the crossing right after it (unloading, docs/model.md §5).
    pub fn last_crossing_before(&self, from: Crossing, target: f64) -> Option<Crossing> {
        let start = match from {
            Crossing::Point(k) => k,
            Crossing::Segment(k) => k,
            Crossing::Tail => self.points.len() - 1,
        };
        for k in (0..=start).rev() {
            let f = self.points[k].f_t;
            if f <= target {
                if f == target {
                    return Some(Crossing::Point(k));
                }
                if k + 1 == self.points.len() {
                    // Between the last point and a peak on the all-closed tail.
                    return Some(Crossing::Tail);
                }
                return Some(Crossing::Segment(k));
            }
        }
        None
    }

    /// True when the tension rises above `target` somewhere before point k (another
    /// equilibrium earlier on the path).
    pub fn exceeds_before(&self, c: Crossing, target: f64) -> bool {
        let k = match c {
            Crossing::Point(k) | Crossing::Segment(k) => k,
            Crossing::Tail => self.points.len(),
        };
        k > 0 && self.runmax[k - 1] > target
    }
}
