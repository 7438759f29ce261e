//! Bounded least-squares calibration of named parameters against measurements.
//!
//! The objective is χ² = Σ r², the weighted residuals of [`crate::metrics::weighted`]
//! (each mean measured quantity against the model, over the noise of that mean).
//! - One parameter: a scan of the feasible range, then argmin's Brent minimiser in the
//!   bracket of the best scan point (robust to the jumps that snap-throughs put into χ²).
//! - Several: coordinate scans for a start, then argmin's trust-region method with the
//!   dogleg step on the Gauss–Newton model (`∇ = Jᵀr`, `H ≈ JᵀJ`), on unbounded variables
//!   `p = lo + (hi − lo) / (1 + e^{−u})` that keep every parameter inside its range; the
//!   Jacobian by forward differences, its columns evaluated in parallel (rayon).
//!
//! Uncertainty at the optimum: `cov = s² (JᵀJ)⁻¹` with the Jacobian in the parameters by
//! central differences and `s² = max(1, χ²/(N − k))` (the noise scale, inflated when the
//! model does not fit to the noise).
//!
//! ## References
//! J. Nocedal, S. J. Wright, *Numerical Optimization*, 2nd ed., Springer, 2006, ch. 4
//! (trust regions, dogleg) and ch. 10 (least squares).

use std::cell::RefCell;
use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Error as ArgminError, Executor, Gradient, Hessian};
use argmin::solver::brent::BrentOpt;
use argmin::solver::trustregion::{Dogleg, TrustRegion};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;
use sidenotch_model::Instrument;

use crate::data::Measurements;
use crate::error::{MeasureError, Result};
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
    /// them (beyond.md B3). Default true.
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

    /// The instrument with parameter values `p`.
    pub fn instrument(&self, p: &[f64]) -> Instrument {
        let mut inst = self.base.clone();
        for (r, &v) in self.params.iter().zip(p) {
            r.set(&mut inst, v);
        }
        inst
    }

    /// Weighted residuals at `p` (the penalty where the model fails).
    pub fn residuals(&self, p: &[f64]) -> Vec<f64> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let inst = self.instrument(p);
        let Ok(model) = inst.model() else {
            return vec![PENALTY; self.n_residuals];
        };
        match predict(&model, self.data) {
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

/// One-dimensional cost for Brent.
struct Line<'o, 'a> {
    obj: &'o Objective<'a>,
    fixed: Vec<f64>,
    index: usize,
}

impl CostFunction for Line<'_, '_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> std::result::Result<f64, ArgminError> {
        let mut p = self.fixed.clone();
        p[self.index] = *x;
        Ok(self.obj.chi2(&p))
    }
}

/// Scan parameter `index` over `[lo, hi]` (others fixed), refine the best bracket with
/// Brent; returns (value, χ²).
fn line_search(
    obj: &Objective<'_>,
    p: &[f64],
    index: usize,
    lo: f64,
    hi: f64,
    points: usize,
) -> Result<(f64, f64)> {
    if hi <= lo {
        let v = lo;
        let mut q = p.to_vec();
        q[index] = v;
        return Ok((v, obj.chi2(&q)));
    }
    let points = points.max(3);
    let xs: Vec<f64> = (0..points)
        .map(|k| lo + (hi - lo) * k as f64 / (points - 1) as f64)
        .collect();
    let costs: Vec<f64> = xs
        .par_iter()
        .map(|&x| {
            let mut q = p.to_vec();
            q[index] = x;
            obj.chi2(&q)
        })
        .collect();
    let best = (0..points)
        .min_by(|&a, &b| costs[a].total_cmp(&costs[b]))
        .unwrap_or(0);
    let (a, b) = (xs[best.saturating_sub(1)], xs[(best + 1).min(points - 1)]);
    let line = Line {
        obj,
        fixed: p.to_vec(),
        index,
    };
    let solver = BrentOpt::new(a, b).set_tolerance(1e-8, 1e-9 * (hi - lo));
    let res = Executor::new(line, solver)
        .configure(|s| s.max_iters(60))
        .run()
        .map_err(|e| MeasureError::Fit(format!("Brent on {}: {e}", obj.params[index].name())))?;
    let st = res.state();
    let (x, c) = (st.best_param.unwrap_or(xs[best]), st.get_best_cost());
    // Keep the scan's best if Brent ended worse (a jump inside the bracket).
    Ok(if c <= costs[best] {
        (x, c)
    } else {
        (xs[best], costs[best])
    })
}

