//! Wide tables, as benches write them: one row per reading (trial, tension, one column
//! per notch angle, the total, perhaps positions), to the measurement CSV of
//! docs/formats.md §2 ([`import`]) and back ([`to_wide`], for synthetic bench data).
//!
//! The table's columns are named by a `--columns` mapping (`trial=Trial,force=F (mN),
//! theta=Total,notch=A..D`); the order of the notch columns is never guessed
//! (`--notch-order base-first|distal-first`); units come from the flags or the headers,
//! and a conflict between them is refused. Everything the reader inferred is reported:
//! delimiter, decimal comma, units and their source, the resolution of the numbers.

mod cells;
mod columns;
mod write;

use std::collections::BTreeMap;

use serde::Serialize;

pub use cells::{AngleUnit, Dialect, ForceUnit, LengthUnit, Unit};
pub use columns::{ColumnSpec, NotchOrder};
pub use write::to_wide;

use crate::data::{MAX_ABS_READING, MAX_FILE_BYTES, MAX_ROWS, Measurements, num};
use crate::error::{MeasureError, Result};
use crate::quote::short_number;
use cells::{detect_delimiter, header_unit, number};
use sidenotch_model::material::csv_cause;

/// How the loading and unloading rows are told apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PhaseRule {
    /// From the mapped `phase` column; without one every row is loading, and a tension
    /// that falls within a trial is refused.
    #[default]
    Column,
    /// Each trial loads up to its largest tension and unloads after it.
    Infer,
}

/// What `import` is told about a wide table.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImportSettings {
    /// The column mapping.
    pub columns: ColumnSpec,
    /// Order of the notch (and position) columns; required when there are any.
    pub notch_order: Option<NotchOrder>,
    /// Unit of the tension (None: from the header, else N).
    pub force_unit: Option<ForceUnit>,
    /// Unit of the angles (None: from the headers, else deg).
    pub angle_unit: Option<AngleUnit>,
    /// Unit of the positions (None: from the headers, else mm).
    pub length_unit: Option<LengthUnit>,
    /// Loading/unloading rule.
    pub phase: PhaseRule,
    /// Notches of the instrument the data belong to (checked against the columns).
    pub notches: Option<usize>,
}

/// A unit and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnitUsed {
    /// Its name.
    pub unit: &'static str,
    /// `flag`, `header` or `default`.
    pub source: &'static str,
}

/// The rounding of one kind of column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rounding {
    /// What: `force`, `angle`, `position`.
    pub kind: &'static str,
    /// The finest step of the cells, in the unit of the measurement CSV (None: exponent
    /// notation, not rounded to a fixed step).
    pub step: Option<f64>,
    /// The standard deviation that rounding to that step adds (step / √12).
    pub added_sd: Option<f64>,
}

/// What `import` read and inferred.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ImportReport {
    /// Data rows of the table.
    pub rows: usize,
    /// Readings written (rows of the measurement CSV).
    pub readings: usize,
    /// Empty cells of mapped columns (readings the bench did not take).
    pub blank_cells: usize,
    /// Distinct trials.
    pub trials: usize,
    /// Distinct (phase, tension) pairs.
    pub tensions: usize,
    /// Whether any nonzero tension is shared by two trials.
    pub tensions_repeat: bool,
    /// Nonzero tensions shared by two trials or more (the trial spread estimates the
    /// noise only when they give enough degrees of freedom; otherwise the smooth-curve
    /// estimate does).
    pub repeated_tensions: usize,
    /// Rows of each phase: `[load, unload]`.
    pub phase_rows: [usize; 2],
    /// Notch columns.
    pub notches: usize,
    /// `comma`, `semicolon` or `tab`.
    pub delimiter: &'static str,
    /// Decimal comma.
    pub decimal_comma: bool,
    /// A byte-order mark was skipped.
    pub bom: bool,
    /// Units of force, angle and length.
    pub units: BTreeMap<&'static str, UnitUsed>,
    /// Rounding of each kind of column.
    pub rounding: Vec<Rounding>,
}

