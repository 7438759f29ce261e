//! Tables of solved states: the CSV and JSON of `sidenotch simulate` (docs/formats.md §3)
//! and the measurement CSV of docs/formats.md §2.
//!
//! Each table is written to an [`io::Write`](std::io::Write) as it is made: the rows are
//! formatted in blocks of [`BLOCK_ROWS`], the blocks of a window of [`WINDOW_BLOCKS`] in
//! parallel, and written in order, so that a table of 10⁴ states is never held whole and
//! its formatting takes every core. The `String` forms are for callers that want the
//! text.

use std::io::{self, Write};

use rayon::prelude::*;
use serde::Serialize;
use serde::ser::Serializer;
use sidenotch_model::{LoadPoint, Model, NotchState, Residuals, SnapThrough, State};

pub use sidenotch_measure::data::{num, push_num};

/// Rows formatted together, by one thread.
pub const BLOCK_ROWS: usize = 128;

/// Blocks formatted in parallel before they are written (a window of rows held at once).
pub const WINDOW_BLOCKS: usize = 8;

/// Write one record per item of `items` to `w`, in order: `format(i, item, out)` appends
/// the record of item `i` to `out`. Blocks of [`BLOCK_ROWS`] are formatted in parallel,
/// a window of [`WINDOW_BLOCKS`] at a time, on a thread of their own, while this thread
/// writes the window before (at most two windows wait to be written).
fn write_blocks<W: Write + ?Sized, T: Sync>(
    w: &mut W,
    items: &[T],
    format: impl Fn(usize, &T, &mut String) + Sync,
) -> io::Result<()> {
    let window = BLOCK_ROWS * WINDOW_BLOCKS;
    std::thread::scope(|scope| {
        let (done_tx, done_rx) = std::sync::mpsc::sync_channel::<Vec<String>>(1);
        let (spare_tx, spare_rx) = std::sync::mpsc::channel::<Vec<String>>();
        let format = &format;
        scope.spawn(move || {
            for (k, rows) in items.chunks(window).enumerate() {
                // Buffers come back once written (fresh ones would be fresh pages for the
                // kernel to fault in, every window).
                let mut buffers = spare_rx.try_recv().unwrap_or_default();
                buffers.resize_with(rows.len().div_ceil(BLOCK_ROWS), String::new);
                buffers
                    .par_iter_mut()
                    .zip(rows.par_chunks(BLOCK_ROWS))
                    .enumerate()
                    .for_each(|(b, (out, block))| {
                        out.clear();
                        let first = k * window + b * BLOCK_ROWS;
                        for (i, item) in block.iter().enumerate() {
                            format(first + i, item, out);
                        }
                    });
                // The writer stopped (an error): nothing more to format.
                if done_tx.send(buffers).is_err() {
                    return;
                }
            }
        });
        for buffers in done_rx {
            for b in &buffers {
                w.write_all(b.as_bytes())?;
            }
            let _ = spare_tx.send(buffers);
        }
        Ok(())
    })
}

/// Append `,` and the number `x`.
fn field(out: &mut String, x: f64) {
    out.push(',');
    push_num(out, x);
}

