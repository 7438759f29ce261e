//! How often a single loading query can end its trace at the query
//! (`PathSettings::prove_single_queries`, docs/model.md §5): over `uniquecheck [TENSIONS]`
//! tensions of each sample (default 400, from F_max/TENSIONS to F_max), the share whose
//! state is proven the only equilibrium at its tension, whether the full path ever
//! flags one of them (it must not), and what the proofs cost in section evaluations.
//! `uniquecheck TENSIONS map` prints instead one line per sample, a character per
//! tension from low to high: `u` proven unique, `m` flagged by the full path, `.` neither.
use std::process::ExitCode;

use sidenotch_model::internals::{Chain, prove_unique_state, uniqueness_applies};
use sidenotch_model::{Phase, Solver, samples};

fn main() -> ExitCode {
    let n: usize = match std::env::args().nth(1).map(|s| s.parse()) {
        None => 400,
        Some(Ok(q)) if (1..=100_000).contains(&q) => q,
        Some(_) => {
            eprintln!("uniquecheck: TENSIONS must be a count from 1 to 100 000");
            return ExitCode::from(2);
        }
    };
    let map = std::env::args().nth(2).is_some_and(|a| a == "map");
    if !map {
        println!(
            "| sample | proven unique | flagged by the full path (proven / all) | evaluations per proof, proven: mean / max | not proven: mean / max |"
        );
        println!("|---|---|---|---|---|");
    }
    for (name, _, f_max) in samples::SAMPLES {
        let Some(inst) = samples::instrument(name) else {
            continue;
        };
        let model = inst.model();
        let chain = Chain::loading(model, Phase::Load);
        if !uniqueness_applies(&chain) {
            println!("| {name} | the proof does not apply | | | |");
            continue;
        }
        let forces: Vec<f64> = (1..=n).map(|i| f_max * i as f64 / n as f64).collect();
        let states = match Solver::new(model).loading_curve(&forces) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("uniquecheck: {name}: {e}");
                return ExitCode::from(1);
            }
        };
        let (mut proven, mut flagged_proven, mut flagged) = (0usize, 0usize, 0usize);
        let mut line = String::new();
        let (mut ev_ok, mut max_ok, mut ev_no, mut max_no) = (0usize, 0usize, 0usize, 0usize);
        for s in &states {
            let p = prove_unique_state(&chain, s);
            flagged += usize::from(s.multiple_equilibria);
            line.push(match (p.unique, s.multiple_equilibria) {
                (true, _) => 'u',
                (false, true) => 'm',
                (false, false) => '.',
            });
            if p.unique {
                proven += 1;
                flagged_proven += usize::from(s.multiple_equilibria);
                ev_ok += p.evaluations;
                max_ok = max_ok.max(p.evaluations);
            } else {
                ev_no += p.evaluations;
                max_no = max_no.max(p.evaluations);
            }
        }
        if flagged_proven > 0 {
            eprintln!("uniquecheck: {name}: a state proven unique is flagged by the full path");
            return ExitCode::from(1);
        }
        if map {
            println!("{name} (to {f_max} N): {line}");
            continue;
        }
        let mean = |t: usize, k: usize| if k == 0 { 0.0 } else { t as f64 / k as f64 };
        println!(
            "| {name} | {proven} of {n} | {flagged_proven} / {flagged} | {:.0} / {max_ok} | {:.0} / {max_no} |",
            mean(ev_ok, proven),
            mean(ev_no, n - proven)
        );
    }
    ExitCode::SUCCESS
}
