//! Physics beyond the paper in the model (docs/model.md §10 B1–B6): the checks listed there and
//! cross-checks of the new laws against independent computations.

mod common;

use common::{config, grid, instrument};

fn model(text: &str) -> Model {
    instrument(text).model().clone()
}

use std::path::Path;

use sidenotch_model::internals::{Chain, ChainEval, SequentialOutcome, sequential_solve};
use sidenotch_model::{ContactMoment, Instrument, Model, Phase, Solver, samples};

/// Sample 2 with an extra `[model]` line and `[material]` lines.
fn sample2(model_line: &str, material_lines: &str) -> String {
    samples::SAMPLE_2.replace(
        "preset = \"niti-annealed\"",
        &format!("preset = \"niti-annealed\"\n{material_lines}\n[model]\n{model_line}"),
    )
}

/// B1: a linear material with r_c = 1 under the fiber law is the paper's law (M = E I κ):
/// the whole loading and unloading history agrees to 1e-9, planar and on-axis cuts.
#[test]
fn fiber_law_of_a_linear_material_is_the_paper_law() {
    for cut in ["", "cut = \"on-axis\"\n"] {
        let base = config(
            2.3,
            1.8,
            &[(2.0, 1.2, 1.5), (1.95, 1.1, 0.8), (2.05, 1.3, 0.9)],
            "[material]\nkind = \"linear\"\nyoungs_modulus_mpa = 41000\n[effects]\nfriction = { mu = 0.2 }\n",
        )
        .replace("inner_diameter_mm = 1.8\n", &format!("inner_diameter_mm = 1.8\n{cut}"));
        let fiber = base.replace("[effects]", "[model]\nsection_law = \"fiber\"\n[effects]");
        let (a, b) = (model(&base), model(&fiber));
        let up = grid(3.0, 30);
        let history: Vec<f64> = up.iter().chain(up.iter().rev().skip(1)).copied().collect();
        let pa = Solver::new(&a).history(&history).unwrap();
        let pb = Solver::new(&b).history(&history).unwrap();
        for (x, y) in pa.iter().zip(&pb) {
            let (x, y) = (x.state.as_ref().unwrap(), y.state.as_ref().unwrap());
            for (p, q) in x.notches.iter().zip(&y.notches) {
                assert!(
                    (p.theta_rad - q.theta_rad).abs() <= 1e-9 * p.theta_rad.abs().max(1e-3),
                    "{cut}: {} vs {}",
                    p.theta_rad,
                    q.theta_rad
                );
            }
        }
    }
}

/// B1: on the superelastic plateau the fiber law carries more moment than Eq. 24, and more
/// with r_c > 1, so the tube bends less at the same tension; every state meets the
/// residuals, loading and unloading.
#[test]
fn fiber_law_bends_less_on_the_plateau_and_more_so_with_a_stronger_compression_side() {
    let paper = model(samples::SAMPLE_2);
    let sym = model(&sample2("section_law = \"fiber\"", ""));
    let asym = model(&sample2(
        "section_law = \"fiber\"",
        "compression_ratio = 1.4",
    ));
    let up = grid(1.2, 24);
    let history: Vec<f64> = up.iter().chain(up.iter().rev().skip(1)).copied().collect();
    let run = |m: &Model| Solver::new(m).history(&history).unwrap();
    let (p, s, a) = (run(&paper), run(&sym), run(&asym));
    let mid = 12; // 0.6 N, loading, on the plateau
    let th = |v: &[sidenotch_model::LoadPoint], k: usize| v[k].state.as_ref().unwrap().theta_rad;
    assert!(
        th(&s, mid) < th(&p, mid),
        "{} vs {}",
        th(&s, mid),
        th(&p, mid)
    );
    assert!(th(&a, mid) < th(&s, mid));
    for pts in [&s, &a] {
        for lp in pts.iter() {
            assert!(lp.state.as_ref().unwrap().residuals.ok());
        }
    }
    // Unloading with hysteresis stays above loading at the same tension.
    for k in 1..24 {
        let back = history.len() - 1 - k;
        assert!(th(&a, back) >= th(&a, k) - 1e-9, "at {} N", history[k]);
    }
    // The reported strains come from the fiber law's neutral axis.
    let st = a[24].state.as_ref().unwrap();
    for n in &st.notches {
        assert!(n.peak_tension_strain > 0.0 && n.peak_compression_strain > 0.0);
    }
}

