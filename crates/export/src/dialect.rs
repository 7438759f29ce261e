//! G-code dialects: what differs between wire-EDM controllers (program framing, line
//! numbers, comment style, end code, offset register letter, machine-specific M-codes).
//! Threading and cut-condition codes are not standard, so they live in a per-machine
//! table (a TOML file), never in the writer.

use serde::Deserialize;

use crate::error::{ExportError, Result};
use crate::limits::{MAX_CODE_CHARS, MAX_DIALECT_LINES};
use crate::safe_text;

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
        let d: Dialect = toml::from_str(text).map_err(|e| {
            ExportError::input(
                source,
                safe_text::shown(&e.message().trim().replace(['\n', '\r'], " ")),
            )
        })?;
        d.validate(source)?;
        Ok(d)
    }

    /// Check the fields a program depends on. Codes (`program_number`, `metric`, the lines
    /// of `before_cut`, `after_notch`, `before_end`) are written as blocks of their own,
    /// so each must be one block a controller cannot split or end early: printable ASCII
    /// only (no CR, LF, tab or other control character, nothing beyond ASCII), no `%` (the
    /// program delimiter, written only by `percent`), no comment delimiter `(` `)` `;`,
    /// words of a letter and a number (`M60`, `E1001`), at most [`MAX_CODE_CHARS`]
    /// characters, at most [`MAX_DIALECT_LINES`] per list. `program_number` is `O` and 1
    /// to 8 digits; `end` is `M02` or `M30`. The `name` is text, not a code: it is written
    /// into a comment through [`crate::safe_text`].
    pub fn validate(&self, source: &str) -> Result<()> {
        let field = |f: &str| format!("{source}: {f}");
        if !(3..=6).contains(&self.decimals) {
            return Err(ExportError::input(
                field("decimals"),
                format!(
                    "{} decimal places: expected 3 to 6 (1 µm or finer)",
                    self.decimals
                ),
            ));
        }
        if !matches!(self.end.as_str(), "M02" | "M30") {
            return Err(ExportError::input(
                field("end"),
                format!(
                    "program end `{}`: expected M02 or M30",
                    safe_text::shown(&self.end)
                ),
            ));
        }
        if !matches!(self.offset_letter, 'D' | 'H') {
            return Err(ExportError::input(
                field("offset_letter"),
                format!(
                    "offset register letter `{}`: expected D or H",
                    safe_text::shown(&self.offset_letter.to_string())
                ),
            ));
        }
        if let Some(step) = self.line_number_step
            && !(1..=MAX_LINE_NUMBER_STEP).contains(&step)
        {
            return Err(ExportError::input(
                field("line_number_step"),
                format!("line numbers in steps of {step}: expected 1 to {MAX_LINE_NUMBER_STEP}"),
            ));
        }
        if let Some(o) = &self.program_number {
            check_code(&field("program_number"), o)?;
            let digits = o.strip_prefix(['O', 'o']).unwrap_or("");
            if !(1..=8).contains(&digits.len()) || !digits.bytes().all(|b| b.is_ascii_digit()) {
                return Err(ExportError::input(
                    field("program_number"),
                    format!(
                        "`{}`: expected `O` and 1 to 8 digits (e.g. O1000)",
                        safe_text::shown(o)
                    ),
                ));
            }
        }
        if let Some(m) = &self.metric {
            check_code(&field("metric"), m)?;
        }
        for (name, lines) in [
            ("before_cut", &self.before_cut),
            ("after_notch", &self.after_notch),
            ("before_end", &self.before_end),
        ] {
            if lines.len() > MAX_DIALECT_LINES {
                return Err(ExportError::input(
                    field(name),
                    format!("{} codes: at most {MAX_DIALECT_LINES}", lines.len()),
                ));
            }
            for (i, l) in lines.iter().enumerate() {
                check_code(&field(&format!("{name}[{}]", i + 1)), l)?;
            }
        }
        Ok(())
    }
}

/// Largest increment of the line numbers `N..`.
pub const MAX_LINE_NUMBER_STEP: u32 = 10_000;

