//! Which physical effect is missing: add every library effect the config does not have,
//! fit its parameters, rank the candidates by the Bayesian information criterion.
//!
//! `BIC = χ² + k ln N`, χ² of the weighted residuals (noise from the trial spread), k the
//! parameters fitted, N the residuals. A candidate is significant when it lowers the BIC
//! of the model it extends by more than 10 ("very strong" evidence on the scale of
//! Kass & Raftery). The error counts as at the noise floor when the position RMSE (and
//! the angle RMSE) is within 1.5 × the RMSE a perfect model would show on these data.
//!
//! ## References
//! G. Schwarz, "Estimating the dimension of a model", Ann. Statist. 6 (1978) 461–464.
//! R. E. Kass, A. E. Raftery, "Bayes factors", J. Am. Stat. Assoc. 90 (1995) 773–795.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;
use sidenotch_model::{Compression, Instrument, MaterialChoice, SectionLaw, effects, material};

use crate::compare::{Comparison, compare_model};
use crate::data::Measurements;
use crate::error::Result;
use crate::fit::{FitSettings, fit};
use crate::metrics::Metrics;
use crate::noise::{Noise, estimate};
use crate::params::ParamRef;
use crate::signature::{Features, features};

/// ΔBIC below which a candidate is significant.
pub const SIGNIFICANT_DELTA_BIC: f64 = -10.0;
/// RMSE within this factor of the noise floor counts as explained.
pub const FLOOR_FACTOR: f64 = 1.5;

/// Name of the material candidate: a linear material replaced by the superelastic preset.
pub const SUPERELASTIC: &str = "superelastic";
/// Name of the candidate that switches to the fiber law and fits `compression_ratio`.
pub const ASYMMETRY: &str = "asymmetry";
/// Name of the candidate that fits the preset's `temperature_c`.
pub const TEMPERATURE: &str = "temperature";

/// Residual pattern of `asymmetry`.
const ASYMMETRY_SIGNATURE: &str = "on the plateau the tube bends less than the model, the more so the further it bends (the real beam section, with a compressive plateau above the tensile one, carries more moment at large strain, most near closure); the elastic start fits";
/// Residual pattern of `temperature`.
const TEMPERATURE_SIGNATURE: &str = "once the beams reach the plateau the whole curve is shifted in tension (warmer: the tube needs more tension to bend; colder: less), and the unloading branch returns at a shifted tension too; the elastic start fits";

/// Progress callback: (candidates done, candidates in all, the one just finished).
pub type Progress<'a> = &'a (dyn Fn(usize, usize, &str) + Sync);

/// Settings of a diagnosis.
#[derive(Default)]
pub struct DiagnoseSettings<'a> {
    /// Candidates not to try.
    pub exclude: Vec<String>,
    /// Fit settings of every candidate.
    pub fit: FitSettings,
    /// Called after each candidate with (done, total, candidate).
    pub progress: Option<Progress<'a>>,
}

/// The metrics and criterion of a model.
#[derive(Debug, Clone, Serialize)]
pub struct Baseline {
    /// The compare metrics.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// χ².
    pub chi2: f64,
    /// Parameters fitted so far (0 for the config as given).
    pub fitted_params: usize,
    /// BIC.
    pub bic: f64,
    /// Where it fails most.
    pub summary: String,
}

/// One candidate effect, fitted.
#[derive(Debug, Clone, Serialize)]
pub struct Candidate {
    /// Effect name (or `superelastic`).
    pub effect: String,
    /// Fitted parameters (all refitted ones in a greedy step).
    pub params: BTreeMap<String, f64>,
    /// Their standard errors.
    pub std_errors: BTreeMap<String, Option<f64>>,
    /// Parameters that ended on an end of their range.
    pub at_bound: Vec<String>,
    /// Parameters set from the data's zero-tension readings, not fitted (in `params` too).
    pub pinned: Vec<String>,
    /// Metrics with the effect.
    pub metrics: Metrics,
    /// χ² with the effect.
    pub chi2: f64,
    /// BIC with the effect.
    pub bic: f64,
    /// BIC − BIC of the model it extends.
    pub delta_bic: f64,
    /// ΔBIC below the significance threshold.
    pub significant: bool,
    /// The residual pattern this effect explains.
    pub signature: String,
    /// Model evaluations of its fit.
    pub evaluations: usize,
    /// The fitted config.
    #[serde(skip)]
    pub instrument: Instrument,
}

