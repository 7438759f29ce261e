//! `diagnose --greedy`: the error ladder. Add the best credited significant effect,
//! refit everything added so far together, rank again; stop when nothing credited is
//! significant or when the predictive error stops falling. Every rung reports the
//! objective the fits minimise (χ², which falls at every accepted rung by construction:
//! ΔBIC < −10 with k ln N ≥ 0) and every quantity's RMSE.

use std::collections::BTreeMap;

use serde::Serialize;
use sidenotch_model::Instrument;

use super::{
    Candidate, DiagnoseSettings, Diagnosis, at_floor, diagnose, rank, rmse_text, with_caveat,
};
use crate::compare::compare_model;
use crate::data::Measurements;
use crate::error::Result;
use crate::metrics::Metrics;
use crate::params::ParamRef;
use crate::plausible::Judgement;
use crate::predictive::{Predictive, predictive};

/// A rung must lower the predictive score by this share to be added.
pub const PREDICTIVE_GAIN: f64 = 0.01;

/// One rung of the error ladder.
#[derive(Debug, Clone, Serialize)]
pub struct Step {
    /// The effect added at this step.
    pub effect: String,
    /// Every parameter after the joint refit.
    pub params: BTreeMap<String, f64>,
    /// Metrics after this step.
    pub metrics: Metrics,
    /// BIC after this step.
    pub bic: f64,
    /// χ² after this step: the objective minimised.
    pub chi2: f64,
    /// Predictive checks after this step.
    pub predictive: Option<Predictive>,
    /// Every parameter against its typical range.
    pub plausibility: Vec<Judgement>,
}

/// The result of `diagnose --greedy`.
#[derive(Debug, Clone, Serialize)]
pub struct Greedy {
    /// The first ranking (as `diagnose`).
    #[serde(flatten)]
    pub first: Diagnosis,
    /// The effects in the order they were added.
    pub ladder: Vec<Step>,
    /// Metrics at the end.
    #[serde(rename = "final")]
    pub final_metrics: Metrics,
    /// χ² at the end.
    pub final_chi2: f64,
    /// Why the ladder stopped.
    pub stopped: String,
    /// The final verdict.
    pub final_verdict: String,
    /// The final config.
    #[serde(skip)]
    pub instrument: Instrument,
}

/// Add the best credited significant effect, refit everything added so far together,
/// rank again, until nothing credited is significant or the predictive error stops
/// falling.
pub fn greedy(
    base: &Instrument,
    data: &Measurements,
    settings: &DiagnoseSettings<'_>,
) -> Result<Greedy> {
    let first = diagnose(base, data, settings)?;
    let noise = first.noise;
    let mut current = first.baseline_instrument.clone();
    let mut refit: Vec<ParamRef> = first.refit_refs.clone();
    let mut ladder = Vec::new();
    let mut exclude = settings.exclude.clone();
    let mut base_bic = first.baseline.bic;
    let mut score = first.baseline.predictive.map(|p| p.score);
    let mut round: Option<Vec<Candidate>> = Some(first.candidates.clone());
    let mut evaluations = first.evaluations;
    let stopped = loop {
        let cands = match round.take() {
            Some(c) => c,
            None => {
                let (c, _) = rank(&current, &refit, data, &noise, settings, &exclude, base_bic)?;
                evaluations += c.iter().map(|c| c.evaluations).sum::<usize>();
                c
            }
        };
        let Some(mut best) = cands.into_iter().find(|c| c.eligible) else {
            break "no further credited effect is significant".to_string();
        };
        if !settings.no_predictive {
            if best.predictive.is_none() {
                best.predictive = predictive(
                    &best.instrument,
                    &best.fitted_refs,
                    data,
                    &noise,
                    settings.fit,
                )?;
            }
            if let (Some(before), Some(after)) = (score, best.predictive.map(|p| p.score))
                && after > before * (1.0 - PREDICTIVE_GAIN)
            {
                break format!(
                    "adding {} would not lower the predictive error ({before:.2}σ → {after:.2}σ)",
                    best.effect
                );
            }
            score = best.predictive.map(|p| p.score).or(score);
        }
        // The parameters of the added effect join those refitted at every later step.
        for name in best.params.keys() {
            if let Ok(p) = ParamRef::parse(&best.instrument, name)
                && !refit.contains(&p)
            {
                refit.push(p);
            }
        }
        exclude.push(best.effect.clone());
        base_bic = best.bic;
        current = best.instrument.clone();
        ladder.push(Step {
            effect: best.effect.clone(),
            params: best.params.clone(),
            metrics: best.metrics,
            bic: best.bic,
            chi2: best.chi2,
            predictive: best.predictive,
            plausibility: best.plausibility.clone(),
        });
    };
    let model = current.model();
    let c = compare_model(model, data, &noise)?;
    let final_verdict = if ladder.is_empty() {
        first.verdict.clone()
    } else {
        let added = ladder
            .iter()
            .map(|s| s.effect.as_str())
            .collect::<Vec<_>>()
            .join(" → ");
        let levels = if c.metrics.all.position_rmse_mm.is_some() {
            format!(
                "{}; floor {:.3} mm, {:.2}°",
                rmse_text(&c.metrics),
                c.noise_floor[1],
                c.noise_floor[0]
            )
        } else {
            format!("{}; floor {:.2}°", rmse_text(&c.metrics), c.noise_floor[0])
        };
        let text = if at_floor(&c.metrics, c.noise_floor) {
            format!("added {added}: the error falls to the noise floor ({levels}).")
        } else {
            format!(
                "added {added}; {stopped}, and the error stays above the noise floor ({levels}): {}.",
                c.summary.text
            )
        };
        with_caveat(text, &noise, data)
    };
    let mut first = first;
    first.evaluations = evaluations;
    Ok(Greedy {
        first,
        ladder,
        final_metrics: c.metrics,
        final_chi2: c.chi2,
        stopped,
        final_verdict,
        instrument: current,
    })
}