/// The text a writer into memory produced (the tables write UTF-8 only).
fn into_text(write: impl FnOnce(&mut Vec<u8>) -> io::Result<()>) -> String {
    let mut bytes = Vec::new();
    // Writing to memory does not fail, and the writers write valid UTF-8.
    let _ = write(&mut bytes);
    String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

fn push_closed(out: &mut String, s: &State) {
    for (i, j) in s.closed_notches().iter().enumerate() {
        if i > 0 {
            out.push(';');
        }
        out.push_str(&j.to_string());
    }
}

/// The per-force table: Θ, every θ_j, every point O0–O3, F_app1, closed notches; with
/// `strokes` (one per point) a first column `stroke_mm`.
pub fn table_csv(model: &Model, points: &[LoadPoint], strokes: Option<&[f64]>) -> String {
    into_text(|w| write_table_csv(w, model, points, strokes))
}

/// [`table_csv`], written to `w` as it is made.
pub fn write_table_csv<W: Write + ?Sized>(
    w: &mut W,
    model: &Model,
    points: &[LoadPoint],
    strokes: Option<&[f64]>,
) -> io::Result<()> {
    let n = model.len();
    let mut head = Vec::new();
    if strokes.is_some() {
        head.push("stroke_mm".to_string());
    }
    head.extend([
        "phase".to_string(),
        "force_N".into(),
        "status".into(),
        "theta_deg".into(),
        "f_app1_N".into(),
        "closed".into(),
        "multiple_equilibria".into(),
        "stuck".into(),
    ]);
    head.extend((1..=n).map(|j| format!("theta_{j}_deg")));
    for j in 1..=n {
        for p in ["O0", "O1", "O2", "O3"] {
            head.push(format!("x_{p}_{j}_mm"));
            head.push(format!("y_{p}_{j}_mm"));
        }
    }
    w.write_all(head.join(",").as_bytes())?;
    w.write_all(b"\n")?;
    let empty = ",".repeat(5 + n + 8 * n);
    write_blocks(w, points, |i, lp, out| {
        if let Some(u) = strokes {
            push_num(out, u[i]);
            out.push(',');
        }
        out.push_str(lp.phase.as_str());
        field(out, lp.force_n);
        match &lp.state {
            Some(s) => {
                out.push_str(",ok");
                field(out, s.theta_deg());
                field(out, s.f_app1_n);
                out.push(',');
                push_closed(out, s);
                out.push_str(if s.multiple_equilibria {
                    ",true"
                } else {
                    ",false"
                });
                out.push_str(if s.stuck { ",true" } else { ",false" });
                for nt in &s.notches {
                    field(out, nt.theta_rad.to_degrees());
                }
                for nt in &s.notches {
                    for p in [nt.o0, nt.o1, nt.o2, nt.o3] {
                        field(out, p[0]);
                        field(out, p[1]);
                    }
                }
            }
            None => {
                out.push_str(",no_solution");
                out.push_str(&empty);
            }
        }
        out.push('\n');
    })
}

/// The states as measurements (docs/formats.md §2, trial 1): Θ, every θ_j and the corners
/// O2/O3 of every notch, so that a simulation can be fed to `compare`.
pub fn measurements_csv(points: &[LoadPoint]) -> String {
    into_text(|w| write_measurements_csv(w, points))
}

/// [`measurements_csv`], written to `w` as it is made.
pub fn write_measurements_csv<W: Write + ?Sized>(
    w: &mut W,
    points: &[LoadPoint],
) -> io::Result<()> {
    w.write_all(b"phase,trial,force_N,quantity,notch,value\n")?;
    write_blocks(w, points, |_, lp, out| {
        let Some(s) = &lp.state else { return };
        let mut lead = format!("{},1,", lp.phase.as_str());
        push_num(&mut lead, lp.force_n);
        let mut row = |quantity: &str, notch: Option<usize>, x: f64| {
            out.push_str(&lead);
            out.push(',');
            out.push_str(quantity);
            out.push(',');
            if let Some(j) = notch {
                out.push_str(&j.to_string());
            }
            field(out, x);
            out.push('\n');
        };
        row("theta_deg", None, s.theta_deg());
        for (j, nt) in s.notches.iter().enumerate() {
            let j = Some(j + 1);
            row("theta_j_deg", j, nt.theta_rad.to_degrees());
            row("x_O2_mm", j, nt.o2[0]);
            row("y_O2_mm", j, nt.o2[1]);
            row("x_O3_mm", j, nt.o3[0]);
            row("y_O3_mm", j, nt.o3[1]);
        }
    })
}

/// A number of a notch's state.
type NotchNumber = fn(&NotchState) -> f64;
/// A point of a notch's state \[mm\].
type NotchPoint = fn(&NotchState) -> [f64; 2];

/// A key of a notch's JSON record with the bytes written before its value
/// (`,"key":`), so that a record of 10⁴ states is not assembled from 10⁶ key pieces.
macro_rules! field {
    ($key:literal, $value:expr) => {
        ($key, concat!(",\"", $key, "\":"), $value)
    };
    // A point: the array's opening bracket is written with the key.
    ($key:literal [], $value:expr) => {
        ($key, concat!(",\"", $key, "\":["), $value)
    };
}

/// The numbers of a notch's JSON record after `notch`, in order (then `closed` and the
/// points `o0_mm`–`o3_mm`): key, the key as written, value.
const NOTCH_NUMBERS: [(&str, &str, NotchNumber); 14] = [
    field!("theta_deg", |n| n.theta_rad.to_degrees()),
    field!("kappa_per_mm", |n| n.kappa_per_mm),
    field!("moment_nmm", |n| n.moment_nmm),
    field!("beam_moment_nmm", |n| n.beam_moment_nmm),
    field!("contact_moment_nmm", |n| n.contact_moment_nmm),
    field!("strain", |n| n.strain),
    field!("neutral_axis_mm", |n| n.neutral_axis_mm),
    field!("peak_tension_strain", |n| n.peak_tension_strain),
    field!("peak_compression_strain", |n| n.peak_compression_strain),
    field!("e_eq_mpa", |n| n.e_eq_mpa),
    field!("beta_rad", |n| n.beta_rad),
    field!("normal_force_n", |n| n.normal_force_n),
    field!("friction_force_n", |n| n.friction_force_n),
    field!("tension_n", |n| n.tension_n),
];

/// The points of a notch's JSON record: key, the key as written with the array's
/// opening bracket, value.
const NOTCH_POINTS: [(&str, &str, NotchPoint); 4] = [
    field!("o0_mm" [], |n| n.o0),
    field!("o1_mm" [], |n| n.o1),
    field!("o2_mm" [], |n| n.o2),
    field!("o3_mm" [], |n| n.o3),
];

/// Bytes reserved for a notch's compact JSON record before it is written (the records
/// of sample 1's table over 10⁴ tensions take 440–733).
const NOTCH_JSON_RESERVE: usize = 1024;

/// Notch `j` (from 1) of a state, serialized as [`NOTCH_NUMBERS`] say.
struct NotchJson<'a>(usize, &'a NotchState);

