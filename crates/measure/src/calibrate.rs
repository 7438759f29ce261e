//! Calibrate a tube stock once, predict the next wrist: fit `shared` parameters (one
//! value for every instrument: the material, the friction of the wire on the stock)
//! jointly over several instruments of one stock, and `each` parameters per instrument
//! (what differs between wrists: rest angles); then predict instruments that took no part
//! in the fit from the shared values and their own zero-tension readings alone.
//!
//! The joint objective is the sum of every set's χ² (each set weighted by its own noise,
//! [`crate::noise::estimate`]), minimised by [`crate::lsq::minimize`]; the section law and
//! the effects of each instrument are its config's. Rest angles the data read at zero
//! tension are set from the readings, not fitted (as in [`crate::fit`]).

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;
use sidenotch_model::{Instrument, effects};

use crate::compare::compare_model;
use crate::data::Measurements;
use crate::error::{MeasureError, Result};
use crate::fit::FitSettings;
use crate::lsq::{LeastSquares, Subset, minimize};
use crate::metrics::{noise_floor, weighted};
use crate::noise::{Noise, estimate};
use crate::params::ParamRef;
use crate::plausible::{Plausible, Typical};
use crate::predict::predict;

/// Most instruments one calibration takes (each adds its whole data set to every
/// evaluation).
pub const MAX_SETS: usize = 32;

/// Residual given to every quantity of a set whose model cannot be built or solved.
const PENALTY: f64 = 1e3;

/// An instrument and its measurements.
#[derive(Debug, Clone)]
pub struct Set {
    /// The instrument's config.
    pub instrument: Instrument,
    /// Its measurements.
    pub data: Measurements,
}

/// What to calibrate.
#[derive(Debug, Clone, Default)]
pub struct CalibrateSettings {
    /// Parameters with one value for every instrument (dotted names, or an effect's name
    /// for all its parameters).
    pub shared: Vec<String>,
    /// Parameters of each instrument's own.
    pub each: Vec<String>,
    /// Fit settings (scan points, iterations). With `pin_rest_angles` the calibration
    /// sets' `each` rest angles are set from their zero-tension readings instead of
    /// fitted (from those readings); predictions always take them from the readings.
    pub fit: FitSettings,
}

/// A shared parameter, calibrated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SharedValue {
    /// Value.
    pub value: f64,
    /// Standard error from the joint Jacobian (None when not identifiable).
    pub uncertainty: Option<f64>,
    /// Range searched (the intersection of the instruments' feasible ranges).
    pub range: [f64; 2],
    /// On an end of the range.
    pub at_bound: bool,
    /// Typical physical range.
    pub typical: Option<Typical>,
}

/// How well one instrument is described.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InstrumentResult {
    /// The instrument's name.
    pub name: String,
    /// RMSE of Θ \[deg\].
    pub angle_rmse_deg: Option<f64>,
    /// The same in % of the measured angle range.
    pub angle_rmse_pct: Option<f64>,
    /// RMSE of the corner positions \[mm\] (None: the data have none).
    pub position_rmse_mm: Option<f64>,
    /// RMSE of θ_j \[deg\].
    pub notch_angle_rmse_deg: Option<f64>,
    /// The Θ RMSE a perfect model would show on these data \[deg\].
    pub noise_floor_deg: f64,
    /// Of a prediction: the Θ RMSE a perfect model would show when its own parameters
    /// come from readings — the noise floor with the readings' uncertainty propagated
    /// through the model \[deg\] (None for the calibrated instruments).
    pub prediction_floor_deg: Option<f64>,
    /// The instrument's own parameters.
    pub each: BTreeMap<String, f64>,
    /// Where they come from: `fitted`, `zero-tension readings`, `config` (per name).
    pub each_source: BTreeMap<String, &'static str>,
}

/// The leave-one-out predictions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeaveOneOut {
    /// Each instrument predicted by a calibration on all the others.
    pub instruments: Vec<InstrumentResult>,
    /// Mean of their `angle_rmse_pct`.
    pub mean_angle_rmse_pct: Option<f64>,
    /// The shared values of each calibration (same order).
    pub shared: Vec<BTreeMap<String, f64>>,
}

