//! A wire-EDM controller in software: reads an ISO program (`G00`/`G01`/`G02`/`G03`,
//! `G90`/`G91`, `G92`, `G20`/`G21`, `G40`/`G41`/`G42` with `D`/`H` registers, `M` codes,
//! comments, line numbers) and returns the path of the wire centre. Compensation is
//! applied as a controller does: each programmed element is offset by the register value
//! to the side of travel, inside corners are trimmed to the intersection of the offset
//! elements, outside corners are rounded by an arc about the programmed corner; the offset
//! is taken up on the linear block that carries `G41`/`G42` and dropped on the one that
//! carries `G40`. This is an independent implementation: it does not share the writer's
//! geometry.

use std::collections::BTreeMap;

use crate::error::{ExportError, Result};
use crate::geometry::{Pt, Segment, Turn, carrier_intersection};
use crate::limits::{MAX_PROGRAM_LINES, MAX_READ_PATH_MM};
use crate::safe_text;

/// One move of the wire centre.
#[derive(Debug, Clone, PartialEq)]
pub struct WireMove {
    /// The wire centre's path.
    pub seg: Segment,
    /// A positioning move (`G00`), not a cut.
    pub rapid: bool,
    /// Program line (1-based) of the block it comes from.
    pub line: usize,
}

/// What executing a program gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Start point declared by `G92`.
    pub start: Option<Pt>,
    /// Wire-centre moves in order.
    pub moves: Vec<WireMove>,
    /// Comments in order.
    pub comments: Vec<String>,
    /// M codes other than the end code, with their lines.
    pub m_codes: Vec<(usize, u32)>,
    /// The end code (`M02` or `M30`) and its line; `None` if the program never ends.
    pub end: Option<(usize, u32)>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Rapid,
    Line,
    Cw,
    Ccw,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Left,
    Right,
}

#[derive(Clone)]
struct Programmed {
    seg: Segment,
    rapid: bool,
    line: usize,
}

/// The controller: offset registers and the program's state.
#[derive(Debug, Clone, Default)]
pub struct Machine {
    offsets: BTreeMap<u32, f64>,
}

/// The words of a block's code (comments removed): a letter and a number each.
pub(crate) fn words(line_no: usize, text: &str) -> Result<Vec<(char, f64)>> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if c.is_whitespace() {
            rest = &rest[c.len_utf8()..];
            continue;
        }
        if !c.is_ascii_alphabetic() {
            return Err(ExportError::program(
                line_no,
                format!("unexpected `{}`", safe_text::shown(&c.to_string())),
            ));
        }
        let letter = c.to_ascii_uppercase();
        rest = &rest[1..];
        let len = rest
            .find(|ch: char| !(ch.is_ascii_digit() || matches!(ch, '.' | '-' | '+')))
            .unwrap_or(rest.len());
        let num = &rest[..len];
        rest = &rest[len..];
        let value: f64 = num.parse().map_err(|_| {
            ExportError::program(line_no, format!("`{letter}` needs a number (got `{num}`)"))
        })?;
        if !value.is_finite() {
            return Err(ExportError::program(
                line_no,
                format!("`{letter}{num}` is not finite"),
            ));
        }
        out.push((letter, value));
    }
    Ok(out)
}

/// Strip `(..)` and `; ..` comments; return the code and the comments.
fn split_comments(line_no: usize, raw: &str) -> Result<(String, Vec<String>)> {
    let mut code = String::new();
    let mut comments = Vec::new();
    let mut rest = raw;
    loop {
        match (rest.find('('), rest.find(';')) {
            (Some(p), semi) if semi.is_none_or(|s| p < s) => {
                code += &rest[..p];
                let close = rest[p..].find(')').ok_or_else(|| {
                    ExportError::program(line_no, "comment `(` is not closed on its line")
                })?;
                comments.push(rest[p + 1..p + close].trim().to_string());
                rest = &rest[p + close + 1..];
            }
            (_, Some(s)) => {
                code += &rest[..s];
                comments.push(rest[s + 1..].trim().to_string());
                break;
            }
            _ => {
                code += rest;
                break;
            }
        }
    }
    Ok((code, comments))
}

fn with_ends(seg: Segment, from: Pt, to: Pt) -> Segment {
    match seg {
        Segment::Line { .. } => Segment::line(from, to),
        Segment::Arc { centre, turn, .. } => Segment::arc(from, to, centre, turn),
    }
}

impl Machine {
    /// A controller with no offset registers set.
    pub fn new() -> Machine {
        Machine::default()
    }

