//! The instrument: a tube, its notches, a material, model options and effects, validated
//! once into an [`Instrument`] that owns the [`Model`] built from it.
//!
//! Build one in code with [`Instrument::builder`] (or [`Instrument::new`]), or read a
//! config with [`Instrument::load`] / [`Instrument::from_toml_str`]: both paths meet in
//! [`InstrumentBuilder::build`], the one place every rule is checked. An instrument is
//! never changed in place: [`Instrument::to_builder`] gives its parts back, to edit and
//! build again.
//!
//! ```
//! use sidenotch_model::{Solver, samples};
//! // Sample 1 with every beam 10 % longer: the parts, edited, built again.
//! let sample = samples::instrument("sample-1").expect("embedded");
//! let mut parts = sample.to_builder().name("sample-1-long");
//! for n in &mut parts.notches {
//!     n.beam_length_mm *= 1.1;
//! }
//! let long = parts.build()?;
//! let theta = |i: &sidenotch_model::Instrument| Solver::new(i.model()).loading(1.0);
//! assert!(theta(&long)?.theta_deg() > theta(&sample)?.theta_deg());
//! # Ok::<(), sidenotch_model::ModelError>(())
//! ```

mod builder;
mod checks;

use std::sync::Arc;

pub use builder::{InstrumentBuilder, Notch, Tube};

use crate::config::{Bench, Compression, MaterialChoice, Thermal, WireFile};
use crate::effects::Effect;
use crate::error::{ModelError, Result, short};
use crate::material::Material;
use crate::model::{Model, ModelOptions, ModelSpec, NotchSpec, PullWire, WireSpec};
use crate::section::Cut;

/// A validated instrument and the model built from it.
#[derive(Debug, Clone)]
pub struct Instrument {
    parts: InstrumentBuilder,
    model: Arc<Model>,
}

impl Instrument {
    /// The parts of an instrument with the default options, no effects, no `[wire]` and
    /// an empty `[bench]`; set the rest on the builder, then [`InstrumentBuilder::build`].
    pub fn builder(tube: Tube, notches: Vec<Notch>, material: MaterialChoice) -> InstrumentBuilder {
        InstrumentBuilder::new(tube, notches, material)
    }

    /// An instrument of default options from its tube, notches (j = 1, distal, first),
    /// material and effects (applied in order).
    pub fn new(
        tube: Tube,
        notches: Vec<Notch>,
        material: MaterialChoice,
        effects: Vec<Box<dyn Effect>>,
    ) -> Result<Instrument> {
        let mut b = InstrumentBuilder::new(tube, notches, material);
        b.effects = effects;
        b.build()
    }

    /// Its parts, to change and build again.
    pub fn to_builder(&self) -> InstrumentBuilder {
        self.parts.clone()
    }

    /// Name.
    pub fn name(&self) -> &str {
        &self.parts.name
    }

    /// Where it was read from, for messages (`<memory>` when built in code).
    pub fn source(&self) -> &str {
        &self.parts.source
    }

    /// The tube.
    pub fn tube(&self) -> Tube {
        self.parts.tube
    }

    /// Outer diameter \[mm\].
    pub fn outer_diameter_mm(&self) -> f64 {
        self.parts.tube.outer_diameter_mm
    }

    /// Inner diameter \[mm\].
    pub fn inner_diameter_mm(&self) -> f64 {
        self.parts.tube.inner_diameter_mm
    }

    /// How the notches are cut (`[tube] cut`).
    pub fn cut(&self) -> Cut {
        self.parts.tube.cut
    }

    /// The notches as given (before effects), j = 1 (distal) first.
    pub fn notches(&self) -> &[Notch] {
        &self.parts.notches
    }

    /// The material (the tension law at its reference temperature).
    pub fn material(&self) -> &MaterialChoice {
        &self.parts.material
    }

    /// The compression side of the fiber law.
    pub fn compression(&self) -> &Compression {
        &self.parts.compression
    }

    /// Temperature of use and reference.
    pub fn thermal(&self) -> Thermal {
        self.parts.thermal
    }

