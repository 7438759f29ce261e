//! The validated model: per-notch sections, beam laws and wire geometry, precomputed
//! once and shared by every solve.

use crate::beam::BeamLaw;
use crate::error::{ModelError, Result, short};
use crate::friction::{BetaMode, WrapGeometry};
use crate::material::{Material, MaterialKind};
use crate::roots::{Bracket, brent};
use crate::section::{Section, SectionInertia, SegmentSeries};

/// Which moment a beam below a closed notch receives in the sequential algorithm
/// (`[model] contact_moment`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactMoment {
    /// By statics, the wire forces distal of the beam, whatever the contacts (spec Decision).
    #[default]
    Statics,
    /// Algorithm 1 as printed: `M_j = E_eq I_CA,j / l_c,j` when notch j−1 is closed.
    Algorithm1,
}

/// Which solver answers a force (`[model] solver`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolverKind {
    /// The quasi-static path traced from rest (spec/model.md §5).
    #[default]
    Path,
    /// The paper's sequential algorithm (one root per section, then invert F_t).
    Sequential,
}

/// Options of the model (the `[model]` table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ModelOptions {
    /// Second moment of area used for bending.
    pub section_inertia: SectionInertia,
    /// Moment below a closed notch (sequential solver).
    pub contact_moment: ContactMoment,
    /// Wrap angle rule.
    pub beta: BetaMode,
    /// Solver.
    pub solver: SolverKind,
    /// Small-angle branch of Eq. (12).
    pub segment_series: SegmentSeries,
}

/// Dimensions of one notch as the effects see and may change them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotchSpec {
    /// Depth `g_j` from the wire-side outer wall \[mm\].
    pub depth_mm: f64,
    /// Beam length (notch opening) `L_j` \[mm\].
    pub beam_length_mm: f64,
    /// Tooth height `h_j` (distal of beam j) \[mm\].
    pub tooth_height_mm: f64,
    /// Stress-free curvature of the beam \[1/mm\].
    pub kappa0_per_mm: f64,
    /// Bending stiffness added in parallel \[N·mm²\].
    pub insert_ei_nmm2: f64,
}

/// The wire as the effects see it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WireSpec {
    /// Static friction coefficient μ (0 = frictionless).
    pub mu: f64,
    /// Line of action this much closer to the neutral axis than the tooth extremity \[mm\].
    pub offset_mm: f64,
}

/// Everything a model is built from; effects edit it before the model is built.
#[derive(Debug, Clone)]
pub struct ModelSpec {
    /// Where it comes from (the config file), for error messages.
    pub source: String,
    /// Instrument name.
    pub name: String,
    /// Outer radius `R_o` \[mm\].
    pub outer_radius_mm: f64,
    /// Inner radius `R_i` \[mm\].
    pub inner_radius_mm: f64,
    /// Notches, j = 1 (distal) first.
    pub notches: Vec<NotchSpec>,
    /// Material law.
    pub material: Material,
    /// Wire.
    pub wire: WireSpec,
    /// Unloading follows the material's unloading branch.
    pub hysteresis: bool,
    /// Follower force on the tip, normal to tooth 1 and against the bend \[N\]
    /// (effect `tip_load`; 0 otherwise).
    pub tip_force_n: f64,
    /// Options of the paper's model.
    pub options: ModelOptions,
}

/// One section of the validated model.
#[derive(Debug, Clone, PartialEq)]
pub struct NotchModel {
    /// The input dimensions (after effects).
    pub spec: NotchSpec,
    /// Cross-section of the beam.
    pub section: Section,
    /// Bending law.
    pub law: BeamLaw,
    /// Wire geometry over the tooth.
    pub wrap: WrapGeometry,
    /// Closure angle `θ_max = L/l_c` (Eq. 28 in 18) \[rad\].
    pub theta_max: f64,
    /// Angle at zero force (0 unless `initial_set`).
    pub theta_rest: f64,
    /// Lever arm of the wire forces `l_c − dw` \[mm\].
    pub lever_mm: f64,
}

/// A validated model, ready to solve.
#[derive(Debug, Clone)]
pub struct Model {
    /// The spec it was built from.
    pub spec: ModelSpec,
    /// Sections, j = 1 first.
    pub notches: Vec<NotchModel>,
    /// Force scale: the largest frictionless tension that closes one notch alone \[N\].
    pub force_scale_n: f64,
    /// External follower force on the tip \[N\] (from the spec).
    pub tip_force_n: f64,
}

/// Most notches a model may have.
pub const MAX_NOTCHES: usize = 64;

