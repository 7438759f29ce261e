//! Local refinement by sequential quadratic programming in the unit box: at every
//! iterate the constraints and the objective are linearised by finite differences
//! (evaluated in parallel), and the step solves the elastic trust-region QP
//!
//! ```text
//! min_d,s  ½ dᵀ B d + ∇fᵀ d + ρ Σ s_i
//! s.t.     c̃_i + ∇c_iᵀ d ≤ s_i,  s_i ≥ 0,   |d_j| ≤ Δ,   0 ≤ z_j + d_j ≤ 1
//! ```
//!
//! with clarabel; `c̃_i = c_i + max(k σ_i, shift_i) + margin` backs every constraint off
//! by k standard deviations σ_i of its linearised tolerance stack-up, or by an empirical
//! shift from a Monte Carlo analysis when larger (robust design), B is a damped
//! BFGS approximation of the Hessian of the Lagrangian, and the step is accepted on the
//! ℓ1 merit `f + ρ Σ max(0, c̃_i)` by the ratio of actual to predicted reduction.
//!
//! ## References
//! J. Nocedal, S. J. Wright, *Numerical Optimization*, 2nd ed., Springer, 2006:
//! Sl1QP (§18.5), damped BFGS (Procedure 18.2), trust regions (§4.1).
//! P. Goulart, Y. Chen, "Clarabel: An interior-point solver for conic programs with
//! quadratic objectives", arXiv:2405.12762, 2024.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use rayon::prelude::*;
use serde::Serialize;

use crate::evaluate::{Evaluation, Evaluator};
use crate::layout::Layout;
use crate::observer::Counter;

/// Settings of the refinement (defaults on each field).
#[derive(Debug, Clone, PartialEq)]
pub struct SqpSettings {
    /// Iterations at most. Default 40.
    pub max_iter: usize,
    /// Finite-difference step in the unit box. Default 1e-4.
    pub fd_step: f64,
    /// First trust-region radius (∞-norm, unit box). Default 0.05.
    pub trust_initial: f64,
    /// Radius below which the refinement stops. Default 1e-6.
    pub trust_min: f64,
    /// Penalty ρ of the elastic constraints. Default 100.
    pub penalty: f64,
    /// Back-off k in standard deviations. Default 0 (nominal).
    pub backoff: f64,
    /// Half-width of the uniform error of every variable in the unit box (for σ_i).
    pub tolerance_z: Vec<f64>,
    /// Constant margin added to every normalised constraint. Default 1e-4.
    pub margin: f64,
    /// Empirical back-off of every constraint (normalised), e.g. from a Monte Carlo
    /// yield analysis: the constraint is `c + max(k σ, shift) + margin ≤ 0`. Default 0.
    pub shift: Vec<f64>,
    /// Weights of the three objectives (force, length, strain).
    pub weights: [f64; 3],
}

impl SqpSettings {
    /// Defaults for a problem of `dim` variables minimising `weights`.
    pub fn new(dim: usize, weights: [f64; 3]) -> SqpSettings {
        SqpSettings {
            max_iter: 40,
            fd_step: 1e-4,
            trust_initial: 0.05,
            trust_min: 1e-6,
            penalty: 100.0,
            backoff: 0.0,
            tolerance_z: vec![0.0; dim],
            margin: 1e-4,
            shift: Vec::new(),
            weights,
        }
    }
}

/// Why the refinement stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SqpStatus {
    /// The QP predicts no further decrease of the merit.
    Converged,
    /// The iteration limit was reached.
    MaxIterations,
    /// The trust region shrank below its minimum (no step the model trusts).
    TrustRegion,
    /// The start point cannot be linearised (the model failed there).
    FailedStart,
    /// The QP solver did not return a solution.
    Qp(String),
}

