//! The effects library: physical effects beyond the paper's base model, each one file,
//! behind one small extension point (the [`Effect`] trait).
//!
//! An effect edits the [`ModelSpec`] before the model is built — the section geometry
//! (notch depths), the beam law (stress-free curvature, stiffness in parallel), the wire
//! (friction, line of action), the material's unloading, or the external loads (a
//! [`crate::external::ExternalLoad`] whose moments add to the wire's) — and exposes named
//! parameters that `fit` and `diagnose` can vary. To add one: write `effects/<name>.rs`
//! with a type implementing [`Effect`] and a `pub(crate) const ENTRY: EffectEntry`, then
//! add `<name>` to the `registry!` line below (see `docs/adding-an-effect.md`).

use std::borrow::Cow;

use crate::error::{ModelError, Result};
use crate::model::ModelSpec;

/// A fittable parameter of an effect.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// Key in the effect's TOML table, e.g. `mu`, `dg_mm`; one entry of a list parameter
    /// is `name[j]` (1-based), e.g. `theta0_deg[2]`.
    pub name: Cow<'static, str>,
    /// Current value (unit in the name).
    pub value: f64,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// Range searched when the parameter is fitted, `(low, high)`.
    pub fit_range: (f64, f64),
    /// Range of physically typical values, `(low, high)` (sources in docs/effects.md):
    /// a fit outside it is reported as standing in for something else. The parameter's
    /// value 0 must mean "the effect does nothing" (an effect fitted at 0 is not credited).
    pub typical: (f64, f64),
    /// What it is, with its unit.
    pub doc: &'static str,
}

/// A physical effect: named, parameterised, applied to the spec of a model.
pub trait Effect: Send + Sync + std::fmt::Debug {
    /// Its key in `[effects]`.
    fn name(&self) -> &'static str;
    /// Parameters with their current values.
    fn params(&self) -> Vec<Param>;
    /// Set one parameter (the value is checked against the parameter's range by the caller).
    fn set_param(&mut self, name: &str, value: f64) -> bool;
    /// Edit the spec of the model being built.
    fn apply(&self, spec: &mut ModelSpec) -> Result<()>;
    /// A boxed copy.
    fn box_clone(&self) -> Box<dyn Effect>;
    /// Read the effect's TOML table (`field` = `effects.<name>` for messages). The default
    /// reads every scalar parameter: each given, as a number. The ranges are checked with
    /// the rest of the instrument, by [`crate::InstrumentBuilder::build`].
    fn read_table(&mut self, file: &str, field: &str, table: &toml::Table) -> Result<()> {
        read_scalars(self, file, field, table)
    }
    /// The effect's TOML table (the default: every scalar parameter).
    fn to_table(&self) -> toml::Table {
        self.params()
            .into_iter()
            .map(|p| (p.name.into_owned(), toml::Value::Float(p.value)))
            .collect()
    }
}

impl Clone for Box<dyn Effect> {
    fn clone(&self) -> Self {
        self.box_clone()
    }
}

/// Makes an effect with its default parameters for an instrument of n notches.
pub type Make = dyn Fn(usize) -> Box<dyn Effect> + Send + Sync;

/// How an effect is found by name.
#[derive(Clone, Copy)]
pub struct EffectEntry {
    /// Key in `[effects]`.
    pub name: &'static str,
    /// One line for listings.
    pub summary: &'static str,
    /// The residual pattern this effect explains when it is missing from a model
    /// (what `diagnose` tells the user to look for).
    pub signature: &'static str,
    /// The effect with its default (starting) parameters, for an instrument of n notches.
    pub make: &'static Make,
    /// What the bench must have had for the effect to be physically possible.
    pub needs: Needs,
}

impl std::fmt::Debug for EffectEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EffectEntry")
            .field("name", &self.name)
            .field("summary", &self.summary)
            .field("needs", &self.needs)
            .finish_non_exhaustive()
    }
}

/// What an effect needs of the bench (`[bench]` of the config) to be physically possible:
/// `diagnose` does not credit an effect whose need the bench does not declare.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    /// Possible on any bench.
    Nothing,
    /// A device inside the lumen (`[bench] insert = true`).
    Insert,
    /// Something touching or loading the tip (`[bench] tip_contact = true`).
    TipContact,
}