/// B6: an on-axis (laser) cut keeps more of the wall than the planar cut of the same
/// depth past the centre: a stiffer beam, a longer lever (larger C_A shifts l_c), a
/// different closure angle; the model solves it with either law.
#[test]
fn laser_cut_sections_solve_with_both_laws() {
    let planar = samples::SAMPLE_1.to_string();
    let laser = planar.replace(
        "inner_diameter_mm = 1.8",
        "inner_diameter_mm = 1.8\ncut = \"on-axis\"",
    );
    let (p, l) = (model(&planar), model(&laser));
    for (a, b) in p.notches.iter().zip(&l.notches) {
        assert!(b.section.area_mm2 > a.section.area_mm2);
        assert!(b.section.inertia_mm4 > a.section.inertia_mm4);
        assert!((b.theta_max - b.spec.beam_length_mm / b.section.l_c_mm).abs() < 1e-15);
    }
    let f = 1.0;
    let (sp, sl) = (
        Solver::new(&p).loading(f).unwrap(),
        Solver::new(&l).loading(f).unwrap(),
    );
    assert!(sl.theta_rad < sp.theta_rad && sl.residuals.ok());
    let fiber = model(&laser.replace("[effects]", "[model]\nsection_law = \"fiber\"\n[effects]"));
    let s = Solver::new(&fiber).loading(f).unwrap();
    assert!(s.residuals.ok() && s.theta_rad > 0.0);
}

/// B2: warmer means higher plateaus, so less bending at the same tension on the plateau;
/// the elastic start is unchanged.
#[test]
fn temperature_moves_the_plateau() {
    let cold = model(samples::SAMPLE_2);
    let warm = model(&samples::SAMPLE_2.replace(
        "preset = \"niti-annealed\"",
        "preset = \"niti-annealed\"\ntemperature_c = 37",
    ));
    let (mut a, mut b) = (Solver::new(&cold), Solver::new(&warm));
    let small = 0.02;
    assert!(
        (a.loading(small).unwrap().theta_rad - b.loading(small).unwrap().theta_rad).abs() < 1e-12
    );
    let (ta, tb) = (a.loading(0.6).unwrap(), b.loading(0.6).unwrap());
    assert!(
        tb.theta_rad < ta.theta_rad - 5f64.to_radians(),
        "{} vs {}",
        ta.theta_deg(),
        tb.theta_deg()
    );
}

