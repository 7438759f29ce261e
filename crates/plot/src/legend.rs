//! The legend of a chart: its entries, its size, where it goes (the corner of the plot
//! that holds no data, else outside to the right) and its drawing.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::output::DrawResult;

/// How an entry's sample is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Glyph {
    /// A short line.
    Line,
    /// A short line with a marker on it.
    LineMarker,
    /// A marker.
    Marker,
}

/// One line of a legend.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    /// Text.
    pub label: String,
    /// Colour of the sample.
    pub color: RGBColor,
    /// Sample drawn before the text.
    pub glyph: Glyph,
}

/// Where a legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Place {
    /// Inside the plot, upper right corner.
    UpperRight,
    /// Inside the plot, upper left corner.
    UpperLeft,
    /// Inside the plot, lower right corner.
    LowerRight,
    /// Inside the plot, lower left corner.
    LowerLeft,
    /// Beside the plot, to its right.
    Outside,
}

/// The corners in the order they are preferred when several are free.
const CORNERS: [Place; 4] = [
    Place::UpperRight,
    Place::UpperLeft,
    Place::LowerRight,
    Place::LowerLeft,
];

/// Font size of the legend text \[px\].
const FONT: u32 = 15;
/// Padding inside the legend box \[px\].
const PAD: u32 = 6;
/// Width of an entry's sample \[px\].
const SAMPLE: u32 = 22;
/// Gap between the sample and the text \[px\].
const SAMPLE_GAP: u32 = 6;
/// Height of one entry \[px\].
const ROW: u32 = 20;
/// Distance from the plot's edges to an inner legend, and from the plot to an outer one \[px\].
pub(crate) const GAP: u32 = 10;
/// Clearance kept around the legend box where no data may be (a marker's radius and a
/// little air) \[px\].
pub(crate) const CLEARANCE: u32 = 6;
/// Normalised length between samples traced along a line (1 = the plot's width or height).
const TRACE_STEP: f64 = 0.005;

/// The size of the legend of `entries` in pixels (width, height), as drawn on `area`.
pub(crate) fn size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(u32, u32), DrawingAreaErrorKind<DB::ErrorType>> {
    let font: TextStyle = ("sans-serif", FONT).into();
    let mut widest = 0;
    for e in entries {
        widest = widest.max(area.estimate_text_size(&e.label, &font)?.0);
    }
    Ok((
        2 * PAD + SAMPLE + SAMPLE_GAP + widest,
        2 * PAD + ROW * entries.len() as u32,
    ))
}

/// Where a legend of `size` goes so that it covers no data: the first corner (upper right,
/// upper left, lower right, lower left) whose box holds none of `points`, else outside.
///
/// `points` are in the plotted data coordinates of the axes `x` and `y` (after any
/// logarithm); `size` is the legend box with its clearance as a fraction of the plot's
/// width and height. Points that are not finite are ignored.
pub(crate) fn place(
    points: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
    size: (f64, f64),
) -> Place {
    let (sx, sy) = (x.1 - x.0, y.1 - y.0);
    let fits = size.0 < 1.0 && size.1 < 1.0;
    if !(sx.is_finite() && sy.is_finite() && sx > 0.0 && sy > 0.0 && fits) {
        return Place::Outside;
    }
    let normal = points
        .iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|p| ((p.0 - x.0) / sx, (p.1 - y.0) / sy));
    let mut count = [0usize; 4];
    for (u, v) in normal {
        let (left, right) = (u <= size.0, u >= 1.0 - size.0);
        let (low, high) = (v <= size.1, v >= 1.0 - size.1);
        let inside = (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v);
        if !inside {
            continue;
        }
        count[0] += usize::from(right && high);
        count[1] += usize::from(left && high);
        count[2] += usize::from(right && low);
        count[3] += usize::from(left && low);
    }
    CORNERS
        .iter()
        .zip(count)
        .find(|(_, n)| *n == 0)
        .map_or(Place::Outside, |(p, _)| *p)
}

/// Points along the polyline `line` at most [`TRACE_STEP`] of the plot apart (in the
/// axes' normalised units), so that a line through a corner counts there even between its
/// vertices; the vertices are kept.
pub(crate) fn trace(line: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<(f64, f64)> {
    let (sx, sy) = ((x.1 - x.0).abs().max(1e-300), (y.1 - y.0).abs().max(1e-300));
    let finite: Vec<(f64, f64)> = line
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let mut out = Vec::with_capacity(finite.len());
    for w in finite.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0) / sx).hypot((b.1 - a.1) / sy);
        // A segment longer than the whole plot is sampled as if it were clipped to it.
        let n = ((len.min(4.0) / TRACE_STEP).ceil() as usize).max(1);
        out.extend((0..n).map(|k| {
            let t = k as f64 / n as f64;
            (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
        }));
    }
    out.extend(finite.last().copied());
    out
}

