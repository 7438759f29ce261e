//! Global exploration: a space-filling design over the box of every notch count,
//! evaluated in parallel. Half the samples come from the 6-parameter family of linear
//! patterns ([`Layout::linear_pattern`]: uniform and graded, tip-first patterns), half
//! from the whole 3n-dimensional box; both are Owen-scrambled Sobol sequences, seeded.
//!
//! ## References
//! B. Burley, "Practical Hash-based Owen Scrambling", *Journal of Computer Graphics
//! Techniques* 9(4), 2020 (the `sobol_burley` crate).

use rayon::prelude::*;

use crate::evaluate::{Evaluation, Evaluator};
use crate::layout::Layout;
use crate::observer::Counter;

/// Which family a sample comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// The family of linear patterns.
    Pattern,
    /// The whole box.
    Box,
    /// An SQP iterate or finite-difference point.
    Refine,
    /// A Monte Carlo part.
    MonteCarlo,
}

impl Origin {
    /// The name in `evaluations.csv`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Origin::Pattern => "explore-pattern",
            Origin::Box => "explore-box",
            Origin::Refine => "refine",
            Origin::MonteCarlo => "monte-carlo",
        }
    }
}

/// One explored candidate.
#[derive(Debug, Clone)]
pub struct Sample {
    /// Index of its layout.
    pub layout: usize,
    /// Point of the unit box.
    pub z: Vec<f64>,
    /// Family.
    pub origin: Origin,
    /// Its evaluation.
    pub evaluation: Evaluation,
}

/// The 32-bit seed of one sequence (layout, family) of a run seed.
fn stream_seed(seed: u64, layout: usize, family: u64) -> u32 {
    // SplitMix64 finaliser: independent streams from one run seed.
    let mut x = seed ^ (layout as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (family << 56);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (x ^ (x >> 31)) as u32
}

/// Points of the unit box sampled for `layout` (index `li`): `count` of them, even
/// indices from the pattern family, odd ones from the whole box.
pub fn points(layout: &Layout, li: usize, count: usize, seed: u64) -> Vec<(Vec<f64>, Origin)> {
    let (sp, sb) = (stream_seed(seed, li, 1), stream_seed(seed, li, 2));
    let dim = layout.dim();
    (0..count)
        .map(|i| {
            let k = (i / 2) as u32;
            if i % 2 == 0 {
                let mut u = [0.0; 6];
                for (d, v) in u.iter_mut().enumerate() {
                    *v = sobol_burley::sample(k, d as u32, sp) as f64;
                }
                (layout.linear_pattern(&u), Origin::Pattern)
            } else {
                let z = (0..dim)
                    .map(|d| sobol_burley::sample(k, d as u32, sb) as f64)
                    .collect();
                (z, Origin::Box)
            }
        })
        .collect()
}

/// Evaluate `count` space-filling samples of every layout, in parallel.
pub(crate) fn explore(
    evaluator: &Evaluator<'_>,
    layouts: &[Layout],
    count: usize,
    seed: u64,
    counter: &Counter<'_>,
) -> Vec<Sample> {
    let jobs: Vec<(usize, Vec<f64>, Origin)> = layouts
        .iter()
        .enumerate()
        .flat_map(|(li, l)| {
            points(l, li, count, seed)
                .into_iter()
                .map(move |(z, o)| (li, z, o))
        })
        .collect();
    jobs.into_par_iter()
        .map(|(li, z, origin)| {
            let l = &layouts[li];
            let evaluation = evaluator.evaluate(l, &l.to_x(&z));
            counter.add(1);
            Sample {
                layout: li,
                z,
                origin,
                evaluation,
            }
        })
        .collect()
}
