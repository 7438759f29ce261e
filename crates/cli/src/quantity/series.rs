//! Series of the command line: `A:B:STEP` (B included) or a list `v1,v2,…`, of wire
//! tensions ([`ForceSeries`]), wire strokes ([`StrokeSeries`]) and parameter values of a
//! sweep ([`ValueSeries`], [`Vary`]).

use std::str::FromStr;

use super::{FORCE, LENGTH, PLAIN, QuantityError, Units, number};

/// Most values one tension or stroke series may have.
pub const MAX_SERIES_VALUES: usize = 1_000_000;

/// A sweep axis has fewer values than this.
pub const MAX_SWEEP_VALUES: usize = 100_000;

fn refuse<T>(message: String) -> Result<T, QuantityError> {
    Err(QuantityError(message))
}

/// A series `A:B:STEP` (B included; a last shorter step if STEP does not divide B − A) or
/// a list of non-negative values in `units`; `unit` names the internal unit in messages.
fn non_negative_series(text: &str, units: &Units, unit: &str) -> Result<Vec<f64>, QuantityError> {
    let values = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return refuse(format!(
                "`{text}` must be A:B:STEP (e.g. 0:2:0.05) or a list 0,0.5,1"
            ));
        }
        let a = number(parts[0], units)?;
        let b = number(parts[1], units)?;
        let step = number(parts[2], units)?;
        if a < 0.0 {
            return refuse(format!("A = {a} {unit} must be ≥ 0"));
        }
        if b < a {
            return refuse(format!("B = {b} {unit} must be ≥ A = {a} {unit}"));
        }
        if step <= 0.0 {
            return refuse(format!("STEP = {step} {unit} must be > 0"));
        }
        let n = ((b - a) / step * (1.0 + 1e-12)).floor();
        if n > MAX_SERIES_VALUES as f64 {
            return refuse(format!("{n} values; at most {MAX_SERIES_VALUES}"));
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
            .map(|p| number(p, units))
            .collect::<Result<Vec<f64>, QuantityError>>()?;
        if v.iter().any(|f| *f < 0.0) {
            return refuse(format!("`{text}`: values must be ≥ 0"));
        }
        v
    };
    if values.is_empty() {
        return refuse(format!("`{text}` gives no value"));
    }
    Ok(values)
}

/// Wire tensions \[N\]: `A:B:STEP` (B included) or a list `0,0.5,1`, non-negative, at
/// most [`MAX_SERIES_VALUES`]; `N` and `mN` accepted on every number (`0N:500mN:250mN`).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceSeries(Vec<f64>);

impl ForceSeries {
    /// The tensions \[N\], in the order given.
    pub fn newtons(&self) -> &[f64] {
        &self.0
    }
}

impl FromStr for ForceSeries {
    type Err = QuantityError;
    fn from_str(text: &str) -> Result<ForceSeries, QuantityError> {
        non_negative_series(text, &FORCE, "N").map(ForceSeries)
    }
}

/// Wire strokes \[mm\]: `A:B:STEP` or a list, non-negative, at most
/// [`MAX_SERIES_VALUES`]; `mm`, `cm`, `um` and `µm` accepted on every number.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokeSeries(Vec<f64>);

impl StrokeSeries {
    /// The strokes \[mm\], in the order given.
    pub fn mm(&self) -> &[f64] {
        &self.0
    }
}

impl FromStr for StrokeSeries {
    type Err = QuantityError;
    fn from_str(text: &str) -> Result<StrokeSeries, QuantityError> {
        non_negative_series(text, &LENGTH, "mm").map(StrokeSeries)
    }
}

/// Values of a swept parameter, in the parameter's own unit: `A:B:STEP` (B included,
/// negative values allowed, fewer than [`MAX_SWEEP_VALUES`]) or a list `v1,v2`.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueSeries(Vec<f64>);

impl ValueSeries {
    /// The values, in the order given.
    pub fn values(&self) -> &[f64] {
        &self.0
    }
}

impl FromStr for ValueSeries {
    type Err = QuantityError;
    fn from_str(text: &str) -> Result<ValueSeries, QuantityError> {
        let t = text.trim();
        let values = if t.contains(':') {
            let p: Vec<&str> = t.split(':').collect();
            if p.len() != 3 {
                return refuse(format!(
                    "`{text}` must be A:B:STEP (e.g. -0.2:0.2:0.02) or a list 1,2,3"
                ));
            }
            let a = number(p[0], &PLAIN)?;
            let b = number(p[1], &PLAIN)?;
            let step = number(p[2], &PLAIN)?;
            if step.is_nan() || step <= 0.0 {
                return refuse(format!("STEP = {step} must be > 0"));
            }
            if b < a {
                return refuse(format!("B = {b} must be ≥ A = {a}"));
            }
            let count = ((b - a) / step * (1.0 + 1e-12)).floor() as usize;
            if count >= MAX_SWEEP_VALUES {
                return refuse(format!(
                    "`{text}` gives {count} values, at most {MAX_SWEEP_VALUES}"
                ));
            }
            let mut v: Vec<f64> = (0..=count).map(|k| a + step * k as f64).collect();
            // Rounding: the end point exactly, and a last shorter step to reach it.
            if let Some(last) = v.last_mut()
                && (b - *last).abs() <= 1e-9 * step
            {
                *last = b;
            }
            if v.last().is_some_and(|&l| l < b) {
                v.push(b);
            }
            v
        } else {
            t.split(',')
                .map(|s| number(s, &PLAIN))
                .collect::<Result<Vec<f64>, QuantityError>>()?
        };
        if values.is_empty() {
            return refuse(format!("`{text}` gives no value"));
        }
        Ok(ValueSeries(values))
    }
}

