use crate::{Instrument, ModelError, PathSettings, Residuals, Solver};

fn model_of(text: &str) -> crate::Model {
    Instrument::from_toml_str(text, "case.toml", std::path::Path::new("."), "case")
        .unwrap()
        .model()
        .clone()
}

fn sample(name: &str) -> crate::Model {
    crate::samples::instrument(name).unwrap().model().clone()
}

/// Sample 1's geometry with another `[material]`/`[effects]` tail.
fn sample_1_with(tail: &str) -> String {
    let text = crate::samples::SAMPLE_1;
    let head = &text[..text.find("[material]").unwrap()];
    format!("{head}{tail}")
}

#[test]
fn tensions_far_beyond_full_closure_meet_the_scaled_bounds() {
    let model = sample("sample-1");
    let mut solver = Solver::new(&model);
    for f in [1e4, 1e6, 1e15, 1e300] {
        let s = solver.loading(f).unwrap();
        assert!(s.residuals.ok(), "{f}: {:?}", s.residuals);
        assert_eq!(s.closed_notches(), (1..=6).collect::<Vec<_>>());
        assert!((s.theta_rad - model.theta_max_total()).abs() < 1e-12);
        assert!(s.residuals.force_n <= Residuals::FORCE_TOL_REL * f);
        for n in &s.notches {
            assert!(n.contact_moment_nmm > 0.0 && n.contact_moment_nmm.is_finite());
        }
    }
    // Loading and unloading from far above closure: the same all-closed shape.
    let back = solver.unloading(1e15, 1e12).unwrap();
    assert!(back.residuals.ok() && back.closed_notches().len() == 6);
}

#[test]
fn a_tension_whose_moments_overflow_is_an_input_error() {
    let model = sample("sample-1");
    let e = Solver::new(&model).loading(1e308).unwrap_err();
    assert!(matches!(e, ModelError::Unsolvable { .. }), "{e}");
    assert!(e.is_input_error());
    let m = e.to_string();
    assert!(
        m.contains("F_t = 1e308 N") && m.contains("not a finite number"),
        "{m}"
    );
}

/// A linear tube 10⁵ times stiffer than NiTi at rest closes near 1e5 N: past the old
/// fixed ceiling of 1e4 N, with moments whose rounding the old absolute corrector
/// tolerance (1e-11 N·mm) could not meet. The ceiling now scales with the force scale.
#[test]
fn a_stiff_tube_is_traced_to_full_closure() {
    let model = model_of(&sample_1_with(
        "[material]\nkind = \"linear\"\nyoungs_modulus_mpa = 1e9\n[effects]\nfriction = { mu = 0.31 }\n",
    ));
    assert!(model.force_scale_n > 1e5);
    let mut solver = Solver::new(&model);
    let path = solver.loading_path().unwrap();
    assert!(
        path.is_complete(),
        "{:?} {:?}",
        path.stopped(),
        path.ended()
    );
    let top = path.max_tension();
    assert!(top > 1e4, "{top}");
    let forces: Vec<f64> = (0..=20).map(|k| 1.1 * top * k as f64 / 20.0).collect();
    let states = solver.loading_curve(&forces).unwrap();
    assert!(states.iter().all(|s| s.residuals.ok()));
    assert_eq!(states.last().unwrap().closed_notches().len(), 6);
}

/// The tip-first example under a small tip load: the tension touches a level at a fold
/// and rises again. The fold locator once stored it as a fold pair of zero length (max,
/// min, max at one point); it is one fold now, no two stored folds coincide, there is no
/// snap-through backwards and no NaN from a segment without length.
#[test]
fn a_fold_where_the_tension_touches_a_level_is_one_fold() {
    let text = include_str!("../../../../configs/examples/tip-first.toml")
        .replace("[effects]\n", "[effects]\ntip_load = { force_n = 0.05 }\n");
    let model = model_of(&text);
    let mut solver = Solver::new(&model);
    let path = solver.loading_path().unwrap().clone();
    let touching = (1..path.len() - 1).find(|&k| {
        matches!(path.kind(k), crate::PointKind::FoldMax)
            && (path.tension(k) - 0.349055686833).abs() < 1e-9
    });
    let k = touching.expect("the case no longer has its fold at 0.349 N");
    assert_eq!(path.kind(k + 1), crate::PointKind::Closure(1));
    let coincident_folds = (1..path.len() - 1).any(|k| {
        let fold = |k: usize| {
            matches!(
                path.kind(k),
                crate::PointKind::FoldMax | crate::PointKind::FoldMin
            )
        };
        let same_angles = path
            .theta(k)
            .iter()
            .zip(path.theta(k + 1))
            .all(|(a, b)| (a - b).abs() <= 1e-9);
        fold(k) && fold(k + 1) && same_angles
    });
    assert!(!coincident_folds, "two folds stored at one point");
    let snaps = solver.snap_throughs().unwrap();
    for s in &snaps {
        assert!(s.theta_after_rad > s.theta_before_rad, "{s:?}");
    }
    for k in 0..path.len() - 1 {
        let f = 0.5 * (path.tension(k) + path.tension(k + 1));
        let s = solver.loading(f).unwrap();
        assert!(s.theta_rad.is_finite() && s.residuals.ok());
    }
}

/// `unloading` of the sequential solver with hysteresis takes the strains on the way
/// up from the path, which it traces first (it used to expect it traced, a panic).
#[test]
fn sequential_unloading_with_hysteresis_traces_the_path_it_needs() {
    let text = format!(
        "{}\n[model]\nsolver = \"sequential\"\n",
        crate::samples::SAMPLE_1
    );
    let model = model_of(&text);
    assert!(model.spec.hysteresis);
    let s = Solver::new(&model).unloading(0.3, 0.1).unwrap();
    assert!(s.residuals.ok() && s.theta_rad > 0.0);
}

