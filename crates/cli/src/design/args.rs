//! The options of `sidenotch-design` and their parsing into a design problem.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Parser, ValueEnum};
use sidenotch_model::Instrument;
use sidenotch_optimizer::{
    BaseMaterial, DesignProblem, EnvelopeCriterion, Objective, base_instrument,
};

use crate::args::{LENGTH_UNITS, parse_length, parse_quantity, parse_temperature};
use crate::error::input;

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
    pub target: String,
    /// Diameter of the lumen the instrument bends in, e.g. 12mm, 1.2cm.
    #[arg(long, value_name = "DIAMETER", allow_hyphen_values = true)]
    pub lumen: String,
    /// Tube outer × inner diameter, e.g. 2.3x2.0mm.
    #[arg(
        long,
        value_name = "ODxID",
        default_value = "2.3x2.0mm",
        allow_hyphen_values = true
    )]
    pub tube: String,
    /// Material: a preset (niti-annealed), a stress–strain CSV, or linear:E (MPa).
    #[arg(
        long,
        value_name = "MATERIAL",
        default_value = "niti-annealed",
        allow_hyphen_values = true
    )]
    pub material: String,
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
    pub temperature: Option<String>,
    /// Largest wire force, e.g. 5N, 500mN.
    #[arg(
        long,
        value_name = "FORCE",
        default_value = "5N",
        allow_hyphen_values = true
    )]
    pub max_force: String,
    /// Largest outer-fibre strain at closure, e.g. 6% or 0.06.
    #[arg(
        long,
        value_name = "STRAIN",
        default_value = "6%",
        allow_hyphen_values = true
    )]
    pub strain_limit: String,
    /// Notch counts searched: N or LO..HI.
    #[arg(
        long,
        value_name = "RANGE",
        default_value = "4..10",
        allow_hyphen_values = true
    )]
    pub notches: String,
    /// Largest bending length Σ (L_j + h_j).
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "30mm",
        allow_hyphen_values = true
    )]
    pub max_length: String,
    /// EDM wire diameter.
    #[arg(
        long,
        value_name = "DIAMETER",
        default_value = "0.25mm",
        allow_hyphen_values = true
    )]
    pub wire: String,
    /// Spark gap (the smallest opening is wire + 2 × gap).
    #[arg(
        long,
        value_name = "GAP",
        default_value = "0.02mm",
        allow_hyphen_values = true
    )]
    pub spark_gap: String,
    /// Smallest tooth height.
    #[arg(
        long,
        value_name = "HEIGHT",
        default_value = "0.5mm",
        allow_hyphen_values = true
    )]
    pub min_tooth: String,
    /// Smallest remaining beam thickness OD − g.
    #[arg(
        long,
        value_name = "THICKNESS",
        default_value = "0.1mm",
        allow_hyphen_values = true
    )]
    pub min_beam: String,
    /// Largest notch opening searched.
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "2.5mm",
        allow_hyphen_values = true
    )]
    pub max_opening: String,
    /// Largest tooth height searched.
    #[arg(
        long,
        value_name = "HEIGHT",
        default_value = "3mm",
        allow_hyphen_values = true
    )]
    pub max_tooth: String,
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
    pub max_overbend: Option<String>,
    /// EDM error (±, uniform) on every notch dimension for the yield; 0 turns it off.
    #[arg(
        long,
        value_name = "LENGTH",
        default_value = "0.01mm",
        allow_hyphen_values = true
    )]
    pub tolerance: String,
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
    pub min_yield: String,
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

const ANGLE_UNITS: &[(&str, f64)] = &[
    ("deg", std::f64::consts::PI / 180.0),
    ("°", std::f64::consts::PI / 180.0),
    ("rad", 1.0),
    ("", std::f64::consts::PI / 180.0),
];
const FORCE_UNITS: &[(&str, f64)] = &[("N", 1.0), ("mN", 1e-3)];
const SHARE_UNITS: &[(&str, f64)] = &[("%", 0.01)];

/// An angle \[rad\]; a bare number is in degrees.
pub fn parse_angle(text: &str, what: &str) -> Result<f64> {
    let t = text.trim();
    let bare = t.parse::<f64>().is_ok();
    let v = parse_quantity(t, ANGLE_UNITS, what)?;
    Ok(if bare { v.to_radians() } else { v })
}

