//! Piecewise-linear stress–strain curves and the exact integrals the equivalent
//! modulus needs.

/// A continuous piecewise-linear curve `σ(ε)` for `ε ≥ 0`, through `(0, σ_0)` and the
/// given knots, continued beyond the last knot with `tail_slope_mpa`. Negative strains
/// use the odd extension `σ(−ε) = −σ(ε)` (tension/compression symmetry, paper Sec. 2.1.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Pwl {
    strain: Vec<f64>,
    stress_mpa: Vec<f64>,
    tail_slope_mpa: f64,
    /// Slope of every segment (the last one is the tail).
    slopes: Vec<f64>,
    /// `∫₀^{ε_k} σ(e) e de` at every knot.
    moment_integral: Vec<f64>,
}

impl Pwl {
    /// Curve through `points` (strictly increasing strain, the first at strain 0) and a
    /// straight continuation of slope `tail_slope_mpa` beyond the last point.
    /// The caller validates the points; see `material::csv` for user input.
    pub(crate) fn new(points: &[(f64, f64)], tail_slope_mpa: f64) -> Pwl {
        debug_assert!(points.len() >= 2 && points[0].0 == 0.0);
        let strain: Vec<f64> = points.iter().map(|p| p.0).collect();
        let stress_mpa: Vec<f64> = points.iter().map(|p| p.1).collect();
        let mut moment_integral = Vec::with_capacity(points.len());
        moment_integral.push(0.0);
        for k in 1..points.len() {
            let prev = moment_integral[k - 1];
            let slope = (stress_mpa[k] - stress_mpa[k - 1]) / (strain[k] - strain[k - 1]);
            moment_integral.push(
                prev + segment_moment_integral(strain[k - 1], stress_mpa[k - 1], slope, strain[k]),
            );
        }
        let mut slopes: Vec<f64> = strain
            .windows(2)
            .zip(stress_mpa.windows(2))
            .map(|(e, s)| (s[1] - s[0]) / (e[1] - e[0]))
            .collect();
        slopes.push(tail_slope_mpa);
        Pwl {
            strain,
            stress_mpa,
            tail_slope_mpa,
            slopes,
            moment_integral,
        }
    }

    /// The knots `(ε_k, σ_k)`.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.strain
            .iter()
            .copied()
            .zip(self.stress_mpa.iter().copied())
    }

    /// Strains of the knots (ascending, the first is 0).
    pub fn knots(&self) -> &[f64] {
        &self.strain
    }

    /// Slope beyond the last knot \[MPa\].
    pub fn tail_slope_mpa(&self) -> f64 {
        self.tail_slope_mpa
    }

    /// Slope of the first segment \[MPa\] (the initial modulus).
    pub fn initial_slope_mpa(&self) -> f64 {
        self.slopes[0]
    }

    /// Same curve with every stress multiplied by `factor`.
    pub(crate) fn scaled(&self, factor: f64) -> Pwl {
        let pts: Vec<(f64, f64)> = self.points().map(|(e, s)| (e, s * factor)).collect();
        Pwl::new(&pts, self.tail_slope_mpa * factor)
    }

    /// Same curve stretched by `factor` in strain and stress: `σ'(e) = f σ(e / f)`
    /// (the knots `(ε, σ) → (f ε, f σ)`; every slope unchanged).
    pub(crate) fn stretched(&self, factor: f64) -> Pwl {
        let pts: Vec<(f64, f64)> = self
            .points()
            .map(|(e, s)| (e * factor, s * factor))
            .collect();
        Pwl::new(&pts, self.tail_slope_mpa)
    }

    /// Index of the segment holding `e ≥ 0`: `k` such that `ε_k ≤ e < ε_{k+1}`,
    /// `len − 1` for the tail.
    #[inline]
    fn segment(&self, e: f64) -> usize {
        // partition_point: first knot > e.
        self.strain.partition_point(|&k| k <= e).saturating_sub(1)
    }

    /// `(σ(e), dσ/de)` for `e ≥ 0` \[MPa\].
    #[inline]
    pub fn stress_and_slope(&self, e: f64) -> (f64, f64) {
        let k = self.segment(e);
        let slope = self.slope_of(k);
        (self.stress_mpa[k] + slope * (e - self.strain[k]), slope)
    }

    #[inline]
    fn slope_of(&self, k: usize) -> f64 {
        self.slopes[k]
    }

    /// `σ(e)` \[MPa\], odd in `e`.
    #[inline]
    pub fn stress_mpa(&self, e: f64) -> f64 {
        if e < 0.0 {
            -self.stress_and_slope(-e).0
        } else {
            self.stress_and_slope(e).0
        }
    }

    /// `J(e) = ∫₀^e σ(x) x dx` for `e ≥ 0` (exact for the piecewise-linear curve).
    #[inline]
    pub fn moment_integral(&self, e: f64) -> f64 {
        let k = self.segment(e);
        let (sk, slope) = (self.stress_mpa[k], self.slope_of(k));
        let ek = self.strain[k];
        self.moment_integral[k] + segment_moment_integral(ek, sk, slope, e)
    }

    /// The moment function of Eqs. (7) and (24), `g(ε) = E_eq(ε)·ε = 3 J(ε)/ε²`,
    /// and its derivative `g'(ε) = (3σ(ε) − 2 g(ε))/ε`; odd in ε.
    ///
    /// The bending moment of a beam is `M = g(ε_max) · I / y_max`.
    #[inline]
    pub fn moment_function(&self, eps: f64) -> (f64, f64) {
        let a = eps.abs();
        // Below this strain the first segment is exact and the quotient is avoided.
        if a <= self.strain[1] && self.stress_mpa[0] == 0.0 {
            let k = self.initial_slope_mpa();
            return (k * eps, k);
        }
        let j = self.moment_integral(a);
        let inv = 1.0 / a;
        let g = 3.0 * j * inv * inv;
        let (s, _) = self.stress_and_slope(a);
        let dg = (3.0 * s - 2.0 * g) * inv;
        (g.copysign(eps), dg)
    }

    /// Eq. (7): `E_eq(ε) = 3/ε³ ∫₀^ε σ(e) e de`; `E_eq(0)` is the initial slope.
    pub fn equivalent_modulus_mpa(&self, eps: f64) -> f64 {
        if eps == 0.0 {
            return self.initial_slope_mpa();
        }
        self.moment_function(eps).0 / eps
    }

    /// Pointwise minimum of two curves (a continuous piecewise-linear curve again).
    pub(crate) fn pointwise_min(&self, other: &Pwl) -> Pwl {
        let mut knots: Vec<f64> = self
            .strain
            .iter()
            .chain(other.strain.iter())
            .copied()
            .collect();
        knots.sort_by(f64::total_cmp);
        knots.dedup();
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(2 * knots.len());
        let val = |e: f64| self.stress_mpa(e).min(other.stress_mpa(e));
        for w in knots.windows(2) {
            let (e0, e1) = (w[0], w[1]);
            pts.push((e0, val(e0)));
            let d0 = self.stress_mpa(e0) - other.stress_mpa(e0);
            let d1 = self.stress_mpa(e1) - other.stress_mpa(e1);
            if d0 * d1 < 0.0 {
                let ex = e0 + d0 / (d0 - d1) * (e1 - e0);
                pts.push((ex, val(ex)));
            }
        }
        let last = *knots.last().unwrap_or(&0.0);
        pts.push((last, val(last)));
        // Beyond the last knot both are straight: they may cross once more.
        let (sa, sb) = (self.tail_slope_mpa, other.tail_slope_mpa);
        let d = self.stress_mpa(last) - other.stress_mpa(last);
        let tail = if d < 0.0 {
            if sa > sb {
                let ex = last + d / (sb - sa);
                pts.push((ex, self.stress_mpa(ex)));
                sb
            } else {
                sa
            }
        } else if d > 0.0 {
            if sb > sa {
                let ex = last + d / (sb - sa);
                pts.push((ex, other.stress_mpa(ex)));
                sa
            } else {
                sb
            }
        } else {
            sa.min(sb)
        };
        pts.dedup_by(|a, b| a.0 == b.0);
        Pwl::new(&pts, tail)
    }
}