impl Needs {
    /// True when `bench` declares what the effect needs.
    pub fn met_by(&self, bench: &crate::config::Bench) -> bool {
        match self {
            Needs::Nothing => true,
            Needs::Insert => bench.insert,
            Needs::TipContact => bench.tip_contact,
        }
    }

    /// The declaration that allows it, e.g. `[bench] insert = true`.
    pub fn declaration(&self) -> &'static str {
        match self {
            Needs::Nothing => "",
            Needs::Insert => "[bench] insert = true",
            Needs::TipContact => "[bench] tip_contact = true",
        }
    }

    /// What the bench lacks, in words.
    pub fn missing(&self) -> &'static str {
        match self {
            Needs::Nothing => "",
            Needs::Insert => "the config declares no insert in the lumen",
            Needs::TipContact => "the config declares no contact at the tip",
        }
    }
}

/// Implements the parameter plumbing of an effect with named `f64` fields.
macro_rules! effect_params {
    ($ty:ty { $($field:ident : [$min:expr, $max:expr], fit [$lo:expr, $hi:expr], typical [$tlo:expr, $thi:expr], $doc:expr);* $(;)? }) => {
        fn params(&self) -> Vec<$crate::effects::Param> {
            vec![$($crate::effects::Param {
                name: std::borrow::Cow::Borrowed(stringify!($field)),
                value: self.$field,
                min: $min,
                max: $max,
                fit_range: ($lo, $hi),
                typical: ($tlo, $thi),
                doc: $doc,
            }),*]
        }
        #[allow(unused_variables)]
        fn set_param(&mut self, name: &str, value: f64) -> bool {
            match name {
                $(stringify!($field) => { self.$field = value; true })*
                _ => false,
            }
        }
        fn box_clone(&self) -> Box<dyn $crate::effects::Effect> {
            Box::new(self.clone())
        }
    };
}

macro_rules! registry {
    ($($module:ident),* $(,)?) => {
        $(pub mod $module;)*
        /// Every effect of the library, in listing order.
        pub static REGISTRY: &[EffectEntry] = &[$($module::ENTRY),*];
    };
}

pub use depth_offset::DepthOffset;
pub use friction::Friction;
pub use hysteresis::Hysteresis;
pub use initial_set::InitialSet;
pub use insert_stiffness::InsertStiffness;
pub use notch_set::NotchSet;
pub use tip_load::TipLoad;
pub use tip_wrench::TipWrench;
pub use wire_offset::WireOffset;

// One word per effect: the module name (= its key in `[effects]`).
registry!(
    friction,
    hysteresis,
    depth_offset,
    initial_set,
    insert_stiffness,
    wire_offset,
    tip_load,
    notch_set,
    tip_wrench,
);

/// Effects registered while the program runs ([`register`]), after the library's.
static REGISTERED: std::sync::RwLock<Vec<&'static EffectEntry>> =
    std::sync::RwLock::new(Vec::new());

/// Most effects [`register`] takes in one process (each registration is kept for the
/// life of the process).
pub const MAX_REGISTERED: usize = 256;

/// Register an effect defined outside the library (e.g. in Python): from then on configs
/// may name it in `[effects]`, and `fit`, `diagnose` and `calibrate` treat it as one of
/// the library's. A name of the library is refused; registering a name again replaces the
/// earlier registration (an edited definition). Entries are kept for the life of the
/// process, at most [`MAX_REGISTERED`].
pub fn register(entry: EffectEntry) -> Result<()> {
    let bad = entry.name.is_empty()
        || !entry
            .name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        || entry.name.starts_with(|c: char| c.is_ascii_digit());
    if bad {
        return Err(ModelError::request(
            "effect name",
            format!(
                "`{}`: lower-case letters, digits and `_`, starting with a letter",
                crate::error::echo(entry.name)
            ),
        ));
    }
    if REGISTRY.iter().any(|e| e.name == entry.name) {
        return Err(ModelError::request(
            "effect name",
            format!("`{}` is an effect of the library", entry.name),
        ));
    }
    let mut list = REGISTERED.write().unwrap_or_else(|e| e.into_inner());
    let replaces = list.iter().position(|e| e.name == entry.name);
    if replaces.is_none() && list.len() >= MAX_REGISTERED {
        return Err(ModelError::request(
            "effect name",
            format!("at most {MAX_REGISTERED} effects can be registered"),
        ));
    }
    let entry: &'static EffectEntry = Box::leak(Box::new(entry));
    match replaces {
        Some(k) => list[k] = entry,
        None => list.push(entry),
    }
    Ok(())
}