/// A candidate left out, and why.
#[derive(Debug, Clone, Serialize)]
pub struct Skipped {
    /// Effect.
    pub effect: String,
    /// Why.
    pub reason: String,
}

/// The result of `diagnose`.
#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    /// The config as given.
    pub baseline: Baseline,
    /// Candidates, best (lowest BIC) first.
    pub candidates: Vec<Candidate>,
    /// The most likely missing effect, if any is significant.
    pub best: Option<String>,
    /// True when the best candidate brings the error to the noise floor.
    pub fixed_to_noise_floor: bool,
    /// The verdict, in plain language.
    pub verdict: String,
    /// Measured features of the residual.
    pub features: Features,
    /// Noise from the trial spread.
    pub noise: Noise,
    /// RMSE of a perfect model: `[Θ deg, position mm]`.
    pub noise_floor: [f64; 2],
    /// Candidates not tried.
    pub skipped: Vec<Skipped>,
    /// Model evaluations in all.
    pub evaluations: usize,
}

/// A candidate to try: the instrument with the effect, and the parameters to fit.
struct Spec {
    name: String,
    instrument: Instrument,
    params: Vec<ParamRef>,
    /// Parameters set from the data (rest angles read at zero tension).
    pinned: Vec<crate::rest::Pinned>,
    signature: String,
}

fn specs(
    base: &Instrument,
    data: &Measurements,
    exclude: &[String],
    pin_rest_angles: bool,
) -> (Vec<Spec>, Vec<Skipped>) {
    let mut out = Vec::new();
    let mut skipped = Vec::new();
    let mut skip = |effect: &str, reason: &str| {
        skipped.push(Skipped {
            effect: effect.to_string(),
            reason: reason.to_string(),
        })
    };
    for entry in effects::REGISTRY {
        if base.effect(entry.name).is_some() {
            continue;
        }
        if exclude.iter().any(|e| e == entry.name) {
            skip(entry.name, "excluded");
            continue;
        }
        if entry.name == "hysteresis" {
            if !data.has_unloading() {
                skip(entry.name, "the data have no unloading series");
                continue;
            }
            if !base.material.material().has_unloading_branch() {
                skip(entry.name, "the material has no unloading branch");
                continue;
            }
        }
        let mut inst = base.clone();
        let effect = (entry.make)(base.notches.len());
        let all: Vec<ParamRef> = effect
            .params()
            .iter()
            .filter(|p| !(entry.name == "tip_wrench" && p.name == "m_nmm"))
            .map(|p| ParamRef::Effect {
                effect: entry.name,
                param: p.name.clone().into_owned(),
            })
            .collect();
        inst.effects.push(effect);
        // Rest angles the data read at zero tension are set, not fitted.
        let (params, pinned) = if pin_rest_angles {
            crate::rest::pin(&mut inst, data, &all)
        } else {
            (all, Vec::new())
        };
        if let Err(e) = inst.model() {
            skip(entry.name, &format!("cannot be added: {e}"));
            continue;
        }
        out.push(Spec {
            name: entry.name.to_string(),
            instrument: inst,
            params,
            pinned,
            signature: entry.signature.to_string(),
        });
    }
    let mut material = |name: &str,
                        why_not: Option<&str>,
                        make: &dyn Fn(&mut Instrument),
                        param: ParamRef,
                        signature: &str| {
        if exclude.iter().any(|e| e == name) {
            skipped.push(Skipped {
                effect: name.to_string(),
                reason: "excluded".into(),
            });
            return;
        }
        if let Some(why) = why_not {
            skipped.push(Skipped {
                effect: name.to_string(),
                reason: why.to_string(),
            });
            return;
        }
        let mut inst = base.clone();
        make(&mut inst);
        match inst.model() {
            Ok(_) => out.push(Spec {
                name: name.to_string(),
                instrument: inst,
                params: vec![param],
                pinned: Vec::new(),
                signature: signature.to_string(),
            }),
            Err(e) => skipped.push(Skipped {
                effect: name.to_string(),
                reason: format!("cannot be added: {e}"),
            }),
        }
    };
    let linear = matches!(base.material, MaterialChoice::Linear { .. });
    if linear {
        material(
            SUPERELASTIC,
            None,
            &|inst| {
                inst.material = MaterialChoice::Preset {
                    name: material::PRESET_NITI_ANNEALED.to_string(),
                    plateau_scale: 1.0,
                }
            },
            ParamRef::PlateauScale,
            "a linear law cannot follow the plateau: the tube bends far more than the model once the beams reach the plateau strain",
        );
    }
    let fiber = base.options.section_law == SectionLaw::Fiber;
    material(
        ASYMMETRY,
        if linear {
            Some("a linear material is the same in tension and compression")
        } else if fiber {
            Some("the config already uses section_law = \"fiber\" (fit material.compression_ratio)")
        } else {
            None
        },
        &|inst| {
            inst.options.section_law = SectionLaw::Fiber;
            inst.compression = Compression::Ratio(1.0);
        },
        ParamRef::CompressionRatio,
        ASYMMETRY_SIGNATURE,
    );
    material(
        TEMPERATURE,
        if !base.material.is_preset() {
            Some(
                "only a built-in preset moves with temperature (a measured curve belongs to its own temperature; a linear material has no plateau)",
            )
        } else if base.thermal.temperature_c.is_some() {
            Some("the config already gives material.temperature_c")
        } else {
            None
        },
        &|_| {},
        ParamRef::Temperature,
        TEMPERATURE_SIGNATURE,
    );
    (out, skipped)
}

