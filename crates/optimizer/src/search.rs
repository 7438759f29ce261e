//! The design search: presolve (depth range, necessary conditions), global exploration
//! of every notch count, SQP refinement of the best designs with constraint back-off,
//! Monte Carlo yield, and the choice of the design; the Pareto front on request.

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{DesignError, Result};
use crate::evaluate::{Evaluation, Evaluator, constraint_names};
use crate::explore::{Origin, Sample, explore};
use crate::layout::{DepthRange, Layout, lever_mm};
use crate::observer::{Counter, Observer};
use crate::pareto::front;
use crate::problem::{Checked, DesignProblem, Objective};
use crate::robust::{YieldEstimate, monte_carlo};
use crate::sqp::{SqpSettings, SqpStatus, SqpStep, refine};

/// One evaluated design, for the evaluation table.
#[derive(Debug, Clone)]
pub struct Record {
    /// Where it comes from.
    pub origin: Origin,
    /// Index of its layout.
    pub layout: usize,
    /// Its evaluation (dimensions inside).
    pub evaluation: Evaluation,
}

/// A refined design.
#[derive(Debug, Clone, Serialize)]
pub struct Finalist {
    /// Notch count.
    pub n: usize,
    /// Index of its layout.
    #[serde(skip)]
    pub layout: usize,
    /// Point of the unit box.
    #[serde(skip)]
    pub z: Vec<f64>,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// Back-off used in the last refinement \[standard deviations\].
    pub backoff: f64,
    /// Why the last refinement stopped.
    pub status: SqpStatus,
    /// Iterations of the refinements.
    pub history: Vec<SqpStep>,
    /// Yield under EDM errors (when a tolerance is set).
    pub yield_estimate: Option<YieldEstimate>,
}

/// Everything the search found.
#[derive(Debug, Clone)]
pub struct DesignOutcome {
    /// Depth range searched.
    pub depth: DepthRange,
    /// The boxes of every notch count.
    pub layouts: Vec<Layout>,
    /// The chosen design (index into `finalists`).
    pub chosen: usize,
    /// Every refined design.
    pub finalists: Vec<Finalist>,
    /// Every evaluation recorded (exploration, SQP trial points, Monte Carlo parts);
    /// finite-difference points are counted, not recorded.
    pub records: Vec<Record>,
    /// Indices into `records` of the Pareto front (when asked).
    pub pareto: Option<Vec<usize>>,
    /// Evaluations of the forward model in all.
    pub evaluations: u64,
    /// Wall time \[s\].
    pub seconds: f64,
    /// Threads used.
    pub threads: usize,
    /// Why the chosen design was chosen, in words.
    pub choice: String,
    /// Wall time and evaluations of every stage \[s\].
    pub stages: Vec<StageTiming>,
}

/// Wall time and evaluations of one stage of the search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageTiming {
    /// Stage name (`explore`, `refine`).
    pub stage: String,
    /// Wall time \[s\].
    pub seconds: f64,
    /// Forward-model evaluations.
    pub evaluations: u64,
}

impl DesignOutcome {
    /// The chosen design.
    pub fn design(&self) -> &Finalist {
        &self.finalists[self.chosen]
    }
}

/// Ordering key: feasible designs by objective, then infeasible ones by violation.
fn rank(e: &Evaluation, w: &[f64; 3]) -> (u8, f64) {
    if e.feasible() {
        (0, e.objectives.iter().zip(w).map(|(a, b)| a * b).sum())
    } else if e.failure.is_none() {
        (1, e.total_violation())
    } else {
        (2, 0.0)
    }
}

fn better(a: &Evaluation, b: &Evaluation, w: &[f64; 3]) -> bool {
    let (ra, rb) = (rank(a, w), rank(b, w));
    ra.0 < rb.0 || (ra.0 == rb.0 && ra.1 < rb.1)
}

/// Weights of a single objective.
pub fn weights_of(o: Objective) -> [f64; 3] {
    let mut w = [0.0; 3];
    w[Objective::ALL.iter().position(|&a| a == o).unwrap_or(0)] = 1.0;
    w
}

