//! `sidenotch-design`: the design search from the command line, its outputs (design.toml,
//! summary.json, evaluations.csv, plots) and its report.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Parser, ValueEnum};
use serde::Serialize;
use sidenotch_model::{Instrument, Outline, Solver, lateral_range};
use sidenotch_optimizer::{
    BaseMaterial, ConstraintReport, DesignOutcome, DesignProblem, EnvelopeCriterion, Objective,
    Verification, YieldEstimate, base_instrument, constraint_names, design, verify,
};

use crate::args::{LENGTH_UNITS, create_dir, parse_length, parse_quantity, parse_temperature};
use crate::config_out::write_config;
use crate::error::input;
use crate::figures::shape_of;
use crate::output::num;
use crate::progress::BarObserver;

/// Lumen criteria of `--envelope`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EnvelopeArg {
    /// Lateral extent of the whole outline within the lumen (default, stricter).
    Outline,
    /// y of every O2/O3 below the lumen diameter (paper §4.3).
    Paper,
}

/// Objectives of `--objective`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// Wire force needed to reach the target.
    Force,
    /// Bending length Σ (L_j + h_j).
    Length,
    /// Peak strain at the target.
    Strain,
}

/// Design a side-notched tube instrument: notch depths, openings and tooth heights that
/// reach a bending angle inside a lumen, proven by the forward model.
#[derive(Parser, Debug)]
#[command(name = "sidenotch-design", version, about, long_about = None)]
pub struct DesignArgs {
    /// Total bending angle to reach, e.g. 180deg, 3.14rad (a bare number is degrees).
    #[arg(long, value_name = "ANGLE", allow_hyphen_values = true)]
    pub target: String,
    /// Diameter of the lumen the instrument bends in, e.g. 12mm, 1.2cm.
    #[arg(long, value_name = "DIAMETER", allow_hyphen_values = true)]
    pub lumen: String,
    /// Tube outer × inner diameter, e.g. 2.3x2.0mm.
    #[arg(
        long,
        value_name = "ODxID",
        default_value = "2.3x2.0mm",
        allow_hyphen_values = true
    )]
    pub tube: String,
    /// Material: a preset (niti-annealed), a stress–strain CSV, or linear:E (MPa).
    #[arg(
        long,
        value_name = "MATERIAL",
        default_value = "niti-annealed",
        allow_hyphen_values = true
    )]
    pub material: String,
    /// Wire friction coefficient μ (0: no friction).
    #[arg(
        long,
        value_name = "MU",
        default_value = "0.2",
        allow_hyphen_values = true
    )]
    pub mu: f64,
    /// Take tube, material and effects from this config instead (its notches are ignored;
    /// --tube, --material and --mu are then not used).
    #[arg(long, value_name = "CONFIG")]
    pub like: Option<PathBuf>,
    /// Temperature of use, e.g. 37C (body) or 310.15K: the preset's plateaus move by
    /// stress_rate_mpa_per_k per kelvin from the law's reference temperature (a bench
    /// calibration at 20 °C by default). Default: the reference temperature.
    #[arg(long, value_name = "TEMP", allow_hyphen_values = true)]
    pub temperature: Option<String>,
    /// Largest wire force, e.g. 5N, 500mN.
    #[arg(
        long,
        value_name = "FORCE",
        default_value = "5N",
        allow_hyphen_values = true
    )]
    pub max_force: String,
    /// Largest outer-fibre strain at closure, e.g. 6% or 0.06.
    #[arg(
        long,
        value_name = "STRAIN",
        default_value = "6%",
        allow_hyphen_values = true
    )]
    pub strain_limit: String,
    /// Notch counts searched: N or LO..HI.
    #[arg(
        long,
        value_name = "RANGE",
        default_value = "4..10",
        allow_hyphen_values = true
    )]
    pub notches: String,
    /// Largest bending length Σ (L_j + h_j).
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "30mm",
        allow_hyphen_values = true
    )]
    pub max_length: String,
    /// EDM wire diameter.
    #[arg(
        long,
        value_name = "DIAMETER",
        default_value = "0.25mm",
        allow_hyphen_values = true
    )]
    pub wire: String,
    /// Spark gap (the smallest opening is wire + 2 × gap).
    #[arg(
        long,
        value_name = "GAP",
        default_value = "0.02mm",
        allow_hyphen_values = true
    )]
    pub spark_gap: String,
    /// Smallest tooth height.
    #[arg(
        long,
        value_name = "HEIGHT",
        default_value = "0.5mm",
        allow_hyphen_values = true
    )]
    pub min_tooth: String,
    /// Smallest remaining beam thickness OD − g.
    #[arg(
        long,
        value_name = "THICKNESS",
        default_value = "0.1mm",
        allow_hyphen_values = true
    )]
    pub min_beam: String,
    /// Largest notch opening searched.
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "2.5mm",
        allow_hyphen_values = true
    )]
    pub max_opening: String,
    /// Largest tooth height searched.
    #[arg(
        long,
        value_name = "HEIGHT",
        default_value = "3mm",
        allow_hyphen_values = true
    )]
    pub max_tooth: String,
    /// Lumen criterion.
    #[arg(long, value_enum, default_value_t = EnvelopeArg::Outline)]
    pub envelope: EnvelopeArg,
    /// What to minimise.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Force)]
    pub objective: ObjectiveArg,
    /// Also compute the Pareto front over force × length × strain (pareto.csv, plots).
    #[arg(long)]
    pub pareto: bool,
    /// Require the notches to close in order from the tip.
    #[arg(long)]
    pub tip_first: bool,
    /// Allow Θ_max at most this far above the target, so that closure stops the bend
    /// near it (not a constraint by default), e.g. 20deg.
    #[arg(long, value_name = "ANGLE")]
    pub max_overbend: Option<String>,
    /// EDM error (±, uniform) on every notch dimension for the yield; 0 turns it off.
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "0.01mm",
        allow_hyphen_values = true
    )]
    pub tolerance: String,
    /// Monte Carlo parts per refined design.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub yield_samples: usize,
    /// Yield a design must keep, e.g. 90%.
    #[arg(
        long,
        value_name = "SHARE",
        default_value = "90%",
        allow_hyphen_values = true
    )]
    pub min_yield: String,
    /// Space-filling samples per notch count (at most 65536).
    #[arg(long, value_name = "N", default_value_t = 4096)]
    pub samples: usize,
    /// Designs refined by SQP.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub finalists: usize,
    /// Seed of every random source.
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    pub seed: u64,
    /// Output folder. Default: results/design-<target>-<lumen>/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print summary.json instead of the report.
    #[arg(long)]
    pub json: bool,
    /// Do not draw the plots.
    #[arg(long)]
    pub no_plot: bool,
    /// Overwrite files of an earlier run in the output folder.
    #[arg(long)]
    pub force: bool,
    /// Leave the run's own timings out of summary.json (null), so that the same inputs and
    /// seed give the same bytes.
    #[arg(long)]
    pub reproducible: bool,
}

