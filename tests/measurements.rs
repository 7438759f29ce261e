//! The measurements workflow end to end: `synth`, `compare` (metrics of docs/measurements.md, "Metrics", files,
//! report), `fit`, and the reader's errors.

mod common;

use common::{assert_refused, root, sidenotch, stderr, stdout};
use serde_json::Value;

fn ok(dir: &std::path::Path, args: &[&str]) -> String {
    let o = sidenotch(dir, args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

/// Write `truth.toml` (a sample with one text replaced) and `data.csv` synthesized from it
/// (loading and unloading over `forces`, seeded) into `d`.
fn synth_truth(
    d: &std::path::Path,
    sample: &str,
    (old, new): (&str, &str),
    forces: &str,
    seed: &str,
) {
    let truth = std::fs::read_to_string(root().join(format!("configs/{sample}.toml")))
        .unwrap()
        .replace(old, new);
    std::fs::write(d.join("truth.toml"), truth).unwrap();
    ok(
        d,
        &[
            "synth",
            "--config",
            "truth.toml",
            "--forces",
            forces,
            "--unload",
            "--seed",
            seed,
            "--out",
            "data.csv",
        ],
    );
}

#[test]
fn a_simulation_compared_with_itself_has_no_error() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let sim = ok(
        d,
        &[
            "simulate",
            "--forces",
            "0:2:0.25",
            "--unload",
            "--format",
            "measurements",
            "--no-plot",
        ],
    );
    std::fs::write(d.join("sim.csv"), sim).unwrap();
    let v: Value = serde_json::from_str(&ok(
        d,
        &["compare", "--data", "sim.csv", "--json", "--no-plot"],
    ))
    .unwrap();
    for key in [
        "angle_rmse_deg",
        "angle_rmse_pct",
        "position_rmse_mm",
        "position_rmse_pct",
    ] {
        for scope in [&v, &v["load"], &v["unload"]] {
            let x = scope[key]
                .as_f64()
                .unwrap_or_else(|| panic!("{key} in {scope}"));
            assert!(x.abs() < 1e-6, "{key} = {x}");
        }
    }
    assert_eq!(v["load"]["forces"], 9);
    assert_eq!(v["unload"]["forces"], 9);
}

#[test]
fn metrics_follow_the_definitions_of_the_paper() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // Two tensions; Θ off by +2° and −4°; every corner off by 0.1 mm in x at the second.
    let sim = ok(
        d,
        &[
            "simulate",
            "--forces",
            "0.5,1.0",
            "--format",
            "measurements",
            "--no-plot",
        ],
    );
    let mut out = String::new();
    for line in sim.lines() {
        let c: Vec<&str> = line.split(',').collect();
        if c.len() == 6 && c[3] == "theta_deg" {
            let v: f64 = c[5].parse().unwrap();
            let shift = if c[2] == "0.5" { -2.0 } else { 4.0 };
            out += &format!(
                "{},{},{},{},{},{}\n",
                c[0],
                c[1],
                c[2],
                c[3],
                c[4],
                v + shift
            );
        } else if c.len() == 6 && c[2] == "1" && c[3].starts_with("x_") {
            let v: f64 = c[5].parse().unwrap();
            out += &format!("{},{},{},{},{},{}\n", c[0], c[1], c[2], c[3], c[4], v + 0.1);
        } else {
            out += line;
            out.push('\n');
        }
    }
    std::fs::write(d.join("m.csv"), out).unwrap();
    let v: Value = serde_json::from_str(&ok(
        d,
        &["compare", "--data", "m.csv", "--json", "--no-plot"],
    ))
    .unwrap();
    let measured_range = {
        let a: Vec<f64> = v["residuals"]["angles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a["measured_deg"].as_f64().unwrap())
            .collect();
        a[1] - a[0]
    };
    let rmse = ((4.0f64 + 16.0) / 2.0).sqrt();
    assert!((v["angle_rmse_deg"].as_f64().unwrap() - rmse).abs() < 1e-6);
    assert!((v["angle_rmse_pct"].as_f64().unwrap() - 100.0 * rmse / measured_range).abs() < 1e-6);
    // Position: mean distance 0 at 0.5 N and 0.1 mm at 1 N → RMSE 0.1/√2; % of Σ(L + h) = 13.44 mm.
    let p = 0.1 / 2f64.sqrt();
    assert!((v["position_rmse_mm"].as_f64().unwrap() - p).abs() < 1e-9);
    assert!((v["position_rmse_pct"].as_f64().unwrap() - 100.0 * p / 13.44).abs() < 1e-6);
    assert!(
        v["summary"]["text"].as_str().unwrap().contains("at 1 N"),
        "{}",
        v["summary"]["text"]
    );
}

#[test]
fn compare_writes_tables_plots_and_a_self_contained_report() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    synth_truth(d, "sample-1", ("mu = 0.31", "mu = 0.2"), "0:2:0.2", "4");
    let mut data = std::fs::read_to_string(d.join("data.csv")).unwrap();
    data += "load,1,0.2,tip_temperature_c,,37\n";
    std::fs::write(d.join("data.csv"), data).unwrap();
    let o = sidenotch(
        d,
        &[
            "compare",
            "--data",
            "data.csv",
            "--out",
            "cmp",
            "--report",
            "report.html",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("position RMSE") && text.contains("largest errors:"),
        "{text}"
    );
    // Unknown quantities are reported, not dropped silently.
    assert!(
        stderr(&o)
            .contains("ignored 1 row(s) of unknown quantity `tip_temperature_c` (first on line"),
        "{}",
        stderr(&o)
    );
    for f in [
        "residuals.csv",
        "angles.csv",
        "compare.svg",
        "compare.png",
        "residual-map.svg",
        "residual-map.png",
    ] {
        assert!(d.join("cmp").join(f).metadata().unwrap().len() > 100, "{f}");
    }
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    assert!(html.matches("<svg").count() >= 2);
    assert!(
        html.contains("<h2>Diagnosis</h2>")
            && html.contains("depth_offset")
            && html.contains("class=\"verdict\"")
    );
    assert!(
        !html.contains("src=\"") && !html.contains("href=\"http"),
        "self-contained"
    );
    let residuals = std::fs::read_to_string(d.join("cmp/residuals.csv")).unwrap();
    assert_eq!(
        residuals.lines().count(),
        1 + 22 * 12,
        "every corner at every tension"
    );
}

#[test]
fn fit_recovers_a_parameter_and_writes_a_config_that_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    synth_truth(d, "sample-2", ("mu = 0.42", "mu = 0.25"), "0:1.2:0.1", "9");
    let cfg = root().join("configs/sample-2.toml");
    let v: Value = serde_json::from_str(&ok(
        d,
        &[
            "fit",
            "--config",
            cfg.to_str().unwrap(),
            "--data",
            "data.csv",
            "--params",
            "friction.mu,material.plateau_scale",
            "--out",
            "fitted/c2.toml",
            "--json",
        ],
    ))
    .unwrap();
    let mu = &v["params"][0];
    assert_eq!(mu["name"], "friction.mu");
    assert!((mu["value"].as_f64().unwrap() - 0.25).abs() < 0.01, "{mu}");
    assert!(mu["std_error"].as_f64().unwrap() > 0.0);
    assert!(
        (v["params"][1]["value"].as_f64().unwrap() - 1.0).abs() < 0.02,
        "{}",
        v["params"][1]
    );
    assert!(
        v["after"]["position_rmse_mm"].as_f64().unwrap()
            < 0.5 * v["before"]["position_rmse_mm"].as_f64().unwrap()
    );
    let again: Value = serde_json::from_str(&ok(
        d,
        &[
            "compare",
            "--config",
            "fitted/c2.toml",
            "--data",
            "data.csv",
            "--json",
            "--no-plot",
        ],
    ))
    .unwrap();
    assert!(
        (again["position_rmse_mm"].as_f64().unwrap()
            - v["after"]["position_rmse_mm"].as_f64().unwrap())
        .abs()
            < 1e-9
    );
    // Bad parameter names are input errors.
    let o = sidenotch(
        d,
        &[
            "fit",
            "--data",
            "data.csv",
            "--params",
            "friction.nu",
            "--out",
            "x.toml",
        ],
    );
    assert_refused(&o, &["friction.nu", "friction has friction.mu"]);
}

