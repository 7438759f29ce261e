//! The measurement CSV reader: rows checked one by one, grouped by (phase, force).

use std::collections::{BTreeMap, HashMap, HashSet};

use sidenotch_model::Phase;

use super::*;
use crate::error::{MeasureError, Result};
use crate::quote::short_number;
use sidenotch_model::material::{csv_cause, csv_reader};

/// An error at `line` (and `column`) of `file`.
fn data_error(file: &str, line: u64, column: Option<&str>, message: String) -> MeasureError {
    MeasureError::Data {
        file: file.to_string(),
        line,
        column: column.map(str::to_string),
        message,
    }
}

/// One row as read: its quantity known, or a name the reader does not know.
struct Row<'r> {
    phase: Phase,
    trial: u32,
    force_n: f64,
    quantity: std::result::Result<Quantity, &'r str>,
    value: f64,
}

/// The unknown quantities: the first [`MAX_IGNORED_LISTED`] listed, every one counted
/// (a set, so that a file of distinct unknown names stays linear).
#[derive(Default)]
struct Unknown {
    listed: Vec<Ignored>,
    at: HashMap<String, usize>,
    unlisted: HashSet<String>,
    rest: IgnoredRest,
    rows: usize,
}

impl Unknown {
    /// Count one row of the unknown quantity `name` on `line`.
    fn count(&mut self, name: &str, line: u64) {
        self.rows += 1;
        if let Some(&i) = self.at.get(name) {
            self.listed[i].rows += 1;
        } else if self.listed.len() < MAX_IGNORED_LISTED {
            self.at.insert(name.to_string(), self.listed.len());
            self.listed.push(Ignored {
                quantity: name.to_string(),
                rows: 1,
                first_line: line,
            });
        } else {
            self.rest.rows += 1;
            if !self.unlisted.contains(name) {
                self.unlisted.insert(name.to_string());
                self.rest.quantities += 1;
            }
        }
    }

    /// The error of a file whose rows hold no known quantity.
    fn no_rows(&self) -> String {
        let distinct = self.listed.len() + self.rest.quantities;
        match self.listed.first() {
            None => "no measurements: the file has a header but no rows".into(),
            Some(first) => format!(
                "no known quantity: its {} row(s) hold {distinct} unknown quantit{} (the first on line {}); the known ones are {}",
                self.rows,
                if distinct == 1 { "y" } else { "ies" },
                first.first_line,
                QUANTITIES.join(", ")
            ),
        }
    }
}

/// The position of each of [`COLUMNS`] in the header.
fn columns(
    headers: &csv::StringRecord,
    err: &impl Fn(u64, Option<&str>, String) -> MeasureError,
) -> Result<[usize; 6]> {
    let mut col = [0usize; 6];
    for (k, name) in COLUMNS.iter().enumerate() {
        col[k] = headers.iter().position(|h| h == *name).ok_or_else(|| {
            let hint = match *name {
                "force_N" if headers.iter().any(|h| h.starts_with("force")) => {
                    " (forces are in N, column force_N)"
                }
                _ => "",
            };
            err(
                1,
                Some(name),
                format!(
                    "missing column `{name}`{hint}; the header must hold {HEADER} (it has {} column(s))",
                    headers.len()
                ),
            )
        })?;
    }
    Ok(col)
}

/// Read and check the row `record` on `line` (columns at `col`).
fn read_row<'r>(
    record: &'r csv::StringRecord,
    col: &[usize; 6],
    line: u64,
    err: &impl Fn(u64, Option<&str>, String) -> MeasureError,
) -> Result<Row<'r>> {
    let cell = |k: usize| record.get(col[k]).unwrap_or("");
    let phase = match cell(0) {
        "load" => Phase::Load,
        "unload" => Phase::Unload,
        _ => {
            return Err(err(
                line,
                Some("phase"),
                "not a phase: the phase must be load or unload".into(),
            ));
        }
    };
    let trial: u32 = cell(1).parse().map_err(|_| {
        err(
            line,
            Some("trial"),
            "not a trial number (an integer from 0 to 4294967295)".into(),
        )
    })?;
    let force: f64 = cell(2).parse().map_err(|_| {
        err(
            line,
            Some("force_N"),
            "not a number: the tension in N, without a unit".into(),
        )
    })?;
    if !force.is_finite() || force < 0.0 {
        return Err(err(
            line,
            Some("force_N"),
            format!(
                "{} N: a wire tension must be finite and ≥ 0",
                short_number(force)
            ),
        ));
    }
    let qname = cell(3);
    let notch_cell = cell(4);
    let value: f64 = cell(5)
        .parse()
        .map_err(|_| err(line, Some("value"), "not a number".into()))?;
    if !value.is_finite() {
        return Err(err(
            line,
            Some("value"),
            "not a finite number (NaN and infinities are refused)".into(),
        ));
    }
    if value.abs() > MAX_ABS_READING {
        return Err(err(
            line,
            Some("value"),
            format!(
                "{}: a reading must be within ±{MAX_ABS_READING:e} (deg or mm)",
                short_number(value)
            ),
        ));
    }
    let notch = if notch_cell.is_empty() {
        None
    } else {
        let j: usize = notch_cell.parse().map_err(|_| {
            err(
                line,
                Some("notch"),
                "not a notch number (1 = the most distal)".into(),
            )
        })?;
        if j == 0 {
            return Err(err(
                line,
                Some("notch"),
                "notches are numbered from 1 (the most distal)".into(),
            ));
        }
        Some(j)
    };
    let q = match (qname, notch) {
        ("theta_deg", None) => Ok(Quantity::Theta),
        ("theta_deg", Some(_)) => {
            return Err(err(
                line,
                Some("notch"),
                "theta_deg is the total angle: leave notch empty (theta_j_deg is per notch)".into(),
            ));
        }
        (name, None) if QUANTITIES.contains(&name) => {
            return Err(err(
                line,
                Some("notch"),
                format!("{name} needs a notch number"),
            ));
        }
        ("theta_j_deg", Some(j)) => Ok(Quantity::ThetaJ(j)),
        ("x_O2_mm", Some(j)) => Ok(Quantity::XO2(j)),
        ("y_O2_mm", Some(j)) => Ok(Quantity::YO2(j)),
        ("x_O3_mm", Some(j)) => Ok(Quantity::XO3(j)),
        ("y_O3_mm", Some(j)) => Ok(Quantity::YO3(j)),
        (other, _) => Err(other),
    };
    Ok(Row {
        phase,
        trial,
        force_n: force,
        quantity: q,
        value,
    })
}

