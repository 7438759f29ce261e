//! Benchmarks of the forward model (issue: 6 notches, superelastic, friction, loading):
//! a 1000-force loading curve and one force from rest, on the paper's sample 1, plus the
//! same for the other samples and a load–unload cycle. `cargo bench -p sidenotch-model`
//! writes the figures to `results/bench.md` (section "model").

use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{BatchSize, Criterion};
use sidenotch_model::{Solver, samples};

const FORCES: usize = 1000;

fn forces(fmax: f64) -> Vec<f64> {
    (0..FORCES)
        .map(|k| fmax * k as f64 / (FORCES - 1) as f64)
        .collect()
}

fn benches(c: &mut Criterion) {
    for (name, _, fmax) in samples::SAMPLES {
        let model = samples::instrument(name)
            .expect("sample")
            .model()
            .expect("valid");
        let f = forces(fmax);
        let mut g = c.benchmark_group(format!("model/{name}"));
        g.sample_size(30);
        g.bench_function("loading_curve_1000", |b| {
            b.iter(|| {
                let mut s = Solver::new(&model);
                black_box(s.loading_curve(black_box(&f)).expect("solves"))
            })
        });
        g.bench_function("one_force_from_rest", |b| {
            b.iter(|| {
                let mut s = Solver::new(&model);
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

/// Mean time \[ns\] of a benchmark from criterion's `estimates.json`.
fn mean_ns(criterion_dir: &Path, group: &str, id: &str) -> Option<f64> {
    let p = criterion_dir
        .join(group.replace('/', "_"))
        .join(id)
        .join("new")
        .join("estimates.json");
    let text = std::fs::read_to_string(p).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    // The figure criterion prints: the slope of linear sampling when there is one.
    v["slope"]["point_estimate"]
        .as_f64()
        .or_else(|| v["mean"]["point_estimate"].as_f64())
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let rustc = std::process::Command::new("rustc")
        .arg("--version")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    format!("{cpu}, {cores} cores (benchmarks run on one), {rustc}")
}

/// Replace the section `name` of results/bench.md (between its markers), keeping the rest.
pub fn write_section(root: &Path, name: &str, body: &str) {
    let path = root.join("results").join("bench.md");
    let old = std::fs::read_to_string(&path).unwrap_or_else(|_| {
        "# Benchmarks\n\nFigures measured by the commands named in each section; each section is rewritten by its own benchmark.\n".into()
    });
    let (begin, end) = (
        format!("<!-- {name}:begin -->"),
        format!("<!-- {name}:end -->"),
    );
    let section = format!("{begin}\n{body}{end}");
    let new = match (old.find(&begin), old.find(&end)) {
        (Some(a), Some(b)) if b > a => format!("{}{}{}", &old[..a], section, &old[b + end.len()..]),
        _ => format!("{}\n{}\n", old.trim_end(), section),
    };
    if let Some(dir) = path.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    if let Err(e) = std::fs::write(&path, new) {
        eprintln!("cannot write {}: {e}", path.display());
    }
}

fn report() {
    let exe = std::env::current_exe().unwrap_or_default();
    // target/<profile>/deps/solve-… → target/criterion
    let criterion_dir: PathBuf = exe
        .ancestors()
        .nth(3)
        .map(|t| t.join("criterion"))
        .unwrap_or_else(|| PathBuf::from("target/criterion"));
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut body = String::new();
    body += "## Forward model\n\n";
    body += &format!("Machine: {}.\n", machine());
    body += "Command: `cargo bench -p sidenotch-model --bench solve`. Each figure is criterion's estimate (as it prints it); ";
    body += "a solver is created inside every iteration, so each includes tracing the path from rest.\n\n";
    body += "| sample | 1000-force loading curve | per force | one force from rest (0.5 F_max) | load + unload, 2000 forces |\n";
    body += "|---|---|---|---|---|\n";
    for (name, _, fmax) in samples::SAMPLES {
        let g = format!("model/{name}");
        let curve = mean_ns(&criterion_dir, &g, "loading_curve_1000");
        let one = mean_ns(&criterion_dir, &g, "one_force_from_rest");
        let cycle = mean_ns(&criterion_dir, &g, "load_unload_2000");
        let fmt = |v: Option<f64>, div: f64, unit: &str, scale: f64| match v {
            Some(ns) => format!("{:.1} {unit}", ns / div / scale),
            None => "n/a".into(),
        };
        body += &format!(
            "| {name} (0–{fmax} N) | {} | {} | {} | {} |\n",
            fmt(curve, 1.0, "ms", 1e6),
            fmt(curve, FORCES as f64, "µs", 1e3),
            fmt(one, 1.0, "µs", 1e3),
            fmt(cycle, 1.0, "ms", 1e6),
        );
    }
    body += "\nTargets (issue 2): under 5 µs per force along a curve, under 100 µs for one force from rest.\n";
    body += "For scale: the paper's MATLAB needed 1.87 s per force.\n";
    write_section(&root, "model", &body);
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    benches(&mut c);
    c.final_summary();
    report();
}
