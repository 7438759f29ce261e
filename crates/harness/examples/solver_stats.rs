//! How the solver harness fares on pseudo-random inputs: `cargo run --release -p sidenotch-harness --example solver_stats -- 2000`.
use sidenotch_model::Solver;
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let (mut ok, mut err, mut worst) = (0, 0, 0.0f64);
    let mut errors = std::collections::BTreeMap::new();
    for data in sidenotch_harness::pseudo_random_inputs(0x9e3779b97f4a7c15, n) {
        let t = std::time::Instant::now();
        let case = sidenotch_harness::solver_case(&data);
        match Solver::new(&case.model).history_phased(&case.series) {
            Ok(points) => {
                ok += 1;
                sidenotch_harness::check_history(&case, &points);
            }
            Err(e) => {
                err += 1;
                let s = e.to_string();
                let key: String = s.chars().take(60).collect();
                *errors.entry(key).or_insert(0) += 1;
                if err <= 3 && std::env::var_os("SHOW").is_some() {
                    println!("---- {s}\n{}", case.toml);
                }
            }
        }
        worst = worst.max(t.elapsed().as_secs_f64());
    }
    println!("ok {ok}, err {err}, slowest {worst:.3} s");
    for (k, v) in errors {
        println!("{v:5}  {k}");
    }
}
