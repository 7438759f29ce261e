//! The bordered system of the continuation: residuals, exact Jacobian, Newton corrector
//! and tangent, in a workspace allocated once per chain.

use crate::chain::{Chain, ChainEval};
use crate::error::{ModelError, Result};
use crate::linalg::{solve_bordered_lower, solve_in_place};
use crate::unconverged::FailedState;

use super::PathSettings;

/// Absolute floor of the arclength constraint's residual `|t · (y − y0) − σ|` (scaled
/// units: F_app1 / F_ref and rad).
const ARC_TOL: f64 = 1e-13;

/// Arclength residual relative to the largest unknown `|y|∞` (≈ 45 ε: the rounding of
/// `y` itself; it decides only where `|y|∞ > 10`, i.e. tensions above ten force scales).
const ARC_TOL_REL: f64 = 1e-14;

/// Which extra equation closes the bordered system.
#[derive(Clone, Copy)]
pub(super) enum Constraint<'a> {
    /// Pseudo-arclength: `t · (y − y0) = σ`.
    Arc {
        t: &'a [f64],
        y0: &'a [f64],
        sigma: f64,
    },
    /// `θ_j = value`.
    Theta { j: usize, value: f64 },
    /// `F_t(y) = target`.
    Tension { target: f64 },
}

/// Workspace of the continuation for one chain; allocation happens once, here.
///
/// Vectors `y` and tangents are full length `n + 1`: `y[0] = F_app1 / F_ref`,
/// `y[1 + j] = θ_j`; the entries of closed notches stay at θ_max (tangent 0).
pub struct Continuation<'c, 'm> {
    pub(super) chain: &'c Chain<'m>,
    pub(super) settings: PathSettings,
    pub(super) n: usize,
    pub(super) f_scale: f64,
    pub(super) ev: ChainEval,
    theta: Vec<f64>,
    mat: Vec<f64>,
    rhs: Vec<f64>,
    grad: Vec<f64>,
    work: Vec<f64>,
    /// Open notches of the current system (ascending).
    pub(super) open: Vec<usize>,
    /// Closed notches (bit j).
    pub(super) closed: u64,
    /// True when `mat` rows 0..m hold the Jacobian at the last loaded point.
    jacobian_ready: bool,
    /// Scratch vectors of the force queries (ends of the segment, natural iterate).
    pub(super) query: [Vec<f64>; 4],
}

impl<'c, 'm> Continuation<'c, 'm> {
    /// Workspace for `chain`.
    pub fn new(chain: &'c Chain<'m>, settings: PathSettings) -> Self {
        let n = chain.len();
        let dim = n + 1;
        let mut c = Continuation {
            chain,
            settings,
            n,
            f_scale: chain.model.force_scale_n,
            ev: ChainEval::new(n),
            theta: vec![0.0; n],
            mat: vec![0.0; dim * dim],
            rhs: vec![0.0; dim],
            grad: vec![0.0; dim],
            work: vec![0.0; 2 * dim],
            open: Vec::with_capacity(n),
            closed: 0,
            jacobian_ready: false,
            query: [
                vec![0.0; dim],
                vec![0.0; dim],
                vec![0.0; dim],
                vec![0.0; dim],
            ],
        };
        c.set_closed(0);
        c
    }

    /// Make `closed` the active set.
    pub(super) fn set_closed(&mut self, closed: u64) {
        self.closed = closed;
        self.open.clear();
        for j in 0..self.n {
            if closed >> j & 1 == 0 {
                self.open.push(j);
            }
        }
        self.jacobian_ready = false;
    }

    /// Put the closed notches' angles exactly at θ_max (after an interpolation).
    pub(super) fn pin_closed(&self, y: &mut [f64]) {
        for j in 0..self.n {
            if self.closed >> j & 1 == 1 {
                y[1 + j] = self.chain.model.notches[j].theta_max;
            }
        }
    }

    /// Evaluate the chain at the full vector y.
    pub(super) fn load(&mut self, y: &[f64]) {
        self.theta.copy_from_slice(&y[1..=self.n]);
        self.chain
            .eval(y[0] * self.f_scale, &self.theta, &mut self.ev);
        self.jacobian_ready = false;
    }

    /// The moment residual the corrector reaches at the loaded point \[N·mm\]:
    /// `max(tol_moment_nmm, tol_moment_rel · M_scale)` (the moments present, see
    /// [`ChainEval::moment_scale`]).
    pub(super) fn moment_tol(&self) -> f64 {
        self.settings
            .tol_moment_nmm
            .max(self.settings.tol_moment_rel * self.ev.moment_scale())
    }

