//! # sidenotch-plot
//!
//! Figures of side-notched tube instruments, written as SVG and PNG with an embedded
//! font (DejaVu Sans) so that they render the same on a bare machine:
//! - tube shapes (outline polygons, tooth corners) at several wire tensions, drawn to
//!   scale, beside a curve panel such as Θ(F) ([`shapes_and_curve`]);
//! - line/marker charts with error bars ([`chart`]), on linear or logarithmic axes
//!   (decade ticks), with the legend placed where it covers no data;
//! - a value per named step, such as the error after each added effect ([`ladder`]);
//! - maps of values over a grid on one colour scale ([`heatmaps`]).
//!
//! The crate knows nothing of the model: callers pass plain geometry in mm and series.

mod chart;
mod colour;
mod colour_bar;
mod error;
mod heatmap;
mod ladder;
mod legend;
mod output;
mod shapes;
mod ticks;

pub use chart::{Chart, Series, Style, chart};
pub use colour::{diverging, palette, series_color};
pub use error::PlotError;
pub use heatmap::{Heatmap, heatmaps};
pub use ladder::{Ladder, ladder};
pub use shapes::{Shape, shapes_and_curve, shapes_with_guides_and_curve};

type Result<T> = std::result::Result<T, PlotError>;
