//! The `sidenotch` command line: the verbs and their dispatch.

use clap::{CommandFactory, Parser, Subcommand};

use crate::files::Session;
use crate::{
    calibrate, compare, completions, diagnose, error, export, fit, import, info, manpages,
    quantity, simulate, sweep, synth,
};

/// Model superelastic (NiTi) side-notched tube instruments, check them against bench
/// measurements and write their cut files (the design search is `sidenotch-design`).
#[derive(Parser, Debug)]
#[command(name = "sidenotch", version, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Overwrite files that exist (otherwise a command refuses to replace any file).
    #[arg(long, global = true)]
    force: bool,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Solve an instrument at a series of wire tensions (or strokes): Θ, every θ_j and point, snap-throughs; a table and plots.
    Simulate(simulate::SimulateArgs),
    /// Compare the model with measured shapes: metrics, residuals, where it fails most, plots.
    Compare(compare::CompareArgs),
    /// Calibrate named parameters against measurements (bounded least squares) and write the calibrated config.
    Fit(fit::FitArgs),
    /// Find which physical effect is missing: add, fit and rank every library effect (`--greedy`: add them step by step).
    Diagnose(diagnose::DiagnoseArgs),
    /// Calibrate a tube stock once on several instruments (shared and per-instrument parameters) and predict the next.
    Calibrate(calibrate::CalibrateArgs),
    /// Synthesize measurements from a config, with seeded noise (optionally as a bench writes them).
    Synth(synth::SynthArgs),
    /// Convert a wide bench table (one column per notch angle) to the measurement CSV.
    Import(import::ImportArgs),
    /// Vary parameters over a grid: closing order, force to a target angle, bending radius, peak strain, lateral extent.
    Sweep(sweep::SweepArgs),
    /// Wire-EDM cut files: DXF, ISO G-code, SVG drawing and cut sheet, each program read back and inspected.
    Export(export::ExportArgs),
    /// Show the derived geometry of an instrument: sections, closure angles and strains.
    Info(info::InfoArgs),
    /// Print a shell completion script for `sidenotch` or `sidenotch-design`.
    Completions(completions::CompletionsArgs),
    /// Write the manual pages (roff) of `sidenotch`, each of its commands and `sidenotch-design`.
    Man(manpages::ManArgs),
}

/// The command line of `sidenotch`, as clap describes it (for completions and manual pages).
pub fn command() -> clap::Command {
    Cli::command()
}

/// Parse the arguments of `sidenotch` and run the verb.
pub fn run() -> anyhow::Result<()> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(e),
    };
    let session = Session::new(cli.force);
    session.remove_on_interrupt();
    let s = &session;
    let result = match cli.command {
        Command::Simulate(a) => simulate::run(a, s),
        Command::Compare(a) => compare::run(a, s),
        Command::Fit(a) => fit::run(a, s),
        Command::Diagnose(a) => diagnose::run(a, s),
        Command::Calibrate(a) => calibrate::run(a, s),
        Command::Synth(a) => synth::run(a, s),
        Command::Import(a) => import::run(a, s),
        Command::Info(a) => info::run(a),
        Command::Sweep(a) => sweep::run(a, s),
        Command::Export(a) => export::run(a, s),
        Command::Completions(a) => completions::run(a),
        Command::Man(a) => manpages::run(a, s),
    };
    session.finish(result)
}

/// What to do with a clap parse failure: help and version are printed (exit 0, or 2
/// when the arguments were missing), a real mistake becomes one input-error line; a
/// refused quantity reads `--option: cause` (e.g.
/// ``--lumen: `12xx` is not a number (units: mm, cm, um, µm)``).
pub fn clap_exit(e: clap::Error) -> anyhow::Result<()> {
    use clap::error::ErrorKind;
    if let Some(message) = quantity_message(&e) {
        return Err(error::input(message));
    }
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
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let mut first = lines
        .next()
        .unwrap_or("bad arguments")
        .trim_start_matches("error: ")
        .to_string();
    // "the following required arguments were not provided:" names them on the next line.
    if first.ends_with(':')
        && let Some(next) = lines.next()
    {
        first = format!("{first} {next}");
    }
    // A did-you-mean of clap ("tip: a similar subcommand exists: 'simulate'") joins the line.
    let tips: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("tip: "))
        .collect();
    for tip in tips {
        first = format!("{first}; {tip}");
    }
    Err(error::input(format!("{first} (see --help)")))
}

/// The message of a value refused by a [`quantity`] type: the option, then the cause.
fn quantity_message(e: &clap::Error) -> Option<String> {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if e.kind() != ErrorKind::ValueValidation {
        return None;
    }
    let cause = std::error::Error::source(e)?.downcast_ref::<quantity::QuantityError>()?;
    // clap names the argument with its value name (`--lumen <DIAMETER>`).
    let option = match e.get(ContextKind::InvalidArg)? {
        ContextValue::String(arg) => arg.split_whitespace().next().unwrap_or(arg).to_string(),
        _ => return None,
    };
    Some(quantity::option_message(&option, cause))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one-line message `sidenotch` prints for `args`.
    fn refusal(args: &[&str]) -> String {
        let e = Cli::try_parse_from(std::iter::once("sidenotch").chain(args.iter().copied()))
            .unwrap_err();
        let e = clap_exit(e).unwrap_err();
        assert_eq!(error::exit_code(&e), 2, "{e}");
        e.to_string()
    }

    #[test]
    fn a_refused_quantity_names_the_option_and_the_units() {
        assert_eq!(
            refusal(&["simulate", "--forces", "two"]),
            "--forces: `two` is not a number (units: N, mN)"
        );
        assert_eq!(
            refusal(&["simulate", "--stroke", "0:1:-1"]),
            "--stroke: STEP = -1 mm must be > 0"
        );
        assert_eq!(
            refusal(&["export", "--wire", "0.25in"]),
            "--wire: `0.25in` is not a number (units: mm, cm, um, µm)"
        );
        assert_eq!(
            refusal(&["sweep", "--vary", "friction.mu=0:1:0"]),
            "--vary: friction.mu: STEP = 0 must be > 0"
        );
        assert_eq!(
            refusal(&["sweep", "--vary", "friction.mu=0:1", "--target", "90grad"]),
            "--vary: friction.mu: `0:1` must be A:B:STEP (e.g. -0.2:0.2:0.02) or a list 1,2,3"
        );
        // Other values keep clap's own message.
        let e = refusal(&["synth", "--trials", "many"]);
        assert!(
            e.starts_with("invalid value 'many' for '--trials <TRIALS>'"),
            "{e}"
        );
    }
}
