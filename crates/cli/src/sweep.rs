//! `sidenotch sweep`: vary parameters of a config over a grid; closing order, force to a
//! target angle, bending radius and peak strain at every point, to CSV and plots.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use sidenotch_optimizer::{Axis, SweepParam, SweepPoint, sweep};
use sidenotch_plot::{Chart, Heatmap, Series, Style};

use crate::args::{load_instrument, output_dir};
use crate::files::Session;
use crate::progress::BarObserver;
use crate::quantity::{AngleRad, Vary};
use sidenotch_measure::data::num;

/// Arguments of `sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Instrument config (TOML). Default: the paper's sample 1, embedded.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// A parameter and its values: NAME=A:B:STEP (B included) or NAME=v1,v2,…; repeat
    /// for a grid. Names: notch.depth_gradient (tip − base, mm), notch.opening_gradient,
    /// notch.tooth_gradient, notches.depth_mm, notches[J].beam_length_mm,
    /// tube.outer_diameter_mm, friction.mu, material.plateau_scale, any effect parameter.
    #[arg(
        long,
        value_name = "NAME=RANGE",
        required = true,
        allow_hyphen_values = true
    )]
    pub vary: Vec<Vary>,
    /// Angle whose force, radius and strain are reported. Default: 90 % of the config's Θ_max.
    #[arg(long, value_name = "ANGLE")]
    pub target: Option<AngleRad>,
    /// Output folder. Default: out/sweep-<name>/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Do not draw the plots.
    #[arg(long)]
    pub no_plot: bool,
}

