//! `[material]` validated: the tension law (a preset, a measured curve or linear), the
//! compression law of the fiber law (docs/model.md §10 B1) and the temperature of use (B2).

use std::path::{Path, PathBuf};

use super::file::{MaterialFile, MaterialKindFile};
use crate::error::{ModelError, Result};
use crate::material::{self, CurveData, Material};

/// The material of a validated instrument.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialChoice {
    /// Linear elastic.
    Linear {
        /// Young's modulus \[MPa\].
        youngs_modulus_mpa: f64,
    },
    /// A built-in superelastic preset.
    Preset {
        /// Preset name.
        name: String,
        /// Stress scale.
        plateau_scale: f64,
    },
    /// A measured curve.
    Curve {
        /// The path as written in the config.
        path: String,
        /// The file it resolves to.
        resolved: PathBuf,
        /// The curve.
        data: CurveData,
        /// Stress scale.
        plateau_scale: f64,
    },
}

impl MaterialChoice {
    /// The superelastic preset `niti-annealed` of the paper (plateau scale 1).
    pub fn niti_annealed() -> MaterialChoice {
        MaterialChoice::preset(material::PRESET_NITI_ANNEALED)
    }

    /// The built-in superelastic preset `name` (plateau scale 1; one of
    /// [`material::PRESETS`], checked when the instrument is built).
    pub fn preset(name: &str) -> MaterialChoice {
        MaterialChoice::Preset {
            name: name.to_string(),
            plateau_scale: 1.0,
        }
    }

    /// A linear elastic material of Young's modulus `youngs_modulus_mpa`.
    pub fn linear(youngs_modulus_mpa: f64) -> MaterialChoice {
        MaterialChoice::Linear { youngs_modulus_mpa }
    }

    /// A measured superelastic curve read from `path` (docs/formats.md §1, `curve_csv`).
    pub fn curve_csv(path: &Path) -> Result<MaterialChoice> {
        MaterialChoice::curve_csv_in("<memory>", Path::new(""), &path.display().to_string())
    }

    /// A measured superelastic curve `path` relative to `base_dir`, as `curve_csv` of a
    /// config `source` names it (errors name `source` and `material.curve_csv`).
    pub fn curve_csv_in(source: &str, base_dir: &Path, path: &str) -> Result<MaterialChoice> {
        let (resolved, data) = read_curve(source, "material.curve_csv", base_dir, path)?;
        Ok(MaterialChoice::Curve {
            path: path.to_string(),
            resolved,
            data,
            plateau_scale: 1.0,
        })
    }

    /// The material law at its reference temperature.
    pub fn material(&self) -> Result<Material> {
        self.material_at(0.0)
    }

    /// The material law with its plateaus `delta_mpa` above the reference temperature's
    /// (presets only; the other laws take `delta_mpa = 0`, checked by the validation).
    pub fn material_at(&self, delta_mpa: f64) -> Result<Material> {
        Ok(match self {
            MaterialChoice::Linear { youngs_modulus_mpa } => Material::linear(*youngs_modulus_mpa),
            MaterialChoice::Preset {
                name,
                plateau_scale,
            } => Material::preset_at(name, *plateau_scale, delta_mpa).ok_or_else(|| {
                ModelError::config(
                    "<memory>",
                    "material.preset",
                    format!(
                        "unknown preset `{}`; known: {}",
                        crate::error::echo(name),
                        material::PRESETS.join(", ")
                    ),
                )
            })?,
            MaterialChoice::Curve {
                resolved,
                data,
                plateau_scale,
                ..
            } => Material::from_curve(resolved.display().to_string(), data, *plateau_scale),
        })
    }

    /// The plateau scale of a superelastic material.
    pub fn plateau_scale(&self) -> Option<f64> {
        match self {
            MaterialChoice::Linear { .. } => None,
            MaterialChoice::Preset { plateau_scale, .. }
            | MaterialChoice::Curve { plateau_scale, .. } => Some(*plateau_scale),
        }
    }

    /// Set the plateau scale (superelastic only); false for a linear material.
    pub fn set_plateau_scale(&mut self, value: f64) -> bool {
        match self {
            MaterialChoice::Linear { .. } => false,
            MaterialChoice::Preset { plateau_scale, .. }
            | MaterialChoice::Curve { plateau_scale, .. } => {
                *plateau_scale = value;
                true
            }
        }
    }

