//! Line and marker charts: axes (linear, logarithmic, or named steps), series with error
//! bars, marker lines, and a legend placed where it covers no data.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::Result;
use crate::colour::series_color;
use crate::legend::{self, Entry, Glyph, Place};
use crate::output::{DrawResult, Figure, write};
use crate::ticks::{self, LINEAR_TICKS, TickedAxis, Ticks};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// A line through the points.
    #[default]
    Line,
    /// Markers only.
    Markers,
    /// Both.
    LineMarkers,
}

/// One series of a chart.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Half-width of a vertical error bar at every point (same length as `points`), if any.
    pub error: Option<Vec<f64>>,
    /// Drawing style.
    pub style: Style,
    /// Colour index ([`series_color`]).
    pub color: usize,
}

impl Series {
    /// The points with both coordinates finite (the ones drawn).
    fn finite_points(&self) -> Vec<(f64, f64)> {
        self.points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect()
    }
}

/// A chart: axes and series.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Caption.
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// Series.
    pub series: Vec<Series>,
    /// Vertical marker lines (e.g. snap-through forces) with their labels.
    pub vlines: Vec<(f64, String)>,
    /// Horizontal marker lines (e.g. a target angle, a limit) with their labels.
    pub hlines: Vec<(f64, String)>,
    /// Logarithmic y axis (positive values only; others are left out).
    pub y_log: bool,
}

/// Size of a figure of one chart \[px\].
const SIZE: (u32, u32) = (900, 600);
/// Margin around the axes \[px\].
const MARGIN: u32 = 15;
/// Height of the x tick labels and description \[px\].
const X_LABEL_AREA: u32 = 45;
/// Width of the y tick labels and description \[px\].
const Y_LABEL_AREA: u32 = 60;
/// Font size of tick labels \[px\].
const LABEL_FONT: u32 = 16;
/// Font size of the caption \[px\].
const CAPTION_FONT: u32 = 20;
/// Font size of marker-line labels and notes \[px\].
const NOTE_FONT: u32 = 13;
/// Distance from the x axis to the first row of step names \[px\].
const STEP_LABEL_OFFSET: i32 = 8;

/// A single chart, as SVG and PNG. Returns the files written.
pub fn chart(base: &Path, chart: &Chart) -> Result<Vec<PathBuf>> {
    write(base, SIZE, &Single(chart, Extras::default()))
}

/// A chart alone on a white figure.
pub(crate) struct Single<'a>(pub &'a Chart, pub Extras);

impl Figure for Single<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        draw_chart(root, self.0, &self.1)
    }
}

/// A text beside a data point, to its right.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Note {
    /// The point, in data coordinates (before any logarithm).
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Below the point instead of above it.
    pub below: bool,
}

/// Distance of a note from its point, right and up (or down) \[px\].
const NOTE_OFFSET: (i32, i32) = (7, 4);

/// What a chart may draw beyond its [`Chart`].
#[derive(Debug, Clone, Default)]
pub(crate) struct Extras {
    /// Names of the x positions 0, 1, …, n − 1: the x axis is these steps, one tick and
    /// one label each, instead of a number line.
    pub steps: Option<Vec<String>>,
    /// Texts beside data points, in data coordinates (before any logarithm).
    pub notes: Vec<Note>,
}

/// The chart with its y values (series, marker lines, `notes`) replaced by log10, for a
/// logarithmic axis; values that are not positive are left out.
fn logged(c: &Chart, notes: &[Note]) -> (Chart, Vec<Note>) {
    let log = |y: f64| if y > 0.0 { y.log10() } else { f64::NAN };
    let mut c = c.clone();
    for s in &mut c.series {
        s.points = s.points.iter().map(|&(x, y)| (x, log(y))).collect();
        s.error = None;
    }
    c.hlines = c
        .hlines
        .iter()
        .filter(|(y, _)| *y > 0.0)
        .map(|(y, l)| (y.log10(), l.clone()))
        .collect();
    let notes = notes
        .iter()
        .map(|n| Note {
            at: (n.at.0, log(n.at.1)),
            ..n.clone()
        })
        .collect();
    (c, notes)
}