    /// The tension residual a force query at `target` reaches \[N\].
    pub(super) fn force_tol(&self, target: f64) -> f64 {
        self.settings
            .tol_force_n
            .max(self.settings.tol_force_rel * target.abs())
    }

    /// Largest |R_j| over the open notches at the loaded point \[N·mm\].
    pub(super) fn max_residual(&self) -> f64 {
        self.open
            .iter()
            .map(|&j| self.ev.residual(j).abs())
            .fold(0.0, f64::max)
    }

    /// Solve the bordered system in `mat`/`rhs` (dimension `dim`): the O(m²) triangular
    /// solve when it is well conditioned, the LU with pivoting otherwise.
    fn solve(&mut self, dim: usize) -> bool {
        solve_bordered_lower(
            &self.mat[..dim * dim],
            &mut self.rhs[..dim],
            dim,
            &mut self.work,
        ) || solve_in_place(&mut self.mat[..dim * dim], &mut self.rhs[..dim], dim)
    }

    /// Fill rows 0..m of the bordered matrix with ∂R/∂y (reduced) and `rhs` with −R.
    ///
    /// ```text
    /// ∂R_j/∂y_0 = −m_j F_ref,
    /// ∂R_j/∂θ_i = δ_ij M'_beam,j − F_app1 ∂m_j/∂θ_i [i ≤ j] − ∂M_ext,j/∂θ_i
    /// ```
    ///
    /// The wire's part is lower triangular; an external load fixed in the base frame fills
    /// the rest (the bordered solve then falls back to the LU).
    fn fill_jacobian(&mut self) {
        let m = self.open.len();
        let dim = m + 1;
        let f = self.ev.f_app1;
        let loads = !self.chain.model.spec.loads.is_empty();
        // ∂m_j/∂θ_i = p_i + q_i W_j with p_i = β'_i (c_i E_i − sμ W_{i−1}), q_i = sμ β'_i.
        for (r, &j) in self.open.iter().enumerate() {
            let wj = self.ev.wsum[j];
            let row = &mut self.mat[r * dim..(r + 1) * dim];
            row[0] = -self.ev.lever[j] * self.f_scale;
            for (c, &i) in self.open.iter().enumerate() {
                let wire = if i < j {
                    -f * self.chain.dlever_parts(&self.ev, i, wj)
                } else if i == j {
                    self.ev.dbeam_moment[j] - f * self.chain.dlever_parts(&self.ev, i, wj)
                } else {
                    0.0
                };
                row[1 + c] = if loads {
                    wire - self.ev.dexternal(j, i)
                } else {
                    wire
                };
            }
            self.rhs[r] = -self.ev.residual(j);
        }
        self.jacobian_ready = true;
    }

    /// Newton corrector for R(y) = 0 plus one constraint; `y` is updated in place.
    /// On success the chain is evaluated at the returned `y` and its Jacobian is ready
    /// for [`Continuation::tangent_here`].
    pub(super) fn correct(&mut self, y: &mut [f64], con: Constraint<'_>) -> Result<usize> {
        let n = self.n;
        let max_iter = self.settings.newton_max_iter;
        for it in 0..=max_iter {
            self.load(y);
            let m = self.open.len();
            let dim = m + 1;
            self.fill_jacobian();
            let last = m * dim;
            let mut done = self.max_residual() <= self.moment_tol();
            match con {
                Constraint::Arc { t, y0, sigma } => {
                    self.mat[last] = t[0];
                    let mut g = t[0] * (y[0] - y0[0]);
                    for (c, &i) in self.open.iter().enumerate() {
                        self.mat[last + 1 + c] = t[1 + i];
                    }
                    for i in 0..n {
                        g += t[1 + i] * (y[1 + i] - y0[1 + i]);
                    }
                    g -= sigma;
                    self.rhs[m] = -g;
                    let size = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    done &= g.abs() <= ARC_TOL.max(ARC_TOL_REL * size);
                }
                Constraint::Theta { j, value } => {
                    self.mat[last..last + dim].iter_mut().for_each(|v| *v = 0.0);
                    let c = self.open.iter().position(|&i| i == j).unwrap_or(0);
                    self.mat[last + 1 + c] = 1.0;
                    let g = y[1 + j] - value;
                    self.rhs[m] = -g;
                    done &= g == 0.0;
                }
                Constraint::Tension { target } => {
                    self.tension_gradient();
                    self.mat[last..last + dim].copy_from_slice(&self.grad[..dim]);
                    let g = self.ev.tension() - target;
                    self.rhs[m] = -g;
                    done &= g.abs() <= self.force_tol(target);
                }
            }
            if done && it > 0 {
                return Ok(it);
            }
            if it == max_iter {
                break;
            }
            if !self.solve(dim) {
                return Err(self.fail("singular Jacobian in the corrector", y));
            }
            self.jacobian_ready = false;
            let mut step = self.rhs[0].abs();
            y[0] += self.rhs[0];
            for (c, &i) in self.open.iter().enumerate() {
                y[1 + i] += self.rhs[1 + c];
                step = step.max(self.rhs[1 + c].abs());
            }
            if let Constraint::Theta { j, value } = con {
                y[1 + j] = value;
            }
            if !step.is_finite() || step > 1.0 {
                return Err(self.fail("corrector diverged", y));
            }
        }
        Err(self.fail("corrector did not converge", y))
    }

