//! `sidenotch compare`: the model against measured shapes.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use sidenotch_measure::metrics::PhaseMetrics;
use sidenotch_measure::{Comparison, Measurements, compare};

use crate::args::{ConfigData, output_dir};
use crate::files::Session;
use crate::{diagnose, figures, report};
use sidenotch_measure::data::num;

/// Arguments of `compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub input: ConfigData,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Folder for the residual tables and plots. Default: out/compare-<name>/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also write one self-contained HTML page (plots, metrics, residual map, diagnosis).
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
    /// Do not draw the plots.
    #[arg(long)]
    pub no_plot: bool,
}

fn pct(v: Option<f64>) -> String {
    v.map(|x| format!(" ({x:.1} %)")).unwrap_or_default()
}

fn row(name: &str, m: &PhaseMetrics) -> String {
    let a = m
        .angle_rmse_deg
        .map(|a| format!("{a:.2}°{}", pct(m.angle_rmse_pct)))
        .unwrap_or_else(|| "—".into());
    let p = m
        .position_rmse_mm
        .map(|p| format!("{p:.3} mm{}", pct(m.position_rmse_pct)))
        .unwrap_or_else(|| "—".into());
    format!("  {name:<7} {a:<20} {p:<22} {}", m.forces)
}

/// The metrics as a small text table.
pub fn metrics_text(c: &Comparison) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  phase   angle RMSE           position RMSE          tensions"
    );
    let _ = writeln!(s, "{}", row("all", &c.metrics.all));
    if c.metrics.load.forces > 0 {
        let _ = writeln!(s, "{}", row("load", &c.metrics.load));
    }
    if c.metrics.unload.forces > 0 {
        let _ = writeln!(s, "{}", row("unload", &c.metrics.unload));
    }
    if c.metrics.all.position_rmse_mm.is_some() {
        let _ = writeln!(
            s,
            "  noise floor: angle {:.2}°, position {:.3} mm ({})",
            c.noise_floor[0],
            c.noise_floor[1],
            c.noise.describe()
        );
    } else {
        let _ = writeln!(
            s,
            "  noise floor: angle {:.2}° ({})",
            c.noise_floor[0],
            c.noise.describe()
        );
    }
    if let Some(n) = c.metrics.all.notch_angle_rmse_deg {
        let _ = writeln!(s, "  notch angles θ_j: RMSE {n:.2}°");
    }
    s
}

/// Notes on what the reader set aside.
pub fn ignored_text(data: &Measurements) -> Vec<String> {
    data.ignored_notes()
}

fn residual_tables(c: &Comparison) -> (String, String) {
    let mut pts = String::from(
        "phase,force_N,notch,corner,model_x_mm,model_y_mm,measured_x_mm,measured_y_mm,trials,distance_mm\n",
    );
    for p in &c.residuals.points {
        let _ = writeln!(
            pts,
            "{},{},{},{},{},{},{},{},{},{}",
            p.phase.as_str(),
            num(p.force_n),
            p.notch,
            p.corner,
            num(p.model_mm[0]),
            num(p.model_mm[1]),
            num(p.measured_mm[0]),
            num(p.measured_mm[1]),
            p.trials,
            num(p.distance_mm)
        );
    }
    let mut ang =
        String::from("phase,force_N,model_deg,measured_deg,spread_deg,trials,residual_deg\n");
    for a in &c.residuals.angles {
        let _ = writeln!(
            ang,
            "{},{},{},{},{},{},{}",
            a.phase.as_str(),
            num(a.force_n),
            num(a.model_deg),
            num(a.measured_deg),
            a.spread_deg.map(num).unwrap_or_default(),
            a.trials,
            num(a.residual_deg)
        );
    }
    (pts, ang)
}

/// Run `compare`: the metrics, the residual tables, the figures and the report.
pub fn run(a: CompareArgs, session: &Session) -> Result<()> {
    let (inst, data) = a.input.load()?;
    let dir = output_dir(a.out.as_deref(), "compare", inst.name());
    // Every output refused before any work.
    session.plan_all(&[dir.join("residuals.csv"), dir.join("angles.csv")])?;
    if !a.no_plot || a.report.is_some() {
        session.check_figure(&dir.join("compare"))?;
        session.check_figure(&dir.join("residual-map"))?;
    }
    if let Some(path) = &a.report {
        session.check_new(path)?;
    }
    let c = compare(&inst, &data)?;
    let model = inst.model();
    session.create_dir(&dir)?;
    let (pts, ang) = residual_tables(&c);
    let mut written = Vec::new();
    for (name, text) in [("residuals.csv", &pts), ("angles.csv", &ang)] {
        let p = dir.join(name);
        session.write(&p, text)?;
        written.push(p);
    }
    let mut figs = Vec::new();
    if !a.no_plot || a.report.is_some() {
        figs.extend(session.figure(&dir.join("compare"), |b| {
            figures::compare_figure(b, model, &data, &c)
        })?);
        figs.extend(session.figure(&dir.join("residual-map"), |b| {
            figures::residual_map(b, &data, &c)
        })?);
        written.extend(figs.iter().cloned());
    }
    if let Some(path) = &a.report {
        let d = diagnose::run_diagnosis(&inst, &data, &[], &[], diagnose::Mode::default())?;
        report::write(session, path, &inst, &data, &c, &d.first, &figs)?;
        written.push(path.clone());
    }
    if a.json {
        let mut v = serde_json::to_value(&c)?;
        v["ignored"] = serde_json::to_value(ignored_text(&data))?;
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "{} against {} ({} tensions, {} measured quantities)",
            inst.name(),
            data.file,
            data.groups.len(),
            c.residual_count
        );
        print!("{}", metrics_text(&c));
        println!("{}", c.summary.text);
        if !c.residuals.unsolved.is_empty() {
            println!(
                "the model has no state at {} tension(s) (sequential solver)",
                c.residuals.unsolved.len()
            );
        }
    }
    for note in ignored_text(&data) {
        eprintln!("{note}");
    }
    let files: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    eprintln!("wrote {}", files.join(", "));
    Ok(())
}
