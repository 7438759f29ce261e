//! The physical checks of docs/model.md §8, on the paper's four samples and on
//! constructed instruments, plus closed-form and independent cross-checks.

mod common;

use common::{config, grid, instrument};

use sidenotch_model::internals::{Chain, SequentialOutcome, sequential_solve};
use sidenotch_model::{
    ContactMoment, Instrument, PathSettings, Phase, PointKind, Solver, State, samples,
};

fn sample_states(name: &str, fmax_factor: f64, steps: usize) -> Vec<State> {
    let (_, _, fmax) = samples::SAMPLES.iter().find(|s| s.0 == name).unwrap();
    let model = samples::instrument(name).unwrap().model().clone();
    let mut solver = Solver::new(&model);
    solver
        .loading_curve(&grid(fmax * fmax_factor, steps))
        .unwrap()
}

#[test]
fn zero_force_is_straight() {
    for (name, _, _) in samples::SAMPLES {
        let model = samples::instrument(name).unwrap().model().clone();
        let s = Solver::new(&model).loading(0.0).unwrap();
        let mut x = 0.0;
        for (j, n) in s.notches.iter().enumerate().rev() {
            let nm = &model.notches[j];
            assert_eq!(n.theta_rad, 0.0, "{name} notch {}", j + 1);
            assert!((n.o2[1] - nm.section.l_c_mm).abs() < 1e-14);
            assert!((n.o3[1] - nm.section.l_c_mm).abs() < 1e-14);
            x += nm.spec.beam_length_mm;
            assert!((n.o2[0] - x).abs() < 1e-12);
            x += nm.spec.tooth_height_mm;
            assert!((n.o3[0] - x).abs() < 1e-12);
        }
        assert_eq!(s.theta_rad, 0.0);
        assert_eq!(s.f_app1_n, 0.0);
    }
}

#[test]
fn loading_angle_is_non_decreasing_for_the_samples() {
    for (name, _, _) in samples::SAMPLES {
        let states = sample_states(name, 1.5, 600);
        for w in states.windows(2) {
            assert!(
                w[1].theta_rad >= w[0].theta_rad - 1e-12,
                "{name}: Θ({}) = {} < Θ({}) = {}",
                w[1].force_n,
                w[1].theta_deg(),
                w[0].force_n,
                w[0].theta_deg()
            );
        }
    }
}

#[test]
fn every_state_meets_the_residual_bounds() {
    for (name, _, fmax) in samples::SAMPLES {
        let model = samples::instrument(name).unwrap().model().clone();
        let mut solver = Solver::new(&model);
        let up = grid(fmax, 97);
        let forces: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
        for p in solver.history(&forces).unwrap() {
            let s = p.state.unwrap();
            assert!(
                s.residuals.ok(),
                "{name} {:?} at {} N: {:?}",
                p.phase,
                p.force_n,
                s.residuals
            );
        }
    }
}

#[test]
fn frictionless_wire_transmits_the_full_tension() {
    let text = samples::SAMPLE_1.replace("friction = { mu = 0.31 }", "");
    let model = instrument(&text).model().clone();
    let mut solver = Solver::new(&model);
    for s in solver.loading_curve(&grid(2.0, 40)).unwrap() {
        assert!((s.f_app1_n - s.force_n).abs() <= 1e-12 * (1.0 + s.force_n));
        for n in &s.notches {
            assert_eq!(n.friction_force_n, 0.0);
            assert!((n.tension_n - s.force_n).abs() <= 1e-12 * (1.0 + s.force_n));
        }
    }
}

