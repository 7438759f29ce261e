use sidenotch_model::{Solver, samples};
use std::time::Instant;
fn main() {
    for (name, _, fmax) in samples::SAMPLES {
        let model = samples::instrument(name).unwrap().model().unwrap();
        let forces: Vec<f64> = (0..1000).map(|k| fmax * k as f64 / 999.0).collect();
        let t = Instant::now();
        let reps = 50;
        for _ in 0..reps {
            let mut s = Solver::new(&model);
            let v = s.loading_curve(&forces).unwrap();
            std::hint::black_box(v);
        }
        let curve = t.elapsed().as_secs_f64() / reps as f64;
        let t = Instant::now();
        for _ in 0..200 {
            let mut s = Solver::new(&model);
            std::hint::black_box(s.loading(fmax * 0.5).unwrap());
        }
        let one = t.elapsed().as_secs_f64() / 200.0;
        let t = Instant::now();
        let mut s = Solver::new(&model);
        let hist: Vec<f64> = forces
            .iter()
            .cloned()
            .chain(forces.iter().rev().cloned())
            .collect();
        let h = s.history(&hist).unwrap();
        let unl = t.elapsed().as_secs_f64();
        println!(
            "{name}: curve {:.1} µs/force, one from rest {:.1} µs, load+unload history {:.1} ms ({} pts)",
            curve * 1e6 / 1000.0,
            one * 1e6,
            unl * 1e3,
            h.len()
        );
    }
}
