//! The cost of force queries on a traced path: `querycost SAMPLE QUERIES`.
//!
//! Traces the sample's loading path once, then solves `QUERIES` tensions spread over
//! 0–F_max in curves of 100 (below the size that is solved on every core, so the queries
//! run on one thread). Under `valgrind --tool=callgrind`, the difference of two runs
//! (say 20100 and 100 queries) is the cost of 20 000 queries; `Chain::eval`'s call count
//! is their evaluations.
use std::process::ExitCode;

use sidenotch_model::{Solver, samples};

fn main() -> ExitCode {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("sample-2", String::as_str);
    let Some(&(_, _, f_max)) = samples::SAMPLES.iter().find(|s| s.0 == name) else {
        eprintln!("querycost: no sample {name} (sample-1 … sample-4)");
        return ExitCode::from(2);
    };
    let queries: usize = match a.get(2).map(|s| s.parse()) {
        None => 20_000,
        Some(Ok(q)) if q <= 10_000_000 => q,
        Some(_) => {
            eprintln!("querycost: QUERIES must be a count of at most 10 000 000");
            return ExitCode::from(2);
        }
    };
    let Some(inst) = samples::instrument(name) else {
        eprintln!("querycost: no sample {name}");
        return ExitCode::from(2);
    };
    let mut solver = Solver::new(inst.model());
    if let Err(e) = solver.loading_path() {
        eprintln!("querycost: {e}");
        return ExitCode::from(1);
    }
    let forces: Vec<f64> = (0..queries)
        .map(|i| f_max * (i as f64 + 0.5) / queries as f64)
        .collect();
    let mut theta_sum = 0.0;
    for curve in forces.chunks(100) {
        match solver.loading_curve(curve) {
            Ok(states) => theta_sum += states.iter().map(|s| s.theta_rad).sum::<f64>(),
            Err(e) => {
                eprintln!("querycost: {e}");
                return ExitCode::from(1);
            }
        }
    }
    println!(
        "{name}: {queries} queries, mean Θ {:.6} rad",
        theta_sum / queries.max(1) as f64
    );
    ExitCode::SUCCESS
}