fn bic(chi2: f64, k: usize, n: usize) -> f64 {
    chi2 + k as f64 * (n.max(1) as f64).ln()
}

fn baseline(c: &Comparison, k: usize) -> Baseline {
    Baseline {
        metrics: c.metrics,
        chi2: c.chi2,
        fitted_params: k,
        bic: bic(c.chi2, k, c.residual_count),
        summary: c.summary.text.clone(),
    }
}

/// Fit one candidate: its own parameters plus `refit` (those added before, in greedy).
fn evaluate(
    spec: &Spec,
    refit: &[ParamRef],
    data: &Measurements,
    noise: &Noise,
    settings: &FitSettings,
    base_bic: f64,
) -> Result<Candidate> {
    let mut params: Vec<ParamRef> = refit.to_vec();
    params.extend(spec.params.iter().cloned());
    let (inst, fitted, evaluations) = if params.is_empty() {
        (spec.instrument.clone(), Vec::new(), 1)
    } else {
        let r = fit(&spec.instrument, data, noise, &params, *settings)?;
        (r.instrument, r.params, r.evaluations)
    };
    let mut values: BTreeMap<String, f64> =
        fitted.iter().map(|p| (p.name.clone(), p.value)).collect();
    let mut std_errors: BTreeMap<String, Option<f64>> = fitted
        .iter()
        .map(|p| (p.name.clone(), p.std_error))
        .collect();
    let at_bound = fitted
        .iter()
        .filter(|p| p.at_bound)
        .map(|p| p.name.clone())
        .collect();
    let mut pinned: Vec<String> = fitted
        .iter()
        .filter(|p| p.pinned)
        .map(|p| p.name.clone())
        .collect();
    for p in &spec.pinned {
        values.insert(p.name.clone(), p.value);
        std_errors.insert(p.name.clone(), p.std_error);
        pinned.push(p.name.clone());
    }
    pinned.sort();
    pinned.dedup();
    let k = fitted.iter().filter(|p| !p.pinned).count();
    let model = inst.model()?;
    let c = compare_model(&model, data, noise)?;
    let b = bic(c.chi2, k, c.residual_count);
    Ok(Candidate {
        effect: spec.name.clone(),
        params: values,
        std_errors,
        at_bound,
        pinned,
        metrics: c.metrics,
        chi2: c.chi2,
        bic: b,
        delta_bic: b - base_bic,
        significant: b - base_bic < SIGNIFICANT_DELTA_BIC,
        signature: spec.signature.clone(),
        evaluations,
        instrument: inst,
    })
}

