//! `sidenotch-design`: the design search from the command line, its outputs (design.toml,
//! summary.json, evaluations.csv, plots) and its report.

mod args;
mod figures;
mod report;
mod summary;
mod tables;

pub use args::{DesignArgs, parse_angle, parse_count_range, parse_tube};

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Parser;
use sidenotch_model::Instrument;
use sidenotch_optimizer::{DesignProblem, design, verify};

use crate::args::create_dir;
use crate::config_out::write_config;
use crate::progress::BarObserver;
use args::short_name;
use figures::{design_figure, envelope_figure, pareto_figures};
use report::print_report;
use summary::summary_json;
use tables::{write_evaluations, write_pareto};

/// Above this planned work (about 40 s on two cores, see `MAX_NOTCH_EVALUATIONS`) a run
/// announces itself.
const LONG_RUN_NOTCH_EVALUATIONS: u64 = 3_000_000;

/// Run `sidenotch-design`.
pub fn run() -> Result<()> {
    let a = match DesignArgs::try_parse() {
        Ok(a) => a,
        Err(e) => return crate::app::clap_exit(e),
    };
    crate::files::begin(a.force);
    let result = run_design(&a);
    crate::files::finish(result)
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
    "design.toml",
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
    let stem = crate::args::sanitize(name);
    for f in sidenotch_export::Format::ALL {
        v.extend(f.file_names(&stem).iter().map(|n| dir.join("cut").join(n)));
    }
    v
}

fn run_design(a: &DesignArgs) -> Result<()> {
    let problem = a.problem()?;
    problem.validate()?;
    let name = format!(
        "design-{}-{}",
        short_name(problem.target_rad.to_degrees(), "deg"),
        short_name(problem.lumen_mm, "mm")
    );
    let dir = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&name));
    // Refuse an earlier run's files before searching, not after: every file this run
    // writes, and the files of an earlier run that it would not replace.
    crate::files::own_folder(&dir, design_family);
    crate::files::plan_all(&design_outputs(a, &problem, &dir, &name))?;
    crate::files::check_stale()?;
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
    let outcome = design(&problem, &observer)?;
    observer.clear();
    let chosen = outcome.design();
    let layout = &outcome.layouts[chosen.layout];
    let inst = problem
        .base
        .to_builder()
        .notches(layout.notches(&chosen.evaluation.x))
        .name(name.clone())
        .build()?;
    create_dir(&dir)?;
    let toml_path = dir.join("design.toml");
    let text = write_config(&inst, &toml_path)?;
    // The proof: the written file, read back, through the forward model's public API.
    let written =
        Instrument::from_toml_str(&text, &toml_path.display().to_string(), &dir, "design")?;
    let verification = verify(&problem, &written, 400)?;
    let model = written.model();
    let mut files = vec![toml_path.clone()];
    // The cut files, with the wire and spark gap the design was made for.
    let cut_settings = sidenotch_export::CutSettings {
        wire_diameter_mm: problem.manufacturing.wire_diameter_mm,
        spark_gap_mm: problem.manufacturing.spark_gap_mm,
        ..sidenotch_export::CutSettings::default()
    };
    let cut = match crate::export::write_cut_files(
        &written,
        &cut_settings,
        &sidenotch_export::Dialect::default(),
        &sidenotch_export::Format::ALL,
        &dir.join("cut"),
    ) {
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
    let summary = summary_json(&problem, a, &outcome, &written, &verification, &name, &cut);
    let summary_path = dir.join("summary.json");
    crate::files::write(&summary_path, &summary)?;
    files.push(summary_path);
    let csv_path = dir.join("evaluations.csv");
    write_evaluations(&csv_path, &problem, &outcome)?;
    files.push(csv_path);
    if let Some(front) = &outcome.pareto {
        let p = dir.join("pareto.csv");
        write_pareto(&p, &outcome, front)?;
        files.push(p);
    }
    if !a.no_plot {
        files.extend(design_figure(
            &dir.join("design"),
            &problem,
            model,
            &verification,
        )?);
        files.extend(envelope_figure(
            &dir.join("envelope"),
            &problem,
            model,
            &verification,
        )?);
        if let Some(front) = &outcome.pareto {
            files.extend(pareto_figures(&dir, &outcome, front)?);
        }
    }
    if a.json {
        println!("{summary}");
    } else {
        print_report(&problem, &outcome, &written, &verification, &files);
    }
    if !verification.ok {
        // Written for inspection, as the message says.
        crate::files::commit_now()?;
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
