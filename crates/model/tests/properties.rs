//! Property tests over random valid instruments: geometry, material (superelastic preset
//! or linear), friction μ ≤ 0.45 with or without hysteresis, and forces. For every one:
//! Θ(F) is non-decreasing under loading; the unloading angle is at least the loading angle
//! at the same force; every θ_j ≤ L_j / l_c,j; Θ is continuous in F away from the
//! snap-throughs and closures the solver reports; every state meets the residual bounds
//! of docs/model.md §5; and μ = 0 ⇔ F_app1 = F_t. Where the model's equations make a property
//! conditional, the condition is stated at the test (a dip of Θ needs a reopening notch;
//! unloading ≥ loading is checked for equal depths, with the counter-example pinned).

use proptest::prelude::*;
use sidenotch_model::{Instrument, Model, ModelError, Phase, Solver, State};

/// The value of a solve; a reported non-convergence (an honest error naming the state,
/// about 1 % of random geometries, see docs/reliability.md) skips the case.
macro_rules! solved {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            // A valid config the solver cannot solve at the state asked for.
            Err(e) if e.is_unsolved() => {
                return Err(TestCaseError::reject("non-convergence reported"))
            }
            Err(e) => panic!("{e}"),
        }
    };
}

#[derive(Debug, Clone)]
struct Case {
    od: f64,
    id: f64,
    notches: Vec<(f64, f64, f64)>,
    superelastic: bool,
    modulus_or_scale: f64,
    mu: f64,
    hysteresis: bool,
}

impl Case {
    fn toml(&self) -> String {
        let mut t = format!(
            "[tube]\nouter_diameter_mm = {}\ninner_diameter_mm = {}\n",
            self.od, self.id
        );
        for (g, l, h) in &self.notches {
            t += &format!(
                "[[notches]]\ndepth_mm = {g}\nbeam_length_mm = {l}\ntooth_height_mm = {h}\n"
            );
        }
        if self.superelastic {
            t += &format!(
                "[material]\nkind = \"superelastic\"\npreset = \"niti-annealed\"\nplateau_scale = {}\n",
                self.modulus_or_scale
            );
        } else {
            t += &format!(
                "[material]\nkind = \"linear\"\nyoungs_modulus_mpa = {}\n",
                self.modulus_or_scale
            );
        }
        t += "[effects]\n";
        if self.mu > 0.0 {
            t += &format!("friction = {{ mu = {} }}\n", self.mu);
        }
        if self.hysteresis && self.superelastic {
            t += "hysteresis = {}\n";
        }
        t
    }

    fn model(&self) -> Model {
        let text = self.toml();
        let inst = Instrument::from_toml_str(&text, "case.toml", std::path::Path::new("."), "case")
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        inst.model().clone()
    }
}

/// Cases per property: 96, or `PROPTEST_CASES` (e.g. 3000 for a long run).
fn case_count() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(96)
}

/// Friction up to which Θ(F) is non-decreasing for every instrument generated here
/// (3 000 cases; a counter-example at μ = 0.27 is pinned below).
const MONOTONE_MU: f64 = 0.1;

fn cases() -> impl Strategy<Value = Case> {
    (
        1.5f64..3.0,
        0.55f64..0.92,
        proptest::collection::vec((0.05f64..0.95, 0.3f64..1.6, 0.3f64..2.5), 1..8),
        any::<bool>(),
        0.0f64..1.0,
        prop_oneof![Just(0.0), 0.0f64..0.45],
        any::<bool>(),
    )
        .prop_map(|(od, ratio, raw, superelastic, m, mu, hysteresis)| {
            let id = od * ratio;
            let t = 0.5 * (od - id);
            let notches = raw
                .into_iter()
                .map(|(a, l, h)| (t + (od - t) * (0.02 + 0.93 * a), l, h))
                .collect();
            Case {
                od,
                id,
                notches,
                superelastic,
                modulus_or_scale: if superelastic {
                    0.5 + m
                } else {
                    2e4 + 1.8e5 * m
                },
                mu,
                hysteresis,
            }
        })
}