impl ImportReport {
    /// The report in lines.
    pub fn lines(&self) -> Vec<String> {
        let units = self
            .units
            .iter()
            .map(|(k, u)| format!("{k} in {} ({})", u.unit, u.source))
            .collect::<Vec<_>>()
            .join(", ");
        let mut out = vec![
            format!(
                "{} rows, {} trials, {} tensions ({}), {} loading and {} unloading rows; {} readings, {} blank cells",
                self.rows,
                self.trials,
                self.tensions,
                match self.repeated_tensions {
                    0 => "no nonzero one repeats between trials: the noise will come from a smooth curve over tension".to_string(),
                    k => format!("{k} nonzero one(s) shared by several trials"),
                },
                self.phase_rows[0],
                self.phase_rows[1],
                self.readings,
                self.blank_cells
            ),
            format!(
                "{} delimiter{}{}; {units}",
                self.delimiter,
                if self.decimal_comma {
                    ", decimal comma"
                } else {
                    ""
                },
                if self.bom {
                    ", byte-order mark skipped"
                } else {
                    ""
                }
            ),
        ];
        for r in &self.rounding {
            let unit = match r.kind {
                "force" => "N",
                "angle" => "°",
                _ => "mm",
            };
            let sp = if unit == "°" { "" } else { " " };
            out.push(match (r.step, r.added_sd) {
                (Some(s), Some(sd)) => format!(
                    "{} rounded to {}{sp}{unit} (adds {}{sp}{unit} of noise, step/√12)",
                    r.kind,
                    num(s),
                    sig2(sd)
                ),
                _ => format!("{} in exponent notation (no fixed rounding)", r.kind),
            });
        }
        out
    }
}

/// Two significant digits.
fn sig2(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return "0".into();
    }
    let d = (1 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.d$}")
}

/// The result of an import.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The measurements (read back from the long CSV written).
    pub data: Measurements,
    /// The long CSV of docs/formats.md §2.
    pub csv: String,
    /// What was read and inferred.
    pub report: ImportReport,
}

fn data_err(
    file: &str,
    line: u64,
    column: Option<&str>,
    message: impl Into<String>,
) -> MeasureError {
    MeasureError::Data {
        file: file.to_string(),
        line,
        column: column.map(str::to_string),
        message: message.into(),
    }
}

/// Choose a unit: the flag, else the headers' (which must agree), else the default.
/// `columns` are `(label, header)`: the label names the column in a message (the header
/// text itself is never repeated).
fn choose_unit<U: Unit>(
    file: &str,
    flag: Option<U>,
    columns: &[(String, &str)],
    default: U,
) -> Result<(U, &'static str)> {
    let mut found: Option<(U, &str)> = None;
    for (label, h) in columns {
        if let Some(u) = header_unit::<U>(h) {
            match found {
                Some((v, other)) if v != u => {
                    return Err(data_err(
                        file,
                        1,
                        Some(label),
                        format!(
                            "the header says {} but column {other} says {}: give {} to decide",
                            u.name(),
                            v.name(),
                            U::FLAG
                        ),
                    ));
                }
                _ => found = Some((u, label)),
            }
        }
    }
    match (flag, found) {
        (Some(f), Some((h, col))) if f != h => Err(data_err(
            file,
            1,
            Some(col),
            format!(
                "the header says {} but {} {} was given: the table is ambiguous",
                h.name(),
                U::FLAG,
                f.name()
            ),
        )),
        (Some(f), _) => Ok((f, "flag")),
        (None, Some((h, _))) => Ok((h, "header")),
        (None, None) => Ok((default, "default")),
    }
}

/// The finest rounding step of `decimals` (in the table's unit) converted by `unit`.
fn rounding<U: Unit>(
    kind: &'static str,
    decimals: Option<Option<usize>>,
    unit: U,
) -> Option<Rounding> {
    let d = decimals?;
    let step = d.map(|d| unit.convert(10f64.powi(-(d as i32))).abs());
    Some(Rounding {
        kind,
        step,
        added_sd: step.map(|s| s / 12f64.sqrt()),
    })
}

/// Parse the phase cell.
fn phase_cell(text: &str) -> Option<bool> {
    match text.trim().to_ascii_lowercase().as_str() {
        "load" | "loading" | "l" | "up" | "+" => Some(false),
        "unload" | "unloading" | "u" | "down" | "-" => Some(true),
        _ => None,
    }
}

