//! Quantities of the command line with their units, as clap value parsers.
//!
//! Each type parses what a user types (`12mm`, `180deg`, `500mN`, `37°C`, `6%`) into the
//! unit the library works in (mm, rad, N, °C, a fraction), through [`FromStr`], so an option
//! declared with one of these types is typed when clap parses it. A refusal is a
//! [`QuantityError`]: one line that does not name the option; the command line puts the
//! option in front ([`option_message`]), e.g.
//! ``--lumen: `12xx` is not a number (units: mm, cm, um, µm)``.
//!
//! Series (`A:B:STEP` or lists) are in [`series`], sizes and counts in [`sizes`].

pub mod series;
pub mod sizes;

use std::fmt;
use std::str::FromStr;

pub use series::{
    ForceSeries, MAX_SERIES_VALUES, MAX_SWEEP_VALUES, StrokeSeries, ValueSeries, Vary,
};
pub use sizes::{CountRange, TubeSize};

/// Why a value of the command line was refused: one line, without the option's name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QuantityError(pub String);

impl fmt::Display for QuantityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for QuantityError {}

/// The one-line message of a refused value of `option` (e.g. `--lumen`):
/// `"{option}: {cause}"`.
pub fn option_message(option: &str, cause: &QuantityError) -> String {
    format!("{option}: {cause}")
}

/// The unit suffixes a quantity accepts, each with its factor to the internal unit.
#[derive(Debug, Clone, Copy)]
pub struct Units {
    /// `(suffix, factor)`: `("mN", 1e-3)` for a force in N.
    pub suffixes: &'static [(&'static str, f64)],
    /// Factor of a number written without a unit.
    pub bare: f64,
    /// What a refusal says is accepted (empty: nothing is added).
    pub accepted: &'static str,
}

/// Lengths \[mm\]: `mm`, `cm`, `um`, `µm`; a bare number is mm.
pub const LENGTH: Units = Units {
    suffixes: &[("mm", 1.0), ("cm", 10.0), ("um", 1e-3), ("µm", 1e-3)],
    bare: 1.0,
    accepted: "units: mm, cm, um, µm",
};

/// Forces \[N\]: `N`, `mN`; a bare number is N.
pub const FORCE: Units = Units {
    suffixes: &[("N", 1.0), ("mN", 1e-3)],
    bare: 1.0,
    accepted: "units: N, mN",
};

/// Angles \[rad\]: `deg`, `°`, `rad`; a bare number is degrees.
pub const ANGLE: Units = Units {
    suffixes: &[
        ("deg", std::f64::consts::PI / 180.0),
        ("°", std::f64::consts::PI / 180.0),
        ("rad", 1.0),
    ],
    bare: std::f64::consts::PI / 180.0,
    accepted: "units: deg, °, rad; a bare number is degrees",
};

/// Shares \[fraction\]: `%`; a bare number is the fraction itself.
pub const SHARE: Units = Units {
    suffixes: &[("%", 0.01)],
    bare: 1.0,
    accepted: "units: %",
};

/// Plain numbers, without a unit.
pub const PLAIN: Units = Units {
    suffixes: &[],
    bare: 1.0,
    accepted: "",
};

/// A finite number with an optional unit suffix among `units` (the longest suffix that
/// ends `text`), in the internal unit: `2`, `2N`, `500mN`, ` 1.5 mm `.
pub fn number(text: &str, units: &Units) -> Result<f64, QuantityError> {
    let t = text.trim();
    let (num, factor) = units
        .suffixes
        .iter()
        .filter(|(u, _)| t.ends_with(u))
        .max_by_key(|(u, _)| u.len())
        .map(|(u, f)| (&t[..t.len() - u.len()], *f))
        .unwrap_or((t, units.bare));
    let v: f64 = num.trim().parse().map_err(|_| {
        QuantityError(if units.accepted.is_empty() {
            format!("`{text}` is not a number")
        } else {
            format!("`{text}` is not a number ({})", units.accepted)
        })
    })?;
    if !v.is_finite() {
        return Err(QuantityError(format!("`{text}` is not a finite number")));
    }
    Ok(v * factor)
}