    /// Set offset register `n` (for `D n` or `H n`) to `value_mm`.
    pub fn with_offset(mut self, n: u32, value_mm: f64) -> Machine {
        self.offsets.insert(n, value_mm);
        self
    }

    /// Execute a program of at most [`MAX_PROGRAM_LINES`] lines whose wire path is at
    /// most [`MAX_READ_PATH_MM`] long (so that what it returns, and its inspection, stay
    /// bounded); longer programs are refused at the line that crosses the limit.
    pub fn run(&self, program: &str) -> Result<Run> {
        let mut run = Run {
            start: None,
            moves: Vec::new(),
            comments: Vec::new(),
            m_codes: Vec::new(),
            end: None,
        };
        let mut mode = Mode::Rapid;
        let mut absolute = true;
        let mut scale = 1.0;
        // Programmed position and wire-centre position.
        let mut pos: Option<Pt> = None;
        let mut wire = Pt::new(0.0, 0.0);
        let mut side: Option<Side> = None;
        let mut register: Option<u32> = None;
        let mut buffer: Vec<Programmed> = Vec::new();
        let mut buffer_start = Pt::new(0.0, 0.0);
        let mut path_mm: f64 = 0.0;
        for (i, raw) in program.lines().enumerate() {
            let line_no = i + 1;
            if line_no > MAX_PROGRAM_LINES {
                return Err(ExportError::program(
                    line_no,
                    format!(
                        "the program is longer than {MAX_PROGRAM_LINES} lines, the most this reader executes"
                    ),
                ));
            }
            if path_mm.is_nan() || path_mm > MAX_READ_PATH_MM {
                return Err(ExportError::program(
                    i,
                    format!(
                        "the wire path reaches {path_mm:.0} mm here: at most {MAX_READ_PATH_MM} mm"
                    ),
                ));
            }
            // A controller may end a block at any of these (a bare CR above all), so a
            // program that has one inside a line does not say what it does.
            if let Some(c) = raw.chars().find(|&c| c.is_control() && c != '\t') {
                return Err(ExportError::program(
                    line_no,
                    format!(
                        "control character U+{:04X} inside the line: a controller may end the block there",
                        c as u32
                    ),
                ));
            }
            let trimmed = raw.trim();
            if trimmed.is_empty() || trimmed == "%" {
                continue;
            }
            let (code, comments) = split_comments(line_no, trimmed)?;
            run.comments.extend(comments);
            let code = code.trim();
            if code.is_empty() {
                continue;
            }
            if run.end.is_some() {
                return Err(ExportError::program(line_no, "code after the program end"));
            }
            if code.starts_with(['O', 'o']) && !code.contains(['X', 'Y', 'G', 'x', 'y', 'g']) {
                continue;
            }
            let ws = words(line_no, code)?;
            let mut g92 = false;
            let mut comp_change: Option<Option<Side>> = None;
            let (mut x, mut y, mut ii, mut jj) = (None, None, None, None);
            for &(letter, v) in &ws {
                match letter {
                    'G' => {
                        let g = v.round();
                        if (g - v).abs() > 1e-9 {
                            return Err(ExportError::program(
                                line_no,
                                format!("G{v} is not a G-code"),
                            ));
                        }
                        match g as i64 {
                            0 => mode = Mode::Rapid,
                            1 => mode = Mode::Line,
                            2 => mode = Mode::Cw,
                            3 => mode = Mode::Ccw,
                            20 => scale = 25.4,
                            21 => scale = 1.0,
                            40 => comp_change = Some(None),
                            41 => comp_change = Some(Some(Side::Left)),
                            42 => comp_change = Some(Some(Side::Right)),
                            90 => absolute = true,
                            91 => absolute = false,
                            92 => g92 = true,
                            other => {
                                return Err(ExportError::program(
                                    line_no,
                                    format!("G{other:02} is not supported by this reader"),
                                ));
                            }
                        }
                    }
                    'M' => {
                        let m = v as u32;
                        if m == 2 || m == 30 {
                            run.end = Some((line_no, m));
                        } else {
                            run.m_codes.push((line_no, m));
                        }
                    }
                    'X' => x = Some(v * scale),
                    'Y' => y = Some(v * scale),
                    'I' => ii = Some(v * scale),
                    'J' => jj = Some(v * scale),
                    'D' | 'H' => register = Some(v as u32),
                    'N' | 'F' | 'E' | 'S' | 'T' | 'P' => {}
                    other => {
                        return Err(ExportError::program(
                            line_no,
                            format!("word `{other}` is not supported by this reader"),
                        ));
                    }
                }
            }
            if g92 {
                let (Some(x), Some(y)) = (x, y) else {
                    return Err(ExportError::program(line_no, "G92 needs X and Y"));
                };
                if side.is_some() {
                    return Err(ExportError::program(line_no, "G92 with compensation on"));
                }
                pos = Some(Pt::new(x, y));
                wire = Pt::new(x, y);
                run.start = Some(wire);
                continue;
            }
            let moves = x.is_some() || y.is_some();
            if comp_change.is_some() {
                if !moves {
                    return Err(ExportError::program(
                        line_no,
                        "G40/G41/G42 must be on a move (a linear lead-in or lead-out)",
                    ));
                }
                if !matches!(mode, Mode::Rapid | Mode::Line) {
                    return Err(ExportError::program(
                        line_no,
                        "compensation may only change on a linear move",
                    ));
                }
            }
            if !moves {
                if ii.is_some() || jj.is_some() {
                    return Err(ExportError::program(line_no, "I/J without an end point"));
                }
                continue;
            }
            let Some(from) = pos else {
                return Err(ExportError::program(
                    line_no,
                    "a move before G92 declared the start point",
                ));
            };
            let to = if absolute {
                Pt::new(x.unwrap_or(from.x), y.unwrap_or(from.y))
            } else {
                Pt::new(from.x + x.unwrap_or(0.0), from.y + y.unwrap_or(0.0))
            };
            let seg = match mode {
                Mode::Rapid | Mode::Line => Segment::line(from, to),
                Mode::Cw | Mode::Ccw => {
                    let (i, j) = (ii.unwrap_or(0.0), jj.unwrap_or(0.0));
                    if ii.is_none() && jj.is_none() {
                        return Err(ExportError::program(line_no, "an arc needs I and J"));
                    }
                    let c = from.plus(Pt::new(i, j));
                    let (r0, r1) = (from.dist(c), to.dist(c));
                    if (r0 - r1).abs() > 2e-3 || r0 < 1e-9 {
                        return Err(ExportError::program(
                            line_no,
                            format!(
                                "the arc's end is not on its circle (radii {r0:.4} and {r1:.4})"
                            ),
                        ));
                    }
                    if from.dist(to) < 1e-9 {
                        return Err(ExportError::program(
                            line_no,
                            "full circles are not supported",
                        ));
                    }
                    let turn = if mode == Mode::Cw {
                        Turn::Cw
                    } else {
                        Turn::Ccw
                    };
                    Segment::arc(from, to, c, turn)
                }
            };
            pos = Some(to);
            let rapid = mode == Mode::Rapid;
            match (side, comp_change) {
                (None, None) | (None, Some(None)) => {
                    path_mm += seg.length();
                    run.moves.push(WireMove {
                        seg,
                        rapid,
                        line: line_no,
                    });
                    wire = to;
                }
                (None, Some(Some(s))) => {
                    side = Some(s);
                    buffer_start = wire;
                    buffer.push(Programmed {
                        seg,
                        rapid,
                        line: line_no,
                    });
                }
                (Some(_), None) => buffer.push(Programmed {
                    seg,
                    rapid,
                    line: line_no,
                }),
                (Some(s), Some(Some(s2))) => {
                    if s != s2 {
                        return Err(ExportError::program(
                            line_no,
                            "G41/G42 changes side without G40 in between",
                        ));
                    }
                    buffer.push(Programmed {
                        seg,
                        rapid,
                        line: line_no,
                    });
                }
                (Some(s), Some(None)) => {
                    buffer.push(Programmed {
                        seg,
                        rapid,
                        line: line_no,
                    });
                    let r = self.offset(register, line_no)?;
                    let out = offset_run(&buffer, buffer_start, s, r)?;
                    path_mm += out.iter().map(|m| m.seg.length()).sum::<f64>();
                    run.moves.extend(out);
                    buffer.clear();
                    side = None;
                    wire = to;
                }
            }
        }
        if path_mm.is_nan() || path_mm > MAX_READ_PATH_MM {
            return Err(ExportError::program(
                program.lines().count(),
                format!("the wire path reaches {path_mm:.0} mm: at most {MAX_READ_PATH_MM} mm"),
            ));
        }
        if side.is_some() {
            let line = buffer.first().map(|b| b.line).unwrap_or(0);
            return Err(ExportError::program(
                line,
                "compensation switched on here is never cancelled by G40",
            ));
        }
        if run.end.is_none() {
            return Err(ExportError::program(
                program.lines().count(),
                "no program end (M02 or M30)",
            ));
        }
        Ok(run)
    }

