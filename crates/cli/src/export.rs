//! `sidenotch export`: wire-EDM cut files (DXF, ISO G-code, SVG drawing, cut sheet) of an
//! instrument config, each program read back and inspected before it is written.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use sidenotch::cut::{CutFiles, CutSummary, cut_files};
use sidenotch_export::{Compensation, CutSettings, Dialect, Format};
use sidenotch_model::Instrument;

use crate::args::{load_instrument, output_dir};
use crate::files::Session;
use crate::quantity::LengthMm;

/// Arguments of `export`.
#[derive(Args, Debug, Clone)]
pub struct ExportArgs {
    /// Instrument config (TOML), e.g. a design.toml. Default: the paper's sample 1, embedded.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Files to write: dxf, gcode, svg, sheet or all (comma-separated).
    #[arg(long, default_value = "all", value_name = "LIST")]
    pub format: String,
    /// Output folder. Default: out/export-<name>/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub cut: CutArgs,
    /// Print a JSON summary (files, inspection) on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The cut settings, shared with `sidenotch-design`.
#[derive(Args, Debug, Clone)]
pub struct CutArgs {
    /// EDM wire diameter.
    #[arg(
        long = "wire",
        default_value = "0.25mm",
        value_name = "LENGTH",
        allow_hyphen_values = true
    )]
    pub wire: LengthMm,
    /// Spark gap (overcut per side).
    #[arg(
        long = "spark-gap",
        default_value = "0.02mm",
        value_name = "LENGTH",
        allow_hyphen_values = true
    )]
    pub spark_gap: LengthMm,
    /// Approach from the start point down to the air level above the tube.
    #[arg(
        long = "lead-in",
        default_value = "1mm",
        value_name = "LENGTH",
        allow_hyphen_values = true
    )]
    pub lead_in: LengthMm,
    /// Retreat from the air level to the end point.
    #[arg(
        long = "lead-out",
        default_value = "1mm",
        value_name = "LENGTH",
        allow_hyphen_values = true
    )]
    pub lead_out: LengthMm,
    /// Height of the air moves between notches above the wire-side wall.
    #[arg(long, default_value = "0.5mm", value_name = "LENGTH")]
    pub clearance: LengthMm,
    /// Plain tube kept proximal of the last notch for clamping (base length).
    #[arg(long, default_value = "10mm", value_name = "LENGTH")]
    pub clamp: LengthMm,
    /// Notch-bottom corner radius (default: wire radius + spark gap, the smallest).
    #[arg(long = "corner-radius", value_name = "LENGTH")]
    pub corner_radius: Option<LengthMm>,
    /// Wire compensation: path (computed into the coordinates), g41 or g42 (controller).
    #[arg(long, default_value = "path", value_name = "MODE")]
    pub compensation: String,
    /// Offset register for g41/g42 (D1 by default).
    #[arg(long = "offset-register", default_value_t = 1, value_name = "N")]
    pub offset_register: u32,
    /// G-code dialect: iso, fanuc, or a machine file (TOML, see docs/export.md).
    #[arg(long, default_value = "iso", value_name = "NAME|FILE")]
    pub dialect: String,
    /// Dimensional tolerance stated on the cut sheet.
    #[arg(
        long = "cut-tolerance",
        default_value = "0.01mm",
        value_name = "LENGTH"
    )]
    pub tolerance: LengthMm,
}

impl CutArgs {
    /// The settings (the lengths were parsed with their units by the command line).
    pub fn settings(&self) -> Result<CutSettings> {
        Ok(CutSettings {
            wire_diameter_mm: self.wire.mm(),
            spark_gap_mm: self.spark_gap.mm(),
            lead_in_mm: self.lead_in.mm(),
            lead_out_mm: self.lead_out.mm(),
            clearance_mm: self.clearance.mm(),
            clamp_length_mm: self.clamp.mm(),
            corner_radius_mm: self.corner_radius.map(LengthMm::mm),
            compensation: Compensation::parse(&self.compensation)?,
            offset_register: self.offset_register,
            tolerance_mm: self.tolerance.mm(),
        })
    }

    /// The dialect: a built-in name or a machine file.
    pub fn dialect(&self) -> Result<Dialect> {
        Ok(sidenotch::cut::dialect(&self.dialect, "--dialect")?)
    }
}

/// Build and write the cut files of `inst` into `dir`; file names from the instrument's
/// name. Every file is refused (if it must be) before the first is written.
pub fn write_cut_files(
    session: &Session,
    inst: &Instrument,
    settings: &CutSettings,
    dialect: &Dialect,
    formats: &[Format],
    dir: &Path,
) -> Result<CutSummary> {
    write_cut(session, &cut_files(inst, settings, dialect, formats)?, dir)
}

/// Write cut files made in memory into `dir`; the summary names the files written.
pub fn write_cut(session: &Session, cut: &CutFiles, dir: &Path) -> Result<CutSummary> {
    session.plan_all(
        &cut.files
            .iter()
            .map(|f| dir.join(&f.name))
            .collect::<Vec<_>>(),
    )?;
    session.create_dir(dir)?;
    let mut summary = cut.summary.clone();
    for f in &cut.files {
        let path = dir.join(&f.name);
        session.write(&path, &f.bytes)?;
        summary.files.push(path.display().to_string());
    }
    for w in &summary.warnings {
        eprintln!("warning: cut files: {w}");
    }
    Ok(summary)
}

pub fn run(a: ExportArgs, session: &Session) -> Result<()> {
    let inst = load_instrument(a.config.as_deref())?;
    let formats = Format::parse_list(&a.format)?;
    let settings = a.cut.settings()?;
    let dialect = a.cut.dialect()?;
    let dir = output_dir(a.out.as_deref(), "export", inst.name());
    let s = write_cut_files(session, &inst, &settings, &dialect, &formats, &dir)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    println!(
        "{}: {} notches, kerf radius {:.4} mm, corner radius {:.4} mm, compensation {}",
        sidenotch_files::quoted(&s.name),
        s.notches,
        s.kerf_radius_mm,
        s.corner_radius_mm,
        s.compensation
    );
    println!(
        "program read back: every notch within {:.1e} mm of the config, no cut into a tooth; {:.2} mm cutting, {:.2} mm air moves",
        s.max_deviation_mm, s.cut_length_mm, s.rapid_length_mm
    );
    for f in &s.files {
        println!("wrote {f}");
    }
    Ok(())
}