/// The result of a calibration.
#[derive(Debug, Clone, Serialize)]
pub struct Calibration {
    /// The shared parameters.
    pub shared: BTreeMap<String, SharedValue>,
    /// The instruments of the fit, calibrated.
    pub instruments: Vec<InstrumentResult>,
    /// The instruments predicted.
    pub predictions: Vec<InstrumentResult>,
    /// Leave-one-out predictions, when asked.
    pub leave_one_out: Option<LeaveOneOut>,
    /// Joint χ² at the optimum.
    pub chi2: f64,
    /// Joint χ² at the start.
    pub chi2_start: f64,
    /// Weighted residuals of all sets.
    pub residuals: usize,
    /// Model evaluations (of all sets together).
    pub evaluations: usize,
    /// The calibrated configs of `instruments`.
    #[serde(skip)]
    pub calibrated: Vec<Instrument>,
    /// The configs of `predictions`.
    #[serde(skip)]
    pub predicted: Vec<Instrument>,
}

/// `what name` refused with `message`.
fn refuse(what: &str, name: &str, message: impl Into<String>) -> MeasureError {
    MeasureError::Request {
        what: format!("{what} {}", crate::quote::escape_bounded(name, 80)),
        message: message.into(),
    }
}

/// The parameters `name` names on `inst`: a dotted name (a list name for all its
/// entries), or an effect's name for every parameter of it.
fn resolve(inst: &Instrument, name: &str, flag: &str) -> Result<Vec<ParamRef>> {
    let relabel = |e: sidenotch_model::ModelError| match e {
        sidenotch_model::ModelError::Request { message, .. } => {
            refuse(flag, name, format!("{}: {message}", inst.source()))
        }
        other => other.into(),
    };
    if name.contains('.') {
        return ParamRef::parse_list(inst, name).map_err(relabel);
    }
    let entry = effects::lookup(name).ok_or_else(|| {
        refuse(
            flag,
            name,
            format!(
                "not a parameter (<effect>.<param> or material.<param>) nor an effect; the library has {}",
                effects::names().join(", ")
            ),
        )
    })?;
    let params = (entry.make)(inst.notches().len()).params();
    if params.is_empty() {
        return Err(refuse(flag, name, "this effect has no parameter"));
    }
    Ok(params
        .into_iter()
        .map(|p| ParamRef::Effect {
            effect: entry.name,
            param: p.name.into_owned(),
        })
        .collect())
}

/// One set ready for the joint problem: its base (pinned values set), its free `each`
/// parameters, its noise.
struct Prepared {
    base: Instrument,
    shared: Vec<ParamRef>,
    each: Vec<ParamRef>,
    pinned: Vec<crate::rest::Pinned>,
    noise: Noise,
    n_residuals: usize,
}

/// How the `each` parameters of a set are treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Each {
    /// Fitted, starting from the zero-tension readings where the data have them.
    Fit,
    /// Set from the zero-tension readings where the data have them (the rest fitted).
    Pin,
    /// Set from the zero-tension readings; nothing fitted (a prediction).
    Read,
}

fn prepare(set: &Set, shared: &[String], each: &[String], mode: Each) -> Result<Prepared> {
    set.data.check_notches(set.instrument.notches().len())?;
    let mut sh = Vec::new();
    for name in shared {
        sh.extend(resolve(&set.instrument, name, "--shared")?);
    }
    let mut all_each = Vec::new();
    for name in each {
        all_each.extend(resolve(&set.instrument, name, "--each")?);
    }
    if let Some(p) = all_each.iter().find(|p| sh.contains(p)) {
        return Err(refuse(
            "--each",
            &p.name(),
            "is also --shared: a parameter is either shared or each instrument's own",
        ));
    }
    let mut parts = set.instrument.to_builder();
    let (free, pinned) = match mode {
        Each::Pin | Each::Read => crate::rest::pin(&mut parts, &set.data, &all_each),
        Each::Fit => {
            // The readings start the fit.
            let _ = crate::rest::pin(&mut parts, &set.data, &all_each);
            (all_each, Vec::new())
        }
    };
    let base = parts.build()?;
    let n_residuals = set.data.groups.iter().map(|g| g.values.len()).sum();
    Ok(Prepared {
        base,
        shared: sh,
        each: free,
        pinned,
        noise: estimate(&set.data),
        n_residuals,
    })
}

