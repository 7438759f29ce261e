//! The exploration against the full evaluation on every exploration candidate of the
//! default `sidenotch-design --target 180deg --lumen 12mm` (the search's own Sobol points:
//! 4096 per notch count, 4–10 notches, seed 1): how many change their force to the target
//! (by more than 10⁻⁶ of it, or found by one and not the other), their snap-through flag
//! or their feasibility, and how far the exploration's envelope lies from the full one
//! near the lumen (full envelope in the exploration's refinement window, 85–100 % of it).
//! With arguments `TURN_RAD STEP_SCALE`, the exploration traces with that turn limit and
//! steps that many times the full evaluation's instead of its own.
//! `cargo run --release -p sidenotch-optimizer --example explorecheck [TURN_RAD STEP_SCALE]`
//! (docs/design.md, docs/performance.md).

mod common;

use rayon::prelude::*;
use sidenotch_model::PathSettings;
use sidenotch_optimizer::evaluate::EXPLORE_REFINE_SHARE;
use sidenotch_optimizer::explore::points;
use sidenotch_optimizer::{DepthRange, Evaluator, Layout};

/// Per candidate: force, snap flag, feasibility changed; the full and the exploration's
/// envelope \[mm\].
type Row = (bool, bool, bool, Option<(f64, f64)>);

fn main() {
    let p = common::default_problem();
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let full = Evaluator::new(&p);
    let mut explore = Evaluator::new(&p).for_exploration();
    if let [turn, scale] = args[..] {
        let (d, s) = (PathSettings::default(), explore.path_settings());
        explore = explore.with_path_settings(PathSettings {
            max_turn_rad: turn,
            step_max: scale * d.step_max,
            step_initial: scale * d.step_initial,
            ..s
        });
    }
    let depth = DepthRange::of(&p).expect("depths");
    let layouts: Vec<Layout> = (4..=10).map(|n| Layout::new(&p, n, depth)).collect();
    let jobs: Vec<(usize, Vec<f64>)> = layouts
        .iter()
        .enumerate()
        .flat_map(|(li, l)| {
            points(l, li, 4096, 1)
                .into_iter()
                .map(move |(z, _)| (li, z))
        })
        .collect();
    let rows: Vec<Row> = jobs
        .par_iter()
        .map(|(li, z)| {
            let l = &layouts[*li];
            let x = l.to_x(z);
            let (a, b) = (full.evaluate(l, &x), explore.evaluate(l, &x));
            let (ra, rb) = (a.responses.as_ref(), b.responses.as_ref());
            let force = match (ra.and_then(|r| r.force_n), rb.and_then(|r| r.force_n)) {
                (Some(u), Some(v)) => (u - v).abs() > 1e-6 * u.abs(),
                (None, None) => false,
                _ => true,
            };
            let snap = ra.map(|r| r.snap) != rb.map(|r| r.snap);
            let envelopes = ra
                .zip(rb)
                .map(|(u, v)| (u.envelope.extent_mm, v.envelope.extent_mm));
            (force, snap, a.feasible() != b.feasible(), envelopes)
        })
        .collect();
    let count = |f: fn(&Row) -> bool| rows.iter().filter(|r| f(r)).count();
    let lumen = p.lumen_mm;
    let window: Vec<f64> = rows
        .iter()
        .filter_map(|r| r.3)
        .filter(|(u, _)| *u >= EXPLORE_REFINE_SHARE * lumen && *u < lumen)
        .map(|(u, v)| v - u)
        .collect();
    let crossed = rows
        .iter()
        .filter_map(|r| r.3)
        .filter(|(u, v)| (*u > lumen) != (*v > lumen))
        .count();
    let s = explore.path_settings();
    println!(
        "exploration at {} rad, steps up to {}: {} candidates",
        s.max_turn_rad,
        s.step_max,
        rows.len()
    );
    println!(
        "changed against the full evaluation: force to the target {}, snap flag {}, feasibility {}",
        count(|r| r.0),
        count(|r| r.1),
        count(|r| r.2)
    );
    println!(
        "full envelope {:.1}–{lumen} mm: {} candidates, {} more than 0.01 mm low (at most {:.3} mm), {} more than 0.01 mm high (at most {:.3} mm); {crossed} across the lumen",
        EXPLORE_REFINE_SHARE * lumen,
        window.len(),
        window.iter().filter(|d| **d < -0.01).count(),
        -window.iter().cloned().fold(0.0, f64::min),
        window.iter().filter(|d| **d > 0.01).count(),
        window.iter().cloned().fold(0.0, f64::max),
    );
}
