//! One equilibrium at a tension: a proof from the order of the chain (docs/model.md §5,
//! "One force from rest").
//!
//! Loading without external loads, the chain is ordered. For a tip tension `a = F_app1`
//! the equilibrium of section j is a root of
//!
//! ```text
//! φ_j(θ) = M_j−1 + F_r,j−1 e^{μ β_j(θ)} β_j(θ) c_j − M_beam,j(θ)      (Eqs. 25–27, 35–38)
//! ```
//!
//! (or θ_max with `φ_j(θ_max) ≥ 0`, the notch closed), where `M_j−1` and `F_r,j−1` grow
//! with `a` and with the angles distal of j. With β_j and M_beam,j non-decreasing in θ,
//! every equilibrium at `a` lies between the chains of the sections' lowest and highest
//! roots, taken from the tip, and both chains grow with `a`; the tension at the actuator
//! `F_t = a e^{μ Σ β_j}` (Eq. 43) grows with `a` and with the angles. So where at the
//! tip tension of a state every section has that state's angle as its only equilibrium,
//! no other tip tension has an equilibrium at the state's `F_t`: every other `a` gives a
//! tension above it (larger `a`) or below it (smaller `a`). The state is then the only
//! equilibrium at its tension, the loading path crosses it once, and a force query there
//! needs no more of the path.
//!
//! The sign of `φ_j` over an interval `[u, v]` follows from its two monotone parts:
//! `W(u) − M(v) ≤ φ_j ≤ W(v) − M(u)`, with `W` the wire's moment and `M` the beam's.
//! Intervals are halved until each is proven of one sign (or the work bound is spent, or
//! a sampled value breaks the order the proof rests on: then nothing is proven). A window
//! around the state's own angle is left out, where the root is required to be simple
//! (`φ_j' < 0`): [`WINDOW_RAD`] at the tip, widened along the chain as far as the
//! windows distal of a section can move its root (the wire's moment is bounded below by
//! the distal angles at their windows' lower ends and above by their upper ends), and at
//! most [`SAME_STATE_RAD`]. Every equilibrium at the state's tip tension lies inside the
//! windows: the proof tells the state apart from every other equilibrium farther than
//! that from it, not from one inside (a fold within 10⁻⁷ rad of the state).

use crate::chain::{Chain, Law};
use crate::friction::{BetaMode, Phase};

/// The window around a state's angle left out of the tip section's proof \[rad\].
pub const WINDOW_RAD: f64 = 1e-9;

/// The widest window of any section \[rad\]: another equilibrium closer than this to a
/// state in every notch is taken for the same state (the states of one tension from two
/// force queries differ by up to 2·10⁻¹⁰ rad, docs/model.md §5).
pub const SAME_STATE_RAD: f64 = 1e-7;

/// Angles per notch, evenly spaced on `[θ_rest, θ_max]`, where a model's wrap angles and
/// beam moments are checked non-decreasing ([`monotone_laws`]).
pub const MONOTONE_CHECK_POINTS: usize = 33;

/// Halvings of intervals one proof may do, per notch.
const SPLITS_PER_NOTCH: usize = 48;

/// Deepest halving of an interval (2⁻⁶⁰ of a notch's range is below double precision).
const MAX_DEPTH: usize = 60;

/// Rounding allowance of a sign, relative to the largest moment of the section.
const ROUND_REL: f64 = 1e-12;

/// Whether the proof applies to `chain` at all: loading with non-negative friction, the
/// loading law, signed wrap angles (β ≥ 0), no external load, and wire levers that keep
/// every moment growing with the angles (`l'_1 > 0`, `c_j ≥ 0`).
pub fn applies(chain: &Chain<'_>) -> bool {
    let model = chain.model;
    chain.phase == Phase::Load
        && matches!(chain.law, Law::Loading)
        && chain.sign_mu() >= 0.0
        && model.spec.options.beta == BetaMode::Signed
        && model.spec.loads.is_empty()
        && model.notches[0].lever_mm > 0.0
        && (0..chain.len()).all(|j| chain.tooth_lever(j) >= 0.0)
}

/// The order the proof rests on: at [`MONOTONE_CHECK_POINTS`] angles of every notch, β_j
/// and M_beam,j (loading law) have non-negative derivatives and do not fall from one
/// angle to the next (below θ_rest a beam law's moment lies below its moment at rest: a
/// notch bent backwards). A wrap angle can fall: where the wire wraps a tall tooth's
/// corner far enough, bending further turns it less (the regression config
/// `tracer-stops-early.toml`: its wrap angle peaks before its notch closes). Computed
/// once per model ([`crate::Model`] keeps it).
pub fn monotone_laws(model: &crate::Model) -> bool {
    let chain = Chain::loading(model, Phase::Load);
    let last = (MONOTONE_CHECK_POINTS - 1) as f64;
    model.notches.iter().enumerate().all(|(j, nm)| {
        let (lo, hi) = (nm.theta_rest, nm.theta_max);
        let mut before = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        (0..MONOTONE_CHECK_POINTS).all(|k| {
            let t = lo + (hi - lo) * k as f64 / last;
            let (b, db) = chain.wrap(j, t);
            let (m, dm) = chain.beam_moment(j, t);
            let ok = db >= 0.0 && dm >= 0.0 && b >= before.0 && m >= before.1;
            before = (b, m);
            ok
        })
    })
}