    /// True for a built-in parametric superelastic law (the one temperature moves).
    pub fn is_preset(&self) -> bool {
        matches!(self, MaterialChoice::Preset { .. })
    }
}

/// The compression side of the fiber law.
#[derive(Debug, Clone, PartialEq)]
pub enum Compression {
    /// `σ_c(e) = r_c σ_t(e / r_c)` (`compression_ratio`, default 1: symmetric).
    Ratio(f64),
    /// A measured compression curve (`compression_curve_csv`), times `plateau_scale`.
    Curve {
        /// The path as written in the config.
        path: String,
        /// The file it resolves to.
        resolved: PathBuf,
        /// The curve (strain and stress as magnitudes).
        data: CurveData,
    },
}

impl Default for Compression {
    fn default() -> Self {
        Compression::Ratio(1.0)
    }
}

impl Compression {
    /// The ratio r_c (None for a measured curve).
    pub fn ratio(&self) -> Option<f64> {
        match self {
            Compression::Ratio(r) => Some(*r),
            Compression::Curve { .. } => None,
        }
    }

    /// True when compression is the tension law itself (`r_c = 1`).
    pub fn is_symmetric(&self) -> bool {
        self.ratio() == Some(1.0)
    }
}

/// The temperature of use and the reference the law belongs to (docs/model.md §10 B2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Thermal {
    /// `temperature_c` as given.
    pub temperature_c: Option<f64>,
    /// `reference_temperature_c` as given.
    pub reference_temperature_c: Option<f64>,
    /// `stress_rate_mpa_per_k` as given.
    pub stress_rate_mpa_per_k: Option<f64>,
}

impl Thermal {
    /// Reference temperature without `reference_temperature_c` \[°C\].
    pub const DEFAULT_REFERENCE_C: f64 = 20.0;
    /// Plateau rise without `stress_rate_mpa_per_k` \[MPa/K\] (NiTi: 6–8).
    pub const DEFAULT_RATE_MPA_PER_K: f64 = 6.5;
    /// Range of `temperature_c` and `reference_temperature_c` \[°C\].
    pub const RANGE_C: (f64, f64) = (-100.0, 200.0);
    /// Range of `stress_rate_mpa_per_k` \[MPa/K\].
    pub const RATE_RANGE: (f64, f64) = (0.0, 20.0);

    /// Reference temperature \[°C\].
    pub fn reference_c(&self) -> f64 {
        self.reference_temperature_c
            .unwrap_or(Self::DEFAULT_REFERENCE_C)
    }

    /// Temperature of use \[°C\].
    pub fn temperature_c(&self) -> f64 {
        self.temperature_c.unwrap_or(self.reference_c())
    }

    /// Plateau rise per kelvin \[MPa/K\].
    pub fn rate_mpa_per_k(&self) -> f64 {
        self.stress_rate_mpa_per_k
            .unwrap_or(Self::DEFAULT_RATE_MPA_PER_K)
    }

    /// `Δ = rate · (T − T_ref)` \[MPa\].
    pub fn delta_mpa(&self) -> f64 {
        let dt = self.temperature_c() - self.reference_c();
        if dt == 0.0 {
            0.0
        } else {
            self.rate_mpa_per_k() * dt
        }
    }
}

/// `[material]` validated: the law, its compression side and its temperature.
pub(super) struct MaterialSetting {
    pub choice: MaterialChoice,
    pub compression: Compression,
    pub thermal: Thermal,
}

fn read_curve(
    source: &str,
    field: &str,
    base_dir: &Path,
    path: &str,
) -> Result<(PathBuf, CurveData)> {
    let resolved = base_dir.join(path);
    let data = material::read_curve_csv(&resolved).map_err(|e| match e {
        ModelError::Io { path, cause } => ModelError::config(
            source,
            field,
            format!("cannot read {}: {cause}", sidenotch_files::shown(&path)),
        ),
        ModelError::File(sidenotch_files::FileError::Read { path, cause }) => ModelError::config(
            source,
            field,
            format!("cannot read {}: {cause}", sidenotch_files::shown(&path)),
        ),
        ModelError::File(f) => ModelError::config(source, field, f.to_string()),
        other => other,
    })?;
    Ok((resolved, data))
}

