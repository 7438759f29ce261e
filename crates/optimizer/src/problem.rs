//! The design problem: what the instrument must do, what the shop can cut, how to search.

use serde::Serialize;
use sidenotch_model::effects::{Friction, Hysteresis};
use sidenotch_model::{Instrument, MaterialChoice, Notch, Tube};

use crate::error::{DesignError, Result};

/// Which lumen criterion the envelope constraint uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EnvelopeCriterion {
    /// The lateral extent of the whole outline (max y − min y over both walls of every
    /// tooth and beam, base frame) stays within the lumen diameter (default, stricter).
    Outline,
    /// The paper's criterion (§4.3): the y of every O2_j and O3_j stays below the lumen
    /// diameter.
    Paper,
}

impl EnvelopeCriterion {
    /// The name used in options and outputs.
    pub fn as_str(&self) -> &'static str {
        match self {
            EnvelopeCriterion::Outline => "outline",
            EnvelopeCriterion::Paper => "paper",
        }
    }
}

/// What the search minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// The wire force needed to reach the target angle (default).
    Force,
    /// The bending length Σ (L_j + h_j).
    Length,
    /// The peak outer-fibre strain at the target angle.
    Strain,
}

impl Objective {
    /// The name used in options and outputs.
    pub fn as_str(&self) -> &'static str {
        match self {
            Objective::Force => "force",
            Objective::Length => "length",
            Objective::Strain => "strain",
        }
    }

    /// Every objective, in the order of the Pareto outputs.
    pub const ALL: [Objective; 3] = [Objective::Force, Objective::Length, Objective::Strain];
}

/// What the wire-EDM shop can cut (defaults on each field).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Manufacturing {
    /// EDM wire diameter \[mm\]. Default 0.25.
    pub wire_diameter_mm: f64,
    /// Spark gap \[mm\]. Default 0.02.
    pub spark_gap_mm: f64,
    /// Smallest tooth height h_j \[mm\]. Default 0.5.
    pub min_tooth_mm: f64,
    /// Smallest remaining beam thickness OD − g_j \[mm\]. Default 0.1.
    pub min_beam_mm: f64,
    /// Largest notch opening L_j searched \[mm\]. Default 2.5.
    pub max_opening_mm: f64,
    /// Largest tooth height h_j searched \[mm\]. Default 3.0.
    pub max_tooth_mm: f64,
}

impl Default for Manufacturing {
    fn default() -> Self {
        Manufacturing {
            wire_diameter_mm: 0.25,
            spark_gap_mm: 0.02,
            min_tooth_mm: 0.5,
            min_beam_mm: 0.1,
            max_opening_mm: 2.5,
            max_tooth_mm: 3.0,
        }
    }
}

impl Manufacturing {
    /// Smallest notch opening the wire can cut: wire diameter + 2 × spark gap \[mm\].
    pub fn min_opening_mm(&self) -> f64 {
        self.wire_diameter_mm + 2.0 * self.spark_gap_mm
    }
}

/// Robustness to EDM errors (defaults on each field).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Robustness {
    /// Half-width of the uniform error on every notch dimension (g_j, L_j, h_j) \[mm\].
    /// Default 0.01; 0 switches the robustness analysis off.
    pub tolerance_mm: f64,
    /// Monte Carlo parts per finalist. Default 200.
    pub samples: usize,
    /// Share of parts that must meet every constraint for a design to count as robust.
    /// Default 0.9.
    pub min_yield: f64,
    /// Constraint back-off in standard deviations of the linearised tolerance stack-up
    /// the refinement starts with. Default 2.
    pub backoff: f64,
}

impl Default for Robustness {
    fn default() -> Self {
        Robustness {
            tolerance_mm: 0.01,
            samples: 200,
            min_yield: 0.9,
            backoff: 2.0,
        }
    }
}

/// How hard to search (defaults on each field).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SearchSettings {
    /// Seed of every random source (space-filling sequences, Monte Carlo). Default 1.
    pub seed: u64,
    /// Space-filling samples per notch count (at most 65 536). Default 4096.
    pub samples_per_count: usize,
    /// Designs refined by SQP. Default 4.
    pub finalists: usize,
    /// SQP iterations per finalist at most. Default 40.
    pub sqp_iterations: usize,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            seed: 1,
            samples_per_count: 4096,
            finalists: 4,
            sqp_iterations: 40,
        }
    }
}

