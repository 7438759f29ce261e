//! The options of `sidenotch-design` and their parsing into a design problem.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Parser, ValueEnum};
use sidenotch_model::Instrument;
use sidenotch_optimizer::{DesignProblem, EnvelopeCriterion, Objective, base_instrument};

use super::MaterialArg;
use crate::error::input;
use crate::quantity::{AngleRad, CountRange, ForceN, LengthMm, Share, TemperatureC, TubeSize};

/// Lumen criteria of `--envelope`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EnvelopeArg {
    /// Lateral extent of the whole outline within the lumen (default, stricter).
    Outline,
    /// y of every O2/O3 below the lumen diameter (paper §4.3).
    Paper,
}

/// Objectives of `--objective`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// Wire force needed to reach the target.
    Force,
    /// Bending length Σ (L_j + h_j).
    Length,
    /// Peak strain at the target.
    Strain,
}

/// Design a side-notched tube instrument: notch depths, openings and tooth heights that
/// reach a bending angle inside a lumen, proven by the forward model.
#[derive(Parser, Debug)]
#[command(name = "sidenotch-design", version, long_about = None)]
pub struct DesignArgs {
    /// Total bending angle to reach, e.g. 180deg, 3.14rad (a bare number is degrees).
    #[arg(long, value_name = "ANGLE", allow_hyphen_values = true)]
    pub target: AngleRad,
    /// Diameter of the lumen the instrument bends in, e.g. 12mm, 1.2cm.
    #[arg(long, value_name = "DIAMETER", allow_hyphen_values = true)]
    pub lumen: LengthMm,
    /// Tube outer × inner diameter, e.g. 2.3x2.0mm.
    #[arg(
        long,
        value_name = "ODxID",
        default_value = "2.3x2.0mm",
        allow_hyphen_values = true
    )]
    pub tube: TubeSize,
    /// Material: a preset (niti-annealed), a stress–strain CSV, or linear:E (MPa).
    #[arg(
        long,
        value_name = "MATERIAL",
        default_value = "niti-annealed",
        allow_hyphen_values = true
    )]
    pub material: MaterialArg,
    /// Wire friction coefficient μ (0: no friction).
    #[arg(
        long,
        value_name = "MU",
        default_value = "0.2",
        allow_hyphen_values = true
    )]
    pub mu: f64,
    /// Take tube, material and effects from this config instead (its notches are ignored;
    /// --tube, --material and --mu are then not used).
    #[arg(long, value_name = "CONFIG")]
    pub like: Option<PathBuf>,
    /// Temperature of use, e.g. 37C (body) or 310.15K: the preset's plateaus move by
    /// stress_rate_mpa_per_k per kelvin from the law's reference temperature (a bench
    /// calibration at 20 °C by default). Default: the reference temperature.
    #[arg(long, value_name = "TEMP", allow_hyphen_values = true)]
    pub temperature: Option<TemperatureC>,
    /// Largest wire force, e.g. 5N, 500mN.
    #[arg(
        long,
        value_name = "FORCE",
        default_value = "5N",
        allow_hyphen_values = true
    )]
    pub max_force: ForceN,
    /// Largest outer-fibre strain at closure, e.g. 6% or 0.06.
    #[arg(
        long,
        value_name = "STRAIN",
        default_value = "6%",
        allow_hyphen_values = true
    )]
    pub strain_limit: Share,
    /// Notch counts searched: N or LO..HI.
    #[arg(
        long,
        value_name = "RANGE",
        default_value = "4..10",
        allow_hyphen_values = true
    )]
    pub notches: CountRange,
    /// Largest bending length Σ (L_j + h_j).
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "30mm",
        allow_hyphen_values = true
    )]
    pub max_length: LengthMm,
    /// EDM wire diameter.
    #[arg(
        long,
        value_name = "DIAMETER",
        default_value = "0.25mm",
        allow_hyphen_values = true
    )]
    pub wire: LengthMm,
    /// Spark gap (the smallest opening is wire + 2 × gap).
    #[arg(
        long,
        value_name = "GAP",
        default_value = "0.02mm",
        allow_hyphen_values = true
    )]
    pub spark_gap: LengthMm,
    /// Smallest tooth height.
    #[arg(
        long,
        value_name = "HEIGHT",
        default_value = "0.5mm",
        allow_hyphen_values = true
    )]
    pub min_tooth: LengthMm,
    /// Smallest remaining beam thickness OD − g.
    #[arg(
        long,
        value_name = "THICKNESS",
        default_value = "0.1mm",
        allow_hyphen_values = true
    )]
    pub min_beam: LengthMm,
    /// Largest notch opening searched.
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "2.5mm",
        allow_hyphen_values = true
    )]
    pub max_opening: LengthMm,
    /// Largest tooth height searched.
    #[arg(
        long,
        value_name = "HEIGHT",
        default_value = "3mm",
        allow_hyphen_values = true
    )]
    pub max_tooth: LengthMm,
    /// Lumen criterion.
    #[arg(long, value_enum, default_value_t = EnvelopeArg::Outline)]
    pub envelope: EnvelopeArg,
    /// What to minimise.
    #[arg(long, value_enum, default_value_t = ObjectiveArg::Force)]
    pub objective: ObjectiveArg,
    /// Also compute the Pareto front over force × length × strain (pareto.csv, plots).
    #[arg(long)]
    pub pareto: bool,
    /// Require the notches to close in order from the tip.
    #[arg(long)]
    pub tip_first: bool,
    /// Allow Θ_max at most this far above the target, so that closure stops the bend
    /// near it (not a constraint by default), e.g. 20deg.
    #[arg(long, value_name = "ANGLE")]
    pub max_overbend: Option<AngleRad>,
    /// EDM error (±, uniform) on every notch dimension for the yield; 0 turns it off.
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "0.01mm",
        allow_hyphen_values = true
    )]
    pub tolerance: LengthMm,
    /// Monte Carlo parts per refined design.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub yield_samples: usize,
    /// Yield a design must keep, e.g. 90%.
    #[arg(
        long,
        value_name = "SHARE",
        default_value = "90%",
        allow_hyphen_values = true
    )]
    pub min_yield: Share,
    /// Space-filling samples per notch count (at most 65536).
    #[arg(long, value_name = "N", default_value_t = 4096)]
    pub samples: usize,
    /// Designs refined by SQP.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub finalists: usize,
    /// Seed of every random source.
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    pub seed: u64,
    /// Output folder. Default: results/design-<target>-<lumen>/.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print summary.json instead of the report.
    #[arg(long)]
    pub json: bool,
    /// Do not draw the plots.
    #[arg(long)]
    pub no_plot: bool,
    /// Overwrite files of an earlier run in the output folder.
    #[arg(long)]
    pub force: bool,
    /// Leave the run's own timings out of summary.json (null), so that the same inputs and
    /// seed give the same bytes.
    #[arg(long)]
    pub reproducible: bool,
}