impl Serialize for NotchJson<'_> {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let n = self.1;
        let mut m = ser.serialize_map(Some(2 + NOTCH_NUMBERS.len() + NOTCH_POINTS.len()))?;
        m.serialize_entry("notch", &self.0)?;
        for (key, _, value) in NOTCH_NUMBERS {
            m.serialize_entry(key, &value(n))?;
        }
        m.serialize_entry("closed", &n.closed)?;
        for (key, _, value) in NOTCH_POINTS {
            m.serialize_entry(key, &value(n))?;
        }
        m.end()
    }
}

/// Append a JSON number as serde_json writes it (`null` when not finite).
fn push_json_number(out: &mut String, x: f64) {
    if x.is_finite() {
        out.push_str(zmij::Buffer::new().format_finite(x));
    } else {
        out.push_str("null");
    }
}

/// Append the compact JSON of notch `j` (from 1): the bytes serde_json writes for
/// [`NotchJson`], without its machinery (a table of 10⁴ states has 10⁶ numbers).
fn push_notch_json(out: &mut String, j: usize, n: &NotchState) {
    out.reserve(NOTCH_JSON_RESERVE);
    out.push_str("{\"notch\":");
    out.push_str(itoa::Buffer::new().format(j));
    for (_, written, value) in NOTCH_NUMBERS {
        out.push_str(written);
        push_json_number(out, value(n));
    }
    out.push_str(if n.closed {
        ",\"closed\":true"
    } else {
        ",\"closed\":false"
    });
    for (_, written, value) in NOTCH_POINTS {
        let [x, y] = value(n);
        out.push_str(written);
        push_json_number(out, x);
        out.push(',');
        push_json_number(out, y);
        out.push(']');
    }
    out.push('}');
}

/// The notches of one state, serialized one by one.
struct NotchesJson<'a>(Option<&'a State>);

impl Serialize for NotchesJson<'_> {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let notches = self.0.map(|s| s.notches.as_slice()).unwrap_or_default();
        ser.collect_seq(notches.iter().enumerate().map(|(j, n)| NotchJson(j + 1, n)))
    }
}

#[derive(Serialize)]
struct StateJson<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    stroke_mm: Option<f64>,
    phase: &'static str,
    force_n: f64,
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    note: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    theta_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    f_app1_n: Option<f64>,
    closed: Vec<usize>,
    multiple_equilibria: bool,
    stuck: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    residuals: Option<Residuals>,
    notches: NotchesJson<'a>,
}

/// The states, serialized one by one.
struct StatesJson<'a> {
    points: &'a [LoadPoint],
    strokes: Option<&'a [f64]>,
}

impl Serialize for StatesJson<'_> {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        ser.collect_seq(
            self.points
                .iter()
                .enumerate()
                .map(|(i, lp)| state_json(i, lp, self.strokes)),
        )
    }
}

