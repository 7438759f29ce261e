//! The bordered system of the continuation: residuals, exact Jacobian, Newton corrector
//! and tangent, in a workspace allocated once per chain.

use crate::chain::{Chain, ChainEval};
use crate::error::{ModelError, Result};
use crate::linalg::{finish_bordered, solve_bordered_lower, solve_in_place};
use crate::unconverged::FailedState;

use super::guess::RecentQueries;
use super::{PathSettings, PathState};
use crate::state::State;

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

/// A converged correction: its Newton iterations and the sizes (largest component) of its
/// first two updates (0 where it took fewer), whose ratio tells how fast it contracted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Corrected {
    pub(super) iterations: usize,
    pub(super) updates: [f64; 2],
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
    pub(super) theta: Vec<f64>,
    /// The dense bordered matrix (row-major): filled for an external load, or for the
    /// LU fallback (see [`Continuation::solve`]).
    pub(super) mat: Vec<f64>,
    /// The bordering row of the system (the constraint's gradient).
    pub(super) border: Vec<f64>,
    pub(super) rhs: Vec<f64>,
    pub(super) grad: Vec<f64>,
    pub(super) work: Vec<f64>,
    /// Open notches of the current system (ascending).
    pub(super) open: Vec<usize>,
    /// Closed notches (bit j).
    pub(super) closed: u64,
    /// Scratch vectors of the force queries (ends of the segment, natural iterate).
    pub(super) query: [Vec<f64>; 4],
    /// The last force queries on each segment of the path queried, for the next one's
    /// guess: kept only in a workspace made for a curve of tensions
    /// ([`Continuation::remember_queries`]).
    pub(super) recent: Option<RecentQueries>,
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
            border: vec![0.0; dim],
            rhs: vec![0.0; dim],
            grad: vec![0.0; dim],
            work: vec![0.0; 2 * dim],
            open: Vec::with_capacity(n),
            closed: 0,
            query: [
                vec![0.0; dim],
                vec![0.0; dim],
                vec![0.0; dim],
                vec![0.0; dim],
            ],
            recent: None,
        };
        c.set_closed(0);
        c
    }

    /// Keep the force queries this workspace answers, so that each next one on the same
    /// segment of the same path starts from a guess corrected by them (when the settings'
    /// `guess_from_recent_queries` allows it): for a curve of many tensions on one path.
    pub fn remember_queries(&mut self) {
        if self.settings.guess_from_recent_queries && self.recent.is_none() {
            self.recent = Some(RecentQueries::new(self.n + 1));
        }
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
    }

    /// The chain at the angles `theta` of the tail beyond full closure, with the tension
    /// at the tip that makes the wire's tension `tension`, `F_app1 = F_t / E_n`; returns
    /// that F_app1. Every quantity of the evaluation but the wire's moment depends on the
    /// angles alone, so an evaluation at these angles is reused and only F_app1 set.
    pub(super) fn load_tail(&mut self, theta: &[f64], tension: f64) -> f64 {
        if !self.evaluated_at(theta) {
            self.theta.copy_from_slice(theta);
            self.chain.eval(self.ev.f_app1, theta, &mut self.ev);
        }
        self.ev.f_app1 = tension / self.ev.capstan[self.n - 1];
        self.ev.f_app1
    }

    /// The workspace holds an evaluation of the chain at exactly the angles `theta`.
    fn evaluated_at(&self, theta: &[f64]) -> bool {
        self.ev.evaluations > 0 && self.theta[..] == *theta
    }

    /// The chain this workspace evaluates.
    pub fn chain(&self) -> &'c Chain<'m> {
        self.chain
    }

    /// The reported state at the located `ps` ([`Chain::state`]): from the workspace's
    /// evaluation when it is at exactly that point (a query's corrector usually ends
    /// there), else evaluating the chain into `ev`.
    pub fn state(&self, ps: &PathState, ev: &mut ChainEval) -> State {
        if self.ev.f_app1 == ps.f_app1_n && self.evaluated_at(&ps.theta) {
            self.chain
                .state_evaluated(ps.f_app1_n, &ps.theta, ps.closed, &self.ev)
        } else {
            self.chain.state(ps.f_app1_n, &ps.theta, ps.closed, ev)
        }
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

    /// Solve the bordered system at the loaded point (the Jacobian of the open notches'
    /// residuals, the bordering row in `border`, the right-hand side in `rhs`, dimension
    /// `dim`) into `rhs`. Without an external load, the O(m) solve of [`Structured`]
    /// when it is well conditioned; else the Jacobian is filled densely (the external
    /// loads' part added) for the O(m²) triangular solve, or the LU with pivoting.
    fn solve(&mut self, dim: usize) -> bool {
        let jac = Structured::new(self.chain, &self.ev, &self.open);
        let loads = !self.chain.model.spec.loads.is_empty();
        if !loads && jac.solve(&self.border[..dim], &mut self.rhs[..dim], &mut self.work) {
            return true;
        }
        let mat = &mut self.mat[..dim * dim];
        jac.fill_dense(mat);
        if loads {
            // ∂R_j/∂θ_i −= ∂M_ext,j/∂θ_i: a load fixed in the base frame fills the rest.
            for (r, &j) in self.open.iter().enumerate() {
                for (c, &i) in self.open.iter().enumerate() {
                    mat[r * dim + 1 + c] -= self.ev.dexternal(j, i);
                }
            }
        }
        mat[(dim - 1) * dim..].copy_from_slice(&self.border[..dim]);
        solve_bordered_lower(mat, &mut self.rhs[..dim], dim, &mut self.work)
            || solve_in_place(mat, &mut self.rhs[..dim], dim)
    }

    /// `rhs` of the open notches: −R at the loaded point.
    fn fill_residuals(&mut self) {
        for (r, &j) in self.open.iter().enumerate() {
            self.rhs[r] = -self.ev.residual(j);
        }
    }

    /// Newton corrector for R(y) = 0 plus one constraint; `y` is updated in place.
    /// On success the chain is evaluated at the returned `y` and its Jacobian is ready
    /// for [`Continuation::tangent_here`].
    pub(super) fn correct(&mut self, y: &mut [f64], con: Constraint<'_>) -> Result<usize> {
        match self.correct_within(y, con, None)? {
            Some(c) => Ok(c.iterations),
            None => Err(self.fail("corrector left its reach", y)),
        }
    }

    /// [`Continuation::correct`] that gives up as soon as an iterate lies farther than
    /// `reach.1` from `reach.0`, with `Ok(None)` (no error is built: a trial step whose
    /// correction goes that far is shortened anyway, and the evaluations to converge
    /// there would be thrown away). Otherwise the iterations, as `correct` returns them,
    /// and the sizes of the first two updates.
    pub(super) fn correct_within(
        &mut self,
        y: &mut [f64],
        con: Constraint<'_>,
        reach: Option<(&[f64], f64)>,
    ) -> Result<Option<Corrected>> {
        let n = self.n;
        let max_iter = self.settings.newton_max_iter;
        let mut updates = [0.0; 2];
        for it in 0..=max_iter {
            self.load(y);
            let m = self.open.len();
            let dim = m + 1;
            self.fill_residuals();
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
                return Ok(Some(Corrected {
                    iterations: it,
                    updates,
                }));
            }
            if it == max_iter {
                break;
            }
            if !self.solve(dim) {
                return Err(self.fail("singular Jacobian in the corrector", y));
            }
            let mut step = self.rhs[0].abs();
            y[0] += self.rhs[0];
            for (c, &i) in self.open.iter().enumerate() {
                y[1 + i] += self.rhs[1 + c];
                step = step.max(self.rhs[1 + c].abs());
            }
            if let Constraint::Theta { j, value } = con {
                y[1 + j] = value;
            }
            if let Some(s) = updates.get_mut(it) {
                *s = step;
            }
            if let Some((center, radius)) = reach {
                let d2: f64 = y.iter().zip(center).map(|(a, b)| (a - b).powi(2)).sum();
                if d2 > radius * radius {
                    return Ok(None);
                }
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

    /// Tangent at the loaded point.
    pub(super) fn tangent_here(&mut self, prev: &[f64], out: &mut [f64], y: &[f64]) -> Result<()> {
        let m = self.open.len();
        let dim = m + 1;
        self.rhs[..m].iter_mut().for_each(|v| *v = 0.0);
        self.border[0] = prev[0];
        for (c, &i) in self.open.iter().enumerate() {
            self.border[1 + c] = prev[1 + i];
        }
        self.rhs[m] = 1.0;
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

/// The Jacobian of the open notches' residuals at an evaluation, read from it where it is
/// needed, row r for the r-th open notch j, column c for the c-th open notch i:
///
/// ```text
/// ∂R_j/∂y_0 = −m_j F_ref,   ∂R_j/∂θ_i = δ_ij M'_beam,j − F_app1 ∂m_j/∂θ_i [i ≤ j]
/// ∂m_j/∂θ_i = β'_i (c_i E_i + sμ (W_j − W_{i−1}))             (Chain::dlever_parts)
/// ```
///
/// The wire's part: lower triangular and of rank two below the diagonal, so that the
/// bordered system is solved in O(m) (an external load's part is not in it).
struct Structured<'a, 'm> {
    chain: &'a Chain<'m>,
    ev: &'a ChainEval,
    open: &'a [usize],
    f_scale: f64,
}

/// The sums below the diagonal of one row of `L` times a vector x, carried down the
/// rows: `a_r = Σ_{c<r} ∂m_{j_r}/∂θ_{i_c} x_c`, `b_r = Σ_{c<r} β'_{i_c} x_c`. From row r
/// to r + 1 only differences of W enter,
/// `a_{r+1} = a_r + sμ (W_{j_{r+1}} − W_{j_r}) b_r + ∂m_{j_{r+1}}/∂θ_{i_r} x_r`,
/// so nothing cancels against a large W (a long or much bent chain).
#[derive(Clone, Copy, Default)]
struct RowSums {
    a: f64,
    b: f64,
}

impl<'a, 'm> Structured<'a, 'm> {
    /// The Jacobian of `chain` at its evaluation `ev`, rows and columns the notches `open`.
    fn new(chain: &'a Chain<'m>, ev: &'a ChainEval, open: &'a [usize]) -> Self {
        Structured {
            chain,
            ev,
            open,
            f_scale: chain.model.force_scale_n,
        }
    }

    /// `∂R_j/∂y_0` of row r.
    #[inline]
    fn col0(&self, r: usize) -> f64 {
        -self.ev.lever[self.open[r]] * self.f_scale
    }

    /// `∂m_j/∂θ_i` of row r, column c ≤ r.
    #[inline]
    fn lever_rate(&self, r: usize, c: usize) -> f64 {
        self.chain
            .dlever_parts(self.ev, self.open[c], self.ev.wsum[self.open[r]])
    }

    /// `∂R_j/∂θ_j` of row r.
    #[inline]
    fn diag(&self, r: usize) -> f64 {
        self.ev.dbeam_moment[self.open[r]] - self.ev.f_app1 * self.lever_rate(r, r)
    }

    /// Advance the sums of row r (which has just solved `x_r`) to row r + 1.
    #[inline]
    fn advance(&self, s: RowSums, r: usize, x_r: f64) -> RowSums {
        let wsum = &self.ev.wsum;
        let dw = wsum[self.open[r + 1]] - wsum[self.open[r]];
        RowSums {
            a: s.a + self.chain.sign_mu() * dw * s.b + self.lever_rate(r + 1, r) * x_r,
            b: s.b + self.ev.dbeta[self.open[r]] * x_r,
        }
    }

    /// The bordered system `[col0 | L; border] x = b` in O(m), as
    /// [`solve_bordered_lower`] solves it on the dense matrix: `u = L⁻¹ b`,
    /// `v = L⁻¹ col0`, then [`finish_bordered`], with the sums below the diagonal carried
    /// down the rows ([`RowSums`]).
    ///
    /// Returns `false`, leaving `b` untouched, where a diagonal entry is below 1e-6 of a
    /// bound on its row's largest entry, or the bordering pivot below 1e-6 of its terms
    /// (near a fold of one section): the caller then solves the dense system.
    /// `work` needs `2 m` entries.
    fn solve(&self, border: &[f64], b: &mut [f64], work: &mut [f64]) -> bool {
        let (ev, m) = (self.ev, self.open.len());
        let f_app1 = ev.f_app1;
        let (u, v) = work[..2 * m].split_at_mut(m);
        let (mut su, mut sv) = (RowSums::default(), RowSums::default());
        // Bounds of |β'_i c_i E_i|, |β'_i| and W_{i−1} over the rows above.
        let (mut ce_max, mut db_max) = (0.0f64, 0.0f64);
        let (mut wb_min, mut wb_max) = (f64::INFINITY, f64::NEG_INFINITY);
        let (f_abs, smu_abs) = (f_app1.abs(), self.chain.sign_mu().abs());
        for r in 0..m {
            let j = self.open[r];
            let (d, col0) = (self.diag(r), self.col0(r));
            let below = if r == 0 {
                0.0
            } else {
                let w = ev.wsum[j];
                let dw = (w - wb_min).abs().max((w - wb_max).abs());
                f_abs * (ce_max + smu_abs * db_max * dw)
            };
            let scale = col0.abs().max(d.abs()).max(below);
            if !(d.abs() > 1e-6 * scale) {
                return false;
            }
            let inv = 1.0 / d;
            let ur = (b[r] + f_app1 * su.a) * inv;
            let vr = (col0 + f_app1 * sv.a) * inv;
            u[r] = ur;
            v[r] = vr;
            if r + 1 < m {
                su = self.advance(su, r, ur);
                sv = self.advance(sv, r, vr);
            }
            let w_before = if j == 0 { 0.0 } else { ev.wsum[j - 1] };
            ce_max = ce_max.max((ev.dbeta[j] * (self.chain.tooth_lever(j) * ev.capstan[j])).abs());
            db_max = db_max.max(ev.dbeta[j].abs());
            wb_min = wb_min.min(w_before);
            wb_max = wb_max.max(w_before);
        }
        finish_bordered(border, u, v, b)
    }

    /// The wire's Jacobian as the first m rows of the dense bordered matrix `mat`
    /// (dimension m + 1; the last row is left to the bordering row).
    fn fill_dense(&self, mat: &mut [f64]) {
        let m = self.open.len();
        let dim = m + 1;
        for r in 0..m {
            let row = &mut mat[r * dim..(r + 1) * dim];
            row[0] = self.col0(r);
            for c in 0..r {
                row[1 + c] = -self.ev.f_app1 * self.lever_rate(r, c);
            }
            row[1 + r] = self.diag(r);
            row[2 + r..].iter_mut().for_each(|x| *x = 0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::Phase;
    use crate::samples;

    /// Seeded uniform numbers in [0, 1).
    fn uniform(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The samples' chains and a much bent one (a notch closes past 180°, so W grows
    /// large), loading and unloading friction, at seeded angles up to their closure,
    /// seeded tensions and seeded sets of open notches.
    fn cases(mut each: impl FnMut(&Chain<'_>, &mut ChainEval, &[usize], &mut u64)) {
        let mut seed = 0x2545F4914F6CDD1Du64;
        let bent = crate::Instrument::from_toml_str(
            include_str!("../../tests/regressions/tracer-stops-early.toml"),
            "tracer-stops-early.toml",
            std::path::Path::new("."),
            "bent",
        )
        .expect("the regression config");
        let models = samples::SAMPLES
            .iter()
            .map(|(name, _, _)| samples::instrument(name).expect("sample").model().clone())
            .chain([bent.model().clone()]);
        for model in models {
            let n = model.len();
            for phase in [Phase::Load, Phase::Unload] {
                let chain = Chain::loading(&model, phase);
                for _ in 0..40 {
                    let theta: Vec<f64> = model
                        .notches
                        .iter()
                        .map(|nm| nm.theta_max * uniform(&mut seed))
                        .collect();
                    let mut ev = ChainEval::new(n);
                    chain.eval(model.force_scale_n * uniform(&mut seed), &theta, &mut ev);
                    let open: Vec<usize> = (0..n).filter(|_| uniform(&mut seed) < 0.8).collect();
                    if !open.is_empty() {
                        each(&chain, &mut ev, &open, &mut seed);
                    }
                }
            }
        }
    }

    #[test]
    fn the_structured_solve_agrees_with_the_dense_lu() {
        let mut solved = 0;
        cases(|chain, ev, open, seed| {
            let jac = Structured::new(chain, ev, open);
            let dim = open.len() + 1;
            let border: Vec<f64> = (0..dim).map(|_| uniform(seed) - 0.5).collect();
            let b: Vec<f64> = (0..dim).map(|_| uniform(seed) - 0.5).collect();
            let mut x = b.clone();
            let mut work = vec![0.0; 2 * dim];
            if !jac.solve(&border, &mut x, &mut work) {
                assert_eq!(x, b, "a refusal leaves the right-hand side as it was");
                return;
            }
            solved += 1;
            let mut mat = vec![0.0; dim * dim];
            jac.fill_dense(&mut mat);
            mat[(dim - 1) * dim..].copy_from_slice(&border);
            // The dense rows are the chain's derivatives.
            for (r, &j) in open.iter().enumerate() {
                for (c, &i) in open.iter().enumerate().take(r) {
                    let want = -ev.f_app1 * chain.dlever(ev, j, i);
                    let got = mat[r * dim + 1 + c];
                    assert!((got - want).abs() <= 1e-14 * want.abs().max(1e-300));
                }
            }
            // Backward stable: the residual of the dense system is at rounding level.
            let norm_a = mat.iter().fold(0.0f64, |a, v| a.max(v.abs())) * dim as f64;
            let norm_x = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for r in 0..dim {
                let ax: f64 = (0..dim).map(|c| mat[r * dim + c] * x[c]).sum();
                assert!(
                    (ax - b[r]).abs() <= 1e-13 * norm_a * norm_x,
                    "row {r} residual {:e}",
                    ax - b[r]
                );
            }
            // And it agrees with the LU with pivoting.
            let mut y = b.clone();
            assert!(solve_in_place(&mut mat, &mut y, dim));
            for k in 0..dim {
                assert!(
                    (x[k] - y[k]).abs() <= 1e-9 * norm_x,
                    "x[{k}] = {} vs {}",
                    x[k],
                    y[k]
                );
            }
        });
        assert!(solved > 380, "only {solved} systems solved");
    }

    #[test]
    fn a_vanishing_diagonal_leaves_the_system_to_the_dense_solve() {
        let mut refused = 0;
        cases(|chain, ev, open, _| {
            // ∂R_j/∂θ_j = M'_beam,j − F_app1 ∂m_j/∂θ_j vanishes at one F_app1.
            let j = open[0];
            let rate = chain.dlever_parts(ev, j, ev.wsum[j]);
            if !(rate > 0.0) {
                return;
            }
            ev.f_app1 = ev.dbeam_moment[j] / rate;
            let jac = Structured::new(chain, ev, open);
            let dim = open.len() + 1;
            let b = vec![1.0; dim];
            let mut x = b.clone();
            assert!(!jac.solve(&vec![1.0; dim], &mut x, &mut vec![0.0; 2 * dim]));
            assert_eq!(x, b, "the right-hand side is left as it was");
            refused += 1;
        });
        assert!(refused > 250, "only {refused} cases");
    }

    /// A correction that leaves its reach stops at the first iterate out, after one
    /// evaluation, with no error built; a reach it never leaves changes nothing.
    #[test]
    fn a_correction_stops_where_it_leaves_its_reach() {
        let model = samples::instrument("sample-1")
            .expect("sample")
            .model()
            .clone();
        let chain = Chain::loading(&model, Phase::Load);
        let n = chain.len();
        // From rest to the state at 0.3 N: the angles move by degrees.
        let start = vec![0.0; n + 1];
        let run = |reach: Option<f64>| {
            let mut c = Continuation::new(&chain, PathSettings::default());
            c.set_closed(0);
            let mut y = start.clone();
            let out = c
                .correct_within(
                    &mut y,
                    Constraint::Tension { target: 0.3 },
                    reach.map(|r| (&start[..], r)),
                )
                .expect("no failure");
            (out, y, c.ev.evaluations)
        };
        let (full, y_full, evals_full) = run(None);
        assert!(full.is_some_and(|c| c.iterations >= 2) && evals_full >= 3);
        let moved = y_full.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(moved > 0.05, "moves {moved}");
        let (out, _, evals) = run(Some(1e-3));
        assert_eq!((out, evals), (None, 1));
        // A reach that holds the whole correction: the same iterations and point.
        assert_eq!(run(Some(10.0 * moved)), (full, y_full, evals_full));
    }
}
