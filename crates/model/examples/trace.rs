//! Print the traced loading path of a sample or a config:
//! `cargo run --release -p sidenotch-model --example trace -- sample-1` (or a .toml path).
use sidenotch_model::Continuation;
use sidenotch_model::internals::{Chain, Law};
use sidenotch_model::{Instrument, PathSettings, Phase, Solver, samples};

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "sample-1".into());
    let inst = match samples::instrument(&name) {
        Some(i) => i,
        None => {
            Instrument::load(std::path::Path::new(&name)).expect("a sample name or a config file")
        }
    };
    let model = inst.model();
    let mut solver = Solver::new(model);
    // `-- CONFIG unload:PEAK` prints the unloading path after a peak instead.
    let unload_peak: Option<f64> = std::env::args()
        .nth(2)
        .and_then(|a| a.strip_prefix("unload:").and_then(|p| p.parse().ok()));
    let unload_path;
    let traced = match unload_peak {
        Some(peak) => {
            let eps = solver
                .strains_before_unloading(peak)
                .expect("loading solves");
            let law = if model.spec.hysteresis {
                Law::Unloading(eps)
            } else {
                Law::Loading
            };
            let chain = Chain::new(model, Phase::Unload, law).expect("the unloading law tabulates");
            unload_path = Continuation::new(&chain, PathSettings::default()).trace();
            unload_path.as_ref().map_err(|e| e.to_string())
        }
        None => solver.loading_path().map_err(|e| e.to_string()),
    };
    match traced {
        Ok(p) => {
            for k in 0..p.len() {
                let th: Vec<String> = p
                    .theta(k)
                    .iter()
                    .map(|t| format!("{:7.3}", t.to_degrees()))
                    .collect();
                println!(
                    "{k:4} F_t={:9.5} F1={:9.5} {:?} closed={:b} [{}]",
                    p.tension(k),
                    p.f_app1(k),
                    p.kind(k),
                    p.closed_after(k),
                    th.join(" ")
                );
            }
            println!(
                "steps {} evaluations {} complete {}",
                p.steps(),
                p.evaluations(),
                p.is_complete()
            );
        }
        Err(e) => println!("error: {e}"),
    }
}