/// One reading row after parsing: (line, trial, unload, force N, values by quantity slot).
struct Row {
    line: u64,
    trial: u32,
    unload: bool,
    force_n: f64,
    values: Vec<Option<f64>>,
}

/// Import the wide table `text` (named `file` in errors).
pub fn import(file: &str, text: &str, s: &ImportSettings) -> Result<Imported> {
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(data_err(
            file,
            0,
            None,
            format!("a table may be at most {} MB", MAX_FILE_BYTES >> 20),
        ));
    }
    let bom = text.starts_with('\u{feff}');
    let text = text.trim_start_matches('\u{feff}');
    let header_line = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    if header_line.is_empty() {
        return Err(data_err(file, 0, None, "empty file: expected a header row"));
    }
    let delimiter = detect_delimiter(header_line);
    let mut rdr = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .trim(csv::Trim::All)
        .flexible(false)
        .from_reader(text.as_bytes());
    let headers: Vec<String> = rdr
        .headers()
        .map_err(|e| {
            data_err(
                file,
                1,
                None,
                format!("cannot read the header: {}", csv_cause(&e, 0)),
            )
        })?
        .iter()
        .map(str::to_string)
        .collect();
    let cols = s.columns.resolve(file, &headers)?;
    let n = cols.notches();
    if n > 0 && s.notch_order.is_none() {
        return Err(MeasureError::request(
            "--notch-order",
            format!(
                "{}: {n} notch columns are mapped; say which comes first: --notch-order base-first or distal-first",
                crate::quote::file_name(file)
            ),
        ));
    }
    if let Some(expected) = s.notches
        && n > 0
        && n != expected
    {
        return Err(MeasureError::request(
            "--columns",
            format!(
                "{}: {n} notch columns are mapped, the config has {expected} notches",
                crate::quote::file_name(file)
            ),
        ));
    }
    let records: Vec<csv::StringRecord> = rdr
        .records()
        .enumerate()
        .map(|(k, r)| {
            if k >= MAX_ROWS {
                return Err(data_err(
                    file,
                    k as u64 + 2,
                    None,
                    format!("more than {MAX_ROWS} rows"),
                ));
            }
            r.map_err(|e| {
                let line = e.position().map(|p| p.line()).unwrap_or(0);
                data_err(file, line, None, csv_cause(&e, headers.len()))
            })
        })
        .collect::<Result<_>>()?;
    // A decimal comma is possible only when the comma does not delimit.
    let decimal_comma = delimiter != b','
        && records.iter().any(|r| {
            cols.numeric()
                .any(|c| r.get(c).is_some_and(|v| v.contains(',')))
        });
    let dialect = Dialect {
        delimiter,
        decimal_comma,
    };
    let h = |idx: &[usize]| {
        idx.iter()
            .map(|&i| (cols.label(i), headers[i].as_str()))
            .collect::<Vec<_>>()
    };
    let (fu, fsrc) = choose_unit(file, s.force_unit, &h(&[cols.force]), ForceUnit::N)?;
    let (au, asrc) = choose_unit(
        file,
        s.angle_unit,
        &h(&cols.angle_columns()),
        AngleUnit::Deg,
    )?;
    let (lu, lsrc) = choose_unit(
        file,
        s.length_unit,
        &h(&cols.position_columns()),
        LengthUnit::Mm,
    )?;

    let slots = cols.slots();
    let mut rows = Vec::with_capacity(records.len());
    let mut blank = 0usize;
    let mut decimals: [Option<Option<usize>>; 3] = [None; 3];
    let mut finest = |k: usize, d: Option<usize>| {
        decimals[k] = Some(match (decimals[k], d) {
            (None, d) => d,
            (Some(None), _) | (_, None) => None,
            (Some(Some(a)), Some(b)) => Some(a.max(b)),
        });
    };
    for r in &records {
        let line = r.position().map(|p| p.line()).unwrap_or(0);
        let cell = |c: usize| r.get(c).unwrap_or("");
        let num_at = |c: usize, what: &str| -> Result<Option<(f64, Option<usize>)>> {
            let t = cell(c);
            if t.is_empty() {
                return Ok(None);
            }
            number(t, dialect.decimal_comma).map(Some).ok_or_else(|| {
                data_err(
                    file,
                    line,
                    Some(&cols.label(c)),
                    format!(
                        "not a finite number ({what}{})",
                        if t.contains('.') && t.contains(',') {
                            "; thousands separators are not read"
                        } else {
                            ""
                        }
                    ),
                )
            })
        };
        if r.iter().all(str::is_empty) {
            continue;
        }
        let trial = match cols.trial {
            None => 1,
            Some(c) => {
                let t = cell(c);
                t.parse::<u32>()
                    .ok()
                    .or_else(|| {
                        number(t, dialect.decimal_comma)
                            .filter(|(v, _)| v.fract() == 0.0 && *v >= 0.0 && *v <= u32::MAX as f64)
                            .map(|(v, _)| v as u32)
                    })
                    .ok_or_else(|| {
                        data_err(
                            file,
                            line,
                            Some(&cols.label(c)),
                            "not a trial number (an integer from 0 to 4294967295)",
                        )
                    })?
            }
        };
        let unload = match cols.phase {
            None => false,
            Some(c) => phase_cell(cell(c)).ok_or_else(|| {
                data_err(
                    file,
                    line,
                    Some(&cols.label(c)),
                    "not a phase: the phase must be load/loading or unload/unloading",
                )
            })?,
        };
        let Some((f, fd)) = num_at(cols.force, "a tension")? else {
            return Err(data_err(
                file,
                line,
                Some(&cols.label(cols.force)),
                "no tension in this row",
            ));
        };
        let force_n = fu.convert(f) + 0.0;
        if !force_n.is_finite() || force_n < 0.0 {
            return Err(data_err(
                file,
                line,
                Some(&cols.label(cols.force)),
                format!(
                    "{} {}: a wire tension must be finite and ≥ 0",
                    short_number(f),
                    fu.name()
                ),
            ));
        }
        finest(0, fd);
        let mut values = Vec::with_capacity(slots.len());
        for slot in &slots {
            match num_at(slot.column, "a reading")? {
                None => {
                    blank += 1;
                    values.push(None);
                }
                Some((v, d)) => {
                    let (k, x) = if slot.quantity.is_angle() {
                        (1, au.convert(v))
                    } else {
                        (2, lu.convert(v))
                    };
                    if x.abs() > MAX_ABS_READING {
                        return Err(data_err(
                            file,
                            line,
                            Some(&cols.label(slot.column)),
                            format!(
                                "{}: a reading must be within ±{MAX_ABS_READING:e} (deg or mm)",
                                short_number(x)
                            ),
                        ));
                    }
                    finest(k, d);
                    values.push(Some(x));
                }
            }
        }
        rows.push(Row {
            line,
            trial,
            unload,
            force_n,
            values,
        });
    }
    if rows.is_empty() {
        return Err(data_err(file, 0, None, "no data rows below the header"));
    }
    assign_phases(
        file,
        &mut rows,
        s.phase,
        cols.phase.is_some(),
        &cols.label(cols.force),
    )?;
    check_duplicates(file, &rows)?;

    let total: usize = rows.iter().map(|r| r.values.iter().flatten().count()).sum();
    if total > MAX_ROWS {
        return Err(data_err(
            file,
            0,
            None,
            format!(
                "{total} readings (rows × mapped cells that are not blank): a measurement file may have at most {MAX_ROWS}"
            ),
        ));
    }
    let order = s.notch_order.unwrap_or(NotchOrder::DistalFirst);
    let mut csv = String::from("phase,trial,force_N,quantity,notch,value\n");
    let mut readings = 0usize;
    for row in &rows {
        let phase = if row.unload { "unload" } else { "load" };
        for (slot, v) in slots.iter().zip(&row.values) {
            let Some(v) = v else { continue };
            let (name, notch) = slot.quantity.csv(order, n);
            csv += &format!(
                "{phase},{},{},{name},{},{}\n",
                row.trial,
                num(row.force_n),
                notch.map(|j| j.to_string()).unwrap_or_default(),
                num(*v)
            );
            readings += 1;
        }
    }
    if readings == 0 {
        return Err(data_err(
            file,
            0,
            None,
            "every mapped reading cell is empty",
        ));
    }
    let data = Measurements::parse(file, &csv)?;
    // Written in the canonical order (trial, tension, quantity), as every tool writes it.
    let csv = data.to_csv();
    let mut trials: Vec<u32> = rows.iter().map(|r| r.trial).collect();
    trials.sort_unstable();
    trials.dedup();
    let repeated_tensions = data
        .groups
        .iter()
        .filter(|g| g.force_n > 0.0 && g.trials() > 1)
        .count();
    let tensions_repeat = repeated_tensions > 0;
    let units = BTreeMap::from([
        (
            "force",
            UnitUsed {
                unit: fu.name(),
                source: fsrc,
            },
        ),
        (
            "angle",
            UnitUsed {
                unit: au.name(),
                source: asrc,
            },
        ),
        (
            "length",
            UnitUsed {
                unit: lu.name(),
                source: lsrc,
            },
        ),
    ]);
    let rounding = [
        rounding("force", decimals[0], fu),
        rounding("angle", decimals[1], au),
        rounding("position", decimals[2], lu),
    ]
    .into_iter()
    .flatten()
    .collect();
    let report = ImportReport {
        rows: rows.len(),
        readings,
        blank_cells: blank,
        trials: trials.len(),
        tensions: data.groups.len(),
        tensions_repeat,
        repeated_tensions,
        phase_rows: [
            rows.iter().filter(|r| !r.unload).count(),
            rows.iter().filter(|r| r.unload).count(),
        ],
        notches: n,
        delimiter: dialect.delimiter_name(),
        decimal_comma,
        bom,
        units,
        rounding,
    };
    Ok(Imported { data, csv, report })
}

