//! The derived geometry of an instrument (`sidenotch info --json`).

use serde::Serialize;
use sidenotch_model::{Compression, Cut, Instrument, SectionLaw};

/// One notch's derived geometry.
#[derive(Debug, Clone, Serialize)]
pub struct NotchInfo {
    /// 1 = distal.
    pub notch: usize,
    /// Notch depth g \[mm\].
    pub depth_mm: f64,
    /// Beam length L \[mm\].
    pub beam_length_mm: f64,
    /// Tooth height h \[mm\].
    pub tooth_height_mm: f64,
    /// Beam section area \[mm²\].
    pub area_mm2: f64,
    /// Centroid C_A from the tube centre \[mm\].
    pub centroid_mm: f64,
    /// Second moment of area about the centroid \[mm⁴\].
    pub inertia_mm4: f64,
    /// Chord length l_c of the cut \[mm\].
    pub l_c_mm: f64,
    /// Outer-fibre distance y_max \[mm\].
    pub y_max_mm: f64,
    /// Closure angle θ_max (Eq. 44) \[deg\].
    pub closure_angle_deg: f64,
    /// Outer-fibre strain at closure.
    pub closure_strain: f64,
    /// Neutral axis at closure, from the tube centre towards the beam (C_A for the
    /// paper's law; from axial balance for the fiber law) \[mm\].
    pub neutral_axis_at_closure_mm: f64,
    /// Peak tension strain at closure (beam side).
    pub peak_tension_strain_at_closure: f64,
    /// Peak compression strain at closure (cut side).
    pub peak_compression_strain_at_closure: f64,
}

/// An instrument's material, laws and derived geometry.
#[derive(Debug, Clone, Serialize)]
pub struct Info {
    /// The instrument's name.
    pub name: String,
    /// Where its material law comes from.
    pub material: String,
    /// `paper` or `fiber`.
    pub section_law: &'static str,
    /// `planar` or `on-axis`.
    pub cut: &'static str,
    /// Working temperature \[°C\].
    pub temperature_c: f64,
    /// Temperature of the material law \[°C\].
    pub reference_temperature_c: f64,
    /// `ratio R` or `curve PATH`.
    pub compression: String,
    /// Pull-wire compliance \[mm/N\].
    pub wire_compliance_mm_per_n: f64,
    /// Wire friction coefficient μ.
    pub mu: f64,
    /// Loading/unloading hysteresis on.
    pub hysteresis: bool,
    /// Names of the effects in the config.
    pub effects: Vec<String>,
    /// Θ_max = Σ θ_max,j (Eq. 44) \[deg\].
    pub theta_max_deg: f64,
    /// Backbone height at rest \[mm\].
    pub backbone_height_mm: f64,
    /// Every notch, distal first.
    pub notches: Vec<NotchInfo>,
}

/// The derived geometry of `inst`.
pub fn info(inst: &Instrument) -> Info {
    let model = inst.model();
    Info {
        name: model.spec.name.clone(),
        material: model.spec.material.source().to_string(),
        section_law: match model.spec.options.section_law {
            SectionLaw::Paper => "paper",
            SectionLaw::Fiber => "fiber",
        },
        cut: match model.spec.cut {
            Cut::Planar => "planar",
            Cut::OnAxis => "on-axis",
        },
        temperature_c: inst.thermal().temperature_c(),
        reference_temperature_c: inst.thermal().reference_c(),
        compression: match &inst.compression() {
            Compression::Ratio(r) => format!("ratio {r}"),
            Compression::Curve { path, .. } => format!("curve {path}"),
        },
        wire_compliance_mm_per_n: model.wire_compliance_mm_per_n(),
        mu: model.spec.wire.mu,
        hysteresis: model.spec.hysteresis,
        effects: inst
            .effects()
            .iter()
            .map(|e| e.name().to_string())
            .collect(),
        theta_max_deg: model.theta_max_total().to_degrees(),
        backbone_height_mm: model.backbone_height_mm(),
        notches: model
            .notches
            .iter()
            .enumerate()
            .map(|(j, n)| {
                let axis = n.neutral_axis_mm(n.theta_max);
                let (tension, compression) = n.peak_strains(n.theta_max, axis);
                NotchInfo {
                    notch: j + 1,
                    depth_mm: n.spec.depth_mm,
                    beam_length_mm: n.spec.beam_length_mm,
                    tooth_height_mm: n.spec.tooth_height_mm,
                    area_mm2: n.section.area_mm2,
                    centroid_mm: n.section.centroid_mm,
                    inertia_mm4: n.section.inertia_mm4,
                    l_c_mm: n.section.l_c_mm,
                    y_max_mm: n.section.y_max_mm,
                    closure_angle_deg: n.theta_max.to_degrees(),
                    closure_strain: n.closure_strain(),
                    neutral_axis_at_closure_mm: axis,
                    peak_tension_strain_at_closure: tension,
                    peak_compression_strain_at_closure: compression,
                }
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::samples;

    #[test]
    fn sample_closure_angles_sum_to_theta_max() {
        let inst = samples::instrument("sample-2").expect("sample");
        let i = info(&inst);
        assert_eq!(i.notches.len(), inst.notches().len());
        let sum: f64 = i.notches.iter().map(|n| n.closure_angle_deg).sum();
        assert!(
            (sum - i.theta_max_deg).abs() < 1e-9,
            "{sum} vs {}",
            i.theta_max_deg
        );
        // The beam is the material left by the cut: its centroid lies on the beam side.
        assert!(
            i.notches
                .iter()
                .all(|n| n.centroid_mm > 0.0 && n.area_mm2 > 0.0)
        );
    }
}