/// Linear material: E_eq ≡ E in every state, and one notch without friction against an
/// independent scalar solve of `E I θ / L = F (l_c + β(θ) h/2)`.
#[test]
fn linear_material_single_notch_matches_an_independent_solve() {
    let e = 50_000.0;
    let text = config(
        2.3,
        1.8,
        &[(2.0, 1.2, 0.8)],
        &format!("[material]\nkind = \"linear\"\nyoungs_modulus_mpa = {e}\n"),
    );
    let model = instrument(&text).model().clone();
    let nm = &model.notches[0];
    let (i, l, lc, h) = (nm.section.inertia_mm4, 1.2, nm.section.l_c_mm, 0.8);
    let mut solver = Solver::new(&model);
    for f in [0.05, 0.2, 0.5, 1.0] {
        let s = solver.loading(f).unwrap();
        if s.notches[0].closed {
            continue;
        }
        assert!((s.notches[0].e_eq_mpa - e).abs() < 1e-9);
        // Bisection on θ: wrap angle over the clamp corner (−h, l_c) as in Eq. (42).
        let beta = |th: f64| {
            let p1 = [-h, lc];
            let p2 = [
                l * th.sin() / th - lc * th.sin(),
                l * (1.0 - th.cos()) / th + lc * th.cos(),
            ];
            let p3 = [p2[0] + h * th.cos(), p2[1] + h * th.sin()];
            let (a, b) = (
                [p2[0] - p1[0], p2[1] - p1[1]],
                [p3[0] - p2[0], p3[1] - p2[1]],
            );
            let q = [p3[0] - p1[0], p3[1] - p1[1]];
            let cross = a[0] * b[1] - a[1] * b[0];
            (2.0 * cross / ((a[0].hypot(a[1])) * q[0].hypot(q[1]))).max(0.0)
        };
        let r = |th: f64| e * i * th / l - f * (lc + beta(th) * h / 2.0);
        let (mut lo, mut hi) = (1e-9, l / lc);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if r(mid) > 0.0 { hi = mid } else { lo = mid }
        }
        assert!(
            (s.notches[0].theta_rad - 0.5 * (lo + hi)).abs() < 1e-10,
            "F = {f}"
        );
    }
}

#[test]
fn closure_caps_every_angle() {
    for (name, _, _) in samples::SAMPLES {
        let model = samples::instrument(name).unwrap().model().clone();
        let states = sample_states(name, 2.5, 200);
        for s in &states {
            for (j, n) in s.notches.iter().enumerate() {
                assert!(n.theta_rad <= model.notches[j].theta_max + 1e-15);
                if n.closed {
                    assert_eq!(n.theta_rad, model.notches[j].theta_max);
                    assert!(n.contact_moment_nmm >= -1e-9);
                }
            }
            assert!(s.theta_rad <= model.theta_max_total() + 1e-12);
        }
        let full = Solver::new(&model).loading(100.0).unwrap();
        assert_eq!(full.closed_notches().len(), model.len(), "{name} at 100 N");
        assert!((full.theta_rad - model.theta_max_total()).abs() < 1e-12);
    }
}

#[test]
fn unloading_bends_at_least_as_much_as_loading() {
    for (name, _, fmax) in samples::SAMPLES {
        let model = samples::instrument(name).unwrap().model().clone();
        let mut solver = Solver::new(&model);
        let up = grid(fmax, 60);
        let forces: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
        let hist = solver.history(&forces).unwrap();
        let (load, unload) = hist.split_at(up.len());
        for (l, u) in load.iter().zip(unload.iter().rev()) {
            assert_eq!(l.force_n, u.force_n);
            let (ls, us) = (l.state.as_ref().unwrap(), u.state.as_ref().unwrap());
            assert!(
                us.theta_rad >= ls.theta_rad - 1e-12,
                "{name} at {} N: unload {} < load {}",
                l.force_n,
                us.theta_deg(),
                ls.theta_deg()
            );
        }
        // The wire sticks right after the peak; at zero tension the tube is straight again.
        assert!(unload[1].state.as_ref().unwrap().stuck);
        assert!(
            unload
                .last()
                .unwrap()
                .state
                .as_ref()
                .unwrap()
                .theta_rad
                .abs()
                < 1e-12
        );
    }
}

