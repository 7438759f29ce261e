//! The cost of the exploration's evaluations, for an instruction count that does not
//! depend on the machine's speed: 200 exploration candidates of 4, 7 and 10 notches of the
//! default design problem, each through [`Evaluator::evaluate`] (trace, force to the
//! target, envelope), with the exploration's settings or, with the argument `long`, with a
//! turn limit of 0.8 rad and steps twice the full evaluation's at the same tolerance (the
//! fourth stop's trial of longer steps; the exploration's own since the sixth stop).
//! `cargo build --release -p sidenotch-optimizer --example explorecost`, then
//! `valgrind --tool=cachegrind --cache-sim=no target/release/examples/explorecost [long]`
//! (docs/performance.md).

mod common;

use sidenotch_model::PathSettings;
use sidenotch_optimizer::explore::points;
use sidenotch_optimizer::{DepthRange, Evaluator, Layout};

fn main() {
    let long = std::env::args().nth(1).is_some_and(|a| a == "long");
    let p = common::default_problem();
    let mut ev = Evaluator::new(&p).for_exploration();
    if long {
        let (s, full) = (ev.path_settings(), PathSettings::default());
        ev = ev.with_path_settings(PathSettings {
            max_turn_rad: 0.8,
            step_max: 2.0 * full.step_max,
            step_initial: 2.0 * full.step_initial,
            ..s
        });
    }
    let mut feasible = 0;
    for n in [4usize, 7, 10] {
        let layout = Layout::new(&p, n, DepthRange::of(&p).expect("depths"));
        for (z, _) in points(&layout, n, 200, 1) {
            if ev.evaluate(&layout, &layout.to_x(&z)).feasible() {
                feasible += 1;
            }
        }
    }
    println!("{feasible} of 600 candidates feasible");
}
