//! The beam section as chord widths `b(u)` and their exact moments
//! `∫ u^k b(u) du` (k = 0, 1, 2) over any slice `[a, b]`, for the fiber integrals of
//! docs/model.md §10 B1 and B6.
//!
//! - Planar cut (model.md §2): `b(u) = 2(√(R_o² − u²) − √(max(R_i² − u², 0)))`, `d ≤ u ≤ R_o`.
//! - On-axis cut (B6): the annular sector `R_i ≤ r ≤ R_o`, `|φ| ≤ α`, sliced at
//!   `u = r cos φ`: between the circles and the radial faces `z = ±u tan α`.
//!
//! The circle terms are integrated in the angle `ψ = acos(u/R)`
//! (`u = R cos ψ`, `√(R² − u²) = R sin ψ`), where they are trigonometric polynomials:
//!
//! ```text
//! ∫ √(R²−u²) du    = R² [ (2ψ − sin 2ψ)/4 ]
//! ∫ u √(R²−u²) du  = R³ [ sin³ψ / 3 ]
//! ∫ u² √(R²−u²) du = R⁴ [ (4ψ − sin 4ψ)/32 ]      (ψ decreasing as u grows)
//! ```

use crate::section::{Cut, Section};

/// Moments `[∫ b du, ∫ u b du, ∫ u² b du]` of a slice \[mm², mm³, mm⁴\].
pub(crate) type Moments = [f64; 3];

/// `x − sin x` without cancellation for small x.
fn x_minus_sin(x: f64) -> f64 {
    if x.abs() < 0.1 {
        let x2 = x * x;
        x * x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0)))
    } else {
        x - x.sin()
    }
}

/// An antiderivative in u of `u^k √(R² − u²)`: `F_k(u) = −R^{k+2} G_k(acos(u/R))`, with
/// `sin 2ψ = 2 cos ψ sin ψ`, `sin 4ψ = 2 sin 2ψ cos 2ψ` from `cos ψ = u/R`,
/// `sin ψ = √(R² − u²)/R` (one `acos` per point), and `x − sin x` by its series for small x.
fn circle_antiderivative(r: f64, u: f64) -> Moments {
    let c = (u / r).clamp(-1.0, 1.0);
    let psi = c.acos();
    let s = ((r - u).max(0.0) * (r + u).max(0.0)).sqrt() / r;
    let (s2, c2) = (2.0 * s * c, c * c - s * s);
    let s4 = 2.0 * s2 * c2;
    let x_minus = |x: f64, sin_x: f64| if x < 0.1 { x_minus_sin(x) } else { x - sin_x };
    let r2 = r * r;
    [
        -r2 * x_minus(2.0 * psi, s2) / 4.0,
        -r2 * r * s * s * s / 3.0,
        -r2 * r2 * x_minus(4.0 * psi, s4) / 32.0,
    ]
}

/// An antiderivative in u of `u^k · u`.
fn linear_antiderivative(u: f64) -> Moments {
    let u2 = u * u;
    [u2 / 2.0, u2 * u / 3.0, u2 * u2 / 4.0]
}

/// One term of the chord width over `[lo, hi]`: `factor · √(R² − u²)` or `factor · u`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    /// The circle's radius, or 0 for a radial face (`u tan α`).
    radius: f64,
    factor: f64,
    lo: f64,
    hi: f64,
    /// The antiderivative at `lo`.
    at_lo: Moments,
}

impl Term {
    fn new(radius: f64, factor: f64, lo: f64, hi: f64) -> Term {
        let mut t = Term {
            radius,
            factor,
            lo,
            hi,
            at_lo: [0.0; 3],
        };
        t.at_lo = t.antiderivative(lo);
        t
    }

    #[inline]
    fn antiderivative(&self, u: f64) -> Moments {
        if self.radius > 0.0 {
            circle_antiderivative(self.radius, u)
        } else {
            linear_antiderivative(u)
        }
    }

    /// `factor · ∫_lo^{min(u, hi)} u^k w(u) du` (0 below lo).
    #[inline]
    fn add_up_to(&self, u: f64, acc: &mut Moments) {
        if u <= self.lo {
            return;
        }
        let f = self.antiderivative(u.min(self.hi));
        for k in 0..3 {
            acc[k] += self.factor * (f[k] - self.at_lo[k]);
        }
    }
}

/// The section of one beam, for fiber integrals.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FiberSection {
    r_o: f64,
    /// Smallest u of the section.
    u_min: f64,
    /// The width `b(u)` as a sum of terms, each over its own range.
    terms: Vec<Term>,
}

impl FiberSection {
    /// The fiber geometry of a section.
    pub(crate) fn of(s: &Section) -> FiberSection {
        let alpha = s.half_angle_rad();
        let (r_o, r_i, d) = (s.outer_radius_mm, s.inner_radius_mm, s.offset_mm);
        let u_min = s.u_min_mm();
        let t = alpha.tan();
        let c = d / r_o;
        let mut terms = Vec::with_capacity(3);
        match s.cut {
            Cut::Planar => {
                terms.push(Term::new(r_o, 2.0, d, r_o));
                if d < r_i {
                    terms.push(Term::new(r_i, -2.0, d.max(-r_i), r_i));
                }
            }
            Cut::OnAxis if c >= 0.0 => {
                // Upper edge: the face u tan α below R_o cos α, the outer circle above;
                // lower edge: the inner circle up to R_i.
                if r_o * c > u_min {
                    terms.push(Term::new(0.0, 2.0 * t, u_min, r_o * c));
                }
                terms.push(Term::new(r_o, 2.0, r_o * c, r_o));
                terms.push(Term::new(r_i, -2.0, u_min, r_i));
            }
            Cut::OnAxis => {
                // Upper edge: the outer circle; lower edge: the face u tan α (> 0 for
                // u < 0) below R_i cos α, the inner circle from there to R_i.
                terms.push(Term::new(r_o, 2.0, u_min, r_o));
                if r_i * c > u_min {
                    terms.push(Term::new(0.0, -2.0 * t, u_min, r_i * c));
                }
                terms.push(Term::new(r_i, -2.0, r_i * c, r_i));
            }
        }
        FiberSection { r_o, u_min, terms }
    }

