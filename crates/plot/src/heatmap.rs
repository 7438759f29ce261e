//! Maps of values over a grid (e.g. a residual per notch × tension), side by side on one
//! colour scale with its colour bar.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::Result;
use crate::colour::{diverging, palette};
use crate::colour_bar;
use crate::output::{DrawResult, Figure, write};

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

/// Most labels on an axis of a map; beyond, every n-th row or column is labelled.
const MAX_AXIS_LABELS: usize = 10;
/// Width of the colour bar's column on the right \[px\].
const BAR_COLUMN: u32 = 170;

/// Heatmaps side by side on one colour scale, as SVG and PNG. Returns the files written.
pub fn heatmaps(base: &Path, title: &str, unit: &str, maps: &[Heatmap]) -> Result<Vec<PathBuf>> {
    let size = (500 * maps.len().max(1) as u32 + 120, 520);
    write(base, size, &Maps { title, unit, maps })
}

/// The maps of one figure.
struct Maps<'a> {
    title: &'a str,
    unit: &'a str,
    maps: &'a [Heatmap],
}

impl Figure for Maps<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        draw_heatmaps(root, self.title, self.unit, self.maps)
    }
}

/// The label of the cell axis at `v` (cells are centred on integers): the cell's label on
/// every `stride`-th cell, else nothing.
fn cell_label(v: f64, labels: &[String]) -> String {
    let k = v.round();
    let stride = labels.len().div_ceil(MAX_AXIS_LABELS).max(1);
    if (v - k).abs() < 1e-6 && k >= 0.0 && (k as usize).is_multiple_of(stride) {
        labels.get(k as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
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
    let colour = move |v: f64| {
        if signed {
            diverging(v / vmax)
        } else {
            palette(v / vmax)
        }
    };
    let (w, _) = root.dim_in_pixel();
    let (panels, bar) = root.split_horizontally(w.saturating_sub(BAR_COLUMN));
    let areas = panels.split_evenly((1, maps.len().max(1)));
    // The rows of the first panel's plot, which the colour bar spans.
    let mut plot_rows = None;
    for (area, m) in areas.iter().zip(maps) {
        let (nc, nr) = (m.columns.len().max(1), m.rows.len().max(1));
        let mut chart = ChartBuilder::on(area)
            .caption(&m.title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5..nc as f64 - 0.5, -0.5..nr as f64 - 0.5)?;
        let (cols, rows) = (&m.columns, &m.rows);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(nc + 1)
            .y_labels(nr + 1)
            .x_label_formatter(&|x| cell_label(*x, cols))
            .y_label_formatter(&|y| cell_label(*y, rows))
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
        let (_, ys) = chart.plotting_area().get_pixel_range();
        plot_rows.get_or_insert((ys.start, ys.end));
    }
    let rows = plot_rows.unwrap_or_else(|| {
        let (_, ys) = bar.get_pixel_range();
        (ys.start + 40, ys.end - 60)
    });
    colour_bar::draw(&bar, rows, (vmin, vmax), unit, &colour)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::tests::{tempdir, texts};

    #[test]
    fn every_tenth_of_many_cells_is_labelled() {
        let labels: Vec<String> = (0..25).map(|k| k.to_string()).collect();
        assert_eq!(cell_label(0.0, &labels), "0");
        assert_eq!(cell_label(1.0, &labels), "");
        assert_eq!(cell_label(3.0, &labels), "3");
        assert_eq!(cell_label(1.5, &labels), "");
        assert_eq!(cell_label(-1.0, &labels), "");
    }

    #[test]
    fn colour_bar_labels_are_few_and_round() {
        let dir = tempdir("heatmap");
        let map = Heatmap {
            title: "loading".into(),
            columns: vec!["0.1".into(), "0.2".into()],
            rows: vec!["1".into(), "2".into()],
            values: vec![vec![Some(0.0), Some(8.7)], vec![None, Some(3.3)]],
            x_desc: "tension [N]".into(),
        };
        let files = heatmaps(&dir.join("map"), "residuals", "distance [mm]", &[map]).unwrap();
        let t = texts(&std::fs::read_to_string(&files[0]).unwrap());
        let has = |s: &str| t.iter().any(|x| x == s);
        for label in ["0", "2", "4", "6", "8", "distance [mm]"] {
            assert!(has(label), "{label}: {t:?}");
        }
        assert!(!has("8.000") && !has("1.000") && !has("3"), "{t:?}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