/// Necessary conditions that need no simulation, with the amount each misses by.
fn presolve(problem: &DesignProblem, depth: &DepthRange) -> Result<()> {
    let od = problem.base.outer_diameter_mm();
    if problem.lumen_mm < od {
        return Err(DesignError::Infeasible {
            constraint: "envelope".into(),
            message: format!(
                "the lumen ({} mm) is narrower than the straight tube (OD {} mm) by {:.3} mm",
                problem.lumen_mm,
                od,
                od - problem.lumen_mm
            ),
        });
    }
    // Θ_max = Σ L_j / l_c,j is largest with the longest openings, the shortest teeth and
    // the shallowest cut (l_c grows with the depth).
    let m = &problem.manufacturing;
    let lc = lever_mm(problem, depth.min_mm);
    let (lo, hi) = problem.notch_count;
    let best = (lo..=hi)
        .map(|n| {
            let openings = (n as f64 * m.max_opening_mm)
                .min(problem.max_length_mm - n as f64 * m.min_tooth_mm);
            openings / lc
        })
        .fold(f64::NEG_INFINITY, f64::max);
    if best < problem.target_rad {
        return Err(DesignError::Infeasible {
            constraint: "angle_capacity".into(),
            message: format!(
                "at most Θ_max = {:.1}° is possible (Eq. 44 with the longest openings {} mm, the shortest teeth {} mm, {}..{} notches, length ≤ {} mm), below the target {:.1}° by {:.1}°",
                best.to_degrees(),
                m.max_opening_mm,
                m.min_tooth_mm,
                lo,
                hi,
                problem.max_length_mm,
                problem.target_rad.to_degrees(),
                (problem.target_rad - best).to_degrees()
            ),
        });
    }
    Ok(())
}

/// What the closest design `e` misses, in words, for the infeasibility error; `all` are
/// every evaluation, for the best value of the missed constraint found anywhere.
pub fn explain_violation(
    problem: &DesignProblem,
    e: &Evaluation,
    all: &[&Evaluation],
) -> DesignError {
    let names = constraint_names(problem, e.n);
    if let Some(why) = &e.failure {
        return DesignError::Infeasible {
            constraint: "model".into(),
            message: format!("no candidate could be solved (last: {why})"),
        };
    }
    let (i, _) =
        e.g.iter().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |a, (i, &g)| if g > a.1 { (i, g) } else { a },
        );
    let r = e.responses.as_ref().expect("solved");
    let name = &names[i];
    let target = problem.target_rad.to_degrees();
    let message = match name.as_str() {
        "angle_capacity" => format!(
            "the best design found (n = {}) has Θ_max = {:.1}°, below the target {:.1}° by {:.1}°",
            e.n,
            r.theta_max_rad.to_degrees(),
            target,
            target - r.theta_max_rad.to_degrees()
        ),
        "force" => {
            // The lowest force to the target found by any candidate.
            let best = all
                .iter()
                .filter_map(|x| Some((x.responses.as_ref()?.force_n?, x.n)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            match best {
                Some((f, n)) => format!(
                    "reaching {target:.1}° needs at least {f:.3} N (the lowest of every design tried, n = {n}), above the limit {} N by {:.3} N",
                    problem.max_force_n,
                    f - problem.max_force_n
                ),
                None => {
                    let (theta, n) = all
                        .iter()
                        .filter_map(|x| Some((x.responses.as_ref()?.theta_end_rad, x.n)))
                        .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a });
                    format!(
                        "at the limit {} N the best design tried (n = {n}) bends {:.1}°, short of the target {target:.1}° by {:.1}° (none reaches it below {:.3} N)",
                        problem.max_force_n,
                        theta.to_degrees(),
                        target - theta.to_degrees(),
                        crate::evaluate::FORCE_CEILING * problem.max_force_n
                    )
                }
            }
        }
        "envelope" => format!(
            "the narrowest design found (n = {}) sweeps {:.3} mm ({} criterion) on its way to {target:.1}°, wider than the lumen {} mm by {:.3} mm",
            e.n,
            r.envelope.measure(problem.envelope),
            problem.envelope.as_str(),
            problem.lumen_mm,
            r.envelope.measure(problem.envelope) - problem.lumen_mm
        ),
        "length" => format!(
            "the shortest design found (n = {}) is {:.3} mm long, above the limit {} mm by {:.3} mm",
            e.n,
            r.length_mm,
            problem.max_length_mm,
            r.length_mm - problem.max_length_mm
        ),
        "overbend" => format!(
            "the best design found (n = {}) has Θ_max = {:.1}°, above target + overbend = {:.1}° by {:.1}°",
            e.n,
            r.theta_max_rad.to_degrees(),
            target + problem.max_overbend_rad.unwrap_or(0.0).to_degrees(),
            r.theta_max_rad.to_degrees()
                - target
                - problem.max_overbend_rad.unwrap_or(0.0).to_degrees()
        ),
        s if s.starts_with("closure_strain") => {
            let eps = r.closure_strain.iter().cloned().fold(0.0, f64::max);
            format!(
                "the best design found reaches {:.2} % at closure, above the limit {:.2} % by {:.2} points",
                100.0 * eps,
                100.0 * problem.strain_limit,
                100.0 * (eps - problem.strain_limit)
            )
        }
        s if s.starts_with("tip_first") => {
            let j: usize = s.trim_start_matches("tip_first_").parse().unwrap_or(1);
            format!(
                "in the best design found (n = {}) notch {} closes at {:.3} N, not before notch {} ({:.3} N)",
                e.n,
                j,
                r.closing_force_n[j - 1],
                j + 1,
                r.closing_force_n[j]
            )
        }
        other => format!("{other} is violated by {:.3} (normalised)", e.g[i]),
    };
    DesignError::Infeasible {
        constraint: name
            .trim_end_matches(|c: char| c.is_ascii_digit() || c == '_')
            .to_string(),
        message,
    }
}

