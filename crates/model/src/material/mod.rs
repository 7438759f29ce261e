//! Materials and their equivalent modulus (Eqs. 1–10, 24; docs/model.md §3).
//!
//! A material is a loading stress–strain curve (piecewise linear, MPa) and, for
//! superelastic materials with hysteresis, a lower (reverse-plateau) boundary from which
//! the unloading law is built. The beam law needs only the moment function
//! `g(ε) = E_eq(ε)·ε` and its derivative, evaluated exactly.

mod csv;
mod curve;
mod unloading;

pub use self::csv::{CurveData, csv_cause, csv_reader, parse_curve_csv, read_curve_csv};
pub use curve::Pwl;

/// Name of the built-in superelastic preset.
pub const PRESET_NITI_ANNEALED: &str = "niti-annealed";

/// Names of every built-in preset.
pub const PRESETS: &[&str] = &[PRESET_NITI_ANNEALED];

/// What kind of material law this is.
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialKind {
    /// Linear elastic, `σ = E ε`.
    Linear,
    /// Superelastic: a preset or a measured curve.
    Superelastic,
}

/// A validated material law.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    kind: MaterialKind,
    /// Human-readable origin: `linear E=…`, the preset name or the curve file.
    source: String,
    load: Pwl,
    /// Lower boundary of the unloading law, `min(σ_load, lower curve)`; `None` when the
    /// material has no unloading branch (linear, or a measured curve without one).
    lower: Option<Pwl>,
    /// Austenite (initial) modulus used by the unloading lines \[MPa\].
    e_a_mpa: f64,
}

impl Material {
    /// Linear elastic material of Young's modulus `e_mpa` (> 0).
    pub fn linear(e_mpa: f64) -> Material {
        Material {
            kind: MaterialKind::Linear,
            source: format!("linear E={e_mpa} MPa"),
            load: Pwl::new(&[(0.0, 0.0), (0.01, 0.01 * e_mpa)], e_mpa),
            lower: None,
            e_a_mpa: e_mpa,
        }
    }

    /// The preset `niti-annealed` (docs/model.md §3), every stress times `plateau_scale`.
    ///
    /// Loading: (0, 0) → (0.012353, 420) → (0.065, 470), then slope E_M = 10 000 MPa.
    /// Reverse plateau: the line through (0.0052941, 180) and (0.060, 230), extended
    /// linearly above; below the austenite line E_A ε (taken as `min` with the loading curve).
    pub fn niti_annealed(plateau_scale: f64) -> Material {
        let load = Pwl::new(&[(0.0, 0.0), (0.012353, 420.0), (0.065, 470.0)], 10_000.0);
        let k = (230.0 - 180.0) / (0.060 - 0.0052941);
        // The lower line, continued down to strain 0; the loading curve caps it below 0.53 %.
        let line = Pwl::new(
            &[
                (0.0, 180.0 - k * 0.0052941),
                (0.0052941, 180.0),
                (0.060, 230.0),
            ],
            k,
        );
        Material::superelastic(
            PRESET_NITI_ANNEALED.to_string(),
            load,
            Some(line),
            plateau_scale,
        )
    }

