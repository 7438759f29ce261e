//! The fiber law against the paper's law (docs/model.md §10 B1): cost per force along a 1000-force
//! loading curve (with the path traced from rest, and the queries alone on a traced
//! path), and the cost of building the model (the fiber law tabulates M(κ) per distinct
//! notch depth). `cargo bench -p sidenotch-model --bench fiber` writes the figures to
//! `results/bench.md` (section "fiber").

use std::hint::black_box;

use criterion::Criterion;
use sidenotch_model::{Instrument, Model, Solver, samples};

const FORCES: usize = 1000;

fn forces(fmax: f64) -> Vec<f64> {
    (0..FORCES)
        .map(|k| fmax * k as f64 / (FORCES - 1) as f64)
        .collect()
}

/// The sample's config under the fiber law with r_c = 1.4.
fn fiber(text: &str) -> String {
    text.replace(
        "preset = \"niti-annealed\"",
        "preset = \"niti-annealed\"\ncompression_ratio = 1.4\n\n[model]\nsection_law = \"fiber\"",
    )
}

fn instrument(text: &str, name: &str) -> Instrument {
    Instrument::from_toml_str(text, name, std::path::Path::new("."), name).expect("valid")
}

const LAWS: [&str; 2] = ["paper", "fiber"];

fn benches(c: &mut Criterion) {
    for (name, text, fmax) in samples::SAMPLES {
        let f = forces(fmax);
        for law in LAWS {
            let text = if law == "paper" {
                text.to_string()
            } else {
                fiber(text)
            };
            let inst = instrument(&text, name);
            let model: Model = inst.model().clone();
            let mut g = c.benchmark_group(format!("fiber/{name}/{law}"));
            g.sample_size(30);
            g.bench_function("curve_from_rest", |b| {
                b.iter(|| {
                    let mut s = Solver::new(&model);
                    black_box(s.loading_curve(black_box(&f)).expect("solves"))
                })
            });
            let mut traced = Solver::new(&model);
            traced.loading_path().expect("traces");
            g.bench_function("curve_queries", |b| {
                b.iter(|| black_box(traced.loading_curve(black_box(&f)).expect("solves")))
            });
            // Building the model from its spec (sections, laws, the fiber tables); a clone
            // of a built model would share its tables and measure nothing of this.
            let spec = inst.model().spec.clone();
            g.bench_function("build_model", |b| {
                b.iter(|| black_box(Model::new(black_box(spec.clone())).expect("builds")))
            });
            g.finish();
        }
    }
}

fn report() {
    let mut body = String::new();
    body += "## Fiber law against the paper's law\n\n";
    body += &format!(
        "Machine: {} (one core). Command: `cargo bench -p sidenotch-model --bench fiber`. The fiber law with r_c = 1.4 on the paper's samples; per force along a 1000-force loading curve, with the path traced from rest inside each iteration, and the queries alone on a path traced once; and the cost of building the model (the fiber law tabulates M(κ) per distinct notch depth; unloading tables are built per unloading curve).\n\n",
        sidenotch_bench::machine()
    );
    body += "| sample | per force from rest, paper / fiber | ratio | per force on a traced path, paper / fiber | ratio | build the model, paper / fiber |\n";
    body += "|---|---|---|---|---|---|\n";
    for (name, _, _) in samples::SAMPLES {
        let est =
            |law: &str, id: &str| sidenotch_bench::estimate_ns(&format!("fiber/{name}/{law}"), id);
        let cell = |id: &str, div: f64| match (est("paper", id), est("fiber", id)) {
            (Some(p), Some(f)) => (
                format!("{:.2} / {:.2} µs", p / div / 1e3, f / div / 1e3),
                format!("{:.2}×", f / p),
            ),
            _ => ("n/a".into(), "n/a".into()),
        };
        let (a, ra) = cell("curve_from_rest", FORCES as f64);
        let (b, rb) = cell("curve_queries", FORCES as f64);
        let (m, _) = cell("build_model", 1.0);
        body += &format!("| {name} | {a} | {ra} | {b} | {rb} | {m} |\n");
    }
    body += "\nTarget (issue 10): the fiber law within 2× the paper law's cost per force along a curve.\n";
    sidenotch_bench::write_section(env!("CARGO_MANIFEST_DIR"), "fiber", &body);
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
    report();
}
