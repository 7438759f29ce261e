//! Instruments that once broke the tracer (each config in `tests/regressions/` says how),
//! and what their paths must do now.

mod common;

use common::grid;

use sidenotch_model::{Instrument, PathSettings, PointKind, Solver};

fn regression(name: &str) -> sidenotch_model::Model {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/regressions")
        .join(name);
    Instrument::load(&p).unwrap().model().clone()
}

/// A step of the path once jumped over a fold hidden between its ends (notch 1 of this
/// sample closes after a fold at 4.54 N): the state at 4.0 N came out with notch 1 open
/// beyond closure. The corrector's distance limit now refines such steps.
#[test]
fn regression_hidden_fold_inside_a_step() {
    let model = regression("hidden-fold.toml");
    let mut solver = Solver::new(&model);
    let folds = solver.loading_path().unwrap().folds();
    assert!(
        folds
            .iter()
            .any(|f| f.maximum && (f.force_n - 4.54).abs() < 0.01),
        "{folds:?}"
    );
    for f in [4.0, 4.19, 4.3] {
        let s = solver.loading(f).unwrap();
        assert!(s.residuals.ok());
        for (j, n) in s.notches.iter().enumerate() {
            assert!(
                n.theta_rad <= model.notches[j].theta_max + 1e-15,
                "{f} N notch {}",
                j + 1
            );
        }
        assert!(
            !s.notches[0].closed,
            "notch 1 closes only beyond the fold at 4.54 N"
        );
    }
    let up = grid(4.0, 20);
    let forces: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
    assert!(
        solver
            .history(&forces)
            .unwrap()
            .iter()
            .all(|p| p.state.as_ref().unwrap().residuals.ok())
    );
}

/// A notch that unloads from closure: the unloading law met the loading law exactly at
/// the closure angle, and the corrector cycled across that kink.
#[test]
fn regression_unloading_from_closure_with_a_kink_at_theta_max() {
    let model = regression("unload-kink-at-closure.toml");
    let up = grid(5.231145039310067, 30);
    let forces: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
    let hist = Solver::new(&model).history(&forces).unwrap();
    assert!(
        hist.iter()
            .all(|p| p.state.as_ref().unwrap().residuals.ok())
    );
}

/// A fold before a closure inside one step: past the closure the step's end lies on the
/// branch with the notch still open, where the tension rises again, so the step's ends
/// showed no fold. The maximum of 1.262407 N before notch 8 closes went unlocated (the
/// highest stored point was 1.262327 N), and a force query between the two found the
/// state after the closure. The tension's rate at the closure now shows the fold (the
/// step is shortened until it is located).
#[test]
fn regression_a_fold_before_a_closure_that_the_step_ends_do_not_show() {
    let model = regression("unload-kink-at-closure.toml");
    let mut solver = Solver::new(&model);
    let path = solver.loading_path().unwrap();
    let folds = path.folds();
    let fold = *folds
        .iter()
        .find(|f| f.maximum && (f.force_n - 1.2624).abs() < 1e-3)
        .unwrap_or_else(|| panic!("no fold at 1.2624 N: {folds:?}"));
    assert!((fold.force_n - 1.262407).abs() < 1e-6, "{fold:?}");
    assert_eq!(path.kind(fold.point), PointKind::FoldMax);
    assert_eq!(path.kind(fold.point + 1), PointKind::Closure(7));
    // Between the highest point of a trace that misses the fold and the fold: the branch
    // before notch 8 closes, below the fold's angle.
    let s = solver.loading(1.26237).unwrap();
    assert!(s.residuals.ok());
    assert!(!s.notches[7].closed);
    assert!(
        s.theta_rad < fold.theta_rad,
        "{} ≥ {}",
        s.theta_rad,
        fold.theta_rad
    );
    assert!(s.multiple_equilibria);
    let snaps = solver.snap_throughs().unwrap();
    assert!(
        snaps
            .iter()
            .any(|t| (t.force_n - fold.force_n).abs() < 1e-9),
        "{snaps:?}"
    );
}

/// The fold locator once failed in its corrector inside an accepted step of this design;
/// the trace now shortens the step instead of giving up, and completes.
#[test]
fn regression_fold_locator_failure_shortens_the_step() {
    let model = regression("fold-locator-fails.toml");
    let mut solver = Solver::new(&model);
    assert!(solver.loading_path().unwrap().is_complete());
    let states = solver.loading_curve(&grid(0.3, 30)).unwrap();
    assert!(states.iter().all(|s| s.residuals.ok()));
    assert!((states[30].theta_rad - model.theta_max_total()).abs() < 1e-9);
}

