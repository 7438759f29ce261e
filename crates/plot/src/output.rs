//! Writing a figure: the embedded font, and the SVG and PNG of one drawing written
//! together or not at all.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::Result;
use crate::error::{PlotError, draw_err};

/// The result of drawing on a backend `DB`.
pub(crate) type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A drawing that can be rendered on any backend (SVG, bitmap).
pub(crate) trait Figure {
    /// Draw the whole figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

static FONT: Once = Once::new();

/// Register the embedded DejaVu Sans as `sans-serif` (once per process).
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

/// Render `figure` at `size` pixels to `base.svg` and `base.png`. Returns the files written.
pub(crate) fn write(base: &Path, size: (u32, u32), figure: &impl Figure) -> Result<Vec<PathBuf>> {
    register_font();
    atomically(base, |svg, png| {
        {
            let root = SVGBackend::new(svg, size).into_drawing_area();
            figure.draw(&root).map_err(draw_err(svg))?;
            root.present().map_err(draw_err(svg))?;
        }
        let root = BitMapBackend::new(png, size).into_drawing_area();
        figure.draw(&root).map_err(draw_err(png))?;
        root.present().map_err(draw_err(png))
    })
}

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
