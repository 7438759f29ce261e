//! G-code dialects: what differs between wire-EDM controllers (program framing, line
//! numbers, comment style, end code, offset register letter, machine-specific M-codes).
//! Threading and cut-condition codes are not standard, so they live in a per-machine
//! table (a TOML file), never in the writer.

use serde::Deserialize;

use crate::error::{ExportError, Result};

/// How comments are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CommentStyle {
    /// `(comment)`, the ISO form.
    Parens,
    /// `; comment`.
    Semicolon,
}

/// A controller dialect. Every field has the ISO default, so a machine file states only
/// what differs.
#[derive(Debug, Clone, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dialect {
    /// Name, written into the header comment.
    pub name: String,
    /// `%` lines framing the program.
    pub percent: bool,
    /// Program number line, e.g. `O1000`.
    pub program_number: Option<String>,
    /// Line numbers `N..` with this increment (none when absent).
    pub line_number_step: Option<u32>,
    /// Decimal places of coordinates (3 = 1 µm, 4 = 0.1 µm).
    pub decimals: usize,
    /// Comment style.
    pub comment: CommentStyle,
    /// Metric mode code written after `G90` (e.g. `G21`), none when absent.
    pub metric: Option<String>,
    /// Letter of the offset register word (`D` or `H`).
    pub offset_letter: char,
    /// Lines after the start point (e.g. wire threading, cut condition `E1001`).
    pub before_cut: Vec<String>,
    /// Lines after each notch (e.g. `M00` to remove the slug).
    pub after_notch: Vec<String>,
    /// Lines before the end code (e.g. wire cut).
    pub before_end: Vec<String>,
    /// Program end: `M02` or `M30`.
    pub end: String,
}

impl Default for Dialect {
    fn default() -> Self {
        Dialect {
            name: "iso".into(),
            percent: false,
            program_number: None,
            line_number_step: None,
            decimals: 4,
            comment: CommentStyle::Parens,
            metric: Some("G21".into()),
            offset_letter: 'D',
            before_cut: Vec::new(),
            after_notch: Vec::new(),
            before_end: Vec::new(),
            end: "M02".into(),
        }
    }
}

/// Names of the built-in dialects.
pub const BUILT_IN: [&str; 2] = ["iso", "fanuc"];

impl Dialect {
    /// A built-in dialect: `iso` (generic ISO, `M02`) or `fanuc` (`%`, `O1000`, line
    /// numbers, `M30`).
    pub fn built_in(name: &str) -> Option<Dialect> {
        match name {
            "iso" => Some(Dialect::default()),
            "fanuc" => Some(Dialect {
                name: "fanuc".into(),
                percent: true,
                program_number: Some("O1000".into()),
                line_number_step: Some(10),
                end: "M30".into(),
                ..Dialect::default()
            }),
            _ => None,
        }
    }

    /// Read a machine file (TOML with the fields of [`Dialect`]); `source` names it in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Dialect> {
        let d: Dialect = toml::from_str(text)
            .map_err(|e| ExportError::input(source, e.message().trim().replace('\n', " ")))?;
        d.validate(source)?;
        Ok(d)
    }

    /// Check the fields a program depends on.
    pub fn validate(&self, source: &str) -> Result<()> {
        if !(3..=6).contains(&self.decimals) {
            return Err(ExportError::input(
                format!("{source}: decimals"),
                format!(
                    "{} decimal places: expected 3 to 6 (1 µm or finer)",
                    self.decimals
                ),
            ));
        }
        if !matches!(self.end.as_str(), "M02" | "M30") {
            return Err(ExportError::input(
                format!("{source}: end"),
                format!("program end `{}`: expected M02 or M30", self.end),
            ));
        }
        if !matches!(self.offset_letter, 'D' | 'H') {
            return Err(ExportError::input(
                format!("{source}: offset_letter"),
                format!(
                    "offset register letter `{}`: expected D or H",
                    self.offset_letter
                ),
            ));
        }
        for (field, lines) in [
            ("before_cut", &self.before_cut),
            ("after_notch", &self.after_notch),
            ("before_end", &self.before_end),
        ] {
            for l in lines.iter() {
                if l.contains('\n') || l.contains('(') || l.contains(';') || l.trim().is_empty() {
                    return Err(ExportError::input(
                        format!("{source}: {field}"),
                        format!("`{l}` must be one non-empty block without comments"),
                    ));
                }
            }
        }
        Ok(())
    }
}
