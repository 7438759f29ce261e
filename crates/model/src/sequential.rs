//! The paper's sequential algorithm (Algorithm 1): one root per section from the tip to
//! the base for a given `F_app1`, then `F_t(F_app1) = target` inverted by a bracketed
//! root. It has no solution where `F_t(F_app1)` jumps (docs/model.md §5); it stays
//! available as `[model] solver = "sequential"`, for `contact_moment = "algorithm1"`,
//! and as a cross-check of the path solver wherever it has a solution.

use crate::chain::Chain;
use crate::error::{ModelError, Result};
use crate::model::ContactMoment;
use crate::roots::{Bracket, brent};

/// Sub-intervals scanned for the lowest root of each section.
const SCAN: usize = 128;

/// A solution of the sequential algorithm for one `F_app1`.
#[derive(Debug, Clone, PartialEq)]
pub struct SequentialChain {
    /// Angles θ_j \[rad\].
    pub theta: Vec<f64>,
    /// Closed notches (bit j).
    pub closed: u64,
    /// Tension at the actuator F_t \[N\].
    pub f_t: f64,
}

/// Outcome of the sequential algorithm at one tension.
#[derive(Debug, Clone, PartialEq)]
pub enum SequentialOutcome {
    /// `F_t(F_app1) = target` has a root: the state's `F_app1` and angles.
    Solved {
        /// F_app1 \[N\].
        f_app1_n: f64,
        /// The chain there.
        chain: SequentialChain,
    },
    /// `F_t(F_app1)` jumps over the target at `f_app1_n`.
    NoSolution {
        /// Where the jump is \[N\].
        f_app1_n: f64,
        /// Tension just below the jump \[N\].
        f_t_below_n: f64,
        /// Tension just above the jump \[N\].
        f_t_above_n: f64,
    },
}

/// Algorithm 1 for a given `F_app1`: the lowest root of every section in turn.
///
/// ```text
/// M_1 = F_app1 l'_1 + N_1 h_1/2 + s f_1 l'_1             (Eq. 25)
/// M_j = M_j−1 + N_j h_j/2 + s f_j l'_j                     (Eq. 27), or with
///       contact_moment = "algorithm1" and M_j−1 > M_limit,j−1:  M_j = E_eq I_CA,j / l_c,j (Eq. 28)
/// θ_j : lowest root of M_beam,j(θ) = M_j(θ) in [θ_rest, θ_max], else closed at θ_max
/// F_t = F_app1 e^{s μ Σ β_j}                              (Eq. 43)
/// ```
pub fn chain_at(chain: &Chain<'_>, f_app1: f64, contact: ContactMoment) -> Result<SequentialChain> {
    let model = chain.model;
    let n = chain.len();
    let sm = chain.sign_mu();
    let mut theta = vec![0.0; n];
    let mut closed = 0u64;
    let mut m_prev = 0.0;
    let mut m_limit_prev = f64::INFINITY;
    let mut tension = f_app1; // F_r,j−1
    let mut ext_prev = 0.0;
    for j in 0..n {
        let nm = &model.notches[j];
        let c = chain.tooth_lever(j);
        let base = if j == 0 { f_app1 * nm.lever_mm } else { m_prev };
        // The external tip load depends on the distal angles only, all known here.
        let external = if !model.spec.loads.is_empty() {
            let mut ev = crate::chain::ChainEval::new(n);
            chain.eval(f_app1, &theta, &mut ev);
            ev.external[j] - if j == 0 { 0.0 } else { ext_prev }
        } else {
            0.0
        };
        let base = base + external;
        let wire = |t: f64| {
            let (b, _) = chain.wrap(j, t);
            base + tension * (sm * b).exp() * b * c
        };
        let residual = |t: f64| chain.beam_moment(j, t).0 - wire(t);
        let m_limit = chain.beam_moment(j, nm.theta_max).0;
        let th = if contact == ContactMoment::Algorithm1 && j > 0 && m_prev > m_limit_prev {
            closed |= 1 << j;
            m_prev = m_limit;
            nm.theta_max
        } else {
            let (lo, hi) = (nm.theta_rest, nm.theta_max);
            let mut root = None;
            let (mut a, mut fa) = (lo, residual(lo));
            if fa > 0.0 && !model.spec.loads.is_empty() {
                // An external load bends this notch backwards: the root lies below rest.
                let far = -std::f64::consts::PI;
                let ffar = residual(far);
                root = Some(brent(
                    |t| Ok::<f64, ModelError>(residual(t)),
                    Bracket::new(far, ffar, lo, fa),
                    crate::tolerance::ANGLE_ROOT_RAD,
                    200,
                )?);
            } else if fa >= 0.0 {
                root = Some(lo);
            } else {
                for k in 1..=SCAN {
                    let b = lo + (hi - lo) * k as f64 / SCAN as f64;
                    let fb = residual(b);
                    if fb >= 0.0 {
                        root = Some(brent(
                            |t| Ok::<f64, ModelError>(residual(t)),
                            Bracket::new(a, fa, b, fb),
                            crate::tolerance::NOTCH_ROOT_RAD,
                            200,
                        )?);
                        break;
                    }
                    (a, fa) = (b, fb);
                }
            }
            let t = match root {
                Some(t) if t < hi => t,
                _ => {
                    closed |= 1 << j;
                    hi
                }
            };
            m_prev = wire(t);
            t
        };
        theta[j] = th;
        m_limit_prev = m_limit;
        if !model.spec.loads.is_empty() {
            let mut ev = crate::chain::ChainEval::new(n);
            chain.eval(f_app1, &theta, &mut ev);
            ext_prev = ev.external[j];
        }
        let (b, _) = chain.wrap(j, th);
        tension *= (sm * b).exp();
    }
    Ok(SequentialChain {
        theta,
        closed,
        f_t: tension,
    })
}

