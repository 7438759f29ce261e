//! Is a fitted value physical? Every parameter has a typical range (the effect's
//! [`Param::typical`](sidenotch_model::effects::Param), the material's below, or the
//! data's own zero-tension readings for rest angles); a fit outside it, or on an end of
//! the range searched, is "standing in for something else": it lowers the error by
//! absorbing a residual of another cause. An effect whose parameters stay at the value
//! that switches it off is not credited at all, and an effect the bench could not have
//! had (`[bench]`) is not credited either. Sources of the ranges: docs/effects.md.

use serde::Serialize;
use sidenotch_model::{Instrument, Phase, effects};

use crate::data::{Measurements, Quantity};
use crate::fit::FittedParam;
use crate::params::ParamRef;
use crate::rest::zero_tension_angles;

/// Typical upper plateau of superelastic NiTi tube against the preset's 420 MPa.
pub const PLATEAU_SCALE_TYPICAL: (f64, f64) = (0.75, 1.4);
/// Typical compressive-to-tensile plateau ratio of NiTi.
pub const COMPRESSION_RATIO_TYPICAL: (f64, f64) = (1.2, 1.6);
/// Typical bench temperature \[°C\]: a laboratory up to body temperature.
pub const TEMPERATURE_TYPICAL: (f64, f64) = (15.0, 40.0);
/// Typical apparent Young's modulus of NiTi \[MPa\] (martensite to austenite).
pub const YOUNGS_MODULUS_TYPICAL: (f64, f64) = (20_000.0, 90_000.0);
/// Least half-width of a rest-angle range read from the data \[deg\].
const REST_TOLERANCE_DEG: f64 = 1.0;
/// Least half-width of one notch's rest-angle range when the data read only the total
/// angle at rest (its mean over the notches is known, not each one) \[deg\].
const REST_SPREAD_DEG: f64 = 2.0;

/// A typical range and where it comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Typical {
    /// Low end.
    pub low: f64,
    /// High end.
    pub high: f64,
    /// Its basis, in a few words.
    pub basis: &'static str,
}

/// The judgement of one fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Judgement {
    /// Dotted name.
    pub name: String,
    /// Fitted value.
    pub value: f64,
    /// Its typical range.
    pub typical: Option<Typical>,
    /// Outside the typical range.
    pub outside: bool,
    /// On an end of the range searched.
    pub at_bound: bool,
}

impl Judgement {
    /// Outside its typical range or at a bound.
    pub fn stands_in(&self) -> bool {
        self.outside || self.at_bound
    }

    /// Why it stands in, in words (empty when it does not).
    pub fn text(&self) -> String {
        let mut why = Vec::new();
        if self.at_bound {
            why.push("at the end of the range searched".to_string());
        }
        if self.outside
            && let Some(t) = &self.typical
        {
            why.push(format!(
                "outside the typical {} to {} ({})",
                crate::data::num(round4(t.low)),
                crate::data::num(round4(t.high)),
                t.basis
            ));
        }
        if why.is_empty() {
            String::new()
        } else {
            format!(
                "{} = {} is {}",
                self.name,
                crate::data::num(round4(self.value)),
                why.join(" and ")
            )
        }
    }
}

