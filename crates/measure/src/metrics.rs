//! Model against measurements (docs/measurements.md, "Metrics"): angle and position RMSE, absolute and
//! normalised as in the paper (Sec. 3.3), loading and unloading separately and together;
//! the residual of every point at every tension; the weighted residual vector of the fits.

use serde::Serialize;
use sidenotch_model::{Model, Phase, State};

use crate::data::{Corner, Measurements, Quantity};
use crate::noise::Noise;

/// The metrics of one phase (or of both).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct PhaseMetrics {
    /// RMSE over tensions of model Θ against the mean measured Θ \[deg\].
    pub angle_rmse_deg: Option<f64>,
    /// The same in % of the measured angle range (max − min of the mean measured Θ).
    pub angle_rmse_pct: Option<f64>,
    /// RMSE over tensions of the mean distance between model and measured points \[mm\].
    pub position_rmse_mm: Option<f64>,
    /// The same in % of the backbone height at rest, Σ (L_j + h_j).
    pub position_rmse_pct: Option<f64>,
    /// RMSE over tensions and notches of model θ_j against the mean measured θ_j \[deg\].
    pub notch_angle_rmse_deg: Option<f64>,
    /// Tensions with a model state and at least one measured quantity.
    pub forces: usize,
}

/// The metrics: both phases together (flattened at the top level), and per phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Metrics {
    /// Both phases together.
    #[serde(flatten)]
    pub all: PhaseMetrics,
    /// Loading only.
    pub load: PhaseMetrics,
    /// Unloading only.
    pub unload: PhaseMetrics,
}

/// Θ at one tension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AngleResidual {
    /// Phase.
    pub phase: Phase,
    /// Tension \[N\].
    pub force_n: f64,
    /// Model Θ \[deg\].
    pub model_deg: f64,
    /// Mean measured Θ \[deg\].
    pub measured_deg: f64,
    /// Spread of the trials (sample standard deviation) \[deg\].
    pub spread_deg: Option<f64>,
    /// Trials.
    pub trials: usize,
    /// Model − measured \[deg\].
    pub residual_deg: f64,
}

/// One tooth corner at one tension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointResidual {
    /// Phase.
    pub phase: Phase,
    /// Tension \[N\].
    pub force_n: f64,
    /// Notch j.
    pub notch: usize,
    /// O2 or O3.
    pub corner: &'static str,
    /// Model point \[mm\].
    pub model_mm: [f64; 2],
    /// Mean measured point \[mm\].
    pub measured_mm: [f64; 2],
    /// Trials.
    pub trials: usize,
    /// Model − measured distance \[mm\].
    pub distance_mm: f64,
}

/// θ_j at one tension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NotchAngleResidual {
    /// Phase.
    pub phase: Phase,
    /// Tension \[N\].
    pub force_n: f64,
    /// Notch j.
    pub notch: usize,
    /// Model θ_j − mean measured θ_j \[deg\].
    pub residual_deg: f64,
}

/// Every residual of a comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Residuals {
    /// Θ per tension.
    pub angles: Vec<AngleResidual>,
    /// Every measured corner per tension.
    pub points: Vec<PointResidual>,
    /// Every measured θ_j per tension.
    pub notch_angles: Vec<NotchAngleResidual>,
    /// Tensions without a model state (sequential solver without solution).
    pub unsolved: Vec<(Phase, f64)>,
}

