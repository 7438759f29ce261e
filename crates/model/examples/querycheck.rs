//! How far the states of a curve move when its queries guess from the queries before them
//! (`PathSettings::guess_from_recent_queries`, the default) against every query from its
//! own Hermite guess: `querycheck [TENSIONS]` (default 10 001, from 0 to each sample's
//! F_max, as one loading curve and as a load–unload history).
use std::process::ExitCode;

use sidenotch_model::{PathSettings, Solver, State, samples};

/// Largest differences of θ_j \[rad\] and of the tooth corners O3 \[mm\] between two
/// runs of the same tensions, and the largest moment residual of each \[N·mm\].
fn compare<'a>(
    a: impl Iterator<Item = &'a State>,
    b: impl Iterator<Item = &'a State>,
) -> (f64, f64, f64, f64) {
    let (mut dth, mut dpos, mut ra, mut rb) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (x, y) in a.zip(b) {
        ra = ra.max(x.residuals.moment_nmm);
        rb = rb.max(y.residuals.moment_nmm);
        for (p, q) in x.notches.iter().zip(&y.notches) {
            dth = dth.max((p.theta_rad - q.theta_rad).abs());
            dpos = dpos.max((p.o3[0] - q.o3[0]).abs().max((p.o3[1] - q.o3[1]).abs()));
        }
    }
    (dth, dpos, ra, rb)
}

fn main() -> ExitCode {
    let n: usize = match std::env::args().nth(1).map(|s| s.parse()) {
        None => 10_001,
        Some(Ok(q)) if (2..=1_000_000).contains(&q) => q,
        Some(_) => {
            eprintln!("querycheck: TENSIONS must be a count from 2 to 1 000 000");
            return ExitCode::from(2);
        }
    };
    let own = PathSettings {
        guess_from_recent_queries: false,
        ..PathSettings::default()
    };
    println!(
        "| sample | run | largest Δθ_j [rad] | largest ΔO3 [mm] | largest moment residual, guessed / own [N·mm] |"
    );
    println!("|---|---|---|---|---|");
    for (name, _, f_max) in samples::SAMPLES {
        let Some(inst) = samples::instrument(name) else {
            continue;
        };
        let model = inst.model();
        let up: Vec<f64> = (0..n).map(|i| f_max * i as f64 / (n - 1) as f64).collect();
        let cycle: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
        let solved = (|| {
            let mut own_solver = Solver::with_settings(model, own)?;
            let curve = (
                Solver::new(model).loading_curve(&up)?,
                own_solver.loading_curve(&up)?,
            );
            let history = (
                Solver::new(model).history(&cycle)?,
                Solver::with_settings(model, own)?.history(&cycle)?,
            );
            Ok::<_, sidenotch_model::ModelError>((curve, history))
        })();
        let ((ca, cb), (ha, hb)) = match solved {
            Ok(v) => v,
            Err(e) => {
                eprintln!("querycheck: {name}: {e}");
                return ExitCode::from(1);
            }
        };
        let rows = [
            ("loading curve", compare(ca.iter(), cb.iter())),
            (
                "history, unloading",
                compare(
                    ha[n..].iter().filter_map(|p| p.state.as_ref()),
                    hb[n..].iter().filter_map(|p| p.state.as_ref()),
                ),
            ),
        ];
        for (run, (dth, dpos, ra, rb)) in rows {
            println!("| {name} | {run} | {dth:.1e} | {dpos:.1e} | {ra:.1e} / {rb:.1e} |");
        }
    }
    ExitCode::SUCCESS
}