fn round4(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let scale = 10f64.powi(3 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

/// The rest angle per notch the data read at zero tension, `(mean, standard error,
/// per notch)`: the mean of the θ_j readings, else Θ/n (`per notch` false).
fn rest_reading(data: &Measurements, n: usize) -> Option<(f64, f64, bool)> {
    let per: Vec<(f64, Option<f64>)> = zero_tension_angles(data, n).into_iter().flatten().collect();
    if !per.is_empty() {
        let m = per.iter().map(|p| p.0).sum::<f64>() / per.len() as f64;
        let se = per.iter().filter_map(|p| p.1).fold(0.0f64, f64::max);
        return Some((m, se, true));
    }
    let g = data
        .groups
        .iter()
        .find(|g| g.phase == Phase::Load && g.force_n == 0.0)?;
    let theta = g.mean(Quantity::Theta)?;
    let se = g
        .std(Quantity::Theta)
        .map_or(0.0, |s| s / (g.count(Quantity::Theta) as f64).sqrt());
    Some((theta / n as f64, se / n as f64, false))
}

/// What is physically typical of a fittable parameter ([`ParamRef`]).
pub trait Plausible {
    /// The typical range of the parameter for `inst` measured as `data`.
    fn typical(&self, inst: &Instrument, data: &Measurements) -> Option<Typical>;
    /// The value at which the parameter's effect does nothing (None: no such value).
    fn neutral(&self, inst: &Instrument) -> Option<f64>;
}

impl Plausible for ParamRef {
    fn typical(&self, inst: &Instrument, data: &Measurements) -> Option<Typical> {
        let t = |r: (f64, f64), basis| {
            Some(Typical {
                low: r.0,
                high: r.1,
                basis,
            })
        };
        match self {
            ParamRef::Effect { effect, param } => {
                let rest = (*effect == "initial_set" && param == "theta0_deg")
                    || (*effect == "notch_set" && param.starts_with("theta0_deg"));
                if rest && let Some((m, se, per_notch)) = rest_reading(data, inst.notches().len()) {
                    // One notch of several, known only through their total: wider.
                    let least = if *effect == "notch_set" && !per_notch {
                        REST_SPREAD_DEG
                    } else {
                        REST_TOLERANCE_DEG
                    };
                    let tol = (3.0 * se).max(least);
                    return t((m - tol, m + tol), "the data's zero-tension readings");
                }
                let p = effects::lookup(effect).and_then(|en| {
                    (en.make)(inst.notches().len())
                        .params()
                        .into_iter()
                        .find(|p| p.name == param.as_str())
                })?;
                // A registered effect (e.g. written in Python) states its own range.
                let library = effects::REGISTRY.iter().any(|e| e.name == *effect);
                t(
                    p.typical,
                    if library {
                        "docs/effects.md"
                    } else {
                        "the effect's own definition"
                    },
                )
            }
            ParamRef::PlateauScale => t(PLATEAU_SCALE_TYPICAL, "NiTi tube plateaus 315–590 MPa"),
            ParamRef::YoungsModulus => t(YOUNGS_MODULUS_TYPICAL, "NiTi, martensite to austenite"),
            ParamRef::CompressionRatio => t(COMPRESSION_RATIO_TYPICAL, "NiTi in compression"),
            ParamRef::Temperature => t(TEMPERATURE_TYPICAL, "a laboratory to body temperature"),
        }
    }

    fn neutral(&self, inst: &Instrument) -> Option<f64> {
        match self {
            ParamRef::Effect { .. } => Some(0.0),
            ParamRef::PlateauScale => Some(1.0),
            ParamRef::CompressionRatio => Some(1.0),
            ParamRef::Temperature => Some(inst.thermal().reference_c()),
            ParamRef::YoungsModulus => None,
        }
    }
}

/// Judge every fitted (not pinned) parameter of a fit of `inst` to `data`.
pub fn judge(fitted: &[FittedParam], inst: &Instrument, data: &Measurements) -> Vec<Judgement> {
    fitted
        .iter()
        .filter(|p| !p.pinned)
        .filter_map(|p| {
            let r = ParamRef::parse(inst, &p.name).ok()?;
            let typical = r.typical(inst, data);
            let outside = typical.is_some_and(|t| p.value < t.low || p.value > t.high);
            Some(Judgement {
                name: p.name.clone(),
                value: p.value,
                typical,
                outside,
                at_bound: p.at_bound,
            })
        })
        .collect()
}

/// True when every parameter in `own` (fitted or pinned) sits at its neutral value, so
/// that the effect does nothing: within 10⁻³ of the range searched (or of 1 for a pinned
/// value).
pub fn switched_off(own: &[&FittedParam], inst: &Instrument) -> bool {
    !own.is_empty()
        && own.iter().all(|p| {
            let Ok(r) = ParamRef::parse(inst, &p.name) else {
                return false;
            };
            let Some(zero) = r.neutral(inst) else {
                return false;
            };
            let span = (p.range[1] - p.range[0]).abs().max(1.0);
            (p.value - zero).abs() <= 1e-3 * span
        })
}

/// Why the bench rules `effect` out, if it does.
pub fn bench_excludes(effect: &str, inst: &Instrument) -> Option<String> {
    let e = effects::lookup(effect)?;
    (!e.needs.met_by(&inst.bench())).then(|| {
        format!(
            "{} ({} allows it)",
            e.needs.missing(),
            e.needs.declaration()
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use sidenotch_model::samples;

    fn fitted(name: &str, value: f64, range: [f64; 2], at_bound: bool) -> FittedParam {
        FittedParam {
            name: name.into(),
            value,
            std_error: None,
            start: 0.0,
            range,
            at_bound,
            pinned: false,
        }
    }

    #[test]
    fn rest_angles_are_judged_by_the_zero_tension_readings() {
        let inst = samples::instrument("sample-2").unwrap();
        let n = inst.notches().len() as f64;
        let mut text = String::from("phase,trial,force_N,quantity,notch,value\n");
        for t in 1..=3 {
            text += &format!("load,{t},0,theta_deg,,{}\n", 2.0 * n + 0.1 * t as f64);
            text += &format!("load,{t},0.5,theta_deg,,40\n");
        }
        let data = Measurements::parse("d.csv", &text).unwrap();
        let at_six = fitted("initial_set.theta0_deg", 6.0, [-4.0, 6.0], true);
        let j = judge(&[at_six], &inst, &data);
        let t = j[0].typical.unwrap();
        assert!((t.low - (2.0 + 0.2 / n - 1.0)).abs() < 1e-9, "{t:?}");
        assert_eq!(t.basis, "the data's zero-tension readings");
        assert!(j[0].outside && j[0].at_bound && j[0].stands_in());
        let txt = j[0].text();
        assert!(
            txt.contains("= 6 is at the end of the range searched and outside the typical"),
            "{txt}"
        );
        // Without readings the effect's own range applies.
        let none = Measurements::parse(
            "d.csv",
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,40\n",
        )
        .unwrap();
        let j = judge(
            &[fitted("initial_set.theta0_deg", 2.0, [-4.0, 6.0], false)],
            &inst,
            &none,
        );
        assert_eq!(j[0].typical.unwrap().basis, "docs/effects.md");
        assert!(!j[0].stands_in());
        let j = judge(
            &[fitted("friction.mu", 0.6, [0.0, 0.8], false)],
            &inst,
            &none,
        );
        assert!(j[0].outside, "μ = 0.6 is outside 0.05–0.4");
    }

    #[test]
    fn neutral_values_and_the_bench() {
        let inst = samples::instrument("sample-2").unwrap();
        let off = fitted("insert_stiffness.ei_nmm2", 1e-5, [0.0, 150.0], true);
        let on = fitted("insert_stiffness.ei_nmm2", 12.0, [0.0, 150.0], false);
        assert!(switched_off(&[&off], &inst));
        assert!(!switched_off(&[&on], &inst));
        assert!(!switched_off(&[], &inst));
        let ratio = fitted("material.compression_ratio", 1.0, [0.8, 2.0], false);
        let fiber = inst
            .to_builder()
            .section_law(sidenotch_model::SectionLaw::Fiber)
            .build()
            .unwrap();
        assert!(switched_off(&[&ratio], &fiber));
        let why = bench_excludes("insert_stiffness", &inst).unwrap();
        assert!(why.contains("[bench] insert = true"), "{why}");
        assert!(
            bench_excludes("tip_wrench", &inst)
                .unwrap()
                .contains("tip_contact")
        );
        assert_eq!(bench_excludes("friction", &inst), None);
        let mut b = inst.to_builder();
        b.bench.insert = true;
        assert_eq!(
            bench_excludes("insert_stiffness", &b.build().unwrap()),
            None
        );
    }
}
