//! The error ladder of `diagnose --greedy`: the error after each added effect, one named
//! step per effect.

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_plot::Ladder;

/// Significant digits of the noise floor in the legend.
const FLOOR_DIGITS: i32 = 3;

/// `v` with [`FLOOR_DIGITS`] significant digits (`0.0335`, `0.742`, `12.0`).
fn significant(v: f64) -> String {
    if !(v.is_finite() && v != 0.0) {
        return sidenotch_measure::data::num(v);
    }
    let digits = (FLOOR_DIGITS - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

/// The ladder of `steps` (effect name, error) with the noise floor `floor` of the
/// quantity `y_label` (e.g. `position RMSE [mm]`): one step per entry, named as given,
/// on a logarithmic axis; the floor is left out when it is not a positive number.
fn ladder_of(steps: &[(String, f64)], floor: f64, y_label: &str) -> Ladder {
    let (quantity, unit) = match y_label.split_once(" [") {
        Some((q, u)) => (q, u.trim_end_matches(']')),
        None => (y_label, ""),
    };
    let floor_text = significant(floor);
    Ladder {
        title: format!("Error ladder: {quantity} after each added effect, and the noise floor"),
        x_label: "effects added, in order".into(),
        y_label: format!("{y_label} (log scale)"),
        steps: steps.to_vec(),
        label: quantity.to_string(),
        reference: (floor.is_finite() && floor > 0.0).then(|| {
            (
                floor,
                format!("noise floor ({floor_text} {unit})").replace(" )", ")"),
            )
        }),
        y_log: true,
    }
}

/// The error ladder of `diagnose --greedy`: the RMSE after each added effect.
/// `y_label` names the quantity (position RMSE in mm, or Θ RMSE in degrees for
/// angles-only data).
pub fn ladder_figure(
    base: &Path,
    steps: &[(String, f64)],
    floor_mm: f64,
    y_label: &str,
) -> Result<Vec<PathBuf>> {
    let ladder = ladder_of(steps, floor_mm, y_label);
    crate::files::figure(base, |b| sidenotch_plot::ladder(b, &ladder))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps() -> Vec<(String, f64)> {
        vec![
            ("baseline".into(), 1.312),
            ("+insert_stiffness".into(), 0.338),
            ("+depth_offset".into(), 0.034),
        ]
    }

    #[test]
    fn one_named_step_per_effect_in_order() {
        let l = ladder_of(&steps(), 0.033, "position RMSE [mm]");
        let names: Vec<&str> = l.steps.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(names, ["baseline", "+insert_stiffness", "+depth_offset"]);
        assert!(l.y_log);
        assert_eq!(l.label, "position RMSE");
        assert_eq!(
            l.reference,
            Some((0.033, "noise floor (0.0330 mm)".to_string()))
        );
        let l = ladder_of(&steps(), 0.033450974, "position RMSE [mm]");
        assert_eq!(
            l.reference.map(|r| r.1),
            Some("noise floor (0.0335 mm)".to_string())
        );
    }

    #[test]
    fn a_floor_that_is_not_positive_is_left_out() {
        assert_eq!(
            ladder_of(&steps(), f64::NAN, "Θ RMSE [deg]").reference,
            None
        );
        assert_eq!(ladder_of(&steps(), 0.0, "Θ RMSE [deg]").reference, None);
        let l = ladder_of(&steps(), 0.5, "error");
        assert_eq!(
            l.reference.map(|r| r.1),
            Some("noise floor (0.500)".to_string())
        );
    }

    #[test]
    fn the_figure_names_every_step() {
        let dir = tempfile::tempdir().unwrap();
        let ladder = ladder_of(&steps(), 0.033, "position RMSE [mm]");
        let files = sidenotch_plot::ladder(&dir.path().join("ladder"), &ladder).unwrap();
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        // The SVG's texts, without the white space around them.
        let texts: Vec<&str> = svg
            .split("<text")
            .skip(1)
            .filter_map(|t| Some(t[t.find('>')? + 1..t.find("</text>")?].trim()))
            .collect();
        let names = ["baseline", "+insert_stiffness", "+depth_offset"];
        let at: Vec<Option<usize>> = names
            .iter()
            .map(|n| texts.iter().position(|t| t == n))
            .collect();
        assert!(at.iter().all(Option::is_some), "{texts:?}");
        assert!(at.windows(2).all(|w| w[0] < w[1]), "in order: {texts:?}");
        assert!(texts.contains(&"effects added, in order"), "{texts:?}");
        assert!(texts.contains(&"noise floor (0.0330 mm)"), "{texts:?}");
    }
}
