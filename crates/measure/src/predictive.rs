//! Predictive checks: does a fit predict readings it was not fitted to?
//!
//! - **leave one trial out**: for every trial, fit on the other trials and predict the
//!   left-out trial's readings (needs two trials or more);
//! - **extrapolation**: fit on the loading readings below the top quarter of the loading
//!   tensions and predict the top quarter (the readings at the largest bends, where an
//!   effect that only absorbs a residual betrays itself).
//!
//! Each fold scores the left-out readings by the root mean square of their residuals in
//! units of one reading's noise, `(model − reading)/σ` (a model that predicts to the
//! noise scores 1); the score of the checks is the mean over the folds available. Angle
//! and position RMSE of the left-out readings are reported too.

use rayon::prelude::*;
use serde::Serialize;
use sidenotch_model::{Instrument, Phase, State};

use crate::data::{Corner, Group, Measurements, Quantity};
use crate::error::Result;
use crate::fit::{FitSettings, fit};
use crate::noise::Noise;
use crate::params::ParamRef;
use crate::predict::predict;

/// Share of the loading tensions held out by the extrapolation check (the top quarter).
pub const EXTRAPOLATION_SHARE: f64 = 0.25;

/// Most trials a leave-one-trial-out check fits (beyond, the first ones are used).
pub const MAX_FOLDS: usize = 10;

/// The score of one check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fold {
    /// RMS of the left-out residuals over one reading's noise (1: predicted to the noise).
    pub score: f64,
    /// RMSE of the left-out Θ readings \[deg\].
    pub angle_rmse_deg: Option<f64>,
    /// RMSE of the left-out θ_j readings \[deg\].
    pub notch_angle_rmse_deg: Option<f64>,
    /// RMSE of the left-out point distances \[mm\].
    pub position_rmse_mm: Option<f64>,
    /// Fits behind it.
    pub folds: usize,
    /// Left-out readings scored.
    pub readings: usize,
}

/// Both checks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Predictive {
    /// Leave one trial out (None with a single trial).
    pub leave_one_trial_out: Option<Fold>,
    /// Extrapolation to the top quarter of the loading tensions (None with fewer than
    /// four loading tensions).
    pub extrapolation: Option<Fold>,
    /// Mean score of the checks available.
    pub score: f64,
}

impl Predictive {
    /// One line.
    pub fn describe(&self) -> String {
        let f = |name: &str, x: &Option<Fold>| match x {
            Some(x) => {
                let mut s = format!("{name} {:.2}σ", x.score);
                if let Some(a) = x.angle_rmse_deg {
                    s += &format!(" (Θ {a:.2}°");
                    if let Some(p) = x.position_rmse_mm {
                        s += &format!(", {p:.3} mm");
                    }
                    s += ")";
                } else if let Some(p) = x.position_rmse_mm {
                    s += &format!(" ({p:.3} mm)");
                }
                s
            }
            None => format!("{name} —"),
        };
        format!(
            "predictive error {:.2}σ: {}, {}",
            self.score,
            f("leave-one-trial-out", &self.leave_one_trial_out),
            f("top-quarter extrapolation", &self.extrapolation)
        )
    }
}

/// A subset of `data`: the readings `keep(group, trial)` (groups left empty are dropped).
fn subset(data: &Measurements, keep: impl Fn(&Group, u32) -> bool) -> Measurements {
    let groups = data
        .groups
        .iter()
        .filter_map(|g| {
            let values: std::collections::BTreeMap<_, _> = g
                .values
                .iter()
                .filter_map(|(q, v)| {
                    let v: Vec<(u32, f64)> = v.iter().copied().filter(|x| keep(g, x.0)).collect();
                    (!v.is_empty()).then_some((*q, v))
                })
                .collect();
            (!values.is_empty()).then_some(Group {
                phase: g.phase,
                force_n: g.force_n,
                values,
            })
        })
        .collect();
    Measurements {
        file: data.file.clone(),
        groups,
        ignored: Vec::new(),
        ignored_rest: Default::default(),
        ignored_columns: Vec::new(),
    }
}

