//! Profile helper: one force from rest, many times (`perf record … fromrest`).
use sidenotch_model::{Solver, samples};
fn main() {
    let model = samples::instrument("sample-1").unwrap().model().unwrap();
    for _ in 0..3000 {
        let mut s = Solver::new(&model);
        std::hint::black_box(s.loading(1.0).unwrap());
    }
}