/// A force range that reaches well into bending: up to 1.2 × the largest tension on the
/// traced loading path where the path ends with every notch closed (any tension holds
/// then), else up to the path's end (a very stiff notch can need more than the tracer's
/// tension ceiling, and tensions beyond are refused with an error); at most 100 N.
fn force_range(model: &Model) -> Result<f64, ModelError> {
    let mut s = Solver::new(model);
    let path = s.loading_path()?;
    let top = path.max_tension().max(1e-3);
    let range = if path.is_complete() {
        1.2 * top
    } else {
        top * (1.0 - 1e-9)
    };
    // The tensions of the extreme cases reach 100 N; stiffer tubes are cut there.
    Ok(range.min(100.0))
}

fn check_state(model: &Model, s: &State, what: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        s.residuals.ok(),
        "{what}: residuals {:?} at {} N",
        s.residuals,
        s.force_n
    );
    for (j, nt) in s.notches.iter().enumerate() {
        let max = model.notches[j].theta_max;
        prop_assert!(
            nt.theta_rad <= max * (1.0 + 1e-9) + 1e-12,
            "{what}: θ_{} = {} > {max}",
            j + 1,
            nt.theta_rad
        );
        prop_assert!(nt.theta_rad.is_finite());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: case_count(), max_global_rejects: 200, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(20261213), ..ProptestConfig::default() })]

    #[test]
    fn loading_is_monotone_capped_and_in_equilibrium(case in cases()) {
        let model = case.model();
        let top = solved!(force_range(&model));
        let forces: Vec<f64> = (0..=120).map(|k| top * k as f64 / 120.0).collect();
        let mut solver = Solver::new(&model);
        let states = solved!(solver.loading_curve(&forces));
        let snaps = solved!(solver.snap_throughs());
        for w in states.windows(2) {
            // Θ is non-decreasing with little friction. With more, the model's own
            // equations let it fall while the pull rises: as proximal notches bend, their
            // wrap angles take tension from the tip (e^{−μβ}) and a distal notch unbends
            // (pinned below), a closed notch can reopen (docs/model.md §8), and force control can
            // snap to a branch of smaller total angle.
            if case.mu <= MONOTONE_MU && !snaps.iter().any(|sn| sn.force_n > w[0].force_n - 1e-12 && sn.force_n <= w[1].force_n + 1e-12) {
                prop_assert!(
                    w[1].theta_rad >= w[0].theta_rad - 1e-9,
                    "Θ falls from {} to {} between {} and {} N\n{}",
                    w[0].theta_rad, w[1].theta_rad, w[0].force_n, w[1].force_n, case.toml()
                );
            }
        }
        for s in &states {
            check_state(&model, s, "loading")?;
        }
    }

    #[test]
    fn unloading_bends_at_least_as_much_as_loading(case in cases(), peak in 0.2f64..1.0) {
        // Eqs. (25)–(27) reverse the friction term s·f_j·l_c,j on unloading; where the
        // lever arms l_c,j differ from notch to notch that term can outweigh the higher
        // tension and a base notch bends slightly less (see the pinned counter-example
        // below): the property is checked where every notch has the same depth and the
        // friction is light.
        let mut case = case;
        let g0 = case.notches[0].0;
        for n in &mut case.notches {
            n.0 = g0;
        }
        // With strong friction the tension taken by the wrap angles can do the same with
        // equal depths (the second pinned counter-example, μ = 0.41).
        case.mu = case.mu.min(MONOTONE_MU);
        let model = case.model();
        let f_peak = peak * solved!(force_range(&model));
        let ups: Vec<f64> = (0..=40).map(|k| f_peak * k as f64 / 40.0).collect();
        let mut series: Vec<(Phase, f64)> = ups.iter().map(|&f| (Phase::Load, f)).collect();
        series.extend(ups.iter().rev().skip(1).map(|&f| (Phase::Unload, f)));
        let points = solved!(Solver::new(&model).history_phased(&series));
        let (load, unload) = points.split_at(ups.len());
        for (u, l) in unload.iter().zip(load.iter().rev().skip(1)) {
            let (Some(su), Some(sl)) = (&u.state, &l.state) else { continue };
            prop_assert!((u.force_n - l.force_n).abs() < 1e-12);
            prop_assert!(su.theta_rad >= sl.theta_rad - 1e-7, "unloading {} < loading {} at {} N\n{}", su.theta_rad, sl.theta_rad, u.force_n, case.toml());
            check_state(&model, su, "unloading")?;
        }
    }

    #[test]
    fn the_angle_is_continuous_away_from_the_reported_events(case in cases(), at in 0.05f64..0.95) {
        let model = case.model();
        let top = solved!(force_range(&model));
        let f = at * top;
        let eps = 1e-7 * top;
        let mut solver = Solver::new(&model);
        let snaps = solved!(solver.snap_throughs());
        let s = solved!(solver.loading_curve(&[f - eps, f, f + eps]));
        let near_snap = snaps.iter().any(|sn| (sn.force_n - f).abs() <= 2.0 * eps);
        let closing = s[0].closed_notches() != s[2].closed_notches();
        if !near_snap && !closing {
            let jump = (s[2].theta_rad - s[0].theta_rad).abs();
            // A bound far above any smooth slope of these instruments (rad per N × 2ε).
            prop_assert!(jump < 1e-3, "Θ jumps by {jump} rad across {} ± {eps} N with no event\n{}", f, case.toml());
        }
    }

    #[test]
    fn the_wire_keeps_its_tension_exactly_when_frictionless(case in cases(), at in 0.1f64..1.0) {
        let model = case.model();
        let f = at * solved!(force_range(&model));
        let s = solved!(Solver::new(&model).loading(f));
        if case.mu == 0.0 {
            prop_assert!((s.f_app1_n - s.force_n).abs() <= 1e-12 * f.max(1.0), "μ = 0 but F_app1 = {} ≠ F_t = {}", s.f_app1_n, s.force_n);
        } else if s.theta_rad > 1e-6 {
            prop_assert!(s.f_app1_n < s.force_n, "μ = {} but F_app1 = F_t = {}", case.mu, s.force_n);
        }
    }
}