const ANGLE_UNITS: &[(&str, f64)] = &[
    ("deg", std::f64::consts::PI / 180.0),
    ("°", std::f64::consts::PI / 180.0),
    ("rad", 1.0),
    ("", std::f64::consts::PI / 180.0),
];
const FORCE_UNITS: &[(&str, f64)] = &[("N", 1.0), ("mN", 1e-3)];
const SHARE_UNITS: &[(&str, f64)] = &[("%", 0.01)];

/// An angle \[rad\]; a bare number is in degrees.
pub fn parse_angle(text: &str, what: &str) -> Result<f64> {
    let t = text.trim();
    let bare = t.parse::<f64>().is_ok();
    let v = parse_quantity(t, ANGLE_UNITS, what)?;
    Ok(if bare { v.to_radians() } else { v })
}

/// `ODxID` with an optional length unit, e.g. `2.3x2.0mm` → (2.3, 2.0).
pub fn parse_tube(text: &str) -> Result<(f64, f64)> {
    let t = text.trim();
    let (unit, factor) = LENGTH_UNITS
        .iter()
        .find(|(u, _)| t.ends_with(u))
        .map(|(u, f)| (*u, *f))
        .unwrap_or(("", 1.0));
    let body = &t[..t.len() - unit.len()];
    let parts: Vec<&str> = body.split(['x', 'X', '×']).collect();
    if parts.len() != 2 {
        return Err(input(format!(
            "--tube: `{text}` must be OD x ID, e.g. 2.3x2.0mm"
        )));
    }
    let od = parse_quantity(parts[0], &[], "--tube")? * factor;
    let id = parse_quantity(parts[1], &[], "--tube")? * factor;
    Ok((od, id))
}

