//! # sidenotch-model
//!
//! The static large-displacement model of superelastic side-notched tube instruments of
//! Legrand et al., "A Large Displacement Model for Superelastic Material Side-Notched Tube
//! Instruments", as specified in `docs/model.md`: per-notch constant-curvature beams with a
//! strain-dependent equivalent modulus, capstan wire friction, tooth contact, loading and
//! unloading with hysteresis, solved along the quasi-static equilibrium path.
//!
//! ```
//! use sidenotch_model::{Instrument, Solver};
//! let inst = Instrument::from_toml_str(sidenotch_model::samples::SAMPLE_1, "sample-1.toml",
//!     std::path::Path::new("."), "sample-1").unwrap();
//! let model = inst.model().unwrap();
//! let mut solver = Solver::new(&model);
//! let state = solver.loading(1.0).unwrap();
//! assert!(state.theta_deg() > 30.0 && state.residuals.ok());
//! ```
//!
//! Units inside: mm, N, MPa, N·mm, rad.

// Numerical kernels index several per-notch arrays with one j, as the equations do.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is meant: it refuses NaN together with the out-of-range values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod beam;
pub mod chain;
pub mod config;
pub mod effects;
pub mod error;
pub mod external;
pub mod fiber;
pub mod friction;
pub mod kinematics;
pub mod linalg;
pub mod material;
pub mod model;
pub mod outline;
pub mod path;
pub mod roots;
pub mod samples;
pub mod section;
pub mod sequential;
pub mod solve;
pub mod state;
pub mod stroke;

/// `docs/adding-an-effect.md`: its Rust code is compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/adding-an-effect.md")]
pub struct AddingAnEffectGuide;

pub use config::{Bench, Compression, ConfigFile, Instrument, MaterialChoice, Thermal};
pub use effects::{Effect, EffectEntry, Param, REGISTRY};
pub use error::{ModelError, Result};
pub use external::{Coupling, ExternalLoad, Shape};
pub use fiber::{FiberLaw, FiberTable};
pub use friction::{BetaMode, Phase};
pub use material::Material;
pub use model::{ContactMoment, Model, ModelOptions, ModelSpec, PullWire, SectionLaw, SolverKind};
pub use outline::{LateralRange, Outline, Polygon, lateral_range};
pub use path::{Fold, Path, PathSettings, PointKind};
pub use section::{Cut, Section, SectionInertia, SegmentSeries};
pub use solve::{LoadPoint, LoadingProbe, Reach, SnapThrough, Solver, StrokePoint, StrokeProfile};
pub use state::{NotchState, Residuals, State};
