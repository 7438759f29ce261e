//! `tip_wrench = { fx_n, fy_n, m_nmm }`: a force of fixed direction on the tip, and a
//! moment (docs/model.md §10 B4): tissue pressing from one side, a tool's weight. The force
//! `(fx, fy)` is fixed in the base frame (x along the unbent tube, distal; y towards the
//! wire side) and acts at the distal corner O3_1 of tooth 1; the moment m acts about z.
//! About the top O1_j of beam j, from the current shape:
//!
//! ```text
//! M_ext,j = (x_O3,1 − x_O1,j) fy − (y_O3,1 − y_O1,j) fx + m
//! ```
//!
//! Unlike a follower load it depends on every angle, proximal ones too: the continuation
//! uses the full Jacobian and the sequential algorithm is refused.

use std::sync::Arc;

use super::{Effect, EffectEntry};
use crate::error::Result;
use crate::external::{Coupling, ExternalLoad, Shape, cross};
use crate::model::ModelSpec;

/// A force fixed in the base frame at the tip corner O3_1, and a moment.
#[derive(Debug, Clone, PartialEq)]
pub struct TipWrench {
    /// Force along the base x axis (distal) \[N\].
    pub fx_n: f64,
    /// Force along the base y axis (towards the wire side) \[N\].
    pub fy_n: f64,
    /// Moment about z (positive bends towards the wire) \[N·mm\].
    pub m_nmm: f64,
}

pub(crate) const ENTRY: EffectEntry = EffectEntry {
    name: "tip_wrench",
    summary: "a force (fx_n, fy_n) fixed in the base frame at the tip corner O3_1, and a moment m_nmm (tissue from one side, a tool's weight)",
    signature: "the tube bends more or less than the model by a moment that keeps its direction in space: the residual changes sign as the tip turns past the force's direction, and the tube is bent at zero tension",
    make: &|_| {
        Box::new(TipWrench {
            fx_n: 0.0,
            fy_n: 0.0,
            m_nmm: 0.0,
        })
    },
    needs: super::Needs::TipContact,
};

impl Effect for TipWrench {
    fn name(&self) -> &'static str {
        ENTRY.name
    }
    effect_params!(TipWrench {
        fx_n: [-10.0, 10.0], fit [-1.0, 1.0], typical [-0.5, 0.5], "force on the tip along the unbent tube (distal), base frame, N";
        fy_n: [-10.0, 10.0], fit [-1.0, 1.0], typical [-0.5, 0.5], "force on the tip towards the wire side, base frame, N";
        m_nmm: [-100.0, 100.0], fit [-5.0, 5.0], typical [-5.0, 5.0], "moment on the tip towards the wire side, N·mm"
    });
    fn apply(&self, spec: &mut ModelSpec) -> Result<()> {
        if self.fx_n != 0.0 || self.fy_n != 0.0 || self.m_nmm != 0.0 {
            spec.loads.0.push(Arc::new(self.clone()));
        }
        Ok(())
    }
}

impl ExternalLoad for TipWrench {
    fn effect(&self) -> &'static str {
        ENTRY.name
    }

    fn coupling(&self) -> Coupling {
        Coupling::Full
    }

    /// With `P = O3_1`, `F = (fx, fy)` fixed:
    ///
    /// ```text
    /// M_ext,j = (P − O1_j) × F + m
    /// ∂M_ext,j/∂θ_i = (∂P/∂θ_i − ∂O1_j/∂θ_i) × F
    ///               = ∂P/∂θ_i × F              (i < j: O1_j does not move)
    ///               = J (P − O1_j) × F          (i ≥ j: the part distal of beam i turns rigidly)
    /// ```
    fn add_moments(&self, shape: &Shape, moments: &mut [f64], jacobian: &mut [f64]) {
        let n = shape.len();
        let force = [self.fx_n, self.fy_n];
        let tip = shape.corner_o3(0);
        for j in 0..n {
            let o = shape.beam_top(j);
            let r = [tip[0] - o[0], tip[1] - o[1]];
            moments[j] += cross(r, force) + self.m_nmm;
            // J r × F = −r·F
            let turn = -(r[0] * force[0] + r[1] * force[1]);
            for i in 0..n {
                jacobian[j * n + i] += if i < j {
                    cross(shape.dpoint(tip, 0, i), force)
                } else {
                    turn
                };
            }
        }
    }
}