/// Score the readings `keep(group, trial)` of `data` against `states` (aligned with
/// `data.groups`).
fn score(
    data: &Measurements,
    states: &[Option<State>],
    noise: &Noise,
    keep: &dyn Fn(&Group, u32) -> bool,
) -> Option<Fold> {
    const UNSOLVED: f64 = 1e3;
    let (mut w, mut ang, mut notch, mut pos) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (g, s) in data.groups.iter().zip(states) {
        for (q, v) in &g.values {
            for &(t, x) in v.iter().filter(|x| keep(g, x.0)) {
                let Some(s) = s else {
                    w.push(UNSOLVED);
                    continue;
                };
                let (model, sigma) = crate::metrics::model_and_noise(s, *q, noise);
                w.push((model - x) / sigma);
                match *q {
                    Quantity::Theta => ang.push(model - x),
                    Quantity::ThetaJ(_) => notch.push(model - x),
                    Quantity::XO2(j) | Quantity::XO3(j) => {
                        // A point distance once per corner, from its x and y readings.
                        let corner = if matches!(q, Quantity::XO2(_)) {
                            Corner::O2
                        } else {
                            Corner::O3
                        };
                        let (_, qy) = corner.quantities(j);
                        let m = if corner == Corner::O2 {
                            s.notches[j - 1].o2
                        } else {
                            s.notches[j - 1].o3
                        };
                        // Values are in trial order (Group::values): a binary search
                        // keeps a group of many trials linear-logarithmic.
                        if let Some(y) = g
                            .values
                            .get(&qy)
                            .and_then(|v| v.binary_search_by_key(&t, |y| y.0).ok().map(|i| &v[i]))
                        {
                            pos.push(((m[0] - x).powi(2) + (m[1] - y.1).powi(2)).sqrt());
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    let rms = crate::metrics::rms;
    Some(Fold {
        score: rms(&w)?,
        angle_rmse_deg: rms(&ang),
        notch_angle_rmse_deg: rms(&notch),
        position_rmse_mm: rms(&pos),
        folds: 1,
        readings: w.len(),
    })
}

/// Pool folds: the RMS over every left-out reading, weighted by their number.
fn pool(folds: &[Fold]) -> Option<Fold> {
    let n: usize = folds.iter().map(|f| f.readings).sum();
    if n == 0 {
        return None;
    }
    let mean_sq = |get: &dyn Fn(&Fold) -> Option<f64>| {
        let (s, k) = folds.iter().fold((0.0, 0usize), |(s, k), f| match get(f) {
            Some(x) => (s + x * x * f.readings as f64, k + f.readings),
            None => (s, k),
        });
        (k > 0).then(|| (s / k as f64).sqrt())
    };
    Some(Fold {
        score: mean_sq(&|f| Some(f.score))?,
        angle_rmse_deg: mean_sq(&|f| f.angle_rmse_deg),
        notch_angle_rmse_deg: mean_sq(&|f| f.notch_angle_rmse_deg),
        position_rmse_mm: mean_sq(&|f| f.position_rmse_mm),
        folds: folds.len(),
        readings: n,
    })
}

/// Fit `params` of `inst` on `train` (nothing to fit: `inst` as it is), predict all of
/// `data` along its load history, and score the readings `test` picks.
fn fold(
    inst: &Instrument,
    params: &[ParamRef],
    train: &Measurements,
    data: &Measurements,
    noise: &Noise,
    settings: FitSettings,
    test: &dyn Fn(&Group, u32) -> bool,
) -> Result<Option<Fold>> {
    let fitted = if params.is_empty() || train.groups.is_empty() {
        inst.clone()
    } else {
        fit(inst, train, noise, params, settings)?.instrument
    };
    let model = fitted.model();
    let states = predict(model, data)?;
    Ok(score(data, &states, noise, test))
}

/// Both predictive checks of fitting `params` of `inst` to `data`.
pub fn predictive(
    inst: &Instrument,
    params: &[ParamRef],
    data: &Measurements,
    noise: &Noise,
    settings: FitSettings,
) -> Result<Option<Predictive>> {
    let mut trials = data.trial_numbers();
    trials.truncate(MAX_FOLDS);
    let loo = if trials.len() >= 2 {
        let folds = trials
            .par_iter()
            .map(|&t| {
                let train = subset(data, |_, tr| tr != t);
                fold(inst, params, &train, data, noise, settings, &|_, tr| {
                    tr == t
                })
            })
            .collect::<Result<Vec<_>>>()?;
        pool(&folds.into_iter().flatten().collect::<Vec<_>>())
    } else {
        None
    };
    let mut loads: Vec<f64> = data.phase(Phase::Load).map(|g| g.force_n).collect();
    loads.sort_by(f64::total_cmp);
    let extrapolation = if loads.len() >= 4 {
        let held = ((loads.len() as f64 * EXTRAPOLATION_SHARE).ceil() as usize).max(1);
        let threshold = loads[loads.len() - held];
        let is_top = move |g: &Group| g.phase == Phase::Load && g.force_n >= threshold;
        let train = subset(data, |g, _| g.phase == Phase::Load && g.force_n < threshold);
        fold(inst, params, &train, data, noise, settings, &|g, _| {
            is_top(g)
        })?
    } else {
        None
    };
    let scores: Vec<f64> = [loo, extrapolation]
        .iter()
        .flatten()
        .map(|f| f.score)
        .collect();
    if scores.is_empty() {
        return Ok(None);
    }
    Ok(Some(Predictive {
        leave_one_trial_out: loo,
        extrapolation,
        score: scores.iter().sum::<f64>() / scores.len() as f64,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::estimate;
    use crate::synth::{SynthSettings, synth};
    use sidenotch_model::samples;

    /// The truth predicts to the noise (score ≈ 1); a model missing friction does not,
    /// and fitting μ on the held-in readings brings the held-out score back to ≈ 1.
    #[test]
    fn a_fit_predicts_held_out_trials_and_the_top_tensions() {
        let truth = samples::instrument("sample-2").unwrap();
        let data = synth(
            &truth,
            &SynthSettings {
                forces: (0..=12).map(|k| 0.1 * k as f64).collect(),
                trials: 3,
                noise_deg: 1.0,
                noise_mm: 0.04,
                seed: 9,
                ..Default::default()
            },
        )
        .unwrap();
        let noise = estimate(&data);
        let s = FitSettings::default();
        let p = predictive(&truth, &[], &data, &noise, s).unwrap().unwrap();
        assert!((p.score - 1.0).abs() < 0.25, "{}", p.describe());
        let loo = p.leave_one_trial_out.unwrap();
        assert_eq!(loo.folds, 3);
        assert!(p.extrapolation.unwrap().readings > 0);
        let mu = ParamRef::parse(&truth, "friction.mu").unwrap();
        let wrong = mu.with(&truth, 0.05).unwrap();
        let bad = predictive(&wrong, &[], &data, &noise, s).unwrap().unwrap();
        assert!(bad.score > 2.0, "{}", bad.describe());
        let refit = predictive(&wrong, &[mu], &data, &noise, s)
            .unwrap()
            .unwrap();
        assert!(
            refit.score < 0.5 * bad.score && refit.score < 1.3,
            "{}",
            refit.describe()
        );
    }
}
