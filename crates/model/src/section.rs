//! Cross-section of one flexible beam: the annulus cut by the notch plane
//! (Eqs. 11–15 and 47 of the paper; docs/model.md §2).
//!
//! Coordinates: `u` is measured from the tube centre towards the beam side
//! (away from the wire). A notch of depth `g` (from the wire-side outer wall)
//! leaves the material `u ≥ d` with `d = g − R_o` (a wire-EDM cut, `[tube] cut =
//! "planar"`), or the annular sector `|φ| ≤ α`, `α = acos(d/R_o)`, of a laser cut whose
//! faces point at the tube axis (`cut = "on-axis"`, docs/model.md §10 B6).

use std::f64::consts::FRAC_PI_4;

/// How the notches are cut (`[tube] cut`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Cut {
    /// A plane at depth g (wire-EDM; model.md §2).
    #[default]
    Planar,
    /// Radial cut faces (laser pointing at the tube axis): the beam is an annular sector.
    OnAxis,
}

/// Which second moment of area the bending stiffness uses (`[model] section_inertia`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SectionInertia {
    /// About the beam's own centroidal axis (parallel-axis theorem; the default, spec Decision Eq. 15).
    #[default]
    Centroidal,
    /// Eq. (15) as printed: `I_CA = I_Co − I_Ci`.
    PaperEq15,
}

/// How the small-angle branch of Eq. (12) is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SegmentSeries {
    /// Exact Taylor series (agrees with the closed form to ~1e-14 at the switch).
    #[default]
    Exact,
    /// The paper's printed 4-digit fit `0.01143 R⁴ a⁷ (1 − 0.3491 a² + 0.045 a⁴)`.
    PaperFit,
}

/// Area, centroid distance and own centroidal second moment of a circular segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Area `A` \[mm²\].
    pub area_mm2: f64,
    /// Distance of the centroid from the circle centre `C` \[mm\].
    pub centroid_mm: f64,
    /// Second moment about the segment's own centroidal axis `I_C` \[mm⁴\].
    pub inertia_mm4: f64,
}

impl Segment {
    const EMPTY: Segment = Segment {
        area_mm2: 0.0,
        centroid_mm: 0.0,
        inertia_mm4: 0.0,
    };

    /// Circular segment of radius `r_mm` and spanning angle `phi` \[rad\], `0 ≤ φ ≤ 2π`.
    ///
    /// Eq. (14): `A = R² (φ − sin φ) / 2`;
    /// Eq. (11): `C = 4 R sin³(φ/2) / (3 (φ − sin φ))`;
    /// Eq. (12): `I_C`, closed form for `φ/2 ≥ π/4`, series below.
    pub fn new(r_mm: f64, phi: f64, series: SegmentSeries) -> Segment {
        if phi <= 0.0 {
            return Segment::EMPTY;
        }
        let a = 0.5 * phi;
        let r2 = r_mm * r_mm;
        // φ − sin φ cancels for small φ: use its series below φ = 0.1.
        let phi_minus_sin = if phi < 0.1 {
            let p2 = phi * phi;
            phi * p2 / 6.0 * (1.0 - p2 / 20.0 * (1.0 - p2 / 42.0 * (1.0 - p2 / 72.0)))
        } else {
            phi - phi.sin()
        };
        let area_mm2 = 0.5 * r2 * phi_minus_sin;
        let centroid_mm = 4.0 * r_mm * a.sin().powi(3) / (3.0 * phi_minus_sin);
        let inertia_mm4 = r2 * r2 * segment_inertia_factor(a, series);
        Segment {
            area_mm2,
            centroid_mm,
            inertia_mm4,
        }
    }
}

/// Eq. (12) divided by `R⁴`: `I_C / R⁴` as a function of the half angle `a = φ/2`.
///
/// ```text
/// a ≥ π/4:  I_C/R⁴ = ¼ (a − sin a cos a + 2 sin³a cos a − 16 sin⁶a / (9 (a − sin a cos a)))
/// a < π/4:  I_C/R⁴ = ¼ (8/175 a⁷ − 128/7875 a⁹ + 2768/1010625 a¹¹ − …)
/// ```
pub fn segment_inertia_factor(a: f64, series: SegmentSeries) -> f64 {
    if a >= FRAC_PI_4 {
        segment_inertia_closed(a)
    } else {
        match series {
            SegmentSeries::Exact => segment_inertia_series(a),
            SegmentSeries::PaperFit => {
                let a2 = a * a;
                0.01143 * a.powi(7) * (1.0 - 0.3491 * a2 + 0.045 * a2 * a2)
            }
        }
    }
}

