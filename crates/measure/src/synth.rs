//! Synthetic measurements from any config: the model's Θ and tooth corners at every
//! tension and trial, with seeded Gaussian noise, in the measurement format. Made to look
//! like bench data on request: every trial at its own tensions (`jitter`, as a bench
//! that sets the pull by hand reads it), angles only.

use std::collections::BTreeMap;

use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use rand_xoshiro::Xoshiro256PlusPlus;
use sidenotch_model::{Instrument, LoadPoint, Model, Phase, Solver};

use crate::data::{Group, MAX_ROWS, Measurements, Quantity};
use crate::error::{MeasureError, Result};
use crate::quote::short_number;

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

/// Most trials one synthesis draws (`--trials`).
pub const MAX_TRIALS: u32 = 1000;

/// Largest standard deviation of the noise (`--noise-deg`, `--noise-mm`) \[deg or mm\]:
/// beyond, a draw could leave the range of a reading
/// ([`MAX_ABS_READING`](crate::data::MAX_ABS_READING)).
pub const MAX_NOISE: f64 = 1000.0;

/// Finest rounding step (`--round-n`, `--round-deg`, `--round-mm`): the measurement CSV
/// keeps 9 decimals (0 still means "not rounded").
pub const MIN_ROUND_STEP: f64 = 1e-9;

/// The rows `s` would write for an instrument of `notches` notches: trials × tensions ×
/// (1 + unload) × quantities per tension (Θ, θ_j with `per_notch`, four corner coordinates
/// per notch unless `angles_only`). Saturates instead of overflowing.
pub fn planned_rows(s: &SynthSettings, notches: usize) -> u128 {
    let phases = if s.unload { 2 } else { 1 };
    (s.trials as u128)
        .saturating_mul(s.forces.len() as u128)
        .saturating_mul(phases)
        .saturating_mul(per_tension(s, notches) as u128)
}

/// Quantities written per tension and trial.
fn per_tension(s: &SynthSettings, notches: usize) -> usize {
    1 + if s.per_notch { notches } else { 0 } + if s.angles_only { 0 } else { 4 * notches }
}

/// Every check of `s` that needs no solve, budgets first, for an instrument of `notches`
/// notches: at most [`MAX_TRIALS`] trials, at most [`MAX_ROWS`] rows
/// ([`planned_rows`]: what the measurement reader accepts), tensions finite, ≥ 0 and
/// strictly increasing, noise in [0, [`MAX_NOISE`]], rounding steps 0 or at least
/// [`MIN_ROUND_STEP`], jitter in [0, 0.5], and without jitter no two tensions rounding to
/// one reading. [`synth`] calls it first; a command calls it before any other work.
pub fn check_settings(s: &SynthSettings, notches: usize) -> Result<()> {
    if s.trials == 0 || s.trials > MAX_TRIALS {
        return Err(MeasureError::request(
            "--trials",
            format!("{}: from 1 to {MAX_TRIALS} trials", s.trials),
        ));
    }
    if s.forces.is_empty() {
        return Err(MeasureError::request(
            "--forces",
            "give at least one tension",
        ));
    }
    let rows = planned_rows(s, notches);
    if rows > MAX_ROWS as u128 {
        let per = per_tension(s, notches);
        return Err(MeasureError::request(
            "--trials",
            format!(
                "{} trials × {} tensions{} × {per} quantities = {rows} rows: a measurement file may have at most {MAX_ROWS} (fewer --trials or tensions, or --angles-only)",
                s.trials,
                s.forces.len(),
                if s.unload { " × 2 phases" } else { "" },
            ),
        ));
    }
    if let Some(f) = s.forces.iter().find(|f| !f.is_finite() || **f < 0.0) {
        return Err(MeasureError::request(
            "--forces",
            format!("{} N: a tension must be finite and ≥ 0", short_number(*f)),
        ));
    }
    if s.forces.windows(2).any(|w| w[1] <= w[0]) {
        return Err(MeasureError::request(
            "--forces",
            "tensions must strictly increase (the unloading series is appended with --unload)",
        ));
    }
    for (what, v) in [("--noise-mm", s.noise_mm), ("--noise-deg", s.noise_deg)] {
        if !v.is_finite() || !(0.0..=MAX_NOISE).contains(&v) {
            return Err(MeasureError::request(
                what,
                format!(
                    "{}: a standard deviation must be finite, ≥ 0 and at most {MAX_NOISE}",
                    short_number(v)
                ),
            ));
        }
    }
    for (what, v) in ["--round-n", "--round-deg", "--round-mm"]
        .iter()
        .zip(s.round)
    {
        if !v.is_finite() || v < 0.0 || (v > 0.0 && v < MIN_ROUND_STEP) {
            return Err(MeasureError::request(
                *what,
                format!(
                    "{}: a rounding step must be 0 (not rounded) or a finite step ≥ {MIN_ROUND_STEP:e}",
                    short_number(v)
                ),
            ));
        }
    }
    if !s.jitter.is_finite() || !(0.0..=0.5).contains(&s.jitter) {
        return Err(MeasureError::request(
            "--jitter",
            format!(
                "{}: a relative spread of the tensions in [0, 0.5]",
                short_number(s.jitter)
            ),
        ));
    }
    if s.jitter == 0.0
        && let Some(w) = s
            .forces
            .windows(2)
            .find(|w| round(w[1], s.round[0]) <= round(w[0], s.round[0]))
    {
        return Err(MeasureError::request(
            "--round-n",
            format!(
                "{}: the tensions {} and {} N round to one reading; use a finer step",
                short_number(s.round[0]),
                short_number(w[0]),
                short_number(w[1])
            ),
        ));
    }
    Ok(())
}

