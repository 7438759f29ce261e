//! `sidenotch synth`: synthetic measurements from any config.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use sidenotch_measure::SynthSettings;
use sidenotch_measure::synth::synthesize;
use sidenotch_measure::wide::{NotchOrder, to_wide};

use crate::args::load_instrument;
use crate::error::input;
use crate::files::Session;
use crate::quantity::ForceSeries;

/// Arguments of `synth`.
#[derive(Args, Debug)]
pub struct SynthArgs {
    /// The config that plays the truth (TOML). Default: the paper's sample 1.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Loading tensions A:B:STEP (or a list), in N.
    #[arg(long, value_name = "A:B:STEP", default_value = "0:2:0.1")]
    pub forces: ForceSeries,
    /// Append the unloading series from B back to A.
    #[arg(long)]
    pub unload: bool,
    /// Trials, each with its own noise.
    #[arg(long, default_value_t = 5)]
    pub trials: u32,
    /// Standard deviation of each point coordinate [mm].
    #[arg(long, default_value_t = 0.06)]
    pub noise_mm: f64,
    /// Standard deviation of Θ (and θ_j) [deg].
    #[arg(long, default_value_t = 1.5)]
    pub noise_deg: f64,
    /// Seed of the noise (the same seed gives the same file).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Also write θ_j of every notch.
    #[arg(long)]
    pub per_notch: bool,
    /// Relative spread of each trial's tensions (e.g. 0.03): every trial at its own
    /// tensions, none shared, as a bench that sets the pull by hand reads them.
    #[arg(long, default_value_t = 0.0, value_name = "REL")]
    pub jitter: f64,
    /// Angles only (Θ, and θ_j with --per-notch): no tooth corners.
    #[arg(long)]
    pub angles_only: bool,
    /// Round the recorded tensions to this step [N] (e.g. 0.001), as a load cell reads them.
    #[arg(long, default_value_t = 0.0, value_name = "N")]
    pub round_n: f64,
    /// Round the angles to this step [deg] (e.g. 0.1).
    #[arg(long, default_value_t = 0.0, value_name = "DEG")]
    pub round_deg: f64,
    /// Round the coordinates to this step [mm] (e.g. 0.001).
    #[arg(long, default_value_t = 0.0, value_name = "MM")]
    pub round_mm: f64,
    /// `long` (the measurement CSV) or `wide` (one row per trial and tension, one column
    /// per notch, as benches write them; read back with `sidenotch import`).
    #[arg(long, default_value = "long", value_name = "LAYOUT")]
    pub layout: String,
    /// Order of the notch columns of a wide table: base-first or distal-first.
    #[arg(long, default_value = "base-first", value_name = "ORDER")]
    pub notch_order: String,
    /// Measurement CSV to write. Default: standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// Run `synth`: measurements from the config, to a file or standard output.
pub fn run(a: SynthArgs, session: &Session) -> Result<()> {
    let inst = load_instrument(a.config.as_deref())?;
    let wide = match a.layout.as_str() {
        "long" => None,
        "wide" => Some(NotchOrder::parse(&a.notch_order)?),
        other => return Err(input(format!("--layout {other}: long or wide"))),
    };
    let s = SynthSettings {
        forces: a.forces.newtons().to_vec(),
        unload: a.unload,
        trials: a.trials,
        noise_mm: a.noise_mm,
        noise_deg: a.noise_deg,
        seed: a.seed,
        per_notch: a.per_notch,
        jitter: a.jitter,
        angles_only: a.angles_only,
        round: [a.round_n, a.round_deg, a.round_mm],
    };
    // The output refused before any work (`synthesize` checks the budgets first).
    if let Some(p) = &a.out {
        session.check_new(p)?;
    }
    let made = synthesize(&inst, &s)?;
    if made.unsolved > 0 {
        eprintln!(
            "{}: {} tension(s) had no solution and were left out",
            sidenotch_files::quoted(inst.name()),
            made.unsolved
        );
    }
    let data = made.data;
    let (text, mapping) = match wide {
        None => (data.to_csv(), None),
        Some(order) => {
            let (t, m) = to_wide(&data, order);
            (t, Some(m))
        }
    };
    match &a.out {
        Some(p) => {
            session.write(p, &text)?;
            let rows = text.lines().count().saturating_sub(1);
            let noise = if a.angles_only {
                format!("{}°", a.noise_deg)
            } else {
                format!("{} mm / {}°", a.noise_mm, a.noise_deg)
            };
            eprintln!(
                "{}: {rows} rows ({} tensions, {} trials) from {} with noise {noise}, seed {}",
                p.display(),
                data.groups.len(),
                a.trials,
                inst.name(),
                a.seed
            );
            if let Some(m) = &mapping {
                eprintln!(
                    "read it back with: sidenotch import --wide {} --columns \"{m}\" --notch-order {} --out DATA.csv",
                    p.display(),
                    a.notch_order
                );
            }
        }
        None => print!("{text}"),
    }
    Ok(())
}
