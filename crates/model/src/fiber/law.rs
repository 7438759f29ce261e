//! The moment–curvature law of one beam by fiber integration (docs/model.md §10 B1): the neutral
//! axis from axial balance (a bracketed, safeguarded Newton root), the moment about it and
//! the exact derivatives.
//!
//! With `N(κ, u_n) = ∫ σ dA = 0` and `M = ∫ σ (u − u_n) dA`:
//!
//! ```text
//! ∂N/∂u_n = −κ S0,   ∂N/∂κ = S1    ⇒   du_n/dκ = S1 / (κ S0)
//! dM/dκ   = S2 − S1² / S0
//! ```
//!
//! with `S_k = ∫ E_t (u − u_n)^k dA` (E_t the tangent modulus of each fibre).

use super::geometry::FiberSection;
use super::stress::{Laws, Reversal, Scratch, Sums, integrate};
use crate::error::{ModelError, Result};
use crate::material::Material;
use crate::roots::{Bracket, brent};
use crate::section::Section;

/// One point of a beam's moment–curvature law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiberPoint {
    /// Elastic curvature κ \[1/mm\].
    pub kappa_per_mm: f64,
    /// Neutral axis `u_n`, from the tube centre towards the beam \[mm\].
    pub neutral_axis_mm: f64,
    /// `du_n/dκ` \[mm²\].
    pub dneutral_mm2: f64,
    /// Moment `M(κ)` \[N·mm\].
    pub moment_nmm: f64,
    /// Tangent bending stiffness `dM/dκ` \[N·mm²\].
    pub stiffness_nmm2: f64,
}

/// Curvature standing in for κ → 0 when the limits of u_n and dM/dκ are taken (every
/// fibre stays on the first segment of its law) \[1/mm\].
const KAPPA_LIMIT: f64 = 1e-12;

/// The fiber law of one beam section and its two materials.
#[derive(Debug, Clone, PartialEq)]
pub struct FiberLaw {
    shape: FiberSection,
    tension: Material,
    compression: Material,
}

impl FiberLaw {
    /// The law of `section` with tension law `tension` and compression law `compression`
    /// (None: the tension law, `r_c = 1`).
    pub fn new(section: &Section, tension: &Material, compression: Option<&Material>) -> FiberLaw {
        FiberLaw {
            shape: FiberSection::of(section),
            tension: tension.clone(),
            compression: compression.unwrap_or(tension).clone(),
        }
    }

