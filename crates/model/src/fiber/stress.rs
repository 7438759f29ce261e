//! The stress over the section at one curvature, and its integrals (docs/model.md §10 B1).
//!
//! Fibres at `u` strain `ε(u) = κ (u − u_n)`; tension fibres follow the tension law σ_t,
//! compression fibres `σ = −σ_c(−ε)`. On unloading every fibre reversed at its strain at
//! the notch's largest curvature, `ε_r(u) = κ_bu (u − u_bu)`: while its strain keeps the
//! sign of ε_r and stays below it in magnitude it follows the unloading rule of
//! model.md §3 (mirrored in compression); otherwise the law of its current sign (a fibre
//! beyond its reversal strain is back on the loading curve; one that changed sign starts
//! that side's law from zero stress).
//!
//! Every law is piecewise linear in strain and every strain linear in u, so the stress is
//! piecewise linear in u between the breakpoints collected here (knots of every curve in
//! both strains, the sign changes, `ε = ε_r`, and the crossings of the branches of the
//! unloading rule): each piece is integrated exactly against the chord width.

use super::geometry::FiberSection;
use crate::material::Material;

/// The curvature and neutral axis a notch unloads from: `ε_r(u) = κ_bu (u − u_bu)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reversal {
    /// Largest elastic curvature of the notch on the way up, κ_bu \[1/mm\].
    pub kappa_per_mm: f64,
    /// Neutral axis at κ_bu, u_n(κ_bu) \[mm\].
    pub neutral_axis_mm: f64,
}

/// Integrals of the stress state over the section.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Sums {
    /// Axial force `N = ∫ σ dA` \[N\].
    pub force_n: f64,
    /// Moment about the neutral axis `M = ∫ σ (u − u_n) dA` \[N·mm\].
    pub moment_nmm: f64,
    /// `S0 = ∫ E_t dA` \[N\] (E_t the tangent modulus of each fibre).
    pub s0: f64,
    /// `S1 = ∫ E_t (u − u_n) dA` \[N·mm\].
    pub s1: f64,
    /// `S2 = ∫ E_t (u − u_n)² dA` \[N·mm²\].
    pub s2: f64,
}

/// The two laws of the fibres.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Laws<'a> {
    pub tension: &'a Material,
    pub compression: &'a Material,
}

/// The stress of one fibre and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Fibre {
    /// σ \[MPa\].
    pub stress: f64,
    /// `∂σ/∂ε` at fixed reversal strain (the tangent modulus E_t) \[MPa\].
    pub e_t: f64,
    /// `∂σ/∂ε_r` (nonzero on the unloading line only) \[MPa\].
    pub e_r: f64,
}

impl Laws<'_> {
    /// The fibre at strain `e` that reversed at `e_r` (None: loading). Ties (a fibre at its
    /// reversal strain) go to the unloading branch: at κ_bu the values agree and the slope
    /// is the unloading one, as for the paper's law.
    #[inline]
    pub(crate) fn fibre(&self, e: f64, e_r: Option<f64>) -> Fibre {
        let unloading = e_r.filter(|&r| (e >= 0.0) == (r > 0.0) && e.abs() <= r.abs());
        let (law, sign) = if e >= 0.0 {
            (self.tension, 1.0)
        } else {
            (self.compression, -1.0)
        };
        let (stress, e_t, e_r) = match unloading {
            Some(r) => law.unloading_stress_slopes(sign * e, sign * r),
            None => {
                let (s, k) = law.loading_curve().stress_and_slope(sign * e);
                (s, k, 0.0)
            }
        };
        Fibre {
            stress: sign * stress,
            e_t,
            e_r,
        }
    }
}

/// Breakpoints `u = origin + sign · knot / κ` of the knots of a curve, inside `(lo, hi)`.
fn push_knots(
    out: &mut Vec<f64>,
    knots: &[f64],
    origin: f64,
    kappa: f64,
    sign: f64,
    (lo, hi): (f64, f64),
) {
    if kappa == 0.0 {
        return;
    }
    for &k in knots.iter().skip(1) {
        let u = origin + sign * k / kappa;
        if u > lo && u < hi {
            out.push(u);
        }
    }
}

/// Reused buffers of [`integrate`].
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    knots: Vec<f64>,
    points: Vec<f64>,
}

/// The three branches of the unloading rule at a fibre, as magnitudes on its side:
/// `[σ_load(e), lower(e), σ_load(e_r) − E_A (e_r − e)]`.
fn unloading_branches(laws: Laws<'_>, e: f64, e_r: f64) -> [f64; 3] {
    let (law, e, e_r) = if e_r > 0.0 {
        (laws.tension, e, e_r)
    } else {
        (laws.compression, -e, -e_r)
    };
    let load = law.loading_curve();
    let lower = law.lower_curve().map_or(f64::INFINITY, |l| l.stress_mpa(e));
    [
        load.stress_mpa(e),
        lower,
        load.stress_mpa(e_r) - law.initial_modulus_mpa() * (e_r - e),
    ]
}

