//! # sidenotch-plot
//!
//! Figures of side-notched tube instruments, written as SVG and PNG with an embedded
//! font (DejaVu Sans) so that they render the same on a bare machine:
//! - tube shapes (outline polygons, tooth corners) at several wire tensions, drawn to
//!   scale, beside a curve panel such as Θ(F) ([`shapes_and_curve`]);
//! - line/marker charts with error bars ([`chart`]).
//!
//! The crate knows nothing of the model: callers pass plain geometry in mm and series.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// What can go wrong while drawing or writing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The drawing backend failed (message from plotters).
    #[error("plot {path}: {message}")]
    Draw {
        /// The file being written.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

impl PlotError {
    /// True when the operating system refused a write (a full disk, permissions): the
    /// user's to fix (exit code 2); any other drawing failure is a bug (exit code 1).
    pub fn is_input_error(&self) -> bool {
        let PlotError::Draw { message, .. } = self;
        message.contains("os error") || message.starts_with("cannot write")
    }

    /// The cause without the file (the caller names the file the user knows).
    pub fn cause(&self) -> &str {
        let PlotError::Draw { message, .. } = self;
        message
    }
}

type Result<T> = std::result::Result<T, PlotError>;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // The embedded font is valid; a failure here would only lose text, not the plot.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// A colour from a perceptually ordered palette (viridis anchors), `x ∈ [0, 1]`.
pub fn palette(x: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 6] = [
        (68, 1, 84),
        (65, 68, 135),
        (42, 120, 142),
        (34, 168, 132),
        (122, 209, 81),
        (220, 200, 30),
    ];
    let x = if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = x * (ANCHORS.len() - 1) as f64;
    let i = (f.floor() as usize).min(ANCHORS.len() - 2);
    let w = f - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + w * (q as f64 - p as f64)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Distinct colours for series (loading, unloading, model, measured, …).
pub fn series_color(k: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(90, 90, 90),
    ];
    C[k % C.len()]
}

/// A tube shape at one load.
#[derive(Debug, Clone, Default)]
pub struct Shape {
    /// Legend text, e.g. `1.20 N`.
    pub label: String,
    /// Position in the palette, 0..1 (e.g. force / max force).
    pub shade: f64,
    /// Closed outline polygons \[mm\].
    pub polygons: Vec<Vec<[f64; 2]>>,
    /// Marked points (tooth corners) \[mm\].
    pub points: Vec<[f64; 2]>,
    /// Points drawn as hollow markers (e.g. measurements) \[mm\].
    pub hollow_points: Vec<[f64; 2]>,
    /// Dashed outline instead of a filled one.
    pub dashed: bool,
}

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

/// The files of a figure written under `base` (`base.svg`, `base.png`).
/// Write the SVG and the PNG of `base` atomically: `draw` renders into temporary files
/// beside the final ones (same extensions, for the encoders), which are renamed over the
/// final names only when both are complete; on failure they are removed. A reader never
/// sees a partial figure.
fn atomically(base: &Path, draw: impl FnOnce(&Path, &Path) -> Result<()>) -> Result<Vec<PathBuf>> {
    let (svg, png) = (base.with_extension("svg"), base.with_extension("png"));
    let stem = base
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "figure".into());
    let tmp =
        |ext: &str| base.with_file_name(format!(".{stem}.{}.partial.{ext}", std::process::id()));
    let (tsvg, tpng) = (tmp("svg"), tmp("png"));
    let cleanup = || {
        let _ = std::fs::remove_file(&tsvg);
        let _ = std::fs::remove_file(&tpng);
    };
    if let Err(e) = draw(&tsvg, &tpng) {
        cleanup();
        return Err(e);
    }
    for (t, f) in [(&tsvg, &svg), (&tpng, &png)] {
        if let Err(e) = std::fs::rename(t, f) {
            cleanup();
            return Err(PlotError::Draw {
                path: f.clone(),
                message: format!("cannot write: {e}"),
            });
        }
    }
    Ok(vec![svg, png])
}