/// `x` rounded to `step` (0: unrounded), kept to 9 decimals.
fn round(x: f64, step: f64) -> f64 {
    if step > 0.0 {
        ((x / step).round() * step * 1e9).round() / 1e9
    } else {
        x
    }
}

/// `f · exp(jitter · z)`, z standard normal; no draw without jitter (so that the noise of
/// a seed stays what it was before jitter existed).
fn jittered(f: f64, jitter: f64, unit: &Normal<f64>, rng: &mut Xoshiro256PlusPlus) -> f64 {
    if jitter == 0.0 || f == 0.0 {
        f
    } else {
        f * (jitter * unit.sample(rng)).exp()
    }
}

/// Synthesized measurements and what was left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Synthesized {
    /// The measurements (they read back with [`Measurements::parse`]).
    pub data: Measurements,
    /// Tensions of the load histories (per trial with jitter, once without) at which the
    /// model has no solution — the sequential solver's gaps, tensions beyond where the
    /// traced path stops — left out of `data` (a command says "k tensions had no
    /// solution and were left out").
    pub unsolved: usize,
}

/// The load history `series` of `model`: its points, and how many tensions of `series`
/// were dropped for want of a solution. When the history fails, the tensions beyond
/// where the traced loading path stops are dropped (and the whole unloading series when
/// its peak is among them); failing still, the unloading series is dropped (its path
/// from the peak cannot be traced); failing with loading tensions only, it is an error.
fn solve_series(model: &Model, series: &[(Phase, f64)]) -> Result<(Vec<LoadPoint>, usize)> {
    let mut series = series.to_vec();
    let mut dropped = 0;
    while !series.is_empty() {
        let mut solver = Solver::new(model);
        let e = match solver.history_phased(&series) {
            Ok(points) => return Ok((points, dropped)),
            Err(e) => e,
        };
        let top = match solver.loading_path() {
            Ok(p) if !p.is_complete() => p.max_tension(),
            _ => f64::INFINITY,
        };
        let keep: Vec<(Phase, f64)> = if series.iter().any(|p| p.1 > top) {
            let peak = series
                .iter()
                .filter(|p| p.0 == Phase::Load)
                .map(|p| p.1)
                .fold(0.0, f64::max);
            series
                .iter()
                .copied()
                .filter(|&(ph, f)| f <= top && (ph == Phase::Load || peak <= top))
                .collect()
        } else {
            series
                .iter()
                .copied()
                .filter(|p| p.0 == Phase::Load)
                .collect()
        };
        if keep.len() == series.len() {
            return Err(e.into());
        }
        dropped += series.len() - keep.len();
        series = keep;
    }
    Ok((Vec::new(), dropped))
}

/// Synthesize measurements of `inst` ([`synthesize`] without the count of what was left
/// out).
pub fn synth(inst: &Instrument, s: &SynthSettings) -> Result<Measurements> {
    synthesize(inst, s).map(|x| x.data)
}

