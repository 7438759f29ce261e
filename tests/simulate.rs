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

/// The stdout and stderr of `sidenotch args` in `cwd`, its standard output a terminal
/// (a pseudo-terminal of this test), as `(exit code, terminal text, stderr)`.
fn on_a_terminal(cwd: &std::path::Path, args: &[&str]) -> (Option<i32>, String, String) {
    use std::io::Read;
    use std::os::fd::{FromRawFd, OwnedFd};
    let (mut master, mut slave) = (0, 0);
    // SAFETY: openpty writes two new descriptors into the two integers; the null name,
    // termios and window size ask for the defaults.
    let rc = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    assert_eq!(rc, 0, "openpty: {}", std::io::Error::last_os_error());
    // SAFETY: both descriptors are open and owned by nothing else.
    let (master, slave) = unsafe { (OwnedFd::from_raw_fd(master), OwnedFd::from_raw_fd(slave)) };
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_sidenotch"))
        .args(args)
        .current_dir(cwd)
        .stdout(std::process::Stdio::from(slave))
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary runs");
    // The child holds the only other end now: reading ends when it exits (EIO on Linux).
    let mut terminal = Vec::new();
    let mut master = std::fs::File::from(master);
    let mut buf = [0u8; 4096];
    while let Ok(n) = master.read(&mut buf) {
        if n == 0 {
            break;
        }
        terminal.extend_from_slice(&buf[..n]);
    }
    let o = child.wait_with_output().expect("exit");
    (
        o.status.code(),
        String::from_utf8_lossy(&terminal).replace("\r\n", "\n"),
        stderr(&o),
    )
}

#[test]
fn a_terminal_gets_a_summary_and_a_pipe_gets_the_table_as_before() {
    let tmp = tempfile::tempdir().unwrap();
    let (code, shown, err) = on_a_terminal(tmp.path(), &["simulate", "--out", "tty"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.is_empty(),
        "the summary is on the terminal alone: {err}"
    );
    assert!(
        !shown.contains("phase,force_N"),
        "no table on a terminal: {shown}"
    );
    assert!(
        shown.starts_with("sample-1: 41 tensions from 0 to "),
        "{shown}"
    );
    assert!(shown.contains("  table: tty/table.csv\n"), "{shown}");
    assert!(
        shown.contains("  figures: tty/shapes.svg, tty/shapes.png\n"),
        "{shown}"
    );
    // The table file is the one a pipe gets.
    let piped = sidenotch(tmp.path(), &["simulate", "--out", "pipe"]);
    assert_eq!(piped.status.code(), Some(0));
    let table = std::fs::read_to_string(tmp.path().join("tty/table.csv")).unwrap();
    assert_eq!(stdout(&piped), table);
    assert!(
        stderr(&piped).contains("sample-1: Θ_max = 193.2°"),
        "{}",
        stderr(&piped)
    );
    // --print overrides the terminal.
    let (_, csv, _) = on_a_terminal(tmp.path(), &["simulate", "--print", "csv", "--out", "tty2"]);
    assert_eq!(csv.replace("\r\n", "\n"), table);
}

#[test]
fn print_summary_names_the_series_the_snaps_the_closure_and_the_files() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate", "--forces", "0:3:0.1", "--unload", "--print", "summary",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "nothing twice on stderr");
    let s = stdout(&o);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(
        lines[0],
        "sample-1: 31 tensions from 0 to 3 N (loading, and 31 unloading back); 6 notches, Θ_max = 193.2°",
        "{s}"
    );
    assert!(
        lines[1].starts_with("  Θ = 0.0° at 0 N → 193.2° at 3 N"),
        "{s}"
    );
    assert!(lines[2].starts_with("  unloaded: Θ = "), "{s}");
    assert!(
        lines[3].starts_with("  snap-through under force control at 0."),
        "{s}"
    );
    assert!(
        lines[4].starts_with("  full closure: every notch closed at "),
        "{s}"
    );
    assert_eq!(lines[5], "  table: out/simulate-sample-1/table.csv");
    assert_eq!(
        lines[6],
        "  figures: out/simulate-sample-1/shapes.svg, out/simulate-sample-1/shapes.png"
    );
    assert_eq!(lines.len(), 7, "{s}");
    // Short of closure it says how far the series got.
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--forces",
            "0:0.3:0.1",
            "--print",
            "summary",
            "--no-plot",
            "--out",
            "low",
        ],
    );
    let s = stdout(&o);
    assert!(s.contains("  full closure not reached: "), "{s}");
    assert!(!s.contains("figures:"), "{s}");
    // Position control has its own summary.
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--stroke",
            "0:1:0.25",
            "--print",
            "summary",
            "--no-plot",
            "--out",
            "st",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.starts_with("sample-1: 5 strokes (position control)"),
        "{s}"
    );
    assert!(s.contains("  table: st/table.csv"), "{s}");
}