/// Phases from the rule: the `phase` column as read, or each trial's rows in file order
/// loading up to the trial's peak tension.
fn assign_phases(
    file: &str,
    rows: &mut [Row],
    rule: PhaseRule,
    has_column: bool,
    force_col: &str,
) -> Result<()> {
    if has_column {
        return Ok(());
    }
    let mut by_trial: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for (k, r) in rows.iter().enumerate() {
        by_trial.entry(r.trial).or_default().push(k);
    }
    for (trial, idx) in by_trial {
        match rule {
            PhaseRule::Column => {
                for w in idx.windows(2) {
                    let (a, b) = (&rows[w[0]], &rows[w[1]]);
                    if b.force_n < a.force_n {
                        return Err(data_err(
                            file,
                            b.line,
                            Some(force_col),
                            format!(
                                "the tension of trial {trial} falls from {} N (line {}) to {} N: the table holds unloading rows; map a phase column (--columns phase=NAME) or pass --phase infer",
                                short_number(a.force_n),
                                a.line,
                                short_number(b.force_n)
                            ),
                        ));
                    }
                }
            }
            PhaseRule::Infer => {
                let peak = idx.iter().copied().fold(idx[0], |best, k| {
                    if rows[k].force_n > rows[best].force_n {
                        k
                    } else {
                        best
                    }
                });
                let mut unloading = false;
                let mut last = f64::NEG_INFINITY;
                for &k in &idx {
                    let f = rows[k].force_n;
                    if unloading && f > last {
                        return Err(data_err(
                            file,
                            rows[k].line,
                            Some(force_col),
                            format!(
                                "the tension of trial {trial} rises again after its peak ({} N): more than one load cycle; give each cycle its own trial number",
                                short_number(rows[peak].force_n)
                            ),
                        ));
                    }
                    if !unloading && f < last {
                        return Err(data_err(
                            file,
                            rows[k].line,
                            Some(force_col),
                            format!(
                                "the tension of trial {trial} falls before its peak: the loading rows are not in increasing tension"
                            ),
                        ));
                    }
                    rows[k].unload = unloading;
                    last = f;
                    if k == peak {
                        unloading = true;
                    }
                }
            }
        }
    }
    Ok(())
}

/// Two rows of one trial at one (phase, tension) are refused, naming both lines.
fn check_duplicates(file: &str, rows: &[Row]) -> Result<()> {
    let mut seen: BTreeMap<(u32, bool, u64), u64> = BTreeMap::new();
    for r in rows {
        if let Some(first) = seen.insert((r.trial, r.unload, r.force_n.to_bits()), r.line) {
            return Err(data_err(
                file,
                r.line,
                None,
                format!(
                    "trial {} has two {} rows at {} N (lines {first} and {}): give repeats their own trial number",
                    r.trial,
                    if r.unload { "unloading" } else { "loading" },
                    short_number(r.force_n),
                    r.line
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