/// Synthesize measurements of `inst`: every row is one its reader accepts. Tensions
/// without a solution are left out and counted; none left is an input error.
pub fn synthesize(inst: &Instrument, s: &SynthSettings) -> Result<Synthesized> {
    check_settings(s, inst.notches().len())?;
    let model = inst.model();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(s.seed);
    let pos = Normal::new(0.0, s.noise_mm)
        .map_err(|e| MeasureError::request("--noise-mm", e.to_string()))?;
    let ang = Normal::new(0.0, s.noise_deg)
        .map_err(|e| MeasureError::request("--noise-deg", e.to_string()))?;
    let unit =
        Normal::new(0.0, 1.0).map_err(|e| MeasureError::request("--jitter", e.to_string()))?;
    let mut groups: Vec<Group> = Vec::new();
    let mut points = Vec::new();
    let mut unsolved = 0usize;
    let mut asked = 0usize;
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
                        short_number(s.jitter),
                        short_number(s.round[0])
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
        let (path, dropped) = solve_series(model, &series)?;
        asked += series.len();
        unsolved += dropped + path.iter().filter(|p| p.state.is_none()).count();
        points.push(path);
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
    if groups.is_empty() {
        return Err(MeasureError::request(
            "--forces",
            format!(
                "the model of {} has no solution at any of the {asked} tensions asked for: nothing to write",
                inst.name()
            ),
        ));
    }
    groups.sort_by(|a, b| match (a.phase, b.phase) {
        (Phase::Load, Phase::Unload) => std::cmp::Ordering::Less,
        (Phase::Unload, Phase::Load) => std::cmp::Ordering::Greater,
        (Phase::Load, Phase::Load) => a.force_n.total_cmp(&b.force_n),
        (Phase::Unload, Phase::Unload) => b.force_n.total_cmp(&a.force_n),
    });
    let out = Measurements {
        file: format!("synthetic data of {}", inst.name()),
        groups,
        ignored: Vec::new(),
        ignored_rest: Default::default(),
        ignored_columns: Vec::new(),
    };
    // Whatever is written must read back (the checks above make it so; this is the
    // guarantee, not a hope).
    Measurements::parse(&out.file, &out.to_csv()).map_err(|e| {
        MeasureError::request(
            "synth",
            format!(
                "the synthesized data do not read back ({e}): use a smaller --jitter or --round-n"
            ),
        )
    })?;
    Ok(Synthesized {
        data: out,
        unsolved,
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
            ..Default::default()
        }
    }

    /// Budgets before any work: a million trials, or more rows than the reader takes,
    /// are refused naming the option and the limit.
    #[test]
    fn budgets_are_checked_before_any_work() {
        let inst = samples::instrument("sample-1").unwrap();
        let n = inst.notches().len();
        let mut s = settings(1);
        s.trials = 1_000_000;
        let e = synth(&inst, &s).unwrap_err().to_string();
        assert_eq!(e, "--trials: 1000000: from 1 to 1000 trials");
        s.trials = 0;
        assert!(check_settings(&s, n).is_err());
        // 1000 trials × 11 tensions × 2 phases × (1 + 4n) quantities.
        s.trials = 1000;
        assert_eq!(planned_rows(&s, n), 1000 * 11 * 2 * (1 + 4 * n as u128));
        let e = check_settings(&s, n).unwrap_err().to_string();
        assert!(
            e.starts_with("--trials: 1000 trials × 11 tensions × 2 phases × 25 quantities = 550000 rows: a measurement file may have at most 200000"),
            "{e}"
        );
        s.angles_only = true;
        s.unload = false;
        assert_eq!(planned_rows(&s, n), 11_000);
        assert!(check_settings(&s, n).is_ok());
        s.forces = (0..=200_000).map(|k| k as f64 * 1e-3).collect();
        s.trials = 1;
        assert!(
            check_settings(&s, n)
                .unwrap_err()
                .to_string()
                .contains("200001 rows")
        );
        for (bad, needle) in [
            (
                SynthSettings {
                    noise_deg: 1e300,
                    ..settings(1)
                },
                "--noise-deg: 1e300",
            ),
            (
                SynthSettings {
                    round: [1e-320, 0.0, 0.0],
                    ..settings(1)
                },
                "--round-n",
            ),
            (
                SynthSettings {
                    forces: vec![0.0, 0.5, 0.5],
                    ..settings(1)
                },
                "strictly increase",
            ),
            (
                SynthSettings {
                    forces: vec![],
                    ..settings(1)
                },
                "at least one tension",
            ),
            (
                SynthSettings {
                    forces: vec![0.1, 0.2],
                    round: [1.0, 0.0, 0.0],
                    ..settings(1)
                },
                "0.1 and 0.2 N round to one reading",
            ),
            (
                SynthSettings {
                    jitter: f64::NAN,
                    ..settings(1)
                },
                "--jitter: NaN",
            ),
        ] {
            let e = check_settings(&bad, n).unwrap_err().to_string();
            assert!(e.contains(needle), "{needle}: {e}");
        }
    }

    /// Tensions beyond where the traced path stops are left out and counted (their
    /// unloading series too, whose peak is beyond); every row written reads back; with
    /// nothing left, an input error.
    #[test]
    fn tensions_without_a_solution_are_left_out_and_counted() {
        let text = include_str!("../../model/tests/regressions/tracer-stops-early.toml");
        let inst =
            Instrument::from_toml_str(text, "t.toml", std::path::Path::new("."), "t").unwrap();
        let s = SynthSettings {
            forces: (0..=10).map(|k| k as f64).collect(),
            unload: true,
            trials: 2,
            ..settings(3)
        };
        // Loading reaches 10 N; the unloading path from there stops at about 7.8 N.
        let out = synthesize(&inst, &s).unwrap();
        let kept = out.data.groups.len();
        assert!(!out.data.has_unloading());
        assert_eq!((kept, out.unsolved), (11, 11));
        let again = Measurements::parse("x.csv", &out.data.to_csv()).unwrap();
        assert_eq!(again.to_csv(), out.data.to_csv());
        // The loading path stops at about 27 N: 30 N and beyond are left out.
        let out = synthesize(
            &inst,
            &SynthSettings {
                forces: vec![0.0, 10.0, 30.0, 40.0],
                unload: false,
                ..s.clone()
            },
        )
        .unwrap();
        assert_eq!((out.data.groups.len(), out.unsolved), (2, 2));
        let s = SynthSettings {
            forces: vec![50.0, 60.0],
            ..s
        };
        let e = synthesize(&inst, &s).unwrap_err();
        assert!(e.is_input_error());
        assert!(
            e.to_string()
                .contains("no solution at any of the 4 tensions"),
            "{e}"
        );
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