impl Model {
    /// Validate the spec and precompute everything that does not change between forces.
    pub fn new(spec: ModelSpec) -> Result<Model> {
        let file = spec.source.clone();
        let bad = |field: String, message: String| ModelError::config(&file, field, message);
        let (r_o, r_i) = (spec.outer_radius_mm, spec.inner_radius_mm);
        if !(r_o.is_finite() && r_o > 0.0) {
            return Err(bad(
                "tube.outer_diameter_mm".into(),
                format!("{} must be a positive number of mm", 2.0 * r_o),
            ));
        }
        if !(r_i.is_finite() && r_i > 0.0 && r_i < r_o) {
            return Err(bad(
                "tube.inner_diameter_mm".into(),
                format!(
                    "{} must be positive and below tube.outer_diameter_mm = {}",
                    2.0 * r_i,
                    2.0 * r_o
                ),
            ));
        }
        let n = spec.notches.len();
        if n == 0 {
            return Err(bad(
                "notches".into(),
                "at least one [[notches]] table is needed".into(),
            ));
        }
        if n > MAX_NOTCHES {
            return Err(bad(
                "notches".into(),
                format!("{n} notches; at most {MAX_NOTCHES} are supported"),
            ));
        }
        let wall = r_o - r_i;
        for (j, nt) in spec.notches.iter().enumerate() {
            let f = |k: &str| format!("notches[{}].{k}", j + 1);
            if !(nt.depth_mm.is_finite() && nt.depth_mm > wall && nt.depth_mm < 2.0 * r_o) {
                return Err(bad(
                    f("depth_mm"),
                    format!(
                        "{} must lie strictly between the wall thickness {} mm (the cut must open the lumen) and the outer diameter {} mm (the cut would sever the tube)",
                        nt.depth_mm,
                        short(wall),
                        short(2.0 * r_o)
                    ),
                ));
            }
            if !(nt.beam_length_mm.is_finite() && nt.beam_length_mm > 0.0) {
                return Err(bad(
                    f("beam_length_mm"),
                    format!("{} must be a positive number of mm", nt.beam_length_mm),
                ));
            }
            if !(nt.tooth_height_mm.is_finite() && nt.tooth_height_mm > 0.0) {
                return Err(bad(
                    f("tooth_height_mm"),
                    format!("{} must be a positive number of mm", nt.tooth_height_mm),
                ));
            }
            if !(nt.insert_ei_nmm2.is_finite() && nt.insert_ei_nmm2 >= 0.0) {
                return Err(bad(
                    "effects.insert_stiffness.ei_nmm2".into(),
                    format!("{} must be ≥ 0", nt.insert_ei_nmm2),
                ));
            }
            if !nt.kappa0_per_mm.is_finite() {
                return Err(bad(
                    "effects.initial_set.theta0_deg".into(),
                    "must be finite".into(),
                ));
            }
        }
        let w = spec.wire;
        if !(w.mu.is_finite() && w.mu >= 0.0) {
            return Err(bad(
                "effects.friction.mu".into(),
                format!("{} must be ≥ 0", w.mu),
            ));
        }
        if !w.offset_mm.is_finite() {
            return Err(bad(
                "effects.wire_offset.dw_mm".into(),
                "must be finite".into(),
            ));
        }
        if spec.hysteresis && !spec.material.has_unloading_branch() {
            return Err(bad(
                "effects.hysteresis".into(),
                match spec.material.kind() {
                    MaterialKind::Linear => {
                        "needs a superelastic material (kind = \"linear\" has no hysteresis)".into()
                    }
                    MaterialKind::Superelastic => format!(
                        "the material {} has no unloading branch (add unloading rows to its curve)",
                        spec.material.source()
                    ),
                },
            ));
        }

        let sections: Vec<Section> = spec
            .notches
            .iter()
            .map(|nt| {
                Section::new(
                    r_o,
                    r_i,
                    nt.depth_mm,
                    spec.options.section_inertia,
                    spec.options.segment_series,
                )
            })
            .collect();
        let mut notches = Vec::with_capacity(n);
        for j in 0..n {
            let nt = spec.notches[j];
            let section = sections[j];
            let lever_mm = section.l_c_mm - w.offset_mm;
            if !(lever_mm > 0.0) {
                return Err(bad(
                    "effects.wire_offset.dw_mm".into(),
                    format!(
                        "{} leaves no lever arm at notch {} (l_c = {:.4} mm)",
                        w.offset_mm,
                        j + 1,
                        section.l_c_mm
                    ),
                ));
            }
            if !(section.inertia_mm4 > 0.0) {
                return Err(bad(
                    format!("notches[{}].depth_mm", j + 1),
                    format!("{} leaves a beam without bending stiffness", nt.depth_mm),
                ));
            }
            // Eq. (42) for j = n: the proximal clamp is a straight tooth of length h_n at l_c,n.
            let (h_below, lever_below) = if j + 1 < n {
                (
                    spec.notches[j + 1].tooth_height_mm,
                    sections[j + 1].l_c_mm - w.offset_mm,
                )
            } else {
                (nt.tooth_height_mm, lever_mm)
            };
            let law = BeamLaw {
                length_mm: nt.beam_length_mm,
                inertia_mm4: section.inertia_mm4,
                y_max_mm: section.y_max_mm,
                kappa0_per_mm: nt.kappa0_per_mm,
                insert_ei_nmm2: nt.insert_ei_nmm2,
            };
            let theta_max = nt.beam_length_mm / section.l_c_mm;
            let theta_rest = rest_angle(&law, &spec.material)
                .map_err(|e| bad(format!("notches[{}]", j + 1), format!("no rest angle: {e}")))?;
            if theta_rest >= theta_max {
                return Err(bad(
                    "effects.initial_set.theta0_deg".into(),
                    format!(
                        "notch {} would rest closed: its stress-free angle {:.3}° reaches the closure angle {:.3}°",
                        j + 1,
                        theta_rest.to_degrees(),
                        theta_max.to_degrees()
                    ),
                ));
            }
            notches.push(NotchModel {
                spec: nt,
                section,
                law,
                wrap: WrapGeometry {
                    beam_length_mm: nt.beam_length_mm,
                    tooth_mm: nt.tooth_height_mm,
                    wire_height_mm: lever_mm,
                    corner_below: [-h_below, lever_below],
                },
                theta_max,
                theta_rest,
                lever_mm,
            });
        }
        // Force scale: the largest tension that closes one notch alone, without friction.
        let force_scale_n = notches
            .iter()
            .map(|nm| {
                let eps = nm.law.strain(nm.theta_max);
                nm.law
                    .moment(nm.theta_max, spec.material.moment_function(eps))
                    .0
                    / nm.lever_mm
            })
            .fold(1e-6, f64::max);
        if !spec.tip_force_n.is_finite() {
            return Err(bad(
                "effects.tip_load.force_n".into(),
                "must be finite".into(),
            ));
        }
        let tip_force_n = spec.tip_force_n;
        Ok(Model {
            spec,
            notches,
            force_scale_n,
            tip_force_n,
        })
    }