/// Every effect: the library's, in listing order, then the registered ones.
pub fn entries() -> Vec<&'static EffectEntry> {
    let list = REGISTERED.read().unwrap_or_else(|e| e.into_inner());
    REGISTRY.iter().chain(list.iter().copied()).collect()
}

/// The entry of `name`.
pub fn lookup(name: &str) -> Option<&'static EffectEntry> {
    REGISTRY.iter().find(|e| e.name == name).or_else(|| {
        let list = REGISTERED.read().unwrap_or_else(|e| e.into_inner());
        list.iter().copied().find(|e| e.name == name)
    })
}

/// Names of every effect (the library's, then the registered ones).
pub fn names() -> Vec<&'static str> {
    entries().into_iter().map(|e| e.name).collect()
}

/// Build an effect of an instrument of `n` notches from its TOML table.
pub fn from_toml(file: &str, name: &str, value: &toml::Value, n: usize) -> Result<Box<dyn Effect>> {
    let field = format!("effects.{name}");
    let entry = lookup(name).ok_or_else(|| {
        // The closest library name, when it is close (a typo such as `frictoin`).
        let hint = names()
            .into_iter()
            .map(|known| (strsim::jaro_winkler(name, known), known))
            .filter(|(score, _)| *score > 0.8)
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, known)| format!("; did you mean `{known}`?"))
            .unwrap_or_default();
        ModelError::config(
            file,
            &field,
            format!(
                "unknown effect; the library has {}{hint}",
                names().join(", ")
            ),
        )
    })?;
    let table = value.as_table().ok_or_else(|| {
        ModelError::config(
            file,
            &field,
            "must be a table, e.g. `{ mu = 0.3 }` (or `{}`)",
        )
    })?;
    let mut effect = (entry.make)(n);
    effect.read_table(file, &field, table)?;
    Ok(effect)
}

/// A TOML number as f64 (integers accepted), naming the key otherwise.
pub fn number(file: &str, key: &str, v: &toml::Value) -> Result<f64> {
    match v {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        other => Err(ModelError::config(
            file,
            key,
            format!("must be a number, got {}", other.type_str()),
        )),
    }
}

/// The default [`Effect::read_table`]: every scalar parameter given, as a number.
pub fn read_scalars<E: Effect + ?Sized>(
    effect: &mut E,
    file: &str,
    field: &str,
    table: &toml::Table,
) -> Result<()> {
    let params = effect.params();
    for (key, v) in table {
        if !params.iter().any(|p| p.name == key.as_str()) {
            let known: Vec<_> = params.iter().map(|p| p.name.as_ref()).collect();
            // The closest parameter name, when it is close (a typo such as `m_u`).
            let hint = known
                .iter()
                .map(|k| (strsim::jaro_winkler(key, k), *k))
                .filter(|(score, _)| *score > 0.8)
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, k)| format!("; did you mean `{k}`?"))
                .unwrap_or_default();
            return Err(ModelError::config(
                file,
                format!("{field}.{key}"),
                if known.is_empty() {
                    "unknown parameter; this effect has none".to_string()
                } else {
                    format!("unknown parameter; expected {}{hint}", known.join(", "))
                },
            ));
        }
        let x = number(file, &format!("{field}.{key}"), v)?;
        effect.set_param(key, x);
    }
    for p in &params {
        if !table.contains_key(p.name.as_ref()) {
            return Err(ModelError::config(
                file,
                format!("{field}.{}", p.name),
                format!("missing ({})", p.doc),
            ));
        }
    }
    Ok(())
}

/// Check a value against a parameter's range.
pub fn check_param(file: &str, effect: &str, p: &Param, x: f64) -> Result<()> {
    if !x.is_finite() || x < p.min || x > p.max {
        return Err(ModelError::config(
            file,
            format!("effects.{effect}.{}", p.name),
            format!(
                "{x} is outside the allowed range [{}, {}] ({})",
                p.min, p.max, p.doc
            ),
        ));
    }
    Ok(())
}

