//! The fiber law (docs/model.md §10 B1, B6): the moment–curvature law of a beam integrated over
//! its real cross-section, fibre by fibre, with a compression law of its own.
//!
//! - `geometry`: the section as chord widths and their exact moments (planar and
//!   on-axis cuts);
//! - `stress`: the stress of every fibre, loading and unloading, and its integrals;
//! - [`law`]: the neutral axis from axial balance, the moment and its derivatives;
//! - [`table`]: the law tabulated once per notch for the solver.
//!
//! Kinematics stay those of model.md (centroidal line, `l_c = R_o + C_A`): only the
//! moment–curvature law changes.

pub(crate) mod geometry;
pub mod law;
pub(crate) mod stress;
pub mod table;

pub use law::{FiberLaw, FiberPoint};
pub use stress::Reversal;
pub use table::FiberTable;

#[cfg(test)]
mod tests;
