//! Compare an instrument with measurements: metrics, residuals, where it fails most.

use serde::Serialize;
use sidenotch_model::{Instrument, Model, State};

use crate::data::Measurements;
use crate::error::Result;
use crate::metrics::{Metrics, Residuals, metrics, noise_floor, residuals, weighted};
use crate::noise::{Noise, estimate};
use crate::predict::predict;
use crate::summary::{Summary, summarize};

/// Everything `compare` reports.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The metrics of spec/model.md §7.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// Where the model fails most.
    pub summary: Summary,
    /// Measurement noise from the trial spread.
    pub noise: Noise,
    /// RMSE of a perfect model on these data: `[Θ deg, position mm]`.
    pub noise_floor: [f64; 2],
    /// χ² of the weighted residuals.
    pub chi2: f64,
    /// Number of weighted residuals.
    pub residual_count: usize,
    /// Every residual.
    pub residuals: Residuals,
    /// The model's states at the data's groups (aligned with `data.groups`).
    #[serde(skip)]
    pub states: Vec<Option<State>>,
}

/// Compare `model` with `data` given the noise.
pub fn compare_model(model: &Model, data: &Measurements, noise: &Noise) -> Result<Comparison> {
    data.check_notches(model.len())?;
    let states = predict(model, data)?;
    let r = residuals(data, &states);
    let w = weighted(data, &states, noise);
    let (fa, fp) = noise_floor(data, noise);
    let m = metrics(model, &r);
    let mut summary = summarize(&r);
    let pos_ok = m
        .all
        .position_rmse_mm
        .is_none_or(|p| p <= crate::diagnose::FLOOR_FACTOR * fp);
    let ang_ok = m
        .all
        .angle_rmse_deg
        .is_none_or(|a| a <= crate::diagnose::FLOOR_FACTOR * fa);
    if pos_ok && ang_ok {
        summary.text = format!("the model fits to the noise floor; {}", summary.text);
    }
    Ok(Comparison {
        metrics: m,
        summary,
        noise: *noise,
        noise_floor: [fa, fp],
        chi2: w.iter().map(|x| x * x).sum(),
        residual_count: w.len(),
        residuals: r,
        states,
    })
}

/// Compare `inst` with `data`, the noise estimated from the trials.
pub fn compare(inst: &Instrument, data: &Measurements) -> Result<Comparison> {
    let model = inst.model()?;
    compare_model(&model, data, &estimate(data))
}