    /// The preset `niti-annealed` at a temperature whose plateaus lie `delta_mpa` above
    /// those of the reference temperature (docs/model.md §10 B2): every point of the
    /// transformation plateaus (the loading plateau's start and end, the lower line) moves
    /// by `Δ` along the austenite line, `(ε, σ) → (ε + Δ/E_A, σ + Δ)`, after the stresses
    /// are scaled by `plateau_scale`; the austenite line, `E_A` (the scaled curve's initial
    /// slope) and `E_M` are unchanged. `Δ = 0` is exactly [`Material::niti_annealed`].
    ///
    /// `Δ` must keep the start of the lower plateau at positive strain and stress
    /// ([`Material::niti_annealed_lower_start`]): below it the alloy is not superelastic at
    /// that temperature (the caller checks).
    pub fn niti_annealed_at(plateau_scale: f64, delta_mpa: f64) -> Material {
        if delta_mpa == 0.0 {
            return Material::niti_annealed(plateau_scale);
        }
        let s = plateau_scale;
        let e_a = s * 420.0 / 0.012353;
        let shift = |e: f64, sig: f64| (e + delta_mpa / e_a, s * sig + delta_mpa);
        let load = Pwl::new(
            &[(0.0, 0.0), shift(0.012353, 420.0), shift(0.065, 470.0)],
            s * 10_000.0,
        );
        let k = s * (230.0 - 180.0) / (0.060 - 0.0052941);
        let (e1, s1) = shift(0.0052941, 180.0);
        let (e2, s2) = shift(0.060, 230.0);
        let line = Pwl::new(&[(0.0, s1 - k * e1), (e1, s1), (e2, s2)], k);
        let source = if s == 1.0 {
            format!("{PRESET_NITI_ANNEALED} {delta_mpa:+} MPa")
        } else {
            format!("{PRESET_NITI_ANNEALED} ×{s} {delta_mpa:+} MPa")
        };
        Material::superelastic(source, load, Some(line), 1.0)
    }

    /// The start of the preset's lower plateau at `plateau_scale` and `delta_mpa`,
    /// `(0.0052941 + Δ/E_A, 180·scale + Δ)` (strain, MPa): both positive while the alloy is
    /// superelastic (the point sits on the austenite line to 1e-5, so both reach zero at
    /// Δ ≈ −180·scale).
    pub fn niti_annealed_lower_start(plateau_scale: f64, delta_mpa: f64) -> (f64, f64) {
        let e_a = plateau_scale * 420.0 / 0.012353;
        (
            0.0052941 + delta_mpa / e_a,
            180.0 * plateau_scale + delta_mpa,
        )
    }

    /// A preset by name.
    pub fn preset(name: &str, plateau_scale: f64) -> Option<Material> {
        match name {
            PRESET_NITI_ANNEALED => Some(Material::niti_annealed(plateau_scale)),
            _ => None,
        }
    }

    /// A preset by name at `delta_mpa` above the reference temperature's plateaus.
    pub fn preset_at(name: &str, plateau_scale: f64, delta_mpa: f64) -> Option<Material> {
        match name {
            PRESET_NITI_ANNEALED => Some(Material::niti_annealed_at(plateau_scale, delta_mpa)),
            _ => None,
        }
    }

    /// The compression law of this (tension) law with ratio `r_c` (docs/model.md §10 B1):
    /// `σ_c(e) = r_c · σ_t(e / r_c)`, every knot `(ε, σ) → (r_c ε, r_c σ)` on the loading
    /// curve and the lower line; the slopes, so `E_A`, are unchanged. `r_c = 1` is a copy.
    pub fn compression_scaled(&self, r_c: f64) -> Material {
        let source = format!("{} in compression ×{r_c}", self.source);
        Material {
            kind: self.kind.clone(),
            source,
            load: self.load.stretched(r_c),
            lower: self.lower.as_ref().map(|l| l.stretched(r_c)),
            e_a_mpa: self.e_a_mpa,
        }
    }

    /// This law with every stress times `factor` (> 0): the plateaus and the moduli, as
    /// `plateau_scale` scales a preset (what an effect that edits the material uses).
    pub fn stress_scaled(&self, factor: f64) -> Material {
        Material {
            kind: self.kind.clone(),
            source: format!("{} ×{factor} in stress", self.source),
            load: self.load.scaled(factor),
            lower: self.lower.as_ref().map(|l| l.scaled(factor)),
            e_a_mpa: self.e_a_mpa * factor,
        }
    }

