//! The chain of sections: moments transmitted along the backbone with capstan friction
//! (Eqs. 25–27, 35–43), its residuals and their exact derivatives, and the full state
//! (Eqs. 29–34) at a solution.

use std::sync::Arc;

use crate::error::Result;
use crate::external::Shape;
use crate::fiber::{FiberTable, Reversal};
use crate::friction::{Phase, wrap_angle};
use crate::kinematics::{Bend, Pose};
use crate::model::Model;
use crate::state::{NotchState, Residuals, State};

/// Which material law the beams follow on this curve.
#[derive(Debug, Clone, PartialEq)]
pub enum Law {
    /// The loading law (Eq. 7).
    Loading,
    /// The unloading law from each notch's strain before unloading ε_bu,j (docs/model.md §3).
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
    /// `(β, β', M_beam, M'_beam, g)` of every notch at θ_max (closed notches sit there; g
    /// the paper law's moment function, [`ChainEval::moment_fn`]).
    at_closure: Vec<[f64; 5]>,
    /// Unloading law only: for a notch that unloads from closure (ε_bu = ε_close), the
    /// unloading moment function continued straight beyond ε_bu, `(ε_bu, g, g')`: there the
    /// loading law would put a kink exactly at θ_max, where the notch closes anyway.
    /// (Fiber law: `(κ_bu, M, M')` of the unloading table.)
    beyond_closure: Vec<Option<[f64; 3]>>,
    /// Fiber law, unloading: the law from each notch's largest curvature, tabulated over
    /// `[0, κ_bu]` (None where the notch never bent forwards).
    fiber_unload: Vec<Option<Arc<FiberTable>>>,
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
    /// The paper law's moment function `g(ε_j)` at the evaluated angle \[MPa\] (Eq. 24:
    /// `E_eq = g/ε`, kept for the reported state); 0 for a notch on the fiber law.
    pub moment_fn: Vec<f64>,
    /// Capstan factor up to tooth j, `E_j = e^{s μ Σ_{i≤j} β_i}`.
    pub capstan: Vec<f64>,
    /// `W_j = Σ_{k≤j} c_k β_k E_k`.
    pub wsum: Vec<f64>,
    /// `m_j = M_j / F_app1 = l'_1 + W_j` \[mm\].
    pub lever: Vec<f64>,
    /// F_app1 of the evaluation \[N\].
    pub f_app1: f64,
    /// Moment of the external loads at beam j \[N·mm\] (0 without one).
    pub external: Vec<f64>,
    /// `∂(external_j)/∂θ_i`, row-major n × n (only i < j for follower loads).
    pub dexternal: Vec<f64>,
    /// The shape in the base frame, for the external loads.
    pub shape: Shape,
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
            moment_fn: vec![0.0; n],
            capstan: vec![0.0; n],
            wsum: vec![0.0; n],
            lever: vec![0.0; n],
            f_app1: 0.0,
            external: vec![0.0; n],
            dexternal: vec![0.0; n * n],
            shape: Shape::new(n),
            evaluations: 0,
        }
    }

    /// Moment at the top of beam j: the wire's `F_app1 m_j` (Eqs. 25, 27) plus that of the
    /// external loads \[N·mm\].
    #[inline]
    pub fn moment(&self, j: usize) -> f64 {
        self.f_app1 * self.lever[j] + self.external[j]
    }

    /// `∂M_j/∂θ_i` of the external loads.
    #[inline]
    pub fn dexternal(&self, j: usize, i: usize) -> f64 {
        self.dexternal[j * self.external.len() + i]
    }

    /// Residual of beam j, `M_beam,j − M_j` \[N·mm\] (for a closed notch: `−λ_j`).
    #[inline]
    pub fn residual(&self, j: usize) -> f64 {
        self.beam_moment[j] - self.moment(j)
    }

    /// The moments present at the evaluated configuration, which the residual bounds
    /// scale with: `max_j (|F_app1 m_j| + |M_beam,j| + |M_ext,j|)` \[N·mm\] (the wire's
    /// moment, tension × lever arm, the beams' and the external loads').
    pub fn moment_scale(&self) -> f64 {
        (0..self.lever.len())
            .map(|j| {
                (self.f_app1 * self.lever[j]).abs()
                    + self.beam_moment[j].abs()
                    + self.external[j].abs()
            })
            .fold(0.0, f64::max)
    }

    /// Wire tension at the actuator, Eq. (43): `F_t = F_app1 E_n` \[N\].
    #[inline]
    pub fn tension(&self) -> f64 {
        self.f_app1 * self.capstan[self.capstan.len() - 1]
    }
}

