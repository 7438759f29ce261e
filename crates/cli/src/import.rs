//! `sidenotch import`: a wide bench table to the measurement CSV.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use sidenotch_measure::data::MAX_FILE_BYTES;
use sidenotch_measure::wide::{
    AngleUnit, ColumnSpec, ForceUnit, ImportReport, ImportSettings, LengthUnit, NotchOrder,
    PhaseRule, Unit, import,
};

use crate::error::input;
use crate::files::Session;

/// Arguments of `import`.
#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The wide table (CSV, TSV or a spreadsheet's CSV export: comma, semicolon or tab
    /// delimited; a decimal comma with semicolons or tabs).
    #[arg(long, value_name = "FILE")]
    pub wide: PathBuf,
    /// Which column holds what: key=COLUMN,… with keys trial, phase, force, theta (the
    /// total angle), and per-notch lists notch, x_O2, y_O2, x_O3, y_O3 (A|B|C or a range
    /// A..D). A column by its header or by position, #k.
    #[arg(long, value_name = "MAPPING")]
    pub columns: String,
    /// Order of the per-notch columns: base-first (the first is the notch nearest the
    /// base) or distal-first. Required when notch columns are mapped.
    #[arg(long, value_name = "ORDER")]
    pub notch_order: Option<String>,
    /// Unit of the tension: N, mN or gf (default: the header's, else N).
    #[arg(long, value_name = "UNIT")]
    pub force_unit: Option<String>,
    /// Unit of the angles: deg or rad (default: the headers', else deg).
    #[arg(long, value_name = "UNIT")]
    pub angle_unit: Option<String>,
    /// Unit of the positions: mm or um (default: the headers', else mm).
    #[arg(long, value_name = "UNIT")]
    pub length_unit: Option<String>,
    /// `infer`: each trial loads up to its largest tension and unloads after it (without
    /// a phase column, a falling tension is otherwise refused).
    #[arg(long, value_name = "RULE")]
    pub phase: Option<String>,
    /// The instrument's config: the number of notch columns must match its notches.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Measurement CSV to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Report<'a> {
    input: String,
    output: String,
    #[serde(flatten)]
    report: &'a ImportReport,
}

fn read_table(path: &std::path::Path) -> Result<String> {
    match sidenotch_files::read_text(path, MAX_FILE_BYTES, "a table") {
        Err(sidenotch_files::FileError::NotText { offset, .. }) => Err(input(format!(
            "{}: not UTF-8 text (byte {offset}): export the sheet as CSV UTF-8",
            sidenotch_files::shown(path)
        ))),
        r => Ok(r?),
    }
}

/// Run `import`: a wide bench table written as the measurement CSV.
pub fn run(a: ImportArgs, session: &Session) -> Result<()> {
    let notches = match &a.config {
        Some(p) => Some(sidenotch_model::Instrument::load(p)?.notches().len()),
        None => None,
    };
    let phase = match a.phase.as_deref() {
        None => PhaseRule::Column,
        Some("infer") => PhaseRule::Infer,
        Some(other) => {
            return Err(input(format!(
                "--phase {other}: the only rule is `infer` (or map a phase column)"
            )));
        }
    };
    let settings = ImportSettings {
        columns: ColumnSpec::parse(&a.columns)?,
        notch_order: a
            .notch_order
            .as_deref()
            .map(NotchOrder::parse)
            .transpose()?,
        force_unit: a
            .force_unit
            .as_deref()
            .map(ForceUnit::from_flag)
            .transpose()?,
        angle_unit: a
            .angle_unit
            .as_deref()
            .map(AngleUnit::from_flag)
            .transpose()?,
        length_unit: a
            .length_unit
            .as_deref()
            .map(LengthUnit::from_flag)
            .transpose()?,
        phase,
        notches,
    };
    session.check_new(&a.out)?;
    let text = read_table(&a.wide)?;
    let got = import(&a.wide.display().to_string(), &text, &settings)?;
    session.write(&a.out, &got.csv)?;
    if a.json {
        let r = Report {
            input: a.wide.display().to_string(),
            output: a.out.display().to_string(),
            report: &got.report,
        };
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!("{} → {}", a.wide.display(), a.out.display());
        for line in got.report.lines() {
            println!("  {line}");
        }
    }
    Ok(())
}
