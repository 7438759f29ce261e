//! Fittable parameters by name: `<effect>.<param>` for every parameter of every library
//! effect (`friction.mu`, `depth_offset.dg_mm`, …), `material.plateau_scale` and
//! `material.youngs_modulus_mpa`.

use sidenotch_model::{Instrument, MaterialChoice, effects};

use crate::error::{MeasureError, Result};

/// A parameter of an instrument config.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamRef {
    /// Parameter `param` of effect `effect` (added to the config when absent).
    Effect {
        /// Effect name.
        effect: &'static str,
        /// Parameter name.
        param: &'static str,
    },
    /// `material.plateau_scale` of a superelastic material.
    PlateauScale,
    /// `material.youngs_modulus_mpa` of a linear material.
    YoungsModulus,
}

impl ParamRef {
    /// The dotted name.
    pub fn name(&self) -> String {
        match self {
            ParamRef::Effect { effect, param } => format!("{effect}.{param}"),
            ParamRef::PlateauScale => "material.plateau_scale".into(),
            ParamRef::YoungsModulus => "material.youngs_modulus_mpa".into(),
        }
    }

    /// Resolve a dotted name against an instrument.
    pub fn parse(inst: &Instrument, name: &str) -> Result<ParamRef> {
        let bad = |m: String| MeasureError::request(format!("--params {name}"), m);
        let (head, tail) = name.split_once('.').ok_or_else(|| {
            bad(
                "a parameter is named <effect>.<param> or material.<param>, e.g. friction.mu"
                    .into(),
            )
        })?;
        if head == "material" {
            return match (tail, &inst.material) {
                ("plateau_scale", MaterialChoice::Linear { .. }) => Err(bad(
                    "the material is linear; fit material.youngs_modulus_mpa, or make it superelastic".into(),
                )),
                ("plateau_scale", _) => Ok(ParamRef::PlateauScale),
                ("youngs_modulus_mpa", MaterialChoice::Linear { .. }) => Ok(ParamRef::YoungsModulus),
                ("youngs_modulus_mpa", _) => Err(bad("only a linear material has youngs_modulus_mpa; fit material.plateau_scale".into())),
                _ => Err(bad("material parameters: plateau_scale (superelastic), youngs_modulus_mpa (linear)".into())),
            };
        }
        let entry = effects::lookup(head).ok_or_else(|| {
            bad(format!(
                "unknown effect `{head}`; the library has {}",
                effects::names().join(", ")
            ))
        })?;
        let e = (entry.make)();
        let p = e
            .params()
            .into_iter()
            .find(|p| p.name == tail)
            .ok_or_else(|| {
                let known: Vec<String> = e
                    .params()
                    .iter()
                    .map(|p| format!("{head}.{}", p.name))
                    .collect();
                bad(if known.is_empty() {
                    format!("{head} has no parameter")
                } else {
                    format!("{head} has {}", known.join(", "))
                })
            })?;
        Ok(ParamRef::Effect {
            effect: entry.name,
            param: p.name,
        })
    }

    /// Current value (an absent effect: its starting value).
    pub fn get(&self, inst: &Instrument) -> f64 {
        match self {
            ParamRef::Effect { effect, param } => {
                let from = |e: &dyn effects::Effect| {
                    e.params()
                        .into_iter()
                        .find(|p| p.name == *param)
                        .map(|p| p.value)
                };
                inst.effect(effect)
                    .and_then(from)
                    .or_else(|| effects::lookup(effect).and_then(|en| from((en.make)().as_ref())))
                    .unwrap_or(0.0)
            }
            ParamRef::PlateauScale => inst.material.plateau_scale().unwrap_or(1.0),
            ParamRef::YoungsModulus => match inst.material {
                MaterialChoice::Linear { youngs_modulus_mpa } => youngs_modulus_mpa,
                _ => 0.0,
            },
        }
    }

    /// Set the value, adding the effect when the config does not have it.
    pub fn set(&self, inst: &mut Instrument, value: f64) {
        match self {
            ParamRef::Effect { effect, param } => {
                if inst.effect(effect).is_none()
                    && let Some(en) = effects::lookup(effect)
                {
                    inst.effects.push((en.make)());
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
        }
    }

    /// `(allowed min, allowed max, fit low, fit high)`.
    pub fn ranges(&self, inst: &Instrument) -> (f64, f64, f64, f64) {
        match self {
            ParamRef::Effect { effect, param } => effects::lookup(effect)
                .and_then(|en| (en.make)().params().into_iter().find(|p| p.name == *param))
                .map(|p| (p.min, p.max, p.fit_range.0, p.fit_range.1))
                .unwrap_or((f64::MIN, f64::MAX, -1.0, 1.0)),
            ParamRef::PlateauScale => (1e-3, 10.0, 0.5, 1.6),
            ParamRef::YoungsModulus => {
                let e = self.get(inst);
                (1.0, 1e7, 0.3 * e, 3.0 * e)
            }
        }
    }

    /// The fit range narrowed to where the instrument is still valid (the model builds):
    /// e.g. a depth offset cannot cut through the tube. The current value must be valid.
    pub fn feasible_range(&self, inst: &Instrument) -> (f64, f64) {
        let (_, _, lo, hi) = self.ranges(inst);
        let here = self.get(inst).clamp(lo, hi);
        let valid = |v: f64| {
            let mut i = inst.clone();
            self.set(&mut i, v);
            i.model().is_ok()
        };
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

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::samples;

    #[test]
    fn names_resolve_and_values_round_trip() {
        let mut inst = samples::instrument("sample-1").unwrap();
        let mu = ParamRef::parse(&inst, "friction.mu").unwrap();
        assert_eq!(mu.get(&inst), 0.31);
        mu.set(&mut inst, 0.25);
        assert_eq!(inst.model().unwrap().spec.wire.mu, 0.25);
        let dg = ParamRef::parse(&inst, "depth_offset.dg_mm").unwrap();
        assert_eq!(dg.get(&inst), 0.0);
        dg.set(&mut inst, 0.02);
        assert!(inst.effect("depth_offset").is_some());
        assert!((inst.model().unwrap().spec.notches[0].depth_mm - 2.16).abs() < 1e-12);
        let ps = ParamRef::parse(&inst, "material.plateau_scale").unwrap();
        ps.set(&mut inst, 0.9);
        assert_eq!(ps.get(&inst), 0.9);
        for (bad, needle) in [
            ("mu", "named <effect>.<param>"),
            ("friction.nu", "friction has friction.mu"),
            ("magic.x", "unknown effect `magic`"),
            ("material.youngs_modulus_mpa", "only a linear material"),
            ("hysteresis.x", "hysteresis has no parameter"),
        ] {
            let e = ParamRef::parse(&inst, bad).unwrap_err().to_string();
            assert!(e.contains(needle), "{bad}: {e}");
        }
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