/// The JSON record of point `i`.
fn state_json<'a>(i: usize, lp: &'a LoadPoint, strokes: Option<&[f64]>) -> StateJson<'a> {
    let s = lp.state.as_ref();
    StateJson {
        stroke_mm: strokes.and_then(|u| u.get(i).copied()),
        phase: lp.phase.as_str(),
        force_n: lp.force_n,
        status: if s.is_some() { "ok" } else { "no_solution" },
        note: lp.note.as_ref().map(ToString::to_string),
        theta_deg: s.map(|s| s.theta_deg()),
        f_app1_n: s.map(|s| s.f_app1_n),
        closed: s.map(|s| s.closed_notches()).unwrap_or_default(),
        multiple_equilibria: s.is_some_and(|s| s.multiple_equilibria),
        stuck: s.is_some_and(|s| s.stuck),
        residuals: s.map(|s| s.residuals),
        notches: NotchesJson(s),
    }
}

#[derive(Serialize)]
struct SnapJson {
    force_n: f64,
    theta_before_deg: f64,
    theta_after_deg: f64,
}

#[derive(Serialize)]
struct ReportJson<'a> {
    name: &'a str,
    config: &'a str,
    solver: &'static str,
    theta_max_deg: f64,
    backbone_height_mm: f64,
    snap_throughs: Vec<SnapJson>,
    states: StatesJson<'a>,
}

/// How a JSON document is laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JsonLayout {
    /// One line, no spaces: the default of the large tables.
    #[default]
    Compact,
    /// Indented by two spaces, a value per line (`--pretty`).
    Pretty,
}

/// The machine-readable report of `simulate --json` (with `strokes`, one per point, each
/// state also carries its `stroke_mm`), compact.
pub fn table_json(
    model: &Model,
    config: &str,
    snaps: &[SnapThrough],
    points: &[LoadPoint],
    strokes: Option<&[f64]>,
) -> String {
    into_text(|w| {
        write_table_json(
            w,
            JsonLayout::Compact,
            model,
            config,
            snaps,
            points,
            strokes,
        )
    })
}

