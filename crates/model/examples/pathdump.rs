//! Print the stored points of a config's loading path: `pathdump CONFIG [FROM]`.
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let a: Vec<String> = std::env::args().collect();
    let Some(config) = a.get(1) else {
        eprintln!("usage: pathdump CONFIG [FROM]");
        return ExitCode::from(2);
    };
    let inst = match sidenotch_model::Instrument::load(std::path::Path::new(config)) {
        Ok(inst) => inst,
        Err(e) => {
            eprintln!("pathdump: {e}");
            return ExitCode::from(2);
        }
    };
    let from: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut s = sidenotch_model::Solver::new(inst.model());
    let p = match s.loading_path() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("pathdump: {e}");
            return ExitCode::from(1);
        }
    };
    // A closed pipe (`pathdump … | head`) ends the listing quietly.
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "complete {} points {} evaluations {} traced twice {}",
        p.is_complete(),
        p.len(),
        p.evaluations(),
        p.counts().traced_twice
    );
    for k in from..p.len() {
        let theta: Vec<f64> = p
            .theta(k)
            .iter()
            .map(|t| (t.to_degrees() * 100.0).round() / 100.0)
            .collect();
        let line = writeln!(
            out,
            "{k:3} F {:.6} Fapp {:.6} Θ {:8.3} {:?} closed {:b} θ {:?}",
            p.tension(k),
            p.f_app1(k),
            p.total_angle(k).to_degrees(),
            p.kind(k),
            p.closed_after(k),
            theta
        );
        if line.is_err() {
            break;
        }
    }
    ExitCode::SUCCESS
}
