//! Hardening of the solver (issue "one exit-code rule"): residual bounds that scale with
//! the problem, tensions far beyond full closure, and one exit code for one input — 0
//! when the model answers; 2, naming the config, the state and what to change, when a
//! valid config cannot be solved where it was asked; the same with or without plots.
//!
//! The configs are in `tests/corpus/solver/` (each says what it used to do); the refusals
//! of configs the model cannot take at all are rows of the bad-input corpus
//! (`tests/corpus/expected.csv`, run by `tests/bad_input.rs`).

mod common;

use std::path::PathBuf;

use common::{assert_refused, root, sidenotch, stderr, stdout};
use serde_json::Value;

fn solver_corpus(name: &str) -> PathBuf {
    root().join("tests/corpus/solver").join(name)
}

fn regression(name: &str) -> PathBuf {
    root().join("crates/model/tests/regressions").join(name)
}

/// `simulate --json --no-plot` of `config` at `forces` (None: the default range).
fn simulate_json(config: &str, forces: Option<&str>) -> Value {
    let tmp = tempfile::tempdir().unwrap();
    let mut args = vec!["simulate", "--config", config, "--json", "--no-plot"];
    if let Some(f) = forces {
        args.extend(["--forces", f]);
    }
    args.extend(["--out", "out"]);
    let o = sidenotch(tmp.path(), &args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{config} {forces:?}: {}",
        stderr(&o)
    );
    serde_json::from_str(&stdout(&o)).unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Every state of a `simulate --json` output is all closed at Θ_max and meets the bounds
/// of docs/model.md §5 scaled with the problem: |ΔF_t| ≤ max(1e-9, 1e-12 F_t) and the contact
/// moments ≥ −max(1e-9, 1e-12 M), M the largest moment present.
fn assert_all_closed_within_scaled_bounds(v: &Value, notches: usize) {
    let theta_max = num(&v["theta_max_deg"]);
    let states = v["states"].as_array().unwrap();
    assert!(!states.is_empty());
    for s in states {
        let f = num(&s["force_n"]);
        let closed: Vec<u64> = s["closed"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_u64().unwrap())
            .collect();
        assert_eq!(closed, (1..=notches as u64).collect::<Vec<_>>(), "at {f} N");
        assert!(
            (num(&s["theta_deg"]) - theta_max).abs() <= 1e-9 * theta_max,
            "at {f} N: Θ = {} vs Θ_max = {theta_max}",
            s["theta_deg"]
        );
        let r = &s["residuals"];
        assert!(
            num(&r["force_n"]) <= (1e-12 * f).max(1e-9),
            "at {f} N: |ΔF_t| = {}",
            r["force_n"]
        );
        let moment = s["notches"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| num(&n["moment_nmm"]).abs() + num(&n["beam_moment_nmm"]).abs())
            .fold(0.0, f64::max);
        assert!(moment.is_finite() && moment > 0.0, "at {f} N");
        let bound = (1e-12 * moment).max(1e-9);
        assert!(num(&r["moment_nmm"]) <= bound, "at {f} N: {r}");
        assert!(num(&r["contact_nmm"]) <= bound, "at {f} N: {r}");
        for n in s["notches"].as_array().unwrap() {
            assert!(num(&n["contact_moment_nmm"]) >= -bound, "at {f} N: {n}");
        }
    }
}

#[test]
fn tensions_far_beyond_full_closure_are_answered_all_closed() {
    let config = root().join("configs/sample-1.toml");
    let config = config.to_str().unwrap();
    // 1e15 N used to fail with "misses the residual bounds: |ΔF_t| = 1.25e-1 N": the
    // spacing of doubles there is 0.125 N, so no absolute bound in N can hold.
    for forces in ["1e15:1e15:1", "1e6:1e6:1", "1e4:1e5:1e4"] {
        let v = simulate_json(config, Some(forces));
        assert_all_closed_within_scaled_bounds(&v, 6);
    }
    let v = simulate_json(config, Some("1e15:1e15:1"));
    let s = &v["states"][0];
    assert_eq!(num(&s["force_n"]), 1e15);
    // The tension at the tip is the actuator's divided by the capstan factor of the
    // closed chain: less, but of the same order.
    let tip = num(&s["f_app1_n"]);
    assert!(tip < 1e15 && tip > 1e13, "{tip}");
}

#[test]
fn a_tension_whose_moments_overflow_is_an_input_error_in_a_short_line() {
    let tmp = tempfile::tempdir().unwrap();
    let config = root().join("configs/sample-1.toml");
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--config",
            config.to_str().unwrap(),
            "--forces",
            "1e308",
            "--no-plot",
            "--out",
            "out",
        ],
    );
    assert_refused(
        &o,
        &[
            "sample-1.toml",
            "F_t = 1e308 N",
            "not a finite number",
            "--forces",
        ],
    );
    // The tension is not spelled out in 309 digits.
    assert!(!stderr(&o).contains("0000000000"), "{}", stderr(&o));
    assert!(!tmp.path().join("out").exists());
}

