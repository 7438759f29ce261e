//! Which physical effect is missing: add every library effect the config does not have,
//! fit its parameters, rank the candidates by the Bayesian information criterion.
//!
//! `BIC = χ² + k ln N`, χ² of the weighted residuals (noise from the trial spread), k the
//! parameters fitted, N the residuals. A candidate is significant when it lowers the BIC
//! of the model it extends by more than 10 ("very strong" evidence on the scale of
//! Kass & Raftery). The error counts as at the noise floor when the position RMSE (and
//! the angle RMSE) is within 1.5 × the RMSE a perfect model would show on these data.
//!
//! A significant candidate is credited only when it is physical ([`crate::plausible`]):
//! its parameters do not stay at the value that switches it off, none ends outside its
//! typical range or on an end of the range searched (it would stand in for something
//! else), and the bench declares what it needs (`[bench] insert`, `tip_contact`).
//! Candidates are listed credited first, each group by BIC; the best is the first
//! credited significant one, and its predictive checks ([`crate::predictive`]) are
//! reported with the baseline's.
//!
//! ## References
//! G. Schwarz, "Estimating the dimension of a model", Ann. Statist. 6 (1978) 461–464.
//! R. E. Kass, A. E. Raftery, "Bayes factors", J. Am. Stat. Assoc. 90 (1995) 773–795.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

mod candidates;
mod ladder;

use rayon::prelude::*;
use serde::Serialize;
use sidenotch_model::Instrument;

pub use candidates::{check_exclude, names};
pub use ladder::{Greedy, Step, greedy};

use crate::compare::{Comparison, compare_model};
use crate::data::Measurements;
use crate::error::Result;
use crate::fit::{FitSettings, fit};
use crate::metrics::Metrics;
use crate::noise::{Noise, estimate};
use crate::params::ParamRef;
use crate::plausible::{Judgement, bench_excludes, judge, switched_off};
use crate::predictive::{Predictive, predictive};
use crate::signature::{Features, features};
use candidates::{Spec, specs};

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
pub(crate) const ASYMMETRY_SIGNATURE: &str = "on the plateau the tube bends less than the model, the more so the further it bends (the real beam section, with a compressive plateau above the tensile one, carries more moment at large strain, most near closure); the elastic start fits";
/// Residual pattern of `temperature`.
pub(crate) const TEMPERATURE_SIGNATURE: &str = "once the beams reach the plateau the whole curve is shifted in tension (warmer: the tube needs more tension to bend; colder: less), and the unloading branch returns at a shifted tension too; the elastic start fits";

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
    /// Skip the predictive checks (leave one trial out, extrapolation): faster, and the
    /// greedy ladder then stops only when nothing significant is left.
    pub no_predictive: bool,
    /// Parameters of the config refitted with every candidate (and for the baseline):
    /// values the config only guesses, such as `friction.mu`.
    pub refit: Vec<String>,
}

/// The metrics and criterion of a model.
#[derive(Debug, Clone, Serialize)]
pub struct Baseline {
    /// The compare metrics.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// χ² (the objective the fits minimise).
    pub chi2: f64,
    /// Parameters fitted so far (0 for the config as given).
    pub fitted_params: usize,
    /// BIC.
    pub bic: f64,
    /// Where it fails most.
    pub summary: String,
    /// Predictive checks of the config as given.
    pub predictive: Option<Predictive>,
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
    /// Every fitted parameter against its typical range.
    pub plausibility: Vec<Judgement>,
    /// Some parameter is outside its typical range or at a bound: the effect stands in
    /// for something else.
    pub stand_in: bool,
    /// False when the effect's own parameters stay where it does nothing.
    pub credited: bool,
    /// Why the bench rules the effect out (None: it does not).
    pub excluded_by_bench: Option<String>,
    /// Significant, credited, not a stand-in, not ruled out: may be named the best.
    pub eligible: bool,
    /// Predictive checks (computed for the best candidate).
    pub predictive: Option<Predictive>,
    /// The residual pattern this effect explains.
    pub signature: String,
    /// Model evaluations of its fit.
    pub evaluations: usize,
    /// The fitted config.
    #[serde(skip)]
    pub instrument: Instrument,
    /// The parameters fitted (refitted ones first), for the predictive checks.
    #[serde(skip)]
    pub fitted_refs: Vec<ParamRef>,
}

