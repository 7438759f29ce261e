//! `sidenotch simulate` end to end: defaults, formats, unloading, the sequential solver.

mod common;

use common::{root, sidenotch, stderr, stdout};

#[test]
fn default_run_uses_the_embedded_sample_and_writes_table_and_plots() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(tmp.path(), &["simulate"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let table = stdout(&o);
    let rows: Vec<&str> = table.lines().collect();
    assert!(rows[0].starts_with("phase,force_N,status,theta_deg,f_app1_N,closed,"));
    assert_eq!(rows.len(), 42, "41 forces from rest to full closure");
    let dir = tmp.path().join("out/simulate-sample-1");
    for f in ["table.csv", "shapes.svg", "shapes.png"] {
        assert!(dir.join(f).metadata().unwrap().len() > 100, "{f}");
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("table.csv")).unwrap(),
        table
    );
    // The last force closes every notch: Θ = Θ_max = 193.19°.
    let last: Vec<&str> = rows[41].split(',').collect();
    assert_eq!(last[5], "1;2;3;4;5;6");
    let theta: f64 = last[3].parse().unwrap();
    assert!((theta - 193.19).abs() < 0.01, "{theta}");
    assert!(stderr(&o).contains("snap-through under force control"));
}

#[test]
fn unload_appends_the_series_back_from_the_peak() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(
        tmp.path(),
        &["simulate", "--forces", "0:1.2:0.3", "--unload", "--no-plot"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = stdout(&o);
    let rows: Vec<Vec<&str>> = t.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let phases: Vec<(&str, &str)> = rows.iter().map(|r| (r[0], r[1])).collect();
    assert_eq!(
        phases,
        vec![
            ("load", "0"),
            ("load", "0.3"),
            ("load", "0.6"),
            ("load", "0.9"),
            ("load", "1.2"),
            ("unload", "1.2"),
            ("unload", "0.9"),
            ("unload", "0.6"),
            ("unload", "0.3"),
            ("unload", "0"),
        ]
    );
    // At the peak the wire sticks (static friction); back at zero the tube is straight.
    assert_eq!(rows[5][7], "true");
    assert_eq!(rows[5][3], rows[4][3]);
    assert_eq!(rows[9][3], "0");
    // Unloading bends at least as much as loading at every force.
    for k in 0..5 {
        let (l, u): (f64, f64) = (rows[k][3].parse().unwrap(), rows[9 - k][3].parse().unwrap());
        assert!(u >= l - 1e-9, "{} N", rows[k][1]);
    }
}

#[test]
fn json_and_measurement_formats() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(
        tmp.path(),
        &["simulate", "--forces", "0:1:0.5", "--json", "--no-plot"],
    );
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["name"], "sample-1");
    assert_eq!(v["states"].as_array().unwrap().len(), 3);
    let s = &v["states"][2];
    assert_eq!(s["phase"], "load");
    assert_eq!(s["force_n"], 1.0);
    assert!(s["theta_deg"].as_f64().unwrap() > 100.0);
    assert_eq!(s["notches"].as_array().unwrap().len(), 6);
    assert!(s["notches"][0]["o3_mm"][1].is_f64());
    assert!(s["residuals"]["moment_nmm"].as_f64().unwrap() <= 1e-9);
    assert!(!v["snap_throughs"].as_array().unwrap().is_empty());

    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--forces",
            "0:1:0.5",
            "--unload",
            "--format",
            "measurements",
            "--no-plot",
        ],
    );
    let m = stdout(&o);
    let lines: Vec<&str> = m.lines().collect();
    assert_eq!(lines[0], "phase,trial,force_N,quantity,notch,value");
    assert_eq!(lines.len(), 1 + 6 * (1 + 5 * 6));
    assert!(lines[1].starts_with("load,1,0,theta_deg,,0"));
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("unload,1,0.5,y_O3_mm,6,"))
    );
    assert!(
        tmp.path()
            .join("out/simulate-sample-1/measurements.csv")
            .exists()
    );
}

#[test]
fn the_printed_algorithm_reports_forces_without_a_solution() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("configs/sample-2.toml"))
        .unwrap()
        .replace(
            "[material]",
            "[model]\ncontact_moment = \"algorithm1\"\n\n[material]",
        );
    std::fs::write(tmp.path().join("alg1.toml"), text).unwrap();
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--config",
            "alg1.toml",
            "--forces",
            "0:1.2:0.1",
            "--no-plot",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = stdout(&o);
    let statuses: Vec<&str> = t
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    let missing = statuses.iter().filter(|s| **s == "no_solution").count();
    assert!(missing >= 2, "{statuses:?}");
    assert!(statuses.iter().filter(|s| **s == "ok").count() >= 5);
    assert!(stderr(&o).contains("no solution at"));
}

#[test]
fn info_lists_the_sections() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(tmp.path(), &["info", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!((v["theta_max_deg"].as_f64().unwrap() - 193.19).abs() < 0.01);
    assert!((v["notches"][0]["l_c_mm"].as_f64().unwrap() - 2.2044).abs() < 1e-4);
}