/// The backend's error in one line (its `Display`, not a `Debug` dump).
fn draw_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::Draw {
        path: path.to_path_buf(),
        message: e
            .to_string()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" "),
    }
}

/// Tube shapes drawn to scale (left) beside a chart (right), as SVG and PNG.
/// Returns the files written.
pub fn shapes_and_curve(
    base: &Path,
    title: &str,
    shapes: &[Shape],
    chart: &Chart,
) -> Result<Vec<PathBuf>> {
    shapes_with_guides_and_curve(base, title, shapes, &[], chart)
}

/// [`shapes_and_curve`] with dashed horizontal guide lines across the shapes panel (e.g.
/// the walls of a lumen), each with its label.
pub fn shapes_with_guides_and_curve(
    base: &Path,
    title: &str,
    shapes: &[Shape],
    guides: &[(f64, String)],
    chart: &Chart,
) -> Result<Vec<PathBuf>> {
    register_font();
    let size = (1500, 700);
    atomically(base, |svg, png| {
        {
            let root = SVGBackend::new(svg, size).into_drawing_area();
            draw_shapes_and_curve(&root, title, shapes, guides, chart).map_err(draw_err(svg))?;
            root.present().map_err(draw_err(svg))?;
        }
        let root = BitMapBackend::new(png, size).into_drawing_area();
        draw_shapes_and_curve(&root, title, shapes, guides, chart).map_err(draw_err(png))?;
        root.present().map_err(draw_err(png))
    })
}

/// A single chart, as SVG and PNG. Returns the files written.
pub fn chart(base: &Path, chart: &Chart) -> Result<Vec<PathBuf>> {
    register_font();
    let size = (900, 600);
    atomically(base, |svg, png| {
        {
            let root = SVGBackend::new(svg, size).into_drawing_area();
            root.fill(&WHITE).map_err(draw_err(svg))?;
            draw_chart(&root, chart).map_err(draw_err(svg))?;
            root.present().map_err(draw_err(svg))?;
        }
        let root = BitMapBackend::new(png, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err(png))?;
        draw_chart(&root, chart).map_err(draw_err(png))?;
        root.present().map_err(draw_err(png))
    })
}

/// A map of values over a grid (e.g. residual per notch × tension), one panel per entry.
#[derive(Debug, Clone, Default)]
pub struct Heatmap {
    /// Panel caption.
    pub title: String,
    /// Column labels (e.g. tensions).
    pub columns: Vec<String>,
    /// Row labels (e.g. notches).
    pub rows: Vec<String>,
    /// `values[row][column]`; `None` = not measured.
    pub values: Vec<Vec<Option<f64>>>,
    /// Label of the column axis (e.g. `tension [N]`).
    pub x_desc: String,
}

