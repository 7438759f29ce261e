//! What longer continuation steps cost in correctness: the exploration candidates of the
//! default design problem traced with larger turn limits and looser tolerances, counted
//! in chain evaluations per path (the trace alone) and compared with the full evaluation
//! (turn limit 0.4 rad, corrector at 10⁻¹³): how many candidates change their force to
//! the target (∞: found by one and not the other, near the force ceiling), their
//! snap-through flag or their feasibility.
//! `cargo run --release -p sidenotch-optimizer --example turnlimit` (docs/performance.md).

mod common;

use rayon::prelude::*;
use sidenotch_model::{PathSettings, Solver};
use sidenotch_optimizer::explore::points;
use sidenotch_optimizer::{DepthRange, Evaluator, Layout};

fn main() {
    let p = common::default_problem();
    let full = Evaluator::new(&p);
    let d = PathSettings::default();
    let variants: Vec<(&str, PathSettings)> = vec![
        (
            "10⁻⁸, 0.4 rad, default steps",
            PathSettings {
                tol_moment_rel: 1e-8,
                tol_force_rel: 1e-8,
                ..d
            },
        ),
        (
            "10⁻⁸, 0.45 rad, default steps",
            PathSettings {
                max_turn_rad: 0.45,
                tol_moment_rel: 1e-8,
                tol_force_rel: 1e-8,
                ..d
            },
        ),
        (
            "the exploration's: 10⁻⁸, 0.8 rad, steps ×2",
            Evaluator::new(&p).for_exploration().path_settings(),
        ),
        (
            "10⁻⁸, 0.6 rad, steps ×1.5",
            PathSettings {
                max_turn_rad: 0.6,
                step_max: 0.75,
                step_initial: 0.03,
                ..d
            },
        ),
        (
            "10⁻⁸, 1.2 rad, steps ×4",
            PathSettings {
                max_turn_rad: 1.2,
                step_max: 2.0,
                step_initial: 0.08,
                ..d
            },
        ),
        (
            "10⁻⁶, 0.8 rad, steps ×2",
            PathSettings {
                max_turn_rad: 0.8,
                step_max: 1.0,
                step_initial: 0.04,
                tol_moment_rel: 1e-6,
                tol_force_rel: 1e-6,
                ..d
            },
        ),
    ];
    println!(
        "| settings | notches | evaluations per path | force changed (> 10⁻⁶) | largest change | snap flag changed | feasibility changed |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (name, settings) in &variants {
        let mut settings = *settings;
        if settings.tol_moment_rel < 1e-8 {
            settings.tol_moment_rel = 1e-8;
            settings.tol_force_rel = 1e-8;
        }
        let ev = Evaluator::new(&p).with_path_settings(settings);
        for n in [4usize, 7, 10] {
            let layout = Layout::new(&p, n, DepthRange::of(&p).expect("depths"));
            let rows: Vec<(usize, bool, f64, bool, bool)> = points(&layout, n, 512, 1)
                .into_par_iter()
                .map(|(z, _)| {
                    let x = layout.to_x(&z);
                    let evals = ev
                        .instrument(&layout, &x)
                        .ok()
                        .and_then(|inst| {
                            let mut s =
                                Solver::with_settings(inst.model(), ev.path_settings()).ok()?;
                            s.loading_path().ok().map(|p| p.evaluations())
                        })
                        .unwrap_or(0);
                    let (a, b) = (full.evaluate(&layout, &x), ev.evaluate(&layout, &x));
                    let fa = a.responses.as_ref().and_then(|r| r.force_n);
                    let fb = b.responses.as_ref().and_then(|r| r.force_n);
                    let (changed, rel) = match (fa, fb) {
                        (Some(u), Some(v)) => {
                            let r = (u - v).abs() / u.abs().max(1e-12);
                            (r > 1e-6, r)
                        }
                        (None, None) => (false, 0.0),
                        _ => (true, f64::INFINITY),
                    };
                    let snap = a.responses.as_ref().map(|r| r.snap)
                        != b.responses.as_ref().map(|r| r.snap);
                    (evals, changed, rel, snap, a.feasible() != b.feasible())
                })
                .collect();
            let k = rows.len().max(1) as f64;
            let evals: usize = rows.iter().map(|r| r.0).sum();
            let largest = rows.iter().map(|r| r.2).fold(0.0, f64::max);
            println!(
                "| {name} | {n} | {:.1} | {} | {:.1e} | {} | {} |",
                evals as f64 / k,
                rows.iter().filter(|r| r.1).count(),
                largest,
                rows.iter().filter(|r| r.3).count(),
                rows.iter().filter(|r| r.4).count(),
            );
        }
    }
}