/// The outcome of one proof.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proof {
    /// The state is the only equilibrium at its tension (outside its windows).
    pub unique: bool,
    /// Section evaluations (a wrap angle and a beam moment each) it took.
    pub evaluations: usize,
    /// The widest window of a section \[rad\] (where `unique`).
    pub window_rad: f64,
}

/// Prove that the equilibrium `(f_app1, theta, closed)` of `chain` is the only one at its
/// tension (module doc). `chain` must satisfy [`applies`].
fn prove(chain: &Chain<'_>, f_app1: f64, theta: &[f64], closed: u64) -> Proof {
    let mut p = Prover {
        chain,
        j: 0,
        lo: Wire::at_tip(chain, f_app1),
        hi: Wire::at_tip(chain, f_app1),
        exact: Wire::at_tip(chain, f_app1),
        margin: 0.0,
        evaluations: 0,
        splits_left: SPLITS_PER_NOTCH * chain.len(),
        window_rad: 0.0,
    };
    // The model's order is checked last: once per model, and only where it is needed.
    let unique = f_app1 > 0.0
        && f_app1.is_finite()
        && theta.len() == chain.len()
        && p.all_sections(theta, closed)
        && chain.model.monotone_laws();
    Proof {
        unique,
        evaluations: p.evaluations,
        window_rad: if unique { p.window_rad } else { f64::NAN },
    }
}

/// [`prove`] for a reported state (its tip tension, angles and closed notches).
pub fn prove_state(chain: &Chain<'_>, state: &crate::State) -> Proof {
    let theta: Vec<f64> = state.notches.iter().map(|n| n.theta_rad).collect();
    let closed = state
        .notches
        .iter()
        .enumerate()
        .fold(0u64, |m, (j, n)| m | (u64::from(n.closed) << j));
    prove(chain, state.f_app1_n, &theta, closed)
}

/// What the distal sections hand to section j: `M_j−1` \[N·mm\] and `F_r,j−1` \[N\].
#[derive(Debug, Clone, Copy)]
struct Wire {
    moment: f64,
    tension: f64,
}

impl Wire {
    /// At the tip: `M_0 = F_app1 l'_1`, `F_r,0 = F_app1` (Eq. 25).
    fn at_tip(chain: &Chain<'_>, f_app1: f64) -> Wire {
        Wire {
            moment: f_app1 * chain.model.notches[0].lever_mm,
            tension: f_app1,
        }
    }

    /// The wire's moment on beam j at wrap angle `b` and its factor `e = e^{μ β}`
    /// (Eqs. 27, 35–38).
    fn moment_at(self, chain: &Chain<'_>, j: usize, b: f64, e: f64) -> f64 {
        self.moment + self.tension * e * b * chain.tooth_lever(j)
    }

    /// Past section j at angle θ.
    fn past(self, chain: &Chain<'_>, j: usize, theta: f64) -> Wire {
        let (b, _) = chain.wrap(j, theta);
        let e = (chain.sign_mu() * b).exp();
        Wire {
            moment: self.moment_at(chain, j, b, e),
            tension: self.tension * e,
        }
    }
}

/// The wire's moment, from the distal windows' lower and upper ends, and the beam's
/// moment of one section at one angle \[N·mm\].
#[derive(Debug, Clone, Copy)]
struct Parts {
    wire_lo: f64,
    wire_hi: f64,
    beam: f64,
}

struct Prover<'a, 'm> {
    chain: &'a Chain<'m>,
    /// The section.
    j: usize,
    /// Into section j from the distal angles at their windows' lower ends.
    lo: Wire,
    /// The same from their upper ends.
    hi: Wire,
    /// The same from the state's angles.
    exact: Wire,
    /// Rounding allowance of a sign in this section \[N·mm\].
    margin: f64,
    evaluations: usize,
    splits_left: usize,
    window_rad: f64,
}

impl Prover<'_, '_> {
    fn all_sections(&mut self, theta: &[f64], closed: u64) -> bool {
        let chain = self.chain;
        for (j, &th) in theta.iter().enumerate() {
            self.j = j;
            let Some((below, above)) = self.section(th, closed >> j & 1 == 1) else {
                return false;
            };
            self.window_rad = self.window_rad.max(th - below).max(above - th);
            self.lo = self.lo.past(chain, j, below);
            self.hi = self.hi.past(chain, j, above);
            self.exact = self.exact.past(chain, j, th);
        }
        true
    }

