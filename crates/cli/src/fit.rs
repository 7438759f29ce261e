//! `sidenotch fit`: calibrate named parameters against measurements.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use sidenotch::fitting::{FitRun, fit_with_report, param_refs};
use sidenotch_measure::FitSettings;

use crate::args::ConfigData;
use crate::compare::metrics_text;
use crate::config_out::write_config;
use crate::files::Session;

/// Arguments of `fit`.
#[derive(Args, Debug)]
pub struct FitArgs {
    #[command(flatten)]
    pub input: ConfigData,
    /// Parameters to fit, comma-separated: <effect>.<param> (an absent effect is added;
    /// a list parameter without its index, e.g. notch_set.theta0_deg, stands for all its
    /// entries), material.plateau_scale, material.youngs_modulus_mpa,
    /// material.compression_ratio (fiber law), material.temperature_c (presets).
    #[arg(long, value_name = "NAMES", value_delimiter = ',', required = true)]
    pub params: Vec<String>,
    /// Where to write the calibrated config.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Fit per-notch rest angles (notch_set) even where the data read them at zero
    /// tension (by default those readings set them).
    #[arg(long)]
    pub fit_rest_angles: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Skip the predictive checks (each refits on a part of the data).
    #[arg(long)]
    pub no_predictive: bool,
}

/// Run `fit`: the named parameters calibrated, the calibrated config written.
pub fn run(a: FitArgs, session: &Session) -> Result<()> {
    let (inst, data) = a.input.load()?;
    let refs = param_refs(&inst, &a.params, "--params")?;
    session.check_new(&a.out)?;
    let settings = FitSettings {
        pin_rest_angles: !a.fit_rest_angles,
        ..FitSettings::default()
    };
    let FitRun {
        instrument,
        mut report,
        before,
        after,
    } = fit_with_report(&inst, &data, &refs, settings, !a.no_predictive)?;
    write_config(session, &instrument, &a.out)?;
    if a.json {
        report.config = Some(a.out.display().to_string());
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!(
            "{} against {}: {} parameter(s), {} weighted residuals, {} model evaluations",
            inst.name(),
            data.file,
            refs.len(),
            report.residuals,
            report.evaluations
        );
        for p in &report.params {
            let se = p
                .std_error
                .map(|s| format!(" ± {s:.4}"))
                .unwrap_or_else(|| " (not identifiable)".into());
            let bound = if p.pinned {
                "  (set by the zero-tension reading)"
            } else if p.at_bound {
                "  (at the end of its range)"
            } else {
                ""
            };
            println!(
                "  {:<28} {:>10.5} → {:>10.5}{se}   range [{:.4}, {:.4}]{bound}",
                p.name, p.start, p.value, p.range[0], p.range[1]
            );
        }
        println!("before (χ² = {:.1}):", report.chi2_before);
        print!("{}", metrics_text(&before));
        println!("after (χ² = {:.1}):", report.chi2_after);
        print!("{}", metrics_text(&after));
        println!("{}", after.summary.text);
        if let Some(p) = &report.predictive {
            println!("{}", p.describe());
        }
        for j in report.plausibility.iter().filter(|j| j.stands_in()) {
            println!("warning: {}: it may stand in for something else", j.text());
        }
    }
    eprintln!("wrote {}", a.out.display());
    Ok(())
}
