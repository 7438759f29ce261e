//! `friction = { mu }`: capstan wire friction (Eqs. 35–43) with static coefficient μ.

use super::{Effect, EffectEntry};
use crate::error::Result;
use crate::model::ModelSpec;

/// Wire friction.
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    /// Static friction coefficient μ_s.
    pub mu: f64,
}

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "friction",
    summary: "capstan friction of the wire on the teeth (static coefficient mu)",
    signature: "loading and unloading lie far apart and the shortfall in bending grows as the wire wraps further round the teeth",
    make: &|_| Box::new(Friction { mu: 0.2 }),
    needs: super::Needs::Nothing,
};

impl Effect for Friction {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(Friction {
        mu: [0.0, 5.0], fit [0.0, 0.8], typical [0.05, 0.4], "static friction coefficient of the wire on the teeth, dimensionless"
    });
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        spec.wire.mu = self.mu;
        Ok(())
    }
}
