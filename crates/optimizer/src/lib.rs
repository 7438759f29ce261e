//! # sidenotch-optimizer
//!
//! Design search for superelastic side-notched tube instruments: given a target bending
//! angle and a lumen, find notch depths g_j, openings L_j and tooth heights h_j that the
//! forward model proves reach the angle under a wire force limit, inside the lumen at
//! every load, within the strain limit and the shop's manufacturing limits.
//!
//! ```text
//! DesignProblem ──validate──▶ presolve (depth range from the strain limit, necessary
//!   conditions) ──▶ explore (Sobol samples of every notch count, rayon)
//!   ──▶ refine (SQP, clarabel QPs on finite differences, constraint back-off)
//!   ──▶ yield (Monte Carlo under EDM errors) ──▶ choice ──▶ verify (dense re-simulation)
//! ```

// Numerical kernels index several arrays with one index, as the equations do.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is meant: it refuses NaN together with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod envelope;
pub mod error;
pub mod evaluate;
pub mod explore;
pub mod layout;
pub mod observer;
pub mod pareto;
pub mod problem;
pub mod robust;
pub mod search;
pub mod sqp;
pub mod sweep;
pub mod verify;

pub use error::{DesignError, Result};
pub use evaluate::{Evaluation, Evaluator, Responses, constraint_names};
pub use layout::{DepthRange, Layout};
pub use observer::{Observer, Silent};
pub use problem::{
    BaseMaterial, Checked, DesignProblem, EnvelopeCriterion, MAX_FINALISTS, MAX_NOTCH_EVALUATIONS,
    MAX_YIELD_SAMPLES, Manufacturing, Objective, Robustness, SearchSettings, Work, base_instrument,
};
pub use robust::YieldEstimate;
pub use search::{DesignOutcome, Finalist, Record, StageTiming, design, design_checked};
pub use sweep::{Axis, SweepParam, SweepPoint, sweep};
pub use verify::{ConstraintReport, Verification, verify};
