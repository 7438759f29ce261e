//! The cost of a load–unload history: `historycost SAMPLE FORCES`.
//!
//! Solves `Solver::history` over FORCES tensions from 0 to F_max and back (the cycle of
//! the model benchmark's `load_unload_2000` with FORCES = 1000). Under `valgrind
//! --tool=callgrind` (or cachegrind) its instruction count is machine-independent; the
//! difference of two FORCES is the cost of the extra points.
use std::process::ExitCode;

use sidenotch_model::{Solver, samples};

fn main() -> ExitCode {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("sample-2", String::as_str);
    let Some(&(_, _, f_max)) = samples::SAMPLES.iter().find(|s| s.0 == name) else {
        eprintln!("historycost: no sample {name} (sample-1 … sample-4)");
        return ExitCode::from(2);
    };
    let forces: usize = match a.get(2).map(|s| s.parse()) {
        None => 1000,
        Some(Ok(q)) if (2..=1_000_000).contains(&q) => q,
        Some(_) => {
            eprintln!("historycost: FORCES must be a count from 2 to 1 000 000");
            return ExitCode::from(2);
        }
    };
    let Some(inst) = samples::instrument(name) else {
        eprintln!("historycost: no sample {name}");
        return ExitCode::from(2);
    };
    let up: Vec<f64> = (0..forces)
        .map(|i| f_max * i as f64 / (forces - 1) as f64)
        .collect();
    let cycle: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
    match Solver::new(inst.model()).history(&cycle) {
        Ok(points) => {
            let stuck = points
                .iter()
                .filter(|p| p.state.as_ref().is_some_and(|s| s.stuck))
                .count();
            println!("{name}: {} points, {stuck} stuck", points.len());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("historycost: {e}");
            ExitCode::from(1)
        }
    }
}
