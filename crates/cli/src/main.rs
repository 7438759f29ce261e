//! `sidenotch`: model, check and design superelastic side-notched tube instruments.
//!
//! A thin binary: parse, call the library crates, print. Exit codes: 0 success,
//! 2 bad input (one line naming the file and field), 1 internal failure.

mod args;
mod compare;
mod config_out;
mod diagnose;
mod error;
mod figures;
mod fit;
mod info;
mod output;
mod progress;
mod report;
mod simulate;
mod synth;

use clap::{Parser, Subcommand};

/// Model superelastic (NiTi) side-notched tube instruments: bending under wire tension,
/// loading and unloading, with friction, contact and hysteresis.
#[derive(Parser, Debug)]
#[command(name = "sidenotch", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Solve an instrument at a series of wire tensions: table of Θ, every θ_j and point, and plots.
    Simulate(simulate::SimulateArgs),
    /// Compare the model with measured shapes: metrics, residuals, where it fails most, plots.
    Compare(compare::CompareArgs),
    /// Calibrate named parameters against measurements (bounded least squares).
    Fit(fit::FitArgs),
    /// Find which physical effect is missing: add, fit and rank every library effect.
    Diagnose(diagnose::DiagnoseArgs),
    /// Synthesize measurements from a config, with seeded noise.
    Synth(synth::SynthArgs),
    /// Show the derived geometry of an instrument: sections, closure angles and strains.
    Info(info::InfoArgs),
}

fn run() -> anyhow::Result<()> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    std::process::exit(2);
                }
                return Ok(());
            }
            let text = e.render().to_string();
            let first = text
                .lines()
                .next()
                .unwrap_or("bad arguments")
                .trim_start_matches("error: ");
            return Err(error::input(format!("{first} (see --help)")));
        }
    };
    match cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Fit(a) => fit::run(a),
        Command::Diagnose(a) => diagnose::run(a),
        Command::Synth(a) => synth::run(a),
        Command::Info(a) => info::run(a),
    }
}

fn main() {
    std::process::exit(error::main_with_exit_code(run));
}
