//! `fit` as one call: named parameters calibrated against measurements, with the metrics
//! before and after, the plausibility of each value and the predictive checks
//! (`sidenotch fit --json`).

use serde::Serialize;
use sidenotch_measure::plausible::{Judgement, judge};
use sidenotch_measure::predictive::{Predictive, predictive};
use sidenotch_measure::{
    Comparison, FitSettings, FittedParam, Measurements, Metrics, ParamRef, compare, fit,
    noise::estimate,
};
use sidenotch_model::Instrument;

use crate::{Error, Result};

/// The parameters named by `names` (`<effect>.<param>`, a list parameter without its index
/// for all its entries, `material.…`); `option` names the argument in errors.
pub fn param_refs(inst: &Instrument, names: &[String], option: &str) -> Result<Vec<ParamRef>> {
    let mut refs = Vec::new();
    for name in names {
        for p in ParamRef::parse_list(inst, name.trim())? {
            if refs.contains(&p) {
                return Err(Error::request(
                    option,
                    format!("{} is given twice", p.name()),
                ));
            }
            refs.push(p);
        }
    }
    if refs.is_empty() {
        return Err(Error::request(option, "name at least one parameter"));
    }
    Ok(refs)
}

/// What `sidenotch fit --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    /// Every parameter: start, value, standard error, range.
    pub params: Vec<FittedParam>,
    /// Metrics of the config as given.
    pub before: Metrics,
    /// Metrics of the calibrated config.
    pub after: Metrics,
    /// χ² of the config as given.
    pub chi2_before: f64,
    /// χ² of the calibrated config.
    pub chi2_after: f64,
    /// Number of weighted residuals.
    pub residuals: usize,
    /// Model evaluations the fit took.
    pub evaluations: usize,
    /// Where the calibrated config was written (by the caller).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub config: Option<String>,
    /// Whether each value is plausible, or may stand in for something else.
    pub plausibility: Vec<Judgement>,
    /// The predictive checks (refits on parts of the data), unless skipped.
    pub predictive: Option<Predictive>,
}

/// A fit and its report.
#[derive(Debug, Clone)]
pub struct FitRun {
    /// The calibrated instrument.
    pub instrument: Instrument,
    /// The report (its `config` is `None`: the caller writes the config).
    pub report: FitReport,
    /// The config as given against the data.
    pub before: Comparison,
    /// The calibrated config against the data.
    pub after: Comparison,
}

/// Fit `refs` of `inst` to `data`; `with_predictive` runs the predictive checks.
pub fn fit_with_report(
    inst: &Instrument,
    data: &Measurements,
    refs: &[ParamRef],
    settings: FitSettings,
    with_predictive: bool,
) -> Result<FitRun> {
    data.check_notches(inst.notches().len())?;
    let noise = estimate(data);
    let before = compare(inst, data)?;
    let r = fit(inst, data, &noise, refs, settings)?;
    let after = compare(&r.instrument, data)?;
    let predictive = if with_predictive {
        predictive(inst, refs, data, &noise, settings)?
    } else {
        None
    };
    let plausibility = judge(&r.params, &r.instrument, data);
    Ok(FitRun {
        report: FitReport {
            params: r.params,
            before: before.metrics,
            after: after.metrics,
            chi2_before: r.chi2_start,
            chi2_after: r.chi2,
            residuals: r.residuals,
            evaluations: r.evaluations,
            config: None,
            plausibility,
            predictive,
        },
        instrument: r.instrument,
        before,
        after,
    })
}