/// The joint least-squares problem: p = [shared…, each of set 1…, each of set 2…, …].
struct Joint<'a> {
    sets: &'a [Set],
    prepared: &'a [Prepared],
    n_shared: usize,
    offsets: Vec<usize>,
    n_residuals: usize,
    evaluations: AtomicUsize,
}

impl Joint<'_> {
    /// The instrument of set `i` at `p` (an error where `p` leaves the valid region).
    fn instrument(&self, i: usize, p: &[f64]) -> sidenotch_model::Result<Instrument> {
        let pr = &self.prepared[i];
        let mut inst = pr.base.to_builder();
        for (r, &v) in pr.shared.iter().zip(&p[..self.n_shared]) {
            r.set(&mut inst, v);
        }
        for (k, r) in pr.each.iter().enumerate() {
            r.set(&mut inst, p[self.offsets[i] + k]);
        }
        inst.build()
    }
}

impl LeastSquares for Joint<'_> {
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let parts: Vec<Vec<f64>> = (0..self.sets.len())
            .into_par_iter()
            .map(|i| {
                let pr = &self.prepared[i];
                self.instrument(i, p)
                    .ok()
                    .and_then(|inst| predict(inst.model(), &self.sets[i].data).ok())
                    .map(|s| weighted(&self.sets[i].data, &s, &pr.noise))
                    .unwrap_or_else(|| vec![PENALTY; pr.n_residuals])
            })
            .collect();
        parts.concat()
    }
    fn param_name(&self, i: usize) -> String {
        if i < self.n_shared {
            return self.prepared[0].shared[i].name();
        }
        let set = self.offsets.iter().rposition(|&o| o <= i).unwrap_or(0);
        format!(
            "{} of {}",
            self.prepared[set].each[i - self.offsets[set]].name(),
            self.sets[set].instrument.name()
        )
    }
    fn n_residuals(&self) -> usize {
        self.n_residuals
    }
}

/// The metrics of `inst` on `set`'s data.
fn describe(
    inst: &Instrument,
    data: &Measurements,
    each: BTreeMap<String, f64>,
    each_source: BTreeMap<String, &'static str>,
) -> Result<InstrumentResult> {
    let noise = estimate(data);
    let c = compare_model(inst.model(), data, &noise)?;
    Ok(InstrumentResult {
        name: inst.name().to_string(),
        angle_rmse_deg: c.metrics.all.angle_rmse_deg,
        angle_rmse_pct: c.metrics.all.angle_rmse_pct,
        position_rmse_mm: c.metrics.all.position_rmse_mm,
        notch_angle_rmse_deg: c.metrics.all.notch_angle_rmse_deg,
        noise_floor_deg: noise_floor(data, &noise).0,
        prediction_floor_deg: None,
        each,
        each_source,
    })
}

