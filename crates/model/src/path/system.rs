//! The bordered system of the continuation: residuals, exact Jacobian, Newton corrector
//! and tangent, in a workspace allocated once per chain.

use crate::chain::{Chain, ChainEval};
use crate::error::{ModelError, Result};
use crate::linalg::{finish_bordered, solve_bordered_lower, solve_in_place};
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
    /// The Jacobian of the open notches' residuals by its structure (no external load),
    /// see [`Continuation::fill_jacobian`].
    jac: Structured,
    /// The dense bordered matrix (row-major): filled for an external load, or for the
    /// LU fallback.
    mat: Vec<f64>,
    /// The bordering row of the system (the constraint's gradient).
    border: Vec<f64>,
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
            jac: Structured::new(n),
            mat: vec![0.0; dim * dim],
            border: vec![0.0; dim],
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

    /// The chain at the angles `theta` and the tension at the tip `f_app1` of
    /// `f_app1_of(E_n)` (a state on the tail beyond full closure): every quantity of the
    /// evaluation but the wire's moment depends on the angles alone, so an evaluation at
    /// these angles is reused and only the tension set.
    pub(super) fn load_at_angles(&mut self, theta: &[f64], f_app1_of: impl Fn(f64) -> f64) {
        if !(self.ev.evaluations > 0 && self.theta[..] == *theta) {
            self.theta.copy_from_slice(theta);
            self.chain.eval(self.ev.f_app1, theta, &mut self.ev);
        }
        self.ev.f_app1 = f_app1_of(self.ev.capstan[self.n - 1]);
        self.jacobian_ready = false;
    }

    /// The chain's evaluation, when this workspace last evaluated it at exactly
    /// `(f_app1, theta)` (a query's converged point): a state can be built from it
    /// without evaluating the chain again.
    pub fn evaluated_at(&self, f_app1: f64, theta: &[f64]) -> Option<&ChainEval> {
        (self.ev.evaluations > 0 && self.ev.f_app1 == f_app1 && self.theta[..] == *theta)
            .then_some(&self.ev)
    }

    /// The chain this workspace evaluates.
    pub fn chain(&self) -> &'c Chain<'m> {
        self.chain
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

    /// Solve the bordered system (the Jacobian's rows, the bordering row in `border`, the
    /// right-hand side in `rhs`, dimension `dim`) into `rhs`: without an external load
    /// the O(m) solve of the structured Jacobian when it is well conditioned, else the
    /// dense O(m²) triangular solve, else the LU with pivoting.
    fn solve(&mut self, dim: usize) -> bool {
        let dense = self.dense_loads();
        if !dense
            && self.jac.solve(
                self.ev.f_app1,
                &self.border[..dim],
                &mut self.rhs[..dim],
                &mut self.work,
            )
        {
            return true;
        }
        if !dense {
            self.jac
                .fill_dense(self.ev.f_app1, &mut self.mat[..dim * dim]);
        }
        let last = (dim - 1) * dim;
        self.mat[last..last + dim].copy_from_slice(&self.border[..dim]);
        solve_bordered_lower(
            &self.mat[..dim * dim],
            &mut self.rhs[..dim],
            dim,
            &mut self.work,
        ) || solve_in_place(&mut self.mat[..dim * dim], &mut self.rhs[..dim], dim)
    }

    /// True when the model has external loads: their moments depend on the angles in
    /// no structure the O(m) solve knows, so the Jacobian is filled densely.
    #[inline]
    fn dense_loads(&self) -> bool {
        !self.chain.model.spec.loads.is_empty()
    }

    /// Fill the Jacobian ∂R/∂y of the open notches at the loaded point (reduced) and
    /// `rhs` with −R.
    ///
    /// ```text
    /// ∂R_j/∂y_0 = −m_j F_ref,
    /// ∂R_j/∂θ_i = δ_ij M'_beam,j − F_app1 ∂m_j/∂θ_i [i ≤ j] − ∂M_ext,j/∂θ_i
    /// ```
    ///
    /// The wire's part is lower triangular and of rank two below the diagonal,
    /// `∂m_j/∂θ_i = β'_i (c_i E_i + sμ (W_j − W_{i−1}))`, and is kept by its factors
    /// (O(m), see [`Structured`]). An external load fixed in the base frame fills the
    /// rest: then the matrix is filled densely.
    fn fill_jacobian(&mut self) {
        let m = self.open.len();
        let dim = m + 1;
        let f = self.ev.f_app1;
        let ev = &self.ev;
        if self.dense_loads() {
            for (r, &j) in self.open.iter().enumerate() {
                let wj = ev.wsum[j];
                let row = &mut self.mat[r * dim..(r + 1) * dim];
                row[0] = -ev.lever[j] * self.f_scale;
                for (c, &i) in self.open.iter().enumerate() {
                    let wire = if i < j {
                        -f * self.chain.dlever_parts(ev, i, wj)
                    } else if i == j {
                        ev.dbeam_moment[j] - f * self.chain.dlever_parts(ev, i, wj)
                    } else {
                        0.0
                    };
                    row[1 + c] = wire - ev.dexternal(j, i);
                }
            }
        } else {
            let jac = &mut self.jac;
            jac.sign_mu = self.chain.sign_mu();
            for (r, &j) in self.open.iter().enumerate() {
                jac.col0[r] = -ev.lever[j] * self.f_scale;
                jac.diag[r] = ev.dbeam_moment[j] - f * self.chain.dlever_parts(ev, j, ev.wsum[j]);
                jac.dbeta[r] = ev.dbeta[j];
                jac.ce[r] = self.chain.tooth_lever(j) * ev.capstan[j];
                jac.w[r] = ev.wsum[j];
                jac.w_before[r] = if j == 0 { 0.0 } else { ev.wsum[j - 1] };
            }
            jac.m = m;
        }
        for (r, &j) in self.open.iter().enumerate() {
            self.rhs[r] = -ev.residual(j);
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
            let mut done = self.max_residual() <= self.moment_tol();
            match con {
                Constraint::Arc { t, y0, sigma } => {
                    self.border[0] = t[0];
                    let mut g = t[0] * (y[0] - y0[0]);
                    for (c, &i) in self.open.iter().enumerate() {
                        self.border[1 + c] = t[1 + i];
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
                    self.border[..dim].iter_mut().for_each(|v| *v = 0.0);
                    let c = self.open.iter().position(|&i| i == j).unwrap_or(0);
                    self.border[1 + c] = 1.0;
                    let g = y[1 + j] - value;
                    self.rhs[m] = -g;
                    done &= g == 0.0;
                }
                Constraint::Tension { target } => {
                    self.tension_gradient();
                    self.border[..dim].copy_from_slice(&self.grad[..dim]);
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
        self.border[0] = prev[0];
        for (c, &i) in self.open.iter().enumerate() {
            self.border[1 + c] = prev[1 + i];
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

/// The Jacobian of the open notches' residuals in the wire's structure (no external
/// load), row r for the r-th open notch j, column c for the c-th open notch i < j:
///
/// ```text
/// ∂R_j/∂y_0 = col0_r,   ∂R_j/∂θ_j = diag_r,
/// ∂R_j/∂θ_i = −F_app1 β'_i (c_i E_i + sμ (W_j − W_{i−1}))
/// ```
///
/// Lower triangular and of rank two below the diagonal, so that the bordered system is
/// solved in O(m).
struct Structured {
    /// Open rows.
    m: usize,
    /// `sμ`.
    sign_mu: f64,
    /// `∂R_j/∂y_0 = −m_j F_ref`.
    col0: Vec<f64>,
    /// `∂R_j/∂θ_j`.
    diag: Vec<f64>,
    /// `β'_j`.
    dbeta: Vec<f64>,
    /// `c_j E_j`.
    ce: Vec<f64>,
    /// `W_j`.
    w: Vec<f64>,
    /// `W_{j−1}` (0 for the tip notch).
    w_before: Vec<f64>,
}

/// The sums below the diagonal of one row of `L` times a vector x, carried down the
/// rows: `a_r = Σ_{c<r} β'_c (c_c E_c + sμ (W_r − W_{c−1})) x_c`, `b_r = Σ_{c<r} β'_c x_c`.
/// From row r to r + 1 only differences of W enter,
/// `a_{r+1} = a_r + sμ (W_{r+1} − W_r) b_r + β'_r (c_r E_r + sμ (W_{r+1} − W_{r−1})) x_r`,
/// so nothing cancels against a large W (a long or much bent chain).
#[derive(Clone, Copy, Default)]
struct RowSums {
    a: f64,
    b: f64,
}

impl Structured {
    fn new(n: usize) -> Structured {
        Structured {
            m: 0,
            sign_mu: 0.0,
            col0: vec![0.0; n],
            diag: vec![0.0; n],
            dbeta: vec![0.0; n],
            ce: vec![0.0; n],
            w: vec![0.0; n],
            w_before: vec![0.0; n],
        }
    }

    /// `∂m_j/∂θ_i / 1` of row r, column c < r (without the factor −F_app1).
    #[inline]
    fn lever_rate(&self, r: usize, c: usize) -> f64 {
        self.dbeta[c] * (self.ce[c] + self.sign_mu * (self.w[r] - self.w_before[c]))
    }

    /// Advance the sums of row r (which has just solved `x_r`) to row r + 1.
    #[inline]
    fn advance(&self, s: RowSums, r: usize, x_r: f64) -> RowSums {
        let dw = self.w[r + 1] - self.w[r];
        RowSums {
            a: s.a + self.sign_mu * dw * s.b + self.lever_rate(r + 1, r) * x_r,
            b: s.b + self.dbeta[r] * x_r,
        }
    }

    /// The bordered system `[col0 | L; border] x = b` in O(m), as
    /// [`solve_bordered_lower`] solves it on the dense matrix: `u = L⁻¹ b`,
    /// `v = L⁻¹ col0`, `x_0 = (b_m − l·u) / (l_0 − l·v)`, `x_θ = u − v x_0`, with the sums
    /// below the diagonal carried down the rows ([`RowSums`]).
    ///
    /// Returns `false`, leaving `b` untouched, where a diagonal entry is below 1e-6 of a
    /// bound on its row's largest entry, or the bordering pivot below 1e-6 of its terms
    /// (near a fold of one section): the caller then solves the dense system.
    /// `work` needs `2 m` entries.
    fn solve(&self, f_app1: f64, border: &[f64], b: &mut [f64], work: &mut [f64]) -> bool {
        let m = self.m;
        let (u, v) = work[..2 * m].split_at_mut(m);
        let (mut su, mut sv) = (RowSums::default(), RowSums::default());
        // Bounds of |β'_c c_c E_c|, |β'_c| and W_{c−1} over the rows above.
        let (mut ce_max, mut db_max) = (0.0f64, 0.0f64);
        let (mut wb_min, mut wb_max) = (f64::INFINITY, f64::NEG_INFINITY);
        let (f_abs, smu_abs) = (f_app1.abs(), self.sign_mu.abs());
        for r in 0..m {
            let d = self.diag[r];
            let below = if r == 0 {
                0.0
            } else {
                let w = self.w[r];
                let dw = (w - wb_min).abs().max((w - wb_max).abs());
                f_abs * (ce_max + smu_abs * db_max * dw)
            };
            let scale = self.col0[r].abs().max(d.abs()).max(below);
            if !(d.abs() > 1e-6 * scale) {
                return false;
            }
            let inv = 1.0 / d;
            let ur = (b[r] + f_app1 * su.a) * inv;
            let vr = (self.col0[r] + f_app1 * sv.a) * inv;
            u[r] = ur;
            v[r] = vr;
            if r + 1 < m {
                su = self.advance(su, r, ur);
                sv = self.advance(sv, r, vr);
            }
            ce_max = ce_max.max((self.dbeta[r] * self.ce[r]).abs());
            db_max = db_max.max(self.dbeta[r].abs());
            wb_min = wb_min.min(self.w_before[r]);
            wb_max = wb_max.max(self.w_before[r]);
        }
        finish_bordered(border, u, v, b)
    }

    /// The same Jacobian as the first m rows of the dense bordered matrix `mat`
    /// (dimension m + 1; the last row is left to the bordering row).
    fn fill_dense(&self, f_app1: f64, mat: &mut [f64]) {
        let dim = self.m + 1;
        for r in 0..self.m {
            let row = &mut mat[r * dim..(r + 1) * dim];
            row[0] = self.col0[r];
            for c in 0..r {
                row[1 + c] = -f_app1 * self.lever_rate(r, c);
            }
            row[1 + r] = self.diag[r];
            row[2 + r..].iter_mut().for_each(|x| *x = 0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A seeded structured Jacobian of m rows: W increasing from a large offset (a long,
    /// much bent chain), β' and c E of order one, rows diagonally dominant (a stable
    /// branch; with F_app1 = 1.7).
    fn random_structure(m: usize, offset: f64, seed: &mut u64) -> Structured {
        let mut rnd = || {
            *seed ^= *seed << 13;
            *seed ^= *seed >> 7;
            *seed ^= *seed << 17;
            (*seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut s = Structured::new(m);
        s.m = m;
        s.sign_mu = 0.3;
        let mut w = offset;
        for r in 0..m {
            s.w_before[r] = w;
            w += 0.5 * rnd();
            s.w[r] = w;
            s.dbeta[r] = 0.2 + rnd();
            s.ce[r] = 0.1 + rnd();
            s.col0[r] = -1.0 - rnd();
        }
        for r in 0..m {
            let off: f64 = (0..r).map(|c| s.lever_rate(r, c).abs()).sum();
            s.diag[r] = 1.0 + rnd() + 1.7 * off;
        }
        s
    }

    #[test]
    fn the_structured_solve_agrees_with_the_dense_lu() {
        let mut seed = 0x2545F4914F6CDD1Du64;
        for &(m, offset) in &[
            (1usize, 0.0),
            (3, 0.0),
            (6, 0.0),
            (6, 1e4),
            (10, 50.0),
            (40, 0.0),
        ] {
            let s = random_structure(m, offset, &mut seed);
            let dim = m + 1;
            let f_app1 = 1.7;
            let border: Vec<f64> = (0..dim).map(|k| 0.3 + 0.1 * k as f64).collect();
            let b: Vec<f64> = (0..dim).map(|k| (k as f64 * 0.7).sin()).collect();
            let mut x = b.clone();
            let mut work = vec![0.0; 2 * dim];
            assert!(s.solve(f_app1, &border, &mut x, &mut work), "m = {m}");
            let mut mat = vec![0.0; dim * dim];
            s.fill_dense(f_app1, &mut mat);
            mat[m * dim..].copy_from_slice(&border);
            // The dense matrix's entries are those of the chain's formula.
            for r in 1..m {
                let want = -f_app1 * s.dbeta[0] * (s.ce[0] + 0.3 * (s.w[r] - s.w_before[0]));
                assert!((mat[r * dim + 1] - want).abs() <= 1e-15 * want.abs());
            }
            // Backward stable: the residual of the dense system is at rounding level.
            let norm_a = mat.iter().fold(0.0f64, |a, v| a.max(v.abs())) * dim as f64;
            let norm_x = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for r in 0..dim {
                let ax: f64 = (0..dim).map(|c| mat[r * dim + c] * x[c]).sum();
                assert!(
                    (ax - b[r]).abs() <= 1e-14 * norm_a * norm_x,
                    "m = {m}, offset {offset}: row {r} residual {:e}",
                    ax - b[r]
                );
            }
            // And it agrees with the LU with pivoting.
            let mut y = b.clone();
            assert!(solve_in_place(&mut mat, &mut y, dim));
            for k in 0..dim {
                assert!(
                    (x[k] - y[k]).abs() <= 1e-10 * norm_x,
                    "m = {m}, offset {offset}: x[{k}] = {} vs {}",
                    x[k],
                    y[k]
                );
            }
        }
    }

    #[test]
    fn a_vanishing_diagonal_leaves_the_system_to_the_dense_solve() {
        let mut seed = 7u64;
        let mut s = random_structure(4, 0.0, &mut seed);
        s.diag[2] = 1e-9;
        let b = vec![1.0; 5];
        let mut x = b.clone();
        let border = vec![1.0; 5];
        assert!(!s.solve(1.0, &border, &mut x, &mut [0.0; 10]));
        assert_eq!(x, b, "the right-hand side is left as it was");
    }
}
