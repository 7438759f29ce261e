//! What the shop's machine is set up with: wire, spark gap, approach moves, clamp, and how
//! the wire offset is handled. Every setting is checked before any geometry is built.

use crate::error::{ExportError, Result};
use crate::limits::{MAX_APPROACH_MM, MAX_CLAMP_MM, MAX_SPARK_GAP_MM, MAX_TOLERANCE_MM, shown_mm};

/// How the wire's offset from the part contour is handled in the G-code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Compensation {
    /// The wire-centre path is computed into the coordinates; no `G41`/`G42` (default,
    /// machine-neutral).
    Path,
    /// The part contour is programmed; the controller offsets the wire to the left of
    /// travel (`G41`) by the value of an offset register.
    G41,
    /// As `G41`, with the wire to the right of travel (`G42`); the notches are cut from
    /// the base towards the tip.
    G42,
}

impl Compensation {
    /// The word used in the files: `path`, `G41` or `G42`.
    pub fn as_str(self) -> &'static str {
        match self {
            Compensation::Path => "path",
            Compensation::G41 => "G41",
            Compensation::G42 => "G42",
        }
    }

    /// Parse `path`, `g41` or `g42` (any case).
    pub fn parse(text: &str) -> Result<Compensation> {
        match text.to_ascii_lowercase().as_str() {
            "path" => Ok(Compensation::Path),
            "g41" => Ok(Compensation::G41),
            "g42" => Ok(Compensation::G42),
            other => Err(ExportError::input(
                "--compensation",
                format!("unknown compensation `{other}` (expected path, g41 or g42)"),
            )),
        }
    }
}

/// Cut settings (defaults: 0.25 mm wire, 0.02 mm spark gap, 1 mm lead-in and lead-out,
/// 0.5 mm air clearance above the tube, 10 mm clamp, compensation in the path,
/// ±0.01 mm tolerance).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CutSettings {
    /// EDM wire diameter \[mm\].
    pub wire_diameter_mm: f64,
    /// Spark gap (overcut per side) \[mm\].
    pub spark_gap_mm: f64,
    /// Length of the approach from the start (threading) point down to the air level \[mm\].
    pub lead_in_mm: f64,
    /// Length of the retreat from the air level up to the end point \[mm\].
    pub lead_out_mm: f64,
    /// Distance of the air moves above the wire-side wall (wire centre, path mode) \[mm\].
    pub clearance_mm: f64,
    /// Length of plain tube kept proximal of the last notch for clamping \[mm\].
    pub clamp_length_mm: f64,
    /// Radius of the notch-bottom corners; `None` = the smallest the wire makes
    /// (wire radius + spark gap).
    pub corner_radius_mm: Option<f64>,
    /// Wire compensation.
    pub compensation: Compensation,
    /// Offset register used with `G41`/`G42` (e.g. 1 for `D1`).
    pub offset_register: u32,
    /// Dimensional tolerance stated on the cut sheet \[mm\].
    pub tolerance_mm: f64,
}

impl Default for CutSettings {
    fn default() -> Self {
        CutSettings {
            wire_diameter_mm: 0.25,
            spark_gap_mm: 0.02,
            lead_in_mm: 1.0,
            lead_out_mm: 1.0,
            clearance_mm: 0.5,
            clamp_length_mm: 10.0,
            corner_radius_mm: None,
            compensation: Compensation::Path,
            offset_register: 1,
            tolerance_mm: 0.01,
        }
    }
}

fn positive(field: &str, what: &str, v: f64) -> Result<()> {
    if !v.is_finite() || v <= 0.0 {
        return Err(ExportError::input(
            field,
            format!("{what} must be a positive number of mm (got {v})"),
        ));
    }
    Ok(())
}

/// A length that must be positive and at most `max` (see [`crate::limits`]); checked
/// before anything is built from it.
fn positive_at_most(field: &str, what: &str, v: f64, max: f64) -> Result<()> {
    positive(field, what, v)?;
    if v > max {
        return Err(ExportError::input(
            field,
            format!("{what} {} mm: at most {} mm", shown_mm(v), shown_mm(max)),
        ));
    }
    Ok(())
}

impl CutSettings {
    /// Distance from the wire centre to the cut edge: wire radius + spark gap \[mm\].
    pub fn kerf_radius_mm(&self) -> f64 {
        0.5 * self.wire_diameter_mm + self.spark_gap_mm
    }

    /// Radius of the notch-bottom corners \[mm\].
    pub fn corner_radius_mm(&self) -> f64 {
        self.corner_radius_mm.unwrap_or(self.kerf_radius_mm())
    }

