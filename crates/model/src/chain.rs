//! The chain of sections: moments transmitted along the backbone with capstan friction
//! (Eqs. 25–27, 35–43), its residuals and their exact derivatives, and the full state
//! (Eqs. 29–34) at a solution.

use crate::friction::{Phase, wrap_angle};
use crate::kinematics::{Pose, next_frame, tooth_point};
use crate::model::Model;
use crate::state::{NotchState, Residuals, State};

/// Which material law the beams follow on this curve.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    /// The loading law (Eq. 7).
    Loading,
    /// The unloading law from each notch's strain before unloading ε_bu,j (spec §3).
    Unloading(Vec<f64>),
}

/// The chain for one phase and material law.
#[derive(Debug, Clone)]
pub struct Chain<'m> {
    /// The model.
    pub model: &'m Model,
    /// Phase (sign of friction).
    pub phase: Phase,
    /// Material law of the beams.
    pub law: Law,
    sign_mu: f64,
    /// `c_j = h_j/2 + s μ l'_j`: moment per unit normal force of tooth j.
    lever_sum: Vec<f64>,
    /// `(β, β', M_beam, M'_beam)` of every notch at θ_max (closed notches sit there).
    at_closure: Vec<[f64; 4]>,
    /// Unloading law only: for a notch that unloads from closure (ε_bu = ε_close), the
    /// unloading moment function continued straight beyond ε_bu, `(ε_bu, g, g')`: there the
    /// loading law would put a kink exactly at θ_max, where the notch closes anyway.
    beyond_closure: Vec<Option<[f64; 3]>>,
}

/// Everything evaluated along the chain at one configuration; reused without allocation.
#[derive(Debug, Clone)]
pub struct ChainEval {
    /// β_j and dβ_j/dθ_j.
    pub beta: Vec<f64>,
    /// dβ_j/dθ_j.
    pub dbeta: Vec<f64>,
    /// Moment carried by beam j, M_beam,j(θ_j) \[N·mm\].
    pub beam_moment: Vec<f64>,
    /// dM_beam,j/dθ_j \[N·mm/rad\].
    pub dbeam_moment: Vec<f64>,
    /// Capstan factor up to tooth j, `E_j = e^{s μ Σ_{i≤j} β_i}`.
    pub capstan: Vec<f64>,
    /// `W_j = Σ_{k≤j} c_k β_k E_k`.
    pub wsum: Vec<f64>,
    /// `m_j = M_j / F_app1 = l'_1 + W_j` \[mm\].
    pub lever: Vec<f64>,
    /// F_app1 of the evaluation \[N\].
    pub f_app1: f64,
    /// Moment of the external tip load at beam j \[N·mm\] (0 without one).
    pub external: Vec<f64>,
    /// `∂(external_j)/∂θ_i`, row-major n × n, nonzero for i < j only.
    pub dexternal: Vec<f64>,
    /// Chain evaluations done with this workspace.
    pub evaluations: usize,
}

impl ChainEval {
    /// Workspace for n notches.
    pub fn new(n: usize) -> ChainEval {
        ChainEval {
            beta: vec![0.0; n],
            dbeta: vec![0.0; n],
            beam_moment: vec![0.0; n],
            dbeam_moment: vec![0.0; n],
            capstan: vec![0.0; n],
            wsum: vec![0.0; n],
            lever: vec![0.0; n],
            f_app1: 0.0,
            external: vec![0.0; n],
            dexternal: vec![0.0; n * n],
            evaluations: 0,
        }
    }

    /// Moment at the top of beam j: the wire's `F_app1 m_j` (Eqs. 25, 27) plus that of an
    /// external tip load \[N·mm\].
    #[inline]
    pub fn moment(&self, j: usize) -> f64 {
        self.f_app1 * self.lever[j] + self.external[j]
    }

    /// `∂M_j/∂θ_i` of the external load (i < j; 0 otherwise).
    #[inline]
    pub fn dexternal(&self, j: usize, i: usize) -> f64 {
        self.dexternal[j * self.external.len() + i]
    }

    /// Residual of beam j, `M_beam,j − M_j` \[N·mm\] (for a closed notch: `−λ_j`).
    #[inline]
    pub fn residual(&self, j: usize) -> f64 {
        self.beam_moment[j] - self.moment(j)
    }