/// The stress integrals at curvature `kappa` and neutral axis `u_n` (optionally unloading).
pub(crate) fn integrate(
    shape: &FiberSection,
    laws: Laws<'_>,
    kappa: f64,
    u_n: f64,
    rev: Option<Reversal>,
    scratch: &mut Scratch,
) -> Sums {
    let range = shape.range();
    let (lo, hi) = range;
    let inside = |u: f64| u > lo && u < hi;
    let knots = &mut scratch.knots;
    knots.clear();
    knots.push(lo);
    knots.push(hi);
    if inside(u_n) {
        knots.push(u_n);
    }
    let (t, c) = (laws.tension, laws.compression);
    // Current strain: tension fibres on the side where κ (u − u_n) > 0.
    push_knots(knots, t.loading_curve().knots(), u_n, kappa, 1.0, range);
    push_knots(knots, c.loading_curve().knots(), u_n, kappa, -1.0, range);
    if let Some(r) = rev {
        if inside(r.neutral_axis_mm) {
            knots.push(r.neutral_axis_mm);
        }
        // ε = ε_r where κ (u − u_n) = κ_bu (u − u_bu).
        let dk = kappa - r.kappa_per_mm;
        if dk != 0.0 {
            let u = (kappa * u_n - r.kappa_per_mm * r.neutral_axis_mm) / dk;
            if inside(u) {
                knots.push(u);
            }
        }
        for (law, sign) in [(t, 1.0), (c, -1.0)] {
            if let Some(lower) = law.lower_curve() {
                push_knots(knots, lower.knots(), u_n, kappa, sign, range);
            }
            // σ_load at the reversal strain.
            push_knots(
                knots,
                law.loading_curve().knots(),
                r.neutral_axis_mm,
                r.kappa_per_mm,
                sign,
                range,
            );
        }
    }
    knots.sort_by(f64::total_cmp);
    let strain = |u: f64| kappa * (u - u_n);
    let reversal = |u: f64| rev.map(|r| r.kappa_per_mm * (u - r.neutral_axis_mm));
    let unloading_at = |u: f64| {
        rev.is_some() && {
            let (e, er) = (strain(u), reversal(u).unwrap_or(0.0));
            (e >= 0.0) == (er > 0.0) && e.abs() <= er.abs()
        }
    };
    // The branches of the unloading rule may cross inside a piece: cut there.
    let points = &mut scratch.points;
    points.clear();
    points.push(knots[0]);
    let mut prev: Option<[f64; 3]> = None;
    for w in 1..knots.len() {
        let (a, b) = (knots[w - 1], knots[w]);
        if b <= a {
            continue;
        }
        if unloading_at(0.5 * (a + b)) {
            let branches = |u: f64| unloading_branches(laws, strain(u), reversal(u).unwrap_or(0.0));
            let ba = prev.unwrap_or_else(|| branches(a));
            let bb = branches(b);
            let mut cuts = [0.0; 3];
            let mut k = 0;
            for (p, q) in [(0, 1), (0, 2), (1, 2)] {
                let (d0, d1) = (ba[p] - ba[q], bb[p] - bb[q]);
                if d0 * d1 < 0.0 {
                    cuts[k] = a + d0 / (d0 - d1) * (b - a);
                    k += 1;
                }
            }
            cuts[..k].sort_by(f64::total_cmp);
            points.extend_from_slice(&cuts[..k]);
            prev = Some(bb);
        } else {
            prev = None;
        }
        points.push(b);
    }
    let mut sums = Sums::default();
    let mut below = shape.cumulative(points[0]);
    let kappa_bu = rev.map_or(0.0, |r| r.kappa_per_mm);
    for w in 1..points.len() {
        let (a, b) = (points[w - 1], points[w]);
        if b <= a {
            continue;
        }
        let upto = shape.cumulative(b);
        let m = 0.5 * (a + b);
        let f = laws.fibre(strain(m), reversal(m));
        // σ(u) on the piece: dσ/du = E_t κ + (∂σ/∂ε_r) κ_bu, written about the axis.
        let q = f.e_t * kappa + f.e_r * kappa_bu;
        let s_n = f.stress + q * (u_n - m);
        let (m0, m1, m2) = (upto[0] - below[0], upto[1] - below[1], upto[2] - below[2]);
        let d1 = m1 - u_n * m0;
        let d2 = m2 - 2.0 * u_n * m1 + u_n * u_n * m0;
        sums.force_n += s_n * m0 + q * d1;
        sums.moment_nmm += s_n * d1 + q * d2;
        sums.s0 += f.e_t * m0;
        sums.s1 += f.e_t * d1;
        sums.s2 += f.e_t * d2;
        below = upto;
    }
    sums
}
