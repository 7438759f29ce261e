//! The wire-EDM cut files of an instrument, in memory, with the summary that
//! `sidenotch export --json` prints and a design's summary.json records.

use serde::Serialize;
use sidenotch_export::{CutFile, CutSettings, Dialect, Export, Format, Profile, export};
use sidenotch_model::Instrument;

use crate::error::{Error, Result};

/// The largest machine dialect file read (a few hundred bytes in practice).
pub const MAX_DIALECT_BYTES: u64 = 64 << 10;

/// A machine dialect by name: a built-in one (`iso`, …) or a dialect file (read through a
/// bounded reader). `field` names the argument in a refusal (`--dialect`).
pub fn dialect(name: &str, field: &str) -> Result<Dialect> {
    if let Some(d) = Dialect::built_in(name) {
        return Ok(d);
    }
    let path = std::path::Path::new(name);
    if !path.exists() {
        return Err(Error::request(
            field,
            format!(
                "`{}` is neither a built-in dialect ({}) nor a file",
                sidenotch_files::quoted(name),
                sidenotch_export::dialect::BUILT_IN.join(", ")
            ),
        ));
    }
    let text = sidenotch_files::read_text(path, MAX_DIALECT_BYTES, "a dialect file")?;
    Ok(Dialect::from_toml_str(&text, &path.display().to_string())?)
}

/// What one export made (the `files` are filled in by whoever writes them).
#[derive(Debug, Clone, Serialize)]
pub struct CutSummary {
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

/// The cut files of one instrument and their summary.
#[derive(Debug, Clone)]
pub struct CutFiles {
    /// The files (name and bytes), not yet written.
    pub files: Vec<CutFile>,
    /// Their summary, `files` empty until they are written.
    pub summary: CutSummary,
}

/// `name` as a file stem: ASCII letters, digits, `-`, `_` and `.` kept, anything else `_`.
pub fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The cut files of `inst` in `formats`, named after the instrument ([`file_stem`]),
/// with the wire and spark gap of `settings` and the machine `dialect`.
pub fn cut_files(
    inst: &Instrument,
    settings: &CutSettings,
    dialect: &Dialect,
    formats: &[Format],
) -> Result<CutFiles> {
    let profile = Profile::new(inst, settings)?;
    let e: Export = export(&profile, dialect, formats, &file_stem(inst.name()))?;
    let d = &e.deviation;
    let summary = CutSummary {
        name: inst.name().to_string(),
        files: Vec::new(),
        notches: profile.notches.len(),
        kerf_radius_mm: profile.kerf_radius_mm(),
        corner_radius_mm: profile.corner_radius_mm(),
        compensation: settings.compensation.as_str(),
        cut_length_mm: e.inspection.cut_length_mm,
        rapid_length_mm: e.inspection.rapid_length_mm,
        max_deviation_mm: d.position_mm.max(d.opening_mm).max(d.depth_mm),
        geometry_id: sidenotch_export::sheet::geometry_id(&profile),
        warnings: e.warnings(),
    };
    Ok(CutFiles {
        files: e.files,
        summary,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stems_keep_safe_characters_only() {
        assert_eq!(file_stem("design-180deg-12mm"), "design-180deg-12mm");
        assert_eq!(file_stem("a b/c\n"), "a_b_c_");
    }

    #[test]
    fn the_cut_files_of_a_sample_are_named_after_it_and_match_the_config() {
        let inst = sidenotch_model::samples::instrument("sample-1").expect("embedded sample");
        let c = cut_files(
            &inst,
            &CutSettings::default(),
            &Dialect::default(),
            &Format::ALL,
        )
        .expect("sample 1 can be cut");
        let stem = file_stem(inst.name());
        assert!(!c.files.is_empty());
        assert!(
            c.files.iter().all(|f| f.name.starts_with(&stem)),
            "{:?}",
            c.files.iter().map(|f| &f.name).collect::<Vec<_>>()
        );
        assert_eq!(c.summary.notches, inst.notches().len());
        // The read-back cut matches the config to well under a micrometre.
        assert!(
            c.summary.max_deviation_mm < 1e-3,
            "{}",
            c.summary.max_deviation_mm
        );
        assert!(c.summary.kerf_radius_mm > 0.0 && c.summary.cut_length_mm > 0.0);
    }
}