/// `∫_{e0}^{e} σ(x) x dx` on the straight line `σ = s0 + slope (x − e0)`.
#[inline]
fn segment_moment_integral(e0: f64, s0: f64, slope: f64, e: f64) -> f64 {
    let c = s0 - slope * e0;
    // ∫ (c + k x) x dx = c (e² − e0²)/2 + k (e³ − e0³)/3, written to avoid cancellation.
    let de = e - e0;
    let sum = e + e0;
    c * de * sum / 2.0 + slope * de * (e * e + e * e0 + e0 * e0) / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn curve() -> Pwl {
        Pwl::new(&[(0.0, 0.0), (0.01, 400.0), (0.05, 450.0)], 8000.0)
    }

    #[test]
    fn stress_interpolates_and_extends() {
        let c = curve();
        assert_relative_eq!(c.stress_mpa(0.005), 200.0);
        assert_relative_eq!(c.stress_mpa(0.03), 425.0);
        assert_relative_eq!(c.stress_mpa(0.06), 450.0 + 80.0);
        assert_relative_eq!(c.stress_mpa(-0.005), -200.0);
    }

    #[test]
    fn moment_integral_matches_quadrature() {
        let c = curve();
        for &e in &[0.003, 0.01, 0.02, 0.05, 0.08] {
            let n = 200_000;
            let h = e / n as f64;
            let q: f64 = (0..n)
                .map(|k| {
                    let x = (k as f64 + 0.5) * h;
                    c.stress_mpa(x) * x * h
                })
                .sum();
            assert_relative_eq!(c.moment_integral(e), q, max_relative = 1e-8);
        }
    }

    #[test]
    fn moment_function_derivative_matches_finite_differences() {
        let c = curve();
        for &e in &[0.002, 0.011, 0.03, 0.07] {
            let h = 1e-7;
            let fd = (c.moment_function(e + h).0 - c.moment_function(e - h).0) / (2.0 * h);
            assert_relative_eq!(c.moment_function(e).1, fd, max_relative = 1e-6);
        }
    }

    #[test]
    fn pointwise_min_takes_the_lower_curve_everywhere() {
        let a = curve();
        let b = Pwl::new(&[(0.0, 0.0), (0.02, 300.0)], 2000.0);
        let m = a.pointwise_min(&b);
        for k in 0..200 {
            let e = k as f64 * 0.0007;
            assert_relative_eq!(
                m.stress_mpa(e),
                a.stress_mpa(e).min(b.stress_mpa(e)),
                epsilon = 1e-9
            );
        }
    }
}
