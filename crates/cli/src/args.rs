//! Arguments shared by the commands: configs, force series, units.

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_measure::Measurements;
use sidenotch_model::{Instrument, samples};

use crate::error::input;

/// `--config` and `--data` of the commands that compare with measurements.
#[derive(clap::Args, Debug)]
pub struct ConfigData {
    /// Instrument config (TOML). Default: the paper's sample 1.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Measurements (CSV: phase,trial,force_N,quantity,notch,value).
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
}

impl ConfigData {
    /// Load the config and the data, checked against each other.
    pub fn load(&self) -> Result<(Instrument, Measurements)> {
        let inst = load_instrument(self.config.as_deref())?;
        let m = Measurements::load(&self.data)?;
        m.check_notches(inst.notches().len())?;
        Ok((inst, m))
    }
}

/// The instrument of `--config`, or the embedded sample 1 when none is given.
pub fn load_instrument(config: Option<&Path>) -> Result<Instrument> {
    match config {
        Some(path) => Ok(Instrument::load(path)?),
        None => Ok(samples::instrument("sample-1").expect("embedded sample")),
    }
}

/// A number with an optional unit suffix among `units` (`("N", 1.0)`, `("mN", 1e-3)`, …),
/// e.g. `2`, `2N`, `500mN`.
pub fn parse_quantity(text: &str, units: &[(&str, f64)], what: &str) -> Result<f64> {
    let t = text.trim();
    let (num, factor) = units
        .iter()
        .filter(|(u, _)| !u.is_empty() && t.ends_with(u))
        .max_by_key(|(u, _)| u.len())
        .map(|(u, f)| (&t[..t.len() - u.len()], *f))
        .unwrap_or((t, 1.0));
    let v: f64 = num.trim().parse().map_err(|_| {
        let known: Vec<&str> = units.iter().map(|u| u.0).collect();
        input(format!(
            "{what}: `{text}` is not a number (units: {})",
            known.join(", ")
        ))
    })?;
    if !v.is_finite() {
        return Err(input(format!("{what}: `{text}` is not a finite number")));
    }
    Ok(v * factor)
}

const FORCE_UNITS: &[(&str, f64)] = &[("N", 1.0), ("mN", 1e-3)];

/// Length units accepted by every length option.
pub const LENGTH_UNITS: &[(&str, f64)] = &[("mm", 1.0), ("cm", 10.0), ("um", 1e-3), ("µm", 1e-3)];

/// A length \[mm\]: `2.3`, `2.3mm`, `1.2cm`, `15um`.
pub fn parse_length(text: &str, what: &str) -> Result<f64> {
    parse_quantity(text, LENGTH_UNITS, what)
}

/// A temperature \[°C\]: `37`, `37C`, `37°C`, `310.15K`.
pub fn parse_temperature(text: &str) -> Result<f64> {
    let t = text.trim();
    if let Some(k) = t.strip_suffix('K') {
        let k = parse_quantity(k, &[], "--temperature")?;
        return Ok(k - 273.15);
    }
    let c = t
        .strip_suffix("°C")
        .or_else(|| t.strip_suffix("degC"))
        .or_else(|| t.strip_suffix('C'))
        .unwrap_or(t);
    parse_quantity(c, &[], "--temperature")
}

/// Most forces one series may have.
const MAX_FORCES: usize = 1_000_000;

/// `A:B:STEP` (B included; a last shorter step if STEP does not divide B − A) or a
/// comma-separated list, in N (`N`/`mN` suffixes accepted).
pub fn parse_forces(text: &str) -> Result<Vec<f64>> {
    parse_series(text, FORCE_UNITS, "--forces", "N")
}

/// `--stroke A:B:STEP` or a list, in mm (`mm`, `um`, `cm` suffixes accepted).
pub fn parse_strokes(text: &str) -> Result<Vec<f64>> {
    parse_series(text, LENGTH_UNITS, "--stroke", "mm")
}

