use sidenotch_model::{
    Phase, Solver,
    chain::{Chain, Law},
    path::{Continuation, PathSettings},
    samples,
};
fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "sample-1".into());
    let peak: f64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(2.0);
    let target: f64 = std::env::args()
        .nth(3)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1.0);
    let model = samples::instrument(&name).unwrap().model().unwrap();
    let mut s = Solver::new(&model);
    let eps = s.strains_before_unloading(peak).unwrap();
    println!("eps_bu {:?}", eps);
    let chain = Chain::new(&model, Phase::Unload, Law::Unloading(eps));
    let p = match Continuation::new(&chain, PathSettings::default()).trace() {
        Ok(p) => p,
        Err(e) => {
            println!("{e}");
            return;
        }
    };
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
    println!("complete {}", p.is_complete());
    match s.unloading(peak, target) {
        Ok(st) => println!("Θ={} stuck={}", st.theta_deg(), st.stuck),
        Err(e) => println!("{e}"),
    }
}