#[test]
fn synth_is_reproducible_from_its_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let a = ok(d, &["synth", "--forces", "0:1:0.5", "--seed", "3"]);
    let b = ok(d, &["synth", "--forces", "0:1:0.5", "--seed", "3"]);
    let c = ok(d, &["synth", "--forces", "0:1:0.5", "--seed", "4"]);
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert_eq!(a.lines().count(), 1 + 5 * 3 * (1 + 4 * 6));
}

#[test]
fn broken_measurement_files_are_refused_with_file_line_and_column() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for (name, text, needles) in [
        (
            "phase.csv",
            "phase,trial,force_N,quantity,notch,value\nloading,1,0.5,theta_deg,,10\n",
            vec!["phase.csv: line 2, column phase"],
        ),
        (
            "force.csv",
            "phase,trial,force_N,quantity,notch,value\nload,1,-0.5,theta_deg,,10\n",
            vec!["force.csv: line 2, column force_N"],
        ),
        (
            "value.csv",
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,ten\n",
            vec!["value.csv: line 2, column value"],
        ),
        (
            "cols.csv",
            "phase,trial,force_mN,quantity,notch,value\n",
            vec!["cols.csv: line 1, column force_N", "missing column"],
        ),
        (
            "dup.csv",
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,theta_deg,,10\nload,1,0.5,theta_deg,,11\n",
            vec!["dup.csv: line 3", "duplicate row"],
        ),
        (
            "notch.csv",
            "phase,trial,force_N,quantity,notch,value\nload,1,0.5,x_O2_mm,9,1\nload,1,0.5,y_O2_mm,9,1\n",
            vec!["notch.csv", "notch 9, the instrument has 6"],
        ),
        ("empty.csv", "", vec!["empty.csv", "empty file"]),
    ] {
        std::fs::write(d.join(name), text).unwrap();
        let o = sidenotch(d, &["compare", "--data", name, "--no-plot"]);
        assert_refused(&o, &needles);
    }
    let o = sidenotch(d, &["compare", "--data", "missing.csv"]);
    assert_refused(&o, &["missing.csv", "No such file"]);
}
