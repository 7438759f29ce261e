//! Sample 1 of the paper built in code with the typed API, solved along a load curve and
//! back, printing the bending angle Θ at each tension.
//!
//! `cargo run --release -p sidenotch-model --example embed`

use sidenotch_model::effects::{Friction, Hysteresis};
use sidenotch_model::{Instrument, MaterialChoice, ModelError, Notch, Solver, Tube};

fn main() -> Result<(), ModelError> {
    // Depth g_j, beam length L_j and tooth height h_j of each notch [mm], distal first
    // (configs/sample-1.toml).
    let notches = [
        (2.14, 1.14, 2.19),
        (2.14, 1.14, 0.77),
        (2.14, 1.17, 0.75),
        (2.15, 1.30, 0.79),
        (2.08, 1.29, 0.77),
        (1.97, 1.32, 0.81),
    ];
    let instrument = Instrument::builder(
        Tube::new(2.3, 1.8),
        notches
            .iter()
            .map(|&(g, l, h)| Notch::new(g, l, h))
            .collect(),
        MaterialChoice::niti_annealed(),
    )
    .name("sample-1")
    .effect(Friction { mu: 0.31 })
    .effect(Hysteresis {})
    .build()?;

    let mut solver = Solver::new(instrument.model());
    println!("phase,tension_n,theta_deg");
    let peak = 3.0;
    for k in 0..=6 {
        let f = peak * k as f64 / 6.0;
        let s = solver.loading(f)?;
        println!("load,{f:.2},{:.3}", s.theta_deg());
    }
    for k in (0..6).rev() {
        let f = peak * k as f64 / 6.0;
        let s = solver.unloading(peak, f)?;
        println!("unload,{f:.2},{:.3}", s.theta_deg());
    }
    Ok(())
}