/// The last linearization: (u, residuals, Jacobian in u).
type Linearization = (Vec<f64>, DVector<f64>, DMatrix<f64>);

/// The bounded problem in unbounded variables for the trust region.
struct Bounded<'o, 'a> {
    obj: &'o Objective<'a>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    cache: RefCell<Option<Linearization>>,
}

fn logistic(u: f64) -> f64 {
    1.0 / (1.0 + (-u).exp())
}

/// `p = lo + (hi − lo) · logistic(u)`.
fn to_p(lo: &[f64], hi: &[f64], u: &[f64]) -> Vec<f64> {
    u.iter()
        .enumerate()
        .map(|(i, &x)| lo[i] + (hi[i] - lo[i]) * logistic(x))
        .collect()
}

impl Bounded<'_, '_> {
    fn to_p(&self, u: &[f64]) -> Vec<f64> {
        to_p(&self.lo, &self.hi, u)
    }

    fn to_u(&self, p: &[f64]) -> Vec<f64> {
        p.iter()
            .enumerate()
            .map(|(i, &x)| {
                let w = ((x - self.lo[i]) / (self.hi[i] - self.lo[i])).clamp(1e-6, 1.0 - 1e-6);
                (w / (1.0 - w)).ln()
            })
            .collect()
    }

    /// Residuals and their Jacobian in u (forward differences, columns in parallel).
    fn linearize(&self, u: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
        let key: Vec<f64> = u.iter().copied().collect();
        if let Some((k, r, j)) = self.cache.borrow().as_ref()
            && *k == key
        {
            return (r.clone(), j.clone());
        }
        let k = key.len();
        let r0 = self.obj.residuals(&self.to_p(&key));
        let h = 1e-4;
        let (obj, lo, hi) = (self.obj, &self.lo, &self.hi);
        let cols: Vec<Vec<f64>> = (0..k)
            .into_par_iter()
            .map(|i| {
                let mut v = key.clone();
                v[i] += h;
                let ri = obj.residuals(&to_p(lo, hi, &v));
                ri.iter().zip(&r0).map(|(a, b)| (a - b) / h).collect()
            })
            .collect();
        let n = r0.len();
        let jac = DMatrix::from_fn(n, k, |row, col| cols[col][row]);
        let r = DVector::from_vec(r0);
        *self.cache.borrow_mut() = Some((key, r.clone(), jac.clone()));
        (r, jac)
    }
}

impl CostFunction for Bounded<'_, '_> {
    type Param = DVector<f64>;
    type Output = f64;
    fn cost(&self, u: &DVector<f64>) -> std::result::Result<f64, ArgminError> {
        let key: Vec<f64> = u.iter().copied().collect();
        if let Some((k, r, _)) = self.cache.borrow().as_ref()
            && *k == key
        {
            return Ok(0.5 * r.norm_squared());
        }
        Ok(0.5 * self.obj.chi2(&self.to_p(&key)))
    }
}

impl Gradient for Bounded<'_, '_> {
    type Param = DVector<f64>;
    type Gradient = DVector<f64>;
    fn gradient(&self, u: &DVector<f64>) -> std::result::Result<DVector<f64>, ArgminError> {
        let (r, j) = self.linearize(u);
        Ok(j.transpose() * r)
    }
}

