//! Figures of solved states (shapes at several tensions beside Θ(F)).

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_model::{LoadPoint, Model, Outline, Phase, Solver, State};
use sidenotch_plot::{Chart, Series, Shape, Style};

/// Tension samples of the smooth Θ(F) curves.
const CURVE_POINTS: usize = 300;

/// A shape of the tube at one state.
pub fn shape_of(model: &Model, state: &State, shade: f64, label: String, dashed: bool) -> Shape {
    let outline = Outline::of(model, state);
    Shape {
        label,
        shade,
        polygons: outline.polygons.into_iter().map(|p| p.points).collect(),
        points: state.notches.iter().flat_map(|n| [n.o2, n.o3]).collect(),
        hollow_points: Vec::new(),
        dashed,
    }
}

/// Indices of at most `k` entries spread evenly over `0..len` (first and last included).
pub fn spread(len: usize, k: usize) -> Vec<usize> {
    if len == 0 || k == 0 {
        return Vec::new();
    }
    if len <= k {
        return (0..len).collect();
    }
    let mut v: Vec<usize> = (0..k)
        .map(|i| (i * (len - 1) + (k - 1) / 2) / (k - 1))
        .collect();
    v.dedup();
    v
}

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
        let solved: Vec<&LoadPoint> = points
            .iter()
            .filter(|p| p.phase == phase && p.state.is_some())
            .collect();
        let k = if phase == Phase::Load { 7 } else { 4 };
        for i in spread(solved.len(), k) {
            let lp = solved[i];
            let s = lp.state.as_ref().expect("filtered");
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
    // Smooth curves over the same range (loading from rest; unloading from the largest force).
    let lo = points
        .iter()
        .map(|p| p.force_n)
        .fold(f64::INFINITY, f64::min)
        .min(fmax);
    let dense: Vec<f64> = (0..=CURVE_POINTS)
        .map(|k| lo + (fmax - lo) * k as f64 / CURVE_POINTS as f64)
        .collect();
    let mut series = Vec::new();
    let load_curve = solver.loading_curve(&dense)?;
    series.push(Series {
        label: "loading (path)".into(),
        points: dense
            .iter()
            .zip(&load_curve)
            .map(|(f, s)| (*f, s.theta_deg()))
            .collect(),
        style: Style::Line,
        color: 0,
        ..Series::default()
    });
    if points.iter().any(|p| p.phase == Phase::Unload) {
        let up: Vec<f64> = (0..=CURVE_POINTS)
            .map(|k| fmax * k as f64 / CURVE_POINTS as f64)
            .collect();
        let history: Vec<f64> = up.iter().chain(up.iter().rev().skip(1)).copied().collect();
        let hist = solver.history(&history)?;
        series.push(Series {
            label: "unloading".into(),
            points: hist
                .iter()
                .filter(|p| p.phase == Phase::Unload && p.force_n >= lo)
                .filter_map(|p| p.state.as_ref().map(|s| (p.force_n, s.theta_deg())))
                .collect(),
            style: Style::Line,
            color: 1,
            ..Series::default()
        });
    }
    for (phase, color, label) in [
        (Phase::Load, 0, "table (loading)"),
        (Phase::Unload, 1, "table (unloading)"),
    ] {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.phase == phase)
            .filter_map(|p| p.state.as_ref().map(|s| (p.force_n, s.theta_deg())))
            .collect();
        if !pts.is_empty() {
            series.push(Series {
                label: label.into(),
                points: pts,
                style: Style::Markers,
                color,
                ..Series::default()
            });
        }
    }
    let vlines = solver
        .snap_throughs()?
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
    };
    let title = format!("{}: shapes under wire tension", model.spec.name);
    Ok(sidenotch_plot::shapes_and_curve(
        base, &title, &shapes, &chart,
    )?)
}

#[cfg(test)]
mod tests {
    use super::spread;

    #[test]
    fn spread_picks_first_and_last() {
        assert_eq!(spread(10, 4), vec![0, 3, 6, 9]);
        assert_eq!(spread(3, 7), vec![0, 1, 2]);
        assert_eq!(spread(0, 3), Vec::<usize>::new());
        assert_eq!(spread(41, 7), vec![0, 7, 13, 20, 27, 33, 40]);
    }
}