/// `N` or `LO..HI` (also `LO-HI`).
pub fn parse_count_range(text: &str) -> Result<(usize, usize)> {
    let t = text.trim();
    let bad = || {
        input(format!(
            "--notches: `{text}` must be a count (6) or a range (4..10)"
        ))
    };
    let parse = |s: &str| s.trim().parse::<usize>().map_err(|_| bad());
    if let Some((a, b)) = t.split_once("..").or_else(|| t.split_once('-')) {
        Ok((parse(a)?, parse(b.trim_start_matches('='))?))
    } else {
        let n = parse(t)?;
        Ok((n, n))
    }
}

/// A share in [0, 1] from `90%` or `0.9`.
fn parse_share(text: &str, what: &str) -> Result<f64> {
    parse_quantity(text, SHARE_UNITS, what)
}

/// The material option.
fn parse_material(text: &str) -> Result<BaseMaterial> {
    let t = text.trim();
    if let Some(e) = t.strip_prefix("linear:") {
        let e = parse_quantity(e, &[("MPa", 1.0), ("GPa", 1e3)], "--material")?;
        return Ok(BaseMaterial::Linear(e));
    }
    if t.ends_with(".csv") {
        let p = PathBuf::from(t);
        let abs = p
            .canonicalize()
            .map_err(|e| input(format!("--material: {t}: {e}")))?;
        return Ok(BaseMaterial::Curve(abs));
    }
    Ok(BaseMaterial::Preset(t.to_string()))
}

