//! Real-looking bench data (issue 11): wide tables, tensions that never repeat between
//! trials, angles only, rest angles; the workflow on them, end to end through the CLI:
//! - `import` round-trips the wide tables `synth --layout wide` writes;
//! - the noise estimate without repeated tensions is within 20 % of the truth;
//! - an effect the bench never had is not credited, and the ladder's objective never
//!   rises;
//! - `calibrate --leave-one-out` on three wrists of one stock recovers the shared
//!   parameters and predicts each left-out wrist;
//! - bad input is refused with one line naming the file or flag.
//!
//! The wrists are those of docs/tutorial-real-bench (answer/*.toml: the fiber law with
//! r_c = 1.4, plateaus 1.1 × the preset, μ = 0.2, rest angles of their own).

mod common;

use std::path::Path;

use common::{assert_refused, json, root, sidenotch, stderr, stdout};
use serde_json::Value;

const TUTORIAL: &str = "docs/tutorial-real-bench";

/// Copy the tutorial's configs into `d` (answer/ and the drawings).
fn tutorial_configs(d: &Path) {
    let src = root().join(TUTORIAL);
    std::fs::create_dir_all(d.join("answer")).unwrap();
    for w in ["wrist-a", "wrist-b", "wrist-c", "wrist-d"] {
        for sub in ["", "answer/"] {
            let from = src.join(format!("{sub}{w}.toml"));
            std::fs::copy(&from, d.join(format!("{sub}{w}.toml"))).unwrap();
        }
    }
}

/// The drawing of a wrist with the fiber law (what the tutorial calibrates).
fn fiber(d: &Path, w: &str) -> String {
    let text = std::fs::read_to_string(d.join(format!("{w}.toml"))).unwrap();
    let text = text.replace(
        "preset = \"niti-annealed\"\n",
        "preset = \"niti-annealed\"\n\n[model]\nsection_law = \"fiber\"\n",
    );
    let name = format!("{w}-fiber.toml");
    std::fs::write(d.join(&name), text).unwrap();
    name
}

fn run_ok(d: &Path, args: &[&str]) -> String {
    let o = sidenotch(d, args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    stdout(&o)
}

/// Bench-like data of `config`: loading only, each trial at its own tensions.
#[allow(clippy::too_many_arguments)]
fn bench(
    d: &Path,
    config: &str,
    forces: &str,
    trials: &str,
    noise_deg: &str,
    seed: &str,
    extra: &[&str],
    out: &str,
) {
    let mut args = vec![
        "synth",
        "--config",
        config,
        "--forces",
        forces,
        "--trials",
        trials,
        "--jitter",
        "0.04",
        "--per-notch",
        "--noise-deg",
        noise_deg,
        "--noise-mm",
        "0.05",
        "--seed",
        seed,
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    run_ok(d, &args);
}

#[test]
fn import_round_trips_wide_tables() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    tutorial_configs(d);
    for (extra, order, cols) in [
        (
            vec!["--angles-only", "--round-n", "0.001", "--round-deg", "0.1"],
            "base-first",
            "trial=Trial,force=Force (N),notch=Notch A (deg)..Notch E (deg),theta=Total (deg)",
        ),
        (
            vec!["--unload"],
            "distal-first",
            "trial=Trial,phase=Phase,force=Force (N),notch=Notch A (deg)..Notch E (deg),theta=Total (deg),x_O2=O2 x A (mm)..O2 x E (mm),y_O2=O2 y A (mm)..O2 y E (mm),x_O3=O3 x A (mm)..O3 x E (mm),y_O3=O3 y A (mm)..O3 y E (mm)",
        ),
    ] {
        let mut long = extra.clone();
        long.push("--force");
        bench(
            d,
            "answer/wrist-a.toml",
            "0:2:0.125",
            "4",
            "0.5",
            "5",
            &long,
            "long.csv",
        );
        let mut wide = extra.clone();
        wide.extend(["--layout", "wide", "--notch-order", order, "--force"]);
        bench(
            d,
            "answer/wrist-a.toml",
            "0:2:0.125",
            "4",
            "0.5",
            "5",
            &wide,
            "wide.csv",
        );
        let table = std::fs::read_to_string(d.join("wide.csv")).unwrap();
        assert!(table.starts_with("Trial,"), "{table}");
        let report = run_ok(
            d,
            &[
                "import",
                "--wide",
                "wide.csv",
                "--columns",
                cols,
                "--notch-order",
                order,
                "--config",
                "wrist-a.toml",
                "--out",
                "back.csv",
                "--force",
            ],
        );
        assert!(report.contains("4 trials"), "{report}");
        let a = std::fs::read_to_string(d.join("long.csv")).unwrap();
        let b = std::fs::read_to_string(d.join("back.csv")).unwrap();
        assert_eq!(a, b, "{order}: the import differs from the long table");
    }
    // The JSON report: rounding, units, and no tension shared by two trials but the rest.
    let v = json(
        d,
        &[
            "import",
            "--wide",
            "wide.csv",
            "--columns",
            "trial=Trial,phase=Phase,force=Force (N),theta=Total (deg)",
            "--out",
            "t.csv",
            "--force",
            "--json",
        ],
    );
    assert_eq!(v["units"]["force"]["unit"], "N");
    assert_eq!(v["units"]["force"]["source"], "header");
    assert_eq!(v["trials"], 4);
    assert!(v["phase_rows"][1].as_u64().unwrap() > 0);
}

/// Five trials at tensions of their own (no nonzero tension shared): the noise of every
/// kind, estimated about a smooth curve over tension, is within 20 % of the truth.
#[test]
fn noise_without_repeated_tensions_is_within_20_percent() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cfg = root().join("configs/sample-2.toml");
    let cfg = cfg.to_str().unwrap();
    for seed in ["1", "2"] {
        bench(
            d,
            cfg,
            "0:1.2:0.02",
            "5",
            "0.8",
            seed,
            &["--force"],
            "n.csv",
        );
        let c = json(
            d,
            &[
                "compare",
                "--config",
                cfg,
                "--data",
                "n.csv",
                "--json",
                "--no-plot",
                "--force",
            ],
        );
        let n = &c["noise"];
        for (k, key, truth) in [
            (0, "angle_deg", 0.8),
            (1, "notch_angle_deg", 0.8),
            (2, "position_mm", 0.05),
        ] {
            assert_eq!(n["method"][k], "smooth", "{n}");
            let v = n[key].as_f64().unwrap();
            assert!(
                (v - truth).abs() <= 0.2 * truth,
                "seed {seed}: {key} = {v}, truth {truth}"
            );
            assert!(n["dof"][k].as_u64().unwrap() >= 10);
        }
    }
}

