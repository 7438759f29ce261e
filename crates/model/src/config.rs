//! The instrument config (TOML, interfaces.md §1): a serde mirror with unknown keys
//! refused, validated into an [`Instrument`], which builds the [`Model`] and writes itself
//! back as a config that every command reads.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::effects::{self, Effect};
use crate::error::{ModelError, Result, short};
use crate::friction::BetaMode;
use crate::material::{self, CurveData, Material};
use crate::model::{
    ContactMoment, Model, ModelOptions, ModelSpec, NotchSpec, SolverKind, WireSpec,
};
use crate::section::{SectionInertia, SegmentSeries};

/// The TOML file as written by users (field docs give unit and range).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ConfigFile {
    /// Instrument name (optional; defaults to the file stem).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The tube.
    pub tube: TubeFile,
    /// Notches, j = 1 (distal) first.
    pub notches: Vec<NotchFile>,
    /// Material (default: superelastic preset `niti-annealed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialFile>,
    /// Options of the model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelFile>,
    /// Effects: a table present = effect on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effects: Option<toml::Table>,
}

/// `[tube]`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TubeFile {
    /// Outer diameter \[mm\], > 0.
    pub outer_diameter_mm: f64,
    /// Inner diameter \[mm\], 0 < ID < OD.
    pub inner_diameter_mm: f64,
}

/// One `[[notches]]` table.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NotchFile {
    /// Depth g_j from the wire-side outer wall \[mm\], wall < g < OD.
    pub depth_mm: f64,
    /// Beam length (notch opening) L_j \[mm\], > 0.
    pub beam_length_mm: f64,
    /// Tooth height h_j, distal of beam j \[mm\], > 0.
    pub tooth_height_mm: f64,
}

/// `[material]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// `superelastic` or `linear`.
    pub kind: MaterialKindFile,
    /// Superelastic preset name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Measured curve, path relative to the config file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve_csv: Option<String>,
    /// Multiplies every stress of the curve (default 1), > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plateau_scale: Option<f64>,
    /// Young's modulus of a linear material \[MPa\], > 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_mpa: Option<f64>,
}

/// Material kinds of the config.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MaterialKindFile {
    /// Superelastic (preset or curve).
    Superelastic,
    /// Linear elastic.
    Linear,
}

/// `[model]`: the options of the paper's model and of the solver.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// `centroidal` (default) or `paper-eq15`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub section_inertia: Option<SectionInertiaFile>,
    /// `statics` (default) or `algorithm1`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_moment: Option<ContactMomentFile>,
    /// `signed` (default) or `unsigned`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta: Option<BetaFile>,
    /// `path` (default) or `sequential`; `algorithm1` implies `sequential`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverFile>,
    /// Small-angle branch of Eq. (12): `exact` (default) or `paper-fit`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eq12_series: Option<SeriesFile>,
}

macro_rules! option_enum {
    ($name:ident => $target:ty { $($variant:ident = $text:literal => $value:expr),* $(,)? }) => {
        #[doc = concat!("Config spelling of [`", stringify!($target), "`].")]
        #[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
        pub enum $name {
            $(#[doc = $text] #[serde(rename = $text)] $variant),*
        }
        impl From<$name> for $target {
            fn from(v: $name) -> $target {
                match v { $($name::$variant => $value),* }
            }
        }
        impl From<$target> for $name {
            fn from(v: $target) -> $name {
                $(if v == $value { return $name::$variant; })*
                unreachable!("every variant is listed")
            }
        }
    };
}

option_enum!(SectionInertiaFile => SectionInertia {
    Centroidal = "centroidal" => SectionInertia::Centroidal,
    PaperEq15 = "paper-eq15" => SectionInertia::PaperEq15,
});
option_enum!(ContactMomentFile => ContactMoment {
    Statics = "statics" => ContactMoment::Statics,
    Algorithm1 = "algorithm1" => ContactMoment::Algorithm1,
});
option_enum!(BetaFile => BetaMode {
    Signed = "signed" => BetaMode::Signed,
    Unsigned = "unsigned" => BetaMode::Unsigned,
});
option_enum!(SolverFile => SolverKind {
    Path = "path" => SolverKind::Path,
    Sequential = "sequential" => SolverKind::Sequential,
});
option_enum!(SeriesFile => SegmentSeries {
    Exact = "exact" => SegmentSeries::Exact,
    PaperFit = "paper-fit" => SegmentSeries::PaperFit,
});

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
    /// The material law.
    pub fn material(&self) -> Material {
        match self {
            MaterialChoice::Linear { youngs_modulus_mpa } => Material::linear(*youngs_modulus_mpa),
            MaterialChoice::Preset {
                name,
                plateau_scale,
            } => Material::preset(name, *plateau_scale).expect("validated preset name"),
            MaterialChoice::Curve {
                resolved,
                data,
                plateau_scale,
                ..
            } => Material::from_curve(resolved.display().to_string(), data, *plateau_scale),
        }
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
}

/// Largest config file read \[bytes\] (checked before reading; a config of the largest
/// supported notch count is a few tens of kB).
pub const MAX_CONFIG_BYTES: u64 = 4 << 20;

/// A validated instrument config.
#[derive(Debug, Clone)]
pub struct Instrument {
    /// Name.
    pub name: String,
    /// Where it was read from (for messages), `<memory>` otherwise.
    pub source: String,
    /// Outer diameter \[mm\].
    pub outer_diameter_mm: f64,
    /// Inner diameter \[mm\].
    pub inner_diameter_mm: f64,
    /// Notches as given (before effects).
    pub notches: Vec<NotchFile>,
    /// Material.
    pub material: MaterialChoice,
    /// Options.
    pub options: ModelOptions,
    /// Effects in the order of the file.
    pub effects: Vec<Box<dyn Effect>>,
}

/// Line and column (1-based) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|l| l.chars().count())
        .unwrap_or(0)
        + 1;
    (line, col)
}