    /// `[∫_{u_min}^{u} u^k b(u) du]`, k = 0, 1, 2: the moments of the section below u.
    #[inline]
    pub(crate) fn cumulative(&self, u: f64) -> Moments {
        let mut m = [0.0; 3];
        for t in &self.terms {
            t.add_up_to(u, &mut m);
        }
        m
    }

    /// `[u_min, R_o]`: where the section has material.
    pub(crate) fn range(&self) -> (f64, f64) {
        (self.u_min, self.r_o)
    }

    /// `[∫_a^b u^k b(u) du]`, k = 0, 1, 2, over the slice `[a, b]` (clipped to the section).
    pub(crate) fn moments(&self, a: f64, b: f64) -> Moments {
        if b <= a {
            return [0.0; 3];
        }
        let (fa, fb) = (self.cumulative(a), self.cumulative(b));
        [fb[0] - fa[0], fb[1] - fa[1], fb[2] - fa[2]]
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::section::{SectionInertia, SegmentSeries};
    use approx::assert_relative_eq;

    /// Chord width `b(u)` of a section \[mm\], written out from its definition
    /// (independent of the terms the integrals use).
    pub(crate) fn width(s: &Section, u: f64) -> f64 {
        let (r_o, r_i, d) = (s.outer_radius_mm, s.inner_radius_mm, s.offset_mm);
        if u < s.u_min_mm() || u > r_o {
            return 0.0;
        }
        let root = |r: f64| (r * r - u * u).max(0.0).sqrt();
        let inner = if u.abs() < r_i { root(r_i) } else { 0.0 };
        match s.cut {
            Cut::Planar => 2.0 * (root(r_o) - inner),
            Cut::OnAxis => {
                // Points (u, z) of the annulus with |atan2(z, u)| ≤ α.
                let alpha = s.half_angle_rad();
                let t = alpha.tan();
                let (upper, lower) = if d >= 0.0 {
                    (root(r_o).min(u * t), inner)
                } else {
                    (root(r_o), inner.max(if u < 0.0 { u * t } else { 0.0 }))
                };
                2.0 * (upper - lower).max(0.0)
            }
        }
    }

    /// Planar and on-axis sections: thin solid segments, annular beams, half tubes and
    /// shallow cuts, in the paper's tubes and a 1.62/1.4 mm one.
    pub(crate) fn sections() -> Vec<Section> {
        let mut v = Vec::new();
        for &(od, id, g) in &[
            (2.3, 1.8, 2.0),
            (2.3, 2.0, 1.94),
            (2.3, 2.0, 2.2),
            (2.3, 2.0, 1.0),
            (2.3, 2.0, 0.5),
            (1.62, 1.4, 1.45),
            (1.62, 1.4, 1.2),
            (1.62, 1.4, 0.4),
        ] {
            let (r_o, r_i) = (od / 2.0, id / 2.0);
            v.push(Section::new(
                r_o,
                r_i,
                g,
                SectionInertia::Centroidal,
                SegmentSeries::Exact,
            ));
            v.push(Section::on_axis(r_o, r_i, g));
        }
        v
    }

    /// The moments reproduce the section's closed forms (A_T, C_A, I_CA), planar and
    /// on-axis, to 1e-12.
    #[test]
    fn moments_reproduce_the_closed_forms() {
        for s in sections() {
            let f = FiberSection::of(&s);
            let (lo, hi) = f.range();
            let [a, m1, m2] = f.moments(lo, hi);
            assert_relative_eq!(a, s.area_mm2, max_relative = 1e-12);
            assert_relative_eq!(m1 / a, s.centroid_mm, max_relative = 1e-12);
            assert_relative_eq!(m2 - m1 * m1 / a, s.inertia_mm4, max_relative = 1e-10);
        }
    }

    /// Slices add up, and each agrees with a midpoint sum of the chord width.
    #[test]
    fn slices_agree_with_a_strip_sum_of_the_width() {
        for s in sections() {
            let f = FiberSection::of(&s);
            let (lo, hi) = f.range();
            let cuts: Vec<f64> = (0..=7)
                .map(|k| lo + (hi - lo) * (k as f64 / 7.0).powf(1.3))
                .collect();
            let mut total = [0.0; 3];
            for w in cuts.windows(2) {
                let m = f.moments(w[0], w[1]);
                let n = 20_000;
                let du = (w[1] - w[0]) / n as f64;
                let mut q = [0.0; 3];
                for i in 0..n {
                    let u = w[0] + (i as f64 + 0.5) * du;
                    let b = width(&s, u) * du;
                    q[0] += b;
                    q[1] += b * u;
                    q[2] += b * u * u;
                }
                for k in 0..3 {
                    assert!(
                        (m[k] - q[k]).abs()
                            <= 2e-6 * (q[0].abs() * hi.abs().powi(k as i32)).max(1e-12),
                        "{:?} slice {w:?} k={k}: {} vs {}",
                        s.cut,
                        m[k],
                        q[k]
                    );
                    total[k] += m[k];
                }
            }
            let whole = f.moments(lo, hi);
            for k in 0..3 {
                assert_relative_eq!(total[k], whole[k], max_relative = 1e-12, epsilon = 1e-15);
            }
        }
    }
}
