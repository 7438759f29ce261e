//! `sidenotch export`: wire-EDM cut files (DXF, ISO G-code, SVG drawing, cut sheet) of an
//! instrument config, each program read back and inspected before it is written.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use sidenotch_export::{Compensation, CutSettings, Dialect, Format, Profile, export};
use sidenotch_model::Instrument;

use crate::args::{create_dir, load_instrument, output_dir, parse_length};
use crate::error::input;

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
    pub wire: String,
    /// Spark gap (overcut per side).
    #[arg(
        long = "spark-gap",
        default_value = "0.02mm",
        value_name = "LENGTH",
        allow_hyphen_values = true
    )]
    pub spark_gap: String,
    /// Approach from the start point down to the air level above the tube.
    #[arg(
        long = "lead-in",
        default_value = "1mm",
        value_name = "LENGTH",
        allow_hyphen_values = true
    )]
    pub lead_in: String,
    /// Retreat from the air level to the end point.
    #[arg(
        long = "lead-out",
        default_value = "1mm",
        value_name = "LENGTH",
        allow_hyphen_values = true
    )]
    pub lead_out: String,
    /// Height of the air moves between notches above the wire-side wall.
    #[arg(long, default_value = "0.5mm", value_name = "LENGTH")]
    pub clearance: String,
    /// Plain tube kept proximal of the last notch for clamping (base length).
    #[arg(long, default_value = "10mm", value_name = "LENGTH")]
    pub clamp: String,
    /// Notch-bottom corner radius (default: wire radius + spark gap, the smallest).
    #[arg(long = "corner-radius", value_name = "LENGTH")]
    pub corner_radius: Option<String>,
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
    pub tolerance: String,
}

/// The largest machine dialect file read (a few hundred bytes in practice).
pub const MAX_DIALECT_BYTES: u64 = 64 << 10;

impl CutArgs {
    /// The settings, every length parsed with its unit.
    pub fn settings(&self) -> Result<CutSettings> {
        Ok(CutSettings {
            wire_diameter_mm: parse_length(&self.wire, "--wire")?,
            spark_gap_mm: parse_length(&self.spark_gap, "--spark-gap")?,
            lead_in_mm: parse_length(&self.lead_in, "--lead-in")?,
            lead_out_mm: parse_length(&self.lead_out, "--lead-out")?,
            clearance_mm: parse_length(&self.clearance, "--clearance")?,
            clamp_length_mm: parse_length(&self.clamp, "--clamp")?,
            corner_radius_mm: self
                .corner_radius
                .as_deref()
                .map(|c| parse_length(c, "--corner-radius"))
                .transpose()?,
            compensation: Compensation::parse(&self.compensation)?,
            offset_register: self.offset_register,
            tolerance_mm: parse_length(&self.tolerance, "--cut-tolerance")?,
        })
    }

    /// The dialect: a built-in name or a machine file.
    pub fn dialect(&self) -> Result<Dialect> {
        if let Some(d) = Dialect::built_in(&self.dialect) {
            return Ok(d);
        }
        let path = Path::new(&self.dialect);
        if !path.exists() {
            return Err(input(format!(
                "--dialect: `{}` is neither a built-in dialect ({}) nor a file",
                sidenotch_files::quoted(&self.dialect),
                sidenotch_export::dialect::BUILT_IN.join(", ")
            )));
        }
        let text = sidenotch_files::read_text(path, MAX_DIALECT_BYTES, "a dialect file")?;
        Ok(Dialect::from_toml_str(&text, &path.display().to_string())?)
    }
}

/// What one export wrote.
#[derive(Serialize)]
pub struct ExportSummary {
    /// Instrument name.
    pub name: String,
    /// Files written.
    pub files: Vec<String>,
    /// Notches cut.
    pub notches: usize,
    /// Kerf radius = wire radius + spark gap \[mm\].
    pub kerf_radius_mm: f64,
    /// Corner radius at the notch bottoms \[mm\].
    pub corner_radius_mm: f64,
    /// Compensation mode.
    pub compensation: &'static str,
    /// Cutting length of the program \[mm\].
    pub cut_length_mm: f64,
    /// Rapid length \[mm\].
    pub rapid_length_mm: f64,
    /// Largest deviation of the read-back cut from the config (positions, openings, depths) \[mm\].
    pub max_deviation_mm: f64,
    /// Geometry id (matches the program, drawing and sheet).
    pub geometry_id: String,
    /// User text written with characters replaced (outside printable ASCII, or reserved
    /// by the file at that place); absent when there were none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// Build and write the cut files of `inst` into `dir`; file names from the instrument's name.
pub fn write_cut_files(
    inst: &Instrument,
    settings: &CutSettings,
    dialect: &Dialect,
    formats: &[Format],
    dir: &Path,
) -> Result<ExportSummary> {
    let profile = Profile::new(inst, settings)?;
    let stem = crate::args::sanitize(inst.name());
    let e = export(&profile, dialect, formats, &stem)?;
    // Every file refused before the first is written.
    crate::files::plan_all(
        &e.files
            .iter()
            .map(|f| dir.join(&f.name))
            .collect::<Vec<_>>(),
    )?;
    create_dir(dir)?;
    let mut files = Vec::new();
    for f in &e.files {
        let path = dir.join(&f.name);
        crate::files::write(&path, &f.bytes)?;
        files.push(path.display().to_string());
    }
    let d = &e.deviation;
    let warnings = e.warnings();
    for w in &warnings {
        eprintln!("warning: cut files: {w}");
    }
    Ok(ExportSummary {
        name: inst.name().to_string(),
        files,
        notches: profile.notches.len(),
        kerf_radius_mm: profile.kerf_radius_mm(),
        corner_radius_mm: profile.corner_radius_mm(),
        compensation: settings.compensation.as_str(),
        cut_length_mm: e.inspection.cut_length_mm,
        rapid_length_mm: e.inspection.rapid_length_mm,
        max_deviation_mm: d.position_mm.max(d.opening_mm).max(d.depth_mm),
        geometry_id: sidenotch_export::sheet::geometry_id(&profile),
        warnings,
    })
}

pub fn run(a: ExportArgs) -> Result<()> {
    let inst = load_instrument(a.config.as_deref())?;
    let formats = Format::parse_list(&a.format)?;
    let settings = a.cut.settings()?;
    let dialect = a.cut.dialect()?;
    let dir = output_dir(a.out.as_deref(), "export", inst.name());
    let s = write_cut_files(&inst, &settings, &dialect, &formats, &dir)?;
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
