//! Fittable parameters by name: `<effect>.<param>` for every parameter of every library
//! effect (`friction.mu`, `depth_offset.dg_mm`, `notch_set.theta0_deg[2]`, …; a list
//! parameter by its name alone, `notch_set.theta0_deg`, stands for all its entries),
//! `material.plateau_scale`, `material.youngs_modulus_mpa`, `material.compression_ratio`
//! (fiber law) and `material.temperature_c` (presets).

use crate::config::{Compression, MaterialChoice};
use crate::effects;
use crate::error::{ModelError, Result};
use crate::instrument::{Instrument, InstrumentBuilder};
use crate::model::SectionLaw;
use sidenotch_files::{escape_bounded, quote_input};

/// A parameter of an instrument config.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamRef {
    /// Parameter `param` of effect `effect` (added to the config when absent).
    Effect {
        /// Effect name.
        effect: &'static str,
        /// Parameter name (`theta0_deg[2]` for one entry of a list).
        param: String,
    },
    /// `material.plateau_scale` of a superelastic material.
    PlateauScale,
    /// `material.youngs_modulus_mpa` of a linear material.
    YoungsModulus,
    /// `material.compression_ratio` of the fiber law.
    CompressionRatio,
    /// `material.temperature_c` of a preset.
    Temperature,
}

/// Allowed and fitted range of `material.compression_ratio` (docs/model.md §10: fit in [0.8, 2.0]).
pub const COMPRESSION_RATIO_RANGES: (f64, f64, f64, f64) = (0.1, 10.0, 0.8, 2.0);
/// Allowed and fitted range of `material.temperature_c` \[°C\] (docs/model.md §10: fit in [−20, 80]).
pub const TEMPERATURE_RANGES: (f64, f64, f64, f64) = (-100.0, 200.0, -20.0, 80.0);

const MATERIAL_PARAMS: &str = "material parameters: plateau_scale (superelastic), youngs_modulus_mpa (linear), compression_ratio (fiber law), temperature_c (presets)";

impl ParamRef {
    /// The dotted name.
    pub fn name(&self) -> String {
        match self {
            ParamRef::Effect { effect, param } => format!("{effect}.{param}"),
            ParamRef::PlateauScale => "material.plateau_scale".into(),
            ParamRef::YoungsModulus => "material.youngs_modulus_mpa".into(),
            ParamRef::CompressionRatio => "material.compression_ratio".into(),
            ParamRef::Temperature => "material.temperature_c".into(),
        }
    }

    /// Resolve a dotted name naming one parameter against an instrument.
    pub fn parse(inst: &Instrument, name: &str) -> Result<ParamRef> {
        let mut all = ParamRef::parse_list(inst, name)?;
        if all.len() != 1 {
            return Err(ModelError::request(
                format!("--params {}", escape_bounded(name, 80)),
                format!(
                    "names {} parameters; give one, e.g. {}",
                    all.len(),
                    all.first().map(|p| p.name()).unwrap_or_default()
                ),
            ));
        }
        Ok(all.remove(0))
    }

    /// Resolve a dotted name against an instrument: one parameter, or every entry of a
    /// list parameter named without its index (`notch_set.theta0_deg`).
    pub fn parse_list(inst: &Instrument, name: &str) -> Result<Vec<ParamRef>> {
        let bad =
            |m: String| ModelError::request(format!("--params {}", escape_bounded(name, 80)), m);
        let (head, tail) = name.split_once('.').ok_or_else(|| {
            bad(
                "a parameter is named <effect>.<param> or material.<param>, e.g. friction.mu"
                    .into(),
            )
        })?;
        if head == "material" {
            return Ok(vec![material_param(inst, tail).map_err(bad)?]);
        }
        let entry = effects::lookup(head).ok_or_else(|| {
            bad(format!(
                "unknown effect {}; the library has {}",
                quote_input(head),
                effects::names().join(", ")
            ))
        })?;
        let e = (entry.make)(inst.notches().len());
        let params = e.params();
        let list: Vec<&str> = params
            .iter()
            .map(|p| p.name.as_ref())
            .filter(|n| n.strip_prefix(tail).is_some_and(|r| r.starts_with('[')))
            .collect();
        let chosen: Vec<String> = if params.iter().any(|p| p.name == tail) {
            vec![tail.to_string()]
        } else if !list.is_empty() {
            list.iter().map(|s| s.to_string()).collect()
        } else {
            let known: Vec<String> = params
                .iter()
                .map(|p| format!("{head}.{}", p.name))
                .collect();
            return Err(bad(if known.is_empty() {
                format!("{head} has no parameter")
            } else {
                format!("{head} has {}", known.join(", "))
            }));
        };
        Ok(chosen
            .into_iter()
            .map(|param| ParamRef::Effect {
                effect: entry.name,
                param,
            })
            .collect())
    }

