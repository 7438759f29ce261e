//! `sidenotch diagnose`: which physical effect is missing, and the error ladder.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
pub use sidenotch::diagnosis::Mode;
use sidenotch::diagnosis::declare_bench;
use sidenotch_measure::diagnose::Candidate;
use sidenotch_measure::{Diagnosis, Greedy, Measurements};
use sidenotch_model::Instrument;

use crate::args::{ConfigData, output_dir};
use crate::compare::ignored_text;
use crate::config_out::write_config;
use crate::figures;
use crate::files::Session;
use crate::progress::bar;

/// Arguments of `diagnose`.
#[derive(Args, Debug)]
pub struct DiagnoseArgs {
    #[command(flatten)]
    pub input: ConfigData,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Add the best significant effect, refit everything, repeat (the error ladder).
    #[arg(long)]
    pub greedy: bool,
    /// Write the final config (greedy) or the best candidate's config.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Candidates not to try, comma-separated.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub exclude: Vec<String>,
    /// Folder of the ladder plot. Default: out/diagnose-<name>/.
    #[arg(long, value_name = "DIR")]
    pub plot_dir: Option<PathBuf>,
    /// Fit per-notch rest angles (notch_set) even where the data read them at zero
    /// tension (by default those readings set them).
    #[arg(long)]
    pub fit_rest_angles: bool,
    /// What the bench had, as `[bench]` of the config would declare it: insert (a device
    /// in the lumen), tip_contact (something touching the tip). Effects that need one
    /// are credited only when it is declared.
    #[arg(long, value_name = "ITEMS", value_delimiter = ',')]
    pub bench: Vec<String>,
    /// Skip the predictive checks (leave one trial out, top-quarter extrapolation).
    #[arg(long)]
    pub no_predictive: bool,
    /// Parameters of the config to refit with every candidate and for the baseline,
    /// comma-separated: values the config only guesses (e.g. friction.mu).
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub refit: Vec<String>,
}

/// Run the diagnosis (greedy or not) with a progress bar.
pub fn run_diagnosis(
    inst: &Instrument,
    data: &Measurements,
    exclude: &[String],
    refit: &[String],
    mode: Mode,
) -> Result<Greedy> {
    let pb = bar(0, "fitting candidates");
    let progress = |done: usize, total: usize, name: &str| {
        pb.set_length(total as u64);
        pb.set_position(done as u64);
        pb.set_message(format!("fitted {name}"));
    };
    let g = sidenotch::diagnosis::run_diagnosis(inst, data, exclude, refit, mode, Some(&progress))?;
    pb.finish_and_clear();
    Ok(g)
}

fn rmse(m: &sidenotch_measure::Metrics) -> String {
    format!(
        "{:>9} {:>8}",
        m.all
            .position_rmse_mm
            .map(|p| format!("{p:.3} mm"))
            .unwrap_or_else(|| "—".into()),
        m.all
            .angle_rmse_deg
            .map(|a| format!("{a:.2}°"))
            .unwrap_or_else(|| "—".into())
    )
}

/// Position, Θ and θ_j RMSE, for the ladder.
fn rmse3(m: &sidenotch_measure::Metrics) -> String {
    format!(
        "{} {:>8}",
        rmse(m),
        m.all
            .notch_angle_rmse_deg
            .map(|a| format!("{a:.2}°"))
            .unwrap_or_else(|| "—".into())
    )
}

fn flags(c: &Candidate) -> String {
    let mut f = Vec::new();
    if !c.significant {
        f.push("not significant".to_string());
    }
    if let Some(why) = c.why_not() {
        f.push(format!("not credited: {why}"));
    } else if c.stand_in {
        f.push("stands in for something else".into());
    }
    if !c.at_bound.is_empty() && !c.stand_in {
        f.push(format!(
            "at the end of the range: {}",
            c.at_bound.join(", ")
        ));
    }
    if f.is_empty() {
        String::new()
    } else {
        format!("  ({})", f.join("; "))
    }
}

