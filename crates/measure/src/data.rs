//! Measurements (docs/formats.md §2): one CSV row per measured quantity,
//! `phase,trial,force_N,quantity,notch,value`, grouped by (phase, force) with every trial.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use sidenotch_model::Phase;

use crate::error::{MeasureError, Result};
use crate::quote::{csv_cause, quote_input, short_number};

/// A measured quantity (units in the CSV names: deg and mm, base frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    /// Total bending angle Θ \[deg\] (`theta_deg`).
    Theta,
    /// Angle of notch j \[deg\] (`theta_j_deg`).
    ThetaJ(usize),
    /// x of the proximal tooth corner O2_j \[mm\].
    XO2(usize),
    /// y of O2_j \[mm\].
    YO2(usize),
    /// x of the distal tooth corner O3_j \[mm\].
    XO3(usize),
    /// y of O3_j \[mm\].
    YO3(usize),
}

impl Quantity {
    /// The CSV name and notch cell of the quantity.
    pub fn csv(&self) -> (&'static str, Option<usize>) {
        match *self {
            Quantity::Theta => ("theta_deg", None),
            Quantity::ThetaJ(j) => ("theta_j_deg", Some(j)),
            Quantity::XO2(j) => ("x_O2_mm", Some(j)),
            Quantity::YO2(j) => ("y_O2_mm", Some(j)),
            Quantity::XO3(j) => ("x_O3_mm", Some(j)),
            Quantity::YO3(j) => ("y_O3_mm", Some(j)),
        }
    }

    /// Notch j (1-based) of a per-notch quantity.
    pub fn notch(&self) -> Option<usize> {
        self.csv().1
    }
}

/// The names of the quantities this reader knows.
pub const QUANTITIES: [&str; 6] = [
    "theta_deg",
    "theta_j_deg",
    "x_O2_mm",
    "y_O2_mm",
    "x_O3_mm",
    "y_O3_mm",
];

/// Every value of one (phase, force): per quantity, `(trial, value)` pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// Loading or unloading.
    pub phase: Phase,
    /// Wire tension \[N\].
    pub force_n: f64,
    /// Values per quantity, in trial order.
    pub values: BTreeMap<Quantity, Vec<(u32, f64)>>,
}

impl Group {
    /// Mean over trials of a quantity.
    pub fn mean(&self, q: Quantity) -> Option<f64> {
        self.values
            .get(&q)
            .map(|v| v.iter().map(|x| x.1).sum::<f64>() / v.len() as f64)
    }

    /// Number of trials that measured a quantity.
    pub fn count(&self, q: Quantity) -> usize {
        self.values.get(&q).map_or(0, |v| v.len())
    }

    /// Sample standard deviation over trials (None with fewer than 2 trials).
    pub fn std(&self, q: Quantity) -> Option<f64> {
        let v = self.values.get(&q)?;
        if v.len() < 2 {
            return None;
        }
        let m = v.iter().map(|x| x.1).sum::<f64>() / v.len() as f64;
        let ss: f64 = v.iter().map(|x| (x.1 - m).powi(2)).sum();
        Some((ss / (v.len() - 1) as f64).sqrt())
    }

    /// Mean point (x, y) of O2_j or O3_j, when both coordinates were measured.
    pub fn mean_point(&self, corner: Corner, j: usize) -> Option<[f64; 2]> {
        let (qx, qy) = corner.quantities(j);
        Some([self.mean(qx)?, self.mean(qy)?])
    }

    /// Trials that measured something in this group.
    pub fn trials(&self) -> usize {
        let mut t: Vec<u32> = self.values.values().flatten().map(|x| x.0).collect();
        t.sort_unstable();
        t.dedup();
        t.len()
    }
}

/// A tooth corner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Corner {
    /// Proximal corner O2_j.
    O2,
    /// Distal corner O3_j.
    O3,
}

impl Corner {
    /// The x and y quantities of this corner of notch j.
    pub fn quantities(&self, j: usize) -> (Quantity, Quantity) {
        match self {
            Corner::O2 => (Quantity::XO2(j), Quantity::YO2(j)),
            Corner::O3 => (Quantity::XO3(j), Quantity::YO3(j)),
        }
    }

