//! The moment–curvature law of one flexible beam (Eqs. 16–18, 24), with the hooks the
//! effects use: a stress-free initial curvature and an inserted device in parallel; or the
//! tabulated fiber law of the real section (docs/model.md §10 B1) with the same hooks.

use crate::fiber::FiberTable;

/// Bending law of beam j.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamLaw {
    /// Beam length `L_j` \[mm\].
    pub length_mm: f64,
    /// Second moment of the section `I_CA,j` \[mm⁴\].
    pub inertia_mm4: f64,
    /// Neutral axis to outer fibre `y_max,j` \[mm\].
    pub y_max_mm: f64,
    /// Stress-free curvature `κ0` \[1/mm\] (effect `initial_set`; 0 otherwise).
    pub kappa0_per_mm: f64,
    /// Bending stiffness in parallel `EI_ins` \[N·mm²\] (effect `insert_stiffness`; 0 otherwise).
    pub insert_ei_nmm2: f64,
}

impl BeamLaw {
    /// Curvature `κ = θ/L` (Eq. 18) \[1/mm\].
    #[inline]
    pub fn curvature(&self, theta: f64) -> f64 {
        theta / self.length_mm
    }

    /// Outer-fibre strain `ε = (κ − κ0) y_max` (Eqs. 2, 24).
    #[inline]
    pub fn strain(&self, theta: f64) -> f64 {
        (self.curvature(theta) - self.kappa0_per_mm) * self.y_max_mm
    }

    /// Angle at which the beam reaches the strain `eps`.
    #[inline]
    pub fn angle_at_strain(&self, eps: f64) -> f64 {
        (eps / self.y_max_mm + self.kappa0_per_mm) * self.length_mm
    }

    /// Eq. (24) with the effects' terms: the moment the beam carries at angle θ and dM/dθ,
    /// given the material's moment function `g(ε) = E_eq(ε) ε` and `g'(ε)`:
    ///
    /// ```text
    /// M(θ) = g(ε) I_CA / y_max + EI_ins κ,   ε = (κ − κ0) y_max,   κ = θ/L
    /// dM/dθ = (g'(ε) I_CA + EI_ins) / L
    /// ```
    #[inline]
    pub fn moment(&self, theta: f64, g: (f64, f64)) -> (f64, f64) {
        let (gv, dg) = g;
        let kappa = self.curvature(theta);
        (
            gv * self.inertia_mm4 / self.y_max_mm + self.insert_ei_nmm2 * kappa,
            (dg * self.inertia_mm4 + self.insert_ei_nmm2) / self.length_mm,
        )
    }
}

impl BeamLaw {
    /// The fiber law with the effects' terms (docs/model.md §10 B1):
    ///
    /// ```text
    /// M(θ) = M_fiber(κ − κ0) + EI_ins κ,   dM/dθ = (M'_fiber(κ − κ0) + EI_ins) / L
    /// ```
    #[inline]
    pub fn fiber_moment(&self, theta: f64, table: &FiberTable) -> (f64, f64) {
        let kappa = self.curvature(theta);
        let (m, dm) = table.moment(kappa - self.kappa0_per_mm);
        (
            m + self.insert_ei_nmm2 * kappa,
            (dm + self.insert_ei_nmm2) / self.length_mm,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Linear material: M = E I κ (Euler–Bernoulli), whatever y_max.
    #[test]
    fn linear_law_is_euler_bernoulli() {
        let law = BeamLaw {
            length_mm: 1.2,
            inertia_mm4: 0.002,
            y_max_mm: 0.17,
            kappa0_per_mm: 0.0,
            insert_ei_nmm2: 0.0,
        };
        let e = 40_000.0;
        let theta = 0.3;
        let eps = law.strain(theta);
        let (m, dm) = law.moment(theta, (e * eps, e));
        assert_relative_eq!(m, e * 0.002 * theta / 1.2, max_relative = 1e-12);
        assert_relative_eq!(dm, e * 0.002 / 1.2, max_relative = 1e-12);
        assert_relative_eq!(law.angle_at_strain(eps), theta, max_relative = 1e-12);
    }

    /// Initial set: no moment at the stress-free angle; the insert adds EI_ins κ on top.
    #[test]
    fn initial_set_and_insert_terms() {
        let law = BeamLaw {
            length_mm: 1.0,
            inertia_mm4: 0.002,
            y_max_mm: 0.17,
            kappa0_per_mm: 0.05,
            insert_ei_nmm2: 10.0,
        };
        let theta0 = 0.05;
        assert_eq!(law.strain(theta0), 0.0);
        let (m, _) = law.moment(theta0, (0.0, 34_000.0));
        assert_relative_eq!(m, 10.0 * 0.05, max_relative = 1e-12);
    }
}
