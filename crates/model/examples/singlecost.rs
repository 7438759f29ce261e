//! What one force query from rest costs on a new solver, to count with
//! `valgrind --tool=cachegrind --cache-sim=no`:
//! `singlecost on|off|order|count FRACTION [QUERIES] [SAMPLE]`. `on` and `off` ask
//! QUERIES (default 20) single loading queries at FRACTION × F_max of each sample (or of
//! SAMPLE alone), each on a new solver, with `PathSettings::prove_single_queries` on or
//! off (docs/model.md §5); `order` runs each model's order check QUERIES times instead
//! (the check a model does once, on its first proven query). Subtract a run of 0 queries
//! for the start-up. `count` prints the chain evaluations of the trace up to the first
//! point at or above FRACTION × F_max (where a proven query ends it) and to full closure.
use std::process::ExitCode;

use sidenotch_model::internals::{Chain, monotone_laws};
use sidenotch_model::{Continuation, PathSettings, Phase, Solver, samples};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = || {
        eprintln!("usage: singlecost on|off|order|count FRACTION [QUERIES] [SAMPLE]");
        ExitCode::from(2)
    };
    let (Some(mode), Some(frac)) = (
        args.first(),
        args.get(1).and_then(|s| s.parse::<f64>().ok()),
    ) else {
        return usage();
    };
    if !["on", "off", "order", "count"].contains(&mode.as_str()) || !(0.0..=1.0).contains(&frac) {
        return usage();
    }
    let queries = match args.get(2).map(|s| s.parse::<usize>()) {
        None => 20,
        Some(Ok(q)) if q <= 100_000 => q,
        Some(_) => return usage(),
    };
    let settings = PathSettings {
        prove_single_queries: mode == "on",
        ..PathSettings::default()
    };
    for (name, _, f_max) in samples::SAMPLES {
        if args.get(3).is_some_and(|s| s != name) {
            continue;
        }
        let Some(inst) = samples::instrument(name) else {
            continue;
        };
        let model = inst.model();
        if mode == "count" {
            let chain = Chain::loading(model, Phase::Load);
            let upto = PathSettings {
                force_ceiling_n: frac * f_max,
                ..PathSettings::default()
            };
            let traced = Continuation::new(&chain, upto).trace().and_then(|a| {
                Ok((
                    a,
                    Continuation::new(&chain, PathSettings::default()).trace()?,
                ))
            });
            match traced {
                Ok((a, b)) => println!(
                    "{name}: {} chain evaluations to {frac} F_max, {} to full closure",
                    a.evaluations(),
                    b.evaluations()
                ),
                Err(e) => {
                    eprintln!("singlecost: {name}: {e}");
                    return ExitCode::from(1);
                }
            }
            continue;
        }
        for _ in 0..queries {
            if mode == "order" {
                std::hint::black_box(monotone_laws(model));
                continue;
            }
            let solved =
                Solver::with_settings(model, settings).and_then(|mut s| s.loading(frac * f_max));
            if let Err(e) = solved {
                eprintln!("singlecost: {name}: {e}");
                return ExitCode::from(1);
            }
        }
    }
    ExitCode::SUCCESS
}
