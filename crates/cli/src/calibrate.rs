//! `sidenotch calibrate`: calibrate a tube stock once on several instruments, predict
//! the next.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use sidenotch_measure::Measurements;
use sidenotch_measure::calibrate::{
    CalibrateSettings, Calibration, InstrumentResult, Set, calibrate,
};
use sidenotch_model::Instrument;

use crate::error::input;
use crate::files::Session;
use crate::progress::bar;

/// Arguments of `calibrate`.
#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// An instrument of the stock and its measurements, CONFIG=DATA (repeat for each).
    #[arg(long = "set", value_name = "CONFIG=DATA", required = true)]
    pub sets: Vec<String>,
    /// Parameters with one value for every instrument, comma-separated (e.g.
    /// friction.mu,material.plateau_scale,material.compression_ratio).
    #[arg(long, value_name = "NAMES", value_delimiter = ',', required = true)]
    pub shared: Vec<String>,
    /// Parameters of each instrument's own, comma-separated: dotted names or an effect's
    /// name for all its parameters (e.g. notch_set). Fitted per instrument, rest angles
    /// starting from the zero-tension readings.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub each: Vec<String>,
    /// An instrument to predict with the shared values, CONFIG=DATA (its --each
    /// parameters come from its own zero-tension readings only).
    #[arg(long = "predict", value_name = "CONFIG=DATA")]
    pub predict: Vec<String>,
    /// Predict every --set from a calibration on the others.
    #[arg(long)]
    pub leave_one_out: bool,
    /// Set the --each rest angles of the calibration sets from their zero-tension
    /// readings instead of fitting them (starting from those readings).
    #[arg(long)]
    pub pin_each: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write one calibrated config per instrument (<name>.toml) into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `CONFIG=DATA` of `flag`, loaded and checked against each other.
fn load_set(text: &str, flag: &str) -> Result<Set> {
    let (config, data) = text.split_once('=').ok_or_else(|| {
        input(format!(
            "{flag} {text}: expected CONFIG=DATA, e.g. wrist-a.toml=wrist-a.csv"
        ))
    })?;
    if config.is_empty() || data.is_empty() {
        return Err(input(format!("{flag} {text}: expected CONFIG=DATA")));
    }
    let instrument = Instrument::load(Path::new(config))?;
    let data = Measurements::load(Path::new(data))?;
    data.check_notches(instrument.notches().len())?;
    Ok(Set { instrument, data })
}

fn opt(x: Option<f64>, digits: usize, unit: &str) -> String {
    x.map(|v| format!("{v:.digits$}{unit}"))
        .unwrap_or_else(|| "—".into())
}

fn rows(title: &str, list: &[InstrumentResult]) -> String {
    let predicted = list.iter().any(|r| r.prediction_floor_deg.is_some());
    let mut s = format!(
        "{title}\n  instrument        angle RMSE            × floor{}   position   θ_j RMSE   own parameters\n",
        if predicted { "  × pred. floor" } else { "" }
    );
    for r in list {
        let each: Vec<String> = r
            .each
            .iter()
            .map(|(k, v)| {
                let src = match r.each_source.get(k).copied() {
                    Some("zero-tension readings") => " (read)",
                    Some("config") => " (config)",
                    _ => "",
                };
                format!("{} = {v:.3}{src}", k.rsplit('.').next().unwrap_or(k))
            })
            .collect();
        let pred = if predicted {
            let ratio = r
                .angle_rmse_deg
                .zip(r.prediction_floor_deg)
                .map(|(a, f)| a / f);
            format!(" {:>14}", opt(ratio, 2, "×"))
        } else {
            String::new()
        };
        s += &format!(
            "  {:<17} {:>8} ({:>6}) {:>7}{pred}  {:>9}  {:>9}   {}\n",
            r.name,
            opt(r.angle_rmse_deg, 2, "°"),
            opt(r.angle_rmse_pct, 1, " %"),
            opt(r.angle_rmse_deg.map(|a| a / r.noise_floor_deg), 2, "×"),
            opt(r.position_rmse_mm, 3, " mm"),
            opt(r.notch_angle_rmse_deg, 2, "°"),
            each.join(", ")
        );
    }
    s
}