#[test]
fn stiff_and_steep_materials_are_traced_to_full_closure() {
    // Both used to stop with "corrector did not converge" at a few hundred to ten
    // thousand newtons (absolute corrector tolerances, a fixed tension ceiling of 1e4 N),
    // exit code 1 for the default range.
    for name in ["stiff-linear.toml", "steep-curve.toml"] {
        let config = solver_corpus(name);
        let v = simulate_json(config.to_str().unwrap(), None);
        let states = v["states"].as_array().unwrap();
        assert_eq!(states.len(), 41, "{name}");
        let last = states.last().unwrap();
        assert!(num(&last["force_n"]) > 1e4, "{name}: {}", last["force_n"]);
        assert_all_closed_within_scaled_bounds(
            &serde_json::json!({
                "theta_max_deg": v["theta_max_deg"],
                "states": [last],
            }),
            6,
        );
        // Far above closure as well.
        let v = simulate_json(config.to_str().unwrap(), Some("1e12:1e13:3e12"));
        assert_all_closed_within_scaled_bounds(&v, 6);
    }
}

#[test]
fn the_exit_code_and_the_table_do_not_depend_on_the_plots() {
    // tip-load-fold-pair and sequential-tip-load used to exit 1 with plots and 0 without
    // (the figure's snap-through search solved a fold pair of no length and got NaN; its
    // dense curve asked the sequential algorithm for tensions without a solution).
    for name in [
        "tip-load-fold-pair.toml",
        "sequential-tip-load.toml",
        "steep-curve.toml",
        "stiff-linear.toml",
    ] {
        let config = solver_corpus(name);
        let tmp = tempfile::tempdir().unwrap();
        let run = |out: &str, plots: bool| {
            let mut args = vec![
                "simulate",
                "--config",
                config.to_str().unwrap(),
                "--out",
                out,
            ];
            if !plots {
                args.push("--no-plot");
            }
            sidenotch(tmp.path(), &args)
        };
        let bare = run("bare", false);
        let drawn = run("drawn", true);
        assert_eq!(bare.status.code(), Some(0), "{name}: {}", stderr(&bare));
        assert_eq!(drawn.status.code(), Some(0), "{name}: {}", stderr(&drawn));
        assert_eq!(stdout(&bare), stdout(&drawn), "{name}: the tables differ");
        assert!(tmp.path().join("drawn/shapes.svg").is_file(), "{name}");
        assert!(
            !stderr(&drawn).contains("NaN"),
            "{name}: {}",
            stderr(&drawn)
        );
    }
}

#[test]
fn a_tension_beyond_a_path_that_stops_early_is_an_input_error_saying_what_to_ask() {
    // The tracer fails near 27.3 N for this instrument (a notch past 180°): tensions
    // below are answered, one above is the user's to change: exit code 2 (it was 1),
    // naming the config, the tension, why, and the largest tension that can be asked.
    let config = regression("tracer-stops-early.toml");
    let config = config.to_str().unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--config",
            config,
            "--forces",
            "0:40:10",
            "--no-plot",
            "--out",
            "out",
        ],
    );
    assert_refused(
        &o,
        &[
            "tracer-stops-early.toml",
            "F_t = 30 N",
            "beyond the traced equilibrium path, which stops at 27.3",
            "corrector did not converge",
            "ask for tensions up to 27.3",
            "--forces",
        ],
    );
    assert!(!tmp.path().join("out").exists());
    let v = simulate_json(config, Some("0:20:5"));
    assert_eq!(v["states"].as_array().unwrap().len(), 5);
}

#[test]
fn a_solver_message_repeats_at_most_80_characters_of_a_long_config_path() {
    let tmp = tempfile::tempdir().unwrap();
    let deep = tmp
        .path()
        .join("a-folder-with-a-rather-long-name-for-the-bench-data-of-this-week")
        .join("and-another-one-below-it-for-the-instrument-of-the-day");
    std::fs::create_dir_all(&deep).unwrap();
    let config = deep.join("tracer-stops-early.toml");
    std::fs::copy(regression("tracer-stops-early.toml"), &config).unwrap();
    let full = config.to_str().unwrap();
    assert!(full.chars().count() > 120);
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--config",
            full,
            "--forces",
            "40",
            "--no-plot",
            "--out",
            "out",
        ],
    );
    assert_refused(&o, &["tracer-stops-early.toml", "F_t = 40 N", "..."]);
    let err = stderr(&o);
    assert!(!err.contains(full), "{err}");
    // No run of the path longer than 80 characters appears in the message.
    for start in 0..full.len().saturating_sub(81) {
        if full.is_char_boundary(start) && full.is_char_boundary(start + 81) {
            assert!(!err.contains(&full[start..start + 81]), "{err}");
        }
    }
}

#[test]
fn the_default_range_stays_inside_the_traced_path() {
    // The path stops early at 27.33 N: the default range ends there (it used to end at
    // nice_ceiling(1.05 × 27.33 N) = 27.75 N and refuse a tension the user never gave).
    let config = regression("tracer-stops-early.toml");
    let v = simulate_json(config.to_str().unwrap(), None);
    let states = v["states"].as_array().unwrap();
    let top = states
        .iter()
        .map(|s| num(&s["force_n"]))
        .fold(0.0, f64::max);
    assert!(top > 20.0 && top < 27.33, "{top}");
}
