//! `tip_load = { force_n }`: tissue pressing on the tip. A follower force of magnitude P on
//! the distal end of tooth 1 (on the neutral-axis line), normal to the tooth and against
//! the bend, whatever the wire does: every beam carries the extra moment
//! `M_ext,j = −P (h_1 − x_j)`, x_j the top of beam j in the tip's frame. At zero wire
//! tension the tube bends backwards under it.

use std::sync::Arc;

use super::{Effect, EffectEntry};
use crate::error::Result;
use crate::external::{Coupling, ExternalLoad, Shape, cross, perp};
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
    make: &|_| Box::new(TipLoad { force_n: 0.0 }),
    needs: super::Needs::TipContact,
};

impl Effect for TipLoad {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(TipLoad {
        force_n: [-10.0, 10.0], fit [0.0, 0.4], typical [0.0, 0.5], "force on the tip against the bend, N"
    });
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        if self.force_n != 0.0 {
            spec.loads.0.push(Arc::new(self.clone()));
        }
        Ok(())
    }
}

impl ExternalLoad for TipLoad {
    fn effect(&self) -> &'static str {
        ENTRY.name
    }

    /// It turns with tooth 1: its moment about beam j depends on the angles distal of j.
    fn coupling(&self) -> Coupling {
        Coupling::Distal
    }

    /// With `n_1 = (−sin Φ, cos Φ)` the normal of tooth 1 (Φ = Σθ) and the load point
    /// `P = {1,1}·(h_1, 0)`, the force is `F = −P n_1` and
    ///
    /// ```text
    /// M_ext,j = (P − O1_j) × F
    /// ∂M_ext,j/∂θ_i = ∂P/∂θ_i × F + (P − O1_j) × J F      (i < j; 0 for i ≥ j)
    /// ```
    ///
    /// (`∂F/∂θ_i = J F` for every i; for i ≥ j the two terms of the rigid turn cancel).
    fn add_moments(&self, shape: &Shape, moments: &mut [f64], jacobian: &mut [f64]) {
        let n = shape.len();
        let phi = shape.tooth_angle(0);
        let (s, c) = phi.sin_cos();
        let force = [self.force_n * s, -self.force_n * c];
        let tip = shape.tooth_point(0, [shape.tooth_height_mm(0), 0.0]);
        let jf = perp(force);
        for j in 0..n {
            let o = shape.beam_top(j);
            let r = [tip[0] - o[0], tip[1] - o[1]];
            moments[j] += cross(r, force);
            for i in 0..j {
                jacobian[j * n + i] += cross(shape.dpoint(tip, 0, i), force) + cross(r, jf);
            }
        }
    }
}
