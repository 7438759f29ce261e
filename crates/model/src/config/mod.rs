//! The instrument config (TOML, docs/formats.md §1 and §5): a serde mirror with unknown keys
//! refused ([`mod@file`]), read into the parts of an [`Instrument`] (validated by
//! [`InstrumentBuilder::build`]), and an instrument written back as a config that every
//! command reads.

pub mod file;
pub mod keys;
mod material;

use std::path::Path;

pub use file::{
    Bench, ConfigFile, CutFile, MaterialFile, MaterialKindFile, ModelFile, NotchFile,
    SectionLawFile, TubeFile, WireFile,
};
pub use material::{Compression, MaterialChoice, Thermal};

use crate::effects::{self, Effect};
use crate::error::{ModelError, Result};
use crate::instrument::{Instrument, InstrumentBuilder, Tube};
use crate::model::{ContactMoment, ModelOptions, SolverKind};
use crate::section::Cut;

/// Largest config file read \[bytes\] (checked before reading; a config of the largest
/// supported notch count is a few tens of kB).
pub const MAX_CONFIG_BYTES: u64 = 4 << 20;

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
        let text = sidenotch_files::read_text(path, MAX_CONFIG_BYTES, "a config")?;
        let base = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("instrument");
        Instrument::from_toml_str(&text, &sidenotch_files::shown(path), base, stem)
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
        let mat = material::validate(file.material.as_ref(), source, base_dir)?;
        let mf = file.model.unwrap_or_default();
        let contact_moment: ContactMoment = mf.contact_moment.map(Into::into).unwrap_or_default();
        // `algorithm1` implies the sequential solver; with `solver = "path"` the
        // instrument's checks refuse it.
        let solver = match (mf.solver.map(SolverKind::from), contact_moment) {
            (None, ContactMoment::Algorithm1) => SolverKind::Sequential,
            (Some(s), _) => s,
            (None, _) => SolverKind::Path,
        };
        let options = ModelOptions {
            section_law: mf.section_law.map(Into::into).unwrap_or_default(),
            section_inertia: mf.section_inertia.map(Into::into).unwrap_or_default(),
            contact_moment,
            beta: mf.beta.map(Into::into).unwrap_or_default(),
            solver,
            segment_series: mf.eq12_series.map(Into::into).unwrap_or_default(),
        };
        let n = file.notches.len();
        let mut effects_list: Vec<Box<dyn Effect>> = Vec::new();
        if let Some(table) = &file.effects {
            for (name, value) in table {
                effects_list.push(effects::from_toml(source, name, value, n)?);
            }
        }
        InstrumentBuilder {
            name: file
                .name
                .clone()
                .unwrap_or_else(|| default_name.to_string()),
            source: source.to_string(),
            tube: Tube {
                outer_diameter_mm: file.tube.outer_diameter_mm,
                inner_diameter_mm: file.tube.inner_diameter_mm,
                cut: file.tube.cut.map(Into::into).unwrap_or_default(),
            },
            notches: file.notches.clone(),
            material: mat.choice,
            compression: mat.compression,
            thermal: mat.thermal,
            wire: file.wire,
            options,
            effects: effects_list,
            bench: file.bench.unwrap_or_default(),
        }
        .build()
    }

    /// The config file this instrument writes.
    pub fn to_file(&self) -> ConfigFile {
        let material = Some(material::to_file(
            self.material(),
            self.compression(),
            &self.thermal(),
        ));
        let o = self.options();
        let defaults = ModelOptions::default();
        let model = ModelFile {
            section_law: (o.section_law != defaults.section_law).then(|| o.section_law.into()),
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
            .effects()
            .iter()
            .map(|e| (e.name().to_string(), toml::Value::Table(e.to_table())))
            .collect();
        ConfigFile {
            name: Some(self.name().to_string()),
            tube: TubeFile {
                outer_diameter_mm: self.outer_diameter_mm(),
                inner_diameter_mm: self.inner_diameter_mm(),
                cut: (self.cut() != Cut::default()).then(|| self.cut().into()),
            },
            notches: self.notches().to_vec(),
            material,
            model: (model != ModelFile::default()).then_some(model),
            wire: self.wire(),
            effects: (!effects.is_empty()).then_some(effects),
            bench: (self.bench() != Bench::default()).then_some(self.bench()),
        }
    }

    /// The config as TOML text (read back identically by [`Instrument::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        self.to_file().to_toml_string()
    }
}

