//! `--material` of `sidenotch-design`: a preset, a measured stress–strain curve or a
//! linear material.

use std::path::PathBuf;
use std::str::FromStr;

use anyhow::Result;
use sidenotch_optimizer::BaseMaterial;

use crate::error::input;
use crate::quantity::{ModulusMpa, QuantityError};

/// The tube's material as the option names it: `niti-annealed` (a preset), `curve.csv`
/// (a measured stress–strain curve) or `linear:E` (E in MPa, or with `MPa`/`GPa`).
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialArg {
    /// A built-in preset, by name (checked when the tube is built).
    Preset(String),
    /// A stress–strain CSV, as written (resolved from the working folder when used).
    Curve(PathBuf),
    /// A linear material of this Young's modulus \[MPa\].
    Linear(f64),
}

impl FromStr for MaterialArg {
    type Err = QuantityError;
    fn from_str(text: &str) -> Result<MaterialArg, QuantityError> {
        let t = text.trim();
        if let Some(e) = t.strip_prefix("linear:") {
            return Ok(MaterialArg::Linear(e.parse::<ModulusMpa>()?.mpa()));
        }
        if t.ends_with(".csv") {
            return Ok(MaterialArg::Curve(PathBuf::from(t)));
        }
        Ok(MaterialArg::Preset(t.to_string()))
    }
}

impl MaterialArg {
    /// The material of the design's base tube; a curve file must exist (its path is made
    /// absolute).
    pub fn base(&self) -> Result<BaseMaterial> {
        Ok(match self {
            MaterialArg::Preset(name) => BaseMaterial::Preset(name.clone()),
            MaterialArg::Linear(e) => BaseMaterial::Linear(*e),
            MaterialArg::Curve(p) => BaseMaterial::Curve(
                p.canonicalize()
                    .map_err(|e| input(format!("--material: {}: {e}", p.display())))?,
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_curves_and_linear_materials() {
        let m = |t: &str| t.parse::<MaterialArg>().unwrap();
        assert_eq!(
            m("niti-annealed"),
            MaterialArg::Preset("niti-annealed".into())
        );
        assert_eq!(
            m(" unobtainium "),
            MaterialArg::Preset("unobtainium".into())
        );
        assert_eq!(m("linear:34000"), MaterialArg::Linear(34000.0));
        assert_eq!(m("linear:3.5GPa"), MaterialArg::Linear(3500.0));
        assert_eq!(m("linear:3500MPa"), MaterialArg::Linear(3500.0));
        assert_eq!(m("niti.csv"), MaterialArg::Curve("niti.csv".into()));
        let e = "linear:stiff"
            .parse::<MaterialArg>()
            .unwrap_err()
            .to_string();
        assert_eq!(e, "`stiff` is not a number (units: MPa, GPa)");
        let e = m("missing-curve.csv").base().unwrap_err();
        assert!(
            e.to_string().starts_with("--material: missing-curve.csv: "),
            "{e}"
        );
        assert_eq!(crate::error::exit_code(&e), 2);
    }
}
