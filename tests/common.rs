//! Helpers shared by the end-to-end tests: run the real binary in a temporary folder.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("workspace root")
}

/// Run `sidenotch` with `args` in `cwd`.
pub fn sidenotch(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sidenotch"))
        .args(args)
        .current_dir(cwd)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the binary runs")
}

/// Run `sidenotch-design` with `args` in `cwd`.
pub fn sidenotch_design(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sidenotch-design"))
        .args(args)
        .current_dir(cwd)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the binary runs")
}

/// Stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Assert a refusal: exit code 2, one line `sidenotch: …` containing every needle,
/// no panic, no backtrace.
pub fn assert_refused(o: &Output, needles: &[&str]) {
    assert_refused_by(o, "sidenotch", needles);
}

/// [`assert_refused`] for the binary `prog`.
pub fn assert_refused_by(o: &Output, prog: &str, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code; stderr: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one line expected: {err}");
    assert!(lines[0].starts_with(&format!("{prog}: ")), "{err}");
    for n in needles {
        assert!(lines[0].contains(n), "`{n}` not in: {err}");
    }
    assert!(
        !err.contains("panicked") && !err.contains("backtrace") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
}

/// (geometry config, largest tension [N]).
pub const GEOMETRIES: [(&str, f64); 2] = [
    ("configs/sample-2.toml", 1.2),
    ("configs/examples/tip-first.toml", 2.0),
];

/// The config text without its [effects] table, then `effects` appended.
pub fn with_effects(geometry: &str, material: Option<&str>, effects: &[&str]) -> String {
    let text = std::fs::read_to_string(root().join(geometry)).unwrap();
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skip = line == "[effects]" || (material.is_some() && line == "[material]");
        }
        if !skip {
            out += line;
            out.push('\n');
        }
    }
    if let Some(m) = material {
        out += m;
        out.push('\n');
    }
    out += "[effects]\n";
    for e in effects {
        out += e;
        out.push('\n');
    }
    out
}

pub fn json(dir: &Path, args: &[&str]) -> Value {
    let o = sidenotch(dir, args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    serde_json::from_str(&stdout(&o)).unwrap()
}

pub struct Case {
    /// The config the data come from.
    pub truth: String,
    /// The config diagnosed.
    pub base: String,
}

/// Synthesize from the truth, diagnose the base; returns (diagnosis, truth's position
/// RMSE, the folder of the run).
pub fn run_in(case: &Case, fmax: f64, extra: &[&str]) -> (Value, f64, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("truth.toml"), &case.truth).unwrap();
    std::fs::write(d.join("base.toml"), &case.base).unwrap();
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
            "1.5",
            "--seed",
            "11",
            "--out",
            "data.csv",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let truth = json(
        d,
        &[
            "compare",
            "--config",
            "truth.toml",
            "--data",
            "data.csv",
            "--json",
            "--no-plot",
        ],
    );
    let floor = truth["position_rmse_mm"].as_f64().unwrap();
    let mut args = vec![
        "diagnose",
        "--config",
        "base.toml",
        "--data",
        "data.csv",
        "--json",
    ];
    args.extend_from_slice(extra);
    (json(d, &args), floor, dir)
}

pub fn run(case: &Case, fmax: f64, extra: &[&str]) -> (Value, f64) {
    let (v, f, _) = run_in(case, fmax, extra);
    (v, f)
}