/// A value with 4 decimals at most, trailing zeros trimmed (for the report).
fn short(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// Degrees from radians lose the last digit (180 → 179.99999999999997): round to 1e-9.
fn round9(v: f64) -> f64 {
    (v * 1e9).round() / 1e9
}

/// `180deg`, `92.5deg`: short names for folders.
fn short_name(v: f64, unit: &str) -> String {
    let s = format!("{:.3}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s}{unit}")
}

impl DesignArgs {
    /// The design problem the options state.
    pub fn problem(&self) -> Result<DesignProblem> {
        let target = parse_angle(&self.target, "--target")?;
        let lumen = parse_length(&self.lumen, "--lumen")?;
        let base = match &self.like {
            Some(path) => {
                let mut inst = Instrument::load(path)?;
                // An effect with one value per notch (rest angles) belongs to that
                // instrument's notches, not to the stock: a new design starts without it.
                let per_notch = |name: &str| {
                    sidenotch_model::effects::lookup(name)
                        .is_some_and(|e| (e.make)(1).params().len() != (e.make)(2).params().len())
                };
                let dropped: Vec<&'static str> = inst
                    .effects
                    .iter()
                    .map(|e| e.name())
                    .filter(|n| per_notch(n))
                    .collect();
                inst.effects.retain(|e| !per_notch(e.name()));
                if !dropped.is_empty() {
                    eprintln!(
                        "--like {}: {} left out (one value per notch of that instrument, not a property of the stock)",
                        path.display(),
                        dropped.join(", ")
                    );
                }
                inst
            }
            None => {
                let (od, id) = parse_tube(&self.tube)?;
                base_instrument(od, id, &parse_material(&self.material)?, self.mu)?
            }
        };
        let mut base = base;
        if let Some(t) = &self.temperature {
            let t = parse_temperature(t)?;
            if !base.material.is_preset() {
                return Err(input(
                    "--temperature: only a built-in preset moves with temperature (a measured curve belongs to the temperature it was measured at; a linear material has no plateau)",
                ));
            }
            base.thermal.temperature_c = Some(t);
            base.model()
                .map_err(|e| input(format!("--temperature: {e}")))?;
        }
        let mut p = DesignProblem::new(target, lumen, base);
        p.max_force_n = parse_quantity(&self.max_force, FORCE_UNITS, "--max-force")?;
        let strain = parse_share(&self.strain_limit, "--strain-limit")?;
        p.strain_limit = strain;
        p.notch_count = parse_count_range(&self.notches)?;
        p.max_length_mm = parse_length(&self.max_length, "--max-length")?;
        let m = &mut p.manufacturing;
        m.wire_diameter_mm = parse_length(&self.wire, "--wire")?;
        m.spark_gap_mm = parse_length(&self.spark_gap, "--spark-gap")?;
        m.min_tooth_mm = parse_length(&self.min_tooth, "--min-tooth")?;
        m.min_beam_mm = parse_length(&self.min_beam, "--min-beam")?;
        m.max_opening_mm = parse_length(&self.max_opening, "--max-opening")?;
        m.max_tooth_mm = parse_length(&self.max_tooth, "--max-tooth")?;
        p.envelope = match self.envelope {
            EnvelopeArg::Outline => EnvelopeCriterion::Outline,
            EnvelopeArg::Paper => EnvelopeCriterion::Paper,
        };
        p.objective = match self.objective {
            ObjectiveArg::Force => Objective::Force,
            ObjectiveArg::Length => Objective::Length,
            ObjectiveArg::Strain => Objective::Strain,
        };
        p.pareto = self.pareto;
        p.tip_first = self.tip_first;
        p.max_overbend_rad = self
            .max_overbend
            .as_deref()
            .map(|t| parse_angle(t, "--max-overbend"))
            .transpose()?;
        p.robustness.tolerance_mm = parse_length(&self.tolerance, "--tolerance")?;
        p.robustness.samples = self.yield_samples;
        p.robustness.min_yield = parse_share(&self.min_yield, "--min-yield")?;
        p.search.samples_per_count = self.samples;
        p.search.finalists = self.finalists;
        p.search.seed = self.seed;
        Ok(p)
    }
}

/// The inputs as recorded in summary.json.
#[derive(Serialize)]
struct Inputs<'a> {
    target_deg: f64,
    lumen_mm: f64,
    outer_diameter_mm: f64,
    inner_diameter_mm: f64,
    material: String,
    base_config: Option<String>,
    effects: Vec<&'static str>,
    mu: f64,
    max_force_n: f64,
    strain_limit: f64,
    notch_count: (usize, usize),
    max_length_mm: f64,
    manufacturing: &'a sidenotch_optimizer::Manufacturing,
    envelope: &'static str,
    objective: &'static str,
    pareto: bool,
    tip_first: bool,
    max_overbend_deg: Option<f64>,
    robustness: &'a sidenotch_optimizer::Robustness,
    search: &'a sidenotch_optimizer::SearchSettings,
    seed: u64,
}

#[derive(Serialize)]
struct NotchOut {
    notch: usize,
    depth_mm: f64,
    beam_length_mm: f64,
    tooth_height_mm: f64,
    beam_thickness_mm: f64,
    theta_max_deg: f64,
    closure_strain: f64,
}

#[derive(Serialize)]
struct Objectives {
    force_n: Option<f64>,
    length_mm: f64,
    peak_strain: f64,
}

#[derive(Serialize)]
struct FinalistOut {
    n: usize,
    chosen: bool,
    feasible: bool,
    force_n: Option<f64>,
    length_mm: Option<f64>,
    peak_strain: Option<f64>,
    envelope_mm: Option<f64>,
    backoff_sigma: f64,
    status: String,
    iterations: usize,
    yield_fraction: Option<f64>,
}

#[derive(Serialize)]
struct SearchOut {
    explored: usize,
    finalists: Vec<FinalistOut>,
    choice: String,
    depth_range_mm: (f64, f64),
    threads: usize,
}