/// Residuals of `states` (aligned with `data.groups`) against `data`.
pub fn residuals(data: &Measurements, states: &[Option<State>]) -> Residuals {
    let mut r = Residuals::default();
    for (g, s) in data.groups.iter().zip(states) {
        let Some(s) = s else {
            r.unsolved.push((g.phase, g.force_n));
            continue;
        };
        if let Some(m) = g.mean(Quantity::Theta) {
            r.angles.push(AngleResidual {
                phase: g.phase,
                force_n: g.force_n,
                model_deg: s.theta_deg(),
                measured_deg: m,
                spread_deg: g.std(Quantity::Theta),
                trials: g.count(Quantity::Theta),
                residual_deg: s.theta_deg() - m,
            });
        }
        for (j, ns) in s.notches.iter().enumerate() {
            let notch = j + 1;
            if let Some(m) = g.mean(Quantity::ThetaJ(notch)) {
                r.notch_angles.push(NotchAngleResidual {
                    phase: g.phase,
                    force_n: g.force_n,
                    notch,
                    residual_deg: ns.theta_rad.to_degrees() - m,
                });
            }
            for (corner, model) in [(Corner::O2, ns.o2), (Corner::O3, ns.o3)] {
                if let Some(m) = g.mean_point(corner, notch) {
                    r.points.push(PointResidual {
                        phase: g.phase,
                        force_n: g.force_n,
                        notch,
                        corner: corner.as_str(),
                        model_mm: model,
                        measured_mm: m,
                        trials: g.count(corner.quantities(notch).0),
                        distance_mm: ((model[0] - m[0]).powi(2) + (model[1] - m[1]).powi(2)).sqrt(),
                    });
                }
            }
        }
    }
    r
}

