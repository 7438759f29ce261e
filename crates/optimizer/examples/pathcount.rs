//! The cost of tracing loading paths, counted in chain evaluations (residuals and
//! Jacobian at one configuration), which does not depend on the machine's speed: the
//! paths of the exploration candidates of the default design problem
//! (`sidenotch-design --target 180deg --lumen 12mm`, 512 candidates of 4, 7 and 10
//! notches, traced up to the target as the search traces them) and the full paths of the
//! paper's four samples. `cargo run --release -p sidenotch-optimizer --example pathcount`
//! (docs/performance.md).

use sidenotch_model::{PathSettings, Solver, samples};
use sidenotch_optimizer::explore::points;
use sidenotch_optimizer::{
    BaseMaterial, DepthRange, DesignProblem, Evaluator, Layout, base_instrument,
};

fn main() {
    let base = base_instrument(2.3, 2.0, &BaseMaterial::Preset("niti-annealed".into()), 0.2)
        .expect("the default tube");
    let p = DesignProblem::new(std::f64::consts::PI, 12.0, base);
    let ev = Evaluator::new(&p).for_exploration();
    println!("| paths | traced | evaluations per path | steps per path |");
    println!("|---|---|---|---|");
    for n in [4usize, 7, 10] {
        let layout = Layout::new(&p, n, DepthRange::of(&p).expect("depths"));
        let (mut evals, mut steps, mut traced, mut failed) = (0usize, 0usize, 0usize, 0usize);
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
                }
                Err(_) => failed += 1,
            }
        }
        let k = traced.max(1) as f64;
        println!(
            "| design candidates, {n} notches | {traced} ({failed} failed) | {:.1} | {:.1} |",
            evals as f64 / k,
            steps as f64 / k
        );
    }
    for (name, _, _) in samples::SAMPLES {
        let inst = samples::instrument(name).expect("embedded sample");
        let mut s =
            Solver::with_settings(inst.model(), PathSettings::default()).expect("default settings");
        match s.loading_path() {
            Ok(path) => println!(
                "| {name}, to full closure | 1 | {} | {} |",
                path.evaluations(),
                path.steps()
            ),
            Err(e) => println!("| {name} | failed: {e} | | |"),
        }
    }
}
