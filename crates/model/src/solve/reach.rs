//! The wire tension that bends the tube to a given total angle under loading: the inverse
//! of the quasi-static Θ(F) curve, as the design search needs it ("the target angle is
//! actually reached at a force ≤ the maximum").

use crate::error::Result;
use crate::path::{Continuation, Crossing, Path};

use super::Solver;

/// Where the loading path first reaches a total angle.
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    /// Smallest tension whose quasi-static loading state has `Θ ≥ target` \[N\]: the
    /// tension of the equilibrium with `Θ = target`, or, when that equilibrium lies on a
    /// branch force control jumps over, the fold tension of the snap-through that carries
    /// the tube past the target.
    pub force_n: f64,
    /// True when the target is passed by a snap-through (at `force_n` the state jumps).
    pub snap: bool,
    /// Angles θ_j of the equilibrium on the path with `Θ = target` \[rad\].
    pub theta: Vec<f64>,
    /// Index of the last stored path point before that equilibrium.
    pub point: usize,
}

impl Solver<'_> {
    /// The loading tension that bends the tube to `target_rad` (see [`Reach`]); `None`
    /// when the traced loading path never reaches it: Θ_max (Eq. 44) is below the target,
    /// or the path stops at the force ceiling of the settings first.
    ///
    /// Under force control the state at tension F is the first crossing of F along the
    /// path, so the states met while the tension rises are the parts of the path where
    /// the tension exceeds every tension before it. Walking those parts in order, the
    /// target is reached either inside one (the equilibrium with Θ = target, by an
    /// angle-constrained solve) or where a snap-through lands past it (at the fold
    /// tension). The angle may fall again along the path (notches reopening, strong
    /// friction); each part is judged by where it starts and ends.
    ///
    /// A failure of the solver on the way is [`crate::ModelError::Unsolvable`].
    pub fn force_to_reach(&mut self, target_rad: f64) -> Result<Option<Reach>> {
        let model = self.model;
        self.force_to_reach_unwrapped(target_rad)
            .map_err(super::unsolved(model, || {
                format!(
                    "the tension that bends the tube to Θ = {}°",
                    crate::error::short(target_rad.to_degrees())
                )
            }))
    }

    fn force_to_reach_unwrapped(&mut self, target_rad: f64) -> Result<Option<Reach>> {
        self.loading_path()?;
        let path: &Path = self.load.path.as_ref().expect("traced above");
        if path.total_angle(0) >= target_rad {
            return Ok(Some(Reach {
                force_n: path.tension(0),
                snap: false,
                theta: path.theta(0).to_vec(),
                point: 0,
            }));
        }
        let mut cont = Continuation::new(&self.load.chain, self.settings);
        let mut record = path.tension(0);
        for k in 0..path.len().saturating_sub(1) {
            let (a, b) = (path.tension(k), path.tension(k + 1));
            if b <= record {
                continue;
            }
            // Visible from max(a, record) to b; a jump from the fold at `record` lands here.
            let landing = record > a;
            if landing {
                let s = cont.state_at(path, Crossing::Segment(k), record)?;
                if s.theta.iter().sum::<f64>() >= target_rad {
                    // The snap-through at the fold tension carries the tube past the target.
                    let on_path = cont.state_at_angle(path, k, target_rad).ok();
                    return Ok(Some(Reach {
                        force_n: record,
                        snap: true,
                        theta: on_path.map_or(s.theta, |p| p.theta),
                        point: k,
                    }));
                }
            }
            // Both ends below the target, and Θ peaks past it inside the segment.
            if let Some(s) = cont.angle_crossing_inside(path, k, target_rad)? {
                let f = cont.tension_of(&s);
                // Visible under force control only above every tension before it.
                if f > record {
                    return Ok(Some(Reach {
                        force_n: f,
                        snap: false,
                        theta: s.theta,
                        point: k,
                    }));
                }
            }
            if path.total_angle(k + 1) >= target_rad {
                let (theta, f) = if path.total_angle(k + 1) == target_rad {
                    (path.theta(k + 1).to_vec(), b)
                } else {
                    let s = cont.state_at_angle(path, k, target_rad)?;
                    let f = cont.tension_of(&s);
                    (s.theta, f)
                };
                return Ok(Some(Reach {
                    force_n: f.max(record),
                    snap: false,
                    theta,
                    point: k,
                }));
            }
            record = b;
        }
        // Beyond the last point every notch is closed: the all-closed tail is met once the
        // tension exceeds every tension before it.
        let last = path.len() - 1;
        if path.is_complete() && path.total_angle(last) >= target_rad {
            let theta = if last > 0 {
                cont.state_at_angle(path, last - 1, target_rad)
                    .map(|p| p.theta)
                    .unwrap_or_else(|_| path.theta(last).to_vec())
            } else {
                path.theta(last).to_vec()
            };
            return Ok(Some(Reach {
                force_n: record,
                snap: record > path.tension(last),
                theta,
                point: last,
            }));
        }
        Ok(None)
    }
}

#[cfg(test)]
mod tests {
    use crate::Solver;

    /// The regression config `name`.toml of `tests/regressions/`, read from its text.
    fn regression(text: &str, name: &str) -> crate::Instrument {
        crate::Instrument::from_toml_str(
            text,
            &format!("{name}.toml"),
            std::path::Path::new("."),
            name,
        )
        .unwrap()
    }

