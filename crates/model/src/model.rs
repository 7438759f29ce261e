//! The validated model: per-notch sections, beam laws and wire geometry, precomputed
//! once and shared by every solve.

use std::collections::HashMap;
use std::sync::Arc;

use crate::beam::BeamLaw;
use crate::config::WireFile;
use crate::error::{ModelError, Result, SpecField, short};
use crate::external::{Coupling, Loads};
use crate::fiber::{FiberLaw, FiberTable};
use crate::friction::{BetaMode, WrapGeometry};
use crate::material::{Material, MaterialKind};
use crate::roots::{Bracket, brent};
use crate::section::{Cut, Section, SectionInertia, SegmentSeries};

/// Which moment–curvature law the beams follow (`[model] section_law`, docs/model.md §10 B1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SectionLaw {
    /// Eq. (24): `M = E_eq(ε) I_CA ε / y_max`, a rectangle-like section, tension =
    /// compression (reproduces the paper).
    #[default]
    Paper,
    /// The real section integrated fibre by fibre, with its own compression law.
    Fiber,
}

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
    /// The quasi-static path traced from rest (docs/model.md §5).
    #[default]
    Path,
    /// The paper's sequential algorithm (one root per section, then invert F_t).
    Sequential,
}

/// Options of the model (the `[model]` table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ModelOptions {
    /// Moment–curvature law of the beams.
    pub section_law: SectionLaw,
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

/// The pull wire from the actuator to the wrist base (`[wire]`, docs/model.md §10 B5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PullWire {
    /// Free length from the capstan or motor to the wrist base \[mm\] (0: inextensible).
    pub length_mm: f64,
    /// Diameter \[mm\] (0 when not given).
    pub diameter_mm: f64,
    /// Young's modulus \[MPa\].
    pub modulus_mpa: f64,
}

impl Default for PullWire {
    fn default() -> Self {
        PullWire {
            length_mm: 0.0,
            diameter_mm: 0.0,
            modulus_mpa: PullWire::DEFAULT_MODULUS_MPA,
        }
    }
}

impl PullWire {
    /// Steel \[MPa\].
    pub const DEFAULT_MODULUS_MPA: f64 = 200_000.0;

    /// Check `[wire]` of a config.
    pub fn validate(w: &WireFile, source: &str) -> Result<()> {
        let bad = |field: &str, message: String| Err(ModelError::config(source, field, message));
        if let Some(l) = w.length_mm
            && !(l.is_finite() && (0.0..=1e5).contains(&l))
        {
            return bad("wire.length_mm", format!("{l} must lie in [0, 100000] mm"));
        }
        if let Some(d) = w.diameter_mm
            && !(d.is_finite() && d > 0.0 && d <= 10.0)
        {
            return bad(
                "wire.diameter_mm",
                format!("{d} must lie in (0, 10] mm (a wire of zero diameter has no stiffness)"),
            );
        }
        if let Some(e) = w.modulus_mpa
            && !(e.is_finite() && e > 0.0 && e <= 1e7)
        {
            return bad("wire.modulus_mpa", format!("{e} must lie in (0, 1e7] MPa"));
        }
        if w.length_mm.is_some_and(|l| l > 0.0) && w.diameter_mm.is_none() {
            return bad(
                "wire.diameter_mm",
                "missing: a wire of length_mm > 0 stretches by F·length/(E·A), which needs its diameter".into(),
            );
        }
        Ok(())
    }

    /// The wire of a validated `[wire]`.
    pub fn from_file(w: &WireFile) -> PullWire {
        PullWire {
            length_mm: w.length_mm.unwrap_or(0.0),
            diameter_mm: w.diameter_mm.unwrap_or(0.0),
            modulus_mpa: w.modulus_mpa.unwrap_or(PullWire::DEFAULT_MODULUS_MPA),
        }
    }