/// Without friction and hysteresis both phases follow one curve: unloading retraces
/// loading wherever that curve crosses the tension once; where it crosses it several
/// times (snap-through), force control leaves a loop: unloading stays on the upper branch.
#[test]
fn without_friction_and_hysteresis_unloading_retraces_loading_except_across_snaps() {
    let text = samples::SAMPLE_2
        .replace("friction = { mu = 0.42 }", "")
        .replace("hysteresis = {}", "");
    let model = instrument(&text).model().clone();
    let mut solver = Solver::new(&model);
    let up = grid(1.2, 48);
    let forces: Vec<f64> = up.iter().chain(up.iter().rev().skip(1)).copied().collect();
    let hist = solver.history(&forces).unwrap();
    let mut loops = 0;
    for u in &hist[up.len()..] {
        let l = solver.loading(u.force_n).unwrap();
        let us = u.state.as_ref().unwrap();
        assert!(!us.stuck, "no friction, no stick");
        if l.multiple_equilibria {
            assert!(us.theta_rad >= l.theta_rad - 1e-12);
            loops += (us.theta_rad > l.theta_rad + 1e-6) as usize;
        } else {
            assert!(
                (us.theta_rad - l.theta_rad).abs() < 1e-12,
                "at {} N",
                u.force_n
            );
        }
    }
    assert!(loops > 0, "sample 2 snaps through: the loop must show");
}

#[test]
fn wire_moment_grows_towards_the_base_under_loading() {
    for (name, _, _) in samples::SAMPLES {
        for s in sample_states(name, 1.0, 80) {
            for w in s.notches.windows(2) {
                assert!(
                    w[1].moment_nmm >= w[0].moment_nmm - 1e-12,
                    "{name} at {} N",
                    s.force_n
                );
            }
        }
    }
}

fn closure_order(text: &str) -> Vec<usize> {
    let model = instrument(text).model().clone();
    let mut solver = Solver::new(&model);
    let path = solver.loading_path().unwrap();
    (0..path.len())
        .filter_map(|k| match path.kind(k) {
            PointKind::Closure(j) => Some(j + 1),
            _ => None,
        })
        .collect()
}

#[test]
fn identical_notches_close_base_first_and_tip_first_patterns_close_from_the_tip() {
    let extra = "[effects]\nfriction = { mu = 0.3 }\n";
    let equal = config(2.3, 2.0, &[(2.1, 1.2, 0.8); 5], extra);
    assert_eq!(closure_order(&equal), vec![5, 4, 3, 2, 1]);
    let tip_first: Vec<(f64, f64, f64)> =
        (0..5).map(|k| (2.2 - 0.06 * k as f64, 1.2, 0.8)).collect();
    assert_eq!(
        closure_order(&config(2.3, 2.0, &tip_first, extra)),
        vec![1, 2, 3, 4, 5]
    );
    // The paper's sample 4 (decreasing depths) closes tip-first too.
    assert_eq!(closure_order(samples::SAMPLE_4), vec![1, 2, 3, 4, 5, 6]);
}

/// Wherever the sequential algorithm has a solution, the path state equals it; at
/// several of the paper's forces it has none (docs/model.md §5).
#[test]
fn path_state_equals_the_sequential_algorithm_where_it_has_a_solution() {
    for (name, _, fmax) in samples::SAMPLES {
        let model = samples::instrument(name).unwrap().model().clone();
        let mut solver = Solver::new(&model);
        let chain = Chain::loading(&model, Phase::Load);
        let mut missing = 0;
        for f in grid(fmax, 20) {
            let s = solver.loading(f).unwrap();
            match sequential_solve(&chain, f, ContactMoment::Statics).unwrap() {
                SequentialOutcome::Solved {
                    chain: ch,
                    f_app1_n,
                } => {
                    for (a, b) in ch.theta.iter().zip(&s.notches) {
                        assert!((a - b.theta_rad).abs() <= 1e-9, "{name} at {f} N");
                    }
                    assert!((f_app1_n - s.f_app1_n).abs() <= 1e-9);
                }
                SequentialOutcome::NoSolution {
                    f_t_below_n,
                    f_t_above_n,
                    ..
                } => {
                    assert!(f_t_below_n < f && f < f_t_above_n);
                    missing += 1;
                }
            }
        }
        assert!(
            (1..=11).contains(&missing),
            "{name}: {missing} forces without a sequential solution"
        );
    }
}