/// Implements [`FromStr`] for a newtype over `f64` through [`number`] with `$units`.
macro_rules! scalar {
    ($ty:ident, $units:expr) => {
        impl FromStr for $ty {
            type Err = QuantityError;
            fn from_str(text: &str) -> Result<$ty, QuantityError> {
                number(text, &$units).map($ty)
            }
        }
    };
}

/// A length \[mm\]: `2.3`, `2.3mm`, `1.2cm`, `15um`, `15µm`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthMm(f64);
scalar!(LengthMm, LENGTH);

impl LengthMm {
    /// The length \[mm\].
    pub fn mm(self) -> f64 {
        self.0
    }
}

/// A wire force \[N\]: `5`, `5N`, `500mN`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceN(f64);
scalar!(ForceN, FORCE);

impl ForceN {
    /// The force \[N\].
    pub fn n(self) -> f64 {
        self.0
    }
}

/// An angle, held in radians: `180deg`, `180°`, `3.14rad`; a bare number is degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleRad(f64);
scalar!(AngleRad, ANGLE);

impl AngleRad {
    /// The angle \[rad\].
    pub fn rad(self) -> f64 {
        self.0
    }
}

/// A share, held as a fraction: `90%` or `0.9` (no range check: the option's rule
/// decides the range).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Share(f64);
scalar!(Share, SHARE);

impl Share {
    /// The share as a fraction (`90%` → 0.9).
    pub fn fraction(self) -> f64 {
        self.0
    }
}

/// What a refused temperature says is accepted.
const TEMPERATURE_ACCEPTED: &str = "units: C, °C, degC, K; a bare number is °C";

/// A temperature \[°C\]: `37`, `37C`, `37°C`, `37degC`, `310.15K` (no range check: the
/// material's rule decides the range).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TemperatureC(f64);

impl TemperatureC {
    /// The temperature \[°C\].
    pub fn celsius(self) -> f64 {
        self.0
    }
}