#[test]
fn a_tension_beyond_a_path_that_stops_early_names_the_config_and_the_top() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/regressions/tracer-stops-early.toml"
    ))
    .unwrap();
    let model = model_of(&text);
    let mut solver = Solver::new(&model);
    let top = solver.loading_path().unwrap().max_tension();
    let e = solver.loading(2.0 * top).unwrap_err();
    assert!(e.is_input_error(), "{e}");
    let m = e.to_string();
    assert!(m.starts_with("case.toml: F_t = "), "{m}");
    let bound: f64 = m
        .split("ask for tensions up to ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("{m}"));
    assert!(bound <= top && bound > 0.9999 * top, "{bound} vs {top}");
    assert!(solver.loading(bound).unwrap().residuals.ok());
}

/// Continuation settings are checked when a solver takes them, naming the first one out
/// of range; the defaults pass.
#[test]
fn path_settings_are_checked_naming_the_field() {
    let model = sample("sample-1");
    assert!(Solver::with_settings(&model, PathSettings::default()).is_ok());
    for (settings, needle) in [
        (
            PathSettings {
                step_initial: 0.6,
                ..PathSettings::default()
            },
            "PathSettings.step_initial: 0.6 must be positive and at most step_max",
        ),
        (
            PathSettings {
                max_turn_rad: 2.0,
                ..PathSettings::default()
            },
            "PathSettings.max_turn_rad: 2 must lie in (0, π/2] rad",
        ),
        (
            PathSettings {
                tol_force_rel: f64::NAN,
                ..PathSettings::default()
            },
            "PathSettings.tol_force_rel: NaN must be a positive number",
        ),
        (
            PathSettings {
                newton_max_iter: 0,
                ..PathSettings::default()
            },
            "PathSettings.newton_max_iter: 0 must lie in 1..=100",
        ),
        (
            PathSettings {
                force_ceiling_n: 0.0,
                ..PathSettings::default()
            },
            "PathSettings.force_ceiling_n: 0 must be positive",
        ),
        (
            PathSettings {
                max_contraction: -1.0,
                ..PathSettings::default()
            },
            "PathSettings.max_contraction: -1 must be positive (∞ for none)",
        ),
    ] {
        let e = Solver::with_settings(&model, settings)
            .err()
            .unwrap()
            .to_string();
        assert!(e.starts_with(needle), "{e}");
    }
}

/// The counts of a trace add up: every accepted step stores one point, every step tried
/// is accepted or rejected, and the evaluations counted by part are the path's own
/// (the start and the reloads after rejected steps are the rest).
#[test]
fn a_trace_counts_its_steps_and_evaluations_by_part() {
    for (name, _, _) in crate::samples::SAMPLES {
        let model = sample(name);
        let mut s = Solver::new(&model);
        let path = s.loading_path().unwrap();
        let c = path.counts();
        assert_eq!(c.accepted_steps, path.len() - 1, "{name}");
        assert_eq!(c.accepted_steps + c.rejected_steps, path.steps(), "{name}");
        let events = (1..path.len())
            .filter(|&k| path.kind(k) != crate::PointKind::Step)
            .count();
        assert!(c.events >= 1 && c.events <= events, "{name}: {c:?}");
        let counted = c.accepted_evaluations + c.rejected_evaluations + c.event_evaluations;
        assert!(counted <= path.evaluations(), "{name}: {c:?}");
        // Each accepted step evaluates its corrected point at least once more than its
        // prediction; the rest is a few evaluations per reload.
        assert!(
            c.accepted_evaluations >= 2 * c.accepted_steps,
            "{name}: {c:?}"
        );
        let rest = path.evaluations() - counted;
        assert!(
            rest <= 2 * c.rejected_steps + c.events + 4,
            "{name}: {c:?}, rest {rest}"
        );
    }
}

/// A single query on a new solver ends its trace at the query where the state there is
/// proven the only equilibrium (solve/single.rs), and keeps no path; the next query
/// traces the whole path. A query the proof cannot settle keeps the path it traced on,
/// and its state carries the full path's flag. Every state is the full trace's.
#[test]
fn a_first_query_proven_unique_ends_its_trace_and_the_next_one_traces_in_full() {
    let model = sample("sample-2");
    let full = PathSettings {
        prove_single_queries: false,
        ..PathSettings::default()
    };
    let mut whole = Solver::with_settings(&model, full).unwrap();
    let mut solver = Solver::new(&model);
    let low = solver.loading(0.3).unwrap();
    assert!(solver.answered_before_closure && solver.load.path.is_none());
    assert_eq!(low, whole.loading(0.3).unwrap());
    let high = solver.loading(0.9).unwrap();
    assert!(solver.load.path.as_ref().unwrap().is_complete());
    assert_eq!(high, whole.loading(0.9).unwrap());
    // Tensions the whole path crosses again: never answered early, flagged all the same.
    let flagged: Vec<f64> = (1..=120)
        .map(|k| 1.2 * k as f64 / 120.0)
        .filter(|&f| whole.loading(f).unwrap().multiple_equilibria)
        .collect();
    assert!(flagged.len() >= 5, "{flagged:?}");
    for f in flagged {
        let mut one = Solver::new(&model);
        let s = one.loading(f).unwrap();
        assert!(s.multiple_equilibria, "{f}");
        assert!(
            !one.answered_before_closure && one.load.path.is_some(),
            "{f}"
        );
        assert_eq!(s, whole.loading(f).unwrap(), "{f}");
    }
}
