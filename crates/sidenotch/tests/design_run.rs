//! The design workflow end to end, in memory: the design read back is the design found,
//! it passes its verification, its cut files and records are laid out as the files of a
//! design folder.

use std::path::Path;

use sidenotch::design::{
    DESIGN_CONFIG, SummaryOptions, default_name, design_and_verify, evaluations_csv, summary_json,
};
use sidenotch::optimizer::{BaseMaterial, DesignProblem, Silent, base_instrument};

fn small_problem() -> DesignProblem {
    let base = base_instrument(2.3, 2.0, &BaseMaterial::Preset("niti-annealed".into()), 0.2)
        .expect("base instrument");
    let mut p = DesignProblem::new(std::f64::consts::PI, 12.0, base);
    // A short search: two notch counts, few samples, no Monte Carlo.
    p.notch_count = (5, 6);
    p.search.samples_per_count = 48;
    p.search.finalists = 2;
    p.search.sqp_iterations = 8;
    p.robustness.tolerance_mm = 0.0;
    p
}

#[test]
fn a_design_run_is_read_back_verified_cut_and_recorded() {
    let problem = small_problem();
    let name = default_name(180.0, 12.0);
    assert_eq!(name, "design-180deg-12mm");
    let run = design_and_verify(
        problem.checked().expect("a valid problem"),
        &Silent,
        &name,
        &Path::new("out").join(DESIGN_CONFIG),
    )
    .expect("the design search finds a design");
    // The design read back from its config text is the design the search chose.
    let chosen = run.outcome.design();
    let layout = &run.outcome.layouts[chosen.layout];
    let found = layout.notches(&chosen.evaluation.x);
    assert_eq!(run.instrument.notches().len(), found.len());
    for (a, b) in run.instrument.notches().iter().zip(&found) {
        assert!((a.depth_mm - b.depth_mm).abs() < 1e-9);
        assert!((a.beam_length_mm - b.beam_length_mm).abs() < 1e-9);
        assert!((a.tooth_height_mm - b.tooth_height_mm).abs() < 1e-9);
    }
    assert_eq!(run.instrument.name(), name);
    assert!(run.verification.ok, "{:?}", run.verification.constraints);
    // Its cut files: one set, named after the design.
    let cut = run.cut.as_ref().expect("the design can be cut");
    assert!(cut.files.iter().all(|f| f.name.starts_with(&name)));
    assert_eq!(cut.summary.notches, found.len());
    // The records: summary.json parses and names the design; one CSV row per evaluation.
    let json = summary_json(
        &run,
        &problem,
        &SummaryOptions {
            base_config: None,
            reproducible: true,
        },
        &serde_json::json!({}),
    );
    let v: serde_json::Value = serde_json::from_str(&json).expect("summary.json is JSON");
    assert_eq!(v["design"]["name"], name);
    assert_eq!(v["design"]["file"], DESIGN_CONFIG);
    assert_eq!(v["design"]["n"], found.len());
    assert!(v["run_time_s"].is_null(), "reproducible: no run time");
    let csv = evaluations_csv(&problem, &run.outcome).expect("the table lays out");
    let rows = String::from_utf8(csv).expect("UTF-8").lines().count();
    assert_eq!(rows, 1 + run.outcome.records.len());
}

#[test]
fn an_invalid_problem_is_refused_before_any_work() {
    let mut p = small_problem();
    p.max_force_n = -1.0;
    let e = p.checked().expect_err("a negative force bound is refused");
    assert!(e.is_input_error(), "{e}");
}