/// B3: per-notch rest angles: at zero tension every notch rests at its own θ0_j; with all
/// equal they are `initial_set`.
#[test]
fn per_notch_rest_angles() {
    let set = [1.1, 3.1, 2.0, 2.5, 1.5, 2.8];
    let line = format!(
        "notch_set = {{ theta0_deg = [{}] }}",
        set.iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let m = model(&samples::SAMPLE_2.replace("[effects]", &format!("[effects]\n{line}")));
    let rest = Solver::new(&m).loading(0.0).unwrap();
    for (n, want) in rest.notches.iter().zip(set) {
        assert!((n.theta_rad.to_degrees() - want).abs() < 1e-12);
    }
    let equal = model(&samples::SAMPLE_2.replace(
        "[effects]",
        "[effects]\nnotch_set = { theta0_deg = [2, 2, 2, 2, 2, 2] }",
    ));
    let initial = model(
        &samples::SAMPLE_2.replace("[effects]", "[effects]\ninitial_set = { theta0_deg = 2 }"),
    );
    let (a, b) = (
        Solver::new(&equal).loading(0.7).unwrap(),
        Solver::new(&initial).loading(0.7).unwrap(),
    );
    assert_eq!(a.theta_rad, b.theta_rad);
}

/// B4 check: one linear notch, fx = m = 0:
/// `E I θ/L = F_app1 (l_c + β h/2) + fy (h cos θ − l_c sin θ)`.
#[test]
fn fixed_direction_force_on_one_linear_notch() {
    let e = 50_000.0;
    for fy in [0.05, -0.05] {
        let text = config(
            2.3,
            1.8,
            &[(2.0, 1.2, 0.8)],
            &format!(
                "[material]\nkind = \"linear\"\nyoungs_modulus_mpa = {e}\n[effects]\ntip_wrench = {{ fx_n = 0, fy_n = {fy}, m_nmm = 0 }}\n"
            ),
        );
        let m = model(&text);
        let nm = &m.notches[0];
        let (i, l, lc, h) = (nm.section.inertia_mm4, 1.2, nm.section.l_c_mm, 0.8);
        let mut solver = Solver::new(&m);
        for f in [0.0, 0.2, 0.4, 0.8] {
            let s = solver.loading(f).unwrap();
            let (beta, th) = (s.notches[0].beta_rad, s.notches[0].theta_rad);
            let r = e * i * th / l
                - (s.f_app1_n * (lc + beta * h / 2.0) + fy * (h * th.cos() - lc * th.sin()));
            assert!(r.abs() < 1e-9, "fy = {fy}, {f} N: {r}");
        }
        // At zero tension it bends towards the force.
        assert_eq!(solver.loading(0.0).unwrap().theta_rad > 0.0, fy > 0.0);
    }
}

/// B4: the moments of a fixed-direction force depend on every angle, and their Jacobian is
/// that of the values (finite differences); with a follower tip load too, the moments add.
#[test]
fn external_moments_compose_and_their_jacobian_is_exact() {
    let text = samples::SAMPLE_3.replace(
        "[effects]",
        "[effects]\ntip_wrench = { fx_n = 0.07, fy_n = -0.12, m_nmm = 0.3 }\ntip_load = { force_n = 0.1 }",
    );
    let m = model(&text);
    let alone =
        model(&samples::SAMPLE_3.replace("[effects]", "[effects]\ntip_load = { force_n = 0.1 }"));
    let n = m.len();
    let theta: Vec<f64> = (0..n).map(|j| 0.12 + 0.09 * j as f64).collect();
    let chain = Chain::loading(&m, Phase::Load);
    let mut ev = ChainEval::new(n);
    chain.eval(0.4, &theta, &mut ev);
    let mut ev2 = ChainEval::new(n);
    Chain::loading(&alone, Phase::Load).eval(0.4, &theta, &mut ev2);
    // M_ext,j of the wrench from the shape, written out: (O3_1 − O1_j) × F + m.
    let s = chain.state(0.4, &theta, 0, &mut ChainEval::new(n));
    let o3 = s.notches[0].o3;
    for j in 0..n {
        let o1 = s.notches[j].o1;
        let wrench = (o3[0] - o1[0]) * -0.12 - (o3[1] - o1[1]) * 0.07 + 0.3;
        assert!(
            (ev.external[j] - ev2.external[j] - wrench).abs() < 1e-12,
            "beam {j}"
        );
    }
    let mut upper = 0.0f64;
    for i in 0..n {
        let h = 1e-7;
        let mut tp = theta.clone();
        tp[i] += h;
        let mut e2 = ChainEval::new(n);
        chain.eval(0.4, &tp, &mut e2);
        for j in 0..n {
            let fd = (e2.external[j] - ev.external[j]) / h;
            assert!(
                (fd - ev.dexternal(j, i)).abs() < 1e-5,
                "∂M_{j}/∂θ_{i}: {fd} vs {}",
                ev.dexternal(j, i)
            );
            if i >= j {
                upper = upper.max(ev.dexternal(j, i).abs());
            }
        }
    }
    assert!(
        upper > 1e-3,
        "a fixed-direction force couples the proximal angles"
    );
    // The path through it meets the residuals; the rest state is solved, not assumed.
    let mut solver = Solver::new(&m);
    let rest = solver.loading(0.0).unwrap();
    assert!(rest.residuals.ok() && rest.theta_rad != 0.0);
    for lp in solver.history(&[0.5, 1.5, 3.0, 1.0, 0.0]).unwrap() {
        assert!(lp.state.unwrap().residuals.ok());
    }
}

/// B4: the sequential algorithm is refused with a fixed-direction load, kept with a
/// follower one (where it has a solution, it is the path state).
#[test]
fn the_sequential_solver_refuses_loads_it_cannot_handle() {
    let text = samples::SAMPLE_3
        .replace("[effects]", "[model]\nsolver = \"sequential\"\n[effects]\ntip_wrench = { fx_n = 0, fy_n = 0.1, m_nmm = 0 }");
    let e = Instrument::from_toml_str(&text, "seq.toml", Path::new("."), "seq")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("seq.toml: model.solver:") && e.contains("effects.tip_wrench"),
        "{e}"
    );
    let m =
        model(&samples::SAMPLE_3.replace("[effects]", "[effects]\ntip_load = { force_n = 0.1 }"));
    let chain = Chain::loading(&m, Phase::Load);
    let mut solver = Solver::new(&m);
    for f in grid(3.0, 12) {
        if let SequentialOutcome::Solved { chain: ch, .. } =
            sequential_solve(&chain, f, ContactMoment::Statics).unwrap()
        {
            let s = solver.loading(f).unwrap();
            for (a, b) in ch.theta.iter().zip(&s.notches) {
                assert!((a - b.theta_rad).abs() < 1e-9);
            }
        }
    }
}

