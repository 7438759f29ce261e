//! `sidenotch simulate`: the forward model at a series of wire tensions.

mod summary;

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use sidenotch_model::{LoadPoint, Phase, Solver};

use sidenotch::forces::MAX_NOTCH_STATES;
use sidenotch::tables::{self, JsonLayout};

use crate::args::{load_instrument, output_dir};
use crate::error::input;
use crate::figures;
use crate::files::Session;
use crate::quantity::{ForceSeries, StrokeSeries};

/// Table layouts of `simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// One row per force: Θ, every θ_j, every point O0–O3, F_app1, closed notches.
    Table,
    /// The measurement CSV of docs/formats.md §2 (trial 1), readable by `compare`.
    Measurements,
}

/// What `simulate` prints on standard output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Print {
    /// A few lines for a person: instrument, tensions, Θ, snap-throughs, closure, files.
    Summary,
    /// The table as CSV, in the `--format` layout (what the table file holds without `--json`).
    Csv,
    /// The table as JSON, with every per-notch quantity (what `--json` prints).
    Json,
}

/// Arguments of `simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Instrument config (TOML). Default: the paper's sample 1, embedded.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Wire tensions: A:B:STEP (B included) or a list 0,0.5,1; `N`/`mN` accepted.
    /// Default: from 0 to the tension that closes every notch, 40 steps.
    #[arg(long, value_name = "A:B:STEP", allow_hyphen_values = true)]
    pub forces: Option<ForceSeries>,
    /// Wire strokes instead of tensions (position control): A:B:STEP or a list, in mm
    /// (`mm`/`um`/`cm` accepted). Each row gives the stroke, the tension it needs and the
    /// shape; the pull wire's stretch comes from `[wire]` of the config.
    #[arg(long, value_name = "A:B:STEP", allow_hyphen_values = true, conflicts_with_all = ["forces", "unload"])]
    pub stroke: Option<StrokeSeries>,
    /// Append the unloading series from B back to A (after the loading series).
    #[arg(long)]
    pub unload: bool,
    /// Write the table as JSON (table.json) instead of CSV; it is printed unless `--print`
    /// asks for something else.
    #[arg(long, conflicts_with = "format")]
    pub json: bool,
    /// Indent the JSON (two spaces, a value per line); it is compact by default.
    #[arg(long)]
    pub pretty: bool,
    /// What to print on standard output. Default: `json` with `--json`, otherwise
    /// `summary` on a terminal and `csv` when the output is a pipe or a file.
    #[arg(long, value_enum, value_name = "WHAT")]
    pub print: Option<Print>,
    /// Table layout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Folder for the table file and the plots. Default: out/simulate-<name>/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Do not draw the plots.
    #[arg(long)]
    pub no_plot: bool,
}

/// Run `simulate`: the table at every tension (or stroke) and the figure of the shapes.
pub fn run(a: SimulateArgs, session: &Session) -> Result<()> {
    if let Some(strokes) = &a.stroke {
        return run_stroke(&a, strokes.mm(), session);
    }
    let inst = load_instrument(a.config.as_deref())?;
    let model = inst.model();
    plan_outputs(session, &a, &model.spec.name)?;
    let mut solver = Solver::new(model);
    let load_forces = match &a.forces {
        Some(forces) => forces.newtons().to_vec(),
        None => sidenotch::forces::default_forces(&mut solver)?,
    };
    let mut series: Vec<(Phase, f64)> = load_forces.iter().map(|&f| (Phase::Load, f)).collect();
    if a.unload {
        if load_forces.windows(2).any(|w| w[1] < w[0]) {
            return Err(input(
                "--unload needs an increasing --forces series (A:B:STEP)",
            ));
        }
        series.extend(load_forces.iter().rev().map(|&f| (Phase::Unload, f)));
    }
    check_budget(&a, series.len(), model.len())?;
    let points = if a.unload {
        solver.history_phased(&series)
    } else {
        solver.history(&load_forces)
    }
    .with_context(|| format!("{}: solving", inst.source()))?;
    let snaps = solver.snap_throughs().unwrap_or_default();
    let table = Table::new(&a, model, &snaps, &points, None);
    let (dir, file) = table.write(session)?;
    let mut written = vec![file.clone()];
    if !a.no_plot {
        written.extend(session.figure(&dir.join("shapes"), |b| {
            figures::simulate_figure(b, model, &mut solver, &points)
        })?);
    }
    if print_mode(&a) == Print::Summary {
        print(&summary::forces(model, &points, &snaps, &written));
    } else {
        table.print(session, &file);
        report(model, &points, &snaps, &written);
    }
    Ok(())
}

