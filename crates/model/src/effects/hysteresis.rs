//! `hysteresis = {}`: unloading follows the material's unloading branch, with the
//! fibre-wise equivalent modulus and each notch's strain before unloading (docs/model.md §3).

use super::{Effect, EffectEntry};
use crate::error::Result;
use crate::model::ModelSpec;

/// Material hysteresis on unloading.
#[derive(Debug, Clone, PartialEq)]
pub struct Hysteresis {}

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "hysteresis",
    summary: "unloading follows the superelastic unloading branch (needs a superelastic material)",
    signature: "on unloading the tube stays bent down to lower tensions than the model (the superelastic loop); loading fits",
    make: &|_| Box::new(Hysteresis {}),
    needs: super::Needs::Nothing,
};

impl Effect for Hysteresis {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(Hysteresis {});
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        spec.hysteresis = true;
        Ok(())
    }
}
