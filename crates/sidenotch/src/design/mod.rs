//! The design workflow: search → the design's config as text → read back through the
//! forward model's public API → verified on a dense force grid → its cut files, all in
//! memory. `sidenotch-design` runs this and writes what it returns; a program (or the
//! Python package) runs it the same way.

mod material;
mod summary;
mod tables;

pub use material::{MaterialChoice, MaterialSyntax};
pub use summary::{SummaryOptions, round9, summary_json};
pub use tables::{evaluations_csv, pareto_csv};

use std::path::Path;

use sidenotch_export::{CutSettings, Dialect, Format};
use sidenotch_model::Instrument;
use sidenotch_optimizer::{Checked, DesignOutcome, Observer, Verification, design_checked, verify};

use crate::config_text::config_text;
use crate::cut::{CutFiles, cut_files};
use crate::error::{Error, Result};

/// The design's config in a design folder.
pub const DESIGN_CONFIG: &str = "design.toml";

/// Tensions of the verification's dense force grid.
pub const VERIFY_GRID: usize = 400;

/// A finished design run.
#[derive(Debug)]
pub struct DesignRun {
    /// The design's name (its config's `name`, its cut files' stem).
    pub name: String,
    /// The search: every evaluation, the finalists, the choice.
    pub outcome: DesignOutcome,
    /// The design's config text, as it is to be written ([`config_text`]).
    pub config_toml: String,
    /// The design as read back from `config_toml`: what was verified and is cut.
    pub instrument: Instrument,
    /// The forward-model check of the design read back.
    pub verification: Verification,
    /// Its cut files with the wire and spark gap of the problem, or why they cannot be made
    /// (the design is still reported: the cut is the shop's step, not the design's).
    pub cut: std::result::Result<CutFiles, Error>,
}

/// Search `problem`, then prove the design: its config text (for `config_path`, which
/// names it in messages and anchors a measured curve's path), read back, verified on
/// [`VERIFY_GRID`] tensions, and its cut files made.
pub fn design_and_verify(
    problem: Checked<'_>,
    observer: &dyn Observer,
    name: &str,
    config_path: &Path,
) -> Result<DesignRun> {
    let outcome = design_checked(problem, observer)?;
    let problem = problem.problem();
    let chosen = outcome.design();
    let layout = &outcome.layouts[chosen.layout];
    let inst = problem
        .base
        .to_builder()
        .notches(layout.notches(&chosen.evaluation.x))
        .name(name.to_string())
        .build()?;
    let config_toml = config_text(&inst, config_path);
    // The proof: the written text, read back, through the forward model's public API.
    let base_dir = config_path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let instrument = Instrument::from_toml_str(
        &config_toml,
        &config_path.display().to_string(),
        base_dir,
        "design",
    )?;
    let verification = verify(problem, &instrument, VERIFY_GRID)?;
    let settings = CutSettings {
        wire_diameter_mm: problem.manufacturing.wire_diameter_mm,
        spark_gap_mm: problem.manufacturing.spark_gap_mm,
        ..CutSettings::default()
    };
    let cut = cut_files(&instrument, &settings, &Dialect::default(), &Format::ALL);
    Ok(DesignRun {
        name: name.to_string(),
        outcome,
        config_toml,
        instrument,
        verification,
        cut,
    })
}

/// `design-180deg-12mm`: the default name of a design for `target_deg` and `lumen_mm`.
pub fn default_name(target_deg: f64, lumen_mm: f64) -> String {
    format!(
        "design-{}-{}",
        short_name(target_deg, "deg"),
        short_name(lumen_mm, "mm")
    )
}

/// `180deg`, `92.5deg`: short names for folders.
pub fn short_name(v: f64, unit: &str) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s}{unit}")
}