#[derive(Serialize)]
struct Summary<'a> {
    tool: &'static str,
    version: &'static str,
    inputs: Inputs<'a>,
    design: DesignOut,
    constraints: &'a [ConstraintReport],
    objectives: Objectives,
    #[serde(rename = "yield")]
    yield_estimate: Option<&'a YieldEstimate>,
    verification: &'a Verification,
    search: SearchOut,
    candidates_evaluated: u64,
    run_time_s: Option<f64>,
    candidates_per_second: Option<f64>,
    stages: Option<&'a [sidenotch_optimizer::StageTiming]>,
    /// The wire-EDM files written into `cut/` (or why they could not be).
    cut_files: &'a serde_json::Value,
}

#[derive(Serialize)]
struct DesignOut {
    name: String,
    file: String,
    n: usize,
    theta_max_deg: f64,
    notches: Vec<NotchOut>,
}

/// Above this planned work (about a minute on two cores) a run announces itself.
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
    let top = [
        "design.toml",
        "summary.json",
        "evaluations.csv",
        "pareto.csv",
        "design.svg",
        "design.png",
        "envelope.svg",
        "envelope.png",
        "pareto-length.svg",
        "pareto-length.png",
        "pareto-strain.svg",
        "pareto-strain.png",
    ];
    if rel.components().count() == 1 {
        return top.contains(&name.as_ref());
    }
    let in_cut = rel.parent().is_some_and(|p| p == Path::new("cut"));
    let cut_file = ["dxf", "nc", "svg"]
        .iter()
        .any(|e| rel.extension().is_some_and(|x| x == *e))
        || name.ends_with("-sheet.md")
        || name.ends_with("-sheet.csv");
    in_cut && cut_file
}