    /// `O2` or `O3`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Corner::O2 => "O2",
            Corner::O3 => "O3",
        }
    }
}

/// Rows the reader kept aside: a quantity it does not know.
#[derive(Debug, Clone, PartialEq)]
pub struct Ignored {
    /// The quantity as written.
    pub quantity: String,
    /// How many rows.
    pub rows: usize,
    /// First line where it appears.
    pub first_line: u64,
}

/// Unknown quantities beyond the [`MAX_IGNORED_LISTED`] listed one by one: counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IgnoredRest {
    /// Distinct unknown quantities not listed.
    pub quantities: usize,
    /// Their rows.
    pub rows: usize,
}

/// A measurement file.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurements {
    /// Where it was read from.
    pub file: String,
    /// Groups, loading by increasing force then unloading by decreasing force.
    pub groups: Vec<Group>,
    /// Unknown quantities, kept and reported (never silently dropped): the first
    /// [`MAX_IGNORED_LISTED`] in the order they appear; the others are counted in
    /// `ignored_rest`.
    pub ignored: Vec<Ignored>,
    /// The unknown quantities beyond those of `ignored`.
    pub ignored_rest: IgnoredRest,
    /// Columns beyond the six of the format, reported and not used.
    pub ignored_columns: Vec<String>,
}

const COLUMNS: [&str; 6] = ["phase", "trial", "force_N", "quantity", "notch", "value"];

/// Most rows a measurement file may have (bench data sets have hundreds to thousands;
/// beyond this a comparison would take minutes and gigabytes).
pub const MAX_ROWS: usize = 200_000;

/// Largest measurement file read \[bytes\] (checked before reading).
pub const MAX_FILE_BYTES: u64 = 32 << 20;

/// Largest magnitude of a reading (deg or mm): a million degrees or a kilometre is no
/// bench reading, and beyond about 10¹⁵⁴ the squares of the metrics would overflow to
/// infinity.
pub const MAX_ABS_READING: f64 = 1e6;

/// Unknown quantities listed one by one in [`Measurements::ignored`] (the others are
/// counted); also the most items a note lists.
pub const MAX_IGNORED_LISTED: usize = 20;

/// The six columns, for messages.
const HEADER: &str = "phase,trial,force_N,quantity,notch,value";

impl Measurements {
    /// Read a measurement CSV file.
    pub fn load(path: &Path) -> Result<Measurements> {
        let text = sidenotch_files::read_text(path, MAX_FILE_BYTES, "a measurement file")?;
        Measurements::parse(&sidenotch_files::shown(path), &text)
    }