    /// A measured curve (see [`read_curve_csv`]), every stress times `plateau_scale`.
    pub fn from_curve(source: String, data: &CurveData, plateau_scale: f64) -> Material {
        let tail = |pts: &[(f64, f64)]| {
            let n = pts.len();
            (pts[n - 1].1 - pts[n - 2].1) / (pts[n - 1].0 - pts[n - 2].0)
        };
        let load = Pwl::new(&data.loading, tail(&data.loading));
        let lower = data.unloading.as_ref().map(|u| {
            // Continue the measured branch linearly on both sides.
            let head = (u[1].1 - u[0].1) / (u[1].0 - u[0].0);
            let mut pts = Vec::with_capacity(u.len() + 1);
            if u[0].0 > 0.0 {
                pts.push((0.0, u[0].1 - head * u[0].0));
            }
            pts.extend_from_slice(u);
            Pwl::new(&pts, tail(u))
        });
        Material::superelastic(source, load, lower, plateau_scale)
    }

    fn superelastic(source: String, load: Pwl, lower: Option<Pwl>, scale: f64) -> Material {
        let load = load.scaled(scale);
        let lower = lower.map(|l| load.pointwise_min(&l.scaled(scale)));
        let e_a_mpa = load.initial_slope_mpa();
        let source = if scale == 1.0 {
            source
        } else {
            format!("{source} ×{scale}")
        };
        Material {
            kind: MaterialKind::Superelastic,
            source,
            load,
            lower,
            e_a_mpa,
        }
    }

    /// Linear or superelastic.
    pub fn kind(&self) -> &MaterialKind {
        &self.kind
    }

    /// Where the law comes from (for reports).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// True when an unloading branch exists (hysteresis possible).
    pub fn has_unloading_branch(&self) -> bool {
        self.lower.is_some()
    }

    /// The loading curve.
    pub fn loading_curve(&self) -> &Pwl {
        &self.load
    }

    /// The lower boundary of the unloading rule, when there is one.
    pub fn lower_curve(&self) -> Option<&Pwl> {
        self.lower.as_ref()
    }

    /// Austenite (initial) modulus \[MPa\].
    pub fn initial_modulus_mpa(&self) -> f64 {
        self.e_a_mpa
    }

    /// Loading stress `σ(ε)` \[MPa\].
    pub fn stress_mpa(&self, eps: f64) -> f64 {
        self.load.stress_mpa(eps)
    }

    /// Unloading stress from the reversal strain `eps_r` (docs/model.md §3); the loading
    /// stress when there is no unloading branch or `eps ≥ eps_r`.
    pub fn unloading_stress_mpa(&self, eps: f64, eps_r: f64) -> f64 {
        match &self.lower {
            Some(lower) if eps >= 0.0 && eps < eps_r => {
                unloading::unloading_stress(&self.load, lower, self.e_a_mpa, eps, eps_r)
            }
            _ => self.load.stress_mpa(eps),
        }
    }

    /// Loading moment function `g(ε) = E_eq(ε)·ε` \[MPa\] and `dg/dε` (Eqs. 7, 24).
    #[inline]
    pub fn moment_function(&self, eps: f64) -> (f64, f64) {
        self.load.moment_function(eps)
    }

    /// Unloading moment function for a beam that reached `eps_bu` before unloading:
    /// exact fibre-wise integration for `0 < ε ≤ ε_bu` (at ε_bu the values agree and the
    /// derivative is the unloading one), the loading law elsewhere
    /// (docs/model.md §3 Decision). Without an unloading branch: the loading law.
    #[inline]
    pub fn unloading_moment_function(&self, eps: f64, eps_bu: f64) -> (f64, f64) {
        match &self.lower {
            Some(lower) if eps > 0.0 && eps <= eps_bu => {
                unloading::unloading_moment_function(&self.load, lower, self.e_a_mpa, eps, eps_bu)
            }
            _ => self.load.moment_function(eps),
        }
    }

    /// Eq. (7): loading equivalent modulus \[MPa\].
    pub fn equivalent_modulus_mpa(&self, eps: f64) -> f64 {
        self.load.equivalent_modulus_mpa(eps)
    }

