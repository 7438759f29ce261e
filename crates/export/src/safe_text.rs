//! Safe text in cut files. Every piece of user-provided text (the design name, its config
//! file name, the material, the dialect name, DXF layer names, file names) passes through
//! [`clean`] where it enters a writer: it comes out as printable ASCII (0x20 space to 0x7E
//! `~`), with every other character and every character the file reserves at that place
//! replaced by [`REPLACEMENT`], and each replacement is recorded as a [`Sanitized`] entry
//! that the export hands back (`Export::sanitized`), so the caller can tell the user.
//!
//! Why: a controller may end a block at a carriage return, so a name `x\rG00 X-50 Y-50` in
//! a comment would run `G00 X-50 Y-50`; a `)` ends a comment early; a `%` ends the program
//! on tape-style controllers; a line break in a DXF value shifts every group code after it;
//! `<` in the SVG opens an element. What is reserved where:
//!
//! | file | place | replaced besides non-printable characters |
//! |---|---|---|
//! | G-code | comments | `(` `)` `;` `%` (the delimiters of both comment styles and the program delimiter) |
//! | DXF | layer names | `<` `>` `/` `\` `"` `:` `;` `?` `*` `|` `=` `` ` `` `,` (not allowed in names by AutoCAD) |
//! | SVG | text | nothing; `&` `<` `>` `"` `'` are XML-escaped ([`xml_escape`]) |
//! | cut sheet | Markdown | `|` (splits a table cell), `<` `>` (raw HTML) |

use std::borrow::Cow;

use crate::Format;

/// The character that replaces every character that may not be written.
pub const REPLACEMENT: char = '_';

/// Characters reserved inside a G-code comment: the delimiters of both comment styles and
/// the program delimiter.
pub const GCODE_COMMENT_RESERVED: &[char] = &['(', ')', ';', '%'];

/// Characters AutoCAD does not allow in a layer name.
pub const DXF_NAME_RESERVED: &[char] = &[
    '<', '>', '/', '\\', '"', ':', ';', '?', '*', '|', '=', '`', ',',
];

/// Characters reserved in the Markdown cut sheet: the table-cell separator and the
/// brackets of raw HTML.
pub const MARKDOWN_RESERVED: &[char] = &['|', '<', '>'];

/// Characters reserved in the text of the SVG drawing (none: it is XML-escaped instead).
pub const SVG_RESERVED: &[char] = &[];

/// True for printable ASCII: 0x20 (space) to 0x7E (`~`).
pub fn is_printable_ascii(c: char) -> bool {
    (' '..='~').contains(&c)
}

/// What one field lost on its way into one file.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Sanitized {
    /// The file it was written to.
    pub format: Format,
    /// The field the text came from: `name`, `source` (the config's file name),
    /// `material`, `dialect.name`, `layer`, `file`, or `comment`/`note` for text a caller
    /// passed to a writer directly.
    pub field: String,
    /// Length of the original text in characters.
    pub original_chars: usize,
    /// Characters outside printable ASCII (control characters such as CR, LF and tab, and
    /// every non-ASCII character) replaced by [`REPLACEMENT`].
    pub non_printable: usize,
    /// Printable characters the file reserves at that place (see the module doc) replaced
    /// by [`REPLACEMENT`].
    pub reserved: usize,
}

impl Sanitized {
    /// Characters replaced in all.
    pub fn replaced(&self) -> usize {
        self.non_printable + self.reserved
    }
}

fn characters(n: usize) -> &'static str {
    if n == 1 { "character" } else { "characters" }
}

/// Where the reserved characters of a format are reserved, and which they are.
fn reserved_place(format: Format) -> &'static str {
    match format {
        Format::Gcode => "in G-code comments (`(` `)` `;` `%`)",
        Format::Dxf => "in DXF names (`<` `>` `/` `\\` `\"` `:` `;` `?` `*` `|` `=` `` ` `` `,`)",
        Format::Svg => "in the SVG drawing",
        Format::Sheet => "in the cut sheet (`|` `<` `>`)",
    }
}

impl std::fmt::Display for Sanitized {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({}): ", self.field, self.format.as_str())?;
        let mut parts = Vec::new();
        if self.non_printable > 0 {
            parts.push(format!(
                "{} {} outside printable ASCII",
                self.non_printable,
                characters(self.non_printable)
            ));
        }
        if self.reserved > 0 {
            parts.push(format!(
                "{} {} reserved {}",
                self.reserved,
                characters(self.reserved),
                reserved_place(self.format)
            ));
        }
        write!(f, "{} replaced by '{REPLACEMENT}'", parts.join(" and "))
    }
}

