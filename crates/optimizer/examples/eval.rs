//! Evaluate a sample's notch pattern as a design and time random candidates:
//! `cargo run --release -p sidenotch-optimizer --example eval`.

use std::time::Instant;

use sidenotch_optimizer::{DepthRange, DesignProblem, Evaluator, Layout};

fn main() {
    let base = sidenotch_model::samples::instrument("sample-2").unwrap();
    let x = Layout::x_of(&base.notches);
    let mut problem = DesignProblem::new(std::f64::consts::PI, 12.0, base);
    problem.base.effects.retain(|e| e.name() != "friction");
    let depth = DepthRange::of(&problem).unwrap();
    println!("depth range {depth:?}");
    let layout = Layout::new(&problem, 6, depth);
    let ev = Evaluator::new(&problem);
    let e = ev.evaluate(&layout, &x);
    println!("{:#?}", e.responses);
    println!("g = {:?}", e.g);
    // Random candidates of the box.
    let mut z = vec![0.0; layout.dim()];
    let mut seed = 12345u64;
    let count = 4000;
    let t = Instant::now();
    let mut feasible = 0;
    let mut failed = 0;
    for _ in 0..count {
        for v in z.iter_mut() {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            *v = (seed >> 11) as f64 / (1u64 << 53) as f64;
        }
        let e = ev.evaluate(&layout, &layout.to_x(&z));
        if e.feasible() {
            feasible += 1;
        }
        if e.failure.is_some() {
            failed += 1;
        }
    }
    let dt = t.elapsed().as_secs_f64();
    println!(
        "{count} random 6-notch candidates: {:.1} µs each, {feasible} feasible, {failed} failed",
        dt / count as f64 * 1e6
    );
}

#[allow(dead_code)]
fn breakdown() {}
