//! `diagnose` finds the hidden effect: for every library effect, on two geometries
//! (sample 2, equal notches; a tip-first pattern, unequal notches), synthesize data from a
//! truth config that has it (5 trials, 0.06 mm / 1.5° noise), start from a base config
//! without it, and check that
//! - the effect is ranked first,
//! - its fitted parameter is within the stated tolerance of the truth,
//! - the position RMSE after adding it is within 1.5 × the noise floor (the RMSE of the
//!   truth config on the same data).
//!
//! A control (nothing hidden) must report no significant effect; an effect outside the
//! library (a single notch cut deeper; a tip load with `tip_load` excluded) must not be
//! claimed fixed to the noise floor.

mod common;

use common::{Case, GEOMETRIES, json, run, run_in, with_effects};

fn hidden(effect: &str, truth_line: &str, param: &str, truth: f64, tol: f64) {
    for (geometry, fmax) in GEOMETRIES {
        let base_effects = ["friction = { mu = 0.3 }", "hysteresis = {}"];
        let (truth_cfg, base_cfg) = match effect {
            "friction" | "hysteresis" => (
                with_effects(geometry, None, &base_effects),
                with_effects(
                    geometry,
                    None,
                    &base_effects
                        .iter()
                        .copied()
                        .filter(|l| !l.starts_with(effect))
                        .collect::<Vec<_>>(),
                ),
            ),
            "superelastic" => (
                with_effects(
                    geometry,
                    Some(
                        "[material]\nkind = \"superelastic\"\npreset = \"niti-annealed\"\nplateau_scale = 0.9",
                    ),
                    &["friction = { mu = 0.3 }"],
                ),
                with_effects(
                    geometry,
                    Some("[material]\nkind = \"linear\"\nyoungs_modulus_mpa = 34000"),
                    &["friction = { mu = 0.3 }"],
                ),
            ),
            _ => {
                let mut t = base_effects.to_vec();
                t.push(truth_line);
                (
                    with_effects(geometry, None, &t),
                    with_effects(geometry, None, &base_effects),
                )
            }
        };
        // An insert or a tip load is physical only on a bench that declares it.
        let bench: &[&str] = match effect {
            "insert_stiffness" => &["--bench", "insert"],
            "tip_load" => &["--bench", "tip_contact"],
            _ => &[],
        };
        let (d, floor) = run(
            &Case {
                truth: truth_cfg,
                base: base_cfg,
            },
            fmax,
            bench,
        );
        let first = &d["candidates"][0];
        assert_eq!(
            first["effect"],
            effect,
            "{geometry}: ranking {:?}",
            d["candidates"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c["effect"].clone())
                .collect::<Vec<_>>()
        );
        assert_eq!(d["best"], effect, "{geometry}");
        if !param.is_empty() {
            let v = first["params"][param].as_f64().unwrap();
            assert!(
                (v - truth).abs() <= tol,
                "{geometry}: {param} = {v}, truth {truth} ± {tol}"
            );
        }
        let after = first["metrics"]["position_rmse_mm"].as_f64().unwrap();
        assert!(
            after <= 1.5 * floor,
            "{geometry}: RMSE {after} mm after {effect}, noise floor {floor} mm"
        );
        assert_eq!(
            d["fixed_to_noise_floor"], true,
            "{geometry}: {}",
            d["verdict"]
        );
    }
}

#[test]
fn finds_hidden_friction() {
    hidden("friction", "", "friction.mu", 0.3, 0.02);
}

#[test]
fn finds_hidden_hysteresis() {
    hidden("hysteresis", "", "", 0.0, 0.0);
}

#[test]
fn finds_hidden_depth_offset() {
    hidden(
        "depth_offset",
        "depth_offset = { dg_mm = 0.03 }",
        "depth_offset.dg_mm",
        0.03,
        0.003,
    );
}

#[test]
fn finds_hidden_initial_set() {
    hidden(
        "initial_set",
        "initial_set = { theta0_deg = 2.0 }",
        "initial_set.theta0_deg",
        2.0,
        0.15,
    );
}

#[test]
fn finds_hidden_insert_stiffness() {
    hidden(
        "insert_stiffness",
        "insert_stiffness = { ei_nmm2 = 20.0 }",
        "insert_stiffness.ei_nmm2",
        20.0,
        2.0,
    );
}

