//! The ISO wire-EDM program: `G90` absolute mm, `G92` start point, the comb path in
//! `G00`/`G01`/`G02`/`G03` with `I`/`J` incremental from the arc start to its centre,
//! compensation in the path or by `G41`/`G42` with an offset register, program end.
//! Comments carry the design and its dimensions and no timestamp: the same input gives
//! the same bytes.

use crate::Format;
use crate::dialect::{CommentStyle, Dialect};
use crate::geometry::Segment;
use crate::profile::Profile;
use crate::safe_text::{self, Sanitized};
use crate::settings::Compensation;
use crate::toolpath::{CompWord, Motion, Toolpath};

/// A number with the dialect's decimals, never `-0.000`.
fn fmt(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

struct Writer<'a> {
    d: &'a Dialect,
    out: String,
    n: u64,
    report: &'a mut Vec<Sanitized>,
}

impl Writer<'_> {
    fn line(&mut self, text: &str) {
        if let Some(step) = self.d.line_number_step {
            self.n += u64::from(step);
            self.out += &format!("N{} ", self.n);
        }
        self.raw(text);
    }
    /// Every line leaves through here: printable ASCII only, so no character of it can
    /// end the block early (dialect codes are checked by `Dialect::validate`; this catches
    /// a dialect that was not).
    fn raw(&mut self, text: &str) {
        let text = safe_text::clean(Format::Gcode, "block", text, &[], self.report);
        self.out += &text;
        self.out.push('\n');
    }
    /// User text for a comment: printable ASCII without comment delimiters, replacements
    /// reported under `field`.
    fn user(&mut self, field: &str, text: &str) -> String {
        safe_text::clean(
            Format::Gcode,
            field,
            text,
            safe_text::GCODE_COMMENT_RESERVED,
            self.report,
        )
        .into_owned()
    }
    /// A comment. Its user parts come through [`Writer::user`]; the whole text is checked
    /// again (reported as `comment`) so that no delimiter can close it early.
    fn comment(&mut self, text: &str) {
        let text = self.user("comment", text);
        match self.d.comment {
            CommentStyle::Parens => self.raw(&format!("({text})")),
            CommentStyle::Semicolon => self.raw(&format!("; {text}")),
        }
    }
}

/// The header comment every program starts with (docs/formats.md §4).
pub fn header_comment(p: &Profile, offset_letter: char) -> String {
    let s = &p.settings;
    let mut h = format!(
        "sidenotch wire_diameter_mm={:.3} spark_gap_mm={:.3} compensation={}",
        s.wire_diameter_mm,
        s.spark_gap_mm,
        s.compensation.as_str()
    );
    if s.compensation != Compensation::Path {
        h += &format!(
            " register={offset_letter}{} offset_mm={:.4}",
            s.offset_register,
            p.kerf_radius_mm()
        );
    }
    h
}

/// Write the program for a route. User text (the design's name and config file name,
/// the dialect's name) enters through one gate, [`safe_text::clean`]: printable ASCII,
/// without `(` `)` `;` `%`; what was replaced is added to `report`.
pub fn write(p: &Profile, path: &Toolpath, d: &Dialect, report: &mut Vec<Sanitized>) -> String {
    let k = d.decimals;
    let mut w = Writer {
        d,
        out: String::new(),
        n: 0,
        report,
    };
    if d.percent {
        w.raw("%");
    }
    if let Some(o) = &d.program_number {
        w.raw(o);
    }
    w.comment(&header_comment(p, d.offset_letter));
    let od = p.outer_diameter_mm;
    let (name, source) = (w.user("name", &p.name), w.user("source", &p.source));
    w.comment(&format!(
        "design {name} from {source}, geometry id {}",
        crate::sheet::geometry_id(p)
    ));
    w.comment(&format!(
        "tube OD {:.4} ID {:.4} mm, {} notches, part length {:.4} mm incl. clamp {:.4} mm",
        od,
        p.inner_diameter_mm,
        p.notches.len(),
        p.length_mm(),
        p.settings.clamp_length_mm
    ));
    w.comment(&format!(
        "frame: X from the distal tip towards the base, Y from the beam-side wall, wire-side wall at Y {od:.4}"
    ));
    w.comment(&format!(
        "kerf radius {:.4} = wire radius + spark gap, notch-bottom corner radius {:.4}",
        p.kerf_radius_mm(),
        p.corner_radius_mm()
    ));
    match path.compensation {
        Compensation::Path => w.comment("coordinates are the wire centre, no G41/G42"),
        c => w.comment(&format!(
            "coordinates are the part contour, {} with {}{} = {:.4} mm",
            c.as_str(),
            d.offset_letter,
            p.settings.offset_register,
            p.kerf_radius_mm()
        )),
    }
    w.comment("start point in the air above the first notch: no start hole");
    let dialect = w.user("dialect.name", &d.name);
    w.comment(&format!("dialect {dialect}"));
    let mut g90 = "G90".to_string();
    if let Some(m) = &d.metric {
        g90 += &format!(" {m}");
    }
    w.line(&g90);
    w.line(&format!(
        "G92 X{} Y{}",
        fmt(path.start.x, k),
        fmt(path.start.y, k)
    ));
    for l in &d.before_cut {
        w.line(l);
    }
    let mut notch_open = false;
    for b in &path.blocks {
        if let Some(note) = &b.note {
            let note = w.user("note", note);
            if note.starts_with("notch") || note.starts_with("air") || note.starts_with("lead-out")
            {
                if notch_open {
                    for l in &d.after_notch {
                        w.line(l);
                    }
                }
                notch_open = note.starts_with("notch");
            }
            w.comment(&note);
        }
        let end = b.seg.end();
        let xy = format!("X{} Y{}", fmt(end.x, k), fmt(end.y, k));
        let mut words = String::new();
        match b.comp {
            CompWord::Start => {
                words += match path.compensation {
                    Compensation::G42 => "G42 ",
                    _ => "G41 ",
                };
                words += &format!("{}{} ", d.offset_letter, p.settings.offset_register);
            }
            CompWord::Cancel => words += "G40 ",
            CompWord::None => {}
        }
        match (b.motion, b.seg) {
            (Motion::Rapid, _) => words += &format!("G00 {xy}"),
            (Motion::Cut, Segment::Line { .. }) => words += &format!("G01 {xy}"),
            (
                Motion::Cut,
                Segment::Arc {
                    from, centre, turn, ..
                },
            ) => {
                let g = match turn {
                    crate::geometry::Turn::Cw => "G02",
                    crate::geometry::Turn::Ccw => "G03",
                };
                words += &format!(
                    "{g} {xy} I{} J{}",
                    fmt(centre.x - from.x, k),
                    fmt(centre.y - from.y, k)
                );
            }
        }
        w.line(&words);
    }
    for l in &d.before_end {
        w.line(l);
    }
    w.line(&d.end);
    if d.percent {
        w.raw("%");
    }
    w.out
}

#[cfg(test)]
mod tests {
    use super::fmt;

    #[test]
    fn numbers_have_fixed_decimals_and_no_negative_zero() {
        assert_eq!(fmt(1.5, 4), "1.5000");
        assert_eq!(fmt(-0.00001, 4), "0.0000");
        assert_eq!(fmt(-0.25, 3), "-0.250");
    }
}