/// Run the design search.
pub fn design(problem: &DesignProblem, observer: &dyn Observer) -> Result<DesignOutcome> {
    design_checked(problem.checked()?, observer)
}

/// [`design`] for a problem already checked ([`DesignProblem::checked`]).
pub fn design_checked(problem: Checked<'_>, observer: &dyn Observer) -> Result<DesignOutcome> {
    let problem = problem.problem();
    let t0 = Instant::now();
    let depth = DepthRange::of(problem)?;
    presolve(problem, &depth)?;
    let (lo, hi) = problem.notch_count;
    let layouts: Vec<Layout> = (lo..=hi).map(|n| Layout::new(problem, n, depth)).collect();
    let evaluator = Evaluator::new(problem);
    let counter = Counter::new(observer);
    let s = &problem.search;
    let w = weights_of(problem.objective);

    let mut stages = Vec::new();
    let mut mark = (Instant::now(), 0u64);
    let mut lap = |name: &str, counter: &Counter<'_>| {
        let now = (Instant::now(), counter.total());
        stages.push(StageTiming {
            stage: name.into(),
            seconds: (now.0 - mark.0).as_secs_f64(),
            evaluations: now.1 - mark.1,
        });
        mark = now;
    };
    // 1. Global exploration.
    observer.stage("explore", (layouts.len() * s.samples_per_count) as u64);
    let samples: Vec<Sample> = explore(
        &evaluator.clone().for_exploration(),
        &layouts,
        s.samples_per_count,
        s.seed,
        &counter,
    );
    observer.finish_stage();
    lap("explore", &counter);

    // 2. Finalists: the best sample of every notch count, best first.
    let starts = finalist_starts(&samples, layouts.len(), s.finalists, &w);

    // 3. Refinement with back-off, then yield; refine again with more back-off while the
    //    yield is short.
    let est_per = layouts.iter().map(|l| l.dim() + 2).max().unwrap_or(1) * s.sqp_iterations;
    observer.stage("refine", (starts.len() * est_per) as u64);
    let ctx = Refining {
        problem,
        evaluator: &evaluator,
        layouts: &layouts,
        counter: &counter,
        w,
    };
    let refined: Vec<(Finalist, Vec<Record>)> = starts
        .par_iter()
        .enumerate()
        .map(|(rank_i, &i)| refine_finalist(&ctx, rank_i, &samples[i]))
        .collect();
    observer.finish_stage();
    lap("refine", &counter);

    let mut records: Vec<Record> = samples
        .iter()
        .map(|smp| Record {
            origin: smp.origin,
            layout: smp.layout,
            evaluation: smp.evaluation.clone(),
        })
        .collect();
    let mut finalists = Vec::with_capacity(refined.len());
    for (f, r) in refined {
        finalists.push(f);
        records.extend(r);
    }

    // 4. The choice.
    let (chosen, choice) = choose(problem, &finalists, &records, &w)?;

    // 5. The Pareto front over every feasible nominal evaluation (physical units).
    let pareto = problem.pareto.then(|| pareto_records(&records));

    Ok(DesignOutcome {
        depth,
        layouts,
        chosen,
        finalists,
        records,
        pareto,
        evaluations: counter.total(),
        seconds: t0.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads(),
        choice,
        stages,
    })
}

