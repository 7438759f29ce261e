//! Synthetic measurements from any config: the model's Θ and tooth corners at every
//! tension and trial, with seeded Gaussian noise, in the measurement format. Made to look
//! like bench data on request: every trial at its own tensions (`jitter`, as a bench
//! that sets the pull by hand reads it), angles only.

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
    /// Relative standard deviation of each trial's tensions: every nonzero tension of
    /// every trial is drawn as `F · exp(jitter · z)`, so that no two trials share one
    /// (0: every trial at the same tensions). Zero tension stays zero.
    pub jitter: f64,
    /// Write angles only (Θ, and θ_j with `per_notch`), no tooth corners.
    pub angles_only: bool,
    /// Round the recorded tensions \[N\], angles \[deg\] and coordinates \[mm\] to
    /// these steps, as a bench's instruments read them (0: not rounded). The model is
    /// solved at the tension applied, not at the rounded reading.
    pub round: [f64; 3],
}

impl Default for SynthSettings {
    fn default() -> Self {
        SynthSettings {
            forces: (0..=20).map(|k| 0.1 * k as f64).collect(),
            unload: false,
            trials: 5,
            noise_mm: 0.06,
            noise_deg: 1.5,
            seed: 1,
            per_notch: false,
            jitter: 0.0,
            angles_only: false,
            round: [0.0; 3],
        }
    }
}

/// Most redraws of one jittered unloading tension that came out above the trial's peak.
const MAX_REDRAWS: usize = 1000;

