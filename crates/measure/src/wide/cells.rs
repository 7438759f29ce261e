//! The cells of a wide table as spreadsheets export them: the delimiter, a byte-order
//! mark, decimal commas, units in the headers, the resolution of the numbers.

use crate::error::{MeasureError, Result};

/// Unit of the tension column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceUnit {
    /// Newton.
    N,
    /// Millinewton.
    MilliN,
    /// Gram-force (9.80665 mN).
    GramForce,
}

/// Unit of the angle columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    /// Degrees.
    Deg,
    /// Radians.
    Rad,
}

/// Unit of the position columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    /// Millimetres.
    Mm,
    /// Micrometres.
    Um,
}

/// A unit: its names, its factor to the unit of the measurement CSV, how to apply it.
pub trait Unit: Copy + PartialEq + std::fmt::Debug + 'static {
    /// Every unit of the kind.
    const ALL: &'static [Self];
    /// The flag that sets it.
    const FLAG: &'static str;
    /// Names accepted for it (the first is the canonical one).
    fn names(&self) -> &'static [&'static str];
    /// `(multiply, divide)`: value in the CSV unit = value · multiply / divide (a divisor
    /// keeps decimal shifts exact: 300 mN / 1000 = 0.3 N).
    fn factor(&self) -> (f64, f64);

    /// The canonical name.
    fn name(&self) -> &'static str {
        self.names()[0]
    }

    /// Parse a unit name (case-sensitive where SI makes it so: mN ≠ MN).
    fn parse(text: &str) -> Option<Self> {
        Self::ALL
            .iter()
            .copied()
            .find(|u| u.names().contains(&text.trim()))
    }

    /// Parse the value of the unit's flag.
    fn from_flag(text: &str) -> Result<Self> {
        Self::parse(text).ok_or_else(|| {
            MeasureError::request(
                format!("{} {}", Self::FLAG, crate::quote::quote_input(text)),
                format!(
                    "unknown unit; use {}",
                    Self::ALL
                        .iter()
                        .map(|u| u.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })
    }

    /// `x` in this unit, in the CSV unit.
    fn convert(&self, x: f64) -> f64 {
        let (m, d) = self.factor();
        x * m / d
    }
}

impl Unit for ForceUnit {
    const ALL: &'static [Self] = &[ForceUnit::N, ForceUnit::MilliN, ForceUnit::GramForce];
    const FLAG: &'static str = "--force-unit";
    fn names(&self) -> &'static [&'static str] {
        match self {
            ForceUnit::N => &["N", "n", "newton", "Newton"],
            ForceUnit::MilliN => &["mN", "millinewton"],
            ForceUnit::GramForce => &["gf", "g", "gram-force", "grams"],
        }
    }
    fn factor(&self) -> (f64, f64) {
        match self {
            ForceUnit::N => (1.0, 1.0),
            ForceUnit::MilliN => (1.0, 1000.0),
            ForceUnit::GramForce => (9.806_65, 1000.0),
        }
    }
}

impl Unit for AngleUnit {
    const ALL: &'static [Self] = &[AngleUnit::Deg, AngleUnit::Rad];
    const FLAG: &'static str = "--angle-unit";
    fn names(&self) -> &'static [&'static str] {
        match self {
            AngleUnit::Deg => &["deg", "°", "degree", "degrees"],
            AngleUnit::Rad => &["rad", "radian", "radians"],
        }
    }
    fn factor(&self) -> (f64, f64) {
        match self {
            AngleUnit::Deg => (1.0, 1.0),
            AngleUnit::Rad => (180.0, std::f64::consts::PI),
        }
    }
}

impl Unit for LengthUnit {
    const ALL: &'static [Self] = &[LengthUnit::Mm, LengthUnit::Um];
    const FLAG: &'static str = "--length-unit";
    fn names(&self) -> &'static [&'static str] {
        match self {
            LengthUnit::Mm => &["mm", "millimetre", "millimeter"],
            LengthUnit::Um => &["um", "µm", "μm", "micron", "microns"],
        }
    }
    fn factor(&self) -> (f64, f64) {
        match self {
            LengthUnit::Mm => (1.0, 1.0),
            LengthUnit::Um => (1.0, 1000.0),
        }
    }
}