/// The counter-example to "unloading ≥ loading" under Eqs. (25)–(27): a shallow distal
/// notch (large l_c,1) before a deep one, linear material, little friction. Unloading
/// raises the tip tension (F_app1) as it should, yet the base notch bends less, because
/// the reversed friction term −f_j·l_c,j outweighs it. Pinned so that a change of the
/// friction law shows up here.
#[test]
fn unloading_can_bend_a_base_notch_slightly_less_when_lever_arms_differ() {
    let case = Case {
        od: 2.714331217924625,
        id: 1.492882169858544,
        notches: vec![
            (0.7506143691768309, 0.3, 0.3),
            (2.207424165133041, 0.3, 0.3),
        ],
        superelastic: false,
        modulus_or_scale: 157209.5884527412,
        mu: 0.006691134254678245,
        hysteresis: false,
    };
    let model = case.model();
    let peak = 2837.691396664387;
    let f = 425.6537090740044;
    let series = [(Phase::Load, f), (Phase::Load, peak), (Phase::Unload, f)];
    let p = Solver::new(&model).history_phased(&series).unwrap();
    let (load, unload) = (p[0].state.as_ref().unwrap(), p[2].state.as_ref().unwrap());
    assert!(unload.f_app1_n > load.f_app1_n);
    assert!(unload.notches[0].theta_rad > load.notches[0].theta_rad);
    assert!(unload.notches[1].theta_rad < load.notches[1].theta_rad);
    let dip = (load.theta_rad - unload.theta_rad) / load.theta_rad;
    assert!(dip > 0.0 && dip < 1e-3, "relative dip {dip}");
}

/// The counter-example to "Θ(F) non-decreasing" at moderate friction (μ = 0.27): a thin,
/// soft tube whose middle notch takes more and more wrap angle, so that less tension
/// reaches the tip and the distal notch unbends while the pull rises; no notch is closed
/// and no snap-through lies in between.
#[test]
fn friction_can_unbend_the_tip_while_the_pull_rises() {
    let case = Case {
        od: 1.5,
        id: 0.8250000000000001,
        notches: vec![
            (1.271272586209045, 1.5727466636609757, 1.3293540521145324),
            (1.2189190796020097, 1.414847105925978, 2.237494078626518),
            (1.1233282836341363, 0.3, 0.3),
        ],
        superelastic: true,
        modulus_or_scale: 0.5,
        mu: 0.2706561466617356,
        hysteresis: false,
    };
    let model = case.model();
    let mut solver = Solver::new(&model);
    let s = solver.loading_curve(&[1.22, 1.28]).unwrap();
    assert!(
        solver
            .snap_throughs()
            .unwrap()
            .iter()
            .all(|sn| sn.force_n < 1.22 || sn.force_n > 1.28)
    );
    assert!(
        s.iter()
            .all(|x| x.closed_notches().is_empty() && x.residuals.ok())
    );
    assert!(
        s[1].theta_rad < s[0].theta_rad - 0.2,
        "{} → {}",
        s[0].theta_rad,
        s[1].theta_rad
    );
    assert!(
        s[1].notches[0].theta_rad < s[0].notches[0].theta_rad,
        "the tip notch unbends"
    );
    assert!(
        s[1].notches[1].theta_rad > s[0].notches[1].theta_rad,
        "the middle notch bends on"
    );
}