/// A diverging colour, `x ∈ [−1, 1]`: blue below zero, white at zero, red above.
pub fn diverging(x: f64) -> RGBColor {
    let x = if x.is_finite() {
        x.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let (end, w) = if x < 0.0 {
        ((33.0, 102.0, 172.0), -x)
    } else {
        ((178.0, 24.0, 43.0), x)
    };
    let mix = |e: f64| (247.0 + w * (e - 247.0)).round() as u8;
    RGBColor(mix(end.0), mix(end.1), mix(end.2))
}

/// Heatmaps side by side on one colour scale, as SVG and PNG. Returns the files written.
pub fn heatmaps(base: &Path, title: &str, unit: &str, maps: &[Heatmap]) -> Result<Vec<PathBuf>> {
    register_font();
    let size = (500 * maps.len().max(1) as u32 + 120, 520);
    atomically(base, |svg, png| {
        {
            let root = SVGBackend::new(svg, size).into_drawing_area();
            draw_heatmaps(&root, title, unit, maps).map_err(draw_err(svg))?;
            root.present().map_err(draw_err(svg))?;
        }
        let root = BitMapBackend::new(png, size).into_drawing_area();
        draw_heatmaps(&root, title, unit, maps).map_err(draw_err(png))?;
        root.present().map_err(draw_err(png))
    })
}

fn draw_heatmaps<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    unit: &str,
    maps: &[Heatmap],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 24))?;
    let finite = || {
        maps.iter()
            .flat_map(|m| m.values.iter().flatten().flatten())
            .copied()
            .filter(|v| v.is_finite())
    };
    // Signed values get a diverging scale symmetric about zero.
    let signed = finite().any(|v| v < 0.0);
    let vmax = finite().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-12);
    let vmin = if signed { -vmax } else { 0.0 };
    let colour = |v: f64| {
        if signed {
            diverging(v / vmax)
        } else {
            palette(v / vmax)
        }
    };
    let (w, _) = root.dim_in_pixel();
    let (panels, bar) = root.split_horizontally(w - 170);
    let areas = panels.split_evenly((1, maps.len().max(1)));
    for (area, m) in areas.iter().zip(maps) {
        let (nc, nr) = (m.columns.len().max(1), m.rows.len().max(1));
        let mut chart = ChartBuilder::on(area)
            .caption(&m.title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5..nc as f64 - 0.5, -0.5..nr as f64 - 0.5)?;
        let cols = m.columns.clone();
        let rows = m.rows.clone();
        // Cells are centred on integers; label only those.
        // At most ~10 labels per axis.
        let at = |v: f64, labels: &[String]| {
            let k = v.round();
            let stride = labels.len().div_ceil(10).max(1);
            if (v - k).abs() < 1e-6 && k >= 0.0 && (k as usize).is_multiple_of(stride) {
                labels.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(nc + 1)
            .y_labels(nr + 1)
            .x_label_formatter(&|x| at(*x, &cols))
            .y_label_formatter(&|y| at(*y, &rows))
            .label_style(("sans-serif", 13))
            .x_desc(m.x_desc.as_str())
            .draw()?;
        for (r, row) in m.values.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                let style = match v {
                    Some(v) if v.is_finite() => colour(*v).filled(),
                    _ => RGBColor(235, 235, 235).filled(),
                };
                chart.draw_series(std::iter::once(Rectangle::new(
                    [
                        (c as f64 - 0.5, r as f64 - 0.5),
                        (c as f64 + 0.5, r as f64 + 0.5),
                    ],
                    style,
                )))?;
            }
        }
    }
    // Colour bar.
    let mut cb = ChartBuilder::on(&bar)
        .margin(20)
        .margin_right(70)
        .margin_top(40)
        .margin_bottom(60)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, vmin..vmax)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(unit)
        .label_style(("sans-serif", 13))
        .draw()?;
    let steps = 60;
    cb.draw_series((0..steps).map(|k| {
        let at = |k: f64| vmin + (vmax - vmin) * k / steps as f64;
        let (a, b) = (at(k as f64), at(k as f64 + 1.0));
        Rectangle::new([(0.0, a), (1.0, b)], colour(0.5 * (a + b)).filled())
    }))?;
    Ok(())
}

type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_shapes_and_curve<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    shapes: &[Shape],
    guides: &[(f64, String)],
    chart: &Chart,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 26))?;
    let (left, right) = root.split_horizontally(root.dim_in_pixel().0 * 55 / 100);
    draw_shapes(&left, shapes, guides)?;
    draw_chart(&right, chart)
}