/// One iteration of the refinement.
#[derive(Debug, Clone, Serialize)]
pub struct SqpStep {
    /// Iteration.
    pub iteration: usize,
    /// Merit at the iterate.
    pub merit: f64,
    /// Objective at the iterate (weighted, normalised).
    pub objective: f64,
    /// Largest backed-off constraint value at the iterate.
    pub violation: f64,
    /// Trust-region radius used.
    pub trust: f64,
    /// Ratio of actual to predicted merit reduction of the trial step (none when the QP
    /// predicts no decrease and no trial is made).
    pub ratio: Option<f64>,
    /// Step accepted.
    pub accepted: bool,
}

/// Result of one refinement.
#[derive(Debug, Clone)]
pub struct SqpOutcome {
    /// Final point of the unit box.
    pub z: Vec<f64>,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// Standard deviation of every constraint at the final point (linearised stack-up).
    pub sigma: Vec<f64>,
    /// Why it stopped.
    pub status: SqpStatus,
    /// The iterations.
    pub history: Vec<SqpStep>,
    /// Trial points and their evaluations (for the evaluation table).
    pub trials: Vec<(Vec<f64>, Evaluation)>,
}

fn weighted(e: &Evaluation, w: &[f64; 3]) -> f64 {
    e.objectives.iter().zip(w).map(|(a, b)| a * b).sum()
}

/// A linearisation at a point: ∇f and the Jacobian rows of the constraints.
struct Linear {
    grad_f: Vec<f64>,
    jac: Vec<Vec<f64>>,
}

fn linearise(
    evaluator: &Evaluator<'_>,
    layout: &Layout,
    z: &[f64],
    at: &Evaluation,
    s: &SqpSettings,
    counter: &Counter<'_>,
) -> Linear {
    let dim = z.len();
    let m = at.g.len();
    let cols: Vec<(Vec<f64>, f64)> = (0..dim)
        .into_par_iter()
        .map(|i| {
            let mut zz = z.to_vec();
            let h = if z[i] + s.fd_step <= 1.0 {
                s.fd_step
            } else {
                -s.fd_step
            };
            zz[i] += h;
            let e = evaluator.evaluate(layout, &layout.to_x(&zz));
            counter.add(1);
            if e.failure.is_some() {
                return (vec![0.0; m], 0.0);
            }
            let dg = e.g.iter().zip(&at.g).map(|(a, b)| (a - b) / h).collect();
            let df = (weighted(&e, &s.weights) - weighted(at, &s.weights)) / h;
            (dg, df)
        })
        .collect();
    let mut jac = vec![vec![0.0; dim]; m];
    let mut grad_f = vec![0.0; dim];
    for (i, (dg, df)) in cols.into_iter().enumerate() {
        grad_f[i] = df;
        for r in 0..m {
            jac[r][i] = dg[r];
        }
    }
    Linear { grad_f, jac }
}

/// σ_i of every constraint: `sqrt(Σ_j (∂c_i/∂z_j · t_j)² / 3)` for uniform errors ±t_j.
fn stack_up(lin: &Linear, tol: &[f64]) -> Vec<f64> {
    lin.jac
        .iter()
        .map(|row| {
            (row.iter()
                .zip(tol)
                .map(|(a, t)| (a * t).powi(2))
                .sum::<f64>()
                / 3.0)
                .sqrt()
        })
        .collect()
}