/// Every file a run with these options writes (the cut files by the design's name).
fn design_outputs(a: &DesignArgs, problem: &DesignProblem, dir: &Path, name: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = ["design.toml", "summary.json", "evaluations.csv"]
        .iter()
        .map(|f| dir.join(f))
        .collect();
    if problem.pareto {
        v.push(dir.join("pareto.csv"));
    }
    if !a.no_plot {
        let mut figs = vec!["design", "envelope"];
        if problem.pareto {
            figs.extend(["pareto-length", "pareto-strain"]);
        }
        for f in figs {
            v.extend(crate::files::figure_files(&dir.join(f)));
        }
    }
    let stem = crate::args::sanitize(name);
    for f in [".dxf", ".nc", ".svg", "-sheet.md", "-sheet.csv"] {
        v.push(dir.join("cut").join(format!("{stem}{f}")));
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
    let mut inst = problem.base.clone();
    inst.notches = layout.notches(&chosen.evaluation.x);
    inst.name = name.clone();
    create_dir(&dir)?;
    let toml_path = dir.join("design.toml");
    let text = write_config(&inst, &toml_path)?;
    // The proof: the written file, read back, through the forward model's public API.
    let written =
        Instrument::from_toml_str(&text, &toml_path.display().to_string(), &dir, "design")?;
    let verification = verify(&problem, &written, 400)?;
    let model = written.model()?;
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
            &model,
            &verification,
        )?);
        files.extend(envelope_figure(
            &dir.join("envelope"),
            &problem,
            &model,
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

fn summary_json(
    problem: &DesignProblem,
    a: &DesignArgs,
    outcome: &DesignOutcome,
    inst: &Instrument,
    v: &Verification,
    name: &str,
    cut: &serde_json::Value,
) -> String {
    let chosen = outcome.design();
    let r = chosen.evaluation.responses.as_ref();
    let model = inst.model().ok();
    let notches = inst
        .notches
        .iter()
        .enumerate()
        .map(|(j, t)| NotchOut {
            notch: j + 1,
            depth_mm: t.depth_mm,
            beam_length_mm: t.beam_length_mm,
            tooth_height_mm: t.tooth_height_mm,
            beam_thickness_mm: inst.outer_diameter_mm - t.depth_mm,
            theta_max_deg: model
                .as_ref()
                .map_or(f64::NAN, |m| m.notches[j].theta_max.to_degrees()),
            closure_strain: model.as_ref().map_or(f64::NAN, |m| {
                m.notches[j].peak_strain(m.notches[j].theta_max)
            }),
        })
        .collect();
    let summary = Summary {
        tool: "sidenotch-design",
        version: env!("CARGO_PKG_VERSION"),
        inputs: Inputs {
            target_deg: round9(problem.target_rad.to_degrees()),
            lumen_mm: problem.lumen_mm,
            outer_diameter_mm: problem.base.outer_diameter_mm,
            inner_diameter_mm: problem.base.inner_diameter_mm,
            material: problem.material_name(),
            base_config: a.like.as_ref().map(|p| p.display().to_string()),
            effects: problem.base.effects.iter().map(|e| e.name()).collect(),
            mu: problem.mu(),
            max_force_n: problem.max_force_n,
            strain_limit: problem.strain_limit,
            notch_count: problem.notch_count,
            max_length_mm: problem.max_length_mm,
            manufacturing: &problem.manufacturing,
            envelope: problem.envelope.as_str(),
            objective: problem.objective.as_str(),
            pareto: problem.pareto,
            tip_first: problem.tip_first,
            max_overbend_deg: problem.max_overbend_rad.map(|o| round9(o.to_degrees())),
            robustness: &problem.robustness,
            search: &problem.search,
            seed: problem.search.seed,
        },
        design: DesignOut {
            name: name.to_string(),
            file: "design.toml".into(),
            n: inst.notches.len(),
            theta_max_deg: model
                .as_ref()
                .map_or(f64::NAN, |m| m.theta_max_total().to_degrees()),
            notches,
        },
        constraints: &v.constraints,
        objectives: Objectives {
            force_n: v.force_n,
            length_mm: r.map_or(f64::NAN, |r| r.length_mm),
            peak_strain: v.peak_strain,
        },
        yield_estimate: chosen.yield_estimate.as_ref(),
        verification: v,
        search: SearchOut {
            explored: outcome
                .records
                .iter()
                .filter(|r| {
                    matches!(
                        r.origin,
                        sidenotch_optimizer::explore::Origin::Pattern
                            | sidenotch_optimizer::explore::Origin::Box
                    )
                })
                .count(),
            finalists: outcome
                .finalists
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    let r = f.evaluation.responses.as_ref();
                    FinalistOut {
                        n: f.n,
                        chosen: i == outcome.chosen,
                        feasible: f.evaluation.feasible(),
                        force_n: r.and_then(|r| r.force_n),
                        length_mm: r.map(|r| r.length_mm),
                        peak_strain: r.map(|r| r.peak_strain),
                        envelope_mm: r.map(|r| r.envelope.measure(problem.envelope)),
                        backoff_sigma: f.backoff,
                        status: format!("{:?}", f.status),
                        iterations: f.history.len(),
                        yield_fraction: f.yield_estimate.as_ref().map(|y| y.yield_fraction),
                    }
                })
                .collect(),
            choice: outcome.choice.clone(),
            depth_range_mm: (outcome.depth.min_mm, outcome.depth.max_mm),
            threads: outcome.threads,
        },
        candidates_evaluated: outcome.evaluations,
        run_time_s: (!a.reproducible).then_some(outcome.seconds),
        candidates_per_second: (!a.reproducible)
            .then(|| outcome.evaluations as f64 / outcome.seconds.max(1e-9)),
        stages: (!a.reproducible).then_some(outcome.stages.as_slice()),
        cut_files: cut,
    };
    serde_json::to_string_pretty(&summary).expect("the summary serializes")
}