/// The same hidden insert on a bench that declares none: insert_stiffness fits best but
/// is not credited; the verdict names no insert and says why in a warning.
#[test]
fn an_undeclared_insert_is_not_credited() {
    let (geometry, fmax) = GEOMETRIES[0];
    let base_effects = ["friction = { mu = 0.3 }", "hysteresis = {}"];
    let mut t = base_effects.to_vec();
    t.push("insert_stiffness = { ei_nmm2 = 20.0 }");
    let case = Case {
        truth: with_effects(geometry, None, &t),
        base: with_effects(geometry, None, &base_effects),
    };
    let (d, _) = run(&case, fmax, &[]);
    assert_ne!(d["best"], "insert_stiffness", "{}", d["verdict"]);
    let insert = d["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["effect"] == "insert_stiffness")
        .unwrap();
    assert_eq!(insert["eligible"], false);
    assert!(
        insert["excluded_by_bench"]
            .as_str()
            .unwrap()
            .contains("[bench] insert = true")
    );
    let warnings = d["warnings"].as_array().unwrap();
    assert!(
        warnings.iter().any(|w| w
            .as_str()
            .unwrap()
            .starts_with("insert_stiffness would lower the BIC more")),
        "{warnings:?}"
    );
}

#[test]
fn finds_hidden_wire_offset() {
    hidden(
        "wire_offset",
        "wire_offset = { dw_mm = 0.3 }",
        "wire_offset.dw_mm",
        0.3,
        0.02,
    );
}

#[test]
fn finds_hidden_tip_load() {
    hidden(
        "tip_load",
        "tip_load = { force_n = 0.1 }",
        "tip_load.force_n",
        0.1,
        0.01,
    );
}

#[test]
fn finds_a_superelastic_material_behind_a_linear_one() {
    hidden("superelastic", "", "material.plateau_scale", 0.9, 0.03);
}

#[test]
fn control_with_nothing_hidden_reports_no_missing_effect() {
    for (geometry, fmax) in GEOMETRIES {
        let cfg = with_effects(
            geometry,
            None,
            &["friction = { mu = 0.3 }", "hysteresis = {}"],
        );
        let (d, _) = run(
            &Case {
                truth: cfg.clone(),
                base: cfg,
            },
            fmax,
            &[],
        );
        assert!(d["best"].is_null(), "{geometry}: {}", d["verdict"]);
        assert!(
            d["candidates"]
                .as_array()
                .unwrap()
                .iter()
                .all(|c| c["significant"] == false)
        );
        assert!(
            d["verdict"]
                .as_str()
                .unwrap()
                .starts_with("no library effect explains"),
            "{}",
            d["verdict"]
        );
    }
}

#[test]
fn an_effect_outside_the_library_is_not_claimed_fixed() {
    for (geometry, fmax) in GEOMETRIES {
        // One notch cut 0.04 mm deeper than the config says: no uniform effect explains it.
        let base = with_effects(
            geometry,
            None,
            &["friction = { mu = 0.3 }", "hysteresis = {}"],
        );
        let mut seen = 0;
        let truth: String = base
            .lines()
            .map(|l| {
                if l.starts_with("depth_mm") {
                    seen += 1;
                    if seen == 3 {
                        let v: f64 = l.split('=').nth(1).unwrap().trim().parse().unwrap();
                        return format!("depth_mm = {}\n", v + 0.04);
                    }
                }
                format!("{l}\n")
            })
            .collect();
        let (d, floor) = run(
            &Case {
                truth,
                base: base.clone(),
            },
            fmax,
            &[],
        );
        assert_eq!(
            d["fixed_to_noise_floor"], false,
            "{geometry}: {}",
            d["verdict"]
        );
        let v = d["verdict"].as_str().unwrap();
        assert!(
            v.contains("stays above the noise floor") || v.starts_with("no library effect"),
            "{v}"
        );
        let best_rmse = d["candidates"][0]["metrics"]["position_rmse_mm"]
            .as_f64()
            .unwrap();
        assert!(
            best_rmse > 1.5 * floor,
            "{geometry}: {best_rmse} vs floor {floor}"
        );
        // A tip load with the tip_load effect left out of the candidates.
        let truth = with_effects(
            geometry,
            None,
            &[
                "friction = { mu = 0.3 }",
                "hysteresis = {}",
                "tip_load = { force_n = 0.1 }",
            ],
        );
        let (d, _) = run(&Case { truth, base }, fmax, &["--exclude", "tip_load"]);
        assert_eq!(
            d["fixed_to_noise_floor"], false,
            "{geometry}: {}",
            d["verdict"]
        );
        assert!(
            d["skipped"]
                .as_array()
                .unwrap()
                .iter()
                .any(|s| s["effect"] == "tip_load")
        );
    }
}

#[test]
fn greedy_adds_two_hidden_effects_and_writes_a_config_that_runs() {
    let (geometry, fmax) = GEOMETRIES[0];
    let truth = with_effects(
        geometry,
        None,
        &[
            "friction = { mu = 0.3 }",
            "hysteresis = {}",
            "depth_offset = { dg_mm = 0.02 }",
            "initial_set = { theta0_deg = 1.5 }",
        ],
    );
    let base = with_effects(
        geometry,
        None,
        &["friction = { mu = 0.3 }", "hysteresis = {}"],
    );
    let (g, floor, dir) = run_in(
        &Case { truth, base },
        fmax,
        &["--greedy", "--out", "final.toml"],
    );
    let ladder: Vec<&str> = g["ladder"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["effect"].as_str().unwrap())
        .collect();
    assert!(
        ladder.contains(&"depth_offset") && ladder.contains(&"initial_set"),
        "{ladder:?}"
    );
    let fin = g["final"]["position_rmse_mm"].as_f64().unwrap();
    assert!(fin <= 1.5 * floor, "{fin} vs {floor}");
    let last = &g["ladder"][ladder.len() - 1]["params"];
    assert!(
        (last["depth_offset.dg_mm"].as_f64().unwrap() - 0.02).abs() < 0.003,
        "{last}"
    );
    assert!(
        (last["initial_set.theta0_deg"].as_f64().unwrap() - 1.5).abs() < 0.15,
        "{last}"
    );
    // The written config runs as is and reproduces the final metrics.
    let again = json(
        dir.path(),
        &[
            "compare",
            "--config",
            "final.toml",
            "--data",
            "data.csv",
            "--json",
            "--no-plot",
            "--out",
            "again",
        ],
    );
    assert!((again["position_rmse_mm"].as_f64().unwrap() - fin).abs() < 1e-9);
}