/// The prediction floor of `inst` on `data` whose parameters `read` were set from
/// readings with standard errors: `√(mean over the Θ tensions of σ²/T + Σ_j δΘ_j²)`,
/// δΘ_j half the change of Θ between the reading ∓ its standard error (central
/// differences, so that a closure or a snap-through the uncertainty moves across
/// counts with the size it has).
fn prediction_floor(
    inst: &Instrument,
    data: &Measurements,
    read: &[crate::rest::Pinned],
) -> Result<Option<f64>> {
    let noise = estimate(data);
    let theta = |i: &Instrument| -> Result<Vec<Option<f64>>> {
        let states = predict(i.model(), data)?;
        Ok(states
            .iter()
            .zip(&data.groups)
            .map(|(s, g)| {
                g.values
                    .contains_key(&crate::data::Quantity::Theta)
                    .then(|| s.as_ref().map(|s| s.theta_deg()))
                    .flatten()
            })
            .collect())
    };
    let mut var: Vec<f64> = data
        .groups
        .iter()
        .map(|g| {
            let t = g.count(crate::data::Quantity::Theta).max(1) as f64;
            noise.angle_deg.powi(2) / t
        })
        .collect();
    // The standard error of a reading of θ_j at rest: the noise of one reading over
    // √(trials read), steadier than the spread of those few readings.
    let rest = data
        .groups
        .iter()
        .find(|g| g.phase == sidenotch_model::Phase::Load && g.force_n == 0.0);
    for p in read {
        let j = p
            .name
            .strip_prefix("notch_set.theta0_deg[")
            .and_then(|r| r.strip_suffix(']'))
            .and_then(|j| j.parse::<usize>().ok());
        let count = match (rest, j) {
            (Some(g), Some(j)) => g.count(crate::data::Quantity::ThetaJ(j)),
            _ => 0,
        };
        let se = if count > 0 {
            noise.notch_angle_deg / (count as f64).sqrt()
        } else {
            match p.std_error.filter(|s| *s > 0.0) {
                Some(se) => se,
                None => continue,
            }
        };
        let r = ParamRef::parse(inst, &p.name)?;
        let (lo, hi) = (r.with(inst, p.value - se)?, r.with(inst, p.value + se)?);
        let (a, b) = (theta(&lo)?, theta(&hi)?);
        for (k, v) in var.iter_mut().enumerate() {
            if let (Some(x), Some(y)) = (a[k], b[k]) {
                *v += (0.5 * (y - x)).powi(2);
            }
        }
    }
    let used: Vec<f64> = data
        .groups
        .iter()
        .zip(&var)
        .filter(|(g, _)| g.values.contains_key(&crate::data::Quantity::Theta))
        .map(|(_, v)| *v)
        .collect();
    Ok((!used.is_empty()).then(|| (used.iter().sum::<f64>() / used.len() as f64).sqrt()))
}

