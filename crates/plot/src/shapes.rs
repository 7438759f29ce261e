//! Tube shapes drawn to scale (outline polygons, tooth corners, measured points) beside a
//! chart such as Θ(F).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::Result;
use crate::chart::{Chart, Extras, draw_chart};
use crate::colour::palette;
use crate::output::{DrawResult, Figure, write};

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

/// Size of a figure of shapes beside a chart \[px\].
const SIZE: (u32, u32) = (1500, 700);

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
    let figure = ShapesAndCurve {
        title,
        shapes,
        guides,
        chart,
    };
    write(base, SIZE, &figure)
}

/// Shapes, guides and a chart of one figure.
struct ShapesAndCurve<'a> {
    title: &'a str,
    shapes: &'a [Shape],
    guides: &'a [(f64, String)],
    chart: &'a Chart,
}

impl Figure for ShapesAndCurve<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        draw_shapes_and_curve(root, self.title, self.shapes, self.guides, self.chart)
    }
}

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
    draw_chart(&right, chart, &Extras::default())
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::tests::tempdir;
    use crate::chart::{Series, Style};

    #[test]
    fn bounds_cover_every_point_and_default_when_empty() {
        let s = Shape {
            polygons: vec![vec![[0.0, -1.0], [2.0, 3.0]]],
            hollow_points: vec![[5.0, f64::NAN], [4.0, 0.0]],
            ..Shape::default()
        };
        assert_eq!(shape_bounds(&[s]), ([0.0, -1.0], [4.0, 3.0]));
        assert_eq!(shape_bounds(&[]), ([-1.0, -1.0], [1.0, 1.0]));
    }

    #[test]
    fn writes_svg_and_png_with_text() {
        let dir = tempdir("shapes");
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