/// The snap-through force is a property of the path, not of the force grid.
#[test]
fn snap_through_is_found_at_the_same_force_whatever_the_grid() {
    let model = samples::instrument("sample-1").unwrap().model().clone();
    let mut solver = Solver::new(&model);
    let snaps = solver.snap_throughs().unwrap();
    assert!(!snaps.is_empty());
    let first = snaps[0];
    assert!(first.theta_after_rad > first.theta_before_rad + 0.01);
    for step in [0.1, 0.037, 0.013, 0.004] {
        let forces: Vec<f64> = (0..)
            .map(|k| k as f64 * step)
            .take_while(|f| *f <= 1.5)
            .collect();
        let mut fresh = Solver::new(&model);
        let states = fresh.loading_curve(&forces).unwrap();
        // The largest jump of Θ between consecutive forces brackets a snap-through force.
        let (k, _) = states
            .windows(2)
            .enumerate()
            .map(|(k, w)| (k, w[1].theta_rad - w[0].theta_rad))
            .fold((0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
        let (lo, hi) = (forces[k], forces[k + 1]);
        assert!(
            snaps.iter().any(|s| s.force_n > lo && s.force_n <= hi),
            "grid {step}: jump in ({lo}, {hi}]"
        );
        // Every state depends on its force only: to the corrector's tolerance along a
        // curve (its queries guess from the ones before), to the last bit where each
        // query starts from its own guess.
        let mut own = Solver::with_settings(
            &model,
            PathSettings {
                guess_from_recent_queries: false,
                ..PathSettings::default()
            },
        )
        .unwrap();
        let own_states = own.loading_curve(&forces).unwrap();
        for (s, o) in states.iter().zip(&own_states) {
            let again = solver.loading(s.force_n).unwrap();
            assert_eq!(again.theta_rad.to_bits(), o.theta_rad.to_bits());
            assert!((again.theta_rad - s.theta_rad).abs() <= 1e-9);
        }
    }
}

#[test]
fn strong_friction_states_stay_on_the_traced_curve() {
    let text = samples::SAMPLE_1.replace("mu = 0.31", "mu = 0.6");
    let model = instrument(&text).model().clone();
    let mut solver = Solver::new(&model);
    let up = grid(4.0, 80);
    let forces: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
    for p in solver.history(&forces).unwrap() {
        assert!(p.state.unwrap().residuals.ok());
    }
}

#[test]
fn effects_change_the_model_as_defined() {
    // depth_offset is the same as cutting every notch deeper.
    let offset =
        samples::SAMPLE_3.replace("[effects]", "[effects]\ndepth_offset = { dg_mm = 0.03 }");
    let deeper = samples::SAMPLE_3
        .replace("depth_mm = 1.94", "depth_mm = 1.97")
        .replace("depth_mm = 2.02", "depth_mm = 2.05")
        .replace(
            "depth_mm = 2.05\nbeam_length_mm = 1.21",
            "depth_mm = 2.08\nbeam_length_mm = 1.21",
        )
        .replace(
            "depth_mm = 2.08\nbeam_length_mm = 1.14",
            "depth_mm = 2.11\nbeam_length_mm = 1.14",
        )
        .replace("depth_mm = 2.12", "depth_mm = 2.15")
        .replace("depth_mm = 2.14", "depth_mm = 2.17");
    let (a, b) = (
        instrument(&offset).model().clone(),
        instrument(&deeper).model().clone(),
    );
    for (x, y) in a.notches.iter().zip(&b.notches) {
        assert!((x.spec.depth_mm - y.spec.depth_mm).abs() < 1e-12);
    }
    let sa = Solver::new(&a).loading(1.5).unwrap();
    let sb = Solver::new(&b).loading(1.5).unwrap();
    assert!((sa.theta_rad - sb.theta_rad).abs() < 1e-12);
    let base = Solver::new(&samples::instrument("sample-3").unwrap().model().clone())
        .loading(1.5)
        .unwrap();
    assert!(sa.theta_rad > base.theta_rad, "deeper notches bend more");

    // initial_set: every beam rests at θ0.
    let set = instrument(
        &samples::SAMPLE_1.replace("[effects]", "[effects]\ninitial_set = { theta0_deg = 2.0 }"),
    )
    .model()
    .clone();
    let rest = Solver::new(&set).loading(0.0).unwrap();
    for n in &rest.notches {
        assert!((n.theta_rad - 2f64.to_radians()).abs() < 1e-14);
        assert!(n.strain.abs() < 1e-15);
    }
    // insert_stiffness stiffens, wire_offset shortens the lever arm: both bend less.
    let f = 0.6;
    let plain = Solver::new(&samples::instrument("sample-1").unwrap().model().clone())
        .loading(f)
        .unwrap();
    for extra in [
        "insert_stiffness = { ei_nmm2 = 30.0 }",
        "wire_offset = { dw_mm = 0.3 }",
    ] {
        let m = instrument(&samples::SAMPLE_1.replace("[effects]", &format!("[effects]\n{extra}")))
            .model()
            .clone();
        let s = Solver::new(&m).loading(f).unwrap();
        assert!(s.theta_rad < plain.theta_rad, "{extra}");
        assert!(s.residuals.ok());
    }
    // initial_set with an insert: the rest angle is where the two moments balance.
    let both = instrument(&samples::SAMPLE_1.replace(
        "[effects]",
        "[effects]\ninitial_set = { theta0_deg = 2.0 }\ninsert_stiffness = { ei_nmm2 = 40.0 }",
    ))
    .model()
    .clone();
    let rest = Solver::new(&both).loading(0.0).unwrap();
    for (j, n) in rest.notches.iter().enumerate() {
        assert!(n.theta_rad > 0.0 && n.theta_rad < 2f64.to_radians());
        assert!(n.beam_moment_nmm.abs() < 1e-12, "notch {}", j + 1);
    }
}

#[test]
fn linear_material_states_report_the_constant_modulus() {
    let text = samples::SAMPLE_1
        .replace(
            "kind = \"superelastic\"\npreset = \"niti-annealed\"",
            "kind = \"linear\"\nyoungs_modulus_mpa = 34000",
        )
        .replace("hysteresis = {}", "");
    let model = instrument(&text).model().clone();
    for s in Solver::new(&model).loading_curve(&grid(3.0, 30)).unwrap() {
        for n in &s.notches {
            assert!((n.e_eq_mpa - 34_000.0).abs() < 1e-9);
        }
    }
}

/// A measured curve holding exactly the preset's points (loading branch and, as the
/// unloading branch, the reverse-plateau line) gives the preset's states, loading and
/// unloading: the CSV path, the branch handling and the fibre-wise unloading agree.
#[test]
fn measured_curve_with_the_preset_points_reproduces_the_preset() {
    let dir = tempfile::tempdir().unwrap();
    let k = (230.0 - 180.0) / (0.060 - 0.0052941);
    let top = 0.2;
    let csv = format!(
        "strain,stress_mpa,branch\n0,0,load\n0.012353,420,load\n0.065,470,load\n{top},{},load\n0.0052941,180,unload\n0.060,230,unload\n{top},{},unload\n",
        470.0 + 10_000.0 * (top - 0.065),
        230.0 + k * (top - 0.060)
    );
    std::fs::write(dir.path().join("niti.csv"), csv).unwrap();
    let text = samples::SAMPLE_2.replace("preset = \"niti-annealed\"", "curve_csv = \"niti.csv\"");
    let measured = Instrument::from_toml_str(&text, "m.toml", dir.path(), "m")
        .unwrap()
        .model()
        .clone();
    let preset = samples::instrument("sample-2").unwrap().model().clone();
    let up = grid(1.2, 24);
    let forces: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
    let a = Solver::new(&measured).history(&forces).unwrap();
    let b = Solver::new(&preset).history(&forces).unwrap();
    for (x, y) in a.iter().zip(&b) {
        let (sx, sy) = (x.state.as_ref().unwrap(), y.state.as_ref().unwrap());
        assert!(
            (sx.theta_rad - sy.theta_rad).abs() < 1e-9,
            "{:?} {} N",
            x.phase,
            x.force_n
        );
    }
}

/// The tip load's moments and their derivatives against finite differences, and one notch
/// against an independent solve: `E I θ / L = F (l_c + β h/2) − P h_1`.
#[test]
fn tip_load_moments_and_derivatives() {
    let text = samples::SAMPLE_3.replace("[effects]", "[effects]\ntip_load = { force_n = 0.2 }");
    let model = instrument(&text).model().clone();
    let chain = Chain::loading(&model, Phase::Load);
    let n = model.len();
    let theta: Vec<f64> = (0..n).map(|j| 0.1 + 0.07 * j as f64).collect();
    let mut ev = sidenotch_model::internals::ChainEval::new(n);
    chain.eval(0.7, &theta, &mut ev);
    let h1 = model.notches[0].spec.tooth_height_mm;
    assert!((ev.external[0] + 0.2 * h1).abs() < 1e-12);
    for i in 0..n {
        let hstep = 1e-7;
        let mut tp = theta.clone();
        tp[i] += hstep;
        let mut e2 = sidenotch_model::internals::ChainEval::new(n);
        chain.eval(0.7, &tp, &mut e2);
        for j in 0..n {
            let fd = (e2.external[j] - ev.external[j]) / hstep;
            assert!(
                (fd - ev.dexternal(j, i)).abs() < 1e-5,
                "∂M_{j}/∂θ_{i}: {fd} vs {}",
                ev.dexternal(j, i)
            );
        }
    }
    // At zero tension the tube bends backwards; the states meet the residuals.
    let mut solver = Solver::new(&model);
    let rest = solver.loading(0.0).unwrap();
    assert!(rest.theta_rad < 0.0 && rest.residuals.ok());
    let plain = Solver::new(&samples::instrument("sample-3").unwrap().model().clone())
        .loading(1.5)
        .unwrap();
    let loaded = solver.loading(1.5).unwrap();
    assert!(loaded.theta_rad < plain.theta_rad && loaded.residuals.ok());
    // Wherever the sequential algorithm has a solution it is the path state.
    let chain = Chain::loading(&model, Phase::Load);
    for f in grid(4.0, 20) {
        let s = solver.loading(f).unwrap();
        if let SequentialOutcome::Solved { chain: ch, .. } =
            sequential_solve(&chain, f, ContactMoment::Statics).unwrap()
        {
            for (a, b) in ch.theta.iter().zip(&s.notches) {
                assert!((a - b.theta_rad).abs() <= 1e-9, "at {f} N");
            }
        }
    }
    // One linear notch without friction: a scalar equation in θ.
    let e = 50_000.0;
    let one = config(
        2.3,
        1.8,
        &[(2.0, 1.2, 0.8)],
        &format!(
            "[material]\nkind = \"linear\"\nyoungs_modulus_mpa = {e}\n[effects]\ntip_load = {{ force_n = 0.05 }}\n"
        ),
    );
    let m1 = instrument(&one).model().clone();
    let nm = &m1.notches[0];
    let (i, l, lc, h) = (nm.section.inertia_mm4, 1.2, nm.section.l_c_mm, 0.8);
    let s = Solver::new(&m1).loading(0.4).unwrap();
    let beta = s.notches[0].beta_rad;
    let th = s.notches[0].theta_rad;
    let r = e * i * th / l - (s.f_app1_n * (lc + beta * h / 2.0) - 0.05 * h);
    assert!(r.abs() < 1e-9, "{r}");
}

#[test]
fn visiting_a_loading_curve_hands_its_states_in_order_and_refuses_before_solving() {
    let model = samples::instrument("sample-2").unwrap().model().clone();
    // Not sorted: the visit follows the order asked for.
    let forces = [0.6, 0.1, 1.2, 0.0, 0.6];
    let collected = Solver::new(&model).loading_curve(&forces).unwrap();
    let mut visited = Vec::new();
    Solver::new(&model)
        .loading_curve_each(&forces, |s| visited.push(s))
        .unwrap();
    assert_eq!(visited.len(), forces.len());
    for ((a, b), f) in visited.iter().zip(&collected).zip(forces) {
        assert_eq!(a.force_n, f);
        assert_eq!(a.theta_rad, b.theta_rad);
        assert_eq!(a.multiple_equilibria, b.multiple_equilibria);
    }
    // A bad tension anywhere is refused before any state is handed over.
    let mut seen = 0;
    let err = Solver::new(&model)
        .loading_curve_each(&[0.2, 0.4, -1.0], |_| seen += 1)
        .unwrap_err();
    assert_eq!(seen, 0);
    assert!(err.to_string().contains("≥ 0"), "{err}");
}