fn write_evaluations(path: &Path, problem: &DesignProblem, outcome: &DesignOutcome) -> Result<()> {
    let n_max = outcome.layouts.iter().map(|l| l.n).max().unwrap_or(0);
    crate::files::check_new(path)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "id",
        "origin",
        "n",
        "feasible",
        "violation",
        "force_N",
        "force_merit_N",
        "length_mm",
        "peak_strain",
        "theta_max_deg",
        "envelope_mm",
        "extent_mm",
        "o23_max_mm",
        "closure_strain_max",
        "snap",
        "most_violated",
        "failure",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for (k, d) in ["depth", "beam_length", "tooth_height"].iter().enumerate() {
        let _ = k;
        header.extend((1..=n_max).map(|j| format!("{d}_{j}_mm")));
    }
    w.write_record(&header)?;
    for (id, rec) in outcome.records.iter().enumerate() {
        let e = &rec.evaluation;
        let names = constraint_names(problem, e.n);
        let worst =
            e.g.iter()
                .enumerate()
                .filter(|(_, g)| **g > 0.0)
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, _)| names[i].clone())
                .unwrap_or_default();
        let r = e.responses.as_ref();
        let opt = |v: Option<f64>| v.map(num).unwrap_or_default();
        let mut row = vec![
            id.to_string(),
            rec.origin.as_str().to_string(),
            e.n.to_string(),
            e.feasible().to_string(),
            num(e.violation()),
            opt(r.and_then(|r| r.force_n)),
            opt(r.map(|r| r.force_merit_n)),
            opt(r.map(|r| r.length_mm)),
            opt(r.map(|r| r.peak_strain)),
            opt(r.map(|r| r.theta_max_rad.to_degrees())),
            opt(r.map(|r| r.envelope.measure(problem.envelope))),
            opt(r.map(|r| r.envelope.extent_mm)),
            opt(r.map(|r| r.envelope.o23_mm)),
            opt(r.map(|r| r.closure_strain.iter().cloned().fold(0.0, f64::max))),
            r.map(|r| r.snap.to_string()).unwrap_or_default(),
            worst,
            e.failure.clone().unwrap_or_default(),
        ];
        for k in 0..3 {
            for j in 0..n_max {
                row.push(if j < e.n {
                    num(e.x[k * e.n + j])
                } else {
                    String::new()
                });
            }
        }
        w.write_record(&row)?;
    }
    crate::files::write_csv(path, w)
}

fn write_pareto(path: &Path, outcome: &DesignOutcome, front: &[usize]) -> Result<()> {
    crate::files::check_new(path)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "evaluation_id",
        "n",
        "force_N",
        "length_mm",
        "peak_strain",
        "design",
    ])?;
    for &i in front {
        let e = &outcome.records[i].evaluation;
        let r = e.responses.as_ref().expect("feasible");
        let dims: Vec<String> = (0..e.n)
            .map(|j| {
                format!(
                    "{}/{}/{}",
                    num(e.x[j]),
                    num(e.x[e.n + j]),
                    num(e.x[2 * e.n + j])
                )
            })
            .collect();
        w.write_record([
            i.to_string(),
            e.n.to_string(),
            num(r.force_merit_n),
            num(r.length_mm),
            num(r.peak_strain),
            dims.join(" "),
        ])?;
    }
    crate::files::write_csv(path, w)
}

/// Forces from rest to the end force at which the figures draw the tube.
fn figure_forces(v: &Verification, problem: &DesignProblem) -> f64 {
    v.force_n.unwrap_or(problem.max_force_n)
}