#[test]
fn print_json_and_csv_are_the_tables_of_json_and_of_a_pipe() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let o = sidenotch(tmp.path(), args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        (stdout(&o), stderr(&o))
    };
    let base = ["simulate", "--forces", "0:1:0.25", "--no-plot"];
    let with =
        |extra: &[&'static str]| -> Vec<&str> { base.iter().chain(extra).copied().collect() };
    let (json, json_err) = run(&with(&["--json", "--out", "a"]));
    assert_eq!(
        json,
        std::fs::read_to_string(tmp.path().join("a/table.json")).unwrap()
    );
    let (printed, err) = run(&with(&["--print", "json", "--out", "b"]));
    let table =
        |dir: &str, file: &str| std::fs::read_to_string(tmp.path().join(dir).join(file)).unwrap();
    assert_eq!(printed, json, "--print json prints what --json prints");
    assert!(
        tmp.path().join("b/table.csv").exists(),
        "the file stays CSV"
    );
    assert_eq!(err.replace("b/", "a/").replace(".csv", ".json"), json_err);
    let (csv, _) = run(&with(&["--json", "--print", "csv", "--out", "c"]));
    assert_eq!(csv, table("b", "table.csv"));
    assert!(tmp.path().join("c/table.json").exists());
    let (piped, _) = run(&with(&["--out", "d"]));
    assert_eq!(piped, csv);
    let (m, _) = run(&with(&[
        "--format",
        "measurements",
        "--print",
        "csv",
        "--out",
        "e",
    ]));
    assert_eq!(m, table("e", "measurements.csv"));
    let o = sidenotch(tmp.path(), &["simulate", "--print", "yaml"]);
    common::assert_refused(&o, &["--print", "yaml"]);
}

#[test]
fn the_json_is_compact_unless_pretty_and_the_same_either_way() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["simulate", "--forces", "0:1.5:0.1", "--unload", "--no-plot"];
        args.extend_from_slice(extra);
        let o = sidenotch(tmp.path(), &args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        stdout(&o)
    };
    let compact = run(&["--json", "--out", "a"]);
    let pretty = run(&["--json", "--pretty", "--out", "b"]);
    assert_eq!(compact.lines().count(), 1, "compact: one line");
    assert!(!compact.contains(": ") && !compact.contains(", "));
    assert!(pretty.lines().count() > 1000, "pretty: a value per line");
    assert!(
        pretty.contains("\n  \"name\": \"sample-1\""),
        "two-space indent"
    );
    let a: serde_json::Value = serde_json::from_str(&compact).unwrap();
    let b: serde_json::Value = serde_json::from_str(&pretty).unwrap();
    assert_eq!(a, b, "the layout changes the whitespace only");
    // 16 loading and 16 unloading states, each with every notch.
    let states = a["states"].as_array().unwrap();
    assert_eq!(states.len(), 32);
    assert!(
        states
            .iter()
            .all(|s| s["notches"].as_array().unwrap().len() == 6)
    );
    assert_eq!(states[31]["phase"], "unload");
}