    /// Current value (an absent effect: its starting value).
    pub fn get(&self, inst: &Instrument) -> f64 {
        match self {
            ParamRef::Effect { effect, param } => {
                let from = |e: &dyn effects::Effect| {
                    e.params()
                        .into_iter()
                        .find(|p| p.name == param.as_str())
                        .map(|p| p.value)
                };
                inst.effect(effect)
                    .and_then(from)
                    .or_else(|| {
                        effects::lookup(effect)
                            .and_then(|en| from((en.make)(inst.notches().len()).as_ref()))
                    })
                    .unwrap_or(0.0)
            }
            ParamRef::PlateauScale => inst.material().plateau_scale().unwrap_or(1.0),
            ParamRef::YoungsModulus => match *inst.material() {
                MaterialChoice::Linear { youngs_modulus_mpa } => youngs_modulus_mpa,
                _ => 0.0,
            },
            ParamRef::CompressionRatio => inst.compression().ratio().unwrap_or(1.0),
            ParamRef::Temperature => inst.thermal().temperature_c(),
        }
    }

    /// Set the value in the parts of an instrument, adding the effect when they do not
    /// have it (checked when the parts are built).
    pub fn set(&self, inst: &mut InstrumentBuilder, value: f64) {
        match self {
            ParamRef::Effect { effect, param } => {
                if inst.effect_mut(effect).is_none()
                    && let Some(en) = effects::lookup(effect)
                {
                    inst.effects.push((en.make)(inst.notches.len()));
                }
                if let Some(e) = inst.effects.iter_mut().find(|e| e.name() == *effect) {
                    e.set_param(param, value);
                }
            }
            ParamRef::PlateauScale => {
                inst.material.set_plateau_scale(value);
            }
            ParamRef::YoungsModulus => {
                if let MaterialChoice::Linear { youngs_modulus_mpa } = &mut inst.material {
                    *youngs_modulus_mpa = value;
                }
            }
            ParamRef::CompressionRatio => inst.compression = Compression::Ratio(value),
            ParamRef::Temperature => inst.thermal.temperature_c = Some(value),
        }
    }

    /// The instrument with this parameter at `value`, checked.
    pub fn with(&self, inst: &Instrument, value: f64) -> Result<Instrument> {
        let mut b = inst.to_builder();
        self.set(&mut b, value);
        b.build()
    }

    /// `(allowed min, allowed max, fit low, fit high)`.
    pub fn ranges(&self, inst: &Instrument) -> (f64, f64, f64, f64) {
        match self {
            ParamRef::Effect { effect, param } => effects::lookup(effect)
                .and_then(|en| {
                    (en.make)(inst.notches().len())
                        .params()
                        .into_iter()
                        .find(|p| p.name == param.as_str())
                })
                .map(|p| (p.min, p.max, p.fit_range.0, p.fit_range.1))
                .unwrap_or((f64::MIN, f64::MAX, -1.0, 1.0)),
            ParamRef::PlateauScale => (1e-3, 10.0, 0.5, 1.6),
            ParamRef::YoungsModulus => {
                let e = self.get(inst);
                (1.0, 1e7, 0.3 * e, 3.0 * e)
            }
            ParamRef::CompressionRatio => COMPRESSION_RATIO_RANGES,
            ParamRef::Temperature => TEMPERATURE_RANGES,
        }
    }

    /// The fit range narrowed to where the instrument is still valid (the model builds):
    /// e.g. a depth offset cannot cut through the tube. The current value must be valid.
    pub fn feasible_range(&self, inst: &Instrument) -> (f64, f64) {
        let (_, _, lo, hi) = self.ranges(inst);
        let here = self.get(inst).clamp(lo, hi);
        let valid = |v: f64| self.with(inst, v).is_ok();
        let edge = |target: f64| {
            if valid(target) {
                return target;
            }
            let (mut good, mut bad) = (here, target);
            for _ in 0..40 {
                let mid = 0.5 * (good + bad);
                if valid(mid) { good = mid } else { bad = mid }
            }
            good
        };
        (edge(lo), edge(hi))
    }
}

