//! The figures of a design run: the shapes to the target, the lumen envelope, the Pareto front.

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_model::{Outline, Solver, State, lateral_range};
use sidenotch_optimizer::{DesignOutcome, DesignProblem, Verification};

use super::args::short;
use crate::figures::shape_of;
use sidenotch_measure::data::num;

/// The loading states at `steps + 1` tensions from rest to the end force the figures draw
/// (the verified force to the target, or the force limit), and that end force.
fn figure_states(
    solver: &mut Solver,
    v: &Verification,
    problem: &DesignProblem,
    steps: usize,
) -> Result<(f64, Vec<State>)> {
    let end = v.force_n.unwrap_or(problem.max_force_n);
    let forces: Vec<f64> = (0..=steps).map(|k| end * k as f64 / steps as f64).collect();
    Ok((end, solver.loading_curve(&forces)?))
}

/// Shapes at several loads inside the lumen walls, and Θ(F).
pub(super) fn design_figure(
    base: &Path,
    problem: &DesignProblem,
    model: &sidenotch_model::Model,
    v: &Verification,
) -> Result<Vec<PathBuf>> {
    use sidenotch_plot::{Chart, Series, Style};
    let mut solver = Solver::new(model);
    let (end, states) = figure_states(&mut solver, v, problem, 5)?;
    let shapes = states
        .iter()
        .map(|s| {
            shape_of(
                model,
                s,
                s.force_n / end.max(1e-12),
                format!("{} N, Θ = {:.0}°", short(s.force_n), s.theta_deg()),
                false,
            )
        })
        .collect::<Vec<_>>();
    // The lumen: from the lowest wall of the tube over every load, one diameter up.
    let dense: Vec<f64> = (0..=200).map(|k| end * k as f64 / 200.0).collect();
    let low = solver
        .loading_curve(&dense)?
        .iter()
        .map(|s| {
            let th: Vec<f64> = s.notches.iter().map(|n| n.theta_rad).collect();
            lateral_range(model, &th).min_y_mm
        })
        .fold(f64::INFINITY, f64::min);
    let guides = vec![
        (
            low,
            format!("lumen wall (lumen {} mm)", num(problem.lumen_mm)),
        ),
        (low + problem.lumen_mm, "lumen wall".to_string()),
    ];
    // Up to full closure (or the force limit), at least a little past the target force.
    let full = {
        let p = solver.loading_path()?;
        if p.is_complete() {
            p.max_tension() * 1.1
        } else {
            problem.max_force_n
        }
    };
    let top = problem.max_force_n.min(full.max(end * 1.5));
    let curve: Vec<f64> = (0..=300).map(|k| top * k as f64 / 300.0).collect();
    let pts: Vec<(f64, f64)> = solver
        .loading_curve(&curve)?
        .iter()
        .map(|s| (s.force_n, s.theta_deg()))
        .collect();
    let mut vlines = Vec::new();
    if top >= problem.max_force_n {
        vlines.push((
            problem.max_force_n,
            format!("limit {} N", short(problem.max_force_n)),
        ));
    }
    if let Some(f) = v.force_n {
        vlines.push((f, format!("{} N", short(f))));
    }
    let chart = Chart {
        title: format!(
            "Θ(F) under loading, Θ_max = {:.1}°",
            model.theta_max_total().to_degrees()
        ),
        x_label: "wire tension F_t [N]".into(),
        y_label: "bending angle Θ [deg]".into(),
        series: vec![Series {
            label: "loading".into(),
            points: pts,
            error: None,
            style: Style::Line,
            color: 0,
        }],
        vlines,
        hlines: vec![(
            problem.target_rad.to_degrees(),
            format!("target {:.0}°", problem.target_rad.to_degrees()),
        )],
        y_log: false,
    };
    let title = format!(
        "{}: {} notches, {:.0}° in a {} mm lumen",
        model.spec.name,
        model.len(),
        problem.target_rad.to_degrees(),
        num(problem.lumen_mm)
    );
    crate::files::figure(base, |b| {
        sidenotch_plot::shapes_with_guides_and_curve(b, &title, &shapes, &guides, &chart)
    })
}