/// One axis of a sweep, `NAME=A:B:STEP` or `NAME=v1,v2,…`: the parameter's name (checked
/// against the instrument later) and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The parameter's name, trimmed (`notch.depth_gradient`).
    pub name: String,
    /// Its values.
    pub values: ValueSeries,
}

impl FromStr for Vary {
    type Err = QuantityError;
    fn from_str(text: &str) -> Result<Vary, QuantityError> {
        let (name, range) = text.split_once('=').ok_or_else(|| {
            QuantityError(format!(
                "`{text}`: write NAME=A:B:STEP, e.g. notch.depth_gradient=-0.2:0.2:0.02"
            ))
        })?;
        let name = name.trim().to_string();
        let values = range
            .parse()
            .map_err(|e: QuantityError| QuantityError(format!("{name}: {e}")))?;
        Ok(Vary { name, values })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn forces(text: &str) -> Vec<f64> {
        text.parse::<ForceSeries>().unwrap().newtons().to_vec()
    }

    #[test]
    fn force_ranges_include_the_end() {
        assert_eq!(forces("0:2:0.5"), vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        assert_eq!(forces("0:1:0.3").last(), Some(&1.0));
        assert_eq!(forces("0:1:0.3").len(), 5);
        let v = forces("0:2:0.05");
        assert_eq!(v.len(), 41);
        assert_eq!(v[40], 2.0);
        assert_eq!(forces("0N:500mN:250mN"), vec![0.0, 0.25, 0.5]);
        assert_eq!(forces("0.1, 0.4,1"), vec![0.1, 0.4, 1.0]);
        assert_eq!(forces("1:1:0.1"), vec![1.0]);
        assert_eq!(forces("2"), vec![2.0]);
        assert_eq!(forces("1,0.5"), vec![1.0, 0.5]);
    }

    #[test]
    fn bad_force_ranges_say_why() {
        for (text, message) in [
            (
                "0:2",
                "`0:2` must be A:B:STEP (e.g. 0:2:0.05) or a list 0,0.5,1",
            ),
            ("0:2:0", "STEP = 0 N must be > 0"),
            ("0:2:-1", "STEP = -1 N must be > 0"),
            ("2:1:0.1", "B = 1 N must be ≥ A = 2 N"),
            ("-1:1:0.1", "A = -1 N must be ≥ 0"),
            ("0:x:1", "`x` is not a number (units: N, mN)"),
            ("0:nan:1", "`nan` is not a finite number"),
            ("0:1e9:1e-6", " values; at most 1000000"),
            ("1,-2", "`1,-2`: values must be ≥ 0"),
            ("two", "`two` is not a number (units: N, mN)"),
            ("", "`` is not a number (units: N, mN)"),
        ] {
            // Each message whole (the count of a too long range only by its end).
            let e = text.parse::<ForceSeries>().unwrap_err().to_string();
            assert!(
                e == message || message.starts_with(' ') && e.ends_with(message),
                "{text}: {e}"
            );
        }
    }

    #[test]
    fn stroke_ranges_take_length_units() {
        let s = |t: &str| t.parse::<StrokeSeries>().unwrap().mm().to_vec();
        assert_eq!(s("0:1mm:0.5"), vec![0.0, 0.5, 1.0]);
        assert_eq!(s("500um,1.5"), vec![0.5, 1.5]);
        assert_eq!(s("0:0.1cm:500µm"), vec![0.0, 0.5, 1.0]);
        let e = "0:1:-1".parse::<StrokeSeries>().unwrap_err().to_string();
        assert_eq!(e, "STEP = -1 mm must be > 0");
        let e = "beyond full closure".parse::<StrokeSeries>().unwrap_err();
        assert!(e.to_string().contains("(units: mm, cm, um, µm)"), "{e}");
    }

    #[test]
    fn sweep_ranges_allow_negative_values_and_include_the_end() {
        let v = |t: &str| t.parse::<ValueSeries>().unwrap().values().to_vec();
        let r = v("-0.2:0.2:0.1");
        assert_eq!(r.len(), 5);
        assert!((r[0] + 0.2).abs() < 1e-15 && r[4] == 0.2 && r[2].abs() < 1e-12);
        assert_eq!(v("0:1:0.3").last(), Some(&1.0));
        assert_eq!(v("0:1:0.3").len(), 5);
        assert_eq!(v("1, 2.5"), vec![1.0, 2.5]);
        assert_eq!(v("-1,-2"), vec![-1.0, -2.0]);
        for (bad, message) in [
            ("1:0:0.1", "B = 0 must be ≥ A = 1"),
            ("0:1:0", "STEP = 0 must be > 0"),
            (
                "0:1",
                "`0:1` must be A:B:STEP (e.g. -0.2:0.2:0.02) or a list 1,2,3",
            ),
            ("a", "`a` is not a number"),
            ("0:1:1e-6", " values, at most 100000"),
            ("0mm:1:0.1", "`0mm` is not a number"),
        ] {
            let e = bad.parse::<ValueSeries>().unwrap_err().to_string();
            assert!(
                e == message || message.starts_with(' ') && e.ends_with(message),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn an_axis_is_a_name_and_its_values() {
        let a: Vary = " notch.depth_gradient =-0.2:0.2:0.2".parse().unwrap();
        assert_eq!(a.name, "notch.depth_gradient");
        assert_eq!(a.values.values(), &[-0.2, 0.0, 0.2]);
        let e = "notch.depth_gradient"
            .parse::<Vary>()
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "`notch.depth_gradient`: write NAME=A:B:STEP, e.g. notch.depth_gradient=-0.2:0.2:0.02"
        );
        let e = "friction.mu=0:1:0".parse::<Vary>().unwrap_err().to_string();
        assert_eq!(e, "friction.mu: STEP = 0 must be > 0");
    }
}