/// The best sample of every notch count, best first, at most `finalists` of them.
fn finalist_starts(
    samples: &[Sample],
    layouts: usize,
    finalists: usize,
    w: &[f64; 3],
) -> Vec<usize> {
    let mut best_of: Vec<Option<usize>> = vec![None; layouts];
    for (i, smp) in samples.iter().enumerate() {
        let slot = &mut best_of[smp.layout];
        if slot.is_none_or(|b| better(&smp.evaluation, &samples[b].evaluation, w)) {
            *slot = Some(i);
        }
    }
    let mut starts: Vec<usize> = best_of.into_iter().flatten().collect();
    starts.sort_by(|&a, &b| {
        let (ra, rb) = (
            rank(&samples[a].evaluation, w),
            rank(&samples[b].evaluation, w),
        );
        ra.0.cmp(&rb.0).then(ra.1.total_cmp(&rb.1))
    });
    starts.truncate(finalists);
    starts
}

/// What every finalist's refinement shares.
struct Refining<'a, 'p, 'o> {
    problem: &'a DesignProblem,
    evaluator: &'a Evaluator<'p>,
    layouts: &'a [Layout],
    counter: &'a Counter<'o>,
    w: [f64; 3],
}

/// Refine the finalist of rank `rank_i` from its sample `smp`: SQP with back-off, then
/// its Monte Carlo yield; again with more back-off while the yield is short. The
/// finalist and every evaluation made on the way.
fn refine_finalist(
    ctx: &Refining<'_, '_, '_>,
    rank_i: usize,
    smp: &Sample,
) -> (Finalist, Vec<Record>) {
    let (problem, evaluator, counter, w) = (ctx.problem, ctx.evaluator, ctx.counter, ctx.w);
    let s = &problem.search;
    let rob = problem.robustness;
    let robust = rob.tolerance_mm > 0.0;
    let layout = &ctx.layouts[smp.layout];
    let tol_z: Vec<f64> = (0..layout.dim())
        .map(|k| rob.tolerance_mm / (layout.hi[k] - layout.lo[k]).max(1e-12))
        .collect();
    let mut settings = SqpSettings::new(layout.dim(), w);
    settings.max_iter = s.sqp_iterations;
    settings.tolerance_z = tol_z;
    settings.backoff = if robust { rob.backoff } else { 0.0 };
    let mut records = Vec::new();
    let mut z = smp.z.clone();
    // Again in full (the exploration may have left the envelope unrefined).
    let mut e = evaluator.evaluate(layout, &smp.evaluation.x);
    counter.add(1);
    let mut history = Vec::new();
    let mut status;
    let mut yield_estimate = None;
    let mut round = 0;
    loop {
        let out = refine(evaluator, layout, &z, e.clone(), &settings, counter);
        records.extend(out.trials.iter().map(|(_, ev)| Record {
            origin: Origin::Refine,
            layout: smp.layout,
            evaluation: ev.clone(),
        }));
        history.extend(out.history);
        status = out.status;
        // Keep the refined point if it is no worse than where it started; after a
        // yield analysis, if it is feasible (it trades objective for margin).
        let keep = if round == 0 {
            better(&out.evaluation, &e, &w) || out.evaluation == e
        } else {
            out.evaluation.feasible()
        };
        if keep {
            z = out.z;
            e = out.evaluation;
        } else if round > 0 {
            break;
        }
        if !robust || !e.feasible() {
            break;
        }
        let seed = s.seed ^ (0xD1B5_4A32_D192_ED03u64.wrapping_mul(rank_i as u64 + 1));
        let (y, parts) = monte_carlo(
            evaluator,
            layout,
            &e.x,
            rob.tolerance_mm,
            rob.samples,
            seed,
            counter,
        );
        let parts_g: Vec<Vec<f64>> = parts
            .iter()
            .filter(|p| p.failure.is_none())
            .map(|p| p.g.clone())
            .collect();
        records.extend(parts.into_iter().map(|ev| Record {
            origin: Origin::MonteCarlo,
            layout: smp.layout,
            evaluation: ev,
        }));
        let short = y.yield_fraction < rob.min_yield;
        yield_estimate = Some(y);
        round += 1;
        if !short || round > 3 {
            break;
        }
        // Back off by what the parts show: each constraint by how much worse than
        // the nominal design its (1 + yield)/2 quantile over the parts is.
        let q = 0.5 * (1.0 + rob.min_yield);
        let m = e.g.len();
        settings.shift.resize(m, 0.0);
        for i in 0..m {
            let mut vals: Vec<f64> = parts_g.iter().filter_map(|g| g.get(i).copied()).collect();
            if vals.is_empty() {
                continue;
            }
            vals.sort_by(f64::total_cmp);
            let k = ((q * vals.len() as f64).ceil() as usize).clamp(1, vals.len()) - 1;
            let shift = (vals[k] - e.g[i]).max(0.0);
            settings.shift[i] = settings.shift[i].max(shift) * if round > 1 { 1.5 } else { 1.0 };
        }
    }
    (
        Finalist {
            n: layout.n,
            layout: smp.layout,
            z,
            evaluation: e,
            backoff: settings.backoff,
            status,
            history,
            yield_estimate,
        },
        records,
    )
}