/// The QP step and the constraint multipliers, or why clarabel failed.
fn qp_step(
    b: &[Vec<f64>],
    lin: &Linear,
    c: &[f64],
    z: &[f64],
    trust: f64,
    rho: f64,
) -> Result<(Vec<f64>, Vec<f64>), String> {
    let n = z.len();
    let m = c.len();
    let nv = n + m;
    // P: upper triangle of blockdiag(B, ε I).
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for r in 0..n {
        for col in r..n {
            if b[r][col] != 0.0 {
                pi.push(r);
                pj.push(col);
                pv.push(b[r][col]);
            }
        }
    }
    for i in 0..m {
        pi.push(n + i);
        pj.push(n + i);
        pv.push(1e-9);
    }
    let p = CscMatrix::new_from_triplets(nv, nv, pi, pj, pv);
    let mut q = lin.grad_f.clone();
    q.extend(std::iter::repeat_n(rho, m));
    let rows = 2 * m + 2 * n;
    let (mut ai, mut aj, mut av) = (Vec::new(), Vec::new(), Vec::new());
    let mut rhs = Vec::with_capacity(rows);
    for i in 0..m {
        for j in 0..n {
            if lin.jac[i][j] != 0.0 {
                ai.push(i);
                aj.push(j);
                av.push(lin.jac[i][j]);
            }
        }
        ai.push(i);
        aj.push(n + i);
        av.push(-1.0);
        rhs.push(-c[i]);
    }
    for i in 0..m {
        ai.push(m + i);
        aj.push(n + i);
        av.push(-1.0);
        rhs.push(0.0);
    }
    for j in 0..n {
        ai.push(2 * m + j);
        aj.push(j);
        av.push(1.0);
        rhs.push(trust.min(1.0 - z[j]).max(0.0));
    }
    for j in 0..n {
        ai.push(2 * m + n + j);
        aj.push(j);
        av.push(-1.0);
        rhs.push(trust.min(z[j]).max(0.0));
    }
    let a = CscMatrix::new_from_triplets(rows, nv, ai, aj, av);
    let cones = [NonnegativeConeT(rows)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
        .map_err(|e| e.to_string())?;
    let mut solver =
        DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings).map_err(|e| e.to_string())?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let d: Vec<f64> = solver.solution.x[..n]
                .iter()
                .enumerate()
                // Interior-point solutions sit a hair inside the box: keep them inside it.
                .map(|(j, &v)| v.clamp(-z[j], 1.0 - z[j]))
                .collect();
            let lambda = solver.solution.z[..m].to_vec();
            Ok((d, lambda))
        }
        other => Err(format!("{other:?}")),
    }
}

