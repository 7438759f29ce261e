//! The parts of an instrument before validation: plain data, set field by field or with
//! the chained setters, checked together by [`InstrumentBuilder::build`].

use crate::config::{Bench, Compression, MaterialChoice, Thermal, WireFile};
use crate::effects::Effect;
use crate::model::{ModelOptions, SectionLaw};
use crate::section::Cut;

pub use crate::config::file::NotchFile as Notch;

impl Notch {
    /// A notch of depth `g_j` from the wire-side outer wall, beam length (opening) `L_j`
    /// and tooth height `h_j` distal of the beam, all in mm.
    pub const fn new(depth_mm: f64, beam_length_mm: f64, tooth_height_mm: f64) -> Notch {
        Notch {
            depth_mm,
            beam_length_mm,
            tooth_height_mm,
        }
    }
}

/// The tube the notches are cut in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tube {
    /// Outer diameter \[mm\].
    pub outer_diameter_mm: f64,
    /// Inner diameter \[mm\].
    pub inner_diameter_mm: f64,
    /// How the notches are cut.
    pub cut: Cut,
}

impl Tube {
    /// A tube of outer and inner diameter \[mm\], cut by wire-EDM (planar cut faces).
    pub const fn new(outer_diameter_mm: f64, inner_diameter_mm: f64) -> Tube {
        Tube {
            outer_diameter_mm,
            inner_diameter_mm,
            cut: Cut::Planar,
        }
    }

    /// The same tube with its notches cut as `cut`.
    pub const fn with_cut(self, cut: Cut) -> Tube {
        Tube { cut, ..self }
    }
}

/// Everything an instrument is made of, not yet validated ([`InstrumentBuilder::build`]).
#[derive(Debug, Clone)]
pub struct InstrumentBuilder {
    /// Name.
    pub name: String,
    /// Where it comes from, for messages (`<memory>` for an instrument made in code).
    pub source: String,
    /// The tube.
    pub tube: Tube,
    /// Notches, j = 1 (distal) first, before effects.
    pub notches: Vec<Notch>,
    /// Material (the tension law at its reference temperature).
    pub material: MaterialChoice,
    /// Compression side of the fiber law.
    pub compression: Compression,
    /// Temperature of use and reference.
    pub thermal: Thermal,
    /// The pull wire (`[wire]`).
    pub wire: Option<WireFile>,
    /// Options.
    pub options: ModelOptions,
    /// Effects, applied in order.
    pub effects: Vec<Box<dyn Effect>>,
    /// The bench the instrument was measured on (`[bench]`).
    pub bench: Bench,
}

impl InstrumentBuilder {
    /// The parts of an instrument named `instrument`, with the default options, no
    /// effects, no `[wire]` and an empty `[bench]`.
    pub fn new(tube: Tube, notches: Vec<Notch>, material: MaterialChoice) -> InstrumentBuilder {
        InstrumentBuilder {
            name: "instrument".into(),
            source: "<memory>".into(),
            tube,
            notches,
            material,
            compression: Compression::default(),
            thermal: Thermal::default(),
            wire: None,
            options: ModelOptions::default(),
            effects: Vec::new(),
            bench: Bench::default(),
        }
    }

    /// Named `name`.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// Messages name `source` as the file the instrument comes from.
    pub fn source(mut self, source: impl Into<String>) -> Self {
        self.source = source.into();
        self
    }

    /// With these notches (j = 1, distal, first).
    pub fn notches(mut self, notches: Vec<Notch>) -> Self {
        self.notches = notches;
        self
    }

    /// With the effect `effect` added (after the others).
    pub fn effect(mut self, effect: impl Effect + 'static) -> Self {
        self.effects.push(Box::new(effect));
        self
    }

    /// Without the effects for which `drop` is true.
    pub fn without_effects(mut self, drop: impl Fn(&dyn Effect) -> bool) -> Self {
        self.effects.retain(|e| !drop(e.as_ref()));
        self
    }

    /// With these model options.
    pub fn options(mut self, options: ModelOptions) -> Self {
        self.options = options;
        self
    }

    /// With the moment–curvature law `law` (`[model] section_law`).
    pub fn section_law(mut self, law: SectionLaw) -> Self {
        self.options.section_law = law;
        self
    }

    /// With this compression side of the fiber law.
    pub fn compression(mut self, compression: Compression) -> Self {
        self.compression = compression;
        self
    }

    /// Used at `temperature_c` \[°C\] (the reference temperature stays as it is).
    pub fn temperature_c(mut self, temperature_c: f64) -> Self {
        self.thermal.temperature_c = Some(temperature_c);
        self
    }

    /// With this temperature of use and reference.
    pub fn thermal(mut self, thermal: Thermal) -> Self {
        self.thermal = thermal;
        self
    }

    /// With this pull wire (`[wire]`).
    pub fn wire(mut self, wire: WireFile) -> Self {
        self.wire = Some(wire);
        self
    }

    /// Measured on this bench (`[bench]`).
    pub fn bench(mut self, bench: Bench) -> Self {
        self.bench = bench;
        self
    }

    /// The effect named `name`, if the parts have it, to change its parameters.
    pub fn effect_mut(&mut self, name: &str) -> Option<&mut Box<dyn Effect>> {
        self.effects.iter_mut().find(|e| e.name() == name)
    }
}