    /// `(σ, ∂σ/∂e, ∂σ/∂e_r)` of a fibre at strain `e ≥ 0` unloading from its reversal
    /// strain `e_r ≥ e` (model.md §3; the loading law without an unloading branch): on the
    /// unloading line `σ_load(e_r) − E_A (e_r − e)` the slopes are `E_A` and
    /// `σ_load'(e_r) − E_A` (also at `e = e_r`, the slope the fibre unloads with); on the
    /// lower boundary or the loading curve, their slope and 0.
    #[inline]
    pub fn unloading_stress_slopes(&self, e: f64, e_r: f64) -> (f64, f64, f64) {
        match &self.lower {
            Some(lower) if e >= 0.0 && e <= e_r => {
                let (sl, kl) = self.load.stress_and_slope(e);
                let (sw, kw) = lower.stress_and_slope(e);
                let (sr, kr) = self.load.stress_and_slope(e_r);
                let line = sr - self.e_a_mpa * (e_r - e);
                let s = if line >= sw {
                    (line, self.e_a_mpa, kr - self.e_a_mpa)
                } else {
                    (sw, kw, 0.0)
                };
                if sl < s.0 { (sl, kl, 0.0) } else { s }
            }
            _ => {
                let (s, k) = self.load.stress_and_slope(e);
                (s, k, 0.0)
            }
        }
    }

