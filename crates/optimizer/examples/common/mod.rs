//! What the examples share: the default design problem.

use sidenotch_optimizer::{BaseMaterial, DesignProblem, base_instrument};

/// The problem of `sidenotch-design --target 180deg --lumen 12mm` with its defaults: a
/// 2.3 × 2.0 mm tube of niti-annealed, μ = 0.2.
pub fn default_problem() -> DesignProblem {
    let base = base_instrument(2.3, 2.0, &BaseMaterial::Preset("niti-annealed".into()), 0.2)
        .expect("the default tube");
    DesignProblem::new(std::f64::consts::PI, 12.0, base)
}
