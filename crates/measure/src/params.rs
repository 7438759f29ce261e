//! Fittable parameters by name: the model's [`sidenotch_model::ParamRef`].

pub use sidenotch_model::params::{COMPRESSION_RATIO_RANGES, ParamRef, TEMPERATURE_RANGES};
