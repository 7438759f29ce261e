//! The colour bar of a map: the scale as a gradient, with a few labelled values spaced
//! so that their texts never touch.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::output::DrawResult;
use crate::ticks::nice_step;

/// Most labels on a colour bar.
const MAX_LABELS: usize = 8;
/// Font size of the bar's labels \[px\].
const FONT: u32 = 14;
/// Font size of the bar's description (the unit) \[px\].
const DESC_FONT: u32 = 15;
/// Left edge and width of the bar in its area \[px\].
const BAR: (i32, i32) = (18, 26);
/// Length of a tick beside the bar, and the gap from the tick to its label \[px\].
const TICK: (i32, i32) = (5, 4);
/// Gradient strips drawn along the bar.
const STRIPS: usize = 120;

/// The labelled values of a colour bar from `vmin` (bottom) to `vmax` (top), `bar_px`
/// high, with labels `text_px` high: multiples of a step of 1, 2 or 5 × 10^k whose labels
/// are at least two text heights apart centre to centre (one text height of space
/// between them), at most [`MAX_LABELS`], each with the decimals its step needs. A bar
/// too short for two labels gets one, its lower end.
pub(crate) fn bar_labels(vmin: f64, vmax: f64, bar_px: f64, text_px: f64) -> Vec<(f64, String)> {
    let span = vmax - vmin;
    if !(vmin.is_finite() && span.is_finite() && span > 0.0 && bar_px > 0.0) {
        return if vmin.is_finite() {
            vec![(vmin, label(vmin, 1.0))]
        } else {
            Vec::new()
        };
    }
    let spacing = 2.0 * text_px.max(0.0) / bar_px * span;
    let step = nice_step(spacing.max(span / MAX_LABELS as f64));
    let (k0, k1) = (
        (vmin / step - 1e-9).ceil() as i64,
        (vmax / step + 1e-9).floor() as i64,
    );
    let values: Vec<f64> = (k0..=k1.max(k0 - 1)).map(|k| k as f64 * step).collect();
    if values.is_empty() {
        return vec![(vmin, label(vmin, step))];
    }
    values.into_iter().map(|v| (v, label(v, step))).collect()
}

/// `v` with the decimals a step of `step` needs (none for 1, 2, 5; one for 0.5, …), in
/// scientific notation below 10⁻⁴; never `-0`.
fn label(v: f64, step: f64) -> String {
    let digits = (-step.log10().floor()).max(0.0) as usize;
    let s = if digits > 4 {
        format!("{v:.1e}")
    } else {
        format!("{v:.digits$}")
    };
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

/// Draw a colour bar of `colour` from `vmin` to `vmax` on `area`, spanning the absolute
/// pixel rows `rows` (top, bottom) of the backend, with its labels and the description
/// `unit` beside it.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rows: (i32, i32),
    (vmin, vmax): (f64, f64),
    unit: &str,
    colour: &dyn Fn(f64) -> RGBColor,
) -> DrawResult<DB> {
    let base = area.get_base_pixel();
    let (top, bottom) = (rows.0 - base.1, rows.1 - base.1);
    let height = (bottom - top).max(1);
    let (x0, x1) = (BAR.0, BAR.0 + BAR.1);
    for k in 0..STRIPS {
        let (a, b) = (k as f64 / STRIPS as f64, (k + 1) as f64 / STRIPS as f64);
        let y = |f: f64| bottom - (f * height as f64).round() as i32;
        area.draw(&Rectangle::new(
            [(x0, y(b)), (x1, y(a))],
            colour(vmin + (vmax - vmin) * 0.5 * (a + b)).filled(),
        ))?;
    }
    area.draw(&Rectangle::new([(x0, top), (x1, bottom)], BLACK.mix(0.5)))?;
    let font: TextStyle = ("sans-serif", FONT).into();
    let text_h = area.estimate_text_size("0.5", &font)?.1;
    let style = font.color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    let mut widest = 0;
    for (v, text) in bar_labels(vmin, vmax, height as f64, text_h as f64) {
        let f = if vmax > vmin {
            (v - vmin) / (vmax - vmin)
        } else {
            0.0
        };
        let y = bottom - (f * height as f64).round() as i32;
        area.draw(&PathElement::new(
            vec![(x1, y), (x1 + TICK.0, y)],
            BLACK.stroke_width(1),
        ))?;
        widest = widest.max(area.estimate_text_size(&text, &font)?.0 as i32);
        area.draw(&Text::new(text, (x1 + TICK.0 + TICK.1, y), style.clone()))?;
    }
    let desc = ("sans-serif", DESC_FONT)
        .into_font()
        .transform(FontTransform::Rotate270)
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Center));
    let x = x1 + TICK.0 + TICK.1 + widest + 12 + DESC_FONT as i32 / 2;
    area.draw(&Text::new(unit.to_string(), (x, top + height / 2), desc))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pixel distance between neighbouring labels on a bar `bar_px` high.
    fn gaps(labels: &[(f64, String)], vmin: f64, vmax: f64, bar_px: f64) -> Vec<f64> {
        labels
            .windows(2)
            .map(|w| (w[1].0 - w[0].0) / (vmax - vmin) * bar_px)
            .collect()
    }

    #[test]
    fn labels_are_two_text_heights_apart() {
        for (vmin, vmax, bar) in [
            (0.0, 8.7, 360.0),
            (0.0, 8.7, 120.0),
            (-3.2, 3.2, 360.0),
            (0.0, 0.0123, 400.0),
            (0.0, 1234.0, 80.0),
        ] {
            let text = 14.0;
            let l = bar_labels(vmin, vmax, bar, text);
            assert!(!l.is_empty() && l.len() <= MAX_LABELS + 1, "{l:?}");
            for g in gaps(&l, vmin, vmax, bar) {
                assert!(g >= 2.0 * text - 1e-9, "{vmin}..{vmax} on {bar} px: {l:?}");
            }
            assert!(
                l.iter()
                    .all(|(v, _)| *v >= vmin - 1e-12 && *v <= vmax + 1e-12)
            );
        }
    }

    #[test]
    fn labels_have_the_digits_of_their_step() {
        let l = bar_labels(0.0, 8.7, 360.0, 14.0);
        let texts: Vec<&str> = l.iter().map(|x| x.1.as_str()).collect();
        assert_eq!(texts, ["0", "2", "4", "6", "8"]);
        let l = bar_labels(-3.2, 3.2, 360.0, 14.0);
        let texts: Vec<&str> = l.iter().map(|x| x.1.as_str()).collect();
        assert_eq!(texts, ["-3", "-2", "-1", "0", "1", "2", "3"]);
        let l = bar_labels(0.0, 0.0123, 400.0, 14.0);
        assert_eq!(l.last().map(|x| x.1.as_str()), Some("0.012"));
        // A short bar gets fewer labels, never touching ones.
        assert!(bar_labels(0.0, 8.7, 120.0, 14.0).len() < 5);
    }

    #[test]
    fn a_flat_or_tiny_bar_gets_one_label() {
        assert_eq!(bar_labels(2.0, 2.0, 300.0, 14.0), [(2.0, "2".to_string())]);
        assert_eq!(bar_labels(0.0, 1.0, 0.0, 14.0).len(), 1);
        assert!(bar_labels(f64::NAN, 1.0, 300.0, 14.0).is_empty());
    }
}