    /// Wire tension at the actuator, Eq. (43): `F_t = F_app1 E_n` \[N\].
    #[inline]
    pub fn tension(&self) -> f64 {
        self.f_app1 * self.capstan[self.capstan.len() - 1]
    }
}

impl<'m> Chain<'m> {
    /// The chain of `model` for `phase` with material law `law`.
    pub fn new(model: &'m Model, phase: Phase, law: Law) -> Chain<'m> {
        let sign_mu = phase.sign() * model.spec.wire.mu;
        let lever_sum = model
            .notches
            .iter()
            .map(|n| 0.5 * n.spec.tooth_height_mm + sign_mu * n.lever_mm)
            .collect();
        let mut chain = Chain {
            model,
            phase,
            law,
            sign_mu,
            lever_sum,
            at_closure: Vec::new(),
            beyond_closure: Vec::new(),
        };
        chain.beyond_closure = (0..model.notches.len())
            .map(|j| match &chain.law {
                Law::Unloading(eps_bu) => {
                    let nm = &model.notches[j];
                    let eps_close = nm.law.strain(nm.theta_max);
                    (eps_bu[j] >= eps_close * (1.0 - 1e-12)).then(|| {
                        let (g, dg) = model
                            .spec
                            .material
                            .unloading_moment_function(eps_bu[j], eps_bu[j]);
                        [eps_bu[j], g, dg]
                    })
                }
                Law::Loading => None,
            })
            .collect();
        chain.at_closure = (0..model.notches.len())
            .map(|j| {
                let tm = model.notches[j].theta_max;
                let (b, db) = chain.wrap(j, tm);
                let (mb, dmb) = chain.beam_moment(j, tm);
                [b, db, mb, dmb]
            })
            .collect();
        chain
    }

    /// Number of notches.
    #[inline]
    pub fn len(&self) -> usize {
        self.model.notches.len()
    }

    /// Never true: a model has at least one notch.
    pub fn is_empty(&self) -> bool {
        self.model.notches.is_empty()
    }

    /// `s μ`.
    #[inline]
    pub fn sign_mu(&self) -> f64 {
        self.sign_mu
    }

    /// Material moment function of beam j at strain ε: `(g, g')`.
    #[inline]
    pub fn moment_function(&self, j: usize, eps: f64) -> (f64, f64) {
        let m = &self.model.spec.material;
        match &self.law {
            Law::Loading => m.moment_function(eps),
            Law::Unloading(eps_bu) => match self.beyond_closure.get(j).copied().flatten() {
                Some([e, g, dg]) if eps > e => (g + dg * (eps - e), dg),
                _ => m.unloading_moment_function(eps, eps_bu[j]),
            },
        }
    }

    /// `(M_beam,j(θ), dM_beam,j/dθ)` (Eq. 24 with the effects' terms).
    #[inline]
    pub fn beam_moment(&self, j: usize, theta: f64) -> (f64, f64) {
        let law = &self.model.notches[j].law;
        law.moment(theta, self.moment_function(j, law.strain(theta)))
    }

    /// Wrap angle of tooth j and its derivative (Eqs. 39–42).
    #[inline]
    pub fn wrap(&self, j: usize, theta: f64) -> (f64, f64) {
        wrap_angle(
            &self.model.notches[j].wrap,
            theta,
            self.model.spec.options.beta,
        )
    }

    /// Moment per unit normal force of tooth j, `c_j = h_j/2 + s μ l'_j`.
    #[inline]
    pub fn tooth_lever(&self, j: usize) -> f64 {
        self.lever_sum[j]
    }

    /// Evaluate the chain at `F_app1 = f_app1` and the angles `theta` (closed notches at θ_max).
    ///
    /// Eq. (36)–(38) at impending slip and Eqs. (25)–(27):
    ///
    /// ```text
    /// F_r,j = F_r,j−1 e^{s μ β_j},  N_j = F_r,j β_j,  f_j = μ N_j
    /// M_j   = M_j−1 + N_j h_j/2 + s f_j l'_j = F_app1 (l'_1 + Σ_{k≤j} c_k β_k E_k)
    /// ```
    pub fn eval(&self, f_app1: f64, theta: &[f64], ev: &mut ChainEval) {
        let n = self.len();
        let first_lever = self.model.notches[0].lever_mm;
        let mut sum_beta = 0.0;
        let mut w = 0.0;
        for j in 0..n {
            let (b, db, mb, dmb) = if theta[j] == self.model.notches[j].theta_max {
                let c = self.at_closure[j];
                (c[0], c[1], c[2], c[3])
            } else {
                let (b, db) = self.wrap(j, theta[j]);
                let (mb, dmb) = self.beam_moment(j, theta[j]);
                (b, db, mb, dmb)
            };
            sum_beta += b;
            let e = (self.sign_mu * sum_beta).exp();
            w += self.lever_sum[j] * b * e;
            ev.beta[j] = b;
            ev.dbeta[j] = db;
            ev.beam_moment[j] = mb;
            ev.dbeam_moment[j] = dmb;
            ev.capstan[j] = e;
            ev.wsum[j] = w;
            ev.lever[j] = first_lever + w;
        }
        ev.f_app1 = f_app1;
        if self.model.tip_force_n != 0.0 {
            self.tip_load(theta, ev);
        }
        ev.evaluations += 1;
    }

    /// Moment of a follower force `P` at the tip (normal to tooth 1, against the bend,
    /// applied at the tooth's distal end on the neutral-axis line, `(h_1, 0)` in {1,1}):
    ///
    /// ```text
    /// M_ext,j = (r_j × F) = −P (h_1 − x_j)
    /// ```
    ///
    /// with `x_j` the x coordinate of the top of beam j in the tip frame {1,1}. Walking
    /// from the tip: `{1,j+1}` in `{1,j}` is `A_j⁻¹ ∘ T(−h_{j+1}, 0)`, `A_j = [R(θ_j) | D_j]`,
    /// so `o_{j+1} = o_j + R(φ_j) b_j`, `φ_{j+1} = φ_j − θ_j`,
    /// `b_j = −R(−θ_j) (D_j + (h_{j+1}, 0))`. It depends on θ_1..θ_{j−1} only.
    fn tip_load(&self, theta: &[f64], ev: &mut ChainEval) {
        let n = self.len();
        let p = self.model.tip_force_n;
        let notches = &self.model.notches;
        let h1 = notches[0].spec.tooth_height_mm;
        // Origin of {1,j} in the tip frame, its rotation φ_j, and ∂o_j/∂θ_i (i < j).
        let mut o = [0.0f64; 2];
        let mut phi = 0.0f64;
        ev.dexternal.iter_mut().for_each(|v| *v = 0.0);
        // do_dtheta[i] = ∂o/∂θ_i for the current j.
        let mut dox = vec![0.0f64; n];
        for j in 0..n {
            ev.external[j] = -p * (h1 - o[0]);
            for i in 0..j {
                ev.dexternal[j * n + i] = p * dox[i];
            }
            if j + 1 == n {
                break;
            }
            let nm = &notches[j];
            let bend = crate::kinematics::Bend::new(theta[j]);
            let (d, dd) = bend.beam_top(nm.spec.beam_length_mm);
            let h_next = notches[j + 1].spec.tooth_height_mm;
            let (s, c) = (bend.sin, bend.cos);
            // R(−θ) = [[c, s], [−s, c]]
            let v = [d[0] + h_next, d[1]];
            let b = [-(c * v[0] + s * v[1]), -(-s * v[0] + c * v[1])];
            // ∂b/∂θ_j = −R'(−θ)(−1) v − R(−θ) D';  R'(x) = [[−sin x, −cos x], [cos x, −sin x]] at x = −θ
            let db = [
                -((-s) * v[0] + c * v[1]) - (c * dd[0] + s * dd[1]),
                -((-c) * v[0] + (-s) * v[1]) - (-s * dd[0] + c * dd[1]),
            ];
            let (sp, cp) = phi.sin_cos();
            let rb = [cp * b[0] - sp * b[1], sp * b[0] + cp * b[1]];
            // ∂(R(φ) b)/∂θ_i for i < j: φ decreases with θ_i: −R'(φ) b; x part only is needed.
            let drb_dphi_x = -sp * b[0] - cp * b[1];
            for i in 0..j {
                dox[i] += -drb_dphi_x;
            }
            dox[j] += cp * db[0] - sp * db[1];
            o = [o[0] + rb[0], o[1] + rb[1]];
            phi -= theta[j];
        }
    }

    /// `∂M_j/∂θ_i / F_app1 = ∂m_j/∂θ_i` for `i ≤ j` (0 above):
    ///
    /// ```text
    /// ∂m_j/∂θ_i = β'_i ( c_i E_i + s μ (W_j − W_{i−1}) )
    /// ```
    #[inline]
    pub fn dlever(&self, ev: &ChainEval, j: usize, i: usize) -> f64 {
        if i > j {
            return 0.0;
        }
        let w_before = if i == 0 { 0.0 } else { ev.wsum[i - 1] };
        ev.dbeta[i] * (self.lever_sum[i] * ev.capstan[i] + self.sign_mu * (ev.wsum[j] - w_before))
    }

    /// `∂m_j/∂θ_i` (i ≤ j) given `W_j`: the same as [`Chain::dlever`], without the lookup of `W_j`.
    #[inline]
    pub fn dlever_parts(&self, ev: &ChainEval, i: usize, w_j: f64) -> f64 {
        let w_before = if i == 0 { 0.0 } else { ev.wsum[i - 1] };
        ev.dbeta[i] * (self.lever_sum[i] * ev.capstan[i] + self.sign_mu * (w_j - w_before))
    }

    /// `∂F_t/∂θ_i = F_app1 E_n s μ β'_i`.
    #[inline]
    pub fn dtension_dtheta(&self, ev: &ChainEval, i: usize) -> f64 {
        ev.tension() * self.sign_mu * ev.dbeta[i]
    }

    /// The full reported state at a solution (Eqs. 29–34 and spec/model.md §6).
    pub fn state(&self, f_app1: f64, theta: &[f64], closed: u64, ev: &mut ChainEval) -> State {
        self.eval(f_app1, theta, ev);
        let model = self.model;
        let n = self.len();
        let mu = model.spec.wire.mu;
        let mut notches = Vec::with_capacity(n);
        let mut res = Residuals::default();
        for j in 0..n {
            let nm = &model.notches[j];
            let is_closed = closed >> j & 1 == 1;
            let eps = nm.law.strain(theta[j]);
            let (g, _) = self.moment_function(j, eps);
            let e_eq = if eps == 0.0 {
                model.spec.material.initial_modulus_mpa()
            } else {
                g / eps
            };
            let tension = f_app1 * ev.capstan[j];
            let normal = tension * ev.beta[j];
            let r = ev.residual(j);
            if is_closed {
                // λ_j = −r must be ≥ 0: report the violation max(0, −λ_j).
                res.contact_nmm = res.contact_nmm.max(r);
            } else {
                res.moment_nmm = res.moment_nmm.max(r.abs());
            }
            notches.push(NotchState {
                theta_rad: theta[j],
                kappa_per_mm: nm.law.curvature(theta[j]),
                moment_nmm: ev.moment(j),
                beam_moment_nmm: ev.beam_moment[j],
                contact_moment_nmm: if is_closed { -r } else { 0.0 },
                strain: eps,
                e_eq_mpa: e_eq,
                beta_rad: ev.beta[j],
                normal_force_n: normal,
                friction_force_n: mu * normal,
                tension_n: tension,
                closed: is_closed,
                o0: [0.0; 2],
                o1: [0.0; 2],
                o2: [0.0; 2],
                o3: [0.0; 2],
            });
        }
        // Eqs. (30)–(33): from the base frame {0,n} distally.
        let mut pose = Pose::IDENTITY;
        for j in (0..n).rev() {
            let nm = &model.notches[j];
            let (l, h, lc) = (
                nm.spec.beam_length_mm,
                nm.spec.tooth_height_mm,
                nm.section.l_c_mm,
            );
            let th = theta[j];
            let (d, _) = crate::kinematics::beam_top(l, th);
            let (p2, _) = tooth_point(l, th, 0.0, lc);
            let (p3, _) = tooth_point(l, th, h, lc);
            let s = &mut notches[j];
            s.o0 = pose.origin;
            s.o1 = pose.apply(d);
            s.o2 = pose.apply(p2);
            s.o3 = pose.apply(p3);
            pose = pose.then(&next_frame(l, h, th));
        }
        State {
            phase: self.phase,
            force_n: ev.tension(),
            f_app1_n: f_app1,
            theta_rad: theta.iter().sum(),
            notches,
            multiple_equilibria: false,
            stuck: false,
            residuals: res,
        }
    }
}