/// Invert `F_t(F_app1) = target` by a bracketed root (the paper used fsolve from F_t).
pub fn solve(chain: &Chain<'_>, target: f64, contact: ContactMoment) -> Result<SequentialOutcome> {
    if target == 0.0 {
        let ch = chain_at(chain, 0.0, contact)?;
        return Ok(SequentialOutcome::Solved {
            f_app1_n: 0.0,
            chain: ch,
        });
    }
    let phi = |f: f64| -> Result<f64> { Ok(chain_at(chain, f, contact)?.f_t - target) };
    let mut hi = target;
    let mut phi_hi = phi(hi)?;
    let mut doublings = 0;
    while phi_hi < 0.0 {
        hi *= 2.0;
        phi_hi = phi(hi)?;
        doublings += 1;
        if doublings > 60 {
            return Err(ModelError::unconverged(format!(
                "sequential algorithm: no F_app1 gives F_t ≥ {} N",
                crate::error::number(target)
            )));
        }
    }
    let f = brent(phi, Bracket::new(0.0, -target, hi, phi_hi), 1e-15 * hi, 400)?;
    let ch = chain_at(chain, f, contact)?;
    // A root meets the force bound of docs/model.md §5 (scaled with the tension); a bracket that
    // closes on a jump of F_t(F_app1) does not.
    if (ch.f_t - target).abs() <= crate::state::Residuals::force_bound(target) {
        return Ok(SequentialOutcome::Solved {
            f_app1_n: f,
            chain: ch,
        });
    }
    let d = 1e-12 * hi.max(1e-12);
    let below = chain_at(chain, (f - d).max(0.0), contact)?.f_t;
    let above = chain_at(chain, f + d, contact)?.f_t;
    Ok(SequentialOutcome::NoSolution {
        f_app1_n: f,
        f_t_below_n: below.min(above),
        f_t_above_n: below.max(above),
    })
}
