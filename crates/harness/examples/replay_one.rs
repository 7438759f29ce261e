//! Run one harness on one file: `cargo run -p sidenotch-harness --example replay_one -- TARGET FILE`.
fn main() {
    let mut a = std::env::args().skip(1);
    let (t, f) = (a.next().unwrap_or_default(), a.next().unwrap_or_default());
    let data = std::fs::read(&f).unwrap_or_default();
    if !sidenotch_harness::run(&t, &data) {
        eprintln!("unknown target {t}");
    }
}