    /// The pull wire (`[wire]`) as given.
    pub fn wire(&self) -> Option<WireFile> {
        self.parts.wire
    }

    /// Model options (`[model]`).
    pub fn options(&self) -> ModelOptions {
        self.parts.options
    }

    /// The effects, in the order they are applied.
    pub fn effects(&self) -> &[Box<dyn Effect>] {
        &self.parts.effects
    }

    /// The bench the instrument was measured on (`[bench]`).
    pub fn bench(&self) -> Bench {
        self.parts.bench
    }

    /// The effect named `name`, if the instrument has it.
    pub fn effect(&self, name: &str) -> Option<&dyn Effect> {
        self.parts
            .effects
            .iter()
            .find(|e| e.name() == name)
            .map(|b| b.as_ref())
    }

    /// The static friction coefficient μ of the wire (0 without `friction`).
    pub fn mu(&self) -> f64 {
        self.model.spec.wire.mu
    }

    /// The model, built and checked when the instrument was.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The spec of the model, with every effect applied in order.
    pub fn spec(&self) -> &ModelSpec {
        &self.model.spec
    }
}

impl InstrumentBuilder {
    /// Check every rule and build the model: the one validation of an instrument, for
    /// configs and code alike. Errors name the config key of the value at fault
    /// (`tube.inner_diameter_mm`, `effects.friction.mu`, …) in [`InstrumentBuilder::source`].
    pub fn build(self) -> Result<Instrument> {
        checks::check(&self)?;
        let spec = spec(&self)?;
        let rest_keys = spec.rest_keys.clone();
        let model =
            Model::new(spec).map_err(|e| crate::config::keys::at_config_key(e, &rest_keys))?;
        Ok(Instrument {
            parts: self,
            model: Arc::new(model),
        })
    }
}

/// The tension law at the temperature of use (docs/model.md §10 B2).
fn tension_material(b: &InstrumentBuilder) -> Result<Material> {
    let delta = b.thermal.delta_mpa();
    if delta != 0.0
        && let MaterialChoice::Preset { plateau_scale, .. } = &b.material
    {
        let (strain, lower) = Material::niti_annealed_lower_start(*plateau_scale, delta);
        if !(lower > 0.0 && strain > 0.0) {
            return Err(ModelError::config(
                &b.source,
                "material.temperature_c",
                format!(
                    "{} °C moves the plateaus by {} MPa, which puts the start of the lower plateau at {} MPa ≤ 0: the alloy is not superelastic there (below its A_f)",
                    short(b.thermal.temperature_c()),
                    short(delta),
                    short(lower)
                ),
            ));
        }
    }
    b.material.material_at(delta)
}

/// The compression law of the fiber law (None: the tension law itself).
fn compression_material(b: &InstrumentBuilder, tension: &Material) -> Option<Material> {
    let scale = b.material.plateau_scale().unwrap_or(1.0);
    match &b.compression {
        Compression::Ratio(r) if *r == 1.0 => None,
        Compression::Ratio(r) => Some(tension.compression_scaled(*r)),
        Compression::Curve { resolved, data, .. } => Some(Material::from_curve(
            resolved.display().to_string(),
            data,
            scale,
        )),
    }
}

/// The spec of the model, with every effect applied in order.
fn spec(b: &InstrumentBuilder) -> Result<ModelSpec> {
    let material = tension_material(b)?;
    let compression = compression_material(b, &material);
    let mut spec = ModelSpec {
        source: b.source.clone(),
        name: b.name.clone(),
        outer_radius_mm: 0.5 * b.tube.outer_diameter_mm,
        inner_radius_mm: 0.5 * b.tube.inner_diameter_mm,
        cut: b.tube.cut,
        notches: b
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
        material,
        compression,
        wire: WireSpec::default(),
        pull_wire: b.wire.map(|w| PullWire::from_file(&w)).unwrap_or_default(),
        hysteresis: false,
        loads: crate::external::Loads::default(),
        options: b.options,
        rest_keys: Vec::new(),
    };
    for e in &b.effects {
        e.apply(&mut spec)?;
    }
    Ok(spec)
}

#[cfg(test)]
mod tests;