/// Run `sweep`: every grid point solved, the table and the figures.
pub fn run(a: SweepArgs, session: &Session) -> Result<()> {
    let inst = load_instrument(a.config.as_deref())?;
    let model = inst.model();
    let mut axes = Vec::new();
    for v in &a.vary {
        let param = SweepParam::parse(&inst, &v.name)?;
        let values = v.values.values().to_vec();
        axes.push(Axis { param, values });
    }
    let target = match a.target {
        Some(t) => t.rad(),
        None => 0.9 * model.theta_max_total(),
    };
    let dir = output_dir(a.out.as_deref(), "sweep", inst.name());
    session.check_new(&dir.join("sweep.csv"))?;
    if !a.no_plot {
        let names: &[&str] = match axes.len() {
            1 => &["sweep-force", "sweep-closing", "sweep-shape"],
            2 => &["sweep-force", "sweep-tip-first"],
            _ => &[],
        };
        for name in names {
            session.check_figure(&dir.join(name))?;
        }
    }
    let observer = BarObserver::default();
    let points = sweep(&inst, &axes, target, &observer)?;
    observer.clear();
    let n = inst.notches().len();
    session.create_dir(&dir)?;
    let csv_path = dir.join("sweep.csv");
    write_csv(session, &csv_path, &axes, &points, n)?;
    let mut files = vec![csv_path];
    if !a.no_plot {
        files.extend(figures(session, &dir, &axes, &points, n, target)?);
    }
    if a.json {
        let out = serde_json::json!({
            "config": inst.source(),
            "target_deg": target.to_degrees(),
            "parameters": axes.iter().map(|x| x.param.name()).collect::<Vec<_>>(),
            "points": points,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        report(inst.name(), &axes, &points, target, &files);
    }
    Ok(())
}

fn write_csv(
    session: &Session,
    path: &Path,
    axes: &[Axis],
    points: &[SweepPoint],
    n: usize,
) -> Result<()> {
    session.check_new(path)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = axes.iter().map(|a| a.param.name()).collect();
    header.extend(
        [
            "theta_max_deg",
            "force_to_target_N",
            "closing_order",
            "tip_first",
            "bending_radius_mm",
            "peak_strain",
            "closure_strain_max",
            "extent_at_target_mm",
            "snap_throughs",
            "error",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    header.extend((1..=n).map(|j| format!("closing_force_{j}_N")));
    w.write_record(&header)?;
    let opt = |v: Option<f64>| v.map(num).unwrap_or_default();
    for p in points {
        let mut row: Vec<String> = p.values.iter().map(|&v| num(v)).collect();
        row.extend([
            if p.theta_max_deg.is_finite() {
                num(p.theta_max_deg)
            } else {
                String::new()
            },
            opt(p.force_to_target_n),
            p.closing_order
                .iter()
                .map(|j| j.to_string())
                .collect::<Vec<_>>()
                .join(" "),
            p.tip_first.to_string(),
            opt(p.bending_radius_mm),
            opt(p.peak_strain),
            if p.closure_strain_max.is_finite() {
                num(p.closure_strain_max)
            } else {
                String::new()
            },
            opt(p.extent_at_target_mm),
            p.snap_throughs.to_string(),
            p.error.clone().unwrap_or_default(),
        ]);
        for j in 0..n {
            row.push(
                p.closing_force_n
                    .get(j)
                    .filter(|f| f.is_finite())
                    .map(|&f| num(f))
                    .unwrap_or_default(),
            );
        }
        w.write_record(&row)?;
    }
    session.write_csv(path, w)
}

fn series(label: &str, color: usize, points: Vec<(f64, f64)>) -> Series {
    Series {
        label: label.into(),
        points,
        error: None,
        style: Style::LineMarkers,
        color,
    }
}

fn line_chart(
    session: &Session,
    dir: &Path,
    name: &str,
    title: String,
    x: &str,
    y: &str,
    s: Vec<Series>,
) -> Result<Vec<PathBuf>> {
    let chart = Chart {
        title,
        x_label: x.into(),
        y_label: y.into(),
        series: s,
        vlines: Vec::new(),
        hlines: Vec::new(),
        y_log: false,
    };
    session.figure(&dir.join(name), |b| {
        crate::files::figure(b, |b| sidenotch_plot::chart(b, &chart))
    })
}

fn figures(
    session: &Session,
    dir: &Path,
    axes: &[Axis],
    points: &[SweepPoint],
    n: usize,
    target: f64,
) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    let deg = target.to_degrees();
    match axes.len() {
        1 => {
            let x = axes[0].param.name();
            let pick = |f: &dyn Fn(&SweepPoint) -> Option<f64>| -> Vec<(f64, f64)> {
                points
                    .iter()
                    .filter_map(|p| Some((p.values[0], f(p)?)))
                    .collect()
            };
            files.extend(line_chart(
                session,
                dir,
                "sweep-force",
                format!("wire force to reach {deg:.0}°"),
                &x,
                "force [N]",
                vec![series(
                    "force to the target",
                    0,
                    pick(&|p| p.force_to_target_n),
                )],
            )?);
            let closing: Vec<Series> = (0..n)
                .map(|j| {
                    series(
                        &format!("notch {}", j + 1),
                        j,
                        pick(&|p| p.closing_force_n.get(j).copied().filter(|f| f.is_finite())),
                    )
                })
                .collect();
            files.extend(line_chart(
                session,
                dir,
                "sweep-closing",
                "closing force of every notch (lowest closes first)".into(),
                &x,
                "closing force [N]",
                closing,
            )?);
            files.extend(line_chart(
                session,
                dir,
                "sweep-shape",
                format!("at {deg:.0}°: bending radius and peak strain"),
                &x,
                "radius [mm] / strain [%]",
                vec![
                    series(
                        "equivalent bending radius [mm]",
                        0,
                        pick(&|p| p.bending_radius_mm),
                    ),
                    series(
                        "peak strain [%]",
                        1,
                        pick(&|p| p.peak_strain.map(|e| 100.0 * e)),
                    ),
                    series("lateral extent [mm]", 2, pick(&|p| p.extent_at_target_mm)),
                ],
            )?);
        }
        2 => {
            let (ra, rb) = (&axes[0], &axes[1]);
            let grid = |f: &dyn Fn(&SweepPoint) -> Option<f64>| -> Vec<Vec<Option<f64>>> {
                (0..ra.values.len())
                    .map(|i| {
                        (0..rb.values.len())
                            .map(|k| f(&points[i * rb.values.len() + k]))
                            .collect()
                    })
                    .collect()
            };
            let rows: Vec<String> = ra.values.iter().map(|&v| num(v)).collect();
            let cols: Vec<String> = rb.values.iter().map(|&v| num(v)).collect();
            let title = format!("rows: {}, columns: {}", ra.param.name(), rb.param.name());
            let heatmap = |name: &str, unit: &str, map: Heatmap| {
                session.figure(&dir.join(name), |b| {
                    crate::files::figure(b, |b| sidenotch_plot::heatmaps(b, &title, unit, &[map]))
                })
            };
            files.extend(heatmap(
                "sweep-force",
                "N",
                Heatmap {
                    title: format!("force to {deg:.0}°"),
                    columns: cols.clone(),
                    rows: rows.clone(),
                    values: grid(&|p| p.force_to_target_n),
                    x_desc: rb.param.name(),
                },
            )?);
            files.extend(heatmap(
                "sweep-tip-first",
                "1 = tip first",
                Heatmap {
                    title: "notches close in order from the tip".into(),
                    columns: cols,
                    rows,
                    values: grid(&|p| {
                        p.error
                            .is_none()
                            .then_some(if p.tip_first { 1.0 } else { 0.0 })
                    }),
                    x_desc: rb.param.name(),
                },
            )?);
        }
        _ => {}
    }
    Ok(files)
}

fn report(name: &str, axes: &[Axis], points: &[SweepPoint], target: f64, files: &[PathBuf]) {
    let mut out = std::io::stdout().lock();
    let names: Vec<String> = axes.iter().map(|a| a.param.name()).collect();
    let _ = writeln!(
        out,
        "sweep of {name}: {} over {} points, target {:.1}°",
        names.join(" × "),
        points.len(),
        target.to_degrees()
    );
    if points.len() <= 60 {
        let _ = writeln!(
            out,
            "  {:<28} {:>10} {:>10} {:>9} {:>8}  closing order",
            names.join(", "),
            "force [N]",
            "radius",
            "strain",
            "Θ_max"
        );
        for p in points {
            let vals: Vec<String> = p.values.iter().map(|&v| num(v)).collect();
            if let Some(e) = &p.error {
                let _ = writeln!(out, "  {:<28} {e}", vals.join(", "));
                continue;
            }
            let f = |v: Option<f64>, d: usize| v.map(|x| format!("{x:.d$}")).unwrap_or("—".into());
            let order: Vec<String> = p.closing_order.iter().map(|j| j.to_string()).collect();
            let _ = writeln!(
                out,
                "  {:<28} {:>10} {:>10} {:>8}% {:>7.1}°  {}{}",
                vals.join(", "),
                f(p.force_to_target_n, 4),
                f(p.bending_radius_mm, 3),
                f(p.peak_strain.map(|e| 100.0 * e), 2),
                p.theta_max_deg,
                order.join(" "),
                if p.tip_first { "  (tip first)" } else { "" }
            );
        }
    }
    let tip = points.iter().filter(|p| p.tip_first).count();
    let _ = writeln!(
        out,
        "{tip} of {} points close in order from the tip",
        points.len()
    );
    let list: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    let _ = writeln!(out, "wrote {}", list.join(", "));
}
