//! Bounded least-squares calibration of named parameters against measurements.
//!
//! The objective is χ² = Σ r², the weighted residuals of [`crate::metrics::weighted`]
//! (each mean measured quantity against the model, over the noise of that mean),
//! minimised by [`crate::lsq::minimize`] over the feasible range of every parameter.

use std::sync::atomic::{AtomicUsize, Ordering};

use serde::Serialize;
use sidenotch_model::Instrument;

use crate::data::Measurements;
use crate::error::Result;
use crate::lsq::{LeastSquares, minimize};
use crate::metrics::weighted;
use crate::noise::Noise;
use crate::params::ParamRef;
use crate::predict::predict;

/// Residual given to every quantity where the model cannot be built or solved.
const PENALTY: f64 = 1e3;

/// Settings of a fit (defaults on each field).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSettings {
    /// Points of the scan of each parameter's range. Default 13.
    pub scan_points: usize,
    /// Trust-region iterations at most. Default 60.
    pub max_iter: u64,
    /// Set per-notch rest angles from the data's zero-tension readings instead of fitting
    /// them (docs/model.md §10 B3). Default true.
    pub pin_rest_angles: bool,
}

impl Default for FitSettings {
    fn default() -> Self {
        FitSettings {
            scan_points: 13,
            max_iter: 60,
            pin_rest_angles: true,
        }
    }
}

/// A fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedParam {
    /// Dotted name.
    pub name: String,
    /// Value at the optimum.
    pub value: f64,
    /// Standard error from the Jacobian (None when not identifiable).
    pub std_error: Option<f64>,
    /// Value before the fit.
    pub start: f64,
    /// Range searched.
    pub range: [f64; 2],
    /// True when the optimum sits on an end of the range.
    pub at_bound: bool,
    /// True when the data set it (a rest angle pinned by a zero-tension reading) rather
    /// than the fit.
    pub pinned: bool,
}

/// The result of a fit.
#[derive(Debug, Clone)]
pub struct FitResult {
    /// The instrument with the fitted values.
    pub instrument: Instrument,
    /// The parameters.
    pub params: Vec<FittedParam>,
    /// χ² at the optimum.
    pub chi2: f64,
    /// χ² before.
    pub chi2_start: f64,
    /// Number of weighted residuals N.
    pub residuals: usize,
    /// Model evaluations spent.
    pub evaluations: usize,
}

/// The least-squares problem of one fit.
pub struct Objective<'a> {
    base: &'a Instrument,
    data: &'a Measurements,
    noise: &'a Noise,
    params: &'a [ParamRef],
    n_residuals: usize,
    evaluations: AtomicUsize,
}

impl<'a> Objective<'a> {
    /// The objective of fitting `params` of `base` to `data`.
    pub fn new(
        base: &'a Instrument,
        data: &'a Measurements,
        noise: &'a Noise,
        params: &'a [ParamRef],
    ) -> Self {
        let n_residuals = data.groups.iter().map(|g| g.values.len()).sum();
        Objective {
            base,
            data,
            noise,
            params,
            n_residuals,
            evaluations: AtomicUsize::new(0),
        }
    }

    /// The instrument with parameter values `p` (an error where `p` leaves the valid
    /// region).
    pub fn instrument(&self, p: &[f64]) -> sidenotch_model::Result<Instrument> {
        let mut inst = self.base.to_builder();
        for (r, &v) in self.params.iter().zip(p) {
            r.set(&mut inst, v);
        }
        inst.build()
    }

    /// Weighted residuals at `p` (the penalty where the model fails).
    pub fn residuals(&self, p: &[f64]) -> Vec<f64> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let Ok(inst) = self.instrument(p) else {
            return vec![PENALTY; self.n_residuals];
        };
        match predict(inst.model(), self.data) {
            Ok(states) => weighted(self.data, &states, self.noise),
            Err(_) => vec![PENALTY; self.n_residuals],
        }
    }

    /// χ² at `p`.
    pub fn chi2(&self, p: &[f64]) -> f64 {
        self.residuals(p).iter().map(|r| r * r).sum()
    }

    /// Evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(Ordering::Relaxed)
    }
}

impl LeastSquares for Objective<'_> {
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        Objective::residuals(self, p)
    }
    fn param_name(&self, i: usize) -> String {
        self.params[i].name()
    }
    fn n_residuals(&self) -> usize {
        self.n_residuals
    }
}

/// Fit `params` of `base` to `data`, every parameter inside its feasible range. Rest
/// angles the data read at zero tension are pinned to those readings, not fitted
/// ([`crate::rest::pin`]).
pub fn fit(
    base: &Instrument,
    data: &Measurements,
    noise: &Noise,
    params: &[ParamRef],
    settings: FitSettings,
) -> Result<FitResult> {
    let mut parts = base.to_builder();
    let (free, pinned) = if settings.pin_rest_angles {
        crate::rest::pin(&mut parts, data, params)
    } else {
        (params.to_vec(), Vec::new())
    };
    let pinned_base = parts.build()?;
    let mut r = fit_free(&pinned_base, data, noise, &free, settings)?;
    let before = Objective::new(base, data, noise, &[]);
    r.chi2_start = before.chi2(&[]);
    r.evaluations += 1;
    crate::metrics::check_chi2(&data.file, &[r.chi2, r.chi2_start])?;
    r.params.extend(pinned.into_iter().map(|p| {
        FittedParam {
            start: params
                .iter()
                .find(|q| q.name() == p.name)
                .map_or(0.0, |q| q.get(base)),
            name: p.name,
            value: p.value,
            std_error: None,
            range: [p.value, p.value],
            at_bound: false,
            pinned: true,
        }
    }));
    Ok(r)
}

/// [`fit`] of parameters that are all free.
fn fit_free(
    base: &Instrument,
    data: &Measurements,
    noise: &Noise,
    params: &[ParamRef],
    settings: FitSettings,
) -> Result<FitResult> {
    let obj = Objective::new(base, data, noise, params);
    let start: Vec<f64> = params.iter().map(|p| p.get(base)).collect();
    let ranges: Vec<(f64, f64)> = params.iter().map(|p| p.feasible_range(base)).collect();
    let m = minimize(
        &obj,
        &start,
        &ranges,
        settings.scan_points,
        settings.max_iter,
    )?;
    let fitted = params
        .iter()
        .enumerate()
        .map(|(i, r)| FittedParam {
            name: r.name(),
            value: m.p[i],
            std_error: m.std_errors[i],
            start: start[i],
            range: [ranges[i].0, ranges[i].1],
            at_bound: m.at_bound[i],
            pinned: false,
        })
        .collect();
    Ok(FitResult {
        instrument: obj.instrument(&m.p)?,
        params: fitted,
        chi2: m.chi2,
        chi2_start: m.chi2_start,
        residuals: obj.n_residuals,
        evaluations: obj.evaluations(),
    })
}
