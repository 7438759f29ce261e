//! End-to-end tests of `sidenotch-design` and `sidenotch sweep`: the returned design meets
//! every constraint when re-simulated from its design.toml alone (checked here with the
//! forward model's public API, independently of the design crate), infeasible requests
//! are refused with the constraint and the amount, and the search is repeatable.

mod common;

use std::path::Path;

use common::{assert_refused_by, sidenotch, sidenotch_design, stderr, stdout};
use sidenotch_model::{Instrument, Outline, Solver};

/// What a design must do, as the test states it.
struct Requirement {
    target_deg: f64,
    lumen_mm: f64,
    max_force_n: f64,
    strain_limit: f64,
    max_length_mm: f64,
}

const DEFAULTS: Requirement = Requirement {
    target_deg: 180.0,
    lumen_mm: 12.0,
    max_force_n: 5.0,
    strain_limit: 0.06,
    max_length_mm: 30.0,
};

/// Re-simulate `dir/design.toml` and assert every constraint; returns the force that
/// reaches the target and the closing order up to full closure.
fn check_design(dir: &Path, req: &Requirement) -> (f64, Vec<usize>) {
    let inst = Instrument::load(&dir.join("design.toml")).expect("design.toml reads back");
    let model = inst.model();
    let target = req.target_deg.to_radians();
    // Capacity, Eq. (44).
    assert!(
        model.theta_max_total() >= target,
        "Θ_max {}",
        model.theta_max_total().to_degrees()
    );
    // The target is reached under loading within the force limit: bisection on the
    // ordinary loading states.
    let mut solver = Solver::new(model);
    assert!(solver.loading(req.max_force_n).unwrap().theta_rad >= target);
    let (mut lo, mut hi) = (0.0, req.max_force_n);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if solver.loading(mid).unwrap().theta_rad >= target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let f_req = hi;
    // The lumen at every load from 0 to that force: the whole outline's lateral extent.
    let forces: Vec<f64> = (0..=500).map(|k| f_req * k as f64 / 500.0).collect();
    for s in solver.loading_curve(&forces).unwrap() {
        assert!(s.residuals.ok());
        let e = Outline::of(model, &s).lateral_extent_mm();
        assert!(e <= req.lumen_mm, "extent {e} mm at {} N", s.force_n);
    }
    // Strain at closure, every notch.
    for (j, e) in model.closure_strains().iter().enumerate() {
        assert!(*e <= req.strain_limit + 1e-12, "notch {}: {e}", j + 1);
    }
    // Manufacturability with the default shop limits, and the length.
    let od = inst.outer_diameter_mm();
    let mut length = 0.0;
    for t in inst.notches() {
        assert!(t.beam_length_mm >= 0.25 + 2.0 * 0.02 - 1e-9);
        assert!(t.tooth_height_mm >= 0.5 - 1e-9);
        assert!(od - t.depth_mm >= 0.1 - 1e-9);
        length += t.beam_length_mm + t.tooth_height_mm;
    }
    assert!(length <= req.max_length_mm);
    // Closing order under loading to full closure.
    let full = solver.loading_path().unwrap().max_tension();
    let mut order = Vec::new();
    for s in solver
        .loading_curve(
            &(1..=600)
                .map(|k| full * k as f64 / 600.0)
                .collect::<Vec<_>>(),
        )
        .unwrap()
    {
        for (j, n) in s.notches.iter().enumerate() {
            if n.closed && !order.contains(&(j + 1)) {
                order.push(j + 1);
            }
        }
    }
    (f_req, order)
}

/// A smaller search budget for the tests that check other requests than the default.
const QUICK: &[&str] = &[
    "--samples",
    "1024",
    "--finalists",
    "2",
    "--yield-samples",
    "50",
];