/// A serde path with 1-based indices, as notches are numbered (j = 1 is the tip).
fn field_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("[{}]", index + 1)),
            Segment::Map { key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Enum { variant } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(variant);
            }
            Segment::Unknown => out.push_str(".?"),
        }
    }
    if out.is_empty() { ".".to_string() } else { out }
}

fn toml_message(e: &toml::de::Error) -> String {
    e.message().trim().replace('\n', " ")
}

impl Instrument {
    /// Read and validate a config file.
    pub fn load(path: &Path) -> Result<Instrument> {
        let io = |cause| ModelError::Io {
            path: path.to_path_buf(),
            cause,
        };
        let size = std::fs::metadata(path).map_err(io)?.len();
        if size > MAX_CONFIG_BYTES {
            return Err(ModelError::Config {
                file: path.display().to_string(),
                field: ".".into(),
                message: format!(
                    "{size} bytes: a config may be at most {} MB",
                    MAX_CONFIG_BYTES >> 20
                ),
            });
        }
        let text = std::fs::read_to_string(path).map_err(io)?;
        let base = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("instrument");
        Instrument::from_toml_str(&text, &path.display().to_string(), base, stem)
    }

    /// Parse and validate config text; `source` names it in errors, `base_dir` resolves
    /// `curve_csv`, `default_name` is used without a `name` key.
    pub fn from_toml_str(
        text: &str,
        source: &str,
        base_dir: &Path,
        default_name: &str,
    ) -> Result<Instrument> {
        let de = toml::Deserializer::parse(text).map_err(|e| {
            let (l, c) = e.span().map(|s| line_col(text, s.start)).unwrap_or((0, 0));
            ModelError::config(source, format!("line {l}, column {c}"), toml_message(&e))
        })?;
        let file: ConfigFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = field_path(e.path());
            let inner = e.inner();
            let at = inner
                .span()
                .map(|s| {
                    let (l, c) = line_col(text, s.start);
                    format!(" (line {l}, column {c})")
                })
                .unwrap_or_default();
            let field = if path == "." {
                "config".to_string()
            } else {
                path
            };
            ModelError::config(source, field, format!("{}{at}", toml_message(inner)))
        })?;
        Instrument::from_file(file, source, base_dir, default_name)
    }

    /// Validate a deserialized config.
    pub fn from_file(
        file: ConfigFile,
        source: &str,
        base_dir: &Path,
        default_name: &str,
    ) -> Result<Instrument> {
        let bad = |field: &str, message: String| ModelError::config(source, field, message);
        let material = match &file.material {
            None => MaterialChoice::Preset {
                name: material::PRESET_NITI_ANNEALED.to_string(),
                plateau_scale: 1.0,
            },
            Some(m) => match m.kind {
                MaterialKindFile::Linear => {
                    if m.preset.is_some() || m.curve_csv.is_some() || m.plateau_scale.is_some() {
                        return Err(bad(
                            "material",
                            "kind = \"linear\" takes only youngs_modulus_mpa (preset, curve_csv and plateau_scale are superelastic)".into(),
                        ));
                    }
                    let e = m.youngs_modulus_mpa.ok_or_else(|| {
                        bad(
                            "material.youngs_modulus_mpa",
                            "required for kind = \"linear\"".into(),
                        )
                    })?;
                    if !(e.is_finite() && e > 0.0) {
                        return Err(bad(
                            "material.youngs_modulus_mpa",
                            format!("{e} must be a positive number of MPa"),
                        ));
                    }
                    MaterialChoice::Linear {
                        youngs_modulus_mpa: e,
                    }
                }
                MaterialKindFile::Superelastic => {
                    if m.youngs_modulus_mpa.is_some() {
                        return Err(bad(
                            "material.youngs_modulus_mpa",
                            "only for kind = \"linear\"; a superelastic material takes preset or curve_csv".into(),
                        ));
                    }
                    let scale = m.plateau_scale.unwrap_or(1.0);
                    if !(scale.is_finite() && scale > 0.0 && scale <= 10.0) {
                        return Err(bad(
                            "material.plateau_scale",
                            format!("{scale} must lie in (0, 10]"),
                        ));
                    }
                    match (&m.preset, &m.curve_csv) {
                        (Some(_), Some(_)) => {
                            return Err(bad(
                                "material",
                                "give either preset or curve_csv, not both".into(),
                            ));
                        }
                        (None, None) => MaterialChoice::Preset {
                            name: material::PRESET_NITI_ANNEALED.to_string(),
                            plateau_scale: scale,
                        },
                        (Some(p), None) => {
                            if !material::PRESETS.contains(&p.as_str()) {
                                return Err(bad(
                                    "material.preset",
                                    format!(
                                        "unknown preset `{p}`; known: {}",
                                        material::PRESETS.join(", ")
                                    ),
                                ));
                            }
                            MaterialChoice::Preset {
                                name: p.clone(),
                                plateau_scale: scale,
                            }
                        }
                        (None, Some(c)) => {
                            let resolved = base_dir.join(c);
                            let data =
                                material::read_curve_csv(&resolved).map_err(|e| match e {
                                    ModelError::Io { path, cause } => bad(
                                        "material.curve_csv",
                                        format!("cannot read {}: {cause}", path.display()),
                                    ),
                                    other => other,
                                })?;
                            MaterialChoice::Curve {
                                path: c.clone(),
                                resolved,
                                data,
                                plateau_scale: scale,
                            }
                        }
                    }
                }
            },
        };
        let mf = file.model.unwrap_or_default();
        let contact_moment: ContactMoment = mf.contact_moment.map(Into::into).unwrap_or_default();
        let solver = match (mf.solver.map(SolverKind::from), contact_moment) {
            (Some(SolverKind::Path), ContactMoment::Algorithm1) => {
                return Err(bad(
                    "model.solver",
                    "contact_moment = \"algorithm1\" is a rule of the sequential algorithm; use solver = \"sequential\" (or leave solver out)".into(),
                ));
            }
            (None, ContactMoment::Algorithm1) => SolverKind::Sequential,
            (Some(s), _) => s,
            (None, _) => SolverKind::Path,
        };
        let options = ModelOptions {
            section_inertia: mf.section_inertia.map(Into::into).unwrap_or_default(),
            contact_moment,
            beta: mf.beta.map(Into::into).unwrap_or_default(),
            solver,
            segment_series: mf.eq12_series.map(Into::into).unwrap_or_default(),
        };
        let mut effects_list: Vec<Box<dyn Effect>> = Vec::new();
        if let Some(table) = &file.effects {
            for (name, value) in table {
                effects_list.push(effects::from_toml(source, name, value)?);
            }
        }
        let inst = Instrument {
            name: file
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            source: source.to_string(),
            outer_diameter_mm: file.tube.outer_diameter_mm,
            inner_diameter_mm: file.tube.inner_diameter_mm,
            notches: file.notches.clone(),
            material,
            options,
            effects: effects_list,
        };
        // Build once: every geometric rule is checked by the model itself.
        inst.model()?;
        Ok(inst)
    }

    /// The spec of the model, with every effect applied in order.
    pub fn spec(&self) -> Result<ModelSpec> {
        let mut spec = ModelSpec {
            source: self.source.clone(),
            name: self.name.clone(),
            outer_radius_mm: 0.5 * self.outer_diameter_mm,
            inner_radius_mm: 0.5 * self.inner_diameter_mm,
            notches: self
                .notches
                .iter()
                .map(|n| NotchSpec {
                    depth_mm: n.depth_mm,
                    beam_length_mm: n.beam_length_mm,
                    tooth_height_mm: n.tooth_height_mm,
                    kappa0_per_mm: 0.0,
                    insert_ei_nmm2: 0.0,
                })
                .collect(),
            material: self.material.material(),
            wire: WireSpec::default(),
            hysteresis: false,
            tip_force_n: 0.0,
            options: self.options,
        };
        for e in &self.effects {
            e.apply(&mut spec)?;
        }
        // Geometry after effects, named after the effect that moved it.
        if self.effects.iter().any(|e| e.name() == "depth_offset") {
            let wall = spec.outer_radius_mm - spec.inner_radius_mm;
            for (j, n) in spec.notches.iter().enumerate() {
                if !(n.depth_mm > wall && n.depth_mm < 2.0 * spec.outer_radius_mm) {
                    return Err(ModelError::config(
                        &self.source,
                        "effects.depth_offset.dg_mm",
                        format!(
                            "moves notch {} to a depth of {} mm, outside ({}, {}) mm",
                            j + 1,
                            short(n.depth_mm),
                            short(wall),
                            short(2.0 * spec.outer_radius_mm)
                        ),
                    ));
                }
            }
        }
        Ok(spec)
    }

    /// The validated model.
    pub fn model(&self) -> Result<Model> {
        Model::new(self.spec()?)
    }

    /// The effect named `name`, if the config has it.
    pub fn effect(&self, name: &str) -> Option<&dyn Effect> {
        self.effects
            .iter()
            .find(|e| e.name() == name)
            .map(|b| b.as_ref())
    }

    /// The config file this instrument writes.
    pub fn to_file(&self) -> ConfigFile {
        let material = Some(match &self.material {
            MaterialChoice::Linear { youngs_modulus_mpa } => MaterialFile {
                kind: MaterialKindFile::Linear,
                preset: None,
                curve_csv: None,
                plateau_scale: None,
                youngs_modulus_mpa: Some(*youngs_modulus_mpa),
            },
            MaterialChoice::Preset {
                name,
                plateau_scale,
            } => MaterialFile {
                kind: MaterialKindFile::Superelastic,
                preset: Some(name.clone()),
                curve_csv: None,
                plateau_scale: (*plateau_scale != 1.0).then_some(*plateau_scale),
                youngs_modulus_mpa: None,
            },
            MaterialChoice::Curve {
                path,
                plateau_scale,
                ..
            } => MaterialFile {
                kind: MaterialKindFile::Superelastic,
                preset: None,
                curve_csv: Some(path.clone()),
                plateau_scale: (*plateau_scale != 1.0).then_some(*plateau_scale),
                youngs_modulus_mpa: None,
            },
        });
        let o = self.options;
        let defaults = ModelOptions::default();
        let model = ModelFile {
            section_inertia: (o.section_inertia != defaults.section_inertia)
                .then(|| o.section_inertia.into()),
            contact_moment: (o.contact_moment != defaults.contact_moment)
                .then(|| o.contact_moment.into()),
            beta: (o.beta != defaults.beta).then(|| o.beta.into()),
            solver: (o.solver != defaults.solver && o.contact_moment != ContactMoment::Algorithm1)
                .then(|| o.solver.into()),
            eq12_series: (o.segment_series != defaults.segment_series)
                .then(|| o.segment_series.into()),
        };
        let effects: toml::Table = self
            .effects
            .iter()
            .map(|e| {
                (
                    e.name().to_string(),
                    toml::Value::Table(effects::to_toml(e.as_ref())),
                )
            })
            .collect();
        ConfigFile {
            name: Some(self.name.clone()),
            tube: TubeFile {
                outer_diameter_mm: self.outer_diameter_mm,
                inner_diameter_mm: self.inner_diameter_mm,
            },
            notches: self.notches.clone(),
            material,
            model: (model != ModelFile::default()).then_some(model),
            effects: (!effects.is_empty()).then_some(effects),
        }
    }

    /// The config as TOML text (read back identically by [`Instrument::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(&self.to_file()).expect("a config always serializes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = r#"
