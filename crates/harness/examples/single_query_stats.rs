//! The early end of single force queries (docs/model.md §5, "One force from rest") on the
//! solver harness's pseudo-random instruments: `cargo run --release -p sidenotch-harness
//! --example single_query_stats -- 2000`. At 8 tensions of each, a query on a new solver
//! with and without the early end must give the same state to the last bit (or the same
//! refusal), and no state proven the only equilibrium at its tension may be crossed again
//! by the whole path (`sidenotch_harness::check_single_queries`; a violation panics with
//! the config). Prints how many queries were proven.
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let mut total = sidenotch_harness::SingleQueries::default();
    for data in sidenotch_harness::pseudo_random_inputs(0x2545f4914f6cdd1d, n) {
        let seen = sidenotch_harness::check_single_queries(&sidenotch_harness::solver_case(&data));
        total.queries += seen.queries;
        total.proven += seen.proven;
        total.refused += seen.refused;
    }
    println!(
        "{} queries on {n} instruments: {} proven unique, {} refused alike, every state the same to the last bit",
        total.queries, total.proven, total.refused
    );
}