/// First branch of Eq. (12) (Roark), divided by `R⁴`.
pub fn segment_inertia_closed(a: f64) -> f64 {
    let (s, c) = a.sin_cos();
    let q = a - s * c;
    0.25 * (q + 2.0 * s.powi(3) * c - 16.0 * s.powi(6) / (9.0 * q))
}

/// Taylor coefficients of `4 I_C / R⁴` in odd powers `a⁷, a⁹, …, a²⁷` (exact rationals,
/// derived symbolically from the closed form; the printed 0.01143 = 8/175/4 is the first).
const SERIES: [f64; 11] = [
    8.0 / 175.0,
    -128.0 / 7875.0,
    2768.0 / 1010625.0,
    -173504.0 / 591215625.0,
    1407256.0 / 62077640625.0,
    -181312.0 / 135297421875.0,
    21778327504.0 / 347384924996484375.0,
    -12466364608.0 / 5210773874947265625.0,
    1374874511632.0 / 18176916200441044921875.0,
    -1641818120192.0 / 817961229019847021484375.0,
    23355590824736.0 / 500159233862429987548828125.0,
];

/// Small-angle branch of Eq. (12), exact series, divided by `R⁴` (error < 1e-15 relative at a = π/4).
pub fn segment_inertia_series(a: f64) -> f64 {
    let a2 = a * a;
    let mut acc = 0.0;
    for c in SERIES.iter().rev() {
        acc = acc * a2 + c;
    }
    0.25 * acc * a.powi(7)
}

/// Everything the model needs of one beam's cross-section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// How the notch is cut.
    pub cut: Cut,
    /// Outer radius `R_o` \[mm\].
    pub outer_radius_mm: f64,
    /// Inner radius `R_i` \[mm\].
    pub inner_radius_mm: f64,
    /// Offset of the cut from the tube centre towards the beam, `d = g − R_o` \[mm\].
    pub offset_mm: f64,
    /// Outer segment (radius `R_o`; empty for an on-axis cut).
    pub outer: Segment,
    /// Inner segment (radius `R_i`), empty when `g ≥ R_o + R_i` or for an on-axis cut.
    pub inner: Segment,
    /// `A_T = A_o − A_i` \[mm²\] (Eq. 14).
    pub area_mm2: f64,
    /// `C_A`: centroid of the beam from the tube centre towards the beam side \[mm\] (Eq. 47).
    pub centroid_mm: f64,
    /// Second moment used for bending \[mm⁴\] (Eq. 15 or its centroidal correction).
    pub inertia_mm4: f64,
    /// Second moment about the tube centre, `I_o − I_i` (Eq. 13) \[mm⁴\].
    pub inertia_centre_mm4: f64,
    /// `l_c = R_o + C_A`: neutral axis to the wire-side tooth extremity \[mm\] (Eq. 23).
    pub l_c_mm: f64,
    /// `y_max = R_o − C_A`: neutral axis to the outer fibre \[mm\] (Eq. 24).
    pub y_max_mm: f64,
}

impl Section {
    /// Section of a tube of radii `r_o_mm > r_i_mm ≥ 0` cut to depth `g_mm`,
    /// `R_o − R_i < g < 2 R_o` (checked by the config validation).
    pub fn new(
        r_o_mm: f64,
        r_i_mm: f64,
        g_mm: f64,
        inertia: SectionInertia,
        series: SegmentSeries,
    ) -> Section {
        let d = g_mm - r_o_mm;
        let phi_o = 2.0 * (d / r_o_mm).clamp(-1.0, 1.0).acos();
        let outer = Segment::new(r_o_mm, phi_o, series);
        let inner = if r_i_mm > 0.0 && d < r_i_mm {
            let phi_i = 2.0 * (d / r_i_mm).clamp(-1.0, 1.0).acos();
            Segment::new(r_i_mm, phi_i, series)
        } else {
            Segment::EMPTY
        };
        let area_mm2 = outer.area_mm2 - inner.area_mm2;
        let centroid_mm =
            (outer.area_mm2 * outer.centroid_mm - inner.area_mm2 * inner.centroid_mm) / area_mm2;
        // Eq. (13): both segments about the tube centre.
        let i_o = outer.inertia_mm4 + outer.area_mm2 * outer.centroid_mm.powi(2);
        let i_i = inner.inertia_mm4 + inner.area_mm2 * inner.centroid_mm.powi(2);
        let inertia_centre_mm4 = i_o - i_i;
        let inertia_mm4 = match inertia {
            SectionInertia::Centroidal => inertia_centre_mm4 - area_mm2 * centroid_mm.powi(2),
            SectionInertia::PaperEq15 => outer.inertia_mm4 - inner.inertia_mm4,
        };
        Section {
            cut: Cut::Planar,
            outer_radius_mm: r_o_mm,
            inner_radius_mm: r_i_mm,
            offset_mm: d,
            outer,
            inner,
            area_mm2,
            centroid_mm,
            inertia_mm4,
            inertia_centre_mm4,
            l_c_mm: r_o_mm + centroid_mm,
            y_max_mm: r_o_mm - centroid_mm,
        }
    }