    /// Parse measurement CSV text; `file` names it in errors.
    ///
    /// Errors name the file, the line and the column and state the rule broken; they
    /// never repeat the text of a cell or of the header (the file may be anything).
    /// Numbers the reader parsed may appear, in their shortest form.
    pub fn parse(file: &str, text: &str) -> Result<Measurements> {
        let err = |line: u64, column: Option<&str>, message: String| MeasureError::Data {
            file: file.to_string(),
            line,
            column: column.map(str::to_string),
            message,
        };
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .flexible(false)
            .from_reader(text.as_bytes());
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
        let ignored_columns: Vec<String> = headers
            .iter()
            .enumerate()
            .filter(|(i, _)| !col.contains(i))
            .map(|(_, h)| h.to_string())
            .collect();

        let mut groups: Vec<Group> = Vec::new();
        let mut index: BTreeMap<(u8, u64), usize> = BTreeMap::new();
        let mut seen: BTreeMap<(u8, u64, u32, Quantity), u64> = BTreeMap::new();
        // Unknown quantities: the first MAX_IGNORED_LISTED listed, every one counted
        // (a set, so that a file of distinct unknown names stays linear).
        let mut ignored: Vec<Ignored> = Vec::new();
        let mut ignored_at: HashMap<String, usize> = HashMap::new();
        let mut unlisted: std::collections::HashSet<String> = std::collections::HashSet::new();
        let mut rest = IgnoredRest::default();
        let mut ignored_rows = 0usize;
        let mut rows = 0usize;
        for record in rdr.records() {
            let record = record.map_err(|e| {
                let line = e.position().map(|p| p.line()).unwrap_or(0);
                err(line, None, csv_cause(&e, headers.len()))
            })?;
            let line = record.position().map(|p| p.line()).unwrap_or(0);
            if rows + ignored_rows >= MAX_ROWS {
                return Err(err(
                    line,
                    None,
                    format!(
                        "more than {MAX_ROWS} rows: a measurement file may have at most {MAX_ROWS}"
                    ),
                ));
            }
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
                ("theta_deg", None) => Quantity::Theta,
                ("theta_deg", Some(_)) => {
                    return Err(err(line, Some("notch"), "theta_deg is the total angle: leave notch empty (theta_j_deg is per notch)".into()));
                }
                (name, None) if QUANTITIES.contains(&name) => {
                    return Err(err(
                        line,
                        Some("notch"),
                        format!("{name} needs a notch number"),
                    ));
                }
                ("theta_j_deg", Some(j)) => Quantity::ThetaJ(j),
                ("x_O2_mm", Some(j)) => Quantity::XO2(j),
                ("y_O2_mm", Some(j)) => Quantity::YO2(j),
                ("x_O3_mm", Some(j)) => Quantity::XO3(j),
                ("y_O3_mm", Some(j)) => Quantity::YO3(j),
                (other, _) => {
                    ignored_rows += 1;
                    if let Some(&i) = ignored_at.get(other) {
                        ignored[i].rows += 1;
                    } else if ignored.len() < MAX_IGNORED_LISTED {
                        ignored_at.insert(other.to_string(), ignored.len());
                        ignored.push(Ignored {
                            quantity: other.to_string(),
                            rows: 1,
                            first_line: line,
                        });
                    } else {
                        rest.rows += 1;
                        if !unlisted.contains(other) {
                            unlisted.insert(other.to_string());
                            rest.quantities += 1;
                        }
                    }
                    continue;
                }
            };
            let pkey = if phase == Phase::Load { 0u8 } else { 1u8 };
            // −0 and 0 are one tension (they would print alike and group apart).
            let force = force + 0.0;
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
            let distinct = ignored.len() + rest.quantities;
            return Err(err(
                0,
                None,
                match ignored.first() {
                    None => "no measurements: the file has a header but no rows".into(),
                    Some(first) => format!(
                        "no known quantity: its {ignored_rows} row(s) hold {distinct} unknown quantit{} (the first on line {}); the known ones are {}",
                        if distinct == 1 { "y" } else { "ies" },
                        first.first_line,
                        QUANTITIES.join(", ")
                    ),
                },
            ));
        }
        for g in &mut groups {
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
        Ok(Measurements {
            file: file.to_string(),
            groups,
            ignored,
            ignored_rest: rest,
            ignored_columns,
        })
    }

    /// What the reader set aside, one note a line, as a command reports it: each listed
    /// unknown quantity (quoted: at most 80 characters, control characters escaped), the
    /// count of the others, the extra columns (at most [`MAX_IGNORED_LISTED`] named).
    pub fn ignored_notes(&self) -> Vec<String> {
        let file = crate::quote::file_name(&self.file);
        let mut v: Vec<String> = self
            .ignored
            .iter()
            .map(|i| {
                format!(
                    "{file}: ignored {} row(s) of unknown quantity {} (first on line {})",
                    i.rows,
                    quote_input(&i.quantity),
                    i.first_line
                )
            })
            .collect();
        if self.ignored_rest.quantities > 0 {
            v.push(format!(
                "{file}: ignored {} more unknown quantities ({} rows)",
                self.ignored_rest.quantities, self.ignored_rest.rows
            ));
        }
        if !self.ignored_columns.is_empty() {
            let named: Vec<String> = self
                .ignored_columns
                .iter()
                .take(MAX_IGNORED_LISTED)
                .map(|c| quote_input(c))
                .collect();
            let more = self.ignored_columns.len() - named.len();
            v.push(format!(
                "{file}: ignored column(s) {}{}",
                named.join(", "),
                if more > 0 {
                    format!(" and {more} more")
                } else {
                    String::new()
                }
            ));
        }
        v
    }