/// An instrument's own parameters and where each came from: the pinned ones from the
/// zero-tension readings, the free ones (`free`: `fitted`, or `config` in a prediction).
type Own = (BTreeMap<String, f64>, BTreeMap<String, &'static str>);

fn own_values(pr: &Prepared, inst: &Instrument, free: &'static str) -> Own {
    let mut each = BTreeMap::new();
    let mut source = BTreeMap::new();
    for p in &pr.pinned {
        each.insert(p.name.clone(), p.value);
        source.insert(p.name.clone(), "zero-tension readings");
    }
    for r in &pr.each {
        each.insert(r.name(), r.get(inst));
        source.insert(r.name(), free);
    }
    (each, source)
}

/// The shared values of a calibration applied to `set`, its `each` parameters from its
/// own zero-tension readings alone (those it has no reading for keep the config's value).
fn predict_set(
    set: &Set,
    shared: &BTreeMap<String, SharedValue>,
    settings: &CalibrateSettings,
) -> Result<(Instrument, InstrumentResult)> {
    let pr = prepare(set, &settings.shared, &settings.each, Each::Read)?;
    let mut parts = pr.base.to_builder();
    for r in &pr.shared {
        if let Some(v) = shared.get(&r.name()) {
            r.set(&mut parts, v.value);
        }
    }
    let inst = parts.build()?;
    let (each, source) = own_values(&pr, &inst, "config");
    let mut result = describe(&inst, &set.data, each, source)?;
    result.prediction_floor_deg = prediction_floor(&inst, &set.data, &pr.pinned)?;
    Ok((inst, result))
}

/// One joint fit.
struct Stock {
    shared: BTreeMap<String, SharedValue>,
    instruments: Vec<Instrument>,
    results: Vec<InstrumentResult>,
    chi2: f64,
    chi2_start: f64,
    residuals: usize,
    evaluations: usize,
}

/// The joint fit of the shared and each parameters on `sets`.
fn calibrate_only(sets: &[Set], settings: &CalibrateSettings) -> Result<Stock> {
    let prepared = sets
        .iter()
        .map(|s| {
            let mode = if settings.fit.pin_rest_angles {
                Each::Pin
            } else {
                Each::Fit
            };
            prepare(s, &settings.shared, &settings.each, mode)
        })
        .collect::<Result<Vec<_>>>()?;
    let n_shared = prepared[0].shared.len();
    let mut offsets = Vec::with_capacity(sets.len());
    let mut at = n_shared;
    for pr in &prepared {
        offsets.push(at);
        at += pr.each.len();
    }
    // A shared parameter takes one value: the first instrument's to start, inside every
    // instrument's feasible range.
    let mut start = Vec::with_capacity(at);
    let mut ranges = Vec::with_capacity(at);
    for k in 0..n_shared {
        let r0 = &prepared[0].shared[k];
        let v0 = r0.get(&prepared[0].base);
        let mut range = (f64::NEG_INFINITY, f64::INFINITY);
        for pr in &prepared {
            let (_, _, lo, hi) = r0.ranges(&pr.base);
            let probe = r0.with(&pr.base, v0.clamp(lo, hi))?;
            let (lo, hi) = pr.shared[k].feasible_range(&probe);
            range = (range.0.max(lo), range.1.min(hi));
        }
        if range.0 > range.1 {
            return Err(refuse(
                "--shared",
                &r0.name(),
                "no value is valid for every instrument (their feasible ranges do not overlap)",
            ));
        }
        start.push(v0.clamp(range.0, range.1));
        ranges.push(range);
    }
    for pr in &prepared {
        for r in &pr.each {
            start.push(r.get(&pr.base));
            ranges.push(r.feasible_range(&pr.base));
        }
    }
    let joint = Joint {
        sets,
        prepared: &prepared,
        n_shared,
        offsets,
        n_residuals: prepared.iter().map(|p| p.n_residuals).sum(),
        evaluations: AtomicUsize::new(0),
    };
    let m = if at == 0 {
        let c = joint.chi2(&[]);
        crate::lsq::Minimum {
            p: Vec::new(),
            chi2: c,
            chi2_start: c,
            std_errors: Vec::new(),
            at_bound: Vec::new(),
        }
    } else {
        // First the shared parameters with every instrument's own held at its start
        // (the readings), scanning their ranges; then everything together from there,
        // without scans, which would send one instrument's rest angle across its whole
        // range while the others are still wrong.
        let stage = Subset {
            inner: &joint,
            full: start.clone(),
            free: (0..n_shared).collect(),
        };
        let first = minimize(
            &stage,
            &start[..n_shared],
            &ranges[..n_shared],
            settings.fit.scan_points,
            settings.fit.max_iter,
        )?;
        let from = stage.expand(&first.p);
        if at == n_shared {
            first
        } else {
            let mut m = minimize(&joint, &from, &ranges, 0, settings.fit.max_iter)?;
            m.chi2_start = joint.chi2(&start);
            m
        }
    };
    let files: Vec<&str> = sets.iter().map(|s| s.data.file.as_str()).collect();
    crate::metrics::check_chi2(&files.join(", "), &[m.chi2, m.chi2_start])?;
    let mut shared = BTreeMap::new();
    for (k, r) in prepared[0].shared.iter().enumerate() {
        shared.insert(
            r.name(),
            SharedValue {
                value: m.p[k],
                uncertainty: m.std_errors[k],
                range: [ranges[k].0, ranges[k].1],
                at_bound: m.at_bound[k],
                typical: r.typical(&prepared[0].base, &sets[0].data),
            },
        );
    }
    let mut instruments = Vec::with_capacity(sets.len());
    let mut results = Vec::with_capacity(sets.len());
    for (i, (set, pr)) in sets.iter().zip(&prepared).enumerate() {
        let inst = joint.instrument(i, &m.p)?;
        let (each, source) = own_values(pr, &inst, "fitted");
        results.push(describe(&inst, &set.data, each, source)?);
        instruments.push(inst);
    }
    Ok(Stock {
        shared,
        instruments,
        results,
        chi2: m.chi2,
        chi2_start: m.chi2_start,
        residuals: joint.n_residuals,
        evaluations: joint.evaluations.load(Ordering::Relaxed),
    })
}

fn check_sets(sets: &[Set], flag: &str) -> Result<()> {
    if sets.len() > MAX_SETS {
        return Err(MeasureError::request(
            flag,
            format!("{} instruments; at most {MAX_SETS}", sets.len()),
        ));
    }
    let mut names: Vec<&str> = sets.iter().map(|s| s.instrument.name()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(MeasureError::request(
            flag,
            format!(
                "two instruments are named {}: give each config its own name",
                crate::quote::quote_input(w[0])
            ),
        ));
    }
    Ok(())
}

/// Calibrate the shared and each parameters on `sets`, predict `predict`, and with
/// `leave_one_out` predict every set from a calibration on the others (`progress` is
/// called after each of those with (done, total)).
pub fn calibrate(
    sets: &[Set],
    predict_sets: &[Set],
    leave_one_out: bool,
    settings: &CalibrateSettings,
    progress: Option<&(dyn Fn(usize, usize) + Sync)>,
) -> Result<Calibration> {
    if sets.is_empty() {
        return Err(MeasureError::request(
            "--set",
            "give at least one CONFIG=DATA",
        ));
    }
    if settings.shared.is_empty() {
        return Err(MeasureError::request(
            "--shared",
            "name at least one parameter to share",
        ));
    }
    if leave_one_out && sets.len() < 2 {
        return Err(MeasureError::request(
            "--leave-one-out",
            "needs at least two --set: each is predicted from a calibration on the others",
        ));
    }
    let all: Vec<Set> = sets.iter().chain(predict_sets).cloned().collect();
    check_sets(&all, "--set/--predict")?;
    let stock = calibrate_only(sets, settings)?;
    let shared = stock.shared;
    let mut evaluations = stock.evaluations;
    let mut predicted = Vec::new();
    let mut predictions = Vec::new();
    for s in predict_sets {
        let (inst, r) = predict_set(s, &shared, settings)?;
        predicted.push(inst);
        predictions.push(r);
    }
    let leave_one_out = if leave_one_out {
        let done = AtomicUsize::new(0);
        let folds = (0..sets.len())
            .into_par_iter()
            .map(|k| {
                let rest: Vec<Set> = sets
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != k)
                    .map(|(_, s)| s.clone())
                    .collect();
                let fold = calibrate_only(&rest, settings)?;
                let (sh, ev) = (fold.shared, fold.evaluations);
                let (_, r) = predict_set(&sets[k], &sh, settings)?;
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(p) = progress {
                    p(n, sets.len());
                }
                Ok((r, sh.into_iter().map(|(k, v)| (k, v.value)).collect(), ev))
            })
            .collect::<Result<Vec<(InstrumentResult, BTreeMap<String, f64>, usize)>>>()?;
        let pcts: Vec<f64> = folds.iter().filter_map(|f| f.0.angle_rmse_pct).collect();
        evaluations += folds.iter().map(|f| f.2).sum::<usize>();
        let (instruments, shared): (Vec<_>, Vec<_>) =
            folds.into_iter().map(|(r, s, _)| (r, s)).unzip();
        Some(LeaveOneOut {
            instruments,
            mean_angle_rmse_pct: (!pcts.is_empty())
                .then(|| pcts.iter().sum::<f64>() / pcts.len() as f64),
            shared,
        })
    } else {
        None
    };
    Ok(Calibration {
        shared,
        instruments: stock.results,
        predictions,
        leave_one_out,
        chi2: stock.chi2,
        chi2_start: stock.chi2_start,
        residuals: stock.residuals,
        evaluations,
        calibrated: stock.instruments,
        predicted,
    })
}