/// A closure on an unstable branch left a contact moment of ~1e-10 N·mm (the corrector's
/// noise with a 1e-9 tolerance); the next step read it as a reopening and the path
/// retraced itself to rest. Contact noise now scales with the tolerance and a reopening
/// needs a falling contact moment: both tolerances trace the same curve.
#[test]
fn regression_no_spurious_reopening_at_the_noise_level() {
    let model = regression("spurious-reopen.toml");
    let target = std::f64::consts::PI;
    let mut forces = Vec::new();
    for tol in [1e-11, 1e-9] {
        let settings = sidenotch_model::PathSettings {
            tol_moment_nmm: tol,
            ..Default::default()
        };
        let mut solver = Solver::with_settings(&model, settings).unwrap();
        let path = solver.loading_path().unwrap();
        assert!(path.is_complete(), "tol {tol}");
        forces.push(solver.force_to_reach(target).unwrap().unwrap().force_n);
    }
    assert!((forces[0] - forces[1]).abs() < 1e-6, "{forces:?}");
    assert!((forces[0] - 1.7913).abs() < 1e-3, "{forces:?}");
}

/// A notch closes and its contact moment rises and falls below zero within the next long
/// step: the reopening was located at the closure point (its bracket started at zero) and
/// the path retraced itself to rest. Such a step is now shortened.
#[test]
fn regression_reopening_inside_the_step_after_a_closure() {
    let model = regression("reopen-inside-a-step.toml");
    let mut solver = Solver::new(&model);
    let path = solver.loading_path().unwrap();
    assert!(path.is_complete());
    // No point of the path goes back to negative tension.
    assert!((0..path.len()).all(|k| path.f_app1(k) >= 0.0));
    let states = solver.loading_curve(&grid(0.4, 80)).unwrap();
    assert!(states.iter().all(|s| s.residuals.ok()));
    let at = solver.loading(0.17).unwrap();
    assert!(at.residuals.ok() && at.theta_deg() > 160.0);
}

/// Notch 2 reopens inside the step in which notch 3 closes (issue: a design that failed
/// its own verification at 0.149 N): the reopening comes first on the path, and every
/// state of the design's 400-tension verification grid meets the bounds.
#[test]
fn regression_a_reopening_before_a_closure_in_the_same_step() {
    let model = regression("reopen-before-a-closure.toml");
    let mut solver = Solver::new(&model);
    let path = solver.loading_path().unwrap();
    let kinds: Vec<PointKind> = (0..path.len()).map(|k| path.kind(k)).collect();
    let reopen = kinds.iter().position(|k| *k == PointKind::Reopen(1));
    let closure = kinds.iter().position(|k| *k == PointKind::Closure(2));
    assert!(reopen.is_some() && reopen < closure, "{kinds:?}");
    // 0 to 0.6 N: past the tension that closes every notch (0.369 N).
    let states = solver.loading_curve(&grid(0.6, 400)).unwrap();
    assert!(states.iter().all(|s| s.residuals.ok()));
}

#[test]
fn regression_a_tracer_failure_far_above_the_asked_tensions_keeps_the_path_below() {
    let m = regression("tracer-stops-early.toml");
    let mut s = Solver::new(&m);
    let path = s.loading_path().unwrap();
    let why = path.stopped().expect("this path stops early").to_string();
    let stop = path.max_tension();
    assert!(why.contains("corrector"), "{why}");
    assert!(stop > 1.0, "stops at {stop} N");
    // The failure carries the chain's state as data, the same numbers as its message.
    let failed = path
        .stopped_state()
        .expect("a corrector failure has a state")
        .clone();
    assert_eq!(failed.theta_rad.len(), m.len());
    assert_eq!(failed.closed.len(), m.len());
    assert!(failed.f_app1_n.is_finite() && failed.f_app1_n > 0.0);
    assert!(
        why.contains(&format!("F_app1 = {:.6e} N", failed.f_app1_n)),
        "{why}"
    );
    assert!(
        why.contains(&format!("closed = {:?}", failed.closed_notches())),
        "{why}"
    );
    let states = s.loading_curve(&[1e-6, 2e-6, 0.5 * stop]).unwrap();
    for st in &states {
        assert!(st.residuals.ok());
    }
    let e = s.loading(2.0 * stop).unwrap_err();
    // A valid config the path does not answer at this tension: an input error that names
    // the config and what to ask for instead.
    assert!(matches!(e, sidenotch_model::ModelError::Unsolvable { .. }));
    assert_eq!(e.failed_state(), Some(&failed));
    assert!(
        e.is_input_error() && e.to_string().contains("ask for tensions up to"),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("beyond the traced equilibrium path, which stops at"),
        "{e}"
    );
}