    /// Section of an on-axis (laser) cut of depth `g_mm`: the annular sector of half-angle
    /// `α = acos((g − R_o)/R_o)` (docs/model.md §10 B6), always with its centroidal second moment.
    ///
    /// ```text
    /// A_T = α (R_o² − R_i²),   C_A = 2 sin α (R_o³ − R_i³) / (3 α (R_o² − R_i²))
    /// I_centre = (R_o⁴ − R_i⁴)/4 · (α + sin α cos α),   I_CA = I_centre − A_T C_A²
    /// ```
    pub fn on_axis(r_o_mm: f64, r_i_mm: f64, g_mm: f64) -> Section {
        let d = g_mm - r_o_mm;
        let alpha = (d / r_o_mm).clamp(-1.0, 1.0).acos();
        let (s, c) = alpha.sin_cos();
        let (r2, r3, r4) = (
            r_o_mm.powi(2) - r_i_mm.powi(2),
            r_o_mm.powi(3) - r_i_mm.powi(3),
            r_o_mm.powi(4) - r_i_mm.powi(4),
        );
        let area_mm2 = alpha * r2;
        let centroid_mm = 2.0 * s * r3 / (3.0 * alpha * r2);
        let inertia_centre_mm4 = 0.25 * r4 * (alpha + s * c);
        Section {
            cut: Cut::OnAxis,
            outer_radius_mm: r_o_mm,
            inner_radius_mm: r_i_mm,
            offset_mm: d,
            outer: Segment::EMPTY,
            inner: Segment::EMPTY,
            area_mm2,
            centroid_mm,
            inertia_mm4: inertia_centre_mm4 - area_mm2 * centroid_mm.powi(2),
            inertia_centre_mm4,
            l_c_mm: r_o_mm + centroid_mm,
            y_max_mm: r_o_mm - centroid_mm,
        }
    }

    /// Section of either cut (see [`Section::new`], [`Section::on_axis`]).
    pub fn of_cut(
        cut: Cut,
        r_o_mm: f64,
        r_i_mm: f64,
        g_mm: f64,
        inertia: SectionInertia,
        series: SegmentSeries,
    ) -> Section {
        match cut {
            Cut::Planar => Section::new(r_o_mm, r_i_mm, g_mm, inertia, series),
            Cut::OnAxis => Section::on_axis(r_o_mm, r_i_mm, g_mm),
        }
    }

    /// Half-angle of an on-axis sector, `α = acos(d/R_o)` \[rad\].
    pub fn half_angle_rad(&self) -> f64 {
        (self.offset_mm / self.outer_radius_mm)
            .clamp(-1.0, 1.0)
            .acos()
    }

    /// Smallest `u` of the section: the cut face `d` of a planar cut; for an on-axis
    /// sector the lower of its corners, `min(R_i, R_o) cos α` \[mm\].
    pub fn u_min_mm(&self) -> f64 {
        match self.cut {
            Cut::Planar => self.offset_mm,
            Cut::OnAxis => {
                let c = self.offset_mm / self.outer_radius_mm;
                if c >= 0.0 {
                    self.inner_radius_mm * c
                } else {
                    self.offset_mm
                }
            }
        }
    }

    /// Strain of the outer fibre when the notch closes: `ε_close = y_max / l_c`
    /// (κ = 1/l_c at closure, Eq. 28).
    pub fn closure_strain(&self) -> f64 {
        self.y_max_mm / self.l_c_mm
    }
}

