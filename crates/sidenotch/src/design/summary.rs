//! summary.json of a design run: the inputs, the design, its verification, the search.

use serde::Serialize;
use sidenotch_optimizer::{ConstraintReport, DesignProblem, Verification, YieldEstimate};

use super::{DESIGN_CONFIG, DesignRun};

/// What summary.json records besides the run.
#[derive(Debug, Clone, Default)]
pub struct SummaryOptions {
    /// The config the design started from (`--like`), as the user named it.
    pub base_config: Option<String>,
    /// Leave out what differs between runs (run time, rate, stage timings).
    pub reproducible: bool,
}

/// Degrees from radians lose the last digit (180 → 179.99999999999997): round to 1e-9.
pub fn round9(v: f64) -> f64 {
    (v * 1e9).round() / 1e9
}

/// The inputs as recorded in summary.json.
#[derive(Serialize)]
struct Inputs<'a> {
    target_deg: f64,
    lumen_mm: f64,
    outer_diameter_mm: f64,
    inner_diameter_mm: f64,
    material: String,
    base_config: Option<String>,
    effects: Vec<&'static str>,
    mu: f64,
    max_force_n: f64,
    strain_limit: f64,
    notch_count: (usize, usize),
    max_length_mm: f64,
    manufacturing: &'a sidenotch_optimizer::Manufacturing,
    envelope: &'static str,
    objective: &'static str,
    pareto: bool,
    tip_first: bool,
    max_overbend_deg: Option<f64>,
    robustness: &'a sidenotch_optimizer::Robustness,
    search: &'a sidenotch_optimizer::SearchSettings,
    seed: u64,
}

#[derive(Serialize)]
struct NotchOut {
    notch: usize,
    depth_mm: f64,
    beam_length_mm: f64,
    tooth_height_mm: f64,
    beam_thickness_mm: f64,
    theta_max_deg: f64,
    closure_strain: f64,
}

#[derive(Serialize)]
struct Objectives {
    force_n: Option<f64>,
    length_mm: f64,
    peak_strain: f64,
}

#[derive(Serialize)]
struct FinalistOut {
    n: usize,
    chosen: bool,
    feasible: bool,
    force_n: Option<f64>,
    length_mm: Option<f64>,
    peak_strain: Option<f64>,
    envelope_mm: Option<f64>,
    backoff_sigma: f64,
    status: String,
    iterations: usize,
    yield_fraction: Option<f64>,
}

#[derive(Serialize)]
struct SearchOut {
    explored: usize,
    finalists: Vec<FinalistOut>,
    choice: String,
    depth_range_mm: (f64, f64),
    threads: usize,
}

#[derive(Serialize)]
struct Summary<'a> {
    tool: &'static str,
    version: &'static str,
    inputs: Inputs<'a>,
    design: DesignOut,
    constraints: &'a [ConstraintReport],
    objectives: Objectives,
    #[serde(rename = "yield")]
    yield_estimate: Option<&'a YieldEstimate>,
    verification: &'a Verification,
    search: SearchOut,
    candidates_evaluated: u64,
    run_time_s: Option<f64>,
    candidates_per_second: Option<f64>,
    stages: Option<&'a [sidenotch_optimizer::StageTiming]>,
    /// The wire-EDM files written into `cut/` (or why they could not be).
    cut_files: &'a serde_json::Value,
}

#[derive(Serialize)]
struct DesignOut {
    name: String,
    file: String,
    n: usize,
    theta_max_deg: f64,
    notches: Vec<NotchOut>,
}

