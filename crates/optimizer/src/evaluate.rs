//! One candidate design through the forward model: trace its loading path, find the force
//! that reaches the target angle, measure the lumen envelope up to that force, and turn
//! everything into constraints `g ≤ 0` and an objective. A candidate the model refuses or
//! cannot solve is an infeasible evaluation, never an abort.

use serde::Serialize;
use sidenotch_model::{Instrument, Model, PathSettings, PointKind, Solver};

use crate::envelope::{Envelope, envelope};
use crate::layout::Layout;
use crate::problem::{DesignProblem, Objective};

/// Value given to every constraint of a candidate the model cannot build or solve.
pub const FAILED: f64 = 10.0;

/// Angle tolerance of the check that the force reaches the target \[rad\] (1e-7 rad is
/// 6e-6°).
pub const REACH_TOL_RAD: f64 = 1e-7;

/// Where the force query at the reach force falls short of the target, the check asks once
/// more at this many force tolerances above it (`F (1 + 100 tol_force_rel)`: 10⁻⁶ of the
/// force in the exploration, 10⁻¹¹ in full), or at the traced path's highest tension where
/// that is lower. The query meets the tension only to its
/// tolerance, and where the tension is nearly flat in the angle that moves Θ by far more
/// than [`REACH_TOL_RAD`]: the exploration reported 343 of the default search's 28 672
/// candidates as not reaching the target that the full evaluation and a trace with short
/// steps reach (docs/design.md).
pub const REACH_RETRY_TOLERANCES: f64 = 100.0;

/// The trace stops at this multiple of the force limit.
pub const FORCE_CEILING: f64 = 1.5;

/// Relative separation of consecutive closing forces a tip-first pattern must keep.
pub const ORDER_MARGIN: f64 = 0.01;

/// What the forward model says about one candidate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Responses {
    /// Θ_max = Σ L_j / l_c,j (Eq. 44) \[rad\].
    pub theta_max_rad: f64,
    /// Bending length Σ (L_j + h_j) \[mm\].
    pub length_mm: f64,
    /// Strain at closure of every notch.
    pub closure_strain: Vec<f64>,
    /// Smallest loading force whose state reaches the target \[N\], if reached below the
    /// force ceiling of the trace ([`FORCE_CEILING`] × the force limit).
    pub force_n: Option<f64>,
    /// The force when reached, else a continuous stand-in above the ceiling that falls as
    /// the traced angle nears the target (for the search) \[N\].
    pub force_merit_n: f64,
    /// The target is passed by a snap-through.
    pub snap: bool,
    /// Θ at the end of the loading considered: the target when reached, else Θ at the
    /// force limit (or at the end of the traced path) \[rad\].
    pub theta_end_rad: f64,
    /// Envelope from rest to the force (or to the force limit when not reached).
    pub envelope: Envelope,
    /// Largest outer-fibre strain at the target state (or at the end state).
    pub peak_strain: f64,
    /// Quasi-static force at which each notch first closes \[N\] (∞: not before the
    /// ceiling).
    pub closing_force_n: Vec<f64>,
}

/// One evaluated candidate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// Notch count.
    pub n: usize,
    /// Dimensions \[mm\] (layout order).
    pub x: Vec<f64>,
    /// Forward-model responses (absent when the model failed).
    pub responses: Option<Responses>,
    /// Constraint values, normalised, feasible when ≤ 0 (names: [`constraint_names`]).
    pub g: Vec<f64>,
    /// Objective values, normalised, in the order of [`Objective::ALL`].
    pub objectives: [f64; 3],
    /// Why the model failed, if it did.
    pub failure: Option<String>,
}

impl Evaluation {
    /// Largest constraint value (≤ 0: feasible).
    pub fn violation(&self) -> f64 {
        self.g.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    }

    /// Sum of the positive constraint values.
    pub fn total_violation(&self) -> f64 {
        self.g.iter().map(|v| v.max(0.0)).sum()
    }

    /// True when every constraint holds.
    pub fn feasible(&self) -> bool {
        self.failure.is_none() && self.g.iter().all(|&v| v <= 0.0)
    }

    /// The normalised value of objective `o`.
    pub fn objective(&self, o: Objective) -> f64 {
        self.objectives[Objective::ALL.iter().position(|&a| a == o).unwrap_or(0)]
    }
}