/// A design problem: the requirement, the tube and material (a base instrument whose
/// notches are replaced), the limits, the objective and the search settings.
#[derive(Debug, Clone)]
pub struct DesignProblem {
    /// Total bending angle to reach \[rad\].
    pub target_rad: f64,
    /// Lumen diameter the instrument bends in \[mm\].
    pub lumen_mm: f64,
    /// Tube, material and effects (friction, hysteresis, …); its notches are ignored.
    pub base: Instrument,
    /// Largest wire force \[N\]. Default 5.
    pub max_force_n: f64,
    /// Largest outer-fibre strain at closure, every notch. Default 0.06.
    pub strain_limit: f64,
    /// Notch counts searched, inclusive. Default 4..=10.
    pub notch_count: (usize, usize),
    /// Largest bending length Σ (L_j + h_j) \[mm\]. Default 30.
    pub max_length_mm: f64,
    /// Manufacturing limits.
    pub manufacturing: Manufacturing,
    /// Lumen criterion. Default [`EnvelopeCriterion::Outline`].
    pub envelope: EnvelopeCriterion,
    /// What to minimise. Default [`Objective::Force`].
    pub objective: Objective,
    /// Require the notches to close in order from the tip under loading.
    pub tip_first: bool,
    /// Also compute the Pareto front over force × length × strain.
    pub pareto: bool,
    /// Largest Θ_max above the target \[rad\] (closure as a stop near the target), or
    /// `None` (default: the problem, Θ_max ≥ target only).
    pub max_overbend_rad: Option<f64>,
    /// Robustness analysis.
    pub robustness: Robustness,
    /// Search effort.
    pub search: SearchSettings,
}

/// Most notches a design may have.
pub const MAX_DESIGN_NOTCHES: usize = 40;

/// Most Monte Carlo parts per finalist (`--yield-samples`).
pub const MAX_YIELD_SAMPLES: usize = 100_000;

/// Most designs refined by SQP (`--finalists`).
pub const MAX_FINALISTS: usize = 64;

/// Most notch evaluations a design run may plan ([`DesignProblem::work`]): about
/// 11 minutes on two cores at the rate of results/bench.md (the default run's `explore`
/// stage, 4 096 samples × (4 + … + 10) notches in 2.67 s: about 75 000 notch evaluations
/// per second).
pub const MAX_NOTCH_EVALUATIONS: u64 = 50_000_000;

/// The work a design run plans, counted before it starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Work {
    /// Load-curve evaluations of the exploration.
    pub explore: u64,
    /// At most this many of the SQP refinement (every finalist at its iteration limit).
    pub refine: u64,
    /// Monte Carlo parts (every finalist, three rounds of back-off).
    pub parts: u64,
    /// The sum over all of them of the notches evaluated: the cost measure.
    pub notch_evaluations: u64,
}

fn positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if !(v.is_finite() && v > 0.0) {
        return Err(DesignError::input(
            field,
            format!("{v} {unit} must be a positive number"),
        ));
    }
    Ok(())
}

impl DesignProblem {
    /// The problem with every default, for `target_rad` in a lumen of `lumen_mm`, on the
    /// tube, material and effects of `base`.
    pub fn new(target_rad: f64, lumen_mm: f64, base: Instrument) -> DesignProblem {
        DesignProblem {
            target_rad,
            lumen_mm,
            base,
            max_force_n: 5.0,
            strain_limit: 0.06,
            notch_count: (4, 10),
            max_length_mm: 30.0,
            manufacturing: Manufacturing::default(),
            envelope: EnvelopeCriterion::Outline,
            objective: Objective::Force,
            tip_first: false,
            pareto: false,
            max_overbend_rad: None,
            robustness: Robustness::default(),
            search: SearchSettings::default(),
        }
    }