/// The padded x and y ranges of every finite point (with its error bar) and horizontal
/// marker line.
fn series_range(chart: &Chart) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &chart.series {
        for (i, &(px, py)) in s.points.iter().enumerate() {
            if !(px.is_finite() && py.is_finite()) {
                continue;
            }
            let e = s
                .error
                .as_ref()
                .and_then(|e| e.get(i))
                .copied()
                .filter(|e| e.is_finite())
                .unwrap_or(0.0);
            x = (x.0.min(px), x.1.max(px));
            y = (y.0.min(py - e), y.1.max(py + e));
        }
    }
    if !x.0.is_finite() {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    for (v, _) in &chart.hlines {
        if v.is_finite() {
            y = (y.0.min(*v), y.1.max(*v));
        }
    }
    let pad = |r: (f64, f64)| {
        let span = (r.1 - r.0).abs().max(1e-9);
        (r.0 - 0.04 * span, r.1 + 0.06 * span)
    };
    (pad(x), pad(y))
}

/// The legend entries of the labelled series.
fn entries(c: &Chart) -> Vec<Entry> {
    c.series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| Entry {
            label: s.label.clone(),
            color: series_color(s.color),
            glyph: match s.style {
                Style::Line => Glyph::Line,
                Style::Markers => Glyph::Marker,
                Style::LineMarkers => Glyph::LineMarker,
            },
        })
        .collect()
}

/// Everything drawn inside the plot, as points in plotted data coordinates: markers,
/// error-bar ends, lines traced along their length, marker lines and the extent of their
/// labels and of the notes. `plot` is the plot's size in pixels (to size the texts).
fn marks(
    c: &Chart,
    notes: &[Note],
    x: (f64, f64),
    y: (f64, f64),
    plot: (f64, f64),
) -> Vec<(f64, f64)> {
    let (sx, sy) = (x.1 - x.0, y.1 - y.0);
    // A text from `at`, `dx`, `dy` pixels on, as its two ends (a rough width per glyph).
    let text = |at: (f64, f64), s: &str, dx: f64, dy: f64| {
        let w = 0.6 * NOTE_FONT as f64 * s.chars().count() as f64;
        let (ux, uy) = (sx / plot.0.max(1.0), sy / plot.1.max(1.0));
        legend::trace(
            &[
                (at.0 + dx * ux, at.1 + dy * uy),
                (at.0 + (dx + w) * ux, at.1 + dy * uy),
            ],
            x,
            y,
        )
    };
    let mut m = Vec::new();
    for s in &c.series {
        let pts = s.finite_points();
        if matches!(s.style, Style::Line | Style::LineMarkers) {
            m.extend(legend::trace(&pts, x, y));
        } else {
            m.extend(&pts);
        }
        if let Some(err) = &s.error {
            for (&(px, py), e) in s.points.iter().zip(err) {
                m.extend([(px, py - e), (px, py + e)]);
            }
        }
    }
    for (v, label) in &c.hlines {
        m.extend(legend::trace(&[(x.0, *v), (x.1, *v)], x, y));
        if !label.is_empty() {
            m.extend(text((x.0 + 0.02 * sx, *v + 0.015 * sy), label, 0.0, 8.0));
        }
    }
    for (v, label) in &c.vlines {
        m.extend(legend::trace(&[(*v, y.0), (*v, y.1)], x, y));
        if !label.is_empty() {
            m.extend(text((*v, y.1 - 0.03 * sy), label, 0.0, 0.0));
        }
    }
    for n in notes {
        let (dx, dy) = (
            NOTE_OFFSET.0 as f64,
            NOTE_OFFSET.1 as f64 + NOTE_FONT as f64 / 2.0,
        );
        m.extend(text(n.at, &n.text, dx, if n.below { -dy } else { dy }));
    }
    m
}

