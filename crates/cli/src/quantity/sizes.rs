//! Sizes and counts of the command line: a tube's diameters ([`TubeSize`]) and a range of
//! notch counts ([`CountRange`]).

use std::str::FromStr;

use super::{LENGTH, QuantityError, Units, number};

/// A tube's outer × inner diameter \[mm\]: `2.3x2.0mm`, `2.3X2.0`, `2.3×2.0`, `0.23x0.2cm`,
/// one optional length unit at the end for both (the rule OD > ID is the tube's, checked
/// where the tube is built).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TubeSize {
    od_mm: f64,
    id_mm: f64,
}

impl TubeSize {
    /// Outer diameter \[mm\].
    pub fn od_mm(self) -> f64 {
        self.od_mm
    }

    /// Inner diameter \[mm\].
    pub fn id_mm(self) -> f64 {
        self.id_mm
    }
}

impl FromStr for TubeSize {
    type Err = QuantityError;
    fn from_str(text: &str) -> Result<TubeSize, QuantityError> {
        let t = text.trim();
        let (unit, factor) = LENGTH
            .suffixes
            .iter()
            .find(|(u, _)| t.ends_with(u))
            .map(|(u, f)| (*u, *f))
            .unwrap_or(("", 1.0));
        let body = &t[..t.len() - unit.len()];
        let parts: Vec<&str> = body.split(['x', 'X', '×']).collect();
        if parts.len() != 2 {
            return Err(QuantityError(format!(
                "`{text}` must be OD x ID, e.g. 2.3x2.0mm"
            )));
        }
        let diameter = Units {
            suffixes: &[],
            bare: 1.0,
            accepted: "OD x ID with one unit at the end, e.g. 2.3x2.0mm; units: mm, cm, um, µm",
        };
        Ok(TubeSize {
            od_mm: number(parts[0], &diameter)? * factor,
            id_mm: number(parts[1], &diameter)? * factor,
        })
    }
}

/// Notch counts searched: `N`, or `LO..HI` (also `LO..=HI`, `LO-HI`), both ends included
/// (the rule LO ≤ HI is the design problem's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CountRange {
    /// Fewest notches.
    pub lo: usize,
    /// Most notches.
    pub hi: usize,
}

impl FromStr for CountRange {
    type Err = QuantityError;
    fn from_str(text: &str) -> Result<CountRange, QuantityError> {
        let t = text.trim();
        let bad = || QuantityError(format!("`{text}` must be a count (6) or a range (4..10)"));
        let parse = |s: &str| s.trim().parse::<usize>().map_err(|_| bad());
        if let Some((a, b)) = t.split_once("..").or_else(|| t.split_once('-')) {
            Ok(CountRange {
                lo: parse(a)?,
                hi: parse(b.trim_start_matches('='))?,
            })
        } else {
            let n = parse(t)?;
            Ok(CountRange { lo: n, hi: n })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tubes_take_one_unit_for_both_diameters() {
        for (text, od, id) in [
            ("2.3x2.0mm", 2.3, 2.0),
            ("2.3x2.0", 2.3, 2.0),
            ("2.3X2.0mm", 2.3, 2.0),
            ("2.3×2.0mm", 2.3, 2.0),
            (" 2.3 x 2.0 mm ", 2.3, 2.0),
            ("0.23x0.2cm", 2.3, 2.0),
            ("2300x2000um", 2.3, 2.0),
            ("2300x2000µm", 2.3, 2.0),
            ("2.0x2.3mm", 2.0, 2.3),
        ] {
            let t: TubeSize = text.parse().unwrap();
            assert!((t.od_mm() - od).abs() < 1e-12, "{text}");
            assert!((t.id_mm() - id).abs() < 1e-12, "{text}");
        }
        let e = |t: &str| t.parse::<TubeSize>().unwrap_err().to_string();
        assert_eq!(e("2.3mm"), "`2.3mm` must be OD x ID, e.g. 2.3x2.0mm");
        assert_eq!(
            e("2.3x2.0x1.8"),
            "`2.3x2.0x1.8` must be OD x ID, e.g. 2.3x2.0mm"
        );
        assert_eq!(
            e("2.3mmx2.0mm"),
            "`2.3mm` is not a number (OD x ID with one unit at the end, e.g. 2.3x2.0mm; units: mm, cm, um, µm)"
        );
        assert!(e("2.3xinf").contains("`inf` is not a finite number"));
    }

    #[test]
    fn counts_are_one_number_or_a_range() {
        let c = |t: &str| t.parse::<CountRange>().unwrap();
        assert_eq!(c("6"), CountRange { lo: 6, hi: 6 });
        assert_eq!(c("4..10"), CountRange { lo: 4, hi: 10 });
        assert_eq!(c("4..=10"), CountRange { lo: 4, hi: 10 });
        assert_eq!(c("4-10"), CountRange { lo: 4, hi: 10 });
        assert_eq!(c(" 4 .. 10 "), CountRange { lo: 4, hi: 10 });
        assert_eq!(c("5..3"), CountRange { lo: 5, hi: 3 });
        for bad in ["", "-3", "4..", "four", "4.5", "4..10..12"] {
            let e = bad.parse::<CountRange>().unwrap_err().to_string();
            assert_eq!(e, format!("`{bad}` must be a count (6) or a range (4..10)"));
        }
    }
}
