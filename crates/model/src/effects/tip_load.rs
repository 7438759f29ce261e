//! `tip_load = { force_n }`: tissue pressing on the tip. A follower force of magnitude P on
//! the distal end of tooth 1 (on the neutral-axis line), normal to the tooth and against
//! the bend, whatever the wire does: every beam carries the extra moment
//! `M_ext,j = −P (h_1 − x_j)`, x_j the top of beam j in the tip's frame (`chain.rs`).
//! At zero wire tension the tube bends backwards under it.

use super::{Effect, EffectEntry};
use crate::error::Result;
use crate::model::ModelSpec;

/// External follower force on the tip.
#[derive(Debug, Clone, PartialEq)]
pub struct TipLoad {
    /// Magnitude of the force, against the bend \[N\].
    pub force_n: f64,
}

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "tip_load",
    summary: "a force force_n on the tip, normal to it and against the bend (tissue contact)",
    signature: "the tube bends less than the model by a moment that does not follow the wire: most at low tension, and backwards at zero tension",
    make: || Box::new(TipLoad { force_n: 0.0 }),
};

impl Effect for TipLoad {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(TipLoad {
        force_n: [-10.0, 10.0], fit [0.0, 0.4], "force on the tip against the bend, N"
    });
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        spec.tip_force_n += self.force_n;
        Ok(())
    }
}
