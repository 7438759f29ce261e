//! What a solve returns (docs/model.md §6).

use serde::Serialize;

use crate::friction::Phase;
use crate::kinematics::Point;

/// Residuals of a reported state (docs/model.md §5); all are violations, ≥ 0.
///
/// The acceptance bounds scale with the problem: each is an absolute floor plus a part
/// relative to what the residual is measured against,
///
/// ```text
/// |F_t − target|       ≤ max(FORCE_TOL_N,     FORCE_TOL_REL   · |target|)
/// |M_beam,j − M_j|     ≤ max(MOMENT_TOL_NMM,  MOMENT_TOL_REL  · M_scale)   (open notches)
/// max(0, −λ_j)         ≤ max(CONTACT_TOL_NMM, CONTACT_TOL_REL · M_scale)   (closed notches)
/// M_scale = max_j ( |F_app1 m_j| + |M_beam,j| + |M_ext,j| )
/// ```
///
/// (`F_app1 m_j` is the wire's moment at beam j, tension × lever arm, Eqs. 25–27). Up to
/// 1000 N and 1000 N·mm the absolute floors decide, which are the bounds of docs/model.md §5; far
/// above, a fixed number of N cannot be met in floating point (the spacing of doubles at
/// 10¹⁵ N is 0.125 N) and the relative parts decide.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Residuals {
    /// `|F_t − target|` \[N\] (0 for a stuck state, whose tension is not at slip).
    pub force_n: f64,
    /// `max |M_beam,j − M_j|` over the open notches \[N·mm\].
    pub moment_nmm: f64,
    /// `max(0, −λ_j)` over the closed notches \[N·mm\].
    pub contact_nmm: f64,
    /// The tension the force bound scales with, `|target|` \[N\].
    #[serde(skip)]
    pub force_scale_n: f64,
    /// The moment the moment and contact bounds scale with, `M_scale` above \[N·mm\].
    #[serde(skip)]
    pub moment_scale_nmm: f64,
}

impl Residuals {
    /// Absolute floor of the force bound (docs/model.md §5) \[N\].
    pub const FORCE_TOL_N: f64 = 1e-9;
    /// Force bound relative to the tension (≈ 4500 ε of double precision).
    pub const FORCE_TOL_REL: f64 = 1e-12;
    /// Absolute floor of the moment residual bound (docs/model.md §5) \[N·mm\].
    pub const MOMENT_TOL_NMM: f64 = 1e-9;
    /// Moment bound relative to the moments present.
    pub const MOMENT_TOL_REL: f64 = 1e-12;
    /// Absolute floor of the contact moment bound (docs/model.md §5) \[N·mm\].
    pub const CONTACT_TOL_NMM: f64 = 1e-9;
    /// Contact bound relative to the moments present.
    pub const CONTACT_TOL_REL: f64 = 1e-12;

    /// The force bound at a tension `force_n` \[N\]: `max(FORCE_TOL_N, FORCE_TOL_REL·|F|)`.
    pub fn force_bound(force_n: f64) -> f64 {
        Self::FORCE_TOL_N.max(Self::FORCE_TOL_REL * force_n.abs())
    }

    /// The force bound of this state \[N\].
    pub fn force_bound_n(&self) -> f64 {
        Self::force_bound(self.force_scale_n)
    }

    /// The moment bound of this state \[N·mm\].
    pub fn moment_bound_nmm(&self) -> f64 {
        Self::MOMENT_TOL_NMM.max(Self::MOMENT_TOL_REL * self.moment_scale_nmm)
    }

    /// The contact bound of this state \[N·mm\].
    pub fn contact_bound_nmm(&self) -> f64 {
        Self::CONTACT_TOL_NMM.max(Self::CONTACT_TOL_REL * self.moment_scale_nmm)
    }

    /// True when every residual is within its bound (docs/model.md §5, scaled as above).
    pub fn ok(&self) -> bool {
        self.force_n <= self.force_bound_n()
            && self.moment_nmm <= self.moment_bound_nmm()
            && self.contact_nmm <= self.contact_bound_nmm()
    }
}