fn params(c: &Candidate) -> String {
    c.params
        .iter()
        .map(|(k, v)| match c.std_errors.get(k).copied().flatten() {
            Some(s) => format!("{k} = {v:.4} ± {s:.4}"),
            None => format!("{k} = {v:.4}"),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The diagnosis as text.
pub fn text(inst: &Instrument, data: &Measurements, d: &Diagnosis) -> String {
    let kinds = sidenotch_measure::noise::measured_kinds(data);
    let mut floor = Vec::new();
    if kinds[2] {
        floor.push(format!("{:.3} mm", d.noise_floor[1]));
    }
    if kinds[0] {
        floor.push(format!("{:.2}°", d.noise_floor[0]));
    }
    let mut s = format!(
        "{} against {}: {} (noise floor {}; {})\n",
        inst.name(),
        data.file,
        rmse(&d.baseline.metrics).trim(),
        floor.join(", "),
        d.noise.describe()
    );
    if !d.refitted.is_empty() {
        let v: Vec<String> = d
            .refitted
            .iter()
            .map(|(k, v)| format!("{k} = {v:.4}"))
            .collect();
        s += &format!(
            "baseline refitted: {} (refitted with every candidate)\n",
            v.join(", ")
        );
    }
    s += &format!("residual: {}\n{}\n", d.features.text, d.baseline.summary);
    s += " rank candidate             ΔBIC   position    angle   parameters\n";
    for (k, c) in d.candidates.iter().enumerate() {
        s += &format!(
            " {:>3}  {:<17} {:>10.1} {}  {}{}\n",
            k + 1,
            c.effect,
            c.delta_bic,
            rmse(&c.metrics),
            params(c),
            flags(c)
        );
    }
    for sk in &d.skipped {
        s += &format!("  not tried: {} ({})\n", sk.effect, sk.reason);
    }
    if let Some(p) = &d.baseline.predictive {
        s += &format!("config as given: {}\n", p.describe());
    }
    if let Some(p) = d
        .candidates
        .iter()
        .find(|c| c.eligible)
        .and_then(|c| c.predictive.as_ref())
    {
        s += &format!(
            "with {}: {}\n",
            d.best.as_deref().unwrap_or("?"),
            p.describe()
        );
    }
    for w in &d.warnings {
        s += &format!("warning: {w}\n");
    }
    s += &format!("verdict: {}\n", d.verdict);
    s
}

/// The error ladder as text: every rung's objective, criterion, every RMSE and the
/// predictive error.
pub fn ladder_text(g: &Greedy) -> String {
    let pred = |p: &Option<sidenotch_measure::predictive::Predictive>| {
        p.map(|p| format!("{:.2}σ", p.score))
            .unwrap_or_else(|| "—".into())
    };
    let mut s = String::from(
        "error ladder (all parameters refitted together at every step; χ² is the objective the fits minimise):\n",
    );
    s += "step effect                     χ²          BIC  position    angle  notch θ  predictive  parameters\n";
    let b = &g.first.baseline;
    s += &format!(
        "   0  {:<17} {:>12.1} {:>12.1} {}  {:>10}\n",
        "baseline",
        b.chi2,
        b.bic,
        rmse3(&b.metrics),
        pred(&b.predictive)
    );
    for (k, st) in g.ladder.iter().enumerate() {
        let p: Vec<String> = st
            .params
            .iter()
            .map(|(k, v)| format!("{k} = {v:.4}"))
            .collect();
        s += &format!(
            " {:>3}  +{:<16} {:>12.1} {:>12.1} {}  {:>10}  {}\n",
            k + 1,
            st.effect,
            st.chi2,
            st.bic,
            rmse3(&st.metrics),
            pred(&st.predictive),
            p.join(", ")
        );
    }
    if !g.stopped.is_empty() {
        s += &format!("stopped: {}\n", g.stopped);
    }
    s += &format!("final: {}\n", g.final_verdict);
    s
}

/// Run `diagnose`: every candidate effect fitted and ranked (`--greedy`: the ladder and its
/// figure), the final config (`--out`).
pub fn run(a: DiagnoseArgs, session: &Session) -> Result<()> {
    let (inst, data) = a.input.load()?;
    let inst = declare_bench(inst, &a.bench, "--bench")?;
    sidenotch_measure::diagnose::check_exclude(&a.exclude)?;
    let t = std::time::Instant::now();
    let mode = Mode {
        greedy: a.greedy,
        fit_rest_angles: a.fit_rest_angles,
        no_predictive: a.no_predictive,
    };
    // Every output refused before any work.
    if a.greedy {
        let dir = output_dir(a.plot_dir.as_deref(), "diagnose", inst.name());
        session.check_figure(&dir.join("ladder"))?;
    }
    if let Some(out) = &a.out {
        session.check_new(out)?;
    }
    let g = run_diagnosis(&inst, &data, &a.exclude, &a.refit, mode)?;
    let seconds = t.elapsed().as_secs_f64();
    let mut written = Vec::new();
    if a.greedy && !g.ladder.is_empty() {
        let dir = output_dir(a.plot_dir.as_deref(), "diagnose", inst.name());
        session.create_dir(&dir)?;
        // Angles-only data: the ladder of the Θ RMSE.
        let by_angle = g.first.baseline.metrics.all.position_rmse_mm.is_none();
        let value = |m: &sidenotch_measure::Metrics| {
            if by_angle {
                m.all.angle_rmse_deg.unwrap_or(f64::NAN)
            } else {
                m.all.position_rmse_mm.unwrap_or(f64::NAN)
            }
        };
        let mut steps = vec![("baseline".to_string(), value(&g.first.baseline.metrics))];
        steps.extend(
            g.ladder
                .iter()
                .map(|s| (format!("+{}", s.effect), value(&s.metrics))),
        );
        let (floor, label) = if by_angle {
            (g.first.noise_floor[0], "Θ RMSE [deg]")
        } else {
            (g.first.noise_floor[1], "position RMSE [mm]")
        };
        written.extend(session.figure(&dir.join("ladder"), |b| {
            figures::ladder_figure(b, &steps, floor, label)
        })?);
    }
    if let Some(out) = &a.out {
        write_config(session, &g.instrument, out)?;
        written.push(out.clone());
    }
    if a.json {
        let mut v = if a.greedy {
            serde_json::to_value(&g)?
        } else {
            serde_json::to_value(&g.first)?
        };
        v["seconds"] = serde_json::json!(seconds);
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!("{}", text(&inst, &data, &g.first));
        if a.greedy {
            print!("{}", ladder_text(&g));
        }
        println!(
            "({} model evaluations, {seconds:.2} s)",
            g.first.evaluations
        );
    }
    for note in ignored_text(&data) {
        eprintln!("{note}");
    }
    if !written.is_empty() {
        let files: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        eprintln!("wrote {}", files.join(", "));
    }
    Ok(())
}