/// Run `sidenotch-design ARGS BUDGET --out OUT` in `cwd`, asserting success.
fn design_into(cwd: &Path, out: &Path, args: &[&str], budget: &[&str]) -> std::process::Output {
    let mut all: Vec<&str> = args.to_vec();
    all.extend_from_slice(budget);
    all.extend_from_slice(&["--out", out.to_str().unwrap()]);
    let o = sidenotch_design(cwd, &all);
    assert_eq!(o.status.code(), Some(0), "{all:?}: {}", stderr(&o));
    o
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_default_design_meets_every_constraint_when_re_simulated() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("d");
    let o = sidenotch_design(
        tmp.path(),
        &[
            "--target",
            "180deg",
            "--lumen",
            "12mm",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (f_req, _) = check_design(&out, &DEFAULTS);
    let s = summary(&out);
    // The summary agrees with the re-simulation and carries the run's figures.
    let f = s["objectives"]["force_n"].as_f64().unwrap();
    assert!((f - f_req).abs() < 1e-6 * f_req.max(1.0), "{f} vs {f_req}");
    assert!(s["candidates_evaluated"].as_u64().unwrap() > 10_000);
    assert!(s["candidates_per_second"].as_f64().unwrap() > 0.0);
    assert!(s["run_time_s"].as_f64().unwrap() > 0.0);
    assert_eq!(s["inputs"]["seed"], 1);
    let names: Vec<&str> = s["constraints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    for n in [
        "angle_capacity",
        "force",
        "envelope",
        "closure_strain",
        "length",
        "opening",
        "tooth",
        "beam_thickness",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    for c in s["constraints"].as_array().unwrap() {
        assert!(
            c["ok"].as_bool().unwrap() && c["margin"].as_f64().unwrap() >= 0.0,
            "{c}"
        );
    }
    let y = &s["yield"];
    assert_eq!(y["samples"], 200);
    assert!(y["yield_fraction"].as_f64().unwrap() >= 0.9, "{y}");
    for f in [
        "design.svg",
        "design.png",
        "envelope.svg",
        "evaluations.csv",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The evaluation table has one row per recorded candidate, with every variable.
    let csv = std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "id",
        "origin",
        "feasible",
        "force_N",
        "depth_1_mm",
        "beam_length_1_mm",
        "tooth_height_1_mm",
    ] {
        assert!(header.split(',').any(|h| h == col), "{col} not in {header}");
    }
    assert!(csv.lines().count() > 10_000);
    // The design config runs as is through the other commands.
    let o = sidenotch(
        tmp.path(),
        &[
            "simulate",
            "--config",
            out.join("design.toml").to_str().unwrap(),
            "--forces",
            "0:0.2:0.05",
            "--no-plot",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // The cut files of the design: the program, read back, cuts design.toml's notches.
    let cut = &s["cut_files"];
    assert!(cut["max_deviation_mm"].as_f64().unwrap() < 1e-3, "{cut}");
    let inst = sidenotch_model::Instrument::load(&out.join("design.toml")).unwrap();
    let settings = sidenotch_export::CutSettings::default();
    let profile = sidenotch_export::Profile::new(&inst, &settings).unwrap();
    let nc = std::fs::read_to_string(out.join("cut").join("design-180deg-12mm.nc")).unwrap();
    let run = sidenotch_export::Machine::new().run(&nc).unwrap();
    let ins = sidenotch_export::inspect::inspect(&profile, &run);
    assert!(
        ins.deviation(&profile).within(1e-3),
        "{:?}",
        ins.deviation(&profile)
    );
    assert!(ins.worst_intrusion.depth_mm <= 1e-3);
    for ext in ["dxf", "svg"] {
        assert!(
            out.join("cut")
                .join(format!("design-180deg-12mm.{ext}"))
                .is_file()
        );
    }
}

#[test]
fn designs_for_other_targets_and_lumens_meet_every_constraint() {
    for (target, lumen) in [(90.0, 6.0), (120.0, 9.0), (180.0, 9.0)] {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("d");
        let (t, l) = (format!("{target}deg"), format!("{lumen}mm"));
        design_into(
            tmp.path(),
            &out,
            &["--target", &t, "--lumen", &l, "--no-plot"],
            QUICK,
        );
        let req = Requirement {
            target_deg: target,
            lumen_mm: lumen,
            ..DEFAULTS
        };
        check_design(&out, &req);
    }
}

#[test]
fn a_tip_first_design_closes_its_notches_in_order_from_the_tip() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("d");
    let o = design_into(
        tmp.path(),
        &out,
        &[
            "--target",
            "180deg",
            "--lumen",
            "12mm",
            "--tip-first",
            "--no-plot",
        ],
        QUICK,
    );
    let (_, order) = check_design(&out, &DEFAULTS);
    let n = Instrument::load(&out.join("design.toml"))
        .unwrap()
        .notches()
        .len();
    assert_eq!(order, (1..=n).collect::<Vec<_>>(), "closing order");
    assert!(stdout(&o).contains("closing order under loading: [1, 2"));
}

#[test]
fn infeasible_requests_name_the_constraint_and_the_amount() {
    let tmp = tempfile::tempdir().unwrap();
    let o = sidenotch_design(tmp.path(), &["--target", "180deg", "--lumen", "2mm"]);
    assert_refused_by(
        &o,
        "sidenotch-design",
        &["infeasible", "envelope", "2 mm", "by 0.300 mm"],
    );
    let o = sidenotch_design(
        tmp.path(),
        &[
            "--target",
            "180deg",
            "--lumen",
            "12mm",
            "--max-force",
            "0.05N",
            "--samples",
            "512",
            "--finalists",
            "2",
        ],
    );
    assert_refused_by(
        &o,
        "sidenotch-design",
        &["infeasible", "force", "limit 0.05 N"],
    );
    // By how much: the force some design needs above the limit, or (when none reaches
    // the target below the search's force ceiling) the angle short of the target.
    let err = stderr(&o);
    assert!(
        err.contains("above the limit 0.05 N by") || err.contains("short of the target 180.0° by"),
        "{err}"
    );
    let o = sidenotch_design(
        tmp.path(),
        &[
            "--target",
            "180deg",
            "--lumen",
            "12mm",
            "--strain-limit",
            "1%",
        ],
    );
    assert_refused_by(
        &o,
        "sidenotch-design",
        &["closure_strain", "above the limit 1.00 %"],
    );
    let o = sidenotch_design(
        tmp.path(),
        &[
            "--target",
            "300deg",
            "--lumen",
            "12mm",
            "--max-length",
            "8mm",
        ],
    );
    assert_refused_by(
        &o,
        "sidenotch-design",
        &["angle_capacity", "below the target 300.0°"],
    );
    // Nothing was written for a refused request.
    assert!(!tmp.path().join("results").exists());
}

#[test]
fn bad_options_are_refused_naming_the_option() {
    let tmp = tempfile::tempdir().unwrap();
    for (args, needle) in [
        (vec!["--target", "abc", "--lumen", "12mm"], "--target"),
        (vec!["--target", "180deg", "--lumen", "-3mm"], "--lumen"),
        (
            vec![
                "--target",
                "180deg",
                "--lumen",
                "12mm",
                "--tube",
                "2.0x2.3mm",
            ],
            "--tube",
        ),
        (
            vec!["--target", "180deg", "--lumen", "12mm", "--notches", "5..3"],
            "--notches",
        ),
        (
            vec![
                "--target",
                "180deg",
                "--lumen",
                "12mm",
                "--tolerance",
                "1mm",
            ],
            "--tolerance",
        ),
        (
            vec![
                "--target",
                "180deg",
                "--lumen",
                "12mm",
                "--material",
                "unobtainium",
            ],
            "unobtainium",
        ),
        (vec!["--target", "180deg"], "--lumen"),
    ] {
        let o = sidenotch_design(tmp.path(), &args);
        assert_refused_by(&o, "sidenotch-design", &[needle]);
    }
}

#[test]
fn the_same_seed_gives_the_same_design_and_table() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |name: &str, seed: &str| {
        let out = tmp.path().join(name);
        let o = sidenotch_design(
            tmp.path(),
            &[
                "--target",
                "150deg",
                "--lumen",
                "10mm",
                "--samples",
                "256",
                "--finalists",
                "2",
                "--yield-samples",
                "30",
                "--notches",
                "4..6",
                "--seed",
                seed,
                "--no-plot",
                "--reproducible",
                "--out",
                out.to_str().unwrap(),
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        (
            std::fs::read(out.join("design.toml")).unwrap(),
            std::fs::read(out.join("evaluations.csv")).unwrap(),
            std::fs::read(out.join("summary.json")).unwrap(),
            std::fs::read(out.join("cut").join("design-150deg-10mm.nc")).unwrap(),
        )
    };
    let a = run("a", "7");
    let b = run("b", "7");
    assert!(
        a.0 == b.0,
        "design.toml differs between two runs with one seed"
    );
    assert!(
        a.1 == b.1,
        "evaluations.csv differs between two runs with one seed"
    );
    assert!(
        a.2 == b.2,
        "summary.json differs between two --reproducible runs"
    );
    assert!(a.3 == b.3, "the cut program differs between two runs");
    let summary: serde_json::Value = serde_json::from_slice(&a.2).unwrap();
    assert!(summary["run_time_s"].is_null() && summary["stages"].is_null());
    assert_eq!(
        summary["cut_files"]["files"][0],
        "cut/design-150deg-10mm.dxf"
    );
    let c = run("c", "8");
    assert!(a.1 != c.1, "another seed explores other candidates");
}

#[test]
fn json_summary_and_pareto_front() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("d");
    let o = sidenotch_design(
        tmp.path(),
        &[
            "--target",
            "120deg",
            "--lumen",
            "10mm",
            "--samples",
            "512",
            "--finalists",
            "2",
            "--yield-samples",
            "20",
            "--pareto",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("stdout is the summary");
    assert_eq!(s, summary(&out));
    assert_eq!(s["inputs"]["target_deg"], 120.0);
    assert!(s["design"]["notches"].as_array().unwrap().len() >= 4);
    let pareto = std::fs::read_to_string(out.join("pareto.csv")).unwrap();
    let rows: Vec<Vec<f64>> = pareto
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .skip(2)
                .take(3)
                .map(|v| v.parse().unwrap())
                .collect()
        })
        .collect();
    assert!(!rows.is_empty());
    // No row of the front dominates another.
    for a in &rows {
        for b in &rows {
            let dom = a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y);
            assert!(!dom, "{a:?} dominates {b:?}");
        }
    }
    assert!(out.join("pareto-length.svg").exists());
}

#[test]
fn sweep_of_the_depth_gradient_shows_the_tip_first_recipe() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let cfg = common::root().join("configs/sample-2.toml");
    let o = sidenotch(
        tmp.path(),
        &[
            "sweep",
            "--config",
            cfg.to_str().unwrap(),
            "--vary",
            "notch.depth_gradient=-0.2:0.2:0.1",
            "--target",
            "180deg",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut r = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |name: &str| {
        h.iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    let (g, tip, order, force) = (
        col("notch.depth_gradient"),
        col("tip_first"),
        col("closing_order"),
        col("force_to_target_N"),
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 5);
    assert_eq!(&rows[0][g], "-0.2");
    assert_eq!(&rows[4][g], "0.2");
    // A strong positive gradient (deeper at the tip) closes the notches from the tip.
    assert_eq!(&rows[4][tip], "true");
    assert_eq!(&rows[4][order], "1 2 3 4 5 6");
    assert_eq!(&rows[0][tip], "false");
    assert!(rows.iter().all(|x| x[force].parse::<f64>().unwrap() > 0.0));
    for f in ["sweep-force.svg", "sweep-closing.png", "sweep-shape.svg"] {
        assert!(out.join(f).exists(), "{f}");
    }
    // A bad parameter name lists the geometry names.
    let o = sidenotch(
        tmp.path(),
        &[
            "sweep",
            "--config",
            cfg.to_str().unwrap(),
            "--vary",
            "notch.depth=0:1:0.5",
        ],
    );
    common::assert_refused(&o, &["--vary notch.depth", "notch.depth_gradient"]);
}
