//! # sidenotch
//!
//! The library of the sidenotch tools in one crate: the static large-displacement model of
//! superelastic side-notched tube wrists ([`model`]), measurements and what they say about
//! the model ([`measure`]), the design search ([`optimizer`]), the wire-EDM cut files
//! ([`export`]), and the workflows the command-line tools run, so that a program runs them
//! the same way and gets the same files:
//!
//! - [`design::design_and_verify`]: search → the design's config text → read back →
//!   verified on a dense force grid → its cut files; with the layouts of its records
//!   ([`design::summary_json`], [`design::evaluations_csv`], [`design::pareto_csv`]);
//! - [`cut::cut_files`]: an instrument's cut files in memory and their summary;
//! - [`config_text::config_text`]: an instrument's config as text that runs from where it
//!   is written;
//! - [`tables`]: the CSV and JSON of solved load histories (`sidenotch simulate`);
//! - [`info::info`], [`fitting::fit_with_report`] and [`diagnosis::run_diagnosis`]: what
//!   `sidenotch info`, `fit` and `diagnose` report (`--json`).
//!
//! Nothing here writes a file: the caller decides where and how (the binaries write each
//! command's outputs as one transaction).
//!
//! ```
//! use sidenotch::model::{Solver, samples};
//!
//! let inst = samples::instrument("sample-1").ok_or("no such sample")?;
//! let mut solver = Solver::new(inst.model());
//! let s = solver.loading(1.0)?;
//! assert!(s.theta_deg() > 0.0);
//! let cut = sidenotch::cut::cut_files(
//!     &inst,
//!     &sidenotch::export::CutSettings::default(),
//!     &sidenotch::export::Dialect::default(),
//!     &sidenotch::export::Format::ALL,
//! )?;
//! assert_eq!(cut.summary.notches, inst.notches().len());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod config_text;
pub mod cut;
pub mod design;
pub mod diagnosis;
mod error;
pub mod fitting;
pub mod forces;
pub mod info;
pub mod tables;

pub use error::{Error, Result};
pub use sidenotch_export as export;
pub use sidenotch_measure as measure;
pub use sidenotch_model as model;
pub use sidenotch_optimizer as optimizer;