/// summary.json of `run` (the problem it solved, the options of the record, and the
/// cut files as they were written or why they could not be).
pub fn summary_json(
    run: &DesignRun,
    problem: &DesignProblem,
    options: &SummaryOptions,
    cut: &serde_json::Value,
) -> String {
    let (outcome, inst, v, name) = (
        &run.outcome,
        &run.instrument,
        &run.verification,
        run.name.as_str(),
    );
    let chosen = outcome.design();
    let r = chosen.evaluation.responses.as_ref();
    let model = inst.model();
    let notches = inst
        .notches()
        .iter()
        .enumerate()
        .map(|(j, t)| NotchOut {
            notch: j + 1,
            depth_mm: t.depth_mm,
            beam_length_mm: t.beam_length_mm,
            tooth_height_mm: t.tooth_height_mm,
            beam_thickness_mm: inst.outer_diameter_mm() - t.depth_mm,
            theta_max_deg: model.notches[j].theta_max.to_degrees(),
            closure_strain: model.notches[j].peak_strain(model.notches[j].theta_max),
        })
        .collect();
    let summary = Summary {
        tool: "sidenotch-design",
        version: env!("CARGO_PKG_VERSION"),
        inputs: Inputs {
            target_deg: round9(problem.target_rad.to_degrees()),
            lumen_mm: problem.lumen_mm,
            outer_diameter_mm: problem.base.outer_diameter_mm(),
            inner_diameter_mm: problem.base.inner_diameter_mm(),
            material: problem.material_name(),
            base_config: options.base_config.clone(),
            effects: problem.base.effects().iter().map(|e| e.name()).collect(),
            mu: problem.mu(),
            max_force_n: problem.max_force_n,
            strain_limit: problem.strain_limit,
            notch_count: problem.notch_count,
            max_length_mm: problem.max_length_mm,
            manufacturing: &problem.manufacturing,
            envelope: problem.envelope.as_str(),
            objective: problem.objective.as_str(),
            pareto: problem.pareto,
            tip_first: problem.tip_first,
            max_overbend_deg: problem.max_overbend_rad.map(|o| round9(o.to_degrees())),
            robustness: &problem.robustness,
            search: &problem.search,
            seed: problem.search.seed,
        },
        design: DesignOut {
            name: name.to_string(),
            file: DESIGN_CONFIG.into(),
            n: inst.notches().len(),
            theta_max_deg: model.theta_max_total().to_degrees(),
            notches,
        },
        constraints: &v.constraints,
        objectives: Objectives {
            force_n: v.force_n,
            length_mm: r.map_or(f64::NAN, |r| r.length_mm),
            peak_strain: v.peak_strain,
        },
        yield_estimate: chosen.yield_estimate.as_ref(),
        verification: v,
        search: SearchOut {
            explored: outcome
                .records
                .iter()
                .filter(|r| {
                    matches!(
                        r.origin,
                        sidenotch_optimizer::explore::Origin::Pattern
                            | sidenotch_optimizer::explore::Origin::Box
                    )
                })
                .count(),
            finalists: outcome
                .finalists
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    let r = f.evaluation.responses.as_ref();
                    FinalistOut {
                        n: f.n,
                        chosen: i == outcome.chosen,
                        feasible: f.evaluation.feasible(),
                        force_n: r.and_then(|r| r.force_n),
                        length_mm: r.map(|r| r.length_mm),
                        peak_strain: r.map(|r| r.peak_strain),
                        envelope_mm: r.map(|r| r.envelope.measure(problem.envelope)),
                        backoff_sigma: f.backoff,
                        status: format!("{:?}", f.status),
                        iterations: f.history.len(),
                        yield_fraction: f.yield_estimate.as_ref().map(|y| y.yield_fraction),
                    }
                })
                .collect(),
            choice: outcome.choice.clone(),
            depth_range_mm: (outcome.depth.min_mm, outcome.depth.max_mm),
            threads: outcome.threads,
        },
        candidates_evaluated: outcome.evaluations,
        run_time_s: (!options.reproducible).then_some(outcome.seconds),
        candidates_per_second: (!options.reproducible)
            .then(|| outcome.evaluations as f64 / outcome.seconds.max(1e-9)),
        stages: (!options.reproducible).then_some(outcome.stages.as_slice()),
        cut_files: cut,
    };
    serde_json::to_string_pretty(&summary).expect("the summary serializes")
}