/// Two designs whose paths turned back onto themselves after a notch closed on a falling
/// tension and reopened at once (each config says where): the path went back to rest
/// (F_app1 < 0), and the part seemed never to reach 180°. The step after a fold had
/// converged onto a neighbouring branch; the corrector's contraction test
/// (`PathSettings::max_contraction`) halves such a step, and a path that turns back all the
/// same is traced again with short steps. Either way it must reach full closure and agree
/// with a trace of short steps throughout (an independent run of the tracer) at every
/// tension below its largest (at that fold maximum the state is ill-conditioned, so 0.99
/// of it).
#[test]
fn regression_a_path_that_turns_back_after_a_reopening_is_traced_again() {
    let short = PathSettings {
        step_max: 0.01,
        step_initial: 0.01,
        ..Default::default()
    };
    let untested = PathSettings {
        max_contraction: f64::INFINITY,
        max_chord_excess_rad: f64::INFINITY,
        fold_pairs_from_cubic: false,
        ..Default::default()
    };
    // With the contraction test each is traced once; without it (and the chord and fold
    // pair tests, which catch it too) the first turns back on its first trace and is
    // traced again, the second did with an earlier build (no longer: it checks the
    // tracer's path there all the same).
    for (name, reach_n, twice_untested) in [
        ("turns-back-after-a-reopening.toml", 0.225199398, true),
        ("turns-back-after-a-reopening-2.toml", 0.400373403, false),
    ] {
        for (settings, twice) in [(PathSettings::default(), false), (untested, twice_untested)] {
            let model = regression(name);
            let mut solver = Solver::with_settings(&model, settings).unwrap();
            let path = solver.loading_path().unwrap();
            assert!(path.is_complete() && path.stopped().is_none(), "{name}");
            assert_eq!(path.counts().traced_twice, twice, "{name}");
            assert!((0..path.len()).all(|k| path.f_app1(k) >= 0.0), "{name}");
            let top = path.max_tension();
            let mut reference = Solver::with_settings(&model, short).unwrap();
            assert!(reference.loading_path().unwrap().is_complete(), "{name}");
            assert!((reference.loading_path().unwrap().max_tension() - top).abs() < 1e-9);
            for f in grid(0.99 * top, 60) {
                let (a, b) = (solver.loading(f).unwrap(), reference.loading(f).unwrap());
                assert!(a.residuals.ok(), "{name} at {f} N");
                assert!((a.theta_rad - b.theta_rad).abs() < 1e-9, "{name} at {f} N");
                assert_eq!(
                    a.multiple_equilibria, b.multiple_equilibria,
                    "{name} at {f} N"
                );
            }
            // The design question the part failed: the force that reaches 180°.
            let r = solver.force_to_reach(std::f64::consts::PI).unwrap();
            let f = r.expect("reaches 180°").force_n;
            assert!((f - reach_n).abs() < 1e-8, "{name}: {f} N");
        }
    }
}