/// Read `[material]` (absent: the preset `niti-annealed`): which keys go together and
/// the curves it names; the values are checked with the rest of the instrument.
pub(super) fn validate(
    m: Option<&MaterialFile>,
    source: &str,
    base_dir: &Path,
) -> Result<MaterialSetting> {
    let bad = |field: &str, message: &str| ModelError::config(source, field, message);
    let Some(m) = m else {
        return Ok(MaterialSetting {
            choice: MaterialChoice::niti_annealed(),
            compression: Compression::default(),
            thermal: Thermal::default(),
        });
    };
    let choice = match m.kind {
        MaterialKindFile::Linear => {
            if m.preset.is_some() || m.curve_csv.is_some() || m.plateau_scale.is_some() {
                return Err(bad(
                    "material",
                    "kind = \"linear\" takes only youngs_modulus_mpa (preset, curve_csv and plateau_scale are superelastic)",
                ));
            }
            let e = m.youngs_modulus_mpa.ok_or_else(|| {
                bad(
                    "material.youngs_modulus_mpa",
                    "required for kind = \"linear\"",
                )
            })?;
            MaterialChoice::Linear {
                youngs_modulus_mpa: e,
            }
        }
        MaterialKindFile::Superelastic => {
            if m.youngs_modulus_mpa.is_some() {
                return Err(bad(
                    "material.youngs_modulus_mpa",
                    "only for kind = \"linear\"; a superelastic material takes preset or curve_csv",
                ));
            }
            let scale = m.plateau_scale.unwrap_or(1.0);
            match (&m.preset, &m.curve_csv) {
                (Some(_), Some(_)) => {
                    return Err(bad("material", "give either preset or curve_csv, not both"));
                }
                (None, None) => MaterialChoice::Preset {
                    name: material::PRESET_NITI_ANNEALED.to_string(),
                    plateau_scale: scale,
                },
                (Some(p), None) => MaterialChoice::Preset {
                    name: p.clone(),
                    plateau_scale: scale,
                },
                (None, Some(c)) => {
                    let (resolved, data) = read_curve(source, "material.curve_csv", base_dir, c)?;
                    MaterialChoice::Curve {
                        path: c.clone(),
                        resolved,
                        data,
                        plateau_scale: scale,
                    }
                }
            }
        }
    };
    let compression = match (m.compression_ratio, &m.compression_curve_csv) {
        (Some(_), Some(_)) => {
            return Err(bad(
                "material",
                "give either compression_ratio or compression_curve_csv, not both",
            ));
        }
        (None, None) => Compression::default(),
        (Some(r), None) => Compression::Ratio(r),
        (None, Some(c)) => {
            let (resolved, data) =
                read_curve(source, "material.compression_curve_csv", base_dir, c)?;
            Compression::Curve {
                path: c.clone(),
                resolved,
                data,
            }
        }
    };
    Ok(MaterialSetting {
        choice,
        compression,
        thermal: Thermal {
            temperature_c: m.temperature_c,
            reference_temperature_c: m.reference_temperature_c,
            stress_rate_mpa_per_k: m.stress_rate_mpa_per_k,
        },
    })
}

/// `[material]` as written back.
pub(super) fn to_file(
    choice: &MaterialChoice,
    compression: &Compression,
    thermal: &Thermal,
) -> MaterialFile {
    let scale = |s: f64| (s != 1.0).then_some(s);
    let mut f = MaterialFile {
        kind: MaterialKindFile::Superelastic,
        preset: None,
        curve_csv: None,
        plateau_scale: None,
        youngs_modulus_mpa: None,
        compression_ratio: None,
        compression_curve_csv: None,
        temperature_c: thermal.temperature_c,
        reference_temperature_c: thermal.reference_temperature_c,
        stress_rate_mpa_per_k: thermal.stress_rate_mpa_per_k,
    };
    match choice {
        MaterialChoice::Linear { youngs_modulus_mpa } => {
            f.kind = MaterialKindFile::Linear;
            f.youngs_modulus_mpa = Some(*youngs_modulus_mpa);
        }
        MaterialChoice::Preset {
            name,
            plateau_scale,
        } => {
            f.preset = Some(name.clone());
            f.plateau_scale = scale(*plateau_scale);
        }
        MaterialChoice::Curve {
            path,
            plateau_scale,
            ..
        } => {
            f.curve_csv = Some(path.clone());
            f.plateau_scale = scale(*plateau_scale);
        }
    }
    match compression {
        Compression::Ratio(r) => f.compression_ratio = (*r != 1.0).then_some(*r),
        Compression::Curve { path, .. } => f.compression_curve_csv = Some(path.clone()),
    }
    f
}
