//! Reader of measured stress–strain curves.
//!
//! Format: a header, then one row per point. Columns (any order):
//! - `strain` (a fraction: 0.05 = 5 %) or `strain_pct` (percent);
//! - `stress_mpa`;
//! - optional `branch`: `load` or `unload`.
//!
//! Without a `branch` column, the rows up to the largest strain are the loading branch
//! and the rows after it, with decreasing strain, are the unloading branch (the order of a
//! tensile test that is reversed). The loading branch starts at (0, 0); a missing origin is
//! added. Errors name the file, the line and the column.

use std::path::Path;

use crate::error::{ModelError, Result};
use sidenotch_files::short_number;

/// A curve as read: both branches ordered by increasing strain.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveData {
    /// Loading branch, starting at (0, 0), strictly increasing strain.
    pub loading: Vec<(f64, f64)>,
    /// Unloading branch (ascending strain), when the file has one.
    pub unloading: Option<Vec<(f64, f64)>>,
}

#[derive(Clone, Copy, PartialEq)]
enum Branch {
    Load,
    Unload,
}

/// Most points a stress–strain curve may have (both branches).
pub const MAX_CURVE_POINTS: usize = 100_000;

/// Largest curve file read \[bytes\] (checked before reading).
pub const MAX_CURVE_BYTES: u64 = 8 << 20;

/// Read and validate a stress–strain CSV file.
pub fn read_curve_csv(path: &Path) -> Result<CurveData> {
    let text = sidenotch_files::read_text(path, MAX_CURVE_BYTES, "a curve file")?;
    parse_curve_csv(&sidenotch_files::shown(path), &text)
}