/// Bounds of every drawn point, padded.
fn shape_bounds(shapes: &[Shape]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let all = shapes.iter().flat_map(|s| {
        s.polygons
            .iter()
            .flatten()
            .chain(s.points.iter())
            .chain(s.hollow_points.iter())
    });
    for p in all {
        if p[0].is_finite() && p[1].is_finite() {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    if !lo[0].is_finite() {
        return ([-1.0, -1.0], [1.0, 1.0]);
    }
    (lo, hi)
}

fn draw_shapes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    shapes: &[Shape],
    guides: &[(f64, String)],
) -> DrawResult<DB> {
    let (mut lo, mut hi) = shape_bounds(shapes);
    for (y, _) in guides {
        if y.is_finite() {
            lo[1] = lo[1].min(*y);
            hi[1] = hi[1].max(*y);
        }
    }
    // Equal scale on both axes: widen the shorter span to the panel's aspect.
    let (w, h) = area.dim_in_pixel();
    let (plot_w, plot_h) = (w as f64 - 90.0, h as f64 - 110.0);
    let pad = 0.06 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0);
    for k in 0..2 {
        lo[k] -= pad;
        hi[k] += pad;
    }
    // Room above the shapes for the legend.
    if shapes.iter().any(|s| !s.label.is_empty()) {
        hi[1] += 0.05 * (hi[1] - lo[1]) * shapes.len().min(12) as f64;
    }
    let (sx, sy) = (hi[0] - lo[0], hi[1] - lo[1]);
    if sx / plot_w > sy / plot_h {
        let extra = sx / plot_w * plot_h - sy;
        lo[1] -= extra / 2.0;
        hi[1] += extra / 2.0;
    } else {
        let extra = sy / plot_h * plot_w - sx;
        lo[0] -= extra / 2.0;
        hi[0] += extra / 2.0;
    }
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(lo[0]..hi[0], lo[1]..hi[1])?;
    chart
        .configure_mesh()
        .x_desc("x [mm] (base frame)")
        .y_desc("y [mm]")
        .light_line_style(WHITE.mix(0.0))
        .label_style(("sans-serif", 16))
        .draw()?;
    for (y, label) in guides {
        let style = BLACK.mix(0.55).stroke_width(2);
        // Dashed: short segments across the panel.
        let n = 60;
        let dx = (hi[0] - lo[0]) / n as f64;
        chart.draw_series((0..n).step_by(2).map(|k| {
            let x = lo[0] + k as f64 * dx;
            PathElement::new(vec![(x, *y), (x + dx, *y)], style)
        }))?;
        if !label.is_empty() {
            chart.draw_series(std::iter::once(Text::new(
                label.clone(),
                (lo[0] + 0.02 * (hi[0] - lo[0]), *y + 0.012 * (hi[1] - lo[1])),
                ("sans-serif", 14).into_font().color(&BLACK.mix(0.7)),
            )))?;
        }
    }
    for s in shapes {
        let color = palette(s.shade);
        let mut first = true;
        for poly in &s.polygons {
            let mut pts: Vec<(f64, f64)> = poly.iter().map(|p| (p[0], p[1])).collect();
            if let Some(p0) = pts.first().copied() {
                pts.push(p0);
            }
            if s.dashed {
                chart.draw_series(std::iter::once(PathElement::new(
                    pts,
                    color.stroke_width(1),
                )))?;
            } else {
                chart.draw_series(std::iter::once(Polygon::new(
                    pts.clone(),
                    color.mix(0.25).filled(),
                )))?;
                let series = chart.draw_series(std::iter::once(PathElement::new(
                    pts,
                    color.stroke_width(1),
                )))?;
                if first && !s.label.is_empty() {
                    series.label(s.label.clone()).legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 16, y + 5)], color.mix(0.6).filled())
                    });
                    first = false;
                }
            }
        }
        chart.draw_series(
            s.points
                .iter()
                .map(|p| Circle::new((p[0], p[1]), 3, color.filled())),
        )?;
        chart.draw_series(
            s.hollow_points
                .iter()
                .map(|p| Circle::new((p[0], p[1]), 5, BLACK.stroke_width(1))),
        )?;
    }
    if shapes.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 15))
            .draw()?;
    }
    Ok(())
}

/// The chart with its y values replaced by log10 (for a logarithmic axis).
fn logged(c: &Chart) -> Chart {
    let mut c = c.clone();
    for s in &mut c.series {
        s.points = s
            .points
            .iter()
            .map(|&(x, y)| (x, if y > 0.0 { y.log10() } else { f64::NAN }))
            .collect();
        s.error = None;
    }
    c
}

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

