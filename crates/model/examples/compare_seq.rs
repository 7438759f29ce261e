//! Path solver vs the sequential algorithm at the paper's forces.
use sidenotch_model::{
    ContactMoment, Phase, Solver,
    chain::{Chain, Law},
    samples, sequential,
};

fn main() {
    for (name, _, fmax) in samples::SAMPLES {
        let inst = samples::instrument(name).unwrap();
        let model = inst.model().unwrap();
        let mut solver = Solver::new(&model);
        let chain = Chain::new(&model, Phase::Load, Law::Loading);
        let mut nosol = 0;
        let mut maxdiff: f64 = 0.0;
        let n = 20;
        for k in 0..=n {
            let f = fmax * k as f64 / n as f64;
            let s = solver.loading(f).unwrap();
            match sequential::solve(&chain, f, ContactMoment::Statics).unwrap() {
                sequential::SequentialOutcome::Solved { chain: ch, .. } => {
                    let d = ch
                        .theta
                        .iter()
                        .zip(&s.notches)
                        .map(|(a, b)| (a - b.theta_rad).abs())
                        .fold(0.0, f64::max);
                    if d > 1e-9 {
                        println!(
                            "{name} F={f:.3}: diff {d:.3e} path Θ={:.3} seq Θ={:.3} multi={}",
                            s.theta_deg(),
                            ch.theta.iter().sum::<f64>().to_degrees(),
                            s.multiple_equilibria
                        );
                    }
                    maxdiff = maxdiff.max(d);
                }
                sequential::SequentialOutcome::NoSolution {
                    f_t_below_n,
                    f_t_above_n,
                    ..
                } => {
                    nosol += 1;
                    println!(
                        "{name} F={f:.3}: no solution (jump {f_t_below_n:.4} → {f_t_above_n:.4}); path Θ={:.2}° multi={}",
                        s.theta_deg(),
                        s.multiple_equilibria
                    );
                }
            }
        }
        println!(
            "{name}: {nosol} of {} forces without sequential solution; max |Δθ| where solved {maxdiff:.2e}",
            n + 1
        );
    }
}