/// Parse a stress–strain CSV given as text; `file` names it in errors.
pub fn parse_curve_csv(file: &str, text: &str) -> Result<CurveData> {
    let err = |line: u64, column: Option<&str>, message: String| ModelError::Curve {
        file: file.to_string(),
        line,
        column: column.map(str::to_string),
        message,
    };
    let mut reader = csv_reader(text);
    let headers = reader
        .headers()
        .map_err(|e| {
            err(
                1,
                None,
                format!("cannot read the header: {}", csv_cause(&e, 0)),
            )
        })?
        .clone();
    let find = |name: &str| headers.iter().position(|h| h == name);
    let (strain_col, strain_factor, strain_name) = match (find("strain"), find("strain_pct")) {
        (Some(c), None) => (c, 1.0, "strain"),
        (None, Some(c)) => (c, 0.01, "strain_pct"),
        (Some(_), Some(_)) => {
            return Err(err(
                1,
                None,
                "give either `strain` or `strain_pct`, not both".into(),
            ));
        }
        (None, None) => {
            return Err(err(
                1,
                None,
                format!(
                    "missing column `strain` (or `strain_pct`); the header must hold strain (or strain_pct), stress_mpa and optionally branch (it has {} column(s))",
                    headers.len()
                ),
            ));
        }
    };
    let stress_col = find("stress_mpa").ok_or_else(|| {
        err(
            1,
            None,
            format!(
                "missing column `stress_mpa`; the header must hold strain (or strain_pct), stress_mpa and optionally branch (it has {} column(s))",
                headers.len()
            ),
        )
    })?;
    let branch_col = find("branch");
    for i in 0..headers.len() {
        if i != strain_col && i != stress_col && Some(i) != branch_col {
            return Err(err(
                1,
                Some(&format!("#{}", i + 1)),
                "unknown column: the columns are strain or strain_pct, stress_mpa and branch"
                    .into(),
            ));
        }
    }

    let mut rows: Vec<(u64, f64, f64, Option<Branch>)> = Vec::new();
    for record in reader.records() {
        if rows.len() >= MAX_CURVE_POINTS {
            return Err(err(
                rows.len() as u64 + 2,
                None,
                format!(
                    "more than {MAX_CURVE_POINTS} points: a curve may have at most {MAX_CURVE_POINTS}"
                ),
            ));
        }
        let record = record.map_err(|e| {
            let line = e.position().map(|p| p.line()).unwrap_or(0);
            err(line, None, csv_cause(&e, headers.len()))
        })?;
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        let number = |col: usize, name: &str| -> Result<f64> {
            let cell = record.get(col).unwrap_or("");
            let v: f64 = cell
                .parse()
                .map_err(|_| err(line, Some(name), "not a number".into()))?;
            if !v.is_finite() {
                return Err(err(
                    line,
                    Some(name),
                    "not a finite number (NaN and infinities are refused)".into(),
                ));
            }
            Ok(v)
        };
        let strain = number(strain_col, strain_name)? * strain_factor;
        let stress = number(stress_col, "stress_mpa")?;
        if strain < 0.0 {
            return Err(err(
                line,
                Some(strain_name),
                format!(
                    "negative strain {}: strain must be ≥ 0",
                    short_number(strain)
                ),
            ));
        }
        if strain > 1.0 {
            return Err(err(
                line,
                Some(strain_name),
                format!(
                    "strain {} is above 1: `strain` is a fraction (0.05 = 5 %); use `strain_pct` for percent",
                    short_number(strain)
                ),
            ));
        }
        if stress < 0.0 {
            return Err(err(
                line,
                Some("stress_mpa"),
                format!(
                    "negative stress {} MPa: stress must be ≥ 0",
                    short_number(stress)
                ),
            ));
        }
        let branch = match branch_col {
            None => None,
            Some(c) => match record.get(c).unwrap_or("") {
                "load" | "loading" => Some(Branch::Load),
                "unload" | "unloading" => Some(Branch::Unload),
                _ => {
                    return Err(err(
                        line,
                        Some("branch"),
                        "not a branch: the branch must be load or unload".into(),
                    ));
                }
            },
        };
        rows.push((line, strain, stress, branch));
    }

    // Split into branches.
    let (mut load, mut unload): (Vec<_>, Vec<_>) = if branch_col.is_some() {
        rows.iter().partition(|r| r.3 == Some(Branch::Load))
    } else {
        let peak = rows
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.1.total_cmp(&b.1.1))
            .map(|(i, _)| i)
            .unwrap_or(0);
        let (l, u) = rows.split_at((peak + 1).min(rows.len()));
        (l.iter().collect(), u.iter().collect())
    };
    if load.len() < 3 {
        return Err(err(
            0,
            None,
            format!(
                "the loading branch has {} points; at least 3 are needed",
                load.len()
            ),
        ));
    }
    check_monotone(&load, true, strain_name, &err)?;
    let first = load[0];
    if first.1 == 0.0 && first.2 != 0.0 {
        return Err(err(
            first.0,
            Some("stress_mpa"),
            format!(
                "stress at zero strain must be 0, got {} MPa",
                short_number(first.2)
            ),
        ));
    }
    let mut loading: Vec<(f64, f64)> = Vec::with_capacity(load.len() + 1);
    if first.1 > 0.0 {
        loading.push((0.0, 0.0));
    }
    loading.extend(load.drain(..).map(|r| (r.1, r.2)));

    let unloading = if unload.is_empty() {
        None
    } else {
        if unload.len() < 2 {
            return Err(err(
                unload[0].0,
                None,
                "the unloading branch needs at least 2 points".into(),
            ));
        }
        // Either order in the file; ascending inside the model.
        let ascending = unload[1].1 > unload[0].1;
        check_monotone(&unload, ascending, strain_name, &err)?;
        let mut pts: Vec<(f64, f64)> = unload.drain(..).map(|r| (r.1, r.2)).collect();
        if !ascending {
            pts.reverse();
        }
        Some(pts)
    };
    Ok(CurveData { loading, unloading })
}

/// The reader of the workspace's CSV files (curves, measurements): fields trimmed, `#`
/// comment lines skipped, every row as long as the header.
pub fn csv_reader(text: &str) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(false)
        .from_reader(text.as_bytes())
}

/// The cause of a CSV error in words, without the content of the file (the `csv`
/// crate's own messages are kept to their kind, position and counts). Every CSV reader
/// of the workspace words its errors with this.
pub fn csv_cause(e: &csv::Error, header_fields: usize) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { len, .. } => {
            format!("malformed row: {len} fields, the header has {header_fields}")
        }
        csv::ErrorKind::Utf8 { .. } => "not UTF-8 text".to_string(),
        csv::ErrorKind::Io(_) => "cannot be read".to_string(),
        _ => "malformed CSV".to_string(),
    }
}

