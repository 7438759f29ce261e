//! Helpers shared by the model's integration tests.

#![allow(dead_code)]

use std::path::Path;

use sidenotch_model::Instrument;

/// A config from its text (named `test.toml`), which must be valid.
pub fn instrument(text: &str) -> Instrument {
    Instrument::from_toml_str(text, "test.toml", Path::new("."), "test").unwrap()
}

/// A config with `notches` given as (depth, beam length, tooth) and extra TOML appended.
pub fn config(od: f64, id: f64, notches: &[(f64, f64, f64)], extra: &str) -> String {
    let mut s = format!("[tube]\nouter_diameter_mm = {od}\ninner_diameter_mm = {id}\n");
    for (g, l, h) in notches {
        s += &format!("[[notches]]\ndepth_mm = {g}\nbeam_length_mm = {l}\ntooth_height_mm = {h}\n");
    }
    s + extra
}

/// `steps + 1` tensions from 0 to `max`.
pub fn grid(max: f64, steps: usize) -> Vec<f64> {
    (0..=steps).map(|k| max * k as f64 / steps as f64).collect()
}
