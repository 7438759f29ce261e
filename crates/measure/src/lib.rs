//! # sidenotch-measure
//!
//! From measured shapes to the missing physical effect: read measurement CSVs
//! (docs/formats.md §2), compare the model with them (the metrics of docs/measurements.md, "Metrics", every
//! residual, where the model fails most), fit named parameters by bounded least squares,
//! diagnose which library effect is missing by an information criterion, and synthesize
//! measurements for tutorials and tests.

pub mod calibrate;
pub mod compare;
pub mod data;
pub mod diagnose;
pub mod error;
pub mod fit;
pub mod lsq;
pub mod metrics;
pub mod noise;
pub mod params;
pub mod plausible;
pub mod predict;
pub mod predictive;
pub mod quote;
pub mod rest;
pub mod signature;
pub mod summary;
pub mod synth;
pub mod wide;

pub use compare::{Comparison, compare};
pub use data::{Measurements, Quantity};
pub use diagnose::{Candidate, DiagnoseSettings, Diagnosis, Greedy, diagnose, greedy};
pub use error::{MeasureError, Result};
pub use fit::{FitResult, FitSettings, FittedParam, fit};
pub use metrics::Metrics;
pub use noise::Noise;
pub use params::ParamRef;
pub use quote::quote_input;
pub use synth::{SynthSettings, synth};