/// The choice: robust feasible designs by objective; else the feasible design with the
/// best yield; else the problem is infeasible (explained by the closest evaluation).
fn choose(
    problem: &DesignProblem,
    finalists: &[Finalist],
    records: &[Record],
    w: &[f64; 3],
) -> Result<(usize, String)> {
    let rob = problem.robustness;
    let robust = rob.tolerance_mm > 0.0;
    let feasible: Vec<usize> = (0..finalists.len())
        .filter(|&i| finalists[i].evaluation.feasible())
        .collect();
    let yield_of = |i: usize| {
        finalists[i]
            .yield_estimate
            .as_ref()
            .map_or(1.0, |y| y.yield_fraction)
    };
    let by_objective = |a: &usize, b: &usize| {
        rank(&finalists[*a].evaluation, w)
            .1
            .total_cmp(&rank(&finalists[*b].evaluation, w).1)
    };
    let robust_ok: Vec<usize> = feasible
        .iter()
        .copied()
        .filter(|&i| yield_of(i) >= rob.min_yield)
        .collect();
    let chosen = if let Some(&c) = robust_ok.iter().min_by(|a, b| by_objective(a, b)) {
        (
            c,
            if robust {
                format!(
                    "lowest {} among the {} of {} refined designs with a yield ≥ {:.0} %",
                    problem.objective.as_str(),
                    robust_ok.len(),
                    finalists.len(),
                    100.0 * rob.min_yield
                )
            } else {
                format!(
                    "lowest {} among the {} feasible refined designs",
                    problem.objective.as_str(),
                    feasible.len()
                )
            },
        )
    } else if let Some(&c) = feasible.iter().max_by(|&&a, &&b| {
        yield_of(a)
            .total_cmp(&yield_of(b))
            .then(by_objective(&b, &a))
    }) {
        (
            c,
            format!(
                "no refined design keeps a yield of {:.0} %: the feasible design with the best yield",
                100.0 * rob.min_yield
            ),
        )
    } else {
        let all: Vec<&Evaluation> = finalists
            .iter()
            .map(|f| &f.evaluation)
            .chain(records.iter().map(|r| &r.evaluation))
            .filter(|e| e.failure.is_none())
            .collect();
        let closest = all
            .iter()
            .min_by(|a, b| a.total_violation().total_cmp(&b.total_violation()));
        return Err(match closest {
            Some(e) => explain_violation(problem, e, &all),
            None => DesignError::Infeasible {
                constraint: "model".into(),
                message: "the forward model could not solve any candidate".into(),
            },
        });
    };
    Ok(chosen)
}

/// The Pareto front (force × length × strain) over every feasible nominal evaluation:
/// indices into `records`.
fn pareto_records(records: &[Record]) -> Vec<usize> {
    let idx: Vec<usize> = (0..records.len())
        .filter(|&i| records[i].origin != Origin::MonteCarlo && records[i].evaluation.feasible())
        .collect();
    let pts: Vec<[f64; 3]> = idx
        .iter()
        .map(|&i| {
            let r = records[i].evaluation.responses.as_ref().expect("feasible");
            [r.force_merit_n, r.length_mm, r.peak_strain]
        })
        .collect();
    front(&pts).into_iter().map(|k| idx[k]).collect()
}
