//! The cost of tracing loading paths, counted in chain evaluations (residuals and
//! Jacobian at one configuration), which does not depend on the machine's speed: the
//! paths of the exploration candidates of the default design problem
//! (`sidenotch-design --target 180deg --lumen 12mm`, 512 candidates of 4, 7 and 10
//! notches, traced up to the target as the search traces them) and the full paths of the
//! paper's four samples, and where the evaluations go ([`sidenotch_model::TraceCounts`]):
//! accepted steps, rejected steps, events.
//! `cargo run --release -p sidenotch-optimizer --example pathcount` (docs/performance.md).

mod common;

use sidenotch_model::{Path, PathSettings, Solver, TraceCounts, samples};
use sidenotch_optimizer::explore::points;
use sidenotch_optimizer::{DepthRange, Evaluator, Layout};

fn main() {
    let p = common::default_problem();
    let ev = Evaluator::new(&p).for_exploration();
    println!(
        "| paths | traced | evaluations per path | steps per path | accepted steps (evaluations) | rejected steps (evaluations) | events (evaluations) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for n in [4usize, 7, 10] {
        let layout = Layout::new(&p, n, DepthRange::of(&p).expect("depths"));
        let (mut evals, mut steps, mut traced, mut failed) = (0usize, 0usize, 0usize, 0usize);
        let mut parts = [0usize; 6];
        let mut twice = 0usize;
        for (z, _) in points(&layout, n, 512, 1) {
            let Ok(inst) = ev.instrument(&layout, &layout.to_x(&z)) else {
                continue;
            };
            let Ok(mut s) = Solver::with_settings(inst.model(), ev.path_settings()) else {
                continue;
            };
            match s.loading_path() {
                Ok(path) => {
                    evals += path.evaluations();
                    steps += path.steps();
                    traced += 1;
                    add(&mut parts, path.counts());
                    twice += usize::from(path.counts().traced_twice);
                }
                Err(_) => failed += 1,
            }
        }
        let k = traced.max(1) as f64;
        println!(
            "| design candidates, {n} notches | {traced} ({failed} failed, {twice} traced twice) | {:.1} | {:.1} | {} |",
            evals as f64 / k,
            steps as f64 / k,
            breakdown(&parts, k)
        );
    }
    for (name, _, _) in samples::SAMPLES {
        let inst = samples::instrument(name).expect("embedded sample");
        let mut s =
            Solver::with_settings(inst.model(), PathSettings::default()).expect("default settings");
        match s.loading_path() {
            Ok(path) => println!(
                "| {name}, to full closure | 1 | {} | {} | {} |",
                path.evaluations(),
                path.steps(),
                one(path)
            ),
            Err(e) => println!("| {name} | failed: {e} | | | | | |"),
        }
    }
}

fn add(parts: &mut [usize; 6], c: TraceCounts) {
    let v = [
        c.accepted_steps,
        c.accepted_evaluations,
        c.rejected_steps,
        c.rejected_evaluations,
        c.events,
        c.event_evaluations,
    ];
    parts.iter_mut().zip(v).for_each(|(p, x)| *p += x);
}

/// The three breakdown columns, per path over `k` paths.
fn breakdown(parts: &[usize; 6], k: f64) -> String {
    let f = |i: usize| parts[i] as f64 / k;
    format!(
        "{:.1} ({:.1}) | {:.1} ({:.1}) | {:.1} ({:.1})",
        f(0),
        f(1),
        f(2),
        f(3),
        f(4),
        f(5)
    )
}

fn one(path: &Path) -> String {
    let mut parts = [0; 6];
    add(&mut parts, path.counts());
    breakdown(&parts, 1.0)
}