impl Candidate {
    /// Why a significant candidate is not eligible, in words (None when it is, or when
    /// it is not significant).
    pub fn why_not(&self) -> Option<String> {
        if !self.significant || self.eligible {
            return None;
        }
        if let Some(b) = &self.excluded_by_bench {
            return Some(format!("the bench rules it out: {b}"));
        }
        if !self.credited {
            return Some("its parameters stay where it does nothing".into());
        }
        let why: Vec<String> = self
            .plausibility
            .iter()
            .filter(|j| j.stands_in())
            .map(Judgement::text)
            .collect();
        let shown = why.len().min(2);
        let more = if why.len() > shown {
            format!("; and {} more", why.len() - shown)
        } else {
            String::new()
        };
        Some(format!(
            "it stands in for something else: {}{more}",
            why[..shown].join("; ")
        ))
    }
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
    /// Candidates: the eligible ones first, each group best (lowest BIC) first.
    pub candidates: Vec<Candidate>,
    /// The most likely missing effect, if any credited one is significant.
    pub best: Option<String>,
    /// True when the best candidate brings the error to the noise floor.
    pub fixed_to_noise_floor: bool,
    /// The verdict, in plain language.
    pub verdict: String,
    /// Significant candidates that were not credited, and why.
    pub warnings: Vec<String>,
    /// Measured features of the residual.
    pub features: Features,
    /// Noise per reading (trial spread or smooth curve).
    pub noise: Noise,
    /// RMSE of a perfect model: `[Θ deg, position mm]`.
    pub noise_floor: [f64; 2],
    /// Candidates not tried.
    pub skipped: Vec<Skipped>,
    /// Model evaluations in all.
    pub evaluations: usize,
    /// The config's parameters refitted for the baseline (`--refit`), with their values.
    pub refitted: BTreeMap<String, f64>,
    /// The baseline instrument (the config with `refitted` applied).
    #[serde(skip)]
    pub baseline_instrument: Instrument,
    /// The parameters refitted with every candidate.
    #[serde(skip)]
    pub refit_refs: Vec<ParamRef>,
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
        predictive: None,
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
    let model = inst.model();
    let c = compare_model(model, data, noise)?;
    let b = bic(c.chi2, k, c.residual_count);
    let significant = b - base_bic < SIGNIFICANT_DELTA_BIC;
    // The effect's own parameters (fitted or pinned) decide whether it does anything.
    let own_names: Vec<String> = spec
        .params
        .iter()
        .map(ParamRef::name)
        .chain(spec.pinned.iter().map(|p| p.name.clone()))
        .collect();
    let pinned_own: Vec<crate::fit::FittedParam> = spec
        .pinned
        .iter()
        .map(|p| crate::fit::FittedParam {
            name: p.name.clone(),
            value: p.value,
            std_error: p.std_error,
            start: p.value,
            range: [p.value, p.value],
            at_bound: false,
            pinned: true,
        })
        .collect();
    let own: Vec<&crate::fit::FittedParam> = fitted
        .iter()
        .chain(&pinned_own)
        .filter(|p| own_names.contains(&p.name))
        .collect();
    let credited = !switched_off(&own, &inst);
    let plausibility = judge(&fitted, &inst, data);
    let stand_in = plausibility.iter().any(Judgement::stands_in);
    let excluded_by_bench = bench_excludes(&spec.name, &inst);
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
        significant,
        eligible: significant && credited && !stand_in && excluded_by_bench.is_none(),
        plausibility,
        stand_in,
        credited,
        excluded_by_bench,
        predictive: None,
        signature: spec.signature.clone(),
        evaluations,
        instrument: inst,
        fitted_refs: params,
    })
}

/// Try every candidate on top of `base` (refitting `refit` too), in parallel; eligible
/// candidates first, each group by BIC.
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
    cands.sort_by(|a, b| b.eligible.cmp(&a.eligible).then(a.bic.total_cmp(&b.bic)));
    Ok((cands, skipped))
}

