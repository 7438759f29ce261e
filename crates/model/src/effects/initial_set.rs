//! `initial_set = { theta0_deg }`: each beam's stress-free shape is an arc of angle θ0
//! (a set left by heat treatment or an earlier overload): `κ0 = θ0 / L_j`, the
//! moment–strain law acts on `κ − κ0`, the kinematics use the total κ, closure is unchanged.

use super::{Effect, EffectEntry};
use crate::error::Result;
use crate::model::ModelSpec;

/// Stress-free initial bend of every beam.
#[derive(Debug, Clone, PartialEq)]
pub struct InitialSet {
    /// Stress-free angle of each beam \[deg\].
    pub theta0_deg: f64,
}

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "initial_set",
    summary: "each beam rests bent by theta0_deg (stress-free initial curvature)",
    signature: "the tube is already bent at zero tension, and the whole curve is offset by about that angle",
    make: &|_| Box::new(InitialSet { theta0_deg: 0.0 }),
    needs: super::Needs::Nothing,
};

impl Effect for InitialSet {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(InitialSet {
        theta0_deg: [-90.0, 90.0], fit [-4.0, 6.0], typical [-2.0, 3.0], "stress-free bend of each beam, degrees"
    });
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        spec.rest_keys.push("effects.initial_set.theta0_deg");
        let theta0 = self.theta0_deg.to_radians();
        for n in &mut spec.notches {
            n.kappa0_per_mm += theta0 / n.beam_length_mm;
        }
        Ok(())
    }
}