/// The calibration as text.
pub fn text(c: &Calibration) -> String {
    let mut s = format!(
        "shared over {} instrument(s) (joint χ² {:.1} → {:.1}, {} weighted residuals, {} evaluations):\n",
        c.instruments.len(),
        c.chi2_start,
        c.chi2,
        c.residuals,
        c.evaluations
    );
    for (name, v) in &c.shared {
        let unc = v
            .uncertainty
            .map(|u| format!(" ± {u:.4}"))
            .unwrap_or_else(|| " (not identifiable)".into());
        let mut note = String::new();
        if v.at_bound {
            note += "  at the end of its range: it stands in for something else";
        }
        if let Some(t) = v.typical
            && (v.value < t.low || v.value > t.high)
        {
            note += &format!("  outside the typical {}–{} ({})", t.low, t.high, t.basis);
        }
        s += &format!("  {name:<28} {:>10.4}{unc}{note}\n", v.value);
    }
    s += &rows("calibrated:", &c.instruments);
    if !c.predictions.is_empty() {
        s += &rows(
            "predicted (shared values, own zero-tension readings):",
            &c.predictions,
        );
    }
    if let Some(l) = &c.leave_one_out {
        s += &rows(
            "leave one out (each predicted from a calibration on the others):",
            &l.instruments,
        );
        s += &format!(
            "  mean angle RMSE {}\n",
            opt(l.mean_angle_rmse_pct, 2, " %")
        );
        for (r, sh) in l.instruments.iter().zip(&l.shared) {
            let v: Vec<String> = sh.iter().map(|(k, v)| format!("{k} = {v:.4}")).collect();
            s += &format!("  without {}: {}\n", r.name, v.join(", "));
        }
    }
    s
}

/// Run `calibrate`: shared and per-instrument parameters over every `--set`, the
/// predictions, the calibrated configs (`--out`).
pub fn run(a: CalibrateArgs, session: &Session) -> Result<()> {
    if a.leave_one_out && a.sets.len() < 2 {
        return Err(input(
            "--leave-one-out: needs at least two --set (each is predicted from a calibration on the others)",
        ));
    }
    let sets = a
        .sets
        .iter()
        .map(|s| load_set(s, "--set"))
        .collect::<Result<Vec<_>>>()?;
    let predict = a
        .predict
        .iter()
        .map(|s| load_set(s, "--predict"))
        .collect::<Result<Vec<_>>>()?;
    // Every output refused before any work.
    let targets: Vec<PathBuf> = match &a.out {
        Some(dir) => sets
            .iter()
            .chain(&predict)
            .map(|s| {
                dir.join(format!(
                    "{}.toml",
                    sidenotch::cut::file_stem(s.instrument.name())
                ))
            })
            .collect(),
        None => Vec::new(),
    };
    session.plan_all(&targets)?;
    let settings = CalibrateSettings {
        shared: a.shared.iter().map(|s| s.trim().to_string()).collect(),
        each: a.each.iter().map(|s| s.trim().to_string()).collect(),
        fit: sidenotch_measure::FitSettings {
            pin_rest_angles: a.pin_each,
            ..Default::default()
        },
    };
    let pb = bar(sets.len() as u64, "leave one out");
    let progress = |done: usize, total: usize| {
        pb.set_length(total as u64);
        pb.set_position(done as u64);
    };
    let t = std::time::Instant::now();
    let c = calibrate(&sets, &predict, a.leave_one_out, &settings, Some(&progress))?;
    pb.finish_and_clear();
    let seconds = t.elapsed().as_secs_f64();
    if let Some(dir) = &a.out {
        session.create_dir(dir)?;
        for (inst, path) in c.calibrated.iter().chain(&c.predicted).zip(&targets) {
            crate::config_out::write_config(session, inst, path)?;
        }
    }
    if a.json {
        let mut v = serde_json::to_value(&c)?;
        v["seconds"] = serde_json::json!(seconds);
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!("{}", text(&c));
        println!("({seconds:.1} s)");
    }
    if !targets.is_empty() {
        let files: Vec<String> = targets.iter().map(|p| p.display().to_string()).collect();
        eprintln!("wrote {}", files.join(", "));
    }
    Ok(())
}
