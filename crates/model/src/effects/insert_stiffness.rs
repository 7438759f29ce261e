//! `insert_stiffness = { ei_nmm2 }`: a device in the lumen (camera cable, fibre) bends
//! with every beam: `M = E_eq(ε) I_CA κ_e + EI_ins κ` (κ the total curvature, the insert
//! straight when free).

use super::{Effect, EffectEntry};
use crate::error::Result;
use crate::model::ModelSpec;

/// Bending stiffness in parallel with every beam.
#[derive(Debug, Clone, PartialEq)]
pub struct InsertStiffness {
    /// Bending stiffness of the insert \[N·mm²\].
    pub ei_nmm2: f64,
}

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "insert_stiffness",
    summary: "a device in the lumen adds bending stiffness ei_nmm2 to every beam",
    signature: "the tube bends less than the model, and the more so the further it bends",
    make: &|_| Box::new(InsertStiffness { ei_nmm2: 0.0 }),
    needs: super::Needs::Insert,
};

impl Effect for InsertStiffness {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(InsertStiffness {
        ei_nmm2: [0.0, 1.0e6], fit [0.0, 150.0], typical [0.0, 300.0], "bending stiffness of the inserted device, N·mm²"
    });
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        for n in &mut spec.notches {
            n.insert_ei_nmm2 += self.ei_nmm2;
        }
        Ok(())
    }
}