/// A hidden compression asymmetry (fiber law) diagnosed with the paper's law on angles-
/// only data: the insert and the tip loads, which the bench did not have, are fitted but
/// not credited; nothing they stand for ends in the ladder; the objective printed at every
/// rung falls.
#[test]
fn absent_effects_are_not_credited_and_the_objective_never_rises() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    tutorial_configs(d);
    bench(
        d,
        "answer/wrist-a.toml",
        "0:2:0.1",
        "4",
        "0.5",
        "3",
        &["--angles-only", "--force"],
        "a.csv",
    );
    let g = json(
        d,
        &[
            "diagnose",
            "--config",
            "wrist-a.toml",
            "--data",
            "a.csv",
            "--greedy",
            "--refit",
            "friction.mu,material.plateau_scale",
            "--json",
            "--plot-dir",
            "ladder",
        ],
    );
    let absent = ["insert_stiffness", "tip_load", "tip_wrench"];
    assert!(
        !absent.contains(&g["best"].as_str().unwrap_or("")),
        "{}",
        g["verdict"]
    );
    for c in g["candidates"].as_array().unwrap() {
        if absent.contains(&c["effect"].as_str().unwrap()) {
            assert_eq!(c["eligible"], false, "{c}");
            assert!(c["excluded_by_bench"].as_str().unwrap().contains("[bench]"));
        }
    }
    let ladder = g["ladder"].as_array().unwrap();
    assert!(!ladder.is_empty(), "{}", g["final_verdict"]);
    let names: Vec<&str> = ladder
        .iter()
        .map(|s| s["effect"].as_str().unwrap())
        .collect();
    assert!(names.iter().all(|n| !absent.contains(n)), "{names:?}");
    assert!(
        names.contains(&"asymmetry"),
        "{names:?}: {}",
        g["final_verdict"]
    );
    let mut last = g["baseline"]["chi2"].as_f64().unwrap();
    for s in ladder {
        let chi2 = s["chi2"].as_f64().unwrap();
        assert!(chi2 <= last, "{names:?}: χ² rose from {last} to {chi2}");
        last = chi2;
        // Every quantity the data have is reported at every rung.
        assert!(s["metrics"]["angle_rmse_deg"].is_number());
        assert!(s["metrics"]["notch_angle_rmse_deg"].is_number());
    }
    assert_eq!(g["final_chi2"].as_f64().unwrap(), last);
    // With the bench declaring a tip contact, the tip loads are credited candidates.
    let o = json(
        d,
        &[
            "diagnose",
            "--config",
            "wrist-a.toml",
            "--data",
            "a.csv",
            "--bench",
            "tip_contact",
            "--no-predictive",
            "--json",
        ],
    );
    let tw = o["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["effect"] == "tip_wrench")
        .unwrap();
    assert!(tw["excluded_by_bench"].is_null(), "{tw}");
}

