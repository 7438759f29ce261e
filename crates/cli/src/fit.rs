//! `sidenotch fit`: calibrate named parameters against measurements.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use sidenotch_measure::plausible::judge;
use sidenotch_measure::predictive::{Predictive, predictive};
use sidenotch_measure::{
    FitSettings, FittedParam, Metrics, ParamRef, compare, fit, noise::estimate,
};

use crate::args::ConfigData;
use crate::compare::metrics_text;
use crate::config_out::write_config;
use crate::error::input;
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

#[derive(Serialize)]
struct FitReport {
    params: Vec<FittedParam>,
    before: Metrics,
    after: Metrics,
    chi2_before: f64,
    chi2_after: f64,
    residuals: usize,
    evaluations: usize,
    config: String,
    plausibility: Vec<sidenotch_measure::plausible::Judgement>,
    predictive: Option<Predictive>,
}

/// Run `fit`: the named parameters calibrated, the calibrated config written.
pub fn run(a: FitArgs, session: &Session) -> Result<()> {
    let (inst, data) = a.input.load()?;
    let mut refs = Vec::new();
    for name in &a.params {
        for p in ParamRef::parse_list(&inst, name.trim())? {
            if refs.contains(&p) {
                return Err(input(format!("--params: {} is given twice", p.name())));
            }
            refs.push(p);
        }
    }
    session.check_new(&a.out)?;
    let noise = estimate(&data);
    let before = compare(&inst, &data)?;
    let settings = FitSettings {
        pin_rest_angles: !a.fit_rest_angles,
        ..FitSettings::default()
    };
    let r = fit(&inst, &data, &noise, &refs, settings)?;
    let after = compare(&r.instrument, &data)?;
    let predictive = if a.no_predictive {
        None
    } else {
        predictive(&inst, &refs, &data, &noise, settings)?
    };
    let plausibility = judge(&r.params, &r.instrument, &data);
    write_config(session, &r.instrument, &a.out)?;
    if a.json {
        let rep = FitReport {
            params: r.params.clone(),
            before: before.metrics,
            after: after.metrics,
            chi2_before: r.chi2_start,
            chi2_after: r.chi2,
            residuals: r.residuals,
            evaluations: r.evaluations,
            config: a.out.display().to_string(),
            plausibility,
            predictive,
        };
        println!("{}", serde_json::to_string_pretty(&rep)?);
    } else {
        println!(
            "{} against {}: {} parameter(s), {} weighted residuals, {} model evaluations",
            inst.name(),
            data.file,
            refs.len(),
            r.residuals,
            r.evaluations
        );
        for p in &r.params {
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
        println!("before (χ² = {:.1}):", r.chi2_start);
        print!("{}", metrics_text(&before));
        println!("after (χ² = {:.1}):", r.chi2);
        print!("{}", metrics_text(&after));
        println!("{}", after.summary.text);
        if let Some(p) = &predictive {
            println!("{}", p.describe());
        }
        for j in plausibility.iter().filter(|j| j.stands_in()) {
            println!("warning: {}: it may stand in for something else", j.text());
        }
    }
    eprintln!("wrote {}", a.out.display());
    Ok(())
}