/// What to print: `--print`, else JSON with `--json`, else a summary on a terminal and
/// the CSV table otherwise (pipes and files get the table, as scripts expect).
fn print_mode(a: &SimulateArgs) -> Print {
    a.print.unwrap_or(if a.json {
        Print::Json
    } else if std::io::stdout().is_terminal() {
        Print::Summary
    } else {
        Print::Csv
    })
}

/// Write `text` to standard output; a closed pipe (e.g. `| head`) is not an error.
fn print(text: &str) {
    let mut stdout = std::io::stdout().lock();
    let _ = stdout.write_all(text.as_bytes());
}

/// `simulate --stroke`: the loading path under position control.
fn run_stroke(a: &SimulateArgs, strokes: &[f64], session: &Session) -> Result<()> {
    let inst = load_instrument(a.config.as_deref())?;
    let model = inst.model();
    plan_outputs(session, a, &model.spec.name)?;
    let mut solver = Solver::new(model);
    check_budget(a, strokes.len(), model.len())?;
    let solved = solver
        .stroke_curve(strokes)
        .with_context(|| inst.source().to_string())?;
    let profile = solver
        .stroke_profile()
        .with_context(|| format!("{}: solving", inst.source()))?;
    let snaps = solver.snap_throughs().unwrap_or_default();
    let points = sidenotch::forces::stroke_rows(&solved);
    let table = Table::new(a, model, &snaps, &points, Some(strokes));
    let (dir, file) = table.write(session)?;
    let mut written = vec![file.clone()];
    if !a.no_plot {
        written.extend(session.figure(&dir.join("shapes"), |b| {
            figures::stroke_figure(b, model, &profile, &snaps, &solved)
        })?);
    }
    if print_mode(a) == Print::Summary {
        print(&summary::strokes(model, &solved, &profile, &written));
        return Ok(());
    }
    table.print(session, &file);
    let name = &model.spec.name;
    if let Some(last) = solved.last() {
        eprintln!(
            "{name}: stroke {:.4} mm needs {:.4} N and bends Θ = {:.1}° (Θ_max = {:.1}°)",
            last.stroke_mm,
            last.state.force_n,
            last.state.theta_deg(),
            model.theta_max_total().to_degrees()
        );
    }
    for (u0, u1, f0, low) in profile.falling_tension() {
        eprintln!(
            "{name}: under stroke control the tension falls from {f0:.4} N to {low:.4} N between {u0:.4} and {u1:.4} mm of stroke, where force control snaps through"
        );
    }
    let files: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    eprintln!("wrote {}", files.join(", "));
    Ok(())
}

/// Largest table one run may write (estimated before the work).
pub const MAX_TABLE_BYTES: u64 = 512 << 20;

/// Refuse a series whose states or table would be too large, before solving.
fn check_budget(a: &SimulateArgs, states: usize, notches: usize) -> Result<()> {
    let what = if a.stroke.is_some() {
        "--stroke"
    } else {
        "--forces"
    };
    let unload = if a.unload { " (with --unload)" } else { "" };
    let cells = states.saturating_mul(notches.max(1));
    if cells > MAX_NOTCH_STATES {
        return Err(input(format!(
            "{what}: {states} states{unload} × {notches} notches = {cells} notch states, at most {MAX_NOTCH_STATES}: use a larger STEP"
        )));
    }
    // Bytes per notch state of each layout (measured on sample 1, rounded up); a JSON
    // printed beside a CSV file is held too.
    let json = a.json || a.print == Some(Print::Json);
    let per_cell: u64 = match (json, a.pretty) {
        (true, true) => 1200,
        (true, false) => 800,
        (false, _) => 200,
    };
    let bytes = cells as u64 * per_cell;
    if bytes > MAX_TABLE_BYTES {
        return Err(input(format!(
            "{what}: {states} states{unload} × {notches} notches make a table of about {} MB, at most {} MB: use a larger STEP{}",
            bytes >> 20,
            MAX_TABLE_BYTES >> 20,
            if json { " or CSV" } else { "" }
        )));
    }
    Ok(())
}

/// The output folder and the table's file name.
fn table_target(a: &SimulateArgs, name: &str) -> (PathBuf, &'static str) {
    let file = if a.json {
        "table.json"
    } else {
        match a.format {
            Format::Table => "table.csv",
            Format::Measurements => "measurements.csv",
        }
    };
    (output_dir(a.out.as_deref(), "simulate", name), file)
}