    /// Check every setting on its own (the geometry is checked against the notches by
    /// [`crate::Profile::new`]).
    pub fn validate(&self) -> Result<()> {
        positive("--wire", "the wire diameter", self.wire_diameter_mm)?;
        if self.wire_diameter_mm > 1.0 {
            return Err(ExportError::input(
                "--wire",
                format!(
                    "a {} mm wire is not an EDM wire (expected up to 1 mm; standard 0.25, fine 0.1–0.15)",
                    self.wire_diameter_mm
                ),
            ));
        }
        if !self.spark_gap_mm.is_finite() || self.spark_gap_mm < 0.0 {
            return Err(ExportError::input(
                "--spark-gap",
                format!(
                    "the spark gap must be zero or a positive number of mm (got {})",
                    self.spark_gap_mm
                ),
            ));
        }
        if self.spark_gap_mm > MAX_SPARK_GAP_MM {
            return Err(ExportError::input(
                "--spark-gap",
                format!(
                    "the spark gap {} mm: at most {MAX_SPARK_GAP_MM} mm (typical 0.005–0.05)",
                    shown_mm(self.spark_gap_mm)
                ),
            ));
        }
        positive_at_most("--lead-in", "the lead-in", self.lead_in_mm, MAX_APPROACH_MM)?;
        positive_at_most(
            "--lead-out",
            "the lead-out",
            self.lead_out_mm,
            MAX_APPROACH_MM,
        )?;
        positive_at_most(
            "--clamp",
            "the clamp length",
            self.clamp_length_mm,
            MAX_CLAMP_MM,
        )?;
        positive_at_most(
            "--clearance",
            "the clearance",
            self.clearance_mm,
            MAX_APPROACH_MM,
        )?;
        positive_at_most(
            "--cut-tolerance",
            "the tolerance",
            self.tolerance_mm,
            MAX_TOLERANCE_MM,
        )?;
        let r = self.kerf_radius_mm();
        if self.clearance_mm <= r {
            return Err(ExportError::input(
                "--clearance",
                format!(
                    "air moves {:.3} mm above the tube would touch it: the wire reaches {r:.3} mm (radius + spark gap) from its centre",
                    self.clearance_mm
                ),
            ));
        }
        if self.compensation != Compensation::Path && self.lead_in_mm <= r {
            return Err(ExportError::input(
                "--lead-in",
                format!(
                    "with {} the offset ({r:.3} mm) is taken up on the lead-in, which must be longer (got {:.3} mm)",
                    self.compensation.as_str(),
                    self.lead_in_mm
                ),
            ));
        }
        if let Some(c) = self.corner_radius_mm {
            positive("--corner-radius", "the corner radius", c)?;
            if c < r - 1e-12 {
                return Err(ExportError::input(
                    "--corner-radius",
                    format!(
                        "a {c:.3} mm corner is sharper than the wire can cut: at least wire radius + spark gap = {r:.3} mm"
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_beyond_the_limits_are_refused_naming_the_option_and_the_limit() {
        for (s, want) in [
            (
                CutSettings {
                    lead_in_mm: 1e9,
                    ..CutSettings::default()
                },
                "--lead-in: the lead-in 1e9 mm: at most 100 mm",
            ),
            (
                CutSettings {
                    lead_out_mm: 150.0,
                    ..CutSettings::default()
                },
                "--lead-out: the lead-out 150 mm: at most 100 mm",
            ),
            (
                CutSettings {
                    clearance_mm: f64::INFINITY,
                    ..CutSettings::default()
                },
                "--clearance: the clearance must be a positive number of mm (got inf)",
            ),
            (
                CutSettings {
                    clamp_length_mm: 1e6,
                    ..CutSettings::default()
                },
                "--clamp: the clamp length 1e6 mm: at most 1000 mm",
            ),
            (
                CutSettings {
                    spark_gap_mm: 2.0,
                    ..CutSettings::default()
                },
                "--spark-gap: the spark gap 2 mm: at most 0.5 mm",
            ),
            (
                CutSettings {
                    tolerance_mm: 5.0,
                    ..CutSettings::default()
                },
                "--cut-tolerance: the tolerance 5 mm: at most 1 mm",
            ),
        ] {
            let e = s.validate().unwrap_err();
            assert!(e.is_input_error());
            assert!(e.to_string().starts_with(want), "{e}");
        }
        CutSettings {
            lead_in_mm: 100.0,
            lead_out_mm: 100.0,
            clearance_mm: 100.0,
            clamp_length_mm: 1000.0,
            ..CutSettings::default()
        }
        .validate()
        .unwrap();
    }
}