fn leave_one_out(d: &Path) -> Value {
    let sets: Vec<String> = ["wrist-a", "wrist-b", "wrist-c"]
        .iter()
        .map(|w| format!("{}={w}.csv", fiber(d, w)))
        .collect();
    let mut args = vec!["calibrate"];
    for s in &sets {
        args.extend(["--set", s.as_str()]);
    }
    args.extend([
        "--shared",
        "friction.mu,material.plateau_scale,material.compression_ratio",
        "--each",
        "notch_set",
        "--leave-one-out",
        "--json",
        "--out",
        "calibrated",
    ]);
    json(d, &args)
}

/// Three wrists of one stock, the model with the generating physics (fiber law): the
/// joint calibration recovers μ, the plateau scale and r_c; each wrist predicted from the
/// other two and its own zero-tension readings comes within 1.5 × what the generating
/// config itself achieves with those readings, and on average within 1.5 × the
/// prediction floor (the noise floor with the readings' uncertainty propagated).
#[test]
fn calibrate_leave_one_out_recovers_the_stock_and_predicts_each_wrist() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    tutorial_configs(d);
    for (w, forces, seed) in [
        ("wrist-a", "0:2.0:0.1", "61"),
        ("wrist-b", "0:1.15:0.06", "62"),
        ("wrist-c", "0:2.55:0.13", "63"),
    ] {
        bench(
            d,
            &format!("answer/{w}.toml"),
            forces,
            "6",
            "0.5",
            seed,
            &[
                "--angles-only",
                "--round-n",
                "0.001",
                "--round-deg",
                "0.1",
                "--force",
            ],
            &format!("{w}.csv"),
        );
    }
    let c = leave_one_out(d);
    for (name, truth, tol) in [
        ("friction.mu", 0.2, 0.01),
        ("material.plateau_scale", 1.1, 0.02),
        ("material.compression_ratio", 1.4, 0.05),
    ] {
        let v = c["shared"][name]["value"].as_f64().unwrap();
        assert!((v - truth).abs() <= tol, "{name} = {v}, truth {truth}");
        assert!(c["shared"][name]["uncertainty"].is_number());
    }
    let loo = &c["leave_one_out"];
    let wrists = loo["instruments"].as_array().unwrap();
    assert_eq!(wrists.len(), 3);
    let mut ratios = Vec::new();
    for (k, r) in wrists.iter().enumerate() {
        let name = r["name"].as_str().unwrap();
        // Every fold recovers the stock too.
        let sh = &loo["shared"][k];
        assert!(
            (sh["friction.mu"].as_f64().unwrap() - 0.2).abs() < 0.02,
            "{sh}"
        );
        // The generating config with the same readings of the rest angles.
        let read: Vec<String> = (1..)
            .map_while(|j| r["each"][format!("notch_set.theta0_deg[{j}]")].as_f64())
            .map(|v| format!("{v}"))
            .collect();
        assert!(
            !read.is_empty()
                && r["each_source"]["notch_set.theta0_deg[1]"] == "zero-tension readings"
        );
        let answer = std::fs::read_to_string(d.join(format!("answer/{name}.toml"))).unwrap();
        let start = answer.find("theta0_deg = [").unwrap();
        let end = start + answer[start..].find(']').unwrap() + 1;
        let oracle = format!(
            "{}theta0_deg = [{}]{}",
            &answer[..start],
            read.join(", "),
            &answer[end..]
        );
        std::fs::write(d.join("oracle.toml"), oracle).unwrap();
        let o = json(
            d,
            &[
                "compare",
                "--config",
                "oracle.toml",
                "--data",
                &format!("{name}.csv"),
                "--json",
                "--no-plot",
                "--force",
            ],
        );
        let best = o["angle_rmse_deg"].as_f64().unwrap();
        let got = r["angle_rmse_deg"].as_f64().unwrap();
        assert!(
            got <= 1.5 * best,
            "{name}: predicted {got}°, the generating config {best}°"
        );
        ratios.push(got / r["prediction_floor_deg"].as_f64().unwrap());
        assert!(r["position_rmse_mm"].is_null(), "angles only");
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    assert!(mean <= 1.5, "{ratios:?}");
    assert!(loo["mean_angle_rmse_pct"].as_f64().unwrap() < 2.0);
    // One calibrated config per instrument, readable by every command.
    for w in ["wrist-a", "wrist-b", "wrist-c"] {
        let p = format!("calibrated/{w}.toml");
        run_ok(d, &["info", "--config", &p]);
    }
}