/// The effect's parameters as a TOML table.
pub fn to_toml(effect: &dyn Effect) -> toml::Table {
    effect.to_table()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An effect defined outside the library: one notch cut deeper.
    #[derive(Debug, Clone)]
    struct Deeper {
        dg_mm: f64,
    }

    impl Effect for Deeper {
        fn name(&self) -> &'static str {
            "test_deeper"
        }
        effect_params!(Deeper {
            dg_mm: [-0.5, 0.5], fit [-0.1, 0.1], typical [-0.1, 0.1], "extra depth of notch 1, mm"
        });
        fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
            spec.notches[0].depth_mm += self.dg_mm;
            Ok(())
        }
    }

    fn entry(name: &'static str) -> EffectEntry {
        EffectEntry {
            name,
            summary: "notch 1 deeper",
            signature: "notch 1 bends more",
            make: &|_| Box::new(Deeper { dg_mm: 0.0 }),
            needs: Needs::Nothing,
        }
    }

    #[test]
    fn a_registered_effect_is_read_from_configs_and_listed() {
        register(entry("test_deeper")).unwrap();
        assert!(names().contains(&"test_deeper"));
        assert_eq!(entries().last().map(|e| e.name), Some("test_deeper"));
        // Registering again replaces it, without a second entry.
        register(entry("test_deeper")).unwrap();
        assert_eq!(names().iter().filter(|n| **n == "test_deeper").count(), 1);
        let text = format!(
            "{}\n[effects.test_deeper]\ndg_mm = 0.05\n",
            crate::samples::SAMPLE_1
        );
        let inst =
            crate::Instrument::from_toml_str(&text, "t.toml", std::path::Path::new("."), "t")
                .unwrap();
        let base = crate::samples::instrument("sample-1").unwrap();
        let d = inst.model().notches[0].spec.depth_mm - base.model().notches[0].spec.depth_mm;
        assert!((d - 0.05).abs() < 1e-12, "{d}");
        assert_eq!(
            inst.model().notches[1].spec.depth_mm,
            base.model().notches[1].spec.depth_mm
        );
        // Its parameter is a parameter like a library effect's.
        let p = crate::ParamRef::parse_list(&base, "test_deeper.dg_mm").unwrap();
        assert_eq!(p.len(), 1);
    }

    #[test]
    fn registration_refuses_library_names_and_bad_names() {
        for (name, cause) in [
            ("friction", "is an effect of the library"),
            ("Bad", "lower-case"),
            ("9lives", "starting with a letter"),
            ("", "lower-case"),
        ] {
            let e = register(entry(name)).unwrap_err().to_string();
            assert!(e.contains(cause), "{name}: {e}");
        }
    }

    #[test]
    fn every_registered_effect_round_trips_its_parameters() {
        for entry in REGISTRY {
            for n in [1, 4] {
                let e = (entry.make)(n);
                assert_eq!(e.name(), entry.name);
                let table = toml::Value::Table(to_toml(e.as_ref()));
                let back = from_toml("t.toml", entry.name, &table, n).unwrap();
                assert_eq!(back.params(), e.params());
            }
        }
    }

    /// Why sample 1 cut to `n` notches, read from `c.toml`, with `effect` added is no
    /// instrument (the ranges are checked when the instrument is built).
    pub(crate) fn refusal_with(effect: Box<dyn Effect>, n: usize) -> String {
        let mut parts = crate::samples::instrument("sample-1").unwrap().to_builder();
        parts.source = "c.toml".into();
        parts.notches.truncate(n);
        parts.effects.retain(|e| e.name() != effect.name());
        parts.effects.push(effect);
        parts.build().unwrap_err().to_string()
    }

    #[test]
    fn errors_name_the_field() {
        let v: toml::Value =
            toml::from_str::<toml::Table>("x = { mu = -0.1 }").unwrap()["x"].clone();
        let e = refusal_with(from_toml("c.toml", "friction", &v, 2).unwrap(), 2);
        assert!(
            e.starts_with("c.toml: effects.friction.mu: -0.1 is outside"),
            "{e}"
        );
        let v: toml::Value =
            toml::from_str::<toml::Table>("x = { muu = 0.1 }").unwrap()["x"].clone();
        let e = from_toml("c.toml", "friction", &v, 2)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("effects.friction.muu: unknown parameter; expected mu"),
            "{e}"
        );
        let e = from_toml("c.toml", "magic", &v, 2).unwrap_err().to_string();
        assert!(e.contains("effects.magic: unknown effect"), "{e}");
        let v: toml::Value = toml::from_str::<toml::Table>("x = {}").unwrap()["x"].clone();
        let e = from_toml("c.toml", "friction", &v, 2)
            .unwrap_err()
            .to_string();
        assert!(e.contains("effects.friction.mu: missing"), "{e}");
    }
}
