//! `sidenotch-design`: the design search from the command line, its outputs (design.toml,
//! summary.json, evaluations.csv, plots) and its report.

mod args;
mod figures;
mod report;

pub use args::DesignArgs;
/// `--material`: the facade's material choice (a preset, a curve file or `linear:E`).
pub use sidenotch::design::MaterialChoice as MaterialArg;

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Parser;
use sidenotch::design::{
    DESIGN_CONFIG, SummaryOptions, default_name, design_and_verify, evaluations_csv, pareto_csv,
    summary_json,
};
use sidenotch_optimizer::DesignProblem;

use crate::files::Session;
use crate::progress::BarObserver;
use figures::{design_figure, envelope_figure, pareto_figures};
use report::print_report;

/// Above this planned work (about 40 s on two cores, see `MAX_NOTCH_EVALUATIONS`) a run
/// announces itself.
const LONG_RUN_NOTCH_EVALUATIONS: u64 = 3_000_000;

/// Run `sidenotch-design`.
pub fn run() -> Result<()> {
    let a = match DesignArgs::try_parse() {
        Ok(a) => a,
        Err(e) => return crate::app::clap_exit(e),
    };
    let session = Session::new(a.force);
    session.remove_on_interrupt();
    let result = run_design(&a, &session);
    session.finish(result)
}

/// The files of a design folder (relative to it): what any run of `sidenotch-design`
/// writes there. Others in the folder (a user's notes) are never touched.
fn design_family(rel: &Path) -> bool {
    let name = rel.to_string_lossy();
    if rel.components().count() == 1 {
        return TABLES.contains(&name.as_ref())
            || FIGURES
                .iter()
                .any(|f| name == format!("{f}.svg") || name == format!("{f}.png"));
    }
    let in_cut = rel.parent().is_some_and(|p| p == Path::new("cut"));
    let cut_file = ["dxf", "nc", "svg"]
        .iter()
        .any(|e| rel.extension().is_some_and(|x| x == *e))
        || name.ends_with("-sheet.md")
        || name.ends_with("-sheet.csv");
    in_cut && cut_file
}

/// The tables of a design folder (the last only with `--pareto`).
const TABLES: [&str; 4] = [
    DESIGN_CONFIG,
    "summary.json",
    "evaluations.csv",
    "pareto.csv",
];

/// The figures of a design folder, SVG and PNG each (the last two only with `--pareto`).
const FIGURES: [&str; 4] = ["design", "envelope", "pareto-length", "pareto-strain"];

/// Every file a run with these options writes (the cut files by the design's name).
fn design_outputs(a: &DesignArgs, problem: &DesignProblem, dir: &Path, name: &str) -> Vec<PathBuf> {
    let with_pareto = if problem.pareto { 4 } else { 3 };
    let mut v: Vec<PathBuf> = TABLES[..with_pareto].iter().map(|f| dir.join(f)).collect();
    if !a.no_plot {
        let figures = if problem.pareto { 4 } else { 2 };
        for f in &FIGURES[..figures] {
            v.extend(crate::files::figure_files(&dir.join(f)));
        }
    }
    let stem = sidenotch::cut::file_stem(name);
    for f in sidenotch_export::Format::ALL {
        v.extend(f.file_names(&stem).iter().map(|n| dir.join("cut").join(n)));
    }
    v
}

fn run_design(a: &DesignArgs, session: &Session) -> Result<()> {
    let problem = a.problem()?;
    let checked = problem.checked()?;
    let name = default_name(problem.target_rad.to_degrees(), problem.lumen_mm);
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&name));
    // Refuse an earlier run's files before searching, not after: every file this run
    // writes, and the files of an earlier run that it would not replace.
    session.own_folder(&dir, design_family)?;
    session.plan_all(&design_outputs(a, &problem, &dir, &name))?;
    session.check_stale()?;
    // A long run says so before it starts, and off a terminal prints its stages.
    let work = problem.work();
    let long = work.notch_evaluations > LONG_RUN_NOTCH_EVALUATIONS;
    if long {
        eprintln!(
            "sidenotch-design: planned {:.1e} notch evaluations ({} samples, up to {} refinement evaluations, {} Monte Carlo parts): this takes minutes",
            work.notch_evaluations as f64, work.explore, work.refine, work.parts
        );
    }
    let observer = if long {
        BarObserver::with_stage_lines()
    } else {
        BarObserver::default()
    };
    // The folder first: a measured curve's path in design.toml is made relative to it.
    session.create_dir(&dir)?;
    let toml_path = dir.join(DESIGN_CONFIG);
    let run = design_and_verify(checked, &observer, &name, &toml_path)?;
    observer.clear();
    session.write(&toml_path, &run.config_toml)?;
    let (outcome, written, verification) = (&run.outcome, &run.instrument, &run.verification);
    let model = written.model();
    let mut files = vec![toml_path.clone()];
    // The cut files, with the wire and spark gap the design was made for.
    let cut = match run
        .cut
        .as_ref()
        .map_err(|e| anyhow::anyhow!("{e}"))
        .and_then(|c| crate::export::write_cut(session, c, &dir.join("cut")))
    {
        Ok(mut s) => {
            files.extend(s.files.iter().map(PathBuf::from));
            // In the summary, relative to the output folder (the same for any --out).
            for f in &mut s.files {
                if let Ok(rel) = Path::new(f.as_str()).strip_prefix(&dir) {
                    *f = rel.display().to_string();
                }
            }
            serde_json::to_value(&s)?
        }
        Err(e) => {
            eprintln!("sidenotch-design: cut files not written: {e:#}");
            serde_json::json!({ "error": format!("{e:#}") })
        }
    };
    let options = SummaryOptions {
        base_config: a.like.as_ref().map(|p| p.display().to_string()),
        reproducible: a.reproducible,
    };
    let summary = summary_json(&run, &problem, &options, &cut);
    let summary_path = dir.join("summary.json");
    session.write(&summary_path, &summary)?;
    files.push(summary_path);
    let csv_path = dir.join("evaluations.csv");
    session.write(&csv_path, evaluations_csv(&problem, outcome)?)?;
    files.push(csv_path);
    if let Some(front) = &outcome.pareto {
        let p = dir.join("pareto.csv");
        session.write(&p, pareto_csv(outcome, front)?)?;
        files.push(p);
    }
    if !a.no_plot {
        files.extend(session.figure(&dir.join("design"), |b| {
            design_figure(b, &problem, model, verification)
        })?);
        files.extend(session.figure(&dir.join("envelope"), |b| {
            envelope_figure(b, &problem, model, verification)
        })?);
        if let Some(front) = &outcome.pareto {
            files.extend(
                session.figures_in(&dir, FIGURES[2], |d| pareto_figures(d, outcome, front))?,
            );
        }
    }
    if a.json {
        println!("{summary}");
    } else {
        print_report(&problem, outcome, written, verification, &files);
    }
    if !verification.ok {
        // Written for inspection, as the message says.
        session.commit_now()?;
        let bad: Vec<&str> = verification
            .constraints
            .iter()
            .filter(|c| !c.ok)
            .map(|c| c.name.as_str())
            .collect();
        anyhow::bail!(
            "the design found does not pass the forward-model check on a dense force grid ({}); written to {} for inspection",
            bad.join(", "),
            dir.display()
        );
    }
    Ok(())
}