#[test]
fn bad_real_bench_input_is_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    tutorial_configs(d);
    std::fs::write(d.join("dup.csv"), "Trial,Force,A,B,A,Total\n1,0,1,2,3,6\n").unwrap();
    std::fs::write(
        d.join("ok.csv"),
        "Trial,Force,A,B,C,Total\n1,0,1,2,3,6\n1,0.5,5,6,7,18\n",
    )
    .unwrap();
    let import = |file: &str, cols: &str, extra: &[&str]| {
        let mut a = vec![
            "import",
            "--wide",
            file,
            "--columns",
            cols,
            "--out",
            "x.csv",
        ];
        a.extend_from_slice(extra);
        sidenotch(d, &a)
    };
    assert_refused(
        &import(
            "dup.csv",
            "trial=Trial,force=Force,notch=A|B,theta=Total",
            &["--notch-order", "base-first"],
        ),
        &["dup.csv", "column `A` appears 2 times"],
    );
    assert_refused(
        &import("ok.csv", "trial=Trial,force=Tension,theta=Total", &[]),
        &["ok.csv", "no column `Tension`"],
    );
    assert_refused(
        &import(
            "ok.csv",
            "trial=Trial,force=Force,notch=A..C,theta=Total",
            &["--notch-order", "base-first", "--config", "wrist-a.toml"],
        ),
        &[
            "--columns",
            "ok.csv",
            "3 notch columns are mapped, the config has 5 notches",
        ],
    );
    assert_refused(
        &import("ok.csv", "trial=Trial,force=Force,notch=A..C", &[]),
        &["--notch-order"],
    );
    assert_refused(
        &import("missing.csv", "force=F,theta=T", &[]),
        &["missing.csv"],
    );
    bench(
        d,
        "answer/wrist-a.toml",
        "0:2:0.25",
        "3",
        "0.5",
        "1",
        &["--angles-only", "--force"],
        "a.csv",
    );
    let refusals: [(&[&str], &[&str]); 9] = [
        (
            &[
                "calibrate",
                "--set",
                "wrist-a.toml=a.csv",
                "--shared",
                "friction.nu",
            ],
            &["--shared friction.nu", "friction has friction.mu"],
        ),
        (
            &[
                "calibrate",
                "--set",
                "wrist-a.toml=a.csv",
                "--shared",
                "friction.mu",
                "--leave-one-out",
            ],
            &["--leave-one-out", "at least two --set"],
        ),
        (
            &[
                "calibrate",
                "--set",
                "wrist-a.toml",
                "--shared",
                "friction.mu",
            ],
            &["--set wrist-a.toml", "CONFIG=DATA"],
        ),
        (
            &[
                "calibrate",
                "--set",
                "wrist-a.toml=a.csv",
                "--set",
                "wrist-a.toml=a.csv",
                "--shared",
                "friction.mu",
            ],
            &["two instruments are named `wrist-a`"],
        ),
        (
            &[
                "calibrate",
                "--set",
                "wrist-a.toml=a.csv",
                "--shared",
                "material.compression_ratio",
            ],
            &[
                "--shared material.compression_ratio",
                "wrist-a.toml",
                "section_law",
            ],
        ),
        (
            &[
                "calibrate",
                "--set",
                "wrist-a.toml=a.csv",
                "--shared",
                "friction.mu",
                "--each",
                "friction.mu",
            ],
            &["--each friction.mu", "also --shared"],
        ),
        (
            &[
                "diagnose",
                "--config",
                "wrist-a.toml",
                "--data",
                "a.csv",
                "--exclude",
                "insert",
            ],
            &["--exclude insert", "not a candidate"],
        ),
        (
            &[
                "diagnose",
                "--config",
                "wrist-a.toml",
                "--data",
                "a.csv",
                "--bench",
                "camera",
            ],
            &["--bench camera"],
        ),
        (
            &[
                "diagnose",
                "--config",
                "wrist-a.toml",
                "--data",
                "a.csv",
                "--refit",
                "friction.nu",
            ],
            &["--refit friction.nu"],
        ),
    ];
    for (args, needles) in refusals {
        assert_refused(&sidenotch(d, args), needles);
    }
}