/// Try every candidate on top of `base` (refitting `refit` too), in parallel.
fn rank(
    base: &Instrument,
    refit: &[ParamRef],
    data: &Measurements,
    noise: &Noise,
    settings: &DiagnoseSettings<'_>,
    exclude: &[String],
    base_bic: f64,
) -> Result<(Vec<Candidate>, Vec<Skipped>)> {
    let (specs, skipped) = specs(base, data, exclude, settings.fit.pin_rest_angles);
    let done = AtomicUsize::new(0);
    let total = specs.len();
    let mut cands: Vec<Candidate> = specs
        .par_iter()
        .map(|s| {
            let c = evaluate(s, refit, data, noise, &settings.fit, base_bic);
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(p) = settings.progress {
                p(k, total, &s.name);
            }
            c
        })
        .collect::<Result<Vec<_>>>()?;
    cands.sort_by(|a, b| a.bic.total_cmp(&b.bic));
    Ok((cands, skipped))
}

fn at_floor(m: &Metrics, floor: [f64; 2]) -> bool {
    let pos = m
        .all
        .position_rmse_mm
        .is_none_or(|p| p <= FLOOR_FACTOR * floor[1]);
    let ang = m
        .all
        .angle_rmse_deg
        .is_none_or(|a| a <= FLOOR_FACTOR * floor[0]);
    pos && ang
}

