//! Bounded least squares, for one instrument ([`crate::fit`]) or several at once
//! ([`crate::calibrate`]): χ² = Σ r(p)² over weighted residuals, every parameter inside
//! its range.
//! - One parameter: a scan of the range, then argmin's Brent minimiser in the bracket of
//!   the best scan point (robust to the jumps that snap-throughs put into χ²).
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

use argmin::core::{CostFunction, Error as ArgminError, Executor, Gradient, Hessian};
use argmin::solver::brent::BrentOpt;
use argmin::solver::trustregion::{Dogleg, TrustRegion};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use crate::error::{MeasureError, Result};

/// The optimum of a bounded least-squares problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// Parameter values.
    pub p: Vec<f64>,
    /// χ² there.
    pub chi2: f64,
    /// χ² at the start.
    pub chi2_start: f64,
    /// Standard errors (None when not identifiable).
    pub std_errors: Vec<Option<f64>>,
    /// Each parameter on an end of its range.
    pub at_bound: Vec<bool>,
}

/// A bounded least-squares problem: χ² = Σ r(p)², each parameter in a range.
pub trait LeastSquares: Sync {
    /// The weighted residuals at `p` (a large penalty where the model fails).
    fn residuals(&self, p: &[f64]) -> Vec<f64>;
    /// Name of parameter `i` (for messages).
    fn param_name(&self, i: usize) -> String;
    /// Number of residuals N.
    fn n_residuals(&self) -> usize;
    /// χ² at `p`.
    fn chi2(&self, p: &[f64]) -> f64 {
        self.residuals(p).iter().map(|r| r * r).sum()
    }
}

/// Minimise `problem` from `start` with every parameter inside `ranges`: coordinate scans
/// (one pass for one parameter, two for several; none with `scan_points` = 0, to refine
/// a start already near the optimum), then the dogleg trust region on the
/// logistic-transformed variables; standard errors from the Jacobian at the optimum.
pub fn minimize<P: LeastSquares + ?Sized>(
    obj: &P,
    start: &[f64],
    ranges: &[(f64, f64)],
    scan_points: usize,
    max_iter: u64,
) -> Result<Minimum> {
    let chi2_start = obj.chi2(start);
    let mut p: Vec<f64> = start
        .iter()
        .zip(ranges)
        .map(|(v, r)| v.clamp(r.0, r.1))
        .collect();
    let mut chi2 = obj.chi2(&p);
    let k = p.len();
    let passes = match (scan_points, k) {
        (0, _) => 0,
        (_, 1) => 1,
        _ => 2,
    };
    for _ in 0..passes {
        for i in 0..k {
            let (v, c) = line_search(obj, &p, i, ranges[i].0, ranges[i].1, scan_points)?;
            if c <= chi2 {
                p[i] = v;
                chi2 = c;
            }
        }
    }
    if k > 1 {
        let problem = Bounded {
            obj,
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
            .configure(|s| s.param(u0).max_iters(max_iter))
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
    let std = std_errors(obj, &p, ranges, chi2, obj.n_residuals());
    let at_bound = (0..k)
        .map(|i| {
            let span = (ranges[i].1 - ranges[i].0).max(1e-300);
            (p[i] - ranges[i].0) < 1e-6 * span || (ranges[i].1 - p[i]) < 1e-6 * span
        })
        .collect();
    Ok(Minimum {
        p,
        chi2,
        chi2_start,
        std_errors: std,
        at_bound,
    })
}

/// One-dimensional cost for Brent.
struct Line<'o, P: LeastSquares + ?Sized> {
    obj: &'o P,
    fixed: Vec<f64>,
    index: usize,
}

impl<P: LeastSquares + ?Sized> CostFunction for Line<'_, P> {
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
fn line_search<P: LeastSquares + ?Sized>(
    obj: &P,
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
        .map_err(|e| MeasureError::Fit(format!("Brent on {}: {e}", obj.param_name(index))))?;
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
struct Bounded<'o, P: LeastSquares + ?Sized> {
    obj: &'o P,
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

impl<P: LeastSquares + ?Sized> Bounded<'_, P> {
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

impl<P: LeastSquares + ?Sized> CostFunction for Bounded<'_, P> {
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

impl<P: LeastSquares + ?Sized> Gradient for Bounded<'_, P> {
    type Param = DVector<f64>;
    type Gradient = DVector<f64>;
    fn gradient(&self, u: &DVector<f64>) -> std::result::Result<DVector<f64>, ArgminError> {
        let (r, j) = self.linearize(u);
        Ok(j.transpose() * r)
    }
}

impl<P: LeastSquares + ?Sized> Hessian for Bounded<'_, P> {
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

/// Standard errors from the Jacobian in the parameters (central differences).
fn std_errors<P: LeastSquares + ?Sized>(
    obj: &P,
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

/// `inner` with only the parameters `free` varied, the others held at `full`'s values.
pub struct Subset<'a, P: LeastSquares + ?Sized> {
    /// The whole problem.
    pub inner: &'a P,
    /// Every parameter's value; those in `free` are replaced.
    pub full: Vec<f64>,
    /// Indices of the varied parameters.
    pub free: Vec<usize>,
}

impl<P: LeastSquares + ?Sized> Subset<'_, P> {
    /// The whole parameter vector for values `p` of the free ones.
    pub fn expand(&self, p: &[f64]) -> Vec<f64> {
        let mut q = self.full.clone();
        for (&i, &v) in self.free.iter().zip(p) {
            q[i] = v;
        }
        q
    }
}

impl<P: LeastSquares + ?Sized> LeastSquares for Subset<'_, P> {
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        self.inner.residuals(&self.expand(p))
    }
    fn param_name(&self, i: usize) -> String {
        self.inner.param_name(self.free[i])
    }
    fn n_residuals(&self) -> usize {
        self.inner.n_residuals()
    }
}