/// B4: a load that closes a notch at zero tension is the config's to change: refused with
/// the key of the load.
#[test]
fn a_load_that_closes_a_notch_at_rest_is_refused() {
    let text = samples::SAMPLE_1.replace(
        "[effects]",
        "[effects]\ntip_wrench = { fx_n = 0, fy_n = 5, m_nmm = 0 }",
    );
    let m = model(&text);
    let e = Solver::new(&m).loading(0.1).unwrap_err().to_string();
    assert!(
        e.contains("effects.tip_wrench") && e.contains("closes notch"),
        "{e}"
    );
}

/// B5: the stroke of a state is the shortening of the wire path plus the wire's stretch;
/// a stroke query returns the state whose stroke it is, on the loading path.
#[test]
fn stroke_queries_return_the_state_of_that_stroke() {
    let text = samples::SAMPLE_1.replace(
        "[material]",
        "[wire]\nlength_mm = 300\ndiameter_mm = 0.25\n[material]",
    );
    let m = model(&text);
    let mut solver = Solver::new(&m);
    let rest = sidenotch_model::stroke::wire_path_mm(&m, &vec![0.0; m.len()]);
    let pts = solver.stroke_curve(&[0.0, 0.4, 1.2, 2.5]).unwrap();
    for p in &pts {
        let th: Vec<f64> = p.state.notches.iter().map(|n| n.theta_rad).collect();
        let u = sidenotch_model::stroke::stroke_mm(&m, rest, &th, p.state.force_n);
        assert!((u - p.stroke_mm).abs() < 1e-9, "{u} vs {}", p.stroke_mm);
        assert!(p.state.residuals.ok());
    }
    assert!(
        pts.windows(2)
            .all(|w| w[1].state.theta_rad > w[0].state.theta_rad)
    );
    assert_eq!(pts[0].state.theta_rad, 0.0);
}

/// B1: a measured compression curve (`compression_curve_csv`) that is the tension curve
/// stretched by 1.4 is `compression_ratio = 1.4`.
#[test]
fn a_measured_compression_curve_is_the_ratio_it_was_made_with() {
    let dir = tempfile::tempdir().unwrap();
    let r = 1.4;
    let mut csv = String::from("strain,stress_mpa,branch\n");
    for (e, s) in [(0.0, 0.0), (0.012353, 420.0), (0.065, 470.0), (0.2, 1820.0)] {
        csv += &format!("{},{},load\n", r * e, r * s);
    }
    for (e, s) in [(0.0052941, 180.0), (0.060, 230.0), (0.2, 357.956947971)] {
        csv += &format!("{},{},unload\n", r * e, r * s);
    }
    std::fs::write(dir.path().join("compression.csv"), csv).unwrap();
    let with = |line: &str| {
        let text = sample2("section_law = \"fiber\"", line);
        Instrument::from_toml_str(&text, "c.toml", dir.path(), "c")
            .unwrap()
            .model()
            .clone()
    };
    let measured = with("compression_curve_csv = \"compression.csv\"");
    let ratio = with("compression_ratio = 1.4");
    let up = grid(1.2, 12);
    let history: Vec<f64> = up.iter().chain(up.iter().rev().skip(1)).copied().collect();
    let a = Solver::new(&measured).history(&history).unwrap();
    let b = Solver::new(&ratio).history(&history).unwrap();
    for (x, y) in a.iter().zip(&b) {
        let (x, y) = (x.state.as_ref().unwrap(), y.state.as_ref().unwrap());
        assert!(
            (x.theta_rad - y.theta_rad).abs() < 1e-9,
            "{} vs {}",
            x.theta_rad,
            y.theta_rad
        );
    }
    // A measured compression curve belongs to its own temperature.
    let text = sample2(
        "section_law = \"fiber\"",
        "compression_curve_csv = \"compression.csv\"\ntemperature_c = 37",
    );
    let e = Instrument::from_toml_str(&text, "c.toml", dir.path(), "c")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("c.toml: material.temperature_c:"), "{e}");
}