    /// Stretch per unit tension, `length / (E_w A_w)` \[mm/N\] (0: inextensible).
    pub fn compliance_mm_per_n(&self) -> f64 {
        if self.length_mm == 0.0 {
            return 0.0;
        }
        let area = std::f64::consts::PI / 4.0 * self.diameter_mm * self.diameter_mm;
        self.length_mm / (self.modulus_mpa * area)
    }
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
    /// How the notches are cut.
    pub cut: Cut,
    /// Notches, j = 1 (distal) first.
    pub notches: Vec<NotchSpec>,
    /// Material law (in tension for the fiber law), at the temperature of use.
    pub material: Material,
    /// Compression law of the fiber law (None: the tension law, `r_c = 1`).
    pub compression: Option<Material>,
    /// Wire.
    pub wire: WireSpec,
    /// The pull wire between actuator and wrist (stroke input).
    pub pull_wire: PullWire,
    /// Unloading follows the material's unloading branch.
    pub hysteresis: bool,
    /// External loads (effects `tip_load`, `tip_wrench`, …); their moments add.
    pub loads: Loads,
    /// Options of the paper's model.
    pub options: ModelOptions,
    /// The config keys of the effects that set stress-free curvatures, for messages
    /// (`effects.initial_set.theta0_deg`, `effects.notch_set.theta0_deg`).
    pub rest_keys: Vec<&'static str>,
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
    /// The fiber law tabulated (loading), `section_law = "fiber"` only.
    pub fiber: Option<Arc<FiberTable>>,
}

impl NotchModel {
    /// `(M_beam(θ), dM_beam/dθ)` under the loading law \[N·mm, N·mm/rad\].
    #[inline]
    pub fn loading_moment(&self, material: &Material, theta: f64) -> (f64, f64) {
        match &self.fiber {
            None => self
                .law
                .moment(theta, material.moment_function(self.law.strain(theta))),
            Some(table) => self.law.fiber_moment(theta, table),
        }
    }

    /// Peak tension and compression strains at angle θ with neutral axis `u_n`
    /// (docs/model.md §10 B1): `κ_e (R_o − u_n)` and `κ_e (u_n − u_min)`, κ_e = κ − κ0; for
    /// the paper's law u_n is the centroid C_A. Under backward bending the sides swap and
    /// both are reported as magnitudes.
    pub fn peak_strains(&self, theta: f64, neutral_axis_mm: f64) -> (f64, f64) {
        let k = self.law.curvature(theta) - self.law.kappa0_per_mm;
        let r_o = self.section.outer_radius_mm;
        let beam_side = k.abs() * (r_o - neutral_axis_mm);
        let cut_side = k.abs() * (neutral_axis_mm - self.section.u_min_mm());
        if k >= 0.0 {
            (beam_side, cut_side)
        } else {
            (cut_side, beam_side)
        }
    }

    /// Neutral axis at angle θ under the loading law \[mm\] (the centroid for the paper's law).
    pub fn neutral_axis_mm(&self, theta: f64) -> f64 {
        match &self.fiber {
            None => self.section.centroid_mm,
            Some(t) => t.neutral_axis_mm(self.law.curvature(theta) - self.law.kappa0_per_mm),
        }
    }

    /// The largest strain of the beam at angle θ under the loading law: the outer-fibre
    /// strain `(κ − κ0) y_max` of Eq. 24 for the paper's law, the larger peak strain of
    /// the fiber law.
    pub fn peak_strain(&self, theta: f64) -> f64 {
        match &self.fiber {
            None => self.law.strain(theta),
            Some(_) => {
                let (t, c) = self.peak_strains(theta, self.neutral_axis_mm(theta));
                t.max(c)
            }
        }
    }

    /// The largest strain of the beam at closure (the design tool's closure-strain
    /// limit): `ε_close = y_max / l_c` for the paper's law, the larger peak strain of the
    /// fiber law.
    pub fn closure_strain(&self) -> f64 {
        match &self.fiber {
            None => self.section.closure_strain(),
            Some(_) => {
                let (t, c) =
                    self.peak_strains(self.theta_max, self.neutral_axis_mm(self.theta_max));
                t.max(c)
            }
        }
    }
}

/// A validated model, ready to solve. Its fields are public to read: a model with other
/// values must be built again (it keeps a check of its laws, made on first use).
#[derive(Debug, Clone)]
pub struct Model {
    /// The spec it was built from.
    pub spec: ModelSpec,
    /// Sections, j = 1 first.
    pub notches: Vec<NotchModel>,
    /// Force scale: the largest frictionless tension that closes one notch alone \[N\].
    pub force_scale_n: f64,
    /// Whether every notch's wrap angle and loading beam moment were found
    /// non-decreasing on `[θ_rest, θ_max]` (checked on first use by a single loading
    /// query, `uniqueness.rs`; a model's fields are not changed after it is built).
    monotone_laws: std::sync::OnceLock<bool>,
}

/// Smallest force scale F_ref \[N\]: the unknown of the continuation is `F_app1 / F_ref`,
/// so F_ref must not vanish for a tube that closes at (almost) no tension.
const MIN_FORCE_SCALE_N: f64 = 1e-6;

