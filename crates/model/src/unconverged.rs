//! What the numerics report when they stop without an answer: the chain state they
//! stopped at ([`FailedState`], carried by [`crate::ModelError::NonConvergence`] and
//! [`crate::ModelError::Unsolvable`] and kept by a [`crate::Path`] that stopped early), and
//! why a load point has no state ([`NoState`]).

use serde::Serialize;

use crate::error::number;
use crate::friction::Phase;
use crate::state::Residuals;

/// The chain's state where a numerical method stopped: the numbers to look at, as data
/// and not only in the message.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailedState {
    /// Loading or unloading.
    pub phase: Phase,
    /// Proximal wire tension F_app1 \[N\] at the failure.
    pub f_app1_n: f64,
    /// Every notch's bending angle θ_j \[rad\], notch 1 (proximal) first.
    pub theta_rad: Vec<f64>,
    /// Which notches were closed (teeth in contact), notch 1 first.
    pub closed: Vec<bool>,
    /// The residuals of the state, when it was evaluated.
    pub residuals: Option<Residuals>,
}

impl FailedState {
    /// The state of `n` notches with closed-notch bits `closed_bits` (bit j = notch j+1).
    pub(crate) fn new(phase: Phase, f_app1_n: f64, theta_rad: &[f64], closed_bits: u64) -> Self {
        FailedState {
            phase,
            f_app1_n,
            theta_rad: theta_rad.to_vec(),
            closed: (0..theta_rad.len())
                .map(|j| j < 64 && closed_bits >> j & 1 == 1)
                .collect(),
            residuals: None,
        }
    }

    /// The same state with the residuals it was found with.
    pub(crate) fn with_residuals(mut self, residuals: Residuals) -> Self {
        self.residuals = Some(residuals);
        self
    }

    /// The 1-based numbers of the closed notches.
    pub fn closed_notches(&self) -> Vec<usize> {
        (0..self.closed.len())
            .filter(|&j| self.closed[j])
            .map(|j| j + 1)
            .collect()
    }
}

/// A trace that stopped on a failure: the message and the state it stopped at.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Stop {
    pub(crate) message: String,
    pub(crate) state: Option<Box<FailedState>>,
}

/// Why a load point of a history has no equilibrium state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum NoState {
    /// The sequential algorithm (Algorithm 1) has no solution: F_t(F_app1) jumps over
    /// this tension.
    SequentialJump {
        /// The tension asked for \[N\].
        force_n: f64,
    },
}

impl std::fmt::Display for NoState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoState::SequentialJump { force_n } => write!(
                f,
                "sequential algorithm: F_t(F_app1) jumps over {} N (no solution)",
                number(*force_n)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_bits_map_to_notch_numbers() {
        let s = FailedState::new(Phase::Load, 2.0, &[0.1, 0.2, 0.3, 0.4], 0b1010);
        assert_eq!(s.closed, vec![false, true, false, true]);
        assert_eq!(s.closed_notches(), vec![2, 4]);
        assert!(s.residuals.is_none());
    }

    #[test]
    fn no_state_reads_as_before() {
        let n = NoState::SequentialJump { force_n: 2.5 };
        assert_eq!(
            n.to_string(),
            "sequential algorithm: F_t(F_app1) jumps over 2.5 N (no solution)"
        );
    }
}