impl FromStr for TemperatureC {
    type Err = QuantityError;
    fn from_str(text: &str) -> Result<TemperatureC, QuantityError> {
        let plain = Units {
            accepted: TEMPERATURE_ACCEPTED,
            ..PLAIN
        };
        let t = text.trim();
        if let Some(k) = t.strip_suffix('K') {
            return Ok(TemperatureC(number(k, &plain)? - 273.15));
        }
        let c = t
            .strip_suffix("°C")
            .or_else(|| t.strip_suffix("degC"))
            .or_else(|| t.strip_suffix('C'))
            .unwrap_or(t);
        number(c, &plain).map(TemperatureC)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err<T: FromStr<Err = QuantityError> + fmt::Debug>(text: &str) -> String {
        text.parse::<T>().unwrap_err().to_string()
    }

    #[test]
    fn lengths_take_mm_cm_and_micrometres() {
        for (text, mm) in [
            ("2.3", 2.3),
            ("2.3mm", 2.3),
            ("12mm", 12.0),
            (" 12 mm ", 12.0),
            ("1.2cm", 12.0),
            ("15um", 0.015),
            ("15µm", 0.015),
            ("-3mm", -3.0),
            ("0", 0.0),
        ] {
            let got = text.parse::<LengthMm>().unwrap().mm();
            assert!((got - mm).abs() < 1e-12, "{text}: {got}");
        }
        assert_eq!(
            err::<LengthMm>("12xx"),
            "`12xx` is not a number (units: mm, cm, um, µm)"
        );
        assert_eq!(
            err::<LengthMm>("12MM"),
            "`12MM` is not a number (units: mm, cm, um, µm)"
        );
        assert!(err::<LengthMm>("12m").contains("not a number"));
        assert_eq!(err::<LengthMm>("infmm"), "`infmm` is not a finite number");
        assert_eq!(err::<LengthMm>("NaN"), "`NaN` is not a finite number");
        assert!(err::<LengthMm>("").starts_with("`` is not a number"));
    }

    #[test]
    fn forces_take_newtons_and_millinewtons() {
        assert_eq!("5N".parse::<ForceN>().unwrap().n(), 5.0);
        assert_eq!("5".parse::<ForceN>().unwrap().n(), 5.0);
        assert_eq!("500mN".parse::<ForceN>().unwrap().n(), 0.5);
        assert_eq!(err::<ForceN>("5kN"), "`5kN` is not a number (units: N, mN)");
        assert_eq!(err::<ForceN>("5n"), "`5n` is not a number (units: N, mN)");
    }

    #[test]
    fn angles_take_degrees_and_radians_and_a_bare_number_is_degrees() {
        let pi = std::f64::consts::PI;
        for (text, rad) in [
            ("180deg", pi),
            ("180", pi),
            ("180°", pi),
            ("180 deg", pi),
            ("1.5rad", 1.5),
            ("20deg", 20f64.to_radians()),
            ("92.5", 92.5f64.to_radians()),
            ("-10deg", -(10f64.to_radians())),
        ] {
            assert_eq!(text.parse::<AngleRad>().unwrap().rad(), rad, "{text}");
        }
        assert_eq!(
            err::<AngleRad>("abc"),
            "`abc` is not a number (units: deg, °, rad; a bare number is degrees)"
        );
        assert_eq!(err::<AngleRad>("inf"), "`inf` is not a finite number");
        assert!(err::<AngleRad>("180grad").contains("not a number"));
    }

    #[test]
    fn shares_take_percent_or_a_fraction() {
        assert_eq!("90%".parse::<Share>().unwrap().fraction(), 0.9);
        assert_eq!("0.9".parse::<Share>().unwrap().fraction(), 0.9);
        assert_eq!("6%".parse::<Share>().unwrap().fraction(), 0.06);
        assert_eq!(
            err::<Share>("ninety"),
            "`ninety` is not a number (units: %)"
        );
    }

    #[test]
    fn temperatures_take_celsius_and_kelvin() {
        for (text, c) in [
            ("37C", 37.0),
            ("37°C", 37.0),
            ("37degC", 37.0),
            ("37 °C", 37.0),
            ("20", 20.0),
            ("-40C", -40.0),
        ] {
            assert_eq!(text.parse::<TemperatureC>().unwrap().celsius(), c, "{text}");
        }
        let k = "310.15K".parse::<TemperatureC>().unwrap().celsius();
        assert!((k - 37.0).abs() < 1e-12, "{k}");
        assert_eq!(
            err::<TemperatureC>("warm"),
            "`warm` is not a number (units: C, °C, degC, K; a bare number is °C)"
        );
        assert_eq!(
            err::<TemperatureC>("xK"),
            "`x` is not a number (units: C, °C, degC, K; a bare number is °C)"
        );
        assert!(err::<TemperatureC>("37F").contains("not a number"));
    }

    #[test]
    fn every_suffix_is_named_where_a_refusal_lists_the_units() {
        for units in [LENGTH, FORCE, ANGLE, SHARE] {
            for (suffix, _) in units.suffixes {
                assert!(
                    units.accepted.contains(suffix),
                    "{suffix}: {}",
                    units.accepted
                );
            }
        }
    }

    #[test]
    fn a_refusal_names_the_option_in_front() {
        let cause = "12xx".parse::<LengthMm>().unwrap_err();
        let e = crate::error::input(option_message("--lumen", &cause));
        assert_eq!(
            e.to_string(),
            "--lumen: `12xx` is not a number (units: mm, cm, um, µm)"
        );
        assert_eq!(crate::error::exit_code(&e), 2);
    }
}