/// Most notches a model may have.
pub const MAX_NOTCHES: usize = 64;

impl Model {
    /// Validate the spec and precompute everything that does not change between forces.
    pub fn new(spec: ModelSpec) -> Result<Model> {
        let file = spec.source.clone();
        let bad = |field: SpecField, message: String| ModelError::spec(&file, field, message);
        let (r_o, r_i) = (spec.outer_radius_mm, spec.inner_radius_mm);
        if !(r_o.is_finite() && r_o > 0.0) {
            return Err(bad(
                SpecField::OuterDiameter,
                format!("{} must be a positive number of mm", 2.0 * r_o),
            ));
        }
        if !(r_i.is_finite() && r_i > 0.0 && r_i < r_o) {
            return Err(bad(
                SpecField::InnerDiameter,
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
                SpecField::Notches,
                "at least one [[notches]] table is needed".into(),
            ));
        }
        if n > MAX_NOTCHES {
            return Err(bad(
                SpecField::Notches,
                format!("{n} notches; at most {MAX_NOTCHES} are supported"),
            ));
        }
        let wall = r_o - r_i;
        for (j, nt) in spec.notches.iter().enumerate() {
            if !(nt.depth_mm.is_finite() && nt.depth_mm > wall && nt.depth_mm < 2.0 * r_o) {
                return Err(bad(
                    SpecField::Depth(j),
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
                    SpecField::BeamLength(j),
                    format!("{} must be a positive number of mm", nt.beam_length_mm),
                ));
            }
            if !(nt.tooth_height_mm.is_finite() && nt.tooth_height_mm > 0.0) {
                return Err(bad(
                    SpecField::ToothHeight(j),
                    format!("{} must be a positive number of mm", nt.tooth_height_mm),
                ));
            }
            if !(nt.insert_ei_nmm2.is_finite() && nt.insert_ei_nmm2 >= 0.0) {
                return Err(bad(
                    SpecField::InsertStiffness(j),
                    format!("{} must be ≥ 0", nt.insert_ei_nmm2),
                ));
            }
            if !nt.kappa0_per_mm.is_finite() {
                return Err(bad(SpecField::RestAngle(j), "must be finite".into()));
            }
        }
        let w = spec.wire;
        if !(w.mu.is_finite() && w.mu >= 0.0) {
            return Err(bad(SpecField::Mu, format!("{} must be ≥ 0", w.mu)));
        }
        if !w.offset_mm.is_finite() {
            return Err(bad(SpecField::WireOffset, "must be finite".into()));
        }
        if spec.hysteresis && !spec.material.has_unloading_branch() {
            return Err(bad(
                SpecField::Hysteresis,
                match spec.material.kind() {
                    MaterialKind::Linear => {
                        "needs a superelastic material (kind = \"linear\" has no hysteresis)".into()
                    }
                    MaterialKind::Superelastic => format!(
                        "the material {} has no unloading branch (add unloading rows to its curve)",
                        crate::error::echo(spec.material.source())
                    ),
                },
            ));
        }

        if spec.options.solver == SolverKind::Sequential
            && spec.loads.coupling() == Some(Coupling::Full)
        {
            return Err(bad(
                SpecField::Solver,
                format!(
                    "the sequential algorithm solves the notches from the tip one by one, which {} does not allow (its moments depend on the proximal angles too); use solver = \"path\"",
                    spec.loads.keys()
                ),
            ));
        }
        let sections: Vec<Section> = spec
            .notches
            .iter()
            .map(|nt| {
                Section::of_cut(
                    spec.cut,
                    r_o,
                    r_i,
                    nt.depth_mm,
                    spec.options.section_inertia,
                    spec.options.segment_series,
                )
            })
            .collect();
        let fiber = match spec.options.section_law {
            SectionLaw::Paper => vec![None; n],
            SectionLaw::Fiber => fiber_tables(&spec, &sections).map_err(|e| {
                e.unsolvable_at(
                    &file,
                    || "the fiber law's moment–curvature table".into(),
                    || "use the paper's law ([model] section_law = \"paper\", the default) or change [material]".into(),
                )
            })?,
        };
        let mut notches = Vec::with_capacity(n);
        for j in 0..n {
            let nt = spec.notches[j];
            let section = sections[j];
            let lever_mm = section.l_c_mm - w.offset_mm;
            if !(lever_mm > 0.0) {
                return Err(bad(
                    SpecField::WireOffset,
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
                    SpecField::Depth(j),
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
            let mut nm = NotchModel {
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
                theta_rest: 0.0,
                lever_mm,
                fiber: fiber[j].clone(),
            };
            let theta_rest = rest_angle(&nm, &spec.material)
                .map_err(|e| bad(SpecField::Notch(j), format!("no rest angle: {e}")))?;
            if theta_rest >= theta_max {
                return Err(bad(
                    SpecField::RestAngle(j),
                    format!(
                        "notch {} would rest closed: its stress-free angle {:.3}° reaches the closure angle {:.3}°",
                        j + 1,
                        theta_rest.to_degrees(),
                        theta_max.to_degrees()
                    ),
                ));
            }
            nm.theta_rest = theta_rest;
            notches.push(nm);
        }
        // Force scale: the largest tension that closes one notch alone, without friction.
        let force_scale_n = notches
            .iter()
            .map(|nm| nm.loading_moment(&spec.material, nm.theta_max).0 / nm.lever_mm)
            .fold(MIN_FORCE_SCALE_N, f64::max);
        if !force_scale_n.is_finite() {
            return Err(bad(
                SpecField::Material,
                "the moment that closes a notch is not a finite number of N·mm: the material is too stiff for double precision (give a realistic modulus or curve)".into(),
            ));
        }
        Ok(Model {
            spec,
            notches,
            force_scale_n,
            monotone_laws: std::sync::OnceLock::new(),
        })
    }

    /// Every notch's wrap angle β_j(θ) and loading beam moment M_beam,j(θ) non-decreasing
    /// on `[θ_rest, θ_max]` at the angles [`crate::uniqueness`] checks (once per model).
    pub(crate) fn monotone_laws(&self) -> bool {
        *self
            .monotone_laws
            .get_or_init(|| crate::uniqueness::monotone_laws(self))
    }

    /// Stretch of the pull wire per unit tension \[mm/N\] (0: inextensible).
    pub fn wire_compliance_mm_per_n(&self) -> f64 {
        self.spec.pull_wire.compliance_mm_per_n()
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
        self.notches.iter().map(|n| n.closure_strain()).collect()
    }
}

/// Angle at which the beam carries no moment under the loading law: `κ0 L` without an
/// insert; with one, the root of `M(θ) = 0` between 0 and `κ0 L`.
fn rest_angle(nm: &NotchModel, material: &Material) -> Result<f64> {
    let law = &nm.law;
    let theta0 = law.kappa0_per_mm * law.length_mm;
    if law.insert_ei_nmm2 == 0.0 || theta0 == 0.0 {
        return Ok(theta0);
    }
    let m = |t: f64| nm.loading_moment(material, t).0;
    let (a, b) = if theta0 > 0.0 {
        (0.0, theta0)
    } else {
        (theta0, 0.0)
    };
    let root = brent(
        |t| Ok::<f64, ModelError>(m(t)),
        Bracket::new(a, m(a), b, m(b)),
        crate::tolerance::ANGLE_ROOT_RAD,
        200,
    )?;
    Ok(root)
}

/// Margin of a fiber table beyond the largest elastic curvature an open notch reaches.
const FIBER_TABLE_MARGIN: f64 = 1.2;

/// The loading fiber law of every notch, tabulated once per distinct depth.
fn fiber_tables(spec: &ModelSpec, sections: &[Section]) -> Result<Vec<Option<Arc<FiberTable>>>> {
    let mut by_depth: HashMap<u64, Arc<FiberTable>> = HashMap::new();
    let mut out = Vec::with_capacity(sections.len());
    for (j, section) in sections.iter().enumerate() {
        let key = spec.notches[j].depth_mm.to_bits();
        if let Some(t) = by_depth.get(&key) {
            out.push(Some(t.clone()));
            continue;
        }
        // Largest elastic curvature of any notch of this depth while open.
        let reach = spec
            .notches
            .iter()
            .filter(|nt| nt.depth_mm.to_bits() == key)
            .map(|nt| (1.0 / section.l_c_mm - nt.kappa0_per_mm).max(1.0 / section.l_c_mm))
            .fold(0.0, f64::max);
        let pos = FIBER_TABLE_MARGIN * reach;
        let neg = if spec.loads.is_empty() { 0.0 } else { pos };
        let law = FiberLaw::new(section, &spec.material, spec.compression.as_ref());
        let table = Arc::new(FiberTable::loading(law, pos, neg)?);
        by_depth.insert(key, table.clone());
        out.push(Some(table));
    }
    Ok(out)
}
