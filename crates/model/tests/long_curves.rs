//! A long loading curve is solved in blocks on every core (`Solver::loading_curve_each`):
//! the states are those a solve of each tension alone gives, in the order of the
//! tensions, and on a failure the caller has seen exactly the states before it.

use sidenotch_model::{PathSettings, Solver, samples};

/// The θ_j of the states of a curve against those solved one by one: to the last bit
/// where every query starts from its own Hermite guess, to the corrector's tolerance where
/// the curve's queries start from guesses corrected by the queries before them.
#[test]
fn a_long_curve_solved_in_blocks_is_the_states_solved_one_by_one() {
    for (guess_from_recent_queries, bound) in [(false, 0.0), (true, 1e-9)] {
        let settings = PathSettings {
            guess_from_recent_queries,
            ..PathSettings::default()
        };
        for (name, _, fmax) in samples::SAMPLES {
            let inst = samples::instrument(name).expect("sample");
            let model = inst.model();
            // Not sorted: blocks must keep the caller's order.
            let forces: Vec<f64> = (0..3001)
                .map(|k| fmax * ((k * 7919) % 3001) as f64 / 3000.0)
                .collect();
            assert!(forces.len() >= sidenotch_model::PARALLEL_STATES);
            let curve = Solver::with_settings(model, settings)
                .expect("settings")
                .loading_curve(&forces)
                .expect("solves");
            assert_eq!(curve.len(), forces.len());
            let mut alone = Solver::with_settings(model, settings).expect("settings");
            for k in (0..forces.len()).step_by(97) {
                let s = alone.loading(forces[k]).expect("solves");
                let c = &curve[k];
                assert_eq!(c.force_n, forces[k], "{name}: order kept at {k}");
                assert_eq!(
                    c.multiple_equilibria, s.multiple_equilibria,
                    "{name} at {k}"
                );
                assert!(c.residuals.ok(), "{name} at {k}: {:?}", c.residuals);
                for (a, b) in c.notches.iter().zip(&s.notches) {
                    assert!(
                        (a.theta_rad - b.theta_rad).abs() <= bound,
                        "{name} at {} N (recent queries {guess_from_recent_queries}): {} vs {}",
                        forces[k],
                        a.theta_rad,
                        b.theta_rad
                    );
                }
            }
        }
    }
}

#[test]
fn a_failure_in_a_long_curve_comes_after_every_state_before_it() {
    let inst = samples::instrument("sample-1").expect("sample");
    // A path traced no further than about 1 N: the tensions above it have no state.
    let settings = PathSettings {
        force_ceiling_n: 1.0,
        ..PathSettings::default()
    };
    let forces: Vec<f64> = (0..2000).map(|k| 2.0 * k as f64 / 2000.0).collect();
    let mut alone = Solver::with_settings(inst.model(), settings).expect("valid settings");
    let first_failing = forces
        .iter()
        .position(|&f| alone.loading(f).is_err())
        .expect("2 N is above the ceiling");
    // Inside a block of 128 tensions, not at its start.
    assert!(
        first_failing > 1000 && first_failing % 128 != 0,
        "{first_failing}"
    );
    let mut seen = Vec::new();
    let err = Solver::with_settings(inst.model(), settings)
        .expect("valid settings")
        .loading_curve_each(&forces, |s| seen.push(s.force_n))
        .expect_err("the tensions above the ceiling fail");
    assert_eq!(seen, forces[..first_failing].to_vec());
    // The error names the first tension without a state.
    assert!(
        err.to_string().contains(&format!(
            "F_t = {} N: beyond the traced",
            forces[first_failing]
        )),
        "{err}"
    );
}

/// A history's unloading points are solved in one workspace that guesses from the points
/// before: the states `unloading` gives one by one, to the corrector's tolerance (to the
/// last bit where every query starts from its own guess).
#[test]
fn a_history_unloads_through_the_states_solved_one_by_one() {
    for (guess_from_recent_queries, bound) in [(false, 0.0), (true, 1e-9)] {
        let settings = PathSettings {
            guess_from_recent_queries,
            ..PathSettings::default()
        };
        for (name, _, fmax) in samples::SAMPLES {
            let model = samples::instrument(name).expect("sample").model().clone();
            let up: Vec<f64> = (0..=300).map(|k| fmax * k as f64 / 300.0).collect();
            let cycle: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
            let hist = Solver::with_settings(&model, settings)
                .expect("settings")
                .history(&cycle)
                .expect("solves");
            let mut alone = Solver::with_settings(&model, settings).expect("settings");
            // From the point after the peak (at the peak itself the history reports the
            // peak state unstuck, `unloading` stuck: the same state).
            for p in hist[up.len() + 1..].iter().step_by(7) {
                let h = p.state.as_ref().expect("a state");
                let s = alone.unloading(fmax, p.force_n).expect("solves");
                assert_eq!(
                    (h.stuck, h.multiple_equilibria),
                    (s.stuck, s.multiple_equilibria),
                    "{name} at {} N",
                    p.force_n
                );
                for (a, b) in h.notches.iter().zip(&s.notches) {
                    assert!(
                        (a.theta_rad - b.theta_rad).abs() <= bound,
                        "{name} unloading at {} N (recent queries {guess_from_recent_queries}): {} vs {}",
                        p.force_n,
                        a.theta_rad,
                        b.theta_rad
                    );
                }
            }
        }
    }
}