/// The lumen measure along the loading, against the lumen diameter.
pub(super) fn envelope_figure(
    base: &Path,
    problem: &DesignProblem,
    model: &sidenotch_model::Model,
    v: &Verification,
) -> Result<Vec<PathBuf>> {
    use sidenotch_plot::{Chart, Series, Style};
    let (_, states) = figure_states(&mut Solver::new(model), v, problem, 300)?;
    let extent: Vec<(f64, f64)> = states
        .iter()
        .map(|s| (s.force_n, Outline::of(model, s).lateral_extent_mm()))
        .collect();
    let o23: Vec<(f64, f64)> = states
        .iter()
        .map(|s| {
            (
                s.force_n,
                s.notches
                    .iter()
                    .map(|n| n.o2[1].max(n.o3[1]))
                    .fold(f64::NEG_INFINITY, f64::max),
            )
        })
        .collect();
    let chart = Chart {
        title: "lumen envelope under loading".into(),
        x_label: "wire tension F_t [N]".into(),
        y_label: "[mm]".into(),
        series: vec![
            Series {
                label: "lateral extent of the outline (max y − min y)".into(),
                points: extent,
                error: None,
                style: Style::Line,
                color: 0,
            },
            Series {
                label: "largest y of O2/O3 (paper §4.3)".into(),
                points: o23,
                error: None,
                style: Style::Line,
                color: 1,
            },
        ],
        vlines: Vec::new(),
        hlines: vec![(
            problem.lumen_mm,
            format!("lumen {} mm", num(problem.lumen_mm)),
        )],
        y_log: false,
    };
    crate::files::figure(base, |b| sidenotch_plot::chart(b, &chart))
}

/// The Pareto front over a sample of every candidate evaluated, feasible or not: wire
/// force against bending length (`pareto-length`) and against peak strain
/// (`pareto-strain`), in `dir`; the legend goes where it covers no point.
pub(super) fn pareto_figures(
    dir: &Path,
    outcome: &DesignOutcome,
    front: &[usize],
) -> Result<Vec<PathBuf>> {
    use sidenotch_plot::{Chart, Series, Style};
    let mut files = Vec::new();
    let point = |i: usize, k: usize| -> Option<(f64, f64)> {
        let r = outcome.records[i].evaluation.responses.as_ref()?;
        let y = if k == 0 {
            r.length_mm
        } else {
            100.0 * r.peak_strain
        };
        // Candidates that do not reach the target have no force to show.
        Some((r.force_n?, y))
    };
    // About 4000 evaluations, feasible or not, for the cloud.
    let step = (outcome.records.len() / 4000).max(1);
    for (k, (name, label)) in [
        ("pareto-length", "bending length [mm]"),
        ("pareto-strain", "peak strain at the target [%]"),
    ]
    .iter()
    .enumerate()
    {
        let cloud = |feasible: bool| -> Vec<(f64, f64)> {
            (0..outcome.records.len())
                .step_by(step)
                .filter(|&i| outcome.records[i].evaluation.feasible() == feasible)
                .filter_map(|i| point(i, k))
                .collect()
        };
        let chart = Chart {
            title: format!(
                "Pareto front: wire force × {}",
                label.split(" [").next().unwrap_or(label)
            ),
            x_label: "wire force to the target [N]".into(),
            y_label: label.to_string(),
            series: vec![
                Series {
                    label: "infeasible (sample)".into(),
                    points: cloud(false),
                    error: None,
                    style: Style::Markers,
                    color: 5,
                },
                Series {
                    label: "feasible (sample)".into(),
                    points: cloud(true),
                    error: None,
                    style: Style::Markers,
                    color: 0,
                },
                Series {
                    label: "Pareto front (force × length × strain)".into(),
                    points: front.iter().filter_map(|&i| point(i, k)).collect(),
                    error: None,
                    style: Style::Markers,
                    color: 1,
                },
            ],
            vlines: Vec::new(),
            hlines: Vec::new(),
            y_log: false,
        };
        files.extend(crate::files::figure(&dir.join(name), |b| {
            sidenotch_plot::chart(b, &chart)
        })?);
    }
    Ok(files)
}