    /// The force found reproduces the target angle through an ordinary force query, on
    /// the four samples at several angles.
    #[test]
    fn force_to_reach_inverts_the_loading_curve() {
        for name in ["sample-1", "sample-2", "sample-3", "sample-4"] {
            let model = crate::samples::instrument(name).unwrap().model().clone();
            let mut solver = Solver::new(&model);
            let max = model.theta_max_total();
            for frac in [0.1, 0.3, 0.6, 0.9, 0.99] {
                let target = frac * max;
                let r = solver.force_to_reach(target).unwrap().unwrap();
                let s = solver.loading(r.force_n).unwrap();
                if r.snap {
                    // At the fold the state is still short of the target; just above, past it.
                    let after = solver.loading(r.force_n * (1.0 + 1e-9)).unwrap();
                    assert!(after.theta_rad > target, "{name} {frac}");
                } else {
                    assert!(
                        (s.theta_rad - target).abs() < 1e-8,
                        "{name} {frac}: Θ = {} vs {target}",
                        s.theta_rad
                    );
                    let sum: f64 = r.theta.iter().sum();
                    assert!((sum - target).abs() < 1e-12);
                }
                // Just below, the loading state is short of the target.
                let below = solver.loading(r.force_n * (1.0 - 1e-6)).unwrap();
                assert!(below.theta_rad < target, "{name} {frac}");
            }
            assert!(solver.force_to_reach(max * 1.01).unwrap().is_none());
        }
    }

    /// A tube whose total angle peaks just past the target inside one step and falls back
    /// (a notch closes while the tension rises): with long steps neither end of that step
    /// reaches 180°, and the reach must still be found inside it, at the tension the
    /// default steps give. Regression test of a design-search candidate traced with a turn
    /// limit of 0.8 rad and steps twice the default (the reach was 0.5127 N instead of
    /// 0.49999 N).
    #[test]
    fn an_angle_that_peaks_past_the_target_inside_a_step_reaches_it() {
        let inst = regression(
            include_str!("../../tests/regressions/angle-peaks-inside-a-step.toml"),
            "angle-peaks-inside-a-step",
        );
        let model = inst.model();
        let target = std::f64::consts::PI;
        let d = crate::PathSettings::default();
        let base = crate::PathSettings {
            tol_moment_rel: 1e-8,
            tol_force_rel: 1e-8,
            force_ceiling_n: 7.5,
            angle_ceiling_rad: target,
            ..d
        };
        let long = crate::PathSettings {
            max_turn_rad: 0.8,
            step_max: 2.0 * d.step_max,
            step_initial: 2.0 * d.step_initial,
            ..base
        };
        let mut reference = Solver::with_settings(model, base).unwrap();
        let expected = reference.force_to_reach(target).unwrap().unwrap();
        let mut solver = Solver::with_settings(model, long).unwrap();
        let r = solver.force_to_reach(target).unwrap().unwrap();
        // The long steps' path does not show the crossing at a stored point: both ends of
        // the reach's segment lie below the target.
        let path = solver.loading_path().unwrap();
        assert!(path.total_angle(r.point) < target && path.total_angle(r.point + 1) < target);
        assert!(!r.snap && !expected.snap);
        assert!(
            (r.force_n - expected.force_n).abs() < 1e-7 * expected.force_n,
            "{} vs {}",
            r.force_n,
            expected.force_n
        );
        assert!(
            (expected.force_n - 0.49999).abs() < 1e-5,
            "{}",
            expected.force_n
        );
        assert!((r.theta.iter().sum::<f64>() - target).abs() < 1e-10);
        // The force query there confirms it, and just below the angle is short of it.
        let at = solver.loading(r.force_n * (1.0 + 1e-7)).unwrap();
        assert!(at.theta_rad >= target - 1e-7, "{}", at.theta_deg());
        let below = solver.loading(r.force_n * (1.0 - 1e-6)).unwrap();
        assert!(below.theta_rad < target, "{}", below.theta_deg());
    }

    /// A tube whose angle falls back along the path after a first snap-through: the first
    /// fold lands short of 180°, a second one carries it past. Regression test of a
    /// design-search candidate (the force of the first fold was reported).
    #[test]
    fn a_snap_that_lands_short_of_the_target_does_not_reach_it() {
        let inst = regression(
            include_str!("../../tests/regressions/snap-lands-short.toml"),
            "snap-lands-short",
        );
        let model = inst.model();
        let mut solver = Solver::new(model);
        let target = std::f64::consts::PI;
        let r = solver.force_to_reach(target).unwrap().unwrap();
        let f = r.force_n;
        let just_after = solver.loading(f * (1.0 + 1e-9)).unwrap();
        let just_before = solver.loading(f * (1.0 - 1e-9)).unwrap();
        assert!(
            just_after.theta_rad >= target - 1e-9,
            "{}",
            just_after.theta_deg()
        );
        assert!(just_before.theta_rad < target);
        // The first fold (0.1841 N) lands at 177.2°: the target needs the second one.
        assert!(f > 0.1845 && f < 0.1848, "{f}");
        assert!(r.snap);
    }
}
