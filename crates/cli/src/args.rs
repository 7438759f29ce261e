//! Arguments shared by the commands: configs and measurements, output folders; the
//! quantities with units are in [`crate::quantity`].

use std::path::{Path, PathBuf};

use anyhow::Result;
use sidenotch_measure::Measurements;
use sidenotch_model::{Instrument, samples};

/// `--config` and `--data` of the commands that compare with measurements.
#[derive(clap::Args, Debug)]
pub struct ConfigData {
    /// Instrument config (TOML). Default: the paper's sample 1.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Measurements (CSV: phase,trial,force_N,quantity,notch,value).
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
}

impl ConfigData {
    /// Load the config and the data, checked against each other.
    pub fn load(&self) -> Result<(Instrument, Measurements)> {
        let inst = load_instrument(self.config.as_deref())?;
        let m = Measurements::load(&self.data)?;
        m.check_notches(inst.notches().len())?;
        Ok((inst, m))
    }
}

/// The instrument of `--config`, or the embedded sample 1 when none is given.
pub fn load_instrument(config: Option<&Path>) -> Result<Instrument> {
    match config {
        Some(path) => Ok(Instrument::load(path)?),
        None => Ok(samples::instrument("sample-1").expect("embedded sample")),
    }
}

/// The output folder: the given one, or `out/<command>-<name>/`.
pub fn output_dir(out: Option<&Path>, command: &str, name: &str) -> PathBuf {
    match out {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from("out").join(format!("{command}-{}", sidenotch::cut::file_stem(name))),
    }
}