/// Eq. (46): second moment of the full annulus (a tooth) about the beam centroid `C_A`.
///
/// ```text
/// I_C,tooth = π/4 (R_o⁴ − R_i⁴) + π (R_o² − R_i²) C_A²
/// ```
#[cfg(test)]
pub fn tooth_inertia_mm4(r_o_mm: f64, r_i_mm: f64, centroid_mm: f64) -> f64 {
    use std::f64::consts::PI;
    PI / 4.0 * (r_o_mm.powi(4) - r_i_mm.powi(4))
        + PI * (r_o_mm.powi(2) - r_i_mm.powi(2)) * centroid_mm.powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sec(od: f64, id: f64, g: f64, inertia: SectionInertia) -> Section {
        Section::new(od / 2.0, id / 2.0, g, inertia, SegmentSeries::Exact)
    }

    /// docs/model.md §2 reference values (OD 2.3, ID 1.8, g = 2.0).
    #[test]
    fn reference_values_of_the_spec() {
        let s = sec(2.3, 1.8, 2.0, SectionInertia::Centroidal);
        assert!((s.area_mm2 - 0.29911).abs() < 5e-6, "{}", s.area_mm2);
        assert!((s.centroid_mm - 0.97818).abs() < 5e-6, "{}", s.centroid_mm);
        assert!((s.inertia_mm4 - 0.00176).abs() < 5e-6, "{}", s.inertia_mm4);
        assert!((s.l_c_mm - 2.12818).abs() < 5e-6, "{}", s.l_c_mm);
        let tooth = tooth_inertia_mm4(1.15, 0.9, s.centroid_mm);
        assert!((tooth - 2.399).abs() < 5e-4, "{tooth}");
        // Appendix: "0.29 mm⁴" is the moment about the tube centre.
        assert!((s.inertia_centre_mm4 - 0.29).abs() < 0.005);
    }

    /// docs/model.md §2: OD 2.3, ID 2.0, g = 1.94: printed Eq. (15) 0.00319 vs centroidal 0.00204 mm⁴.
    #[test]
    fn printed_eq15_differs_for_annular_beams() {
        let c = sec(2.3, 2.0, 1.94, SectionInertia::Centroidal);
        let p = sec(2.3, 2.0, 1.94, SectionInertia::PaperEq15);
        assert!((c.inertia_mm4 - 0.00204).abs() < 5e-6, "{}", c.inertia_mm4);
        assert!((p.inertia_mm4 - 0.00319).abs() < 5e-6, "{}", p.inertia_mm4);
        // The tooth of the second tube: 1.6 mm⁴ (Appendix A.2), 0.21 mm⁴ about the centre.
        let s2 = sec(2.3, 2.0, 2.0, SectionInertia::Centroidal);
        assert!((tooth_inertia_mm4(1.15, 1.0, s2.centroid_mm) - 1.6).abs() < 0.05);
        assert!((s2.inertia_centre_mm4 - 0.21).abs() < 0.005);
    }

    /// For a solid segment (g ≥ R_o + R_i) both forms agree.
    #[test]
    fn solid_segment_forms_agree() {
        let c = sec(2.3, 2.0, 2.2, SectionInertia::Centroidal);
        let p = sec(2.3, 2.0, 2.2, SectionInertia::PaperEq15);
        assert_eq!(c.inner.area_mm2, 0.0);
        assert_relative_eq!(c.inertia_mm4, p.inertia_mm4, max_relative = 1e-12);
    }

    /// The two branches of Eq. (12) agree to 1e-9 relative at the switch a = π/4.
    #[test]
    fn eq12_branches_agree_at_the_switch() {
        let a = FRAC_PI_4;
        let closed = segment_inertia_closed(a);
        let series = segment_inertia_series(a);
        assert!(
            ((closed - series) / closed).abs() < 1e-9,
            "{closed} {series}"
        );
        // The printed fit is about 1.9e-4 off there.
        let fit = segment_inertia_factor(a * (1.0 - 1e-15), SegmentSeries::PaperFit);
        let rel = ((fit - closed) / closed).abs();
        assert!(rel > 1e-4 && rel < 3e-4, "{rel}");
        // And the series stays accurate over the whole branch where the closed form is still usable.
        for k in 1..=20 {
            let a = 0.3 + 0.485 * k as f64 / 20.0;
            let c = segment_inertia_closed(a);
            let s = segment_inertia_series(a);
            assert!(((c - s) / c).abs() < 1e-8, "a={a}: {c} {s}");
        }
    }

    /// Independent cross-check: integrate the section numerically on a fine polar grid.
    fn numeric(od: f64, id: f64, g: f64) -> (f64, f64, f64) {
        let (r_o, r_i) = (od / 2.0, id / 2.0);
        let d = g - r_o;
        // Midpoint rule over u (towards the beam) with the exact chord width in z.
        let n = 400_000;
        let (mut a, mut m1, mut m2) = (0.0, 0.0, 0.0);
        let du = (r_o - d) / n as f64;
        for k in 0..n {
            let u = d + (k as f64 + 0.5) * du;
            let w_o = 2.0 * (r_o * r_o - u * u).max(0.0).sqrt();
            let w_i = if u.abs() < r_i {
                2.0 * (r_i * r_i - u * u).sqrt()
            } else {
                0.0
            };
            let w = (w_o - w_i) * du;
            a += w;
            m1 += w * u;
            m2 += w * u * u;
        }
        let c = m1 / a;
        (a, c, m2 - a * c * c)
    }

    #[test]
    fn closed_forms_match_numerical_integration() {
        for &(od, id, g) in &[
            (2.3, 1.8, 2.0),
            (2.3, 1.8, 2.14),
            (2.3, 2.0, 1.94),
            (2.3, 2.0, 2.15),
            (2.3, 2.0, 2.25),
            (2.3, 2.0, 1.2),
            (2.3, 2.0, 0.2),
            (1.0, 0.5, 0.9),
        ] {
            let s = sec(od, id, g, SectionInertia::Centroidal);
            let (a, c, i) = numeric(od, id, g);
            assert_relative_eq!(s.area_mm2, a, max_relative = 1e-4);
            assert_relative_eq!(s.centroid_mm, c, max_relative = 1e-4, epsilon = 1e-6);
            assert_relative_eq!(s.inertia_mm4, i, max_relative = 1e-3);
        }
    }

    /// Independent cross-check of the sector closed forms: Gauss–Legendre in r and φ
    /// (the integrands are polynomials in r and trigonometric in φ), to 1e-9 relative.
    #[test]
    fn on_axis_closed_forms_match_polar_integration() {
        fn gauss(n: usize) -> Vec<(f64, f64)> {
            // Nodes and weights on [−1, 1] by Newton on the Legendre polynomial.
            (1..=n)
                .map(|i| {
                    let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
                    let mut dp = 0.0;
                    for _ in 0..100 {
                        let (mut p0, mut p1) = (1.0, x);
                        for k in 2..=n {
                            let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                            p0 = p1;
                            p1 = p2;
                        }
                        dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                        let dx = p1 / dp;
                        x -= dx;
                        if dx.abs() < 1e-16 {
                            break;
                        }
                    }
                    (x, 2.0 / ((1.0 - x * x) * dp * dp))
                })
                .collect()
        }
        let g = gauss(40);
        for &(od, id, depth) in &[
            (1.62, 1.4, 1.3),
            (1.62, 1.4, 0.9),
            (1.62, 1.4, 1.6),
            (2.3, 1.8, 2.0),
            (2.3, 2.0, 0.5),
            (2.3, 2.0, 1.15),
        ] {
            let (r_o, r_i) = (od / 2.0, id / 2.0);
            let s = Section::on_axis(r_o, r_i, depth);
            let alpha = s.half_angle_rad();
            let (mut a, mut m1, mut m2) = (0.0, 0.0, 0.0);
            for &(xr, wr) in &g {
                let r = 0.5 * (r_o + r_i) + 0.5 * (r_o - r_i) * xr;
                for &(xp, wp) in &g {
                    let phi = alpha * xp;
                    let w = wr * 0.5 * (r_o - r_i) * wp * alpha * r;
                    let u = r * phi.cos();
                    a += w;
                    m1 += w * u;
                    m2 += w * u * u;
                }
            }
            let c = m1 / a;
            assert_relative_eq!(s.area_mm2, a, max_relative = 1e-9);
            assert_relative_eq!(s.centroid_mm, c, max_relative = 1e-9);
            assert_relative_eq!(s.inertia_mm4, m2 - a * c * c, max_relative = 1e-9);
            assert_relative_eq!(s.l_c_mm, r_o + c, max_relative = 1e-12);
            // Past the centre (d > 0) the planar beam lies inside the sector; short of it
            // (d < 0) the planar chord leaves more of the inner wall; at d = 0 both are the
            // half annulus.
            let p = sec(od, id, depth, SectionInertia::Centroidal);
            let d = depth - r_o;
            if d.abs() < 1e-12 {
                assert_relative_eq!(s.area_mm2, p.area_mm2, max_relative = 1e-9);
            } else {
                assert_eq!(s.area_mm2 > p.area_mm2, d > 0.0, "{od} {id} {depth}");
            }
        }
    }

    #[test]
    fn closure_strain_is_geometry() {
        let s = sec(2.3, 1.8, 2.0, SectionInertia::Centroidal);
        assert_relative_eq!(
            s.closure_strain(),
            (1.15 - 0.97818) / 2.12818,
            max_relative = 1e-4
        );
    }
}
