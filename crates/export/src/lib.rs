//! Wire-EDM cut files for side-notched tube instruments: the side profile of any
//! instrument config in the frame of docs/formats.md §4, as a DXF drawing, an ISO G-code
//! program, an SVG shop drawing and a cut sheet. Every program is read back by an
//! independent G-code reader and inspected before it is handed out: the notches the wire
//! cuts must match the config within 1 µm and no cut may enter a tooth or a beam.
//!
//! Modules, one concept each: [`settings`] (wire, gap, approach, compensation),
//! [`profile`] (the side profile), [`geometry`] (lines and arcs), [`toolpath`] (the comb
//! route), [`dialect`] and [`gcode`] (the program), [`machine`] (the reader),
//! [`inspect`] (the removed region measured), [`dxf_file`], [`drawing`], [`sheet`],
//! [`safe_text`] (the one gate of user text into every file), [`limits`] (the bounds
//! checked before anything grows with a user's number).

pub mod dialect;
pub mod drawing;
pub mod dxf_file;
pub mod error;
pub mod gcode;
pub mod geometry;
pub mod inspect;
pub mod limits;
pub mod machine;
pub mod profile;
pub mod safe_text;
pub mod settings;
pub mod sheet;
pub mod toolpath;

pub use dialect::Dialect;
pub use error::{ExportError, Result};
pub use inspect::{Deviation, Inspection};
pub use machine::Machine;
pub use profile::Profile;
pub use safe_text::Sanitized;
pub use settings::{Compensation, CutSettings};
pub use toolpath::Toolpath;

/// Largest deviation of the read-back program from the config that is accepted \[mm\].
pub const PROGRAM_TOLERANCE_MM: f64 = 1e-3;

/// A kind of cut file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// DXF R12 drawing (`.dxf`).
    Dxf,
    /// ISO G-code (`.nc`).
    Gcode,
    /// SVG shop drawing (`.svg`).
    Svg,
    /// Cut sheet (`-sheet.md` and `-sheet.csv`).
    Sheet,
}

impl Format {
    /// Every format.
    pub const ALL: [Format; 4] = [Format::Dxf, Format::Gcode, Format::Svg, Format::Sheet];

    /// The files of this format for the stem `stem` (`stem.nc`, `stem-sheet.md`, ...).
    pub fn file_names(self, stem: &str) -> Vec<String> {
        match self {
            Format::Dxf => vec![format!("{stem}.dxf")],
            Format::Gcode => vec![format!("{stem}.nc")],
            Format::Svg => vec![format!("{stem}.svg")],
            Format::Sheet => vec![format!("{stem}-sheet.md"), format!("{stem}-sheet.csv")],
        }
    }

    /// The word of `--format`: `dxf`, `gcode`, `svg` or `sheet`.
    pub fn as_str(self) -> &'static str {
        match self {
            Format::Dxf => "dxf",
            Format::Gcode => "gcode",
            Format::Svg => "svg",
            Format::Sheet => "sheet",
        }
    }

    /// Parse `dxf`, `gcode`, `svg`, `sheet`, or `all`.
    pub fn parse_list(text: &str) -> Result<Vec<Format>> {
        let mut out = Vec::new();
        for word in text.split(',').map(str::trim) {
            match word.to_ascii_lowercase().as_str() {
                "dxf" => out.push(Format::Dxf),
                "gcode" | "nc" => out.push(Format::Gcode),
                "svg" => out.push(Format::Svg),
                "sheet" => out.push(Format::Sheet),
                "all" => out.extend(Format::ALL),
                other => {
                    return Err(ExportError::input(
                        "--format",
                        format!(
                            "unknown format `{other}` (expected dxf, gcode, svg, sheet or all)"
                        ),
                    ));
                }
            }
        }
        out.sort();
        out.dedup();
        Ok(out)
    }
}

/// One file to write.
#[derive(Debug, Clone, PartialEq)]
pub struct CutFile {
    /// File name (no directory).
    pub name: String,
    /// Contents.
    pub bytes: Vec<u8>,
}

/// The files and what the read-back found.
#[derive(Debug, Clone)]
pub struct Export {
    /// Files in the order of the formats.
    pub files: Vec<CutFile>,
    /// The route as programmed.
    pub toolpath: Toolpath,
    /// The inspection of the program as read back.
    pub inspection: Inspection,
    /// Its deviation from the config.
    pub deviation: Deviation,
    /// Largest difference of the DXF as read back from the geometry written \[mm\].
    pub dxf_difference_mm: Option<f64>,
    /// User text that could not be written as it was (characters outside printable ASCII,
    /// or reserved by the file at that place), one entry per file kind and field, in the
    /// order of the files; empty for ordinary names. [`Export::warnings`] words it.
    pub sanitized: Vec<Sanitized>,
}