/// A step aimed at the closure its tangent predicts (`PathSettings::aim_at_closures`)
/// ends on the closure that stepping past it and locating it finds: on the samples and
/// on every regression config, the same contact events and folds in the same order at
/// the same tensions, and the same states at tensions between them, in fewer
/// evaluations wherever the path reaches full closure.
#[test]
fn aimed_closure_steps_trace_the_same_path_in_fewer_evaluations() {
    let past = PathSettings {
        aim_at_closures: false,
        ..Default::default()
    };
    let mut models: Vec<(String, sidenotch_model::Model)> = sidenotch_model::samples::SAMPLES
        .iter()
        .map(|(name, _, _)| {
            let inst = sidenotch_model::samples::instrument(name).unwrap();
            (name.to_string(), inst.model().clone())
        })
        .collect();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/regressions");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|f| f.ends_with(".toml"))
        .collect();
    files.sort();
    models.extend(files.iter().map(|f| (f.clone(), regression(f))));
    for (name, model) in &models {
        let mut aimed = Solver::new(model);
        let mut stepped = Solver::with_settings(model, past).unwrap();
        let (a, b) = (
            aimed.loading_path().unwrap(),
            stepped.loading_path().unwrap(),
        );
        let events = |p: &sidenotch_model::Path| -> Vec<(PointKind, f64)> {
            (1..p.len())
                .filter(|&k| p.kind(k) != PointKind::Step)
                .map(|k| (p.kind(k), p.tension(k)))
                .collect()
        };
        let (ea, eb) = (events(a), events(b));
        let kinds = |e: &[(PointKind, f64)]| e.iter().map(|x| x.0).collect::<Vec<_>>();
        assert_eq!(kinds(&ea), kinds(&eb), "{name}");
        for ((kind, fa), (_, fb)) in ea.iter().zip(&eb) {
            assert!(
                (fa - fb).abs() <= 1e-9 * fa.abs().max(1.0),
                "{name} {kind:?}: {fa} vs {fb}"
            );
        }
        // (A path that stalls before full closure takes its steps until it fails: its
        // count says nothing.)
        assert_eq!(a.is_complete(), b.is_complete(), "{name}");
        assert!(
            !a.is_complete() || a.evaluations() < b.evaluations(),
            "{name}: {} aimed, {} stepped past",
            a.evaluations(),
            b.evaluations()
        );
        // Midway between consecutive stored tensions of the aimed path, below its highest.
        let top = a.max_tension().min(b.max_tension());
        let forces: Vec<f64> = (1..a.len())
            .map(|k| 0.5 * (a.tension(k - 1) + a.tension(k)))
            .filter(|&f| f > 0.0 && f < 0.99 * top)
            .collect();
        let (sa, sb) = (
            aimed.loading_curve(&forces).unwrap(),
            stepped.loading_curve(&forces).unwrap(),
        );
        for (f, (x, y)) in forces.iter().zip(sa.iter().zip(&sb)) {
            assert!(x.residuals.ok() && y.residuals.ok(), "{name} at {f} N");
            // Where the tension is nearly flat in the angle, the queries' tolerance on it
            // (10⁻¹³ of F) moves Θ by dΘ/dF · F · 10⁻¹³ each (near a fold of
            // `jumps-to-another-branch.toml`, dΘ/dF · F ≈ 2 · 10⁵ rad).
            let above = aimed.loading(f * (1.0 + 1e-7)).unwrap().theta_rad;
            let flat = ((above - x.theta_rad) / 1e-7).abs() * 2e-13;
            assert!(
                (x.theta_rad - y.theta_rad).abs() <= 1e-8 + flat,
                "{name} at {f} N: Θ {} vs {}",
                x.theta_rad,
                y.theta_rad
            );
        }
    }
}