/// One notch of a solved state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NotchState {
    /// Bending angle θ_j \[rad\].
    pub theta_rad: f64,
    /// Curvature κ_j = θ_j / L_j \[1/mm\].
    pub kappa_per_mm: f64,
    /// Moment at the top of beam j, M_j (Eqs. 25, 27, plus an external load) \[N·mm\].
    pub moment_nmm: f64,
    /// Moment the beam carries, M_beam,j(θ_j) (Eq. 24) \[N·mm\].
    pub beam_moment_nmm: f64,
    /// Contact moment λ_j = M_j − M_beam,j(θ_max) of a closed notch (0 when open) \[N·mm\].
    pub contact_moment_nmm: f64,
    /// Outer-fibre strain ε_max,j = (κ − κ0) y_max (Eq. 24).
    pub strain: f64,
    /// Neutral axis u_n from the tube centre towards the beam \[mm\] (C_A for the
    /// paper's law; from axial balance for the fiber law).
    pub neutral_axis_mm: f64,
    /// Peak tension strain `|κ − κ0| (R_o − u_n)` (beam side under forward bending).
    pub peak_tension_strain: f64,
    /// Peak compression strain `|κ − κ0| (u_n − u_min)` (cut side under forward bending).
    pub peak_compression_strain: f64,
    /// Equivalent modulus at that strain (loading or unloading law) \[MPa\].
    pub e_eq_mpa: f64,
    /// Wrap angle β_j \[rad\].
    pub beta_rad: f64,
    /// Normal force of the wire on tooth j, N_j \[N\].
    pub normal_force_n: f64,
    /// Friction force on tooth j, f_j = μ N_j \[N\].
    pub friction_force_n: f64,
    /// Wire tension below tooth j, F_r,j \[N\].
    pub tension_n: f64,
    /// Teeth j and j+1 in contact.
    pub closed: bool,
    /// Origin of {0,j}, the beam base, in the base frame \[mm\] (Eq. 30).
    pub o0: Point,
    /// Origin of {1,j}, the beam top (Eq. 31).
    pub o1: Point,
    /// Proximal tooth corner on the wire side (Eq. 32).
    pub o2: Point,
    /// Distal tooth corner on the wire side (Eq. 33).
    pub o3: Point,
}

/// A solved state of the instrument at one wire tension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct State {
    /// Loading or unloading.
    pub phase: Phase,
    /// Wire tension at the actuator F_t \[N\].
    pub force_n: f64,
    /// Tension at the tip attachment F_app1 \[N\].
    pub f_app1_n: f64,
    /// Total bending angle Θ = Σ θ_j (Eq. 34) \[rad\].
    pub theta_rad: f64,
    /// Notches, j = 1 (distal) first.
    pub notches: Vec<NotchState>,
    /// The equilibrium curve crosses this tension more than once (docs/model.md §5).
    pub multiple_equilibria: bool,
    /// Static friction holds the wire: the state is the one at the last reversal.
    pub stuck: bool,
    /// Residuals of the equilibrium.
    pub residuals: Residuals,
}

impl State {
    /// Indices (1-based) of the closed notches.
    pub fn closed_notches(&self) -> Vec<usize> {
        self.notches
            .iter()
            .enumerate()
            .filter(|(_, n)| n.closed)
            .map(|(j, _)| j + 1)
            .collect()
    }

    /// Θ in degrees.
    pub fn theta_deg(&self) -> f64 {
        self.theta_rad.to_degrees()
    }
}

#[cfg(test)]
mod tests {
    use super::Residuals;

    /// Up to 1000 N and 1000 N·mm the bounds are those of docs/model.md §5; far above they grow
    /// with the tension and the moments, and a residual just outside is refused.
    #[test]
    fn residual_bounds_scale_with_the_tension_and_the_moments() {
        let at = |f: f64, m: f64| Residuals {
            force_scale_n: f,
            moment_scale_nmm: m,
            ..Residuals::default()
        };
        let small = at(2.0, 5.0);
        assert_eq!(small.force_bound_n(), 1e-9);
        assert_eq!(small.moment_bound_nmm(), 1e-9);
        assert_eq!(small.contact_bound_nmm(), 1e-9);
        assert_eq!(at(1e3, 1e3).force_bound_n(), 1e-9);
        let huge = at(1e15, 3e15);
        assert_eq!(huge.force_bound_n(), 1e3);
        assert_eq!(huge.moment_bound_nmm(), 3e3);
        // The spacing of doubles at 1e15 N (0.125 N) is within the bound, 1e-9 N is not.
        let mut r = huge;
        r.force_n = 0.125;
        assert!(r.ok() && r.force_n > Residuals::FORCE_TOL_N);
        r.force_n = 1.01e3;
        assert!(!r.ok());
        let mut r = small;
        r.moment_nmm = 1.1e-9;
        assert!(!r.ok());
        r.moment_nmm = 0.0;
        r.contact_nmm = 1.1e-9;
        assert!(!r.ok());
    }
}