    /// Unloading equivalent modulus `E_eq,unl(ε; ε_bu)` \[MPa\].
    pub fn unloading_equivalent_modulus_mpa(&self, eps: f64, eps_bu: f64) -> f64 {
        if eps == 0.0 {
            return self.e_a_mpa;
        }
        self.unloading_moment_function(eps, eps_bu).0 / eps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// docs/model.md §3 check values of the preset's loading E_eq (±1 MPa).
    #[test]
    fn preset_loading_equivalent_modulus_check_values() {
        let m = Material::niti_annealed(1.0);
        for &(eps, e_eq) in &[
            (0.005, 34_000.0),
            (0.012353, 34_000.0),
            (0.015, 32_547.0),
            (0.065, 10_258.0),
            (0.08, 8_991.0),
            (0.10, 8_512.0),
        ] {
            let got = m.equivalent_modulus_mpa(eps);
            assert!(
                (got - e_eq).abs() <= 1.0,
                "E_eq({eps}) = {got}, expected {e_eq}"
            );
        }
        // Paper Sec. 3.2.1: ≈ 3.4e4 MPa below 1.5 %, 0.7–1e4 MPa at high strain.
        assert!(
            m.equivalent_modulus_mpa(0.1) > 7_000.0 && m.equivalent_modulus_mpa(0.1) < 10_000.0
        );
    }

    /// Linear material ⇒ E_eq ≡ E, loading and unloading.
    #[test]
    fn linear_material_has_constant_equivalent_modulus() {
        let m = Material::linear(55_000.0);
        for k in 0..50 {
            let eps = 1e-6 + k as f64 * 0.003;
            assert_relative_eq!(
                m.equivalent_modulus_mpa(eps),
                55_000.0,
                max_relative = 1e-12
            );
            assert_relative_eq!(
                m.unloading_equivalent_modulus_mpa(eps, 0.2),
                55_000.0,
                max_relative = 1e-12
            );
            assert_relative_eq!(m.moment_function(eps).1, 55_000.0, max_relative = 1e-9);
        }
        assert_eq!(m.equivalent_modulus_mpa(0.0), 55_000.0);
    }

    #[test]
    fn plateau_scale_scales_every_stress_and_the_modulus() {
        let a = Material::niti_annealed(1.0);
        let b = Material::niti_annealed(0.8);
        for &eps in &[0.004, 0.02, 0.07, 0.09] {
            assert_relative_eq!(
                b.stress_mpa(eps),
                0.8 * a.stress_mpa(eps),
                max_relative = 1e-12
            );
            assert_relative_eq!(
                b.equivalent_modulus_mpa(eps),
                0.8 * a.equivalent_modulus_mpa(eps),
                max_relative = 1e-12
            );
            assert_relative_eq!(
                b.unloading_equivalent_modulus_mpa(eps * 0.7, eps),
                0.8 * a.unloading_equivalent_modulus_mpa(eps * 0.7, eps),
                max_relative = 1e-12
            );
        }
    }

    /// The preset's unloading rule: elastic reversal ⇒ the loading line; from the plateau
    /// the stress drops with E_A to the lower plateau line.
    #[test]
    fn preset_unloading_rule() {
        let m = Material::niti_annealed(1.0);
        let e_a = 420.0 / 0.012353;
        // Elastic reversal: no hysteresis.
        for &e in &[0.001, 0.005, 0.009] {
            assert_relative_eq!(
                m.unloading_stress_mpa(e, 0.01),
                e_a * e,
                max_relative = 1e-12
            );
        }
        // From 6 % on the plateau: stress on loading = 420 + 50 (0.06-0.012353)/(0.052647).
        let s_r = m.stress_mpa(0.06);
        assert_relative_eq!(
            m.unloading_stress_mpa(0.0599, 0.06),
            s_r - e_a * 1e-4,
            max_relative = 1e-12
        );
        // Deep in the unloading: on the lower plateau line.
        assert_relative_eq!(
            m.unloading_stress_mpa(0.03, 0.06),
            180.0 + 50.0 / 0.0547059 * (0.03 - 0.0052941),
            max_relative = 1e-9
        );
        // Below the end of the lower plateau: back on the austenite line.
        assert_relative_eq!(
            m.unloading_stress_mpa(0.004, 0.06),
            e_a * 0.004,
            max_relative = 1e-9
        );
        // Never above the loading curve.
        for k in 0..100 {
            let e = k as f64 * 0.0009;
            assert!(m.unloading_stress_mpa(e, 0.09) <= m.stress_mpa(e) + 1e-9);
        }
    }

    /// Fibre-wise unloading E_eq against a brute-force midpoint quadrature of its definition.
    #[test]
    fn unloading_equivalent_modulus_matches_quadrature() {
        let m = Material::niti_annealed(1.0);
        for &(eps, eps_bu) in &[
            (0.05, 0.08),
            (0.02, 0.1),
            (0.004, 0.06),
            (0.07, 0.071),
            (0.03, 0.04),
        ] {
            let n = 400_000;
            let h = eps / n as f64;
            let integral: f64 = (0..n)
                .map(|k| {
                    let e = (k as f64 + 0.5) * h;
                    m.unloading_stress_mpa(e, e * eps_bu / eps) * e * h
                })
                .sum();
            let reference = 3.0 * integral / eps.powi(3);
            let got = m.unloading_equivalent_modulus_mpa(eps, eps_bu);
            assert_relative_eq!(got, reference, max_relative = 1e-7);
            // Below the loading modulus at the same strain (hysteresis softens the return).
            assert!(got <= m.equivalent_modulus_mpa(eps) + 1e-9);
        }
    }

    #[test]
    fn unloading_moment_derivative_matches_finite_differences() {
        let m = Material::niti_annealed(1.0);
        for &(eps, eps_bu) in &[(0.05, 0.08), (0.02, 0.1), (0.006, 0.06), (0.0705, 0.071)] {
            let h = 1e-8;
            let fd = (m.unloading_moment_function(eps + h, eps_bu).0
                - m.unloading_moment_function(eps - h, eps_bu).0)
                / (2.0 * h);
            assert_relative_eq!(
                m.unloading_moment_function(eps, eps_bu).1,
                fd,
                max_relative = 1e-5
            );
        }
    }

    /// B2: Δ moves the plateau points along the austenite line; Δ = 0 is the preset.
    #[test]
    fn temperature_shifts_the_plateaus_along_the_austenite_line() {
        let base = Material::niti_annealed(1.0);
        assert_eq!(Material::niti_annealed_at(1.0, 0.0), base);
        let d = 6.5 * 17.0;
        let m = Material::niti_annealed_at(1.0, d);
        let e_a = 420.0 / 0.012353;
        // Loading: (0.012353 + Δ/E_A, 420 + Δ) → (0.065 + Δ/E_A, 470 + Δ) → E_M.
        assert_relative_eq!(
            m.stress_mpa(0.012353 + d / e_a),
            420.0 + d,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            m.stress_mpa(0.065 + d / e_a),
            470.0 + d,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            m.stress_mpa(0.08 + d / e_a) - m.stress_mpa(0.07 + d / e_a),
            100.0,
            max_relative = 1e-9
        );
        // The elastic line is unchanged.
        assert_relative_eq!(
            m.stress_mpa(0.01),
            base.stress_mpa(0.01),
            max_relative = 1e-12
        );
        assert_eq!(m.initial_modulus_mpa(), base.initial_modulus_mpa());
        // Lower line through (0.0052941 + Δ/E_A, 180 + Δ) and (0.060 + Δ/E_A, 230 + Δ).
        let lower = m.lower_curve().unwrap();
        assert_relative_eq!(
            lower.stress_mpa(0.06 + d / e_a),
            230.0 + d,
            max_relative = 1e-9
        );
        assert_relative_eq!(
            lower.stress_mpa(0.03 + d / e_a),
            base.lower_curve().unwrap().stress_mpa(0.03) + d,
            max_relative = 1e-9
        );
        // Not plateau_scale: that scales E_A too.
        assert!(Material::niti_annealed(1.2).initial_modulus_mpa() > base.initial_modulus_mpa());
    }

    /// B1: σ_c(e) = r_c σ_t(e / r_c), same E_A.
    #[test]
    fn compression_law_scales_strain_and_stress() {
        let t = Material::niti_annealed(1.0);
        let c = t.compression_scaled(1.4);
        for &e in &[0.003, 0.02, 0.05, 0.09, 0.12] {
            assert_relative_eq!(
                c.stress_mpa(e),
                1.4 * t.stress_mpa(e / 1.4),
                max_relative = 1e-12
            );
            assert_relative_eq!(
                c.unloading_stress_mpa(0.6 * e, e),
                1.4 * t.unloading_stress_mpa(0.6 * e / 1.4, e / 1.4),
                max_relative = 1e-9
            );
        }
        assert_eq!(c.initial_modulus_mpa(), t.initial_modulus_mpa());
    }

    /// The stress and slopes of the unloading rule agree with the stress and with finite
    /// differences of it in both strains.
    #[test]
    fn unloading_stress_and_slopes_agree() {
        let m = Material::niti_annealed(1.0);
        for &(e, e_r) in &[
            (0.05, 0.08),
            (0.059, 0.06),
            (0.004, 0.06),
            (0.02, 0.1),
            (0.03, 0.02),
        ] {
            let (s, k, kr) = m.unloading_stress_slopes(e, e_r);
            assert_relative_eq!(s, m.unloading_stress_mpa(e, e_r), max_relative = 1e-12);
            let h = 1e-9;
            let fd = (m.unloading_stress_mpa(e + h, e_r) - m.unloading_stress_mpa(e - h, e_r))
                / (2.0 * h);
            assert_relative_eq!(k, fd, max_relative = 1e-4);
            if e < e_r {
                let fr = (m.unloading_stress_mpa(e, e_r + h) - m.unloading_stress_mpa(e, e_r - h))
                    / (2.0 * h);
                assert!((kr - fr).abs() <= 1e-4 * k, "{e} {e_r}: {kr} vs {fr}");
            }
        }
    }

    /// The unloading law joins the loading law continuously at ε_bu.
    #[test]
    fn unloading_is_continuous_at_the_reversal_strain() {
        let m = Material::niti_annealed(1.0);
        for &eps_bu in &[0.01, 0.03, 0.065, 0.09] {
            let below = m
                .unloading_moment_function(eps_bu * (1.0 - 1e-12), eps_bu)
                .0;
            let at = m.moment_function(eps_bu).0;
            assert_relative_eq!(below, at, max_relative = 1e-9);
        }
    }
}