    /// The problem, checked ([`DesignProblem::validate`]): what
    /// [`crate::search::design_checked`] takes, so that a problem checked early (before a
    /// command plans its outputs) is not checked again.
    pub fn checked(&self) -> Result<Checked<'_>> {
        self.validate()?;
        Ok(Checked(self))
    }

    /// Check every input against its range; the error names the option.
    pub fn validate(&self) -> Result<()> {
        let t = self.target_rad;
        if !(t.is_finite() && t > 0.0 && t <= 2.0 * std::f64::consts::PI) {
            return Err(DesignError::input(
                "--target",
                format!("{}° must lie in (0°, 360°]", t.to_degrees()),
            ));
        }
        positive("--lumen", self.lumen_mm, "mm")?;
        positive("--max-force", self.max_force_n, "N")?;
        let e = self.strain_limit;
        if !(e.is_finite() && e > 0.0 && e < 0.2) {
            return Err(DesignError::input(
                "--strain-limit",
                format!("{} % must lie in (0 %, 20 %)", 100.0 * e),
            ));
        }
        let (lo, hi) = self.notch_count;
        if lo == 0 || lo > hi || hi > MAX_DESIGN_NOTCHES {
            return Err(DesignError::input(
                "--notches",
                format!("{lo}..{hi} must be a range within 1..{MAX_DESIGN_NOTCHES}"),
            ));
        }
        positive("--max-length", self.max_length_mm, "mm")?;
        if let Some(o) = self.max_overbend_rad
            && !(o.is_finite() && o >= 0.0)
        {
            return Err(DesignError::input(
                "--max-overbend",
                format!("{}° must be ≥ 0°", o.to_degrees()),
            ));
        }
        let m = &self.manufacturing;
        positive("--wire", m.wire_diameter_mm, "mm")?;
        if !(m.spark_gap_mm.is_finite() && m.spark_gap_mm >= 0.0) {
            return Err(DesignError::input(
                "--spark-gap",
                format!("{} mm must be ≥ 0", m.spark_gap_mm),
            ));
        }
        positive("--min-tooth", m.min_tooth_mm, "mm")?;
        positive("--min-beam", m.min_beam_mm, "mm")?;
        positive("--max-opening", m.max_opening_mm, "mm")?;
        positive("--max-tooth", m.max_tooth_mm, "mm")?;
        if m.max_opening_mm < m.min_opening_mm() {
            return Err(DesignError::input(
                "--max-opening",
                format!(
                    "{} mm is below the smallest opening the wire cuts, wire + 2 × gap = {} mm",
                    m.max_opening_mm,
                    m.min_opening_mm()
                ),
            ));
        }
        if m.max_tooth_mm < m.min_tooth_mm {
            return Err(DesignError::input(
                "--max-tooth",
                format!(
                    "{} mm is below --min-tooth {} mm",
                    m.max_tooth_mm, m.min_tooth_mm
                ),
            ));
        }
        let od = self.base.outer_diameter_mm();
        let wall = 0.5 * (od - self.base.inner_diameter_mm());
        if m.min_beam_mm >= od - wall {
            return Err(DesignError::input(
                "--min-beam",
                format!(
                    "{} mm leaves no depth to cut: a notch must open the lumen (depth > wall {} mm), so the beam is thinner than OD − wall = {} mm",
                    m.min_beam_mm,
                    wall,
                    od - wall
                ),
            ));
        }
        let r = &self.robustness;
        if !(r.tolerance_mm.is_finite() && r.tolerance_mm >= 0.0 && r.tolerance_mm < 0.1) {
            return Err(DesignError::input(
                "--tolerance",
                format!("{} mm must lie in [0, 0.1) mm", r.tolerance_mm),
            ));
        }
        if r.tolerance_mm > 0.0 && r.samples == 0 {
            return Err(DesignError::input("--yield-samples", "must be ≥ 1"));
        }
        if !(r.min_yield.is_finite() && (0.0..=1.0).contains(&r.min_yield)) {
            return Err(DesignError::input(
                "--min-yield",
                format!("{} must lie in [0, 1]", r.min_yield),
            ));
        }
        if !(r.backoff.is_finite() && r.backoff >= 0.0) {
            return Err(DesignError::input(
                "--backoff",
                format!("{} must be ≥ 0", r.backoff),
            ));
        }
        let s = &self.search;
        if s.samples_per_count == 0 || s.samples_per_count > 1 << 16 {
            return Err(DesignError::input(
                "--samples",
                format!("{} must lie in 1..=65536", s.samples_per_count),
            ));
        }
        if s.finalists == 0 || s.finalists > MAX_FINALISTS {
            return Err(DesignError::input(
                "--finalists",
                format!("{} must lie in 1..={MAX_FINALISTS}", s.finalists),
            ));
        }
        if r.samples > MAX_YIELD_SAMPLES {
            return Err(DesignError::input(
                "--yield-samples",
                format!("{} must be at most {MAX_YIELD_SAMPLES}", r.samples),
            ));
        }
        let w = self.work();
        if w.notch_evaluations > MAX_NOTCH_EVALUATIONS {
            return Err(DesignError::input(
                "--samples",
                format!(
                    "{} per notch count over --notches {lo}..{hi} (with {} finalists and {} parts each) plans {:.1e} notch evaluations, at most {:.0e} (about 11 minutes on two cores): lower --samples or --yield-samples, or narrow --notches",
                    s.samples_per_count,
                    s.finalists,
                    r.samples,
                    w.notch_evaluations as f64,
                    MAX_NOTCH_EVALUATIONS as f64
                ),
            ));
        }
        Ok(())
    }

    /// The work this problem plans, from its counts alone (an upper bound for the
    /// refinement: every finalist at its iteration limit with 3n + 2 evaluations each).
    pub fn work(&self) -> Work {
        let (lo, hi) = self.notch_count;
        let (lo, hi) = (lo as u64, (hi as u64).max(lo as u64));
        let s = &self.search;
        let counts = hi - lo + 1;
        let explore = s.samples_per_count as u64 * counts;
        let notch_sum = (lo + hi) * counts / 2;
        let finalists = (s.finalists as u64).min(counts);
        let refine = finalists * (3 * hi + 2) * s.sqp_iterations as u64;
        let parts = if self.robustness.tolerance_mm > 0.0 {
            3 * finalists * self.robustness.samples as u64
        } else {
            0
        };
        Work {
            explore,
            refine,
            parts,
            notch_evaluations: s.samples_per_count as u64 * notch_sum + (refine + parts) * hi,
        }
    }

    /// Friction coefficient of the base instrument (0 without friction).
    pub fn mu(&self) -> f64 {
        self.base.mu()
    }

    /// A one-line description of the material (and its temperature of use when it is not
    /// the law's reference).
    pub fn material_name(&self) -> String {
        let name = self.material_law_name();
        let th = &self.base.thermal();
        if th.delta_mpa() == 0.0 {
            name
        } else {
            format!(
                "{name} at {} °C (law at {} °C, {} MPa/K)",
                th.temperature_c(),
                th.reference_c(),
                th.rate_mpa_per_k()
            )
        }
    }

    fn material_law_name(&self) -> String {
        match &self.base.material() {
            MaterialChoice::Linear { youngs_modulus_mpa } => {
                format!("linear, E = {youngs_modulus_mpa} MPa")
            }
            MaterialChoice::Preset {
                name,
                plateau_scale,
            } => {
                if *plateau_scale == 1.0 {
                    name.clone()
                } else {
                    format!("{name} × {}", short(*plateau_scale))
                }
            }
            MaterialChoice::Curve {
                path,
                plateau_scale,
                ..
            } => {
                if *plateau_scale == 1.0 {
                    path.clone()
                } else {
                    format!("{path} × {}", short(*plateau_scale))
                }
            }
        }
    }
}

