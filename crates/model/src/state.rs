//! What a solve returns (spec/model.md §6).

use serde::Serialize;

use crate::friction::Phase;
use crate::kinematics::Point;

/// Residuals of a reported state (spec/model.md §5); all are violations, ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Residuals {
    /// `|F_t − target|` \[N\] (0 for a stuck state, whose tension is not at slip).
    pub force_n: f64,
    /// `max |M_beam,j − M_j|` over the open notches \[N·mm\].
    pub moment_nmm: f64,
    /// `max(0, −λ_j)` over the closed notches \[N·mm\].
    pub contact_nmm: f64,
}

impl Residuals {
    /// The acceptance bounds of spec/model.md §5.
    pub const FORCE_TOL_N: f64 = 1e-9;
    /// Moment residual bound \[N·mm\].
    pub const MOMENT_TOL_NMM: f64 = 1e-9;
    /// Contact moment bound \[N·mm\].
    pub const CONTACT_TOL_NMM: f64 = 1e-9;

    /// True when every residual is within the bounds of spec/model.md §5.
    pub fn ok(&self) -> bool {
        self.force_n <= Self::FORCE_TOL_N
            && self.moment_nmm <= Self::MOMENT_TOL_NMM
            && self.contact_nmm <= Self::CONTACT_TOL_NMM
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
    /// The equilibrium curve crosses this tension more than once (spec §5).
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