    fn offset(&self, register: Option<u32>, line: usize) -> Result<f64> {
        let n = register
            .ok_or_else(|| ExportError::program(line, "compensation without a D/H register"))?;
        self.offsets
            .get(&n)
            .copied()
            .ok_or_else(|| ExportError::program(line, format!("offset register {n} is not set")))
    }
}

/// Offset one element by `r` to the side (the normal of travel).
fn offset_element(p: &Programmed, sigma: f64, r: f64) -> Result<Segment> {
    match p.seg {
        Segment::Line { from, to } => {
            let n = to.minus(from).unit().left().scale(sigma * r);
            Ok(Segment::line(from.plus(n), to.plus(n)))
        }
        Segment::Arc {
            from,
            to,
            centre,
            turn,
        } => {
            let radius = p.seg.radius().unwrap_or(0.0);
            let new_r = radius - sigma * turn.sign() * r;
            if new_r <= 1e-9 {
                return Err(ExportError::program(
                    p.line,
                    format!(
                        "arc radius {radius:.4} is not larger than the offset {r:.4} on its inside"
                    ),
                ));
            }
            let k = new_r / radius;
            Ok(Segment::arc(
                centre.plus(from.minus(centre).scale(k)),
                centre.plus(to.minus(centre).scale(k)),
                centre,
                turn,
            ))
        }
    }
}