/// Shapes at several loads inside the lumen walls, and Θ(F).
fn design_figure(
    base: &Path,
    problem: &DesignProblem,
    model: &sidenotch_model::Model,
    v: &Verification,
) -> Result<Vec<PathBuf>> {
    use sidenotch_plot::{Chart, Series, Style};
    let mut solver = Solver::new(model);
    let end = figure_forces(v, problem);
    let forces: Vec<f64> = (0..=5).map(|k| end * k as f64 / 5.0).collect();
    let states = solver.loading_curve(&forces)?;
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
fn envelope_figure(
    base: &Path,
    problem: &DesignProblem,
    model: &sidenotch_model::Model,
    v: &Verification,
) -> Result<Vec<PathBuf>> {
    use sidenotch_plot::{Chart, Series, Style};
    let mut solver = Solver::new(model);
    let end = figure_forces(v, problem);
    let forces: Vec<f64> = (0..=300).map(|k| end * k as f64 / 300.0).collect();
    let states = solver.loading_curve(&forces)?;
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

fn pareto_figures(dir: &Path, outcome: &DesignOutcome, front: &[usize]) -> Result<Vec<PathBuf>> {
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

fn print_report(
    problem: &DesignProblem,
    outcome: &DesignOutcome,
    inst: &Instrument,
    v: &Verification,
    files: &[PathBuf],
) {
    let chosen = outcome.design();
    println!(
        "sidenotch-design: {:.1}° in a {} mm lumen; tube {} × {} mm, {}, μ = {}",
        problem.target_rad.to_degrees(),
        num(problem.lumen_mm),
        num(problem.base.outer_diameter_mm),
        num(problem.base.inner_diameter_mm),
        problem.material_name(),
        num((problem.mu() * 1e4).round() / 1e4)
    );
    let length: f64 = inst
        .notches
        .iter()
        .map(|t| t.beam_length_mm + t.tooth_height_mm)
        .sum();
    match v.force_n {
        Some(f) => println!(
            "design: {} notches, bending length {:.2} mm, reaches {:.1}° at {:.3} N (limit {} N)",
            inst.notches.len(),
            length,
            problem.target_rad.to_degrees(),
            f,
            num(problem.max_force_n)
        ),
        None => println!(
            "design: {} notches, bending length {:.2} mm, does not reach the target below {} N",
            inst.notches.len(),
            length,
            num(problem.max_force_n)
        ),
    }
    println!("   j   depth g   opening L   tooth h   beam OD−g   [mm]");
    for (j, t) in inst.notches.iter().enumerate() {
        println!(
            "  {:>2}   {:>7.4}   {:>9.4}   {:>7.4}   {:>9.4}",
            j + 1,
            t.depth_mm,
            t.beam_length_mm,
            t.tooth_height_mm,
            inst.outer_diameter_mm - t.depth_mm
        );
    }
    println!(
        "constraints, checked by the forward model on {} forces from the written design.toml:",
        v.forces_checked
    );
    for c in &v.constraints {
        let rel = match c.bound {
            sidenotch_optimizer::verify::Bound::Max => "≤",
            sidenotch_optimizer::verify::Bound::Min => "≥",
        };
        println!(
            "  {:<17} {:>9} {rel} {:<7} {:<4} margin {:>8}  {}",
            c.name,
            short(c.value),
            short(c.limit),
            c.unit.split(' ').next().unwrap_or(""),
            short(c.margin),
            if c.ok { "ok" } else { "VIOLATED" }
        );
    }
    if let Some(y) = &chosen.yield_estimate {
        let fails: Vec<String> = y.failures.iter().map(|(k, v)| format!("{k} {v}")).collect();
        println!(
            "yield under ±{} mm EDM errors on every notch dimension: {:.1} % ({}/{} parts, 95 % interval {:.1}–{:.1} %){}",
            num(y.tolerance_mm),
            100.0 * y.yield_fraction,
            y.passed,
            y.samples,
            100.0 * y.interval_95.0,
            100.0 * y.interval_95.1,
            if fails.is_empty() {
                String::new()
            } else {
                format!("; failing: {}", fails.join(", "))
            }
        );
    }
    println!("closing order under loading: {:?}", v.closing_order);
    let stages: Vec<String> = outcome
        .stages
        .iter()
        .map(|st| {
            format!(
                "{} {} in {:.1} s ({:.0}/s)",
                st.stage,
                st.evaluations,
                st.seconds,
                st.evaluations as f64 / st.seconds.max(1e-9)
            )
        })
        .collect();
    println!(
        "search: {} candidates in {:.1} s ({:.0}/s on {} threads: {}); {}",
        outcome.evaluations,
        outcome.seconds,
        outcome.evaluations as f64 / outcome.seconds.max(1e-9),
        outcome.threads,
        stages.join(", "),
        outcome.choice
    );
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    println!("wrote {}", names.join(", "));
}
