//! # sidenotch-model
//!
//! The static large-displacement model of superelastic side-notched tube instruments of
//! Legrand et al., "A Large Displacement Model for Superelastic Material Side-Notched Tube
//! Instruments", as specified in `docs/model.md`: per-notch constant-curvature beams with a
//! strain-dependent equivalent modulus, capstan wire friction, tooth contact, loading and
//! unloading with hysteresis, solved along the quasi-static equilibrium path.
//!
//! Build an instrument in code ([`Instrument::builder`], the effects of [`effects`] as
//! plain structs) or read a config ([`Instrument::load`]); either way it is validated
//! once, by [`InstrumentBuilder::build`], and owns its [`Model`]. A [`Solver`] answers
//! tensions along the quasi-static path (`examples/embed.rs` is a complete program):
//!
//! ```
//! use sidenotch_model::effects::{Friction, Hysteresis};
//! use sidenotch_model::{Instrument, MaterialChoice, Notch, Solver, Tube};
//! let notches = [(2.14, 1.14, 2.19), (2.14, 1.14, 0.77), (2.14, 1.17, 0.75),
//!                (2.15, 1.30, 0.79), (2.08, 1.29, 0.77), (1.97, 1.32, 0.81)];
//! let inst = Instrument::builder(
//!     Tube::new(2.3, 1.8),
//!     notches.iter().map(|&(g, l, h)| Notch::new(g, l, h)).collect(),
//!     MaterialChoice::niti_annealed(),
//! )
//! .name("sample-1")
//! .effect(Friction { mu: 0.31 })
//! .effect(Hysteresis {})
//! .build()?;
//! // The same instrument as the embedded config of sample 1.
//! let toml = sidenotch_model::samples::instrument("sample-1").expect("embedded");
//! assert_eq!(inst.to_file(), toml.to_file());
//! let mut solver = Solver::new(inst.model());
//! let state = solver.loading(1.0)?;
//! assert!(state.theta_deg() > 30.0 && state.residuals.ok());
//! # Ok::<(), sidenotch_model::ModelError>(())
//! ```
//!
//! Units inside: mm, N, MPa, N·mm, rad.

// Numerical kernels index several per-notch arrays with one j, as the equations do.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is meant: it refuses NaN together with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod beam;
mod chain;
pub mod config;
pub mod effects;
pub mod error;
pub mod external;
pub mod fiber;
mod friction;
pub mod instrument;
mod kinematics;
mod linalg;
pub mod material;
mod model;
mod outline;
pub mod params;
mod path;
mod roots;
pub mod samples;
mod section;
mod sequential;
mod solve;
mod state;
pub mod stroke;
mod tolerance;
mod unconverged;
mod uniqueness;

/// The per-notch chain and the sequential solver (Algorithm 1), reachable for the crate's
/// own cross-check tests, examples and benchmarks. Not part of the API: it may change in
/// any release; build on [`Solver`] instead.
#[doc(hidden)]
pub mod internals {
    pub use crate::chain::{Chain, ChainEval, Law};
    pub use crate::sequential::{SequentialOutcome, solve as sequential_solve};
    pub use crate::uniqueness::{
        Proof, SAME_STATE_RAD, applies as uniqueness_applies, monotone_laws,
        prove_state as prove_unique_state,
    };
}

/// `docs/adding-an-effect.md`: its Rust code is compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/adding-an-effect.md")]
pub struct AddingAnEffectGuide;

pub use config::{Bench, Compression, ConfigFile, MaterialChoice, Thermal, WireFile};
pub use effects::{Effect, EffectEntry, Param, REGISTRY};
pub use error::{ModelError, Result, SpecField};
pub use external::{Coupling, ExternalLoad, Shape};
pub use fiber::{FiberLaw, FiberTable};
pub use friction::{BetaMode, Phase};
pub use instrument::{Instrument, InstrumentBuilder, Notch, Tube};
pub use material::Material;
pub use model::{
    ContactMoment, MAX_NOTCHES, Model, ModelOptions, ModelSpec, PullWire, SectionLaw, SolverKind,
};
pub use outline::{LateralRange, Outline, Polygon, lateral_range};
pub use params::ParamRef;
pub use path::{
    Continuation, Crossing, Fold, Path, PathSettings, PathState, PointKind, TraceCounts,
};
pub use section::{Cut, Section, SectionInertia, SegmentSeries};
pub use solve::{
    LoadPoint, LoadingProbe, PARALLEL_STATES, Reach, SnapThrough, Solver, StrokeFold, StrokePoint,
    StrokeProfile,
};
pub use state::{NotchState, Residuals, State};
pub use unconverged::{FailedState, NoState};
