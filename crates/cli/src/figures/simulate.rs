//! Shapes under wire tension beside Θ(F) (`simulate`), and under wire stroke beside the
//! tension the stroke needs.

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_model::{
    LoadPoint, Model, Phase, SnapThrough, Solver, State, StrokePoint, StrokeProfile,
};
use sidenotch_plot::{Chart, Series, Shape, Style};

use super::{shape_of, spread};

/// Tension samples of the smooth Θ(F) curves.
const CURVE_POINTS: usize = 300;

/// Shapes at several tensions (loading filled, unloading dashed) beside Θ(F).
pub fn simulate_figure(
    base: &Path,
    model: &Model,
    solver: &mut Solver,
    points: &[LoadPoint],
) -> Result<Vec<PathBuf>> {
    let fmax = points
        .iter()
        .map(|p| p.force_n)
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let mut shapes = Vec::new();
    for phase in [Phase::Load, Phase::Unload] {
        let solved: Vec<(&LoadPoint, &State)> = points
            .iter()
            .filter(|p| p.phase == phase)
            .filter_map(|p| Some((p, p.state.as_ref()?)))
            .collect();
        let k = if phase == Phase::Load { 7 } else { 4 };
        for i in spread(solved.len(), k) {
            let (lp, s) = solved[i];
            let label = format!(
                "{} {:.3} N: Θ = {:.1}°",
                phase.as_str(),
                lp.force_n,
                s.theta_deg()
            );
            shapes.push(shape_of(
                model,
                s,
                lp.force_n / fmax,
                label,
                phase == Phase::Unload,
            ));
        }
    }
    let lo = points
        .iter()
        .map(|p| p.force_n)
        .fold(f64::INFINITY, f64::min)
        .min(fmax);
    let unload = points.iter().any(|p| p.phase == Phase::Unload);
    let mut series = dense_curves(solver, lo, fmax, unload)?;
    for (phase, color, label) in [
        (Phase::Load, 0, "table (loading)"),
        (Phase::Unload, 1, "table (unloading)"),
    ] {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.phase == phase)
            .filter_map(|p| p.state.as_ref().map(|s| (p.force_n, s.theta_deg())))
            .collect();
        let (rows, label) = super::marked_rows(pts.len(), label);
        if !pts.is_empty() {
            series.push(Series {
                label,
                points: rows.into_iter().map(|i| pts[i]).collect(),
                style: Style::Markers,
                color,
                ..Series::default()
            });
        }
    }
    // The same snap-throughs as the table's (simulate leaves them out where they cannot
    // be solved).
    let vlines = solver
        .snap_throughs()
        .unwrap_or_default()
        .iter()
        .filter(|s| s.force_n <= fmax)
        .enumerate()
        .map(|(k, s)| {
            (
                s.force_n,
                if k == 0 {
                    "snap-through".to_string()
                } else {
                    String::new()
                },
            )
        })
        .collect();
    let chart = Chart {
        title: format!("Θ(F), Θ_max = {:.1}°", model.theta_max_total().to_degrees()),
        x_label: "wire tension F_t [N]".into(),
        y_label: "bending angle Θ [deg]".into(),
        series,
        vlines,
        y_log: false,
        hlines: Vec::new(),
    };
    let title = format!("{}: shapes under wire tension", model.spec.name);
    crate::files::figure(base, |b| {
        sidenotch_plot::shapes_and_curve(b, &title, &shapes, &chart)
    })
}

