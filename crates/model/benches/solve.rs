//! Benchmarks of the forward model (issue: 6 notches, superelastic, friction, loading):
//! a 1000-force loading curve and one force from rest, on the paper's sample 1, plus the
//! same for the other samples and a load–unload cycle. `cargo bench -p sidenotch-model`
//! writes the figures to `results/bench.md` (section "model").

use std::hint::black_box;

use criterion::{BatchSize, Criterion};
use sidenotch_model::{PathSettings, Solver, samples};

const FORCES: usize = 1000;

fn forces(fmax: f64) -> Vec<f64> {
    (0..FORCES)
        .map(|k| fmax * k as f64 / (FORCES - 1) as f64)
        .collect()
}

fn benches(c: &mut Criterion) {
    let one_core = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a pool of one thread");
    for (name, _, fmax) in samples::SAMPLES {
        let model = samples::instrument(name).expect("sample").model().clone();
        let f = forces(fmax);
        let mut g = c.benchmark_group(format!("model/{name}"));
        g.sample_size(30);
        g.bench_function("loading_curve_1000", |b| {
            b.iter(|| {
                let mut s = Solver::new(&model);
                black_box(s.loading_curve(black_box(&f)).expect("solves"))
            })
        });
        // The same curve with one thread: the states are solved in blocks on every core.
        g.bench_function("loading_curve_1000_one_core", |b| {
            b.iter(|| {
                one_core.install(|| {
                    let mut s = Solver::new(&model);
                    black_box(s.loading_curve(black_box(&f)).expect("solves"))
                })
            })
        });
        g.bench_function("one_force_from_rest", |b| {
            b.iter(|| {
                let mut s = Solver::new(&model);
                black_box(s.loading(black_box(0.5 * fmax)).expect("solves"))
            })
        });
        g.bench_function("one_force_from_rest_quarter", |b| {
            b.iter(|| {
                let mut s = Solver::new(&model);
                black_box(s.loading(black_box(0.25 * fmax)).expect("solves"))
            })
        });
        // The same query with the trace always to full closure (docs/model.md §5).
        let to_closure = PathSettings {
            prove_single_queries: false,
            ..PathSettings::default()
        };
        g.bench_function("one_force_from_rest_to_closure", |b| {
            b.iter(|| {
                let mut s = Solver::with_settings(&model, to_closure).expect("settings");
                black_box(s.loading(black_box(0.5 * fmax)).expect("solves"))
            })
        });
        let cycle: Vec<f64> = f.iter().chain(f.iter().rev()).copied().collect();
        g.bench_function("load_unload_2000", |b| {
            b.iter_batched(
                || Solver::new(&model),
                |mut s| black_box(s.history(&cycle).expect("solves")),
                BatchSize::SmallInput,
            )
        });
        g.finish();
    }
}

fn report() {
    let mut body = String::new();
    body += "## Forward model\n\n";
    body += &format!("Machine: {}.\n", sidenotch_bench::machine());
    body += "Command: `cargo bench -p sidenotch-model --bench solve`. Each figure is criterion's estimate (as it prints it); ";
    body += "a solver is created inside every iteration, so each includes tracing the path from rest (on one core). ";
    body += "A curve of 512 tensions or more is then solved in blocks on every core; the one-core column runs the same curve in a pool of one thread.\n\n";
    body += "A single query ends its trace at the query where it proves the state there the only equilibrium at its tension (docs/model.md §5); the column traced to closure turns that off (`prove_single_queries = false`).\n\n";
    body += "| sample | 1000-force loading curve | per force | per force, one core | one force from rest (0.5 F_max) | the same, traced to closure | one force from rest (0.25 F_max) | load + unload, 2000 forces |\n";
    body += "|---|---|---|---|---|---|---|---|\n";
    for (name, _, fmax) in samples::SAMPLES {
        let g = format!("model/{name}");
        let curve = sidenotch_bench::estimate_ns(&g, "loading_curve_1000");
        let curve_one = sidenotch_bench::estimate_ns(&g, "loading_curve_1000_one_core");
        let one = sidenotch_bench::estimate_ns(&g, "one_force_from_rest");
        let one_closure = sidenotch_bench::estimate_ns(&g, "one_force_from_rest_to_closure");
        let quarter = sidenotch_bench::estimate_ns(&g, "one_force_from_rest_quarter");
        let cycle = sidenotch_bench::estimate_ns(&g, "load_unload_2000");
        let fmt = |v: Option<f64>, div: f64, unit: &str, scale: f64| match v {
            Some(ns) => format!("{:.1} {unit}", ns / div / scale),
            None => "n/a".into(),
        };
        body += &format!(
            "| {name} (0–{fmax} N) | {} | {} | {} | {} | {} | {} | {} |\n",
            fmt(curve, 1.0, "ms", 1e6),
            fmt(curve, FORCES as f64, "µs", 1e3),
            fmt(curve_one, FORCES as f64, "µs", 1e3),
            fmt(one, 1.0, "µs", 1e3),
            fmt(one_closure, 1.0, "µs", 1e3),
            fmt(quarter, 1.0, "µs", 1e3),
            fmt(cycle, 1.0, "ms", 1e6),
        );
    }
    body += "\nTargets: under 5 µs per force along a curve, under 100 µs for one force from rest (issue 2); 1 µs per force and 20 µs from rest (issue 15; docs/performance.md says where the time goes).\n";
    body += "For scale: the paper's MATLAB needed 1.87 s per force.\n";
    sidenotch_bench::write_section(env!("CARGO_MANIFEST_DIR"), "model", &body);
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
    report();
}