/// A series `A:B:STEP` (B included) or a list of non-negative values in `units`.
fn parse_series(text: &str, units: &[(&str, f64)], what: &str, unit: &str) -> Result<Vec<f64>> {
    let values = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(input(format!(
                "{what}: `{text}` must be A:B:STEP (e.g. 0:2:0.05) or a list 0,0.5,1"
            )));
        }
        let a = parse_quantity(parts[0], units, what)?;
        let b = parse_quantity(parts[1], units, what)?;
        let step = parse_quantity(parts[2], units, what)?;
        if a < 0.0 {
            return Err(input(format!("{what}: A = {a} {unit} must be ≥ 0")));
        }
        if b < a {
            return Err(input(format!(
                "{what}: B = {b} {unit} must be ≥ A = {a} {unit}"
            )));
        }
        if step <= 0.0 {
            return Err(input(format!("{what}: STEP = {step} {unit} must be > 0")));
        }
        let n = ((b - a) / step * (1.0 + 1e-12)).floor();
        if n > MAX_FORCES as f64 {
            return Err(input(format!("{what}: {n} values; at most {MAX_FORCES}")));
        }
        let n = n as usize;
        let mut v: Vec<f64> = (0..=n).map(|k| a + k as f64 * step).collect();
        // B itself is included exactly.
        if let Some(last) = v.last_mut() {
            if (b - *last).abs() <= 1e-9 * step {
                *last = b;
            } else {
                v.push(b);
            }
        }
        v
    } else {
        let v = text
            .split(',')
            .map(|p| parse_quantity(p, units, what))
            .collect::<Result<Vec<f64>>>()?;
        if v.iter().any(|f| *f < 0.0) {
            return Err(input(format!("{what}: `{text}`: values must be ≥ 0")));
        }
        v
    };
    if values.is_empty() {
        return Err(input(format!("{what}: `{text}` gives no value")));
    }
    Ok(values)
}

/// The output folder: the given one, or `out/<command>-<name>/`.
pub fn output_dir(out: Option<&Path>, command: &str, name: &str) -> PathBuf {
    match out {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from("out").join(format!("{command}-{}", sanitize(name))),
    }
}

/// A name safe as a file name: letters, digits, `-`, `_`, `.`; anything else becomes `_`.
pub fn sanitize(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Create a folder for outputs, with a message naming it on failure.
pub fn create_dir(dir: &Path) -> Result<()> {
    crate::files::create_dir(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_ranges_include_the_end() {
        assert_eq!(
            parse_forces("0:2:0.5").unwrap(),
            vec![0.0, 0.5, 1.0, 1.5, 2.0]
        );
        assert_eq!(parse_forces("0:1:0.3").unwrap().last(), Some(&1.0));
        assert_eq!(parse_forces("0:1:0.3").unwrap().len(), 5);
        let v = parse_forces("0:2:0.05").unwrap();
        assert_eq!(v.len(), 41);
        assert_eq!(v[40], 2.0);
        assert_eq!(
            parse_forces("0N:500mN:250mN").unwrap(),
            vec![0.0, 0.25, 0.5]
        );
        assert_eq!(parse_forces("0.1, 0.4,1").unwrap(), vec![0.1, 0.4, 1.0]);
        assert_eq!(parse_forces("1:1:0.1").unwrap(), vec![1.0]);
    }

    #[test]
    fn temperatures_take_celsius_and_kelvin() {
        assert_eq!(parse_temperature("37C").unwrap(), 37.0);
        assert_eq!(parse_temperature("37°C").unwrap(), 37.0);
        assert_eq!(parse_temperature("20").unwrap(), 20.0);
        assert!((parse_temperature("310.15K").unwrap() - 37.0).abs() < 1e-12);
        let e = parse_temperature("warm").unwrap_err().to_string();
        assert!(
            e.starts_with("--temperature: `warm` is not a number"),
            "{e}"
        );
    }

    #[test]
    fn stroke_ranges_take_length_units() {
        assert_eq!(parse_strokes("0:1mm:0.5").unwrap(), vec![0.0, 0.5, 1.0]);
        assert_eq!(parse_strokes("500um,1.5").unwrap(), vec![0.5, 1.5]);
        let e = parse_strokes("0:1:-1").unwrap_err().to_string();
        assert!(e.starts_with("--stroke: STEP = -1 mm"), "{e}");
    }

    #[test]
    fn bad_force_ranges_say_why() {
        for (text, needle) in [
            ("0:2", "A:B:STEP"),
            ("0:2:0", "STEP"),
            ("0:2:-1", "STEP"),
            ("2:1:0.1", "B = 1"),
            ("-1:1:0.1", "A = -1"),
            ("0:x:1", "not a number"),
            ("0:nan:1", "finite"),
            ("0:1e9:1e-6", "at most"),
            ("1,-2", "≥ 0"),
        ] {
            let e = parse_forces(text).unwrap_err().to_string();
            assert!(
                e.contains(needle) && e.starts_with("--forces"),
                "{text}: {e}"
            );
        }
    }
}