/// Load groups first by increasing tension, then unload groups by decreasing tension;
/// each quantity's readings by trial.
fn sort_groups(groups: &mut [Group]) {
    for g in groups.iter_mut() {
        for v in g.values.values_mut() {
            v.sort_by_key(|x| x.0);
        }
    }
    groups.sort_by(|a, b| match (a.phase, b.phase) {
        (Phase::Load, Phase::Unload) => std::cmp::Ordering::Less,
        (Phase::Unload, Phase::Load) => std::cmp::Ordering::Greater,
        (Phase::Load, Phase::Load) => a.force_n.total_cmp(&b.force_n),
        (Phase::Unload, Phase::Unload) => b.force_n.total_cmp(&a.force_n),
    });
}

impl Measurements {
    /// Parse measurement CSV text; `file` names it in errors.
    ///
    /// Errors name the file, the line and the column and state the rule broken; they
    /// never repeat the text of a cell or of the header (the file may be anything).
    /// Numbers the reader parsed may appear, in their shortest form.
    pub fn parse(file: &str, text: &str) -> Result<Measurements> {
        let err = |line: u64, column: Option<&str>, message: String| {
            data_error(file, line, column, message)
        };
        let mut rdr = csv_reader(text);
        let headers = rdr
            .headers()
            .map_err(|e| {
                err(
                    1,
                    None,
                    format!("cannot read the header: {}", csv_cause(&e, 0)),
                )
            })?
            .clone();
        if headers.is_empty() || headers.iter().all(|h| h.is_empty()) {
            return Err(err(
                0,
                None,
                format!("empty file: expected the header {HEADER}"),
            ));
        }
        let col = columns(&headers, &err)?;
        let ignored_columns: Vec<String> = headers
            .iter()
            .enumerate()
            .filter(|(i, _)| !col.contains(i))
            .map(|(_, h)| h.to_string())
            .collect();

        let mut groups: Vec<Group> = Vec::new();
        let mut index: BTreeMap<(u8, u64), usize> = BTreeMap::new();
        let mut seen: BTreeMap<(u8, u64, u32, Quantity), u64> = BTreeMap::new();
        let mut unknown = Unknown::default();
        let mut rows = 0usize;
        for record in rdr.records() {
            let record = record.map_err(|e| {
                let line = e.position().map(|p| p.line()).unwrap_or(0);
                err(line, None, csv_cause(&e, headers.len()))
            })?;
            let line = record.position().map(|p| p.line()).unwrap_or(0);
            if rows + unknown.rows >= MAX_ROWS {
                return Err(err(
                    line,
                    None,
                    format!(
                        "more than {MAX_ROWS} rows: a measurement file may have at most {MAX_ROWS}"
                    ),
                ));
            }
            let row = read_row(&record, &col, line, &err)?;
            let (phase, trial, value) = (row.phase, row.trial, row.value);
            let q = match row.quantity {
                Ok(q) => q,
                Err(name) => {
                    unknown.count(name, line);
                    continue;
                }
            };
            let pkey = if phase == Phase::Load { 0u8 } else { 1u8 };
            // −0 and 0 are one tension (they would print alike and group apart).
            let force = row.force_n + 0.0;
            let fkey = force.to_bits();
            if let Some(first) = seen.insert((pkey, fkey, trial, q), line) {
                let (name, j) = q.csv();
                let what = j
                    .map(|j| format!("{name} of notch {j}"))
                    .unwrap_or_else(|| name.to_string());
                return Err(err(
                    line,
                    Some("quantity"),
                    format!(
                        "duplicate row: {what} of trial {trial} at {} {} N is already on line {first}",
                        phase.as_str(),
                        short_number(force)
                    ),
                ));
            }
            let g = *index.entry((pkey, fkey)).or_insert_with(|| {
                groups.push(Group {
                    phase,
                    force_n: force,
                    values: BTreeMap::new(),
                });
                groups.len() - 1
            });
            groups[g].values.entry(q).or_default().push((trial, value));
            rows += 1;
        }
        if rows == 0 {
            return Err(err(0, None, unknown.no_rows()));
        }
        sort_groups(&mut groups);
        Ok(Measurements {
            file: file.to_string(),
            groups,
            ignored: unknown.listed,
            ignored_rest: unknown.rest,
            ignored_columns,
        })
    }
}