/// The second counter-example to "unloading ≥ loading": six notches of one depth,
/// superelastic without hysteresis, μ = 0.41, unloading on the grid of the property test:
/// at 77 N the unloading angle is 1.5 % below the loading one, because the loading curve
/// falls before the peak (strong friction) and static friction then holds the peak's shape.
#[test]
fn strong_friction_can_leave_unloading_below_loading_with_equal_depths() {
    let g = 1.7872640231299293;
    let case = Case {
        od: 2.7290019356917687,
        id: 2.2985716557649387,
        notches: vec![
            (g, 0.3, 0.3),
            (g, 1.2861348220715352, 1.9276192327863952),
            (g, 1.0226554301057755, 1.878103711604997),
            (g, 0.3, 0.3),
            (g, 1.41556807169795, 1.8953534664092517),
            (g, 1.4262291727513328, 0.3),
        ],
        superelastic: true,
        modulus_or_scale: 1.3625006441163445,
        mu: 0.40751289017551473,
        hysteresis: false,
    };
    let model = case.model();
    let peak = 0.8123584628246331 * force_range(&model).unwrap();
    let k = (0..=40)
        .min_by_key(|&k| ((peak * k as f64 / 40.0 - 77.174).abs() * 1e6) as i64)
        .unwrap();
    let f = peak * k as f64 / 40.0;
    assert!((f - 77.174).abs() < 0.01, "{f}");
    let ups: Vec<f64> = (0..=40).map(|i| peak * i as f64 / 40.0).collect();
    let mut series: Vec<(Phase, f64)> = ups.iter().map(|&x| (Phase::Load, x)).collect();
    series.extend(ups.iter().rev().skip(1).map(|&x| (Phase::Unload, x)));
    let p = Solver::new(&model).history_phased(&series).unwrap();
    let (load, unload) = (
        p[k].state.as_ref().unwrap(),
        p[80 - k].state.as_ref().unwrap(),
    );
    assert!((p[80 - k].force_n - f).abs() < 1e-9);
    assert!(load.residuals.ok() && unload.residuals.ok());
    // Static friction holds the peak's shape on the way down, and with μ = 0.41 the
    // loading curve itself falls between 77 N and the peak: the held shape bends less
    // than the loading state at 77 N.
    let at_peak = p[40].state.as_ref().unwrap();
    assert!(unload.stuck);
    assert!((unload.theta_rad - at_peak.theta_rad).abs() < 1e-9);
    assert!(at_peak.theta_rad < load.theta_rad);
    assert!(
        unload.theta_rad < load.theta_rad - 0.02,
        "{} vs {}",
        unload.theta_rad,
        load.theta_rad
    );
}

/// A random instrument with the physics beyond the paper: the fiber law with its own
/// compression side, planar or on-axis cuts, a temperature, per-notch rest angles and a
/// small fixed-direction tip force.
#[derive(Debug, Clone)]
struct Beyond {
    base: Case,
    on_axis: bool,
    fiber: bool,
    r_c: f64,
    temperature_c: f64,
    rest_deg: Vec<f64>,
    wrench: (f64, f64),
}

impl Beyond {
    fn toml(&self) -> String {
        let mut t = self.base.toml();
        if self.on_axis {
            t = t.replacen(
                "inner_diameter_mm",
                "cut = \"on-axis\"\ninner_diameter_mm",
                1,
            );
        }
        let mut material = format!("temperature_c = {}\n", self.temperature_c);
        if self.fiber {
            material += &format!(
                "compression_ratio = {}\n[model]\nsection_law = \"fiber\"\n",
                self.r_c
            );
        }
        t = t.replace("[effects]\n", &format!("{material}[effects]\n"));
        let rest: Vec<String> = self.rest_deg.iter().map(|v| v.to_string()).collect();
        t += &format!("notch_set = {{ theta0_deg = [{}] }}\n", rest.join(", "));
        t += &format!(
            "tip_wrench = {{ fx_n = {}, fy_n = {}, m_nmm = 0 }}\n",
            self.wrench.0, self.wrench.1
        );
        t
    }
}