impl Export {
    /// The replacements in [`Export::sanitized`] as lines for the user, e.g.
    /// `name: 2 characters outside printable ASCII replaced by '_'`.
    pub fn warnings(&self) -> Vec<String> {
        safe_text::warnings(&self.sanitized)
    }
}

/// Characters a file stem may not contain besides those outside printable ASCII: path
/// separators and what Windows refuses in a file name.
const STEM_RESERVED: &[char] = &['/', '\\', ':', '*', '?', '"', '<', '>', '|'];

/// Build the cut files of a profile; `stem` names them (`stem.dxf`, `stem.nc`, ...).
///
/// Refuses (an input error) a dialect that [`Dialect::validate`] refuses and a stem that
/// is not a plain file name (printable ASCII without `/ \\ : * ? " < > |`).
pub fn export(p: &Profile, dialect: &Dialect, formats: &[Format], stem: &str) -> Result<Export> {
    dialect.validate("--dialect")?;
    if stem
        .chars()
        .any(|c| !safe_text::is_printable_ascii(c) || STEM_RESERVED.contains(&c))
    {
        return Err(ExportError::input(
            "file stem",
            format!(
                "`{}`: a file name must be printable ASCII without / \\ : * ? \" < > |",
                safe_text::shown(stem)
            ),
        ));
    }
    let path = toolpath::toolpath(p);
    // Checked by `Profile::new` already; again here for a profile built field by field.
    p.check_wire_path(&path, &p.source)?;
    let mut sanitized = Vec::new();
    let mut program_report = Vec::new();
    let program = gcode::write(p, &path, dialect, &mut program_report);
    let run = Machine::new()
        .with_offset(p.settings.offset_register, p.kerf_radius_mm())
        .run(&program)
        .map_err(|e| {
            ExportError::Inspection(format!("the written program does not read back: {e}"))
        })?;
    let inspection = inspect::inspect(p, &run);
    let deviation = inspection.deviation(p);
    if !deviation.within(PROGRAM_TOLERANCE_MM) {
        return Err(ExportError::Inspection(format!(
            "{} of {} notches found, deviations: position {:.2e} mm, opening {:.2e} mm, depth {:.2e} mm",
            deviation.count.0,
            deviation.count.1,
            deviation.position_mm,
            deviation.opening_mm,
            deviation.depth_mm
        )));
    }
    if inspection.worst_intrusion.depth_mm > PROGRAM_TOLERANCE_MM {
        let w = &inspection.worst_intrusion;
        return Err(ExportError::Inspection(format!(
            "the wire cuts {:.4} mm into a {} at line {} (X {:.4} Y {:.4})",
            w.depth_mm, w.into, w.line, w.at_mm[0], w.at_mm[1]
        )));
    }
    if let Some(line) = inspection.rapids_in_tube.first() {
        return Err(ExportError::Inspection(format!(
            "the rapid move at line {line} touches the tube"
        )));
    }
    let wire: Vec<geometry::Segment> = run.moves.iter().map(|m| m.seg).collect();
    let mut files = Vec::new();
    let mut dxf_difference_mm = None;
    let names: Vec<String> = formats.iter().flat_map(|f| f.file_names(stem)).collect();
    for f in formats {
        match f {
            Format::Dxf => {
                let segs = dxf_file::layers(p, &wire);
                let bytes = dxf_file::write(&segs, &mut sanitized)?;
                let back = dxf_file::read(&bytes)?;
                let diff = dxf_file::max_difference(&segs, &back).ok_or_else(|| {
                    ExportError::Inspection(
                        "the DXF reads back with other entities than were written".into(),
                    )
                })?;
                if diff > 1e-9 {
                    return Err(ExportError::Inspection(format!(
                        "the DXF reads back {diff:.2e} mm off"
                    )));
                }
                dxf_difference_mm = Some(diff);
                files.push(CutFile {
                    name: format!("{stem}.dxf"),
                    bytes,
                });
            }
            Format::Gcode => {
                sanitized.append(&mut program_report);
                files.push(CutFile {
                    name: format!("{stem}.nc"),
                    bytes: program.clone().into_bytes(),
                });
            }
            Format::Svg => files.push(CutFile {
                name: format!("{stem}.svg"),
                bytes: drawing::svg(p, &wire, &mut sanitized).into_bytes(),
            }),
            Format::Sheet => {
                files.push(CutFile {
                    name: format!("{stem}-sheet.md"),
                    bytes: sheet::markdown(p, &path, &inspection, &names, &mut sanitized)
                        .into_bytes(),
                });
                files.push(CutFile {
                    name: format!("{stem}-sheet.csv"),
                    bytes: sheet::csv(p).into_bytes(),
                });
            }
        }
    }
    Ok(Export {
        files,
        toolpath: path,
        inspection,
        deviation,
        dxf_difference_mm,
        sanitized,
    })
}