/// A value with 4 decimals at most, trailing zeros trimmed (for the report).
pub(super) fn short(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

impl DesignArgs {
    /// The design problem the options state.
    pub fn problem(&self) -> Result<DesignProblem> {
        let base = match &self.like {
            Some(path) => {
                let inst = Instrument::load(path)?;
                // An effect with one value per notch (rest angles) belongs to that
                // instrument's notches, not to the stock: a new design starts without it.
                let per_notch = |name: &str| {
                    sidenotch_model::effects::lookup(name)
                        .is_some_and(|e| (e.make)(1).params().len() != (e.make)(2).params().len())
                };
                let dropped: Vec<&'static str> = inst
                    .effects()
                    .iter()
                    .map(|e| e.name())
                    .filter(|n| per_notch(n))
                    .collect();
                if dropped.is_empty() {
                    inst
                } else {
                    eprintln!(
                        "--like {}: {} left out (one value per notch of that instrument, not a property of the stock)",
                        path.display(),
                        dropped.join(", ")
                    );
                    inst.to_builder()
                        .without_effects(|e| per_notch(e.name()))
                        .build()?
                }
            }
            None => {
                let (od, id) = (self.tube.od_mm(), self.tube.id_mm());
                base_instrument(od, id, &self.material.base("--material")?, self.mu)?
            }
        };
        let mut base = base;
        if let Some(t) = self.temperature {
            if !base.material().is_preset() {
                return Err(input(
                    "--temperature: only a built-in preset moves with temperature (a measured curve belongs to the temperature it was measured at; a linear material has no plateau)",
                ));
            }
            base = base
                .to_builder()
                .temperature_c(t.celsius())
                .build()
                .map_err(|e| input(format!("--temperature: {e}")))?;
        }
        let mut p = DesignProblem::new(self.target.rad(), self.lumen.mm(), base);
        p.max_force_n = self.max_force.n();
        p.strain_limit = self.strain_limit.fraction();
        p.notch_count = (self.notches.lo, self.notches.hi);
        p.max_length_mm = self.max_length.mm();
        let m = &mut p.manufacturing;
        m.wire_diameter_mm = self.wire.mm();
        m.spark_gap_mm = self.spark_gap.mm();
        m.min_tooth_mm = self.min_tooth.mm();
        m.min_beam_mm = self.min_beam.mm();
        m.max_opening_mm = self.max_opening.mm();
        m.max_tooth_mm = self.max_tooth.mm();
        p.envelope = match self.envelope {
            EnvelopeArg::Outline => EnvelopeCriterion::Outline,
            EnvelopeArg::Paper => EnvelopeCriterion::Paper,
        };
        p.objective = match self.objective {
            ObjectiveArg::Force => Objective::Force,
            ObjectiveArg::Length => Objective::Length,
            ObjectiveArg::Strain => Objective::Strain,
        };
        p.pareto = self.pareto;
        p.tip_first = self.tip_first;
        p.max_overbend_rad = self.max_overbend.map(AngleRad::rad);
        p.robustness.tolerance_mm = self.tolerance.mm();
        p.robustness.samples = self.yield_samples;
        p.robustness.min_yield = self.min_yield.fraction();
        p.search.samples_per_count = self.samples;
        p.search.finalists = self.finalists;
        p.search.seed = self.seed;
        Ok(p)
    }
}