/// Names of the constraints of an n-notch design, in the order of [`Evaluation::g`].
pub fn constraint_names(problem: &DesignProblem, n: usize) -> Vec<String> {
    let mut v: Vec<String> = ["angle_capacity", "force", "envelope", "length"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    if problem.max_overbend_rad.is_some() {
        v.push("overbend".into());
    }
    v.extend((1..=n).map(|j| format!("closure_strain_{j}")));
    if problem.tip_first {
        v.extend((1..n).map(|j| format!("tip_first_{j}")));
    }
    v
}

/// How many constraints an n-notch design has (the length of [`constraint_names`]).
pub fn constraint_count(problem: &DesignProblem, n: usize) -> usize {
    4 + usize::from(problem.max_overbend_rad.is_some())
        + n
        + if problem.tip_first {
            n.saturating_sub(1)
        } else {
            0
        }
}

/// Evaluates candidates of one problem (shared by every thread).
#[derive(Debug, Clone)]
pub struct Evaluator<'p> {
    problem: &'p DesignProblem,
    settings: PathSettings,
    refine_window_mm: (f64, f64),
}

/// Residual of the exploration's corrector relative to the moments (and the force
/// queries' relative to the tension).
pub const EXPLORE_TOL_REL: f64 = 1e-8;

/// Largest turn of the tangent per step of the exploration's tracer \[rad\] (0.4 in
/// full). With a contact event met again seen as a loop, an angle that peaks inside a
/// step found there, and steps that hide a fold pair or leave the arc of their end
/// tangents halved, turns of 0.8 rad and steps twice as long change no force to the
/// target on the default search's candidates (docs/performance.md).
pub const EXPLORE_TURN_RAD: f64 = 0.8;

/// Factor on the full evaluation's first and largest steps in the exploration.
pub const EXPLORE_STEP_SCALE: f64 = 2.0;

/// Share of the lumen above which the exploration refines the envelope.
pub const EXPLORE_REFINE_SHARE: f64 = 0.85;

impl<'p> Evaluator<'p> {
    /// An evaluator of `problem`.
    pub fn new(problem: &'p DesignProblem) -> Self {
        let settings = PathSettings {
            force_ceiling_n: FORCE_CEILING * problem.max_force_n,
            // Tip-first patterns need every closing force; otherwise stop at the target.
            angle_ceiling_rad: if problem.tip_first {
                f64::INFINITY
            } else {
                problem.target_rad
            },
            ..PathSettings::default()
        };
        Evaluator {
            problem,
            settings,
            refine_window_mm: (0.0, f64::INFINITY),
        }
    }

    /// The evaluator for the global exploration: the envelope is refined only for
    /// candidates whose sampled envelope lies between [`EXPLORE_REFINE_SHARE`] of the
    /// lumen and the lumen (elsewhere the largest stored point, a lower bound, ranks the
    /// candidate: well inside, or already outside; every candidate the refinement starts
    /// from is evaluated again in full).
    ///
    /// Its corrector stops at [`EXPLORE_TOL_REL`] of the moments present (10⁻¹³ in full):
    /// the exploration only ranks candidates, and the last digits cost 12 % of a path's
    /// evaluations. Its steps are [`EXPLORE_STEP_SCALE`] times the full evaluation's and
    /// may turn by [`EXPLORE_TURN_RAD`]: 13–16 % fewer evaluations again
    /// (docs/performance.md). Apply it once, to an evaluator with the full settings.
    pub fn for_exploration(mut self) -> Self {
        let d = self.problem.lumen_mm;
        self.refine_window_mm = (EXPLORE_REFINE_SHARE * d, d);
        self.settings.tol_moment_rel = self.settings.tol_moment_rel.max(EXPLORE_TOL_REL);
        self.settings.tol_force_rel = self.settings.tol_force_rel.max(EXPLORE_TOL_REL);
        self.settings.max_turn_rad = self.settings.max_turn_rad.max(EXPLORE_TURN_RAD);
        self.settings.step_max *= EXPLORE_STEP_SCALE;
        self.settings.step_initial *= EXPLORE_STEP_SCALE;
        self
    }

    /// The evaluator with other continuation settings (the ceilings are kept).
    pub fn with_path_settings(mut self, settings: PathSettings) -> Self {
        self.settings = PathSettings {
            force_ceiling_n: self.settings.force_ceiling_n,
            angle_ceiling_rad: self.settings.angle_ceiling_rad,
            ..settings
        };
        self
    }

