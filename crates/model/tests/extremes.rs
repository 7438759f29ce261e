//! Extreme but valid instruments and loads: 1 and 40 notches, μ up to 1, tensions up to
//! 100 N (every notch closed) and down to 10⁻⁹ N, depths within 1 µm of their limits, a
//! measured curve with a flat plateau. Each must give a result that meets the invariants,
//! or an honest error naming the state (never a panic, a NaN or an endless loop: the
//! tracer's iterations are bounded).

use sidenotch_model::{Instrument, Model, Phase, Solver, State};

fn model(text: &str) -> Model {
    let inst =
        Instrument::from_toml_str(text, "extreme.toml", std::path::Path::new("."), "extreme")
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
    inst.model().clone()
}

fn tube(od: f64, id: f64, notches: &[(f64, f64, f64)], rest: &str) -> String {
    let mut t = format!("[tube]\nouter_diameter_mm = {od}\ninner_diameter_mm = {id}\n");
    for (g, l, h) in notches {
        t += &format!("[[notches]]\ndepth_mm = {g}\nbeam_length_mm = {l}\ntooth_height_mm = {h}\n");
    }
    t + rest
}

const NITI: &str =
    "[material]\nkind = \"superelastic\"\npreset = \"niti-annealed\"\n[effects]\nhysteresis = {}\n";

fn check(model: &Model, s: &State) {
    assert!(s.theta_rad.is_finite() && s.f_app1_n.is_finite());
    assert!(s.residuals.ok(), "{:?} at {} N", s.residuals, s.force_n);
    for (j, n) in s.notches.iter().enumerate() {
        assert!(n.theta_rad.is_finite());
        assert!(n.theta_rad <= model.notches[j].theta_max * (1.0 + 1e-9) + 1e-12);
    }
}

/// Load to `f_max` and back on `steps` forces each way; every state checked.
fn load_and_unload(model: &Model, f_max: f64, steps: usize) -> Vec<State> {
    let mut series: Vec<(Phase, f64)> = (0..=steps)
        .map(|k| (Phase::Load, f_max * k as f64 / steps as f64))
        .collect();
    series.extend(
        (0..steps)
            .rev()
            .map(|k| (Phase::Unload, f_max * k as f64 / steps as f64)),
    );
    let points = Solver::new(model).history_phased(&series).unwrap();
    let states: Vec<State> = points.into_iter().filter_map(|p| p.state).collect();
    assert_eq!(states.len(), 2 * steps + 1);
    for s in &states {
        check(model, s);
    }
    states
}

#[test]
fn one_notch_and_forty_notches_load_to_100_newtons_and_back() {
    for n in [1usize, 40] {
        let notches = vec![(2.1, 1.0, 0.8); n];
        let text = tube(
            2.3,
            2.0,
            &notches,
            &format!("{NITI}friction = {{ mu = 0.2 }}\n"),
        );
        let m = model(&text);
        let states = load_and_unload(&m, 100.0, 100);
        let top = &states[100];
        assert_eq!(
            top.closed_notches().len(),
            n,
            "{n} notches: every notch closed at 100 N"
        );
        assert!((top.theta_rad - m.theta_max_total()).abs() < 1e-9 * m.theta_max_total());
        assert!(
            states.last().unwrap().theta_rad.abs() < 1e-9,
            "back to straight at 0 N"
        );
    }
}

#[test]
fn friction_up_to_one_gives_states_or_reports_non_convergence() {
    for mu in [0.45, 0.7, 1.0] {
        let text = tube(
            2.3,
            2.0,
            &[(2.15, 1.1, 1.7), (2.15, 1.18, 0.67), (2.16, 1.18, 0.69)],
            &format!("{NITI}friction = {{ mu = {mu} }}\n"),
        );
        let m = model(&text);
        let forces: Vec<f64> = (0..=100).map(|k| 10.0 * k as f64 / 100.0).collect();
        match Solver::new(&m).loading_curve(&forces) {
            Ok(states) => {
                for s in &states {
                    check(&m, s);
                }
                // Strong friction keeps tension from the tip: less bending than μ = 0 would give.
                assert!(states[50].f_app1_n < states[50].force_n);
            }
            Err(e) if e.is_unsolved() => {
                assert!(e.to_string().contains("θ ="), "{e}")
            }
            Err(e) => panic!("μ = {mu}: {e}"),
        }
    }
}

#[test]
fn tiny_tensions_bend_a_little_and_linearly() {
    let text = tube(
        2.3,
        2.0,
        &[(2.15, 1.1, 1.7), (2.15, 1.18, 0.67)],
        &format!("{NITI}friction = {{ mu = 0.3 }}\n"),
    );
    let m = model(&text);
    let s = Solver::new(&m).loading_curve(&[1e-9, 2e-9]).unwrap();
    for x in &s {
        check(&m, x);
    }
    assert!(s[0].theta_rad > 0.0 && s[0].theta_rad < 1e-6);
    // Linear elastic at the origin: twice the tension, twice the angle.
    assert!(
        (s[1].theta_rad / s[0].theta_rad - 2.0).abs() < 1e-6,
        "{} {}",
        s[0].theta_rad,
        s[1].theta_rad
    );
}

#[test]
fn depths_within_a_micrometre_of_their_limits_solve() {
    let (od, id) = (2.3, 2.0);
    let wall = 0.5 * (od - id);
    for g in [wall + 1e-6, od - 1e-6] {
        let text = tube(
            od,
            id,
            &[(g, 1.0, 1.0), (2.0, 1.0, 1.0)],
            &format!("{NITI}friction = {{ mu = 0.2 }}\n"),
        );
        let m = model(&text);
        let states = load_and_unload(&m, 100.0, 50);
        assert!(states.iter().all(|s| s.theta_rad >= 0.0));
    }
}

#[test]
fn a_measured_curve_with_a_flat_plateau_solves() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("flat.csv"),
        "strain,stress_mpa\n0,0\n0.01,420\n0.06,420\n0.08,700\n",
    )
    .unwrap();
    let text = tube(
        2.3,
        2.0,
        &[(2.15, 1.1, 1.7), (2.15, 1.18, 0.67), (2.13, 1.28, 0.76)],
        "[material]\nkind = \"superelastic\"\ncurve_csv = \"flat.csv\"\n[effects]\nfriction = { mu = 0.2 }\n",
    );
    let path = dir.path().join("flat.toml");
    std::fs::write(&path, &text).unwrap();
    let m = Instrument::load(&path).unwrap().model().clone();
    let states = load_and_unload(&m, 5.0, 100);
    assert!(states[100].theta_rad > 0.5, "bends past the plateau");
}