impl<'m> Chain<'m> {
    /// The chain of `model` for `phase` with material law `law` (the fiber law's
    /// unloading tables are built here).
    pub fn new(model: &'m Model, phase: Phase, law: Law) -> Result<Chain<'m>> {
        let fiber_unload = match &law {
            Law::Unloading(eps_bu) if model.notches.iter().any(|nm| nm.fiber.is_some()) => {
                unloading_tables(model, eps_bu)?
            }
            _ => vec![None; model.notches.len()],
        };
        Ok(Chain::build(model, phase, law, fiber_unload))
    }

    /// The chain of the loading law for `phase` (nothing to tabulate: it cannot fail).
    pub fn loading(model: &'m Model, phase: Phase) -> Chain<'m> {
        Chain::build(model, phase, Law::Loading, vec![None; model.notches.len()])
    }

    fn build(
        model: &'m Model,
        phase: Phase,
        law: Law,
        fiber_unload: Vec<Option<Arc<FiberTable>>>,
    ) -> Chain<'m> {
        let sign_mu = phase.sign() * model.spec.wire.mu;
        let lever_sum = model
            .notches
            .iter()
            .map(|n| 0.5 * n.spec.tooth_height_mm + sign_mu * n.lever_mm)
            .collect();
        let n = model.notches.len();
        let mut chain = Chain {
            model,
            phase,
            law,
            sign_mu,
            lever_sum,
            at_closure: Vec::new(),
            beyond_closure: Vec::new(),
            fiber_unload,
        };
        chain.beyond_closure = (0..n)
            .map(|j| match &chain.law {
                Law::Unloading(eps_bu) => {
                    let nm = &model.notches[j];
                    let eps_close = nm.law.strain(nm.theta_max);
                    if eps_bu[j] < eps_close * (1.0 - crate::tolerance::ROUND_OFF_REL) {
                        return None;
                    }
                    match (&chain.fiber_unload[j], &nm.fiber) {
                        // Fiber law: curvature, moment and stiffness at κ_bu.
                        (Some(t), _) => {
                            let k = t.kappa_max();
                            let (m, dm) = t.moment(k);
                            Some([k, m, dm])
                        }
                        (None, Some(_)) => None,
                        // Paper's law: strain and moment function at ε_bu.
                        (None, None) => {
                            let (g, dg) = model
                                .spec
                                .material
                                .unloading_moment_function(eps_bu[j], eps_bu[j]);
                            Some([eps_bu[j], g, dg])
                        }
                    }
                }
                Law::Loading => None,
            })
            .collect();
        chain.at_closure = (0..n)
            .map(|j| {
                let tm = model.notches[j].theta_max;
                let (b, db) = chain.wrap(j, tm);
                let (mb, dmb, g) = chain.beam_moment_and_g(j, tm);
                [b, db, mb, dmb, g]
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

    /// `(M_beam,j(θ), dM_beam,j/dθ)` (Eq. 24 with the effects' terms, or the fiber law).
    #[inline]
    pub fn beam_moment(&self, j: usize, theta: f64) -> (f64, f64) {
        let (m, dm, _) = self.beam_moment_and_g(j, theta);
        (m, dm)
    }

    /// [`Chain::beam_moment`] and the paper law's moment function `g(ε)` it came from (0
    /// on the fiber law).
    #[inline]
    fn beam_moment_and_g(&self, j: usize, theta: f64) -> (f64, f64, f64) {
        let nm = &self.model.notches[j];
        let law = &nm.law;
        match &nm.fiber {
            None => {
                let g = self.moment_function(j, law.strain(theta));
                let (m, dm) = law.moment(theta, g);
                (m, dm, g.0)
            }
            Some(loading) => {
                let Law::Unloading(eps_bu) = &self.law else {
                    let (m, dm) = law.fiber_moment(theta, loading);
                    return (m, dm, 0.0);
                };
                let k = law.curvature(theta) - law.kappa0_per_mm;
                let kappa_bu = eps_bu[j] / law.y_max_mm;
                let (m, dm) = match (self.beyond_closure[j], &self.fiber_unload[j]) {
                    (Some([kb, mb, dmb]), _) if k > kb => (mb + dmb * (k - kb), dmb),
                    (_, Some(t)) if k > 0.0 && k <= kappa_bu => t.moment(k),
                    _ => loading.moment(k),
                };
                let kappa = law.curvature(theta);
                (
                    m + law.insert_ei_nmm2 * kappa,
                    (dm + law.insert_ei_nmm2) / law.length_mm,
                    0.0,
                )
            }
        }
    }

    /// Neutral axis of beam j at angle θ on this chain's law \[mm\] (the centroid for the
    /// paper's law).
    pub fn neutral_axis_mm(&self, j: usize, theta: f64) -> f64 {
        let nm = &self.model.notches[j];
        match (&self.law, &self.fiber_unload[j]) {
            (Law::Unloading(eps_bu), Some(t)) => {
                let k = nm.law.curvature(theta) - nm.law.kappa0_per_mm;
                if k > 0.0 && k <= eps_bu[j] / nm.law.y_max_mm {
                    t.neutral_axis_mm(k)
                } else {
                    nm.neutral_axis_mm(theta)
                }
            }
            _ => nm.neutral_axis_mm(theta),
        }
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
            let (b, db, mb, dmb, g) = if theta[j] == self.model.notches[j].theta_max {
                let c = self.at_closure[j];
                (c[0], c[1], c[2], c[3], c[4])
            } else {
                let (b, db) = self.wrap(j, theta[j]);
                let (mb, dmb, g) = self.beam_moment_and_g(j, theta[j]);
                (b, db, mb, dmb, g)
            };
            sum_beta += b;
            let e = (self.sign_mu * sum_beta).exp();
            w += self.lever_sum[j] * b * e;
            ev.beta[j] = b;
            ev.dbeta[j] = db;
            ev.beam_moment[j] = mb;
            ev.dbeam_moment[j] = dmb;
            ev.moment_fn[j] = g;
            ev.capstan[j] = e;
            ev.wsum[j] = w;
            ev.lever[j] = first_lever + w;
        }
        ev.f_app1 = f_app1;
        let loads = &self.model.spec.loads;
        if !loads.is_empty() {
            ev.shape.update(self.model, theta);
            loads.evaluate(&ev.shape, &mut ev.external, &mut ev.dexternal);
        }
        ev.evaluations += 1;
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

    /// The full reported state at a solution (Eqs. 29–34 and docs/model.md §6).
    pub fn state(&self, f_app1: f64, theta: &[f64], closed: u64, ev: &mut ChainEval) -> State {
        self.eval(f_app1, theta, ev);
        self.state_evaluated(f_app1, theta, closed, ev)
    }

    /// [`Chain::state`] from `ev`, which holds this chain's evaluation at exactly
    /// `(f_app1, theta)` (the corrector's last one, reused).
    pub fn state_evaluated(
        &self,
        f_app1: f64,
        theta: &[f64],
        closed: u64,
        ev: &ChainEval,
    ) -> State {
        let model = self.model;
        let n = self.len();
        let mu = model.spec.wire.mu;
        let mut notches = Vec::with_capacity(n);
        let mut res = Residuals::default();
        for j in 0..n {
            let nm = &model.notches[j];
            let is_closed = closed >> j & 1 == 1;
            let eps = nm.law.strain(theta[j]);
            let axis = self.neutral_axis_mm(j, theta[j]);
            let (peak_t, peak_c) = nm.peak_strains(theta[j], axis);
            let e_eq = match &nm.fiber {
                // The secant bending modulus M_fiber / (I_CA κ_e).
                Some(_) => {
                    let k = nm.law.curvature(theta[j]) - nm.law.kappa0_per_mm;
                    let m = ev.beam_moment[j] - nm.law.insert_ei_nmm2 * nm.law.curvature(theta[j]);
                    if k == 0.0 {
                        model.spec.material.initial_modulus_mpa()
                    } else {
                        m / (nm.law.inertia_mm4 * k)
                    }
                }
                None => {
                    // g(ε) of the evaluation (the same strain of the same angle).
                    let g = ev.moment_fn[j];
                    if eps == 0.0 {
                        model.spec.material.initial_modulus_mpa()
                    } else {
                        g / eps
                    }
                }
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
                neutral_axis_mm: axis,
                peak_tension_strain: peak_t,
                peak_compression_strain: peak_c,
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
            // One bend for the beam's top, its tooth and the next frame.
            let bend = Bend::new(th);
            let (d, _) = bend.beam_top(l);
            let (p2, _) = bend.tooth_point(l, 0.0, lc);
            let (p3, _) = bend.tooth_point(l, h, lc);
            let s = &mut notches[j];
            s.o0 = pose.origin;
            s.o1 = pose.apply(d);
            s.o2 = pose.apply(p2);
            s.o3 = pose.apply(p3);
            pose = pose.then_by_products(&bend.next_frame(l, h, th));
        }
        res.force_scale_n = ev.tension().abs();
        res.moment_scale_nmm = ev.moment_scale();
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

/// The fiber law of every notch unloading from its largest strain before unloading
/// (`eps_bu` as outer-fibre strains `(κ − κ0) y_max`, so `κ_bu = ε_bu / y_max`), one table
/// per notch that bent forwards.
fn unloading_tables(model: &Model, eps_bu: &[f64]) -> Result<Vec<Option<Arc<FiberTable>>>> {
    model
        .notches
        .iter()
        .zip(eps_bu)
        .map(|(nm, &e)| {
            let Some(loading) = &nm.fiber else {
                return Ok(None);
            };
            let kappa_bu = e / nm.law.y_max_mm;
            if !(kappa_bu > 0.0) || !model.spec.hysteresis {
                return Ok(None);
            }
            let rev = Reversal {
                kappa_per_mm: kappa_bu,
                neutral_axis_mm: loading.direct(kappa_bu)?.neutral_axis_mm,
            };
            // Joined to the loading table's value at κ_bu, so that the law is continuous
            // to the last bit where the notch passes from one to the other.
            let join = loading.moment(kappa_bu).0;
            Ok(Some(Arc::new(FiberTable::unloading(
                loading.law().clone(),
                rev,
                join,
            )?)))
        })
        .collect()
}