    /// The continuation settings of every evaluation.
    pub fn path_settings(&self) -> PathSettings {
        self.settings
    }

    /// The problem.
    pub fn problem(&self) -> &'p DesignProblem {
        self.problem
    }

    /// The instrument of dimensions `x` of `layout` (an error where they are not a valid
    /// instrument).
    pub fn instrument(&self, layout: &Layout, x: &[f64]) -> sidenotch_model::Result<Instrument> {
        self.problem
            .base
            .to_builder()
            .notches(layout.notches(x))
            .build()
    }

    /// Evaluate the candidate of dimensions `x` \[mm\].
    pub fn evaluate(&self, layout: &Layout, x: &[f64]) -> Evaluation {
        let n = layout.n;
        let fail = |why: String| Evaluation {
            n,
            x: x.to_vec(),
            responses: None,
            g: vec![FAILED; constraint_count(self.problem, n)],
            objectives: [FAILED; 3],
            failure: Some(why),
        };
        let inst = match self.instrument(layout, x) {
            Ok(inst) => inst,
            Err(e) => return fail(e.to_string()),
        };
        match self.responses(inst.model(), layout, x) {
            Ok(r) => {
                let (g, objectives) = self.constraints(layout, x, &r);
                Evaluation {
                    n,
                    x: x.to_vec(),
                    responses: Some(r),
                    g,
                    objectives,
                    failure: None,
                }
            }
            Err(e) => fail(e.to_string()),
        }
    }

    fn responses(
        &self,
        model: &Model,
        layout: &Layout,
        x: &[f64],
    ) -> sidenotch_model::Result<Responses> {
        let p = self.problem;
        let n = model.len();
        let target = p.target_rad;
        let ceiling = self.settings.force_ceiling_n;
        let mut solver = Solver::with_settings(model, self.settings)?;
        let reach = solver.force_to_reach(target)?;
        let mut probe = solver.loading_probe()?;
        let path = probe.path();
        let highest = path.max_tension();
        // The loading states from rest up to the force that reaches the target.
        let (force_n, snap, end_force) = match &reach {
            Some(r) => {
                // The forward model's own force query confirms the angle is reached.
                let f_check = if r.snap {
                    r.force_n * (1.0 + 1e-9)
                } else {
                    r.force_n
                };
                // Within the corrector's tolerance (the angle-constrained solve and this force
                // query meet the same equations from two sides); where the tension is nearly
                // flat, a little above the reach force, at most at the traced path's highest
                // tension (the path ends at the target: beyond it a query confirms nothing,
                // and where the tension peaks just past the target, its peak does).
                let at = |theta: &[f64]| theta.iter().sum::<f64>() >= target - REACH_TOL_RAD;
                let reached = if at(&probe.theta_at(f_check)?) {
                    Some(f_check)
                } else {
                    let retry = (f_check
                        * (1.0 + REACH_RETRY_TOLERANCES * self.settings.tol_force_rel))
                        .min(highest);
                    (retry > f_check)
                        .then(|| probe.theta_at(retry).ok().filter(|t| at(t)).map(|_| retry))
                        .flatten()
                };
                if let Some(f_check) = reached {
                    (Some(r.force_n), r.snap, f_check)
                } else {
                    (None, false, p.max_force_n.min(highest))
                }
            }
            None => (None, false, p.max_force_n.min(highest)),
        };
        let end_theta = probe.theta_at(end_force)?;
        let env = envelope(
            model,
            &mut probe,
            end_force,
            &end_theta,
            p.envelope,
            self.refine_window_mm,
        );
        let path = probe.path();
        let theta_end: f64 = path.total_angle(path.len() - 1);
        let force_merit_n = match force_n {
            Some(f) => f,
            None => ceiling * (1.0 + ((target - theta_end) / target).max(0.0)),
        };
        let at_target: Vec<f64> = match (&reach, force_n) {
            (Some(r), Some(_)) => r.theta.clone(),
            _ => end_theta.clone(),
        };
        let peak_strain = (0..n)
            .map(|j| model.notches[j].peak_strain(at_target[j]))
            .fold(0.0, f64::max);
        let closure_strain = model
            .notches
            .iter()
            .map(|nm| nm.peak_strain(nm.theta_max))
            .collect();
        let mut closing_force_n = vec![f64::INFINITY; n];
        for k in 0..path.len() {
            if let PointKind::Closure(j) = path.kind(k)
                && closing_force_n[j].is_infinite()
            {
                closing_force_n[j] = path.tension(k).max(path.max_tension_before(k));
            }
        }
        Ok(Responses {
            theta_max_rad: model.theta_max_total(),
            length_mm: layout.length_mm(x),
            closure_strain,
            force_n,
            force_merit_n,
            snap,
            theta_end_rad: end_theta.iter().sum(),
            envelope: env,
            peak_strain,
            closing_force_n,
        })
    }

    /// Normalised constraints and objectives of the responses.
    fn constraints(&self, layout: &Layout, x: &[f64], r: &Responses) -> (Vec<f64>, [f64; 3]) {
        let p = self.problem;
        let n = layout.n;
        let mut g = Vec::with_capacity(4 + 2 * n);
        g.push((p.target_rad - r.theta_max_rad) / p.target_rad);
        g.push((r.force_merit_n - p.max_force_n) / p.max_force_n);
        g.push((r.envelope.measure(p.envelope) - p.lumen_mm) / p.lumen_mm);
        g.push((r.length_mm - p.max_length_mm) / p.max_length_mm);
        if let Some(o) = p.max_overbend_rad {
            g.push((r.theta_max_rad - p.target_rad - o) / p.target_rad);
        }
        for &e in &r.closure_strain {
            g.push((e - p.strain_limit) / p.strain_limit);
        }
        if p.tip_first {
            // A notch not closed before the ceiling gets a stand-in force above it that
            // grows as its angle stays short of closure.
            let ceiling = self.settings.force_ceiling_n;
            let close: Vec<f64> = r
                .closing_force_n
                .iter()
                .enumerate()
                .map(|(j, &f)| {
                    if f.is_finite() {
                        f
                    } else {
                        ceiling * (2.0 + j as f64 / n as f64)
                    }
                })
                .collect();
            for j in 0..n.saturating_sub(1) {
                g.push((close[j] * (1.0 + ORDER_MARGIN) - close[j + 1]) / p.max_force_n);
            }
        }
        let _ = x;
        let objectives = [
            r.force_merit_n / p.max_force_n,
            r.length_mm / p.max_length_mm,
            r.peak_strain / p.strain_limit,
        ];
        (g, objectives)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::DepthRange;
    use crate::problem::BaseMaterial;

    /// The problem of `sidenotch-design --target 180deg --lumen 12mm`.
    fn default_problem() -> DesignProblem {
        let base = crate::problem::base_instrument(
            2.3,
            2.0,
            &BaseMaterial::Preset("niti-annealed".into()),
            0.2,
        )
        .expect("the default tube");
        DesignProblem::new(std::f64::consts::PI, 12.0, base)
    }

    #[test]
    fn the_exploration_ranks_with_the_full_evaluation_s_numbers() {
        let p = default_problem();
        let full = Evaluator::new(&p);
        // The envelope refined everywhere, as in full: only the tolerances and the turn
        // limit differ.
        let explore = Evaluator {
            refine_window_mm: (0.0, f64::INFINITY),
            ..full.clone().for_exploration()
        };
        let (fs, es) = (full.path_settings(), explore.path_settings());
        assert_eq!(es.tol_moment_rel, EXPLORE_TOL_REL);
        assert!(fs.tol_moment_rel < EXPLORE_TOL_REL);
        assert_eq!(es.max_turn_rad, EXPLORE_TURN_RAD);
        assert!(fs.max_turn_rad < EXPLORE_TURN_RAD);
        assert_eq!(es.step_max, EXPLORE_STEP_SCALE * fs.step_max);
        assert_eq!(es.force_ceiling_n, fs.force_ceiling_n);
        for name in ["sample-1", "sample-2", "sample-3", "sample-4"] {
            let s = sidenotch_model::samples::instrument(name).expect("sample");
            let n = s.notches().len();
            let layout = Layout::new(&p, n, DepthRange::of(&p).expect("depths"));
            let x = Layout::x_of(s.notches());
            let (a, b) = (full.evaluate(&layout, &x), explore.evaluate(&layout, &x));
            assert_eq!(a.feasible(), b.feasible(), "{name}");
            for (ga, gb) in a.g.iter().zip(&b.g) {
                assert!((ga - gb).abs() <= 1e-6, "{name}: {:?} vs {:?}", a.g, b.g);
            }
            for (oa, ob) in a.objectives.iter().zip(&b.objectives) {
                assert!((oa - ob).abs() <= 1e-6 * oa.abs().max(1.0), "{name}");
            }
        }
    }

    #[test]
    fn the_constraint_count_is_that_of_the_names_and_of_every_evaluation() {
        let mut p = default_problem();
        for (overbend, tip_first) in [(None, false), (Some(0.3), false), (Some(0.3), true)] {
            p.max_overbend_rad = overbend;
            p.tip_first = tip_first;
            for n in [1, 4, 7] {
                assert_eq!(constraint_count(&p, n), constraint_names(&p, n).len());
            }
            let layout = Layout::new(&p, 6, DepthRange::of(&p).expect("depths"));
            let s = sidenotch_model::samples::instrument("sample-2").expect("sample");
            let e = Evaluator::new(&p).evaluate(&layout, &Layout::x_of(s.notches()));
            assert_eq!(e.g.len(), constraint_count(&p, 6), "{:?}", e.failure);
            // Dimensions no instrument has: every constraint at the failure value.
            let bad = vec![-1.0; layout.dim()];
            let f = Evaluator::new(&p).evaluate(&layout, &bad);
            assert!(f.failure.is_some());
            assert_eq!(f.g, vec![FAILED; constraint_count(&p, 6)]);
        }
    }

    /// Where the tension is nearly flat at the target, the exploration's force query at the
    /// reach force (to 10⁻⁸ of the tension) falls short of the target by more than
    /// [`REACH_TOL_RAD`]; asked again a little above it, it reaches the target. Over the
    /// first 512 exploration candidates of 4 notches (one such candidate, 397, before the
    /// retry; 99 reach the target),
    /// the exploration finds the force to the target exactly where the full evaluation does,
    /// and the same force.
    #[test]
    fn the_exploration_finds_the_force_to_the_target_where_the_full_evaluation_does() {
        let p = default_problem();
        let (full, explore) = (Evaluator::new(&p), Evaluator::new(&p).for_exploration());
        let layout = Layout::new(&p, 4, DepthRange::of(&p).expect("depths"));
        let force = |e: &Evaluation| e.responses.as_ref().and_then(|r| r.force_n);
        let mut found = 0;
        for (i, (z, _)) in crate::explore::points(&layout, 4, 512, 1)
            .iter()
            .enumerate()
        {
            let x = layout.to_x(z);
            let (a, b) = (full.evaluate(&layout, &x), explore.evaluate(&layout, &x));
            match (force(&a), force(&b)) {
                (Some(fa), Some(fb)) => {
                    assert!(
                        (fa - fb).abs() <= 1e-6 * fa,
                        "candidate {i}: {fa} N vs {fb} N"
                    );
                    found += 1;
                }
                (None, None) => {}
                (fa, fb) => panic!("candidate {i}: full {fa:?} N, exploration {fb:?} N"),
            }
        }
        assert!(found > 50, "{found} of 512 candidates reach the target");
    }

    /// A candidate of the default search whose tension peaks 4.3·10⁻⁷ N above the force
    /// that bends it to 180°, where its traced path ends (the angle ceiling): the force
    /// query at the reach force falls short by 4.9·10⁻⁷ rad, and the second query, above
    /// the peak, lay beyond the path. It is asked at the peak instead, and finds the force
    /// the full evaluation finds.
    #[test]
    fn a_reach_just_below_the_path_s_last_peak_is_confirmed_at_the_peak() {
        let p = default_problem();
        let layout = Layout::new(&p, 6, DepthRange::of(&p).expect("depths"));
        let x = [
            2.082681511,
            2.14302526,
            2.112153019,
            2.099844259,
            2.13476206,
            2.137073324,
            0.691404705,
            1.69523788,
            2.24104882,
            2.144376231,
            0.663947682,
            0.929430904,
            1.598030806,
            0.744989395,
            1.438187242,
            1.211311698,
            0.743602395,
            1.854414523,
        ];
        let force = |e: Evaluator<'_>| e.evaluate(&layout, &x).responses.and_then(|r| r.force_n);
        let full = force(Evaluator::new(&p)).expect("the full evaluation reaches 180°");
        let explore = force(Evaluator::new(&p).for_exploration()).expect("so does the exploration");
        assert!((full - 0.99571838).abs() < 1e-7, "{full} N");
        assert!(
            (explore - full).abs() <= 1e-8 * full,
            "{explore} N vs {full} N"
        );
    }
}
