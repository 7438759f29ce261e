//! Time the evaluation of exploration candidates, per notch count, on one thread:
//! `cargo run --release -p sidenotch-optimizer --example eval`.

mod common;

use std::time::Instant;

use sidenotch_model::{PathSettings, Solver};
use sidenotch_optimizer::explore::points;
use sidenotch_optimizer::{DepthRange, Evaluator, Layout};

fn main() {
    let problem = common::default_problem();
    let depth = DepthRange::of(&problem).unwrap();
    let tol: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1e-11);
    let ev = Evaluator::new(&problem)
        .for_exploration()
        .with_path_settings(PathSettings {
            tol_moment_nmm: tol,
            ..Default::default()
        });
    for n in [4, 6, 8, 10] {
        let layout = Layout::new(&problem, n, depth);
        let pts = points(&layout, n, 1000, 1);
        let xs: Vec<Vec<f64>> = pts.iter().map(|(z, _)| layout.to_x(z)).collect();
        let t = Instant::now();
        let mut feasible = 0;
        for x in &xs {
            if ev.evaluate(&layout, x).feasible() {
                feasible += 1;
            }
        }
        let full = t.elapsed().as_secs_f64() / xs.len() as f64 * 1e6;
        // The trace alone, with the evaluator's settings.
        let settings = ev.path_settings();
        let t = Instant::now();
        let mut evals = 0;
        for x in &xs {
            let Ok(inst) = ev.instrument(&layout, x) else {
                continue;
            };
            let mut s = Solver::with_settings(inst.model(), settings).expect("valid settings");
            if let Ok(p) = s.loading_path() {
                evals += p.evaluations();
            }
        }
        let trace = t.elapsed().as_secs_f64() / xs.len() as f64 * 1e6;
        let _ = PathSettings::default();
        println!(
            "n = {n:2}: evaluation {full:6.1} µs, of which the trace {trace:6.1} µs ({:.0} chain evaluations); {feasible} of {} feasible",
            evals as f64 / xs.len() as f64,
            xs.len()
        );
    }
}