/// A scale with 4 decimals at most, trailing zeros trimmed.
fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The material of a design problem built from options.
#[derive(Debug, Clone, PartialEq)]
pub enum BaseMaterial {
    /// A superelastic preset (`niti-annealed`).
    Preset(String),
    /// A measured stress–strain curve (CSV).
    Curve(std::path::PathBuf),
    /// Linear elastic with this Young's modulus \[MPa\].
    Linear(f64),
}

/// The base instrument of a design problem from options: tube OD × ID, material, friction
/// μ (no friction effect when 0) and hysteresis (superelastic materials with an unloading
/// branch). The single notch is a placeholder the search replaces.
pub fn base_instrument(
    outer_diameter_mm: f64,
    inner_diameter_mm: f64,
    material: &BaseMaterial,
    mu: f64,
) -> Result<Instrument> {
    if !(outer_diameter_mm.is_finite()
        && inner_diameter_mm.is_finite()
        && inner_diameter_mm > 0.0
        && outer_diameter_mm > inner_diameter_mm)
    {
        return Err(DesignError::input(
            "--tube",
            format!(
                "{outer_diameter_mm}x{inner_diameter_mm} mm: the outer diameter must exceed the inner one, both positive"
            ),
        ));
    }
    if !(mu.is_finite() && mu >= 0.0) {
        return Err(DesignError::input("--mu", format!("{mu} must be ≥ 0")));
    }
    let depth = 0.5 * (outer_diameter_mm + 0.5 * (outer_diameter_mm - inner_diameter_mm));
    let choice = match material {
        BaseMaterial::Preset(name) => MaterialChoice::preset(name),
        BaseMaterial::Curve(path) => MaterialChoice::curve_csv_in(
            "<design options>",
            std::path::Path::new("."),
            &path.display().to_string(),
        )?,
        BaseMaterial::Linear(e) => MaterialChoice::linear(*e),
    };
    // Hysteresis is on for superelastic materials that have an unloading branch.
    let with_hysteresis = match material {
        BaseMaterial::Preset(_) => true,
        BaseMaterial::Curve(_) => choice.material()?.has_unloading_branch(),
        BaseMaterial::Linear(_) => false,
    };
    let mut parts = Instrument::builder(
        Tube::new(outer_diameter_mm, inner_diameter_mm),
        vec![Notch::new(depth, 1.0, 1.0)],
        choice,
    )
    .name("design")
    .source("<design options>");
    if mu > 0.0 {
        parts = parts.effect(Friction { mu });
    }
    if with_hysteresis {
        parts = parts.effect(Hysteresis {});
    }
    Ok(parts.build()?)
}

/// A [`DesignProblem`] that passed [`DesignProblem::validate`] (made only by
/// [`DesignProblem::checked`]).
#[derive(Debug, Clone, Copy)]
pub struct Checked<'p>(&'p DesignProblem);

impl<'p> Checked<'p> {
    /// The problem.
    pub fn problem(&self) -> &'p DesignProblem {
        self.0
    }
}
