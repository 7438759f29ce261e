use sidenotch_model::{Solver, samples};
fn main() {
    for (name, _, _) in samples::SAMPLES {
        let model = samples::instrument(name).unwrap().model().unwrap();
        let mut s = Solver::new(&model);
        let p = s.loading_path().unwrap();
        println!(
            "{name}: trace {} evals, {} points, {} steps",
            p.evaluations(),
            p.len(),
            p.steps()
        );
    }
}
