//! `diagnose` as one call: every candidate effect fitted and ranked, or the greedy error
//! ladder (`sidenotch diagnose --json`), and the bench declaration it credits effects by.

use sidenotch_measure::{DiagnoseSettings, FitSettings, Greedy, Measurements, diagnose, greedy};
use sidenotch_model::Instrument;

use crate::{Error, Result};

/// The bench items a diagnosis can be told of.
pub const BENCH_ITEMS: [&str; 2] = ["insert", "tip_contact"];

/// `inst` with `items` (`insert`, `tip_contact`) added to its `[bench]`; `option` names the
/// argument in errors.
pub fn declare_bench(inst: Instrument, items: &[String], option: &str) -> Result<Instrument> {
    if items.is_empty() {
        return Ok(inst);
    }
    let mut parts = inst.to_builder();
    for item in items {
        match item.trim() {
            "insert" => parts.bench.insert = true,
            "tip_contact" | "tip-contact" => parts.bench.tip_contact = true,
            other => {
                return Err(Error::request(
                    format!("{option} {}", sidenotch_files::escape_bounded(other, 80)),
                    "the bench items are insert and tip_contact",
                ));
            }
        }
    }
    Ok(parts.build()?)
}

/// How [`run_diagnosis`] runs.
#[derive(Debug, Clone, Copy, Default)]
pub struct Mode {
    /// The error ladder: add the best significant effect, refit, repeat.
    pub greedy: bool,
    /// Fit rest angles the data read at zero tension (by default those readings set them).
    pub fit_rest_angles: bool,
    /// No predictive checks.
    pub no_predictive: bool,
}

pub use sidenotch_measure::diagnose::Progress;

/// The diagnosis of `inst` against `data` (greedy or one round). Without `greedy` the
/// result's final instrument is the best eligible candidate's (the baseline when none is).
pub fn run_diagnosis(
    inst: &Instrument,
    data: &Measurements,
    exclude: &[String],
    refit: &[String],
    mode: Mode,
    progress: Option<Progress<'_>>,
) -> Result<Greedy> {
    data.check_notches(inst.notches().len())?;
    sidenotch_measure::diagnose::check_exclude(exclude)?;
    let settings = DiagnoseSettings {
        exclude: exclude.to_vec(),
        progress,
        fit: FitSettings {
            pin_rest_angles: !mode.fit_rest_angles,
            ..Default::default()
        },
        no_predictive: mode.no_predictive,
        refit: refit.to_vec(),
    };
    if mode.greedy {
        return Ok(greedy(inst, data, &settings)?);
    }
    let first = diagnose(inst, data, &settings)?;
    let best = first.candidates.iter().find(|c| c.eligible);
    Ok(Greedy {
        instrument: best.map_or_else(
            || first.baseline_instrument.clone(),
            |c| c.instrument.clone(),
        ),
        final_metrics: best.map_or(first.baseline.metrics, |c| c.metrics),
        final_chi2: best.map_or(first.baseline.chi2, |c| c.chi2),
        stopped: String::new(),
        final_verdict: first.verdict.clone(),
        first,
        ladder: Vec::new(),
    })
}
