//! Benchmarks of the measurements workflow (issue: fitting and diagnosis of one data set
//! with 6 candidates under 10 s): sample 2 without friction against data synthesized with
//! friction μ = 0.3 (21 tensions, loading and unloading, 5 trials, 0.06 mm / 1.5° noise).
//! `cargo bench -p sidenotch-measure --bench diagnose` writes `results/bench.md` (section
//! "measure").

use std::hint::black_box;
use std::path::Path;

use criterion::Criterion;
use sidenotch_measure::noise::estimate;
use sidenotch_measure::{
    DiagnoseSettings, FitSettings, Measurements, ParamRef, SynthSettings, diagnose, fit, greedy,
    synth,
};
use sidenotch_model::{Instrument, samples};

/// The data set: sample 2 with μ = 0.3 synthesized over 0–1.2 N and back.
fn dataset(truth: &Instrument) -> Measurements {
    let forces: Vec<f64> = (0..=20).map(|k| 1.2 * k as f64 / 20.0).collect();
    synth(
        truth,
        &SynthSettings {
            forces,
            unload: true,
            trials: 5,
            noise_mm: 0.06,
            noise_deg: 1.5,
            seed: 1,
            per_notch: false,
            ..Default::default()
        },
    )
    .expect("synth")
}

fn setup() -> (Instrument, Instrument) {
    let truth = samples::instrument("sample-2").expect("sample").clone();
    let truth_cfg = ParamRef::parse(&truth, "friction.mu")
        .expect("param")
        .with(&truth, 0.3)
        .expect("valid");
    let text = samples::SAMPLE_2.replace("friction = { mu = 0.42 }\n", "");
    let base =
        Instrument::from_toml_str(&text, "base.toml", Path::new("."), "base").expect("valid");
    (truth_cfg, base)
}

fn benches(c: &mut Criterion) {
    let (truth, base) = setup();
    let data = dataset(&truth);
    let noise = estimate(&data);
    let mut g = c.benchmark_group("measure");
    g.sample_size(10);
    let mu = [ParamRef::parse(&base, "friction.mu").expect("param")];
    g.bench_function("fit_friction", |b| {
        b.iter(|| black_box(fit(&base, &data, &noise, &mu, FitSettings::default()).expect("fit")))
    });
    let two = [
        ParamRef::parse(&base, "friction.mu").expect("param"),
        ParamRef::parse(&base, "material.plateau_scale").expect("param"),
    ];
    g.bench_function("fit_two_params", |b| {
        b.iter(|| black_box(fit(&base, &data, &noise, &two, FitSettings::default()).expect("fit")))
    });
    g.bench_function("diagnose_6_candidates", |b| {
        b.iter(|| {
            black_box(diagnose(&base, &data, &DiagnoseSettings::default()).expect("diagnose"))
        })
    });
    g.bench_function("diagnose_greedy", |b| {
        b.iter(|| black_box(greedy(&base, &data, &DiagnoseSettings::default()).expect("greedy")))
    });
    g.finish();
}

fn report() {
    let (truth, base) = setup();
    let data = dataset(&truth);
    let d = diagnose(&base, &data, &DiagnoseSettings::default()).expect("diagnose");
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mut body = String::from("## Measurements: fit and diagnose\n\n");
    body += &format!(
        "Machine: {}. Data: sample 2 without friction against {} tensions synthesized with μ = 0.3 (loading and unloading, 5 trials, 0.06 mm / 1.5° noise, {} weighted residuals). Candidates: {} ({}). Command: `cargo bench -p sidenotch-measure --bench diagnose`, rayon on {cores} cores.\n\n",
        sidenotch_bench::machine(),
        data.groups.len(),
        data.groups.iter().map(|g| g.values.len()).sum::<usize>(),
        d.candidates.len(),
        d.candidates
            .iter()
            .map(|c| c.effect.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    body += "| task | time | model evaluations |\n|---|---|---|\n";
    let evals_fit = {
        let noise = estimate(&data);
        let mu = [ParamRef::parse(&base, "friction.mu").expect("param")];
        fit(&base, &data, &noise, &mu, FitSettings::default())
            .map(|r| r.evaluations)
            .unwrap_or(0)
    };
    for (id, what, evals) in [
        ("fit_friction", "fit friction.mu", Some(evals_fit)),
        (
            "fit_two_params",
            "fit friction.mu + material.plateau_scale",
            None,
        ),
        (
            "diagnose_6_candidates",
            "diagnose (6 candidates, each fitted)",
            Some(d.evaluations),
        ),
        ("diagnose_greedy", "diagnose --greedy", None),
    ] {
        let t = sidenotch_bench::estimate_ns("measure", id)
            .map(|ns| format!("{:.3} s", ns * 1e-9))
            .unwrap_or_else(|| "n/a".into());
        body += &format!(
            "| {what} | {t} | {} |\n",
            evals.map(|e| e.to_string()).unwrap_or_default()
        );
    }
    body +=
        "\nTarget (issue 3): fitting and diagnosis of one data set with 6 candidates under 10 s.\n";
    sidenotch_bench::write_section(env!("CARGO_MANIFEST_DIR"), "measure", &body);
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
    report();
}