/// A path that goes round a loop (it meets a contact event again at the state where it
/// met it before) is traced again with short steps, as one that turns back is: the first
/// config looped at the default steps, the second with a turn limit of 0.45 rad (both
/// with the design search's ceilings), before the chord and fold pair tests of a trial
/// step (`PathSettings::max_chord_excess_rad`, `fold_pairs_from_cubic`), which now halve
/// the step that jumped. Without those tests each loops and is traced again; with them
/// each is traced once. Either way it agrees with a trace of short steps at every tension
/// below the smaller of their largest, in far fewer evaluations than the loop's 50 000
/// steps, and the force that reaches 180° is the short steps'.
#[test]
fn regression_a_path_that_goes_round_a_loop_is_traced_again() {
    let design = PathSettings {
        force_ceiling_n: 7.5,
        angle_ceiling_rad: std::f64::consts::PI,
        ..Default::default()
    };
    let short = PathSettings {
        step_max: 0.01,
        step_initial: 0.01,
        ..design
    };
    let wide = PathSettings {
        max_turn_rad: 0.45,
        ..design
    };
    let untested = |s: PathSettings| PathSettings {
        max_chord_excess_rad: f64::INFINITY,
        fold_pairs_from_cubic: false,
        ..s
    };
    for (name, settings, twice) in [
        ("loops-at-default-steps.toml", design, false),
        ("loops-at-default-steps.toml", untested(design), true),
        ("loops-after-a-reopening.toml", wide, false),
        ("loops-after-a-reopening.toml", untested(wide), true),
    ] {
        let model = regression(name);
        let mut solver = Solver::with_settings(&model, settings).unwrap();
        let path = solver.loading_path().unwrap();
        assert_eq!(path.counts().traced_twice, twice, "{name}");
        assert!(path.stopped().is_none(), "{name}");
        assert!(path.evaluations() < 2000, "{name}: {}", path.evaluations());
        let mut reference = Solver::with_settings(&model, short).unwrap();
        // Both end at the first point past 180° at a record tension, which the steps set.
        let top = path
            .max_tension()
            .min(reference.loading_path().unwrap().max_tension());
        for f in grid(0.99 * top, 60) {
            let (a, b) = (solver.loading(f).unwrap(), reference.loading(f).unwrap());
            assert!((a.theta_rad - b.theta_rad).abs() < 1e-6, "{name} at {f} N");
        }
        let r = solver
            .force_to_reach(std::f64::consts::PI)
            .unwrap()
            .expect("reaches 180°");
        let expected = reference
            .force_to_reach(std::f64::consts::PI)
            .unwrap()
            .unwrap();
        assert!(r.snap && expected.snap, "{name}");
        assert!(
            (r.force_n - expected.force_n).abs() < 1e-7 * expected.force_n,
            "{name}"
        );
    }
    // The first at the default steps without the ceilings: it closes fully, in both ways.
    let model = regression("loops-at-default-steps.toml");
    for settings in [PathSettings::default(), untested(PathSettings::default())] {
        let mut solver = Solver::with_settings(&model, settings).unwrap();
        assert!(solver.loading_path().unwrap().is_complete());
        let r = solver
            .force_to_reach(std::f64::consts::PI)
            .unwrap()
            .unwrap();
        assert!((r.force_n - 0.985108642).abs() < 1e-8, "{}", r.force_n);
    }
}

/// Two long steps that passed the turn, reach and contraction tests but left the path
/// (design-search candidates traced with longer steps than the defaults; each config says
/// where): one spanned the fold pair of a snap-through with the tension rising at both
/// ends, one converged onto another branch at nearly the same tension. The fold pair
/// test (`PathSettings::fold_pairs_from_cubic`) halves both (the jump's step shows a
/// fold pair in its cubic too), the chord test (`PathSettings::max_chord_excess_rad`) the
/// jump: the force that reaches 180° is then the default steps', and without the tests
/// (the fold pair test, or both for the jump) it is not.
#[test]
fn regression_a_long_step_that_hides_a_fold_pair_or_jumps_to_another_branch_is_halved() {
    let design = PathSettings {
        tol_moment_rel: 1e-8,
        tol_force_rel: 1e-8,
        force_ceiling_n: 7.5,
        angle_ceiling_rad: std::f64::consts::PI,
        ..Default::default()
    };
    let pair = PathSettings {
        max_turn_rad: 0.6,
        step_max: 1.5 * design.step_max,
        step_initial: 1.5 * design.step_initial,
        ..design
    };
    let jump = PathSettings {
        max_turn_rad: 0.5,
        ..design
    };
    for (name, long, without) in [
        (
            "fold-pair-inside-a-long-step.toml",
            pair,
            PathSettings {
                fold_pairs_from_cubic: false,
                ..pair
            },
        ),
        (
            "jumps-to-another-branch.toml",
            jump,
            PathSettings {
                max_chord_excess_rad: f64::INFINITY,
                fold_pairs_from_cubic: false,
                ..jump
            },
        ),
    ] {
        let model = regression(name);
        let reach = |settings| {
            let mut solver = Solver::with_settings(&model, settings).unwrap();
            solver
                .force_to_reach(std::f64::consts::PI)
                .unwrap()
                .map(|r| (r.force_n, r.snap))
        };
        let (f, snap) = reach(design).expect("reaches 180°");
        let (g, long_snap) = reach(long).expect("reaches 180° with long steps");
        assert!(
            (f - g).abs() < 1e-7 * f && snap == long_snap,
            "{name}: {g} vs {f}"
        );
        let off = reach(without);
        assert!(
            off.is_none_or(|(h, s)| (h - f).abs() > 1e-4 * f || s != snap),
            "{name}: {off:?} without the test"
        );
    }
}