/// Shapes at several strokes beside the tension the stroke needs, F_t(u), with the jumps
/// force control would make at the same tension.
pub fn stroke_figure(
    base: &Path,
    model: &Model,
    profile: &StrokeProfile,
    snaps: &[SnapThrough],
    solved: &[StrokePoint],
) -> Result<Vec<PathBuf>> {
    let umax = solved
        .iter()
        .map(|p| p.stroke_mm)
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let shapes: Vec<Shape> = spread(solved.len(), 7)
        .into_iter()
        .map(|i| {
            let p = &solved[i];
            let label = format!(
                "{:.3} mm: {:.3} N, Θ = {:.1}°",
                p.stroke_mm,
                p.state.force_n,
                p.state.theta_deg()
            );
            shape_of(model, &p.state, p.stroke_mm / umax, label, false)
        })
        .collect();
    let within: Vec<(f64, f64)> = profile
        .samples
        .iter()
        .filter(|s| s.0 <= umax * (1.0 + 1e-9))
        .map(|s| (s.0, s.1))
        .collect();
    let mut series = vec![Series {
        label: "stroke control (the path)".into(),
        points: within.clone(),
        style: Style::Line,
        color: 0,
        ..Series::default()
    }];
    // Force control: the same path while the tension is at a record, a jump at constant
    // tension from each fold to where the path regains that tension.
    let mut record = f64::NEG_INFINITY;
    let mut jump: Option<(f64, f64)> = None;
    let mut jumps = 0;
    for &(u, f) in &within {
        if let Some((u0, f0)) = jump
            && f >= f0
        {
            series.push(Series {
                label: if jumps == 0 {
                    "force control snaps (same tension)".into()
                } else {
                    String::new()
                },
                points: vec![(u0, f0), (u, f0)],
                style: Style::LineMarkers,
                color: 1,
                ..Series::default()
            });
            jumps += 1;
            jump = None;
        }
        if jump.is_none() && f < record {
            jump = Some(
                within
                    .iter()
                    .rev()
                    .find(|s| s.0 <= u && s.1 >= record)
                    .map_or((u, record), |s| (s.0, record)),
            );
        }
        record = record.max(f);
    }
    let (rows, label) = super::marked_rows(solved.len(), "table");
    series.push(Series {
        label,
        points: rows
            .into_iter()
            .map(|i| (solved[i].stroke_mm, solved[i].state.force_n))
            .collect(),
        style: Style::Markers,
        color: 2,
        ..Series::default()
    });
    let chart = Chart {
        title: format!(
            "tension under stroke control; {} snap-through(s) under force control",
            snaps.len()
        ),
        x_label: "wire stroke u [mm]".into(),
        y_label: "wire tension F_t [N]".into(),
        series,
        vlines: Vec::new(),
        y_log: false,
        hlines: Vec::new(),
    };
    let title = format!("{}: shapes under wire stroke", model.spec.name);
    crate::files::figure(base, |b| {
        sidenotch_plot::shapes_and_curve(b, &title, &shapes, &chart)
    })
}

/// Smooth Θ(F) of the model from `lo` to `hi`: loading from rest, and unloading from `hi`.
pub fn dense_curves(solver: &mut Solver, lo: f64, hi: f64, unload: bool) -> Result<Vec<Series>> {
    let dense: Vec<f64> = (0..=CURVE_POINTS)
        .map(|k| lo + (hi - lo) * k as f64 / CURVE_POINTS as f64)
        .collect();
    let mut series = Vec::new();
    // The dense curves only draw the model between the tensions asked for: a tension of
    // theirs the solver cannot solve is left out of the line, so that drawing never fails
    // where the table succeeds (the exit code does not depend on --no-plot).
    let load_points: Vec<(f64, f64)> = match solver.loading_curve(&dense) {
        Ok(states) => dense
            .iter()
            .zip(&states)
            .map(|(f, s)| (*f, s.theta_deg()))
            .collect(),
        Err(_) => dense
            .iter()
            .filter_map(|&f| solver.loading(f).ok().map(|s| (f, s.theta_deg())))
            .collect(),
    };
    series.push(Series {
        label: "model, loading".into(),
        points: load_points,
        style: Style::Line,
        color: 0,
        ..Series::default()
    });
    if unload {
        let up: Vec<f64> = (0..=CURVE_POINTS)
            .map(|k| hi * k as f64 / CURVE_POINTS as f64)
            .collect();
        let history: Vec<f64> = up.iter().chain(up.iter().rev().skip(1)).copied().collect();
        let points = match solver.history(&history) {
            Ok(hist) => hist
                .iter()
                .filter(|p| p.phase == Phase::Unload && p.force_n >= lo)
                .filter_map(|p| p.state.as_ref().map(|s| (p.force_n, s.theta_deg())))
                .collect(),
            // Unloading from `hi` state by state, leaving out what cannot be solved.
            Err(_) => up
                .iter()
                .rev()
                .skip(1)
                .filter(|&&f| f >= lo)
                .filter_map(|&f| solver.unloading(hi, f).ok().map(|s| (f, s.theta_deg())))
                .collect(),
        };
        series.push(Series {
            label: "model, unloading".into(),
            points,
            style: Style::Line,
            color: 1,
            ..Series::default()
        });
    }
    Ok(series)
}