/// One dialect code as one block: see [`Dialect::validate`].
fn check_code(field: &str, code: &str) -> Result<()> {
    let rule =
        "a code must be one block of printable ASCII, without `%`, comments or control characters";
    let refuse = |what: String| {
        Err(ExportError::input(
            field,
            format!("`{}` contains {what}: {rule}", safe_text::shown(code)),
        ))
    };
    if code.trim().is_empty() {
        return Err(ExportError::input(field, "an empty code: remove it"));
    }
    for c in code.chars() {
        match c {
            '\r' => return refuse("a carriage return (CR)".into()),
            '\n' => return refuse("a line feed (LF)".into()),
            c if c.is_control() => {
                return refuse(format!("the control character U+{:04X}", c as u32));
            }
            c if !c.is_ascii() => {
                return refuse(format!("the non-ASCII character U+{:04X}", c as u32));
            }
            '%' => {
                return refuse(
                    "`%`, the program delimiter (set `percent = true` for % lines)".into(),
                );
            }
            '(' | ')' | ';' => return refuse(format!("the comment delimiter `{c}`")),
            _ => {}
        }
    }
    if code.chars().count() > MAX_CODE_CHARS {
        return Err(ExportError::input(
            field,
            format!(
                "a code of {} characters: at most {MAX_CODE_CHARS}",
                code.chars().count()
            ),
        ));
    }
    crate::machine::words(0, code).map_err(|e| {
        let why = match e {
            ExportError::Program { message, .. } => message,
            other => other.to_string(),
        };
        ExportError::input(
            field,
            format!(
                "`{}`: {why} (a code is words of a letter and a number, e.g. M60 or E1001)",
                safe_text::shown(code)
            ),
        )
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refusal(toml: &str) -> String {
        let e = Dialect::from_toml_str(toml, "shop.toml").unwrap_err();
        assert!(e.is_input_error(), "{e}");
        let text = e.to_string();
        assert!(
            !text.chars().any(|c| c.is_control()),
            "the message is one line: {text:?}"
        );
        text
    }

    #[test]
    fn the_built_in_dialects_and_the_documented_machine_file_are_accepted() {
        for name in BUILT_IN {
            Dialect::built_in(name).unwrap().validate(name).unwrap();
        }
        let doc = "name = \"shop-a\"\npercent = false\nprogram_number = \"O2001\"\nline_number_step = 10\ndecimals = 4\ncomment = \"parens\"\nmetric = \"G21\"\noffset_letter = \"D\"\nbefore_cut = [\"M60\", \"E1001\"]\nafter_notch = [\"M00\"]\nbefore_end = [\"M50\"]\nend = \"M02\"\n";
        Dialect::from_toml_str(doc, "shop.toml").unwrap();
    }

    #[test]
    fn codes_that_could_end_a_block_or_start_one_are_refused_naming_the_field() {
        for (toml, field, what) in [
            (
                "before_cut = [\"M60\", \"M00\\rG00 X-50 Y-50\"]",
                "shop.toml: before_cut[2]",
                "carriage return (CR)",
            ),
            (
                "after_notch = [\"M00\\nG00 X-50\"]",
                "shop.toml: after_notch[1]",
                "line feed (LF)",
            ),
            (
                "before_end = [\"M50\\t\"]",
                "shop.toml: before_end[1]",
                "control character U+0009",
            ),
            (
                "before_end = [\"M50 é\"]",
                "shop.toml: before_end[1]",
                "non-ASCII character U+00E9",
            ),
            ("before_cut = [\"%\"]", "shop.toml: before_cut[1]", "`%`"),
            (
                "after_notch = [\"M00 (slug)\"]",
                "shop.toml: after_notch[1]",
                "comment delimiter `(`",
            ),
            (
                "after_notch = [\"M00 ; slug\"]",
                "shop.toml: after_notch[1]",
                "comment delimiter `;`",
            ),
            (
                "after_notch = [\"M00)\"]",
                "shop.toml: after_notch[1]",
                "`)`",
            ),
            ("before_cut = [\" \"]", "shop.toml: before_cut[1]", "empty"),
            (
                "before_cut = [\"#100=1\"]",
                "shop.toml: before_cut[1]",
                "words of a letter and a number",
            ),
            (
                "program_number = \"O1000\\rG00 X-50\"",
                "shop.toml: program_number",
                "carriage return",
            ),
            (
                "program_number = \"O1000 G00 X-50\"",
                "shop.toml: program_number",
                "`O` and 1 to 8 digits",
            ),
            ("metric = \"G21\\n\"", "shop.toml: metric", "line feed"),
            (
                "end = \"M02\\r\"",
                "shop.toml: end",
                "`M02\\r`: expected M02 or M30",
            ),
            (
                "line_number_step = 0",
                "shop.toml: line_number_step",
                "expected 1 to 10000",
            ),
        ] {
            let text = refusal(toml);
            assert!(
                text.starts_with(&format!("{field}: ")) && text.contains(what),
                "{toml}: {text}"
            );
        }
        let many = format!(
            "after_notch = [{}]",
            vec!["\"M00\""; MAX_DIALECT_LINES + 1].join(", ")
        );
        assert!(refusal(&many).contains("33 codes: at most 32"));
        let long = format!("before_cut = [\"M{}\"]", "0".repeat(MAX_CODE_CHARS));
        assert!(refusal(&long).contains("at most 100"));
    }

    #[test]
    fn the_name_is_text_not_a_code() {
        // Written through safe_text into a comment, so any text is accepted here.
        let d = Dialect::from_toml_str("name = \"shop (a)\\r\\nM30\"", "shop.toml").unwrap();
        assert_eq!(d.name, "shop (a)\r\nM30");
    }
}