/// A linear tick label: at most 6 decimals, trailing zeros trimmed (the mesh's tick values
/// carry rounding, e.g. 0.49999999999999994).
fn tick(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn draw_chart<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, c: &Chart) -> DrawResult<DB> {
    let owned;
    let c = if c.y_log {
        owned = logged(c);
        &owned
    } else {
        c
    };
    let ((x0, x1), (y0, y1)) = series_range(c);
    let y_log = c.y_log;
    let y_fmt = move |v: &f64| {
        if y_log {
            let x = 10f64.powf(*v);
            let digits = (2 - x.log10().floor() as i32).clamp(0, 6) as usize;
            format!("{x:.digits$}")
        } else {
            tick(*v)
        }
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&c.title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .y_label_formatter(&y_fmt)
        .label_style(("sans-serif", 16))
        .draw()?;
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
                ("sans-serif", 13).into_font().color(&BLACK.mix(0.6)),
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
                ("sans-serif", 13).into_font().color(&BLACK.mix(0.6)),
            )))?;
        }
    }
    for s in &c.series {
        let color = series_color(s.color);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        if let Some(err) = &s.error {
            chart.draw_series(
                s.points
                    .iter()
                    .zip(err)
                    .filter(|(p, e)| p.1.is_finite() && e.is_finite())
                    .map(|(&(x, y), &e)| {
                        ErrorBar::new_vertical(x, y - e, y, y + e, color.stroke_width(1), 6)
                    }),
            )?;
        }
        let mut legend_done = false;
        if matches!(s.style, Style::Line | Style::LineMarkers) {
            let series = chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?;
            if !s.label.is_empty() {
                series.label(s.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
                legend_done = true;
            }
        }
        if matches!(s.style, Style::Markers | Style::LineMarkers) {
            let series = chart.draw_series(
                pts.iter()
                    .map(|&(x, y)| Circle::new((x, y), 4, color.filled())),
            )?;
            if !legend_done && !s.label.is_empty() {
                series
                    .label(s.label.clone())
                    .legend(move |(x, y)| Circle::new((x + 8, y), 4, color.filled()));
            }
        }
    }
    if c.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(if c.y_log {
                SeriesLabelPosition::UpperRight
            } else {
                SeriesLabelPosition::LowerRight
            })
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 15))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn linear_ticks_are_short() {
        assert_eq!(super::tick(0.49999999999999994), "0.5");
        assert_eq!(super::tick(0.15000000000000002), "0.15");
        assert_eq!(super::tick(-1e-17), "0");
        assert_eq!(super::tick(120.0), "120");
    }

    use super::*;

    #[test]
    fn palette_runs_from_dark_to_light() {
        let (a, b) = (palette(0.0), palette(1.0));
        assert_eq!((a.0, a.1, a.2), (68, 1, 84));
        assert_eq!((b.0, b.1, b.2), (220, 200, 30));
        let m = palette(f64::NAN);
        assert_eq!((m.0, m.1, m.2), (68, 1, 84));
    }

    #[test]
    fn writes_svg_and_png_with_text() {
        let dir = std::env::temp_dir().join(format!("sidenotch-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let shapes = vec![Shape {
            label: "1.0 N".into(),
            shade: 0.5,
            polygons: vec![vec![[0.0, 0.0], [1.0, 0.0], [1.0, 2.3], [0.0, 2.3]]],
            points: vec![[1.0, 2.3]],
            ..Shape::default()
        }];
        let chart = Chart {
            title: "Θ(F)".into(),
            x_label: "F_t [N]".into(),
            y_label: "Θ [deg]".into(),
            series: vec![Series {
                label: "load".into(),
                points: vec![(0.0, 0.0), (1.0, 90.0)],
                error: Some(vec![1.0, 2.0]),
                style: Style::LineMarkers,
                color: 0,
            }],
            vlines: vec![(0.5, "snap".into())],
            y_log: false,
            hlines: vec![(0.3, "limit".into())],
        };
        let files = shapes_and_curve(&dir.join("fig"), "test figure", &shapes, &chart).unwrap();
        assert_eq!(files.len(), 2);
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        assert!(svg.contains("test figure") && svg.contains("load"));
        let png = std::fs::read(&files[1]).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        std::fs::remove_dir_all(&dir).ok();
    }
}