/// Refine `z0` of `layout` (its evaluation `e0`).
pub(crate) fn refine(
    evaluator: &Evaluator<'_>,
    layout: &Layout,
    z0: &[f64],
    e0: Evaluation,
    s: &SqpSettings,
    counter: &Counter<'_>,
) -> SqpOutcome {
    let dim = z0.len();
    let mut z = z0.to_vec();
    let mut e = e0;
    let mut history = Vec::new();
    let mut trials = Vec::new();
    if e.failure.is_some() {
        return SqpOutcome {
            z,
            sigma: vec![0.0; e.g.len()],
            evaluation: e,
            status: SqpStatus::FailedStart,
            history,
            trials,
        };
    }
    let mut b: Vec<Vec<f64>> = (0..dim)
        .map(|i| (0..dim).map(|j| if i == j { 0.1 } else { 0.0 }).collect())
        .collect();
    let mut trust = s.trust_initial;
    let mut rho = s.penalty;
    let mut lin = linearise(evaluator, layout, &z, &e, s, counter);
    let mut lambda = vec![0.0; e.g.len()];
    let mut status = SqpStatus::MaxIterations;
    let backed = |i: usize, g: f64, sigma: &[f64]| {
        let shift = s.shift.get(i).copied().unwrap_or(0.0);
        g + (s.backoff * sigma[i]).max(shift) + s.margin
    };
    let merit_of = |ev: &Evaluation, sigma: &[f64], rho: f64| {
        weighted(ev, &s.weights)
            + rho
                * ev.g
                    .iter()
                    .enumerate()
                    .map(|(i, &g)| backed(i, g, sigma).max(0.0))
                    .sum::<f64>()
    };
    let mut sigma = stack_up(&lin, &s.tolerance_z);
    for it in 0..s.max_iter {
        let c: Vec<f64> =
            e.g.iter()
                .zip(&sigma)
                .map(|(g, sg)| g + s.backoff * sg + s.margin)
                .collect();
        let (d, lam) = match qp_step(&b, &lin, &c, &z, trust, rho) {
            Ok(v) => v,
            Err(why) => {
                status = SqpStatus::Qp(why);
                break;
            }
        };
        let phi0 = merit_of(&e, &sigma, rho);
        let lin_f: f64 = lin.grad_f.iter().zip(&d).map(|(a, b)| a * b).sum();
        let quad: f64 = (0..dim)
            .map(|i| d[i] * (0..dim).map(|j| b[i][j] * d[j]).sum::<f64>())
            .sum::<f64>()
            * 0.5;
        let lin_c: f64 = c
            .iter()
            .zip(&lin.jac)
            .map(|(ci, row)| (ci + row.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>()).max(0.0))
            .sum();
        let model = weighted(&e, &s.weights) + lin_f + quad + rho * lin_c;
        let pred = phi0 - model;
        let step = d.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let step_record = |ratio: Option<f64>, accepted: bool| SqpStep {
            iteration: it,
            merit: phi0,
            objective: weighted(&e, &s.weights),
            violation: c.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            trust,
            ratio,
            accepted,
        };
        if pred <= 1e-10 * phi0.abs().max(1.0) || step < 1e-9 {
            history.push(step_record(None, false));
            // The linearised constraints need slack: raise the penalty once and retry.
            if lin_c > 1e-9 && rho < 1e4 {
                rho *= 10.0;
                continue;
            }
            status = SqpStatus::Converged;
            break;
        }
        let zt: Vec<f64> = z
            .iter()
            .zip(&d)
            .map(|(a, b)| (a + b).clamp(0.0, 1.0))
            .collect();
        let et = evaluator.evaluate(layout, &layout.to_x(&zt));
        counter.add(1);
        let phi1 = if et.failure.is_some() {
            f64::INFINITY
        } else {
            merit_of(&et, &sigma, rho)
        };
        let ratio = (phi0 - phi1) / pred;
        let accepted = ratio > 0.1;
        history.push(step_record(Some(ratio), accepted));
        trials.push((zt.clone(), et.clone()));
        if ratio > 0.75 && step >= 0.99 * trust {
            trust = (2.0 * trust).min(0.5);
        } else if ratio < 0.25 {
            trust = 0.25 * step;
        }
        if accepted {
            let new_lin = linearise(evaluator, layout, &zt, &et, s, counter);
            // Damped BFGS on the gradient of the Lagrangian with the QP multipliers.
            let grad_l = |l: &Linear| -> Vec<f64> {
                (0..dim)
                    .map(|j| {
                        l.grad_f[j]
                            + lam
                                .iter()
                                .zip(&l.jac)
                                .map(|(li, row)| li * row[j])
                                .sum::<f64>()
                    })
                    .collect()
            };
            let (g_new, g_old) = (grad_l(&new_lin), grad_l(&lin));
            let sv: Vec<f64> = zt.iter().zip(&z).map(|(a, b)| a - b).collect();
            let mut yv: Vec<f64> = g_new.iter().zip(&g_old).map(|(a, b)| a - b).collect();
            let bs: Vec<f64> = (0..dim)
                .map(|i| (0..dim).map(|j| b[i][j] * sv[j]).sum())
                .collect();
            let sbs: f64 = sv.iter().zip(&bs).map(|(a, b)| a * b).sum();
            let sy: f64 = sv.iter().zip(&yv).map(|(a, b)| a * b).sum();
            if sbs > 1e-16 {
                if sy < 0.2 * sbs {
                    let th = 0.8 * sbs / (sbs - sy);
                    for i in 0..dim {
                        yv[i] = th * yv[i] + (1.0 - th) * bs[i];
                    }
                }
                let sy: f64 = sv.iter().zip(&yv).map(|(a, b)| a * b).sum();
                if sy > 1e-16 {
                    for i in 0..dim {
                        for j in 0..dim {
                            b[i][j] += yv[i] * yv[j] / sy - bs[i] * bs[j] / sbs;
                        }
                    }
                }
            }
            z = zt;
            e = et;
            lin = new_lin;
            lambda = lam;
            sigma = stack_up(&lin, &s.tolerance_z);
        }
        if trust < s.trust_min {
            status = SqpStatus::TrustRegion;
            break;
        }
    }
    let _ = lambda;
    SqpOutcome {
        z,
        evaluation: e,
        sigma,
        status,
        history,
        trials,
    }
}