/// Significant candidates better (by BIC) than `best` that were not credited, and why.
fn warnings(cands: &[Candidate], best: Option<&Candidate>) -> Vec<String> {
    let limit = best.map_or(f64::INFINITY, |b| b.bic);
    let mut w: Vec<&Candidate> = cands
        .iter()
        .filter(|c| c.significant && !c.eligible && c.bic < limit)
        .collect();
    w.sort_by(|a, b| a.bic.total_cmp(&b.bic));
    w.iter()
        .filter_map(|c| {
            c.why_not().map(|why| {
                format!(
                    "{} would lower the BIC more (ΔBIC = {:.1}) but is not credited: {why}",
                    c.effect, c.delta_bic
                )
            })
        })
        .collect()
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

/// Every quantity's RMSE, for verdicts and the ladder.
pub fn rmse_text(m: &Metrics) -> String {
    let mut parts = Vec::new();
    if let Some(p) = m.all.position_rmse_mm {
        parts.push(format!("position RMSE {p:.3} mm"));
    }
    if let Some(a) = m.all.angle_rmse_deg {
        parts.push(format!("angle RMSE {a:.2}°"));
    }
    if let Some(a) = m.all.notch_angle_rmse_deg {
        parts.push(format!("notch-angle RMSE {a:.2}°"));
    }
    parts.join(", ")
}

fn verdict(
    base: &Baseline,
    cands: &[Candidate],
    floor: [f64; 2],
    remaining: impl Fn(&Instrument) -> String,
) -> (Option<String>, bool, String) {
    let floor_text = if base.metrics.all.position_rmse_mm.is_some() {
        format!(
            "noise floor: position {:.3} mm, angle {:.2}°",
            floor[1], floor[0]
        )
    } else {
        format!("noise floor: angle {:.2}°", floor[0])
    };
    let Some(first) = cands.first() else {
        return (
            None,
            false,
            format!(
                "no candidate to try. The config as given: {}; {floor_text}.",
                rmse_text(&base.metrics)
            ),
        );
    };
    let Some(best) = cands.iter().find(|c| c.eligible) else {
        let near = at_floor(&base.metrics, floor);
        let tail = if near {
            "the model already fits these data to the noise floor".to_string()
        } else {
            format!("the residual remains: {}", base.summary)
        };
        let any_significant = cands.iter().any(|c| c.significant);
        let lead = if any_significant {
            "no physically credible library effect explains the residual significantly (see the warnings)".to_string()
        } else {
            let top = cands
                .iter()
                .min_by(|a, b| a.bic.total_cmp(&b.bic))
                .unwrap_or(first);
            format!(
                "no library effect explains the residual significantly (best: {}, ΔBIC = {:.1}, needs < {SIGNIFICANT_DELTA_BIC})",
                top.effect, top.delta_bic
            )
        };
        return (
            None,
            false,
            format!(
                "{lead}; {tail} ({}; {floor_text}).",
                rmse_text(&base.metrics)
            ),
        );
    };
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
    check_exclude(&settings.exclude)?;
    let noise = estimate(data);
    let mut refs: Vec<ParamRef> = Vec::new();
    for name in &settings.refit {
        for p in ParamRef::parse_list(base, name).map_err(|e| match e {
            sidenotch_model::ModelError::Request { message, .. } => {
                crate::error::MeasureError::Request {
                    what: format!("--refit {}", crate::quote::escape_bounded(name, 80)),
                    message,
                }
            }
            other => other.into(),
        })? {
            if !refs.contains(&p) {
                refs.push(p);
            }
        }
    }
    let mut evaluations = 1;
    let (start, refitted) = if refs.is_empty() {
        (base.clone(), BTreeMap::new())
    } else {
        let r = fit(base, data, &noise, &refs, settings.fit)?;
        evaluations += r.evaluations;
        let values = r.params.iter().map(|p| (p.name.clone(), p.value)).collect();
        (r.instrument, values)
    };
    let model = start.model();
    let c0 = compare_model(model, data, &noise)?;
    let mut b0 = baseline(&c0, refs.len());
    let (mut cands, skipped) = rank(
        &start,
        &refs,
        data,
        &noise,
        settings,
        &settings.exclude,
        b0.bic,
    )?;
    evaluations += cands.iter().map(|c| c.evaluations).sum::<usize>();
    if !settings.no_predictive {
        b0.predictive = predictive(base, &refs, data, &noise, settings.fit)?;
        if let Some(best) = cands.iter_mut().find(|c| c.eligible) {
            best.predictive = predictive(
                &best.instrument,
                &best.fitted_refs,
                data,
                &noise,
                settings.fit,
            )?;
        }
    }
    let remaining = |inst: &Instrument| {
        compare_model(inst.model(), data, &noise)
            .ok()
            .map(|c| c.summary.text)
            .unwrap_or_default()
    };
    let (best, fixed, text) = verdict(&b0, &cands, c0.noise_floor, remaining);
    let text = with_caveat(text, &noise, data);
    let warnings = warnings(&cands, cands.iter().find(|c| c.eligible));
    evaluations += 1;
    Ok(Diagnosis {
        features: features(&c0.residuals, c0.noise_floor[0]),
        baseline: b0,
        candidates: cands,
        best,
        fixed_to_noise_floor: fixed,
        verdict: text,
        warnings,
        noise,
        noise_floor: c0.noise_floor,
        skipped,
        evaluations,
        refitted,
        baseline_instrument: start,
        refit_refs: refs,
    })
}
