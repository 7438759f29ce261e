//! Unloading branch of a superelastic law and its equivalent modulus by fibre-wise
//! integration (paper Sec. 3.2.2 and Fig. 15; docs/model.md §3, Decision).

use super::curve::Pwl;

/// The unloading rule from a reversal strain `e_r` (docs/model.md §3):
///
/// ```text
/// σ_unl(e; e_r) = min( σ_load(e), max( lower(e), σ_load(e_r) − E_A (e_r − e) ) ),  e ≤ e_r
/// ```
///
/// `lower` is the reverse-plateau boundary (already capped by the loading curve). The outer
/// `min` is inactive for the preset; it keeps a measured curve whose later slope exceeds
/// `E_A` from unloading above its own loading curve.
#[inline]
pub(crate) fn unloading_stress(load: &Pwl, lower: &Pwl, e_a_mpa: f64, e: f64, e_r: f64) -> f64 {
    let line = load.stress_mpa(e_r) - e_a_mpa * (e_r - e);
    load.stress_mpa(e).min(lower.stress_mpa(e).max(line))
}

/// Merge of the sorted breakpoint streams `knots / scale` inside `(0, 1)`.
struct Breaks<'a> {
    streams: [(&'a [f64], f64); 3],
    pos: [usize; 3],
}

impl Iterator for Breaks<'_> {
    type Item = f64;
    fn next(&mut self) -> Option<f64> {
        let mut best = 1.0;
        for (k, &(knots, scale)) in self.streams.iter().enumerate() {
            while self.pos[k] < knots.len() && knots[self.pos[k]] / scale <= 0.0 {
                self.pos[k] += 1;
            }
            if self.pos[k] < knots.len() {
                best = f64::min(best, knots[self.pos[k]] / scale);
            }
        }
        if best >= 1.0 {
            return None;
        }
        for (k, &(knots, scale)) in self.streams.iter().enumerate() {
            while self.pos[k] < knots.len() && knots[self.pos[k]] / scale <= best {
                self.pos[k] += 1;
            }
        }
        Some(best)
    }
}

/// Moment function of the unloading law for a beam whose outer fibre unloads from
/// `eps_bu` to `eps` (`0 < eps ≤ eps_bu`): `g_unl(ε) = E_eq,unl(ε; ε_bu)·ε` and `dg/dε`.
///
/// Every fibre at relative height `t` (strain `tε`) reversed at `t ε_bu` (strains stay
/// proportional to the distance from the neutral axis), so with Eq. (7):
///
/// ```text
/// E_eq,unl(ε; ε_bu) = 3/ε³ ∫₀^ε σ_unl(e; e ε_bu/ε) e de
/// g_unl(ε)          = 3 ∫₀¹ σ_unl(tε; t ε_bu) t dt
/// dg_unl/dε         = 3 ∫₀¹ (∂σ_unl/∂e)(tε; t ε_bu) t² dt      (ε_bu held fixed)
/// ```
///
/// Every piece of `σ_unl` is linear in `t` between the breakpoints of the three curves and
/// the crossings of the `min`/`max`, so both integrals are evaluated exactly, piece by piece,
/// without allocation.
pub(crate) fn unloading_moment_function(
    load: &Pwl,
    lower: &Pwl,
    e_a_mpa: f64,
    eps: f64,
    eps_bu: f64,
) -> (f64, f64) {
    let breaks = Breaks {
        streams: [
            (load.knots(), eps),
            (lower.knots(), eps),
            (load.knots(), eps_bu),
        ],
        pos: [0; 3],
    };
    // The three candidate stresses at relative height t.
    let a = |t: f64| load.stress_mpa(t * eps);
    let b = |t: f64| lower.stress_mpa(t * eps);
    let c = |t: f64| load.stress_mpa(t * eps_bu) - e_a_mpa * t * (eps_bu - eps);
    let (mut g, mut dg) = (0.0, 0.0);
    let mut t0 = 0.0;
    for t1 in breaks.chain(std::iter::once(1.0)) {
        if t1 <= t0 {
            continue;
        }
        let (a0, a1, b0, b1, c0, c1) = (a(t0), a(t1), b(t0), b(t1), c(t0), c(t1));
        // Crossings of the three lines inside (t0, t1).
        let mut cuts = [t0, t1, t1, t1, t1];
        let mut n = 1;
        for (p0, p1, q0, q1) in [(a0, a1, b0, b1), (a0, a1, c0, c1), (b0, b1, c0, c1)] {
            let (d0, d1) = (p0 - q0, p1 - q1);
            if d0 * d1 < 0.0 {
                cuts[n] = t0 + d0 / (d0 - d1) * (t1 - t0);
                n += 1;
            }
        }
        cuts[n] = t1;
        cuts[1..n].sort_by(f64::total_cmp);
        let lerp = |v0: f64, v1: f64, t: f64| v0 + (v1 - v0) * (t - t0) / (t1 - t0);
        for w in cuts[..=n].windows(2) {
            let (u0, u1) = (w[0], w[1]);
            if u1 <= u0 {
                continue;
            }
            let um = 0.5 * (u0 + u1);
            let (am, bm, cm) = (lerp(a0, a1, um), lerp(b0, b1, um), lerp(c0, c1, um));
            // Active branch and its slope dσ/de; ties go to the unloading pieces so that at
            // ε = ε_bu the derivative is the left one (the notch unloads from there).
            let (f0, f1, slope) = if cm >= bm && cm <= am {
                (lerp(c0, c1, u0), lerp(c0, c1, u1), e_a_mpa)
            } else if bm > cm && bm <= am {
                (
                    lerp(b0, b1, u0),
                    lerp(b0, b1, u1),
                    lower.stress_and_slope(um * eps).1,
                )
            } else {
                (
                    lerp(a0, a1, u0),
                    lerp(a0, a1, u1),
                    load.stress_and_slope(um * eps).1,
                )
            };
            // ∫ f t dt for linear f (Simpson is exact for this quadratic).
            g += (u1 - u0) / 6.0 * (f0 * (2.0 * u0 + u1) + f1 * (u0 + 2.0 * u1));
            dg += slope * (u1 * u1 * u1 - u0 * u0 * u0) / 3.0;
        }
        t0 = t1;
    }
    (3.0 * g, 3.0 * dg)
}