fn params_text(c: &Candidate) -> String {
    c.params
        .iter()
        .map(|(k, v)| match c.std_errors.get(k).copied().flatten() {
            Some(s) => format!("{k} = {} ± {}", sig(*v), sig(s)),
            None => format!("{k} = {}", sig(*v)),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn sig(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 8) as usize;
    format!("{x:.digits$}")
}

fn rmse_text(m: &Metrics) -> String {
    let mut parts = Vec::new();
    if let Some(p) = m.all.position_rmse_mm {
        parts.push(format!("position RMSE {p:.3} mm"));
    }
    if let Some(a) = m.all.angle_rmse_deg {
        parts.push(format!("angle RMSE {a:.2}°"));
    }
    parts.join(", ")
}

fn verdict(
    base: &Baseline,
    cands: &[Candidate],
    floor: [f64; 2],
    remaining: impl Fn(&Instrument) -> String,
) -> (Option<String>, bool, String) {
    let floor_text = format!(
        "noise floor: position {:.3} mm, angle {:.2}°",
        floor[1], floor[0]
    );
    let Some(best) = cands.first() else {
        return (
            None,
            false,
            format!(
                "no candidate to try. The config as given: {}; {floor_text}.",
                rmse_text(&base.metrics)
            ),
        );
    };
    if !best.significant {
        let near = at_floor(&base.metrics, floor);
        let tail = if near {
            "the model already fits these data to the noise floor".to_string()
        } else {
            format!("the residual remains: {}", base.summary)
        };
        return (
            None,
            false,
            format!(
                "no library effect explains the residual significantly (best: {}, ΔBIC = {:.1}, needs < {SIGNIFICANT_DELTA_BIC}); {tail} ({}; {floor_text}).",
                best.effect,
                best.delta_bic,
                rmse_text(&base.metrics)
            ),
        );
    }
    let fixed = at_floor(&best.metrics, floor);
    let text = if fixed {
        format!(
            "most likely missing effect: {} ({}); ΔBIC = {:.1}; the error falls from {} to {}, at the noise floor ({floor_text}). Its signature: {}.",
            best.effect,
            params_text(best),
            best.delta_bic,
            rmse_text(&base.metrics),
            rmse_text(&best.metrics),
            best.signature
        )
    } else {
        format!(
            "{} explains part of the residual ({}; ΔBIC = {:.1}; {} → {}) but the error stays above the noise floor ({floor_text}): {}. Another effect, or one outside the library, is missing.",
            best.effect,
            params_text(best),
            best.delta_bic,
            rmse_text(&base.metrics),
            rmse_text(&best.metrics),
            remaining(&best.instrument)
        )
    };
    (Some(best.effect.clone()), fixed, text)
}

/// The verdict with the noise caveat appended when the noise rests on few dof.
fn with_caveat(text: String, noise: &Noise, data: &Measurements) -> String {
    match noise.caveat(data) {
        Some(c) => format!("{text} Note: {c}."),
        None => text,
    }
}

/// Diagnose `base` against `data`: every candidate added alone and fitted.
pub fn diagnose(
    base: &Instrument,
    data: &Measurements,
    settings: &DiagnoseSettings<'_>,
) -> Result<Diagnosis> {
    let noise = estimate(data);
    let model = base.model()?;
    let c0 = compare_model(&model, data, &noise)?;
    let b0 = baseline(&c0, 0);
    let (cands, skipped) = rank(base, &[], data, &noise, settings, &settings.exclude, b0.bic)?;
    let remaining = |inst: &Instrument| {
        inst.model()
            .ok()
            .and_then(|m| compare_model(&m, data, &noise).ok())
            .map(|c| c.summary.text)
            .unwrap_or_default()
    };
    let (best, fixed, text) = verdict(&b0, &cands, c0.noise_floor, remaining);
    let text = with_caveat(text, &noise, data);
    let evaluations = cands.iter().map(|c| c.evaluations).sum::<usize>() + 1;
    Ok(Diagnosis {
        features: features(&c0.residuals, c0.noise_floor[0]),
        baseline: b0,
        candidates: cands,
        best,
        fixed_to_noise_floor: fixed,
        verdict: text,
        noise,
        noise_floor: c0.noise_floor,
        skipped,
        evaluations,
    })
}

/// One rung of the error ladder.
#[derive(Debug, Clone, Serialize)]
pub struct Step {
    /// The effect added at this step.
    pub effect: String,
    /// Every parameter after the joint refit.
    pub params: BTreeMap<String, f64>,
    /// Metrics after this step.
    pub metrics: Metrics,
    /// BIC after this step.
    pub bic: f64,
}

/// The result of `diagnose --greedy`.
#[derive(Debug, Clone, Serialize)]
pub struct Greedy {
    /// The first ranking (as `diagnose`).
    #[serde(flatten)]
    pub first: Diagnosis,
    /// The effects in the order they were added.
    pub ladder: Vec<Step>,
    /// Metrics at the end.
    #[serde(rename = "final")]
    pub final_metrics: Metrics,
    /// The final verdict.
    pub final_verdict: String,
    /// The final config.
    #[serde(skip)]
    pub instrument: Instrument,
}

/// Add the best significant effect, refit everything added so far together, rank again,
/// until nothing significant is left.
pub fn greedy(
    base: &Instrument,
    data: &Measurements,
    settings: &DiagnoseSettings<'_>,
) -> Result<Greedy> {
    let first = diagnose(base, data, settings)?;
    let noise = first.noise;
    let mut current = base.clone();
    let mut refit: Vec<ParamRef> = Vec::new();
    let mut ladder = Vec::new();
    let mut exclude = settings.exclude.clone();
    let mut base_bic = first.baseline.bic;
    let mut round: Option<Vec<Candidate>> = Some(first.candidates.clone());
    let mut evaluations = first.evaluations;
    loop {
        let cands = match round.take() {
            Some(c) => c,
            None => {
                let (c, _) = rank(&current, &refit, data, &noise, settings, &exclude, base_bic)?;
                evaluations += c.iter().map(|c| c.evaluations).sum::<usize>();
                c
            }
        };
        let Some(best) = cands.into_iter().next().filter(|c| c.significant) else {
            break;
        };
        // The parameters of the added effect join those refitted at every later step.
        for name in best.params.keys() {
            if let Ok(p) = ParamRef::parse(&best.instrument, name)
                && !refit.contains(&p)
            {
                refit.push(p);
            }
        }
        exclude.push(best.effect.clone());
        base_bic = best.bic;
        current = best.instrument.clone();
        ladder.push(Step {
            effect: best.effect.clone(),
            params: best.params.clone(),
            metrics: best.metrics,
            bic: best.bic,
        });
    }
    let model = current.model()?;
    let c = compare_model(&model, data, &noise)?;
    let final_verdict = if ladder.is_empty() {
        first.verdict.clone()
    } else {
        let added = ladder
            .iter()
            .map(|s| s.effect.as_str())
            .collect::<Vec<_>>()
            .join(" → ");
        let levels = format!(
            "{}; floor {:.3} mm, {:.2}°",
            rmse_text(&c.metrics),
            c.noise_floor[1],
            c.noise_floor[0]
        );
        if at_floor(&c.metrics, c.noise_floor) {
            format!("added {added}: the error falls to the noise floor ({levels}).")
        } else {
            format!(
                "added {added}; no further effect is significant, and the error stays above the noise floor ({levels}): {}.",
                c.summary.text
            )
        }
    };
    let final_verdict = with_caveat(final_verdict, &noise, data);
    let mut first = first;
    first.evaluations = evaluations;
    Ok(Greedy {
        first,
        ladder,
        final_metrics: c.metrics,
        final_verdict,
        instrument: current,
    })
}
