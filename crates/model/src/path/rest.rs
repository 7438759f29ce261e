//! The rest state under external loads (docs/model.md §10 B4): at zero wire tension the beams
//! carry only the loads' moments, `M_beam,j(θ_j) = M_ext,j(θ)` for every j. A load fixed in
//! the base frame couples every angle, so the system is solved whole: Newton on the n
//! angles with the loads ramped from zero (`λ M_ext`, λ: 0 → 1), each stage started from
//! the last, the ramp step halved where Newton fails.

use crate::error::{ModelError, Result, short};
use crate::linalg::solve_in_place;

use super::system::Continuation;

/// Newton iterations per stage of the ramp.
const STAGE_ITER: usize = 40;
/// Largest Newton step in any angle \[rad\] (a longer one means the stage is too big).
const MAX_NEWTON_STEP: f64 = 0.5;
/// Smallest ramp step before giving up.
const MIN_RAMP_STEP: f64 = 1e-6;

impl Continuation<'_, '_> {
    /// Solve the rest state into `y` (`y[0] = 0`, `y[1..]` from the unloaded rest angles).
    pub(super) fn rest_under_loads(&mut self, y: &mut [f64]) -> Result<()> {
        let n = self.n;
        y[0] = 0.0;
        let mut theta: Vec<f64> = y[1..=n].to_vec();
        let mut trial = theta.clone();
        let mut mat = vec![0.0; n * n];
        let mut rhs = vec![0.0; n];
        let (mut lambda, mut step) = (0.0f64, 1.0f64);
        while lambda < 1.0 {
            let target = (lambda + step).min(1.0);
            trial.copy_from_slice(&theta);
            if self.rest_stage(target, &mut trial, &mut mat, &mut rhs) {
                theta.copy_from_slice(&trial);
                lambda = target;
                step = (2.0 * step).min(1.0);
            } else {
                step *= 0.5;
                if step < MIN_RAMP_STEP {
                    // The load alone, at zero wire tension, has no equilibrium the model
                    // can follow: the config's to change (the load or the design).
                    y[1..=n].copy_from_slice(&theta);
                    let model = self.chain.model;
                    return Err(ModelError::config(
                        &model.spec.source,
                        model.spec.loads.keys(),
                        format!(
                            "no rest state at zero wire tension: the solver follows the load only up to {} of it (θ = [{}] deg there); use a smaller load",
                            short(lambda),
                            theta
                                .iter()
                                .map(|t| format!("{:.4}", t.to_degrees()))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    ));
                }
            }
        }
        y[1..=n].copy_from_slice(&theta);
        self.check_rest(y)
    }

    /// Newton on `M_beam,j(θ_j) − λ M_ext,j(θ) = 0` from `theta`; true when converged.
    fn rest_stage(
        &mut self,
        lambda: f64,
        theta: &mut [f64],
        mat: &mut [f64],
        rhs: &mut [f64],
    ) -> bool {
        let n = self.n;
        for _ in 0..STAGE_ITER {
            self.chain.eval(0.0, theta, &mut self.ev);
            let mut worst = 0.0f64;
            // The moments present: the beams' and the loads' (no wire at rest).
            let mut scale = 0.0f64;
            for j in 0..n {
                let r = self.ev.beam_moment[j] - lambda * self.ev.external[j];
                worst = worst.max(r.abs());
                scale =
                    scale.max(self.ev.beam_moment[j].abs() + (lambda * self.ev.external[j]).abs());
                rhs[j] = -r;
                for i in 0..n {
                    mat[j * n + i] = -lambda * self.ev.dexternal(j, i);
                }
                mat[j * n + j] += self.ev.dbeam_moment[j];
            }
            if !worst.is_finite() {
                return false;
            }
            let tol = self
                .settings
                .tol_moment_nmm
                .max(self.settings.tol_moment_rel * scale);
            if worst <= tol {
                return true;
            }
            if !solve_in_place(mat, rhs, n) {
                return false;
            }
            let big = rhs.iter().fold(0.0f64, |a, d| a.max(d.abs()));
            if !(big <= MAX_NEWTON_STEP) {
                return false;
            }
            for j in 0..n {
                theta[j] += rhs[j];
            }
        }
        false
    }

    /// The rest state must leave every notch open and no beam folded past 180°: a load
    /// that closes a notch at zero tension, or folds it back, is the config's to change.
    fn check_rest(&self, y: &[f64]) -> Result<()> {
        let model = self.chain.model;
        for (j, nm) in model.notches.iter().enumerate() {
            let th = y[1 + j];
            let why = if th >= nm.theta_max {
                format!(
                    "closes notch {} at zero wire tension (alone it would bend the notch to {}°, past its closure angle {}°); the model needs every notch open at rest",
                    j + 1,
                    short(th.to_degrees()),
                    short(nm.theta_max.to_degrees())
                )
            } else if th <= -std::f64::consts::PI {
                format!(
                    "folds notch {} backwards past 180° at zero wire tension",
                    j + 1
                )
            } else {
                continue;
            };
            return Err(ModelError::config(
                &model.spec.source,
                model.spec.loads.keys(),
                why,
            ));
        }
        Ok(())
    }
}