    /// Gradient of the tension in the reduced coordinates, into `grad` (length m+1).
    fn tension_gradient(&mut self) {
        let e_n = self.ev.capstan[self.n - 1];
        self.grad[0] = e_n * self.f_scale;
        for (c, &i) in self.open.iter().enumerate() {
            self.grad[1 + c] = self.chain.dtension_dtheta(&self.ev, i);
        }
    }

    /// A non-convergence error naming the state.
    pub(super) fn fail(&self, what: &str, y: &[f64]) -> ModelError {
        let state = FailedState::new(
            self.chain.phase,
            y[0] * self.f_scale,
            &y[1..=self.n],
            self.closed,
        );
        ModelError::unconverged_at(
            format!(
                "{what} at F_app1 = {:.6e} N, θ = [{}] deg, closed = {:?} ({} phase)",
                state.f_app1_n,
                state
                    .theta_rad
                    .iter()
                    .map(|t| format!("{:.4}", t.to_degrees()))
                    .collect::<Vec<_>>()
                    .join(", "),
                state.closed_notches(),
                self.chain.phase.as_str()
            ),
            state,
        )
    }

    /// Unit tangent at y (zeros for closed notches), oriented so that `t · prev > 0`.
    pub(super) fn tangent(&mut self, y: &[f64], prev: &[f64], out: &mut [f64]) -> Result<()> {
        self.load(y);
        self.tangent_here(prev, out, y)
    }

    /// Tangent at the loaded point (reusing its Jacobian when it is ready).
    pub(super) fn tangent_here(&mut self, prev: &[f64], out: &mut [f64], y: &[f64]) -> Result<()> {
        if !self.jacobian_ready {
            self.fill_jacobian();
        }
        let m = self.open.len();
        let dim = m + 1;
        self.rhs[..m].iter_mut().for_each(|v| *v = 0.0);
        let last = m * dim;
        self.mat[last] = prev[0];
        for (c, &i) in self.open.iter().enumerate() {
            self.mat[last + 1 + c] = prev[1 + i];
        }
        self.rhs[m] = 1.0;
        self.jacobian_ready = false;
        if !self.solve(dim) {
            return Err(self.fail("singular tangent system", y));
        }
        let norm = self.rhs[..dim].iter().map(|v| v * v).sum::<f64>().sqrt();
        out.iter_mut().for_each(|v| *v = 0.0);
        out[0] = self.rhs[0] / norm;
        for (c, &i) in self.open.iter().enumerate() {
            out[1 + i] = self.rhs[1 + c] / norm;
        }
        Ok(())
    }

    /// dF_t/ds along t at the loaded point.
    pub(super) fn tension_rate(&self, t: &[f64]) -> f64 {
        let e_n = self.ev.capstan[self.n - 1];
        let mut r = e_n * self.f_scale * t[0];
        for &i in &self.open {
            r += self.chain.dtension_dtheta(&self.ev, i) * t[1 + i];
        }
        r
    }

    /// dλ_j/ds of closed notch j along t at the loaded point,
    /// `λ_j = F_app1 m_j − M_beam,j(θ_max)`.
    pub(super) fn contact_rate(&self, j: usize, t: &[f64]) -> f64 {
        let f = self.ev.f_app1;
        let loads = !self.chain.model.spec.loads.is_empty();
        let mut r = self.ev.lever[j] * self.f_scale * t[0];
        for &i in &self.open {
            if i < j {
                r += f * self.chain.dlever(&self.ev, j, i) * t[1 + i];
            }
            if loads {
                r += self.ev.dexternal(j, i) * t[1 + i];
            }
        }
        r
    }

    /// Contact moment λ_j at the loaded point \[N·mm\].
    pub(super) fn contact(&self, j: usize) -> f64 {
        -self.ev.residual(j)
    }
}