/// `ODxID` with an optional length unit, e.g. `2.3x2.0mm` → (2.3, 2.0).
pub fn parse_tube(text: &str) -> Result<(f64, f64)> {
    let t = text.trim();
    let (unit, factor) = LENGTH_UNITS
        .iter()
        .find(|(u, _)| t.ends_with(u))
        .map(|(u, f)| (*u, *f))
        .unwrap_or(("", 1.0));
    let body = &t[..t.len() - unit.len()];
    let parts: Vec<&str> = body.split(['x', 'X', '×']).collect();
    if parts.len() != 2 {
        return Err(input(format!(
            "--tube: `{text}` must be OD x ID, e.g. 2.3x2.0mm"
        )));
    }
    let od = parse_quantity(parts[0], &[], "--tube")? * factor;
    let id = parse_quantity(parts[1], &[], "--tube")? * factor;
    Ok((od, id))
}

/// `N` or `LO..HI` (also `LO-HI`).
pub fn parse_count_range(text: &str) -> Result<(usize, usize)> {
    let t = text.trim();
    let bad = || {
        input(format!(
            "--notches: `{text}` must be a count (6) or a range (4..10)"
        ))
    };
    let parse = |s: &str| s.trim().parse::<usize>().map_err(|_| bad());
    if let Some((a, b)) = t.split_once("..").or_else(|| t.split_once('-')) {
        Ok((parse(a)?, parse(b.trim_start_matches('='))?))
    } else {
        let n = parse(t)?;
        Ok((n, n))
    }
}

/// A share in [0, 1] from `90%` or `0.9`.
fn parse_share(text: &str, what: &str) -> Result<f64> {
    parse_quantity(text, SHARE_UNITS, what)
}

/// The material option.
fn parse_material(text: &str) -> Result<BaseMaterial> {
    let t = text.trim();
    if let Some(e) = t.strip_prefix("linear:") {
        let e = parse_quantity(e, &[("MPa", 1.0), ("GPa", 1e3)], "--material")?;
        return Ok(BaseMaterial::Linear(e));
    }
    if t.ends_with(".csv") {
        let p = PathBuf::from(t);
        let abs = p
            .canonicalize()
            .map_err(|e| input(format!("--material: {t}: {e}")))?;
        return Ok(BaseMaterial::Curve(abs));
    }
    Ok(BaseMaterial::Preset(t.to_string()))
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

/// Degrees from radians lose the last digit (180 → 179.99999999999997): round to 1e-9.
pub(super) fn round9(v: f64) -> f64 {
    (v * 1e9).round() / 1e9
}

/// `180deg`, `92.5deg`: short names for folders.
pub(super) fn short_name(v: f64, unit: &str) -> String {
    let s = format!("{:.3}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s}{unit}")
}

impl DesignArgs {
    /// The design problem the options state.
    pub fn problem(&self) -> Result<DesignProblem> {
        let target = parse_angle(&self.target, "--target")?;
        let lumen = parse_length(&self.lumen, "--lumen")?;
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
                let (od, id) = parse_tube(&self.tube)?;
                base_instrument(od, id, &parse_material(&self.material)?, self.mu)?
            }
        };
        let mut base = base;
        if let Some(t) = &self.temperature {
            let t = parse_temperature(t)?;
            if !base.material().is_preset() {
                return Err(input(
                    "--temperature: only a built-in preset moves with temperature (a measured curve belongs to the temperature it was measured at; a linear material has no plateau)",
                ));
            }
            base = base
                .to_builder()
                .temperature_c(t)
                .build()
                .map_err(|e| input(format!("--temperature: {e}")))?;
        }
        let mut p = DesignProblem::new(target, lumen, base);
        p.max_force_n = parse_quantity(&self.max_force, FORCE_UNITS, "--max-force")?;
        let strain = parse_share(&self.strain_limit, "--strain-limit")?;
        p.strain_limit = strain;
        p.notch_count = parse_count_range(&self.notches)?;
        p.max_length_mm = parse_length(&self.max_length, "--max-length")?;
        let m = &mut p.manufacturing;
        m.wire_diameter_mm = parse_length(&self.wire, "--wire")?;
        m.spark_gap_mm = parse_length(&self.spark_gap, "--spark-gap")?;
        m.min_tooth_mm = parse_length(&self.min_tooth, "--min-tooth")?;
        m.min_beam_mm = parse_length(&self.min_beam, "--min-beam")?;
        m.max_opening_mm = parse_length(&self.max_opening, "--max-opening")?;
        m.max_tooth_mm = parse_length(&self.max_tooth, "--max-tooth")?;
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
        p.max_overbend_rad = self
            .max_overbend
            .as_deref()
            .map(|t| parse_angle(t, "--max-overbend"))
            .transpose()?;
        p.robustness.tolerance_mm = parse_length(&self.tolerance, "--tolerance")?;
        p.robustness.samples = self.yield_samples;
        p.robustness.min_yield = parse_share(&self.min_yield, "--min-yield")?;
        p.search.samples_per_count = self.samples;
        p.search.finalists = self.finalists;
        p.search.seed = self.seed;
        Ok(p)
    }
}