    fn laws(&self) -> Laws<'_> {
        Laws {
            tension: &self.tension,
            compression: &self.compression,
        }
    }

    /// The knot strains of the tension and compression loading curves (beyond the origin).
    pub(crate) fn knot_strains(&self) -> (Vec<f64>, Vec<f64>) {
        let k = |m: &Material| m.loading_curve().knots()[1..].to_vec();
        (k(&self.tension), k(&self.compression))
    }

    /// The section's material range `[u_min, R_o]` \[mm\].
    pub fn range_mm(&self) -> (f64, f64) {
        self.shape.range()
    }

    /// The law at elastic curvature `kappa` (loading, or unloading from `rev`), with the
    /// neutral axis solved from axial balance. At κ = 0 the moment is 0 and u_n, dM/dκ are
    /// the limits κ → 0⁺.
    pub fn at(&self, kappa: f64, rev: Option<Reversal>) -> Result<FiberPoint> {
        let (lo, hi) = self.shape.range();
        let [m0, m1, _] = self.shape.moments(lo, hi);
        self.at_from(kappa, rev, m1 / m0)
    }

    /// [`FiberLaw::at`] with the neutral-axis iteration started at `guess` \[mm\] (e.g.
    /// the axis at a neighbouring curvature).
    pub fn at_from(&self, kappa: f64, rev: Option<Reversal>, guess: f64) -> Result<FiberPoint> {
        let mut breaks = Scratch::default();
        let k = if kappa == 0.0 { KAPPA_LIMIT } else { kappa };
        let (u_n, s) = self.neutral_axis(k, rev, guess, &mut breaks)?;
        let (moment, dneutral) = if kappa == 0.0 {
            (0.0, 0.0)
        } else {
            (s.moment_nmm, s.s1 / (kappa * s.s0))
        };
        Ok(FiberPoint {
            kappa_per_mm: kappa,
            neutral_axis_mm: u_n,
            dneutral_mm2: dneutral,
            moment_nmm: moment,
            stiffness_nmm2: s.s2 - s.s1 * s.s1 / s.s0,
        })
    }

    /// Root of `N(u_n) = 0` in the section (monotone: decreasing in u_n for κ > 0):
    /// Newton steps `Δu = N / (κ S0)` from `guess` while they shrink; where the fibres'
    /// branches switch fast with u_n (near the reversal curvature) and Newton stalls,
    /// Brent's method in the tightest bracket the iterates found (else the section).
    fn neutral_axis(
        &self,
        kappa: f64,
        rev: Option<Reversal>,
        guess: f64,
        scratch: &mut Scratch,
    ) -> Result<(f64, Sums)> {
        let (lo, hi) = self.shape.range();
        let span = hi - lo;
        let sign = kappa.signum();
        let laws = self.laws();
        let mut f = |u: f64| {
            let s = integrate(&self.shape, laws, kappa, u, rev, scratch);
            (sign * s.force_n, s)
        };
        // u_n to 1e-13 of the section: the axial force is computed to ~1e-13 of its parts.
        let tol = 1e-13 * hi.abs().max(lo.abs()).max(span);
        let accept = |u: f64, fu: f64, s: &Sums| -> Result<()> {
            // Axial balance to the rounding of the integrals: |N| against the force the
            // tangent stiffness puts into a shift of the axis across the section.
            let scale = kappa.abs() * s.s0 * span;
            if fu.abs() > 1e-9 * scale {
                return Err(ModelError::unconverged(format!(
                    "fiber law: axial balance |N| = {:.3e} N at κ = {kappa:.6e} 1/mm, u_n = {u:.9} mm (scale {scale:.3e} N)",
                    fu.abs()
                )));
            }
            Ok(())
        };
        // Closest evaluated points with f > 0 (below the root) and f < 0 (above).
        let mut below: Option<(f64, f64)> = None;
        let mut above: Option<(f64, f64)> = None;
        let mut u = guess.clamp(lo, hi);
        let mut last_step = f64::INFINITY;
        for _ in 0..12 {
            let (fu, s) = f(u);
            if fu > 0.0 {
                below = Some((u, fu));
            } else if fu < 0.0 {
                above = Some((u, fu));
            }
            let slope = kappa.abs() * s.s0;
            let step = if slope > 0.0 { fu / slope } else { f64::NAN };
            if fu == 0.0 || step.abs() <= tol {
                accept(u, fu, &s)?;
                return Ok((u, s));
            }
            let next = u + step;
            if !(step.abs() < 0.5 * last_step && next >= lo && next <= hi) {
                break;
            }
            last_step = step.abs();
            u = next;
        }
        // Brent in the tightest bracket known, completed with the section's ends.
        let (a, fa) = match below {
            Some(p) => p,
            None => (lo, f(lo).0),
        };
        let (b, fb) = match above {
            Some(p) => p,
            None => (hi, f(hi).0),
        };
        if !(fa >= 0.0 && fb <= 0.0) {
            return Err(ModelError::unconverged(format!(
                "fiber law: the axial force keeps one sign across the section at κ = {kappa:.6e} 1/mm (N = {fa:.3e} N at u = {a:.6} mm, {fb:.3e} N at u = {b:.6} mm): no neutral axis"
            )));
        }
        let root = brent(
            |x| Ok::<f64, ModelError>(f(x).0),
            Bracket::new(a, fa, b, fb),
            tol,
            200,
        )?;
        let (fu, s) = f(root);
        accept(root, fu, &s)?;
        Ok((root, s))
    }
}
