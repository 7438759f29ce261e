//! The design's tube material as a user names it: a built-in preset (`niti-annealed`),
//! a measured stress–strain curve (`curve.csv`) or a linear material (`linear:E`, E in MPa
//! or with `MPa`/`GPa`). `sidenotch-design --material` and `sidenotch.design(material=…)`
//! read it here.

use std::path::PathBuf;
use std::str::FromStr;

use sidenotch_optimizer::BaseMaterial;

use crate::error::{Error, Result};

/// The tube's material as named.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialChoice {
    /// A built-in preset, by name (checked when the tube is built).
    Preset(String),
    /// A stress–strain CSV, as written (resolved from the working folder by
    /// [`MaterialChoice::base`]).
    Curve(PathBuf),
    /// A linear material of this Young's modulus \[MPa\].
    Linear(f64),
}

/// Why a material name was refused: one line, without the option's name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct MaterialSyntax(pub String);

/// A modulus \[MPa\]: `34000`, `34000MPa`, `34GPa` (the longest unit that ends the text).
fn modulus_mpa(text: &str) -> std::result::Result<f64, MaterialSyntax> {
    let t = text.trim();
    let (num, factor) = [("MPa", 1.0), ("GPa", 1e3)]
        .into_iter()
        .find(|(u, _)| t.ends_with(u))
        .map_or((t, 1.0), |(u, f)| (&t[..t.len() - u.len()], f));
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| MaterialSyntax(format!("`{text}` is not a number (units: MPa, GPa)")))?;
    if !v.is_finite() {
        return Err(MaterialSyntax(format!("`{text}` is not a finite number")));
    }
    Ok(v * factor)
}

impl FromStr for MaterialChoice {
    type Err = MaterialSyntax;
    fn from_str(text: &str) -> std::result::Result<Self, MaterialSyntax> {
        let t = text.trim();
        if let Some(e) = t.strip_prefix("linear:") {
            return Ok(MaterialChoice::Linear(modulus_mpa(e)?));
        }
        if t.ends_with(".csv") {
            return Ok(MaterialChoice::Curve(PathBuf::from(t)));
        }
        Ok(MaterialChoice::Preset(t.to_string()))
    }
}

impl MaterialChoice {
    /// The material of the design's base tube; a curve file must exist (its path is made
    /// absolute). `field` names the argument in a refusal (`--material`).
    pub fn base(&self, field: &str) -> Result<BaseMaterial> {
        Ok(match self {
            MaterialChoice::Preset(name) => BaseMaterial::Preset(name.clone()),
            MaterialChoice::Linear(e) => BaseMaterial::Linear(*e),
            MaterialChoice::Curve(p) => BaseMaterial::Curve(
                p.canonicalize()
                    .map_err(|e| Error::request(field, format!("{}: {e}", p.display())))?,
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_curves_and_linear_materials() {
        let m = |t: &str| t.parse::<MaterialChoice>().unwrap();
        assert_eq!(
            m("niti-annealed"),
            MaterialChoice::Preset("niti-annealed".into())
        );
        assert_eq!(
            m(" unobtainium "),
            MaterialChoice::Preset("unobtainium".into())
        );
        assert_eq!(m("linear:34000"), MaterialChoice::Linear(34000.0));
        assert_eq!(m("linear:3.5GPa"), MaterialChoice::Linear(3500.0));
        assert_eq!(m("linear: 3500 MPa"), MaterialChoice::Linear(3500.0));
        assert_eq!(m("niti.csv"), MaterialChoice::Curve("niti.csv".into()));
        for (text, why) in [
            ("linear:stiff", "`stiff` is not a number (units: MPa, GPa)"),
            ("linear:34kPa", "`34kPa` is not a number (units: MPa, GPa)"),
            ("linear:1e999", "`1e999` is not a finite number"),
        ] {
            let e = text.parse::<MaterialChoice>().unwrap_err().to_string();
            assert_eq!(e, why);
        }
        let e = m("missing-curve.csv").base("--material").unwrap_err();
        assert!(
            e.to_string().starts_with("--material: missing-curve.csv: "),
            "{e}"
        );
        assert!(e.is_input_error());
    }
}