fn check_monotone(
    rows: &[&(u64, f64, f64, Option<Branch>)],
    ascending: bool,
    strain_name: &str,
    err: &dyn Fn(u64, Option<&str>, String) -> ModelError,
) -> Result<()> {
    for w in rows.windows(2) {
        let ok = if ascending {
            w[1].1 > w[0].1
        } else {
            w[1].1 < w[0].1
        };
        if !ok {
            let branch = if ascending { "loading" } else { "unloading" };
            let dir = if ascending { "increase" } else { "decrease" };
            return Err(err(
                w[1].0,
                Some(strain_name),
                format!(
                    "strain {} after {}: strain must strictly {dir} along the {branch} branch",
                    short_number(w[1].1),
                    short_number(w[0].1)
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<CurveData> {
        parse_curve_csv("c.csv", text)
    }

    #[test]
    fn reads_both_branches_in_test_order() {
        let c = parse(
            "strain,stress_mpa\n0,0\n0.01,400\n0.05,450\n0.08,700\n0.05,250\n0.01,150\n0.0,0\n",
        )
        .unwrap();
        assert_eq!(c.loading.len(), 4);
        let u = c.unloading.unwrap();
        assert_eq!(u.first(), Some(&(0.0, 0.0)));
        assert_eq!(u.last(), Some(&(0.05, 250.0)));
    }

    #[test]
    fn reads_branch_column_and_percent() {
        let c = parse("strain_pct,stress_mpa,branch\n1,400,load\n5,450,load\n8,700,load\n5,250,unload\n1,150,unload\n")
            .unwrap();
        assert_eq!(c.loading[0], (0.0, 0.0));
        assert_eq!(c.loading[1], (0.01, 400.0));
        assert_eq!(c.unloading.unwrap().len(), 2);
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = parse("strain,stress_mpa\n0,0\n0.01,abc\n0.02,3\n")
            .unwrap_err()
            .to_string();
        assert_eq!(e, "c.csv: line 3, column stress_mpa: not a number");
        let e = parse("strain,stress_mpa\n0,0\n0.01,-5\n0.02,3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3") && e.contains("negative stress"), "{e}");
        let e = parse("strain,stress_mpa\n0,0\n0.02,400\n0.02,450\n0.03,460\n0.04,470\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 4") && e.contains("strictly increase"),
            "{e}"
        );
        let e = parse("strain,stress_mpa\n0,0\n0.01,nan\n0.02,3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a finite number"), "{e}");
        let e = parse("strain,stress_mpa\n0,0\n0.01,400\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least 3"), "{e}");
        let e = parse("eps,stress_mpa\n0,0\n").unwrap_err().to_string();
        assert!(e.contains("missing column `strain`"), "{e}");
        let e = parse("strain,stress_mpa\n0,0\n5,400\n8,450\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("strain_pct"), "{e}");
        let e = parse("strain,stress_mpa\n0,10\n0.01,400\n0.02,450\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("zero strain"), "{e}");
        let e = parse("").unwrap_err().to_string();
        assert!(e.contains("c.csv"), "{e}");
    }

    /// Pointing `curve_csv` at /etc/shadow printed its first line: no message repeats a
    /// header or a cell, whatever rule the file breaks.
    #[test]
    fn errors_never_echo_the_file() {
        let secret = "s3cr3t-Pa55";
        let cases = [
            format!("root:{secret}:19000:0:99999:7:::\ndaemon:*:19000\n"),
            format!("strain,{secret}\n0,0\n"),
            format!("strain,stress_mpa,{secret}\n0,0,1\n"),
            format!("strain,stress_mpa\n0,0\n0.01,{secret}\n"),
            format!("strain,stress_mpa\n{secret},0\n"),
            format!("strain,stress_mpa,branch\n0,0,{secret}\n"),
            format!("strain,stress_mpa\n0,0,{secret}\n"),
            format!("strain,stress_mpa\n0,\"{secret}\n"),
        ];
        for text in &cases {
            let e = parse(text).unwrap_err().to_string();
            assert!(!e.contains("s3cr"), "{e}");
            assert!(!e.contains('\n') && e.starts_with("c.csv: line"), "{e}");
        }
        let e = parse("strain,stress_mpa,x\n0,0,1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1, column #3: unknown column"), "{e}");
        let e = parse("strain,stress_mpa\n0,0\n0.01,-1e300\n0.02,3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("negative stress -1e300 MPa"), "{e}");
    }
}
