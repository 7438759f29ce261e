//! A ladder: one value per named step (e.g. the error after each effect added to a
//! model), the steps in order along the x axis, each value marked and written beside
//! its mark, with an optional reference level (e.g. the noise floor).

use std::path::{Path, PathBuf};

use crate::Result;
use crate::chart::{Chart, Extras, Note, Series, Single, Style};
use crate::output::write;

/// A value per named step.
#[derive(Debug, Clone, Default)]
pub struct Ladder {
    /// Caption.
    pub title: String,
    /// Label of the x axis (what the steps are, e.g. `effects added`).
    pub x_label: String,
    /// Label of the y axis.
    pub y_label: String,
    /// The steps in order: name (the step's label on the x axis) and value.
    pub steps: Vec<(String, f64)>,
    /// Legend text of the values (empty: none).
    pub label: String,
    /// A reference level drawn across every step, with its legend text (e.g. the noise
    /// floor), if any.
    pub reference: Option<(f64, String)>,
    /// Logarithmic y axis (positive values only; others are left out).
    pub y_log: bool,
}

/// Width of a ladder figure: this much per step beyond the axes, within the bounds \[px\].
const PX_PER_STEP: u32 = 120;
/// Width of a ladder figure outside its steps (axes, margins) \[px\].
const PX_FRAME: u32 = 200;
/// Narrowest and widest ladder figure \[px\].
const WIDTH: (u32, u32) = (900, 1800);
/// Height of a ladder figure \[px\].
const HEIGHT: u32 = 600;
/// Significant digits of the values written beside the marks.
const VALUE_DIGITS: i32 = 3;

/// A number with [`VALUE_DIGITS`] significant digits (`1.31`, `0.0340`, `1250`).
fn significant(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".into();
    }
    let k = v.abs().log10().floor() as i32;
    let digits = (VALUE_DIGITS - 1 - k).max(0) as usize;
    format!("{v:.digits$}")
}

/// The chart of a ladder and its steps: the values at x = 0, 1, … with a mark each and
/// its value beside it (below the mark when under the reference), the reference as a
/// line across every step.
fn ladder_chart(l: &Ladder) -> (Chart, Extras) {
    let n = l.steps.len();
    let mut series = vec![Series {
        label: l.label.clone(),
        points: l
            .steps
            .iter()
            .enumerate()
            .map(|(k, s)| (k as f64, s.1))
            .collect(),
        style: Style::LineMarkers,
        color: 0,
        ..Series::default()
    }];
    if let Some((v, label)) = &l.reference
        && v.is_finite()
    {
        series.push(Series {
            label: label.clone(),
            points: vec![(-0.5, *v), (n.max(1) as f64 - 0.5, *v)],
            style: Style::Line,
            color: 5,
            ..Series::default()
        });
    }
    let chart = Chart {
        title: l.title.clone(),
        x_label: l.x_label.clone(),
        y_label: l.y_label.clone(),
        series,
        y_log: l.y_log,
        ..Chart::default()
    };
    let extras = Extras {
        steps: Some(l.steps.iter().map(|s| s.0.clone()).collect()),
        notes: l
            .steps
            .iter()
            .enumerate()
            .map(|(k, s)| Note {
                at: (k as f64, s.1),
                text: significant(s.1),
                // Below a mark under the reference, so that the text clears its line.
                below: l.reference.as_ref().is_some_and(|r| s.1 < r.0),
            })
            .collect(),
    };
    (chart, extras)
}

/// A ladder as SVG and PNG: one labelled step per entry, in order. Returns the files
/// written.
pub fn ladder(base: &Path, l: &Ladder) -> Result<Vec<PathBuf>> {
    let width = (PX_FRAME + PX_PER_STEP * l.steps.len() as u32).clamp(WIDTH.0, WIDTH.1);
    let (chart, extras) = ladder_chart(l);
    write(base, (width, HEIGHT), &Single(&chart, extras))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::tests::{tempdir, texts};

    fn example() -> Ladder {
        Ladder {
            title: "Error ladder".into(),
            x_label: "effects added".into(),
            y_label: "position RMSE [mm]".into(),
            steps: vec![
                ("paper".into(), 1.312),
                ("+friction".into(), 0.338),
                ("+hysteresis".into(), 0.034),
            ],
            label: "position RMSE".into(),
            reference: Some((0.033, "noise floor".into())),
            y_log: true,
        }
    }

    #[test]
    fn values_keep_three_significant_digits() {
        assert_eq!(significant(1.3124), "1.31");
        assert_eq!(significant(0.03401), "0.0340");
        assert_eq!(significant(1250.4), "1250");
        assert_eq!(significant(0.0), "0");
        assert_eq!(significant(f64::NAN), "");
    }

    #[test]
    fn steps_are_named_positions_with_one_mark_each() {
        let (chart, extras) = ladder_chart(&example());
        let xs: Vec<f64> = chart.series[0].points.iter().map(|p| p.0).collect();
        assert_eq!(xs, [0.0, 1.0, 2.0]);
        assert_eq!(chart.series[0].style, Style::LineMarkers);
        assert_eq!(
            extras.steps.as_deref(),
            Some(
                &[
                    "paper".to_string(),
                    "+friction".into(),
                    "+hysteresis".into()
                ][..]
            )
        );
        assert_eq!(chart.series[1].points, [(-0.5, 0.033), (2.5, 0.033)]);
        let below: Vec<bool> = extras.notes.iter().map(|n| n.below).collect();
        assert_eq!(below, [false, false, false]);
        let mut under = example();
        under.steps[2].1 = 0.03;
        let (_, extras) = ladder_chart(&under);
        assert_eq!(extras.notes[2].text, "0.0300");
        assert!(extras.notes[2].below && !extras.notes[1].below);
    }

    #[test]
    fn svg_names_every_step_in_order_and_ticks_decades() {
        let dir = tempdir("ladder");
        let files = ladder(&dir.join("ladder"), &example()).unwrap();
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        let t = texts(&svg);
        let at = |s: &str| t.iter().position(|x| x == s);
        let (a, b, c) = (at("paper"), at("+friction"), at("+hysteresis"));
        assert!(a.is_some() && b.is_some() && c.is_some(), "{t:?}");
        assert!(a < b && b < c, "steps in the order given: {t:?}");
        // Decade ticks with 2 and 5 (a span under two decades), none at 1.58 or 0.631;
        // no fractional step on the x axis.
        for label in ["0.05", "0.1", "0.2", "0.5", "1"] {
            assert!(at(label).is_some(), "tick {label}: {t:?}");
        }
        for label in ["1.58", "0.631", "0.398", "1.5", "2.5"] {
            assert!(at(label).is_none(), "no tick {label}: {t:?}");
        }
        assert!(
            at("1.31").is_some() && at("0.0340").is_some(),
            "values: {t:?}"
        );
        assert!(at("noise floor").is_some() && at("position RMSE").is_some());
        std::fs::remove_dir_all(&dir).ok();
    }
}
