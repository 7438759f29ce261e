//! `wire_offset = { dw_mm }`: the wire's line of action runs dw closer to the neutral
//! axis than the tooth extremity (wire radius, a guide hole): the lever arms of
//! Eqs. 25–27 and the wire corners of Eqs. 40–42 use `l_c,j − dw`; the reported corners
//! and closure stay at `l_c,j`.

use super::{Effect, EffectEntry};
use crate::error::Result;
use crate::model::ModelSpec;

/// Offset of the wire's line of action.
#[derive(Debug, Clone, PartialEq)]
pub struct WireOffset {
    /// Distance of the line of action below the tooth extremity \[mm\].
    pub dw_mm: f64,
}

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "wire_offset",
    summary: "the wire pulls dw_mm closer to the neutral axis than the tooth tips",
    signature: "the tube bends less than the model at every tension by about the same factor (a shorter lever of the wire)",
    make: &|_| Box::new(WireOffset { dw_mm: 0.0 }),
    needs: super::Needs::Nothing,
};

impl Effect for WireOffset {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(WireOffset {
        dw_mm: [-5.0, 5.0], fit [-0.2, 0.6], typical [0.0, 0.4], "wire line of action below the tooth extremity, mm"
    });
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        spec.wire.offset_mm += self.dw_mm;
        Ok(())
    }
}