/// `s` shortened with an ellipsis until it is at most `max_px` wide in `font` on `area`.
fn fit_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &str,
    font: &TextStyle,
    max_px: u32,
) -> std::result::Result<String, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chars: Vec<char> = s.chars().collect();
    let mut out = s.to_string();
    while area.estimate_text_size(&out, font)?.0 > max_px && chars.len() > 1 {
        chars.pop();
        out = chars.iter().collect::<String>() + "…";
    }
    Ok(out)
}

/// How many rows the step names take under a plot `plot_w` pixels wide: one when the
/// widest fits its step, else two (alternate names one row down).
fn step_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    steps: &[String],
    plot_w: u32,
) -> std::result::Result<u32, DrawingAreaErrorKind<DB::ErrorType>> {
    let font: TextStyle = ("sans-serif", LABEL_FONT).into();
    let slot = plot_w / steps.len().max(1) as u32;
    let mut widest = 0;
    for s in steps {
        widest = widest.max(area.estimate_text_size(s, &font)?.0);
    }
    Ok(if widest + 8 <= slot { 1 } else { 2 })
}

/// Draw the chart `c` (with `extras`) on `area`.
pub(crate) fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &Chart,
    extras: &Extras,
) -> DrawResult<DB> {
    let (owned, notes);
    let c = if c.y_log {
        (owned, notes) = logged(c, &extras.notes);
        &owned
    } else {
        notes = extras.notes.clone();
        c
    };
    let ((mut x0, mut x1), (y0, y1)) = series_range(c);
    let x_ticks = match &extras.steps {
        Some(steps) => {
            (x0, x1) = (-0.5, steps.len().max(1) as f64 - 0.5);
            Ticks {
                major: (0..steps.len()).map(|k| k as f64).collect(),
                minor: Vec::new(),
            }
        }
        None => ticks::linear_ticks(x0, x1, LINEAR_TICKS),
    };
    let y_ticks = if c.y_log {
        let t = ticks::log_ticks(10f64.powf(y0), 10f64.powf(y1));
        Ticks {
            major: t.major.iter().map(|v| v.log10()).collect(),
            minor: t.minor.iter().map(|v| v.log10()).collect(),
        }
    } else {
        ticks::linear_ticks(y0, y1, LINEAR_TICKS)
    };
    // Margins first, then the caption, as plotters lays out a chart.
    let m = MARGIN as i32;
    let area = area.margin(m, m, m, m);
    let area = if c.title.is_empty() {
        area
    } else {
        area.titled(&c.title, ("sans-serif", CAPTION_FONT))?
    };
    let (w, h) = area.dim_in_pixel();
    let plot_w = w.saturating_sub(Y_LABEL_AREA).max(1);
    let mut rows = match &extras.steps {
        Some(steps) => step_rows(&area, steps, plot_w)?,
        None => 1,
    };
    let x_area = |rows: u32| X_LABEL_AREA + (rows - 1) * (LABEL_FONT + 4);
    let plot_h = h.saturating_sub(x_area(rows)).max(1);
    // The legend: in the first corner that holds no data, else beside the plot.
    let legend = entries(c);
    let placed = if legend.is_empty() {
        None
    } else {
        let (lw, lh) = legend::size(&area, &legend)?;
        let room = legend::GAP + legend::CLEARANCE;
        let frac = (
            (lw + room) as f64 / plot_w as f64,
            (lh + room) as f64 / plot_h as f64,
        );
        let m = marks(
            c,
            &notes,
            (x0, x1),
            (y0, y1),
            (plot_w as f64, plot_h as f64),
        );
        Some((legend::place(&m, (x0, x1), (y0, y1), frac), (lw, lh)))
    };
    let (chart_area, side) = match placed {
        Some((Place::Outside, (lw, _))) => {
            let (a, b) = area.split_horizontally(w.saturating_sub(lw + 2 * legend::GAP));
            if let Some(steps) = &extras.steps {
                let narrower = a.dim_in_pixel().0.saturating_sub(Y_LABEL_AREA);
                rows = step_rows(&a, steps, narrower.max(1))?;
            }
            (a, Some(b))
        }
        _ => (area.clone(), None),
    };
    let mut chart = ChartBuilder::on(&chart_area)
        .x_label_area_size(x_area(rows))
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(
            TickedAxis::new(x0, x1, x_ticks),
            TickedAxis::new(y0, y1, y_ticks),
        )?;
    let by_steps = extras.steps.is_some();
    let y_log = c.y_log;
    let x_fmt = move |v: &f64| {
        if by_steps {
            String::new()
        } else {
            ticks::tick(*v)
        }
    };
    let y_fmt = move |v: &f64| {
        if y_log {
            ticks::log_label(10f64.powf(*v))
        } else {
            ticks::tick(*v)
        }
    };
    chart
        .configure_mesh()
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", LABEL_FONT))
        .draw()?;
    if let Some(steps) = &extras.steps {
        // One name under each step, alternate names one row down when they do not fit.
        let base = chart_area.get_base_pixel();
        let slot = chart.plotting_area().dim_in_pixel().0 / steps.len().max(1) as u32;
        let font: TextStyle = ("sans-serif", LABEL_FONT).into();
        let width = if rows > 1 { 2 * slot } else { slot }.saturating_sub(8);
        for (k, name) in steps.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(k as f64, y0));
            let row = if rows > 1 { (k % 2) as i32 } else { 0 };
            let at = (
                px - base.0,
                py - base.1 + STEP_LABEL_OFFSET + row * (LABEL_FONT as i32 + 4),
            );
            let text = fit_text(&chart_area, name, &font, width)?;
            chart_area.draw(&Text::new(
                text,
                at,
                font.color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top)),
            ))?;
        }
    }
    let note_font = ("sans-serif", NOTE_FONT).into_font().color(&BLACK.mix(0.6));
    for (x, label) in &c.vlines {
        let style = BLACK.mix(0.35).stroke_width(1);
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(*x, y0), (*x, y1)],
            style,
        )))?;
        if !label.is_empty() {
            chart.draw_series(std::iter::once(Text::new(
                label.clone(),
                (*x, y1 - 0.03 * (y1 - y0)),
                note_font.clone(),
            )))?;
        }
    }
    for (y, label) in &c.hlines {
        let style = BLACK.mix(0.35).stroke_width(1);
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(x0, *y), (x1, *y)],
            style,
        )))?;
        if !label.is_empty() {
            chart.draw_series(std::iter::once(Text::new(
                label.clone(),
                (x0 + 0.02 * (x1 - x0), *y + 0.015 * (y1 - y0)),
                note_font.clone(),
            )))?;
        }
    }
    for s in &c.series {
        let color = series_color(s.color);
        let pts = s.finite_points();
        if let Some(err) = &s.error {
            chart.draw_series(
                s.points
                    .iter()
                    .zip(err)
                    .filter(|(p, e)| p.0.is_finite() && p.1.is_finite() && e.is_finite())
                    .map(|(&(x, y), &e)| {
                        ErrorBar::new_vertical(x, y - e, y, y + e, color.stroke_width(1), 6)
                    }),
            )?;
        }
        if matches!(s.style, Style::Line | Style::LineMarkers) {
            chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?;
        }
        if matches!(s.style, Style::Markers | Style::LineMarkers) {
            chart.draw_series(
                pts.iter()
                    .map(|&(x, y)| Circle::new((x, y), 4, color.filled())),
            )?;
        }
    }
    let note_style = ("sans-serif", NOTE_FONT).into_font().color(&BLACK.mix(0.8));
    chart.draw_series(
        notes
            .iter()
            .filter(|n| n.at.0.is_finite() && n.at.1.is_finite())
            .map(|n| {
                let (dx, dy) = NOTE_OFFSET;
                let (dy, v) = if n.below {
                    (dy, VPos::Top)
                } else {
                    (-dy, VPos::Bottom)
                };
                let style = note_style.clone().pos(Pos::new(HPos::Left, v));
                EmptyElement::at(n.at) + Text::new(n.text.clone(), (dx, dy), style)
            }),
    )?;
    match (placed, side) {
        (Some((Place::Outside, _)), Some(side)) => {
            let top = chart.plotting_area().get_base_pixel().1 - side.get_base_pixel().1;
            legend::draw(&side, (legend::GAP as i32, top), &legend)?;
        }
        (Some((place, size)), _) => {
            let plot = chart.plotting_area().strip_coord_spec();
            if let Some(at) = legend::corner_origin(place, plot.dim_in_pixel(), size) {
                legend::draw(&plot, at, &legend)?;
            }
        }
        (None, _) => {}
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn rising() -> Chart {
        Chart {
            series: vec![Series {
                label: "rising".into(),
                points: (0..=10).map(|k| (k as f64, k as f64)).collect(),
                ..Series::default()
            }],
            ..Chart::default()
        }
    }

    #[test]
    fn ranges_cover_points_error_bars_and_marker_lines() {
        let mut c = rising();
        c.series[0].error = Some(vec![1.0; 11]);
        c.hlines = vec![(20.0, "limit".into())];
        let ((x0, x1), (y0, y1)) = series_range(&c);
        assert!(x0 < 0.0 && x1 > 10.0);
        assert!(y0 < -1.0 && y1 > 20.0);
        assert_eq!(series_range(&Chart::default()), ((0.0, 1.0), (0.0, 1.0)));
    }

    #[test]
    fn logarithmic_charts_take_the_log_of_lines_and_notes_too() {
        let mut c = rising();
        c.y_log = true;
        c.hlines = vec![(100.0, "a".into()), (-1.0, "b".into())];
        let note = Note {
            at: (1.0, 0.01),
            text: "n".into(),
            below: false,
        };
        let (l, notes) = logged(&c, &[note]);
        assert!(l.series[0].points[0].1.is_nan(), "log of 0 is left out");
        assert!((l.series[0].points[10].1 - 1.0).abs() < 1e-12);
        assert_eq!(l.hlines.len(), 1);
        assert!((l.hlines[0].0 - 2.0).abs() < 1e-12);
        assert!((notes[0].at.1 + 2.0).abs() < 1e-12);
    }

    #[test]
    fn marks_follow_lines_and_marker_lines() {
        let mut c = rising();
        c.vlines = vec![(5.0, String::new())];
        let m = marks(&c, &[], (0.0, 10.0), (0.0, 10.0), (800.0, 500.0));
        // The line is traced between its vertices; the marker line runs bottom to top.
        assert!(m.len() > 200);
        assert!(m.iter().any(|p| (p.0 - 5.0).abs() < 1e-12 && p.1 > 9.9));
        assert!(m.iter().any(|p| (p.0 - 5.0).abs() < 1e-12 && p.1 < 0.1));
        assert_eq!(
            legend::place(&m, (0.0, 10.0), (0.0, 10.0), (0.3, 0.2)),
            Place::UpperLeft
        );
    }

    #[test]
    fn chart_svg_has_its_labels_and_a_legend() {
        let dir = tempdir("chart");
        let files = chart(&dir.join("c"), &rising()).unwrap();
        let t = texts(&std::fs::read_to_string(&files[0]).unwrap());
        let has = |s: &str| t.iter().any(|x| x == s);
        assert!(has("rising"), "legend entry: {t:?}");
        assert!(has("10") && has("2") && has("0") && !has("2.5"), "{t:?}");
        std::fs::remove_dir_all(&dir).ok();
    }

    /// The texts of an SVG, in order, without the white space around them.
    pub(crate) fn texts(svg: &str) -> Vec<String> {
        svg.split("<text")
            .skip(1)
            .filter_map(|t| {
                let start = t.find('>')? + 1;
                let end = t.find("</text>")?;
                Some(t[start..end].trim().to_string())
            })
            .collect()
    }

    /// A fresh folder for a test's figures.
    pub(crate) fn tempdir(name: &str) -> std::path::PathBuf {
        let dir =
            std::env::temp_dir().join(format!("sidenotch-plot-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }
}