    /// Highest notch number a quantity refers to.
    pub fn max_notch(&self) -> usize {
        self.groups
            .iter()
            .flat_map(|g| g.values.keys())
            .filter_map(|q| q.notch())
            .max()
            .unwrap_or(0)
    }

    /// Check the data against an instrument of `n` notches.
    pub fn check_notches(&self, n: usize) -> Result<()> {
        let m = self.max_notch();
        if m > n {
            return Err(MeasureError::request(
                self.file.clone(),
                format!("the data refer to notch {m}, the instrument has {n} notches"),
            ));
        }
        Ok(())
    }

    /// The groups of one phase.
    pub fn phase(&self, phase: Phase) -> impl Iterator<Item = &Group> {
        self.groups.iter().filter(move |g| g.phase == phase)
    }

    /// Every trial number that has a reading, in increasing order.
    pub fn trial_numbers(&self) -> Vec<u32> {
        let mut t: Vec<u32> = self
            .groups
            .iter()
            .flat_map(|g| g.values.values().flatten().map(|x| x.0))
            .collect();
        t.sort_unstable();
        t.dedup();
        t
    }

    /// True when the data hold an unloading series.
    pub fn has_unloading(&self) -> bool {
        self.groups.iter().any(|g| g.phase == Phase::Unload)
    }

    /// Write measurements in the format they are read in (rows in group, trial, quantity order).
    pub fn to_csv(&self) -> String {
        let mut out = String::from("phase,trial,force_N,quantity,notch,value\n");
        let mut rows: Vec<(usize, u32, Quantity, f64)> = Vec::new();
        for (gi, g) in self.groups.iter().enumerate() {
            for (q, v) in &g.values {
                for &(t, x) in v {
                    rows.push((gi, t, *q, x));
                }
            }
        }
        rows.sort_by_key(|a| (a.1, a.0, a.2));
        for (gi, t, q, x) in rows {
            let g = &self.groups[gi];
            let (name, j) = q.csv();
            out += &format!(
                "{},{t},{},{name},{},{}\n",
                g.phase.as_str(),
                num(g.force_n),
                j.map(|j| j.to_string()).unwrap_or_default(),
                num(x)
            );
        }
        out
    }
}

