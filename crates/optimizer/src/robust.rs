//! Yield under EDM errors: Monte Carlo over cut parts whose every notch dimension (g_j,
//! L_j, h_j) is off by an independent uniform error within ±tolerance; the yield is the
//! share of parts that still meet every constraint, with a Wilson 95 % interval.

use std::collections::BTreeMap;

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use serde::Serialize;

use crate::evaluate::{Evaluation, Evaluator, constraint_names};
use crate::layout::Layout;
use crate::observer::Counter;

/// The yield of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct YieldEstimate {
    /// Half-width of the uniform error on every notch dimension \[mm\].
    pub tolerance_mm: f64,
    /// Parts simulated.
    pub samples: usize,
    /// Parts meeting every constraint.
    pub passed: usize,
    /// passed / samples.
    pub yield_fraction: f64,
    /// Wilson 95 % interval of the yield.
    pub interval_95: (f64, f64),
    /// Parts failing each constraint (a part may fail several).
    pub failures: BTreeMap<String, usize>,
    /// Seed of the parts.
    pub seed: u64,
}

/// Wilson score interval at 95 % for `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054;
    let nf = n as f64;
    let p = k as f64 / nf;
    let den = 1.0 + z * z / nf;
    let centre = (p + z * z / (2.0 * nf)) / den;
    let half = z * (p * (1.0 - p) / nf + z * z / (4.0 * nf * nf)).sqrt() / den;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The dimensions of Monte Carlo part `i` of a design `x` (seeded per part, so the
/// parts do not depend on the thread count).
pub fn part(x: &[f64], tolerance_mm: f64, seed: u64, i: usize) -> Vec<f64> {
    let mut rng =
        Xoshiro256PlusPlus::seed_from_u64(seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    x.iter()
        .map(|&v| v + tolerance_mm * (2.0 * rng.random::<f64>() - 1.0))
        .collect()
}

/// Monte Carlo yield of design `x` \[mm\] of `layout`; also returns every part's evaluation.
pub(crate) fn monte_carlo(
    evaluator: &Evaluator<'_>,
    layout: &Layout,
    x: &[f64],
    tolerance_mm: f64,
    samples: usize,
    seed: u64,
    counter: &Counter<'_>,
) -> (YieldEstimate, Vec<Evaluation>) {
    let names = constraint_names(evaluator.problem(), layout.n);
    let parts: Vec<Evaluation> = (0..samples)
        .into_par_iter()
        .map(|i| {
            let e = evaluator.evaluate(layout, &part(x, tolerance_mm, seed, i));
            counter.add(1);
            e
        })
        .collect();
    let mut failures: BTreeMap<String, usize> = BTreeMap::new();
    let mut passed = 0;
    for e in &parts {
        if e.feasible() {
            passed += 1;
            continue;
        }
        if e.failure.is_some() {
            *failures.entry("model_failure".into()).or_default() += 1;
            continue;
        }
        for (name, &g) in names.iter().zip(&e.g) {
            if g > 0.0 {
                // closure_strain_3 → closure_strain: one count per kind of constraint.
                let kind = name.trim_end_matches(|c: char| c.is_ascii_digit() || c == '_');
                let kind = if kind.is_empty() { name.as_str() } else { kind };
                *failures.entry(kind.to_string()).or_default() += 1;
            }
        }
    }
    let estimate = YieldEstimate {
        tolerance_mm,
        samples,
        passed,
        yield_fraction: passed as f64 / samples.max(1) as f64,
        interval_95: wilson(passed, samples),
        failures,
        seed,
    };
    (estimate, parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_brackets_the_share_and_narrows_with_samples() {
        let (lo, hi) = wilson(90, 100);
        assert!(lo < 0.9 && hi > 0.9);
        assert!((lo - 0.8256).abs() < 1e-3 && (hi - 0.9448).abs() < 1e-3);
        let (lo2, hi2) = wilson(900, 1000);
        assert!(hi2 - lo2 < hi - lo);
        assert_eq!(wilson(0, 10).0, 0.0);
        assert!(wilson(10, 10).1 <= 1.0);
    }

    #[test]
    fn parts_stay_within_the_tolerance_and_repeat_with_the_seed() {
        let x = [2.1, 2.1, 1.0, 1.0, 0.6, 0.6];
        let a = part(&x, 0.01, 7, 3);
        assert_eq!(a, part(&x, 0.01, 7, 3));
        assert_ne!(a, part(&x, 0.01, 7, 4));
        for (p, v) in a.iter().zip(&x) {
            assert!((p - v).abs() <= 0.01);
        }
    }
}
