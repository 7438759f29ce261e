//! Run the default design problem (180° in a 12 mm lumen) and print what it found:
//! `cargo run --release -p sidenotch-optimizer --example design [TARGET_DEG LUMEN_MM]`.

use sidenotch_optimizer::{BaseMaterial, DesignProblem, Silent, base_instrument, design, verify};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let target = args.first().copied().unwrap_or(180.0);
    let lumen = args.get(1).copied().unwrap_or(12.0);
    let base =
        base_instrument(2.3, 2.0, &BaseMaterial::Preset("niti-annealed".into()), 0.2).unwrap();
    let problem = DesignProblem::new(target.to_radians(), lumen, base);
    match design(&problem, &Silent) {
        Ok(out) => {
            println!(
                "{} evaluations in {:.2} s ({:.0}/s, {} threads); {}",
                out.evaluations,
                out.seconds,
                out.evaluations as f64 / out.seconds,
                out.threads,
                out.choice
            );
            for (i, f) in out.finalists.iter().enumerate() {
                let r = f.evaluation.responses.as_ref();
                println!(
                    "{} n={} feasible={} F={:?} env={:?} len={:?} status={:?} iters={} yield={:?} backoff={}",
                    if i == out.chosen { "*" } else { " " },
                    f.n,
                    f.evaluation.feasible(),
                    r.map(|r| r.force_merit_n),
                    r.map(|r| r.envelope.extent_mm),
                    r.map(|r| r.length_mm),
                    f.status,
                    f.history.len(),
                    f.yield_estimate.as_ref().map(|y| y.yield_fraction),
                    f.backoff
                );
            }
            let f = out.design();
            let layout = &out.layouts[f.layout];
            let inst = problem
                .base
                .to_builder()
                .notches(layout.notches(&f.evaluation.x))
                .build()
                .unwrap();
            for t in inst.notches() {
                println!(
                    "  g {:.4} L {:.4} h {:.4}",
                    t.depth_mm, t.beam_length_mm, t.tooth_height_mm
                );
            }
            let v = verify(&problem, &inst, 400).unwrap();
            for c in &v.constraints {
                println!(
                    "  {:<18} {:>10.4} {} limit {:>8.4} margin {:>9.4} {}",
                    c.name,
                    c.value,
                    c.unit,
                    c.limit,
                    c.margin,
                    if c.ok { "ok" } else { "VIOLATED" }
                );
            }
            println!("  closing order {:?}", v.closing_order);
        }
        Err(e) => println!("error: {e}"),
    }
}
