//! Random instruments and effects: every load–unload history must solve.
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use sidenotch_model::{Instrument, Solver};
use std::path::Path;

fn main() {
    let n_cases: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(200);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(12345);
    let mut fails = 0;
    for case in 0..n_cases {
        let n = rng.random_range(1..=8);
        let od: f64 = 2.3;
        let id: f64 = if rng.random_bool(0.5) { 1.8 } else { 2.0 };
        let wall = (od - id) / 2.0;
        let mut t = format!("[tube]\nouter_diameter_mm = {od}\ninner_diameter_mm = {id}\n");
        for _ in 0..n {
            let g = rng.random_range(wall + 0.5..od - 0.04);
            t += &format!(
                "[[notches]]\ndepth_mm = {g:.4}\nbeam_length_mm = {:.3}\ntooth_height_mm = {:.3}\n",
                rng.random_range(0.5..1.6),
                rng.random_range(0.5..2.2)
            );
        }
        t += &format!(
            "[effects]\nfriction = {{ mu = {:.3} }}\nhysteresis = {{}}\n",
            rng.random_range(0.0..0.45)
        );
        if rng.random_bool(0.3) {
            t += &format!(
                "depth_offset = {{ dg_mm = {:.4} }}\n",
                rng.random_range(-0.03..0.02)
            );
        }
        if rng.random_bool(0.3) {
            t += &format!(
                "initial_set = {{ theta0_deg = {:.3} }}\n",
                rng.random_range(-2.0..3.0)
            );
        }
        if rng.random_bool(0.3) {
            t += &format!(
                "insert_stiffness = {{ ei_nmm2 = {:.3} }}\n",
                rng.random_range(0.0..10.0)
            );
        }
        if rng.random_bool(0.3) {
            t += &format!(
                "wire_offset = {{ dw_mm = {:.3} }}\n",
                rng.random_range(-0.1..0.4)
            );
        }
        if rng.random_bool(0.3) {
            t += &format!(
                "tip_load = {{ force_n = {:.3} }}\n",
                rng.random_range(0.0..0.2)
            );
        }
        let inst = match Instrument::from_toml_str(&t, "r.toml", Path::new("."), "r") {
            Ok(i) => i,
            Err(_) => continue,
        };
        let model = inst.model();
        let fmax: f64 = rng.random_range(0.5..6.0);
        let up: Vec<f64> = (0..=30).map(|k| fmax * k as f64 / 30.0).collect();
        let forces: Vec<f64> = up.iter().chain(up.iter().rev()).copied().collect();
        match Solver::new(model).history(&forces) {
            Ok(h) => {
                for p in h {
                    let s = p.state.unwrap();
                    if !s.residuals.ok() {
                        println!("case {case}: residual {:?}", s.residuals);
                        fails += 1;
                    }
                }
            }
            Err(e) => {
                fails += 1;
                println!("case {case} (fmax {fmax}): {e}\n{t}");
            }
        }
    }
    println!("{fails} failures in {n_cases} cases");
}