name = "t"
[tube]
outer_diameter_mm = 2.3
inner_diameter_mm = 1.8
[[notches]]
depth_mm = 2.14
beam_length_mm = 1.14
tooth_height_mm = 2.19
[[notches]]
depth_mm = 2.14
beam_length_mm = 1.14
tooth_height_mm = 0.77
[material]
kind = "superelastic"
preset = "niti-annealed"
[effects]
friction = { mu = 0.31 }
hysteresis = {}
"#;

    fn parse(text: &str) -> Result<Instrument> {
        Instrument::from_toml_str(text, "c.toml", Path::new("."), "c")
    }

    fn err(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn reads_the_interface_example_and_round_trips() {
        let i = parse(SAMPLE).unwrap();
        assert_eq!(i.notches.len(), 2);
        assert_eq!(i.effects.len(), 2);
        let m = i.model().unwrap();
        assert_eq!(m.spec.wire.mu, 0.31);
        assert!(m.spec.hysteresis);
        let back = parse(&i.to_toml_string()).unwrap();
        assert_eq!(back.to_file(), i.to_file());
    }

    #[test]
    fn rejects_impossible_geometry_naming_the_field() {
        let e = err(&SAMPLE.replace("inner_diameter_mm = 1.8", "inner_diameter_mm = 2.4"));
        assert!(
            e.starts_with("c.toml: tube.inner_diameter_mm: 2.4 must be positive and below"),
            "{e}"
        );
        let e = err(&SAMPLE.replacen("depth_mm = 2.14", "depth_mm = 0.2", 1));
        assert!(
            e.starts_with("c.toml: notches[1].depth_mm: 0.2 must lie strictly between the wall"),
            "{e}"
        );
        let e = err(&SAMPLE.replacen("depth_mm = 2.14", "depth_mm = 2.3", 1));
        assert!(
            e.contains("notches[1].depth_mm") && e.contains("sever"),
            "{e}"
        );
        let e = err(&SAMPLE.replacen("beam_length_mm = 1.14", "beam_length_mm = -1", 1));
        assert!(
            e.contains("notches[1].beam_length_mm: -1 must be a positive"),
            "{e}"
        );
        let e = err(&SAMPLE.replacen("tooth_height_mm = 0.77", "tooth_height_mm = nan", 1));
        assert!(
            e.contains("notches[2].tooth_height_mm: NaN must be a positive"),
            "{e}"
        );
        let e = err(&SAMPLE.replace("mu = 0.31", "mu = -0.3"));
        assert!(e.contains("effects.friction.mu: -0.3 is outside"), "{e}");
        let e = err(&SAMPLE.replace("[effects]", "[effects]\ndepth_offset = { dg_mm = 0.2 }"));
        assert!(
            e.contains("effects.depth_offset.dg_mm: moves notch 1"),
            "{e}"
        );
    }

    #[test]
    fn rejects_unknown_keys_and_bad_types_naming_the_field() {
        let e = err(&SAMPLE.replacen("depth_mm = 2.14", "dept_mm = 2.14", 1));
        assert!(
            e.starts_with("c.toml: notches[1].dept_mm: unknown field `dept_mm`"),
            "{e}"
        );
        let e = err(&SAMPLE.replacen("depth_mm = 2.14", "depth_mm = \"deep\"", 1));
        assert!(
            e.starts_with("c.toml: notches[1].depth_mm: invalid type: string"),
            "{e}"
        );
        let e = err(&SAMPLE.replace("[tube]", "[tubes]"));
        assert!(e.contains("unknown field `tubes`"), "{e}");
        let e = err(&SAMPLE
            .replace("beta", "x")
            .replace("[material]", "[model]\nbeta = \"sideways\"\n[material]"));
        assert!(e.contains("model.beta") && e.contains("sideways"), "{e}");
        let e = err("[tube\nouter = 1");
        assert!(e.starts_with("c.toml: line 1, column"), "{e}");
        let e = err(&SAMPLE.replace("preset = \"niti-annealed\"", "preset = \"steel\""));
        assert!(e.contains("material.preset: unknown preset `steel`"), "{e}");
        assert!(!e.contains('\n'));
    }

    #[test]
    fn linear_material_and_hysteresis_conflict() {
        let text = SAMPLE.replace(
            "kind = \"superelastic\"\npreset = \"niti-annealed\"",
            "kind = \"linear\"\nyoungs_modulus_mpa = 40000",
        );
        let e = err(&text);
        assert!(
            e.contains("effects.hysteresis: needs a superelastic material"),
            "{e}"
        );
        let ok = parse(&text.replace("hysteresis = {}\n", "")).unwrap();
        assert!(matches!(ok.material, MaterialChoice::Linear { .. }));
    }

    #[test]
    fn algorithm1_selects_the_sequential_solver() {
        let text = SAMPLE.replace(
            "[material]",
            "[model]\ncontact_moment = \"algorithm1\"\n[material]",
        );
        assert_eq!(parse(&text).unwrap().options.solver, SolverKind::Sequential);
        let e = err(&text.replace("contact_moment", "solver = \"path\"\ncontact_moment"));
        assert!(e.contains("model.solver"), "{e}");
    }
}
