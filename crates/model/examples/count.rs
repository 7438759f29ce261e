//! Evaluation counts of the traced loading paths of the samples.
use sidenotch_model::{Solver, samples};
fn main() {
    for (name, _, _) in samples::SAMPLES {
        let model = samples::instrument(name).unwrap().model().clone();
        let mut s = Solver::new(&model);
        let p = s.loading_path().unwrap();
        let events = (0..p.len())
            .filter(|&k| !matches!(p.kind(k), sidenotch_model::PointKind::Step))
            .count();
        println!(
            "{name}: trace {} evals, {} points ({events} events), {} steps",
            p.evaluations(),
            p.len(),
            p.steps()
        );
    }
}
