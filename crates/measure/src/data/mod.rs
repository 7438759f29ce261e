//! Measurements (docs/formats.md §2): one CSV row per measured quantity,
//! `phase,trial,force_N,quantity,notch,value`, grouped by (phase, force) with every trial.

use std::collections::BTreeMap;
use std::path::Path;

use sidenotch_model::Phase;

use crate::error::{MeasureError, Result};
use crate::quote::quote_input;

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

mod decimal;
mod parse;

pub use decimal::{num, push_num};

#[cfg(test)]
mod tests;
