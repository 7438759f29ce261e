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
    /// The metrics of docs/measurements.md, "Metrics".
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
    let chi2: f64 = w.iter().map(|x| x * x).sum();
    // No infinity reaches a result: the metrics are absent where they would be one
    // (metrics::rms), and a χ² or a floor that overflows refuses the data.
    crate::metrics::check_chi2(&data.file, &[chi2, fa, fp])?;
    Ok(Comparison {
        metrics: m,
        summary,
        noise: *noise,
        noise_floor: [fa, fp],
        chi2,
        residual_count: w.len(),
        residuals: r,
        states,
    })
}

/// Compare `inst` with `data`, the noise estimated from the trials.
pub fn compare(inst: &Instrument, data: &Measurements) -> Result<Comparison> {
    let model = inst.model();
    compare_model(model, data, &estimate(data))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::samples;

    fn all_finite(c: &Comparison) -> bool {
        let m = &c.metrics;
        [m.all, m.load, m.unload].iter().all(|p| {
            [
                p.angle_rmse_deg,
                p.angle_rmse_pct,
                p.position_rmse_mm,
                p.position_rmse_pct,
                p.notch_angle_rmse_deg,
            ]
            .iter()
            .flatten()
            .all(|x| x.is_finite())
        }) && c.chi2.is_finite()
            && c.noise_floor.iter().all(|x| x.is_finite())
    }

    /// Found by an adversarial user: "RMSE inf°". A reading of 1e200° squared overflows;
    /// the reader now refuses it, and data built in code that hold one are refused by
    /// `compare` instead of giving an infinite RMSE.
    #[test]
    fn a_huge_reading_gives_no_infinite_rmse() {
        let inst = samples::instrument("sample-1").unwrap();
        let text = "phase,trial,force_N,quantity,notch,value\nload,1,0,theta_deg,,0\nload,1,0.5,theta_deg,,1e200\n";
        let e = Measurements::parse("d.csv", text).unwrap_err().to_string();
        assert!(e.contains("a reading must be within"), "{e}");
        // The same data, built without the reader.
        let mut data = Measurements::parse("d.csv", &text.replace("1e200", "1")).unwrap();
        data.groups[1]
            .values
            .get_mut(&crate::data::Quantity::Theta)
            .unwrap()[0]
            .1 = 1e200;
        match compare(&inst, &data) {
            Ok(c) => assert!(all_finite(&c), "{:?}", c.metrics),
            Err(e) => assert!(e.to_string().contains("residuals overflow"), "{e}"),
        }
        let r = crate::metrics::residuals(&data, &predict(inst.model(), &data).unwrap());
        let m = crate::metrics::metrics(inst.model(), &r);
        assert_eq!(m.all.angle_rmse_deg, None, "an overflowing RMSE is absent");
    }

    /// A measured angle range of a few ulp made the RMSE in % infinite ("(inf %)"): the
    /// file reads, and the percentage is absent.
    #[test]
    fn a_vanishing_angle_range_gives_no_infinite_percentage() {
        let inst = samples::instrument("sample-1").unwrap();
        let text = "phase,trial,force_N,quantity,notch,value\nload,1,0,theta_deg,,0\nload,1,0.5,theta_deg,,1e-310\n";
        let data = Measurements::parse("d.csv", text).unwrap();
        let c = compare(&inst, &data).unwrap();
        assert!(
            c.metrics
                .all
                .angle_rmse_deg
                .is_some_and(|a| a.is_finite() && a > 1.0)
        );
        assert_eq!(c.metrics.all.angle_rmse_pct, None);
        assert!(all_finite(&c));
    }

    /// One reading, and zero-noise data (every trial alike): finite metrics, floors and χ².
    #[test]
    fn single_rows_and_noiseless_trials_stay_finite() {
        let inst = samples::instrument("sample-1").unwrap();
        let one = Measurements::parse(
            "d.csv",
            "phase,trial,force_N,quantity,notch,value\nload,1,0.3,theta_deg,,10\n",
        )
        .unwrap();
        let c = compare(&inst, &one).unwrap();
        assert!(all_finite(&c));
        assert_eq!(c.metrics.all.angle_rmse_pct, None);
        let same = Measurements::parse(
            "d.csv",
            "phase,trial,force_N,quantity,notch,value\nload,1,0.3,theta_deg,,10\nload,2,0.3,theta_deg,,10\nload,1,0.6,theta_deg,,20\nload,2,0.6,theta_deg,,20\n",
        )
        .unwrap();
        let c = compare(&inst, &same).unwrap();
        assert!(all_finite(&c) && c.noise.angle_deg > 0.0, "{:?}", c.noise);
    }
}