    /// Section j has no equilibrium outside a window `[below, above]` around `th`, for
    /// any distal angles inside their windows: `φ > 0` below it, `φ < 0` above it (open,
    /// a simple root), or `φ > 0` everywhere below it (closed, the window ending at
    /// θ_max).
    fn section(&mut self, th: f64, closed: bool) -> Option<(f64, f64)> {
        let nm = &self.chain.model.notches[self.j];
        let (lo, hi) = (nm.theta_rest, nm.theta_max);
        if !(lo < hi && (lo..=hi).contains(&th)) {
            return None;
        }
        let p_lo = self.parts(lo);
        let p_hi = self.parts(hi);
        self.margin = ROUND_REL * (p_hi.wire_hi.abs() + p_hi.beam.abs());
        let m = self.margin;
        // Below rest the wire's moment is at least M_j−1 (β ≥ 0) and the beam's at most
        // its moment at rest: no equilibrium there.
        if self.lo.moment - p_lo.beam <= m {
            return None;
        }
        // The narrowest window from WINDOW_RAD up whose end has the sign it needs.
        let end = |prover: &mut Self, dir: f64, ok: &dyn Fn(Parts) -> bool| {
            let mut w = WINDOW_RAD;
            while w <= SAME_STATE_RAD {
                let at = th + dir * w;
                if !(lo..=hi).contains(&at) {
                    return Some((at.clamp(lo, hi), None));
                }
                let p = prover.parts(at);
                if ok(p) {
                    return Some((at, Some(p)));
                }
                w *= 2.0;
            }
            None
        };
        let (below, p_below) = end(self, -1.0, &|p| p.wire_lo - p.beam > m)?;
        if closed {
            return match p_below {
                None => None,
                Some(p_u) => self
                    .of_sign(lo, p_lo, below, p_u, 1.0, 0)
                    .then_some((below, hi)),
            };
        }
        if !self.simple_root(th) {
            return None;
        }
        let (above, p_above) = end(self, 1.0, &|p| p.wire_hi - p.beam < -m)?;
        let below_ok = match p_below {
            None => true,
            Some(p_u) => self.of_sign(lo, p_lo, below, p_u, 1.0, 0),
        };
        // Above: no root up to θ_max, and no closure (φ(θ_max) < 0).
        let above_ok = match p_above {
            // The window reaches θ_max: a closure inside it is the same state.
            None => true,
            Some(p_v) => self.of_sign(above, p_v, hi, p_hi, -1.0, 0),
        };
        (below_ok && above_ok).then_some((below, above))
    }

    /// `φ'(th) < 0` at the state's own distal angles: the wire's moment grows more
    /// slowly than the beam's.
    fn simple_root(&mut self, th: f64) -> bool {
        self.evaluations += 1;
        let (b, db) = self.chain.wrap(self.j, th);
        let sm = self.chain.sign_mu();
        let e = (sm * b).exp();
        let w = self.exact;
        let dwire = w.tension * e * (1.0 + sm * b) * db * self.chain.tooth_lever(self.j);
        let (_, dbeam) = self.chain.beam_moment(self.j, th);
        dwire < dbeam
    }

    fn parts(&mut self, theta: f64) -> Parts {
        self.evaluations += 1;
        let (chain, j) = (self.chain, self.j);
        let (b, _) = chain.wrap(j, theta);
        let e = (chain.sign_mu() * b).exp();
        Parts {
            wire_lo: self.lo.moment_at(chain, j, b, e),
            wire_hi: self.hi.moment_at(chain, j, b, e),
            beam: chain.beam_moment(j, theta).0,
        }
    }

    /// `sign · φ > 0` on `[u, v]` for every distal angle in the windows: `W_lo(u) − M(v)
    /// ≤ φ ≤ W_hi(v) − M(u)`, halving the interval where the bounds do not decide.
    fn of_sign(&mut self, u: f64, pu: Parts, v: f64, pv: Parts, sign: f64, depth: usize) -> bool {
        let m = self.margin;
        if (sign > 0.0 && pu.wire_lo - pv.beam > m) || (sign < 0.0 && pv.wire_hi - pu.beam < -m) {
            return true;
        }
        let phi = |p: Parts| {
            if sign > 0.0 {
                p.wire_lo - p.beam
            } else {
                p.wire_hi - p.beam
            }
        };
        // A sampled value not of the sign, the order broken, or the work spent.
        if sign * phi(pu) <= m
            || sign * phi(pv) <= m
            || pu.wire_lo > pv.wire_lo + m
            || pu.wire_hi > pv.wire_hi + m
            || pu.beam > pv.beam + m
            || depth >= MAX_DEPTH
            || self.splits_left == 0
        {
            return false;
        }
        self.splits_left -= 1;
        let mid = 0.5 * (u + v);
        let pm = self.parts(mid);
        self.of_sign(u, pu, mid, pm, sign, depth + 1)
            && self.of_sign(mid, pm, v, pv, sign, depth + 1)
    }
}
