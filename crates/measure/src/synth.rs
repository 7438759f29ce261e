//! Synthetic measurements from any config: the model's Θ and tooth corners at every
//! tension and trial, with seeded Gaussian noise, in the measurement format.

use std::collections::BTreeMap;

use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use rand_xoshiro::Xoshiro256PlusPlus;
use sidenotch_model::{Instrument, Phase, Solver};

use crate::data::{Group, Measurements, Quantity};
use crate::error::{MeasureError, Result};

/// What to synthesize.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthSettings {
    /// Loading tensions (increasing) \[N\].
    pub forces: Vec<f64>,
    /// Append the unloading series from the largest tension back.
    pub unload: bool,
    /// Trials (each an independent draw of the noise).
    pub trials: u32,
    /// Standard deviation of each coordinate of each point \[mm\].
    pub noise_mm: f64,
    /// Standard deviation of Θ (and of θ_j) \[deg\].
    pub noise_deg: f64,
    /// Seed of the generator (the same seed gives the same file).
    pub seed: u64,
    /// Also write θ_j of every notch.
    pub per_notch: bool,
}

/// Synthesize measurements of `inst`.
pub fn synth(inst: &Instrument, s: &SynthSettings) -> Result<Measurements> {
    if s.trials == 0 {
        return Err(MeasureError::request("--trials", "at least one trial"));
    }
    for (what, v) in [("--noise-mm", s.noise_mm), ("--noise-deg", s.noise_deg)] {
        if !v.is_finite() || v < 0.0 {
            return Err(MeasureError::request(
                what,
                format!("{v}: a standard deviation must be finite and ≥ 0"),
            ));
        }
    }
    if s.forces.windows(2).any(|w| w[1] < w[0]) {
        return Err(MeasureError::request(
            "--forces",
            "tensions must increase (the unloading series is appended with --unload)",
        ));
    }
    let model = inst.model()?;
    let mut series: Vec<(Phase, f64)> = s.forces.iter().map(|&f| (Phase::Load, f)).collect();
    if s.unload {
        series.extend(s.forces.iter().rev().map(|&f| (Phase::Unload, f)));
    }
    let points = Solver::new(&model).history_phased(&series)?;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(s.seed);
    let pos = Normal::new(0.0, s.noise_mm)
        .map_err(|e| MeasureError::request("--noise-mm", e.to_string()))?;
    let ang = Normal::new(0.0, s.noise_deg)
        .map_err(|e| MeasureError::request("--noise-deg", e.to_string()))?;
    let mut groups: Vec<Group> = points
        .iter()
        .map(|p| Group {
            phase: p.phase,
            force_n: p.force_n,
            values: BTreeMap::new(),
        })
        .collect();
    for trial in 1..=s.trials {
        for (g, p) in groups.iter_mut().zip(&points) {
            let Some(st) = &p.state else { continue };
            let mut put = |q: Quantity, v: f64| g.values.entry(q).or_default().push((trial, v));
            put(Quantity::Theta, st.theta_deg() + ang.sample(&mut rng));
            for (j, n) in st.notches.iter().enumerate() {
                let j = j + 1;
                if s.per_notch {
                    put(
                        Quantity::ThetaJ(j),
                        n.theta_rad.to_degrees() + ang.sample(&mut rng),
                    );
                }
                put(Quantity::XO2(j), n.o2[0] + pos.sample(&mut rng));
                put(Quantity::YO2(j), n.o2[1] + pos.sample(&mut rng));
                put(Quantity::XO3(j), n.o3[0] + pos.sample(&mut rng));
                put(Quantity::YO3(j), n.o3[1] + pos.sample(&mut rng));
            }
        }
    }
    Ok(Measurements {
        file: format!("synthetic data of {}", inst.name),
        groups,
        ignored: Vec::new(),
        ignored_columns: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::noise::estimate;
    use sidenotch_model::samples;

    fn settings(seed: u64) -> SynthSettings {
        SynthSettings {
            forces: (0..=10).map(|k| 0.2 * k as f64).collect(),
            unload: true,
            trials: 5,
            noise_mm: 0.06,
            noise_deg: 1.5,
            seed,
            per_notch: false,
        }
    }

    #[test]
    fn same_seed_same_data_and_the_noise_is_recovered() {
        let inst = samples::instrument("sample-1").unwrap();
        let a = synth(&inst, &settings(7)).unwrap();
        let b = synth(&inst, &settings(7)).unwrap();
        assert_eq!(a.to_csv(), b.to_csv());
        assert_ne!(a.to_csv(), synth(&inst, &settings(8)).unwrap().to_csv());
        let again = Measurements::parse("x.csv", &a.to_csv()).unwrap();
        assert_eq!(again.groups.len(), 22);
        let n = estimate(&again);
        assert!((n.position_mm - 0.06).abs() < 0.006, "{}", n.position_mm);
        assert!((n.angle_deg - 1.5).abs() < 0.3, "{}", n.angle_deg);
    }
}
