//! Print the traced loading path of a sample: `cargo run --example trace -- sample-1`.
use sidenotch_model::{Solver, samples};

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "sample-1".into());
    let inst = samples::instrument(&name).expect("sample name");
    let model = inst.model().expect("valid");
    let mut solver = Solver::new(&model);
    match solver.loading_path() {
        Ok(p) => {
            for k in 0..p.len() {
                let th: Vec<String> = p
                    .theta(k)
                    .iter()
                    .map(|t| format!("{:7.3}", t.to_degrees()))
                    .collect();
                println!(
                    "{k:4} F_t={:9.5} F1={:9.5} {:?} [{}]",
                    p.tension(k),
                    p.f_app1(k),
                    p.kind(k),
                    th.join(" ")
                );
            }
            println!("steps {} complete {}", p.steps(), p.is_complete());
        }
        Err(e) => println!("error: {e}"),
    }
}