/// The unit a header names, in `(…)`, `[…]`, `/ …` or a `_…` suffix: `Force (mN)`,
/// `F [gf]`, `theta / rad`, `force_mN`.
pub fn header_unit<U: Unit>(header: &str) -> Option<U> {
    let h = header.trim();
    let bracketed = [('(', ')'), ('[', ']')].iter().find_map(|&(o, c)| {
        let end = h.rfind(c)?;
        let start = h[..end].rfind(o)?;
        Some(&h[start + o.len_utf8()..end])
    });
    let candidates = [
        bracketed,
        h.rsplit_once('/').map(|x| x.1),
        h.rsplit_once('_').map(|x| x.1),
        h.rsplit_once(' ').map(|x| x.1),
    ];
    candidates.into_iter().flatten().find_map(U::parse)
}

/// The dialect of a table: its delimiter and decimal separator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dialect {
    /// Field delimiter: `,`, `;` or a tab.
    pub delimiter: u8,
    /// Decimal separator is a comma (only with `;` or tab delimiters).
    pub decimal_comma: bool,
}

impl Dialect {
    /// The delimiter in words.
    pub fn delimiter_name(&self) -> &'static str {
        match self.delimiter {
            b';' => "semicolon",
            b'\t' => "tab",
            _ => "comma",
        }
    }
}

/// The delimiter of `header_line`: the one of `\t`, `;`, `,` that appears most often
/// (a tie, or none of them, is a one-column table: comma).
pub fn detect_delimiter(header_line: &str) -> u8 {
    let count = |c: char| header_line.matches(c).count();
    let (tab, semi, comma) = (count('\t'), count(';'), count(','));
    if tab > 0 && tab >= semi && tab >= comma {
        b'\t'
    } else if semi > comma {
        b';'
    } else {
        b','
    }
}

/// A numeric cell: its value and its number of decimals (None in exponent notation).
pub fn number(cell: &str, decimal_comma: bool) -> Option<(f64, Option<usize>)> {
    let t = cell.trim();
    if t.is_empty() {
        return None;
    }
    let owned;
    let t = if decimal_comma {
        if t.contains('.') && t.contains(',') {
            return None;
        }
        owned = t.replace(',', ".");
        owned.as_str()
    } else {
        t
    };
    let v: f64 = t.parse().ok()?;
    if !v.is_finite() {
        return None;
    }
    let decimals = if t.contains(['e', 'E']) {
        None
    } else {
        Some(t.split_once('.').map_or(0, |(_, d)| d.len()))
    };
    Some((v, decimals))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_come_from_headers_and_convert_exactly() {
        assert_eq!(
            header_unit::<ForceUnit>("Force (mN)"),
            Some(ForceUnit::MilliN)
        );
        assert_eq!(
            header_unit::<ForceUnit>("F [gf]"),
            Some(ForceUnit::GramForce)
        );
        assert_eq!(header_unit::<ForceUnit>("force_N"), Some(ForceUnit::N));
        assert_eq!(header_unit::<ForceUnit>("Tension"), None);
        assert_eq!(
            header_unit::<AngleUnit>("theta / rad"),
            Some(AngleUnit::Rad)
        );
        assert_eq!(
            header_unit::<AngleUnit>("Notch A (°)"),
            Some(AngleUnit::Deg)
        );
        assert_eq!(header_unit::<LengthUnit>("x O2 (µm)"), Some(LengthUnit::Um));
        assert_eq!(ForceUnit::MilliN.convert(300.0), 0.3);
        assert!((ForceUnit::GramForce.convert(100.0) - 0.980665).abs() < 1e-15);
        assert!((AngleUnit::Rad.convert(std::f64::consts::FRAC_PI_2) - 90.0).abs() < 1e-12);
        assert!(
            ForceUnit::from_flag("kN")
                .unwrap_err()
                .to_string()
                .contains("use N, mN, gf")
        );
    }

    #[test]
    fn dialects_and_numbers() {
        assert_eq!(detect_delimiter("a;b;c"), b';');
        assert_eq!(detect_delimiter("a\tb,c\td"), b'\t');
        assert_eq!(detect_delimiter("Force (N),Total"), b',');
        assert_eq!(number(" 1,25 ", true), Some((1.25, Some(2))));
        assert_eq!(number("1.25", false), Some((1.25, Some(2))));
        assert_eq!(number("12", false), Some((12.0, Some(0))));
        assert_eq!(number("1e-3", false), Some((1e-3, None)));
        assert_eq!(number("1.234,5", true), None);
        assert_eq!(number("NaN", false), None);
        assert_eq!(number("", false), None);
    }
}