/// Every output refused before any work.
fn plan_outputs(session: &Session, a: &SimulateArgs, name: &str) -> Result<()> {
    let (dir, file) = table_target(a, name);
    session.check_new(&dir.join(file))?;
    if !a.no_plot {
        session.check_figure(&dir.join("shapes"))?;
    }
    Ok(())
}

/// The table of one run and how to write it.
struct Table<'a> {
    args: &'a SimulateArgs,
    model: &'a sidenotch_model::Model,
    source: String,
    snaps: &'a [sidenotch_model::SnapThrough],
    points: &'a [LoadPoint],
    strokes: Option<&'a [f64]>,
}

impl<'a> Table<'a> {
    fn new(
        args: &'a SimulateArgs,
        model: &'a sidenotch_model::Model,
        snaps: &'a [sidenotch_model::SnapThrough],
        points: &'a [LoadPoint],
        strokes: Option<&'a [f64]>,
    ) -> Self {
        let source = args
            .config
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "<embedded sample-1>".into());
        Table {
            args,
            model,
            source,
            snaps,
            points,
            strokes,
        }
    }

    /// The table as JSON or in the `--format` layout, written to `w` as it is made.
    fn render(&self, json: bool, w: &mut dyn Write) -> std::io::Result<()> {
        let (model, points, strokes) = (self.model, self.points, self.strokes);
        if json {
            let layout = if self.args.pretty {
                JsonLayout::Pretty
            } else {
                JsonLayout::Compact
            };
            tables::write_table_json(w, layout, model, &self.source, self.snaps, points, strokes)
        } else {
            match self.args.format {
                Format::Table => tables::write_table_csv(w, model, points, strokes),
                Format::Measurements => tables::write_measurements_csv(w, points),
            }
        }
    }

    /// Write the table file (with a `stroke_mm` column when strokes are given) into the
    /// output folder: `(folder, file)`.
    fn write(&self, session: &Session) -> Result<(PathBuf, PathBuf)> {
        let (dir, file) = table_target(self.args, &self.model.spec.name);
        session.create_dir(&dir)?;
        let path = dir.join(file);
        session.write_with(&path, |w| self.render(self.args.json, w))?;
        Ok((dir, path))
    }

    /// Print what `--print` asks for: the file's bytes, or the other layout. A closed pipe
    /// (e.g. `| head`) is not an error.
    fn print(&self, session: &Session, file: &Path) {
        let mut stdout = std::io::stdout().lock();
        let _ = match (print_mode(self.args), self.args.json) {
            (Print::Summary, _) => Ok(()),
            (Print::Csv, true) => self.render(false, &mut stdout),
            (Print::Json, false) => self.render(true, &mut stdout),
            _ => std::fs::File::open(session.current(file))
                .and_then(|mut f| std::io::copy(&mut f, &mut stdout).map(drop)),
        };
        let _ = stdout.flush();
    }
}

/// The report on standard error that goes with a printed table.
fn report(
    model: &sidenotch_model::Model,
    points: &[sidenotch_model::LoadPoint],
    snaps: &[sidenotch_model::SnapThrough],
    written: &[PathBuf],
) {
    let name = &model.spec.name;
    let peak = points
        .iter()
        .filter(|p| p.phase == Phase::Load)
        .filter_map(|p| p.state.as_ref().map(|s| (p.force_n, s.theta_deg())))
        .fold((0.0, 0.0), |a, b| if b.0 >= a.0 { b } else { a });
    eprintln!(
        "{name}: Θ_max = {:.1}°; Θ = {:.1}° at {:.3} N",
        model.theta_max_total().to_degrees(),
        peak.1,
        peak.0
    );
    if !snaps.is_empty() {
        let s: Vec<String> = snaps
            .iter()
            .map(|s| {
                format!(
                    "{:.3} N ({:.1}° → {:.1}°)",
                    s.force_n,
                    s.theta_before_rad.to_degrees(),
                    s.theta_after_rad.to_degrees()
                )
            })
            .collect();
        eprintln!(
            "{name}: snap-through under force control at {}",
            s.join(", ")
        );
    }
    let missing = points.iter().filter(|p| p.state.is_none()).count();
    if missing > 0 {
        eprintln!(
            "{name}: the sequential algorithm has no solution at {missing} of {} forces (status = no_solution)",
            points.len()
        );
    }
    let files: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    eprintln!("wrote {}", files.join(", "));
}
