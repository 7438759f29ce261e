//! `sidenotch diagnose`: which physical effect is missing, and the error ladder.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use sidenotch_measure::diagnose::Candidate;
use sidenotch_measure::{DiagnoseSettings, Diagnosis, Greedy, Measurements, diagnose, greedy};
use sidenotch_model::Instrument;

use crate::args::{ConfigData, create_dir, output_dir};
use crate::compare::ignored_text;
use crate::config_out::write_config;
use crate::figures;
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
}

/// Run the diagnosis (greedy or not) with a progress bar.
pub fn run_diagnosis(
    inst: &Instrument,
    data: &Measurements,
    exclude: &[String],
    is_greedy: bool,
    fit_rest_angles: bool,
) -> Result<Greedy> {
    let pb = bar(0, "fitting candidates");
    let progress = |done: usize, total: usize, name: &str| {
        pb.set_length(total as u64);
        pb.set_position(done as u64);
        pb.set_message(format!("fitted {name}"));
    };
    let settings = DiagnoseSettings {
        exclude: exclude.to_vec(),
        progress: Some(&progress),
        fit: sidenotch_measure::FitSettings {
            pin_rest_angles: !fit_rest_angles,
            ..Default::default()
        },
    };
    let g = if is_greedy {
        greedy(inst, data, &settings)?
    } else {
        let first = diagnose(inst, data, &settings)?;
        let instrument = first
            .candidates
            .first()
            .filter(|c| c.significant)
            .map(|c| c.instrument.clone())
            .unwrap_or_else(|| inst.clone());
        Greedy {
            final_metrics: first
                .candidates
                .first()
                .filter(|c| c.significant)
                .map(|c| c.metrics)
                .unwrap_or(first.baseline.metrics),
            final_verdict: first.verdict.clone(),
            first,
            ladder: Vec::new(),
            instrument,
        }
    };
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
    let mut s = format!(
        "{} against {}: {} (noise floor {:.3} mm, {:.2}°; {})\n",
        inst.name,
        data.file,
        rmse(&d.baseline.metrics).trim(),
        d.noise_floor[1],
        d.noise_floor[0],
        d.noise.describe()
    );
    s += &format!("residual: {}\n{}\n", d.features.text, d.baseline.summary);
    s += " rank candidate             ΔBIC   position    angle   parameters\n";
    for (k, c) in d.candidates.iter().enumerate() {
        s += &format!(
            " {:>3}  {:<17} {:>10.1} {}  {}{}{}\n",
            k + 1,
            c.effect,
            c.delta_bic,
            rmse(&c.metrics),
            params(c),
            if c.significant {
                ""
            } else {
                "  (not significant)"
            },
            if c.at_bound.is_empty() {
                String::new()
            } else {
                format!("  (at the end of the range: {})", c.at_bound.join(", "))
            }
        );
    }
    for sk in &d.skipped {
        s += &format!("  not tried: {} ({})\n", sk.effect, sk.reason);
    }
    s += &format!("verdict: {}\n", d.verdict);
    s
}

pub fn run(a: DiagnoseArgs) -> Result<()> {
    let (inst, data) = a.input.load()?;
    let t = std::time::Instant::now();
    let g = run_diagnosis(&inst, &data, &a.exclude, a.greedy, a.fit_rest_angles)?;
    let seconds = t.elapsed().as_secs_f64();
    let mut written = Vec::new();
    if a.greedy && !g.ladder.is_empty() {
        let dir = output_dir(a.plot_dir.as_deref(), "diagnose", &inst.name);
        create_dir(&dir)?;
        let mut steps = vec![(
            "baseline".to_string(),
            g.first
                .baseline
                .metrics
                .all
                .position_rmse_mm
                .unwrap_or(f64::NAN),
        )];
        steps.extend(g.ladder.iter().map(|s| {
            (
                format!("+{}", s.effect),
                s.metrics.all.position_rmse_mm.unwrap_or(f64::NAN),
            )
        }));
        written.extend(figures::ladder_figure(
            &dir.join("ladder"),
            &steps,
            g.first.noise_floor[1],
        )?);
    }
    if let Some(out) = &a.out {
        write_config(&g.instrument, out)?;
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
            println!("error ladder (all parameters refitted together at every step):");
            println!(
                "   0  {:<17} {}",
                "baseline",
                rmse(&g.first.baseline.metrics)
            );
            for (k, st) in g.ladder.iter().enumerate() {
                let p: Vec<String> = st
                    .params
                    .iter()
                    .map(|(k, v)| format!("{k} = {v:.4}"))
                    .collect();
                println!(
                    " {:>3}  +{:<16} {}  {}",
                    k + 1,
                    st.effect,
                    rmse(&st.metrics),
                    p.join(", ")
                );
            }
            println!("final: {}", g.final_verdict);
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