/// The replacements as lines for the user, one per field and kind, in the order the
/// fields were met: `name: 2 characters outside printable ASCII replaced by '_'` (the same
/// count in every file, so said once) and, per file, `name: 1 character reserved in G-code
/// comments (...) replaced by '_'`.
pub fn warnings(list: &[Sanitized]) -> Vec<String> {
    let mut fields: Vec<&str> = Vec::new();
    for s in list {
        if !fields.contains(&s.field.as_str()) {
            fields.push(&s.field);
        }
    }
    let mut out = Vec::new();
    for field in fields {
        let of_field = || list.iter().filter(move |s| s.field == field);
        let np = of_field().map(|s| s.non_printable).max().unwrap_or(0);
        if np > 0 {
            out.push(format!(
                "{field}: {np} {} outside printable ASCII replaced by '{REPLACEMENT}'",
                characters(np)
            ));
        }
        for s in of_field().filter(|s| s.reserved > 0) {
            out.push(format!(
                "{field}: {} {} reserved {} replaced by '{REPLACEMENT}'",
                s.reserved,
                characters(s.reserved),
                reserved_place(s.format)
            ));
        }
    }
    out
}

/// The one gate of user text into a file: `text` as printable ASCII, every character
/// outside 0x20–0x7E and every character of `reserved` replaced by [`REPLACEMENT`]. A
/// replacement is recorded in `report` (once per format and field); text that needs none
/// is returned borrowed, so ordinary names give the same bytes as before.
pub fn clean<'a>(
    format: Format,
    field: &str,
    text: &'a str,
    reserved: &[char],
    report: &mut Vec<Sanitized>,
) -> Cow<'a, str> {
    let bad = |c: char| !is_printable_ascii(c) || reserved.contains(&c);
    if !text.chars().any(bad) {
        return Cow::Borrowed(text);
    }
    let (mut non_printable, mut reserved_n, mut original_chars) = (0, 0, 0);
    let out: String = text
        .chars()
        .map(|c| {
            original_chars += 1;
            if !is_printable_ascii(c) {
                non_printable += 1;
                REPLACEMENT
            } else if reserved.contains(&c) {
                reserved_n += 1;
                REPLACEMENT
            } else {
                c
            }
        })
        .collect();
    let entry = Sanitized {
        format,
        field: field.to_string(),
        original_chars,
        non_printable,
        reserved: reserved_n,
    };
    if !report.contains(&entry) {
        report.push(entry);
    }
    Cow::Owned(out)
}

/// `text` with the five XML special characters escaped (`&amp;` `&lt;` `&gt;` `&quot;`
/// `&apos;`), for SVG text and attribute values.
pub fn xml_escape(text: &str) -> Cow<'_, str> {
    if !text.contains(['&', '<', '>', '"', '\'']) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 16);
    for c in text.chars() {
        match c {
            '&' => out += "&amp;",
            '<' => out += "&lt;",
            '>' => out += "&gt;",
            '"' => out += "&quot;",
            '\'' => out += "&apos;",
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// A user's text quoted for an error message on one line: control characters and
/// non-ASCII shown as escapes (`\r`, `\u{e9}`).
pub fn shown(text: &str) -> String {
    text.chars()
        .flat_map(|c| {
            if is_printable_ascii(c) {
                vec![c]
            } else {
                c.escape_default().collect()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_text_is_borrowed_and_not_reported() {
        let mut r = Vec::new();
        let t = clean(
            Format::Gcode,
            "name",
            "sample-2 v1.0",
            GCODE_COMMENT_RESERVED,
            &mut r,
        );
        assert!(matches!(t, Cow::Borrowed("sample-2 v1.0")));
        assert!(r.is_empty());
    }

    #[test]
    fn control_non_ascii_and_reserved_characters_are_replaced_and_counted() {
        let mut r = Vec::new();
        let t = clean(
            Format::Gcode,
            "name",
            "x\rG00 X-50 (é)\n",
            GCODE_COMMENT_RESERVED,
            &mut r,
        );
        assert_eq!(t, "x_G00 X-50 ____");
        assert_eq!(
            r,
            [Sanitized {
                format: Format::Gcode,
                field: "name".into(),
                original_chars: 15,
                non_printable: 3,
                reserved: 2,
            }]
        );
        // The same field again in the same file is reported once.
        clean(
            Format::Gcode,
            "name",
            "x\rG00 X-50 (é)\n",
            GCODE_COMMENT_RESERVED,
            &mut r,
        );
        assert_eq!(r.len(), 1);
        clean(
            Format::Svg,
            "name",
            "x\rG00 X-50 (é)\n",
            SVG_RESERVED,
            &mut r,
        );
        assert_eq!(
            warnings(&r),
            [
                "name: 3 characters outside printable ASCII replaced by '_'",
                "name: 2 characters reserved in G-code comments (`(` `)` `;` `%`) replaced by '_'",
            ]
        );
        assert_eq!(
            r[0].to_string(),
            "name (gcode): 3 characters outside printable ASCII and 2 characters reserved in G-code comments (`(` `)` `;` `%`) replaced by '_'"
        );
    }

    #[test]
    fn xml_and_messages_are_escaped() {
        assert_eq!(xml_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
        assert!(matches!(xml_escape("plain"), Cow::Borrowed(_)));
        assert_eq!(shown("M00\rG00 é"), "M00\\rG00 \\u{e9}");
    }
}