/// A number with up to 9 decimals, trailing zeros trimmed (nm, n°, nN resolution);
/// empty for a non-finite value.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return String::new();
    }
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "phase,trial,force_N,quantity,notch,value
load,1,0.5,theta_deg,,38.2
load,2,0.5,theta_deg,,39.0
load,1,0.5,x_O2_mm,1,3.5
load,1,0.5,y_O2_mm,1,10.0
load,1,0.0,theta_deg,,0.3
unload,1,0.4,theta_deg,,50
load,1,0.5,stiffness_guess,,7
load,2,0.5,stiffness_guess,,7
";

    fn parse(text: &str) -> Result<Measurements> {
        Measurements::parse("d.csv", text)
    }

    #[test]
    fn groups_trials_and_keeps_unknown_quantities() {
        let m = parse(GOOD).unwrap();
        assert_eq!(m.groups.len(), 3);
        assert_eq!((m.groups[0].phase, m.groups[0].force_n), (Phase::Load, 0.0));
        let g = &m.groups[1];
        assert_eq!(g.mean(Quantity::Theta), Some(38.6));
        assert!((g.std(Quantity::Theta).unwrap() - 0.565685).abs() < 1e-6);
        assert_eq!(g.mean_point(Corner::O2, 1), Some([3.5, 10.0]));
        assert_eq!(g.trials(), 2);
        assert_eq!(m.groups[2].phase, Phase::Unload);
        assert_eq!(
            m.ignored,
            vec![Ignored {
                quantity: "stiffness_guess".into(),
                rows: 2,
                first_line: 8
            }]
        );
        assert!(m.has_unloading());
        assert_eq!(m.max_notch(), 1);
    }

    #[test]
    fn writes_what_it_reads() {
        let m = parse(GOOD).unwrap();
        let again = parse(&m.to_csv()).unwrap();
        assert_eq!(again.groups, m.groups);
    }

    #[test]
    fn errors_name_line_and_column() {
        let cases = [
            (
                "phase,trial,force_N,quantity,notch,value\nlod,1,0.5,theta_deg,,1\n",
                "line 2, column phase: not a phase: the phase must be load or unload",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,x,0.5,theta_deg,,1\n",
                "line 2, column trial: not a trial number",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,-1,theta_deg,,1\n",
                "line 2, column force_N: -1 N",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,abc\n",
                "line 2, column value: not a number",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,NaN\n",
                "line 2, column value: not a finite number",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,0.5,x_O2_mm,,1\n",
                "line 2, column notch: x_O2_mm needs a notch number",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,0.5,x_O2_mm,0,1\n",
                "numbered from 1",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,2,1\n",
                "leave notch empty",
            ),
            (
                "phase,trial,force_mN,quantity,notch,value\n",
                "line 1, column force_N: missing column `force_N` (forces are in N, column force_N); the header must hold phase,trial,force_N,quantity,notch,value (it has 6 column(s))",
            ),
            (
                "phase,trial,force_N,quantity,value\n",
                "missing column `notch`",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\n",
                "no measurements",
            ),
            ("", "empty file"),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,1\nload,1,0.5,theta_deg,,2\n",
                "line 3, column quantity: duplicate row: theta_deg of trial 1 at load 0.5 N is already on line 2",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,1,9\n",
                "line 2: malformed row: 7 fields, the header has 6",
            ),
            (
                "phase,trial,force_N,quantity,notch,value\nload,1,0.5,angle,,1\n",
                "line 0: no known quantity: its 1 row(s) hold 1 unknown quantity (the first on line 2)",
            ),
        ];
        for (text, needle) in cases {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.starts_with("d.csv: "), "{e}");
            assert!(e.contains(needle), "`{needle}` not in `{e}`");
            assert!(!e.contains('\n'), "{e}");
        }
    }

    /// Messages never repeat a cell or the header: a file of secrets is refused without
    /// a word of it, whatever rule it breaks.
    #[test]
    fn errors_never_echo_the_file() {
        let secret = "s3cr3t-Pa55";
        let h = "phase,trial,force_N,quantity,notch,value";
        let cases = [
            format!("root:{secret}:19000:0:99999:7:::\nbin:*:19000\n"),
            format!("{secret},{h}\n"),
            format!("{h},{secret}\nload,1,0.5,theta_deg,,1\n"),
            format!("{h}\n{secret},1,0.5,theta_deg,,1\n"),
            format!("{h}\nload,{secret},0.5,theta_deg,,1\n"),
            format!("{h}\nload,1,{secret},theta_deg,,1\n"),
            format!("{h}\nload,1,0.5,theta_deg,{secret},1\n"),
            format!("{h}\nload,1,0.5,theta_deg,,{secret}\n"),
            format!("{h}\nload,1,0.5,{secret},,1\n"),
            format!("{h}\nload,1,0.5,theta_deg,,1,{secret}\n"),
            format!("{h}\nload,1,0.5,theta_deg,,\"{secret}\n"),
        ];
        for text in &cases {
            let e = parse(text).unwrap_err().to_string();
            assert!(!e.contains(secret) && !e.contains("s3cr"), "{e}");
            assert!(!e.contains('\n') && e.starts_with("d.csv: line"), "{e}");
        }
        // A file name with a line break stays on one line.
        let e = Measurements::parse("a\nb.csv", "").unwrap_err().to_string();
        assert!(e.starts_with("a\\nb.csv: line 0"), "{e}");
    }

    #[test]
    fn readings_beyond_a_million_are_refused() {
        let h = "phase,trial,force_N,quantity,notch,value";
        let e = parse(&format!("{h}\nload,1,0.5,theta_deg,,1e200\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 2, column value: 1e200: a reading must be within ±1e6"),
            "{e}"
        );
        assert!(parse(&format!("{h}\nload,1,0.5,theta_deg,,-1e6\n")).is_ok());
        // Huge tensions are a number, shortly written.
        let e = parse(&format!("{h}\nload,1,-1e300,theta_deg,,1\n"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("-1e300 N: a wire tension"), "{e}");
    }

    /// 200 000 rows of distinct unknown quantities are read in linear time: the first
    /// MAX_IGNORED_LISTED are listed, the others counted; without a known quantity the
    /// refusal counts them and names none.
    #[test]
    fn many_distinct_unknown_quantities_are_counted_not_listed() {
        let mut text = String::from("phase,trial,force_N,quantity,notch,value\n");
        for i in 0..MAX_ROWS {
            text += &format!("load,1,0.5,q{i},,1\n");
        }
        let e = parse(&text).unwrap_err().to_string();
        assert!(
            e.contains("no known quantity: its 200000 row(s) hold 200000 unknown quantities (the first on line 2)"),
            "{e}"
        );
        assert!(!e.contains("q0") && e.len() < 300, "{e}");
        // One known row among them: accepted, 20 listed, the rest counted.
        let text = text.replacen("q0,,1", "theta_deg,,1", 1);
        let m = parse(&text).unwrap();
        assert_eq!(m.ignored.len(), MAX_IGNORED_LISTED);
        assert_eq!(m.ignored[0].quantity, "q1");
        assert_eq!(m.ignored[0].first_line, 3);
        assert_eq!(
            m.ignored_rest,
            IgnoredRest {
                quantities: MAX_ROWS - 1 - MAX_IGNORED_LISTED,
                rows: MAX_ROWS - 1 - MAX_IGNORED_LISTED
            }
        );
        let notes = m.ignored_notes();
        assert_eq!(notes.len(), MAX_IGNORED_LISTED + 1);
        assert_eq!(
            notes[MAX_IGNORED_LISTED],
            "d.csv: ignored 199979 more unknown quantities (199979 rows)"
        );
        // Repeated unknown names are counted once each, listed or not.
        let mut text =
            String::from("phase,trial,force_N,quantity,notch,value\nload,1,0,theta_deg,,1\n");
        for i in 0..100 {
            text += &format!("load,1,0.5,q{},,1\n", i % 30);
        }
        let m = parse(&text).unwrap();
        assert_eq!(m.ignored.len(), MAX_IGNORED_LISTED);
        assert_eq!(m.ignored[0].rows, 4);
        assert_eq!(
            m.ignored_rest,
            IgnoredRest {
                quantities: 10,
                rows: 30
            }
        );
    }

    #[test]
    fn notes_quote_what_was_ignored_safely() {
        let long = "x".repeat(300);
        let text = format!(
            "phase,trial,force_N,quantity,notch,value,{long}\nload,1,0,theta_deg,,1,a\nload,1,0,\"bad\nname\",,1,b\n"
        );
        let m = parse(&text).unwrap();
        let notes = m.ignored_notes();
        assert_eq!(notes.len(), 2, "{notes:?}");
        assert!(
            notes[0].contains("unknown quantity `bad\\nname` (first on line 3)"),
            "{}",
            notes[0]
        );
        assert!(notes[1].chars().count() < 140, "{}", notes[1]);
        assert!(notes.iter().all(|n| !n.contains('\n')));
    }

    #[test]
    fn minus_zero_is_the_same_tension_as_zero() {
        // Found by the fuzzer: `-0` and `0` made two groups that printed alike, so the
        // written file did not read back.
        let m = parse(
            "phase,trial,force_N,quantity,notch,value\nload,1,0,theta_deg,,1\nload,1,-0,theta_deg,,2\n",
        );
        let e = m.unwrap_err().to_string();
        assert!(e.contains("duplicate row"), "{e}");
        let m = parse("phase,trial,force_N,quantity,notch,value\nload,1,-0,theta_deg,,1\nload,1,0.5,theta_deg,,2\n").unwrap();
        assert_eq!(m.groups.len(), 2);
        assert!(m.groups[0].force_n.is_sign_positive());
        let again = m.to_csv();
        assert!(parse(&again).is_ok());
    }

    #[test]
    fn notches_beyond_the_instrument_are_refused() {
        let m = parse("phase,trial,force_N,quantity,notch,value\nload,1,0.5,x_O3_mm,7,1\nload,1,0.5,y_O3_mm,7,1\n").unwrap();
        assert!(
            m.check_notches(6)
                .unwrap_err()
                .to_string()
                .contains("notch 7, the instrument has 6")
        );
        assert!(m.check_notches(7).is_ok());
    }
}