/// `f · exp(jitter · z)`, z standard normal; no draw without jitter (so that the noise of
/// a seed stays what it was before jitter existed).
fn jittered(f: f64, jitter: f64, unit: &Normal<f64>, rng: &mut Xoshiro256PlusPlus) -> f64 {
    if jitter == 0.0 || f == 0.0 {
        f
    } else {
        f * (jitter * unit.sample(rng)).exp()
    }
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
    for (what, v) in ["--round-n", "--round-deg", "--round-mm"]
        .iter()
        .zip(s.round)
    {
        if !v.is_finite() || v < 0.0 {
            return Err(MeasureError::request(
                *what,
                format!("{v}: a rounding step must be finite and ≥ 0"),
            ));
        }
    }
    let round = |x: f64, step: f64| {
        if step > 0.0 {
            ((x / step).round() * step * 1e9).round() / 1e9
        } else {
            x
        }
    };
    if !s.jitter.is_finite() || !(0.0..=0.5).contains(&s.jitter) {
        return Err(MeasureError::request(
            "--jitter",
            format!(
                "{}: a relative spread of the tensions in [0, 0.5]",
                s.jitter
            ),
        ));
    }
    let model = inst.model()?;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(s.seed);
    let pos = Normal::new(0.0, s.noise_mm)
        .map_err(|e| MeasureError::request("--noise-mm", e.to_string()))?;
    let ang = Normal::new(0.0, s.noise_deg)
        .map_err(|e| MeasureError::request("--noise-deg", e.to_string()))?;
    let unit =
        Normal::new(0.0, 1.0).map_err(|e| MeasureError::request("--jitter", e.to_string()))?;
    let mut groups: Vec<Group> = Vec::new();
    let mut points = Vec::new();
    for trial in 1..=s.trials {
        // The same series for every trial without jitter: solve it once.
        if s.jitter == 0.0 && trial > 1 {
            break;
        }
        // Redraw a trial whose jittered readings would round to one tension twice.
        let mut tries = 0;
        let loads = loop {
            let mut loads: Vec<f64> = s
                .forces
                .iter()
                .map(|&f| jittered(f, s.jitter, &unit, &mut rng))
                .collect();
            loads.sort_by(f64::total_cmp);
            let distinct = loads
                .windows(2)
                .all(|w| round(w[1], s.round[0]) > round(w[0], s.round[0]));
            if distinct || s.jitter == 0.0 {
                break loads;
            }
            tries += 1;
            if tries >= MAX_REDRAWS {
                return Err(MeasureError::request(
                    "--jitter",
                    format!(
                        "{}: the jittered tensions of a trial keep coinciding (at --round-n {}); use a smaller jitter or wider tension steps",
                        s.jitter, s.round[0]
                    ),
                ));
            }
        };
        let mut series: Vec<(Phase, f64)> = loads.iter().map(|&f| (Phase::Load, f)).collect();
        if s.unload {
            let peak = loads.last().copied().unwrap_or(0.0);
            let mut back = Vec::with_capacity(loads.len());
            for &f in s.forces.iter().rev().skip(1) {
                let mut tries = 0;
                let v = loop {
                    let v = jittered(f, s.jitter, &unit, &mut rng);
                    if v < peak || tries >= MAX_REDRAWS {
                        break v.min(peak);
                    }
                    tries += 1;
                };
                back.push(v);
            }
            back.sort_by(|a, b| b.total_cmp(a));
            series.push((Phase::Unload, peak));
            series.extend(back.into_iter().map(|f| (Phase::Unload, f)));
        }
        points.push(Solver::new(&model).history_phased(&series)?);
    }
    let key = |p: Phase, f: f64| (p == Phase::Unload, f.to_bits());
    let mut index = BTreeMap::new();
    for trial in 1..=s.trials {
        let path = &points[if s.jitter == 0.0 {
            0
        } else {
            trial as usize - 1
        }];
        for p in path {
            let Some(st) = &p.state else { continue };
            let reading = round(p.force_n, s.round[0]);
            let g = *index.entry(key(p.phase, reading)).or_insert_with(|| {
                groups.push(Group {
                    phase: p.phase,
                    force_n: reading,
                    values: BTreeMap::new(),
                });
                groups.len() - 1
            });
            let g = &mut groups[g];
            let mut put = |q: Quantity, v: f64| {
                let step = if matches!(q, Quantity::Theta | Quantity::ThetaJ(_)) {
                    s.round[1]
                } else {
                    s.round[2]
                };
                g.values.entry(q).or_default().push((trial, round(v, step)))
            };
            put(Quantity::Theta, st.theta_deg() + ang.sample(&mut rng));
            for (j, n) in st.notches.iter().enumerate() {
                let j = j + 1;
                if s.per_notch {
                    put(
                        Quantity::ThetaJ(j),
                        n.theta_rad.to_degrees() + ang.sample(&mut rng),
                    );
                }
                if !s.angles_only {
                    put(Quantity::XO2(j), n.o2[0] + pos.sample(&mut rng));
                    put(Quantity::YO2(j), n.o2[1] + pos.sample(&mut rng));
                    put(Quantity::XO3(j), n.o3[0] + pos.sample(&mut rng));
                    put(Quantity::YO3(j), n.o3[1] + pos.sample(&mut rng));
                }
            }
        }
    }
    groups.sort_by(|a, b| match (a.phase, b.phase) {
        (Phase::Load, Phase::Unload) => std::cmp::Ordering::Less,
        (Phase::Unload, Phase::Load) => std::cmp::Ordering::Greater,
        (Phase::Load, Phase::Load) => a.force_n.total_cmp(&b.force_n),
        (Phase::Unload, Phase::Unload) => b.force_n.total_cmp(&a.force_n),
    });
    let out = Measurements {
        file: format!("synthetic data of {}", inst.name),
        groups,
        ignored: Vec::new(),
        ignored_columns: Vec::new(),
    };
    // Whatever is written must read back (a trial reading one rounded tension twice
    // would not).
    Measurements::parse(&out.file, &out.to_csv()).map_err(|e| {
        MeasureError::request(
            "synth",
            format!(
                "the synthesized data do not read back ({e}): use a smaller --jitter or --round-n"
            ),
        )
    })?;
    Ok(out)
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
            ..Default::default()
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