/// The upper left pixel of a legend of `size` in the corner `place` of a plot of `plot`
/// pixels (relative to the plot); `None` for [`Place::Outside`].
pub(crate) fn corner_origin(
    place: Place,
    plot: (u32, u32),
    size: (u32, u32),
) -> Option<(i32, i32)> {
    let right = plot.0 as i32 - size.0 as i32 - GAP as i32;
    let low = plot.1 as i32 - size.1 as i32 - GAP as i32;
    let g = GAP as i32;
    match place {
        Place::UpperRight => Some((right, g)),
        Place::UpperLeft => Some((g, g)),
        Place::LowerRight => Some((right, low)),
        Place::LowerLeft => Some((g, low)),
        Place::Outside => None,
    }
}

/// Draw the legend of `entries` on `area` with its upper left corner at `origin` (pixels
/// relative to `area`).
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    origin: (i32, i32),
    entries: &[Entry],
) -> DrawResult<DB> {
    let (w, h) = size(area, entries)?;
    let (x0, y0) = origin;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w as i32, y0 + h as i32)],
        WHITE.mix(0.9).filled(),
    ))?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w as i32, y0 + h as i32)],
        BLACK.mix(0.3),
    ))?;
    let font = ("sans-serif", FONT)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (k, e) in entries.iter().enumerate() {
        let y = y0 + (PAD + ROW * k as u32 + ROW / 2) as i32;
        let xs = x0 + PAD as i32;
        let color = e.color;
        if matches!(e.glyph, Glyph::Line | Glyph::LineMarker) {
            area.draw(&PathElement::new(
                vec![(xs, y), (xs + SAMPLE as i32, y)],
                color.stroke_width(2),
            ))?;
        }
        if matches!(e.glyph, Glyph::Marker | Glyph::LineMarker) {
            area.draw(&Circle::new((xs + SAMPLE as i32 / 2, y), 4, color.filled()))?;
        }
        area.draw(&Text::new(
            e.label.clone(),
            (xs + (SAMPLE + SAMPLE_GAP) as i32, y),
            font.clone(),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const X: (f64, f64) = (0.0, 10.0);
    const Y: (f64, f64) = (0.0, 100.0);
    const BOX: (f64, f64) = (0.3, 0.2);

    #[test]
    fn an_empty_plot_takes_the_upper_right_corner() {
        assert_eq!(place(&[], X, Y, BOX), Place::UpperRight);
    }

    #[test]
    fn points_in_a_corner_send_the_legend_elsewhere() {
        // A rising curve fills the upper right and the lower left.
        let rising: Vec<(f64, f64)> = (0..=10).map(|k| (k as f64, 10.0 * k as f64)).collect();
        assert_eq!(place(&rising, X, Y, BOX), Place::UpperLeft);
        // One point in the upper right and one in the upper left: lower right.
        let top = [(9.5, 95.0), (0.5, 95.0)];
        assert_eq!(place(&top, X, Y, BOX), Place::LowerRight);
        // Only the lower left is free.
        let three = [(9.5, 95.0), (0.5, 95.0), (9.5, 5.0)];
        assert_eq!(place(&three, X, Y, BOX), Place::LowerLeft);
    }

    #[test]
    fn every_corner_occupied_puts_the_legend_outside() {
        let corners = [(9.5, 95.0), (0.5, 95.0), (9.5, 5.0), (0.5, 5.0)];
        assert_eq!(place(&corners, X, Y, BOX), Place::Outside);
        // A legend as large as the plot never fits inside.
        assert_eq!(place(&[], X, Y, (1.0, 0.1)), Place::Outside);
        assert_eq!(place(&[], (1.0, 1.0), Y, BOX), Place::Outside);
    }

    #[test]
    fn points_outside_the_box_or_not_finite_do_not_count() {
        // Just outside the upper right box (u < 0.7), and a NaN.
        let pts = [(6.9, 95.0), (f64::NAN, 99.0), (9.9, 70.0)];
        assert_eq!(place(&pts, X, Y, BOX), Place::UpperRight);
        // Placement works in the axes' own units: the same points on another scale.
        let scaled: Vec<(f64, f64)> = pts.iter().map(|p| (p.0 * 1e3, p.1 - 50.0)).collect();
        assert_eq!(
            place(&scaled, (0.0, 1e4), (-50.0, 50.0), BOX),
            Place::UpperRight
        );
    }

    #[test]
    fn a_line_through_a_corner_counts_between_its_vertices() {
        // Two vertices outside every corner box, the segment crossing the upper right one.
        let line = [(6.0, 100.0), (10.0, 70.0)];
        assert_eq!(place(&line, X, Y, BOX), Place::UpperRight);
        let traced = trace(&line, X, Y);
        assert_eq!(place(&traced, X, Y, BOX), Place::UpperLeft);
        assert_eq!(traced.first(), Some(&(6.0, 100.0)));
        assert_eq!(traced.last(), Some(&(10.0, 70.0)));
        assert!(trace(&[(1.0, 1.0)], X, Y).len() == 1);
    }

    #[test]
    fn corner_origins_keep_the_gap() {
        let plot = (800, 500);
        let size = (200, 60);
        assert_eq!(corner_origin(Place::UpperLeft, plot, size), Some((10, 10)));
        assert_eq!(
            corner_origin(Place::LowerRight, plot, size),
            Some((590, 430))
        );
        assert_eq!(corner_origin(Place::Outside, plot, size), None);
    }
}
