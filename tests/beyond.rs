//! Physics beyond the paper, end to end (docs/model.md §10 B1–B6): `diagnose` finds each new
//! candidate hidden in synthetic data (the fiber law's compression side, the temperature,
//! per-notch rest angles, a fixed-direction tip force) on two geometries, loading and
//! unloading; rest angles read at zero tension are pinned; the wire stroke, the fiber law's
//! report, laser cuts and the design temperature reach the commands.

mod common;

use common::{Case, GEOMETRIES, json, root, run, sidenotch, sidenotch_design, stderr, stdout};
use serde_json::Value;

/// The numbers in columns `cols` of every row of a `simulate` table (header skipped).
fn columns(table: &str, cols: &[usize]) -> Vec<Vec<f64>> {
    table
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            cols.iter().map(|&k| c[k].parse().unwrap()).collect()
        })
        .collect()
}

/// The geometry's config with the preset material (plus `material` lines), a `[model]`
/// table of `model` lines, and friction μ = 0.3 + hysteresis + `effects`.
fn config(geometry: &str, material: &[&str], model: &[&str], effects: &[&str]) -> String {
    let mut m = String::from("[material]\nkind = \"superelastic\"\npreset = \"niti-annealed\"\n");
    for l in material {
        m += l;
        m.push('\n');
    }
    if !model.is_empty() {
        m += "[model]\n";
        for l in model {
            m += l;
            m.push('\n');
        }
    }
    let mut all = vec!["friction = { mu = 0.3 }", "hysteresis = {}"];
    all.extend_from_slice(effects);
    common::with_effects(geometry, Some(m.trim_end()), &all)
}

/// Synthesize from `truth`, diagnose the plain config; the candidate `effect` must be
/// ranked first and best, recover every expected parameter within twice its standard
/// error, and bring the position RMSE within 1.5 × that of the truth.
fn hidden(effect: &str, truth: &dyn Fn(&str) -> String, expect: &[(&str, f64)]) {
    for (geometry, fmax) in GEOMETRIES {
        let case = Case {
            truth: truth(geometry),
            base: config(geometry, &[], &[], &[]),
        };
        // A tip force is physical only on a bench that declares a tip contact.
        let bench: &[&str] = if effect == "tip_wrench" {
            &["--bench", "tip_contact"]
        } else {
            &[]
        };
        let (d, floor) = run(&case, fmax, bench);
        let names: Vec<&Value> = d["candidates"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| &c["effect"])
            .collect();
        let first = &d["candidates"][0];
        assert_eq!(first["effect"], effect, "{geometry}: ranking {names:?}");
        assert_eq!(d["best"], effect, "{geometry}");
        for (name, want) in expect {
            let v = first["params"][name].as_f64().unwrap();
            let se = first["std_errors"][name]
                .as_f64()
                .unwrap_or_else(|| panic!("{geometry}: {name} has no uncertainty"));
            assert!(
                (v - want).abs() <= 2.0 * se,
                "{geometry}: {name} = {v} ± {se}, truth {want}"
            );
        }
        let after = first["metrics"]["position_rmse_mm"].as_f64().unwrap();
        assert!(
            after <= 1.5 * floor,
            "{geometry}: RMSE {after} mm after {effect}, truth's {floor} mm"
        );
        assert_eq!(
            d["fixed_to_noise_floor"], true,
            "{geometry}: {}",
            d["verdict"]
        );
    }
}

#[test]
fn finds_a_hidden_compression_asymmetry() {
    hidden(
        "asymmetry",
        &|g| {
            config(
                g,
                &["compression_ratio = 1.4"],
                &["section_law = \"fiber\""],
                &[],
            )
        },
        &[("material.compression_ratio", 1.4)],
    );
}

#[test]
fn finds_a_hidden_temperature() {
    hidden(
        "temperature",
        &|g| config(g, &["temperature_c = 37"], &[], &[]),
        &[("material.temperature_c", 37.0)],
    );
}

const REST_ANGLES: [f64; 6] = [1.1, 3.1, 2.0, 2.5, 1.5, 2.8];

fn notch_set_line() -> String {
    let v: Vec<String> = REST_ANGLES.iter().map(|a| a.to_string()).collect();
    format!("notch_set = {{ theta0_deg = [{}] }}", v.join(", "))
}