/// `material.<tail>` of `inst`, or why it does not apply.
fn material_param(inst: &Instrument, tail: &str) -> std::result::Result<ParamRef, String> {
    let linear = matches!(inst.material(), MaterialChoice::Linear { .. });
    match tail {
        "plateau_scale" if linear => Err(
            "the material is linear; fit material.youngs_modulus_mpa, or make it superelastic"
                .into(),
        ),
        "plateau_scale" => Ok(ParamRef::PlateauScale),
        "youngs_modulus_mpa" if linear => Ok(ParamRef::YoungsModulus),
        "youngs_modulus_mpa" => Err(
            "only a linear material has youngs_modulus_mpa; fit material.plateau_scale".into(),
        ),
        "compression_ratio" if inst.options().section_law != SectionLaw::Fiber => Err(
            "applies to the fiber law: set [model] section_law = \"fiber\" (diagnose tries it as the candidate `asymmetry`)".into(),
        ),
        "compression_ratio" if linear => {
            Err("a linear material is the same in tension and compression".into())
        }
        "compression_ratio" if matches!(inst.compression(), Compression::Curve { .. }) => Err(
            "the config gives a measured compression_curve_csv; leave it out to fit the ratio"
                .into(),
        ),
        "compression_ratio" => Ok(ParamRef::CompressionRatio),
        "temperature_c" if !inst.material().is_preset() => Err(
            "only a built-in preset moves with temperature (a measured curve belongs to the temperature it was measured at; a linear material has no plateau)".into(),
        ),
        "temperature_c" => Ok(ParamRef::Temperature),
        _ => Err(MATERIAL_PARAMS.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samples;

    #[test]
    fn names_resolve_and_values_round_trip() {
        let inst = samples::instrument("sample-1").unwrap();
        let mu = ParamRef::parse(&inst, "friction.mu").unwrap();
        assert_eq!(mu.get(&inst), 0.31);
        let inst = mu.with(&inst, 0.25).unwrap();
        assert_eq!(inst.mu(), 0.25);
        let dg = ParamRef::parse(&inst, "depth_offset.dg_mm").unwrap();
        assert_eq!(dg.get(&inst), 0.0);
        let inst = dg.with(&inst, 0.02).unwrap();
        assert!(inst.effect("depth_offset").is_some());
        assert!((inst.model().spec.notches[0].depth_mm - 2.16).abs() < 1e-12);
        let ps = ParamRef::parse(&inst, "material.plateau_scale").unwrap();
        let inst = ps.with(&inst, 0.9).unwrap();
        assert_eq!(ps.get(&inst), 0.9);
        for (bad, needle) in [
            ("mu", "named <effect>.<param>"),
            ("friction.nu", "friction has friction.mu"),
            ("magic.x", "unknown effect `magic`"),
            ("material.youngs_modulus_mpa", "only a linear material"),
            ("hysteresis.x", "hysteresis has no parameter"),
            ("material.compression_ratio", "section_law = \"fiber\""),
            ("material.nu", "material parameters"),
            ("notch_set.theta0_deg", "names 6 parameters"),
        ] {
            let e = ParamRef::parse(&inst, bad).unwrap_err().to_string();
            assert!(e.contains(needle), "{bad}: {e}");
        }
    }

    #[test]
    fn list_parameters_expand_and_round_trip() {
        let inst = samples::instrument("sample-2").unwrap();
        let n = inst.notches().len();
        let all = ParamRef::parse_list(&inst, "notch_set.theta0_deg").unwrap();
        assert_eq!(all.len(), n);
        assert_eq!(all[1].name(), "notch_set.theta0_deg[2]");
        let inst = all[1].with(&inst, 2.5).unwrap();
        let one = ParamRef::parse(&inst, "notch_set.theta0_deg[2]").unwrap();
        assert_eq!(one.get(&inst), 2.5);
        let m = inst.model();
        assert!((m.notches[1].theta_rest - 2.5f64.to_radians()).abs() < 1e-12);
        assert_eq!(m.notches[0].theta_rest, 0.0);
        let t = ParamRef::parse(&inst, "material.temperature_c").unwrap();
        assert_eq!(t.get(&inst), 20.0);
        let inst = t.with(&inst, 37.0).unwrap();
        assert!(inst.model().spec.material.stress_mpa(0.03) > 420.0 + 100.0);
        // The temperature where the lower plateau starts at zero strain bounds the fit.
        let (lo, hi) = t.feasible_range(&inst);
        assert_eq!(hi, 80.0);
        let delta = -0.0052941 * 420.0 / 0.012353;
        assert!((lo - (20.0 + delta / 6.5)).abs() < 1e-6, "{lo}");
    }

    #[test]
    fn feasible_range_stops_before_the_tube_is_cut_through() {
        let inst = samples::instrument("sample-4").unwrap();
        let dg = ParamRef::parse(&inst, "depth_offset.dg_mm").unwrap();
        let (lo, hi) = dg.feasible_range(&inst);
        // Notch 1 is 2.25 deep in a 2.3 tube: at most +0.05 mm.
        assert!(hi < 0.05 && hi > 0.049, "{hi}");
        assert!(lo <= -0.12 + 1e-12, "{lo}");
    }
}