/// The wire path of a compensated run: the first element starts at the uncompensated
/// wire position `start`, the last (the `G40` block) ends at its programmed point.
fn offset_run(prog: &[Programmed], start: Pt, side: Side, r: f64) -> Result<Vec<WireMove>> {
    let sigma = if side == Side::Left { 1.0 } else { -1.0 };
    let mut segs = prog
        .iter()
        .map(|p| offset_element(p, sigma, r))
        .collect::<Result<Vec<_>>>()?;
    let last = segs.len() - 1;
    segs[0] = with_ends(segs[0], start, segs[0].end());
    segs[last] = with_ends(segs[last], segs[last].start(), prog[last].seg.end());
    let mut out = Vec::with_capacity(prog.len() * 2);
    for i in 0..segs.len() {
        let mut cur = segs[i];
        let mut corner = None;
        if i < last {
            let ta = prog[i].seg.tangent(1.0);
            let tb = prog[i + 1].seg.tangent(0.0);
            let joint = prog[i].seg.end();
            let cr = ta.cross(tb);
            let next = segs[i + 1];
            if cr.abs() < 1e-9 && ta.dot(tb) > 0.0 {
                let m = cur.end().plus(next.start()).scale(0.5);
                cur = with_ends(cur, cur.start(), m);
                segs[i + 1] = with_ends(next, m, next.end());
            } else if sigma * cr > 0.0 {
                let x = carrier_intersection(&cur, &next, joint).ok_or_else(|| {
                    ExportError::program(
                        prog[i + 1].line,
                        "the offset elements do not meet at this inside corner",
                    )
                })?;
                cur = with_ends(cur, cur.start(), x);
                segs[i + 1] = with_ends(next, x, next.end());
            } else {
                let turn = if sigma > 0.0 { Turn::Cw } else { Turn::Ccw };
                corner = Some(Segment::arc(cur.end(), next.start(), joint, turn));
            }
        }
        if let (Segment::Line { from, to }, Segment::Line { from: pf, to: pt }) = (cur, prog[i].seg)
            && 0 < i
            && i < last
            && to.minus(from).dot(pt.minus(pf)) < -1e-9
        {
            return Err(ExportError::program(
                prog[i].line,
                format!("this element is shorter than the offset {r:.4}: the wire would gouge"),
            ));
        }
        out.push(WireMove {
            seg: cur,
            rapid: prog[i].rapid,
            line: prog[i].line,
        });
        if let Some(c) = corner {
            out.push(WireMove {
                seg: c,
                rapid: prog[i].rapid && prog[i + 1].rapid,
                line: prog[i + 1].line,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_square_cut_with_g41_is_offset_outwards_with_round_corners() {
        // A 2 × 2 square travelled clockwise with the wire on the left = outside.
        let prog = "G90\nG92 X-1 Y1\nG41 D1 G01 X0 Y1\nG01 X0 Y2\nX2 Y2\nX2 Y0\nX0 Y0\nX0 Y1\nG40 G01 X-1 Y1\nM02\n";
        let run = Machine::new().with_offset(1, 0.1).run(prog).unwrap();
        let arcs: Vec<_> = run
            .moves
            .iter()
            .filter(|m| matches!(m.seg, Segment::Arc { .. }))
            .collect();
        assert_eq!(arcs.len(), 4, "{:#?}", run.moves);
        for a in &arcs {
            assert_relative_eq!(a.seg.radius().unwrap(), 0.1, epsilon = 1e-12);
        }
        // The top edge is cut at y = 2.1.
        assert!(
            run.moves
                .iter()
                .any(|m| (m.seg.start().y - 2.1).abs() < 1e-12
                    && (m.seg.end().y - 2.1).abs() < 1e-12)
        );
        assert_eq!(run.end, Some((10, 2)));
    }

    #[test]
    fn an_inside_corner_is_trimmed_and_arcs_are_offset_by_their_side() {
        // Counter-clockwise square with the wire on the left = inside; one corner an arc.
        let prog = "G92 X1 Y-1\nG41 D2 G01 X1 Y0\nG01 X1.5 Y0\nG03 X2 Y0.5 I0 J0.5\nG01 X2 Y2\nX0 Y2\nX0 Y0\nX1 Y0\nG40 X1 Y-1\nM30\n";
        let run = Machine::new().with_offset(2, 0.1).run(prog).unwrap();
        let arc = run
            .moves
            .iter()
            .find(|m| matches!(m.seg, Segment::Arc { centre, .. } if centre.dist(Pt::new(1.5, 0.5)) < 1e-12))
            .unwrap();
        assert_relative_eq!(arc.seg.radius().unwrap(), 0.4, epsilon = 1e-9);
        // Corner (0, 2) becomes (0.1, 1.9).
        assert!(
            run.moves
                .iter()
                .any(|m| m.seg.end().dist(Pt::new(0.1, 1.9)) < 1e-12)
        );
        assert_eq!(run.end.unwrap().1, 30);
    }

    #[test]
    fn broken_programs_are_refused_with_their_line() {
        let m = Machine::new().with_offset(1, 0.1);
        for (prog, line, what) in [
            ("G01 X1 Y1\nM02\n", 1, "before G92"),
            (
                "G92 X0 Y0\nG41 D1 G01 X1 Y0\nG01 X2 Y0\nM02\n",
                2,
                "never cancelled",
            ),
            (
                "G92 X0 Y0\nG41 D9 G01 X1 Y0\nG40 X2 Y0\nM02\n",
                3,
                "register 9",
            ),
            ("G92 X0 Y0\nG02 X2 Y1 I1 J0\nM02\n", 2, "not on its circle"),
            ("G92 X0 Y0\nG01 X1 Y0\n", 2, "no program end"),
            ("G92 X0 Y0\nG17 G01 X1\nM02\n", 2, "G17"),
            ("G92 X0 Y0\nG01 X1 Y0 (open\nM02\n", 2, "not closed"),
            ("G92 X0 Y0\nM02\nG01 X1\n", 3, "after the program end"),
        ] {
            let e = m.run(prog).unwrap_err();
            let text = e.to_string();
            assert!(
                text.contains(&format!("line {line}:")) && text.contains(what),
                "{prog:?}: {text}"
            );
        }
    }

    #[test]
    fn the_reader_stays_bounded_and_refuses_block_ends_inside_a_line() {
        let m = Machine::new();
        // A bare CR inside a comment: a controller may end the block there.
        let e = m
            .run("G92 X0 Y0\n(design x\rG00 X-50 Y-50)\nM02\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("G-code line 2: control character U+000D"),
            "{e}"
        );
        // CRLF line ends are ordinary.
        m.run("G92 X0 Y0\r\nG01 X1 Y0\r\nM02\r\n").unwrap();
        // A move of 10^9 mm is refused at the next line, before anything samples it.
        let e = m
            .run("G92 X0 Y0\nG01 X1000000000 Y0\nG01 X0 Y0\nM02\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(
                "G-code line 2: the wire path reaches 1000000000 mm here: at most 10000 mm"
            ),
            "{e}"
        );
        // Also on the last move, and with a scale that overflows.
        let e = m
            .run(&format!("G92 X0 Y0\nG20\nG01 X1{}\nM02", "0".repeat(307)))
            .unwrap_err()
            .to_string();
        assert!(e.contains("the wire path reaches inf mm"), "{e}");
        // More lines than the reader executes.
        let long = "G92 X0 Y0\n".to_string() + &"G01 X0 Y0\n".repeat(MAX_PROGRAM_LINES) + "M02\n";
        let e = m.run(&long).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!(
                "G-code line {}: the program is longer than {MAX_PROGRAM_LINES} lines",
                MAX_PROGRAM_LINES + 1
            )),
            "{e}"
        );
    }
}
