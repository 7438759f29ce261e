//! Figures of solved states (shapes at several tensions beside Θ(F)).

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_measure::data::{Corner, Quantity};
use sidenotch_measure::{Comparison, Measurements};
use sidenotch_model::{
    LoadPoint, Model, Outline, Phase, SnapThrough, Solver, State, StrokePoint, StrokeProfile,
};
use sidenotch_plot::{Chart, Heatmap, Series, Shape, Style};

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
    series.push(Series {
        label: "table".into(),
        points: solved
            .iter()
            .map(|p| (p.stroke_mm, p.state.force_n))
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
        let idx: Vec<usize> = (0..data.groups.len())
            .filter(|&k| data.groups[k].phase == phase && c.states[k].is_some())
            .collect();
        let k = if phase == Phase::Load { 5 } else { 3 };
        for i in spread(idx.len(), k) {
            let g = &data.groups[idx[i]];
            let s = c.states[idx[i]].as_ref().expect("filtered");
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

/// Most columns of a residual map: beyond, the abscissae are binned.
const MAP_COLUMNS: usize = 16;

/// Columns of a residual map over abscissae `xs`: the distinct values when few, else
/// equal-width bins; returns (labels, column of each value).
fn map_columns(xs: &[f64], digits: usize) -> (Vec<String>, Vec<usize>) {
    let mut distinct: Vec<f64> = xs.to_vec();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    if distinct.len() <= MAP_COLUMNS {
        let col = xs
            .iter()
            .map(|x| distinct.iter().position(|d| d == x).unwrap_or(0))
            .collect();
        return (
            distinct.iter().map(|d| format!("{d:.digits$}")).collect(),
            col,
        );
    }
    let (lo, hi) = (distinct[0], distinct[distinct.len() - 1]);
    let w = (hi - lo) / MAP_COLUMNS as f64;
    let col = xs
        .iter()
        .map(|x| (((x - lo) / w) as usize).min(MAP_COLUMNS - 1))
        .collect();
    let labels = (0..MAP_COLUMNS)
        .map(|k| format!("{:.digits$}", lo + w * (k as f64 + 0.5)))
        .collect();
    (labels, col)
}

/// One residual per (phase, tension, notch): the signed θ_j residual when the data
/// measure θ_j (angles-only bench data), else the mean corner distance.
struct Cell {
    phase: Phase,
    force_n: f64,
    notch: usize,
    value: f64,
}

fn map_cells(c: &Comparison) -> (Vec<Cell>, &'static str, &'static str) {
    if !c.residuals.notch_angles.is_empty() {
        let cells = c
            .residuals
            .notch_angles
            .iter()
            .map(|a| Cell {
                phase: a.phase,
                force_n: a.force_n,
                notch: a.notch,
                value: a.residual_deg,
            })
            .collect();
        return (cells, "θ_j, model − measured", "θ_j residual [deg]");
    }
    let mut cells: Vec<(Cell, usize)> = Vec::new();
    for p in &c.residuals.points {
        match cells
            .iter_mut()
            .find(|(x, _)| x.phase == p.phase && x.force_n == p.force_n && x.notch == p.notch)
        {
            Some((x, n)) => {
                x.value += p.distance_mm;
                *n += 1;
            }
            None => cells.push((
                Cell {
                    phase: p.phase,
                    force_n: p.force_n,
                    notch: p.notch,
                    value: p.distance_mm,
                },
                1,
            )),
        }
    }
    let cells = cells
        .into_iter()
        .map(|(mut x, n)| {
            x.value /= n as f64;
            x
        })
        .collect();
    (cells, "corner distance", "distance [mm]")
}

/// The residual maps of `compare`: notch × tension (`base`) and notch × bend angle
/// (`base` + `-angle`), loading and unloading side by side. The bend angle of a tension
/// is the mean measured Θ there (the model's where Θ was not measured).
pub fn residual_map(base: &Path, data: &Measurements, c: &Comparison) -> Result<Vec<PathBuf>> {
    let (cells, what, unit) = map_cells(c);
    let n = cells.iter().map(|x| x.notch).max().unwrap_or(0);
    let angle_of = |phase: Phase, f: f64| {
        data.groups
            .iter()
            .zip(&c.states)
            .find(|(g, _)| g.phase == phase && g.force_n == f)
            .and_then(|(g, s)| {
                g.mean(sidenotch_measure::Quantity::Theta)
                    .or_else(|| s.as_ref().map(|s| s.theta_deg()))
            })
    };
    let mut tension_maps = Vec::new();
    let mut angle_maps = Vec::new();
    for phase in [Phase::Load, Phase::Unload] {
        let here: Vec<&Cell> = cells.iter().filter(|x| x.phase == phase).collect();
        if here.is_empty() || n == 0 {
            continue;
        }
        let name = if phase == Phase::Load {
            "loading"
        } else {
            "unloading"
        };
        for (axis, maps) in [("tension", &mut tension_maps), ("angle", &mut angle_maps)] {
            let xs: Vec<Option<f64>> = here
                .iter()
                .map(|x| match axis {
                    "tension" => Some(x.force_n),
                    _ => angle_of(phase, x.force_n),
                })
                .collect();
            let known: Vec<f64> = xs.iter().flatten().copied().collect();
            if known.is_empty() {
                continue;
            }
            let (labels, cols) = map_columns(&known, if axis == "tension" { 2 } else { 0 });
            let mut sum = vec![vec![(0.0, 0usize); labels.len()]; n];
            let mut k = 0;
            for (x, v) in here.iter().zip(&xs) {
                if v.is_some() {
                    let cell = &mut sum[x.notch - 1][cols[k]];
                    cell.0 += x.value;
                    cell.1 += 1;
                    k += 1;
                }
            }
            maps.push(Heatmap {
                title: format!("{name} (rows: notch, 1 = tip)"),
                columns: labels,
                rows: (1..=n).map(|j| j.to_string()).collect(),
                values: sum
                    .iter()
                    .map(|r| {
                        r.iter()
                            .map(|&(s, k)| (k > 0).then(|| s / k as f64))
                            .collect()
                    })
                    .collect(),
                x_desc: if axis == "tension" {
                    "tension [N]".into()
                } else {
                    "bend angle Θ [deg]".into()
                },
            });
        }
    }
    let mut files = Vec::new();
    let angle_base = base.with_file_name(format!(
        "{}-angle",
        base.file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default()
    ));
    for (b, maps, axis) in [
        (base, &tension_maps, "tension"),
        (angle_base.as_path(), &angle_maps, "Θ"),
    ] {
        if maps.is_empty() {
            continue;
        }
        files.extend(crate::files::figure(b, |b| {
            sidenotch_plot::heatmaps(b, &format!("{what} over {axis}"), unit, maps)
        })?);
    }
    Ok(files)
}

/// The error ladder of `diagnose --greedy`: the RMSE after each added effect.
/// `y_label` names the quantity (position RMSE in mm, or Θ RMSE in degrees for
/// angles-only data).
pub fn ladder_figure(
    base: &Path,
    steps: &[(String, f64)],
    floor_mm: f64,
    y_label: &str,
) -> Result<Vec<PathBuf>> {
    let names: Vec<String> = steps
        .iter()
        .enumerate()
        .map(|(k, s)| format!("{k} {}", s.0))
        .collect();
    let chart = Chart {
        title: format!("Error ladder: {}", names.join(" → ")),
        x_label: "effects added".into(),
        y_label: format!("{y_label} (log scale)"),
        series: vec![
            Series {
                label: y_label.split(" [").next().unwrap_or(y_label).to_string(),
                points: steps
                    .iter()
                    .enumerate()
                    .map(|(k, s)| (k as f64, s.1))
                    .collect(),
                style: Style::LineMarkers,
                color: 0,
                ..Series::default()
            },
            Series {
                label: "noise floor".into(),
                points: vec![(0.0, floor_mm), ((steps.len().max(2) - 1) as f64, floor_mm)],
                style: Style::Line,
                color: 5,
                ..Series::default()
            },
        ],
        vlines: Vec::new(),
        y_log: true,
        hlines: Vec::new(),
    };
    crate::files::figure(base, |b| sidenotch_plot::chart(b, &chart))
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