impl Hessian for Bounded<'_, '_> {
    type Param = DVector<f64>;
    type Hessian = DMatrix<f64>;
    fn hessian(&self, u: &DVector<f64>) -> std::result::Result<DMatrix<f64>, ArgminError> {
        let (_, j) = self.linearize(u);
        let mut h = j.transpose() * &j;
        // A little Levenberg damping keeps the dogleg's inverse defined for flat directions.
        let damp = 1e-9 * (h.trace() / h.nrows() as f64).max(1e-12);
        for i in 0..h.nrows() {
            h[(i, i)] += damp;
        }
        Ok(h)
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
    let mut pinned_base = base.clone();
    let (free, pinned) = if settings.pin_rest_angles {
        crate::rest::pin(&mut pinned_base, data, params)
    } else {
        (params.to_vec(), Vec::new())
    };
    let mut r = fit_free(&pinned_base, data, noise, &free, settings)?;
    let before = Objective::new(base, data, noise, &[]);
    r.chi2_start = before.chi2(&[]);
    r.evaluations += 1;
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
    let chi2_start = obj.chi2(&start);
    let mut p: Vec<f64> = start
        .iter()
        .zip(&ranges)
        .map(|(v, r)| v.clamp(r.0, r.1))
        .collect();
    let mut chi2 = obj.chi2(&p);
    // Coordinate scans (one pass per parameter; two passes when there are several).
    let passes = if params.len() == 1 { 1 } else { 2 };
    for _ in 0..passes {
        for i in 0..params.len() {
            let (v, c) = line_search(&obj, &p, i, ranges[i].0, ranges[i].1, settings.scan_points)?;
            if c <= chi2 {
                p[i] = v;
                chi2 = c;
            }
        }
    }
    if params.len() > 1 {
        let problem = Bounded {
            obj: &obj,
            lo: ranges.iter().map(|r| r.0).collect(),
            hi: ranges.iter().map(|r| r.1).collect(),
            cache: RefCell::new(None),
        };
        let u0 = DVector::from_vec(problem.to_u(&p));
        let lo = problem.lo.clone();
        let hi = problem.hi.clone();
        let solver: TrustRegion<Dogleg<f64>, f64> = TrustRegion::new(Dogleg::new())
            .with_radius(1.0)
            .and_then(|t| t.with_max_radius(20.0))
            .map_err(|e| MeasureError::Fit(e.to_string()))?;
        let res = Executor::new(problem, solver)
            .configure(|s| s.param(u0).max_iters(settings.max_iter))
            .run()
            .map_err(|e| MeasureError::Fit(format!("trust region: {e}")))?;
        let st = res.state();
        if let Some(u) = st.best_param.as_ref() {
            let c = 2.0 * st.get_best_cost();
            if c < chi2 {
                p = to_p(&lo, &hi, u.as_slice());
                chi2 = c;
            }
        }
    }
    let n = obj.n_residuals;
    let std = std_errors(&obj, &p, &ranges, chi2, n);
    let fitted = params
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let span = (ranges[i].1 - ranges[i].0).max(1e-300);
            FittedParam {
                name: r.name(),
                value: p[i],
                std_error: std[i],
                start: start[i],
                range: [ranges[i].0, ranges[i].1],
                at_bound: (p[i] - ranges[i].0) < 1e-6 * span || (ranges[i].1 - p[i]) < 1e-6 * span,
                pinned: false,
            }
        })
        .collect();
    Ok(FitResult {
        instrument: obj.instrument(&p),
        params: fitted,
        chi2,
        chi2_start,
        residuals: n,
        evaluations: obj.evaluations(),
    })
}

/// Standard errors from the Jacobian in the parameters (central differences).
fn std_errors(
    obj: &Objective<'_>,
    p: &[f64],
    ranges: &[(f64, f64)],
    chi2: f64,
    n: usize,
) -> Vec<Option<f64>> {
    let k = p.len();
    let cols: Vec<Vec<f64>> = (0..k)
        .into_par_iter()
        .map(|i| {
            let h = 1e-4 * (ranges[i].1 - ranges[i].0).max(1e-12);
            let (a, b) = ((p[i] - h).max(ranges[i].0), (p[i] + h).min(ranges[i].1));
            let (mut qa, mut qb) = (p.to_vec(), p.to_vec());
            qa[i] = a;
            qb[i] = b;
            let (ra, rb) = (obj.residuals(&qa), obj.residuals(&qb));
            ra.iter().zip(&rb).map(|(x, y)| (y - x) / (b - a)).collect()
        })
        .collect();
    let rows = cols.first().map_or(0, |c| c.len());
    let j = DMatrix::from_fn(rows, k, |r, c| cols[c][r]);
    let jtj = j.transpose() * &j;
    let s2 = if n > k {
        (chi2 / (n - k) as f64).max(1.0)
    } else {
        1.0
    };
    match jtj.try_inverse() {
        Some(inv) => (0..k)
            .map(|i| {
                let v = inv[(i, i)] * s2;
                (v.is_finite() && v >= 0.0).then(|| v.sqrt())
            })
            .collect(),
        None => vec![None; k],
    }
}