fn beyond_cases() -> impl Strategy<Value = Beyond> {
    (
        cases(),
        0.7f64..1.3,
        any::<bool>(),
        any::<bool>(),
        0.8f64..2.0,
        10.0f64..60.0,
        proptest::collection::vec(-3.0f64..5.0, 8),
        (-0.02f64..0.02, -0.02f64..0.02),
    )
        .prop_map(
            |(mut base, scale, on_axis, fiber, r_c, temperature_c, rest, wrench)| {
                base.superelastic = true;
                base.hysteresis = true;
                base.modulus_or_scale = scale;
                let n = base.notches.len();
                Beyond {
                    base,
                    on_axis,
                    fiber,
                    r_c,
                    temperature_c,
                    rest_deg: rest[..n].to_vec(),
                    wrench,
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: case_count() / 2, max_global_rejects: 200, failure_persistence: None, rng_seed: proptest::test_runner::RngSeed::Fixed(20261218), ..ProptestConfig::default() })]

    /// Every state of a load–unload history meets the residual bounds and the closure caps,
    /// and a stroke query returns the state of that stroke.
    #[test]
    fn beyond_the_paper_states_meet_the_residuals(case in beyond_cases(), peak in 0.3f64..1.0) {
        let text = case.toml();
        let inst = match Instrument::from_toml_str(&text, "case.toml", std::path::Path::new("."), "case") {
            Ok(i) => i,
            // A rest angle or tip force that closes a short notch at rest, a temperature
            // below the alloy's A_f for a low plateau scale: refused as input.
            Err(e) if e.is_input_error() => return Err(TestCaseError::reject("refused config")),
            Err(e) => panic!("{e}\n{text}"),
        };
        let model = inst.model();
        let top = match force_range(model) {
            Ok(t) => t,
            Err(e) if e.is_input_error() => return Err(TestCaseError::reject("refused at rest")),
            Err(e) if e.is_unsolved() => { let _ = e; return Err(TestCaseError::reject("non-convergence reported")) }
            Err(e) => panic!("{e}"),
        };
        let f_peak = peak * top;
        let ups: Vec<f64> = (0..=16).map(|k| f_peak * k as f64 / 16.0).collect();
        let mut series: Vec<(Phase, f64)> = ups.iter().map(|&f| (Phase::Load, f)).collect();
        series.extend(ups.iter().rev().skip(1).map(|&f| (Phase::Unload, f)));
        let mut solver = Solver::new(model);
        let points = solved!(solver.history_phased(&series));
        for p in &points {
            if let Some(s) = &p.state {
                check_state(model, s, p.phase.as_str())?;
            }
        }
        let last = points[ups.len() - 1].state.as_ref().unwrap();
        let rest = sidenotch_model::stroke::wire_path_mm(model, &solved!(solver.loading(0.0)).notches.iter().map(|n| n.theta_rad).collect::<Vec<_>>());
        let theta: Vec<f64> = last.notches.iter().map(|n| n.theta_rad).collect();
        let u = sidenotch_model::stroke::stroke_mm(model, rest, &theta, last.force_n);
        if u > 0.0 && !last.multiple_equilibria {
            let at = match solver.stroke_curve(&[u]) {
                Ok(v) => v,
                Err(e) if e.is_unsolved() => return Err(TestCaseError::reject("non-convergence reported")),
                Err(e) => { eprintln!("CASE {e}\n{text}\nforce {} theta {:?}", last.force_n, theta); panic!("{e}") }
            };
            let th: Vec<f64> = at[0].state.notches.iter().map(|n| n.theta_rad).collect();
            let back = sidenotch_model::stroke::stroke_mm(model, rest, &th, at[0].state.force_n);
            prop_assert!((back - u).abs() <= 1e-8 * u.max(1.0), "stroke {u} → state of stroke {back}\n{text}");
            check_state(model, &at[0].state, "stroke")?;
        }
    }
}
