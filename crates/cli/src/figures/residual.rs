//! The residual maps of `compare`: a residual per notch over tension and over bend angle.

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_measure::{Comparison, Measurements};
use sidenotch_model::Phase;
use sidenotch_plot::Heatmap;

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
