//! Print the stored points of a config's loading path: `pathdump CONFIG [FROM]`.
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let inst = sidenotch_model::Instrument::load(std::path::Path::new(&a[1])).unwrap();
    let from: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let model = inst.model();
    let mut s = sidenotch_model::Solver::new(model);
    let p = s.loading_path().unwrap();
    println!(
        "complete {} points {} evaluations {} traced twice {}",
        p.is_complete(),
        p.len(),
        p.evaluations(),
        p.counts().traced_twice
    );
    for k in from..p.len() {
        println!(
            "{k:3} F {:.6} Fapp {:.6} Θ {:8.3} {:?} closed {:b} θ {:?}",
            p.tension(k),
            p.f_app1(k),
            p.total_angle(k).to_degrees(),
            p.kind(k),
            p.closed_after(k),
            p.theta(k)
                .iter()
                .map(|t| (t.to_degrees() * 100.0).round() / 100.0)
                .collect::<Vec<_>>()
        );
    }
}
