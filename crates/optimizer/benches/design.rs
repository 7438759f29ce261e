//! Benchmarks of the design search (issue: `sidenotch-design --target 180deg --lumen 12mm`
//! under 30 s with the defaults; ≥ 20 000 full load-curve evaluations per second on
//! 2 cores). `cargo bench -p sidenotch-optimizer --bench design` writes `results/bench.md`
//! (section "design").

use std::hint::black_box;
use std::time::Instant;

use criterion::Criterion;
use rayon::prelude::*;
use sidenotch_optimizer::explore::points;
use sidenotch_optimizer::{
    BaseMaterial, DepthRange, DesignProblem, Evaluator, Layout, Silent, base_instrument, design,
};

fn problem() -> DesignProblem {
    let base = base_instrument(2.3, 2.0, &BaseMaterial::Preset("niti-annealed".into()), 0.2)
        .expect("base");
    DesignProblem::new(std::f64::consts::PI, 12.0, base)
}

/// Sample 2's notch pattern (6 notches) as a candidate of the default problem.
fn sample_candidate(p: &DesignProblem) -> (Layout, Vec<f64>) {
    let s = sidenotch_model::samples::instrument("sample-2").expect("sample");
    let layout = Layout::new(p, 6, DepthRange::of(p).expect("depths"));
    (layout, Layout::x_of(s.notches()))
}

/// The exploration's candidates of one notch count.
fn explore_set(p: &DesignProblem, n: usize, count: usize) -> (Layout, Vec<Vec<f64>>) {
    let layout = Layout::new(p, n, DepthRange::of(p).expect("depths"));
    let xs = points(&layout, n, count, 1)
        .into_iter()
        .map(|(z, _)| layout.to_x(&z))
        .collect();
    (layout, xs)
}

fn benches(c: &mut Criterion) {
    let p = problem();
    let ev = Evaluator::new(&p);
    let mut g = c.benchmark_group("design");
    let (layout, x) = sample_candidate(&p);
    g.bench_function("evaluate_sample2", |b| {
        b.iter(|| black_box(ev.evaluate(&layout, &x)))
    });
    let explore = ev.clone().for_exploration();
    g.sample_size(10);
    for n in [4, 7, 10] {
        let (layout, xs) = explore_set(&p, n, 512);
        g.bench_function(format!("explore_512_n{n}"), |b| {
            b.iter(|| {
                black_box(
                    xs.par_iter()
                        .map(|x| explore.evaluate(&layout, x).feasible())
                        .filter(|f| *f)
                        .count(),
                )
            })
        });
    }
    g.finish();
}

fn report() {
    let p = problem();
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let t = Instant::now();
    let out = design(&p, &Silent).expect("the default problem is feasible");
    let wall = t.elapsed().as_secs_f64();
    let mut body = String::from("## Design search\n\n");
    body += &format!(
        "Machine: {}. Problem: the defaults of `sidenotch-design --target 180deg --lumen 12mm` (tube 2.3 × 2.0 mm, niti-annealed, μ = 0.2, 4–10 notches, 4096 samples per count, 4 finalists, ±0.01 mm yield with 200 parts). Command: `cargo bench -p sidenotch-optimizer --bench design`, rayon on {cores} cores. An evaluation is a full load curve: the traced loading path from rest to the target (or the force ceiling), the force reaching the target, the lumen envelope, strains and closing forces.\n\n",
        sidenotch_bench::machine(),
    );
    body += "| task | time | evaluations per second |\n|---|---|---|\n";
    if let Some(ns) = sidenotch_bench::estimate_ns("design", "evaluate_sample2") {
        body += &format!(
            "| one evaluation, sample 2's pattern (6 notches), one core | {:.1} µs | {:.0} |\n",
            ns * 1e-3,
            1e9 / ns
        );
    }
    for n in [4, 7, 10] {
        if let Some(ns) = sidenotch_bench::estimate_ns("design", &format!("explore_512_n{n}")) {
            body += &format!(
                "| 512 exploration candidates, {n} notches, {cores} cores | {:.1} ms | {:.0} |\n",
                ns * 1e-6,
                512.0 / (ns * 1e-9)
            );
        }
    }
    for st in &out.stages {
        body += &format!(
            "| default run, stage `{}` ({} evaluations) | {:.2} s | {:.0} |\n",
            st.stage,
            st.evaluations,
            st.seconds,
            st.evaluations as f64 / st.seconds.max(1e-9)
        );
    }
    body += &format!(
        "| default run, whole search ({} evaluations) | {:.2} s | {:.0} |\n",
        out.evaluations,
        wall,
        out.evaluations as f64 / wall
    );
    body += "\nTargets: the default run under 30 s; ≥ 20 000 full load-curve evaluations per second on 2 cores (issue 4); ≥ 50 000 (issue 15, not met: docs/performance.md counts the evaluations of a candidate part by part).\n";
    sidenotch_bench::write_section(env!("CARGO_MANIFEST_DIR"), "design", &body);
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
    report();
}