/// Root mean square; None for no values, or when it is not finite (a metric is a
/// number or absent, never an infinity: with readings bounded by
/// [`crate::data::MAX_ABS_READING`] it always is one).
pub(crate) fn rms(v: &[f64]) -> Option<f64> {
    if v.is_empty() {
        None
    } else {
        Some((v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt())
            .filter(|x| x.is_finite())
    }
}

/// Refuse χ² values that are not finite numbers (readings near the largest f64 that the
/// reader would refuse, in data built in code): no infinity reaches a result.
pub(crate) fn check_chi2(file: &str, values: &[f64]) -> crate::error::Result<()> {
    if values.iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    Err(crate::error::MeasureError::request(
        crate::quote::file_name(file),
        format!(
            "the residuals overflow (χ² is not a finite number): readings must be within ±{:e} (deg or mm)",
            crate::data::MAX_ABS_READING
        ),
    ))
}

/// Mean point distance at every tension of `phase` (None = both): `(phase, force, mean)`.
pub fn position_error_per_force(r: &Residuals, phase: Option<Phase>) -> Vec<(Phase, f64, f64)> {
    // In the order the tensions first appear; an index per (phase, tension) keeps it
    // linear in the points.
    let mut out: Vec<(Phase, f64, f64, usize)> = Vec::new();
    let mut at: std::collections::HashMap<(bool, u64), usize> = std::collections::HashMap::new();
    for p in r
        .points
        .iter()
        .filter(|p| phase.is_none_or(|ph| p.phase == ph))
    {
        let key = (p.phase == Phase::Unload, (p.force_n + 0.0).to_bits());
        match at.get(&key) {
            Some(&i) => {
                out[i].2 += p.distance_mm;
                out[i].3 += 1;
            }
            None => {
                at.insert(key, out.len());
                out.push((p.phase, p.force_n, p.distance_mm, 1));
            }
        }
    }
    out.into_iter()
        .map(|(ph, f, s, n)| (ph, f, s / n as f64))
        .collect()
}

fn phase_metrics(r: &Residuals, phase: Option<Phase>, height_mm: f64) -> PhaseMetrics {
    let angles: Vec<&AngleResidual> = r
        .angles
        .iter()
        .filter(|a| phase.is_none_or(|ph| a.phase == ph))
        .collect();
    let res: Vec<f64> = angles.iter().map(|a| a.residual_deg).collect();
    let angle_rmse_deg = rms(&res);
    let range = angles
        .iter()
        .map(|a| a.measured_deg)
        .fold(f64::NEG_INFINITY, f64::max)
        - angles
            .iter()
            .map(|a| a.measured_deg)
            .fold(f64::INFINITY, f64::min);
    let per_force = position_error_per_force(r, phase);
    let position_rmse_mm = rms(&per_force.iter().map(|p| p.2).collect::<Vec<_>>());
    let mut forces: Vec<(Phase, u64)> = angles
        .iter()
        .map(|a| (a.phase, a.force_n.to_bits()))
        .collect();
    forces.extend(per_force.iter().map(|p| (p.0, p.1.to_bits())));
    forces.sort_by_key(|f| (f.0 == Phase::Unload, f.1));
    forces.dedup();
    let notch: Vec<f64> = r
        .notch_angles
        .iter()
        .filter(|a| phase.is_none_or(|ph| a.phase == ph))
        .map(|a| a.residual_deg)
        .collect();
    PhaseMetrics {
        notch_angle_rmse_deg: rms(&notch),
        angle_rmse_deg,
        // A range of a few ulp would make the percentage overflow: absent then.
        angle_rmse_pct: angle_rmse_deg
            .and_then(|a| (range > 0.0).then(|| 100.0 * a / range))
            .filter(|x| x.is_finite()),
        position_rmse_mm,
        position_rmse_pct: position_rmse_mm
            .map(|p| 100.0 * p / height_mm)
            .filter(|x| x.is_finite()),
        forces: forces.len(),
    }
}

/// The metrics of docs/measurements.md, "Metrics" for residuals of `model`'s instrument.
pub fn metrics(model: &Model, r: &Residuals) -> Metrics {
    let h = model.backbone_height_mm();
    Metrics {
        all: phase_metrics(r, None, h),
        load: phase_metrics(r, Some(Phase::Load), h),
        unload: phase_metrics(r, Some(Phase::Unload), h),
    }
}

/// Weighted residuals for least squares and the information criterion: every mean
/// measured quantity against the model, divided by the noise of a mean of T trials,
/// `(model − mean) / (σ / √T)`. A tension without a model state adds a penalty per
/// quantity, so that fits move away from parameters where the model has no answer.
pub fn weighted(data: &Measurements, states: &[Option<State>], noise: &Noise) -> Vec<f64> {
    const UNSOLVED: f64 = 1e3;
    let mut out = Vec::new();
    for (g, s) in data.groups.iter().zip(states) {
        for (q, v) in &g.values {
            let t = (v.len() as f64).sqrt();
            let mean = v.iter().map(|x| x.1).sum::<f64>() / v.len() as f64;
            let Some(s) = s else {
                out.push(UNSOLVED);
                continue;
            };
            let (model, sigma) = model_and_noise(s, *q, noise);
            out.push((model - mean) * t / sigma);
        }
    }
    out
}

/// The model's value of quantity `q` in state `s`, and the noise of one reading of it.
pub fn model_and_noise(s: &State, q: Quantity, noise: &Noise) -> (f64, f64) {
    match q {
        Quantity::Theta => (s.theta_deg(), noise.angle_deg),
        Quantity::ThetaJ(j) => (
            s.notches[j - 1].theta_rad.to_degrees(),
            noise.notch_angle_deg,
        ),
        Quantity::XO2(j) => (s.notches[j - 1].o2[0], noise.position_mm),
        Quantity::YO2(j) => (s.notches[j - 1].o2[1], noise.position_mm),
        Quantity::XO3(j) => (s.notches[j - 1].o3[0], noise.position_mm),
        Quantity::YO3(j) => (s.notches[j - 1].o3[1], noise.position_mm),
    }
}

/// The RMSE a perfect model would show on these data, from the noise: the mean distance
/// of a 2-D normal error of σ/√T per coordinate is `√(π/2) σ/√T`; the angle error is `σ/√T`.
pub fn noise_floor(data: &Measurements, noise: &Noise) -> (f64, f64) {
    let trials: Vec<f64> = data
        .groups
        .iter()
        .map(|g| g.trials().max(1) as f64)
        .collect();
    let inv_sqrt = if trials.is_empty() {
        1.0
    } else {
        (trials.iter().map(|t| 1.0 / t).sum::<f64>() / trials.len() as f64).sqrt()
    };
    (
        noise.angle_deg * inv_sqrt,
        (std::f64::consts::PI / 2.0).sqrt() * noise.position_mm * inv_sqrt,
    )
}
