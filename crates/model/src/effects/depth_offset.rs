//! `depth_offset = { dg_mm }`: every notch is cut dg deeper (EDM over-cut; negative:
//! under-cut), `g_j → g_j + dg`.

use super::{Effect, EffectEntry};
use crate::error::{ModelError, Result, short};
use crate::model::ModelSpec;

/// Uniform change of every notch depth.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthOffset {
    /// Depth added to every notch \[mm\].
    pub dg_mm: f64,
}

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "depth_offset",
    summary: "every notch depth changed by dg_mm (EDM over- or under-cut)",
    signature: "every notch bends more (or less) than the model at every tension, and the fully closed angle shifts with the cut",
    make: &|_| Box::new(DepthOffset { dg_mm: 0.0 }),
    needs: super::Needs::Nothing,
};

impl Effect for DepthOffset {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(DepthOffset {
        dg_mm: [-1.0, 1.0], fit [-0.12, 0.12], typical [-0.05, 0.05], "depth added to every notch, mm"
    });
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        let wall = spec.outer_radius_mm - spec.inner_radius_mm;
        let deepest = 2.0 * spec.outer_radius_mm;
        for (j, n) in spec.notches.iter_mut().enumerate() {
            n.depth_mm += self.dg_mm;
            // The moved depth is named after this effect, not after the notch.
            if !(n.depth_mm > wall && n.depth_mm < deepest) {
                return Err(ModelError::config(
                    &spec.source,
                    "effects.depth_offset.dg_mm",
                    format!(
                        "moves notch {} to a depth of {} mm, outside ({}, {}) mm",
                        j + 1,
                        short(n.depth_mm),
                        short(wall),
                        short(deepest)
                    ),
                ));
            }
        }
        Ok(())
    }
}