impl ConfigFile {
    /// The config as TOML text.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a config always serializes")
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
        assert_eq!(i.notches().len(), 2);
        assert_eq!(i.effects().len(), 2);
        let m = i.model();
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
        assert!(matches!(ok.material(), MaterialChoice::Linear { .. }));
    }

    #[test]
    fn algorithm1_selects_the_sequential_solver() {
        let text = SAMPLE.replace(
            "[material]",
            "[model]\ncontact_moment = \"algorithm1\"\n[material]",
        );
        assert_eq!(
            parse(&text).unwrap().options().solver,
            SolverKind::Sequential
        );
        let e = err(&text.replace("contact_moment", "solver = \"path\"\ncontact_moment"));
        assert!(e.contains("model.solver"), "{e}");
    }

    /// Every key of docs/model.md §10 round-trips through the written config.
    #[test]
    fn round_trips_the_keys_beyond_the_paper() {
        let text = SAMPLE
            .replace(
                "inner_diameter_mm = 1.8",
                "inner_diameter_mm = 1.8\ncut = \"on-axis\"",
            )
            .replace(
                "preset = \"niti-annealed\"",
                "preset = \"niti-annealed\"\ncompression_ratio = 1.3\ntemperature_c = 37\nreference_temperature_c = 21\nstress_rate_mpa_per_k = 7\n[model]\nsection_law = \"fiber\"\n[wire]\nlength_mm = 400\ndiameter_mm = 0.2",
            )
            .replace(
                "hysteresis = {}",
                "hysteresis = {}\nnotch_set = { theta0_deg = [1.5, 2.0] }\ntip_wrench = { fx_n = 0.1, fy_n = -0.2, m_nmm = 0.5 }",
            );
        let i = parse(&text).unwrap();
        assert_eq!(i.cut(), Cut::OnAxis);
        assert_eq!(i.options().section_law, crate::SectionLaw::Fiber);
        assert_eq!(i.compression(), &Compression::Ratio(1.3));
        assert_eq!(i.thermal().delta_mpa(), 7.0 * 16.0);
        let m = i.model();
        assert!(m.wire_compliance_mm_per_n() > 0.0);
        assert_eq!(m.spec.loads.0.len(), 1);
        let back = parse(&i.to_toml_string()).unwrap();
        assert_eq!(back.to_file(), i.to_file());
    }

    #[test]
    fn refuses_keys_beyond_the_paper_that_do_not_apply() {
        let fiber = SAMPLE.replace(
            "preset = \"niti-annealed\"",
            "preset = \"niti-annealed\"\n[model]\nsection_law = \"fiber\"",
        );
        for (text, needle) in [
            (
                SAMPLE.replace(
                    "preset = \"niti-annealed\"",
                    "preset = \"niti-annealed\"\ncompression_ratio = 1.4",
                ),
                "c.toml: material.compression_ratio: needs [model] section_law = \"fiber\"",
            ),
            (
                fiber.replace("[model]", "compression_ratio = 0\n[model]"),
                "c.toml: material.compression_ratio: 0 must lie in (0, 10]",
            ),
            (
                fiber.replace("[model]", "compression_ratio = -1\n[model]"),
                "c.toml: material.compression_ratio: -1 must lie in (0, 10]",
            ),
            (
                fiber.replace(
                    "section_law = \"fiber\"",
                    "section_law = \"fiber\"\nsection_inertia = \"paper-eq15\"",
                ),
                "c.toml: model.section_inertia:",
            ),
            (
                SAMPLE.replace(
                    "preset = \"niti-annealed\"",
                    "preset = \"niti-annealed\"\ntemperature_c = -30",
                ),
                "c.toml: material.temperature_c: -30 °C moves the plateaus",
            ),
            (
                SAMPLE.replace(
                    "inner_diameter_mm = 1.8",
                    "inner_diameter_mm = 1.8\ncut = \"laser\"",
                ),
                "c.toml: tube.cut: unknown variant `laser`",
            ),
            (
                SAMPLE.replace("[material]", "[wire]\nlength_mm = 300\n[material]"),
                "c.toml: wire.diameter_mm: missing",
            ),
            (
                SAMPLE.replace("[material]", "[wire]\ndiameter_mm = 0\n[material]"),
                "c.toml: wire.diameter_mm: 0 must lie in (0, 10] mm",
            ),
            (
                SAMPLE.replace(
                    "hysteresis = {}",
                    "hysteresis = {}\nnotch_set = { theta0_deg = [1, 2, 3] }",
                ),
                "c.toml: effects.notch_set.theta0_deg: 3 values for 2 notches",
            ),
        ] {
            let e = err(&text);
            assert!(e.starts_with(needle), "{e}");
            assert!(!e.contains('\n'));
        }
    }
}