    /// Number of notches n.
    pub fn len(&self) -> usize {
        self.notches.len()
    }

    /// Always false: a model has at least one notch.
    pub fn is_empty(&self) -> bool {
        self.notches.is_empty()
    }

    /// Eq. (44): `Θ_max = Σ L_j / l_c,j` \[rad\].
    pub fn theta_max_total(&self) -> f64 {
        self.notches.iter().map(|n| n.theta_max).sum()
    }

    /// Height of the backbone at rest, `Σ (L_j + h_j)` \[mm\] (the normaliser of §7).
    pub fn backbone_height_mm(&self) -> f64 {
        self.spec
            .notches
            .iter()
            .map(|n| n.beam_length_mm + n.tooth_height_mm)
            .sum()
    }

    /// Closure strain `ε_close,j = y_max,j / l_c,j` of every notch.
    pub fn closure_strains(&self) -> Vec<f64> {
        self.notches
            .iter()
            .map(|n| n.section.closure_strain())
            .collect()
    }
}

/// Angle at which the beam carries no moment under the loading law: `κ0 L` without an
/// insert; with one, the root of `M(θ) = 0` between 0 and `κ0 L`.
fn rest_angle(law: &BeamLaw, material: &Material) -> Result<f64> {
    let theta0 = law.kappa0_per_mm * law.length_mm;
    if law.insert_ei_nmm2 == 0.0 || theta0 == 0.0 {
        return Ok(theta0);
    }
    let m = |t: f64| law.moment(t, material.moment_function(law.strain(t))).0;
    let (a, b) = if theta0 > 0.0 {
        (0.0, theta0)
    } else {
        (theta0, 0.0)
    };
    let root = brent(
        |t| Ok::<f64, ModelError>(m(t)),
        Bracket::new(a, m(a), b, m(b)),
        1e-15,
        200,
    )?;
    Ok(root)
}