#[test]
fn finds_hidden_per_notch_rest_angles() {
    let line = notch_set_line();
    let expect: Vec<(String, f64)> = REST_ANGLES
        .iter()
        .enumerate()
        .map(|(j, &a)| (format!("notch_set.theta0_deg[{}]", j + 1), a))
        .collect();
    let expect: Vec<(&str, f64)> = expect.iter().map(|(n, a)| (n.as_str(), *a)).collect();
    hidden("notch_set", &|g| config(g, &[], &[], &[&line]), &expect);
}

#[test]
fn finds_a_hidden_fixed_direction_tip_force() {
    hidden(
        "tip_wrench",
        &|g| {
            config(
                g,
                &[],
                &[],
                &["tip_wrench = { fx_n = 0.05, fy_n = -0.1, m_nmm = 0 }"],
            )
        },
        &[("tip_wrench.fx_n", 0.05), ("tip_wrench.fy_n", -0.1)],
    );
}

/// Per-notch angles read at zero tension set the rest angles: `diagnose` reports them
/// pinned (not fitted, not counted in the criterion) at the mean readings, and `fit` does
/// the same unless asked to fit them.
#[test]
fn zero_tension_readings_pin_the_rest_angles() {
    let (geometry, fmax) = GEOMETRIES[0];
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("truth.toml"),
        config(geometry, &[], &[], &[&notch_set_line()]),
    )
    .unwrap();
    std::fs::write(d.join("base.toml"), config(geometry, &[], &[], &[])).unwrap();
    let forces = format!("0:{fmax}:{}", fmax / 20.0);
    let o = sidenotch(
        d,
        &[
            "synth",
            "--config",
            "truth.toml",
            "--forces",
            &forces,
            "--unload",
            "--trials",
            "5",
            "--noise-mm",
            "0.06",
            "--noise-deg",
            "0.1",
            "--seed",
            "5",
            "--per-notch",
            "--out",
            "data.csv",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let data = sidenotch_measure::Measurements::load(&d.join("data.csv")).unwrap();
    let readings = sidenotch_measure::rest::zero_tension_angles(&data, 6);
    let g = json(
        d,
        &[
            "diagnose",
            "--config",
            "base.toml",
            "--data",
            "data.csv",
            "--json",
        ],
    );
    let first = &g["candidates"][0];
    assert_eq!(first["effect"], "notch_set", "{}", g["verdict"]);
    assert_eq!(first["pinned"].as_array().unwrap().len(), 6);
    for (j, r) in readings.iter().enumerate() {
        let (mean, se) = r.unwrap();
        let name = format!("notch_set.theta0_deg[{}]", j + 1);
        assert_eq!(first["params"][&name].as_f64().unwrap(), mean);
        assert_eq!(first["std_errors"][&name].as_f64().unwrap(), se.unwrap());
        assert!((mean - REST_ANGLES[j]).abs() <= 3.0 * se.unwrap(), "{name}");
    }
    // Nothing fitted: the criterion counts no parameter.
    let chi2 = first["chi2"].as_f64().unwrap();
    assert!((first["bic"].as_f64().unwrap() - chi2).abs() < 1e-6 * chi2.abs());
    let f = json(
        d,
        &[
            "fit",
            "--config",
            "base.toml",
            "--data",
            "data.csv",
            "--params",
            "notch_set.theta0_deg",
            "--out",
            "fitted.toml",
            "--json",
        ],
    );
    assert!(
        f["params"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["pinned"] == true)
    );
    let f = json(
        d,
        &[
            "fit",
            "--config",
            "base.toml",
            "--data",
            "data.csv",
            "--params",
            "notch_set.theta0_deg",
            "--fit-rest-angles",
            "--out",
            "fitted2.toml",
            "--json",
            "--force",
        ],
    );
    assert!(
        f["params"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["pinned"] == false)
    );
    let text = std::fs::read_to_string(d.join("fitted2.toml")).unwrap();
    assert!(
        text.contains("[effects.notch_set]") || text.contains("notch_set"),
        "{text}"
    );
}

/// `simulate --stroke`: a row per stroke with the tension it needs; the state equals the
/// loading state at that tension where force control reaches it, and through a
/// snap-through of force control the stroke passes continuously with the tension falling.
#[test]
fn stroke_input_reports_tension_and_passes_through_snap_throughs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cfg = root().join("configs/examples/measured-curve.toml");
    let cfg = cfg.to_str().unwrap();
    let o = sidenotch(
        d,
        &[
            "simulate", "--config", cfg, "--stroke", "0:7:0.05", "--out", "s",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = stdout(&o);
    let head: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    assert_eq!(&head[..3], &["stroke_mm", "phase", "force_N"]);
    let rows = columns(&table, &[0, 2, 4]);
    assert_eq!(rows.len(), 141);
    // The tension falls somewhere while the stroke rises: a snap-through force control
    // would jump over, passed through here.
    assert!(
        rows.windows(2).any(|w| w[1][1] < w[0][1]),
        "no falling tension"
    );
    // Θ grows with the stroke (the wire shortens as the tube bends).
    assert!(rows.windows(2).all(|w| w[1][2] >= w[0][2] - 1e-9));
    let err = stderr(&o);
    assert!(
        err.contains("under stroke control the tension falls"),
        "{err}"
    );
    assert!(d.join("s/shapes.png").is_file() && d.join("s/table.csv").is_file());
    // At a stroke below the first fold the force-controlled state at the same tension is
    // the same state.
    let (u, f, theta) = (rows[20][0], rows[20][1], rows[20][2]);
    let o = sidenotch(
        d,
        &[
            "simulate",
            "--config",
            cfg,
            "--forces",
            &f.to_string(),
            "--no-plot",
            "--out",
            "f",
        ],
    );
    let line = stdout(&o).lines().nth(1).unwrap().to_string();
    let t2: f64 = line.split(',').nth(3).unwrap().parse().unwrap();
    assert!((t2 - theta).abs() < 1e-6, "stroke {u}: Θ {theta} vs {t2}");
    // An inextensible wire cannot be pulled beyond full closure.
    let o = sidenotch(
        d,
        &[
            "simulate",
            "--config",
            cfg,
            "--stroke",
            "0:50:1",
            "--no-plot",
            "--out",
            "x",
        ],
    );
    common::assert_refused(
        &o,
        &["measured-curve.toml", "--stroke", "beyond full closure"],
    );
}

/// A compliant wire: the same shapes need more stroke, by F · length / (E A).
#[test]
fn a_compliant_wire_needs_more_stroke() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = std::fs::read_to_string(root().join("configs/sample-1.toml")).unwrap();
    let compliant = base.replace(
        "[material]",
        "[wire]\nlength_mm = 500\ndiameter_mm = 0.2\nmodulus_mpa = 200000\n\n[material]",
    );
    std::fs::write(d.join("stiff.toml"), &base).unwrap();
    std::fs::write(d.join("soft.toml"), &compliant).unwrap();
    let read = |name: &str| -> Vec<(f64, f64, f64)> {
        let o = sidenotch(
            d,
            &[
                "simulate",
                "--config",
                name,
                "--stroke",
                "0.5,1,2",
                "--no-plot",
                "--out",
                &format!("out-{name}"),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        columns(&stdout(&o), &[0, 2, 4])
            .into_iter()
            .map(|r| (r[0], r[1], r[2]))
            .collect()
    };
    let (stiff, soft) = (read("stiff.toml"), read("soft.toml"));
    let c = 500.0 / (200_000.0 * std::f64::consts::PI * 0.01);
    for (a, b) in stiff.iter().zip(&soft) {
        // The soft wire spends part of the stroke on its stretch: less tension, less bend.
        assert!(b.1 < a.1 && b.2 < a.2, "{a:?} {b:?}");
        assert!(b.1 * c > 0.0 && b.1 * c < b.0);
    }
    // Beyond full closure a compliant wire only stretches: the tension rises by 1/c per mm.
    let o = sidenotch(
        d,
        &[
            "simulate",
            "--config",
            "soft.toml",
            "--stroke",
            "30,31",
            "--no-plot",
            "--out",
            "t",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let f: Vec<f64> = columns(&stdout(&o), &[2]).iter().map(|r| r[0]).collect();
    assert!((f[1] - f[0] - 1.0 / c).abs() < 1e-6 * f[1], "{f:?}");
}

/// `info` of a fiber-law, laser-cut config reports the neutral axis and both peak strains
/// at closure; `export` refuses the laser cut.
#[test]
fn info_reports_the_fiber_law_and_export_refuses_laser_cuts() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = std::fs::read_to_string(root().join("configs/sample-1.toml")).unwrap();
    let fiber = base
        .replace("inner_diameter_mm = 1.8", "inner_diameter_mm = 1.8\ncut = \"on-axis\"")
        .replace(
            "preset = \"niti-annealed\"",
            "preset = \"niti-annealed\"\ncompression_ratio = 1.4\n\n[model]\nsection_law = \"fiber\"",
        );
    std::fs::write(d.join("laser.toml"), &fiber).unwrap();
    let i = json(d, &["info", "--config", "laser.toml", "--json"]);
    assert_eq!(i["section_law"], "fiber");
    assert_eq!(i["cut"], "on-axis");
    let n = &i["notches"][0];
    let (u, c) = (
        n["neutral_axis_at_closure_mm"].as_f64().unwrap(),
        n["centroid_mm"].as_f64().unwrap(),
    );
    assert!(
        u < c,
        "r_c > 1 moves the axis to the compression side: {u} vs {c}"
    );
    let (t, k) = (
        n["peak_tension_strain_at_closure"].as_f64().unwrap(),
        n["peak_compression_strain_at_closure"].as_f64().unwrap(),
    );
    assert!(t > 0.0 && k > 0.0);
    assert_eq!(n["closure_strain"].as_f64().unwrap(), t.max(k));
    let o = sidenotch(d, &["export", "--config", "laser.toml", "--out", "cut"]);
    common::assert_refused(&o, &["laser.toml", "tube.cut", "wire-EDM"]);
    assert!(!d.join("cut").exists());
}

/// `sidenotch-design --temperature 37C` designs at body temperature: the written design
/// carries the temperature, and the same design at the bench temperature bends more at
/// the design's force (the plateaus are lower there).
#[test]
fn design_at_body_temperature() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = sidenotch_design(
        d,
        &[
            "--target",
            "120deg",
            "--lumen",
            "12mm",
            "--temperature",
            "37C",
            "--samples",
            "256",
            "--out",
            "body",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(d.join("body/design.toml")).unwrap();
    assert!(text.contains("temperature_c = 37"), "{text}");
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("body/summary.json")).unwrap())
            .unwrap();
    assert!(
        s["inputs"]["material"].as_str().unwrap().contains("37 °C"),
        "{}",
        s["inputs"]
    );
    let bench = text.replace("temperature_c = 37", "temperature_c = 20");
    std::fs::write(d.join("bench.toml"), bench).unwrap();
    let f = "0.3";
    let theta = |cfg: &str| -> f64 {
        let o = sidenotch(
            d,
            &[
                "simulate",
                "--config",
                cfg,
                "--forces",
                f,
                "--no-plot",
                "--out",
                &format!("out-{}", cfg.replace('/', "-")),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        columns(&stdout(&o), &[3])[0][0]
    };
    let (body, bench) = (theta("body/design.toml"), theta("bench.toml"));
    assert!(bench > body, "Θ at {f} N: bench {bench}° vs body {body}°");
    let o = sidenotch_design(
        d,
        &[
            "--target",
            "120deg",
            "--lumen",
            "12mm",
            "--temperature",
            "warm",
        ],
    );
    common::assert_refused_by(&o, "sidenotch-design", &["--temperature", "warm"]);
}

/// A control on the fiber law: data from the config itself (fiber law, r_c = 1.4, a
/// temperature, per-notch rest angles): no candidate is significant.
#[test]
fn control_on_a_fiber_law_config_stays_silent() {
    let (geometry, fmax) = GEOMETRIES[1];
    let cfg = config(
        geometry,
        &["compression_ratio = 1.4", "temperature_c = 30"],
        &["section_law = \"fiber\""],
        &[&notch_set_line()],
    );
    let (d, _) = run(
        &Case {
            truth: cfg.clone(),
            base: cfg,
        },
        fmax,
        &[],
    );
    assert!(d["best"].is_null(), "{}", d["verdict"]);
    let skipped: Vec<&str> = d["skipped"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["effect"].as_str().unwrap())
        .collect();
    assert!(
        skipped.contains(&"asymmetry") && skipped.contains(&"temperature"),
        "{skipped:?}"
    );
}
