//! The model against measurements: model shapes with the measured corners, and Θ(F) of
//! both.

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_measure::data::{Corner, Quantity};
use sidenotch_measure::{Comparison, Measurements};
use sidenotch_model::{Model, Phase, Solver};
use sidenotch_plot::{Chart, Series, Style};

use super::{dense_curves, shape_of, spread};

/// Model shapes with the measured corners at several tensions, beside Θ(F) of the model
/// and of the measurements (mean ± spread of the trials).
pub fn compare_figure(
    base: &Path,
    model: &Model,
    data: &Measurements,
    c: &Comparison,
) -> Result<Vec<PathBuf>> {
    let fmax = data
        .groups
        .iter()
        .map(|g| g.force_n)
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let mut shapes = Vec::new();
    for phase in [Phase::Load, Phase::Unload] {
        let solved: Vec<_> = data
            .groups
            .iter()
            .zip(&c.states)
            .filter(|(g, _)| g.phase == phase)
            .filter_map(|(g, s)| Some((g, s.as_ref()?)))
            .collect();
        let k = if phase == Phase::Load { 5 } else { 3 };
        for i in spread(solved.len(), k) {
            let (g, s) = solved[i];
            let label = format!(
                "{} {:.3} N: model Θ {:.1}°",
                phase.as_str(),
                g.force_n,
                s.theta_deg()
            );
            let mut shape = shape_of(model, s, g.force_n / fmax, label, phase == Phase::Unload);
            shape.hollow_points = (1..=model.len())
                .flat_map(|j| [g.mean_point(Corner::O2, j), g.mean_point(Corner::O3, j)])
                .flatten()
                .collect();
            shapes.push(shape);
        }
    }
    let mut solver = Solver::new(model);
    let lo = data
        .groups
        .iter()
        .map(|g| g.force_n)
        .fold(f64::INFINITY, f64::min)
        .min(fmax);
    let mut series = dense_curves(&mut solver, lo, fmax, data.has_unloading())?;
    for (phase, color, label) in [
        (Phase::Load, 0, "measured, loading"),
        (Phase::Unload, 1, "measured, unloading"),
    ] {
        let groups: Vec<_> = data
            .phase(phase)
            .filter(|g| g.mean(Quantity::Theta).is_some())
            .collect();
        if groups.is_empty() {
            continue;
        }
        series.push(Series {
            label: label.into(),
            points: groups
                .iter()
                .map(|g| (g.force_n, g.mean(Quantity::Theta).unwrap_or(f64::NAN)))
                .collect(),
            error: Some(
                groups
                    .iter()
                    .map(|g| g.std(Quantity::Theta).unwrap_or(0.0))
                    .collect(),
            ),
            style: Style::Markers,
            color,
        });
    }
    let chart = Chart {
        title: "Θ(F): model and measurements (mean ± spread of the trials)".into(),
        x_label: "wire tension F_t [N]".into(),
        y_label: "bending angle Θ [deg]".into(),
        series,
        vlines: Vec::new(),
        y_log: false,
        hlines: Vec::new(),
    };
    let title = format!(
        "{} against {}: model shapes, measured corners as rings",
        model.spec.name,
        file_name(&data.file)
    );
    crate::files::figure(base, |b| {
        sidenotch_plot::shapes_and_curve(b, &title, &shapes, &chart)
    })
}

fn file_name(p: &str) -> String {
    Path::new(p)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_else(|| p.to_string())
}
