//! Many cheap force queries on the traced loading path: the angles at a tension without
//! building a [`crate::State`], in one workspace (for searches that probe the path
//! adaptively, e.g. the largest lateral extent between two loads).

use crate::error::Result;
use crate::path::{Continuation, Path};

use super::{Solver, at_force, too_high, unsolved};
use crate::friction::Phase;

/// Force queries on the loading path of one solver (see [`Solver::loading_probe`]).
pub struct LoadingProbe<'a, 'm> {
    model: &'m crate::Model,
    path: &'a Path,
    cont: Continuation<'a, 'm>,
}

impl<'a, 'm> LoadingProbe<'a, 'm> {
    /// The traced loading path.
    pub fn path(&self) -> &'a Path {
        self.path
    }

    /// Angles θ_j \[rad\] of the quasi-static loading state at tension `force_n` (the
    /// first crossing of the path, as [`Solver::loading`]), converged to the corrector
    /// tolerances of the settings.
    pub fn theta_at(&mut self, force_n: f64) -> Result<Vec<f64>> {
        let c = self
            .path
            .first_crossing(force_n)
            .ok_or_else(|| too_high(self.model, self.path, force_n))?;
        let model = self.model;
        Ok(self
            .cont
            .state_at(self.path, c, force_n)
            .map_err(unsolved(model, || at_force(force_n, Phase::Load)))?
            .theta)
    }

    /// Angles θ_j \[rad\] and tension \[N\] of the exact equilibrium of segment `k` of the
    /// path (between stored points k and k+1) at `w ∈ [0, 1]` of its arclength.
    pub fn on_segment(&mut self, k: usize, w: f64) -> Result<(Vec<f64>, f64)> {
        let s = self.cont.point_on_segment(self.path, k, w)?;
        let f = self.cont.tension_of(&s);
        Ok((s.theta, f))
    }
}

impl<'m> Solver<'m> {
    /// A probe for repeated loading queries (traces the loading path on first use).
    pub fn loading_probe(&mut self) -> Result<LoadingProbe<'_, 'm>> {
        self.loading_path()?;
        let path = self.load.path.as_ref().expect("traced above");
        Ok(LoadingProbe {
            model: self.model,
            path,
            cont: Continuation::new(&self.load.chain, self.settings),
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::Solver;

    #[test]
    fn probe_angles_equal_the_loading_states() {
        let model = crate::samples::instrument("sample-3")
            .unwrap()
            .model()
            .clone();
        let mut reference = Solver::new(&model);
        let states = reference.loading_curve(&[0.0, 0.3, 0.9, 2.0, 3.5]).unwrap();
        let mut solver = Solver::new(&model);
        let mut probe = solver.loading_probe().unwrap();
        for s in &states {
            let theta = probe.theta_at(s.force_n).unwrap();
            for (a, b) in theta.iter().zip(&s.notches) {
                assert!((a - b.theta_rad).abs() < 1e-12);
            }
        }
        // Points along a segment run from one stored point to the next and lie on the path.
        let path = probe.path();
        let k = path.len() / 2;
        let (a, fa) = probe.on_segment(k, 0.0).unwrap();
        let (b, fb) = probe.on_segment(k, 1.0).unwrap();
        for j in 0..a.len() {
            assert!((a[j] - path.theta(k)[j]).abs() < 1e-9);
            assert!((b[j] - path.theta(k + 1)[j]).abs() < 1e-9);
        }
        assert!((fa - path.tension(k)).abs() < 1e-9 && (fb - path.tension(k + 1)).abs() < 1e-9);
        let (mid, fm) = probe.on_segment(k, 0.5).unwrap();
        let lo = fa.min(fb) - 1e-12;
        let hi = fa.max(fb) + 1e-12;
        assert!(fm >= lo && fm <= hi, "segments are monotone in the tension");
        // The midpoint is an equilibrium: the force query at its tension returns it when
        // the segment is on the quasi-static branch.
        if path.tension(k + 1) > path.tension(k) && path.tension(k) >= path.max_tension_before(k) {
            let again = probe.theta_at(fm).unwrap();
            for j in 0..mid.len() {
                assert!((again[j] - mid[j]).abs() < 1e-8);
            }
        }
    }

    /// The interpolated angles of a segment are its stored ends at w = 0 and 1, and
    /// between them near the exact equilibrium (the cubic from the ends' tangents: on
    /// sample 3's path within 10⁻³ rad of it at the segments' middles).
    #[test]
    fn interpolated_angles_meet_the_ends_and_stay_near_the_path() {
        let model = crate::samples::instrument("sample-3")
            .unwrap()
            .model()
            .clone();
        let mut solver = Solver::new(&model);
        let mut probe = solver.loading_probe().unwrap();
        let path = probe.path();
        let n = model.len();
        let mut theta = vec![0.0; n];
        let mut worst = 0.0f64;
        for k in 0..path.len() - 1 {
            path.interpolated_theta(k, 0.0, &mut theta);
            assert!(
                theta
                    .iter()
                    .zip(path.theta(k))
                    .all(|(a, b)| (a - b).abs() < 1e-15)
            );
            path.interpolated_theta(k, 1.0, &mut theta);
            assert!(
                theta
                    .iter()
                    .zip(path.theta(k + 1))
                    .all(|(a, b)| (a - b).abs() < 1e-12)
            );
            path.interpolated_theta(k, 0.5, &mut theta);
            let (exact, _) = probe.on_segment(k, 0.5).unwrap();
            for (a, b) in theta.iter().zip(&exact) {
                worst = worst.max((a - b).abs());
            }
        }
        assert!(worst < 1e-3 && worst > 0.0, "{worst}");
    }
}