/// [`table_json`] in the given layout, written to `w` a state at a time, ending in a
/// newline.
pub fn write_table_json<W: Write + ?Sized>(
    w: &mut W,
    layout: JsonLayout,
    model: &Model,
    config: &str,
    snaps: &[SnapThrough],
    points: &[LoadPoint],
    strokes: Option<&[f64]>,
) -> io::Result<()> {
    let report = ReportJson {
        name: &model.spec.name,
        config,
        solver: match model.spec.options.solver {
            sidenotch_model::SolverKind::Path => "path",
            sidenotch_model::SolverKind::Sequential => "sequential",
        },
        theta_max_deg: model.theta_max_total().to_degrees(),
        backbone_height_mm: model.backbone_height_mm(),
        snap_throughs: snaps
            .iter()
            .map(|s| SnapJson {
                force_n: s.force_n,
                theta_before_deg: s.theta_before_rad.to_degrees(),
                theta_after_deg: s.theta_after_rad.to_degrees(),
            })
            .collect(),
        states: StatesJson { points, strokes },
    };
    match layout {
        JsonLayout::Pretty => {
            let mut out = io::BufWriter::with_capacity(1 << 16, w);
            serde_json::to_writer_pretty(&mut out, &report).map_err(io::Error::from)?;
            out.write_all(b"\n")?;
            out.flush()
        }
        JsonLayout::Compact => {
            // The report without its states ends in `[]}`: the states go between, each
            // serialized on its own (compact JSON has no whitespace to keep in step).
            let head = serde_json::to_vec(&ReportJson {
                states: StatesJson {
                    points: &[],
                    strokes,
                },
                ..report
            })
            .map_err(io::Error::from)?;
            w.write_all(&head[..head.len().saturating_sub(2)])?;
            let failed = std::sync::Mutex::new(None);
            write_blocks(w, points, |i, lp, out| {
                if i > 0 {
                    out.push(',');
                }
                // The record without its notches ends in `[]}`: they go between.
                let record = StateJson {
                    notches: NotchesJson(None),
                    ..state_json(i, lp, strokes)
                };
                match serde_json::to_string(&record) {
                    Ok(text) => {
                        out.push_str(&text[..text.len().saturating_sub(2)]);
                        let notches = lp.state.as_ref().map(|s| s.notches.as_slice());
                        for (j, n) in notches.unwrap_or_default().iter().enumerate() {
                            if j > 0 {
                                out.push(',');
                            }
                            push_notch_json(out, j + 1, n);
                        }
                        out.push_str("]}");
                    }
                    Err(e) => {
                        if let Ok(mut f) = failed.lock() {
                            f.get_or_insert(e);
                        }
                    }
                }
            })?;
            if let Some(e) = failed.into_inner().ok().flatten() {
                return Err(io::Error::from(e));
            }
            w.write_all(b"]}\n")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::{Solver, samples};

    fn history() -> (sidenotch_model::Instrument, Vec<LoadPoint>) {
        let inst = samples::instrument("sample-1").expect("embedded sample");
        let points = Solver::new(inst.model())
            .history(&[0.0, 0.5, 1.0, 1.5, 1.0, 0.5])
            .expect("sample 1 solves");
        (inst, points)
    }

    #[test]
    fn the_table_has_a_row_per_point_and_the_columns_of_every_notch() {
        let (inst, points) = history();
        let csv = table_csv(inst.model(), &points, None);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + points.len());
        let columns = lines[0].split(',').count();
        assert!(lines[1..].iter().all(|l| l.split(',').count() == columns));
        let n = inst.notches().len();
        assert!(lines[0].contains(&format!("theta_{n}_deg")), "{}", lines[0]);
    }

    #[test]
    fn the_measurement_csv_reads_back_as_the_states_it_came_from() {
        let (_, points) = history();
        let text = measurements_csv(&points);
        let m = sidenotch_measure::Measurements::parse("simulated.csv", &text)
            .expect("the measurement CSV is a valid measurement file");
        let states = points.iter().filter(|p| p.state.is_some()).count();
        assert_eq!(m.groups.len(), states);
        let first = points[1].state.as_ref().expect("solved");
        let g = m
            .groups
            .iter()
            .find(|g| g.phase == points[1].phase && g.force_n == points[1].force_n)
            .expect("the group of the second point");
        let theta = g.values[&sidenotch_measure::Quantity::Theta][0].1;
        assert!(
            (theta - first.theta_deg()).abs() < 1e-6,
            "{theta} vs {}",
            first.theta_deg()
        );
    }

    #[test]
    fn a_table_larger_than_a_window_is_written_whole_and_in_order() {
        let inst = samples::instrument("sample-1").expect("embedded sample");
        // More rows than a window of blocks, the last block partial.
        let forces: Vec<f64> = (0..=2500).map(|k| 2.0 * k as f64 / 2500.0).collect();
        let points = Solver::new(inst.model())
            .history(&forces)
            .expect("sample 1 solves");
        let csv = table_csv(inst.model(), &points, None);
        assert!(forces.len() > BLOCK_ROWS * WINDOW_BLOCKS);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 1 + forces.len());
        let columns = lines[0].split(',').count();
        for (line, f) in lines[1..].iter().zip(&forces) {
            assert_eq!(line.split(',').count(), columns, "{line}");
            assert_eq!(line.split(',').nth(1), Some(num(*f).as_str()));
        }
        let json = table_json(inst.model(), "sample-1", &[], &points, None);
        let mut pretty = Vec::new();
        write_table_json(
            &mut pretty,
            JsonLayout::Pretty,
            inst.model(),
            "sample-1",
            &[],
            &points,
            None,
        )
        .expect("written to memory");
        // The states written block by block are the report serialized whole.
        let whole = ReportJson {
            name: &inst.model().spec.name,
            config: "sample-1",
            solver: "path",
            theta_max_deg: inst.model().theta_max_total().to_degrees(),
            backbone_height_mm: inst.model().backbone_height_mm(),
            snap_throughs: Vec::new(),
            states: StatesJson {
                points: &points,
                strokes: None,
            },
        };
        assert_eq!(
            json,
            serde_json::to_string(&whole).expect("serializes") + "\n"
        );
        let a: serde_json::Value = serde_json::from_str(&json).expect("compact JSON");
        let b: serde_json::Value = serde_json::from_slice(&pretty).expect("pretty JSON");
        assert_eq!(a, b);
        assert_eq!(json.lines().count(), 1);
        assert_eq!(a["states"].as_array().map(Vec::len), Some(forces.len()));
    }

    #[test]
    fn numbers_are_short_and_exact_to_nine_decimals() {
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(2.0), "2");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(-1e-12), "0");
        assert_eq!(num(1.0 / 3.0), "0.333333333");
        assert_eq!(num(f64::NAN), "");
    }
}
